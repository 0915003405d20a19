/* fr_error.c — error estimates of the fast frequency-response paths (see fr_error.h). */
#include "fr_error.h"

#include "storage.h"

#include <complex.h>
#include <float.h>
#include <math.h>

void pni_fr_moment(int n, int ny, const double *A, const double *B, const double *C, int j,
                   int c, double *x, double *ax, double *value, double *size)
{
	const double *b = B + count(n, c);
	for (int i = 0; i < n; i++) {
		x[i] = j == 1 ? 0.0 : b[i];
		ax[i] = fabs(x[i]);
	}
	for (int l = 0; j == 1 && l < n; l++)   /* A b column by column, and |A| |b| */
		for (int i = 0; i < n; i++) {
			double term = A[i + count(n, l)] * b[l];
			x[i] += term;
			ax[i] += fabs(term);
		}
	for (int r = 0; r < ny; r++) {
		value[r] = 0.0;
		size[r] = 0.0;
		for (int i = 0; i < n; i++) {
			value[r] += C[r + count(ny, i)] * x[i];
			size[r] += fabs(C[r + count(ny, i)]) * ax[i];
		}
	}
}

double pni_fr_hessenberg_eta(int n, int nu, int ny, const double *H, const double *B,
                             const double *C, const double *A0, const double *B0,
                             const double *C0, double *work)
{
	double *x = work, *ax = work + n;
	double *reduced = work + 2 * (size_t)n, *size = reduced + ny;
	double *exact = size + ny, *exact_size = exact + ny;
	double worst = 0.0;
	for (int j = 0; j <= 1; j++)
		for (int c = 0; c < nu; c++) {
			pni_fr_moment(n, ny, H, B, C, j, c, x, ax, reduced, size);
			pni_fr_moment(n, ny, A0, B0, C0, j, c, x, ax, exact, exact_size);
			for (int r = 0; r < ny; r++) {
				double defect = fabs(reduced[r] - exact[r])
				                - 4.0 * n * DBL_EPSILON * (size[r] + exact_size[r]);
				if (size[r] > 0.0 && defect / size[r] > worst)
					worst = defect / size[r];
			}
		}
	return worst;
}

double pni_fr_output_error(int n, int nu, int ny, const double *C, const double complex *X,
                           const double *D, double eta)
{
	double largest = 0.0;
	for (int c = 0; c < nu; c++)
		for (int r = 0; r < ny; r++) {
			double sum = fabs(D[r + count(ny, c)]);
			for (int l = 0; l < n; l++) {
				double complex x = X[l + count(n, c)];
				sum += fabs(C[r + count(ny, l)]) * (fabs(creal(x)) + fabs(cimag(x)));
			}
			largest = sum > largest ? sum : largest;
		}
	return PNI_FR_ERROR_SAFETY * (eta + sqrt((double)n) * DBL_EPSILON) * largest;
}
