/* sigma.c — singular values of the small complex matrices a frequency sweep produces
 * (ny x nu, a few rows and columns), in plain C: no BLAS or LAPACK call, no allocation when
 * the caller gives the workspace, so any number of threads may call them at once.
 *
 * pn_sigma_small: one-sided Jacobi (Hestenes 1958; Demmel and Veselić 1992) preconditioned
 * by QR (Drmač and Veselić 2008): W (G, or Gᵀ when G is wide) = QR by Householder with
 * column pivoting, then the columns of Rᴴ are rotated pairwise until they are mutually
 * orthogonal; the singular values are their norms. Rᴴ is nearly orthogonal already, so
 * about three sweeps do instead of six. Every value is within about 10 eps σ̄ (the
 * rotations' rounding, growing like sqrt(k sweeps)); the small ones keep high relative
 * accuracy where G is well conditioned after scaling its columns or rows, which the QR keeps
 * as it is backward stable by columns, and by rows once they are sorted by size.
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

static double sum_squares(int n, const double complex *x)
{
	double s = 0.0;
	for (int i = 0; i < n; i++)
		s += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
	return s;
}

/* |z| without overflow or underflow (a phase z / |z| built from an underflowed square is
 * not unit, and a reflector built on it not unitary): plain where the squares are safe. */
static double modulus(double complex z)
{
	double a = fabs(creal(z)), b = fabs(cimag(z)), m = a > b ? a : b;
	if (m > 1e-150 && m < 1e150)
		return sqrt(a * a + b * b);
	if (m == 0.0)
		return 0.0;
	a /= m;
	b /= m;
	return m * sqrt(a * a + b * b);
}

/* The binary exponent of W's largest component (n entries; frexp's: the component is in
 * [2^(e-1), 2^e)), and 0 when W is zero. */
static int top_exponent(size_t n, const double complex *W, int *exponent)
{
	double top = 0.0;
	for (size_t i = 0; i < n; i++) {
		double a = fabs(creal(W[i])), b = fabs(cimag(W[i]));
		top = a > top ? a : top;
		top = b > top ? b : top;
	}
	frexp(top, exponent);
	return top > 0.0;
}

/* W ← W 2^shift, exactly (but for results in the subnormals), by two halves that are each
 * representable even for a shift past ±1023. */
static void scale_exact(size_t n, double complex *W, int shift)
{
	double half = ldexp(1.0, shift / 2), rest = ldexp(1.0, shift - shift / 2);
	for (size_t i = 0; i < n; i++)
		W[i] = (creal(W[i]) * half) * rest + ((cimag(W[i]) * half) * rest) * I;
}

/* The unit phase z / |z| of z != 0 (1 for z = 0), from its parts scaled by the larger: a
 * phase from an underflowed square is not unit, and a reflector built on it not unitary
 * (σ = 1.414 for 1, found so). */
static void unit_phase(double complex z, double *er, double *ei)
{
	double a = fabs(creal(z)), b = fabs(cimag(z)), m = a > b ? a : b;
	if (m == 0.0) {
		*er = 1.0;
		*ei = 0.0;
		return;
	}
	double ar = creal(z) / m, ai = cimag(z) / m, h = sqrt(ar * ar + ai * ai);
	*er = ar / h;
	*ei = ai / h;
}

/* ‖x‖₂ with x scaled by its own largest component first, so that a column far below the
 * largest (a small singular value) loses nothing to underflow. */
static double column_norm(int n, const double complex *x)
{
	double top = 0.0, s = 0.0;
	for (int i = 0; i < n; i++)
		top = fmax(top, fmax(fabs(creal(x[i])), fabs(cimag(x[i]))));
	if (top == 0.0)
		return 0.0;
	for (int i = 0; i < n; i++) {
		double re = creal(x[i]) / top, im = cimag(x[i]) / top;
		s += re * re + im * im;
	}
	return top * sqrt(s);
}

/* Squared norms inside which rotate_pair's plain sums of products can neither overflow nor
 * underflow (cos >= sqrt(r) eps keeps the squared dot product above 1e-232). */
#define PLAIN_LO 1e-100
#define PLAIN_HI 1e100

/* cos = pᴴq / (|p| |q|) (re, im) from p / |p| and q / |q|: for columns whose squared norms
 * would leave the range of doubles. */
static void cosine_scaled(int r, const double complex *p, const double complex *q, double np,
                          double nq, double *cr, double *ci)
{
	double re = 0.0, im = 0.0;
	for (int i = 0; i < r; i++) {
		double pr = creal(p[i]) / np, pi = cimag(p[i]) / np, qr = creal(q[i]) / nq, qi = cimag(q[i]) / nq;
		re += pr * qr + pi * qi;
		im += pr * qi - pi * qr;
	}
	*cr = re;
	*ci = im;
}

/* Rotates columns p, q of W (length r) to orthogonality; returns 1 if they were not.
 * Real arithmetic throughout: C's complex multiply guards against inf and NaN (a library
 * call per product) that cannot occur here. The rotation is computed from the norms and the
 * cosine of the angle between the columns, as dgesvj does, so that columns of any scale
 * (a singular value 1e-200 below σ̄) are rotated exactly as unit ones would be. */
static int rotate_pair(int r, double complex *p, double complex *q)
{
	double alpha = 0.0, beta = 0.0, gr = 0.0, gi = 0.0;   /* |p|², |q|², pᴴq */
	for (int i = 0; i < r; i++) {
		double pr = creal(p[i]), pi = cimag(p[i]), qr = creal(q[i]), qi = cimag(q[i]);
		alpha += pr * pr + pi * pi;
		beta += qr * qr + qi * qi;
		gr += pr * qr + pi * qi;
		gi += pr * qi - pi * qr;
	}
	/* Orthogonal to the rounding of the cosine |pᴴq| / (|p| |q|) itself (dgesvj's tolerance,
	 * sqrt(r) eps): a tighter test can keep rotating on that noise for ever. */
	double er, ei, zeta;   /* e^{-iφ} = conj(pᴴq) / |pᴴq|; ζ = (|q|² − |p|²) / (2|pᴴq|) */
	if (alpha >= PLAIN_LO && alpha <= PLAIN_HI && beta >= PLAIN_LO && beta <= PLAIN_HI) {
		double g2 = gr * gr + gi * gi;
		if (!(g2 > r * DBL_EPSILON * DBL_EPSILON * alpha * beta))
			return 0;
		double g = sqrt(g2);
		er = gr / g;
		ei = -gi / g;
		zeta = (beta - alpha) / (2.0 * g);
	} else {
		double np = column_norm(r, p), nq = column_norm(r, q), cr, ci;
		if (np == 0.0 || nq == 0.0)
			return 0;
		cosine_scaled(r, p, q, np, nq, &cr, &ci);
		/* a column in the subnormals is rounded at 5e-324 absolute: its cosine noise is that
		 * over its norm, and above eps it would keep the pair rotating for ever */
		double cosine = sqrt(cr * cr + ci * ci), floor = 8.0 * DBL_TRUE_MIN / fmin(np, nq);
		if (!(cosine > sqrt((double)r) * fmax(DBL_EPSILON, floor)))
			return 0;
		er = cr / cosine;
		ei = -ci / cosine;
		zeta = (nq / np - np / nq) / (2.0 * cosine);
	}
	/* q e^{-iφ} makes pᴴq real and positive; then a real Jacobi rotation zeroes it:
	 * tan θ = t, t² + 2ζt − 1 = 0. */
	double t = fabs(zeta) < 1e150 ? (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta))
	                              : 0.5 / zeta;
	if (t == 0.0)
		return 0;   /* norms 1e300 apart: no rotation is representable */
	double c = 1.0 / sqrt(1.0 + t * t), s = c * t;
	for (int i = 0; i < r; i++) {
		double ar = creal(p[i]), ai = cimag(p[i]);
		double br = creal(q[i]) * er - cimag(q[i]) * ei, bi = creal(q[i]) * ei + cimag(q[i]) * er;
		p[i] = (c * ar - s * br) + (c * ai - s * bi) * I;
		q[i] = (s * ar + c * br) + (s * ai + c * bi) * I;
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

/* ‖x‖₂: the plain sum of squares when it is safely inside the doubles, else column_norm. */
static double norm_of(int n, const double complex *x)
{
	double s = sum_squares(n, x);
	return s >= PLAIN_LO && s <= PLAIN_HI ? sqrt(s) : column_norm(n, x);
}

/* W's rows by decreasing largest component (key: r doubles of workspace). With column
 * pivoting this makes the QR row-wise backward stable too (Powell and Reid; Cox and
 * Higham), which keeps the relative accuracy of a wide G graded by columns, whose Gᵀ is
 * graded by rows: without it σ₂ of [-1e-9 -1e-3 -2; 3e-9 1e-3 2] came out 2e-7 wrong. */
static void sort_rows(int r, int k, double complex *W, double *key)
{
	for (int i = 0; i < r; i++) {
		key[i] = 0.0;
		for (int c = 0; c < k; c++) {
			double a = fabs(creal(W[(size_t)r * c + i])), b = fabs(cimag(W[(size_t)r * c + i]));
			key[i] = fmax(key[i], fmax(a, b));
		}
	}
	for (int i = 1; i < r; i++)
		for (int j = i; j > 0 && key[j] > key[j - 1]; j--) {
			double t = key[j];
			key[j] = key[j - 1];
			key[j - 1] = t;
			for (int c = 0; c < k; c++) {
				double complex w = W[(size_t)r * c + j];
				W[(size_t)r * c + j] = W[(size_t)r * c + j - 1];
				W[(size_t)r * c + j - 1] = w;
			}
		}
}

/* Householder QR with column pivoting of W (r x k, r >= k, overwritten), and R's conjugate
 * transpose into L (k x k, lower triangular). Reflector I − τ u uᴴ with u0 = 1 and the phase
 * of x0, so that |u_i| <= 1 and τ = 2 / uᴴu is in [1, 2]: no product can overflow. */
static void qr_to_lower(int r, int k, double complex *W, double complex *L)
{
	for (int j = 0; j < k; j++) {
		int m = r - j, best = j;
		double best_norm = -1.0;
		for (int c = j; c < k; c++) {
			double nc = norm_of(m, W + (size_t)r * c + j);
			if (nc > best_norm)
				best_norm = nc, best = c;
		}
		if (best != j)
			for (int i = 0; i < r; i++) {
				double complex t = W[(size_t)r * j + i];
				W[(size_t)r * j + i] = W[(size_t)r * best + i];
				W[(size_t)r * best + i] = t;
			}
		double complex *x = W + (size_t)r * j + j;
		double norm = best_norm;
		if (norm == 0.0)
			continue;
		double er, ei, a0 = modulus(x[0]), den = a0 + norm, uu = 1.0;
		unit_phase(x[0], &er, &ei);
		for (int i = 1; i < m; i++) {   /* u_i = x_i conj(e) / (|x0| + |x|), stored over x */
			double xr = creal(x[i]), xi = cimag(x[i]);
			x[i] = (xr * er + xi * ei) / den + ((xi * er - xr * ei) / den) * I;
			uu += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
		}
		double tau = 2.0 / uu;          /* unitary for the u actually stored */
		for (int c = j + 1; c < k; c++) {
			double complex *y = W + (size_t)r * c + j;
			double sr = creal(y[0]), si = cimag(y[0]);   /* s = uᴴ y */
			for (int i = 1; i < m; i++) {
				double ur = creal(x[i]), ui = cimag(x[i]), yr = creal(y[i]), yi = cimag(y[i]);
				sr += ur * yr + ui * yi;
				si += ur * yi - ui * yr;
			}
			sr *= tau, si *= tau;
			y[0] -= sr + si * I;
			for (int i = 1; i < m; i++) {
				double ur = creal(x[i]), ui = cimag(x[i]);
				y[i] -= (ur * sr - ui * si) + (ur * si + ui * sr) * I;
			}
		}
		x[0] = -norm * (er + ei * I);
	}
	for (int i = 0; i < k; i++)         /* L(:, i) = conj(R(i, :)) */
		for (int j = 0; j < k; j++)
			L[(size_t)k * i + j] = j >= i ? conj(W[(size_t)r * j + i]) : 0.0;
}

int pn_sigma_small(int ny, int nu, const double *G, double *sv, double *work)
{
	if (ny < 0 || nu < 0 || ((size_t)ny * (size_t)nu > 0 && (G == NULL || sv == NULL)))
		return PN_EARG;
	if (ny == 0 || nu == 0)
		return PN_OK;
	if (!finite_all(G, 2 * (size_t)ny * (size_t)nu))
		return PN_EARG;
	double complex *W = work ? (double complex *)work
	                         : malloc(sizeof(double) * pn_sigma_work_size(ny, nu));
	if (!W)
		return PN_ENOMEM;
	int r, k, rotated = 1;
	load_tall(ny, nu, G, W, &r, &k);
	/* A W whose largest entry is below 2^-400 is scaled up to 1 (rotations of subnormal
	 * columns round at their own scale), one above 2^1000 down to 2^1000 (the reflectors'
	 * |x0| + |x| would overflow); others stay as they are, so that a singular value 1e300
	 * below σ̄ does not land in the subnormals. */
	int exponent = 0;
	if (top_exponent((size_t)r * (size_t)k, W, &exponent) && (exponent < -400 || exponent > 1000)) {
		exponent = exponent < -400 ? exponent : exponent - 1000;
		scale_exact((size_t)r * (size_t)k, W, -exponent);
	} else {
		exponent = 0;
	}
	double complex *L = W + (size_t)r * (size_t)k;
	sort_rows(r, k, W, (double *)(L + (size_t)k * (size_t)k));
	qr_to_lower(r, k, W, L);
	for (int sweep = 0; rotated && sweep < JACOBI_MAX_SWEEPS; sweep++) {
		rotated = 0;
		for (int p = 0; p < k - 1; p++)
			for (int q = p + 1; q < k; q++)
				rotated |= rotate_pair(k, L + (size_t)k * (size_t)p, L + (size_t)k * (size_t)q);
	}
	for (int j = 0; j < k; j++)
		sv[j] = ldexp(norm_of(k, L + (size_t)k * (size_t)j), exponent);
	sort_descending(sv, k);
	if (!finite_all(sv, (size_t)k))
		rotated = 1;   /* never a silent inf: reported as a failure to converge */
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
	double complex *W = work ? (double complex *)work
	                         : malloc(sizeof(double) * pn_sigma_work_size(ny, nu));
	if (!W)
		return PN_ENOMEM;
	double complex *H = W + (size_t)r * k, *v = H + (size_t)k * k, *w = v + k;
	double *d = (double *)(w + k), *e = d + k;
	load_tall(ny, nu, G, W, &r, &k);
	int exponent = 0;
	if (top_exponent((size_t)r * (size_t)k, W, &exponent))
		scale_exact((size_t)r * (size_t)k, W, -exponent);   /* largest component in [0.5, 1) */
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
		free(W);
	return isfinite(*smax) ? PN_OK : PN_ELAPACK;   /* never a silent inf */
}

size_t pn_sigma_work_size(int ny, int nu)
{
	size_t k = (size_t)(ny < nu ? ny : nu), r = (size_t)(ny < nu ? nu : ny);
	return 2 * (r * k + k * k + 4 * k) + r;   /* doubles: enough for both functions */
}
