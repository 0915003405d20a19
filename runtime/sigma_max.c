/* sigma_max.c — the largest singular value of the small complex matrices a frequency sweep
 * (ny x nu, a few rows and columns), in plain C: no BLAS or LAPACK call, no allocation when
 * the caller gives the workspace, so any number of threads may call it at once.
 *
 * pn_sigma_max: only σ̄, by the cheaper exact route: σ̄² is the largest eigenvalue of the
 * k x k Gram matrix H = WᴴW (k = min(ny, nu)), Householder-reduced to a real tridiagonal T
 * (a unitary similarity: Hermitian tridiagonal, then a diagonal phase scaling). Its largest
 * eigenvalue is found by Laguerre's iteration on det(xI − T) from above (monotone, cubic: a
 * handful of steps where bisection needs 52), confirmed by two Sturm counts and finished by
 * bisection when they disagree (close pairs; see largest_of_block). W is first scaled by a
 * power of two so that no sum of squares overflows. Forming H costs an absolute error
 * eps ‖G‖² in λ_max = σ̄², i.e. a relative error of order eps in σ̄: exact for σ̄ (it is the
 * small singular values that squaring would spoil). */
#include "portnet.h"
#include "small_matrix.h"
#include "storage.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

/* H = WᴴW (k x k, full Hermitian, column-major). */
static void gram(int r, int k, const double complex *W, double complex *H)
{
	for (int j = 0; j < k; j++)
		for (int i = 0; i <= j; i++) {
			double complex s = 0.0;
			for (int p = 0; p < r; p++)
				s += conj(W[(size_t)r * i + p]) * W[(size_t)r * j + p];
			if (i == j)
				s = creal(s);
			H[(size_t)k * j + i] = s;
			H[(size_t)k * i + j] = conj(s);
		}
}

/* Householder reduction of the Hermitian H (k x k, overwritten) to tridiagonal form:
 * diagonal d[0..k-1] and the moduli e[0..k-2] of the off-diagonal (a diagonal unitary
 * scaling makes the off-diagonal real and non-negative without changing eigenvalues). */
static void tridiagonalise(int k, double complex *H, double complex *v, double complex *w,
                           double *d, double *e)
{
	for (int c = 0; c + 2 < k; c++) {
		int m = k - c - 1;                 /* the reflector acts on rows c+1 .. k-1 */
		double complex *x = H + (size_t)k * c + c + 1;
		/* No overflow: pn_sigma_max scaled W, so |H| >= 0.25. A subcolumn below 1e-150 is left
		 * as it is (a perturbation of 1e-150 |H| when it is ignored below): a reflector on it
		 * would divide by a subnormal vᴴv, imprecise or zero (σ̄ = inf, found so). */
		double norm = sqrt(sum_squares(m, x));
		if (norm < 1e-150)
			continue;
		double er, ei;
		unit_phase(x[0], &er, &ei);
		double complex alpha = -norm * er - norm * ei * I;
		for (int i = 0; i < m; i++)
			v[i] = x[i];
		v[0] -= alpha;                     /* v = x − αe1, P = I − 2vvᴴ/vᴴv maps x to αe1 */
		double vv = sum_squares(m, v);
		double complex *S = H + (size_t)k * (c + 1) + c + 1;
		/* S ← P S P with p = S v (2/vᴴv), w = p − (vᴴp / vᴴv) v: S − v wᴴ − w vᴴ */
		double complex vp = 0.0;
		for (int i = 0; i < m; i++) {
			double complex s = 0.0;
			for (int j = 0; j < m; j++)
				s += S[(size_t)k * j + i] * v[j];
			w[i] = 2.0 * s / vv;
		}
		for (int i = 0; i < m; i++)
			vp += conj(v[i]) * w[i];
		for (int i = 0; i < m; i++)
			w[i] -= vp / vv * v[i];
		for (int j = 0; j < m; j++)
			for (int i = 0; i < m; i++)
				S[(size_t)k * j + i] -= v[i] * conj(w[j]) + w[i] * conj(v[j]);
		x[0] = alpha;
		for (int i = 1; i < m; i++)
			x[i] = 0.0;
	}
	for (int i = 0; i < k; i++)
		d[i] = creal(H[(size_t)k * i + i]);
	for (int i = 0; i + 1 < k; i++)
		e[i] = modulus(H[(size_t)k * i + i + 1]);
}

/* Number of eigenvalues of the symmetric tridiagonal (d, e) below x (Sturm sequence, in
 * the pivot form of dstebz: a zero pivot is replaced by a tiny one). */
static int count_below(int k, const double *d, const double *e, double x, double tiny)
{
	int n = 0;
	double q = d[0] - x;
	for (int i = 0;; i++) {
		if (fabs(q) < tiny)
			q = -tiny;
		n += q < 0.0;
		if (i + 1 == k)
			return n;
		q = d[i + 1] - x - e[i] * e[i] / q;
	}
}

/* The largest eigenvalue of (d, e) in [lo, hi] by bisection, until the interval stops
 * shrinking in floating point: the fallback when Laguerre's iteration does not settle. */
static double bisect_largest(int k, const double *d, const double *e, double lo, double hi)
{
	double tiny = DBL_MIN / DBL_EPSILON * fmax(1.0, fmax(fabs(lo), fabs(hi)));
	for (int it = 0; it < 200; it++) {
		double mid = 0.5 * (lo + hi);
		if (mid <= lo || mid >= hi)
			break;
		if (count_below(k, d, e, mid, tiny) == k)
			hi = mid;      /* every eigenvalue is below mid */
		else
			lo = mid;
	}
	return hi;
}

/* q(x) = det(xI − T) and its first two derivatives by the three-term recurrence (Wilkinson:
 * backward stable for a symmetric tridiagonal). A common scale factor, which Laguerre's step
 * does not see, keeps them in range for any k, above and below (a long block in a tight
 * cluster would otherwise underflow to q = q' = 0 and stop the iteration early). */
static void characteristic(int k, const double *d, const double *e, double x, double q[3])
{
	double p0 = 1.0, p1 = 0.0, p2 = 0.0;          /* q_i, q_i', q_i'' */
	double m0 = 0.0, m1 = 0.0, m2 = 0.0;          /* q_{i−1}, ... */
	for (int i = 0; i < k; i++) {
		double t = x - d[i], e2 = i > 0 ? e[i - 1] * e[i - 1] : 0.0;
		double n0 = t * p0 - e2 * m0, n1 = p0 + t * p1 - e2 * m1, n2 = 2.0 * p1 + t * p2 - e2 * m2;
		m0 = p0, m1 = p1, m2 = p2;
		p0 = n0, p1 = n1, p2 = n2;
		double a0 = fabs(p0), a1 = fabs(p1), a2 = fabs(p2);
		double f = 1.0;
		if (a0 > 1e150 || a1 > 1e150 || a2 > 1e150)
			f = 1e-150;
		else if (a0 < 1e-150 && a1 < 1e-150 && a2 < 1e-150 && (a0 > 0.0 || a1 > 0.0 || a2 > 0.0))
			f = 1e150;
		if (f != 1.0) {
			p0 *= f, p1 *= f, p2 *= f;
			m0 *= f, m1 *= f, m2 *= f;
		}
	}
	q[0] = p0, q[1] = p1, q[2] = p2;
}

/* Laguerre steps allowed. From above the largest root of a polynomial with real roots they
 * decrease monotonically to it, cubically for a simple root (a handful of steps) and by a
 * factor near 0.3 per step into a close pair. */
enum { LAGUERRE_MAX_STEPS = 64 };

/* Laguerre from hi, where q > 0, stopped when a step no longer decreases x or rounding has
 * taken x to where q <= 0 (past the root: the steps would then head for the next one down).
 * In exact arithmetic the result is the largest root; in floating point the derivatives
 * near a close pair are not those of the perturbed q whose sign the recurrence gets right,
 * so a step can stop short or jump past the pair: largest_of_block checks the result. */
static double laguerre_from_above(int k, const double *d, const double *e, double lo, double hi)
{
	double x = hi;
	for (int step = 0; step < LAGUERRE_MAX_STEPS; step++) {
		double q[3];
		characteristic(k, d, e, x, q);
		if (!(q[0] > 0.0))
			return x;
		double g = q[1] / q[0], h = g * g - q[2] / q[0];
		double root = sqrt(fmax(0.0, (k - 1) * (k * h - g * g)));
		double next = x - k / (g + root);
		if (!(next < x) || !(next >= lo))
			return x;
		x = next;
	}
	return x;
}

/* The largest eigenvalue of an unreduced block (d, e) of k rows, whose eigenvalues lie in
 * [lo, hi]. Laguerre's answer x is kept when two Sturm counts (backward stable: exact for
 * a T moved by a few eps |T|) confirm it, an eigenvalue above x − margin and none above
 * x + margin, margin = 2k eps |T|; otherwise bisection finds it in what the counts left of
 * [lo, hi]. */
static double largest_of_block(int k, const double *d, const double *e, double lo, double hi)
{
	if (k == 1)
		return d[0];
	double x = laguerre_from_above(k, d, e, lo, hi);
	double scale = fmax(fabs(lo), fabs(hi)), margin = 2.0 * k * DBL_EPSILON * scale;
	double tiny = DBL_MIN / DBL_EPSILON * fmax(1.0, scale);
	int none_above = count_below(k, d, e, x + margin, tiny) == k;
	int one_above = count_below(k, d, e, x - margin, tiny) < k;
	if (none_above && one_above)
		return x;
	if (!none_above)
		lo = fmax(lo, x + margin);
	if (!one_above)
		hi = fmin(hi, x - margin);
	return bisect_largest(k, d, e, lo, hi);
}

/* The largest eigenvalue of the symmetric tridiagonal (d, e): the blocks between negligible
 * off-diagonals (|e_i| <= eps |T|, which moves no eigenvalue by more than eps |T|, i.e. by
 * eps relative for the largest of a semidefinite T), each by largest_of_block within its
 * Gershgorin interval, narrowed below by its largest diagonal entry. */
static double largest_eigenvalue(int k, const double *d, const double *e)
{
	double norm = 0.0;
	for (int i = 0; i < k; i++)
		norm = fmax(norm, fabs(d[i]) + (i > 0 ? e[i - 1] : 0.0) + (i + 1 < k ? e[i] : 0.0));
	double best = -INFINITY;
	for (int first = 0; first < k;) {
		int last = first;
		while (last + 1 < k && e[last] > DBL_EPSILON * norm)
			last++;
		double lo = -INFINITY, hi = -INFINITY;
		for (int i = first; i <= last; i++) {
			double left = i > first ? e[i - 1] : 0.0, right = i < last ? e[i] : 0.0;
			lo = fmax(lo, d[i]);
			hi = fmax(hi, d[i] + left + right);
		}
		if (hi > best)
			best = fmax(best, largest_of_block(last - first + 1, d + first, e + first, lo, hi));
		first = last + 1;
	}
	return best;
}

int pn_sigma_max(int ny, int nu, const double *G, double *smax, double *work)
{
	if (ny < 0 || nu < 0 || smax == NULL || ((size_t)ny * (size_t)nu > 0 && G == NULL))
		return PN_EARG;
	*smax = 0.0;
	if (ny == 0 || nu == 0)
		return PN_OK;
	if (!finite_all(G, 2 * (size_t)ny * (size_t)nu))
		return PN_EARG;
	int k = ny < nu ? ny : nu, r = ny < nu ? nu : ny;
	int failed = 0;
	double complex *W = work ? (double complex *)work
	                         : pni_storage_alloc(pn_sigma_work_size(ny, nu), sizeof(double), &failed);
	if (!W)
		return PN_ENOMEM;
	double complex *H = W + (size_t)r * k, *v = H + (size_t)k * k, *w = v + k;
	double *d = (double *)(w + k), *e = d + k;
	load_tall(ny, nu, G, W, &r, &k);
	int exponent;   /* the largest component scaled into [0.5, 1) */
	if (top_exponent((size_t)r * (size_t)k, W, &exponent))
		scale_exact((size_t)r * (size_t)k, W, -exponent);
	else
		exponent = 0;
	double value;
	if (k == 1) {
		value = sqrt(sum_squares(r, W));
	} else {
		gram(r, k, W, H);
		tridiagonalise(k, H, v, w, d, e);
		value = sqrt(fmax(largest_eigenvalue(k, d, e), 0.0));
	}
	*smax = ldexp(value, exponent);
	if (!work)
		pni_storage_free(W);
	return isfinite(*smax) ? PN_OK : PN_ELAPACK;   /* never a silent inf */
}
