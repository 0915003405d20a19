/* mu_lower.c — pn_mu_lower: a structured Delta at which I - M Delta is singular, of the
 * smallest norm found, so 1 / ||Delta|| is an attained lower bound of mu(M).
 *
 * mu(M) = max over Q in the unit ball of the structure of the real spectral radius of QM
 * (Young & Doyle): a real eigenvalue lambda of QM gives Delta = Q / lambda with
 * det(I - M Delta) = 0. Two stages from each start:
 *   A. the power-type fixed point: with lambda the eigenvalue of QM of largest modulus, x and
 *      y its right and left vectors, p = M x and kappa = conj(lambda) / (y^H x), each block of
 *      Q is replaced by the maximiser over its unit ball of Re(kappa y_k^H Q_k p_k), the
 *      first-order gain of |lambda|^2 (a sign on real blocks, a phase on complex scalars, a
 *      rank-one y_k p_k^H on full blocks); without real blocks the phase of lambda is
 *      then turned away by the complex blocks, so every eigenvalue counts;
 *   B. with real blocks, lambda must itself be real: sequential linear programming on the
 *      real deltas and the complex phases, each step maximising |Re lambda| to first order
 *      subject to Im lambda = 0 to first order, in a trust region inside the box (exact in
 *      one step where det(I - M Delta) is linear in the deltas: M of rank one), then
 *      Newton steps on Im lambda = 0 alone.
 * Whatever the stages find is then checked by a singular value of I - M Delta. */
#include "mu.h"
#include "storage.h"

#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

typedef struct {
	const pni_mu_layout *L;
	const double complex *M;
	int n, has_real, has_complex;
	double complex *Q;             /* the block-diagonal Q (n x n) */
	double complex *A, *VL, *VR, *w, *p, *work, *best_Q;
	double *rwork, *theta, *phi, *grad_re, *grad_im, *saved_theta, *saved_phi;
	double *saved_step;
	double best;                   /* the best lower bound so far (|lambda| / ||Q||) */
	uint64_t rng;
} lower_search;

static void carve(pni_mu_pool *pool, const pni_mu_layout *L, lower_search *s)
{
	int n = L->n, m = L->m;
	size_t nn = count(n, n);
	s->Q = pool_ctake(pool, nn);
	s->A = pool_ctake(pool, nn);
	s->VL = pool_ctake(pool, nn);
	s->VR = pool_ctake(pool, nn);
	s->best_Q = pool_ctake(pool, nn);
	s->w = pool_ctake(pool, (size_t)n);
	s->p = pool_ctake(pool, (size_t)n);
	s->work = pool_ctake(pool, 4 * (size_t)n + 64);
	s->rwork = pool_take(pool, 5 * (size_t)n);
	s->theta = pool_take(pool, (size_t)m);
	s->phi = pool_take(pool, (size_t)m);
	s->grad_re = pool_take(pool, (size_t)m);
	s->grad_im = pool_take(pool, (size_t)m);
	s->saved_theta = pool_take(pool, (size_t)m);
	s->saved_phi = pool_take(pool, (size_t)m);
	s->saved_step = pool_take(pool, (size_t)m);
}

size_t pni_mu_lower_need(const pni_mu_layout *L)
{
	pni_mu_pool pool = {NULL, 0};
	lower_search s;
	carve(&pool, L, &s);
	return pool.used + 4 * count(L->n, L->n) + 4 * (size_t)L->n;   /* + verify's */
}

static double uniform(uint64_t *state)           /* splitmix64, in [-1, 1) */
{
	uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-52 - 1.0;
}

/* Q's scalar blocks from theta (real) and phi (complex phases); full blocks kept. */
static void set_scalars(lower_search *s)
{
	const pni_mu_layout *L = s->L;
	int n = s->n;
	for (int k = 0; k < L->m; k++) {
		if (L->type[k] == PN_MU_FULL)
			continue;
		double complex q = L->type[k] == PN_MU_REAL ? s->theta[k] : cexp(I * s->phi[k]);
		for (int i = L->start[k]; i < L->start[k + 1]; i++)
			s->Q[i * ((size_t)n + 1)] = q;
	}
}

/* ||Q||_2 for the structure: max |theta_k| over real blocks, 1 for any other block. */
static double q_norm(const lower_search *s)
{
	double a = 0.0;
	for (int k = 0; k < s->L->m; k++)
		a = fmax(a, s->L->type[k] == PN_MU_REAL ? fabs(s->theta[k]) : 1.0);
	return a;
}

/* Eigenvalues and both eigenvector sets of QM (zgeev). */
static int eigen(lower_search *s)
{
	int n = s->n;
	const pni_mu_layout *L = s->L;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			int k = L->block_of[i];
			double complex a = 0;
			if (L->type[k] == PN_MU_FULL)
				for (int l = L->start[k]; l < L->start[k + 1]; l++)
					a += s->Q[i + (size_t)n * l] * s->M[l + (size_t)n * j];
			else
				a = s->Q[i * ((size_t)n + 1)] * s->M[i + (size_t)n * j];
			s->A[i + (size_t)n * j] = a;
		}
	lapack_int info = LAPACKE_zgeev_work(LAPACK_COL_MAJOR, 'V', 'V', n, s->A, n, s->w, s->VL,
	                                     n, s->VR, n, s->work, 4 * n + 64, s->rwork);
	return info == 0 ? PN_OK : PN_ELAPACK;
}

/* A real eigenvalue (relative imaginary part <= 1e-10) with the largest modulus: a point
 * of singularity. Records |lambda| / ||Q|| and Q (signed so that lambda > 0). */
static void record(lower_search *s, double complex lambda, int rotate)
{
	double qn = q_norm(s), mag = cabs(lambda);
	if (!(qn > 0) || !(mag > 0))
		return;
	if (!rotate && fabs(cimag(lambda)) > 1e-10 * mag)
		return;
	if (mag / qn <= s->best)
		return;
	s->best = mag / qn;
	/* Q e^{-j arg lambda} (rotate: no real blocks) or sign(Re lambda) Q, over lambda. */
	double complex f = rotate ? conj(lambda) / (mag * mag) : (creal(lambda) > 0 ? 1.0 : -1.0) / mag;
	for (size_t k = 0; k < count(s->n, s->n); k++)
		s->best_Q[k] = s->Q[k] * f;
}

static void record_all(lower_search *s)
{
	for (int i = 0; i < s->n; i++)
		record(s, s->w[i], !s->has_real);
}

/* The eigenvalue index that stage A or B follows: largest modulus (A), or nearest to
 * target (B). */
static int pick(const lower_search *s, int nearest, double complex target)
{
	int best = 0;
	for (int i = 1; i < s->n; i++) {
		double a = nearest ? -cabs(s->w[i] - target) : cabs(s->w[i]);
		double b = nearest ? -cabs(s->w[best] - target) : cabs(s->w[best]);
		if (a > b)
			best = i;
	}
	return best;
}

/* p = M x for eigenvector c; returns y^H x. */
static double complex directions(lower_search *s, int c)
{
	int n = s->n;
	const double complex *x = s->VR + (size_t)n * c, *y = s->VL + (size_t)n * c;
	double complex yx = 0;
	for (int i = 0; i < n; i++) {
		double complex a = 0;
		for (int j = 0; j < n; j++)
			a += s->M[i + (size_t)n * j] * x[j];
		s->p[i] = a;
		yx += conj(y[i]) * x[i];
	}
	return yx;
}

/* Stage A: the fixed-point step on every block. */
static void power_step(lower_search *s, int c)
{
	const pni_mu_layout *L = s->L;
	int n = s->n;
	double complex yx = directions(s, c), kappa = conj(s->w[c]) / yx;
	const double complex *y = s->VL + (size_t)n * c;
	for (int k = 0; k < L->m; k++) {
		int lo = L->start[k], hi = L->start[k + 1];
		if (L->type[k] == PN_MU_FULL) {
			double ny = 0, np = 0;
			for (int i = lo; i < hi; i++) {
				ny += creal(conj(y[i]) * y[i]);
				np += creal(conj(s->p[i]) * s->p[i]);
			}
			double complex ph = cabs(kappa) > 0 ? conj(kappa) / cabs(kappa) : 1.0;
			double scale = (ny > 0 && np > 0) ? 1.0 / sqrt(ny * np) : 0.0;
			for (int j = lo; j < hi; j++)
				for (int i = lo; i < hi; i++)
					s->Q[i + (size_t)n * j] = scale > 0 ? ph * y[i] * conj(s->p[j]) * scale
					                                    : (i == j);
			continue;
		}
		double complex z = 0;
		for (int i = lo; i < hi; i++)
			z += conj(y[i]) * s->p[i];
		z *= kappa;
		if (L->type[k] == PN_MU_REAL)
			s->theta[k] = creal(z) >= 0 ? 1.0 : -1.0;
		else if (cabs(z) > 0)
			s->phi[k] = -carg(z);
	}
	set_scalars(s);
}

/* d lambda / d theta_k and d lambda / d phi_k at eigenvalue c, into grad_re, grad_im. */
static void gradient(lower_search *s, int c)
{
	const pni_mu_layout *L = s->L;
	int n = s->n;
	double complex yx = directions(s, c);
	const double complex *y = s->VL + (size_t)n * c;
	for (int k = 0; k < L->m; k++) {
		double complex z = 0;
		for (int i = L->start[k]; i < L->start[k + 1]; i++)
			z += conj(y[i]) * s->p[i];
		z /= yx;
		if (L->type[k] == PN_MU_COMPLEX)
			z *= I * cexp(I * s->phi[k]);
		if (L->type[k] == PN_MU_FULL)
			z = 0;
		s->grad_re[k] = creal(z);
		s->grad_im[k] = cimag(z);
	}
}

/* The range of parameter k's step in a trust region of half-width radius (the box for
 * real ones; full blocks do not move). */
static void step_range(const lower_search *s, int k, double radius, double *lo, double *hi)
{
	int t = s->L->type[k];
	*lo = t == PN_MU_FULL ? 0.0 : -radius;
	*hi = t == PN_MU_FULL ? 0.0 : radius;
	if (t == PN_MU_REAL) {
		*lo = fmax(*lo, -1.0 - s->theta[k]);
		*hi = fmin(*hi, 1.0 - s->theta[k]);
	}
}

/* The dual function of the step's linear programme at multiplier t:
 * -t Im(lambda) + sum_k max over [lo_k, hi_k] of (a_k - t b_k) step_k. */
static double dual(const lower_search *s, double im, double radius, double t)
{
	double h = -t * im;
	for (int k = 0; k < s->L->m; k++) {
		double lo, hi, r = s->grad_re[k] - t * s->grad_im[k];
		step_range(s, k, radius, &lo, &hi);
		h += r > 0 ? r * hi : r * lo;
	}
	return h;
}

/* Stage B: one step of sequential linear programming. With a = sigma Re(dlambda) and
 * b = Im(dlambda), maximise a.step subject to Im(lambda) + b.step = 0 and the trust region
 * (in the box): one equality over a box, solved through its dual, convex and piecewise
 * linear in the multiplier t, so minimal at a breakpoint t = a_k / b_k; the step is then at
 * a bound in every coordinate but the breakpoint's, which meets the equality. */
static void lp_step(lower_search *s, double complex lambda, double sigma, double radius)
{
	const pni_mu_layout *L = s->L;
	int m = L->m, pivot = -1;
	double im = cimag(lambda), best_t = 0.0, best_h = INFINITY;
	double *a = s->grad_re, *b = s->grad_im, *step = s->saved_step;
	for (int k = 0; k < m; k++)
		a[k] *= sigma;
	for (int k = 0; k < m; k++) {
		if (b[k] == 0.0 || L->type[k] == PN_MU_FULL)
			continue;
		double t = a[k] / b[k], h = dual(s, im, radius, t);
		if (h < best_h) {
			best_h = h;
			best_t = t;
			pivot = k;
		}
	}
	double residual = im;
	for (int k = 0; k < m; k++) {
		double lo, hi, r = a[k] - best_t * b[k];
		step_range(s, k, radius, &lo, &hi);
		step[k] = k == pivot ? 0.0 : r > 0 ? hi : r < 0 ? lo : 0.0;
		residual += b[k] * step[k];
	}
	if (pivot >= 0) {
		double lo, hi;
		step_range(s, pivot, radius, &lo, &hi);
		step[pivot] = fmin(hi, fmax(lo, -residual / b[pivot]));
	}
	for (int k = 0; k < m; k++) {
		if (L->type[k] == PN_MU_REAL)
			s->theta[k] = fmin(1.0, fmax(-1.0, s->theta[k] + step[k]));
		else if (L->type[k] == PN_MU_COMPLEX)
			s->phi[k] += step[k];
	}
	set_scalars(s);
}

/* Merit of an eigenvalue in stage B: its real part (signed) less its imaginary part. */
static double merit(double complex lambda, double sigma, double qn)
{
	return (sigma * creal(lambda) - 10.0 * fabs(cimag(lambda))) / qn;
}

/* Newton steps on Im lambda = 0 alone (the parameters inside the box, and the phases),
 * from eigenvalue c, to 1e-14 relative: what stage B ends near becomes a point of
 * singularity to be recorded. */
static int polish(lower_search *s, int c)
{
	const pni_mu_layout *L = s->L;
	for (int it = 0; it < 30; it++) {
		double complex lambda = s->w[c];
		if (fabs(cimag(lambda)) <= 1e-14 * cabs(lambda))
			break;
		gradient(s, c);
		double bb = 0;
		for (int k = 0; k < L->m; k++) {
			int stuck = L->type[k] == PN_MU_REAL && fabs(s->theta[k]) >= 1.0 &&
			            s->theta[k] * s->grad_im[k] * cimag(lambda) < 0;
			if (stuck || L->type[k] == PN_MU_FULL)
				s->grad_im[k] = 0.0;
			bb += s->grad_im[k] * s->grad_im[k];
		}
		if (!(bb > 0))
			break;
		for (int k = 0; k < L->m; k++) {
			double step = -cimag(lambda) / bb * s->grad_im[k];
			if (L->type[k] == PN_MU_REAL)
				s->theta[k] = fmin(1.0, fmax(-1.0, s->theta[k] + step));
			else if (L->type[k] == PN_MU_COMPLEX)
				s->phi[k] += step;
		}
		set_scalars(s);
		int status = eigen(s);
		if (status)
			return status;
		c = pick(s, 1, lambda);
		record_all(s);
	}
	return PN_OK;
}

static int stage_b(lower_search *s)
{
	int m = s->L->m, c = pick(s, 0, 0), status;
	double complex lambda = s->w[c];
	double sigma = creal(lambda) >= 0 ? 1.0 : -1.0, radius = 1.0;
	double f = merit(lambda, sigma, q_norm(s));
	for (int it = 0; it < 80 && radius > 1e-9; it++) {
		memcpy(s->saved_theta, s->theta, sizeof *s->theta * (size_t)m);
		memcpy(s->saved_phi, s->phi, sizeof *s->phi * (size_t)m);
		gradient(s, c);
		lp_step(s, lambda, sigma, radius);
		if ((status = eigen(s)))
			return status;
		int c2 = pick(s, 1, lambda);
		double f2 = merit(s->w[c2], sigma, q_norm(s));
		record_all(s);
		if (f2 >= f - 1e-12 * fabs(f)) {
			c = c2;
			lambda = s->w[c];
			f = f2;
			radius = fmin(2.0, radius * 1.5);
		} else {                             /* back to the previous point, smaller step */
			memcpy(s->theta, s->saved_theta, sizeof *s->theta * (size_t)m);
			memcpy(s->phi, s->saved_phi, sizeof *s->phi * (size_t)m);
			set_scalars(s);
			if ((status = eigen(s)))
				return status;
			c = pick(s, 1, lambda);
			radius *= 0.25;
		}
	}
	return polish(s, c);
}

/* One start: Q from theta, phi and the identity on full blocks, then stages A and B. */
static int from_start(lower_search *s)
{
	int n = s->n, status;
	memset(s->Q, 0, sizeof *s->Q * count(n, n));
	for (int i = 0; i < n; i++)
		s->Q[i * ((size_t)n + 1)] = 1.0;
	set_scalars(s);
	for (int it = 0; it < 30; it++) {
		if ((status = eigen(s)))
			return status;
		record_all(s);
		power_step(s, pick(s, 0, 0));
	}
	if ((status = eigen(s)))
		return status;
	record_all(s);
	return s->has_real ? stage_b(s) : PN_OK;
}

/* sigma_min(I - M Delta) <= PN_MU_LOWER_TOL (1 + ||M|| ||Delta||): Delta is a singular
 * point up to rounding. */
static int verify(pni_mu_pool *pool, lower_search *s, int *ok)
{
	int n = s->n, status;
	size_t mark = pool->used;
	double norm_m, *sv = pool_take(pool, (size_t)n), *superb = pool_take(pool, (size_t)n);
	double complex *E = pool_ctake(pool, count(n, n));
	if ((status = pni_mu_norm2(pool, n, n, s->M, &norm_m)))
		return status;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double complex a = (i == j);
			for (int k = 0; k < n; k++)
				a -= s->M[i + (size_t)n * k] * s->best_Q[k + (size_t)n * j];
			E[i + (size_t)n * j] = a;
		}
	lapack_int info = LAPACKE_zgesvd(LAPACK_COL_MAJOR, 'N', 'N', n, n, E, n, sv, NULL, 1,
	                                 NULL, 1, superb);
	pool->used = mark;
	if (info)
		return PN_ELAPACK;
	*ok = sv[n - 1] <= PN_MU_LOWER_TOL * (1.0 + norm_m / s->best);
	return PN_OK;
}

typedef struct {
	int n_blocks;
	const pn_mu_block *blocks;
	const double complex *M;
	pn_mu_opts opts;
	double *lower, *delta, *scalars;
} lower_call;

/* The starts: the vertex theta = 1 with phases 0, then random ones (seeded). */
static int search(lower_search *s, uint64_t seed)
{
	const pni_mu_layout *L = s->L;
	s->rng = seed;
	for (int start = 0; start < 4; start++) {
		for (int k = 0; k < L->m; k++) {
			s->theta[k] = start ? uniform(&s->rng) : 1.0;
			s->phi[k] = start ? 3.14159265358979323846 * uniform(&s->rng) : 0.0;
		}
		int status = from_start(s);
		if (status)
			return status;
	}
	return PN_OK;
}

static void write_result(const lower_search *s, lower_call *c, int ok)
{
	const pni_mu_layout *L = s->L;
	int n = s->n;
	*c->lower = ok ? s->best : 0.0;
	if (c->delta)
		for (size_t k = 0; k < count(n, n); k++) {
			c->delta[2 * k] = ok ? creal(s->best_Q[k]) : 0.0;
			c->delta[2 * k + 1] = ok ? cimag(s->best_Q[k]) : 0.0;
		}
	if (c->scalars)
		for (int k = 0; k < L->m; k++) {
			double complex q = (ok && L->type[k] != PN_MU_FULL)
			                   ? s->best_Q[L->start[k] * ((size_t)n + 1)] : 0.0;
			c->scalars[2 * k] = creal(q);
			c->scalars[2 * k + 1] = L->type[k] == PN_MU_REAL ? 0.0 : cimag(q);
		}
}

static int lower_run(void *ctx, double *work)
{
	lower_call *c = ctx;
	pni_mu_pool pool = {work, 0};
	pni_mu_layout L;
	pni_mu_layout_make(&pool, c->n_blocks, c->blocks, 0, &L);
	lower_search s;
	memset(&s, 0, sizeof s);
	s.L = &L;
	s.M = c->M;
	s.n = L.n;
	s.best = 0.0;
	for (int k = 0; k < L.m; k++) {
		s.has_real |= L.type[k] == PN_MU_REAL;
		s.has_complex |= L.type[k] != PN_MU_REAL;
	}
	carve(&pool, &L, &s);
	int ok = 0, status = search(&s, c->opts.seed);
	if (!status && s.best > 0)
		status = verify(&pool, &s, &ok);
	write_result(&s, c, ok && !status);
	return status;
}

int pn_mu_lower(int n_blocks, const pn_mu_block *blocks, const double *M,
                const pn_mu_opts *opts, double *lower, double *delta, double *scalars,
                double *work)
{
	pni_mu_layout L;
	size_t layout = pni_mu_layout_size(n_blocks, blocks, 0, &L);
	if (!layout || !M || !lower)
		return PN_EARG;
	size_t need = layout + pni_mu_lower_need(&L);
	for (size_t k = 0; k < 2 * count(L.n, L.n); k++)
		if (!isfinite(M[k]))
			return PN_EARG;
	lower_call c = {n_blocks, blocks, (const double complex *)M, {0}, lower, delta, scalars};
	if (opts)
		c.opts = *opts;
	*lower = 0.0;
	return pni_mu_with_work(work, need, lower_run, &c);
}
