/* compile.h — the whole pipeline as one call: netlist file -> assembled state-space model.
 *
 *   parse (grammar/) -> resolve (params, units, modules, frames) -> causality -> assemble
 *
 * Used by the CLI and by tests that need a model from a netlist. Diagnostics go through diag;
 * on any error the function returns -1 and *model is left empty. */
#ifndef PORTNET_COMPILE_H
#define PORTNET_COMPILE_H

#include "arena.h"
#include "diag.h"
#include "portnet.h"

typedef struct {          /* --param NAME=VALUE, VALUE text as typed (may carry a unit) */
	const char *name;
	const char *value;
} ParamOverride;

typedef struct {          /* a named group of external signals, e.g. input d (5 channels) */
	const char *name;
	int offset, count;     /* position in the model's input (or output) vector */
} SignalGroup;

typedef struct {
	pn_ss sys;                 /* owns its matrices: pn_ss_destroy in model_free */
	const char **state_names;  /* nx entries, e.g. "rw1.bearing.dq.rx" (arena) */
	const char **input_names;  /* nu entries, e.g. "d.Fx" */
	const char **output_names; /* ny entries, e.g. "acc.ax" */
	int n_inputs, n_outputs;   /* groups */
	SignalGroup *inputs, *outputs;
	int n_removed_states;      /* unobservable states left out (free spring DOFs), see info */
	int n_forms;               /* one line per element: its chosen form and inversions */
	const char **forms;        /* e.g. "plate: free-free, channel P inverted (rcond 2.1e-02)" */
	const char **removed;      /* n_removed_states names of the states left out */
	double wellposed_rcond;    /* smallest rcond of the channel inversions that closed the
	                              algebraic loops (tree route), or of I - D M (dense route) */
	int n_exported;            /* module instances' exported ports, as super-element ports: */
	const char **exported;     /* e.g. "rw.base = rw.plate.P: acceleration in, wrench out" */
} Model;

struct Netlist;   /* resolved netlist, see resolve.h */

/* Parses, resolves and assembles path with the given overrides. Returns 0 on success. */
int compile_file(Arena *arena, Diag *diag, const char *path, const ParamOverride *overrides,
                 int n_overrides, Model *model);
/* The last three passes on an already resolved netlist. */
int compile_netlist(Arena *arena, Diag *diag, const struct Netlist *net, Model *model);
void model_free(Model *model);

#endif
