/* extremum.c — the largest value of functions of one variable evaluated by a callback,
 * found rather than sampled: every interior local maximum of the caller's samples is refined
 * by Brent's method between its two neighbours, and each band edge between the edge and its
 * neighbour (a maximum just inside the band is not the edge's value).
 *
 * Brent's method (R. P. Brent, Algorithms for Minimization without Derivatives, 1973, ch. 5:
 * the routine `localmin`) alternates parabolic interpolation through the three best points
 * with golden-section steps, and is guaranteed to shrink the bracket; it starts from the
 * sample itself, so the result is never below it. It stops when the bracket is
 * 2 (2 eps |u| + xtol s / 3) wide in the search variable u (x, or log x; s is 1 on log x,
 * else the band's largest |x|). Brent's own floor, sqrt(eps) |u| instead of 2 eps |u|, suits
 * a maximum of width near |x|; a resonance of relative half-width w is curved 1/w² more
 * steeply, so its x can be told far more finely, and must be: at a maximum the value is
 * flat to second order, a relative error δ in x costs (δ/w)²/2 of the value, 1e-8 at
 * w = 1e-4 for δ = sqrt(eps). With xtol = 1e-11 it is 5e-15 there. Rounding in f (relative
 * η) limits δ to about w sqrt(η), which again costs about η of the value.
 *
 * The samples must resolve the shape (each local maximum between two neighbours that are
 * lower): pn_resonance_points gives the points that resolve a lightly damped resonance at
 * its own scale, for callers that know the poles. */
#include "portnet.h"

#include <float.h>
#include <math.h>

enum { DEFAULT_MAX_EVALS = 200 };

/* ---- resonance sample points ------------------------------------------------------------ */

/* Multiples of the half-width: the peak, the half-power points and out to the skirts, so
 * that a resonance (or two of them, or a resonance next to its antiresonance) shows as local
 * maxima of the samples near its true maxima. */
static const double offsets[PN_RESONANCE_POINTS] = {0.0, -0.25, 0.25, -0.5, 0.5, -1.0, 1.0, -2.0, 2.0, -4.0, 4.0};

int pn_resonance_points(double center, double half_width, double lo, double hi, double *points)
{
	int n = 0;
	if (!isfinite(center) || !isfinite(half_width) || !points)
		return 0;
	for (int k = 0; k < PN_RESONANCE_POINTS; k++) {
		double x = center + offsets[k] * fabs(half_width);
		if (x > lo && x < hi && (k == 0 || half_width != 0.0))
			points[n++] = x;
	}
	return n;
}

/* ---- Brent's localmin, on -f ------------------------------------------------------------ */

typedef struct {
	pn_extremum_fn f;
	void *ctx;
	const pn_extremum_opts *o;
	int which;
	double *values;   /* n_values, scratch for one call */
	int evals;
} Search;

static int eval(Search *s, double u, double *fu)
{
	double x = s->o->log_x ? exp(u) : u;
	int status = s->f(s->ctx, x, s->values);
	if (status)
		return status;
	s->evals++;
	*fu = s->values[s->which];
	return isfinite(*fu) ? PN_OK : PN_EARG;
}

/* The step of one iteration: parabolic through (v, w, x) where that is safe, else golden. */
static double brent_step(double a, double b, double x, double w, double v, double fx, double fw,
                         double fv, double tol1, double *d, double *e)
{
	const double golden = 0.3819660112501051;   /* (3 - sqrt 5) / 2 */
	double xm = 0.5 * (a + b), tol2 = 2.0 * tol1;
	if (fabs(*e) > tol1) {
		double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
		q = 2.0 * (q - r);
		if (q > 0.0)
			p = -p;
		q = fabs(q);
		double e_old = *e;
		*e = *d;
		if (fabs(p) < fabs(0.5 * q * e_old) && p > q * (a - x) && p < q * (b - x)) {
			*d = p / q;
			double u = x + *d;
			if (u - a < tol2 || b - u < tol2)
				*d = xm >= x ? tol1 : -tol1;
			return *d;
		}
	}
	*e = x >= xm ? a - x : b - x;
	*d = golden * *e;
	return *d;
}

/* Minimum of g = -f on [a, b] from the interior point x (g(x) = gx known). */
static int localmin(Search *s, double a, double b, double x, double gx, double *x_min, double *g_min)
{
	const double rel = 2.0 * DBL_EPSILON;
	int max_evals = s->o->max_evals > 0 ? s->o->max_evals : DEFAULT_MAX_EVALS;
	double w = x, v = x, gw = gx, gv = gx, d = 0.0, e = 0.0;
	double tol_abs = s->o->xtol / 3.0 * (s->o->log_x ? 1.0 : fmax(fabs(a), fabs(b)));
	int status = PN_OK;
	for (int k = 0; k < max_evals; k++) {
		double tol1 = rel * fabs(x) + tol_abs + DBL_MIN, xm = 0.5 * (a + b);
		if (fabs(x - xm) <= 2.0 * tol1 - 0.5 * (b - a))
			break;
		double step = brent_step(a, b, x, w, v, gx, gw, gv, tol1, &d, &e);
		double u = x + (fabs(step) >= tol1 ? step : step >= 0.0 ? tol1 : -tol1), fu, gu;
		if ((status = eval(s, u, &fu)))
			break;
		gu = -fu;
		if (gu <= gx) {
			if (u >= x)
				a = x;
			else
				b = x;
			v = w, gv = gw, w = x, gw = gx, x = u, gx = gu;
		} else {
			if (u < x)
				a = u;
			else
				b = u;
			if (gu <= gw || w == x)
				v = w, gv = gw, w = u, gw = gu;
			else if (gu <= gv || v == x || v == w)
				v = u, gv = gu;
		}
	}
	*x_min = x;
	*g_min = gx;
	return status;
}

/* ---- the maximum over a band ------------------------------------------------------------ */

static int opts_ok(const pn_extremum_opts *o, int n, const double *grid, const double *values,
                   const double *work)
{
	if (!o || o->n_values < 1 || !(o->xtol >= 0.0) || n < 1 || !grid || !values || !work)
		return 0;
	for (int k = 0; k < n; k++)
		if (!isfinite(grid[k]) || (o->log_x && !(grid[k] > 0.0)) || (k > 0 && !(grid[k] >= grid[k - 1])))
			return 0;
	for (size_t k = 0; k < (size_t)n * (size_t)o->n_values; k++)
		if (!isfinite(values[k]))
			return 0;
	return 1;
}

/* Refines the bracket [lo, hi] around mid (value f_mid) and keeps the better result. */
static int refine(Search *s, double lo, double mid, double f_mid, double hi, double *x_best,
                  double *f_best)
{
	int logs = s->o->log_x;
	double a = logs ? log(lo) : lo, b = logs ? log(hi) : hi, x = logs ? log(mid) : mid, u, g;
	if (!(b > a))
		return PN_OK;
	if (!(x > a && x < b)) {   /* an edge: start inside, from the golden point */
		x = x <= a ? a + 0.3819660112501051 * (b - a) : b - 0.3819660112501051 * (b - a);
		int status = eval(s, x, &f_mid);
		if (status)
			return status;
	}
	int status = localmin(s, a, b, x, -f_mid, &u, &g);
	if (!status && -g > *f_best) {
		*f_best = -g;
		*x_best = logs ? exp(u) : u;
	}
	return status;
}

int pn_extremum_max(pn_extremum_fn f, void *ctx, const pn_extremum_opts *opts, int n,
                    const double *grid, const double *values, double *work, double *x_max,
                    double *f_max, int *where)
{
	if (!f || !x_max || !f_max || !opts_ok(opts, n, grid, values, work))
		return PN_EARG;
	int m = opts->n_values;
	Search s = {f, ctx, opts, 0, work, 0};
	for (int j = 0; j < m; j++) {
		int best = 0;
		for (int k = 1; k < n; k++)
			best = values[m * k + j] > values[m * best + j] ? k : best;
		x_max[j] = grid[best];
		f_max[j] = values[m * best + j];
	}
	for (int j = 0; j < m; j++) {
		s.which = j;
		int status = PN_OK;
		for (int k = 0; !status && k < n; k++) {
			double fk = values[m * k + j];
			double below = k > 0 ? values[m * (k - 1) + j] : -INFINITY;
			double above = k + 1 < n ? values[m * (k + 1) + j] : -INFINITY;
			if (!(fk >= below && fk >= above))
				continue;
			if (k > 0 && k + 1 < n)
				status = refine(&s, grid[k - 1], grid[k], fk, grid[k + 1], &x_max[j], &f_max[j]);
			if (!status && k == 0 && n > 1)
				status = refine(&s, grid[0], grid[0], fk, grid[1], &x_max[j], &f_max[j]);
			if (!status && k == n - 1 && n > 1)
				status = refine(&s, grid[n - 2], grid[n - 1], fk, grid[n - 1], &x_max[j], &f_max[j]);
		}
		if (status)
			return status;
		if (where)   /* an edge only when its own value is the largest: nothing inside beat it */
			where[j] = x_max[j] == grid[0] ? PN_EXTREMUM_LOWER_EDGE
			           : x_max[j] == grid[n - 1] ? PN_EXTREMUM_UPPER_EDGE : PN_EXTREMUM_INTERIOR;
	}
	return PN_OK;
}
