/* test_faults.c — allocation failures through every entry point of libportnet that allocates
 * (SQLite's fault simulation, in miniature). Linked against the test variant of the runtime,
 * $(BUILD)/libportnet_fault.a (-DPNI_FAULT_INJECTION), whose one allocator (storage.c) numbers
 * its requests and fails the one this file names.
 *
 * For each entry: a run without faults counts its requests, N, and gives the reference
 * result; the count must reach the entry's stated minimum, so a site dropped from the helper's
 * path is noticed (tests/golden/runtime_alloc.sh checks that no site bypasses it). Then each
 * request 1..N fails in turn, once, and again with every later request failing too. Each
 * faulted run must
 *   - return PN_ENOMEM (positive: a failure that is not the caller's argument, portnet.h), with
 *     its output owning nothing: a pn_ss zeroed, a workspace pointer NULL, a count 0, so the
 *     caller's destroy is safe; or, where the runtime can do without the block (the thread id
 *     arrays of the sweeps: the calling thread does all the work), PN_OK and the result of the
 *     run without faults, bit for bit; the number of such absorbed failures is stated too;
 *   - leave no block behind: the allocator's live count is 0 once the run's own outputs are
 *     destroyed (and ASan, `make asan`, and memcheck, `make valgrind`, see the same runs).
 * Only the runtime's own requests are counted: LAPACKE's internal work arrays (reported as
 * LAPACK_WORK_MEMORY_ERROR, mapped to PN_ENOMEM by ss.c, freqresp.c and modes.c) are not
 * reached by the hook. Everything runs on the calling thread (threads = 1): the hook's counters
 * are plain. */
#include "portnet.h"
#include "storage.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

long pni_storage_requests, pni_storage_fail_at, pni_storage_live;
int pni_storage_fail_after;

#define AT(M, ld, i, j) ((M)[(i) + (size_t)(ld) * (j)])
#define RESULT_MAX 4096

/* What one run of an entry produced, compared bit for bit with the run without faults. */
typedef struct {
	unsigned char bytes[RESULT_MAX];
	size_t size;
} Result;

static void put(Result *r, const void *p, size_t n)
{
	assert_true(r->size + n <= RESULT_MAX);
	if (n > 0)
		memcpy(r->bytes + r->size, p, n);
	r->size += n;
}

/* ---- models (built by hand: this test links the runtime alone) ---------------------------- */

static const double two_pi = 6.283185307179586476925286766559;

/* Two lightly damped oscillators (1 Hz and 3 Hz, ζ as given), two inputs and two outputs
 * coupled to both, and an invertible D: diagonalisable, so pn_fr_create takes the modal path. */
static void oscillators(pn_ss *sys, double zeta)
{
	assert_int_equal(pn_ss_create(sys, 4, 2, 2), PN_OK);
	for (int k = 0; k < 2; k++) {
		double w = two_pi * (1.0 + 2.0 * k);
		AT(sys->A, 4, 2 * k, 2 * k + 1) = 1.0;
		AT(sys->A, 4, 2 * k + 1, 2 * k) = -w * w;
		AT(sys->A, 4, 2 * k + 1, 2 * k + 1) = -2.0 * zeta * w;
	}
	static const double B[8] = {0, 1, 0, 0.5, 0, -0.3, 0, 1};
	static const double C[8] = {1, 0.2, 0, 0, 0.4, 1, 0, 0};
	static const double D[4] = {2.0, 0.3, 0.5, 1.0};
	memcpy(sys->B, B, sizeof B);
	memcpy(sys->C, C, sizeof C);
	memcpy(sys->D, D, sizeof D);
}

/* x'' = u, y = x: a Jordan block with no eigenvector basis (the Hessenberg path). */
static void double_integrator(pn_ss *sys)
{
	assert_int_equal(pn_ss_create(sys, 2, 1, 1), PN_OK);
	sys->A[2] = 1.0;
	sys->B[1] = 1.0;
	sys->C[0] = 1.0;
}

typedef struct {
	pn_ss osc, osc2, jordan;
	pn_fr *fr;   /* a workspace of osc, made without faults, for pn_fr_copy */
} Models;

static Models models;

/* ---- checks on a failed run ------------------------------------------------------------- */

/* A pn_ss that a failed call must have zeroed: it starts as garbage that owns nothing. */
static pn_ss garbage_ss(void)
{
	static double junk;
	return (pn_ss){7, 7, 7, &junk, &junk, &junk, &junk};
}

static void assert_owns_nothing(const pn_ss *s)
{
	assert_int_equal(s->nx, 0);
	assert_int_equal(s->nu, 0);
	assert_int_equal(s->ny, 0);
	assert_null(s->A);
	assert_null(s->B);
	assert_null(s->C);
	assert_null(s->D);
}

static pn_fr *garbage_fr(void) { return (pn_fr *)&models; }

/* The matrices of a successful result, then it is destroyed. */
static void put_ss(Result *r, pn_ss *s)
{
	put(r, &s->nx, sizeof s->nx);
	put(r, &s->nu, sizeof s->nu);
	put(r, &s->ny, sizeof s->ny);
	put(r, s->A, sizeof(double) * count(s->nx, s->nx));
	put(r, s->B, sizeof(double) * count(s->nx, s->nu));
	put(r, s->C, sizeof(double) * count(s->ny, s->nx));
	put(r, s->D, sizeof(double) * count(s->ny, s->nu));
	pn_ss_destroy(s);
}

/* Whatever the status, out ends destroyed; on a failure it must own nothing first. */
static int finish_ss(int status, pn_ss *out, Result *r)
{
	if (status) {
		assert_owns_nothing(out);
		pn_ss_destroy(out);
	} else {
		put_ss(r, out);
	}
	return status;
}

/* ---- the entries -------------------------------------------------------------------------- */

static int run_ss_create(Result *r)
{
	pn_ss s = garbage_ss();
	return finish_ss(pn_ss_create(&s, 3, 2, 4), &s, r);
}

static int run_ss_copy(Result *r)
{
	pn_ss s = garbage_ss();
	return finish_ss(pn_ss_copy(&s, &models.osc), &s, r);
}

static int run_ss_append(Result *r)
{
	pn_ss s = garbage_ss();
	return finish_ss(pn_ss_append(&s, &models.osc, &models.jordan), &s, r);
}

static int run_ss_invert_channels(Result *r)
{
	static const int in1[1] = {1}, out1[1] = {0}, in2[2] = {0, 1}, out2[2] = {1, 0};
	pn_ss s = garbage_ss();
	double rc;
	int status = finish_ss(pn_ss_invert_channels(&models.osc, in1, out1, 1, &s, &rc), &s, r);
	if (status == PN_OK) {   /* two channels, and none (a copy) */
		s = garbage_ss();
		status = finish_ss(pn_ss_invert_channels(&models.osc, in2, out2, 2, &s, &rc), &s, r);
	}
	if (status == PN_OK) {
		s = garbage_ss();
		status = finish_ss(pn_ss_invert_channels(&models.osc, NULL, NULL, 0, &s, &rc), &s, r);
	}
	return status;
}

/* u = M y + w, z = y: a well-posed feedback loop around the oscillators. */
static int run_ss_interconnect(Result *r)
{
	static const double M[4] = {0.1, 0.0, 0.0, -0.2}, N[4] = {1, 0, 0, 1};
	static const double P[4] = {1, 0, 0, 1}, Q[4] = {0, 0, 0, 0};
	pn_ss s = garbage_ss();
	double rc;
	return finish_ss(pn_ss_interconnect(&models.osc, M, N, P, Q, 2, 2, &s, &rc), &s, r);
}

static int run_modes(Result *r)
{
	pn_mode modes[4];
	int count = 9;
	int status = pn_modes(&models.osc, modes, &count);
	if (status)
		assert_int_equal(count, 0);
	else
		put(r, modes, sizeof modes[0] * (size_t)count);
	return status;
}

static int run_modes_vectors(Result *r)
{
	pn_mode modes[4];
	double right[32], left[32], part[16];
	int count = 9;
	int status = pn_modes_vectors(&models.osc, modes, right, left, part, &count);
	if (status) {
		assert_int_equal(count, 0);
		return status;
	}
	put(r, modes, sizeof modes[0] * (size_t)count);
	put(r, right, sizeof right);
	put(r, left, sizeof left);
	put(r, part, sizeof part);
	return status;
}

/* A workspace and two steps (the first starts the tracks, the second follows them). */
static int run_campbell(Result *r)
{
	pn_campbell *cb = (pn_campbell *)&models;
	int status = pn_campbell_create(&cb, 4);
	if (status) {
		assert_null(cb);
		return status;
	}
	const pn_ss *steps[2] = {&models.osc, &models.osc2};
	for (int k = 0; status == PN_OK && k < 2; k++) {
		pn_campbell_point points[4];
		int count = 9;
		status = pn_campbell_step(cb, steps[k], 0, NULL, points, &count);
		if (status)
			assert_int_equal(count, 0);
		else
			put(r, points, sizeof points[0] * (size_t)count);
	}
	pn_campbell_destroy(cb);
	return status;
}

/* The response of fr at two frequencies (neither is zero: the modal path's domain). */
static int put_response(Result *r, pn_fr *fr)
{
	double G[8], rc;
	int status = PN_OK;
	for (int k = 0; status == PN_OK && k < 2; k++) {
		status = pn_fr_eval(fr, two_pi * (0.7 + 1.9 * k), G, &rc);
		put(r, G, sizeof G);
	}
	int path = pn_fr_get_path(fr);
	put(r, &path, sizeof path);
	return status;
}

static int run_fr_create(Result *r, const pn_ss *sys, int expected_path)
{
	pn_fr *fr = garbage_fr();
	int status = pn_fr_create(&fr, sys);
	if (status) {
		assert_null(fr);
		return status;
	}
	assert_int_equal(pn_fr_get_path(fr), expected_path);
	status = put_response(r, fr);
	pn_fr_destroy(fr);
	return status;
}

static int run_fr_create_modal(Result *r) { return run_fr_create(r, &models.osc, PN_FR_PATH_MODAL); }

static int run_fr_create_defective(Result *r)
{
	return run_fr_create(r, &models.jordan, PN_FR_PATH_HESSENBERG);
}

static int run_fr_copy(Result *r)
{
	pn_fr *fr = garbage_fr();
	int status = pn_fr_copy(&fr, models.fr);
	if (status) {
		assert_null(fr);
		return status;
	}
	status = put_response(r, fr);
	pn_fr_destroy(fr);
	return status;
}

static int run_fr_dense(Result *r)
{
	double G[8], rc;
	int status = pn_fr_dense(&models.osc, two_pi * 1.3, G, &rc);
	if (status == PN_OK)
		put(r, G, sizeof G);
	return status;
}

static const double some_G[12] = {1.0, 0.5, -2.0, 0.25, 0.3, -1.0, 4.0, 0.0, 0.7, 0.7, -0.1, 2.0};

static int run_sigma(Result *r)
{
	double sv[2];
	int status = pn_sigma(3, 2, some_G, sv);
	if (status == PN_OK)
		put(r, sv, sizeof sv);
	return status;
}

/* Without a work array the plain-C singular values allocate their own. */
static int run_sigma_small_and_max(Result *r)
{
	double sv[2], smax;
	int status = pn_sigma_small(3, 2, some_G, sv, NULL);
	if (status == PN_OK) {
		put(r, sv, sizeof sv);
		status = pn_sigma_max(3, 2, some_G, &smax, NULL);
	}
	if (status == PN_OK)
		put(r, &smax, sizeof smax);
	return status;
}

#define SWEEP_FREQ 6

static int sweep(Result *r, int n_models, int what, int dense)
{
	const pn_ss sys[2] = {models.osc, models.osc2};
	double omega[SWEEP_FREQ], values[2 * SWEEP_FREQ * 8], rcond[2 * SWEEP_FREQ];
	for (int k = 0; k < SWEEP_FREQ; k++)
		omega[k] = two_pi * (0.5 + 0.6 * k);
	pn_sweep_opts o = {what, dense, 1};
	int bad_model, bad_freq;
	int status = pn_sweep(n_models, sys, SWEEP_FREQ, omega, &o, values, rcond, &bad_model, &bad_freq);
	if (status == PN_OK) {
		size_t n = (size_t)n_models * SWEEP_FREQ;
		put(r, values, sizeof(double) * n * (size_t)pn_sweep_width(what, 2, 2));
		put(r, rcond, sizeof(double) * n);
	}
	return status;
}

/* Two models: one item each. One model: its frequencies cut into two items, the second
 * workspace a pn_fr_copy of the first. */
static int run_sweep_sigma(Result *r) { return sweep(r, 2, PN_SWEEP_SIGMA, 0); }
static int run_sweep_sigma_max_one_model(Result *r) { return sweep(r, 1, PN_SWEEP_SIGMA_MAX, 0); }
static int run_sweep_response(Result *r) { return sweep(r, 2, PN_SWEEP_RESPONSE, 0); }
static int run_sweep_dense(Result *r) { return sweep(r, 2, PN_SWEEP_SIGMA, 1); }

static int peak(Result *r, int channel)
{
	const pn_ss sys[2] = {models.osc, models.osc2};
	double omega[SWEEP_FREQ], w_peak[2], g_peak[2], bad_omega;
	for (int k = 0; k < SWEEP_FREQ; k++)
		omega[k] = two_pi * (0.5 + 0.6 * k);
	pn_sweep_peak_opts o = {channel, channel, 1};
	int bad_model;
	int status = pn_sweep_peak(2, sys, SWEEP_FREQ, omega, &o, w_peak, g_peak, &bad_model, &bad_omega);
	if (status == PN_OK) {
		put(r, w_peak, sizeof w_peak);
		put(r, g_peak, sizeof g_peak);
	}
	return status;
}

static int run_sweep_peak_sigma(Result *r) { return peak(r, -1); }
static int run_sweep_peak_channel(Result *r) { return peak(r, 0); }

/* ---- the driver ----------------------------------------------------------------------------- */

typedef struct {
	const char *name;
	int (*run)(Result *r);
	long min_requests;   /* allocation requests of one run without faults, at least */
	int absorbed;        /* single failures the entry does without (PN_OK, same result) */
} Entry;

/* The minima are the counts measured when this test was written (each request of a run is
 * one failure point): fewer means an allocation left the helper's path. */
static const Entry entries[] = {
	{"pn_ss_create", run_ss_create, 4, 0},
	{"pn_ss_copy", run_ss_copy, 4, 0},
	{"pn_ss_append", run_ss_append, 4, 0},
	{"pn_ss_invert_channels", run_ss_invert_channels, 18, 0},
	{"pn_ss_interconnect", run_ss_interconnect, 9, 0},
	{"pn_modes", run_modes, 5, 0},
	{"pn_modes_vectors", run_modes_vectors, 5, 0},
	{"pn_campbell_create_step", run_campbell, 37, 0},
	{"pn_fr_create_modal", run_fr_create_modal, 38, 0},
	{"pn_fr_create_defective", run_fr_create_defective, 29, 0},
	{"pn_fr_copy", run_fr_copy, 26, 0},
	{"pn_fr_dense", run_fr_dense, 4, 0},
	{"pn_sigma", run_sigma, 2, 0},
	{"pn_sigma_small_max", run_sigma_small_and_max, 2, 0},
	{"pn_sweep_sigma", run_sweep_sigma, 80, 1},
	{"pn_sweep_sigma_max_one_model", run_sweep_sigma_max_one_model, 68, 1},
	{"pn_sweep_response", run_sweep_response, 42, 1},   /* the direct path alone: no modal setup */
	{"pn_sweep_dense", run_sweep_dense, 52, 1},
	{"pn_sweep_peak_sigma", run_sweep_peak_sigma, 90, 1},
	{"pn_sweep_peak_channel", run_sweep_peak_channel, 52, 1},
};

static void arm(long fail_at, int after)
{
	pni_storage_requests = 0;
	pni_storage_live = 0;
	pni_storage_fail_at = fail_at;
	pni_storage_fail_after = after;
}

static void test_entry(void **state)
{
	const Entry *e = *state;
	Result *ref = calloc(2, sizeof *ref), *got = ref + 1;
	assert_non_null(ref);
	arm(0, 0);
	assert_int_equal(e->run(ref), PN_OK);
	long n = pni_storage_requests;
	assert_int_equal(pni_storage_live, 0);
	if (n < e->min_requests)
		fail_msg("%s made %ld allocation requests, fewer than the %ld it made when this "
		         "test was written: an allocation bypasses pni_storage_alloc?", e->name, n,
		         e->min_requests);
	for (int after = 0; after <= 1; after++) {
		int absorbed = 0;
		for (long i = 1; i <= n; i++) {
			got->size = 0;
			arm(i, after);
			int status = e->run(got);
			long live = pni_storage_live, reached = pni_storage_requests;
			arm(0, 0);
			if (live != 0)
				fail_msg("%s, request %ld failing%s: %ld block(s) left", e->name, i,
				         after ? " and after" : "", live);
			assert_true(reached >= i);
			if (status == PN_OK) {   /* done without the block: it must not show */
				assert_int_equal(got->size, ref->size);
				assert_memory_equal(got->bytes, ref->bytes, ref->size);
				absorbed++;
			} else if (status != PN_ENOMEM) {
				fail_msg("%s, request %ld failing%s: status %d (%s), not PN_ENOMEM", e->name,
				         i, after ? " and after" : "", status, pn_strerror(status));
			}
		}
		if (!after && absorbed != e->absorbed)
			fail_msg("%s: %d single failures absorbed, expected %d", e->name, absorbed,
			         e->absorbed);
	}
	printf("%s: %ld allocation requests, each failed once and persistently\n", e->name, n);
	free(ref);
}

static int make_models(void **state)
{
	(void)state;
	arm(0, 0);
	oscillators(&models.osc, 0.01);
	oscillators(&models.osc2, 0.02);
	double_integrator(&models.jordan);
	return pn_fr_create(&models.fr, &models.osc);
}

static int free_models(void **state)
{
	(void)state;
	pn_ss_destroy(&models.osc);
	pn_ss_destroy(&models.osc2);
	pn_ss_destroy(&models.jordan);
	pn_fr_destroy(models.fr);
	return 0;
}

int main(void)
{
	enum { N = sizeof entries / sizeof entries[0] };
	struct CMUnitTest tests[N];
	for (int i = 0; i < N; i++)
		tests[i] = (struct CMUnitTest){entries[i].name, test_entry, NULL, NULL,
		                               (void *)&entries[i]};
	return cmocka_run_group_tests(tests, make_models, free_models);
}
