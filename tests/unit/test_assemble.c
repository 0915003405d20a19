/* test_assemble.c — the assembled models against independent sources: the dense
 * linear-fractional route (a second algorithm), hand-lumped rigid bodies, the rigid totals of
 * `check`, the gyrostat formula, and the paper's published modes (docs/MODEL.md §11). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "assert_close.h"
#include "assemble.h"
#include "causality.h"
#include "compile.h"
#include "resolve.h"

#define TWO_PI 6.283185307179586

typedef struct {
	Arena arena;
	Diag diag;
	Netlist net;
	Model model;
} Compiled;

static void compile_with(Compiled *c, const char *path, const char *omega, int lft)
{
	arena_init(&c->arena);
	diag_init(&c->diag, stderr);
	ParamOverride ov = {"Omega", omega};
	assert_int_equal(resolve_file(&c->arena, &c->diag, path, &ov, omega ? 1 : 0, &c->net), 0);
	Causality causality;
	assert_int_equal(causality_assign(&c->arena, &c->diag, &c->net, &causality), 0);
	int status = lft ? assemble_model_lft(&c->arena, &c->diag, &c->net, &causality, &c->model)
	                 : assemble_model(&c->arena, &c->diag, &c->net, &causality, &c->model);
	assert_int_equal(status, 0);
}

static void release(Compiled *c)
{
	model_free(&c->model);
	diag_free(&c->diag);
	arena_free(&c->arena);
}

static double max_abs(const double *a, int n)
{
	double m = 0;
	for (int i = 0; i < n; i++)
		m = fabs(a[i]) > m ? fabs(a[i]) : m;
	return m;
}

/* Entry-wise within rtol of the largest entry of the reference matrix. */
static void assert_matrix_close(const double *a, const double *b, int n, double rtol)
{
	double scale = max_abs(b, n);
	for (int i = 0; i < n; i++)
		assert_close(a[i], b[i], 0.0, rtol * scale + 1e-300);
}

/* ---- tree route == dense LFT route ------------------------------------------------------ */
static void check_routes_agree(const char *path, const char *omega)
{
	Compiled tree, lft;
	compile_with(&tree, path, omega, 0);
	compile_with(&lft, path, omega, 1);
	const pn_ss *t = &tree.model.sys, *l = &lft.model.sys;
	assert_int_equal(t->nx, l->nx);
	assert_int_equal(t->nu, l->nu);
	assert_int_equal(t->ny, l->ny);
	/* same states in the same order; both are exact eliminations, so only rounding differs:
	 * 1e-11 of the largest entry of each matrix */
	assert_matrix_close(t->A, l->A, t->nx * t->nx, 1e-11);
	assert_matrix_close(t->B, l->B, t->nx * t->nu, 1e-11);
	assert_matrix_close(t->C, l->C, t->ny * t->nx, 1e-11);
	assert_matrix_close(t->D, l->D, t->ny * t->nu, 1e-11);
	release(&tree);
	release(&lft);
}

static void test_routes_rwa(void **s) { (void)s; check_routes_agree("netlists/rwa.pn", "30 Hz"); }
static void test_routes_rwa_isolator(void **s) { (void)s; check_routes_agree("netlists/rwa_isolator.pn", "30 Hz"); }
static void test_routes_on_spacecraft(void **s) { (void)s; check_routes_agree("netlists/rwa_on_spacecraft.pn", "30 Hz"); }
static void test_routes_isolator_on_spacecraft(void **s)
{
	(void)s;
	check_routes_agree("netlists/rwa_isolator_on_spacecraft.pn", "12 Hz");
}
static void test_routes_chain(void **s) { (void)s; check_routes_agree("tests/unit/data/chain_rigid.pn", NULL); }

/* ---- a rigid chain is one body ----------------------------------------------------------- */
static void response(const pn_ss *sys, double f_hz, double *G)
{
	double rcond;
	assert_int_equal(pn_fr_dense(sys, TWO_PI * f_hz, G, &rcond), 0);
}

static void test_rigid_chain_is_one_body(void **s)
{
	(void)s;
	Compiled chain, lump;
	compile_with(&chain, "tests/unit/data/chain_rigid.pn", NULL, 0);
	compile_with(&lump, "tests/unit/data/one_body.pn", NULL, 0);
	assert_int_equal(chain.model.sys.nx, lump.model.sys.nx);
	/* the lumped body's inertia is computed by hand in the netlist; the responses of the force
	 * at a.top to the acceleration of c.P must agree to rounding (1e-9 relative to the largest) */
	static const double freqs[] = {0.1, 1.45, 3, 10.6, 50};
	for (size_t k = 0; k < sizeof freqs / sizeof freqs[0]; k++) {
		double G1[72], G2[72];
		response(&chain.model.sys, freqs[k], G1);
		response(&lump.model.sys, freqs[k], G2);
		assert_matrix_close(G1, G2, 72, 1e-9);
	}
	release(&chain);
	release(&lump);
}

/* ---- static response = rigid totals of `check` -------------------------------------------- */
static void rigid_mass_at(const RigidTotals *t, const double point[3], double D[36])
{
	/* D_O = tau_GO^T D_G tau_GO with tau_GO = [I [GO]x; 0 I], GO = O - G (MODEL §0) */
	double r[3] = {point[0] - t->com[0], point[1] - t->com[1], point[2] - t->com[2]};
	double X[9] = {0, -r[2], r[1], r[2], 0, -r[0], -r[1], r[0], 0};
	double tau[36] = {0}, DG[36] = {0};
	for (int i = 0; i < 6; i++)
		tau[i * 6 + i] = 1;
	for (int i = 0; i < 3; i++) {
		DG[i * 6 + i] = t->mass;
		for (int j = 0; j < 3; j++) {
			tau[i * 6 + 3 + j] = X[i * 3 + j];
			DG[(3 + i) * 6 + 3 + j] = t->inertia[i * 3 + j];
		}
	}
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++) {
			double s = 0;
			for (int k = 0; k < 6; k++)
				for (int l = 0; l < 6; l++)
					s += tau[k * 6 + i] * DG[k * 6 + l] * tau[l * 6 + j];
			D[i * 6 + j] = s;
		}
}

static void test_static_response_matches_totals(void **s)
{
	(void)s;
	Compiled sc;
	compile_with(&sc, "netlists/spacecraft.pn", NULL, 0);
	RigidTotals totals;
	resolve_rigid_totals(&sc.net, &totals);
	assert_close(totals.mass, 5240.3, 1e-12, 0);
	double OSC[3] = {0.012056662226080303, 0, 0.011916819165461896};
	for (int i = 0; i < 3; i++)
		assert_close(totals.com[i], OSC[i], 0, 1e-12);
	double D[36], G[72];
	rigid_mass_at(&totals, OSC, D);
	/* input T: wrench at O_SC; output acc at O_SC. 1e-4 Hz is 6000 times below the first
	 * flexible mode (0.6 Hz): the quasi-static flexible correction is (f/f1)^2 ~ 3e-8. */
	response(&sc.model.sys, 1e-4, G);
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++) {   /* D_O * G = I */
			double product = 0;
			for (int k = 0; k < 6; k++)
				product += D[i * 6 + k] * G[2 * (k + 6 * j)];
			assert_close(product, i == j ? 1.0 : 0.0, 0, 1e-6);
		}
	release(&sc);
}

/* ---- the gyroscopic pair of a free gyrostat ----------------------------------------------- */
static void test_gyroscopic_pair(void **s)
{
	(void)s;
	Compiled g;
	compile_with(&g, "tests/unit/data/gyro.pn", "30 Hz", 0);
	RigidTotals t;
	resolve_rigid_totals(&g.net, &t);
	assert_close(t.inertia[1], 0, 0, 1e-9);   /* the composite inertia is diagonal */
	double h = 75e-3 * TWO_PI * 30;            /* Jz Omega */
	double expected = h / sqrt(t.inertia[0] * t.inertia[4]) / TWO_PI;
	pn_mode modes[64];
	int n;
	assert_int_equal(pn_modes(&g.model.sys, modes, &n), 0);
	/* the bearing's tilt compliance shifts it by h^2 (1/Jx + 1/Jy) / (2 k_theta) ~ 3e-7 */
	assert_close(modes[0].freq_hz, expected, 1e-6, 0);
	/* The wheel's two states are the structure's two possible zeros; floating free they
	 * make this pair instead, which stays a pair at its frequency, damping 0. */
	assert_int_equal(g.model.n_structural_zeros, 2);
	assert_int_equal(pn_modes_structural(&g.model.sys, 2, modes, NULL, NULL, NULL, &n), 0);
	assert_false(modes[0].zero);
	assert_close(modes[0].freq_hz, expected, 1e-6, 0);
	assert_true(modes[0].damping == 0);
	release(&g);
}

/* The structural zeros of the paper's RWA: its wheel's x1, x2 (MODEL.md §4). Clamped, they
 * are conserved (x1 - Jz Omega dtheta_y, docs/MODEL.md §4) and both read 0, flagged structural; on the
 * spacecraft at rest (Omega = 0) they are decoupled integrators, 0 again. */
static void test_structural_zeros(void **s)
{
	(void)s;
	const char *cases[][2] = {{"netlists/rwa.pn", "30 Hz"}, {"netlists/rwa_on_spacecraft.pn", "0 Hz"}};
	for (int k = 0; k < 2; k++) {
		Compiled c;
		compile_with(&c, cases[k][0], cases[k][1], 0);
		assert_int_equal(c.model.n_structural_zeros, 2);
		pn_mode m[64];
		int n;
		assert_int_equal(pn_modes_structural(&c.model.sys, 2, m, NULL, NULL, NULL, &n), 0);
		assert_true(m[0].zero && m[1].zero && !m[2].zero);
		assert_true(m[0].freq_hz == 0 && m[1].freq_hz == 0 && m[2].freq_hz > 0.5);
		release(&c);
	}
}

/* ---- placement: moving and turning the whole RWA changes nothing it measures --------------- */
static int flexible_modes(const pn_ss *sys, double *freq)
{
	pn_mode m[64];
	int n, k = 0;
	assert_int_equal(pn_modes(sys, m, &n), 0);
	for (int i = 0; i < n; i++)
		if (m[i].freq_hz > 1)
			freq[k++] = m[i].freq_hz;
	return k;
}

static void check_same_rwa(const char *path)
{
	Compiled ref, moved;
	compile_with(&ref, "netlists/rwa.pn", "30 Hz", 0);
	compile_with(&moved, path, "30 Hz", 0);
	double f1[64], f2[64];
	int n1 = flexible_modes(&ref.model.sys, f1), n2 = flexible_modes(&moved.model.sys, f2);
	assert_int_equal(n1, 5);
	assert_int_equal(n1, n2);
	for (int i = 0; i < n1; i++)   /* rounding only: 1e-9 */
		assert_close(f2[i], f1[i], 1e-9, 0);
	/* d is in the wheel's own axes and F turns with the RWA: the singular values of d -> F
	 * are invariant (F is reduced at the mount point, which moves with it) */
	static const double freqs[] = {10, 95, 200, 500};
	for (int k = 0; k < 4; k++) {
		double G1[72], G2[72], g1[60], g2[60], s1[6], s2[6];
		response(&ref.model.sys, freqs[k], G1);
		response(&moved.model.sys, freqs[k], G2);
		for (int j = 0; j < 5; j++)   /* columns of input d (the first input group) */
			for (int i = 0; i < 6; i++) {
				g1[2 * (i + 6 * j)] = G1[2 * (i + 6 * j)];
				g1[2 * (i + 6 * j) + 1] = G1[2 * (i + 6 * j) + 1];
				g2[2 * (i + 6 * j)] = G2[2 * (i + 6 * j)];
				g2[2 * (i + 6 * j) + 1] = G2[2 * (i + 6 * j) + 1];
			}
		assert_int_equal(pn_sigma(6, 5, g1, s1), 0);
		assert_int_equal(pn_sigma(6, 5, g2, s2), 0);
		for (int i = 0; i < 5; i++)
			assert_close(s2[i], s1[i], 1e-9, 1e-12 * s1[0]);
	}
	release(&ref);
	release(&moved);
}

static void test_rotated_instance(void **s) { (void)s; check_same_rwa("tests/unit/data/rwa_rotated.pn"); }
static void test_instance_in_frame(void **s) { (void)s; check_same_rwa("tests/unit/data/rwa_in_frame.pn"); }

/* ---- the paper's modes -------------------------------------------------------------------- */
static int count_near(const pn_mode *m, int n, double f, double tol, double *damping)
{
	int c = 0;
	for (int i = 0; i < n; i++)
		if (fabs(m[i].freq_hz - f) <= tol) {
			c++;
			if (damping)
				*damping = m[i].damping;
		}
	return c;
}

static void test_paper_modes_30hz(void **s)
{
	(void)s;
	Compiled c;
	compile_with(&c, "netlists/rwa_on_spacecraft.pn", "30 Hz", 0);
	pn_mode m[64];
	int n;
	assert_int_equal(pn_modes(&c.model.sys, m, &n), 0);
	/* the paper's bearing modes at 30 Hz, within 0.1 Hz (MODEL §11) */
	static const double paper[] = {89.9, 111, 217.2, 231.9};
	for (int i = 0; i < 4; i++)
		assert_int_equal(count_near(m, n, paper[i], 0.1, NULL), 1);
	assert_int_equal(count_near(m, n, 184, 0.5, NULL), 1);   /* the axial mode */
	release(&c);
}

static void test_paper_modes_at_rest(void **s)
{
	(void)s;
	Compiled c;
	compile_with(&c, "netlists/rwa_on_spacecraft.pn", "0 Hz", 0);
	pn_mode m[64];
	int n;
	assert_int_equal(pn_modes(&c.model.sys, m, &n), 0);
	/* double whirl modes: the product of the pair is fixed by Table 1 (MODEL §11) */
	assert_int_equal(count_near(m, n, 100.25, 0.05, NULL), 2);
	assert_int_equal(count_near(m, n, 223.5, 0.1, NULL), 2);
	release(&c);
}

static void test_isolator_damps_bearing_modes(void **s)
{
	(void)s;
	Compiled with, without;
	compile_with(&with, "netlists/rwa_isolator_on_spacecraft.pn", "30 Hz", 0);
	compile_with(&without, "netlists/rwa_on_spacecraft.pn", "30 Hz", 0);
	pn_mode m[64];
	int n;
	assert_int_equal(pn_modes(&with.model.sys, m, &n), 0);
	/* the lowest bearing pair moves above the bare 89.9 Hz and is damped above 0.05 */
	int found = 0;
	for (int i = 0; i < n && !found; i++)
		if (m[i].freq_hz > 100) {
			assert_true(m[i].damping > 0.05);
			assert_true(m[i].freq_hz > 150);
			found = 1;
		}
	assert_true(found);
	release(&with);
	release(&without);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_routes_rwa),
		cmocka_unit_test(test_routes_rwa_isolator),
		cmocka_unit_test(test_routes_on_spacecraft),
		cmocka_unit_test(test_routes_isolator_on_spacecraft),
		cmocka_unit_test(test_routes_chain),
		cmocka_unit_test(test_rigid_chain_is_one_body),
		cmocka_unit_test(test_static_response_matches_totals),
		cmocka_unit_test(test_gyroscopic_pair),
		cmocka_unit_test(test_structural_zeros),
		cmocka_unit_test(test_rotated_instance),
		cmocka_unit_test(test_instance_in_frame),
		cmocka_unit_test(test_paper_modes_30hz),
		cmocka_unit_test(test_paper_modes_at_rest),
		cmocka_unit_test(test_isolator_damps_bearing_modes),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
