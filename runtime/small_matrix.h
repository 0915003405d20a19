/* small_matrix.h — complex helpers of the runtime (internal): for the small matrices of
 * sigma_jacobi.c and sigma_max.c (a sweep point's G) loading G tall and exact power-of-two
 * scaling; for them and for the solves of freqresp.c and fr_direct.c the pivot size, and
 * moduli, norms and phases that neither overflow nor lose precision to underflow. */
#ifndef PORTNET_SMALL_MATRIX_H
#define PORTNET_SMALL_MATRIX_H

#include <complex.h>
#include <math.h>
#include <stddef.h>

/* |re| + |im|: the pivot size zgetrf uses (izamax), cheaper than the modulus. */
static inline double cabs1(double complex z) { return fabs(creal(z)) + fabs(cimag(z)); }

/* W (r x k, column-major) from G (ny x nu, interleaved): G itself, or Gᵀ when nu > ny
 * (the transpose has the same singular values and fewer columns). */
static inline void load_tall(int ny, int nu, const double *G, double complex *W, int *r, int *k)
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

static inline int finite_all(const double *a, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

static inline double sum_squares(int n, const double complex *x)
{
	double s = 0.0;
	for (int i = 0; i < n; i++)
		s += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
	return s;
}

/* |z| without overflow or underflow (a phase z / |z| built from an underflowed square is
 * not unit, and a reflector built on it not unitary): plain where the squares are safe. */
static inline double modulus(double complex z)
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
static inline int top_exponent(size_t n, const double complex *W, int *exponent)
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
static inline void scale_exact(size_t n, double complex *W, int shift)
{
	double half = ldexp(1.0, shift / 2), rest = ldexp(1.0, shift - shift / 2);
	for (size_t i = 0; i < n; i++)
		W[i] = (creal(W[i]) * half) * rest + ((cimag(W[i]) * half) * rest) * I;
}

/* The unit phase z / |z| of z != 0 (1 for z = 0), from its parts scaled by the larger: a
 * phase from an underflowed square is not unit, and a reflector built on it not unitary
 * (σ = 1.414 for 1, found so). */
static inline void unit_phase(double complex z, double *er, double *ei)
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
static inline double column_norm(int n, const double complex *x)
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

#endif
