/* fr_direct.c — Gaussian elimination with partial pivoting of jωI − A in the model's own
 * coordinates, for the direct path of the frequency response.
 *
 * Why a third path: the Hessenberg and modal paths first apply an orthogonal (or eigenvector)
 * change of coordinates, which is backward stable only in norm. An entry of G far below the
 * largest, or one whose leading Markov parameters C A^m B vanish structurally (θ from a
 * force: a high-frequency roll-off by cancellation), then carries an error of order
 * eps κ max|G|, which is large relative to the entry itself: 7e-2 at 1 kHz on
 * netlists/pointing_isolator.pn. Elimination on the sparse, physically scaled A keeps those
 * structural zeros and gets every such entry to about 1e-9 of itself (against a long-double
 * solve). Plain C, so that any number of threads may run it. */
#include "fr_direct.h"

#include <math.h>
#include <stddef.h>

static double cabs1(double complex z) { return fabs(creal(z)) + fabs(cimag(z)); }

static void swap(double complex *a, double complex *b)
{
	double complex t = *a;
	*a = *b;
	*b = t;
}

int direct_factor(int n, double complex *Z, int *piv)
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
		for (int i = k + 1; i < n; i++)
			zk[i] *= r;
		for (int j = k + 1; j < n; j++) {
			double complex *zj = Z + (size_t)n * j, u = zj[k];
			if (u != 0.0)
				for (int i = k + 1; i < n; i++)
					zj[i] -= zk[i] * u;
		}
	}
	return singular;
}

void direct_solve(int n, const double complex *LU, const int *piv, double complex *X, int nrhs)
{
	for (int c = 0; c < nrhs; c++) {
		double complex *x = X + (size_t)n * c;
		for (int k = 0; k < n; k++)
			if (piv[k] != k)
				swap(&x[k], &x[piv[k]]);
		for (int k = 0; k < n; k++) {   /* L y = P x, L unit lower */
			const double complex *l = LU + (size_t)n * k;
			double complex xk = x[k];
			if (xk != 0.0)
				for (int i = k + 1; i < n; i++)
					x[i] -= l[i] * xk;
		}
		for (int k = n - 1; k >= 0; k--) {   /* U x = y */
			const double complex *u = LU + (size_t)n * k;
			x[k] /= u[k];
			double complex xk = x[k];
			if (xk != 0.0)
				for (int i = 0; i < k; i++)
					x[i] -= u[i] * xk;
		}
	}
}

void direct_solve_h(int n, const double complex *LU, const int *piv, double complex *x)
{
	for (int k = 0; k < n; k++) {   /* Uᴴ z = x: row k of Uᴴ is conj of column k of U */
		const double complex *u = LU + (size_t)n * k;
		double complex s = x[k];
		for (int i = 0; i < k; i++)
			s -= conj(u[i]) * x[i];
		x[k] = s / conj(u[k]);
	}
	for (int k = n - 1; k >= 0; k--) {   /* Lᴴ w = z, L unit lower */
		const double complex *l = LU + (size_t)n * k;
		double complex s = x[k];
		for (int i = k + 1; i < n; i++)
			s -= conj(l[i]) * x[i];
		x[k] = s;
	}
	for (int k = n - 1; k >= 0; k--)   /* y = Pᵀ w */
		if (piv[k] != k)
			swap(&x[k], &x[piv[k]]);
}
