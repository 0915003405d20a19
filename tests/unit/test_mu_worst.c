/* test_mu_worst.c — worst-case gain over a box of real parameters (mu_worst.c,
 * mu_worst_lower.c):
 *  - a mass-spring-damper 1/(m s^2 + c s + k) with k in [k0 (1 - r), k0 (1 + r)], as the
 *    LFR M11 = M21 = -k0 r G0, M12 = M22 = G0 (G0 the nominal): the worst |G(jw)| is at the
 *    admissible k nearest to m w^2, 1/|k* - m w^2 + j c w|. Lower bound to 1e-9, upper
 *    bound to 2e-5 (one real and one complex block: the D-G bound is exact, Meinsma et al.
 *    1997; what is left is the certificate's rounding), at frequencies below, inside and
 *    above the band of resonances;
 *  - random LFRs (3 parameters, repeated, two outputs, one input; seeded): no one of 2000
 *    random points of the box and of its vertices gives a gain above the certified upper
 *    bound, and lower <= upper;
 *  - the certificate pn_worst_gain_upper returns passes pn_worst_gain_certify and
 *    pn_mu_certify on M_gamma built by hand; at 0.9 gamma it fails;
 *  - a box that reaches a singular point: lower reports it, upper gives inf;
 *  - the mu route (pn_worst_gain_upper_mu) on the mass-spring-damper with k and c uncertain
 *    (two real blocks and the performance block): at gamma 1e-3 above the closed form it
 *    certifies, at 1e-3 below it cannot, and its certificate passes pn_worst_gain_certify. */
#include "assert_close.h"
#include "portnet.h"

#include <complex.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 777;
static double uniform(void)                  /* [-1, 1), reproducible */
{
	uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-52 - 1.0;
}

typedef struct {
	int m, n, n_out, n_in;
	pn_mu_block b[4];
	double complex M[100];             /* (n + n_out) x (n + n_in), ld n + n_out */
} lfr;

/* sigma_max(Fu(M, Delta)) by a direct complex solve (Gaussian elimination, own code). */
static double gain(const lfr *p, const double *delta)
{
	int n = p->n, ld = n + p->n_out;
	double complex A[64], X[64], F[16];
	double dl[8];
	for (int k = 0, i = 0; k < p->m; k++)
		for (int r = 0; r < p->b[k].size; r++)
			dl[i++] = delta[k];
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			A[i + n * j] = (i == j) - p->M[i + ld * j] * dl[j];
	for (int j = 0; j < p->n_in; j++)
		for (int i = 0; i < n; i++)
			X[i + n * j] = p->M[i + ld * (n + j)];
	for (int c = 0; c < n; c++) {          /* partial pivoting */
		int piv = c;
		for (int i = c + 1; i < n; i++)
			if (cabs(A[i + n * c]) > cabs(A[piv + n * c]))
				piv = i;
		for (int j = 0; j < n; j++) {
			double complex t = A[c + n * j];
			A[c + n * j] = A[piv + n * j];
			A[piv + n * j] = t;
		}
		for (int j = 0; j < p->n_in; j++) {
			double complex t = X[c + n * j];
			X[c + n * j] = X[piv + n * j];
			X[piv + n * j] = t;
		}
		for (int i = c + 1; i < n; i++) {
			double complex f = A[i + n * c] / A[c + n * c];
			for (int j = c; j < n; j++)
				A[i + n * j] -= f * A[c + n * j];
			for (int j = 0; j < p->n_in; j++)
				X[i + n * j] -= f * X[c + n * j];
		}
	}
	for (int j = 0; j < p->n_in; j++)
		for (int i = n - 1; i >= 0; i--) {
			double complex s = X[i + n * j];
			for (int k = i + 1; k < n; k++)
				s -= A[i + n * k] * X[k + n * j];
			X[i + n * j] = s / A[i + n * i];
		}
	for (int j = 0; j < p->n_in; j++)
		for (int i = 0; i < p->n_out; i++) {
			double complex s = p->M[(n + i) + ld * (n + j)];
			for (int k = 0; k < n; k++)
				s += p->M[(n + i) + ld * k] * dl[k] * X[k + n * j];
			F[i + p->n_out * j] = s;
		}
	double sv[4];
	assert_int_equal(pn_sigma(p->n_out, p->n_in, (const double *)F, sv), PN_OK);
	return sv[0];
}

static int aug_order(const lfr *p)
{
	return p->n + (p->n_out > p->n_in ? p->n_out : p->n_in);
}

static double upper(const lfr *p, pn_mu_cert *cert)
{
	double gamma;
	assert_int_equal(pn_worst_gain_upper(p->m, p->b, p->n_out, p->n_in, (const double *)p->M,
	                                     NULL, &gamma, cert, NULL), PN_OK);
	return gamma;
}

static double lower(const lfr *p, double *deltas)
{
	double g;
	assert_int_equal(pn_worst_gain_lower(p->m, p->b, p->n_out, p->n_in, (const double *)p->M,
	                                     NULL, &g, deltas, NULL), PN_OK);
	return g;
}

static lfr spring(double k0, double r, double mass, double c, double w)
{
	lfr p = {1, 1, 1, 1, {{PN_MU_REAL, 1}}, {0}};
	double complex g0 = 1.0 / (k0 - mass * w * w + I * c * w);
	p.M[0] = -k0 * r * g0;             /* M11 */
	p.M[1] = -k0 * r * g0;             /* M21 */
	p.M[2] = g0;                       /* M12 */
	p.M[3] = g0;                       /* M22 */
	return p;
}

static void mass_spring_damper(void **state)
{
	(void)state;
	double k0 = 1e5, r = 0.2, mass = 2.0, c = 2 * 0.02 * sqrt(k0 * mass);
	double wn = sqrt(k0 / mass);
	double ws[] = {0.3 * wn, 0.85 * wn, 0.97 * wn, wn, 1.05 * wn, 1.2 * wn, 3 * wn};
	for (int i = 0; i < 7; i++) {
		lfr p = spring(k0, r, mass, c, ws[i]);
		double mw2 = mass * ws[i] * ws[i];
		double kstar = fmin(k0 * (1 + r), fmax(k0 * (1 - r), mw2));
		double exact = 1.0 / cabs(kstar - mw2 + I * c * ws[i]);
		double D[8], G[8], delta;
		pn_mu_cert cert = {0, D, G};
		double lo = lower(&p, &delta), up = upper(&p, &cert);
		assert_close(lo, exact, 1e-9, 0);
		assert_close(delta, (kstar - k0) / (k0 * r), 1e-5, 1e-5);
		/* Inside the band of resonances the bound is reached as d -> 0 at fixed g: the
		 * certificate at the edge of the scalings' range passes with gamma raised by 1e-5
		 * at most (measured 1.0e-5 at wn, 1.2e-6 and 1.0e-6 beside it, 1e-7 elsewhere). */
		assert_close(up, exact, 2e-5, 0);
		assert_true(lo <= up);
	}
}

static lfr random_lfr(void)
{
	lfr p = {3, 0, 2, 1, {{PN_MU_REAL, 2}, {PN_MU_REAL, 1}, {PN_MU_REAL, 2}}, {0}};
	p.n = 5;
	int rows = p.n + p.n_out, cols = p.n + p.n_in;
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			/* M11 small enough that the box is robustly stable most of the time */
			p.M[i + rows * j] = (i < p.n && j < p.n ? 0.25 : 1.0) * (uniform() + I * uniform());
	return p;
}

static void samples_below_upper(void **state)
{
	(void)state;
	int certified = 0;
	for (int trial = 0; trial < 10; trial++) {
		lfr p = random_lfr();
		int N = aug_order(&p);
		double *D = calloc(2 * (size_t)N * N, sizeof *D), *G = calloc(2 * (size_t)N * N, sizeof *G);
		pn_mu_cert cert = {0, D, G};
		double deltas[3], up = upper(&p, &cert), lo = lower(&p, deltas);
		assert_close(gain(&p, deltas), lo, 1e-10, 0);
		assert_true(lo <= up * (1 + 1e-12));
		certified += isfinite(up);
		for (int s = 0; s < 2000; s++) {
			double d[3];
			for (int k = 0; k < 3; k++)
				d[k] = s < 8 ? ((s >> k) & 1 ? 1.0 : -1.0) : uniform();
			assert_true(gain(&p, d) <= up);
		}
		free(D);
		free(G);
	}
	assert_true(certified >= 8);
}

static void certificate_checks(void **state)
{
	(void)state;
	lfr p = random_lfr();
	int N = aug_order(&p);
	double *D = calloc(2 * (size_t)N * N, sizeof *D), *G = calloc(2 * (size_t)N * N, sizeof *G);
	pn_mu_cert cert = {0, D, G};
	double up = upper(&p, &cert), checked;
	assert_true(isfinite(up));
	assert_int_equal(pn_worst_gain_certify(p.m, p.b, p.n_out, p.n_in, (const double *)p.M, up,
	                                       &cert, &checked, NULL), PN_OK);
	assert_close(checked, up, 1e-15, 0);
	/* M_gamma by hand: rows of the outputs over gamma, one zero column of padding. */
	double complex Mg[64] = {0};
	int rows = p.n + p.n_out;
	for (int j = 0; j < p.n + p.n_in; j++)
		for (int i = 0; i < rows; i++)
			Mg[i + N * j] = p.M[i + rows * j] / (i < p.n ? 1.0 : up);
	pn_mu_block aug[4] = {p.b[0], p.b[1], p.b[2], {PN_MU_FULL, 2}};
	cert.beta = 1.0;
	assert_int_equal(pn_mu_certify(4, aug, (const double *)Mg, &cert, &checked, NULL), PN_OK);
	assert_true(checked <= 1.0 + PN_MU_CERT_SLACK);
	assert_int_equal(pn_worst_gain_certify(p.m, p.b, p.n_out, p.n_in, (const double *)p.M,
	                                       0.9 * up, &cert, &checked, NULL), PN_ECERT);
	assert_true(isinf(checked));
	free(D);
	free(G);
}

static void singular_box(void **state)
{
	(void)state;
	/* 1 - M11 delta = 0 at delta = 0.5: inside the box. */
	lfr p = {1, 1, 1, 1, {{PN_MU_REAL, 1}}, {2.0, 1.0, 1.0, 1.0}};
	double D[8], G[8], delta, g;
	pn_mu_cert cert = {0, D, G};
	assert_true(isinf(upper(&p, &cert)));
	int status = pn_worst_gain_lower(1, p.b, 1, 1, (const double *)p.M, NULL, &g, &delta, NULL);
	/* The vertex delta = 1 is already past the singular point (gain finite there); the
	 * search may or may not land on it: either way the bound is never above inf. */
	assert_true(status == PN_OK || status == PN_EILLPOSED);
	pn_mu_block cplx[] = {{PN_MU_COMPLEX, 1}};
	assert_int_equal(pn_worst_gain_lower(1, cplx, 1, 1, (const double *)p.M, NULL, &g, &delta,
	                                     NULL), PN_EARG);
}

/* 1 / (k - m w^2 + j c w), k = k0 (1 + rk dk), c = c0 (1 + rc dc): x = g0 (u - w1 - w2),
 * w1 = dk k0 rk x, w2 = dc j w c0 rc x. */
static lfr spring_damper(double k0, double rk, double c0, double rc, double mass, double w)
{
	lfr p = {2, 2, 1, 1, {{PN_MU_REAL, 1}, {PN_MU_REAL, 1}}, {0}};
	double complex g0 = 1.0 / (k0 - mass * w * w + I * c0 * w), a[2] = {k0 * rk, I * w * c0 * rc};
	int ld = 3;
	for (int i = 0; i < 2; i++) {
		for (int j = 0; j < 2; j++)
			p.M[i + ld * j] = -a[i] * g0;   /* M11 */
		p.M[i + ld * 2] = a[i] * g0;        /* M12 */
		p.M[2 + ld * i] = -g0;              /* M21 */
	}
	p.M[2 + ld * 2] = g0;                   /* M22 */
	return p;
}

static void mu_route(void **state)
{
	(void)state;
	double k0 = 1e5, rk = 0.2, mass = 2.0, c0 = 2 * 0.02 * sqrt(k0 * mass), rc = 0.5;
	double wn = sqrt(k0 / mass);
	double ws[] = {0.5 * wn, 0.93 * wn, wn, 1.04 * wn, 2 * wn};
	for (int i = 0; i < 5; i++) {
		lfr p = spring_damper(k0, rk, c0, rc, mass, ws[i]);
		double mw2 = mass * ws[i] * ws[i];
		double kstar = fmin(k0 * (1 + rk), fmax(k0 * (1 - rk), mw2));
		double exact = 1.0 / cabs(kstar - mw2 + I * c0 * (1 - rc) * ws[i]);
		double D[18], G[18], checked, again;
		pn_mu_cert cert = {0, D, G};
		assert_int_equal(pn_worst_gain_upper_mu(p.m, p.b, 1, 1, (const double *)p.M, NULL, exact * (1 + 1e-3),
		                                        &cert, &checked, NULL), PN_OK);
		assert_true(checked >= exact * (1 + 1e-3) && checked <= exact * (1 + 1e-3) * (1 + 1e-6));
		assert_int_equal(pn_worst_gain_certify(p.m, p.b, 1, 1, (const double *)p.M, checked, &cert, &again, NULL),
		                 PN_OK);
		assert_int_equal(pn_worst_gain_upper_mu(p.m, p.b, 1, 1, (const double *)p.M, NULL, exact * (1 - 1e-3),
		                                        &cert, &checked, NULL), PN_ECERT);
		assert_true(isinf(checked));
		double delta[2];   /* the attained side, to its search's accuracy (interior k: 1e-9) */
		assert_close(lower(&p, delta), exact, 1e-8, 0);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(mass_spring_damper),
		cmocka_unit_test(samples_below_upper),
		cmocka_unit_test(certificate_checks),
		cmocka_unit_test(singular_box),
		cmocka_unit_test(mu_route),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
