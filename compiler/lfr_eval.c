/* lfr_eval.c — the LFR's frequency response: M(jw) once per frequency, then Fu(M, Delta)(jw)
 * for any number of deltas at the cost of one nd x nd solve each (lfr.h). */
#include <complex.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "lfr.h"

int lfr_eval_m(const Lfr *lfr, double w, double complex *m)
{
	const pn_ss *s = &lfr->sys;
	int nx = s->nx, nu = s->nu, ny = s->ny;
	double complex *Z = malloc(sizeof *Z * (size_t)nx * nx + 1), *X = malloc(sizeof *X * (size_t)nx * nu + 1);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)nx + 1);
	int status = !Z || !X || !ipiv ? PN_ENOMEM : 0;
	if (!status) {
		for (size_t q = 0; q < (size_t)nx * nx; q++)
			Z[q] = -s->A[q];
		for (int i = 0; i < nx; i++)
			Z[(size_t)i * nx + i] += I * w;
		for (size_t q = 0; q < (size_t)nx * nu; q++)
			X[q] = s->B[q];
		if (nx && LAPACKE_zgesv(LAPACK_COL_MAJOR, nx, nu, Z, nx, ipiv, X, nx))
			status = PN_EPOLE;
	}
	for (int j = 0; !status && j < nu; j++)
		for (int i = 0; i < ny; i++) {
			double complex v = s->D[(size_t)j * ny + i];
			for (int k = 0; k < nx; k++)
				v += s->C[(size_t)k * ny + i] * X[(size_t)j * nx + k];
			m[(size_t)j * ny + i] = v;
		}
	free(Z);
	free(X);
	free(ipiv);
	return status;
}

void lfr_expand_delta(const Lfr *lfr, const double *delta_blocks, double *delta_channels)
{
	for (int b = 0; b < lfr->n_blocks; b++)
		for (int k = 0; k < lfr->blocks[b].rep; k++)
			delta_channels[lfr->blocks[b].offset + k] = delta_blocks[b];
}

int lfr_eval_fu(const Lfr *lfr, const double complex *m, const double *delta, int row0, int rows, int col0,
                int cols, double complex *g)
{
	int nd = lfr->nd, ld = lfr->sys.ny;   /* m is (nd + ny) x (nd + nu) */
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			g[(size_t)j * rows + i] = m[(size_t)(nd + col0 + j) * ld + (size_t)(nd + row0 + i)];
	if (nd == 0)
		return 0;
	double complex *K = malloc(sizeof *K * (size_t)nd * nd + 1), *X = malloc(sizeof *X * (size_t)nd * cols + 1);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)nd + 1);
	int status = !K || !X || !ipiv ? PN_ENOMEM : 0;
	if (!status) {
		for (int j = 0; j < nd; j++)   /* K = I - M11 Delta */
			for (int i = 0; i < nd; i++)
				K[(size_t)j * nd + i] = (i == j) - m[(size_t)j * ld + i] * delta[j];
		for (int j = 0; j < cols; j++)
			for (int i = 0; i < nd; i++)
				X[(size_t)j * nd + i] = m[(size_t)(nd + col0 + j) * ld + i];
		if (LAPACKE_zgesv(LAPACK_COL_MAJOR, nd, cols, K, nd, ipiv, X, nd))
			status = PN_ESINGULAR;
	}
	for (int j = 0; !status && j < cols; j++)   /* g += M21 Delta X */
		for (int k = 0; k < nd; k++) {
			double complex dx = delta[k] * X[(size_t)j * nd + k];
			if (dx == 0)
				continue;
			for (int i = 0; i < rows; i++)
				g[(size_t)j * rows + i] += m[(size_t)k * ld + (size_t)(nd + row0 + i)] * dx;
		}
	free(K);
	free(X);
	free(ipiv);
	return status;
}
