/* test_sweep_worst.c — `sweep --peak --vary --worst` (cli_sweep_worst.c): the worst value of
 * the varied param found between the steps, against a closed form and an independent dense
 * search, on two models whose worst value the steps miss:
 *  - tests/unit/data/worst_damping.pn: one oscillator whose damping is least (1e-4) at
 *    p = 0.5234, in a bump 0.0064 wide between steps 0.1 apart; the worst p, its peak
 *    1 / (2 zeta wn^2 sqrt(1 - zeta^2)) and its frequency wn sqrt(1 - 2 zeta^2) in closed form
 *    (1e-9 asked);
 *  - tests/unit/data/worst_crossing.pn: two oscillators (damping 1e-3) whose frequencies
 *    cross at p = 0.4 between steps 0.25 apart, where their resonances add (the steps' largest
 *    peak is 28 % lower, at an end of the range): found from the crossing of the tracked
 *    modes, against a nested dense search of the closed-form response (1e-9 asked), the steps
 *    ascending and descending. */
#include "assert_close.h"
#include "cli.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double two_pi = 6.283185307179586476925286766559;

/* Runs the sweep into a CSV and reads its last row: the worst value. Returns the number of rows. */
static int run_worst(const char *file, const char *vary, double last[3])
{
	char path[] = "build_test_worst.csv";
	Options opt = {0};
	opt.command = "sweep";
	opt.file = file;
	opt.from = "u";
	opt.to = "y";
	opt.freq = "1:100:1000";
	opt.peak = 1;
	opt.worst = 1;
	opt.vary = vary;
	opt.threads = 1;
	opt.output = path;
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	assert_int_equal(cli_sweep(&opt, &arena, &diag), 0);
	diag_free(&diag);
	arena_free(&arena);
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	char line[256];
	int rows = 0;
	while (fgets(line, sizeof line, f)) {
		if (rows++ == 0)
			continue;
		assert_int_equal(sscanf(line, "%lf,%lf,%lf", &last[0], &last[1], &last[2]), 3);
	}
	fclose(f);
	remove(path);
	return rows - 1;
}

static void test_least_damping(void **s)
{
	(void)s;
	double last[3], zeta = 1e-4, wn = 100;
	assert_int_equal(run_worst("tests/unit/data/worst_damping.pn", "p=0:0.1:1", last), 12);   /* 11 steps + the worst */
	assert_close(last[0], 0.5234, 1e-9, 0);
	assert_close(last[2], 1 / (2 * zeta * wn * wn * sqrt(1 - zeta * zeta)), 1e-9, 0);
	assert_close(last[1], wn * sqrt(1 - 2 * zeta * zeta) / two_pi, 1e-9, 0);
}

/* |Ha + Hb| at w for the crossing model at p. */
static double pair_gain(double p, double w)
{
	double wa = 100 + 50 * p, wb = 120, z = 1e-3;
	double complex h = 1 / (wa * wa - w * w + 2 * I * z * wa * w) + 1 / (wb * wb - w * w + 2 * I * z * wb * w);
	return cabs(h);
}

/* The largest of f over a grid, then zoomed in around the best point (41 points, ten times
 * narrower each round, down to 1e-14 relative). */
static double zoom_max(double (*f)(double, double), double arg, double lo, double hi, int n, double *at)
{
	double best = -1, x = lo;
	for (int k = 0; k < n; k++) {
		double xk = lo + (hi - lo) * k / (n - 1), v = f(arg, xk);
		if (v > best)
			best = v, x = xk;
	}
	for (double h = (hi - lo) / (n - 1); h > 1e-14 * fabs(x); h /= 10) {
		double x0 = x;
		for (int k = -20; k <= 20; k++) {
			double xk = x0 + k * h / 10, v = f(arg, xk);
			if (v > best)
				best = v, x = xk;
		}
	}
	*at = x;
	return best;
}

/* The peak over frequency at p: dense around both resonances (within 1 %), then zoomed. */
static double pair_peak(double unused, double p)
{
	(void)unused;
	double wa = 100 + 50 * p, at;
	double ga = zoom_max(pair_gain, p, 0.99 * wa, 1.01 * wa, 2001, &at);
	double gb = zoom_max(pair_gain, p, 0.99 * 120, 1.01 * 120, 2001, &at);
	return fmax(ga, gb);
}

static void test_crossing_modes(void **s)
{
	(void)s;
	double p_best;
	double want = zoom_max(pair_peak, 0, 0.39, 0.41, 201, &p_best);
	assert_true(want > 1.38 * 0.05);   /* the steps' largest: Ha alone at p = 0 */
	static const char *const ranges[2] = {"p=0:0.25:1", "p=1:-0.25:0"};
	for (int r = 0; r < 2; r++) {
		double last[3];
		assert_int_equal(run_worst("tests/unit/data/worst_crossing.pn", ranges[r], last), 6);
		assert_close(last[2], want, 1e-9, 0);
		assert_close(last[0], p_best, 1e-6, 0);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_least_damping),
		cmocka_unit_test(test_crossing_modes),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
