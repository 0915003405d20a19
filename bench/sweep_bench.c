/* sweep_bench.c — the frequency-sweep benchmark of issue 4 (make bench):
 * σ̄(d → acc) of a netlist (default netlists/rwa_isolator_on_spacecraft.pn) at N log-spaced
 * frequencies from 1 Hz to 1 kHz for each wheel speed Omega = 10, 11, ..., 50 Hz, by
 *   - the balanced Hessenberg path (pn_sweep, PN_SWEEP_SIGMA_MAX) on 1 thread and on T,
 *   - the dense-LU oracle in the same run (pn_fr_dense, then the same σ̄),
 * printing wall times, microseconds per point, the ratios, and the largest relative
 * difference between the two paths. Models are compiled once, outside the timings.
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

static double timed_sweep(int n_models, const pn_ss *models, int nf, const double *omega,
                          int dense, int threads, double *out)
{
	pn_sweep_opts o = {PN_SWEEP_SIGMA_MAX, dense, threads};
	double t = now();
	int status = pn_sweep(n_models, models, nf, omega, &o, out, NULL, NULL, NULL);
	t = now() - t;
	if (status) {
		fprintf(stderr, "sweep_bench: %s\n", pn_strerror(status));
		exit(1);
	}
	return t;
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
	freq_grid_values(&grid, hz);
	for (int k = 0; k < nf; k++)
		omega[k] = 6.283185307179586 * hz[k];
	size_t points = (size_t)N_SPEEDS * (size_t)nf;
	double *h1 = malloc(sizeof(double) * points), *h2 = malloc(sizeof(double) * points);
	double *dn = malloc(sizeof(double) * points);
	double t1 = timed_sweep(N_SPEEDS, models, nf, omega, 0, 1, h1);
	double tt = timed_sweep(N_SPEEDS, models, nf, omega, 0, threads, h2);
	double td = timed_sweep(N_SPEEDS, models, nf, omega, 1, 1, dn);
	double worst = 0.0;
	int identical = 1;
	for (size_t i = 0; i < points; i++) {
		worst = fmax(worst, fabs(h1[i] - dn[i]) / dn[i]);
		identical &= h1[i] == h2[i];
	}
	printf("model: %s, %d states; %d frequencies x %d speeds = %zu points\n", file, models[0].nx, nf,
	       N_SPEEDS, points);
	printf("hessenberg, 1 thread : %8.3f s  %7.2f us/point\n", t1, 1e6 * t1 / (double)points);
	printf("hessenberg, %d threads: %8.3f s  %7.2f us/point  (%.2fx the 1-thread run)\n", threads, tt,
	       1e6 * tt / (double)points, t1 / tt);
	printf("dense LU,   1 thread : %8.3f s  %7.2f us/point  (hessenberg is %.1fx faster)\n", td,
	       1e6 * td / (double)points, td / t1);
	printf("largest |hessenberg - dense| / dense: %.2e (goal 1e-9); %d-thread result %s the 1-thread one\n",
	       worst, threads, identical ? "bitwise identical to" : "DIFFERS from");
	for (int k = 0; k < N_SPEEDS; k++)
		pn_ss_destroy(&models[k]);
	free(omega);
	free(hz);
	free(h1);
	free(h2);
	free(dn);
	return !(worst <= 1e-9 && identical);
}
