/* lfr.h — the linear-fractional representation of a netlist with uncertain params
 * (docs/ROBUST.md): a state-space model M(s) and Delta = blockdiag(delta_1 I_r1, ..., delta_k I_rk),
 * delta_i in [-1, 1], such that for every delta in the box the upper LFT
 *
 *   Fu(M, Delta) = M22 + M21 Delta (I - M11 Delta)^-1 M12
 *
 * is the model compiled with p_i = mid_i + half_i delta_i, exactly (up to rounding), built from the
 * structure of the model, never by fitting samples:
 *  - lfr.c checks, from the dependence each field carries (eval.h, Element.deps), that every
 *    uncertain param enters each element's direct model affinely (it refuses the others, naming
 *    the param and the field), and pulls each element's dependence out as low-rank terms
 *    delta_i L_i R_i^T (the rank is the repetition);
 *  - lfr_assemble.c closes the element models, with their delta channels as extra inputs and
 *    outputs, by the same channel inversions and linear-fractional interconnection as the
 *    compiler's dense route: the inversions (of a rigid cluster's mass, an element's channel)
 *    become the feedback loops of M11;
 *  - lfr_reduce.c removes, block by block, the directions of each delta channel that no state
 *    or signal sees or that nothing feeds (a Kalman-type reduction of the n-D system);
 *  - lfr_eval.c evaluates M(jw) and Fu(M, Delta)(jw).
 * Allocations: the pn_ss and the work arrays are malloc'ed (lfr_free), names in the arena. */
#ifndef PORTNET_LFR_H
#define PORTNET_LFR_H

#include <complex.h>

#include "model.h"
#include "resolve.h"

typedef struct {
	int param;               /* index into the netlist's params */
	const char *name;
	int varying;             /* declared `varying` */
	double nominal, lo, hi;  /* SI, as declared */
	double mid, half;        /* SI: p = mid + half * delta, delta in [-1, 1] (the values the
	                            resolver was given: mid at delta 0, mid + half at delta 1) */
	int rep_before, rep;     /* repetitions as assembled, and after the reduction */
	int offset;              /* its first channel among the delta channels */
} LfrBlock;

typedef struct {
	pn_ss sys;               /* inputs [w (nd); the model's inputs], outputs [z (nd); the model's
	                            outputs]; Delta closes w = Delta z */
	int nd;                  /* delta channels, the sum of the repetitions */
	int n_blocks;
	LfrBlock *blocks;        /* one per uncertain param, in netlist order */
	Model model;             /* the nominal model, compiled as every command compiles it: names,
	                            groups, and the nominal values */
	double reduce_tol;       /* the reduction's rank tolerance (relative, lfr_reduce.c) */
	int n_states_before;     /* states as assembled (the reduction keeps them) */
} Lfr;

/* Builds the LFR of file with the overrides (an overridden uncertain param is fixed). Returns 0,
 * or -1 after a diagnostic (a dependence it cannot pull out, a singular inversion, ...). */
int lfr_build(Arena *arena, Diag *diag, const char *file, const ParamOverride *ov, int n_ov, Lfr *lfr);
void lfr_free(Lfr *lfr);

/* The physical value (SI) of block b at delta, and back. */
double lfr_value(const LfrBlock *b, double delta);
double lfr_delta(const LfrBlock *b, double value);

/* ---- lfr_assemble.c, lfr_reduce.c: the passes (lfr_internal.h has their inputs) ---- */

/* ---- lfr_eval.c ---- */
/* M(jw) of the LFR (nd + ny rows, nd + nu columns, column-major), by an LU of jwI - A. Work
 * arrays are malloc'ed per call. Returns 0 or a pn status. */
int lfr_eval_m(const Lfr *lfr, double w, double complex *m);
/* Fu(M, Delta) at one delta (nd reals, one per channel: lfr_expand_delta) from M(jw) (lfr_eval_m):
 * the ny x nu response, column-major, into g (only the rows and columns asked: rows_out of the
 * outputs from row0, cols of the inputs from col0). Returns 0, or PN_ESINGULAR when I - M11 Delta
 * is singular (rcond below PN_RCOND_TOL: delta is then on the boundary of well-posedness). */
int lfr_eval_fu(const Lfr *lfr, const double complex *m, const double *delta_channels, int row0, int rows,
                int col0, int cols, double complex *g);
/* delta per block (n_blocks values) to delta per channel (nd values). */
void lfr_expand_delta(const Lfr *lfr, const double *delta_blocks, double *delta_channels);

#endif
