/* worst_split.c — a certified worst-case gain bound by splitting the box (worst_split.h).
 *
 * Why. The D-G upper bound of the runtime (pn_worst_gain_upper) treats each real parameter
 * partly as a complex one; where a lightly damped mode's frequency is uncertain and the
 * frequency of analysis lies inside the range it sweeps, a complex perturbation of that size
 * destabilises the loop and no certificate exists (the bound is inf) although the true worst
 * gain is finite. The worst gain over the box is the largest over any cover of it by sub-boxes,
 * and on a narrower range of the culprit the bound is certified again.
 *
 * A sub-box delta_i = c_i + h_i delta'_i (delta' in [-1, 1]) is the same kind of problem on the
 * re-centred matrix (with C = diag(c_i I), H = diag(h_i I), R = (I - M11 C)^-1):
 *     M'11 = R M11 H,  M'12 = R M12,  M'21 = M21 (I + C R M11) H,  M'22 = M22 + M21 C R M12,
 * so Fu(M, C + H Delta') = Fu(M', Delta'): closing the centre C first is one more LFT (the
 * re-centred matrix is formed in floating point, one LU of order n; its certificate proves the
 * bound of that matrix). Each leaf's bound is certified by pn_worst_gain_upper (it checks every
 * certificate it returns), and the box's bound is the largest over the leaves. The block split is
 * the one with the largest spectral radius of its own diagonal block of M'11 (the parameter whose
 * range alone comes nearest to singularity: the mode it sweeps across the frequency), halved. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "worst_split.h"

typedef struct {
	double *c, *h;    /* per block */
	double bound;
} Leaf;

/* M' of the sub-box (c, h per block) from M: nd + n_out rows, nd + n_in columns. */
static int recentre(int nb, const pn_mu_block *blocks, int n_out, int n_in, const double complex *M, const double *cb,
                    const double *hb, double complex *out, double complex *A, double complex *X, lapack_int *ipiv,
                    double *c, double *h)
{
	int nd = 0;
	for (int b = 0; b < nb; b++)
		for (int q = 0; q < blocks[b].size; q++, nd++)
			c[nd] = cb[b], h[nd] = hb[b];
	int rows = nd + n_out, cols = nd + n_in;
	for (int j = 0; j < nd; j++)
		for (int i = 0; i < nd; i++)
			A[(size_t)j * nd + i] = (i == j) - M[(size_t)j * rows + i] * c[j];
	for (int j = 0; j < cols; j++)   /* X = R [M11 H, M12] */
		for (int i = 0; i < nd; i++)
			X[(size_t)j * nd + i] = M[(size_t)j * rows + i] * (j < nd ? h[j] : 1);
	if (nd && LAPACKE_zgesv(LAPACK_COL_MAJOR, nd, cols, (lapack_complex_double *)A, nd, ipiv,
	                        (lapack_complex_double *)X, nd))
		return PN_ESINGULAR;
	for (int j = 0; j < cols; j++) {
		for (int i = 0; i < nd; i++)
			out[(size_t)j * rows + i] = X[(size_t)j * nd + i];
		for (int i = 0; i < n_out; i++) {   /* M21 (H + C X11) and M22 + M21 C X12 */
			double complex v = M[(size_t)j * rows + nd + i] * (j < nd ? h[j] : 1);
			for (int k = 0; k < nd; k++)
				v += M[(size_t)k * rows + nd + i] * c[k] * X[(size_t)j * nd + k];
			out[(size_t)j * rows + nd + i] = v;
		}
	}
	return 0;
}

/* The block whose own diagonal block of M'11 has the largest spectral radius. */
static int culprit(int nb, const pn_mu_block *blocks, int rows, const double complex *Mp, double complex *B,
                   double complex *ev)
{
	int best = 0, off = 0;
	double rho_best = -1;
	for (int b = 0; b < nb; off += blocks[b].size, b++) {
		int r = blocks[b].size;
		for (int j = 0; j < r; j++)
			for (int i = 0; i < r; i++)
				B[(size_t)j * r + i] = Mp[(size_t)(off + j) * rows + off + i];
		double rho = 0;
		if (!LAPACKE_zgeev(LAPACK_COL_MAJOR, 'N', 'N', r, (lapack_complex_double *)B, r, (lapack_complex_double *)ev,
		                   NULL, 1, NULL, 1))
			for (int i = 0; i < r; i++)
				rho = fmax(rho, cabs(ev[i]));
		if (rho > rho_best)
			rho_best = rho, best = b;
	}
	return best;
}

int worst_split_upper(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in, const double complex *M,
                      int max_leaves, double target, double *gamma, int *n_leaves)
{
	int nd = 0, rmax = 1;
	for (int b = 0; b < n_blocks; b++)
		nd += blocks[b].size, rmax = blocks[b].size > rmax ? blocks[b].size : rmax;
	int rows = nd + n_out, cols = nd + n_in, p = n_out > n_in ? n_out : n_in;
	size_t N = (size_t)(nd + p);
	Leaf *leaf = calloc((size_t)max_leaves + 1, sizeof *leaf);
	double *store = malloc(sizeof *store * 2 * (size_t)n_blocks * (size_t)(max_leaves + 1) + 1);
	double complex *Mp = malloc(sizeof *Mp * (size_t)rows * cols + 1), *A = malloc(sizeof *A * (size_t)nd * nd + 1),
	               *X = malloc(sizeof *X * (size_t)nd * cols + 1), *B = malloc(sizeof *B * (size_t)rmax * rmax + 1),
	               *ev = malloc(sizeof *ev * (size_t)rmax + 1);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)nd + 1);
	double *c = malloc(sizeof *c * (size_t)nd + 1), *h = malloc(sizeof *h * (size_t)nd + 1);
	double *work = malloc(sizeof *work * (pn_worst_work_size(n_blocks, blocks, n_out, n_in) + 1));
	pn_mu_cert cert = {0, malloc(sizeof(double) * 2 * N * N + 1), malloc(sizeof(double) * 2 * N * N + 1)};
	int status = !leaf || !store || !Mp || !A || !X || !B || !ev || !ipiv || !c || !h || !work || !cert.D || !cert.G
	             ? PN_ENOMEM : 0;
	int n = 0;
	if (!status) {
		for (int q = 0; q <= max_leaves; q++)
			leaf[q].c = store + 2 * (size_t)n_blocks * q, leaf[q].h = leaf[q].c + n_blocks;
		for (int b = 0; b < n_blocks; b++)
			leaf[0].c[b] = 0, leaf[0].h[b] = 1;
		leaf[0].bound = INFINITY;   /* the caller's bound of the whole box failed or is too high */
		n = 1;
	}
	while (!status && n < max_leaves) {
		int worst = 0;
		for (int q = 1; q < n; q++)
			worst = leaf[q].bound > leaf[worst].bound ? q : worst;
		if (leaf[worst].bound <= target)
			break;
		status = recentre(n_blocks, blocks, n_out, n_in, M, leaf[worst].c, leaf[worst].h, Mp, A, X, ipiv, c, h);
		if (status)
			break;
		int b = culprit(n_blocks, blocks, rows, Mp, B, ev);
		Leaf *kid[2] = {&leaf[worst], &leaf[n++]};
		double c0 = leaf[worst].c[b], h0 = leaf[worst].h[b] / 2;
		memcpy(kid[1]->c, kid[0]->c, sizeof(double) * (size_t)n_blocks);
		memcpy(kid[1]->h, kid[0]->h, sizeof(double) * (size_t)n_blocks);
		for (int s = 0; s < 2 && !status; s++) {
			kid[s]->c[b] = c0 + (s ? h0 : -h0);
			kid[s]->h[b] = h0;
			status = recentre(n_blocks, blocks, n_out, n_in, M, kid[s]->c, kid[s]->h, Mp, A, X, ipiv, c, h);
			if (status)
				break;
			/* diagonal scalings first (a quarter of the cost); the full ones, from there, only
			 * where those do not reach the target */
			for (int full = 0; full < 2 && !status; full++) {
				pn_mu_opts o = {0};
				o.diagonal = !full;
				o.warm = full && isfinite(kid[s]->bound);
				int pn = pn_worst_gain_upper(n_blocks, blocks, n_out, n_in, (const double *)Mp, &o, &kid[s]->bound, &cert, work);
				if (pn == PN_ECERT)
					kid[s]->bound = INFINITY;
				else
					status = pn;
				if (kid[s]->bound <= target)
					break;
			}
		}
	}
	double g = 0;
	for (int q = 0; q < n; q++)
		g = fmax(g, leaf[q].bound);
	*gamma = status ? INFINITY : g;
	*n_leaves = n;
	free(leaf);
	free(store);
	free(Mp);
	free(A);
	free(X);
	free(B);
	free(ev);
	free(ipiv);
	free(c);
	free(h);
	free(work);
	free(cert.D);
	free(cert.G);
	return status;
}
