/* mu_slicot.c — SLICOT's AB13MD (Fan, Tits & Doyle's upper bound of mixed mu) as a source
 * of D-G scalings for pn_mu_upper (PN_MU_METHOD_SLICOT), the cross-check of the own search.
 *
 * AB13MD takes real blocks of size 1 and full complex blocks (its ITYPE 1 and 2): a
 * repeated scalar delta I_r with r > 1 is outside it (PN_EARG here); a complex scalar is a
 * 1 x 1 full block. Its D, G (diagonal) make Z^H D^2 Z + j(G Z - Z^H G) - BOUND^2 D^2 <= 0,
 * i.e. the certificate (BOUND, D^2, G), which the caller then checks: AB13MD's own answer
 * is not trusted (for one 1 x 1 real block it returns 0 whatever Z is, wrong for real Z). */
#include "mu.h"
#include "storage.h"

#include <complex.h>
#include <string.h>

/* The Fortran routine (gfortran calling convention: by reference, string length last). */
extern void ab13md_(const char *fact, const int *n, double complex *z, const int *ldz,
                    const int *m, const int *nblock, const int *itype, double *x,
                    double *bound, double *d, double *g, int *iwork, double *dwork,
                    const int *ldwork, double complex *zwork, const int *lzwork, int *info,
                    size_t fact_len);

static int fits(const pni_mu_layout *L)
{
	for (int k = 0; k < L->m; k++)
		if (L->type[k] != PN_MU_FULL && L->start[k + 1] - L->start[k] != 1)
			return 0;
	return 1;
}

static void sizes(const pni_mu_layout *L, size_t *ldwork, size_t *lzwork, size_t *liwork,
                  size_t *mr)
{
	size_t n = (size_t)L->n, m = (size_t)L->m;
	*mr = m;                  /* at most: a counting-mode layout has no types */
	*ldwork = 2 * n * n * m - n * n + 9 * m * m + n * m + 11 * n + 33 * m - 11;
	*lzwork = 6 * n * n * m + 12 * n * n + 6 * m + 6 * n - 3;
	*liwork = 4 * m > n ? 4 * m : n;
}

/* Work carved by pni_mu_slicot, in the order it carves. */
static void carve(pni_mu_pool *pool, const pni_mu_layout *L, double complex **z, int **nblock,
                  int **itype, int **iwork, double **x, double **d, double **g,
                  double **dwork, double complex **zwork)
{
	size_t ldwork, lzwork, liwork, mr, n = (size_t)L->n, m = (size_t)L->m;
	sizes(L, &ldwork, &lzwork, &liwork, &mr);
	*z = pool_ctake(pool, n * n);
	*nblock = pool_itake(pool, m);
	*itype = pool_itake(pool, m);
	*iwork = pool_itake(pool, liwork);
	*x = pool_take(pool, m + mr);
	*d = pool_take(pool, n);
	*g = pool_take(pool, n);
	*dwork = pool_take(pool, ldwork);
	*zwork = pool_ctake(pool, lzwork);
}

size_t pni_mu_slicot_need(const pni_mu_layout *L)
{
	pni_mu_pool pool = {NULL, 0};
	double complex *z, *zwork;
	int *nblock, *itype, *iwork;
	double *x, *d, *g, *dwork;
	carve(&pool, L, &z, &nblock, &itype, &iwork, &x, &d, &g, &dwork, &zwork);
	return pool.used;
}

int pni_mu_slicot(pni_mu_pool *pool, const pni_mu_layout *L, const double complex *M,
                  double *beta, double complex *D, double complex *G)
{
	if (!fits(L))
		return PN_EARG;
	size_t mark = pool->used, ldwork, lzwork, liwork, mr;
	sizes(L, &ldwork, &lzwork, &liwork, &mr);
	double complex *z, *zwork;
	int *nblock, *itype, *iwork;
	double *x, *d, *g, *dwork;
	carve(pool, L, &z, &nblock, &itype, &iwork, &x, &d, &g, &dwork, &zwork);
	int n = L->n, m = L->m, ld = n > 1 ? n : 1, info = 0;
	int ldw = (int)ldwork, lzw = (int)lzwork;
	memcpy(z, M, sizeof *z * count(n, n));
	for (int k = 0; k < m; k++) {
		nblock[k] = L->start[k + 1] - L->start[k];
		itype[k] = L->type[k] == PN_MU_REAL ? 1 : 2;
	}
	ab13md_("N", &n, z, &ld, &m, nblock, itype, x, beta, d, g, iwork, dwork, &ldw, zwork,
	        &lzw, &info, 1);
	if (info == 0) {
		memset(D, 0, sizeof *D * count(n, n));
		memset(G, 0, sizeof *G * count(n, n));
		for (int i = 0; i < n; i++) {
			D[i * ((size_t)n + 1)] = d[i] * d[i];
			G[i * ((size_t)n + 1)] = g[i];
		}
	}
	pool->used = mark;
	return info == 0 ? PN_OK : info < 0 ? PN_EARG : PN_ELAPACK;
}
