/* band_modes.c — the modes of a band (bench/bench_band_modes.sh): the netlist compiled once,
 * then pn_modes_band by shift-invert Arnoldi (ARPACK + KLU) and, when the model has at most
 * DENSE_MAX states, by dgeevx (PN_MODES_DENSE) for the time and the comparison: the same
 * count, and the largest relative difference of the frequencies and absolute difference of
 * the dampings, mode by mode in the same order. Times are CPU seconds of this process
 * (single-threaded work on a shared machine). One row:
 *   states N band LO:HI modes M compile_s C arnoldi_s A [dgeev_s D max_freq_rel F max_damp G]
 * Usage: band_modes NETLIST LO HI DENSE_MAX */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "analysis.h"

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);   /* CPU time: the machine is shared */
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
	if (argc != 5) {
		fprintf(stderr, "usage: band_modes NETLIST LO HI DENSE_MAX\n");
		return 2;
	}
	double lo = atof(argv[2]), hi = atof(argv[3]), t = now();
	int dense_max = atoi(argv[4]);
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	Model m;
	if (compile_file(&arena, &diag, argv[1], NULL, 0, &m))
		return 1;
	double compile_s = now() - t;
	int n = m.sys.nx, na, nd;
	pn_mode *a = malloc(sizeof *a * (size_t)(n + 1)), *d = malloc(sizeof *d * (size_t)(n + 1));
	t = now();
	int status = pn_modes_band(&m.sys, m.n_structural_zeros, lo, hi, PN_MODES_ARNOLDI, a, &na);
	double arnoldi_s = now() - t;
	if (status) {
		fprintf(stderr, "band_modes: arnoldi: %s\n", pn_strerror(status));
		return 1;
	}
	printf("states %5d band %g:%g Hz modes %4d compile_s %6.2f arnoldi_s %7.2f", n, lo, hi, na, compile_s, arnoldi_s);
	if (n <= dense_max) {
		t = now();
		status = pn_modes_band(&m.sys, m.n_structural_zeros, lo, hi, PN_MODES_DENSE, d, &nd);
		double dense_s = now() - t;
		if (status) {
			fprintf(stderr, "band_modes: dgeev: %s\n", pn_strerror(status));
			return 1;
		}
		double df = 0.0, dz = 0.0;
		for (int k = 0; nd == na && k < nd; k++) {
			df = fmax(df, fabs(a[k].freq_hz - d[k].freq_hz) / d[k].freq_hz);
			dz = fmax(dz, fabs(a[k].damping - d[k].damping));
		}
		printf(" dgeev_s %7.2f dgeev_modes %4d max_freq_rel %.1e max_damp %.1e%s", dense_s, nd, df, dz,
		       nd == na ? "" : "  COUNTS DIFFER");
	} else {
		printf(" dgeev skipped (more than %d states)", dense_max);
	}
	printf("\n");
	free(a);
	free(d);
	model_free(&m);
	diag_free(&diag);
	arena_free(&arena);
	return 0;
}
