/* discrete.c — the discrete model of a continuous one (discrete.h): zero-order hold by the
 * matrix exponential of [A B; 0 0] dt, Tustin by one LU factorisation, and a check of the
 * exponential against an independent long-double reference. Square matrices here are the
 * augmented n x n, n = nx + nu, column-major; the work is O(n^3) and runs once per emitted
 * model (or once per interpolation node), so plain loops suffice. */
#include "discrete.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

/* C = A B, n x n */
static void product(int n, const double *A, const double *B, double *C)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double sum = 0;
			for (int l = 0; l < n; l++)
				sum += A[i + n * l] * B[l + n * j];
			C[i + n * j] = sum;
		}
}

static double norm1(int n, const double *M)
{
	double norm = 0;
	for (int j = 0; j < n; j++) {
		double sum = 0;
		for (int i = 0; i < n; i++)
			sum += fabs(M[i + n * j]);
		norm = fmax(norm, sum);
	}
	return norm;
}

/* M = [A B; 0 0] dt, balanced in place by dgebal (job 'S': powers of two, exact): M becomes
 * D^-1 M D with D = diag(scale). Returns the balanced 1-norm, or -1 if dgebal fails. */
static double augmented(const pn_ss *c, double dt, double *M, double *scale)
{
	int nx = c->nx, n = c->nx + c->nu;
	memset(M, 0, sizeof *M * (size_t)n * (size_t)n);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < nx; i++)
			M[i + n * j] = (j < nx ? c->A[i + nx * j] : c->B[i + nx * (j - nx)]) * dt;
	lapack_int ilo, ihi;
	if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', n, M, n, &ilo, &ihi, scale))
		return -1;
	return norm1(n, M);
}

/* E = e^M in place by scaling, the [13/13] Pade approximant and squaring (Higham 2005,
 * Algorithm 2.3, degree 13 always). W: 6 n^2 doubles of work. Returns 0, or 1 when the
 * denominator is singular or the norm is not finite. */
static int expm(int n, double *M, double norm, double *W)
{
	static const double b[14] = {
		64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
		129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
		40840800.0, 960960.0, 16380.0, 182.0, 1.0};
	static const double theta13 = 5.371920351148152;
	size_t nn = (size_t)n * (size_t)n;
	double *M2 = W, *M4 = W + nn, *M6 = W + 2 * nn, *U = W + 3 * nn, *V = W + 4 * nn, *T = W + 5 * nn;
	if (!isfinite(norm))
		return 1;
	int s = norm > theta13 ? (int)ceil(log2(norm / theta13)) : 0;
	for (size_t i = 0; i < nn; i++)
		M[i] = ldexp(M[i], -s);
	product(n, M, M, M2);
	product(n, M2, M2, M4);
	product(n, M4, M2, M6);
	for (size_t i = 0; i < nn; i++)
		T[i] = b[13] * M6[i] + b[11] * M4[i] + b[9] * M2[i];
	product(n, M6, T, U);
	for (size_t i = 0; i < nn; i++)
		U[i] += b[7] * M6[i] + b[5] * M4[i] + b[3] * M2[i];
	for (int i = 0; i < n; i++)
		U[i + n * i] += b[1];
	product(n, M, U, T);             /* T = U, the odd part */
	for (size_t i = 0; i < nn; i++)
		U[i] = b[12] * M6[i] + b[10] * M4[i] + b[8] * M2[i];
	product(n, M6, U, V);
	for (size_t i = 0; i < nn; i++)
		V[i] += b[6] * M6[i] + b[4] * M4[i] + b[2] * M2[i];
	for (int i = 0; i < n; i++)
		V[i + n * i] += b[0];
	for (size_t i = 0; i < nn; i++) {   /* (V - U) X = V + U */
		M2[i] = V[i] - T[i];
		M[i] = V[i] + T[i];
	}
	lapack_int *pivots = malloc(sizeof *pivots * (size_t)(n + 1));
	int info = pivots ? LAPACKE_dgesv(LAPACK_COL_MAJOR, n, n, M2, n, pivots, M, n) : -1;
	free(pivots);
	if (info)
		return 1;
	for (; s > 0; s--) {
		product(n, M, M, T);
		memcpy(M, T, sizeof *M * nn);
	}
	return 0;
}

static int zoh(const pn_ss *c, double dt, pn_ss *d)
{
	int nx = c->nx, n = c->nx + c->nu;
	size_t nn = (size_t)n * (size_t)n;
	double *M = malloc(sizeof *M * nn * 7 + sizeof *M * (size_t)n + 1), *scale = M + 7 * nn;
	if (!M)
		return -1;
	double norm = augmented(c, dt, M, scale);
	int status = norm < 0 ? -1 : expm(n, M, norm, M + nn);
	for (int j = 0; j < n && !status; j++)       /* e^M = D e^(D^-1 M D) D^-1 */
		for (int i = 0; i < nx; i++) {
			double v = M[i + n * j] * scale[i] / scale[j];
			status |= !isfinite(v);
			if (j < nx)
				d->A[i + nx * j] = v;
			else
				d->B[i + nx * (j - nx)] = v;
		}
	free(M);
	if (!status) {
		memcpy(d->C, c->C, sizeof *c->C * (size_t)c->ny * (size_t)c->nx);
		memcpy(d->D, c->D, sizeof *c->D * (size_t)c->ny * (size_t)c->nu);
	}
	return status;
}

/* E = (I - A dt/2)^-1 applied by one LU of I - A dt/2: Ad = E (I + A dt/2), Bd = E B dt;
 * Cd = C E from the transposed system; Dd = D + Cd B dt/2. */
static int tustin(const pn_ss *c, double dt, pn_ss *d)
{
	int nx = c->nx, nu = c->nu, ny = c->ny, cols = nx + (nu > ny ? nu : ny);
	double *L = malloc(sizeof *L * (size_t)nx * (size_t)(nx + cols) + 1), *R = L + (size_t)nx * (size_t)nx;
	lapack_int *pivots = malloc(sizeof *pivots * (size_t)(nx + 1));
	int status = -1;
	if (!L || !pivots)
		goto out;
	for (int j = 0; j < nx; j++)
		for (int i = 0; i < nx; i++) {
			double half = c->A[i + nx * j] * dt / 2;
			L[i + nx * j] = (i == j) - half;
			R[i + nx * j] = (i == j) + half;
		}
	for (int j = 0; j < nu; j++)
		for (int i = 0; i < nx; i++)
			R[i + nx * (nx + j)] = c->B[i + nx * j] * dt;
	status = 1;
	if (nx && (LAPACKE_dgetrf(LAPACK_COL_MAJOR, nx, nx, L, nx, pivots) ||
	           LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', nx, nx + nu, L, nx, pivots, R, nx)))
		goto out;
	memcpy(d->A, R, sizeof *R * (size_t)nx * (size_t)nx);
	memcpy(d->B, R + (size_t)nx * (size_t)nx, sizeof *R * (size_t)nx * (size_t)nu);
	for (int j = 0; j < ny; j++)         /* E^T Cd^T = C^T: columns of R are rows of C */
		for (int i = 0; i < nx; i++)
			R[i + nx * j] = c->C[j + ny * i];
	if (nx && ny && LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'T', nx, ny, L, nx, pivots, R, nx))
		goto out;
	for (int j = 0; j < nx; j++)
		for (int i = 0; i < ny; i++)
			d->C[i + ny * j] = R[j + nx * i];
	for (int j = 0; j < nu; j++)
		for (int i = 0; i < ny; i++) {
			double sum = c->D[i + ny * j];
			for (int k = 0; k < nx; k++)
				sum += d->C[i + ny * k] * c->B[k + nx * j] * dt / 2;
			d->D[i + ny * j] = sum;
		}
	status = 0;
	for (int k = 0; k < 4 && !status; k++) {
		const double *v[4] = {d->A, d->B, d->C, d->D};
		size_t size[4] = {(size_t)nx * nx, (size_t)nx * nu, (size_t)ny * nx, (size_t)ny * nu};
		for (size_t i = 0; i < size[k]; i++)
			status |= !isfinite(v[k][i]);
	}
out:
	free(L);
	free(pivots);
	return status;
}

int discrete_model(const pn_ss *c, double dt, DiscreteMethod method, pn_ss *d)
{
	if (!(dt > 0) || !isfinite(dt) || d->nx != c->nx || d->nu != c->nu || d->ny != c->ny)
		return -1;
	return method == DISCRETE_TUSTIN ? tustin(c, dt, d) : zoh(c, dt, d);
}

/* ---- the check ------------------------------------------------------------------------------- */

static void product_long(int n, const long double *A, const long double *B, long double *C)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			long double sum = 0;
			for (int l = 0; l < n; l++)
				sum += A[i + n * l] * B[l + n * j];
			C[i + n * j] = sum;
		}
}

/* E = e^M by a degree-16 Taylor series in long double after scaling ||M||_1 below 1/8
 * (truncation below 1e-30), and squaring. */
static int taylor(int n, const double *Mb, double norm, long double *E)
{
	size_t nn = (size_t)n * (size_t)n;
	long double *M = malloc(sizeof *M * nn * 2 + 1), *T = M + nn;
	if (!M)
		return -1;
	int squarings = 0;
	while (ldexp(norm, -squarings) > 0.125)
		squarings++;
	for (size_t i = 0; i < nn; i++) {
		M[i] = ldexpl(Mb[i], -squarings);
		E[i] = 0;
	}
	for (int i = 0; i < n; i++)           /* E = I + M (I + M/2 (I + M/3 (...))) */
		E[i + n * i] = 1;
	for (int k = 16; k >= 1; k--) {
		product_long(n, M, E, T);
		for (int j = 0; j < n; j++)
			for (int i = 0; i < n; i++)
				E[i + n * j] = T[i + n * j] / k + (i == j);
	}
	for (; squarings > 0; squarings--) {
		product_long(n, E, E, T);
		memcpy(E, T, sizeof *E * nn);
	}
	free(M);
	return 0;
}

int discrete_zoh_check(const pn_ss *c, double dt, const pn_ss *d, double *balanced, double *ad, double *bd)
{
	int nx = c->nx, n = c->nx + c->nu;
	size_t nn = (size_t)n * (size_t)n;
	double *M = malloc(sizeof *M * (nn + (size_t)n) + 1), *scale = M + nn;
	long double *E = malloc(sizeof *E * nn + 1);
	int status = -1;
	double norm = M && E ? augmented(c, dt, M, scale) : -1;
	if (norm >= 0 && !taylor(n, M, norm, E)) {
		double err = 0, size = 0, ea = 0, eb = 0, sa = 0, sb = 0;
		for (int j = 0; j < n; j++)
			for (int i = 0; i < nx; i++) {
				double r = (double)(E[i + n * j] * scale[i] / scale[j]);
				double g = j < nx ? d->A[i + nx * j] : d->B[i + nx * (j - nx)];
				err = fmax(err, fabs(g - r) * scale[j] / scale[i]);
				size = fmax(size, fabs(r) * scale[j] / scale[i]);
				if (j < nx) {
					ea = fmax(ea, fabs(g - r));
					sa = fmax(sa, fabs(r));
				} else {
					eb = fmax(eb, fabs(g - r));
					sb = fmax(sb, fabs(r));
				}
			}
		*balanced = size > 0 ? err / size / (DBL_EPSILON / 2 * fmax(1, norm)) : err > 0;
		*ad = sa > 0 ? ea / sa : ea;
		*bd = sb > 0 ? eb / sb : eb;
		status = 0;
	}
	free(M);
	free(E);
	return status;
}
