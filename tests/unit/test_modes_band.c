/* test_modes_band.c — pn_modes_band by shift-invert Arnoldi (modes_band.c) against dgeevx
 * (PN_MODES_DENSE, which is pn_modes_structural with the modes outside the band dropped):
 *  - three spring-mass chains of 60 masses side by side (360 states): x and y identical
 *    (every frequency a double eigenvalue), z stiffer by 1e-8 relative (near-repeated: a
 *    triple cluster whose members differ in the eighth digit), stiffness-proportional damping
 *    with zeta = 0.001 at 10 rad/s; plus a real eigenvalue and a pair with zeta = 0.7 inside
 *    the band (so that shifts must cover the whole half annulus, not just the axis);
 *  - bands over the middle of the spectrum, from 0, and one holding no mode at all: the same
 *    number of modes as dgeev's and, sorted alike, each frequency within 1e-10 relative and
 *    damping within 1e-9 (measured: 1e-13 and 1e-13); for the simple eigenvalues the
 *    condition numbers within a factor 2 (the two balancings differ a little) and the same
 *    dominant state;
 *  - bad arguments: PN_EARG. */
#include "assert_close.h"
#include "portnet.h"

#include <stdlib.h>
#include <string.h>

static const double two_pi = 6.283185307179586476925286766559;

enum { MASSES = 60, CHAINS = 3, EXTRA = 3 };

/* Chain c occupies states [2 M c, 2 M (c + 1)): positions then velocities. */
static void chains(pn_ss *s)
{
	int n = 2 * MASSES * CHAINS + EXTRA;
	assert_int_equal(pn_ss_create(s, n, 1, 1), PN_OK);
	double beta = 2.0 * 0.001 / 10.0;   /* C = beta K: zeta = beta w / 2 = 0.001 at 10 rad/s */
	for (int c = 0; c < CHAINS; c++) {
		double scale = c == 2 ? 1.0 + 1e-8 : 1.0;
		int q = 2 * MASSES * c, v = q + MASSES;
		for (int i = 0; i < MASSES; i++) {
			s->A[q + i + (size_t)n * (v + i)] = 1.0;
			double k_left = 400.0 * (1.0 + 0.01 * i) * scale, k_right = i + 1 < MASSES ? 400.0 * (1.0 + 0.01 * (i + 1)) * scale : 0.0;
			double kii = k_left + k_right;
			s->A[v + i + (size_t)n * (q + i)] = -kii;
			s->A[v + i + (size_t)n * (v + i)] = -beta * kii;
			if (i + 1 < MASSES) {
				s->A[v + i + (size_t)n * (q + i + 1)] = k_right;
				s->A[v + i + 1 + (size_t)n * (q + i)] = k_right;
				s->A[v + i + (size_t)n * (v + i + 1)] = beta * k_right;
				s->A[v + i + 1 + (size_t)n * (v + i)] = beta * k_right;
			}
		}
	}
	int e = 2 * MASSES * CHAINS;
	s->A[e + (size_t)n * e] = -two_pi * 3.0;   /* a real eigenvalue at 3 Hz */
	double w = two_pi * 2.5, z = 0.7;          /* a pair at 2.5 Hz, zeta 0.7 */
	s->A[e + 1 + (size_t)n * (e + 2)] = 1.0;
	s->A[e + 2 + (size_t)n * (e + 1)] = -w * w;
	s->A[e + 2 + (size_t)n * (e + 2)] = -2.0 * z * w;
	s->B[2 * MASSES * CHAINS - 1] = 1.0;
	s->C[0] = 1.0;
}

static void compare_band(const pn_ss *s, double lo, double hi, int expect_at_least)
{
	int n = s->nx, nd, na;
	pn_mode *dense = malloc(sizeof *dense * (size_t)n), *arn = malloc(sizeof *arn * (size_t)n);
	assert_int_equal(pn_modes_band(s, -1, lo, hi, PN_MODES_DENSE, dense, &nd), PN_OK);
	assert_int_equal(pn_modes_band(s, -1, lo, hi, PN_MODES_ARNOLDI, arn, &na), PN_OK);
	assert_int_equal(na, nd);
	assert_true(nd >= expect_at_least);
	for (int k = 0; k < nd; k++) {
		assert_close(arn[k].freq_hz, dense[k].freq_hz, 1e-10, 0.0);
		assert_close(arn[k].damping, dense[k].damping, 0.0, 1e-9);
		assert_true(arn[k].freq_hz >= lo && arn[k].freq_hz <= hi);
		int simple = (k == 0 || dense[k].freq_hz > dense[k - 1].freq_hz * (1.0 + 1e-6))
		             && (k + 1 == nd || dense[k + 1].freq_hz > dense[k].freq_hz * (1.0 + 1e-6));
		if (simple) {
			assert_true(arn[k].cond <= 2.0 * dense[k].cond && dense[k].cond <= 2.0 * arn[k].cond);
			assert_int_equal(arn[k].dominant[0], dense[k].dominant[0]);
		}
	}
	free(dense);
	free(arn);
}

static void test_band_equals_dgeev(void **state)
{
	(void)state;
	pn_ss s;
	chains(&s);
	compare_band(&s, 1.0, 4.0, 3 * 10);   /* the chains' middle, the real mode, the heavy pair */
	compare_band(&s, 0.0, 0.8, 3 * 3);    /* from 0 */
	compare_band(&s, 4.0, 6.5, 3 * 5);    /* the top of the chains */
	compare_band(&s, 1000.0, 2000.0, 0);  /* nothing there */
	pn_ss_destroy(&s);
}

static void test_band_arguments(void **state)
{
	(void)state;
	pn_ss s;
	chains(&s);
	pn_mode m[1];
	int count = 7;
	assert_int_equal(pn_modes_band(&s, -1, 2.0, 1.0, PN_MODES_AUTO, m, &count), PN_EARG);
	assert_int_equal(count, 0);
	assert_int_equal(pn_modes_band(&s, -1, -1.0, 1.0, PN_MODES_AUTO, m, &count), PN_EARG);
	assert_int_equal(pn_modes_band(&s, -1, 1.0, 2.0, 9, m, &count), PN_EARG);
	assert_int_equal(pn_modes_band(NULL, -1, 1.0, 2.0, PN_MODES_AUTO, m, &count), PN_EARG);
	s.A[5] = NAN;
	assert_int_equal(pn_modes_band(&s, -1, 1.0, 2.0, PN_MODES_ARNOLDI, m, &count), PN_EARG);
	pn_ss_destroy(&s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_band_equals_dgeev),
		cmocka_unit_test(test_band_arguments),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
