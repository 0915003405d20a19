/* finite.h — the compiler's exit check: every number that leaves it is finite.
 *
 * Expressions are checked finite where they are evaluated (eval.c), but finite fields can still
 * give an infinite or NaN model: a port placed at 1e308 through an instance offset of 1e308, a
 * lever arm of 1e308 m times a force, k/m or an appendage's omega^2 past the largest double.
 * These checks run at each stage's exit (compile.c, assemble_common.c), so that no NaN or inf
 * reaches export, emit-c or an analysis, and each names the element and field responsible, with
 * its location. All return 0, or -1 after a diagnostic. */
#ifndef PORTNET_FINITE_H
#define PORTNET_FINITE_H

#include "diag.h"
#include "model.h"
#include "netlist.h"

/* Every field of every element and signal block of the resolved netlist (global frame, SI). */
int finite_netlist(Diag *diag, const Netlist *net);
/* The model of element e as built for assembly (sys). On failure, names e's most extreme field
 * (the one farthest from 1 in SI, the likely overflow). */
int finite_element_model(Diag *diag, const Element *e, const pn_ss *sys);
/* The assembled model's A, B, C, D. On failure, names the entry by its state, input and output
 * names and points at the most extreme field of the netlist. */
int finite_model(Diag *diag, const Netlist *net, const Model *m);

#endif
