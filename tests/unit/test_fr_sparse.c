/* test_fr_sparse.c — the direct path of the frequency response by sparse LU (fr_sparse.c,
 * KLU), against a long-double solve (11 more bits than any double path):
 *  - netlists/pointing_isolator.pn (Omega = 25 Hz, 36 states), sparse LU forced: every entry
 *    above 1e-6 of the largest within 1e-8 of itself, 0.01 Hz .. 1 kHz, the test the dense
 *    direct path passes (test_sweep.c); the Hessenberg and modal paths fail it by 7e-2;
 *  - a damped spring-mass chain of 100 masses (200 states, ζ of its modes 1e-3 .. 4e-2) in
 *    the rule's hands: the sparse path is chosen, and every entry of three outputs (the
 *    driven mass, its neighbour five masses on, the driven mass's velocity) is within 1e-8 of
 *    the long-double solve at 24 frequencies that cover the decades of its modes and go
 *    through the first lightly damped resonances (measured worst below 1e-11);
 *  - one response sweep on 1 and 2 threads gives the same bits (the factors of a point depend
 *    on its frequency alone), and the dense direct path agrees to 1e-10;
 *  - a frequency on an undamped pole is refused (PN_EPOLE), never inf or NaN;
 *  - a workspace made for the direct path alone refuses the paths it has no data for. */
#include "assert_close.h"
#include "compile.h"
#include "fr_sparse.h"
#include "portnet.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

static const double two_pi = 6.283185307179586476925286766559;

/* G(jω) in long double by Gaussian elimination with partial pivoting on jωI − A as given
 * (the reference of test_sweep.c, written again here: each test file stands alone). */
static void long_double_response(const pn_ss *s, double omega, long double *G)
{
	typedef long double complex lc;
	int n = s->nx, nu = s->nu, ny = s->ny;
	lc *M = malloc(sizeof(lc) * (size_t)n * (size_t)n), *X = malloc(sizeof(lc) * (size_t)n * (size_t)nu);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			M[i + (size_t)n * j] = (i == j ? omega * I : 0) - (long double)s->A[i + (size_t)n * j];
	for (int i = 0; i < n * nu; i++)
		X[i] = s->B[i];
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			p = cabsl(M[i + (size_t)n * k]) > cabsl(M[p + (size_t)n * k]) ? i : p;
		for (int j = 0; j < n && p != k; j++) {
			lc t = M[k + (size_t)n * j];
			M[k + (size_t)n * j] = M[p + (size_t)n * j];
			M[p + (size_t)n * j] = t;
		}
		for (int j = 0; j < nu && p != k; j++) {
			lc t = X[k + (size_t)n * j];
			X[k + (size_t)n * j] = X[p + (size_t)n * j];
			X[p + (size_t)n * j] = t;
		}
		for (int i = k + 1; i < n; i++) {
			if (M[i + (size_t)n * k] == 0)
				continue;   /* sparse: most rows have nothing to eliminate */
			lc f = M[i + (size_t)n * k] / M[k + (size_t)n * k];
			for (int j = k; j < n; j++)
				M[i + (size_t)n * j] -= f * M[k + (size_t)n * j];
			for (int j = 0; j < nu; j++)
				X[i + (size_t)n * j] -= f * X[k + (size_t)n * j];
		}
	}
	for (int c = 0; c < nu; c++)
		for (int k = n - 1; k >= 0; k--) {
			lc t = X[k + (size_t)n * c];
			for (int j = k + 1; j < n; j++)
				t -= M[k + (size_t)n * j] * X[j + (size_t)n * c];
			X[k + (size_t)n * c] = t / M[k + (size_t)n * k];
		}
	for (int c = 0; c < nu; c++)
		for (int r = 0; r < ny; r++) {
			lc t = s->D[r + ny * c];
			for (int i = 0; i < n; i++)
				t += (long double)s->C[r + (size_t)ny * i] * X[i + (size_t)n * c];
			G[2 * (r + ny * c)] = creall(t);
			G[2 * (r + ny * c) + 1] = cimagl(t);
		}
	free(M);
	free(X);
}

/* Every entry of fr's response at omega above 1e-6 of the largest, within tol of itself
 * against the long-double solve; returns how many were checked. */
static int check_entries(pn_fr *fr, const pn_ss *sys, double omega, double tol)
{
	int n = sys->ny * sys->nu;
	double *G = malloc(sizeof(double) * 2 * (size_t)n);
	long double *ref = malloc(sizeof(long double) * 2 * (size_t)n);
	double rc;
	assert_int_equal(pn_fr_eval(fr, omega, G, &rc), PN_OK);
	long_double_response(sys, omega, ref);
	long double top = 0.0L;
	for (int i = 0; i < n; i++)
		top = fmaxl(top, hypotl(ref[2 * i], ref[2 * i + 1]));
	int checked = 0;
	for (int i = 0; i < n; i++) {
		long double mag = hypotl(ref[2 * i], ref[2 * i + 1]);
		if (mag < 1e-6L * top)
			continue;
		assert_close((double)(hypotl(G[2 * i] - ref[2 * i], G[2 * i + 1] - ref[2 * i + 1]) / mag), 0.0, 0.0, tol);
		checked++;
	}
	free(G);
	free(ref);
	return checked;
}

static void test_pointing_isolator_entries_forced_sparse(void **state)
{
	(void)state;
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	ParamOverride ov = {"Omega", "25 Hz"};
	Model m;
	assert_int_equal(compile_file(&arena, &diag, "netlists/pointing_isolator.pn", &ov, 1, &m), 0);
	pn_fr *fr;
	assert_int_equal(pn_fr_create_path(&fr, &m.sys, PN_FR_PATH_SPARSE), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_SPARSE);
	int checked = 0;
	for (int k = 0; k < 41; k++)
		checked += check_entries(fr, &m.sys, two_pi * pow(10.0, -2.0 + 5.0 * k / 40), 1e-8);
	assert_true(checked > 41 * 5);
	pn_fr_destroy(fr);
	model_free(&m);
	diag_free(&diag);
	arena_free(&arena);
}

/* x = (q, q'), M q'' + C q' + K q = e_0 u with unit masses, springs k_i = 1e4 (1 + i/10)
 * between neighbours (the first to the ground) and Rayleigh damping C = 1e-4 K + 0.01 I:
 * the modes run from ~1 to ~300 rad/s with ζ from 1e-3 to 4e-2. Outputs q_0, q_5, q'_0. */
static void chain(pn_ss *s, int masses)
{
	int n = 2 * masses;
	assert_int_equal(pn_ss_create(s, n, 1, 3), PN_OK);
	double *K = calloc((size_t)masses * (size_t)masses, sizeof(double));
	for (int i = 0; i < masses; i++) {
		double k = 1e4 * (1.0 + i / 10.0);   /* spring i: between mass i - 1 (or ground) and i */
		K[i + (size_t)masses * i] += k;
		if (i > 0) {
			K[(i - 1) + (size_t)masses * (i - 1)] += k;
			K[i + (size_t)masses * (i - 1)] -= k;
			K[(i - 1) + (size_t)masses * i] -= k;
		}
	}
	for (int i = 0; i < masses; i++) {
		s->A[i + (size_t)n * (masses + i)] = 1.0;
		for (int j = 0; j < masses; j++) {
			double kij = K[i + (size_t)masses * j];
			s->A[masses + i + (size_t)n * j] = -kij;
			s->A[masses + i + (size_t)n * (masses + j)] = -(1e-4 * kij + (i == j ? 0.01 : 0.0));
		}
	}
	s->B[masses] = 1.0;
	s->C[0 + 3 * 0] = 1.0;
	s->C[1 + 3 * 5] = 1.0;
	s->C[2 + 3 * (size_t)masses] = 1.0;
	free(K);
}

static void test_chain_entries_and_rule(void **state)
{
	(void)state;
	pn_ss s;
	chain(&s, 100);
	pn_fr *fr, *dense;
	assert_int_equal(pn_fr_create_path(&fr, &s, PN_FR_PATH_DIRECT), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_SPARSE);   /* 200 states, 3 per row */
	assert_int_equal(pn_fr_create_path(&dense, &s, PN_FR_PATH_DENSE_LU), PN_OK);
	assert_int_equal(pn_fr_get_path(dense), PN_FR_PATH_DIRECT);
	int checked = 0;
	for (int k = 0; k < 24; k++) {
		double omega = pow(10.0, -1.0 + 4.0 * k / 23);   /* 0.1 .. 1000 rad/s */
		checked += check_entries(fr, &s, omega, 1e-8);
	}
	/* through the first resonances, where refinement matters most */
	double w1 = 0.0;
	{
		pn_mode *modes = malloc(sizeof *modes * (size_t)s.nx);
		int count;
		assert_int_equal(pn_modes(&s, modes, &count), PN_OK);
		w1 = modes[0].im;
		checked += check_entries(fr, &s, modes[0].im, 1e-8);
		checked += check_entries(fr, &s, modes[3].im, 1e-8);
		free(modes);
	}
	assert_true(w1 > 0.0);
	assert_true(checked >= 3 * 20);
	long refactored, fresh;
	pni_freqresp_sparse_stats(fr, &refactored, &fresh);
	assert_int_equal(refactored + fresh, 26);
	/* the dense direct path, on the same coordinates: the same numbers to rounding */
	double G[6], Gd[6];
	for (int k = 0; k < 10; k++) {
		double omega = pow(10.0, -1.0 + 4.0 * k / 9);
		assert_int_equal(pn_fr_eval(fr, omega, G, NULL), PN_OK);
		assert_int_equal(pn_fr_eval(dense, omega, Gd, NULL), PN_OK);
		for (int i = 0; i < 3; i++)
			assert_close(hypot(G[2 * i] - Gd[2 * i], G[2 * i + 1] - Gd[2 * i + 1]), 0.0, 0.0,
			             1e-10 * hypot(Gd[2 * i], Gd[2 * i + 1]));
	}
	pn_fr_destroy(fr);
	pn_fr_destroy(dense);
	pn_ss_destroy(&s);
}

static void test_threads_identical_on_sparse_path(void **state)
{
	(void)state;
	pn_ss s;
	chain(&s, 100);
	enum { NF = 120 };
	double omega[NF];
	for (int k = 0; k < NF; k++)
		omega[k] = pow(10.0, -1.0 + 4.0 * k / (NF - 1));
	size_t size = sizeof(double) * 6 * NF;
	double *one = malloc(size), *two = malloc(size);
	pn_sweep_opts o1 = {PN_SWEEP_RESPONSE, 0, 1}, o2 = {PN_SWEEP_RESPONSE, 0, 2};
	assert_int_equal(pn_sweep(1, &s, NF, omega, &o1, one, NULL, NULL, NULL), PN_OK);
	assert_int_equal(pn_sweep(1, &s, NF, omega, &o2, two, NULL, NULL, NULL), PN_OK);
	assert_memory_equal(one, two, size);
	free(one);
	free(two);
	pn_ss_destroy(&s);
}

static void test_pole_and_paths(void **state)
{
	(void)state;
	pn_ss s;
	chain(&s, 60);
	for (int i = 0; i < s.nx; i++)   /* no damping: the modes are poles on the axis */
		for (int j = 60; j < 120; j++)
			if (i >= 60)
				s.A[i + (size_t)s.nx * j] = 0.0;
	pn_mode *modes = malloc(sizeof *modes * (size_t)s.nx);
	int count;
	assert_int_equal(pn_modes(&s, modes, &count), PN_OK);
	pn_fr *fr;
	assert_int_equal(pn_fr_create_path(&fr, &s, PN_FR_PATH_SPARSE), PN_OK);
	double G[6] = {7, 7, 7, 7, 7, 7}, rc = 1.0;
	assert_int_equal(pn_fr_eval(fr, modes[2].im, G, &rc), PN_EPOLE);
	assert_true(rc < PN_FR_RCOND_TOL);
	assert_true(G[0] == 7.0 && G[5] == 7.0);   /* untouched */
	assert_int_equal(pn_fr_eval(fr, 0.5 * (modes[2].im + modes[3].im), G, &rc), PN_OK);
	assert_true(rc >= PN_FR_RCOND_TOL);
	assert_int_equal(pn_fr_set_path(fr, PN_FR_PATH_AUTO), PN_EARG);
	assert_int_equal(pn_fr_set_path(fr, PN_FR_PATH_HESSENBERG), PN_EARG);
	assert_int_equal(pn_fr_set_path(fr, PN_FR_PATH_DENSE_LU), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_DIRECT);
	pn_fr *copy;
	assert_int_equal(pn_fr_copy(&copy, fr), PN_OK);
	assert_int_equal(pn_fr_get_path(copy), PN_FR_PATH_DIRECT);
	assert_int_equal(pn_fr_set_path(copy, PN_FR_PATH_SPARSE), PN_OK);
	assert_int_equal(pn_fr_get_path(copy), PN_FR_PATH_SPARSE);
	pn_fr_destroy(copy);
	assert_int_equal(pn_fr_create_path(&copy, &s, 99), PN_EARG);
	assert_null(copy);
	pn_fr_destroy(fr);
	free(modes);
	pn_ss_destroy(&s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_pointing_isolator_entries_forced_sparse),
		cmocka_unit_test(test_chain_entries_and_rule),
		cmocka_unit_test(test_threads_identical_on_sparse_path),
		cmocka_unit_test(test_pole_and_paths),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
