/* sigma.c — singular values of the small complex matrices a frequency sweep produces
 * (ny x nu, a few rows and columns), in plain C: no BLAS or LAPACK call, no allocation when
 * the caller gives the workspace, so any number of threads may call them at once.
 *
 * pn_sigma_small: one-sided Jacobi (Hestenes 1958; Demmel and Veselić 1992): the columns
 * of W (G, or Gᵀ when G is wide) are rotated pairwise until they are mutually orthogonal;
 * the singular values are then the column norms. It is as accurate as zgesvd on the large
 * singular values and more accurate on the small ones (high relative accuracy).
 *
 * pn_sigma_max: only σ̄, by the cheaper exact route: σ̄² is the largest eigenvalue of the
 * k x k Gram matrix H = WᴴW (k = min(ny, nu)), Householder-reduced to a real tridiagonal T
 * (a unitary similarity: Hermitian tridiagonal, then a diagonal phase scaling), whose
 * largest eigenvalue is found by Sturm-count bisection to the last bit. Forming H costs
 * an absolute error eps ‖G‖² in λ_max = σ̄², i.e. a relative error of order eps in σ̄:
 * exact for σ̄ (it is the small singular values that squaring would spoil). */
#include "portnet.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* W (r x k, column-major) from G (ny x nu, interleaved): G itself, or Gᵀ when nu > ny
 * (the transpose has the same singular values and fewer columns). */
static void load_tall(int ny, int nu, const double *G, double complex *W, int *r, int *k)
{
	int tall = nu <= ny;
	*r = tall ? ny : nu;
	*k = tall ? nu : ny;
	for (int j = 0; j < nu; j++)
		for (int i = 0; i < ny; i++) {
			size_t g = (size_t)i + (size_t)ny * (size_t)j;
			size_t w = tall ? g : (size_t)j + (size_t)nu * (size_t)i;
			W[w] = G[2 * g] + G[2 * g + 1] * I;
		}
}

static int finite_all(const double *a, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

/* Rotates columns p, q of W (length r) to orthogonality; returns 1 if they were not. */
static int rotate_pair(int r, double complex *p, double complex *q)
{
	double alpha = 0.0, beta = 0.0;
	double complex gamma = 0.0;
	for (int i = 0; i < r; i++) {
		alpha += creal(p[i]) * creal(p[i]) + cimag(p[i]) * cimag(p[i]);
		beta += creal(q[i]) * creal(q[i]) + cimag(q[i]) * cimag(q[i]);
		gamma += conj(p[i]) * q[i];
	}
	double g = cabs(gamma);
	if (!(g > DBL_EPSILON * sqrt(alpha) * sqrt(beta)))
		return 0;
	/* q e^{-iφ} makes pᴴq real and positive; then a real Jacobi rotation zeroes it. */
	double complex phase = conj(gamma) / g;
	double zeta = (beta - alpha) / (2.0 * g);
	double t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
	double c = 1.0 / sqrt(1.0 + t * t), s = c * t;
	for (int i = 0; i < r; i++) {
		double complex a = p[i], b = q[i] * phase;
		p[i] = c * a - s * b;
		q[i] = s * a + c * b;
	}
	return 1;
}

/* Sweeps after which the iteration is abandoned (it converges quadratically, in well
 * under 10 sweeps for the sizes of a sweep's G). */
enum { JACOBI_MAX_SWEEPS = 60 };

static void sort_descending(double *v, int n)
{
	for (int i = 1; i < n; i++)
		for (int j = i; j > 0 && v[j] > v[j - 1]; j--) {
			double t = v[j];
			v[j] = v[j - 1];
			v[j - 1] = t;
		}
}

int pn_sigma_small(int ny, int nu, const double *G, double *sv, double *work)
{
	if (ny < 0 || nu < 0 || ((size_t)ny * (size_t)nu > 0 && (G == NULL || sv == NULL)))
		return PN_EARG;
	if (ny == 0 || nu == 0)
		return PN_OK;
	if (!finite_all(G, 2 * (size_t)ny * (size_t)nu))
		return PN_EARG;
	double complex *W = work ? (double complex *)work : malloc(sizeof *W * (size_t)ny * (size_t)nu);
	if (!W)
		return PN_ENOMEM;
	int r, k, rotated = 1;
	load_tall(ny, nu, G, W, &r, &k);
	for (int sweep = 0; rotated && sweep < JACOBI_MAX_SWEEPS; sweep++) {
		rotated = 0;
		for (int p = 0; p < k - 1; p++)
			for (int q = p + 1; q < k; q++)
				rotated |= rotate_pair(r, W + (size_t)r * (size_t)p, W + (size_t)r * (size_t)q);
	}
	for (int j = 0; j < k; j++) {
		double s = 0.0;
		for (int i = 0; i < r; i++)
			s = hypot(s, cabs(W[(size_t)r * (size_t)j + (size_t)i]));
		sv[j] = s;
	}
	sort_descending(sv, k);
	if (!work)
		free(W);
	return rotated ? PN_ELAPACK : PN_OK;
}

/* ---- σ̄ only ------------------------------------------------------------------------ */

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
		double norm = 0.0;
		for (int i = 0; i < m; i++)
			norm = hypot(norm, cabs(x[i]));
		if (norm == 0.0)
			continue;
		double complex alpha = x[0] != 0.0 ? -norm * x[0] / cabs(x[0]) : -norm;
		for (int i = 0; i < m; i++)
			v[i] = x[i];
		v[0] -= alpha;                     /* v = x − αe1, P = I − 2vvᴴ/vᴴv maps x to αe1 */
		double vv = 0.0;
		for (int i = 0; i < m; i++)
			vv += creal(v[i]) * creal(v[i]) + cimag(v[i]) * cimag(v[i]);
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
		e[i] = cabs(H[(size_t)k * i + i + 1]);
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

/* The largest eigenvalue by bisection on [lo, hi] (Gershgorin), until the interval stops
 * shrinking in floating point. */
static double largest_eigenvalue(int k, const double *d, const double *e)
{
	double lo = d[0], hi = d[0];
	for (int i = 0; i < k; i++) {
		double radius = (i > 0 ? e[i - 1] : 0.0) + (i + 1 < k ? e[i] : 0.0);
		lo = fmin(lo, d[i] - radius);
		hi = fmax(hi, d[i] + radius);
	}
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
	size_t need = (size_t)r * k + (size_t)k * k + 2 * (size_t)k + 2 * (size_t)k;
	double complex *W = work ? (double complex *)work : malloc(sizeof *W * need);
	if (!W)
		return PN_ENOMEM;
	double complex *H = W + (size_t)r * k, *v = H + (size_t)k * k, *w = v + k;
	double *d = (double *)(w + k), *e = d + k;
	load_tall(ny, nu, G, W, &r, &k);
	double value;
	if (k == 1) {
		value = 0.0;
		for (int i = 0; i < r; i++)
			value = hypot(value, cabs(W[i]));
	} else {
		gram(r, k, W, H);
		tridiagonalise(k, H, v, w, d, e);
		value = sqrt(fmax(largest_eigenvalue(k, d, e), 0.0));
	}
	*smax = value;
	if (!work)
		free(W);
	return PN_OK;
}

size_t pn_sigma_work_size(int ny, int nu)
{
	size_t k = (size_t)(ny < nu ? ny : nu), r = (size_t)(ny < nu ? nu : ny);
	return 2 * (r * k + k * k + 4 * k);   /* doubles: enough for both functions */
}
