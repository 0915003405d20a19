/* lfr_reduce.c — a Kalman-type reduction of the delta channels of the n-D system (lfr_internal.h).
 *
 * Read the LFR as the n-D system S = [A B; C D] with inputs [x; w; u] and outputs [x'; z; y],
 * closed by x = (1/s) x', w_i = delta_i z_i. For one block i (r channels), an orthogonal T of
 * size r commutes with delta_i I: the channels w_i' = T^T w_i, z_i' = T^T z_i give the same
 * closed system with the columns S[:, w_i] T and the rows T^T S[z_i, :].
 *  - Columns: with T the right singular vectors of S[:, w_i] (every row: states, all delta
 *    outputs, the outputs), the columns past its rank are zero: those w' reach nothing, and
 *    their z' can be dropped with them ("uncontrollable" directions of the block).
 *  - Rows: with T the left singular vectors of S[z_i, :], the rows past its rank are zero: those
 *    z' are 0 whatever the signals, their w' = delta 0 = 0 ("unobservable").
 * Both repeat over every block until nothing changes (a reduction in one block can make
 * another's columns or rows dependent). The states are kept: they are the nominal model's,
 * already minimal but for structural zeros (docs/MODEL.md §3). Rank: singular values at most
 * tol times the block's largest are zero; tol is stated in docs/ROBUST.md, and the exactness
 * test (tests/unit/test_lfr.c) checks that nothing that matters was removed. */
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "lfr_internal.h"

typedef struct {
	int nx, nd, nu, ny;
	int rows, cols;          /* nx + nd + ny, nx + nd + nu */
	double *S;               /* column-major */
} Nd;

static int nd_from_ss(const pn_ss *s, int nd, Nd *n)
{
	n->nx = s->nx;
	n->nd = nd;
	n->nu = s->nu - nd;
	n->ny = s->ny - nd;
	n->rows = s->nx + s->ny;
	n->cols = s->nx + s->nu;
	n->S = malloc(sizeof(double) * (size_t)n->rows * (size_t)n->cols + 1);
	if (!n->S)
		return PN_ENOMEM;
	for (int j = 0; j < n->cols; j++)
		for (int i = 0; i < n->rows; i++)
			n->S[(size_t)j * n->rows + i] =
			    j < s->nx ? (i < s->nx ? s->A[(size_t)j * s->nx + i] : s->C[(size_t)j * s->ny + (i - s->nx)])
			              : (i < s->nx ? s->B[(size_t)(j - s->nx) * s->nx + i] : s->D[(size_t)(j - s->nx) * s->ny + (i - s->nx)]);
	return 0;
}

static int nd_to_ss(const Nd *n, pn_ss *s)
{
	pn_ss out;
	int status = pn_ss_create(&out, n->nx, n->nd + n->nu, n->nd + n->ny);
	if (status)
		return status;
	for (int j = 0; j < n->cols; j++)
		for (int i = 0; i < n->rows; i++) {
			double v = n->S[(size_t)j * n->rows + i];
			if (j < n->nx && i < n->nx)
				out.A[(size_t)j * n->nx + i] = v;
			else if (j < n->nx)
				out.C[(size_t)j * out.ny + (i - n->nx)] = v;
			else if (i < n->nx)
				out.B[(size_t)(j - n->nx) * n->nx + i] = v;
			else
				out.D[(size_t)(j - n->nx) * out.ny + (i - n->nx)] = v;
		}
	pn_ss_destroy(s);
	*s = out;
	return 0;
}

/* Drops delta channels first + keep .. first + r - 1 (their w column and z row). */
static int drop_channels(Nd *n, int first, int keep, int r)
{
	int gone = r - keep, rows = n->rows - gone, cols = n->cols - gone;
	double *S = malloc(sizeof *S * (size_t)rows * (size_t)cols + 1);
	if (!S)
		return PN_ENOMEM;
	int lo = n->nx + first + keep, hi = n->nx + first + r;   /* the dropped range, in rows and columns */
	for (int j = 0, jj = 0; j < n->cols; j++) {
		if (j >= lo && j < hi)
			continue;
		for (int i = 0, ii = 0; i < n->rows; i++) {
			if (i >= lo && i < hi)
				continue;
			S[(size_t)jj * rows + ii++] = n->S[(size_t)j * n->rows + i];
		}
		jj++;
	}
	free(n->S);
	n->S = S;
	n->rows = rows;
	n->cols = cols;
	n->nd -= gone;
	return 0;
}

/* T (r x r, orthogonal) applied to block [first, first + r): columns S[:, w] T, rows T^T S[z, :]. */
static int transform(Nd *n, int first, int r, const double *T)
{
	int w0 = n->nx + first;
	size_t R = (size_t)n->rows;
	double *tmp = malloc(sizeof *tmp * (size_t)(n->rows > n->cols ? n->rows : n->cols) * (size_t)r + 1);
	if (!tmp)
		return PN_ENOMEM;
	for (int q = 0; q < r; q++)   /* columns */
		for (int i = 0; i < n->rows; i++) {
			double s = 0;
			for (int k = 0; k < r; k++)
				s += n->S[(size_t)(w0 + k) * R + i] * T[(size_t)q * r + k];
			tmp[(size_t)q * R + i] = s;
		}
	for (int q = 0; q < r; q++)
		memcpy(n->S + (size_t)(w0 + q) * R, tmp + (size_t)q * R, sizeof(double) * R);
	for (int j = 0; j < n->cols; j++)   /* rows */
		for (int q = 0; q < r; q++) {
			double s = 0;
			for (int k = 0; k < r; k++)
				s += T[(size_t)q * r + k] * n->S[(size_t)j * R + (size_t)(w0 + k)];
			tmp[(size_t)j * r + q] = s;
		}
	for (int j = 0; j < n->cols; j++)
		for (int q = 0; q < r; q++)
			n->S[(size_t)j * R + (size_t)(w0 + q)] = tmp[(size_t)j * r + q];
	free(tmp);
	return 0;
}

/* One compression of block [first, first + r): its columns (rows = 0) or its rows (rows = 1).
 * *keep receives the rank. */
static int compress(Nd *n, int first, int r, int rows, double tol, int *keep)
{
	int w0 = n->nx + first;
	int m = rows ? r : n->rows, k = rows ? n->cols : r;   /* the m x k matrix taken apart */
	double *X = malloc(sizeof *X * (size_t)m * (size_t)k + 1), *sv = malloc(sizeof *sv * (size_t)r + 1),
	       *sup = malloc(sizeof *sup * (size_t)r + 1), *U = malloc(sizeof *U * (size_t)r * (size_t)r + 1);
	int status = !X || !sv || !sup || !U ? PN_ENOMEM : 0;
	for (int j = 0; !status && j < k; j++)
		for (int i = 0; i < m; i++)
			X[(size_t)j * m + i] = rows ? n->S[(size_t)j * n->rows + (size_t)(w0 + i)]
			                            : n->S[(size_t)(w0 + j) * n->rows + (size_t)i];
	/* columns: the right singular vectors (VT, r x r); rows: the left ones (U, r x r) */
	if (!status && LAPACKE_dgesvd(LAPACK_COL_MAJOR, rows ? 'S' : 'N', rows ? 'N' : 'S', m, k, X, m, sv,
	                              rows ? U : NULL, rows ? r : 1, rows ? NULL : U, rows ? 1 : r, sup))
		status = PN_ELAPACK;
	*keep = r;
	if (!status) {
		int rank = 0, nsv = m < k ? m : k;
		while (rank < nsv && sv[rank] > tol * sv[0])
			rank++;
		*keep = rank;
	}
	if (!status && *keep < r) {
		if (!rows) {   /* VT -> V: T's columns are the right singular vectors */
			for (int a = 0; a < r; a++)
				for (int b = 0; b < a; b++) {
					double t = U[(size_t)b * r + a];
					U[(size_t)b * r + a] = U[(size_t)a * r + b];
					U[(size_t)a * r + b] = t;
				}
		}
		status = transform(n, first, r, U);
		if (!status)
			status = drop_channels(n, first, *keep, r);
	}
	free(X);
	free(sv);
	free(sup);
	free(U);
	return status;
}

int lfr_reduce(pn_ss *sys, LfrBlock *blocks, int n_blocks, int *nd, double tol)
{
	Nd n;
	int status = nd_from_ss(sys, *nd, &n);
	for (int changed = 1; !status && changed;) {
		changed = 0;
		for (int b = 0; b < n_blocks && !status; b++)
			for (int rows = 0; rows < 2 && !status; rows++) {
				int keep, r = blocks[b].rep;
				if (r == 0)
					continue;
				status = compress(&n, blocks[b].offset, r, rows, tol, &keep);
				if (status || keep == r)
					continue;
				changed = 1;
				blocks[b].rep = keep;
				for (int later = b + 1; later < n_blocks; later++)
					blocks[later].offset -= r - keep;
			}
	}
	if (!status) {
		*nd = n.nd;
		status = nd_to_ss(&n, sys);
	}
	free(n.S);
	return status;
}
