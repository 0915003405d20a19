/* mu_worst.c — worst-case gain over a box of uncertain parameters at one frequency: the
 * certified upper bound (the gain LMI of mu_descent.c, checked as mu of the augmented
 * problem by pni_mu_check) and its certificate check. The attained lower bound is in
 * mu_worst_lower.c. Contracts in portnet.h. */
#include "mu.h"
#include "storage.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
	int n_blocks;
	const pn_mu_block *blocks;
	int n_out, n_in;
	const double complex *M;
	pn_mu_opts opts;
	double gamma;
	const pn_mu_cert *cert_in;
	pn_mu_cert *cert;
	double *gamma_out;
} worst_call;

static int perf_size(int n_out, int n_in) { return n_out > n_in ? n_out : n_in; }

/* M_gamma, padded to N x N (portnet.h). */
static void scaled_matrix(int n, int n_out, int n_in, const double complex *M, double gamma,
                          double complex *Mg)
{
	int N = n + perf_size(n_out, n_in), ld = n + n_out;
	memset(Mg, 0, sizeof *Mg * count(N, N));
	for (int j = 0; j < n + n_in; j++)
		for (int i = 0; i < n + n_out; i++)
			Mg[i + (size_t)N * j] = i < n ? M[i + (size_t)ld * j] : M[i + (size_t)ld * j] / gamma;
}

/* The gain check at gamma, with D's performance block set to gamma^2 I (D copied). */
static int check_at(pni_mu_pool *pool, const pni_mu_layout *La, int n, int n_out, int n_in,
                    const double complex *M, double gamma, const double complex *D,
                    const double complex *G)
{
	int N = La->n;
	size_t mark = pool->used;
	double complex *Mg = pool_ctake(pool, count(N, N)), *Dg = pool_ctake(pool, count(N, N));
	scaled_matrix(n, n_out, n_in, M, gamma, Mg);
	memcpy(Dg, D, sizeof *Dg * count(N, N));
	for (int i = n; i < N; i++)
		Dg[i * ((size_t)N + 1)] = gamma * gamma;
	double beta;
	int status = pni_mu_check(pool, La, Mg, 1.0, Dg, G, 0.0, &beta);
	pool->used = mark;
	return status;
}

/* gamma, then raised by 1e-9, 1e-8, .. 1e-3 relative: the first that passes. */
static int certify_gain(pni_mu_pool *pool, const pni_mu_layout *La, int n, int n_out,
                        int n_in, const double complex *M, double gamma,
                        const double complex *D, const double complex *G, double *checked)
{
	static const double raise[] = {0.0, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3};
	*checked = INFINITY;
	for (int k = 0; k < 8; k++) {
		double g = gamma * (1.0 + raise[k]);
		int status = check_at(pool, La, n, n_out, n_in, M, g, D, G);
		if (status == PN_OK) {
			*checked = g;
			return PN_OK;
		}
		if (status != PN_ECERT)
			return status;
	}
	return PN_ECERT;
}

static void carve_check(pni_mu_pool *pool, int N)
{
	pool_ctake(pool, 2 * count(N, N));
	pni_mu_check_carve(pool, N);
}

/* The searches: the gain problem, and robust stability alone on a copy of M11. */
static pni_mu_problem gain_problem(const pni_mu_layout *L, int n_out, int n_in,
                                   const double complex *M, int iters)
{
	pni_mu_problem P = {L->n + n_out, L->n + n_in, L->n, 1, M, L, iters, 0.0, 0, NULL, NULL, 0, 0};
	return P;
}
static pni_mu_problem stability_problem(const pni_mu_layout *L, const double complex *M11,
                                        int iters)
{
	/* Far enough inside for the gain search to start from, not an optimum: driven further,
	 * a real block whose diagonal is not real takes G without bound (its real mu is 0). */
	pni_mu_problem P = {L->n, L->n, L->n, 0, M11, L, iters, 0.25, 0, NULL, NULL, 0, 1};
	return P;
}

static size_t upper_need(const pni_mu_layout *L, int n_out, int n_in)
{
	int n = L->n;
	pni_mu_problem Pg = gain_problem(L, n_out, n_in, NULL, 0);
	pni_mu_problem Ps = stability_problem(L, NULL, 0);
	size_t a = pni_mu_descent_need(&Pg), b = pni_mu_descent_need(&Ps) + 2 * count(n, n);
	return 2 * (size_t)n + 4 * count(n, n) + (a > b ? a : b);
}

size_t pni_mu_worst_need(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in)
{
	if (n_out < 1 || n_in < 1)
		return 0;
	pni_mu_pool pool = {NULL, 0};
	pni_mu_layout L, La;
	if (pni_mu_layout_make(&pool, n_blocks, blocks, 0, &L) ||
	    pni_mu_layout_make(&pool, n_blocks, blocks, perf_size(n_out, n_in), &La))
		return 0;
	size_t layouts = pool.used, need;
	pni_mu_pool check = {NULL, 0};
	carve_check(&check, La.n);
	need = check.used;
	size_t part = upper_need(&L, n_out, n_in);
	if (part > need)
		need = part;
	return layouts + need;
}

/* ---- certify ------------------------------------------------------------------------- */

static int certify_run(void *ctx, double *work)
{
	worst_call *c = ctx;
	pni_mu_pool pool = {work, 0};
	pni_mu_layout L, La;
	pni_mu_layout_make(&pool, c->n_blocks, c->blocks, 0, &L);
	pni_mu_layout_make(&pool, c->n_blocks, c->blocks, perf_size(c->n_out, c->n_in), &La);
	return certify_gain(&pool, &La, L.n, c->n_out, c->n_in, c->M, c->gamma,
	                    (const double complex *)c->cert_in->D,
	                    (const double complex *)c->cert_in->G, c->gamma_out);
}

/* Order n of M11, or -1; checks M finite. */
static int problem_ok(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                      const double *M)
{
	pni_mu_pool pool = {NULL, 0};
	pni_mu_layout L;
	if (!M || n_out < 1 || n_in < 1 || pni_mu_layout_make(&pool, n_blocks, blocks, 0, &L))
		return -1;
	for (size_t k = 0; k < 2 * count(L.n + n_out, L.n + n_in); k++)
		if (!isfinite(M[k]))
			return -1;
	return L.n;
}

int pn_worst_gain_certify(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                          const double *M, double gamma, const pn_mu_cert *cert,
                          double *gamma_checked, double *work)
{
	int n = problem_ok(n_blocks, blocks, n_out, n_in, M);
	if (n < 0 || !cert || !cert->D || !cert->G || !gamma_checked || !isfinite(gamma) ||
	    !(gamma > 0))
		return PN_EARG;
	*gamma_checked = INFINITY;
	size_t N = (size_t)n + (size_t)perf_size(n_out, n_in);
	for (size_t k = 0; k < 2 * N * N; k++)
		if (!isfinite(cert->D[k]) || !isfinite(cert->G[k]))
			return PN_EARG;
	worst_call c = {n_blocks, blocks, n_out, n_in, (const double complex *)M, {0}, gamma,
	                cert, NULL, gamma_checked};
	return pni_mu_with_work(work, pni_mu_worst_need(n_blocks, blocks, n_out, n_in), certify_run, &c);
}

/* ---- upper bound --------------------------------------------------------------------- */

/* Robust stability alone: scalings with lambda_max(Phi11) < 1 for M11, then d scaled up so
 * that M21's share keeps I - Phi11 > 0 in the gain problem. 0 when none was found. */
static int stability_start(pni_mu_pool *pool, const pni_mu_layout *L, int n_out,
                           const double complex *M, int iters, double *d, double *h)
{
	int n = L->n, ld = n + n_out;
	size_t mark = pool->used;
	double complex *M11 = pool_ctake(pool, count(n, n));
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			M11[i + (size_t)n * j] = M[i + (size_t)ld * j];
	pni_mu_problem P = stability_problem(L, M11, iters);
	double value;
	pni_mu_descent_start(&P, d);
	for (int i = 0; i < n; i++)
		h[i] = 0.0;
	pni_mu_descent(pool, &P, d, h, NULL, NULL, &value);
	pool->used = mark;
	if (!(value < 1.0))
		return 0;
	double m21 = 0.0;                      /* ||M21 E^-1||_F^2 at d */
	for (int j = 0; j < n; j++)
		for (int i = n; i < ld; i++) {
			double a = cabs(M[i + (size_t)ld * j]);
			m21 += a * a / d[j];
		}
	double c = m21 > 0 ? 4.0 * m21 / (1.0 - value) : 1.0;
	for (int i = 0; i < n; i++)
		d[i] *= c > 1.0 ? c : 1.0;
	return 1;
}

static int warm_or_cold(const pni_mu_problem *P, const worst_call *c, int N, double *d,
                        double *h)
{
	int n = P->n, usable = c->opts.warm;
	const double *D = c->cert->D, *G = c->cert->G;
	for (int i = 0; usable && i < n; i++) {
		double dii = D[2 * (i * ((size_t)N + 1))];
		usable = dii > 0 && isfinite(dii);
	}
	if (!usable)
		pni_mu_descent_start(P, d);
	for (int i = 0; i < n; i++) {
		if (usable)
			d[i] = D[2 * (i * ((size_t)N + 1))];
		h[i] = usable ? G[2 * (i * ((size_t)N + 1))] / d[i] : 0.0;
		if (!isfinite(h[i]))
			h[i] = 0.0;
	}
	return usable;
}

/* The certificate of gamma: the search's n x n D1, G1 and gamma^2 I, 0 on the
 * performance block (N x N). */
static void gain_certificate(int n, int N, const double complex *D1, const double complex *G1,
                             double gamma, pn_mu_cert *cert)
{
	double complex *D = (double complex *)cert->D, *G = (double complex *)cert->G;
	memset(D, 0, sizeof *D * count(N, N));
	memset(G, 0, sizeof *G * count(N, N));
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			D[i + (size_t)N * j] = D1[i + (size_t)n * j];
			G[i + (size_t)N * j] = G1[i + (size_t)n * j];
		}
	for (int i = n; i < N; i++)
		D[i * ((size_t)N + 1)] = gamma * gamma;
	cert->beta = 1.0;
}

static int upper_run(void *ctx, double *work)
{
	worst_call *c = ctx;
	pni_mu_pool pool = {work, 0};
	pni_mu_layout L, La;
	pni_mu_layout_make(&pool, c->n_blocks, c->blocks, 0, &L);
	pni_mu_layout_make(&pool, c->n_blocks, c->blocks, perf_size(c->n_out, c->n_in), &La);
	int n = L.n, N = La.n;
	double *d = pool_take(&pool, (size_t)n), *h = pool_take(&pool, (size_t)n), value;
	double complex *D1 = pool_ctake(&pool, count(n, n)), *G1 = pool_ctake(&pool, count(n, n));
	pni_mu_problem P = gain_problem(&L, c->n_out, c->n_in, c->M, c->opts.max_iter);
	P.diagonal = c->opts.diagonal;
	P.warm = warm_or_cold(&P, c, N, d, h);
	if (P.warm) {                         /* the previous certificate's blocks */
		P.D0 = (const double complex *)c->cert->D;
		P.G0 = (const double complex *)c->cert->G;
		P.ld0 = N;
	}
	pni_mu_descent(&pool, &P, d, h, D1, G1, &value);
	if (!isfinite(value)) {
		if (!stability_start(&pool, &L, c->n_out, c->M, c->opts.max_iter, d, h))
			return PN_OK;               /* not robustly stable by this test: gamma = inf */
		P.warm = 0;
		P.D0 = P.G0 = NULL;
		pni_mu_descent(&pool, &P, d, h, D1, G1, &value);
		if (!isfinite(value))
			return PN_OK;
	}
	double gamma = sqrt(value > 0 ? value : 0.0) * (1.0 + 1e-9);
	if (!(gamma > 0))
		gamma = 1e-300;
	gain_certificate(n, N, D1, G1, gamma, c->cert);
	int status = certify_gain(&pool, &La, n, c->n_out, c->n_in, c->M, gamma,
	                          (const double complex *)c->cert->D,
	                          (const double complex *)c->cert->G, c->gamma_out);
	if (status == PN_OK)
		gain_certificate(n, N, D1, G1, *c->gamma_out, c->cert);
	else
		c->cert->beta = INFINITY;
	return status;
}

int pn_worst_gain_upper(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                        const double *M, const pn_mu_opts *opts, double *gamma,
                        pn_mu_cert *cert, double *work)
{
	int n = problem_ok(n_blocks, blocks, n_out, n_in, M);
	if (n < 0 || !gamma || !cert || !cert->D || !cert->G)
		return PN_EARG;
	worst_call c = {n_blocks, blocks, n_out, n_in, (const double complex *)M, {0}, 0.0, NULL,
	                cert, gamma};
	if (opts)
		c.opts = *opts;
	*gamma = INFINITY;
	cert->beta = INFINITY;
	return pni_mu_with_work(work, pni_mu_worst_need(n_blocks, blocks, n_out, n_in), upper_run, &c);
}

/* ---- upper bound through mu of M_gamma ---------------------------------------------- */

int pn_worst_gain_upper_mu(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                           const double *M, const pn_mu_opts *opts, double gamma,
                           pn_mu_cert *cert, double *gamma_checked, double *work)
{
	int n = problem_ok(n_blocks, blocks, n_out, n_in, M);
	if (n < 0 || !cert || !cert->D || !cert->G || !gamma_checked || !isfinite(gamma) ||
	    !(gamma > 0))
		return PN_EARG;
	*gamma_checked = INFINITY;
	int p = perf_size(n_out, n_in), N = n + p;
	int failed = 0;
	double complex *Mg = pni_storage_alloc(count(N, N), sizeof *Mg, &failed);
	pn_mu_block *aug = pni_storage_alloc((size_t)n_blocks + 1, sizeof *aug, &failed);
	if (failed) {
		pni_storage_free(Mg);
		pni_storage_free(aug);
		return PN_ENOMEM;
	}
	scaled_matrix(n, n_out, n_in, (const double complex *)M, gamma, Mg);
	memcpy(aug, blocks, sizeof *aug * (size_t)n_blocks);
	aug[n_blocks] = (pn_mu_block){PN_MU_FULL, p};
	/* the augmented structure's work is not the caller's (pn_worst_work_size): its own */
	int status = pn_mu_upper(n_blocks + 1, aug, (const double *)Mg, opts, cert, NULL);
	pni_storage_free(Mg);
	pni_storage_free(aug);
	if (status == PN_ECERT || (status == PN_OK && !(cert->beta <= 1.0)))
		return PN_ECERT;
	if (status)
		return status;
	/* beta <= 1: the LMI holds at 1 too (it only loses beta^2 D - D <= 0); it is homogeneous in
	 * (D, G), so scaled to D's performance block gamma^2 I it is the gain certificate */
	double complex *D = (double complex *)cert->D, *G = (double complex *)cert->G;
	double dp = creal(D[n * ((size_t)N + 1)]);
	if (!(dp > 0) || !isfinite(dp))
		return PN_ECERT;
	double s = gamma * gamma / dp;
	for (size_t k = 0; k < count(N, N); k++) {
		D[k] *= s;
		G[k] *= s;
	}
	for (int i = n; i < N; i++)   /* exactly gamma^2 I (the scaling rounds) */
		D[i * ((size_t)N + 1)] = gamma * gamma;
	status = pn_worst_gain_certify(n_blocks, blocks, n_out, n_in, M, gamma, cert, gamma_checked,
	                               work);
	cert->beta = status == PN_OK ? 1.0 : INFINITY;
	return status;
}
