/* test_pointing.c — the closed AOCS loop of netlists/pointing.pn (docs/MODEL.md §9, §13) and the
 * RPE window (eq. 21), against hand computations: the rigid-body poles the PD was designed
 * for, the static attitude error of a force on the wheel, stability over the wheel speeds,
 * and W_RPE's closed form, both as the report computes it and as the rpe_filter block
 * realises it. */
#include <complex.h>
#include <stdlib.h>
#include <string.h>

#include "assert_close.h"
#include "cli.h"
#include "compile.h"
#include "resolve.h"

#define TWO_PI 6.283185307179586

typedef struct {
	Arena arena;
	Diag diag;
	Netlist net;
	Model model;
} Compiled;

static void compile_at(Compiled *c, const char *path, const char *omega)
{
	arena_init(&c->arena);
	diag_init(&c->diag, stderr);
	ParamOverride ov = {"Omega", omega};
	assert_int_equal(resolve_file(&c->arena, &c->diag, path, &ov, 1, &c->net), 0);
	assert_int_equal(compile_netlist(&c->arena, &c->diag, &c->net, &c->model), 0);
}

static void release(Compiled *c)
{
	model_free(&c->model);
	diag_free(&c->diag);
	arena_free(&c->arena);
}

static const SignalGroup *group(const SignalGroup *g, int n, const char *name)
{
	for (int i = 0; i < n; i++)
		if (!strcmp(g[i].name, name))
			return &g[i];
	fail_msg("no group %s", name);
	return NULL;
}

/* J of the whole spacecraft about O_SC (parallel axis from the rigid totals of `check`). */
static void inertia_at_osc(const Netlist *net, double J[9])
{
	RigidTotals t;
	resolve_rigid_totals(net, &t);
	const double o[3] = {0.012056662226080303, 0, 0.011916819165461896};
	double d[3] = {t.com[0] - o[0], t.com[1] - o[1], t.com[2] - o[2]};
	double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++)
			J[a * 3 + b] = t.inertia[a * 3 + b] + t.mass * ((a == b ? d2 : 0) - d[a] * d[b]);
}

/* The PD puts the rigid attitude poles at w_des = 0.06 rad/s with damping 0.7 (eq. 20); the
 * flexible modes, gyroscopic and product-of-inertia couplings move them by well under 1 %. */
static void test_rigid_poles_at_design(void **s)
{
	(void)s;
	Compiled c;
	compile_at(&c, "netlists/pointing.pn", "30 Hz");
	pn_mode m[128];
	int n, found = 0;
	assert_int_equal(pn_modes(&c.model.sys, m, &n), 0);
	for (int i = 0; i < n; i++) {
		double w = TWO_PI * m[i].freq_hz;
		if (w < 0.03 || w > 0.12)
			continue;
		assert_close(w, 0.06, 0.01, 0);
		assert_close(m[i].damping, 0.7, 0.01, 0);
		found++;
	}
	assert_int_equal(found, 3);   /* one pair per axis */
	release(&c);
}

/* Far below the AOCS bandwidth a force dFx on the wheel tilts the spacecraft about y by
 * (r x F)_y / KP_y: r from the system CoM to the wheel centre, KP_y = w_des^2 J_yy at O_SC. */
static void test_static_attitude_error(void **s)
{
	(void)s;
	Compiled c;
	compile_at(&c, "netlists/pointing.pn", "30 Hz");
	RigidTotals t;
	resolve_rigid_totals(&c.net, &t);
	double J[9];
	inertia_at_osc(&c.net, J);
	double wheel_z = 0.011916819165461896 + 0.0694;   /* O_SC + dp + db */
	double r[3] = {0.012056662226080303 - t.com[0], 0 - t.com[1], wheel_z - t.com[2]};
	double kp_y = 0.06 * 0.06 * J[4], kp_x = 0.06 * 0.06 * J[0];
	const SignalGroup *d = group(c.model.inputs, c.model.n_inputs, "d");
	const SignalGroup *theta = group(c.model.outputs, c.model.n_outputs, "theta");
	double G[2 * 64 * 64];
	double rcond;
	/* 1e-4 Hz: (f / f_AOCS)^2 = 1.1e-4 below the 0.0095 Hz bandwidth. (Much lower, the
	 * wheel's exact zero eigenvalues make jwI - A numerically singular: PN_EPOLE.) */
	assert_int_equal(pn_fr_dense(&c.model.sys, TWO_PI * 1e-4, G, &rcond), 0);
	int ny = c.model.sys.ny;
	double theta_y_per_fx = G[2 * ((theta->offset + 1) + ny * (d->offset + 0))];
	double theta_x_per_fy = G[2 * ((theta->offset + 0) + ny * (d->offset + 1))];
	/* (r x F)_y = r_z F_x - r_x F_z; (r x F)_x = r_y F_z - r_z F_y */
	assert_close(theta_y_per_fx, r[2] / kp_y, 1e-3, 0);
	assert_close(theta_x_per_fy, -r[2] / kp_x, 1e-3, 0);
	release(&c);
}

/* Closed-loop stable at every wheel speed from 0 to 50 Hz (5 Hz steps): no eigenvalue in the
 * right half-plane beyond rounding (the wheel's two conserved gyroscopic combinations are
 * exact zeros, computed as |lambda| ~ 1e-14). */
static void test_stable_over_wheel_speeds(void **s)
{
	(void)s;
	for (int hz = 0; hz <= 50; hz += 5) {
		char omega[32];
		snprintf(omega, sizeof omega, "%d Hz", hz);
		Compiled c;
		compile_at(&c, "netlists/pointing.pn", omega);
		pn_mode m[128];
		int n;
		assert_int_equal(pn_modes(&c.model.sys, m, &n), 0);
		for (int i = 0; i < n; i++)
			assert_true(m[i].re <= 1e-9);
		release(&c);
	}
}

static double complex rpe_closed_form(double t, double w)
{
	double complex ts = I * t * w;
	return ts * (ts + csqrt(12)) / (ts * ts + 6 * ts + 12);
}

/* W_RPE: low-frequency asymptote t w / sqrt(12), high-frequency limit 1, and the exact
 * closed form at several frequencies (1e-14). */
static void test_rpe_gain(void **s)
{
	(void)s;
	static const double freqs[] = {1e-3, 0.1, 1, 3.7, 10, 100, 1e3};
	for (size_t k = 0; k < sizeof freqs / sizeof freqs[0]; k++) {
		double w = TWO_PI * freqs[k];
		assert_close(cli_pointing_rpe_gain(0.1, w), cabs(rpe_closed_form(0.1, w)), 1e-14, 0);
	}
	assert_close(cli_pointing_rpe_gain(0.1, 1e-4), 0.1 * 1e-4 / sqrt(12), 1e-6, 0);
	assert_close(cli_pointing_rpe_gain(0.1, 1e6), 1, 1e-5, 0);
}

/* The rpe_filter block's state-space realisation has the transfer of eq. 21. */
static void test_rpe_filter_block(void **s)
{
	(void)s;
	static const char text[] =
		"rpe_filter w { t_delta = 0.1 s; channels = 2; }\n"
		"input u = w.in;\n"
		"output y = w.out;\n";
	FILE *f = fopen("build_test_rpe.pn", "w");
	assert_non_null(f);
	fputs(text, f);
	fclose(f);
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	Model m;
	assert_int_equal(compile_file(&arena, &diag, "build_test_rpe.pn", NULL, 0, &m), 0);
	remove("build_test_rpe.pn");
	assert_int_equal(m.sys.nx, 4);
	static const double freqs[] = {0.01, 1, 2.5, 30, 500};
	for (size_t k = 0; k < sizeof freqs / sizeof freqs[0]; k++) {
		double w = TWO_PI * freqs[k], G[8], rcond;
		assert_int_equal(pn_fr_dense(&m.sys, w, G, &rcond), 0);
		double complex want = rpe_closed_form(0.1, w);
		for (int ch = 0; ch < 2; ch++) {   /* diagonal channels; no cross-talk */
			int diag_entry = 2 * (ch + 2 * ch), off = 2 * ((1 - ch) + 2 * ch);
			assert_close(G[diag_entry], creal(want), 1e-12, 1e-15);
			assert_close(G[diag_entry + 1], cimag(want), 1e-12, 1e-15);
			assert_close(G[off], 0, 0, 0);
		}
	}
	model_free(&m);
	diag_free(&diag);
	arena_free(&arena);
}

/* ---- extrema against an independent dense search -------------------------------------------
 * The margins and the worst speeds `portnet pointing` prints are found by Brent's method on
 * a grid augmented at every pole (cli_pointing.c). Here the same extrema by brute force: a
 * dense log grid over the band, 801 (121 on the paper's loop) points across +-20 half-widths
 * of every pole, and the best
 * samples polished by zooming grids (41 points, ten times narrower each round, down to 1e-14
 * of the frequency). Agreement asked: 1e-9 relative on the value (the target is 1e-6;
 * measured 4e-16 on the oscillators), 1e-7 on where it is. */
typedef double (*Curve)(void *ctx, double x);

static double zoom(Curve f, void *ctx, double x, double h, double *fx)
{
	double best = f(ctx, x);
	for (; h > 1e-14 * fabs(x); h /= 10) {
		double x0 = x;
		for (int k = -20; k <= 20; k++) {
			double v = f(ctx, x0 + k * h / 10);
			if (v > best)
				best = v, x = x0 + k * h / 10;
		}
	}
	*fx = best;
	return x;
}

/* The largest value of f on [lo, hi] (log grid n points) and on the windows
 * [c - 20 w, c + 20 w] around each (c, w) in centers; the five best local samples polished. */
static double dense_max(Curve f, void *ctx, double lo, double hi, int n, const double *centers, int n_centers, int half,
                        double *at)
{
	int cap = n + (2 * half + 1) * n_centers, m = 0;
	double *x = malloc(sizeof(double) * (size_t)cap), *v = malloc(sizeof(double) * (size_t)cap);
	assert_non_null(x);
	assert_non_null(v);
	for (int k = 0; k < n; k++)
		x[m++] = lo * pow(hi / lo, (double)k / (n - 1));
	for (int c = 0; c < n_centers; c++)
		for (int k = -half; k <= half; k++) {
			double xk = centers[2 * c] + k * centers[2 * c + 1] * 20 / half;
			if (xk > lo && xk < hi)
				x[m++] = xk;
		}
	for (int i = 1; i < m; i++)   /* insertion sort: the windows go in among the grid */
		for (int j = i; j > 0 && x[j] < x[j - 1]; j--) {
			double t = x[j];
			x[j] = x[j - 1];
			x[j - 1] = t;
		}
	for (int k = 0; k < m; k++)
		v[k] = f(ctx, x[k]);
	double best = -1;
	for (int round = 0; round < 5; round++) {   /* the five largest local maxima */
		int top = -1;
		for (int k = 0; k < m; k++) {
			int local = (k == 0 || v[k] >= v[k - 1]) && (k == m - 1 || v[k] >= v[k + 1]);
			if (local && v[k] >= 0 && (top < 0 || v[k] > v[top]))
				top = k;
		}
		if (top < 0)
			break;
		double h = fmax(top > 0 ? x[top] - x[top - 1] : 0, top + 1 < m ? x[top + 1] - x[top] : 0), fx;
		double xp = zoom(f, ctx, x[top], h, &fx);
		if (xp >= lo && xp <= hi && fx > best)
			best = fx, *at = xp;
		if (x[top] == lo || x[top] == hi)   /* an edge: its own value when nothing inside beats it */
			if (f(ctx, x[top]) >= best)
				best = f(ctx, x[top]), *at = x[top];
		v[top] = -2;
	}
	free(x);
	free(v);
	return best;
}

/* The oscillators of tests/unit/data/sdof_pointing.pn, in closed form. */
typedef struct {
	int axis;                  /* 0, 1, 2 */
	int envelope;
	double speed;              /* rad/s: the fixed normalisation's, and Omega in wy */
} Sdof;

static const double sdof_coef[5] = {7.85e-6, 7.85e-6, 8e-7, 3.24e-8, 3.24e-8};
static const double sdof_zeta[3] = {1e-4, 1e-3, 1e-4};

static double sdof_wn(int axis, double omega)
{
	return axis == 0 ? 23.247785636564 : axis == 1 ? 75.398223686155 + 0.3 * omega : 251.32741228718;
}

static double complex sdof_h(int axis, double omega, double w)
{
	double wn = sdof_wn(axis, omega);
	return 1 / (wn * wn - w * w + 2 * I * sdof_zeta[axis] * wn * w);
}

/* sigma / requirement at hz: the reciprocal of the margin. */
static double sdof_ratio(void *ctx, double hz)
{
	const Sdof *c = ctx;
	double w = TWO_PI * hz, rate = c->envelope ? w : c->speed;
	double gain = c->axis == 0 ? sdof_coef[0] : c->axis == 1 ? sdof_coef[3] : hypot(sdof_coef[2], sdof_coef[4]);
	return gain * rate * rate * cabs(sdof_h(c->axis, c->speed, w)) * cabs(rpe_closed_form(0.1, w)) / 1e-8;
}

static const Analysis *block_named(const Netlist *net, const char *name)
{
	for (int i = 0; i < net->n_analyses; i++)
		if (!strcmp(net->analyses[i].name, name))
			return &net->analyses[i];
	fail_msg("no analysis %s", name);
	return NULL;
}

/* The 1000-point grid of the block: its smallest sampled margin (to show what it misses). */
static double grid_margin(Curve f, void *ctx)
{
	double best = 0;
	for (int k = 0; k < 1000; k++)
		best = fmax(best, f(ctx, 0.01 * pow(1e5, k / 999.0)));
	return 1 / best;
}

static void test_margins_of_oscillators(void **s)
{
	(void)s;
	Compiled c;
	compile_at(&c, "tests/unit/data/sdof_pointing.pn", "10 Hz");
	static const char *const blocks[2] = {"fixed", "envelope"};
	for (int e = 0; e < 2; e++) {
		double margin[3], at[3];
		int where[3];
		assert_int_equal(cli_pointing_margins(&c.arena, &c.diag, block_named(&c.net, blocks[e]), &c.model,
		                                      TWO_PI * 10, margin, at, where), 0);
		for (int a = 0; a < 3; a++) {
			Sdof sd = {a, e, TWO_PI * 10};
			double wn = sdof_wn(a, sd.speed) / TWO_PI, centre[2] = {wn, sdof_zeta[a] * wn}, x;
			double want = 1 / dense_max(sdof_ratio, &sd, 0.01, 1000, 20001, centre, 1, 400, &x);
			assert_close(margin[a], want, 1e-9, 0);
			assert_close(at[a], x, 1e-7, 0);
			assert_int_equal(where[a], PN_EXTREMUM_INTERIOR);
			assert_true(grid_margin(sdof_ratio, &sd) > 3 * want);   /* the grid alone misses it */
		}
	}
	release(&c);
}

/* The fundamental's amplitude against speed, the model re-made at each speed. */
static double sdof_theta(void *ctx, double hz)
{
	const Sdof *c = ctx;
	double W = TWO_PI * hz;
	double gain = c->axis == 0 ? sdof_coef[0] : c->axis == 1 ? sdof_coef[3] : hypot(0.2 * sdof_coef[0], sdof_coef[3]);
	return gain * W * W * cabs(sdof_h(c->axis, W, W));
}

/* x and z in closed form: the peak of W^2 |H(jW)| is 1 / (2 zeta sqrt(1 - zeta^2)) at
 * W = wn / sqrt(1 - 2 zeta^2); y, whose mode the speed stiffens, by the dense search. */
static void test_worst_speed_of_oscillators(void **s)
{
	(void)s;
	Compiled c;
	compile_at(&c, "tests/unit/data/sdof_pointing.pn", "10 Hz");
	Options opt = {0};
	opt.file = "tests/unit/data/sdof_pointing.pn";
	double worst[3], at[3];
	int where[3];
	assert_int_equal(cli_pointing_harmonic_worst(&opt, &c.arena, &c.diag, &c.net, block_named(&c.net, "speeds"), worst,
	                                             at, where), 0);
	for (int a = 0; a < 3; a += 2) {
		double z = sdof_zeta[a], gain = a == 0 ? sdof_coef[0] : hypot(0.2 * sdof_coef[0], sdof_coef[3]);
		assert_close(worst[a], gain / (2 * z * sqrt(1 - z * z)), 1e-9, 0);
		assert_close(at[a], sdof_wn(a, 0) / sqrt(1 - 2 * z * z), 1e-7, 0);
	}
	Sdof sd = {1, 0, 0};
	double crossing = 75.398223686155 / 0.7 / TWO_PI, centre[2] = {crossing, 1e-3 * crossing / 0.7}, x;
	double want = dense_max(sdof_theta, &sd, 1, 50, 20001, centre, 1, 400, &x);
	assert_close(worst[1], want, 1e-9, 0);
	assert_close(at[1] / TWO_PI, x, 1e-7, 0);
	for (int a = 0; a < 3; a++)
		assert_int_equal(where[a], PN_EXTREMUM_INTERIOR);
	release(&c);
}

/* The paper's loop (netlists/pointing.pn at Omega = 10 Hz): sigma_a / requirement from
 * portnet's frequency response (the direct path), searched by brute force. */
typedef struct {
	pn_fr *fr;
	const Model *m;
	const SignalGroup *d, *theta;
	int axis, envelope;
	double speed, G[2 * 64 * 64];
} Loop;

static const double paper_coef[5] = {7.85e-6, 7.85e-6, 8e-7, 3.24e-8, 3.24e-8};

static double loop_ratio(void *ctx, double hz)
{
	Loop *l = ctx;
	double w = TWO_PI * hz, rate = l->envelope ? w : l->speed, s2 = 0, rcond;
	assert_int_equal(pn_fr_eval(l->fr, w, l->G, &rcond), 0);
	for (int j = 0; j < 5; j++) {
		size_t k = 2 * ((size_t)(l->theta->offset + l->axis) + (size_t)l->m->sys.ny * (size_t)(l->d->offset + j));
		double g = paper_coef[j] * rate * rate * hypot(l->G[k], l->G[k + 1]);
		s2 += g * g;
	}
	return sqrt(s2) * cabs(rpe_closed_form(0.1, w)) / 1e-8;
}

/* Every pole inside the band as (Im lambda, |Re lambda|) in Hz. */
static int pole_windows(const Model *m, double lo, double hi, double *centers)
{
	pn_mode modes[128];
	int count, n = 0;
	assert_int_equal(pn_modes(&m->sys, modes, &count), 0);
	for (int i = 0; i < count; i++)
		if (modes[i].im > 0 && modes[i].im / TWO_PI > lo && modes[i].im / TWO_PI < hi) {
			centers[2 * n] = modes[i].im / TWO_PI;
			centers[2 * n + 1] = fabs(modes[i].re) / TWO_PI;
			n++;
		}
	return n;
}

/* The case: axis z's smallest margin is at the 3.76 Hz antenna mode (damping 1e-3,
 * 0.008 Hz wide), where the 1000-point grid has 0.04 Hz between points: 7.13, not the grid's
 * 25.25 at 221 Hz. Both normalisations, all three axes, against the dense search (measured:
 * within 9e-16 of it). */
static void test_margins_of_paper_loop(void **s)
{
	(void)s;
	Compiled c;
	compile_at(&c, "netlists/pointing.pn", "10 Hz");
	double centers[2 * 128];
	int n_centers = pole_windows(&c.model, 0.01, 1000, centers);
	static const char *const blocks[2] = {"rpe_fixed", "rpe"};
	Loop *l = calloc(1, sizeof *l);
	assert_non_null(l);
	l->m = &c.model;
	l->d = group(c.model.inputs, c.model.n_inputs, "d");
	l->theta = group(c.model.outputs, c.model.n_outputs, "theta");
	l->speed = TWO_PI * 10;
	assert_int_equal(pn_fr_create(&l->fr, &c.model.sys), 0);
	assert_int_equal(pn_fr_set_path(l->fr, PN_FR_PATH_DIRECT), 0);
	for (int e = 0; e < 2; e++) {
		double margin[3], at[3];
		int where[3];
		assert_int_equal(cli_pointing_margins(&c.arena, &c.diag, block_named(&c.net, blocks[e]), &c.model,
		                                      l->speed, margin, at, where), 0);
		for (int a = 0; a < 3; a++) {
			l->axis = a;
			l->envelope = e;
			double x, want = 1 / dense_max(loop_ratio, l, 0.01, 1000, 4001, centers, n_centers, 60, &x);
			assert_close(margin[a], want, 1e-9, 0);
			assert_close(at[a], x, 1e-6, 0);
			assert_int_equal(where[a], x == 0.01 ? PN_EXTREMUM_LOWER_EDGE : PN_EXTREMUM_INTERIOR);
		}
		if (e)
			assert_close(margin[2], 7.13, 1e-3, 0);
	}
	pn_fr_destroy(l->fr);
	free(l);
	release(&c);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rigid_poles_at_design),
		cmocka_unit_test(test_static_attitude_error),
		cmocka_unit_test(test_stable_over_wheel_speeds),
		cmocka_unit_test(test_rpe_gain),
		cmocka_unit_test(test_rpe_filter_block),
		cmocka_unit_test(test_margins_of_oscillators),
		cmocka_unit_test(test_worst_speed_of_oscillators),
		cmocka_unit_test(test_margins_of_paper_loop),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
