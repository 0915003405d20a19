/* test_lfr.c — the linear-fractional representation (compiler/lfr.c) against recompilation:
 * Fu(M, Delta)(jw) equals the frequency response of the model compiled with the param values
 * of Delta, at every vertex of the box (up to 2^10) and at 200 random points, 20 frequencies,
 * to 1e-10 of the largest entry of the response at that frequency (the recompiled model's
 * response is computed the same way, a dense complex LU of jwI - A, from a model built by the
 * compiler's tree route with no LFR code involved). And the repetitions against the degree of
 * the model in a param, computed by hand (closed forms in the netlists' comments). */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "assert_close.h"
#include "compile.h"
#include "lfr.h"

#define TWO_PI 6.283185307179586

/* H(jw) = D + C (jwI - A)^-1 B of a compiled model, column-major ny x nu. */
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
	assert_int_equal(nx ? LAPACKE_zgesv(LAPACK_COL_MAJOR, nx, nu, Z, nx, ipiv, X, nx) : 0, 0);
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

typedef struct {
	Arena arena;
	Diag diag;
	Lfr lfr;
	int nu, ny;
	int nf;
	double *w;                /* frequencies, rad/s */
	double complex *m;        /* M(jw) per frequency */
} Fixture;

static void build(Fixture *f, const char *path, int nf, double f_lo, double f_hi)
{
	memset(f, 0, sizeof *f);
	arena_init(&f->arena);
	diag_init(&f->diag, stderr);
	assert_int_equal(lfr_build(&f->arena, &f->diag, path, NULL, 0, &f->lfr), 0);
	f->nu = f->lfr.sys.nu - f->lfr.nd;
	f->ny = f->lfr.sys.ny - f->lfr.nd;
	assert_int_equal(f->nu, f->lfr.model.sys.nu);
	assert_int_equal(f->ny, f->lfr.model.sys.ny);
	f->nf = nf;
	f->w = malloc(sizeof *f->w * (size_t)nf);
	size_t msize = (size_t)f->lfr.sys.nu * (size_t)f->lfr.sys.ny;
	f->m = malloc(sizeof *f->m * msize * (size_t)nf);
	for (int k = 0; k < nf; k++) {   /* log-spaced, slightly irregular: no grid point on a mode */
		f->w[k] = TWO_PI * f_lo * pow(f_hi / f_lo, (k + 0.37) / nf);
		assert_int_equal(lfr_eval_m(&f->lfr, f->w[k], f->m + msize * (size_t)k), 0);
	}
}

static void release(Fixture *f)
{
	free(f->w);
	free(f->m);
	lfr_free(&f->lfr);
	diag_free(&f->diag);
	arena_free(&f->arena);
}

/* Recompiles at the given values and compares with Fu at the same delta. */
static double check_point(Fixture *f, const char *path, const double *delta)
{
	const Lfr *l = &f->lfr;
	Arena a;
	arena_init(&a);
	Diag d;
	diag_init(&d, stderr);
	d.uses_ranges = 1;
	/* the netlist's params, to write each value in its own unit */
	Netlist net0;
	assert_int_equal(resolve_file(&a, &d, path, NULL, 0, &net0), 0);
	ParamOverride *ov = arena_alloc(&a, sizeof *ov * (size_t)(l->n_blocks + 1));
	for (int b = 0; b < l->n_blocks; b++)
		ov[b] = (ParamOverride){l->blocks[b].name,
		                        resolve_value_text(&a, &net0.params[l->blocks[b].param], lfr_value(&l->blocks[b], delta[b]))};
	Model model;
	assert_int_equal(compile_file(&a, &d, path, ov, l->n_blocks, &model), 0);
	double *dc = malloc(sizeof *dc * (size_t)(l->nd + 1));
	lfr_expand_delta(l, delta, dc);
	size_t msize = (size_t)l->sys.nu * (size_t)l->sys.ny, n = (size_t)f->nu * (size_t)f->ny;
	double complex *g = malloc(sizeof *g * n + 1), *h = malloc(sizeof *h * n + 1);
	double worst = 0;
	for (int k = 0; k < f->nf; k++) {
		assert_int_equal(lfr_eval_fu(l, f->m + msize * (size_t)k, dc, 0, f->ny, 0, f->nu, g), 0);
		response(&model.sys, f->w[k], h);
		double diff = 0, scale = 0;
		for (size_t q = 0; q < n; q++) {
			diff = fmax(diff, cabs(g[q] - h[q]));
			scale = fmax(scale, cabs(h[q]));
		}
		worst = fmax(worst, diff / scale);
	}
	free(dc);
	free(g);
	free(h);
	model_free(&model);
	diag_free(&d);
	arena_free(&a);
	return worst;
}

/* Every vertex of the box (2^k, k <= 10) and 200 uniform random points. */
static void check_box(const char *path, double f_lo, double f_hi)
{
	Fixture f;
	build(&f, path, 20, f_lo, f_hi);
	int k = f.lfr.n_blocks;
	assert_true(k >= 1 && k <= 10);
	double *delta = malloc(sizeof *delta * (size_t)k), worst = 0;
	for (long v = 0; v < (1L << k); v++) {
		for (int b = 0; b < k; b++)
			delta[b] = (v >> b & 1) ? 1 : -1;
		worst = fmax(worst, check_point(&f, path, delta));
	}
	unsigned long long s = 0x9e3779b97f4a7c15ull;   /* a fixed LCG: reproducible */
	for (int p = 0; p < 200; p++) {
		for (int b = 0; b < k; b++) {
			s = s * 6364136223846793005ull + 1442695040888963407ull;
			delta[b] = 2.0 * (double)(s >> 11) / 9007199254740992.0 - 1;
		}
		worst = fmax(worst, check_point(&f, path, delta));
	}
	for (int b = 0; b < k; b++)
		printf("#   %-12s rep %d -> %d\n", f.lfr.blocks[b].name, f.lfr.blocks[b].rep_before, f.lfr.blocks[b].rep);
	printf("# %s: %d blocks, %d delta channels, %ld vertices + 200 points x 20 frequencies: worst |Fu - H| / max|H| = %.2e\n",
	       path, k, f.lfr.nd, 1L << k, worst);
	assert_true(worst < 1e-10);
	free(delta);
	release(&f);
}

static void test_box_rwa_isolator(void **state)
{
	(void)state;
	check_box("netlists/rwa_isolator_uncertain.pn", 1, 1000);
}

static void test_box_rwa_isolator_on_spacecraft(void **state)
{
	(void)state;
	check_box("netlists/rwa_isolator_on_spacecraft_uncertain.pn", 0.1, 1000);
}

/* With the AOCS loop closed (lfr_signals.c): certain control blocks around the uncertain plant. */
static void test_box_pointing_isolator(void **state)
{
	(void)state;
	check_box("netlists/pointing_isolator_uncertain.pn", 0.01, 1000);
}

static void test_box_msd(void **state)
{
	(void)state;
	check_box("tests/unit/data/lfr_msd.pn", 0.1, 100);
}

/* The repetitions against the degree of the model in each param, by hand (the netlists'
 * comments): a stiffness acting on one DOF is one repetition; two springs in parallel carry it
 * twice as assembled, and the reduction finds the one the model has. */
static int rep_of(const Lfr *l, const char *name, int before)
{
	for (int b = 0; b < l->n_blocks; b++)
		if (!strcmp(l->blocks[b].name, name))
			return before ? l->blocks[b].rep_before : l->blocks[b].rep;
	fail_msg("no block %s", name);
	return -1;
}

static void test_repetitions(void **state)
{
	(void)state;
	Fixture f;
	build(&f, "tests/unit/data/lfr_msd.pn", 1, 1, 1);
	assert_int_equal(rep_of(&f.lfr, "k", 0), 1);   /* k on x only: degree 1 */
	assert_int_equal(rep_of(&f.lfr, "c", 0), 3);   /* c on x, y, z: three decoupled DOFs */
	assert_int_equal(rep_of(&f.lfr, "m1", 0), 3);  /* m on x, y, z (the port at the CoM) */
	release(&f);
	build(&f, "tests/unit/data/lfr_parallel.pn", 1, 1, 1);
	assert_int_equal(rep_of(&f.lfr, "k", 1), 2);
	assert_int_equal(rep_of(&f.lfr, "k", 0), 1);
	release(&f);
}

static void test_box_parallel(void **state)
{
	(void)state;
	check_box("tests/unit/data/lfr_parallel.pn", 0.1, 100);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_repetitions),
		cmocka_unit_test(test_box_msd),
		cmocka_unit_test(test_box_parallel),
		cmocka_unit_test(test_box_rwa_isolator),
		cmocka_unit_test(test_box_rwa_isolator_on_spacecraft),
		cmocka_unit_test(test_box_pointing_isolator),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
