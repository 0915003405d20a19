/* test_extremum.c — the largest value of a function found, not sampled (extremum.c):
 *  - a mass-spring-damper's |G| = 1/|k - m w^2 + j c w| at damping 1e-3 and 1e-4, from a
 *    1000-point log grid (spacing 1.2 %, a hundred half-widths at 1e-4) with the pole's
 *    resonance points: the peak 1/(2 zeta k sqrt(1 - zeta^2)) at wn sqrt(1 - 2 zeta^2) to
 *    1e-12 (measured 2e-16), against the grid alone (off by 90 % at 1e-4);
 *  - two functions from one callback, each refined on its own;
 *  - the band edges: a monotone function's maximum is its edge's own value, flagged; one
 *    that rises just inside the edge is refined inside it, on x and on log x;
 *  - a status from the callback stops the search and is returned; bad arguments. */
#include "assert_close.h"
#include "portnet.h"

#include <complex.h>
#include <string.h>

typedef struct {
	double wn, zeta, k;   /* m = k / wn^2 */
	int calls, fail_at;   /* fail_at > 0: the call that returns PN_EPOLE */
} Msd;

static double msd_gain(const Msd *p, double w)
{
	double m = p->k / (p->wn * p->wn), c = 2 * p->zeta * p->wn * m;
	return 1 / cabs(p->k - m * w * w + I * c * w);
}

/* values[0] = |G(w)|, values[1] = w^2 |G(w)| (the acceleration's, peaking at wn / sqrt(1 - 2 zeta^2)) */
static int msd(void *ctx, double w, double *values)
{
	Msd *p = ctx;
	if (++p->calls == p->fail_at)
		return PN_EPOLE;
	values[0] = msd_gain(p, w);
	values[1] = w * w * msd_gain(p, w);
	return PN_OK;
}

enum { GRID = 1000 };

/* The log grid 1 .. 1e4 rad/s with the resonance points of the pole (sorted in). */
static int msd_grid(const Msd *p, double *grid)
{
	for (int k = 0; k < GRID; k++)
		grid[k] = pow(1e4, (double)k / (GRID - 1));
	double wd = p->wn * sqrt(1 - p->zeta * p->zeta), decay = p->zeta * p->wn;
	int n = GRID + pn_resonance_points(wd, decay, grid[0], grid[GRID - 1], grid + GRID);
	for (int i = 1; i < n; i++)
		for (int j = i; j > 0 && grid[j] < grid[j - 1]; j--) {
			double t = grid[j];
			grid[j] = grid[j - 1];
			grid[j - 1] = t;
		}
	return n;
}

static void test_peak_of_light_damping(void **s)
{
	(void)s;
	static const double zetas[2] = {1e-3, 1e-4};
	for (int z = 0; z < 2; z++) {
		Msd p = {123.456, zetas[z], 800.0, 0, 0};
		double grid[GRID + PN_RESONANCE_POINTS], values[2 * (GRID + PN_RESONANCE_POINTS)], work[2], x[2], f[2];
		int where[2], n = msd_grid(&p, grid);
		assert_int_equal(n, GRID + PN_RESONANCE_POINTS);
		double on_grid = 0;
		for (int k = 0; k < n; k++)
			assert_int_equal(msd(&p, grid[k], values + 2 * k), PN_OK);
		for (int k = 0; k < GRID; k++)
			on_grid = fmax(on_grid, msd_gain(&p, pow(1e4, (double)k / (GRID - 1))));
		pn_extremum_opts o = {2, 1, 1e-11, 0};
		assert_int_equal(pn_extremum_max(msd, &p, &o, n, grid, values, work, x, f, where), PN_OK);
		double zeta = p.zeta, wn = p.wn;
		assert_close(f[0], 1 / (2 * zeta * p.k * sqrt(1 - zeta * zeta)), 1e-12, 0);
		assert_close(x[0], wn * sqrt(1 - 2 * zeta * zeta), 1e-9, 0);
		assert_close(f[1], wn * wn / p.k / (2 * zeta * sqrt(1 - zeta * zeta)), 1e-12, 0);
		assert_close(x[1], wn / sqrt(1 - 2 * zeta * zeta), 1e-9, 0);
		assert_int_equal(where[0], PN_EXTREMUM_INTERIOR);
		assert_int_equal(where[1], PN_EXTREMUM_INTERIOR);
		assert_true(on_grid < 0.9 * f[0] || z == 0);   /* at 1e-4 the plain grid misses the peak by far */
	}
}

/* f(x) = x on [1, 2]: the upper edge; g(x) = 1 - (x - 1.001)^2 is largest among the samples
 * at the lower edge 1 but rises to 1 just inside it, at 1.001. */
static int edges(void *ctx, double x, double *values)
{
	(void)ctx;
	values[0] = x;
	values[1] = 1 - (x - 1.001) * (x - 1.001);
	return PN_OK;
}

static void test_edges(void **s)
{
	(void)s;
	double grid[3] = {1.0, 1.5, 2.0}, values[6], work[2], x[2], f[2];
	int where[2];
	for (int k = 0; k < 3; k++)
		edges(NULL, grid[k], values + 2 * k);
	for (int logs = 0; logs < 2; logs++) {
		pn_extremum_opts o = {2, logs, 1e-11, 0};
		assert_int_equal(pn_extremum_max(edges, NULL, &o, 3, grid, values, work, x, f, where), PN_OK);
		assert_true(x[0] == 2.0 && f[0] == 2.0);
		assert_int_equal(where[0], PN_EXTREMUM_UPPER_EDGE);
		assert_close(x[1], 1.001, 1e-7, 0);
		assert_close(f[1], 1.0, 1e-14, 0);
		assert_int_equal(where[1], PN_EXTREMUM_INTERIOR);
	}
	/* a decreasing function: the lower edge's own value */
	double down[6] = {3, 0, 2, 0, 1, 0};
	pn_extremum_opts o = {2, 0, 1e-11, 0};
	assert_int_equal(pn_extremum_max(edges, NULL, &o, 3, grid, down, work, x, f, where), PN_OK);
	assert_true(x[0] == 1.0 && f[0] == 3.0);
	assert_int_equal(where[0], PN_EXTREMUM_LOWER_EDGE);
}

static void test_failures(void **s)
{
	(void)s;
	Msd p = {123.456, 1e-3, 800.0, 0, 0};
	double grid[GRID + PN_RESONANCE_POINTS], values[2 * (GRID + PN_RESONANCE_POINTS)], work[2], x[2], f[2];
	int n = msd_grid(&p, grid);
	for (int k = 0; k < n; k++)
		msd(&p, grid[k], values + 2 * k);
	p.fail_at = p.calls + 3;   /* during the first refinement */
	pn_extremum_opts o = {2, 1, 1e-11, 0};
	assert_int_equal(pn_extremum_max(msd, &p, &o, n, grid, values, work, x, f, NULL), PN_EPOLE);
	p.fail_at = 0;
	values[7] = NAN;
	assert_int_equal(pn_extremum_max(msd, &p, &o, n, grid, values, work, x, f, NULL), PN_EARG);
	values[7] = 1;
	double bad_grid[3] = {1, 0.5, 2}, tiny[6] = {0};
	assert_int_equal(pn_extremum_max(msd, &p, &o, 3, bad_grid, tiny, work, x, f, NULL), PN_EARG);   /* not ascending */
	double negative[3] = {-1, 0.5, 2};
	assert_int_equal(pn_extremum_max(msd, &p, &o, 3, negative, tiny, work, x, f, NULL), PN_EARG);   /* log of x <= 0 */
	assert_int_equal(pn_extremum_max(NULL, &p, &o, n, grid, values, work, x, f, NULL), PN_EARG);
	pn_extremum_opts none = {0, 1, 1e-11, 0};
	assert_int_equal(pn_extremum_max(msd, &p, &none, n, grid, values, work, x, f, NULL), PN_EARG);
}

static void test_resonance_points(void **s)
{
	(void)s;
	double pts[PN_RESONANCE_POINTS];
	assert_int_equal(pn_resonance_points(10, 1, 0, 100, pts), PN_RESONANCE_POINTS);
	assert_true(pts[0] == 10 && pts[9] == 6 && pts[10] == 14);
	assert_int_equal(pn_resonance_points(10, 1, 9.9, 100, pts), 6);   /* 10, 10.25, 10.5, 11, 12, 14 */
	assert_int_equal(pn_resonance_points(10, 0, 0, 100, pts), 1);     /* no width: the centre alone */
	assert_int_equal(pn_resonance_points(NAN, 1, 0, 100, pts), 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_peak_of_light_damping),
		cmocka_unit_test(test_edges),
		cmocka_unit_test(test_failures),
		cmocka_unit_test(test_resonance_points),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
