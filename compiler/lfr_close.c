/* lfr_close.c — the state matrix of the LFR closed at one point of the box (lfr_close.h).
 * With w = Delta z and z = C_z x + D_zw w (inputs aside): w = Delta V x where
 * (I - D_zw Delta) V = C_z, so x' = (A + B_w Delta V) x: the same closure as Fu, exactly,
 * without the input and output parts. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lfr_close.h"

int lfr_close_state(const Lfr *l, const double *dc, double *a)
{
	const pn_ss *s = &l->sys;
	int nx = s->nx, nd = l->nd, ny = s->ny;
	memcpy(a, s->A, sizeof *a * (size_t)nx * (size_t)nx);
	if (!nd || !nx)
		return 0;
	double *f = malloc(sizeof *f * (size_t)nd * nd), *v = malloc(sizeof *v * (size_t)nd * nx);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)nd);
	int status = !f || !v || !ipiv ? PN_ENOMEM : 0;
	for (int j = 0; !status && j < nd; j++)    /* F = I - D_zw Delta */
		for (int i = 0; i < nd; i++)
			f[(size_t)j * nd + i] = (i == j) - s->D[(size_t)j * ny + i] * dc[j];
	for (int j = 0; !status && j < nx; j++)    /* V = C_z */
		for (int i = 0; i < nd; i++)
			v[(size_t)j * nd + i] = s->C[(size_t)j * ny + i];
	double norm = 0;
	for (int j = 0; !status && j < nd; j++) {
		double c = 0;
		for (int i = 0; i < nd; i++)
			c += fabs(f[(size_t)j * nd + i]);
		norm = c > norm ? c : norm;
	}
	double rcond = 0;
	if (!status && (LAPACKE_dgetrf(LAPACK_COL_MAJOR, nd, nd, f, nd, ipiv) ||
	                LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', nd, f, nd, norm, &rcond) || rcond < PN_RCOND_TOL))
		status = PN_ESINGULAR;
	if (!status && LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', nd, nx, f, nd, ipiv, v, nd))
		status = PN_ESINGULAR;
	for (int j = 0; !status && j < nx; j++)    /* A += B_w Delta V */
		for (int q = 0; q < nd; q++) {
			double c = dc[q] * v[(size_t)j * nd + q];
			if (c == 0)
				continue;
			for (int i = 0; i < nx; i++)
				a[(size_t)j * nx + i] += s->B[(size_t)q * nx + i] * c;
		}
	free(f);
	free(v);
	free(ipiv);
	return status;
}

int lfr_close_modes(const Lfr *l, const double *dc, pn_mode *modes, int *count)
{
	int nx = l->sys.nx;
	*count = 0;
	pn_ss a = {nx, 0, 0, malloc(sizeof(double) * (size_t)nx * (size_t)nx + 1), NULL, NULL, NULL};
	if (!a.A)
		return PN_ENOMEM;
	int status = lfr_close_state(l, dc, a.A);
	if (!status)
		status = pn_modes(&a, modes, count);
	free(a.A);
	return status;
}
