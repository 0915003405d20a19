/* fr_paths.c — cost of each path of the frequency response on one netlist (bench/bench_sparse.sh):
 * the model compiled once (input group IN to output group OUT), then for each path its setup
 * (pn_fr_create_path: balancing, and the Hessenberg reduction and eigen-decomposition for the
 * fast paths) and its cost per point over NF log-spaced frequencies from 1 Hz to 1 kHz (the
 * dense direct LU over NF_DENSE of them: it is O(n³) a point), with the largest relative
 * difference of every entry above 1e-6 of the largest from the dense direct path's.
 * Times are CPU seconds of this process (single-threaded work on a shared machine).
 * One row per path:
 *   states N nnz(A) Z path P setup_s S us_per_point U max_rel_diff E [refactored R fresh F]
 * Usage: fr_paths NETLIST IN OUT NF NF_DENSE */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis.h"
#include "fr_sparse.h"

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);   /* CPU time: the machine is shared */
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int compile_model(const char *file, const char *in, const char *out, pn_ss *sys)
{
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	Model m;
	int bad = compile_file(&arena, &diag, file, NULL, 0, &m);
	const SignalGroup *u = bad ? NULL : analysis_group(&diag, NULL, "input", in, m.inputs, m.n_inputs);
	const SignalGroup *y = bad ? NULL : analysis_group(&diag, NULL, "output", out, m.outputs, m.n_outputs);
	if (u && y)
		bad = analysis_subsystem(&m.sys, u->offset, u->count, y->offset, y->count, sys);
	if (!bad)
		model_free(&m);
	diag_free(&diag);
	arena_free(&arena);
	return bad || !u || !y ? -1 : 0;
}

static double entry_diff(int n, const double *G, const double *ref)
{
	double top = 0.0, worst = 0.0;
	for (int i = 0; i < n; i++)
		top = fmax(top, hypot(ref[2 * i], ref[2 * i + 1]));
	for (int i = 0; i < n; i++) {
		double mag = hypot(ref[2 * i], ref[2 * i + 1]);
		if (mag >= 1e-6 * top)
			worst = fmax(worst, hypot(G[2 * i] - ref[2 * i], G[2 * i + 1] - ref[2 * i + 1]) / mag);
	}
	return worst;
}

int main(int argc, char **argv)
{
	if (argc != 6) {
		fprintf(stderr, "usage: fr_paths NETLIST IN OUT NF NF_DENSE\n");
		return 2;
	}
	pn_ss sys;
	if (compile_model(argv[1], argv[2], argv[3], &sys))
		return 1;
	int nf = atoi(argv[4]), nd = atoi(argv[5]), n = sys.ny * sys.nu;
	long nnz = 0;
	for (size_t i = 0; i < (size_t)sys.nx * (size_t)sys.nx; i++)
		nnz += sys.A[i] != 0.0;
	double *omega = malloc(sizeof(double) * (size_t)nf);
	for (int k = 0; k < nf; k++)
		omega[k] = 2.0 * 3.141592653589793 * pow(10.0, nf > 1 ? 3.0 * k / (nf - 1) : 0.0);
	int stride = nf / (nd > 0 ? nd : 1);
	stride = stride > 0 ? stride : 1;
	double *ref = malloc(sizeof(double) * 2 * (size_t)n * (size_t)nf), *G = malloc(sizeof(double) * 2 * (size_t)n);
	static const struct { int path; const char *name; } paths[] = {
		{PN_FR_PATH_DENSE_LU, "direct-dense"}, {PN_FR_PATH_SPARSE, "direct-sparse"},
		{PN_FR_PATH_DIRECT, "direct-rule"}, {PN_FR_PATH_AUTO, "modal/auto"}, {PN_FR_PATH_HESSENBERG, "hessenberg"}};
	for (size_t p = 0; p < sizeof paths / sizeof paths[0]; p++) {
		pn_fr *fr;
		double t = now();
		int status = pn_fr_create_path(&fr, &sys, paths[p].path);
		double setup = now() - t;
		if (status) {
			printf("states %d nnz(A) %ld path %s: %s\n", sys.nx, nnz, paths[p].name, pn_strerror(status));
			continue;
		}
		int step = paths[p].path == PN_FR_PATH_DENSE_LU ? stride : 1, points = 0;
		double worst = 0.0;
		t = now();
		for (int k = 0; k < nf; k += step, points++) {
			status = pn_fr_eval(fr, omega[k], p == 0 ? ref + 2 * (size_t)n * (size_t)k : G, NULL);
			if (status) {
				fprintf(stderr, "fr_paths: %s at %g rad/s: %s\n", paths[p].name, omega[k], pn_strerror(status));
				return 1;
			}
		}
		double per = (now() - t) / points;
		for (int k = 0; p > 0 && k < nf; k += stride) {   /* the accuracy, outside the timing */
			pn_fr_eval(fr, omega[k], G, NULL);
			worst = fmax(worst, entry_diff(n, G, ref + 2 * (size_t)n * (size_t)k));
		}
		long refactored, fresh;
		pni_freqresp_sparse_stats(fr, &refactored, &fresh);
		const char *took = pn_fr_get_path(fr) == PN_FR_PATH_SPARSE ? " (sparse)"
		                   : pn_fr_get_path(fr) == PN_FR_PATH_DIRECT ? " (dense)" : "";
		printf("states %5d nnz(A) %8ld path %-13s setup_s %8.4f us_per_point %10.1f max_rel_diff %.1e%s",
		       sys.nx, nnz, paths[p].name, setup, 1e6 * per, worst, paths[p].path == PN_FR_PATH_DIRECT ? took : "");
		if (refactored + fresh > 0)
			printf("  refactored %ld fresh %ld", refactored, fresh);
		printf("\n");
		fflush(stdout);
		pn_fr_destroy(fr);
	}
	free(omega);
	free(ref);
	free(G);
	pn_ss_destroy(&sys);
	return 0;
}
