/* mu_descent.c — the D-G scaling search behind pn_mu_upper and pn_worst_gain_upper.
 *
 * Scalings D = E^H E and G = E^H H E, block diagonal: on a scalar block of size up to
 * PAIRS_MAX, E = S U with S = diag(sqrt d) and U unit upper triangular, and (real blocks)
 * H = S^-1 Gamma S^-1 with Gamma Hermitian (g on its diagonal); larger scalar blocks keep
 * U = I and a diagonal Gamma; one d per full block; H = 0 off the real blocks. Diagonal
 * scalings could not tell delta I_r from r independent deltas; the pairs can. The
 * variables: x = log d, g, then the pairs of U and of Gamma. (x, g) rather than (x, g / d):
 * the optimum of a parameter inside its box is often at d -> 0 with g finite, a straight
 * line in x at fixed g. With E on the scaled indices (1 on the rest) and Mt = E M E^-1,
 *     Phi = Mt^H Mt + j (H Mt - Mt^H H)
 * is the congruence E^-H (M^H D M + j(G M - M^H G)) E^-1. Two objectives:
 *   mu     (M square, every index scaled): lambda_max(Phi) = the least beta^2 for which
 *          (LMI) holds with these D, G;
 *   schur  (M = [M11 M12; M21 M22], n scaled indices, the performance channel not): with
 *          P = Phi - diag(I, 0), the least gamma^2 with P <= diag(0, gamma^2 I), i.e.
 *          lambda_max(S), S = Phi22 + Phi21 (I - Phi11)^-1 Phi12, where I - Phi11 > 0 is
 *          required (robust stability; a failed Cholesky is an infeasible point, +inf).
 * The largest eigenvalue is smoothed by a log-sum-exp at rising sharpness (1/t log sum
 * exp(t lambda_k)), whose gradient is sum_k w_k dlambda_k with dlambda = y^H dPhi y (y the
 * eigenvector of Phi, or [(I - Phi11)^-1 Phi12 v; v] for the eigenvector v of S); minimised
 * by BFGS with a backtracking line search. The best exact lambda_max seen is kept. Nothing
 * here is trusted: the caller certifies the result with pn_mu_certify. */
#include "mu.h"
#include "storage.h"

#include <cblas.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

/* The relative margin of robust stability kept by the gain search: a bound for M11 / (1 - 1e-7)
 * in effect, conservative by 1e-7 at most in what it certifies. */
#define PNI_MU_STABILITY_MARGIN 1e-7

/* Scalar blocks up to this size get full scalings (their pairs are search variables);
 * larger ones keep diagonal D and G. It bounds the pairs by n (PAIRS_MAX - 1) / 2. */
#define PAIRS_MAX 8

typedef struct {
	const pni_mu_problem *P;
	int nx, nh, npu, npg, nv, nvec; /* variables: x, g, E pairs, Gamma pairs; eigenproblem */
	int *xvar, *hvar;              /* per scaled index: its x variable, its g variable or -1 */
	int *pu, *pg;                  /* pairs (a, b), a < b, of E and of Gamma: 2 ints each */
	double *sq;                    /* per index of Mt's rows / columns: sqrt d (1 unscaled) */
	double complex *E, *Einv, *H;  /* n x n, block diagonal: E = S U, its inverse, Gamma/S^2 */
	double complex *T, *Hy, *Hu;
	double complex *Mt, *Phi, *C, *X, *S, *u, *s, *q, *y;
	double *w, *weight;
	double *x0;                    /* per x variable: the start, centre of its range */
	pni_mu_eig eig;
} engine;

static size_t pairs_bound(int n) { return (size_t)n * (PAIRS_MAX - 1) / 2 + 1; }

static void engine_carve(pni_mu_pool *pool, const pni_mu_problem *P, engine *e)
{
	int n = P->n, nz = P->nz, nw = P->nw, nin = nw - n;
	e->P = P;
	e->nvec = P->schur ? nin : nw;
	e->xvar = pool_itake(pool, (size_t)n);
	e->hvar = pool_itake(pool, (size_t)n);
	e->pu = pool_itake(pool, 2 * pairs_bound(n));
	e->pg = pool_itake(pool, 2 * pairs_bound(n));
	e->sq = pool_take(pool, (size_t)(nz > nw ? nz : nw));
	e->E = pool_ctake(pool, count(n, n));
	e->Einv = pool_ctake(pool, count(n, n));
	e->H = pool_ctake(pool, count(n, n));
	e->T = pool_ctake(pool, count(nz, nw));
	e->Hy = pool_ctake(pool, (size_t)nz);
	e->Hu = pool_ctake(pool, (size_t)nz);
	e->Mt = pool_ctake(pool, count(nz, nw));
	e->Phi = pool_ctake(pool, count(nw, nw));
	e->C = pool_ctake(pool, P->schur ? count(n, n) : 0);
	e->X = pool_ctake(pool, P->schur ? count(n, nin) : 0);
	e->S = pool_ctake(pool, count(e->nvec, e->nvec));
	e->u = pool_ctake(pool, (size_t)nz);
	e->s = pool_ctake(pool, (size_t)nw);
	e->q = pool_ctake(pool, (size_t)nw);
	e->y = pool_ctake(pool, (size_t)nw);
	e->w = pool_take(pool, (size_t)nw);
	e->weight = pool_take(pool, (size_t)nw);
	e->x0 = pool_take(pool, (size_t)n);
	pni_mu_eig_carve(pool, e->nvec, &e->eig);
}

/* One x variable per index of a scalar block and per full block; one g per real index;
 * two (real and imaginary parts) per pair of a scalar block of size 2 .. PAIRS_MAX for E,
 * and per pair of such a real block for Gamma. */
static void engine_variables(engine *e)
{
	const pni_mu_layout *L = e->P->L;
	int nx = 0, nh = 0, npu = 0, npg = 0;
	for (int k = 0; k < L->m; k++) {
		int lo = L->start[k], hi = L->start[k + 1], t = L->type[k];
		for (int i = lo; i < hi; i++) {
			e->xvar[i] = (t == PN_MU_FULL && i > lo) ? nx - 1 : nx++;
			e->hvar[i] = t == PN_MU_REAL ? nh++ : -1;
		}
		if (t == PN_MU_FULL || hi - lo > PAIRS_MAX || e->P->diagonal)
			continue;
		for (int a = lo; a < hi; a++)
			for (int b = a + 1; b < hi; b++) {
				e->pu[2 * npu] = a;
				e->pu[2 * npu++ + 1] = b;
				if (t == PN_MU_REAL) {
					e->pg[2 * npg] = a;
					e->pg[2 * npg++ + 1] = b;
				}
			}
	}
	e->nx = nx;
	e->nh = nh;
	e->npu = npu;
	e->npg = npg;
	e->nv = nx + nh + 2 * npu + 2 * npg;
}

/* The blocks' index range of index i (scaled indices only). */
static void block_range(const engine *e, int i, int *lo, int *hi)
{
	const pni_mu_layout *L = e->P->L;
	int k = L->block_of[i];
	*lo = L->start[k];
	*hi = L->start[k + 1];
}

/* E = S U (U unit upper triangular from the pair variables), its inverse by back
 * substitution block by block, and H = S^-1 Gamma S^-1 (Gamma Hermitian: g on the
 * diagonal, the pair variables above it). */
static void form_scalings(engine *e, const double *v)
{
	int n = e->P->n, off_u = e->nx + e->nh, off_g = off_u + 2 * e->npu;
	size_t nn = count(n, n);
	memset(e->E, 0, sizeof *e->E * nn);
	memset(e->Einv, 0, sizeof *e->Einv * nn);
	memset(e->H, 0, sizeof *e->H * nn);
	for (int i = 0; i < n; i++) {
		e->E[i * ((size_t)n + 1)] = e->sq[i];
		if (e->hvar[i] >= 0)
			e->H[i * ((size_t)n + 1)] = v[e->nx + e->hvar[i]] / (e->sq[i] * e->sq[i]);
	}
	for (int p = 0; p < e->npu; p++) {
		int a = e->pu[2 * p], b = e->pu[2 * p + 1];
		e->E[a + (size_t)n * b] = e->sq[a] * (v[off_u + 2 * p] + I * v[off_u + 2 * p + 1]);
	}
	for (int p = 0; p < e->npg; p++) {
		int a = e->pg[2 * p], b = e->pg[2 * p + 1];
		double complex g = (v[off_g + 2 * p] + I * v[off_g + 2 * p + 1]) / (e->sq[a] * e->sq[b]);
		e->H[a + (size_t)n * b] = g;
		e->H[b + (size_t)n * a] = conj(g);
	}
	for (int j = 0; j < n; j++) {        /* column j of E^-1: E upper triangular per block */
		int lo, hi;
		block_range(e, j, &lo, &hi);
		e->Einv[j + (size_t)n * j] = 1.0 / e->E[j + (size_t)n * j];
		for (int i = j - 1; i >= lo; i--) {
			double complex a = 0;
			for (int c = i + 1; c <= j; c++)
				a += e->E[i + (size_t)n * c] * e->Einv[c + (size_t)n * j];
			e->Einv[i + (size_t)n * j] = -a / e->E[i + (size_t)n * i];
		}
	}
}

/* log d of x variable k at the search variable u: x0 + X tanh(u / X), within X of the start.
 * d far below the start makes G / d (the scaled G) large, and forming the LMI then loses
 * |G / D| eps to cancellation, which the check charges in its margin: X = 18 (d within a
 * factor 1e-8 .. 1e8 of the start) balances that against a bound approached as d -> 0. */
#define X_RANGE 18.0
static double log_d(const engine *e, int k, double u)
{
	return e->x0[k] + X_RANGE * tanh(u / X_RANGE);
}

/* Mt = E M E^-1 and Phi at the variables v (x, g, then the pairs). */
static void form_phi(engine *e, const double *v)
{
	const pni_mu_problem *P = e->P;
	int n = P->n, nz = P->nz, nw = P->nw;
	int nmax = nz > nw ? nz : nw;
	for (int i = 0; i < nmax; i++)
		e->sq[i] = i < n ? exp(0.5 * log_d(e, e->xvar[i], v[e->xvar[i]])) : 1.0;
	form_scalings(e, v);
	for (int j = 0; j < nw; j++)          /* T = E M: rows of the scaled indices mixed */
		for (int i = 0; i < nz; i++) {
			double complex a = P->M[i + (size_t)nz * j];
			if (i < n) {
				int lo, hi;
				block_range(e, i, &lo, &hi);
				a = 0;
				for (int c = i; c < hi; c++)
					a += e->E[i + (size_t)n * c] * P->M[c + (size_t)nz * j];
			}
			e->T[i + (size_t)nz * j] = a;
		}
	for (int j = 0; j < nw; j++)          /* Mt = T E^-1 */
		for (int i = 0; i < nz; i++) {
			double complex a = e->T[i + (size_t)nz * j];
			if (j < n) {
				int lo, hi;
				block_range(e, j, &lo, &hi);
				a = 0;
				for (int c = lo; c <= j; c++)
					a += e->T[i + (size_t)nz * c] * e->Einv[c + (size_t)n * j];
			}
			e->Mt[i + (size_t)nz * j] = a;
		}
	/* Mt^H Mt by zherk (upper triangle), then j (H Mt - Mt^H H) and the lower triangle. */
	cblas_zherk(CblasColMajor, CblasUpper, CblasConjTrans, nw, nz, 1.0, e->Mt, nz, 0.0,
	            e->Phi, nw);
	for (int j = 0; j < nw; j++)
		for (int i = 0; i <= j; i++) {
			double complex a = e->Phi[i + (size_t)nw * j];
			int lo, hi;
			if (i < n && e->hvar[i] >= 0) {
				block_range(e, i, &lo, &hi);
				for (int c = lo; c < hi; c++)
					a += I * e->H[i + (size_t)n * c] * e->Mt[c + (size_t)nz * j];
			}
			if (j < n && e->hvar[j] >= 0) {
				block_range(e, j, &lo, &hi);
				for (int c = lo; c < hi; c++)
					a -= I * conj(e->Mt[c + (size_t)nz * i]) * e->H[c + (size_t)n * j];
			}
			e->Phi[i + (size_t)nw * j] = a;
			e->Phi[j + (size_t)nw * i] = conj(a);
		}
}

/* w = H z over the scaled indices (0 beyond). */
static void apply_h(const engine *e, const double complex *z, double complex *w)
{
	int n = e->P->n;
	for (int i = 0; i < e->P->nz; i++) {
		double complex a = 0;
		if (i < n && e->hvar[i] >= 0) {
			int lo, hi;
			block_range(e, i, &lo, &hi);
			for (int c = lo; c < hi; c++)
				a += e->H[i + (size_t)n * c] * z[c];
		}
		w[i] = a;
	}
}

/* Row b of E^-1 times z. */
static double complex einv_row(const engine *e, int b, const double complex *z)
{
	int n = e->P->n, lo, hi;
	block_range(e, b, &lo, &hi);
	double complex a = 0;
	for (int c = b; c < hi; c++)
		a += e->Einv[b + (size_t)n * c] * z[c];
	return a;
}

/* Adds weight * dlambda/dv for the direction y (nw entries) to grad; u = Mt y,
 * s = Mt^H u, q = Mt^H H y (docs/ROBUST.md for the formulas). */
static void add_gradient(engine *e, const double complex *y, double weight, double *grad)
{
	const pni_mu_problem *P = e->P;
	int n = P->n, nz = P->nz, nw = P->nw, off_u = e->nx + e->nh, off_g = off_u + 2 * e->npu;
	const double complex *Mt = e->Mt;
	for (int i = 0; i < nz; i++) {
		double complex a = 0;
		for (int k = 0; k < nw; k++)
			a += Mt[i + (size_t)nz * k] * y[k];
		e->u[i] = a;
	}
	apply_h(e, y, e->Hy);
	apply_h(e, e->u, e->Hu);
	for (int k = 0; k < nw; k++) {
		double complex a = 0, b = 0;
		const double complex *col = Mt + (size_t)nz * k;
		for (int i = 0; i < nz; i++)
			a += conj(col[i]) * e->u[i];
		for (int i = 0; i < n; i++)
			b += conj(col[i]) * e->Hy[i];
		e->s[k] = a;
		e->q[k] = b;
	}
	for (int i = 0; i < n; i++) {
		double complex ui = e->u[i], yi = y[i];
		/* x: E's row i and column i scale (Mt), and H = S^-1 Gamma S^-1 with them */
		double gx = creal(conj(ui) * ui) - creal(conj(e->s[i]) * yi) -
		            cimag(conj(e->Hy[i]) * ui - conj(e->q[i]) * yi) +
		            cimag(conj(yi) * e->Hu[i] + conj(e->Hy[i]) * ui);
		grad[e->xvar[i]] += weight * gx;
		if (e->hvar[i] >= 0)
			grad[e->nx + e->hvar[i]] += weight * (-2.0 * cimag(conj(yi) * ui)) /
			                            (e->sq[i] * e->sq[i]);
	}
	for (int p = 0; p < e->npu; p++) {  /* E_ab = S_a U_ab: K = dE E^-1 = c S_a e_a (row b) */
		int a = e->pu[2 * p], b = e->pu[2 * p + 1];
		double complex ru = einv_row(e, b, e->u), ry = einv_row(e, b, y);
		double complex A = e->sq[a] * (conj(e->u[a]) * ru - conj(e->s[a]) * ry);
		double complex B = e->sq[a] * (conj(e->Hy[a]) * ru - conj(e->q[a]) * ry);
		grad[off_u + 2 * p] += weight * (2.0 * creal(A) - 2.0 * cimag(B));
		grad[off_u + 2 * p + 1] += weight * (-2.0 * cimag(A) - 2.0 * creal(B));
	}
	for (int p = 0; p < e->npg; p++) {  /* Gamma_ab = c, Gamma_ba = conj(c) */
		int a = e->pg[2 * p], b = e->pg[2 * p + 1];
		double sab = e->sq[a] * e->sq[b];
		double complex z1 = conj(y[a]) * e->u[b], z2 = conj(y[b]) * e->u[a];
		grad[off_g + 2 * p] += weight * (-2.0 * cimag(z1 + z2) / sab);
		grad[off_g + 2 * p + 1] += weight * (-2.0 * cimag(I * z1 - I * z2) / sab);
	}
}

/* Softmax weights of the eigenvalues w[0..k-1] (ascending) at sharpness t, into weight;
 * returns the smoothed maximum lambda_max + log(sum exp(t (lambda - lambda_max))) / t. */
static double soft_max(int k, const double *w, double t, double *weight)
{
	double top = w[k - 1], sum = 0;
	for (int i = 0; i < k; i++)
		sum += (weight[i] = exp(t * (w[i] - top)));
	for (int i = 0; i < k; i++)
		weight[i] /= sum;
	return top + log(sum) / t;
}

/* The Schur complement S = Phi22 + Phi21 C^-1 Phi12 into e->S, X = C^-1 Phi12 kept for the
 * gradient, C = (1 - PNI_MU_STABILITY_MARGIN) I - Phi11. 1 when C is not positive definite.
 * The margin keeps the certificate strict in the directions of M11 that the performance
 * channel does not see: S is blind to them, and the search would otherwise let C become
 * singular there, where the check's rounding margin then fails it. */
static int schur_complement(engine *e)
{
	int n = e->P->n, nw = e->P->nw, nin = nw - n;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			e->C[i + (size_t)n * j] = (i == j) * (1.0 - PNI_MU_STABILITY_MARGIN) -
			                          e->Phi[i + (size_t)nw * j];
	for (int j = 0; j < nin; j++)
		for (int i = 0; i < n; i++)
			e->X[i + (size_t)n * j] = e->Phi[i + (size_t)nw * (n + j)];
	if (n > 0 && (LAPACKE_zpotrf_work(LAPACK_COL_MAJOR, 'U', n, e->C, n) != 0 ||
	              LAPACKE_zpotrs_work(LAPACK_COL_MAJOR, 'U', n, nin, e->C, n, e->X, n) != 0))
		return 1;
	for (int j = 0; j < nin; j++)
		for (int i = 0; i < nin; i++) {
			double complex a = e->Phi[(n + i) + (size_t)nw * (n + j)];
			for (int k = 0; k < n; k++)
				a += conj(e->Phi[k + (size_t)nw * (n + i)]) * e->X[k + (size_t)n * j];
			e->S[i + (size_t)nin * j] = a;
		}
	return 0;
}

/* The objective at v: smoothed value returned, exact lambda_max in *exact, gradient into
 * grad (nv; may be NULL). INFINITY where the schur objective is infeasible. */
static double evaluate(engine *e, const double *v, double t, double *grad, double *exact)
{
	const pni_mu_problem *P = e->P;
	int n = P->n, nw = P->nw, k = e->nvec;
	*exact = INFINITY;
	form_phi(e, v);
	if (P->schur) {
		if (schur_complement(e))
			return INFINITY;
	} else
		memcpy(e->S, e->Phi, sizeof *e->S * count(nw, nw));
	for (int j = 0; j < k; j++)          /* rounding leaves S a hair off Hermitian */
		e->S[j + (size_t)k * j] = creal(e->S[j + (size_t)k * j]);
	if (pni_mu_eigh(&e->eig, k, e->S, e->w, grad != NULL))
		return INFINITY;
	*exact = e->w[k - 1];
	double f = soft_max(k, e->w, t, e->weight);
	if (!grad)
		return f;
	memset(grad, 0, sizeof *grad * (size_t)e->nv);
	for (int c = 0; c < k; c++) {
		if (e->weight[c] < 1e-12)
			continue;
		const double complex *vec = e->S + (size_t)k * c;
		if (P->schur) {
			for (int i = 0; i < n; i++) {
				double complex a = 0;
				for (int j = 0; j < k; j++)
					a += e->X[i + (size_t)n * j] * vec[j];
				e->y[i] = a;
			}
			for (int j = 0; j < k; j++)
				e->y[n + j] = vec[j];
			add_gradient(e, e->y, e->weight[c], grad);
		} else
			add_gradient(e, vec, e->weight[c], grad);
	}
	for (int j = 0; j < e->nx; j++) {    /* d/du = d/dx (1 - tanh^2) */
		double th = tanh(v[j] / X_RANGE);
		grad[j] *= 1.0 - th * th;
	}
	return f;
}

/* ---- BFGS --------------------------------------------------------------------------- */

typedef struct {
	double *v, *g, *vt, *gt, *p, *Hinv, *best;
	double best_exact;
} bfgs;

static void bfgs_carve(pni_mu_pool *pool, int nv, bfgs *b)
{
	b->v = pool_take(pool, (size_t)nv);
	b->g = pool_take(pool, (size_t)nv);
	b->vt = pool_take(pool, (size_t)nv);
	b->gt = pool_take(pool, (size_t)nv);
	b->p = pool_take(pool, (size_t)nv);
	b->best = pool_take(pool, (size_t)nv);
	b->Hinv = pool_take(pool, count(nv, nv));
}

static void identity(int nv, double *A, double scale)
{
	for (int j = 0; j < nv; j++)
		for (int i = 0; i < nv; i++)
			A[i + (size_t)nv * j] = i == j ? scale : 0.0;
}

static double dot(int nv, const double *a, const double *b)
{
	double s = 0;
	for (int i = 0; i < nv; i++)
		s += a[i] * b[i];
	return s;
}

/* Hinv <- (I - r s y^T) Hinv (I - r y s^T) + r s s^T, r = 1 / y^T s; s = vt - v, y = gt - g
 * (p is scratch). */
static void bfgs_update(int nv, bfgs *b)
{
	double *s = b->vt, *y = b->gt;
	for (int i = 0; i < nv; i++) {
		s[i] -= b->v[i];
		y[i] -= b->g[i];
	}
	double sy = dot(nv, s, y);
	if (!(sy > 1e-14 * sqrt(dot(nv, s, s) * dot(nv, y, y))))
		return;
	double *Hy = b->p;
	for (int i = 0; i < nv; i++) {
		double a = 0;
		for (int j = 0; j < nv; j++)
			a += b->Hinv[i + (size_t)nv * j] * y[j];
		Hy[i] = a;
	}
	double yHy = dot(nv, y, Hy), r = 1.0 / sy;
	for (int j = 0; j < nv; j++)
		for (int i = 0; i < nv; i++)
			b->Hinv[i + (size_t)nv * j] += r * ((1.0 + r * yHy) * s[i] * s[j] -
			                                    Hy[i] * s[j] - s[i] * Hy[j]);
}

static void keep_best(bfgs *b, int nv, const double *v, double exact)
{
	if (exact < b->best_exact) {
		b->best_exact = exact;
		memcpy(b->best, v, sizeof *v * (size_t)nv);
	}
}

/* One smoothing stage from b->v: at most iters steps. Returns the steps taken. */
static int bfgs_stage(engine *e, bfgs *b, double t, int iters)
{
	int nv = e->nv, steps = 0, quiet = 0;
	double exact, f = evaluate(e, b->v, t, b->g, &exact);
	if (!isfinite(f))
		return 0;
	keep_best(b, nv, b->v, exact);
	identity(nv, b->Hinv, 1.0 / (1.0 + sqrt(dot(nv, b->g, b->g))));
	while (steps < iters && quiet < 3 && !(b->best_exact < e->P->stop_below)) {
		steps++;
		for (int i = 0; i < nv; i++) {
			double a = 0;
			for (int j = 0; j < nv; j++)
				a -= b->Hinv[i + (size_t)nv * j] * b->g[j];
			b->p[i] = a;
		}
		double slope = dot(nv, b->g, b->p);
		if (!(slope < 0)) {
			identity(nv, b->Hinv, 1.0 / (1.0 + sqrt(dot(nv, b->g, b->g))));
			continue;
		}
		double alpha = 1.0, ft = INFINITY;
		for (int tries = 0; tries < 40; tries++, alpha *= 0.5) {
			for (int i = 0; i < nv; i++)
				b->vt[i] = b->v[i] + alpha * b->p[i];
			ft = evaluate(e, b->vt, t, b->gt, &exact);
			if (ft <= f + 1e-4 * alpha * slope)
				break;
		}
		if (!(ft <= f + 1e-4 * alpha * slope))
			break;
		keep_best(b, nv, b->vt, exact);
		quiet = (f - ft <= 1e-9 * fabs(f)) ? quiet + 1 : 0;
		f = ft;
		bfgs_update(nv, b);             /* turns vt, gt into the steps s, y */
		for (int i = 0; i < nv; i++) {
			b->v[i] += b->vt[i];
			b->g[i] += b->gt[i];
		}
	}
	return steps;
}

/* ---- entry points ---------------------------------------------------------------------- */

size_t pni_mu_descent_need(const pni_mu_problem *P)
{
	pni_mu_pool pool = {NULL, 0};
	engine e;
	bfgs b;
	engine_carve(&pool, P, &e);
	bfgs_carve(&pool, 2 * P->n + 4 * (int)pairs_bound(P->n), &b);
	return pool.used;
}

void pni_mu_descent_start(const pni_mu_problem *P, double *d)
{
	/* Osborne: each scaled index (a full block as one) balances the 2-norms of its row and
	 * column of Mt outside the diagonal, a few sweeps (a start, not an optimum). */
	const pni_mu_layout *L = P->L;
	int nz = P->nz, nw = P->nw;
	for (int i = 0; i < P->n; i++)
		d[i] = 1.0;
	for (int sweep = 0; sweep < 8; sweep++)
		for (int k = 0; k < L->m; k++) {
			int full = L->type[k] == PN_MU_FULL;
			for (int i = L->start[k]; i < L->start[k + 1]; i = full ? L->start[k + 1] : i + 1) {
				int lo = full ? L->start[k] : i, hi = full ? L->start[k + 1] : i + 1;
				double row = 0, col = 0;
				for (int a = lo; a < hi; a++) {
					for (int j = 0; j < nw; j++)
						if (j < lo || j >= hi) {
							double dj = j < P->n ? d[j] : 1.0;
							double r = cabs(P->M[a + (size_t)nz * j]);
							row += r * r * d[a] / dj;
						}
					for (int j = 0; j < nz; j++)
						if (j < lo || j >= hi) {
							double dj = j < P->n ? d[j] : 1.0;
							double c = cabs(P->M[j + (size_t)nz * a]);
							col += c * c * dj / d[a];
						}
				}
				if (row > 0 && col > 0) {
					double f = sqrt(col / row);
					f = f > 1e4 ? 1e4 : f < 1e-4 ? 1e-4 : f;
					for (int a = lo; a < hi; a++)
						d[a] *= f;
				}
			}
		}
}

/* The variables of block k from the previous scalings P->D0, P->G0: D_k = E^H E by
 * Cholesky, S = diag(E), U = S^-1 E, Gamma = U^-H G_k U^-1. A block whose D_k does not
 * factor keeps the diagonal start. */
static void start_block(engine *e, int k, double *v)
{
	const pni_mu_problem *P = e->P;
	const pni_mu_layout *L = P->L;
	int lo = L->start[k], r = L->start[k + 1] - lo, ld = P->ld0;
	if (L->type[k] == PN_MU_FULL || r > PAIRS_MAX)
		return;
	double complex Ek[PAIRS_MAX * PAIRS_MAX] = {0}, Ui[PAIRS_MAX * PAIRS_MAX] = {0};
	double complex W[PAIRS_MAX * PAIRS_MAX], Gam[PAIRS_MAX * PAIRS_MAX];
	for (int j = 0; j < r; j++) {        /* Cholesky, upper: D_k = E^H E */
		for (int i = 0; i <= j; i++) {
			double complex a = P->D0[(lo + i) + (size_t)ld * (lo + j)];
			for (int c = 0; c < i; c++)
				a -= conj(Ek[c + r * i]) * Ek[c + r * j];
			if (i < j)
				Ek[i + r * j] = a / Ek[i + r * i];
			else if (creal(a) > 0 && isfinite(creal(a)))
				Ek[j + r * j] = sqrt(creal(a));
			else
				return;
		}
	}
	for (int j = 0; j < r; j++) {        /* U^-1, U = S^-1 E unit upper triangular */
		Ui[j + r * j] = 1.0;
		for (int i = j - 1; i >= 0; i--) {
			double complex a = 0;
			for (int c = i + 1; c <= j; c++)
				a += Ek[i + r * c] / Ek[i + r * i] * Ui[c + r * j];
			Ui[i + r * j] = -a;
		}
	}
	for (int j = 0; j < r; j++)          /* W = G_k U^-1, Gamma = U^-H W */
		for (int i = 0; i < r; i++) {
			double complex a = 0;
			for (int c = 0; c < r; c++)
				a += P->G0[(lo + i) + (size_t)ld * (lo + c)] * Ui[c + r * j];
			W[i + r * j] = a;
		}
	for (int j = 0; j < r; j++)
		for (int i = 0; i < r; i++) {
			double complex a = 0;
			for (int c = 0; c < r; c++)
				a += conj(Ui[c + r * i]) * W[c + r * j];
			Gam[i + r * j] = a;
		}
	int off_u = e->nx + e->nh, off_g = off_u + 2 * e->npu;
	for (int i = 0; i < r; i++) {
		e->x0[e->xvar[lo + i]] = log(creal(Ek[i + r * i]) * creal(Ek[i + r * i]));
		v[e->xvar[lo + i]] = 0.0;
		if (e->hvar[lo + i] >= 0)
			v[e->nx + e->hvar[lo + i]] = creal(Gam[i + r * i]);
	}
	for (int p = 0; p < e->npu; p++) {
		int a = e->pu[2 * p] - lo, b = e->pu[2 * p + 1] - lo;
		if (a < 0 || b >= r)
			continue;
		double complex uab = Ek[a + r * b] / Ek[a + r * a];
		v[off_u + 2 * p] = creal(uab);
		v[off_u + 2 * p + 1] = cimag(uab);
	}
	for (int p = 0; p < e->npg; p++) {
		int a = e->pg[2 * p] - lo, b = e->pg[2 * p + 1] - lo;
		if (a < 0 || b >= r)
			continue;
		v[off_g + 2 * p] = creal(Gam[a + r * b]);
		v[off_g + 2 * p + 1] = cimag(Gam[a + r * b]);
	}
}

/* D = E^H E and G = E^H H E at the variables v (n x n each, exactly Hermitian). */
static void scalings_out(engine *e, const double *v, double complex *D, double complex *G)
{
	int n = e->P->n;
	for (int i = 0; i < n; i++)
		e->sq[i] = exp(0.5 * log_d(e, e->xvar[i], v[e->xvar[i]]));
	form_scalings(e, v);
	memset(D, 0, sizeof *D * count(n, n));
	memset(G, 0, sizeof *G * count(n, n));
	for (int j = 0; j < n; j++) {
		int lo, hi;
		block_range(e, j, &lo, &hi);
		for (int i = lo; i <= j; i++) {
			double complex dij = 0, gij = 0;
			for (int c = lo; c < hi; c++) {
				double complex he = 0;       /* (H E)_cj */
				for (int l = lo; l < hi; l++)
					he += e->H[c + (size_t)n * l] * e->E[l + (size_t)n * j];
				dij += conj(e->E[c + (size_t)n * i]) * e->E[c + (size_t)n * j];
				gij += conj(e->E[c + (size_t)n * i]) * he;
			}
			if (i == j) {
				dij = creal(dij);
				gij = creal(gij);
			}
			D[i + (size_t)n * j] = dij;
			D[j + (size_t)n * i] = conj(dij);
			G[i + (size_t)n * j] = e->hvar[i] >= 0 ? gij : 0;
			G[j + (size_t)n * i] = e->hvar[i] >= 0 ? conj(gij) : 0;
		}
	}
}

int pni_mu_descent(pni_mu_pool *pool, const pni_mu_problem *P, double *d, double *h,
                   double complex *D, double complex *G, double *value)
{
	size_t mark = pool->used;
	engine e;
	bfgs b;
	engine_carve(pool, P, &e);
	engine_variables(&e);
	bfgs_carve(pool, e.nv, &b);
	memset(b.v, 0, sizeof *b.v * (size_t)e.nv);
	for (int i = 0; i < P->n; i++) {
		e.x0[e.xvar[i]] = log(d[i]);
		if (e.hvar[i] >= 0)
			b.v[e.nx + e.hvar[i]] = d[i] * h[i];
	}
	if (P->D0 && P->G0)
		for (int k = 0; k < P->L->m; k++)
			start_block(&e, k, b.v);
	b.best_exact = INFINITY;
	memcpy(b.best, b.v, sizeof *b.v * (size_t)e.nv);
	double exact, f = evaluate(&e, b.v, 1.0, NULL, &exact);
	keep_best(&b, e.nv, b.v, exact);
	if (isfinite(f) && e.nv > 0) {
		int budget = P->max_iter > 0 ? P->max_iter : P->warm ? 40 : 300;
		double scale = exact > 0 ? exact : 1.0;
		/* Sharpness relative to the value: 30 spreads the weight over eigenvalues within
		 * some 10 % of the top, 3e5 within 1e-5. */
		static const double sharp[] = {30.0, 3e2, 3e3, 3e4, 3e5};
		/* From a warm start (the previous frequency's optimum) the coarse stages would
		 * only blur what is already found. */
		for (int st = P->warm ? 3 : 0; st < 5 && budget > 0 && !(b.best_exact < P->stop_below);
		     st++) {
			memcpy(b.v, b.best, sizeof *b.v * (size_t)e.nv);
			budget -= bfgs_stage(&e, &b, sharp[st] / scale, budget / (5 - st) + 1);
		}
	}
	for (int i = 0; i < P->n; i++) {
		d[i] = exp(log_d(&e, e.xvar[i], b.best[e.xvar[i]]));
		h[i] = e.hvar[i] >= 0 ? b.best[e.nx + e.hvar[i]] / d[i] : 0.0;
	}
	if (D && G)
		scalings_out(&e, b.best, D, G);
	*value = b.best_exact;
	pool->used = mark;
	return PN_OK;
}
