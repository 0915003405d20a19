/* step.c — the discrete model's code in every NAME.c that `portnet emit-c --dt` writes
 * (docs/CODEGEN.md, "The discrete model"), after evaluation.c's. Embedded like it (see
 * evaluation.c's opening comment): the lines below the marker go into NAME.c with
 * "pnmodel" replaced by NAME; what is above is a stand-in for what emit_c.c writes first.
 *
 * The model is S = [Ad Bd; Cd Dd], (NX + NY) x (NX + NU), column-major, so that one product
 * [x[k+1]; y[k]] = S [x[k]; u[k]] is a step. emit_c.c writes the form S takes:
 *   STEP_FIT 0, STEP_SPARSE 0: S_dense, the netlist's values;
 *   STEP_FIT 0, STEP_SPARSE 1: S_start, S_cells, its nonzeros by rows (their columns);
 *   STEP_FIT 1: a runtime parameter (the wheel speed) is live, and NAME_step evaluates S
 *     into the state from a piecewise Chebyshev interpolation over its declared range,
 *     fit_lo .. fit_hi: FIT_PIECES pieces of degree FIT_DEGREE, for the FIT_ENTRIES entries
 *     fit_entry[] of S that are not zero, coefficients fit_coef[piece][entry][k]. */

/* ---- stand-in: NAME.h and the tables of NAME.c ------------------------------------------------ */
#include <stddef.h>
#define PNMODEL_NX 2
#define PNMODEL_NU 1
#define PNMODEL_NY 1

typedef struct {
	double Omega;
} pnmodel_params;

typedef struct {
	double x[PNMODEL_NX + 1];
	double S[(PNMODEL_NX + PNMODEL_NY) * (PNMODEL_NX + PNMODEL_NU)];
	double at;
	int valid;
} pnmodel_state;

void pnmodel_init(pnmodel_state *s, const double *x0);
int pnmodel_step(const pnmodel_params *p, pnmodel_state *s, const double *u, double *y);
int pnmodel_discrete_matrices(const pnmodel_params *p, double *Ad, double *Bd, double *Cd, double *Dd);

/* The form of S: run.sh compiles this file with each (-DSTEP_FIT=0 -DSTEP_SPARSE=0|1). */
#ifndef STEP_FIT
#define STEP_FIT 1
#endif
#ifndef STEP_SPARSE
#define STEP_SPARSE 0
#endif
#if STEP_FIT
static const pnmodel_params defaults = {1};
#define FIT_PIECES 2
#define FIT_DEGREE 1
#define FIT_ENTRIES 2
static const double fit_lo = 0, fit_hi = 2;
static const int fit_entry[FIT_ENTRIES] = {0, 4};
static const double fit_coef[FIT_PIECES * FIT_ENTRIES * (FIT_DEGREE + 1)] = {1, 0.5, 1, 0, 2, 0.5, 1, 0};

static double fit_value(const pnmodel_params *p)
{
	return (p != NULL) ? p->Omega : defaults.Omega;
}
#elif STEP_SPARSE
static const struct {
	int col;
	double value;
} S_cells[3] = {{0, 1}, {1, 0.5}, {1, 2}};
static const int S_start[4] = {0, 2, 3, 3};
#else
static const double S_dense[9] = {1, 0.5, 0, 0, 2, 0, 0, 0, 0};
#endif

/* ==== emit-c copies every line below this one into NAME.c ==================================== */
/* ---- the discrete model: [x[k+1]; y[k]] = S [x[k]; u[k]] --------------------------------- */

#define DROWS (PNMODEL_NX + PNMODEL_NY)
#define DCOLS (PNMODEL_NX + PNMODEL_NU)

#if STEP_FIT
/* The piece holding v (fit_lo <= v <= fit_hi) and the Chebyshev polynomials T_0 .. T_DEGREE
 * at v mapped to [-1, 1] on it (each at most 1 in magnitude: the recurrence is stable). */
static int polynomials(double v, double *T)
{
	double width = (fit_hi - fit_lo) / (double)FIT_PIECES;
	double position = (v - fit_lo) / width;
	int piece = (int)position;
	if (piece > (FIT_PIECES - 1)) {
		piece = FIT_PIECES - 1;
	}
	double t = ((2.0 * (v - (fit_lo + ((double)piece * width)))) / width) - 1.0;
	T[0] = 1.0;
	for (int k = 1; k <= FIT_DEGREE; k++) {
		T[k] = (k == 1) ? t : (((2.0 * t) * T[k - 1]) - T[k - 2]);
	}
	return piece;
}

/* Entry e of S: sum over k of c_k T_k, a dot product independent of the other entries' (so
 * that they pipeline; Clenshaw's recurrence would chain each entry's steps). */
static double fitted(int piece, int e, const double *T)
{
	const double *c = &fit_coef[((piece * FIT_ENTRIES) + e) * (FIT_DEGREE + 1)];
	double sum = 0.0;
	for (int k = 0; k <= FIT_DEGREE; k++) {
		sum += c[k] * T[k];
	}
	return sum;
}

/* The value S follows, checked: -1 outside the declared range (or NaN). */
static int fit_checked(const pnmodel_params *p, double *v)
{
	*v = fit_value(p);
	return ((*v >= fit_lo) && (*v <= fit_hi)) ? 0 : -1;
}

/* S at v into out (column-major), the entries that are zero everywhere in the range left 0. */
static void fit_all(double v, double *out)
{
	double T[FIT_DEGREE + 1];
	int piece = polynomials(v, T);
	for (int i = 0; i < (DROWS * DCOLS); i++) {
		out[i] = 0.0;
	}
	for (int e = 0; e < FIT_ENTRIES; e++) {
		out[fit_entry[e]] = fitted(piece, e, T);
	}
}
#endif

void pnmodel_init(pnmodel_state *s, const double *x0)
{
	for (int i = 0; i < PNMODEL_NX; i++) {
		s->x[i] = (x0 != NULL) ? x0[i] : 0.0;
	}
	s->x[PNMODEL_NX] = 0.0;
#if STEP_FIT
	s->valid = 0;
	s->at = 0.0;
#endif
}

/* next = S v: by rows for the sparse table (the nonzeros summed in one accumulator), else by
 * columns (each pass over a column vectorises). */
static void product(const pnmodel_state *s, const double *v, double *next)
{
#if !STEP_FIT && STEP_SPARSE
	(void)s;
	for (int i = 0; i < DROWS; i++) {
		double sum = 0.0;
		for (int k = S_start[i]; k < S_start[i + 1]; k++) {
			sum += S_cells[k].value * v[S_cells[k].col];
		}
		next[i] = sum;
	}
#else
#if STEP_FIT
	const double *S = s->S;
#else
	const double *S = S_dense;
	(void)s;
#endif
	for (int i = 0; i < DROWS; i++) {
		next[i] = 0.0;
	}
	for (int j = 0; j < DCOLS; j++) {
		for (int i = 0; i < DROWS; i++) {
			next[i] += S[i + (DROWS * j)] * v[j];
		}
	}
#endif
}

int pnmodel_step(const pnmodel_params *p, pnmodel_state *s, const double *u, double *y)
{
	int status;
#if STEP_FIT
	double value;
	status = fit_checked(p, &value);
	if ((status == 0) && ((s->valid == 0) || (value != s->at))) {   /* a new speed: S afresh */
		fit_all(value, s->S);
		s->at = value;
		s->valid = 1;
	}
#else
	(void)p;
	status = 0;
#endif
	if (status == 0) {
		double v[DCOLS + 1];
		double next[DROWS + 1];
		for (int i = 0; i < PNMODEL_NX; i++) {
			v[i] = s->x[i];
		}
		for (int j = 0; j < PNMODEL_NU; j++) {
			v[PNMODEL_NX + j] = u[j];
		}
		product(s, v, next);
		for (int i = 0; i < PNMODEL_NX; i++) {
			s->x[i] = next[i];
		}
		if (y != NULL) {
			for (int i = 0; i < PNMODEL_NY; i++) {
				y[i] = next[PNMODEL_NX + i];
			}
		}
	}
	return status;
}

/* Entry index (column-major in S) of the value into the block it belongs to, column-major. */
static void place(int index, double value, double *Ad, double *Bd, double *Cd, double *Dd)
{
	int i = index % DROWS;
	int j = index / DROWS;
	if ((i < PNMODEL_NX) && (j < PNMODEL_NX)) {
		Ad[i + (PNMODEL_NX * j)] = value;
	} else if (i < PNMODEL_NX) {
		Bd[i + (PNMODEL_NX * (j - PNMODEL_NX))] = value;
	} else if (j < PNMODEL_NX) {
		Cd[(i - PNMODEL_NX) + (PNMODEL_NY * j)] = value;
	} else {
		Dd[(i - PNMODEL_NX) + (PNMODEL_NY * (j - PNMODEL_NX))] = value;
	}
}

/* S at p into Ad, Bd, Cd, Dd (p in range: fit_checked first). */
static void place_all(const pnmodel_params *p, double *Ad, double *Bd, double *Cd, double *Dd)
{
	for (int i = 0; i < (DROWS * DCOLS); i++) {
		place(i, 0.0, Ad, Bd, Cd, Dd);
	}
#if STEP_FIT
	double T[FIT_DEGREE + 1];
	int piece = polynomials(fit_value(p), T);
	for (int e = 0; e < FIT_ENTRIES; e++) {
		place(fit_entry[e], fitted(piece, e, T), Ad, Bd, Cd, Dd);
	}
#elif STEP_SPARSE
	(void)p;
	for (int i = 0; i < DROWS; i++) {
		for (int k = S_start[i]; k < S_start[i + 1]; k++) {
			place(i + (DROWS * S_cells[k].col), S_cells[k].value, Ad, Bd, Cd, Dd);
		}
	}
#else
	(void)p;
	for (int i = 0; i < (DROWS * DCOLS); i++) {
		place(i, S_dense[i], Ad, Bd, Cd, Dd);
	}
#endif
}

int pnmodel_discrete_matrices(const pnmodel_params *p, double *Ad, double *Bd, double *Cd, double *Dd)
{
	int status = 0;
	if (((Ad == NULL) && (PNMODEL_NX > 0)) || ((Bd == NULL) && ((PNMODEL_NX * PNMODEL_NU) > 0)) ||
	    ((Cd == NULL) && ((PNMODEL_NY * PNMODEL_NX) > 0)) || ((Dd == NULL) && ((PNMODEL_NY * PNMODEL_NU) > 0))) {
		status = -1;
	}
#if STEP_FIT
	if (status == 0) {
		double v;
		status = fit_checked(p, &v);   /* before anything is written: -1 changes nothing */
	}
#endif
	if (status == 0) {
		place_all(p, Ad, Bd, Cd, Dd);
	}
	return status;
}
