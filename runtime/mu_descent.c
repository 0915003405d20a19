/* mu_descent.c — the D-G scaling search behind pn_mu_upper and pn_worst_gain_upper.
 *
 * Scalings D = diag(d), G = diag(g) (g only on real-block indices; one d per full block),
 * in the variables x = log d and g; h = g / d below. (x, g) rather than (x, h): the
 * optimum of a parameter inside its box is often at d -> 0 with g finite, a straight
 * line in x at fixed g, and an exponential curve in (x, h). With E = diag(sqrt d) on the scaled indices (1 on the
 * rest) and Mt = E M E^-1 (rows by sqrt d_i, columns by 1/sqrt d_j),
 *     Phi = Mt^H Mt + j (H Mt - Mt^H H),     H = diag(h),
 * is the congruence E^-1 (M^H D M + j(G M - M^H G)) E^-1. Two objectives:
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

typedef struct {
	const pni_mu_problem *P;
	int nx, nh, nv, nvec;          /* variables; order of the eigenproblem */
	int *xvar, *hvar;              /* per scaled index: its x variable, its h variable or -1 */
	double *sq, *hd;               /* per index of Mt's rows / columns: sqrt d, h */
	double complex *Mt, *Phi, *C, *X, *S, *u, *s, *q, *y;
	double *w, *weight;
	double *x0;                    /* per x variable: the start, centre of its range */
	pni_mu_eig eig;
} engine;

static void engine_carve(pni_mu_pool *pool, const pni_mu_problem *P, engine *e)
{
	int n = P->n, nz = P->nz, nw = P->nw, nin = nw - n;
	e->P = P;
	e->nvec = P->schur ? nin : nw;
	e->xvar = pool_itake(pool, (size_t)n);
	e->hvar = pool_itake(pool, (size_t)n);
	e->sq = pool_take(pool, (size_t)(nz > nw ? nz : nw));
	e->hd = pool_take(pool, (size_t)n);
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

/* One x variable per index of a scalar block and per full block; one h per real index. */
static void engine_variables(engine *e)
{
	const pni_mu_layout *L = e->P->L;
	int nx = 0, nh = 0;
	for (int k = 0; k < L->m; k++)
		for (int i = L->start[k]; i < L->start[k + 1]; i++) {
			int first = i == L->start[k];
			e->xvar[i] = (L->type[k] == PN_MU_FULL && !first) ? nx - 1 : nx++;
			e->hvar[i] = L->type[k] == PN_MU_REAL ? nh++ : -1;
		}
	e->nx = nx;
	e->nh = nh;
	e->nv = nx + nh;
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

/* Mt and Phi at the variables v (u then g). */
static void form_phi(engine *e, const double *v)
{
	const pni_mu_problem *P = e->P;
	int n = P->n, nz = P->nz, nw = P->nw;
	int nmax = nz > nw ? nz : nw;
	for (int i = 0; i < nmax; i++)
		e->sq[i] = i < n ? exp(0.5 * log_d(e, e->xvar[i], v[e->xvar[i]])) : 1.0;
	for (int i = 0; i < n; i++)          /* h = g / d */
		e->hd[i] = e->hvar[i] >= 0 ? v[e->nx + e->hvar[i]] / (e->sq[i] * e->sq[i]) : 0.0;
	for (int j = 0; j < nw; j++)
		for (int i = 0; i < nz; i++)
			e->Mt[i + (size_t)nz * j] = P->M[i + (size_t)nz * j] * (e->sq[i] / e->sq[j]);
	/* Mt^H Mt by zherk (upper triangle), then the G term and the lower triangle. */
	cblas_zherk(CblasColMajor, CblasUpper, CblasConjTrans, nw, nz, 1.0, e->Mt, nz, 0.0,
	            e->Phi, nw);
	for (int j = 0; j < nw; j++)
		for (int i = 0; i <= j; i++) {
			double complex a = e->Phi[i + (size_t)nw * j];
			if (i < n)
				a += I * e->hd[i] * e->Mt[i + (size_t)nz * j];
			if (j < n)
				a -= I * conj(e->Mt[j + (size_t)nz * i]) * e->hd[j];
			e->Phi[i + (size_t)nw * j] = a;
			e->Phi[j + (size_t)nw * i] = conj(a);
		}
}

/* Adds weight * dlambda/dv for the direction y (nw entries) to grad. */
static void add_gradient(engine *e, const double complex *y, double weight, double *grad)
{
	const pni_mu_problem *P = e->P;
	int n = P->n, nz = P->nz, nw = P->nw;
	const double complex *Mt = e->Mt;
	for (int i = 0; i < nz; i++) {
		double complex a = 0;
		for (int k = 0; k < nw; k++)
			a += Mt[i + (size_t)nz * k] * y[k];
		e->u[i] = a;
	}
	for (int k = 0; k < nw; k++) {
		double complex a = 0, b = 0;
		const double complex *col = Mt + (size_t)nz * k;
		for (int i = 0; i < nz; i++)
			a += conj(col[i]) * e->u[i];
		for (int i = 0; i < n; i++)
			b += conj(col[i]) * e->hd[i] * y[i];
		e->s[k] = a;
		e->q[k] = b;
	}
	for (int i = 0; i < n; i++) {
		double complex ui = e->u[i], yi = y[i];
		double gx = creal(conj(ui) * ui) - creal(conj(e->s[i]) * yi) -
		            cimag(e->hd[i] * conj(yi) * ui - conj(e->q[i]) * yi);
		double gh = -2.0 * cimag(conj(yi) * ui);   /* d/dh at fixed x */
		/* The variables are x and g = d h: d/dx at fixed g = d/dx - h d/dh, d/dg = d/dh / d. */
		grad[e->xvar[i]] += weight * (gx - e->hd[i] * gh);
		if (e->hvar[i] >= 0)
			grad[e->nx + e->hvar[i]] += weight * gh / (e->sq[i] * e->sq[i]);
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
	bfgs_carve(&pool, 2 * P->n, &b);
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

int pni_mu_descent(pni_mu_pool *pool, const pni_mu_problem *P, double *d, double *h,
                   double *value)
{
	size_t mark = pool->used;
	engine e;
	bfgs b;
	engine_carve(pool, P, &e);
	engine_variables(&e);
	bfgs_carve(pool, e.nv, &b);
	for (int i = 0; i < P->n; i++) {
		e.x0[e.xvar[i]] = log(d[i]);
		b.v[e.xvar[i]] = 0.0;
		if (e.hvar[i] >= 0)
			b.v[e.nx + e.hvar[i]] = d[i] * h[i];
	}
	b.best_exact = INFINITY;
	memcpy(b.best, b.v, sizeof *b.v * (size_t)e.nv);
	double exact, f = evaluate(&e, b.v, 1.0, NULL, &exact);
	keep_best(&b, e.nv, b.v, exact);
	if (isfinite(f) && e.nv > 0) {
		int budget = P->max_iter > 0 ? P->max_iter : P->warm ? 100 : 300;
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
	*value = b.best_exact;
	pool->used = mark;
	return PN_OK;
}
