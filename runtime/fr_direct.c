/* fr_direct.c — Gaussian elimination with partial pivoting of jωI − A in the model's own
 * coordinates, for the direct path of the frequency response.
 *
 * Why a third path: the Hessenberg and modal paths first apply an orthogonal (or eigenvector)
 * change of coordinates, which is backward stable only in norm. An entry of G far below the
 * largest, or one whose leading Markov parameters C A^m B vanish structurally (θ from a
 * force: a high-frequency roll-off by cancellation), then carries an error of order
 * eps κ max|G|, which is large relative to the entry itself: 7e-2 at 1 kHz on
 * netlists/pointing_isolator.pn. Elimination on the sparse, physically scaled A keeps those
 * structural zeros and, refined once (freqresp.c), gets every such entry within 1e-8 of
 * itself (against a long-double solve). Plain C, so that any number of threads may run it. */
#include "fr_direct.h"
#include "small_matrix.h"

#include <math.h>
#include <stddef.h>

/* y ← y + a x over m entries, in real arithmetic on the interleaved parts: C's complex
 * multiply checks each product for inf and NaN, which cannot arise here. */
static void axpy(int m, double complex a, const double complex *x, double complex *y)
{
	const double *restrict xs = (const double *)x;
	double *restrict ys = (double *)y;
	double ar = creal(a), ai = cimag(a);
	for (int i = 0; i < m; i++) {
		double xr = xs[2 * i], xi = xs[2 * i + 1];
		ys[2 * i] += ar * xr - ai * xi;
		ys[2 * i + 1] += ar * xi + ai * xr;
	}
}

/* Σ conj(u_i) x_i over m entries, in real arithmetic as axpy. */
static double complex dotc(int m, const double complex *u, const double complex *x)
{
	const double *us = (const double *)u, *xs = (const double *)x;
	double sr = 0.0, si = 0.0;
	for (int i = 0; i < m; i++) {
		double ur = us[2 * i], ui = us[2 * i + 1], xr = xs[2 * i], xi = xs[2 * i + 1];
		sr += ur * xr + ui * xi;
		si += ur * xi - ui * xr;
	}
	return sr + si * I;
}

static void swap(double complex *a, double complex *b)
{
	double complex t = *a;
	*a = *b;
	*b = t;
}

int pni_fr_direct_factor(int n, double complex *Z, int *piv, double complex *rpiv)
{
	int singular = 0;
	for (int k = 0; k < n; k++) {
		double complex *zk = Z + (size_t)n * k;
		int p = k;
		for (int i = k + 1; i < n; i++)
			p = cabs1(zk[i]) > cabs1(zk[p]) ? i : p;
		piv[k] = p;
		if (p != k)
			for (int j = 0; j < n; j++)
				swap(&Z[(size_t)n * j + k], &Z[(size_t)n * j + p]);
		if (zk[k] == 0.0) {
			singular = 1;
			continue;
		}
		double complex r = 1.0 / zk[k];
		rpiv[k] = r;
		for (int i = k + 1; i < n; i++)
			zk[i] *= r;
		for (int j = k + 1; j < n; j++) {
			double complex u = Z[(size_t)n * j + k];
			if (u != 0.0)   /* A is sparse: most of U's rows stay short */
				axpy(n - k - 1, -u, zk + k + 1, Z + (size_t)n * j + k + 1);
		}
	}
	return singular;
}

void pni_fr_direct_solve(int n, const double complex *LU, const int *piv, const double complex *rpiv,
                  double complex *X, int nrhs)
{
	for (int c = 0; c < nrhs; c++) {
		double complex *x = X + (size_t)n * c;
		for (int k = 0; k < n; k++)
			if (piv[k] != k)
				swap(&x[k], &x[piv[k]]);
		for (int k = 0; k < n; k++)   /* L y = P x, L unit lower */
			if (x[k] != 0.0)
				axpy(n - k - 1, -x[k], LU + (size_t)n * k + k + 1, x + k + 1);
		for (int k = n - 1; k >= 0; k--) {   /* U x = y */
			x[k] *= rpiv[k];
			if (x[k] != 0.0)
				axpy(k, -x[k], LU + (size_t)n * k, x);
		}
	}
}

void pni_fr_direct_solve_h(int n, const double complex *LU, const int *piv, const double complex *rpiv,
                    double complex *x)
{
	for (int k = 0; k < n; k++)   /* Uᴴ z = x: row k of Uᴴ is conj of column k of U */
		x[k] = (x[k] - dotc(k, LU + (size_t)n * k, x)) * conj(rpiv[k]);
	for (int k = n - 1; k >= 0; k--)   /* Lᴴ w = z, L unit lower */
		x[k] -= dotc(n - k - 1, LU + (size_t)n * k + k + 1, x + k + 1);
	for (int k = n - 1; k >= 0; k--)   /* y = Pᵀ w */
		if (piv[k] != k)
			swap(&x[k], &x[piv[k]]);
}
