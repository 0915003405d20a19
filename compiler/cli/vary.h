/* vary.h — a parameter variation (`--vary NAME=START:STEP:STOP`, or an analysis block's
 * `vary` item): the values of one top-level param, and the overrides that compile step k.
 * Every analysis that varies a param (modes, sweep, campbell, pointing, run) uses it.
 * Everything here is allocated from the arena it is given; nothing is freed by hand. */
#ifndef PORTNET_VARY_H
#define PORTNET_VARY_H

#include "cli.h"

/* The most values a variation may take (the hard limit; the soft limit is --force's). */
enum { VARY_MAX_VALUES = 10000 };

typedef struct {
	const char *name;
	const char *unit;            /* declared unit text or NULL */
	const Param *param;          /* the netlist's param (its dimension; same arena as unit) */
	int n;
	double *si, *declared;       /* n values, in SI and in the declared unit */
} Vary;

/* Parses spec (NAME=START:STEP:STOP, each part a value as --param takes it) against the
 * netlist's params into *vary: 0, or after a diagnostic -1 when the netlist does not fit it
 * (no such param, the wrong unit) and -2 when the range itself is wrong (its shape, a step
 * that does not lead from START to STOP, more values than the limit). */
int vary_parse(Arena *arena, Diag *diag, const Netlist *net, const char *spec, Vary *vary);
/* A command's --vary: resolves opt's netlist with its overrides and parses opt->vary against
 * it. Returns 0, or the command's exit status after a diagnostic (EXIT_USAGE when the range
 * itself is wrong, EXIT_MODEL when the netlist does not resolve or does not fit it). */
int vary_from_options(Arena *arena, Diag *diag, const Options *opt, Vary *vary);
/* The overrides of step k: opt's --param overrides plus NAME=value k (written with full
 * precision, resolve_value_text), or opt's alone when vary is NULL. Returns their number;
 * *out is opt's array or a copy in the arena. */
int vary_overrides(Arena *arena, const Options *opt, const Vary *vary, int k, ParamOverride **out);
/* "Omega = 30 Hz" for labels and messages ("" when vary is NULL). */
const char *vary_step_text(Arena *arena, const Vary *vary, int k);

#endif
