/* emit_c.h — the C emitter: a compiled model, and the slopes of its runtime parameters, as a
 * self-contained pair NAME.h / NAME.c (C99, no heap, no writable globals, usable from C++;
 * DESIGN.md "Generated C", docs/CODEGEN.md).
 *
 * A runtime parameter p stays live in the generated code as
 *     M(p) = M(p0) + (p - p0) M_p          for M = A, B, C, D (docs/MODEL.md §5: Omega enters
 * A and B affinely), p0 the netlist's value, so that at p = p0 the generated matrices are the
 * compiler's bit for bit. emit_c_slope derives M_p from the compilations at the ends of the
 * param's range and emit_c_affinity checks every entry against it across the range. Nothing
 * here allocates outside the caller's arena except the slope, a pn_ss the caller destroys. */
#ifndef PORTNET_EMIT_C_H
#define PORTNET_EMIT_C_H

#include <stdio.h>

#include "chebyshev.h"
#include "discrete.h"
#include "model.h"
#include "netlist.h"

/* The affinity check (docs/CODEGEN.md "Runtime parameters"), entry by entry. Over the range
 * [MIN, MAX] of each runtime param the model is compiled at EMIT_C_SAMPLES points (MIN, MAX,
 * the middle and two points placed asymmetrically about it, so that no polynomial of degree 4
 * or less other than a line passes through all five) and at the netlist value p0. Each entry
 * M_ij must lie on the line the generated code uses, M_ij(p0) + (p - p0) dM_ij/dp, at every
 * point, within
 *     EMIT_C_AFFINE_TOL |M_ij|max  +  EMIT_C_NOISE_FACTOR noise_ij,
 * |M_ij|max its own largest magnitude over the points (not the matrix's), noise_ij the rounding
 * noise of that entry as measured: the model is compiled again at s + h, s + 2h and s + 3h
 * beside each sample s (h = EMIT_C_PROBE of the range's width, towards its middle), and the
 * second differences M(s) - 2 M(s + h) + M(s + 2h) cancel anything smooth in p to h^2 times
 * its curvature, while rounding, re-drawn at each value, stays. A square c p^2 departs from
 * the line, c (s - p0)(s + p0 - MIN - MAX), by at least c w^2 / 8 at one of the samples (w the
 * width; c w^2 / 4 when p0 is an end or the middle) and has second differences 2 c h^2, so it
 * can never pass for noise (w^2 / 8 > 32 h^2 by a factor 4096). An entry that is a difference
 * of large terms is noisy and gets a floor that size; an entry computed without rounding gets
 * none, so a square however small against the rest of the matrix is refused. The measured
 * noise is capped at EMIT_C_NOISE_CAP ulps of the matrix's largest entry (the size of the
 * largest terms assembly can cancel), so that a function whose curvature is wild at one end
 * of the range (1 / p near p = 0) cannot pass as noise either. Omega on the paper's netlists
 * departs by at most 2e-16 of each entry; the noise floor is what lets z_des (pointing.pn),
 * whose tiny entries are cancellation residue of 1e-17, pass. */
#define EMIT_C_AFFINE_TOL 1e-13
#define EMIT_C_NOISE_FACTOR 16.0
#define EMIT_C_PROBE 0x1p-10
#define EMIT_C_NOISE_CAP 64.0
enum { EMIT_C_SAMPLES = 5, EMIT_C_MAX_POINTS = 32 };
/* The samples as fractions of the range from MIN. */
extern const double emit_c_sample_fractions[EMIT_C_SAMPLES];

typedef struct {
	const Param *param;       /* the netlist's top-level param; its name is the struct field */
	double nominal;           /* p0, SI: the value the model was compiled at */
	double range[2];          /* [MIN, MAX], SI: where the model was checked affine (in the
	                           * header as NAME_MIN_p, NAME_MAX_p); MIN <= p0 <= MAX */
	int range_given;          /* 1: --runtime-param P=MIN:MAX; 0: the default p0 -/+ 50 % */
	double samples[EMIT_C_SAMPLES]; /* SI values the model was compiled at, MIN first, MAX last */
	double residual;          /* the worst entry's departure over its allowance (<= 1 passes) */
	pn_ss slope;              /* dA/dp, dB/dp, dC/dp, dD/dp; owned by the caller */
} EmitParam;

/* The discrete model of emit-c --dt (emit_c_discrete.c): S = [Ad Bd; Cd Dd], a (NX + NY) x
 * (NX + NU) matrix stored column-major, at the netlist's values; with a runtime parameter
 * (at most one) also its piecewise Chebyshev interpolation over the declared range, of the
 * entries that are nonzero somewhere in it. */
typedef struct {
	double dt;                /* s, > 0 and finite */
	DiscreteMethod method;
	int rows, cols;           /* NX + NY, NX + NU */
	double *S;                /* at the netlist's values, column-major */
	double check_balanced;    /* ZOH at the netlist's values against the long-double */
	double check_ad, check_bd;/* reference (discrete_zoh_check); 0 for Tustin */
	int param;                /* index into EmitC.params of the interpolated one, or -1 */
	int n_entries;            /* interpolated entries of S, their column-major positions: */
	int *entries;
	ChebyshevFit fit;         /* over [lo, hi] of the param, SI; m = n_entries */
	double fit_error;         /* largest error of the fit against fresh discretisations,
	                             relative to the largest entry of its block of S (Ad, Bd,
	                             Cd, Dd), over fit_points points */
	int fit_points;
	double fit_at;            /* where it was largest, SI */
} EmitDiscrete;

/* 1 when NAME_step keeps the fixed S by rows (few nonzeros), 0 dense or interpolated. */
int emit_c_step_sparse(const EmitDiscrete *d);

/* The fit's target: every checked entry within this fraction of its block's largest entry. */
#define EMIT_C_FIT_TOL 1e-12

typedef struct {
	const char *name;         /* C identifier: the prefix of every symbol, NAME.h / NAME.c */
	const char *source;       /* the netlist's path as given, for comments */
	const char *command;      /* the emit-c command line that regenerates the pair */
	const Netlist *net;       /* for the parameters fixed at generation time */
	const Model *model;       /* compiled at the nominal values */
	int n_params;
	const EmitParam *params;  /* the runtime parameters, in struct order */
	const EmitDiscrete *discrete; /* emit-c --dt, or NULL */
	const char *version;      /* portnet's, PN_VERSION */
	int n_files;              /* the netlist files read (the top one first) and the */
	const char *const *files; /* SHA-256 of each, 64 hex digits */
	const char *const *digests;
	const char *const *input_units, *const *output_units;   /* per channel, SI ("" unknown) */
	const char *const *input_what, *const *output_what;     /* per group: what it is, its
	                                                           point and frame */
	int single;               /* emit-c --type float: the pair in single precision */
	const struct EmitFloatError *float_error;   /* with single and discrete: the measured
	                                               error (emit_c_float_measure) */
} EmitC;

/* ---- emit-c --type float (emit_c_float.c) ---- */

/* The run the float model's error is measured over: from x = 0, u_j[k] = sin(0.37 k + j),
 * this many steps at the netlist's values. */
enum { EMIT_C_FLOAT_STEPS = 2000 };

/* The float discrete model against the double one over that run, the float one computed as
 * the generated NAME_step computes it (S the rounded table or the interpolation evaluated in
 * float, the products and sums in float in its order): the largest error of an
 * output, relative to that output's largest magnitude over the run (outputs that stay 0 left
 * out), and which output it was (-1: none moved). */
typedef struct EmitFloatError {
	int steps;
	double error;
	double stated;            /* error rounded up to two significant digits */
	int channel;
} EmitFloatError;

/* 0 when every number the pair would hold (matrices, slopes, the params' values and ranges,
 * S, the fit, dt) is finite and at most FLT_MAX in magnitude (below FLT_MIN it is written as
 * 0); else -1, *what naming the table and *bad the value. */
int emit_c_float_fits(const EmitC *e, const char **what, double *bad);
/* Copies the n bytes of C text s to out in single precision (the top of emit_c_float.c).
 * Returns -1 when a floating constant is not a normal float (emit_c_float_fits first). */
int emit_c_float_rewrite(FILE *out, const char *s, size_t n);
/* NAME_discretize in float against double, measured on the paper's netlists at dt = 1 ms
 * (tests/codegen checks the figures the header states): relative to each matrix's largest
 * entry. */
#define EMIT_C_FLOAT_DISCRETIZE 1e-5
/* The error above; e->discrete must be set. */
void emit_c_float_measure(const EmitC *e, EmitFloatError *out);

/* 0 when name is usable as a C symbol prefix or struct field: [A-Za-z][A-Za-z0-9_]*, not a
 * C or C++ keyword. */
int emit_c_valid_identifier(const char *name);

/* *slope (created) = (hi - lo) / (p_hi - p_lo), the chord through the models at MIN and MAX.
 * Returns -1 when the models differ in size from nominal (then *slope owns nothing). */
int emit_c_slope(const pn_ss *nominal, const pn_ss *lo, const pn_ss *hi, double p_lo, double p_hi,
                 pn_ss *slope);

/* One compiled point of the check: the model, the runtime params' SI values there (in the
 * order of the EmitParams), and for a probe the index of the point it was taken beside (-1
 * for a sample): a sample s, a probe beside s and a probe beside that one give the noise. */
typedef struct {
	const pn_ss *model;
	const double *values;
	int twin;
} EmitPoint;

/* What the check found. The worst entry is the one whose departure is largest against its
 * allowance; matrix is 0..3 for A, B, C, D. */
typedef struct {
	int n_bad;                /* entries beyond their allowance */
	int matrix, row, col;     /* the worst entry */
	double deviation;         /* its largest departure from the line over the points */
	double scale;             /* its largest magnitude over the points */
	double allowance;         /* EMIT_C_AFFINE_TOL scale + EMIT_C_NOISE_FACTOR noise */
	int at;                   /* the point where it departs most */
	double ratio;             /* deviation / allowance (0 when both are 0) */
} EmitAffinity;

/* Checks every entry of every point against M(p0) + sum_k (p_k - p0_k) M_k (params[k].slope),
 * as above. Returns -1 when a point's model differs in size from nominal or there are more
 * than EMIT_C_MAX_POINTS points, 0 otherwise. */
int emit_c_affinity(const pn_ss *nominal, const EmitParam *params, int n_params,
                    const EmitPoint *points, int n_points, EmitAffinity *out);

/* The discrete model of *m (its runtime params eps[0..k-1], at most one of them with a range
 * [lo, hi] interpolated: param = its index, or -1) at step dt into *d (malloc'd arrays,
 * emit_c_discrete_free). Returns 0; -1 with *why set (static text) when the discretisation
 * fails or the fit cannot meet EMIT_C_FIT_TOL. */
int emit_c_discrete_build(const Model *m, const EmitParam *eps, int k, int param, double lo, double hi,
                          double dt, DiscreteMethod method, EmitDiscrete *d, const char **why);
void emit_c_discrete_free(EmitDiscrete *d);

/* The SI unit of state i ("rad", "N*m"; "" when unknown) and of a runtime parameter. */
const char *emit_c_state_unit(const EmitC *e, int i);
const char *emit_c_param_unit(const EmitParam *ep, char *buf, size_t size);

/* Write the two files; errors on the stream are found by the caller (outfile_commit). */
void emit_c_header(FILE *fp, const EmitC *e);
void emit_c_source(FILE *fp, const EmitC *e);

#endif
