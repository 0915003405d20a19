/* test_pointing.c — the closed AOCS loop of netlists/pointing.pn (MODEL.md §9, §13) and the
 * RPE window (eq. 21), against hand computations: the rigid-body poles the PD was designed
 * for, the static attitude error of a force on the wheel, stability over the wheel speeds,
 * and W_RPE's closed form, both as the report computes it and as the rpe_filter block
 * realises it. */
#include <complex.h>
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

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rigid_poles_at_design),
		cmocka_unit_test(test_static_attitude_error),
		cmocka_unit_test(test_stable_over_wheel_speeds),
		cmocka_unit_test(test_rpe_gain),
		cmocka_unit_test(test_rpe_filter_block),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
