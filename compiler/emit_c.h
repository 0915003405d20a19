/* emit_c.h — the C emitter: a compiled model, and the slopes of its runtime parameters, as a
 * self-contained pair NAME.h / NAME.c (C99, no heap, no writable globals, usable from C++;
 * DESIGN.md "Generated C", docs/CODEGEN.md).
 *
 * A runtime parameter p stays live in the generated code as
 *     M(p) = M(p0) + (p - p0) M_p          for M = A, B, C, D (docs/MODEL.md §5: Omega enters
 * A and B affinely), p0 the netlist's value, so that at p = p0 the generated matrices are the
 * compiler's bit for bit. emit_c_slope derives M_p from compilations at three values and
 * measures how far the model is from affine. Nothing here allocates outside the caller's
 * arena except the slope, a pn_ss the caller destroys. */
#ifndef PORTNET_EMIT_C_H
#define PORTNET_EMIT_C_H

#include <stdio.h>

#include "model.h"
#include "netlist.h"

/* A parameter is accepted as affine when, in each of A, B, C and D, every entry of the model
 * at the middle sample lies within this fraction of that matrix's largest entry (over the
 * samples) of the chord through the outer samples. Rounding in assembly leaves ~1e-17
 * (measured on the paper's netlists), and the emitted model promises 1e-13 away from p0. */
#define EMIT_C_AFFINE_TOL 1e-13

typedef struct {
	const Param *param;       /* the netlist's top-level param; its name is the struct field */
	double nominal;           /* p0, SI: the value the model was compiled at */
	double samples[3];        /* SI values the model was compiled at to check affinity */
	const char *texts[3];     /* samples[0], [2] as given to the compiler (declared unit) */
	double residual;          /* departure from affinity, relative (see EMIT_C_AFFINE_TOL) */
	pn_ss slope;              /* dA/dp, dB/dp, dC/dp, dD/dp; owned by the caller */
} EmitParam;

typedef struct {
	const char *name;         /* C identifier: the prefix of every symbol, NAME.h / NAME.c */
	const char *source;       /* the netlist's path as given, for comments */
	const char *command;      /* the emit-c command line that regenerates the pair */
	const Netlist *net;       /* for the parameters fixed at generation time */
	const Model *model;       /* compiled at the nominal values */
	int n_params;
	const EmitParam *params;  /* the runtime parameters, in struct order */
} EmitC;

/* 0 when name is usable as a C symbol prefix or struct field: [A-Za-z][A-Za-z0-9_]*, not a
 * C or C++ keyword. */
int emit_c_valid_identifier(const char *name);

/* Given the model compiled at p_lo < p_mid < p_hi (p_mid the nominal value), sets *slope
 * (created) to (M(p_hi) - M(p_lo)) / (p_hi - p_lo) and *residual to the largest departure
 * of M(p_mid) from that chord, relative to each matrix's largest entry. Returns -1 when the
 * three models differ in size (then *slope owns nothing), 0 otherwise. */
int emit_c_slope(const pn_ss *lo, const pn_ss *mid, const pn_ss *hi, const double p[3],
                 pn_ss *slope, double *residual);

/* The departure of `moved` (all runtime params at p_k + step_k) from the affine prediction
 * M(p0) + sum_k step_k M_k, relative as in emit_c_slope: catches cross terms p_j * p_k. */
double emit_c_cross_residual(const pn_ss *nominal, const pn_ss *moved, const EmitParam *params,
                             const double *step, int n_params);

/* Write the two files; errors on the stream are found by the caller (outfile_commit). */
void emit_c_header(FILE *fp, const EmitC *e);
void emit_c_source(FILE *fp, const EmitC *e);

#endif
