/* test_campbell.c — mode tracking and whirl labels (campbell.c) on synthetic parametrised
 * systems where the right answer is known:
 *  - two oscillators that cross exactly (ω = 10 rad/s fixed, ω = 5 + p rising, the same
 *    damping, so at p = 5 the eigenvalue is double and the eigenvectors arbitrary), seen in
 *    a fixed mixed basis with one state whose unit changes with p (like a flywheel's
 *    Jz Ω θ̇): each track keeps one physical mode through the crossing, where frequency order
 *    would swap them;
 *  - a spinning rotor (J θ̈x + H θ̇y + k θx = 0, J θ̈y − H θ̇x + k θy = 0, H = p) whose backward
 *    branch crosses an independent oscillator: identities kept, the branch that rises is
 *    labelled forward and the one that falls backward (docs/MODEL.md §4 signs), the oscillator
 *    and the rotor at rest (p = 0) are not labelled;
 *  - pn_whirl_ratio on circular, planar and elliptic orbits, and pn_mac.
 * Frequencies are compared with rtol 1e-9 (simple eigenvalues of 4..6-state systems). */
#include "assert_close.h"
#include "portnet.h"

#include <stdlib.h>
#include <string.h>

#define AT(M, ld, i, j) ((M)[(i) + (size_t)(ld) * (j)])

static const double two_pi = 6.283185307179586476925286766559;

static void put_oscillator(double *A, int n, int i, double omega, double zeta)
{
	AT(A, n, i, i + 1) = 1.0;
	AT(A, n, i + 1, i) = -omega * omega;
	AT(A, n, i + 1, i + 1) = -2.0 * zeta * omega;
}

/* A ← S⁻¹ T⁻¹ A T S: the fixed mixing T = I + 0.3 * (pattern), S = diag(scale). */
static void change_basis(int n, double *A, const double *scale)
{
	double T[36], Ti[36], W[36];
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			AT(T, n, i, j) = (i == j) + (i + 1 == j ? 0.3 : 0.0);   /* unit upper bidiagonal */
	for (int i = 0; i < n; i++)   /* its inverse: (−0.3)^(j−i) above the diagonal */
		for (int j = 0; j < n; j++)
			AT(Ti, n, i, j) = j >= i ? pow(-0.3, j - i) : 0.0;
	memset(W, 0, sizeof W);
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			for (int k = 0; k < n; k++)
				AT(W, n, i, j) += AT(Ti, n, i, k) * AT(A, n, k, j);
	memset(A, 0, sizeof(double) * (size_t)(n * n));
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			for (int k = 0; k < n; k++)
				AT(A, n, i, j) += AT(W, n, i, k) * AT(T, n, k, j) * scale[j] / scale[i];
}

/* The frequency (Hz) of the point on track id, or -1. */
static double freq_of(const pn_campbell_point *pts, int count, int id)
{
	for (int i = 0; i < count; i++)
		if (pts[i].track == id)
			return pts[i].mode.freq_hz;
	return -1.0;
}

static void test_tracks_follow_modes_through_a_crossing(void **state)
{
	(void)state;
	pn_campbell *cb;
	assert_int_equal(pn_campbell_create(&cb, 4), PN_OK);
	int fixed_id = -1, moving_id = -1;
	for (int step = 0; step <= 10; step++) {
		double p = step, scale[4] = {1.0, 1.0, 1.0 + 20.0 * p, 1.0};
		pn_ss sys;
		assert_int_equal(pn_ss_create(&sys, 4, 0, 0), PN_OK);
		put_oscillator(sys.A, 4, 0, 10.0, 0.01);
		put_oscillator(sys.A, 4, 2, 5.0 + p, 0.01);
		change_basis(4, sys.A, scale);
		pn_campbell_point pts[4];
		int count;
		assert_int_equal(pn_campbell_step(cb, &sys, 0, NULL, pts, &count), PN_OK);
		assert_int_equal(count, 2);
		if (step == 0) {   /* sorted by frequency: 5 rad/s first */
			moving_id = pts[0].track;
			fixed_id = pts[1].track;
			assert_true(moving_id != fixed_id);
		}
		assert_close(freq_of(pts, count, fixed_id), 10.0 / two_pi, 1e-9, 0.0);
		assert_close(freq_of(pts, count, moving_id), (5.0 + p) / two_pi, 1e-9, 0.0);
		for (int i = 0; step != 5 && i < count; i++)
			assert_true(pts[i].mac > 0.9);   /* away from the double eigenvalue */
		pn_ss_destroy(&sys);
	}
	pn_campbell_destroy(cb);
}

/* States (θx, θy, θ̇x, θ̇y, q, q̇): the rotor, and an oscillator at 8 rad/s that the backward
 * branch (−H + sqrt(H² + 4Jk)) / 2J crosses at H = 4.5. */
static void rotor(pn_ss *sys, double H)
{
	const double J = 1.0, k = 100.0;
	assert_int_equal(pn_ss_create(sys, 6, 0, 0), PN_OK);
	double *A = sys->A;
	AT(A, 6, 0, 2) = AT(A, 6, 1, 3) = 1.0;
	AT(A, 6, 2, 0) = AT(A, 6, 3, 1) = -k / J;
	AT(A, 6, 2, 3) = -H / J;   /* J θ̈x = −k θx − H θ̇y */
	AT(A, 6, 3, 2) = H / J;    /* J θ̈y = −k θy + H θ̇x */
	AT(A, 6, 2, 2) = AT(A, 6, 3, 3) = -0.02;
	put_oscillator(A, 6, 4, 8.0, 0.005);
}

static const pn_campbell_point *point_of(const pn_campbell_point *pts, int count, int id)
{
	for (int i = 0; i < count; i++)
		if (pts[i].track == id)
			return &pts[i];
	return NULL;
}

static void test_whirl_labels_and_a_crossing_with_the_backward_branch(void **state)
{
	(void)state;
	pn_campbell *cb;
	assert_int_equal(pn_campbell_create(&cb, 6), PN_OK);
	int osc = -1, lower = -1, upper = -1;
	double last_lower = 0.0, last_upper = 0.0;
	for (int step = 0; step <= 9; step++) {
		double H = step;
		pn_ss sys;
		rotor(&sys, H);
		pn_whirl_axes axes = {0, 1, H > 0 ? 1 : 0};
		pn_campbell_point pts[6];
		int count;
		assert_int_equal(pn_campbell_step(cb, &sys, 1, &axes, pts, &count), PN_OK);
		assert_int_equal(count, 3);
		if (step == 0) {   /* 8 rad/s, then the double 10 rad/s */
			osc = pts[0].track;
			lower = pts[1].track;
			upper = pts[2].track;
			for (int i = 0; i < 3; i++)
				assert_int_equal(pts[i].sense, PN_WHIRL_UNKNOWN);
		}
		const pn_campbell_point *po = point_of(pts, count, osc), *pl = point_of(pts, count, lower),
		                        *pu = point_of(pts, count, upper);
		assert_non_null(po);
		assert_non_null(pl);
		assert_non_null(pu);
		assert_close(po->mode.freq_hz, hypot(po->mode.re, po->mode.im) / two_pi, 1e-12, 0.0);
		assert_close(po->mode.freq_hz, 8.0 / two_pi, 1e-9, 0.0);
		assert_int_equal(po->sense, PN_WHIRL_UNKNOWN);
		if (step > 0) {
			/* the track that started as the lower twin may be either branch (the double
			 * eigenvalue has no preferred shape); from then on each branch is monotone */
			if (step == 1 && pl->mode.freq_hz > pu->mode.freq_hz) {
				int t = lower;
				lower = upper;
				upper = t;
				const pn_campbell_point *q = pl;
				pl = pu;
				pu = q;
			}
			assert_true(pl->mode.freq_hz < last_lower || step == 1);
			assert_true(pu->mode.freq_hz > last_upper || step == 1);
			assert_int_equal(pl->sense, PN_WHIRL_BACKWARD);
			assert_int_equal(pu->sense, PN_WHIRL_FORWARD);
			assert_close(pl->whirl, -1.0, 0.0, 1e-6);
			assert_close(pu->whirl, 1.0, 0.0, 1e-6);
		}
		last_lower = pl->mode.freq_hz;
		last_upper = pu->mode.freq_hz;
		pn_ss_destroy(&sys);
	}
	/* H = 9: the backward branch is well below the oscillator it crossed */
	assert_true(last_lower < 0.85 * 8.0 / two_pi);   /* (−9 + sqrt(481)) / 2 = 6.47 rad/s */
	pn_campbell_destroy(cb);
}

static void test_whirl_ratio_and_mac(void **state)
{
	(void)state;
	/* states (x, y): X = 1, Y = −j is x = cos ωt, y = sin ωt, counter-clockwise */
	double fwd[4] = {1, 0, 0, -1}, bwd[4] = {1, 0, 0, 1}, planar[4] = {1, 0, 2, 0};
	double ellipse[4] = {2, 0, 0, -1};   /* semi-axes 2 and 1: 2ab / (a² + b²) = 0.8 */
	pn_whirl_axes plus = {0, 1, 1}, minus = {0, 1, -1}, rest = {0, 1, 0};
	assert_close(pn_whirl_ratio(2, fwd, 1, &plus), 1.0, 1e-15, 0.0);
	assert_close(pn_whirl_ratio(2, bwd, 1, &plus), -1.0, 1e-15, 0.0);
	assert_close(pn_whirl_ratio(2, fwd, 1, &minus), -1.0, 1e-15, 0.0);
	assert_close(pn_whirl_ratio(2, planar, 1, &plus), 0.0, 0.0, 1e-15);
	assert_close(pn_whirl_ratio(2, ellipse, 1, &plus), 0.8, 1e-15, 0.0);
	assert_close(pn_whirl_ratio(2, fwd, 1, &rest), 0.0, 0.0, 0.0);
	assert_close(pn_mac(2, fwd, fwd), 1.0, 1e-15, 0.0);
	assert_close(pn_mac(2, fwd, bwd), 0.0, 0.0, 1e-15);
	double rotated[4] = {0, 2, 2, 0};   /* 2j * fwd: the same shape */
	assert_close(pn_mac(2, fwd, rotated), 1.0, 1e-15, 0.0);
	double zero[4] = {0};
	assert_close(pn_mac(2, fwd, zero), 0.0, 0.0, 0.0);
}

static void test_bad_arguments(void **state)
{
	(void)state;
	pn_campbell *cb = (pn_campbell *)&cb;
	assert_int_equal(pn_campbell_create(&cb, -1), PN_EARG);
	assert_null(cb);
	assert_int_equal(pn_campbell_create(&cb, 2), PN_OK);
	pn_ss sys;
	assert_int_equal(pn_ss_create(&sys, 3, 0, 0), PN_OK);
	pn_campbell_point pts[3];
	int count = 5;
	assert_int_equal(pn_campbell_step(cb, &sys, 0, NULL, pts, &count), PN_EARG);   /* nx 3 != 2 */
	assert_int_equal(count, 0);
	pn_ss_destroy(&sys);
	pn_campbell_destroy(cb);
	pn_campbell_destroy(NULL);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_tracks_follow_modes_through_a_crossing),
		cmocka_unit_test(test_whirl_labels_and_a_crossing_with_the_backward_branch),
		cmocka_unit_test(test_whirl_ratio_and_mac),
		cmocka_unit_test(test_bad_arguments),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
