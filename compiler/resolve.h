/* resolve.h — from parsed units to the resolved netlist (netlist.h).
 *
 * Evaluates params (with command-line overrides), expands includes and module instances,
 * transforms every point, inertia, stiffness and participation factor to the global frame,
 * checks fields, dimensions and names, records connections, clamps, sources and probes, and
 * reads every analysis block into a typed job (Analysis). Errors are reported through diag; the pass finishes what it can before returning. */
#ifndef PORTNET_RESOLVE_H
#define PORTNET_RESOLVE_H

#include "arena.h"
#include "diag.h"
#include "netlist.h"

typedef struct {          /* --param NAME=VALUE, VALUE text as typed (may carry a unit) */
	const char *name;
	const char *value;
} ParamOverride;

/* Where `include "NAME"` looks for NAME (not absolute), in this order: next to the including
 * file; in each of dirs[0..n), as given (portnet -I DIR); in each directory of the environment
 * variable PORTNET_PATH (separated by ':'). The first that exists is read; when none does, the
 * error names every path tried. dirs is kept by pointer: the caller keeps it alive for as long
 * as netlists are resolved (the command line's strings, in portnet). */
void resolve_set_search_path(const char *const *dirs, int n);
#define RESOLVE_PATH_ENV "PORTNET_PATH"

/* Returns 0 when the netlist resolved without error. */
int resolve_file(Arena *arena, Diag *diag, const char *path, const ParamOverride *overrides,
                 int n_overrides, Netlist *net);

/* A scalar param's value from command-line text ("40", "2400rpm", "30 Hz"): a bare number is
 * in the unit the param was declared with. Result in SI. Returns 0, or -1 with a diagnostic. */
int resolve_param_text(Arena *arena, Diag *diag, const Param *p, const char *text, double *si);
/* The text that resolve_param_text reads back as si for p (%.17g): in p's declared unit, else
 * with p's SI unit written out ("125.66 rad/s"), bare only for a dimensionless p. For values
 * portnet passes on itself (a --vary step, an analysis block's set, an emit-c sample). */
const char *resolve_value_text(Arena *arena, const Param *p, double si);
/* The same for another option naming a param (--vary): messages name that option. */
int resolve_option_text(Arena *arena, Diag *diag, const char *option, const Param *p, const char *text,
                        double *si);

/* Rigid totals of the resolved netlist (bodies, flywheels, appendages as rigid). */
typedef struct {
	double mass, com[3], inertia[9];   /* inertia at the composite CoM, global axes */
} RigidTotals;
void resolve_rigid_totals(const Netlist *net, RigidTotals *totals);

#endif
