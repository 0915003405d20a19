/* mu.h — what mu.c, mu_upper.c, mu_lower.c, mu_slicot.c and mu_worst.c share (internal):
 * the block layout of a structure, the carving of the caller's one work array, and the
 * Hermitian eigensolver wrapper. The public contract is in portnet.h. */
#ifndef PORTNET_MU_H
#define PORTNET_MU_H

#include "portnet.h"

#include <complex.h>
#include <stddef.h>

/* The caller's work array, handed out front to back. With base NULL nothing is written and
 * only used grows: the same carving code then measures the size (pn_*_work_size), so the
 * size and the use cannot drift apart. */
typedef struct {
	double *base;
	size_t used;
} pni_mu_pool;

static inline double *pool_take(pni_mu_pool *p, size_t n)
{
	double *r = p->base ? p->base + p->used : NULL;
	p->used += n;
	return r;
}
static inline double complex *pool_ctake(pni_mu_pool *p, size_t n)
{
	return (double complex *)pool_take(p, 2 * n);
}
static inline int *pool_itake(pni_mu_pool *p, size_t n)
{
	return (int *)pool_take(p, (n * sizeof(int) + sizeof(double) - 1) / sizeof(double));
}

/* A structure as index ranges: block k holds indices start[k] .. start[k+1]-1 and is of
 * type type[k]; block_of[i] is the block of index i. */
typedef struct {
	int n, m;
	int *start, *type, *block_of;
} pni_mu_layout;

/* Largest order accepted (so that every size product fits comfortably). */
#define PNI_MU_MAX_ORDER 2048

/* Validates blocks (types, sizes >= 1, order <= PNI_MU_MAX_ORDER) and carves the layout,
 * with one more PN_MU_FULL block of size extra when extra > 0 (the performance block of a
 * worst-case gain). PN_EARG for an invalid structure. In counting mode (base NULL) only the
 * validation runs and out->n, out->m are set. */
int pni_mu_layout_make(pni_mu_pool *pool, int n_blocks, const pn_mu_block *blocks, int extra,
                       pni_mu_layout *out);

/* The doubles the layout of this structure takes (0 for an invalid one), and L's n, m. */
size_t pni_mu_layout_size(int n_blocks, const pn_mu_block *blocks, int extra,
                          pni_mu_layout *L);
/* The doubles pni_mu_check carves for order n. */
size_t pni_mu_check_need(int n);

/* zheevd's workspace for matrices up to order n, eigenvectors included. */
typedef struct {
	int n;
	double complex *work;
	double *rwork;
	int *iwork;
} pni_mu_eig;

void pni_mu_eig_carve(pni_mu_pool *pool, int n, pni_mu_eig *e);
/* Eigenvalues (ascending) of the Hermitian A (order n <= e->n, upper triangle read, lda n)
 * into w; with vectors != 0, A is overwritten by the orthonormal eigenvectors. PN_ELAPACK
 * when zheevd fails. */
int pni_mu_eigh(pni_mu_eig *e, int n, double complex *A, double *w, int vectors);

/* The certificate check of pn_mu_certify on a layout (work carved from pool), beta raised
 * by at most the relative slack (PN_MU_CERT_SLACK for pn_mu_certify; 0: beta as given). */
void pni_mu_check_carve(pni_mu_pool *pool, int n);
int pni_mu_check(pni_mu_pool *pool, const pni_mu_layout *L, const double complex *M,
                 double beta, const double complex *D, const double complex *G, double slack,
                 double *beta_checked);

/* The D-G search of mu_descent.c. M is nz x nw (leading dimension nz); its first n rows
 * and columns are scaled (the blocks of L), the rest (a performance channel) are not.
 * schur 0: M square, n = nz = nw, the value is lambda_max of the scaled LMI (beta^2);
 * schur 1: the value is the least gamma^2 of the gain LMI (mu_descent.c). */
typedef struct {
	int nz, nw, n;
	int schur;
	const double complex *M;
	const pni_mu_layout *L;
	int max_iter;              /* 0: 300 */
	double stop_below;         /* > 0: stop as soon as the value is below it */
	int warm;                  /* 1: d, h are a previous optimum (skip the coarse stages) */
	const double complex *D0, *G0; /* warm: the previous scalings themselves (n x n, leading
	                              dimension ld0), read instead of d, h; or NULL */
	int ld0;
	int diagonal;              /* 1: diagonal D and G only (no pairs) */
} pni_mu_problem;

size_t pni_mu_descent_need(const pni_mu_problem *P);
/* An Osborne-balanced start d (n entries). */
void pni_mu_descent_start(const pni_mu_problem *P, double *d);
/* From d (> 0) and h (G = diag(d h); h read on real indices), the best scalings found:
 * D and G (n x n each, leading dimension n, block diagonal, exactly Hermitian; both may be
 * NULL), their diagonals' d and h in place, and their value (INFINITY when no point
 * evaluated was feasible). */
int pni_mu_descent(pni_mu_pool *pool, const pni_mu_problem *P, double *d, double *h,
                   double complex *D, double complex *G, double *value);

/* Work that the optimiser of mu_upper.c, the power iteration of mu_lower.c and the AB13MD
 * call of mu_slicot.c carve for a layout (counting-mode measures). */
size_t pni_mu_upper_need(const pni_mu_layout *L);
size_t pni_mu_lower_need(const pni_mu_layout *L);
size_t pni_mu_slicot_need(const pni_mu_layout *L);
/* pn_worst_gain_lower's work for the n x n M11 of L and the n_out x n_in channel (beyond
 * the layout). */
size_t pni_mu_worst_lower_need(const pni_mu_layout *L, int n_out, int n_in);
/* The whole work of pn_worst_gain_upper and _certify, layouts included; 0 when invalid. */
size_t pni_mu_worst_need(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in);

/* pn_mu_upper's SLICOT path: AB13MD's bound and its D, G turned into a certificate (D^2 and
 * G), not yet checked. PN_EARG when the structure does not fit AB13MD. */
int pni_mu_slicot(pni_mu_pool *pool, const pni_mu_layout *L, const double complex *M,
                  double *beta, double complex *D, double complex *G);

/* The largest singular value of the n x n complex A (copied; zgesvd). */
int pni_mu_norm2(pni_mu_pool *pool, int rows, int cols, const double complex *A, double *norm);

/* Runs f with the caller's work, or with a fresh array of need doubles when work is NULL. */
int pni_mu_with_work(double *work, size_t need, int (*f)(void *ctx, double *work), void *ctx);

#endif
