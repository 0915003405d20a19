/* evaluation.c — the evaluation code of every NAME.c that `portnet emit-c` writes
 * (docs/CODEGEN.md): NAME.h's functions over the model's tables, the same for every model.
 * It is a C file so that editors and compilers see it: the build checks it with
 * -fsyntax-only, and tests/codegen/run.sh compiles it under -std=c99 -Wall -Wextra -Werror
 * -pedantic with gcc and clang, and as C++ with g++.
 *
 * How it gets into emit-c: a Makefile rule runs scripts/embed.sh, which turns the lines
 * after the marker line below into string literals, one per line, in
 * $(BUILD)/gen/template_evaluation.h; emit_c.c includes that and prints them after the
 * model's tables. What comes before the marker (this comment and a stand-in for what
 * emit_c.c writes first: NAME.h's declarations, the entry and term types, a model's tables,
 * defaults and weights) is there only so that this file compiles by itself; it is dropped.
 * The stand-in's types must match emit_c.c's source_preamble: the golden test and the
 * compiled paper netlists in tests/codegen/run.sh see the real ones.
 *
 * The model's name is written as plain identifiers: every "pnmodel" becomes NAME and every
 * "PNMODEL" NAME in upper case (pnmodel_params is NAME_params, PNMODEL_NX is NAME_NX), so the
 * file stays valid C. embed.sh turns them into emit_c.c's $p and $P words; below the marker a
 * '$' of its own or a character outside printable ASCII and tab is refused (it would be
 * misread, or leave the emitted file's character set). */

/* ---- stand-in: NAME.h ----------------------------------------------------------------------- */
#include <stddef.h>

#define PNMODEL_NX 2
#define PNMODEL_NU 1
#define PNMODEL_NY 1
#define PNMODEL_NP 1

typedef struct {
	double Omega;
} pnmodel_params;

void pnmodel_default_params(pnmodel_params *p);
void pnmodel_matrices(const pnmodel_params *p, double *A, double *B, double *C, double *D);
void pnmodel_derivatives(const pnmodel_params *p, const double *x, const double *u,
	double *dx, double *y);
void pnmodel_step_rk4(const pnmodel_params *p, double *x, const double *u, double dt);
int pnmodel_discretize(const pnmodel_params *p, double dt, double *Ad, double *Bd, double *work);

/* ---- stand-in: the types and tables of NAME.c ----------------------------------------------- */
typedef struct {
	int row;
	int col;
	double value;
} entry;

typedef struct {
	const entry *A;
	const entry *B;
	const entry *C;
	const entry *D;
	const int *sA;
	const int *sB;
	const int *sC;
	const int *sD;
	int nA;
	int nB;
	int nC;
	int nD;
} term;

/* An oscillator x1'' = -x1 - 0.1 x1' + u whose damping moves with Omega; y = x1. */
static const entry A0[3] = {{0, 1, 1}, {1, 0, -1}, {1, 1, -0.1}};
static const int A0_start[3] = {0, 1, 3};
static const entry B0[1] = {{1, 0, 1}};
static const int B0_start[3] = {0, 0, 1};
static const entry C0[1] = {{0, 0, 1}};
static const int C0_start[2] = {0, 1};
static const entry A_Omega[1] = {{1, 1, -0.01}};
static const int A_Omega_start[3] = {0, 0, 1};
#define TERMS 2
static const term terms[TERMS] = {
	{A0, B0, C0, 0, A0_start, B0_start, C0_start, 0, 3, 1, 1, 0},
	{A_Omega, 0, 0, 0, A_Omega_start, 0, 0, 0, 1, 0, 0, 0}
};

static const pnmodel_params defaults = {0};

static void weights(const pnmodel_params *p, double w[TERMS])
{
	if (!p)
		p = &defaults;
	w[0] = 1;
	w[1] = p->Omega - defaults.Omega;
}

/* ==== emit-c copies every line below this one into NAME.c ==================================== */
/* ---- evaluation: the same code for every model ------------------------------------------- */
/* Written to MISRA C:2012 where it costs nothing (docs/CODEGEN.md, "MISRA"): every body in
 * braces, precedence in parentheses, no mixing of integer and floating operands, pointers
 * compared with NULL, one declaration per line. */

static void zero(double *v, int n)
{
	for (int i = 0; i < n; i++) {
		v[i] = 0.0;
	}
}

/* M[row + ld * col] += w * value for each entry. */
static void scatter(const entry *e, int n, double w, double *M, int ld)
{
	for (int k = 0; k < n; k++) {
		M[e[k].row + (ld * e[k].col)] += w * e[k].value;
	}
}

/* Row i of a table (its entries start[i] .. start[i + 1] - 1, by rows) times v: the
 * nonzeros summed row by row in one accumulator (docs/CODEGEN.md, "Speed"). */
static double row_times(const entry *e, const int *start, int i, const double *v)
{
	double sum = 0.0;
	if (e != NULL) {
		for (int k = start[i]; k < start[i + 1]; k++) {
			sum += e[k].value * v[e[k].col];
		}
	}
	return sum;
}

void pnmodel_default_params(pnmodel_params *p)
{
	*p = defaults;
}

void pnmodel_matrices(const pnmodel_params *p, double *A, double *B, double *C, double *D)
{
	double w[TERMS];
	weights(p, w);
	if (A != NULL) {
		zero(A, PNMODEL_NX * PNMODEL_NX);
	}
	if (B != NULL) {
		zero(B, PNMODEL_NX * PNMODEL_NU);
	}
	if (C != NULL) {
		zero(C, PNMODEL_NY * PNMODEL_NX);
	}
	if (D != NULL) {
		zero(D, PNMODEL_NY * PNMODEL_NU);
	}
	for (int t = 0; t < TERMS; t++) {
		if (w[t] == 0.0) {   /* a parameter at its netlist value: the matrices stay exact */
			continue;
		}
		if (A != NULL) {
			scatter(terms[t].A, terms[t].nA, w[t], A, PNMODEL_NX);
		}
		if (B != NULL) {
			scatter(terms[t].B, terms[t].nB, w[t], B, PNMODEL_NX);
		}
		if (C != NULL) {
			scatter(terms[t].C, terms[t].nC, w[t], C, PNMODEL_NY);
		}
		if (D != NULL) {
			scatter(terms[t].D, terms[t].nD, w[t], D, PNMODEL_NY);
		}
	}
}

/* C has no zero-length arrays: state-sized work arrays get a spare element, so that a model
 * without states compiles too. */
#define STATES (PNMODEL_NX + 1)
#define OUTPUTS (PNMODEL_NY + 1)

/* The result is built in local arrays and copied out at the end, so x, u, dx and y may
 * overlap in any way (dx = x advances a state in place). */
void pnmodel_derivatives(const pnmodel_params *p, const double *x, const double *u, double *dx, double *y)
{
	double w[TERMS];
	double next[STATES];
	double out[OUTPUTS];
	weights(p, w);
	if (dx != NULL) {
		for (int i = 0; i < PNMODEL_NX; i++) {
			double sum = 0.0;
			for (int t = 0; t < TERMS; t++) {
				if (w[t] != 0.0) {   /* a parameter at its netlist value: the slope is skipped */
					sum += w[t] * (row_times(terms[t].A, terms[t].sA, i, x) + row_times(terms[t].B, terms[t].sB, i, u));
				}
			}
			next[i] = sum;
		}
	}
	if (y != NULL) {
		for (int i = 0; i < PNMODEL_NY; i++) {
			double sum = 0.0;
			for (int t = 0; t < TERMS; t++) {
				if (w[t] != 0.0) {
					sum += w[t] * (row_times(terms[t].C, terms[t].sC, i, x) + row_times(terms[t].D, terms[t].sD, i, u));
				}
			}
			out[i] = sum;
		}
	}
	if (dx != NULL) {
		for (int i = 0; i < PNMODEL_NX; i++) {
			dx[i] = next[i];
		}
	}
	if (y != NULL) {
		for (int i = 0; i < PNMODEL_NY; i++) {
			y[i] = out[i];
		}
	}
}

void pnmodel_step_rk4(const pnmodel_params *p, double *x, const double *u, double dt)
{
	double k1[STATES];
	double k2[STATES];
	double k3[STATES];
	double k4[STATES];
	double xt[STATES];
	pnmodel_derivatives(p, x, u, k1, NULL);
	for (int i = 0; i < PNMODEL_NX; i++) {
		xt[i] = x[i] + ((0.5 * dt) * k1[i]);
	}
	pnmodel_derivatives(p, xt, u, k2, NULL);
	for (int i = 0; i < PNMODEL_NX; i++) {
		xt[i] = x[i] + ((0.5 * dt) * k2[i]);
	}
	pnmodel_derivatives(p, xt, u, k3, NULL);
	for (int i = 0; i < PNMODEL_NX; i++) {
		xt[i] = x[i] + (dt * k3[i]);
	}
	pnmodel_derivatives(p, xt, u, k4, NULL);
	for (int i = 0; i < PNMODEL_NX; i++) {
		x[i] += (dt / 6.0) * ((k1[i] + (2.0 * (k2[i] + k3[i]))) + k4[i]);
	}
}

/* ---- the zero-order hold: e^M of M = [A B; 0 0] dt ----------------------------------------
 * Every matrix of the computation has the form [X1 X2; 0 c I] (the powers of M, with c = 0,
 * the Pade numerator and denominator, the exponential itself with c = 1), so only its top
 * ROWS rows are stored: X = [X1 X2], ROWS x COLS, column-major. */
#define ROWS PNMODEL_NX
#define COLS (PNMODEL_NX + PNMODEL_NU)
#define WORK ((PNMODEL_NX * (PNMODEL_NX + PNMODEL_NU)) + 1)

static double magnitude(double v)
{
	return (v < 0.0) ? -v : v;
}

/* Top rows of P Q, P = [P1 P2; 0 0], Q = [Q1 Q2; 0 q I]: [P1 Q1, P1 Q2 + q P2]. */
static void multiply(const double *P, const double *Q, double q, double *out)
{
	for (int j = 0; j < COLS; j++) {
		for (int i = 0; i < ROWS; i++) {
			out[i + (ROWS * j)] = (j < ROWS) ? 0.0 : (q * P[i + (ROWS * j)]);
		}
		for (int k = 0; k < ROWS; k++) {
			double qkj = Q[k + (ROWS * j)];
			if (qkj != 0.0) {   /* Q is mostly zero (and finite: a NaN or Inf stops discretize first) */
				for (int i = 0; i < ROWS; i++) {
					out[i + (ROWS * j)] += P[i + (ROWS * k)] * qkj;
				}
			}
		}
	}
}

/* out = a X + b Y + c Z */
static void combine(double a, const double *X, double b, const double *Y, double c,
                    const double *Z, double *out)
{
	for (int i = 0; i < (ROWS * COLS); i++) {
		out[i] = ((a * X[i]) + (b * Y[i])) + (c * Z[i]);
	}
}

/* Largest column sum of |M|: the 1-norm of the augmented matrix (its bottom rows are 0). */
static double norm1(const double *M)
{
	double norm = 0.0;
	for (int j = 0; j < COLS; j++) {
		double sum = 0.0;
		for (int i = 0; i < ROWS; i++) {
			sum += magnitude(M[i + (ROWS * j)]);
		}
		if (!(sum <= norm)) {
			norm = sum;
		}
	}
	return norm;
}

/* The factor 2^e (e from -256 to 256) that brings column sum c and row sum r of one index of
 * the augmented matrix closest together, as below. */
static double balancing_factor(double c, double r)
{
	double f = 1.0;
	double cf = c;
	double rf = r;
	for (int e = 0; e < 256; e++) {
		if (!(cf < (rf / 2.0))) {
			break;
		}
		f *= 2.0;
		cf *= 2.0;
		rf /= 2.0;
	}
	for (int e = 0; e < 256; e++) {
		if (!((cf / 2.0) >= rf)) {
			break;
		}
		f /= 2.0;
		cf /= 2.0;
		rf *= 2.0;
	}
	return ((cf + rf) >= (0.95 * (c + r))) ? 1.0 : f;
}

/* D^-1 M D with D = diag(d, I), d powers of two chosen so that row i and column i of the
 * augmented matrix have similar 1-norms (Parlett and Reinsch 1969; LAPACK dgebal without
 * permutations). Exact in floating point. States of very different scales (a wheel's
 * momentum next to a bearing deflection) make ||A|| orders of magnitude larger than the
 * spectral radius; balancing removes most of that, and with it most of the squarings. */
static void balance(double *M, double *d)
{
	int changed = 1;
	for (int i = 0; i < ROWS; i++) {
		d[i] = 1.0;
	}
	for (int sweep = 0; (changed != 0) && (sweep < 100); sweep++) {
		changed = 0;
		for (int i = 0; i < ROWS; i++) {
			double c = 0.0;
			double r = 0.0;
			for (int j = 0; j < COLS; j++) {
				if (j != i) {
					r += magnitude(M[i + (ROWS * j)]);
					if (j < ROWS) {
						c += magnitude(M[j + (ROWS * i)]);
					}
				}
			}
			double f = ((c == 0.0) || (r == 0.0)) ? 1.0 : balancing_factor(c, r);
			if ((f == 1.0) || ((d[i] * f) > 1e150) || ((d[i] * f) < 1e-150)) {
				continue;
			}
			d[i] *= f;
			for (int j = 0; j < COLS; j++) {
				M[i + (ROWS * j)] /= f;
			}
			for (int j = 0; j < ROWS; j++) {
				M[j + (ROWS * i)] *= f;
			}
			changed = 1;
		}
	}
}

/* Row k's pivot in column k of L: the row from k on with the largest magnitude there. */
static int pivot_row(const double *L, int k)
{
	int pivot = k;
	for (int i = k + 1; i < ROWS; i++) {
		if (magnitude(L[i + (ROWS * k)]) > magnitude(L[pivot + (ROWS * k)])) {
			pivot = i;
		}
	}
	return pivot;
}

/* Swaps rows k and pivot of L (its columns k .. ROWS - 1) and of R. */
static void swap_rows(double *L, double *R, int k, int pivot)
{
	for (int j = 0; j < COLS; j++) {
		double t;
		if ((j >= k) && (j < ROWS)) {
			t = L[k + (ROWS * j)];
			L[k + (ROWS * j)] = L[pivot + (ROWS * j)];
			L[pivot + (ROWS * j)] = t;
		}
		t = R[k + (ROWS * j)];
		R[k + (ROWS * j)] = R[pivot + (ROWS * j)];
		R[pivot + (ROWS * j)] = t;
	}
}

/* Solves L X = R in place (R becomes X; L is destroyed): Gaussian elimination with partial
 * pivoting, L ROWS x ROWS, R ROWS x COLS. Returns 1 if a pivot is zero. */
static int solve(double *L, double *R)
{
	int status = 0;
	for (int k = 0; (k < ROWS) && (status == 0); k++) {
		int pivot = pivot_row(L, k);
		if (L[pivot + (ROWS * k)] == 0.0) {
			status = 1;
		} else {
			if (pivot != k) {
				swap_rows(L, R, k, pivot);
			}
			for (int i = k + 1; i < ROWS; i++) {
				double f = L[i + (ROWS * k)] / L[k + (ROWS * k)];
				for (int j = k + 1; j < ROWS; j++) {
					L[i + (ROWS * j)] -= f * L[k + (ROWS * j)];
				}
				for (int j = 0; j < COLS; j++) {
					R[i + (ROWS * j)] -= f * R[k + (ROWS * j)];
				}
			}
		}
	}
	for (int k = ROWS - 1; (k >= 0) && (status == 0); k--) {
		for (int j = 0; j < COLS; j++) {
			double sum = R[k + (ROWS * j)];
			for (int i = k + 1; i < ROWS; i++) {
				sum -= L[k + (ROWS * i)] * R[i + (ROWS * j)];
			}
			R[k + (ROWS * j)] = sum / L[k + (ROWS * k)];
		}
	}
	return status;
}

/* M = r13(M), the [13/13] Pade approximant of e^M for ||M||_1 <= theta_13 (Higham 2005,
 * eqs. 2.1-2.2 and 10.3.5 of Higham 2008): U = M (M6 (b13 M6 + b11 M4 + b9 M2) + b7 M6 +
 * b5 M4 + b3 M2 + b1 I), V = M6 (b12 M6 + b10 M4 + b8 M2) + b6 M6 + b4 M4 + b2 M2 + b0 I,
 * r13 = (V - U)^-1 (V + U). In the block form, (V - U) X = V + U reduces to
 * (V1 - U1) X1 = V1 + U1 and (V1 - U1) X2 = 2 U2 (the bottom blocks are b0 I on both sides). */
static int pade13(double *M, double *work)
{
	static const double b[14] = {
		64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
		129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
		40840800.0, 960960.0, 16380.0, 182.0, 1.0};
	double *M2 = work;
	double *M4 = &work[WORK];
	double *M6 = &work[2 * WORK];
	double *T = &work[3 * WORK];
	double *U = &work[4 * WORK];
	double *V = &work[5 * WORK];
	multiply(M, M, 0.0, M2);
	multiply(M2, M2, 0.0, M4);
	multiply(M4, M2, 0.0, M6);
	combine(b[12], M6, b[10], M4, b[8], M2, T);
	multiply(M6, T, 0.0, V);
	combine(1.0, V, b[6], M6, b[4], M4, V);
	combine(1.0, V, b[2], M2, 0.0, M2, V);
	for (int i = 0; i < ROWS; i++) {
		V[i + (ROWS * i)] += b[0];
	}
	combine(b[13], M6, b[11], M4, b[9], M2, T);
	multiply(M6, T, 0.0, U);
	combine(1.0, U, b[7], M6, b[5], M4, U);
	combine(1.0, U, b[3], M2, 0.0, M2, U);
	for (int i = 0; i < ROWS; i++) {
		U[i + (ROWS * i)] += b[1];
	}
	multiply(M, U, b[1], T);   /* U = M (...); the bracket's bottom block is b1 I */
	for (int j = 0; j < COLS; j++) {
		for (int i = 0; i < ROWS; i++) {
			int k = i + (ROWS * j);
			if (j < ROWS) {
				M2[k] = V[k] - T[k];
			}
			M[k] = (j < ROWS) ? (V[k] + T[k]) : (2.0 * T[k]);
		}
	}
	return solve(M2, M);
}

static void square(double *M, int s, double *T)
{
	for (int k = s; k > 0; k--) {
		multiply(M, M, 1.0, T);
		for (int i = 0; i < (ROWS * COLS); i++) {
			M[i] = T[i];
		}
	}
}

static int is_finite(double v)
{
	return ((v - v) == 0.0) ? 1 : 0;
}

/* e^M into M by scaling, Pade and squaring, the balancing undone: 0, or 1 when M's norm is
 * beyond 2^1100 theta_13, the Pade denominator singular, or the result not finite. */
static int exponential(double *M, const double *d, double *scratch)
{
	static const double theta13 = 5.371920351148152;
	int s = 0;
	int status = 0;
	double norm = norm1(M);
	double scale = 1.0;
	while (!(norm <= theta13) && (s < 1100)) {
		norm /= 2.0;
		scale /= 2.0;
		s++;
	}
	if (!(norm <= theta13)) {
		status = 1;
	} else {
		for (int i = 0; i < (ROWS * COLS); i++) {
			M[i] *= scale;
		}
		status = pade13(M, scratch);
	}
	if (status == 0) {
		square(M, s, scratch);
		for (int j = 0; j < COLS; j++) {   /* undo the balancing: e^M = D e^(D^-1 M D) D^-1 */
			for (int i = 0; i < ROWS; i++) {
				M[i + (ROWS * j)] *= (j < ROWS) ? (d[i] / d[j]) : d[i];
				if (is_finite(M[i + (ROWS * j)]) == 0) {
					status = 1;
				}
			}
		}
	}
	return status;
}

/* work: PNMODEL_DISCRETIZE_WORK doubles, M, the balancing and six Pade terms, so that the
 * function's own stack stays a few scalars (the header states the measured figure). */
int pnmodel_discretize(const pnmodel_params *p, double dt, double *Ad, double *Bd, double *work)
{
	int status = 0;
	if ((Ad == NULL) || ((Bd == NULL) && (PNMODEL_NU > 0)) || (work == NULL) || !(dt > 0.0) || (is_finite(dt) == 0)) {
		status = -1;
	} else {
		double *M = work;
		double *d = &work[WORK];
		double *scratch = &d[STATES];
		pnmodel_matrices(p, M, &M[ROWS * ROWS], NULL, NULL);
		for (int i = 0; i < (ROWS * COLS); i++) {
			M[i] *= dt;
		}
		balance(M, d);
		status = exponential(M, d, scratch);
		if (status == 0) {
			for (int i = 0; i < (ROWS * ROWS); i++) {
				Ad[i] = M[i];
			}
			for (int i = 0; i < (ROWS * PNMODEL_NU); i++) {
				Bd[i] = M[(ROWS * ROWS) + i];
			}
		}
	}
	return status;
}
