/* worst_stability.c — the robust stability margin of an LFR (worst.h; docs/ROBUST.md, Robust
 * stability margin): the largest k such that the model stays stable for every delta in k times
 * the box (about its middle, delta = 0), bracketed by
 *   - a certified lower bound, 1 / the largest certified mu upper bound of M11(jw) over the band,
 *     each certificate covering an interval of frequencies around its own (the room it leaves at
 *     a level just above its bound, against a bound of how far M11(jw) moves: PN's
 *     pn_mu_certify_room and the resolvent bound below), points added where the intervals leave
 *     gaps until the band is covered or the budget is spent;
 *   - an attained upper bound: a delta of that norm at which the LFR closed there (lfr_close.c)
 *     has an eigenvalue with Re >= 0, the smallest found along rays of the box (vertices, the
 *     mu lower bound's delta at the critical frequency, a pattern search over the ray's direction),
 *     each ray's crossing bracketed by bisection.
 *
 * The resolvent bound: with R0 = (j w0 I - A)^-1 and dw = w - w0,
 *   M11(jw) - M11(jw0) = -j dw (C1 R0) (I + j dw R0)^-1 (R0 B1),
 * so ||S^-1 E S|| <= |dw| a b / (1 - |dw| r) for a = ||S^-1 C1 R0||, b = ||R0 B1 S||, r = ||R0||
 * (2-norms, zgesvd), |dw| r < 1. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "lfr_close.h"
#include "worst.h"

enum { STAB_MAX_POINTS = 4000, STAB_POINTS_PER_GRID = 40, STAB_RAY_STEPS = 200, STAB_VERTICES_ALL = 8,
       STAB_VERTICES = 256 };
#define STAB_LEVEL 1e-3      /* a point's level: at least its bound (1 + this) */

static double norm2(int m, int n, double complex *a)   /* destroys a */
{
	if (!m || !n)
		return 0;
	int k = m < n ? m : n;
	double *s = malloc(sizeof *s * (size_t)k), *super = malloc(sizeof *super * (size_t)k);
	if (!s || !super)
		die("out of memory");
	double v = INFINITY;
	if (!LAPACKE_zgesvd(LAPACK_COL_MAJOR, 'N', 'N', m, n, (lapack_complex_double *)a, m, s, NULL, 1, NULL, 1, super))
		v = s[0];
	free(s);
	free(super);
	return v;
}

typedef struct {
	const Lfr *l;
	pn_mu_block *mu;
	int n_mu;
	double complex *m, *m11;
	pn_mu_cert cert, spare;
	int warm;
	double *work;
} Stab;

/* M11(jw) at hz into st->m11; -1 at a pole. */
static int m11_at(Stab *st, double hz)
{
	const Lfr *l = st->l;
	int nd = l->nd, ld = l->sys.ny;
	if (lfr_eval_m(l, 2 * PN_PI * hz, st->m))
		return -1;
	for (int j = 0; j < nd; j++)
		for (int i = 0; i < nd; i++)
			st->m11[(size_t)j * nd + i] = st->m[(size_t)j * ld + i];
	return 0;
}

/* The mu upper bound of M11 at hz into *beta0, its certificate in st->cert: warm from the last
 * one, and cold too where the warm bound is near or above ref (the largest so far: where it
 * decides the margin; a warm start from a far frequency can stall there), the smaller kept. */
static int mu_at(Stab *st, double hz, double ref, double *beta0)
{
	if (m11_at(st, hz))
		return -1;
	pn_mu_opts o = {0};
	o.warm = st->warm;
	if (pn_mu_upper(st->n_mu, st->mu, (const double *)st->m11, &o, &st->cert, st->work))
		return -1;
	if (st->warm && st->cert.beta >= 0.9 * ref) {
		pn_mu_cert keep = st->cert;
		st->cert = st->spare, st->spare = keep;
		o.warm = 0;
		if (pn_mu_upper(st->n_mu, st->mu, (const double *)st->m11, &o, &st->cert, st->work))
			return -1;
		if (st->spare.beta < st->cert.beta) {
			keep = st->cert;
			st->cert = st->spare, st->spare = keep;
		}
	}
	st->warm = 1;
	*beta0 = st->cert.beta;
	return 0;
}

/* The half-width (Hz) of the interval around hz where st->cert (of st->m11, M11 at hz) proves
 * mu <= level: the room it leaves there against the resolvent bound. 0 when it leaves none. */
static int half_at(Stab *st, double hz, double level, double *half)
{
	const Lfr *l = st->l;
	int nd = l->nd, ld = l->sys.ny, nx = l->sys.nx;
	double w0 = 2 * PN_PI * hz, room, norms[3];
	int *e = malloc(sizeof *e * (size_t)nd + 1);
	if (!e)
		die("out of memory");
	*half = 0;
	if (pn_mu_certify_room(st->n_mu, st->mu, (const double *)st->m11, &st->cert, level, &room, norms, e, NULL) ||
	    !nx) {
		free(e);
		return 0;   /* the point alone (no room: an interval of width 0) */
	}
	/* R0, then S^-1 C1 R0 and R0 B1 S */
	double complex *r0 = malloc(sizeof *r0 * (size_t)nx * nx), *z = malloc(sizeof *z * (size_t)nx * nx);
	double complex *cr = malloc(sizeof *cr * (size_t)nd * nx + 1), *rb = malloc(sizeof *rb * (size_t)nx * nd + 1);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)nx);
	if (!r0 || !z || !cr || !rb || !ipiv)
		die("out of memory");
	for (int j = 0; j < nx; j++)
		for (int i = 0; i < nx; i++) {
			z[(size_t)j * nx + i] = (i == j) * I * w0 - l->sys.A[(size_t)j * nx + i];
			r0[(size_t)j * nx + i] = i == j;
		}
	int status = LAPACKE_zgesv(LAPACK_COL_MAJOR, nx, nx, (lapack_complex_double *)z, nx, ipiv,
	                           (lapack_complex_double *)r0, nx) ? -1 : 0;
	for (int j = 0; !status && j < nx; j++)
		for (int i = 0; i < nd; i++) {
			double complex s = 0, t = 0;
			for (int q = 0; q < nx; q++)
				s += l->sys.C[(size_t)q * ld + i] * r0[(size_t)j * nx + q];
			cr[(size_t)j * nd + i] = ldexp(1.0, e[i]) * s;
			for (int q = 0; q < nx; q++)
				t += r0[(size_t)q * nx + j] * l->sys.B[(size_t)i * nx + q];
			rb[(size_t)i * nx + j] = ldexp(1.0, -e[i]) * t;
		}
	if (!status) {
		double a = norm2(nd, nx, cr), b = norm2(nx, nd, rb), r = norm2(nx, nx, r0);
		double q = norms[0], p = 2 * norms[0] * norms[2] + 2 * norms[1];
		double x = q > 0 ? (-p + sqrt(p * p + 4 * q * room)) / (2 * q) : room / p;
		double dw = x / (a * b + x * r);
		if (isfinite(dw) && dw > 0)
			*half = dw * (1 - 1e-6) / (2 * PN_PI);   /* the norms' own rounding */
	}
	free(r0);
	free(z);
	free(cr);
	free(rb);
	free(ipiv);
	free(e);
	return status;
}

static double level_of(double beta0, double ref)
{
	double level = fmax(beta0 * (1 + STAB_LEVEL), 0.5 * (beta0 + ref));
	return level > 0 ? level : 1e-300;
}

typedef struct {
	double hz, beta, level, half;
} StabPoint;

static int by_hz(const void *a, const void *b)
{
	double x = ((const StabPoint *)a)->hz, y = ((const StabPoint *)b)->hz;
	return x < y ? -1 : x > y;
}

/* The first uncovered frequency of [f_lo, f_hi] after sorting, and the end of its gap; 0 when
 * the points cover the band. */
static int first_gap(StabPoint *p, int n, double f_lo, double f_hi, double *a, double *b)
{
	qsort(p, (size_t)n, sizeof *p, by_hz);
	double reach = f_lo;
	for (int i = 0; i < n; i++) {
		if (p[i].hz - p[i].half > reach) {
			*a = reach, *b = p[i].hz - p[i].half;
			return 1;
		}
		reach = fmax(reach, p[i].hz + p[i].half);
	}
	if (reach < f_hi) {
		*a = reach, *b = f_hi;
		return 1;
	}
	return 0;
}

static int certified(Stab *st, int n_grid, const double *hz, WorstStability *out)
{
	int nd = st->l->nd, budget = n_grid * STAB_POINTS_PER_GRID < STAB_MAX_POINTS ? n_grid * STAB_POINTS_PER_GRID
	                                                                          : STAB_MAX_POINTS;
	budget = budget > n_grid ? budget : n_grid;
	StabPoint *p = malloc(sizeof *p * (size_t)budget);
	double *d = malloc(sizeof *d * 2 * (size_t)nd * nd * (size_t)n_grid + 1);   /* the grid's certificates */
	double *g = malloc(sizeof *g * 2 * (size_t)nd * nd * (size_t)n_grid + 1);
	if (!p || !d || !g)
		die("out of memory");
	size_t cs = 2 * (size_t)nd * nd;
	int n = 0, status = 0;
	double ref = 0;
	for (int i = 0; !status && i < n_grid; i++, n++) {   /* the grid first: the peak's level */
		status = mu_at(st, hz[i], ref, &p[n].beta);
		p[n].hz = hz[i];
		ref = fmax(ref, p[n].beta);
		memcpy(d + cs * (size_t)i, st->cert.D, sizeof *d * cs);
		memcpy(g + cs * (size_t)i, st->cert.G, sizeof *g * cs);
	}
	for (int i = 0; !status && i < n_grid; i++) {
		memcpy(st->cert.D, d + cs * (size_t)i, sizeof *d * cs);
		memcpy(st->cert.G, g + cs * (size_t)i, sizeof *g * cs);
		p[i].level = level_of(p[i].beta, ref);
		status = m11_at(st, p[i].hz) || half_at(st, p[i].hz, p[i].level, &p[i].half);
	}
	st->warm = 0;
	double a, b, f_lo = hz[0], f_hi = hz[n_grid - 1];
	while (!status && n < budget && first_gap(p, n, f_lo, f_hi, &a, &b)) {
		double f = 0.5 * (a + b);
		status = mu_at(st, f, ref, &p[n].beta);
		ref = fmax(ref, p[n].beta);
		p[n].hz = f;
		p[n].level = level_of(p[n].beta, ref);
		if (!status)
			status = half_at(st, f, p[n].level, &p[n].half);
		n++;
	}
	out->covered = !status && !first_gap(p, n, f_lo, f_hi, &a, &b);
	out->gap_lo = out->covered ? 0 : a, out->gap_hi = out->covered ? 0 : b;
	out->n_points = n;
	double top = 0;
	for (int i = 0; i < n; i++)
		if (p[i].level > top)
			top = p[i].level, out->peak_hz = p[i].hz, out->peak_beta = p[i].beta;
	out->k_lower = top > 0 ? 1 / top : INFINITY;
	free(p);
	free(d);
	free(g);
	return status;
}

/* The largest real part of the non-zero modes of the LFR closed at t v (per block); +inf
 * where the closure is singular (no model: ill-posed). crossing_hz: that mode's |Im| / 2 pi. */
static double abscissa(const Lfr *l, const double *v, double t, double *delta, double *dc, pn_mode *modes,
                       double *crossing_hz)
{
	for (int b = 0; b < l->n_blocks; b++)
		delta[b] = t * v[b];
	lfr_expand_delta(l, delta, dc);
	int count = 0;
	*crossing_hz = NAN;
	if (lfr_close_modes(l, dc, modes, &count))
		return INFINITY;
	double top = -INFINITY;
	for (int i = 0; i < count; i++)
		if (!modes[i].zero && modes[i].re > top)
			top = modes[i].re, *crossing_hz = fabs(modes[i].im) / (2 * PN_PI);
	return top;
}

typedef struct {
	const Lfr *l;
	double *delta, *dc;
	pn_mode *modes;
	double t_lo, t_hi;           /* the scan: from t_lo (stable) up to t_hi */
	long evals;
} Ray;

/* The smallest t in (t_lo, t_hi] at which the closure along v is unstable, bracketed to 1e-10
 * relative (the returned t is on the unstable side); INFINITY when none up to t_hi. */
static double crossing(Ray *r, const double *v)
{
	double hz, lo = r->t_lo, hi = NAN;
	double ratio = pow(r->t_hi / r->t_lo, 1.0 / STAB_RAY_STEPS);
	for (int s = 1; s <= STAB_RAY_STEPS; s++) {
		double t = r->t_lo * pow(ratio, s);
		r->evals++;
		if (abscissa(r->l, v, t, r->delta, r->dc, r->modes, &hz) >= 0) {
			hi = t;
			break;
		}
		lo = t;
	}
	if (isnan(hi))
		return INFINITY;
	while (hi - lo > 1e-10 * hi) {
		double mid = 0.5 * (lo + hi);
		r->evals++;
		if (abscissa(r->l, v, mid, r->delta, r->dc, r->modes, &hz) >= 0)
			hi = mid;
		else
			lo = mid;
	}
	return hi;
}

/* Keeps v (scaled to max |v_i| = 1) if its crossing is the smallest so far. */
static void try_ray(Ray *r, int k, const double *v_in, double *v, double *best, double *best_v)
{
	double top = 0;
	for (int b = 0; b < k; b++)
		top = fmax(top, fabs(v_in[b]));
	if (!(top > 0))
		return;
	for (int b = 0; b < k; b++)
		v[b] = v_in[b] / top;
	double t = crossing(r, v);
	if (t < *best) {
		*best = t;
		memcpy(best_v, v, sizeof *v * (size_t)k);
		r->t_hi = fmin(r->t_hi, t * 1.01);   /* later rays need only beat it */
	}
}

/* Pattern search over the ray's direction from best_v, steps 0.5 to 1e-3. */
static void polish(Ray *r, int k, double *best, double *best_v)
{
	double *x = malloc(sizeof *x * (size_t)k + 1), *v = malloc(sizeof *v * (size_t)k + 1);
	if (!x || !v)
		die("out of memory");
	for (double step = 0.5; step >= 1e-3; step /= 2)
		for (int i = 0; i < k; i++)
			for (int s = -1; s <= 1; s += 2) {
				memcpy(x, best_v, sizeof *x * (size_t)k);
				x[i] = fmin(1, fmax(-1, x[i] + s * step));
				try_ray(r, k, x, v, best, best_v);
			}
	free(x);
	free(v);
}

static void attained(Stab *st, WorstStability *out)
{
	const Lfr *l = st->l;
	int k = l->n_blocks, nd = l->nd, nx = l->sys.nx;
	Ray r = {l, malloc(sizeof(double) * (size_t)k + 1), malloc(sizeof(double) * (size_t)nd + 1),
	         malloc(sizeof(pn_mode) * (size_t)nx + 1), 0, 0, 0};
	double *v = malloc(sizeof *v * (size_t)k + 1), *x = malloc(sizeof *x * (size_t)k + 1);
	if (!r.delta || !r.dc || !r.modes || !v || !x)
		die("out of memory");
	double best = INFINITY;
	r.t_lo = isfinite(out->k_lower) && out->covered ? out->k_lower * (1 - 1e-9) : 1e-3;
	r.t_hi = fmax(1e3, r.t_lo * 10);
	/* the mu lower bound's delta at the critical frequency: I - M11 Delta singular there */
	double complex *scalars = malloc(sizeof *scalars * (size_t)st->n_mu + 1);
	double lower = 0;
	if (!scalars)
		die("out of memory");
	if (!lfr_eval_m(l, 2 * PN_PI * out->peak_hz, st->m)) {
		for (int j = 0; j < nd; j++)
			for (int i = 0; i < nd; i++)
				st->m11[(size_t)j * nd + i] = st->m[(size_t)j * l->sys.ny + i];
		if (!pn_mu_lower(st->n_mu, st->mu, (const double *)st->m11, NULL, &lower, NULL, (double *)scalars, st->work) &&
		    lower > 0) {
			for (int b = 0, q = 0; b < k; b++)
				x[b] = l->blocks[b].rep ? creal(scalars[q++]) : 0;
			try_ray(&r, k, x, v, &best, out->delta);
		}
	}
	int n_vertices = k <= STAB_VERTICES_ALL ? 1 << k : STAB_VERTICES;
	unsigned long long seed = 0x9e3779b97f4a7c15ull;
	for (int c = 0; c < n_vertices; c++) {
		for (int b = 0; b < k; b++) {
			seed = seed * 6364136223846793005ull + 1442695040888963407ull;
			x[b] = k <= STAB_VERTICES_ALL ? ((c >> b & 1) ? 1 : -1) : ((seed >> 40 & 1) ? 1 : -1);
		}
		try_ray(&r, k, x, v, &best, out->delta);
	}
	if (isfinite(best))
		polish(&r, k, &best, out->delta);
	out->k_upper = best;
	out->ray_evals = r.evals;
	if (isfinite(best)) {
		for (int b = 0; b < k; b++)
			out->delta[b] *= best;
		out->crossing_re = abscissa(l, out->delta, 1.0, r.delta, r.dc, r.modes, &out->crossing_hz);
	}
	free(scalars);
	free(r.delta);
	free(r.dc);
	free(r.modes);
	free(v);
	free(x);
}

int worst_stability(const Lfr *l, int n_grid, const double *hz, WorstStability *out)
{
	Stab st = {l, malloc(sizeof(pn_mu_block) * (size_t)(l->n_blocks + 1)), 0, NULL, NULL, {0, NULL, NULL},
	           {0, NULL, NULL}, 0, NULL};
	if (!st.mu)
		die("out of memory");
	for (int b = 0; b < l->n_blocks; b++)
		if (l->blocks[b].rep)
			st.mu[st.n_mu++] = (pn_mu_block){PN_MU_REAL, l->blocks[b].rep};
	int nd = l->nd;
	st.m = malloc(sizeof *st.m * (size_t)l->sys.nu * (size_t)l->sys.ny + 1);
	st.m11 = malloc(sizeof *st.m11 * (size_t)nd * nd + 1);
	st.cert.D = malloc(sizeof(double) * 2 * (size_t)nd * nd + 1);
	st.cert.G = malloc(sizeof(double) * 2 * (size_t)nd * nd + 1);
	st.spare.D = malloc(sizeof(double) * 2 * (size_t)nd * nd + 1);
	st.spare.G = malloc(sizeof(double) * 2 * (size_t)nd * nd + 1);
	st.work = malloc(sizeof(double) * pn_mu_work_size(st.n_mu, st.mu) + 1);
	if (!st.m || !st.m11 || !st.cert.D || !st.cert.G || !st.spare.D || !st.spare.G || !st.work)
		die("out of memory");
	int status = st.n_mu ? certified(&st, n_grid, hz, out) : 0;
	if (!st.n_mu)
		out->k_lower = out->k_upper = INFINITY, out->covered = 1;
	else if (!status)
		attained(&st, out);
	free(st.mu);
	free(st.m);
	free(st.m11);
	free(st.cert.D);
	free(st.cert.G);
	free(st.spare.D);
	free(st.spare.G);
	free(st.work);
	return status;
}
