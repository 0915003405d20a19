/* lfr_internal.h — what the passes of the linear-fractional representation hand each other
 * (lfr.c builds the element models, lfr_assemble.c closes them, lfr_reduce.c reduces). */
#ifndef PORTNET_LFR_INTERNAL_H
#define PORTNET_LFR_INTERNAL_H

#include "causality.h"
#include "lfr.h"

typedef struct {           /* one element's model in its causality form, with its delta channels */
	pn_ss sys;             /* inputs [its signal ports (6 per port); nd delta inputs],
	                          outputs [its signal ports; nd delta outputs] */
	int nd;
	int *channel;          /* the global delta channel of each of its nd (malloc'ed) */
} LfrElement;

/* The dense linear-fractional closure of the element models (docs/MODEL.md §5) with every delta
 * channel an external input and output: out has inputs [w (nd); the model's inputs] and outputs
 * [z (nd); the model's outputs]. Returns 0, or -1 after a diagnostic. */
int lfr_assemble(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, const LfrElement *els,
                 int nd, pn_ss *out);

/* The same with control blocks (lfr_signals.c): the plant (every source and probe an input,
 * an output or a wire touches) by lfr_assemble, stacked with the netlist's certain blocks and
 * closed by its wires; out has inputs [w (nd); the model's inputs] and outputs [z (nd); the
 * model's outputs]. Returns 0, or -1 after a diagnostic. */
int lfr_signals_close(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, const LfrElement *els,
                      int nd, pn_ss *out);

/* Removes, block by block, the directions of the delta channels that nothing feeds or that
 * nothing sees (lfr_reduce.c): sys is replaced, blocks' rep and offset and *nd updated.
 * tol: the rank tolerance, relative to the largest singular value of the block's columns or
 * rows. Returns 0 or a pn status. */
int lfr_reduce(pn_ss *sys, LfrBlock *blocks, int n_blocks, int *nd, double tol);

#endif
