/* test_freqresp.c — frequency response: the Hessenberg path against the dense-LU oracle on a
 * lightly damped 20-state system in a random basis (and on one that dgebal permutes),
 * against the closed form 1/(m s² + c s + k), poles hit exactly (PN_EPOLE, G untouched),
 * and singular values of diagonal systems.
 * Tolerances: both paths are backward stable, so at a point with condition number κ they
 * agree to ~ κ eps; near the ζ = 1e-3 resonances κ ~ 1e3..1e6, hence 1e-10 relative to
 * max |G_ij| at each point. The closed forms are compared with rtol 1e-12 (a few ulps of a
 * 4-state solve, with κ ~ 1e3 at the ζ = 0.005 resonance). Singular values: rtol 1e-14. */
#include "assert_close.h"
#include "fr_error.h"
#include "portnet.h"

#include <complex.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#define AT(M, ld, i, j) ((M)[(i) + (size_t)(ld) * (j)])
#define RE(G, ld, i, j) ((G)[2 * ((i) + (size_t)(ld) * (j))])
#define IM(G, ld, i, j) ((G)[2 * ((i) + (size_t)(ld) * (j)) + 1])

static const double two_pi = 6.283185307179586476925286766559;

static double rnd(unsigned long long *state)
{
	*state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*state >> 11) / 4503599627370496.0 - 1.0;
}

static void put_oscillator(double *A, int n, int i, double omega, double zeta)
{
	AT(A, n, i, i + 1) = 1.0;
	AT(A, n, i + 1, i) = -omega * omega;
	AT(A, n, i + 1, i + 1) = -2.0 * zeta * omega;
}

/* A = T A0 T^-1 (T random, diagonally weighted so it is reasonably conditioned). */
static void change_basis(int n, double *A, unsigned long long *seed)
{
	double *T = malloc(sizeof(double) * n * n), *Tinv = calloc((size_t)n * n, sizeof(double));
	double *TA = calloc((size_t)n * n, sizeof(double));
	lapack_int *ipiv = malloc(sizeof(lapack_int) * n);
	double *Tlu = malloc(sizeof(double) * n * n);
	for (int i = 0; i < n * n; i++)
		T[i] = rnd(seed);
	for (int i = 0; i < n; i++) {
		AT(T, n, i, i) += 4.0;
		AT(Tinv, n, i, i) = 1.0;
	}
	memcpy(Tlu, T, sizeof(double) * n * n);
	assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, n, n, Tlu, n, ipiv, Tinv, n), 0);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			for (int p = 0; p < n; p++)
				AT(TA, n, i, j) += AT(T, n, i, p) * AT(A, n, p, j);
	memset(A, 0, sizeof(double) * n * n);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			for (int p = 0; p < n; p++)
				AT(A, n, i, j) += AT(TA, n, i, p) * AT(Tinv, n, p, j);
	free(T);
	free(Tinv);
	free(TA);
	free(ipiv);
	free(Tlu);
}

/* 10 oscillators, ζ = 1e-3, from 1 Hz to 20 Hz, each in the scaled coordinates
 * (q, q'/ωn) so that A is O(ωn) rather than O(ωn²): at a resonance rcond(jωI − A) is then
 * ~ 2ζ ωn / ωmax ~ 1e-4, and the two paths can agree to 1e-10. */
#define NOSC 10
static const double osc_hz[NOSC] = {1.0, 1.4, 2.1, 3.0, 4.4, 6.0, 8.5, 11.0, 15.0, 20.0};
static const double osc_zeta = 1e-3;

static void put_scaled_oscillator(double *A, int n, int i, double omega, double zeta)
{
	AT(A, n, i, i + 1) = omega;
	AT(A, n, i + 1, i) = -omega;
	AT(A, n, i + 1, i + 1) = -2.0 * zeta * omega;
}

static void lightly_damped_system(pn_ss *sys)
{
	unsigned long long seed = 2018;
	int n = 2 * NOSC;
	assert_int_equal(pn_ss_create(sys, n, 3, 2), PN_OK);
	for (int k = 0; k < NOSC; k++)
		put_scaled_oscillator(sys->A, n, 2 * k, two_pi * osc_hz[k], osc_zeta);
	change_basis(n, sys->A, &seed);
	for (int i = 0; i < n * 3; i++)
		sys->B[i] = rnd(&seed);
	for (int i = 0; i < 2 * n; i++)
		sys->C[i] = rnd(&seed);
	for (int i = 0; i < 6; i++)
		sys->D[i] = rnd(&seed);
}

/* max |Ga_ij − Gb_ij| <= rtol max |Gb_ij| */
static void assert_response_close(const double *Ga, const double *Gb, int ny, int nu,
                                  double rtol)
{
	double scale = 0.0;
	for (int i = 0; i < ny * nu; i++)
		scale = fmax(scale, hypot(Gb[2 * i], Gb[2 * i + 1]));
	for (int i = 0; i < ny * nu; i++) {
		assert_close(Ga[2 * i], Gb[2 * i], 0.0, rtol * scale);
		assert_close(Ga[2 * i + 1], Gb[2 * i + 1], 0.0, rtol * scale);
	}
}

static void assert_paths_agree(const pn_ss *sys, pn_fr *fr, double omega)
{
	double Gh[2 * 64], Gd[2 * 64], rc_h, rc_d;
	assert_true(sys->ny * sys->nu <= 64);
	assert_int_equal(pn_fr_eval(fr, omega, Gh, &rc_h), PN_OK);
	assert_int_equal(pn_fr_dense(sys, omega, Gd, &rc_d), PN_OK);
	assert_true(rc_h > 0.0 && rc_h <= 1.0 && rc_d > 0.0 && rc_d <= 1.0);
	assert_response_close(Gh, Gd, sys->ny, sys->nu, 1e-10);
}

/* At each resonance: the peak ωn sqrt(1 − 2ζ²), the half-power points ωn (1 ± ζ), and
 * between resonances. */
static void test_hessenberg_matches_dense_near_resonance(void **state)
{
	(void)state;
	pn_ss sys;
	pn_fr *fr;
	lightly_damped_system(&sys);
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	for (int k = 0; k < NOSC; k++) {
		double wn = two_pi * osc_hz[k];
		assert_paths_agree(&sys, fr, wn * sqrt(1.0 - 2.0 * osc_zeta * osc_zeta));
		assert_paths_agree(&sys, fr, wn * (1.0 - osc_zeta));
		assert_paths_agree(&sys, fr, wn * (1.0 + osc_zeta));
		assert_paths_agree(&sys, fr, wn * 1.37);
	}
	assert_paths_agree(&sys, fr, 0.0);
	assert_paths_agree(&sys, fr, -3.0);   /* negative frequency: the conjugate side */
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

/* The same comparison with each path in turn: the lightly damped system is well conditioned
 * in its modes, so pn_fr_create picks the modal path; forced, the Hessenberg path and the
 * direct path must agree with the dense oracle too (1e-10 of max|G| all). */
static void test_both_paths_match_dense(void **state)
{
	(void)state;
	pn_ss sys;
	lightly_damped_system(&sys);
	for (int path = 0; path < 3; path++) {
		pn_fr *fr;
		assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
		static const int set[3] = {PN_FR_PATH_AUTO, PN_FR_PATH_HESSENBERG, PN_FR_PATH_DIRECT};
		static const int taken[3] = {PN_FR_PATH_MODAL, PN_FR_PATH_HESSENBERG, PN_FR_PATH_DIRECT};
		assert_int_equal(pn_fr_set_path(fr, set[path]), PN_OK);
		assert_int_equal(pn_fr_get_path(fr), taken[path]);
		for (int k = 0; k < NOSC; k++) {
			double wn = two_pi * osc_hz[k];
			assert_paths_agree(&sys, fr, wn * sqrt(1.0 - 2.0 * osc_zeta * osc_zeta));
			assert_paths_agree(&sys, fr, wn * (1.0 + osc_zeta));
			assert_paths_agree(&sys, fr, wn * 0.61);
		}
		pn_fr_destroy(fr);
	}
	pn_ss_destroy(&sys);
}

/* The modal path's real terms beside its pairs: three lightly damped oscillators, an
 * overdamped one (ζ = 3: two real poles), two first-order lags and a pole at −40 Hz, in a
 * random basis. Modal against dense at each resonance, between, on the real poles' corner
 * frequencies, at negative frequencies and at scales where |jω − λ|² over- or underflows
 * (1e-10 of max |G|, as the other comparisons). */
static void test_modal_with_real_poles(void **state)
{
	(void)state;
	static const double hz[3] = {2.0, 7.5, 31.0};
	unsigned long long seed = 7;
	int n = 11;
	pn_ss sys;
	assert_int_equal(pn_ss_create(&sys, n, 2, 3), PN_OK);
	for (int k = 0; k < 3; k++)
		put_scaled_oscillator(sys.A, n, 2 * k, two_pi * hz[k], osc_zeta);
	put_scaled_oscillator(sys.A, n, 6, two_pi * 4.0, 3.0);
	AT(sys.A, n, 8, 8) = -two_pi * 0.3;
	AT(sys.A, n, 9, 9) = -two_pi * 12.0;
	AT(sys.A, n, 10, 10) = -two_pi * 40.0;
	change_basis(n, sys.A, &seed);
	for (int i = 0; i < n * 2; i++)
		sys.B[i] = rnd(&seed);
	for (int i = 0; i < 3 * n; i++)
		sys.C[i] = rnd(&seed);
	for (int i = 0; i < 6; i++)
		sys.D[i] = rnd(&seed);
	pn_fr *fr;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_MODAL);
	for (int k = 0; k < 3; k++) {
		double wn = two_pi * hz[k];
		assert_paths_agree(&sys, fr, wn * sqrt(1.0 - 2.0 * osc_zeta * osc_zeta));
		assert_paths_agree(&sys, fr, -wn * (1.0 + osc_zeta));
		assert_paths_agree(&sys, fr, wn * 1.37);
	}
	/* the overdamped pair at 4 (3 -+ sqrt 8) Hz */
	static const double corner_hz[] = {0.3, 12.0, 40.0, 0.686291501015239, 23.31370849898476, -0.3, 1e-3, 1e3};
	for (size_t i = 0; i < sizeof corner_hz / sizeof corner_hz[0]; i++)
		assert_paths_agree(&sys, fr, two_pi * corner_hz[i]);
	/* where |jω − λ|² leaves the doubles: ω = ±1e200; and the whole system slowed down by
	 * 1e-150 (poles and frequencies near 1e-149, |jω − λ|² below the plain range 1e-290,
	 * G 1e150 times larger; at 1e-200 dgeev and zgetrf themselves disagree under valgrind) */
	assert_paths_agree(&sys, fr, 1e200);
	assert_paths_agree(&sys, fr, -1e200);
	pn_fr_destroy(fr);
	for (int i = 0; i < n * n; i++)
		sys.A[i] *= 1e-150;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_MODAL);
	for (int k = 0; k < 3; k++)
		assert_paths_agree(&sys, fr, 1e-150 * two_pi * hz[k] * sqrt(1.0 - 2.0 * osc_zeta * osc_zeta));
	assert_paths_agree(&sys, fr, 1e-150 * two_pi * 0.3);
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

/* pn_fr_copy: on both paths the copy gives the source's bits at every frequency, and keeps
 * them after the source is gone (it owns all it uses). */
static void test_copy_gives_the_same_bits(void **state)
{
	(void)state;
	pn_ss sys;
	lightly_damped_system(&sys);
	for (int path = 0; path < 2; path++) {
		pn_fr *fr, *copy;
		assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
		if (path)
			assert_int_equal(pn_fr_set_path(fr, PN_FR_PATH_HESSENBERG), PN_OK);
		assert_int_equal(pn_fr_copy(&copy, fr), PN_OK);
		assert_int_equal(pn_fr_get_path(copy), pn_fr_get_path(fr));
		double Ga[2 * 6], Gb[2 * 6], ra, rb;
		double omega[4] = {0.0, 3.1, two_pi * osc_hz[4], -40.0};
		for (int k = 0; k < 4; k++) {
			assert_int_equal(pn_fr_eval(fr, omega[k], Ga, &ra), PN_OK);
			assert_int_equal(pn_fr_eval(copy, omega[k], Gb, &rb), PN_OK);
			assert_memory_equal(Ga, Gb, sizeof Ga);
			assert_true(ra == rb);
		}
		pn_fr_destroy(fr);   /* Ga holds its last point, omega[3] */
		memset(Gb, 0, sizeof Gb);
		assert_int_equal(pn_fr_eval(copy, omega[3], Gb, &rb), PN_OK);
		assert_memory_equal(Ga, Gb, sizeof Ga);
		pn_fr_destroy(copy);
	}
	pn_fr *none;
	assert_int_equal(pn_fr_copy(&none, NULL), PN_EARG);
	assert_null(none);
	pn_ss_destroy(&sys);
}

/* pn_fr_set_path in any order: after the direct path the Hessenberg and automatic (modal)
 * paths give the bits of a workspace that never left them, at a resonance and at ω = 0
 * (where AUTO takes the Hessenberg solve); MODAL is reported, never set. */
static void test_path_switches_back(void **state)
{
	(void)state;
	pn_ss sys;
	lightly_damped_system(&sys);
	static const int order[4] = {PN_FR_PATH_DIRECT, PN_FR_PATH_HESSENBERG, PN_FR_PATH_DIRECT,
	                             PN_FR_PATH_AUTO};
	double omega[2] = {two_pi * osc_hz[2], 0.0};
	pn_fr *fr, *fresh;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	for (int i = 0; i < 4; i++) {
		assert_int_equal(pn_fr_set_path(fr, order[i]), PN_OK);
		assert_int_equal(pn_fr_create(&fresh, &sys), PN_OK);
		assert_int_equal(pn_fr_set_path(fresh, order[i]), PN_OK);
		assert_int_equal(pn_fr_get_path(fr), pn_fr_get_path(fresh));
		for (int k = 0; k < 2; k++) {
			double Ga[2 * 6], Gb[2 * 6], ra, rb;
			assert_int_equal(pn_fr_eval(fr, omega[k], Ga, &ra), PN_OK);
			assert_int_equal(pn_fr_eval(fresh, omega[k], Gb, &rb), PN_OK);
			assert_memory_equal(Ga, Gb, sizeof Ga);
			assert_true(ra == rb);
		}
		pn_fr_destroy(fresh);
	}
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_MODAL);
	assert_int_equal(pn_fr_set_path(fr, PN_FR_PATH_MODAL), PN_EARG);   /* reported, not set */
	assert_int_equal(pn_fr_set_path(fr, 7), PN_EARG);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_MODAL);
	assert_int_equal(pn_fr_set_path(NULL, PN_FR_PATH_DIRECT), PN_EARG);
	assert_int_equal(pn_fr_get_path(NULL), PN_EARG);
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

/* x'' + 9x = u with the velocity state scaled by 1e10 (x = z1, x' = 1e10 z2): jωI − A as given
 * has rcond 1e-20 at ω = 1, far from the poles ±3j, and the direct path refused the point
 * before it took the balanced model; it must give 1/(9 − ω²) = 0.125 (1e-12) at the
 * Hessenberg path's rcond. */
static void test_direct_path_on_a_badly_scaled_model(void **state)
{
	(void)state;
	pn_ss sys;
	assert_int_equal(pn_ss_create(&sys, 2, 1, 1), PN_OK);
	AT(sys.A, 2, 0, 1) = 1e10;
	AT(sys.A, 2, 1, 0) = -9.0 / 1e10;
	sys.B[1] = 1.0 / 1e10;
	sys.C[0] = 1.0;
	pn_fr *direct, *hess;
	assert_int_equal(pn_fr_create(&direct, &sys), PN_OK);
	assert_int_equal(pn_fr_create(&hess, &sys), PN_OK);
	assert_int_equal(pn_fr_set_path(direct, PN_FR_PATH_DIRECT), PN_OK);
	assert_int_equal(pn_fr_set_path(hess, PN_FR_PATH_HESSENBERG), PN_OK);
	double G[2], H[2], rd, rh;
	assert_int_equal(pn_fr_eval(direct, 1.0, G, &rd), PN_OK);
	assert_int_equal(pn_fr_eval(hess, 1.0, H, &rh), PN_OK);
	assert_close(G[0], 0.125, 1e-12, 0.0);
	assert_close(G[1], 0.0, 0.0, 1e-15);
	assert_true(rd > 0.1 && rh > 0.1);
	pn_fr_destroy(direct);
	pn_fr_destroy(hess);
	pn_ss_destroy(&sys);
}

/* A Jordan block (a double integrator) has no eigenvector basis: the Hessenberg path runs. */
static void test_defective_takes_hessenberg(void **state)
{
	(void)state;
	pn_ss sys;
	assert_int_equal(pn_ss_create(&sys, 2, 1, 1), PN_OK);
	sys.A[2] = 1;   /* A = [0 1; 0 0] */
	sys.B[1] = 1;
	sys.C[0] = 1;
	pn_fr *fr;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_HESSENBERG);
	double G[2], rcond;
	assert_int_equal(pn_fr_eval(fr, 2.0, G, &rcond), PN_OK);
	assert_close(G[0], -0.25, 1e-14, 0);   /* 1 / (j w)^2 at w = 2 */
	assert_close(G[1], 0, 0, 1e-15);
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

/* Renumbers the states: new state i is old state order[i] (A, B, C permuted alike). */
static void renumber_states(pn_ss *sys, const int *order)
{
	int n = sys->nx;
	pn_ss old;
	assert_int_equal(pn_ss_copy(&old, sys), PN_OK);
	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			AT(sys->A, n, i, j) = AT(old.A, n, order[i], order[j]);
		for (int j = 0; j < sys->nu; j++)
			AT(sys->B, n, i, j) = AT(old.B, n, order[i], j);
		for (int r = 0; r < sys->ny; r++)
			AT(sys->C, sys->ny, r, i) = AT(old.C, sys->ny, r, order[i]);
	}
	pn_ss_destroy(&old);
}

/* x = S z with S = diag(scale): A ← S^-1 A S, B ← S^-1 B, C ← C S. */
static void rescale_states(pn_ss *sys, const double *scale)
{
	int n = sys->nx;
	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			AT(sys->A, n, i, j) *= scale[j] / scale[i];
		for (int j = 0; j < sys->nu; j++)
			AT(sys->B, n, i, j) /= scale[i];
		for (int r = 0; r < sys->ny; r++)
			AT(sys->C, sys->ny, r, i) *= scale[i];
	}
}

/* The 20-state system plus a state whose row is zero off the diagonal (eigenvalue −5) and
 * one whose column is (−7), moved to states 5 and 21 so that isolating them is a 3-cycle
 * (not an involution, which would hide a permutation applied backwards), and every state
 * rescaled by 1e-2 .. 1e2: dgebal must permute and scale, and B and C must follow. */
static void test_balancing_permutation_matches_dense(void **state)
{
	(void)state;
	pn_ss small, sys;
	unsigned long long seed = 77;
	lightly_damped_system(&small);
	int n = small.nx + 2, m = small.nx, order[22];
	assert_int_equal(n, 22);
	assert_int_equal(pn_ss_create(&sys, n, small.nu, small.ny), PN_OK);
	for (int j = 0; j < m; j++)
		for (int i = 0; i < m; i++)
			AT(sys.A, n, i, j) = AT(small.A, m, i, j);
	for (int i = 0; i < m; i++)
		AT(sys.A, n, i, m) = rnd(&seed);          /* row m: only the diagonal */
	AT(sys.A, n, m, m) = -5.0;
	for (int j = 0; j <= m; j++)
		AT(sys.A, n, m + 1, j) = rnd(&seed);       /* column m+1: only the diagonal */
	AT(sys.A, n, m + 1, m + 1) = -7.0;
	for (int i = 0; i < n * sys.nu; i++)
		sys.B[i] = rnd(&seed);
	for (int i = 0; i < n * sys.ny; i++)
		sys.C[i] = rnd(&seed);
	for (int i = 0, next = 0; i < n; i++)
		order[i] = i == 5 ? m : i == n - 1 ? m + 1 : next++;
	renumber_states(&sys, order);
	double scale[22];
	for (int i = 0; i < n; i++)
		scale[i] = pow(10.0, (i * 7) % 5 - 2);
	rescale_states(&sys, scale);
	pn_fr *fr;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	double omegas[] = {0.0, 1.0, 5.0, 7.0, two_pi * 5.0, two_pi * 20.0 * (1.0 + osc_zeta)};
	for (size_t i = 0; i < sizeof omegas / sizeof omegas[0]; i++)
		assert_paths_agree(&sys, fr, omegas[i]);
	pn_fr_destroy(fr);
	pn_ss_destroy(&small);
	pn_ss_destroy(&sys);
}

/* States (q, q', θ, θ'): a mass-spring-damper, and a free double integrator (a Jordan block
 * at 0, driven but unobservable like the bearing spin axis of docs/MODEL.md §3). The transfer from
 * force to q is 1/(m s² + c s + k) whatever the Jordan block does. */
static void test_mass_spring_damper_closed_form(void **state)
{
	(void)state;
	const double m = 2.0, k = 800.0, c = 0.4;
	pn_ss sys;
	pn_fr *fr;
	assert_int_equal(pn_ss_create(&sys, 4, 1, 1), PN_OK);
	AT(sys.A, 4, 0, 1) = 1.0;
	AT(sys.A, 4, 1, 0) = -k / m;
	AT(sys.A, 4, 1, 1) = -c / m;
	AT(sys.A, 4, 2, 3) = 1.0;
	sys.B[1] = 1.0 / m;
	sys.B[3] = 1.0;
	sys.C[0] = 1.0;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	double omegas[] = {0.1, 1.0, 19.0, 19.999, 20.0, 20.001, 21.0, 1e3, 1e5};
	for (size_t i = 0; i < sizeof omegas / sizeof omegas[0]; i++) {
		double w = omegas[i], G[2], Gd[2];
		double den_re = k - m * w * w, den_im = c * w, den2 = den_re * den_re + den_im * den_im;
		double mag = 1.0 / sqrt(den2);
		assert_int_equal(pn_fr_eval(fr, w, G, NULL), PN_OK);
		assert_int_equal(pn_fr_dense(&sys, w, Gd, NULL), PN_OK);
		assert_close(G[0], den_re / den2, 0.0, 1e-12 * mag);
		assert_close(G[1], -den_im / den2, 0.0, 1e-12 * mag);
		assert_close(Gd[0], den_re / den2, 0.0, 1e-12 * mag);
		assert_close(Gd[1], -den_im / den2, 0.0, 1e-12 * mag);
	}
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

/* A chain of NCHAIN masses on springs and dampers, force on the first, position of the last:
 * G falls as 1/ω^(2 NCHAIN) far above the modes, so a fast path that sums modes or works in
 * Hessenberg coordinates cancels terms 1e20 times larger than G there. The reference is a
 * second algorithm: the tridiagonal dynamic stiffness K + jω C − ω² M solved by elimination
 * without pivoting, diagonally dominant far above the modes, so accurate entry by entry.
 * grounded = 0 leaves the chain free (a double eigenvalue at 0: no modal path, the
 * Hessenberg one runs). Masses and stiffnesses spread over 1e4, as a wheel's bearing sits
 * on a spacecraft. */
#define NCHAIN 4
static const double chain_m[NCHAIN] = {2.0, 0.5, 30.0, 1.0};
static const double chain_k[NCHAIN] = {4e5, 2e3, 8e6, 5e4};   /* k[0] to ground (if grounded), k[i] between i−1 and i */
static const double chain_c[NCHAIN] = {40.0, 0.2, 80.0, 5.0};

static void chain_system(pn_ss *sys, int grounded)
{
	int n = 2 * NCHAIN;
	assert_int_equal(pn_ss_create(sys, n, 1, 1), PN_OK);
	for (int i = 0; i < NCHAIN; i++) {
		AT(sys->A, n, i, NCHAIN + i) = 1.0;
		for (int side = 0; side < 2; side++) {   /* the spring below i (side 0) and above it */
			int link = side == 0 ? i : i + 1, other = side == 0 ? i - 1 : i + 1;
			if (link >= NCHAIN || (link == 0 && !grounded))
				continue;
			double k = chain_k[link] / chain_m[i], c = chain_c[link] / chain_m[i];
			AT(sys->A, n, NCHAIN + i, i) -= k;
			AT(sys->A, n, NCHAIN + i, NCHAIN + i) -= c;
			if (other >= 0 && other < NCHAIN) {
				AT(sys->A, n, NCHAIN + i, other) += k;
				AT(sys->A, n, NCHAIN + i, NCHAIN + other) += c;
			}
		}
	}
	sys->B[NCHAIN] = 1.0 / chain_m[0];
	sys->C[NCHAIN - 1] = 1.0;
}

/* x_last / F_first from (K + jω C − ω² M) x = e_1 F. */
static double complex chain_reference(double omega, int grounded)
{
	double complex diag[NCHAIN], off[NCHAIN], rhs[NCHAIN];
	for (int i = 0; i < NCHAIN; i++) {
		diag[i] = -omega * omega * chain_m[i];
		rhs[i] = i == 0 ? 1.0 : 0.0;
		for (int link = i; link <= i + 1; link++)
			if (link < NCHAIN && (link > 0 || grounded))
				diag[i] += chain_k[link] + I * omega * chain_c[link];
		off[i] = i + 1 < NCHAIN ? -(chain_k[i + 1] + I * omega * chain_c[i + 1]) : 0.0;
	}
	for (int i = 1; i < NCHAIN; i++) {   /* forward elimination, then the last unknown */
		double complex f = off[i - 1] / diag[i - 1];
		diag[i] -= f * off[i - 1];
		rhs[i] -= f * rhs[i - 1];
	}
	return rhs[NCHAIN - 1] / diag[NCHAIN - 1];
}

/* From a tenth of the lowest mode to 1e4 times the highest (the chain's modes lie between
 * 0.8 Hz and 90 Hz; G spans 1e-7 to 1e-43 m/N): σ̄ = |G| within 1e-9 on the path AUTO
 * takes, modal (grounded) or Hessenberg (free), where before the fast result alone was off
 * by a factor 1e3 at 10 kHz. The Hessenberg path set explicitly keeps its fast result. */
static void test_roll_off_keeps_its_digits(void **state)
{
	(void)state;
	for (int grounded = 1; grounded >= 0; grounded--) {
		pn_ss sys;
		pn_fr *fr;
		chain_system(&sys, grounded);
		assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
		assert_int_equal(pn_fr_get_path(fr), grounded ? PN_FR_PATH_MODAL : PN_FR_PATH_HESSENBERG);
		for (int p = 0; p <= 60; p++) {
			double hz = 0.05 * pow(10.0, p / 10.0), w = two_pi * hz, G[2], sv;
			double complex ref = chain_reference(w, grounded);
			assert_int_equal(pn_fr_eval(fr, w, G, NULL), PN_OK);
			assert_int_equal(pn_sigma(1, 1, G, &sv), PN_OK);
			assert_close(sv, cabs(ref), 1e-9, 0.0);
			assert_close(G[0], creal(ref), 0.0, 1e-9 * cabs(ref));
			assert_close(G[1], cimag(ref), 0.0, 1e-9 * cabs(ref));
		}
		assert_true(pni_freqresp_fallbacks(fr) > 0);
		pn_fr_destroy(fr);
		pn_ss_destroy(&sys);
	}
}

/* G must stay as it was when the point is refused. */
static void assert_pole(pn_fr *fr, const pn_ss *sys, double omega)
{
	double G[2] = {123.0, 456.0}, rcond = 1.0;
	assert_int_equal(pn_fr_eval(fr, omega, G, &rcond), PN_EPOLE);
	assert_true(rcond < PN_FR_RCOND_TOL);
	assert_true(G[0] == 123.0 && G[1] == 456.0);
	rcond = 1.0;
	assert_int_equal(pn_fr_dense(sys, omega, G, &rcond), PN_EPOLE);
	assert_true(rcond < PN_FR_RCOND_TOL);
	assert_true(G[0] == 123.0 && G[1] == 456.0);
}

/* x'' + 4 x = u: poles ±2j. Hit exactly at ω = ±2, in the natural basis (an exactly zero
 * pivot) and rotated by 30° (rounding leaves a pivot ~ eps: the rcond test catches it).
 * Near the pole (ω = 2 (1 + 1e-8)) the response is large but fine: 1/(4 − ω²). */
static void test_pole_hit_exactly(void **state)
{
	(void)state;
	pn_ss sys;
	pn_fr *fr;
	assert_int_equal(pn_ss_create(&sys, 2, 1, 1), PN_OK);
	put_oscillator(sys.A, 2, 0, 2.0, 0.0);
	sys.B[1] = 1.0;
	sys.C[0] = 1.0;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_pole(fr, &sys, 2.0);
	assert_pole(fr, &sys, -2.0);
	pn_fr *direct;   /* the direct path refuses the pole too, and its copy stays direct */
	assert_int_equal(pn_fr_create(&direct, &sys), PN_OK);
	assert_int_equal(pn_fr_set_path(direct, PN_FR_PATH_DIRECT), PN_OK);
	assert_pole(direct, &sys, 2.0);
	pn_fr *copy;
	assert_int_equal(pn_fr_copy(&copy, direct), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_MODAL);   /* distinct poles: modal, unless direct */
	assert_int_equal(pn_fr_get_path(direct), PN_FR_PATH_DIRECT);
	assert_int_equal(pn_fr_get_path(copy), PN_FR_PATH_DIRECT);
	assert_pole(copy, &sys, -2.0);
	pn_fr_destroy(copy);
	pn_fr_destroy(direct);
	double w = 2.0 * (1.0 + 1e-8), G[2], rcond;
	assert_int_equal(pn_fr_eval(fr, w, G, &rcond), PN_OK);
	assert_close(G[0], 1.0 / (4.0 - w * w), 1e-6, 0.0);
	assert_close(G[1], 0.0, 0.0, 1e-6 * fabs(G[0]));
	pn_fr_destroy(fr);

	/* x = R z with R a rotation: A_z = Rᵀ A R, B_z = Rᵀ B, C_z = C R. */
	double cs = cos(two_pi / 12.0), sn = sin(two_pi / 12.0);
	double R[4] = {cs, sn, -sn, cs}, A[4], B[2], C[2];
	memcpy(A, sys.A, sizeof A);
	for (int i = 0; i < 2; i++)
		for (int j = 0; j < 2; j++) {
			double s = 0.0;
			for (int p = 0; p < 2; p++)
				for (int q = 0; q < 2; q++)
					s += AT(R, 2, p, i) * AT(A, 2, p, q) * AT(R, 2, q, j);
			AT(sys.A, 2, i, j) = s;
		}
	B[0] = R[1] * sys.B[1];
	B[1] = R[3] * sys.B[1];
	C[0] = R[0];
	C[1] = R[2];
	memcpy(sys.B, B, sizeof B);
	memcpy(sys.C, C, sizeof C);
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_pole(fr, &sys, 2.0);
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

/* A double integrator has a double pole at 0: ω = 0 is refused, ω = 0.5 gives −1/ω². */
static void test_rigid_mode_at_zero_frequency(void **state)
{
	(void)state;
	pn_ss sys;
	pn_fr *fr;
	double G[2];
	assert_int_equal(pn_ss_create(&sys, 2, 1, 1), PN_OK);
	AT(sys.A, 2, 0, 1) = 1.0;
	sys.B[1] = 1.0;
	sys.C[0] = 1.0;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_pole(fr, &sys, 0.0);
	assert_int_equal(pn_fr_eval(fr, 0.5, G, NULL), PN_OK);
	assert_close(G[0], -4.0, 1e-14, 0.0);
	assert_close(G[1], 0.0, 0.0, 1e-14);
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

/* A = diag(−1, −2, −3), B = C = I: G = diag(1/(jω + k)), singular values 1/sqrt(ω² + k²),
 * descending. */
static void test_sigma_of_diagonal_system(void **state)
{
	(void)state;
	pn_ss sys;
	pn_fr *fr;
	double G[18], sv[3], w = 1.5;
	assert_int_equal(pn_ss_create(&sys, 3, 3, 3), PN_OK);
	for (int i = 0; i < 3; i++) {
		AT(sys.A, 3, i, i) = -(i + 1.0);
		AT(sys.B, 3, i, i) = 1.0;
		AT(sys.C, 3, i, i) = 1.0;
	}
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_int_equal(pn_fr_eval(fr, w, G, NULL), PN_OK);
	for (int i = 0; i < 3; i++) {
		double k = i + 1.0;
		assert_close(RE(G, 3, i, i), k / (k * k + w * w), 1e-14, 0.0);
		assert_close(IM(G, 3, i, i), -w / (k * k + w * w), 1e-14, 0.0);
	}
	assert_int_equal(pn_sigma(3, 3, G, sv), PN_OK);
	for (int i = 0; i < 3; i++)
		assert_close(sv[i], 1.0 / sqrt(w * w + (i + 1.0) * (i + 1.0)), 1e-14, 0.0);
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);

	/* 2 x 3: [3 0 0; 0 0 4j] has singular values 4, 3. */
	double R[12] = {0};
	RE(R, 2, 0, 0) = 3.0;
	IM(R, 2, 1, 2) = 4.0;
	assert_int_equal(pn_sigma(2, 3, R, sv), PN_OK);
	assert_close(sv[0], 4.0, 1e-14, 0.0);
	assert_close(sv[1], 3.0, 1e-14, 0.0);
}

/* No states: G = D at every frequency, rcond 1. */
static void test_static_system(void **state)
{
	(void)state;
	pn_ss sys;
	pn_fr *fr;
	double G[4], rcond = 0.0;
	assert_int_equal(pn_ss_create(&sys, 0, 1, 2), PN_OK);
	sys.D[0] = 2.0;
	sys.D[1] = -3.0;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_int_equal(pn_fr_eval(fr, 10.0, G, &rcond), PN_OK);
	assert_true(rcond == 1.0);
	assert_true(G[0] == 2.0 && G[1] == 0.0 && G[2] == -3.0 && G[3] == 0.0);
	assert_int_equal(pn_fr_dense(&sys, 10.0, G, NULL), PN_OK);
	assert_true(G[0] == 2.0 && G[2] == -3.0);
	pn_fr_destroy(fr);
	pn_ss_destroy(&sys);
}

static void test_bad_arguments(void **state)
{
	(void)state;
	pn_ss sys;
	pn_fr *fr = (pn_fr *)&sys;   /* must be reset to NULL on failure */
	double G[2], sv[1];
	assert_int_equal(pn_fr_create(NULL, NULL), PN_EARG);
	assert_int_equal(pn_ss_create(&sys, 1, 1, 1), PN_OK);
	sys.A[0] = NAN;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_EARG);
	assert_null(fr);
	assert_int_equal(pn_fr_dense(&sys, 1.0, G, NULL), PN_EARG);
	sys.A[0] = -1.0;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	assert_int_equal(pn_fr_eval(fr, NAN, G, NULL), PN_EARG);
	assert_int_equal(pn_fr_eval(fr, INFINITY, G, NULL), PN_EARG);
	assert_int_equal(pn_fr_eval(fr, 1.0, NULL, NULL), PN_EARG);
	assert_int_equal(pn_fr_eval(NULL, 1.0, G, NULL), PN_EARG);
	assert_int_equal(pn_fr_dense(NULL, 1.0, G, NULL), PN_EARG);
	assert_int_equal(pn_sigma(-1, 1, G, sv), PN_EARG);
	assert_int_equal(pn_sigma(1, 1, NULL, sv), PN_EARG);
	G[0] = NAN;
	assert_int_equal(pn_sigma(1, 1, G, sv), PN_EARG);
	assert_int_equal(pn_sigma(0, 3, NULL, NULL), PN_OK);
	pn_fr_destroy(fr);
	pn_fr_destroy(NULL);
	pn_ss_destroy(&sys);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_hessenberg_matches_dense_near_resonance),
		cmocka_unit_test(test_both_paths_match_dense),
		cmocka_unit_test(test_modal_with_real_poles),
		cmocka_unit_test(test_copy_gives_the_same_bits),
		cmocka_unit_test(test_path_switches_back),
		cmocka_unit_test(test_direct_path_on_a_badly_scaled_model),
		cmocka_unit_test(test_defective_takes_hessenberg),
		cmocka_unit_test(test_balancing_permutation_matches_dense),
		cmocka_unit_test(test_mass_spring_damper_closed_form),
		cmocka_unit_test(test_roll_off_keeps_its_digits),
		cmocka_unit_test(test_pole_hit_exactly),
		cmocka_unit_test(test_rigid_mode_at_zero_frequency),
		cmocka_unit_test(test_sigma_of_diagonal_system),
		cmocka_unit_test(test_static_system),
		cmocka_unit_test(test_bad_arguments),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
