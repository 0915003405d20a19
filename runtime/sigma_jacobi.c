/* sigma_jacobi.c — all the singular values of the small complex matrices a frequency sweep
 * (ny x nu, a few rows and columns), in plain C: no BLAS or LAPACK call, no allocation when
 * the caller gives the workspace, so any number of threads may call it at once.
 *
 * pn_sigma_small: one-sided Jacobi (Hestenes 1958; Demmel and Veselić 1992) preconditioned
 * by QR (Drmač and Veselić 2008): W (G, or Gᵀ when G is wide) = QR by Householder with
 * column pivoting, then the columns of Rᴴ are rotated pairwise until they are mutually
 * orthogonal; the singular values are their norms. Rᴴ is nearly orthogonal already, so
 * about three sweeps do instead of six. Every value is within about 10 eps σ̄ (the
 * rotations' rounding, growing like sqrt(k sweeps)); the small ones keep high relative
 * accuracy where G is well conditioned after scaling its columns or rows, which the QR keeps
 * as it is backward stable by columns, and by rows once they are sorted by size. */
#include "portnet.h"
#include "small_matrix.h"
#include "storage.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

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
		double cosine = sqrt(cr * cr + ci * ci), noise = 8.0 * DBL_TRUE_MIN / fmin(np, nq);
		if (!(cosine > sqrt((double)r) * fmax(DBL_EPSILON, noise)))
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

/* A W whose largest entry is below 2^-400 is scaled up to about 1 (rotations of subnormal
 * columns round at their own scale), one above 2^1000 down to 2^1000 (the reflectors'
 * |x0| + |x| would overflow); others stay as they are, so that a singular value 1e300 below
 * σ̄ does not land in the subnormals. Returns the exponent that undoes the scaling. */
static int scale_into_range(size_t n, double complex *W)
{
	int top;
	if (!top_exponent(n, W, &top))
		return 0;
	int shift = top < -400 ? -top : top > 1000 ? 1000 - top : 0;
	if (shift != 0)
		scale_exact(n, W, shift);
	return -shift;
}

int pn_sigma_small(int ny, int nu, const double *G, double *sv, double *work)
{
	if (ny < 0 || nu < 0 || ((size_t)ny * (size_t)nu > 0 && (G == NULL || sv == NULL)))
		return PN_EARG;
	if (ny == 0 || nu == 0)
		return PN_OK;
	if (!finite_all(G, 2 * (size_t)ny * (size_t)nu))
		return PN_EARG;
	int failed = 0;
	double complex *W = work ? (double complex *)work
	                         : pni_storage_alloc(pn_sigma_work_size(ny, nu), sizeof(double), &failed);
	if (!W)
		return PN_ENOMEM;
	int r, k, rotated = 1;
	load_tall(ny, nu, G, W, &r, &k);
	int exponent = scale_into_range((size_t)r * (size_t)k, W);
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
		pni_storage_free(W);
	return rotated ? PN_ELAPACK : PN_OK;
}

size_t pn_sigma_work_size(int ny, int nu)
{
	size_t k = (size_t)(ny < nu ? ny : nu), r = (size_t)(ny < nu ? nu : ny);
	return 2 * (r * k + k * k + 4 * k) + r;   /* doubles: enough for both functions */
}
