/* ss.c — state-space containers and algebra: create/destroy/copy, block-diagonal append,
 * partial channel inversion (docs/MODEL.md §1) and the linear-fractional closure of a block
 * diagram (docs/MODEL.md §5). Dense products are small loops (cblas is not guaranteed);
 * factorisations and condition numbers are LAPACKE (dgetrf, dgecon, dgetrs). */
#include "portnet.h"
#include "storage.h"

#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

/* LAPACKE reports its own allocation failures with these codes; any other negative info
 * on sizes we have validated means its NaN check rejected an input matrix. */
static int from_lapack(lapack_int info)
{
	if (info == LAPACK_WORK_MEMORY_ERROR || info == LAPACK_TRANSPOSE_MEMORY_ERROR)
		return PN_ENOMEM;
	return info < 0 ? PN_EARG : PN_OK;
}

static int ld(int rows) { return rows > 0 ? rows : 1; }

/* A matrix of positive size must exist; an empty one may be NULL. */
static int matrix_ok(const double *m, int rows, int cols)
{
	return rows >= 0 && cols >= 0 && (m != NULL || rows == 0 || cols == 0);
}

static int ss_ok(const pn_ss *s)
{
	return s != NULL && matrix_ok(s->A, s->nx, s->nx) && matrix_ok(s->B, s->nx, s->nu)
	       && matrix_ok(s->C, s->ny, s->nx) && matrix_ok(s->D, s->ny, s->nu);
}

/* m + off, except that an empty (NULL) matrix stays NULL: NULL + 0 is undefined. */
static double *offset(double *m, size_t off) { return m ? m + off : m; }
static const double *coffset(const double *m, size_t off) { return m ? m + off : m; }

/* Z (m x n, ldz) += X (m x k, ldx) * Y (k x n, ldy). */
static void mul_add(int m, int n, int k, const double *X, int ldx, const double *Y, int ldy,
                    double *Z, int ldz)
{
	for (int j = 0; j < n; j++)
		for (int p = 0; p < k; p++) {
			double y = Y[p + (size_t)ldy * j];
			if (y == 0.0)
				continue;
			for (int i = 0; i < m; i++)
				Z[i + (size_t)ldz * j] += X[i + (size_t)ldx * p] * y;
		}
}

/* dst (rows x cols, ldd) = src (rows x cols, lds). */
static void copy_block(int rows, int cols, const double *src, int lds, double *dst, int ldd)
{
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			dst[i + (size_t)ldd * j] = src[i + (size_t)lds * j];
}

int pn_ss_create(pn_ss *sys, int nx, int nu, int ny)
{
	if (sys == NULL)
		return PN_EARG;
	memset(sys, 0, sizeof *sys);
	if (nx < 0 || nu < 0 || ny < 0)
		return PN_EARG;
	int failed = 0;
	sys->A = pni_storage_alloc(count(nx, nx), sizeof(double), &failed);
	sys->B = pni_storage_alloc(count(nx, nu), sizeof(double), &failed);
	sys->C = pni_storage_alloc(count(ny, nx), sizeof(double), &failed);
	sys->D = pni_storage_alloc(count(ny, nu), sizeof(double), &failed);
	if (failed) {
		pn_ss_destroy(sys);
		return PN_ENOMEM;
	}
	sys->nx = nx;
	sys->nu = nu;
	sys->ny = ny;
	return PN_OK;
}

void pn_ss_destroy(pn_ss *sys)
{
	if (sys == NULL)
		return;
	pni_storage_free(sys->A);
	pni_storage_free(sys->B);
	pni_storage_free(sys->C);
	pni_storage_free(sys->D);
	memset(sys, 0, sizeof *sys);
}

int pn_ss_copy(pn_ss *dst, const pn_ss *src)
{
	if (dst == NULL || !ss_ok(src))
		return PN_EARG;
	int status = pn_ss_create(dst, src->nx, src->nu, src->ny);
	if (status)
		return status;
	copy_block(src->nx, src->nx, src->A, src->nx, dst->A, src->nx);
	copy_block(src->nx, src->nu, src->B, src->nx, dst->B, src->nx);
	copy_block(src->ny, src->nx, src->C, src->ny, dst->C, src->ny);
	copy_block(src->ny, src->nu, src->D, src->ny, dst->D, src->ny);
	return PN_OK;
}

int pn_ss_append(pn_ss *out, const pn_ss *a, const pn_ss *b)
{
	if (out == NULL || !ss_ok(a) || !ss_ok(b))
		return PN_EARG;
	pn_ss s;
	int status = pn_ss_create(&s, a->nx + b->nx, a->nu + b->nu, a->ny + b->ny);
	if (status) {
		memset(out, 0, sizeof *out);
		return status;
	}
	/* The b blocks start at row/column offsets (a->nx, a->nu, a->ny). */
	copy_block(a->nx, a->nx, a->A, a->nx, s.A, s.nx);
	copy_block(b->nx, b->nx, b->A, b->nx, offset(s.A, a->nx + count(s.nx, a->nx)), s.nx);
	copy_block(a->nx, a->nu, a->B, a->nx, s.B, s.nx);
	copy_block(b->nx, b->nu, b->B, b->nx, offset(s.B, a->nx + count(s.nx, a->nu)), s.nx);
	copy_block(a->ny, a->nx, a->C, a->ny, s.C, s.ny);
	copy_block(b->ny, b->nx, b->C, b->ny, offset(s.C, a->ny + count(s.ny, a->nx)), s.ny);
	copy_block(a->ny, a->nu, a->D, a->ny, s.D, s.ny);
	copy_block(b->ny, b->nu, b->D, b->ny, offset(s.D, a->ny + count(s.ny, a->nu)), s.ny);
	*out = s;
	return PN_OK;
}

/* LU-factors the n x n matrix a in place and estimates its 1-norm reciprocal condition
 * number. An exactly singular matrix (dgetrf info > 0) gets rcond = 0 and status 0: the
 * caller decides what a small rcond means. */
static int lu_rcond(int n, double *a, lapack_int *ipiv, double *rcond)
{
	if (n == 0) {
		*rcond = 1.0;   /* the empty matrix is its own well-conditioned inverse */
		return PN_OK;
	}
	double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', n, n, a, ld(n));
	lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, a, ld(n), ipiv);
	if (info > 0 || anorm == 0.0) {
		*rcond = 0.0;
		return from_lapack(info > 0 ? 0 : info);
	}
	if (info < 0)
		return from_lapack(info);
	return from_lapack(LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', n, a, ld(n), anorm, rcond));
}

/* Indices must be in range and distinct: a channel pairs k different inputs with k
 * different outputs. Quadratic, but k is a port count and this needs no allocation. */
static int indices_ok(const int *idx, int k, int limit)
{
	if (k > 0 && idx == NULL)
		return 0;
	for (int i = 0; i < k; i++) {
		if (idx[i] < 0 || idx[i] >= limit)
			return 0;
		for (int j = 0; j < i; j++)
			if (idx[j] == idx[i])
				return 0;
	}
	return 1;
}

/* With S = -D22^-1 [C2, D2*] (D2* = rows out_idx of D, its in_idx[p] column replaced by
 * -e_p), the old inputs are u = T [x; v] in the new inputs v: row j of T is e_j of v for
 * a kept input, row p of S for u2_p. This writes X' = X + Mu(:,in) Sx and
 * U' = Mu with the in_idx columns zeroed + Mu(:,in) Sv, for (X, Mu) = (A, B) or (C, D). */
static void substitute(int rows, int nx, int nu, const double *X, const double *Mu,
                       const int *in_idx, int k, const double *S, double *Xout, double *Uout)
{
	if (rows == 0)
		return;
	copy_block(rows, nx, X, rows, Xout, rows);
	copy_block(rows, nu, Mu, rows, Uout, rows);
	for (int p = 0; p < k; p++)
		memset(Uout + count(rows, in_idx[p]), 0, sizeof(double) * (size_t)rows);
	for (int p = 0; p < k; p++) {
		const double *col = Mu + count(rows, in_idx[p]);
		/* col times row p of S: one rank-one update per inverted input. */
		mul_add(rows, nx, 1, col, rows, S + p, k, Xout, rows);
		mul_add(rows, nu, 1, col, rows, S + p + count(k, nx), k, Uout, rows);
	}
}

/* Builds D22 and the right-hand side [C2, D2*] described above substitute(). */
static void gather_channel(const pn_ss *sys, const int *in_idx, const int *out_idx, int k,
                           double *D22, double *rhs)
{
	for (int p = 0; p < k; p++)
		for (int q = 0; q < k; q++)
			D22[p + count(k, q)] = sys->D[out_idx[p] + count(sys->ny, in_idx[q])];
	for (int p = 0; p < k; p++) {
		for (int j = 0; j < sys->nx; j++)
			rhs[p + count(k, j)] = sys->C[out_idx[p] + count(sys->ny, j)];
		for (int j = 0; j < sys->nu; j++)
			rhs[p + count(k, sys->nx + j)] = sys->D[out_idx[p] + count(sys->ny, j)];
	}
	for (int q = 0; q < k; q++)
		for (int p = 0; p < k; p++)
			rhs[p + count(k, sys->nx + in_idx[q])] = p == q ? -1.0 : 0.0;
}

/* S = -D22^-1 rhs, after the rcond check; S overwrites rhs. */
static int solve_channel(int k, int ncols, double *D22, double *rhs, double *rcond)
{
	int failed = 0;
	lapack_int *ipiv = pni_storage_alloc((size_t)k, sizeof *ipiv, &failed);
	if (failed)
		return PN_ENOMEM;
	int status = lu_rcond(k, D22, ipiv, rcond);
	if (status == PN_OK && *rcond < PN_RCOND_TOL)
		status = PN_ESINGULAR;
	if (status == PN_OK)
		status = from_lapack(LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', k, ncols, D22, k, ipiv,
		                                    rhs, k));
	pni_storage_free(ipiv);
	for (size_t i = 0; status == PN_OK && i < count(k, ncols); i++)
		rhs[i] = -rhs[i];
	return status;
}

static void place_inverted_outputs(pn_ss *out, const int *out_idx, int k, const double *S)
{
	for (int p = 0; p < k; p++) {
		for (int j = 0; j < out->nx; j++)
			out->C[out_idx[p] + count(out->ny, j)] = S[p + count(k, j)];
		for (int j = 0; j < out->nu; j++)
			out->D[out_idx[p] + count(out->ny, j)] = S[p + count(k, out->nx + j)];
	}
}

int pn_ss_invert_channels(const pn_ss *sys, const int *in_idx, const int *out_idx, int k,
                          pn_ss *out, double *rcond)
{
	double rc = 0.0;
	if (rcond)
		*rcond = 0.0;
	if (out == NULL || !ss_ok(sys) || k < 0 || k > sys->nu || k > sys->ny
	    || !indices_ok(in_idx, k, sys->nu) || !indices_ok(out_idx, k, sys->ny))
		return PN_EARG;
	memset(out, 0, sizeof *out);
	if (k == 0) {
		if (rcond)
			*rcond = 1.0;
		return pn_ss_copy(out, sys);
	}
	int ncols = sys->nx + sys->nu;
	int failed = 0;
	double *D22 = pni_storage_alloc(count(k, k), sizeof(double), &failed);
	double *S = pni_storage_alloc(count(k, ncols), sizeof(double), &failed);
	pn_ss res = {0};
	int status = failed ? PN_ENOMEM : PN_OK;
	if (status == PN_OK) {
		gather_channel(sys, in_idx, out_idx, k, D22, S);
		status = solve_channel(k, ncols, D22, S, &rc);
	}
	if (status == PN_OK)
		status = pn_ss_create(&res, sys->nx, sys->nu, sys->ny);
	if (status == PN_OK) {
		substitute(sys->nx, sys->nx, sys->nu, sys->A, sys->B, in_idx, k, S, res.A, res.B);
		substitute(sys->ny, sys->nx, sys->nu, sys->C, sys->D, in_idx, k, S, res.C, res.D);
		place_inverted_outputs(&res, out_idx, k, S);
		*out = res;
	}
	pni_storage_free(D22);
	pni_storage_free(S);
	if (rcond)
		*rcond = rc;
	return status;
}

/* The well-posedness measure of the loop: dgecon's rcond of E = I - D M, times
 * ||E||_1 / max(1, ||D M||_1). Plain rcond is scale-invariant, so it would accept
 * E = eps * I (a loop gain of one up to rounding); this measure is 1/(||E^-1|| ||DM||),
 * the sensitivity of the loop solution to relative perturbations of the loop gain. */
static int loop_factor(int ny, const double *DM, double *E, lapack_int *ipiv, double *rcond)
{
	for (int j = 0; j < ny; j++)
		for (int i = 0; i < ny; i++)
			E[i + count(ny, j)] = (i == j) - DM[i + count(ny, j)];
	double gain = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', ny, ny, DM, ld(ny));
	double enorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', ny, ny, E, ld(ny));
	int status = lu_rcond(ny, E, ipiv, rcond);
	if (status == PN_OK && ny > 0)
		*rcond *= enorm / (gain > 1.0 ? gain : 1.0);
	return status;
}

/* The closed-loop matrices once Y = (I - D M)^-1 [C, D N] is known (docs/MODEL.md §5);
 * BM (nx x ny) is workspace for B M. */
static void close_loop(const pn_ss *sys, const double *M, const double *N, const double *P,
                       const double *Q, int nw, int nz, const double *Y, double *BM,
                       pn_ss *res)
{
	int nx = sys->nx, nu = sys->nu, ny = sys->ny;
	const double *Yw = coffset(Y, count(ny, nx));
	copy_block(nx, nx, sys->A, nx, res->A, nx);
	mul_add(nx, nw, nu, sys->B, nx, N, nu, res->B, nx);
	mul_add(nx, ny, nu, sys->B, nx, M, nu, BM, nx);
	mul_add(nx, nx, ny, BM, nx, Y, ny, res->A, nx);
	mul_add(nx, nw, ny, BM, nx, Yw, ny, res->B, nx);
	copy_block(nz, nw, Q, nz, res->D, nz);
	mul_add(nz, nx, ny, P, nz, Y, ny, res->C, nz);
	mul_add(nz, nw, ny, P, nz, Yw, ny, res->D, nz);
}

static int wiring_ok(const pn_ss *sys, const double *M, const double *N, const double *P,
                     const double *Q, int nw, int nz)
{
	return ss_ok(sys) && nw >= 0 && nz >= 0 && matrix_ok(M, sys->nu, sys->ny)
	       && matrix_ok(N, sys->nu, nw) && matrix_ok(P, nz, sys->ny) && matrix_ok(Q, nz, nw);
}

int pn_ss_interconnect(const pn_ss *sys, const double *M, const double *N, const double *P,
                       const double *Q, int nw, int nz, pn_ss *out, double *rcond)
{
	double rc = 0.0;
	if (rcond)
		*rcond = 0.0;
	if (out == NULL || !wiring_ok(sys, M, N, P, Q, nw, nz))
		return PN_EARG;
	memset(out, 0, sizeof *out);
	int nx = sys->nx, nu = sys->nu, ny = sys->ny;
	int failed = 0;
	double *DM = pni_storage_alloc(count(ny, ny), sizeof(double), &failed);
	double *E = pni_storage_alloc(count(ny, ny), sizeof(double), &failed);
	double *Y = pni_storage_alloc(count(ny, nx + nw), sizeof(double), &failed);
	double *BM = pni_storage_alloc(count(nx, ny), sizeof(double), &failed);
	lapack_int *ipiv = pni_storage_alloc((size_t)ld(ny), sizeof *ipiv, &failed);
	pn_ss res = {0};
	int status = failed ? PN_ENOMEM : PN_OK;
	if (status == PN_OK) {
		mul_add(ny, ny, nu, sys->D, ny, M, nu, DM, ny);
		status = loop_factor(ny, DM, E, ipiv, &rc);
	}
	if (status == PN_OK && rc < PN_RCOND_TOL)
		status = PN_EILLPOSED;
	if (status == PN_OK && ny > 0 && nx + nw > 0) {
		copy_block(ny, nx, sys->C, ny, Y, ny);
		mul_add(ny, nw, nu, sys->D, ny, N, nu, Y + count(ny, nx), ny);
		status = from_lapack(LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', ny, nx + nw, E, ny, ipiv,
		                                    Y, ny));
	}
	if (status == PN_OK)
		status = pn_ss_create(&res, nx, nw, nz);
	if (status == PN_OK) {
		close_loop(sys, M, N, P, Q, nw, nz, Y, BM, &res);
		*out = res;
	}
	pni_storage_free(DM);
	pni_storage_free(E);
	pni_storage_free(Y);
	pni_storage_free(BM);
	pni_storage_free(ipiv);
	if (rcond)
		*rcond = rc;
	return status;
}
