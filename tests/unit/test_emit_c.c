/* test_emit_c.c — the entrywise affinity check of emit-c (emit_c_slope, emit_c_affinity;
 * compiler/emit_c.h), on models made by hand whose entries are known functions of p: a line,
 * a large constant, a tiny square, rounding residue that comes and goes, 1 / p near 0. The
 * points are laid out as cli_emit.c lays them out: each sample followed by three probes at
 * h, 2h, 3h towards the middle of the range (h = EMIT_C_PROBE of its width). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "assert_close.h"
#include "emit_c.h"

enum { N_POINTS = 4 * EMIT_C_SAMPLES };

/* A 2-state model whose A entries are f(p, k) for k = 0..3 (column-major), B, C, D zero. */
typedef double (*Entry)(double p, int k, int point);

typedef struct {
	double lo, hi, p0;
	pn_ss nominal, models[N_POINTS];
	double values[N_POINTS];
	EmitPoint points[N_POINTS];
	EmitParam param;
} Case;

static void fill(pn_ss *s, Entry f, double p, int point)
{
	assert_int_equal(pn_ss_create(s, 2, 1, 1), 0);
	for (int k = 0; k < 4; k++)
		s->A[k] = f(p, k, point);
}

/* Compiles (evaluates) the case at its points and runs the check. */
static EmitAffinity run(Case *c, Entry f)
{
	double width = c->hi - c->lo, mid = (c->lo + c->hi) / 2;
	fill(&c->nominal, f, c->p0, -1);
	for (int q = 0, n = 0; q < EMIT_C_SAMPLES; q++) {
		double s = c->lo + emit_c_sample_fractions[q] * width;
		for (int step = 0; step < 4; step++, n++) {
			double toward = s <= mid ? 1 : -1;
			c->values[n] = s + toward * step * EMIT_C_PROBE * width;
			fill(&c->models[n], f, c->values[n], n);
			c->points[n] = (EmitPoint){&c->models[n], &c->values[n], step ? n - 1 : -1};
		}
	}
	memset(&c->param, 0, sizeof c->param);
	c->param.nominal = c->p0;
	c->param.range[0] = c->lo;
	c->param.range[1] = c->hi;
	assert_int_equal(emit_c_slope(&c->nominal, &c->models[0], &c->models[N_POINTS - 4], c->values[0],
	                              c->values[N_POINTS - 4], &c->param.slope), 0);
	EmitAffinity a;
	assert_int_equal(emit_c_affinity(&c->nominal, &c->param, 1, c->points, N_POINTS, &a), 0);
	return a;
}

static void done(Case *c)
{
	pn_ss_destroy(&c->nominal);
	pn_ss_destroy(&c->param.slope);
	for (int q = 0; q < N_POINTS; q++)
		pn_ss_destroy(&c->models[q]);
}

/* Rounding residue of an entry that is 0 in exact arithmetic: 1e-17 at every third point,
 * 0 elsewhere (as z_des leaves in pointing.pn's A). */
static double residue(int point)
{
	return point >= 0 && point % 3 == 0 ? 1e-17 * (point % 2 ? -1 : 1) : 0;
}

static double affine_with_residue(double p, int k, int point)
{
	switch (k) {
	case 0: return 1e8;                   /* the matrix's largest entry, constant */
	case 1: return 3 - 2 * p;
	case 2: return residue(point);
	default: return 0;
	}
}

static double tiny_square(double p, int k, int point)
{
	return k == 3 ? 1e-7 * p * p : affine_with_residue(p, k, point);
}

static double inverse(double p, int k, int point)
{
	return k == 3 ? 1 / p : affine_with_residue(p, k, point);
}

/* A line and a constant pass exactly; the residue passes on its measured noise. */
static void test_affine_with_residue_passes(void **state)
{
	(void)state;
	Case c = {.lo = 0.5, .hi = 1.5, .p0 = 1};
	EmitAffinity a = run(&c, affine_with_residue);
	assert_int_equal(a.n_bad, 0);
	assert_true(a.ratio <= 1);
	done(&c);
}

/* The same residue with the probes' noise hidden (each probe a sample of its own): refused,
 * so it is the measured noise that lets it pass, not a tolerance. */
static void test_residue_without_noise_is_refused(void **state)
{
	(void)state;
	Case c = {.lo = 0.5, .hi = 1.5, .p0 = 1};
	run(&c, affine_with_residue);
	for (int q = 0; q < N_POINTS; q++)
		c.points[q].twin = -1;
	EmitAffinity a;
	assert_int_equal(emit_c_affinity(&c.nominal, &c.param, 1, c.points, N_POINTS, &a), 0);
	assert_true(a.n_bad >= 1);
	assert_int_equal(a.matrix, 0);
	assert_int_equal(a.row, 0);
	assert_int_equal(a.col, 1);
	done(&c);
}

/* 1e-7 p^2 next to 1e8, 1e-15 of the matrix: refused, and named. The generated line goes
 * through p0 = 1 with the chord's slope 2e-7, so the square departs from it by
 * c (s - p0)(s + p0 - MIN - MAX) = 2.5e-8 at both ends (w = 1), 0 in the middle. */
static void test_tiny_square_is_refused(void **state)
{
	(void)state;
	Case c = {.lo = 0.5, .hi = 1.5, .p0 = 1};
	EmitAffinity a = run(&c, tiny_square);
	assert_int_equal(a.n_bad, 1);
	assert_int_equal(a.matrix, 0);
	assert_int_equal(a.row, 1);
	assert_int_equal(a.col, 1);
	assert_close(a.deviation, 2.5e-8, 1e-9, 0);
	assert_close(a.scale, 1e-7 * 2.25, 1e-12, 0);
	assert_true(a.at == 0 || a.at == N_POINTS - 4);
	/* the allowance: 1e-13 of its size plus 16 times its second differences 2 c h^2 */
	double h = EMIT_C_PROBE;
	assert_close(a.allowance, EMIT_C_AFFINE_TOL * a.scale + EMIT_C_NOISE_FACTOR * 2e-7 * h * h, 1e-3, 0);
	done(&c);
}

/* 1 / p over [1e-6, 1]: its second differences at the low end are 1e6, as large as the entry,
 * and would allow 1.6e7 against a departure of 5e5; only the cap (64 ulps of the matrix's
 * largest entry, 1e8) keeps it from passing as noise. */
static void test_inverse_near_zero_is_refused(void **state)
{
	(void)state;
	Case c = {.lo = 1e-6, .hi = 1, .p0 = 0.5};
	EmitAffinity a = run(&c, inverse);
	assert_true(a.n_bad >= 1);
	assert_int_equal(a.row, 1);
	assert_int_equal(a.col, 1);
	assert_true(a.allowance <= EMIT_C_AFFINE_TOL * a.scale + EMIT_C_NOISE_FACTOR * EMIT_C_NOISE_CAP * 2.3e-16 * 1e8);
	done(&c);
}

/* A model of another size at one point: -1. */
static void test_size_change(void **state)
{
	(void)state;
	Case c = {.lo = 0.5, .hi = 1.5, .p0 = 1};
	run(&c, affine_with_residue);
	pn_ss other;
	assert_int_equal(pn_ss_create(&other, 3, 1, 1), 0);
	c.points[5].model = &other;
	EmitAffinity a;
	assert_int_equal(emit_c_affinity(&c.nominal, &c.param, 1, c.points, N_POINTS, &a), -1);
	pn_ss_destroy(&other);
	done(&c);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_affine_with_residue_passes),
		cmocka_unit_test(test_residue_without_noise_is_refused),
		cmocka_unit_test(test_tiny_square_is_refused),
		cmocka_unit_test(test_inverse_near_zero_is_refused),
		cmocka_unit_test(test_size_change),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
