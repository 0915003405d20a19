/* chebyshev.c — piecewise Chebyshev interpolation (chebyshev.h). Interpolation at the
 * points of the first kind, cos(pi (j + 1/2) / (N + 1)), is within a factor
 * 2 + (2/pi) log(N + 1) of the best polynomial approximation, and the coefficients come from
 * a discrete cosine sum; emit-c measures the error it leaves against fresh evaluations. */
#include "chebyshev.h"

#include <math.h>
#include <stddef.h>

static const double pi = 3.14159265358979323846;

/* The piece holding t, and t mapped to [-1, 1] on it. */
static int piece_of(const ChebyshevFit *fit, double t, double *x)
{
	double width = (fit->hi - fit->lo) / fit->pieces;
	int piece = width > 0 ? (int)floor((t - fit->lo) / width) : 0;
	piece = piece < 0 ? 0 : piece >= fit->pieces ? fit->pieces - 1 : piece;
	double a = fit->lo + piece * width;
	*x = width > 0 ? 2 * (t - a) / width - 1 : 0;
	*x = *x < -1 ? -1 : *x > 1 ? 1 : *x;
	return piece;
}

int chebyshev_fit(ChebyshevFn f, void *context, ChebyshevFit *fit, double *values)
{
	int n = fit->degree + 1, m = fit->m;
	double width = (fit->hi - fit->lo) / fit->pieces;
	for (int piece = 0; piece < fit->pieces; piece++) {
		double a = fit->lo + piece * width;
		for (int j = 0; j < n; j++) {
			double x = cos(pi * (j + 0.5) / n);
			int status = f(context, a + (x + 1) * width / 2, values + (size_t)m * (size_t)j);
			if (status)
				return status;
		}
		for (int e = 0; e < m; e++)
			for (int k = 0; k < n; k++) {
				double sum = 0;
				for (int j = 0; j < n; j++)
					sum += values[(size_t)m * (size_t)j + (size_t)e] * cos(pi * k * (j + 0.5) / n);
				fit->coef[((size_t)piece * (size_t)m + (size_t)e) * (size_t)n + (size_t)k] = (k ? 2.0 : 1.0) / n * sum;
			}
	}
	return 0;
}

/* The sum of c_k T_k(x) with T_0 .. T_N formed once by T_k+1 = 2 x T_k - T_k-1 (each within
 * a few ulps of a number of magnitude at most 1 on [-1, 1]): the entries are then independent
 * dot products, which pipeline, where Clenshaw's recurrence is a chain of dependent steps
 * per entry. The generated code (compiler/templates/step.c) sums the same way. */
void chebyshev_eval(const ChebyshevFit *fit, double t, double *out)
{
	double x, T[64];
	int piece = piece_of(fit, t, &x), n = fit->degree + 1;
	T[0] = 1;
	T[1] = x;
	for (int k = 2; k < n && k < 64; k++)
		T[k] = 2 * x * T[k - 1] - T[k - 2];
	for (int e = 0; e < fit->m; e++) {
		const double *c = fit->coef + ((size_t)piece * (size_t)fit->m + (size_t)e) * (size_t)n;
		double sum = 0;
		for (int k = 0; k < n; k++)
			sum += c[k] * T[k];
		out[e] = sum;
	}
}
