/* fr_error.c — error estimates of the fast frequency-response paths (see fr_error.h). */
#include "fr_error.h"

#include "storage.h"

#include <complex.h>
#include <float.h>
#include <math.h>

void pni_fr_moment(int n, int ny, const double *A, const double *B, const double *C, int j,
                   int r, int c, double *value, double *size)
{
	*value = 0.0;
	*size = 0.0;
	for (int i = 0; i < n; i++) {
		double x = B[i + count(n, c)], ax = fabs(x);
		if (j == 1) {
			x = 0.0;
			ax = 0.0;
			for (int l = 0; l < n; l++) {
				double term = A[i + count(n, l)] * B[l + count(n, c)];
				x += term;
				ax += fabs(term);
			}
		}
		*value += C[r + count(ny, i)] * x;
		*size += fabs(C[r + count(ny, i)]) * ax;
	}
}

double pni_fr_hessenberg_eta(int n, int nu, int ny, const double *H, const double *B,
                             const double *C, const double *A0, const double *B0,
                             const double *C0)
{
	double worst = 0.0;
	for (int j = 0; j <= 1; j++)
		for (int c = 0; c < nu; c++)
			for (int r = 0; r < ny; r++) {
				double reduced, size, exact, exact_size;
				pni_fr_moment(n, ny, H, B, C, j, r, c, &reduced, &size);
				pni_fr_moment(n, ny, A0, B0, C0, j, r, c, &exact, &exact_size);
				double defect = fabs(reduced - exact) - 4.0 * n * DBL_EPSILON * (size + exact_size);
				if (size > 0.0 && defect / size > worst)
					worst = defect / size;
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
