/* lfr_bench.c — one (delta, frequency) point by the LFR against recompiling the netlist at that
 * delta (bench/bench_worst.sh). The LFR point is Fu(M, Delta)(jw) from M(jw) (lfr_eval_fu),
 * plus M(jw) itself shared by the points of one frequency (reported apart); the recompiled point
 * is resolve + assemble + H(jw) of the model by a dense complex LU. */
#include <complex.h>
#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "compile.h"
#include "lfr.h"

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);   /* CPU time: the machine is shared */
	return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void response(const pn_ss *s, double w, double complex *h)
{
	int nx = s->nx, nu = s->nu, ny = s->ny;
	double complex *Z = malloc(sizeof *Z * (size_t)nx * nx + 1), *X = malloc(sizeof *X * (size_t)nx * nu + 1);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)nx + 1);
	for (size_t q = 0; q < (size_t)nx * nx; q++)
		Z[q] = -s->A[q];
	for (int i = 0; i < nx; i++)
		Z[(size_t)i * nx + i] += I * w;
	for (size_t q = 0; q < (size_t)nx * nu; q++)
		X[q] = s->B[q];
	LAPACKE_zgesv(LAPACK_COL_MAJOR, nx, nu, Z, nx, ipiv, X, nx);
	for (int j = 0; j < nu; j++)
		for (int i = 0; i < ny; i++) {
			double complex v = s->D[(size_t)j * ny + i];
			for (int k = 0; k < nx; k++)
				v += s->C[(size_t)k * ny + i] * X[(size_t)j * nx + k];
			h[(size_t)j * ny + i] = v;
		}
	free(Z);
	free(X);
	free(ipiv);
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "netlists/rwa_isolator_on_spacecraft_uncertain.pn";
	Arena arena;
	arena_init(&arena);
	Diag diag;
	diag_init(&diag, stderr);
	Lfr l;
	if (lfr_build(&arena, &diag, path, NULL, 0, &l))
		return 1;
	int nu = l.sys.nu - l.nd, ny = l.sys.ny - l.nd, k = l.n_blocks;
	double complex *m = malloc(sizeof *m * (size_t)l.sys.nu * l.sys.ny), *g = malloc(sizeof *g * (size_t)nu * ny);
	double *delta = malloc(sizeof *delta * (size_t)k), *dc = malloc(sizeof *dc * (size_t)(l.nd + 1)), w = 2 * 3.14159265 * 37.0;
	int n_m = 200, n_fu = 20000, n_re = 100;
	double t0 = now();
	for (int i = 0; i < n_m; i++)
		lfr_eval_m(&l, w, m);
	double t_m = (now() - t0) / n_m;
	t0 = now();
	for (int i = 0; i < n_fu; i++) {
		for (int b = 0; b < k; b++)
			delta[b] = ((i * 7 + b * 13) % 17) / 8.0 - 1;
		lfr_expand_delta(&l, delta, dc);
		lfr_eval_fu(&l, m, dc, 0, ny, 0, nu, g);
	}
	double t_fu = (now() - t0) / n_fu;
	Netlist net0;
	diag.uses_ranges = 1;
	resolve_file(&arena, &diag, path, NULL, 0, &net0);
	t0 = now();
	for (int i = 0; i < n_re; i++) {
		Arena a;
		arena_init(&a);
		ParamOverride *ov = arena_alloc(&a, sizeof *ov * (size_t)(k + 1));
		for (int b = 0; b < k; b++)
			ov[b] = (ParamOverride){l.blocks[b].name, resolve_value_text(&a, &net0.params[l.blocks[b].param],
			                        lfr_value(&l.blocks[b], ((i * 7 + b * 13) % 17) / 8.0 - 1))};
		Model model;
		if (compile_file(&a, &diag, path, ov, k, &model))
			return 1;
		double complex *h = malloc(sizeof *h * (size_t)model.sys.nu * model.sys.ny);
		response(&model.sys, w, h);
		free(h);
		model_free(&model);
		arena_free(&a);
	}
	double t_re = (now() - t0) / n_re;
	printf("LFR of %s: %d params, %d delta channels, %d states\n", path, k, l.nd, l.sys.nx);
	printf("  M(jw), once per frequency:            %10.1f us\n", 1e6 * t_m);
	printf("  Fu(M, Delta)(jw), per (delta, freq):  %10.1f us\n", 1e6 * t_fu);
	printf("  recompile at delta + H(jw):           %10.1f us\n", 1e6 * t_re);
	printf("  ratio recompile / LFR point:          %10.0fx (target >= 100x)\n", t_re / t_fu);
	printf("  ratio recompile / (LFR point + M(jw)): %9.0fx (no M(jw) shared at all)\n", t_re / (t_fu + t_m));
	lfr_free(&l);
	free(m);
	free(g);
	free(delta);
	free(dc);
	diag_free(&diag);
	arena_free(&arena);
	return 0;
}
