/* test_modes.c — pn_modes on block-diagonal systems whose eigenvalues are known in closed
 * form: lightly damped oscillators (ζ = 0.001), a double eigenvalue at 0 (a rigid-body double
 * integrator, a Jordan block), a real pole; checks frequencies, damping, sort order, that a
 * complex pair is counted once and the dominant states (by participation factors, which do
 * not change when a state's unit does); pn_modes_vectors' eigenvectors and participation.
 * Tolerances: dgeev is backward stable, so a simple eigenvalue of these well-separated blocks
 * is exact to ~ eps ||A|| / |λ|: rtol 1e-12 on frequencies, and atol 1e-12 on damping (it
 * is −Re λ / |λ|, an absolute quantity). The Jordan block is upper triangular, so dgeev's
 * balancing isolates it and returns exact zeros (asserted with atol 1e-12 all the same). */
#include "assert_close.h"
#include "portnet.h"

#include <math.h>
#include <string.h>

#define AT(M, ld, i, j) ((M)[(i) + (size_t)(ld) * (j)])

static const double two_pi = 6.283185307179586476925286766559;

/* x'' + 2ζω x' + ω² x = 0 as states (x, x') at rows/columns (i, i+1) of A (n x n). */
static void put_oscillator(double *A, int n, int i, double omega, double zeta)
{
	AT(A, n, i, i + 1) = 1.0;
	AT(A, n, i + 1, i) = -omega * omega;
	AT(A, n, i + 1, i + 1) = -2.0 * zeta * omega;
}

/* States: 0-1 oscillator 5 Hz, 2 real pole −3, 3-4 double integrator, 5-6 oscillator 1 Hz. */
static void test_block_diagonal_modes(void **state)
{
	(void)state;
	const double zeta = 0.001, w5 = two_pi * 5.0, w1 = two_pi * 1.0;
	pn_ss sys;
	pn_mode modes[7];
	int count = -1;
	assert_int_equal(pn_ss_create(&sys, 7, 0, 0), PN_OK);
	put_oscillator(sys.A, 7, 0, w5, zeta);
	AT(sys.A, 7, 2, 2) = -3.0;
	AT(sys.A, 7, 3, 4) = 1.0;
	put_oscillator(sys.A, 7, 5, w1, zeta);
	assert_int_equal(pn_modes(&sys, modes, &count), PN_OK);

	/* 2 pairs counted once + 3 real eigenvalues = 5, ascending frequency:
	 * 0, 0, 3/2π Hz (≈ 0.477), 1 Hz, 5 Hz. */
	assert_int_equal(count, 5);
	for (int i = 0; i < 2; i++) {
		assert_close(modes[i].freq_hz, 0.0, 0.0, 1e-12);
		assert_close(modes[i].im, 0.0, 0.0, 0.0);
		assert_close(modes[i].damping, 0.0, 0.0, 0.0);   /* defined as 0 for λ = 0 */
		/* A Jordan block: participation is not defined (lᴴr = 0) and dgeev's left and right
		 * vectors are any pair of the block; the dominant state is one of its two states. */
		assert_true(modes[i].dominant[0] == 3 || modes[i].dominant[0] == 4);
	}
	assert_close(modes[2].re, -3.0, 1e-12, 0.0);
	assert_close(modes[2].freq_hz, 3.0 / two_pi, 1e-12, 0.0);
	assert_close(modes[2].damping, 1.0, 0.0, 1e-12);
	assert_int_equal(modes[2].dominant[0], 2);

	const double omegas[2] = {w1, w5};
	const int first_state[2] = {5, 0};
	for (int m = 0; m < 2; m++) {
		const pn_mode *md = &modes[3 + m];
		double w = omegas[m];
		assert_close(md->freq_hz, w / two_pi, 1e-12, 0.0);
		assert_close(md->damping, zeta, 0.0, 1e-12);
		assert_close(md->re, -zeta * w, 1e-9, 0.0);
		assert_close(md->im, w * sqrt(1.0 - zeta * zeta), 1e-12, 0.0);   /* positive */
		/* position and velocity participate equally (1/2 each); the tie goes to the larger
		 * eigenvector entry, the velocity (|λ| = ω > 1) */
		assert_int_equal(md->dominant[0], first_state[m] + 1);
		assert_int_equal(md->dominant[1], first_state[m]);
	}
	pn_ss_destroy(&sys);
}

/* Equal frequencies sort by damping: ±2j (ζ = 0) before −2 (ζ = 1), and a mode on fewer
 * than three states fills dominant[] with −1. */
static void test_equal_frequency_sorts_by_damping(void **state)
{
	(void)state;
	pn_ss sys;
	pn_mode modes[3];
	int count;
	assert_int_equal(pn_ss_create(&sys, 3, 0, 0), PN_OK);
	AT(sys.A, 3, 0, 0) = -2.0;
	AT(sys.A, 3, 1, 2) = 2.0;
	AT(sys.A, 3, 2, 1) = -2.0;
	assert_int_equal(pn_modes(&sys, modes, &count), PN_OK);
	assert_int_equal(count, 2);
	assert_close(modes[0].damping, 0.0, 0.0, 1e-12);
	assert_close(modes[0].im, 2.0, 1e-12, 0.0);
	assert_close(modes[1].damping, 1.0, 0.0, 1e-12);
	assert_close(modes[0].freq_hz, modes[1].freq_hz, 1e-12, 0.0);
	pn_ss_destroy(&sys);

	pn_ss one;
	assert_int_equal(pn_ss_create(&one, 1, 0, 0), PN_OK);
	one.A[0] = 4.0;   /* unstable real pole: damping −1 */
	assert_int_equal(pn_modes(&one, modes, &count), PN_OK);
	assert_int_equal(count, 1);
	assert_close(modes[0].damping, -1.0, 0.0, 1e-15);
	assert_int_equal(modes[0].dominant[0], 0);
	assert_int_equal(modes[0].dominant[1], -1);
	assert_int_equal(modes[0].dominant[2], -1);
	pn_ss_destroy(&one);
}

/* States (x, v, y): a 5 Hz oscillator drives a slow first-order state, y' = −y + ε x, which
 * does not act back. The oscillator's left eigenvector has no y part, so y does not
 * participate in the oscillator mode, however large its numbers: measured in units 1e9 times
 * smaller (y = 1e-9 y'), y' dominates the right eigenvector by modulus (the old ranking) but
 * still not the participation. The dominant states of every mode are the same in both units. */
static void test_dominant_states_ignore_units(void **state)
{
	(void)state;
	const double w = two_pi * 5.0, eps = 0.1;
	int dom[2][3][3];
	for (int scaled = 0; scaled < 2; scaled++) {
		double s = scaled ? 1e-9 : 1.0;   /* y = s y' */
		pn_ss sys;
		pn_mode modes[3];
		int count;
		assert_int_equal(pn_ss_create(&sys, 3, 0, 0), PN_OK);
		put_oscillator(sys.A, 3, 0, w, 0.001);
		AT(sys.A, 3, 2, 2) = -1.0;
		AT(sys.A, 3, 2, 0) = eps / s;     /* y'' = −y' + (ε / s) x */
		assert_int_equal(pn_modes(&sys, modes, &count), PN_OK);
		assert_int_equal(count, 2);
		memcpy(dom[scaled][0], modes[0].dominant, sizeof modes[0].dominant);
		memcpy(dom[scaled][1], modes[1].dominant, sizeof modes[1].dominant);
		pn_ss_destroy(&sys);
	}
	for (int m = 0; m < 2; m++)
		for (int r = 0; r < 3; r++)
			assert_int_equal(dom[0][m][r], dom[1][m][r]);
	assert_int_equal(dom[1][0][0], 2);   /* the slow mode (1/2π Hz) is y' itself */
	assert_int_equal(dom[1][1][0], 1);   /* the oscillator: v, x; y' last */
	assert_int_equal(dom[1][1][1], 0);
	assert_int_equal(dom[1][1][2], 2);
}

/* pn_modes_vectors: A r = λ r for the vector of each mode, unit norm with its largest entry
 * real and positive; lᴴA = λ lᴴ with lᴴr = 1; participation fractions that sum to 1 (0.5 on
 * position and velocity of an oscillator); the same modes as pn_modes. */
static void test_modes_vectors(void **state)
{
	(void)state;
	const double w = two_pi * 3.0;
	pn_ss sys;
	pn_mode modes[4], plain[4];
	double v[2 * 4 * 4], left[2 * 4 * 4], part[4 * 4];
	int count, n_plain;
	assert_int_equal(pn_ss_create(&sys, 4, 0, 0), PN_OK);
	put_oscillator(sys.A, 4, 0, w, 0.02);
	AT(sys.A, 4, 2, 2) = -2.0;
	AT(sys.A, 4, 3, 3) = -7.0;
	AT(sys.A, 4, 2, 3) = 1.5;
	assert_int_equal(pn_modes_vectors(&sys, modes, v, left, part, &count), PN_OK);
	assert_int_equal(pn_modes(&sys, plain, &n_plain), PN_OK);
	assert_int_equal(count, 3);
	assert_int_equal(n_plain, 3);
	for (int k = 0; k < count; k++) {
		const double *r = v + 8 * k, *p = part + 4 * k;
		double norm = 0.0, sum = 0.0, big = 0.0;
		int at = 0;
		for (int i = 0; i < 4; i++) {
			double m = hypot(r[2 * i], r[2 * i + 1]);
			norm += m * m;
			sum += p[i];
			if (m > big) {
				big = m;
				at = i;
			}
		}
		assert_close(norm, 1.0, 1e-14, 0.0);
		assert_close(sum, 1.0, 1e-14, 0.0);
		assert_true(r[2 * at] > 0.0);
		assert_close(r[2 * at + 1], 0.0, 0.0, 1e-15);
		for (int i = 0; i < 4; i++) {   /* (A r − λ r)_i */
			double re = -(modes[k].re * r[2 * i] - modes[k].im * r[2 * i + 1]);
			double im = -(modes[k].re * r[2 * i + 1] + modes[k].im * r[2 * i]);
			for (int j = 0; j < 4; j++) {
				re += AT(sys.A, 4, i, j) * r[2 * j];
				im += AT(sys.A, 4, i, j) * r[2 * j + 1];
			}
			assert_close(hypot(re, im), 0.0, 0.0, 1e-12 * w);
		}
		const double *l = left + 8 * k;
		double dr = 0.0, di = 0.0;   /* lᴴr = 1 */
		for (int i = 0; i < 4; i++) {
			dr += l[2 * i] * r[2 * i] + l[2 * i + 1] * r[2 * i + 1];
			di += l[2 * i] * r[2 * i + 1] - l[2 * i + 1] * r[2 * i];
		}
		assert_close(dr, 1.0, 1e-12, 0.0);
		assert_close(di, 0.0, 0.0, 1e-12);
		for (int j = 0; j < 4; j++) {   /* (lᴴA − λ lᴴ)_j = Σ_i conj(l_i) A_ij − λ conj(l_j) */
			double re = 0.0, im = 0.0;
			for (int i = 0; i < 4; i++) {
				re += l[2 * i] * AT(sys.A, 4, i, j);
				im -= l[2 * i + 1] * AT(sys.A, 4, i, j);
			}
			re -= modes[k].re * l[2 * j] + modes[k].im * l[2 * j + 1];
			im -= modes[k].im * l[2 * j] - modes[k].re * l[2 * j + 1];
			assert_close(hypot(re, im), 0.0, 0.0, 1e-11 * w);
		}
		assert_close(modes[k].freq_hz, plain[k].freq_hz, 0.0, 0.0);
		assert_int_equal(modes[k].dominant[0], plain[k].dominant[0]);
	}
	/* modes: −2, −7 (the upper-triangular block) and the 3 Hz pair, by frequency */
	assert_close(part[4 * 2 + 0], 0.5, 1e-12, 0.0);
	assert_close(part[4 * 2 + 1], 0.5, 1e-12, 0.0);
	assert_close(part[4 * 0 + 2], 1.0, 1e-12, 0.0);   /* λ = −2: the state 2 alone */
	pn_ss_destroy(&sys);
	assert_int_equal(pn_modes_vectors(NULL, modes, v, NULL, part, &count), PN_EARG);
}

/* Rounding is not dynamics: with |A|_1 = 1e6, an eigenvalue of 1e-14 (a structural zero as
 * dgeev returns it) reads exactly 0, and an undamped pair whose real part is 1e-14 reads
 * damping 0, while a real damping ratio of 1e-3 is kept. Block diagonal, column-major. */
static void test_rounding_is_not_dynamics(void **state)
{
	(void)state;
	pn_ss sys;
	assert_int_equal(pn_ss_create(&sys, 5, 0, 0), PN_OK);
	double *A = sys.A;
	A[0] = 1e-14;                               /* state 0: lambda = 1e-14 */
	A[1 + 5 * 2] = 1e6;                         /* states 1, 2: [1e-14 1e6; -1 1e-14], */
	A[2 + 5 * 1] = -1;                          /* lambda = 1e-14 +- 1e3 j */
	A[1 + 5 * 1] = A[2 + 5 * 2] = 1e-14;
	A[3 + 5 * 4] = 1;                           /* states 3, 4: w = 1, zeta = 1e-3 */
	A[4 + 5 * 3] = -1;
	A[4 + 5 * 4] = -2e-3;
	pn_mode m[5];
	int count;
	assert_int_equal(pn_modes(&sys, m, &count), PN_OK);
	assert_int_equal(count, 3);
	assert_true(m[0].freq_hz == 0 && m[0].damping == 0 && m[0].re == 0);
	assert_close(m[1].damping, 1e-3, 1e-9, 0);
	assert_close(m[2].freq_hz, 1e3 / 6.283185307179586, 1e-12, 0);
	assert_true(m[2].damping == 0);
	pn_ss_destroy(&sys);
}

/* Stiffness ratios of 1e12 in companion form (x'' + 2 zeta w x' + w^2 x = 0, entries w^2):
 * 0.1 Hz, 5 kHz and 10 MHz oscillators with zeta = 1e-3, a double integrator (a Jordan block,
 * a free rigid-body DOF) and a free integrator, mixed by a diagonal similarity D A D^-1 with
 * D from 1e-6 to 1e6 (the eigenvalues do not change). |A|_1 ~ 1e22: the old threshold
 * n eps |A|_1 read the 0.1 Hz and 5 kHz modes as 0 and undamped. Closed form:
 * f = w / 2 pi, damping zeta; balancing brings each block back to its own scale, so the
 * tolerances are rtol 1e-9 on f and 1e-6 relative on zeta, each also within the mode's own
 * error bound. n_zero = 3 (the structure's count) zeroes exactly the three zeros; n_zero = 0
 * reports them as computed, flagged as not structural. */
static void put_stiff_soft(pn_ss *sys)
{
	const int n = 9;
	double D[9] = {1e6, 1e-6, 1e-3, 1e5, 1e2, 1e-4, 1e-5, 1e4, 1e3};
	put_oscillator(sys->A, n, 0, two_pi * 0.1, 1e-3);
	put_oscillator(sys->A, n, 2, two_pi * 5e3, 1e-3);
	put_oscillator(sys->A, n, 4, two_pi * 1e7, 1e-3);
	AT(sys->A, n, 6, 7) = 1.0;   /* states 6, 7: double integrator; state 8: integrator */
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			AT(sys->A, n, i, j) *= D[i] / D[j];
}

static void test_stiffness_ratio_1e12(void **state)
{
	(void)state;
	pn_ss sys;
	pn_mode m[9];
	int count;
	const double f[3] = {0.1, 5e3, 1e7};
	assert_int_equal(pn_ss_create(&sys, 9, 0, 0), PN_OK);
	put_stiff_soft(&sys);
	assert_int_equal(pn_modes_structural(&sys, 3, m, NULL, NULL, NULL, &count), PN_OK);
	assert_int_equal(count, 6);   /* three zeros, three pairs */
	for (int i = 0; i < 3; i++)
		assert_true(m[i].zero && m[i].freq_hz == 0 && m[i].damping == 0);
	for (int i = 0; i < 3; i++) {
		const pn_mode *md = &m[3 + i];
		double w = two_pi * f[i];
		assert_false(md->zero);
		assert_close(md->freq_hz, f[i], 1e-9, 0.0);
		assert_close(md->damping, 1e-3, 1e-6, 0.0);
		assert_true(fabs(md->re + 1e-3 * w) <= md->error);
		assert_true(md->cond >= 1.0 && md->cond < 1e3);
	}
	/* Without the count, the zeros are reported as dgeevx computed them (here exactly 0:
	 * balancing isolates the triangular blocks), none flagged structural. */
	assert_int_equal(pn_modes_structural(&sys, 0, m, NULL, NULL, NULL, &count), PN_OK);
	for (int i = 0; i < 3; i++)
		assert_true(!m[i].zero && fabs(m[i].re) <= m[i].error && m[i].im == 0);
	assert_close(m[3].freq_hz, 0.1, 1e-9, 0.0);
	pn_ss_destroy(&sys);
}

/* A slow pair is not a zero because the structure allows zeros: the gyroscopic pair of a
 * free spacecraft with a spinning wheel, lambda = +-4.854e-4 j (7.7e-5 Hz), beside a
 * 200 Hz mode, with n_zero = 2 (the wheel's two states). It is far above its error bound,
 * so it stays a pair at its frequency; its real part, 0, reads damping 0. Closed form. */
static void test_slow_pair_is_not_a_zero(void **state)
{
	(void)state;
	pn_ss sys;
	pn_mode m[4];
	int count;
	const double w = 4.854e-4;
	assert_int_equal(pn_ss_create(&sys, 4, 0, 0), PN_OK);
	AT(sys.A, 4, 0, 1) = w;
	AT(sys.A, 4, 1, 0) = -w;
	put_oscillator(sys.A, 4, 2, two_pi * 200.0, 1e-3);
	assert_int_equal(pn_modes_structural(&sys, 2, m, NULL, NULL, NULL, &count), PN_OK);
	assert_int_equal(count, 2);
	assert_false(m[0].zero);
	assert_close(m[0].freq_hz, w / two_pi, 1e-12, 0.0);
	assert_true(m[0].damping == 0);
	assert_close(m[1].damping, 1e-3, 1e-9, 0.0);
	pn_ss_destroy(&sys);
}

/* No states: no modes, and modes may be NULL. */
static void test_no_states(void **state)
{
	(void)state;
	pn_ss sys;
	int count = -1;
	assert_int_equal(pn_ss_create(&sys, 0, 2, 2), PN_OK);
	assert_int_equal(pn_modes(&sys, NULL, &count), PN_OK);
	assert_int_equal(count, 0);
	pn_ss_destroy(&sys);
}

static void test_bad_arguments(void **state)
{
	(void)state;
	pn_ss sys;
	pn_mode modes[2];
	int count = -1;
	assert_int_equal(pn_modes(NULL, modes, &count), PN_EARG);
	assert_int_equal(pn_ss_create(&sys, 2, 0, 0), PN_OK);
	assert_int_equal(pn_modes(&sys, modes, NULL), PN_EARG);
	assert_int_equal(pn_modes(&sys, NULL, &count), PN_EARG);
	sys.A[0] = NAN;
	assert_int_equal(pn_modes(&sys, modes, &count), PN_EARG);
	assert_int_equal(count, 0);
	pn_ss_destroy(&sys);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_block_diagonal_modes),
		cmocka_unit_test(test_equal_frequency_sorts_by_damping),
		cmocka_unit_test(test_dominant_states_ignore_units),
		cmocka_unit_test(test_modes_vectors),
		cmocka_unit_test(test_rounding_is_not_dynamics),
		cmocka_unit_test(test_stiffness_ratio_1e12),
		cmocka_unit_test(test_slow_pair_is_not_a_zero),
		cmocka_unit_test(test_no_states),
		cmocka_unit_test(test_bad_arguments),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
