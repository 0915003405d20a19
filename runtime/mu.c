/* mu.c — the block structures of mu problems, the work they need, and the independent
 * check of a D-G certificate (pn_mu_certify), on which every certified bound rests.
 *
 * The check is deliberately separate from the optimisers (mu_upper.c, mu_worst.c, AB13MD):
 * it forms the left side H of M^H D M + j(G M - M^H G) - beta^2 D from the certificate as
 * given, and proves H <= 0 by one eigenvalue computation with a rounding margin (portnet.h
 * states it). Exact power-of-two congruence scaling S keeps a widely scaled D from
 * swamping the margin: S H S is computed without rounding, and has the inertia of H. */
#include "mu.h"
#include "storage.h"

#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

int pni_mu_layout_make(pni_mu_pool *pool, int n_blocks, const pn_mu_block *blocks, int extra,
                       pni_mu_layout *out)
{
	if (n_blocks < 1 || !blocks || extra < 0)
		return PN_EARG;
	long n = extra;
	for (int k = 0; k < n_blocks; k++) {
		int t = blocks[k].type;
		if ((t != PN_MU_REAL && t != PN_MU_COMPLEX && t != PN_MU_FULL) || blocks[k].size < 1)
			return PN_EARG;
		n += blocks[k].size;
		if (n > PNI_MU_MAX_ORDER)
			return PN_EARG;
	}
	int m = n_blocks + (extra > 0);
	out->n = (int)n;
	out->m = m;
	out->start = pool_itake(pool, (size_t)m + 1);
	out->type = pool_itake(pool, (size_t)m);
	out->block_of = pool_itake(pool, (size_t)n);
	if (!pool->base)
		return PN_OK;
	out->start[0] = 0;
	for (int k = 0; k < m; k++) {
		int size = k < n_blocks ? blocks[k].size : extra;
		out->type[k] = k < n_blocks ? blocks[k].type : PN_MU_FULL;
		out->start[k + 1] = out->start[k] + size;
		for (int i = out->start[k]; i < out->start[k + 1]; i++)
			out->block_of[i] = k;
	}
	return PN_OK;
}

void pni_mu_eig_carve(pni_mu_pool *pool, int n, pni_mu_eig *e)
{
	size_t nn = count(n, n);
	e->n = n;
	e->work = pool_ctake(pool, 2 * (size_t)n + nn + 1);
	e->rwork = pool_take(pool, 1 + 5 * (size_t)n + 2 * nn);
	e->iwork = pool_itake(pool, 3 + 5 * (size_t)n);
}

int pni_mu_eigh(pni_mu_eig *e, int n, double complex *A, double *w, int vectors)
{
	if (n > e->n)
		return PN_EARG;
	size_t nn = count(n, n);
	lapack_int info = LAPACKE_zheevd_work(LAPACK_COL_MAJOR, vectors ? 'V' : 'N', 'U', n, A,
	                                      n, w, e->work, (lapack_int)(2 * (size_t)n + nn + 1),
	                                      e->rwork, (lapack_int)(1 + 5 * (size_t)n + 2 * nn),
	                                      e->iwork, 3 + 5 * n);
	return info == 0 ? PN_OK : info < 0 ? PN_EARG : PN_ELAPACK;
}

int pni_mu_norm2(pni_mu_pool *pool, int rows, int cols, const double complex *A, double *norm)
{
	size_t mark = pool->used;
	int k = rows < cols ? rows : cols;
	double complex *a = pool_ctake(pool, count(rows, cols));
	double *sv = pool_take(pool, (size_t)k);
	double *superb = pool_take(pool, (size_t)k);
	memcpy(a, A, sizeof *a * count(rows, cols));
	lapack_int info = LAPACKE_zgesvd(LAPACK_COL_MAJOR, 'N', 'N', rows, cols, a, rows, sv, NULL,
	                                 1, NULL, 1, superb);
	*norm = k > 0 ? sv[0] : 0.0;
	pool->used = mark;
	return info == 0 ? PN_OK : PN_ELAPACK;
}

int pni_mu_with_work(double *work, size_t need, int (*f)(void *ctx, double *work), void *ctx)
{
	if (work)
		return f(ctx, work);
	int failed = 0;
	double *own = pni_storage_alloc(need ? need : 1, sizeof *own, &failed);
	if (failed)
		return PN_ENOMEM;
	int status = f(ctx, own);
	pni_storage_free(own);
	return status;
}

/* ---- the check ------------------------------------------------------------------------ */

/* The certificate's structure, bit for bit (portnet.h). */
static int structure_ok(const pni_mu_layout *L, const double complex *D, const double complex *G)
{
	int n = L->n;
	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j; i++) {
			double complex d = D[i + (size_t)n * j], g = G[i + (size_t)n * j];
			double complex dt = D[j + (size_t)n * i], gt = G[j + (size_t)n * i];
			int k = L->block_of[i];
			if (k != L->block_of[j]) {
				if (d != 0 || g != 0 || dt != 0 || gt != 0)
					return 0;
				continue;
			}
			if (d != conj(dt) || g != conj(gt))
				return 0;
			if (L->type[k] != PN_MU_REAL && g != 0)
				return 0;
			if (L->type[k] == PN_MU_FULL) {
				double complex d0 = D[L->start[k] * ((size_t)n + 1)];
				if ((i != j && d != 0) || (i == j && d != d0))
					return 0;
			}
		}
	return 1;
}

/* e_i of S = diag(2^-e_i): D_ii scaled into [1/2, 2). */
static void scaling_exponents(int n, const double complex *D, int *e)
{
	for (int i = 0; i < n; i++) {
		int x;
		frexp(creal(D[i * ((size_t)n + 1)]), &x);
		e[i] = x / 2;
	}
}

static double frobenius(int n, const double complex *A)
{
	double s = 0.0;
	for (size_t k = 0; k < count(n, n); k++)
		s += creal(A[k]) * creal(A[k]) + cimag(A[k]) * cimag(A[k]);
	return sqrt(s);
}

/* Work of pni_mu_check: H, a product, the bound matrix, exponents, eigenvalues, zheevd. */
void pni_mu_check_carve(pni_mu_pool *pool, int n)
{
	pni_mu_eig e;
	size_t nn = count(n, n);
	pool_ctake(pool, nn);
	pool_ctake(pool, nn);
	pool_take(pool, 2 * nn);
	pool_itake(pool, (size_t)n);
	pool_take(pool, (size_t)n);
	pni_mu_eig_carve(pool, n, &e);
}

/* The smallest eigenvalue of S D S over D's diagonal blocks, less each block's margin
 * 2 r eps ||S_k D_k S_k||_F: > 0 proves D > 0. H is scratch (n^2). */
static int smallest_eigenvalue(const pni_mu_layout *L, const double complex *D, const int *e,
                               double complex *H, double *w, pni_mu_eig *eig, double *lower)
{
	int n = L->n;
	*lower = INFINITY;
	for (int k = 0; k < L->m; k++) {
		int s = L->start[k], r = L->start[k + 1] - s;
		for (int j = 0; j < r; j++)
			for (int i = 0; i < r; i++)
				H[i + (size_t)r * j] = ldexp(1.0, -e[s + i] - e[s + j]) *
				                       D[(s + i) + (size_t)n * (s + j)];
		double margin = 2.0 * r * DBL_EPSILON * frobenius(r, H);
		int status = pni_mu_eigh(eig, r, H, w, 0);
		if (status)
			return status;
		if (w[0] - margin < *lower)
			*lower = w[0] - margin;
	}
	return PN_OK;
}

/* H = S (M^H D M + j(G M - M^H G) - beta^2 D) S (upper triangle used) and B, the matching
 * entrywise bound S (|M|^T |D| |M| + |G||M| + (|G||M|)^T + beta^2 |D|) S. P is scratch (n^2 complex). */
static void form_lmi(int n, const double complex *M, double beta, const double complex *D,
                     const double complex *G, const int *e, double complex *H, double complex *P,
                     double *B)
{
	size_t nn = count(n, n);
	double *absM = (double *)P + nn;    /* second half of P, once DM is no longer needed */
	for (int j = 0; j < n; j++)         /* P = D M */
		for (int i = 0; i < n; i++) {
			double complex s = 0;
			for (int k = 0; k < n; k++)
				s += D[i + (size_t)n * k] * M[k + (size_t)n * j];
			P[i + (size_t)n * j] = s;
		}
	for (int j = 0; j < n; j++)         /* H = M^H P, upper triangle */
		for (int i = 0; i <= j; i++) {
			double complex s = 0;
			for (int k = 0; k < n; k++)
				s += conj(M[k + (size_t)n * i]) * P[k + (size_t)n * j];
			H[i + (size_t)n * j] = s;
		}
	for (int j = 0; j < n; j++)         /* + j (G M - (G M)^H) - beta^2 D, upper triangle */
		for (int i = 0; i <= j; i++) {
			double complex gm_ij = 0, gm_ji = 0;
			for (int k = 0; k < n; k++) {
				gm_ij += G[i + (size_t)n * k] * M[k + (size_t)n * j];
				gm_ji += G[j + (size_t)n * k] * M[k + (size_t)n * i];
			}
			H[i + (size_t)n * j] += I * (gm_ij - conj(gm_ji)) -
			                        beta * beta * D[i + (size_t)n * j];
		}
	for (size_t k = 0; k < nn; k++)
		absM[k] = cabs(M[k]);
	double *absDM = B + nn;             /* B's second half: |D| |M| */
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double s = 0;
			for (int k = 0; k < n; k++)
				s += cabs(D[i + (size_t)n * k]) * absM[k + (size_t)n * j];
			absDM[i + (size_t)n * j] = s;
		}
	for (int j = 0; j < n; j++)         /* B = |M|^T|D||M| + |G||M| + (|G||M|)^T + beta^2|D| */
		for (int i = 0; i <= j; i++) {
			double s = beta * beta * cabs(D[i + (size_t)n * j]);
			for (int k = 0; k < n; k++)
				s += absM[k + (size_t)n * i] * absDM[k + (size_t)n * j] +
				     cabs(G[i + (size_t)n * k]) * absM[k + (size_t)n * j] +
				     cabs(G[j + (size_t)n * k]) * absM[k + (size_t)n * i];
			B[i + (size_t)n * j] = s;
		}
	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j; i++) {
			double f = ldexp(1.0, -e[i] - e[j]);
			H[i + (size_t)n * j] *= f;
			B[i + (size_t)n * j] *= f;
			H[j + (size_t)n * i] = conj(H[i + (size_t)n * j]);
			B[j + (size_t)n * i] = B[i + (size_t)n * j];
		}
}

static double frobenius_real(int n, const double *B)
{
	double s = 0.0;
	for (size_t k = 0; k < count(n, n); k++)
		s += B[k] * B[k];
	return sqrt(s);
}

/* lambda_max(S H S) + margin at beta: <= 0 proves (LMI). */
static int lmi_excess(int n, const double complex *M, double beta, const double complex *D,
                      const double complex *G, const int *e, double complex *H,
                      double complex *P, double *B, double *w, pni_mu_eig *eig, double *excess)
{
	form_lmi(n, M, beta, D, G, e, H, P, B);
	double margin = 4.0 * (n + 2) * DBL_EPSILON * frobenius_real(n, B) +
	                2.0 * n * DBL_EPSILON * frobenius(n, H);
	int status = pni_mu_eigh(eig, n, H, w, 0);
	*excess = w[n - 1] + margin;
	return status;
}

/* Exponents that equilibrate H itself (Jacobi: S H S with a unit-size diagonal), where H has
 * been formed unscaled into Hs: the better congruence when G dominates D on a block (a real
 * parameter whose worst value is inside its range drives d -> 0 at fixed g, and S from D then
 * blows up the G terms, and the margin with them, by 1 / d). An index whose H_ii is 0 or not
 * finite keeps D's exponent. */
static void equilibrating_exponents(int n, const double complex *Hs, int *e)
{
	for (int i = 0; i < n; i++) {
		double h = fabs(creal(Hs[i * ((size_t)n + 1)]));
		if (h > 0 && isfinite(h)) {
			int x;
			frexp(h, &x);
			e[i] = x / 2;
		}
	}
}

/* The test at one congruence S = diag(2^-e): (LMI) at beta, or at a beta raised by at most
 * the slack (S H(b) S = S H(beta) S - (b^2 - beta^2) S D S: twice the step the eigenvalues
 * ask for, since the margin grows with b too; then the whole test again). PN_OK with
 * *beta_checked, PN_ECERT, or a LAPACK status. */
static int check_scaled(const pni_mu_layout *L, const double complex *M, double beta,
                        const double complex *D, const double complex *G, const int *e,
                        double slack, double complex *H, double complex *P, double *B,
                        double *w, pni_mu_eig *eig, double *beta_checked)
{
	int n = L->n, status;
	double dmin, excess;
	if ((status = smallest_eigenvalue(L, D, e, H, w, eig, &dmin)))
		return status;
	if (!(dmin > 0))
		return PN_ECERT;
	if ((status = lmi_excess(n, M, beta, D, G, e, H, P, B, w, eig, &excess)))
		return status;
	if (excess > 0) {
		double raised = sqrt(beta * beta + 2.0 * excess / dmin);
		if (!(raised <= beta * (1.0 + slack)))
			return PN_ECERT;
		beta = raised;
		if ((status = lmi_excess(n, M, beta, D, G, e, H, P, B, w, eig, &excess)))
			return status;
	}
	if (!(excess <= 0))
		return PN_ECERT;
	*beta_checked = beta;
	return PN_OK;
}

int pni_mu_check(pni_mu_pool *pool, const pni_mu_layout *L, const double complex *M,
                 double beta, const double complex *D, const double complex *G, double slack,
                 double *beta_checked)
{
	int n = L->n;
	size_t nn = count(n, n), mark = pool->used;
	pni_mu_eig eig;
	double complex *H = pool_ctake(pool, nn), *P = pool_ctake(pool, nn);
	double *B = pool_take(pool, 2 * nn);
	int *e = pool_itake(pool, (size_t)n);
	double *w = pool_take(pool, (size_t)n);
	pni_mu_eig_carve(pool, n, &eig);
	*beta_checked = INFINITY;
	int status = PN_ECERT;
	if (!structure_ok(L, D, G))
		goto done;
	/* D > 0 is proven under D's own congruence (its blocks' diagonals near 1) */
	scaling_exponents(n, D, e);
	double dmin;
	if ((status = smallest_eigenvalue(L, D, e, H, w, &eig, &dmin)))
		goto done;
	status = PN_ECERT;
	if (!(dmin > 0))
		goto done;
	/* Any exact power-of-two congruence gives H's inertia: D's first, then H's own. */
	status = check_scaled(L, M, beta, D, G, e, slack, H, P, B, w, &eig, beta_checked);
	if (status != PN_ECERT)
		goto done;
	for (int i = 0; i < n; i++)
		e[i] = 0;
	form_lmi(n, M, beta, D, G, e, H, P, B);
	scaling_exponents(n, D, e);
	equilibrating_exponents(n, H, e);
	status = check_scaled(L, M, beta, D, G, e, slack, H, P, B, w, &eig, beta_checked);
done:
	if (status != PN_OK)
		*beta_checked = INFINITY;
	pool->used = mark;
	return status;
}

/* ---- public entry points ------------------------------------------------------------- */

size_t pni_mu_layout_size(int n_blocks, const pn_mu_block *blocks, int extra,
                          pni_mu_layout *L)
{
	pni_mu_pool count_pool = {NULL, 0};
	if (pni_mu_layout_make(&count_pool, n_blocks, blocks, extra, L))
		return 0;
	return count_pool.used;
}

size_t pni_mu_check_need(int n)
{
	pni_mu_pool check = {NULL, 0};
	pni_mu_check_carve(&check, n);
	return check.used;
}

static int finite_complex(size_t n, const double complex *a)
{
	for (size_t k = 0; k < n; k++)
		if (!isfinite(creal(a[k])) || !isfinite(cimag(a[k])))
			return 0;
	return 1;
}

typedef struct {
	int n_blocks;
	const pn_mu_block *blocks;
	const double *M;
	const pn_mu_cert *cert;
	double *beta_checked;
} certify_call;

static int certify_run(void *ctx, double *work)
{
	certify_call *c = ctx;
	pni_mu_pool pool = {work, 0};
	pni_mu_layout L;
	if (pni_mu_layout_make(&pool, c->n_blocks, c->blocks, 0, &L))
		return PN_EARG;
	return pni_mu_check(&pool, &L, (const double complex *)c->M, c->cert->beta,
	                    (const double complex *)c->cert->D, (const double complex *)c->cert->G,
	                    PN_MU_CERT_SLACK, c->beta_checked);
}

int pn_mu_certify(int n_blocks, const pn_mu_block *blocks, const double *M,
                  const pn_mu_cert *cert, double *beta_checked, double *work)
{
	pni_mu_layout L;
	size_t layout = pni_mu_layout_size(n_blocks, blocks, 0, &L);
	if (!layout || !M || !cert || !cert->D || !cert->G || !beta_checked)
		return PN_EARG;
	*beta_checked = INFINITY;
	size_t need = layout + pni_mu_check_need(L.n), nn = count(L.n, L.n);
	if (!finite_complex(nn, (const double complex *)M) ||
	    !finite_complex(nn, (const double complex *)cert->D) ||
	    !finite_complex(nn, (const double complex *)cert->G) || !isfinite(cert->beta) ||
	    cert->beta < 0)
		return PN_EARG;
	certify_call c = {n_blocks, blocks, M, cert, beta_checked};
	return pni_mu_with_work(work, need, certify_run, &c);
}

/* ---- the room a certificate leaves ------------------------------------------------------ */

typedef struct {
	int n_blocks;
	const pn_mu_block *blocks;
	const double complex *M;
	const pn_mu_cert *cert;
	double beta, *room, *norms;
	int *exponents;
} room_call;

/* ||S A S^s||_F for S = diag(2^-e): s = 1 (S A S), or s = -1 (S^-1 A S). */
static double scaled_frobenius(int n, const double complex *A, const int *e, int inverse_left)
{
	double sum = 0;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double a = cabs(A[i + (size_t)n * j]) * ldexp(1.0, inverse_left ? e[i] - e[j] : -e[i] - e[j]);
			sum += a * a;
		}
	return sqrt(sum);
}

static int room_run(void *ctx, double *work)
{
	room_call *c = ctx;
	pni_mu_pool pool = {work, 0};
	pni_mu_layout L;
	if (pni_mu_layout_make(&pool, c->n_blocks, c->blocks, 0, &L))
		return PN_EARG;
	int n = L.n;
	size_t nn = count(n, n);
	pni_mu_eig eig;
	double complex *H = pool_ctake(&pool, nn), *P = pool_ctake(&pool, nn);
	double *B = pool_take(&pool, 2 * nn), *w = pool_take(&pool, (size_t)n);
	int *e = c->exponents;
	pni_mu_eig_carve(&pool, n, &eig);
	const double complex *D = (const double complex *)c->cert->D, *G = (const double complex *)c->cert->G;
	*c->room = -INFINITY;
	if (!structure_ok(&L, D, G))
		return PN_ECERT;
	double dmin, excess = INFINITY;
	scaling_exponents(n, D, e);
	int status = smallest_eigenvalue(&L, D, e, H, w, &eig, &dmin);
	if (status)
		return status;
	if (!(dmin > 0))
		return PN_ECERT;
	for (int pass = 0; pass < 2 && !(excess < 0); pass++) {
		if (pass) {   /* H's own congruence, as pni_mu_check's second try */
			for (int i = 0; i < n; i++)
				e[i] = 0;
			form_lmi(n, c->M, c->beta, D, G, e, H, P, B);
			scaling_exponents(n, D, e);
			equilibrating_exponents(n, H, e);
		}
		if ((status = lmi_excess(n, c->M, c->beta, D, G, e, H, P, B, w, &eig, &excess)))
			return status;
	}
	*c->room = -excess;
	c->norms[0] = scaled_frobenius(n, D, e, 0);
	c->norms[1] = scaled_frobenius(n, G, e, 0);
	c->norms[2] = scaled_frobenius(n, c->M, e, 1);
	return excess < 0 ? PN_OK : PN_ECERT;
}

int pn_mu_certify_room(int n_blocks, const pn_mu_block *blocks, const double *M, const pn_mu_cert *cert,
                       double beta, double *room, double norms[3], int *exponents, double *work)
{
	pni_mu_layout L;
	size_t layout = pni_mu_layout_size(n_blocks, blocks, 0, &L);
	if (!layout || !M || !cert || !cert->D || !cert->G || !room || !norms || !exponents || !isfinite(beta) || beta < 0)
		return PN_EARG;
	*room = -INFINITY;
	size_t nn = count(L.n, L.n);
	if (!finite_complex(nn, (const double complex *)M) || !finite_complex(nn, (const double complex *)cert->D) ||
	    !finite_complex(nn, (const double complex *)cert->G))
		return PN_EARG;
	room_call c = {n_blocks, blocks, (const double complex *)M, cert, beta, room, norms, exponents};
	return pni_mu_with_work(work, layout + pni_mu_check_need(L.n), room_run, &c);
}
