/* test_mu.c — structured singular value bounds and their certificates (mu*.c), against
 * closed forms:
 *  - one full complex block: mu = sigma_max (upper to 1e-9, lower to 1e-6);
 *  - diagonal M with complex scalar blocks: mu = max |m_ii|; with real scalar blocks only
 *    the real m_ii can be reached (1 - m delta = 0 needs delta = 1/m real): mu = max |m_ii|
 *    over the real ones; the upper bound to 1e-4, the lower to 1e-9;
 *  - rank one M = a b^H: complex scalars mu = sum |a_i conj(b_i)| (Young: the D upper bound
 *    is exact there; 1e-5, lower 1e-6); real scalars mu = min over t of sum |Re z_i + t Im z_i|,
 *    z_i = conj(b_i) a_i (the LP dual of min ||delta||_inf subject to sum delta_i z_i = 1),
 *    evaluated at its breakpoints (upper 3e-6, lower 1e-9);
 *  - a repeated real scalar against two independent ones on M = [0 2; -2 0]: mu 0 against
 *    2 (the full G block of the repeated one brings the bound below 1e-3);
 *  - a certificate with beta lowered by 10 %, or with G on a complex block, is rejected;
 *  - the own D-G search against SLICOT's AB13MD on structures AB13MD takes (1e-3), and
 *    AB13MD's 0 for one real 1 x 1 block caught by the check;
 *  - lower <= upper on random matrices and structures (seeded). */
#include "assert_close.h"
#include "portnet.h"

#include <complex.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { NMAX = 12 };

static uint64_t rng_state = 12345;
static double uniform(void)                  /* [-1, 1), reproducible */
{
	uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-52 - 1.0;
}

static void random_matrix(int n, double complex *M)
{
	for (int k = 0; k < n * n; k++)
		M[k] = uniform() + I * uniform();
}

static int order(int m, const pn_mu_block *b)
{
	int n = 0;
	for (int k = 0; k < m; k++)
		n += b[k].size;
	return n;
}

/* Upper bound, checked again independently; returns beta. */
static double upper(int m, const pn_mu_block *b, const double complex *M, int method)
{
	int n = order(m, b);
	double *D = calloc(2 * (size_t)n * n, sizeof *D), *G = calloc(2 * (size_t)n * n, sizeof *G);
	pn_mu_cert cert = {0, D, G};
	pn_mu_opts opts = {0};
	opts.method = method;
	assert_int_equal(pn_mu_upper(m, b, (const double *)M, &opts, &cert, NULL), PN_OK);
	double again;
	assert_int_equal(pn_mu_certify(m, b, (const double *)M, &cert, &again, NULL), PN_OK);
	assert_close(again, cert.beta, 1e-15, 0);
	free(D);
	free(G);
	return cert.beta;
}

static double upper_iterations(int m, const pn_mu_block *b, const double complex *M, int iters)
{
	int n = order(m, b);
	double *D = calloc(2 * (size_t)n * n, sizeof *D), *G = calloc(2 * (size_t)n * n, sizeof *G);
	pn_mu_cert cert = {0, D, G};
	pn_mu_opts opts = {0};
	opts.max_iter = iters;
	assert_int_equal(pn_mu_upper(m, b, (const double *)M, &opts, &cert, NULL), PN_OK);
	free(D);
	free(G);
	return cert.beta;
}

static double lower(int m, const pn_mu_block *b, const double complex *M)
{
	double lo;
	assert_int_equal(pn_mu_lower(m, b, (const double *)M, NULL, &lo, NULL, NULL, NULL), PN_OK);
	return lo;
}

static double sigma_max(int n, const double complex *M)
{
	double sv[NMAX];
	assert_int_equal(pn_sigma(n, n, (const double *)M, sv), PN_OK);
	return sv[0];
}

static void full_block(void **state)
{
	(void)state;
	double complex M[25];
	random_matrix(5, M);
	pn_mu_block b[] = {{PN_MU_FULL, 5}};
	double s = sigma_max(5, M);
	assert_close(upper(1, b, M, 0), s, 1e-9, 0);
	assert_close(lower(1, b, M), s, 1e-6, 0);
}

static void diagonal_complex(void **state)
{
	(void)state;
	double complex M[16] = {0};
	double complex d[4] = {0.3 + 0.4 * I, -1.2, 0.9 * I, 0.5 - 0.1 * I};
	for (int i = 0; i < 4; i++)
		M[i * 5] = d[i];
	pn_mu_block b[] = {{PN_MU_COMPLEX, 1}, {PN_MU_COMPLEX, 1}, {PN_MU_COMPLEX, 1}, {PN_MU_COMPLEX, 1}};
	assert_close(upper(4, b, M, 0), 1.2, 1e-6, 0);
	assert_close(lower(4, b, M), 1.2, 1e-9, 0);
}

static void diagonal_real(void **state)
{
	(void)state;
	double complex M[16] = {0};
	/* Real entries 0.7 and -0.4; the complex ones (larger) cannot be reached by a real delta. */
	double complex d[4] = {0.3 + 1.4 * I, 0.7, 2.0 * I, -0.4};
	for (int i = 0; i < 4; i++)
		M[i * 5] = d[i];
	pn_mu_block b[] = {{PN_MU_REAL, 1}, {PN_MU_REAL, 1}, {PN_MU_REAL, 1}, {PN_MU_REAL, 1}};
	assert_close(upper(4, b, M, 0), 0.7, 1e-4, 0);
	assert_close(lower(4, b, M), 0.7, 1e-9, 0);
}

static void rank_one_complex(void **state)
{
	(void)state;
	double complex a[5], bv[5], M[25];
	for (int i = 0; i < 5; i++) {
		a[i] = uniform() + I * uniform();
		bv[i] = uniform() + I * uniform();
	}
	double exact = 0;
	for (int i = 0; i < 5; i++) {
		exact += cabs(a[i] * conj(bv[i]));
		for (int j = 0; j < 5; j++)
			M[i + 5 * j] = a[i] * conj(bv[j]);
	}
	pn_mu_block b[5];
	for (int i = 0; i < 5; i++)
		b[i] = (pn_mu_block){PN_MU_COMPLEX, 1};
	assert_close(upper(5, b, M, 0), exact, 1e-5, 0);
	assert_close(lower(5, b, M), exact, 1e-6, 0);
}

/* min over t of sum |Re z_i + t Im z_i|: convex, piecewise linear, so at a breakpoint. */
static double real_rank_one(int n, const double complex *z)
{
	double best = INFINITY;
	for (int k = 0; k < n; k++) {
		if (cimag(z[k]) == 0)
			continue;
		double t = -creal(z[k]) / cimag(z[k]), s = 0;
		for (int i = 0; i < n; i++)
			s += fabs(creal(z[i]) + t * cimag(z[i]));
		best = fmin(best, s);
	}
	return best;
}

static void rank_one_real(void **state)
{
	(void)state;
	for (int trial = 0; trial < 3; trial++) {
		double complex a[4], bv[4], z[4], M[16];
		for (int i = 0; i < 4; i++) {
			a[i] = uniform() + I * uniform();
			bv[i] = uniform() + I * uniform();
			z[i] = conj(bv[i]) * a[i];
		}
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				M[i + 4 * j] = a[i] * conj(bv[j]);
		pn_mu_block b[4];
		for (int i = 0; i < 4; i++)
			b[i] = (pn_mu_block){PN_MU_REAL, 1};
		double exact = real_rank_one(4, z), lo = lower(4, b, M);
		/* The D-G bound reaches real rank-one mu only in the limit of a D entry -> 0: the
		 * search stops at the edge of its range (1e-8 of the start), within 1e-6 of it
		 * (measured 7e-7, 2.5e-7, 1e-6 at the default 300 steps, 1e-6 .. 7e-8 at 3000). */
		assert_close(upper(4, b, M, 0), exact, 3e-6, 0);
		assert_close(upper_iterations(4, b, M, 3000), exact, 3e-6, 0);
		/* det(I - M Delta) is linear in the deltas here, so stage B's linear programme is
		 * the problem itself: the optimum vertex. */
		assert_close(lo, exact, 1e-9, 0);
	}
}

/* M = [0 2; -2 0]: det(I - delta M) = 1 + 4 delta^2 never vanishes for one real delta
 * repeated (mu = 0), while two independent ones reach det = 1 + 4 delta_1 delta_2 = 0 at
 * delta_1 = -delta_2 = 1/2 (mu = 2). Diagonal scalings cannot tell the two apart; the full
 * 2 x 2 G of the repeated block can (its bound falls as G grows: 0 here, measured). */
static void repeated_real(void **state)
{
	(void)state;
	double complex M[4] = {0, -2, 2, 0};
	pn_mu_block rep[] = {{PN_MU_REAL, 2}};
	pn_mu_block two[] = {{PN_MU_REAL, 1}, {PN_MU_REAL, 1}};
	double up = upper(1, rep, M, 0);
	print_message("repeated: upper %.3g\n", up);
	assert_true(up < 1e-3);
	assert_true(lower(1, rep, M) == 0.0);
	assert_close(upper(2, two, M, 0), 2.0, 1e-6, 0);
	assert_close(lower(2, two, M), 2.0, 1e-9, 0);
}

static void tampered(void **state)
{
	(void)state;
	double complex M[36];
	random_matrix(6, M);
	pn_mu_block b[] = {{PN_MU_REAL, 2}, {PN_MU_COMPLEX, 1}, {PN_MU_FULL, 3}};
	double D[72], G[72], checked;
	pn_mu_cert cert = {0, D, G};
	assert_int_equal(pn_mu_upper(3, b, (const double *)M, NULL, &cert, NULL), PN_OK);
	assert_int_equal(pn_mu_certify(3, b, (const double *)M, &cert, &checked, NULL), PN_OK);
	pn_mu_cert low = cert;
	low.beta = 0.9 * cert.beta;
	assert_int_equal(pn_mu_certify(3, b, (const double *)M, &low, &checked, NULL), PN_ECERT);
	assert_true(isinf(checked));
	/* G on the complex scalar block (index 2) is outside the structure. */
	G[2 * (2 + 6 * 2)] = 1e-3;
	assert_int_equal(pn_mu_certify(3, b, (const double *)M, &cert, &checked, NULL), PN_ECERT);
	G[2 * (2 + 6 * 2)] = 0;
	/* D not positive definite. */
	D[0] = -D[0];
	assert_int_equal(pn_mu_certify(3, b, (const double *)M, &cert, &checked, NULL), PN_ECERT);
}

static void against_slicot(void **state)
{
	(void)state;
	pn_mu_block b[] = {{PN_MU_REAL, 1}, {PN_MU_REAL, 1}, {PN_MU_FULL, 2}, {PN_MU_COMPLEX, 1},
	                   {PN_MU_REAL, 1}};
	for (int trial = 0; trial < 5; trial++) {
		double complex M[36];
		random_matrix(6, M);
		double own = upper(5, b, M, PN_MU_METHOD_OWN), ab = upper(5, b, M, PN_MU_METHOD_SLICOT);
		print_message("own %.9f ab13md %.9f\n", own, ab);
		assert_close(own, ab, 1e-3, 0);
	}
	/* AB13MD answers 0 for a single real 1 x 1 block; for M = 2 (real) mu is 2, and the
	 * check refuses 0 and falls back to sigma_max. */
	double complex two = 2.0;
	pn_mu_block r[] = {{PN_MU_REAL, 1}};
	assert_close(upper(1, r, &two, PN_MU_METHOD_SLICOT), 2.0, 1e-12, 0);
	pn_mu_block rep[] = {{PN_MU_REAL, 2}};
	double complex M2[4] = {1, 0, 0, 1};
	double D[8], G[8];
	pn_mu_cert cert = {0, D, G};
	pn_mu_opts opts = {0};
	opts.method = PN_MU_METHOD_SLICOT;
	assert_int_equal(pn_mu_upper(1, rep, (const double *)M2, &opts, &cert, NULL), PN_EARG);
}

static void lower_below_upper(void **state)
{
	(void)state;
	for (int trial = 0; trial < 20; trial++) {
		pn_mu_block b[4];
		int m = 1 + (int)(2.0 * (uniform() + 1.0));        /* 1 .. 4 blocks */
		for (int k = 0; k < m; k++) {
			int t = 1 + (int)(1.5 * (uniform() + 1.0));    /* 1 .. 3 */
			b[k] = (pn_mu_block){t, 1 + (int)(uniform() + 1.0)};
		}
		int n = order(m, b);
		double complex M[NMAX * NMAX];
		random_matrix(n, M);
		double lo = lower(m, b, M), up = upper(m, b, M, 0);
		assert_true(lo <= up * (1 + 1e-9));
		assert_true(up <= sigma_max(n, M) * (1 + 1e-8));
	}
}

static void bad_arguments(void **state)
{
	(void)state;
	pn_mu_block bad[] = {{7, 1}};
	pn_mu_block zero[] = {{PN_MU_REAL, 0}};
	assert_int_equal(pn_mu_work_size(1, bad), 0);
	assert_int_equal(pn_mu_work_size(1, zero), 0);
	assert_int_equal(pn_mu_work_size(0, bad), 0);
	double complex M = NAN;
	double D[2] = {1, 0}, G[2] = {0, 0}, out;
	pn_mu_cert cert = {1, D, G};
	pn_mu_block one[] = {{PN_MU_COMPLEX, 1}};
	assert_int_equal(pn_mu_certify(1, one, (const double *)&M, &cert, &out, NULL), PN_EARG);
	assert_int_equal(pn_mu_upper(1, one, (const double *)&M, NULL, &cert, NULL), PN_EARG);
	assert_int_equal(pn_mu_lower(1, one, (const double *)&M, NULL, &out, NULL, NULL, NULL),
	                 PN_EARG);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(full_block),
		cmocka_unit_test(diagonal_complex),
		cmocka_unit_test(diagonal_real),
		cmocka_unit_test(rank_one_complex),
		cmocka_unit_test(rank_one_real),
		cmocka_unit_test(repeated_real),
		cmocka_unit_test(tampered),
		cmocka_unit_test(against_slicot),
		cmocka_unit_test(lower_below_upper),
		cmocka_unit_test(bad_arguments),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
