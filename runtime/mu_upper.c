/* mu_upper.c — pn_mu_upper: an upper bound of mixed mu with its certificate. The scalings
 * come from the own D-G search (mu_descent.c) or from SLICOT's AB13MD (mu_slicot.c); either
 * way the bound returned is the one pn_mu_certify's check gives them, and when that check
 * fails the unscaled certificate (D = I, G = 0, beta = sigma_max) is checked instead. */
#include "mu.h"
#include "storage.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

static pni_mu_problem problem_of(const pni_mu_layout *L, const double complex *M, int iters)
{
	pni_mu_problem P = {L->n, L->n, L->n, 0, M, L, iters, 0.0, 0, NULL, NULL, 0, 0};
	return P;
}

size_t pni_mu_upper_need(const pni_mu_layout *L)
{
	pni_mu_problem P = problem_of(L, NULL, 0);
	pni_mu_pool check = {NULL, 0};
	pni_mu_check_carve(&check, L->n);
	size_t search = pni_mu_descent_need(&P);
	return 2 * (size_t)L->n + (search > check.used ? search : check.used);
}

/* The start: the caller's certificate's diagonal (warm), or Osborne balancing; 1 when
 * warm. */
static int start_point(const pni_mu_problem *P, int warm, const double complex *D,
                        const double complex *G, double *d, double *h)
{
	int n = P->n;
	int usable = warm;
	for (int i = 0; warm && i < n; i++)
		if (!(creal(D[i * ((size_t)n + 1)]) > 0) || !isfinite(creal(D[i * ((size_t)n + 1)])))
			usable = 0;
	if (!usable) {
		pni_mu_descent_start(P, d);
		for (int i = 0; i < n; i++)
			h[i] = 0.0;
		return 0;
	}
	for (int i = 0; i < n; i++) {
		d[i] = creal(D[i * ((size_t)n + 1)]);
		h[i] = creal(G[i * ((size_t)n + 1)]) / d[i];
		if (!isfinite(h[i]))
			h[i] = 0.0;
	}
	return 1;
}

typedef struct {
	int n_blocks;
	const pn_mu_block *blocks;
	const double complex *M;
	pn_mu_opts opts;
	pn_mu_cert *cert;
} upper_call;

static int own_search(pni_mu_pool *pool, const pni_mu_layout *L, upper_call *c, double *beta)
{
	int n = L->n;
	double complex *D = (double complex *)c->cert->D, *G = (double complex *)c->cert->G;
	double *d = pool_take(pool, (size_t)n), *h = pool_take(pool, (size_t)n), value;
	pni_mu_problem P = problem_of(L, c->M, c->opts.max_iter);
	P.diagonal = c->opts.diagonal;
	P.warm = start_point(&P, c->opts.warm, D, G, d, h);
	if (P.warm) {                         /* the caller's D, G are read before written */
		P.D0 = D;
		P.G0 = G;
		P.ld0 = n;
	}
	int status = pni_mu_descent(pool, &P, d, h, D, G, &value);
	if (status)
		return status;
	if (!isfinite(value))
		return PN_ECERT;
	*beta = sqrt(value > 0 ? value : 0.0) * (1.0 + 4 * DBL_EPSILON);
	return PN_OK;
}

static int upper_run(void *ctx, double *work)
{
	upper_call *c = ctx;
	pni_mu_pool pool = {work, 0};
	pni_mu_layout L;
	int status = pni_mu_layout_make(&pool, c->n_blocks, c->blocks, 0, &L);
	if (status)
		return status;
	int n = L.n;
	double complex *D = (double complex *)c->cert->D, *G = (double complex *)c->cert->G;
	double beta = INFINITY, checked;
	if (c->opts.method == PN_MU_METHOD_SLICOT)
		status = pni_mu_slicot(&pool, &L, c->M, &beta, D, G);
	else
		status = own_search(&pool, &L, c, &beta);
	if (status == PN_EARG || status == PN_ENOMEM)
		return status;
	/* beta as found, then raised by 1e-9 .. 1e-3: a certificate near the limits of the
	 * scalings' range (mu_descent.c) is tight to within what forming the LMI rounds. */
	static const double raise[] = {0.0, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3};
	for (int k = 0; k < 8 && !status && isfinite(beta); k++) {
		int checked_status = pni_mu_check(&pool, &L, c->M, beta * (1.0 + raise[k]), D, G,
		                                  PN_MU_CERT_SLACK, &checked);
		if (checked_status != PN_ECERT) {
			c->cert->beta = checked;
			return checked_status;
		}
	}
	/* The search's certificate did not pass: the unscaled one, which always holds at
	 * beta = sigma_max(M) up to rounding. */
	memset(D, 0, sizeof *D * count(n, n));
	memset(G, 0, sizeof *G * count(n, n));
	for (int i = 0; i < n; i++)
		D[i * ((size_t)n + 1)] = 1.0;
	if ((status = pni_mu_norm2(&pool, n, n, c->M, &beta)))
		return status;
	status = pni_mu_check(&pool, &L, c->M, beta * (1.0 + 4 * DBL_EPSILON), D, G,
	                      PN_MU_CERT_SLACK, &checked);
	c->cert->beta = checked;
	return status;
}

int pn_mu_upper(int n_blocks, const pn_mu_block *blocks, const double *M,
                const pn_mu_opts *opts, pn_mu_cert *cert, double *work)
{
	pni_mu_layout L;
	size_t layout = pni_mu_layout_size(n_blocks, blocks, 0, &L);
	if (!layout || !M || !cert || !cert->D || !cert->G)
		return PN_EARG;
	size_t search = pni_mu_upper_need(&L), slicot = pni_mu_slicot_need(&L);
	size_t need = layout + (search > slicot ? search : slicot);
	for (size_t k = 0; k < 2 * count(L.n, L.n); k++)
		if (!isfinite(M[k]))
			return PN_EARG;
	upper_call c = {n_blocks, blocks, (const double complex *)M, {0}, cert};
	if (opts)
		c.opts = *opts;
	if (c.opts.method < 0 || c.opts.method > PN_MU_METHOD_SLICOT)
		return PN_EARG;
	cert->beta = INFINITY;
	return pni_mu_with_work(work, need, upper_run, &c);
}
