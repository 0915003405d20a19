/* mu_worst_lower.c — pn_worst_gain_lower: the largest gain sigma_max(Fu(M, Delta)) found
 * over the box of real parameters, at a point that attains it (so a lower bound of the
 * worst case). Candidates: the vertices, the centre, uniform random points, then a
 * coordinate search from the best. Each evaluation is one LU of I - M11 Delta (zgetrf,
 * zgecon) and pn_sigma_max of the small Fu. The random numbers are splitmix64 of the
 * caller's seed: the same seed gives the same points on every machine. */
#include "mu.h"
#include "storage.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

typedef struct {
	const pni_mu_layout *L;
	int n, n_out, n_in, ld;
	const double complex *M;
	double complex *A, *X, *F;
	int *ipiv;
	double complex *lu_work;
	double *lu_rwork, *sigma_work, *trial;
	double best, *best_delta;
	int singular;            /* 1: a visited point made I - M11 Delta singular */
	uint64_t rng;
} search;

static void carve(pni_mu_pool *pool, const pni_mu_layout *L, int n_out, int n_in, search *s)
{
	int n = L->n;
	s->A = pool_ctake(pool, count(n, n));
	s->X = pool_ctake(pool, count(n, n_in));
	s->F = pool_ctake(pool, count(n_out, n_in));
	s->ipiv = pool_itake(pool, (size_t)n);
	s->lu_work = pool_ctake(pool, 2 * (size_t)n);
	s->lu_rwork = pool_take(pool, 2 * (size_t)n);
	s->sigma_work = pool_take(pool, pn_sigma_work_size(n_out, n_in));
	s->trial = pool_take(pool, (size_t)L->m);
	s->best_delta = pool_take(pool, (size_t)L->m);
}

size_t pni_mu_worst_lower_need(const pni_mu_layout *L, int n_out, int n_in)
{
	pni_mu_pool pool = {NULL, 0};
	search s;
	carve(&pool, L, n_out, n_in, &s);
	return pool.used;
}

static double uniform(uint64_t *state)           /* in [-1, 1) */
{
	uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-52 - 1.0;
}

/* min |u_ii| / max |u_ii| of the LU factors in A (n x n). */
static double pivot_ratio(int n, const double complex *A)
{
	double lo = INFINITY, hi = 0.0;
	for (int i = 0; i < n; i++) {
		double a = cabs(A[i * ((size_t)n + 1)]);
		lo = a < lo ? a : lo;
		hi = a > hi ? a : hi;
	}
	return hi > 0 ? lo / hi : 0.0;
}

/* sigma_max(Fu) at delta (one value per block); -1 on a numerical failure. */
static double gain_at(search *s, const double *delta)
{
	const pni_mu_layout *L = s->L;
	int n = s->n, ld = s->ld;
	const double complex *M = s->M;
	for (int j = 0; j < n; j++) {
		double dj = delta[L->block_of[j]];
		for (int i = 0; i < n; i++)
			s->A[i + (size_t)n * j] = (i == j) - M[i + (size_t)ld * j] * dj;
	}
	for (int j = 0; j < s->n_in; j++)
		for (int i = 0; i < n; i++)
			s->X[i + (size_t)n * j] = M[i + (size_t)ld * (n + j)];
	if (n > 0) {
		double norm = LAPACKE_zlange_work(LAPACK_COL_MAJOR, '1', n, n, s->A, n, s->lu_rwork);
		double rcond = 1.0;
		lapack_int info = LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, n, n, s->A, n, s->ipiv);
		/* zgecon (four triangular solves, as much as the LU here) only where the pivots
		 * say the matrix may be near singular: their smallest over their largest is above
		 * rcond up to the growth of partial pivoting, and 1e-6 leaves that room. */
		if (info == 0 && pivot_ratio(n, s->A) < 1e-6 &&
		    LAPACKE_zgecon_work(LAPACK_COL_MAJOR, '1', n, s->A, n, norm, &rcond, s->lu_work,
		                        s->lu_rwork))
			return -1.0;
		if (info != 0 || rcond < PN_RCOND_TOL) {
			s->singular = 1;
			return INFINITY;
		}
		if (LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', n, s->n_in, s->A, n, s->ipiv, s->X, n))
			return -1.0;
	}
	for (int j = 0; j < s->n_in; j++)
		for (int i = 0; i < s->n_out; i++) {
			double complex a = M[(n + i) + (size_t)ld * (n + j)];
			for (int k = 0; k < n; k++)
				a += M[(n + i) + (size_t)ld * k] * delta[L->block_of[k]] * s->X[k + (size_t)n * j];
			s->F[i + (size_t)s->n_out * j] = a;
		}
	double g;
	if (pn_sigma_max(s->n_out, s->n_in, (const double *)s->F, &g, s->sigma_work))
		return -1.0;
	return g;
}

/* Evaluates delta, keeps it when it is the best so far; 1 to stop (singular or failed). */
static int visit(search *s, const double *delta)
{
	double g = gain_at(s, delta);
	if (g < 0)
		return 1;
	if (g > s->best || s->singular) {
		s->best = g;
		memcpy(s->best_delta, delta, sizeof *delta * (size_t)s->L->m);
	}
	return s->singular;
}

static int vertices(search *s, int log2_count)
{
	int m = s->L->m, all = m <= log2_count;
	long total = 1L << (all ? m : log2_count);
	for (long v = 0; v < total; v++) {
		for (int k = 0; k < m; k++)
			s->trial[k] = all ? ((v >> k) & 1 ? 1.0 : -1.0) : (uniform(&s->rng) < 0 ? -1.0 : 1.0);
		if (visit(s, s->trial))
			return 1;
	}
	return 0;
}

static int samples(search *s, int n_samples)
{
	int m = s->L->m;
	for (int k = 0; k < m; k++)
		s->trial[k] = 0.0;
	if (visit(s, s->trial))
		return 1;
	for (int p = 0; p < n_samples; p++) {
		for (int k = 0; k < m; k++)
			s->trial[k] = uniform(&s->rng);
		if (visit(s, s->trial))
			return 1;
	}
	return 0;
}

/* Evaluates the best point moved to x along parameter k; the gain in *g (-1: not moved,
 * x being the same). 1 to stop. */
static int probe(search *s, int k, double x, double *g)
{
	int m = s->L->m;
	x = x > 1.0 ? 1.0 : x < -1.0 ? -1.0 : x;
	*g = -1.0;
	if (x == s->best_delta[k])
		return 0;
	memcpy(s->trial, s->best_delta, sizeof *s->trial * (size_t)m);
	s->trial[k] = x;
	double value = gain_at(s, s->trial);
	if (value < 0)
		return 1;
	*g = value;
	if (value > s->best || s->singular) {
		s->best = value;
		memcpy(s->best_delta, s->trial, sizeof *s->trial * (size_t)m);
	}
	return s->singular;
}

/* Coordinate search from the best point: steps +-h along each parameter (clipped to the
 * box); when neither side gains, one step to the vertex of the parabola through the three
 * values (a smooth maximum inside the box is then found to far below h); h halved after a
 * pass without gain, down to 1e-2. */
static int coordinate_search(search *s)
{
	int m = s->L->m;
	for (double h = 0.25; h >= 1e-2;) {
		int improved = 0;
		for (int k = 0; k < m; k++) {
			double x = s->best_delta[k], f0 = s->best, up, down, g;
			if (probe(s, k, x + h, &up) || probe(s, k, x - h, &down))
				return 1;
			if (s->best > f0 * (1.0 + 1e-9)) {
				improved = 1;
				continue;
			}
			double curve = up - 2.0 * f0 + down;
			if (up >= 0 && down >= 0 && curve < 0 &&
			    probe(s, k, x + 0.5 * h * (down - up) / curve, &g))
				return 1;
			/* the parabola's vertex refines, it does not count as a gain: else each pass
			 * finds another 1e-12 and h never shrinks */
		}
		if (!improved)
			h *= 0.5;
	}
	return 0;
}

typedef struct {
	int n_blocks;
	const pn_mu_block *blocks;
	int n_out, n_in;
	const double complex *M;
	pn_mu_opts opts;
	double *gain, *deltas;
} lower_call;

static int lower_run(void *ctx, double *work)
{
	lower_call *c = ctx;
	pni_mu_pool pool = {work, 0};
	pni_mu_layout L;
	pni_mu_layout_make(&pool, c->n_blocks, c->blocks, 0, &L);
	search s;
	memset(&s, 0, sizeof s);
	s.L = &L;
	s.n = L.n;
	s.n_out = c->n_out;
	s.n_in = c->n_in;
	s.ld = L.n + c->n_out;
	s.M = c->M;
	s.best = -1.0;
	s.rng = c->opts.seed;
	carve(&pool, &L, c->n_out, c->n_in, &s);
	int vlog2 = c->opts.vertices_log2 > 0 ? c->opts.vertices_log2 : 10;
	int n_samples = c->opts.samples > 0 ? c->opts.samples : 64;
	int stop = vertices(&s, vlog2) || samples(&s, n_samples) || coordinate_search(&s);
	memcpy(c->deltas, s.best_delta, sizeof *c->deltas * (size_t)L.m);
	*c->gain = s.singular ? INFINITY : s.best;
	if (s.singular)
		return PN_EILLPOSED;
	return stop ? PN_ELAPACK : PN_OK;
}

int pn_worst_gain_lower(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                        const double *M, const pn_mu_opts *opts, double *gain,
                        double *deltas, double *work)
{
	pni_mu_layout L;
	size_t layout = pni_mu_layout_size(n_blocks, blocks, 0, &L);
	if (!layout || n_out < 1 || n_in < 1 || !M || !gain || !deltas)
		return PN_EARG;
	for (int k = 0; k < n_blocks; k++)
		if (blocks[k].type != PN_MU_REAL)
			return PN_EARG;
	size_t need = layout + pni_mu_worst_lower_need(&L, n_out, n_in);
	for (size_t k = 0; k < 2 * count(L.n + n_out, L.n + n_in); k++)
		if (!isfinite(M[k]))
			return PN_EARG;
	lower_call c = {n_blocks, blocks, n_out, n_in, (const double complex *)M, {0}, gain, deltas};
	if (opts)
		c.opts = *opts;
	if (c.opts.vertices_log2 < 0 || c.opts.vertices_log2 > 16 || c.opts.samples < 0)
		return PN_EARG;
	return pni_mu_with_work(work, need, lower_run, &c);
}
