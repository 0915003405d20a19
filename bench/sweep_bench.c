/* sweep_bench.c — the frequency-sweep benchmark of issue 4 (make bench):
 * σ̄(d → acc) of a netlist (default netlists/rwa_isolator_on_spacecraft.pn) at N log-spaced
 * frequencies from 1 Hz to 1 kHz for each wheel speed Omega = 10, 11, ..., 50 Hz, by
 *   - pn_fr (the modal path when the eigenvector basis is well conditioned, else the balanced
 *     Hessenberg path; pn_sweep, PN_SWEEP_SIGMA_MAX) on 1 thread and on T,
 *   - the Hessenberg path alone (PN_FR_PATH_HESSENBERG), on 1 thread,
 *   - the dense-LU oracle in the same run (pn_fr_dense, then the same σ̄),
 *   - all the singular values (PN_SWEEP_SIGMA, one-sided Jacobi), which Octave's sigma()
 *     computes, on 1 thread,
 * printing wall times (the best of five runs for the fast paths), microseconds per point,
 * the ratios, and the largest relative difference of each path from the dense one. Models
 * are compiled once, outside the timings.
 * Usage: sweep_bench [NETLIST [N [THREADS]]] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis.h"

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int compile_speeds(const char *file, int n_speeds, pn_ss *models)
{
	for (int k = 0; k < n_speeds; k++) {
		Arena arena;
		Diag diag;
		arena_init(&arena);
		diag_init(&diag, stderr);
		char value[32];
		snprintf(value, sizeof value, "%d Hz", 10 + k);
		ParamOverride ov = {"Omega", value};
		Model m;
		int bad = compile_file(&arena, &diag, file, &ov, 1, &m);
		const SignalGroup *d = bad ? NULL : analysis_group(&diag, NULL, "input", "d", m.inputs, m.n_inputs);
		const SignalGroup *acc = bad ? NULL : analysis_group(&diag, NULL, "output", "acc", m.outputs, m.n_outputs);
		if (d && acc)
			bad = analysis_subsystem(&m.sys, d->offset, d->count, acc->offset, acc->count, &models[k]);
		if (!bad)
			model_free(&m);
		diag_free(&diag);
		arena_free(&arena);
		if (bad || !d || !acc)
			return -1;
	}
	return 0;
}

/* The best of `repeats` runs: the runs of a tenth of a second are otherwise at the mercy of
 * whatever else the machine does for a moment. */
static double timed_sweep(int n_models, const pn_ss *models, int nf, const double *omega,
                          int what, int dense, int threads, int repeats, double *out)
{
	pn_sweep_opts o = {what, dense, threads};
	double best = INFINITY;
	for (int r = 0; r < repeats; r++) {
		double t = now();
		int status = pn_sweep(n_models, models, nf, omega, &o, out, NULL, NULL, NULL);
		t = now() - t;
		if (status) {
			fprintf(stderr, "sweep_bench: %s\n", pn_strerror(status));
			exit(1);
		}
		best = fmin(best, t);
	}
	return best;
}

/* The Hessenberg path alone (PN_FR_PATH_HESSENBERG), one thread: what a model without a
 * well-conditioned eigenvector basis costs. Returns seconds; the values go to out. */
static double timed_hessenberg(int n_models, const pn_ss *models, int nf, const double *omega, double *out)
{
	int ny = models[0].ny, nu = models[0].nu;
	double *G = malloc(sizeof(double) * 2 * (size_t)ny * (size_t)nu);
	double *work = malloc(sizeof(double) * pn_sigma_work_size(ny, nu));
	double t = now();
	for (int m = 0; m < n_models; m++) {
		pn_fr *fr;
		if (pn_fr_create(&fr, &models[m]))
			exit(1);
		pn_fr_set_path(fr, PN_FR_PATH_HESSENBERG);
		for (int k = 0; k < nf; k++)
			if (pn_fr_eval(fr, omega[k], G, NULL) || pn_sigma_max(ny, nu, G, &out[(size_t)m * nf + k], work))
				exit(1);
		pn_fr_destroy(fr);
	}
	t = now() - t;
	free(G);
	free(work);
	return t;
}

static double worst_difference(size_t n, const double *a, const double *ref)
{
	double worst = 0.0;
	for (size_t i = 0; i < n; i++)
		worst = fmax(worst, fabs(a[i] - ref[i]) / ref[i]);
	return worst;
}

static void line(const char *what, double t, size_t points, const char *extra)
{
	printf("%-28s %8.3f s  %7.2f us/point%s\n", what, t, 1e6 * t / (double)points, extra);
}

int main(int argc, char **argv)
{
	const char *file = argc > 1 ? argv[1] : "netlists/rwa_isolator_on_spacecraft.pn";
	int nf = argc > 2 ? atoi(argv[2]) : 2000, threads = argc > 3 ? atoi(argv[3]) : 2;
	enum { N_SPEEDS = 41 };
	pn_ss models[N_SPEEDS];
	if (nf < 2 || threads < 1 || compile_speeds(file, N_SPEEDS, models))
		return 1;
	double *omega = malloc(sizeof(double) * (size_t)nf), *hz = malloc(sizeof(double) * (size_t)nf);
	FreqGrid grid = {1.0, 1000.0, nf, 1};
	analysis_freq_grid_values(&grid, hz);
	for (int k = 0; k < nf; k++)
		omega[k] = 6.283185307179586 * hz[k];
	size_t points = (size_t)N_SPEEDS * (size_t)nf, size = sizeof(double) * points;
	double *hess = malloc(size), *hess_t = malloc(size), *dense = malloc(size), *hess_only = malloc(size);
	const int smax = PN_SWEEP_SIGMA_MAX;
	enum { REPEATS = 5 };
	timed_sweep(N_SPEEDS, models, nf, omega, smax, 0, 1, 1, hess);   /* warm-up: page faults, caches */
	double th = timed_sweep(N_SPEEDS, models, nf, omega, smax, 0, 1, REPEATS, hess);
	double tht = timed_sweep(N_SPEEDS, models, nf, omega, smax, 0, threads, REPEATS, hess_t);
	double ho = timed_hessenberg(N_SPEEDS, models, nf, omega, hess_only);
	double td = timed_sweep(N_SPEEDS, models, nf, omega, smax, 1, 1, 1, dense);
	int width = pn_sweep_width(PN_SWEEP_SIGMA, models[0].ny, models[0].nu);
	double *all = malloc(size * (size_t)width);
	double ta = timed_sweep(N_SPEEDS, models, nf, omega, PN_SWEEP_SIGMA, 0, 1, REPEATS, all);
	char extra[160], what[64];
	printf("model: %s, %d states; %d log frequencies 1 Hz .. 1 kHz x %d speeds = %zu points, sigma_max\n", file,
	       models[0].nx, nf, N_SPEEDS, points);
	snprintf(extra, sizeof extra, "  (%.1fx faster than dense LU)", td / th);
	line("pn_fr (modal when well conditioned, else Hessenberg), 1 thread", th, points, extra);
	snprintf(what, sizeof what, "pn_fr, %d threads", threads);
	snprintf(extra, sizeof extra, "  (%.2fx the 1-thread run)", th / tht);
	line(what, tht, points, extra);
	snprintf(extra, sizeof extra, "  (%.1fx faster than dense LU)", td / ho);
	line("Hessenberg path only, 1 thread", ho, points, extra);
	line("dense LU (oracle), 1 thread", td, points, "");
	snprintf(what, sizeof what, "all %d singular values (Jacobi), pn_fr, 1 thread", width);
	line(what, ta, points, "");
	double wh = fmax(worst_difference(points, hess, dense), worst_difference(points, hess_only, dense));
	int identical = !memcmp(hess, hess_t, size);
	printf("largest |pn_fr - dense| / dense, both paths: %.2e (goal 1e-9); %d-thread result %s the 1-thread one\n", wh,
	       threads, identical ? "bitwise identical to" : "DIFFERS from");
	for (int k = 0; k < N_SPEEDS; k++)
		pn_ss_destroy(&models[k]);
	free(omega);
	free(hz);
	free(hess);
	free(hess_t);
	free(dense);
	free(hess_only);
	free(all);
	return !(wh <= 1e-9 && identical);
}
