/* compile.h — the whole pipeline as one call: netlist file -> assembled state-space model.
 *
 *   parse (grammar/) -> resolve (params, units, modules, frames) -> wiring, scales
 *   -> causality -> assemble
 *
 * The driver on top of the passes, used by the CLI and by tests that need a model from a
 * netlist; no pass calls back into it. Diagnostics go through diag; on any error the function
 * returns -1 and *model is left empty. */
#ifndef PORTNET_COMPILE_H
#define PORTNET_COMPILE_H

#include "arena.h"
#include "causality.h"
#include "diag.h"
#include "model.h"
#include "resolve.h"

/* Parses, resolves and assembles path with the given overrides. Returns 0 on success. */
int compile_file(Arena *arena, Diag *diag, const char *path, const ParamOverride *overrides,
                 int n_overrides, Model *model);
/* The static validation of a resolved netlist, everything short of computing numbers:
 * wiring (wiring.h), the scales of the springs (scales.h), causality, the sources' targets.
 * `portnet check` runs it; compile_netlist runs it first. Returns 0 or -1 after diagnostics. */
int compile_check(Arena *arena, Diag *diag, const Netlist *net, Causality *causality);
/* The passes after resolution on an already resolved netlist. */
int compile_netlist(Arena *arena, Diag *diag, const Netlist *net, Model *model);

#endif
