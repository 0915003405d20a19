/* test_elements.c — each element model of compiler/elements.c against its closed form in
 * docs/MODEL.md: the wheel's direct model (eq. 15) and its inverse (eq. 16), the rigid body's
 * direct model (eq. 6) and free-free form, the spring-damper (eq. 10) and the cantilevered
 * appendage (§8). Signal convention of elements.h: W is the wrench applied to the element. */
#include <string.h>

#include "assert_close.h"
#include "elements.h"
#include "geom.h"

/* column-major access */
#define AT(M, ld, i, j) ((M)[(size_t)(j) * (size_t)(ld) + (size_t)(i)])

static Port ports3[3];

static Element wheel(double speed)
{
	Element e;
	memset(&e, 0, sizeof e);
	e.kind = EL_FLYWHEEL;
	e.path = "wheel";
	e.mass = 5.9;
	e.Jr = 63e-3;
	e.Jz = 75e-3;
	e.speed = speed;
	double n[3] = {0, 0, 1}, e1[3] = {1, 0, 0}, e2[3] = {0, 1, 0};
	memcpy(e.axis, n, sizeof n);
	memcpy(e.e1, e1, sizeof e1);
	memcpy(e.e2, e2, sizeof e2);
	e.com[2] = 0.0694;
	e.inertia[0] = e.inertia[4] = e.Jr;
	e.inertia[8] = e.Jz;
	ports3[0] = (Port){"P", {0, 0, 0.0694}, {0}, 0};
	e.ports = ports3;
	e.n_ports = 1;
	return e;
}

/* eq. 16: the free wheel, wrench in at its centre, acceleration out. */
static void test_wheel_inverse_is_eq16(void **s)
{
	(void)s;
	double speed = 2 * 3.141592653589793 * 30;
	Element e = wheel(speed);
	unsigned char roles[2] = {ROLE_WRENCH, ROLE_WRENCH};
	pn_ss sys;
	ElementForm form;
	assert_int_equal(elements_model(&e, roles, &sys, &form), 0);
	assert_int_equal(form.inverted_port, 0);
	double w = e.Jz * speed / e.Jr;   /* nutation rate Jz Omega / Jr */
	assert_close(AT(sys.A, 2, 0, 1), -w, 1e-14, 0);
	assert_close(AT(sys.A, 2, 1, 0), w, 1e-14, 0);
	assert_close(AT(sys.A, 2, 0, 0), 0, 0, 1e-12);
	assert_close(AT(sys.A, 2, 1, 1), 0, 0, 1e-12);
	/* B on port P's wrench: x1' = (Jz Omega / Jr) Ty, x2' = -(Jz Omega / Jr) Tx */
	for (int j = 0; j < 6; j++) {
		assert_close(AT(sys.B, 2, 0, j), j == 4 ? w : 0, 1e-14, 1e-12);
		assert_close(AT(sys.B, 2, 1, j), j == 3 ? -w : 0, 1e-14, 1e-12);
	}
	/* C: theta''x = (Tx - x1) / Jr, theta''y = (Ty - x2) / Jr; D = diag(1/m, ..., 1/Jz) */
	double dinv[6] = {1 / e.mass, 1 / e.mass, 1 / e.mass, 1 / e.Jr, 1 / e.Jr, 1 / e.Jz};
	for (int i = 0; i < 6; i++) {
		assert_close(AT(sys.C, 12, i, 0), i == 3 ? -1 / e.Jr : 0, 1e-14, 1e-12);
		assert_close(AT(sys.C, 12, i, 1), i == 4 ? -1 / e.Jr : 0, 1e-14, 1e-12);
		for (int j = 0; j < 6; j++)
			assert_close(AT(sys.D, 12, i, j), i == j ? dinv[i] : 0, 1e-14, 1e-12);
	}
	pn_ss_destroy(&sys);
}

/* eq. 15: acceleration in at the centre, wrench out. */
static void test_wheel_direct_is_eq15(void **s)
{
	(void)s;
	double speed = 100;
	Element e = wheel(speed);
	unsigned char roles[2] = {ROLE_ACC, ROLE_WRENCH};
	pn_ss sys;
	ElementForm form;
	assert_int_equal(elements_model(&e, roles, &sys, &form), 0);
	assert_int_equal(form.inverted_port, -1);
	double h = e.Jz * speed;
	for (int j = 0; j < 6; j++) {
		assert_close(AT(sys.B, 2, 0, j), j == 4 ? h : 0, 0, 1e-15);
		assert_close(AT(sys.B, 2, 1, j), j == 3 ? -h : 0, 0, 1e-15);
	}
	double d[6] = {e.mass, e.mass, e.mass, e.Jr, e.Jr, e.Jz};
	for (int i = 0; i < 6; i++) {
		assert_close(AT(sys.C, 12, i, 0), i == 3, 0, 0);
		assert_close(AT(sys.C, 12, i, 1), i == 4, 0, 0);
		for (int j = 0; j < 6; j++)
			assert_close(AT(sys.D, 12, i, j), i == j ? d[i] : 0, 1e-15, 1e-15);
	}
	pn_ss_destroy(&sys);
}

static Element plate_like_body(void)
{
	Element e;
	memset(&e, 0, sizeof e);
	e.kind = EL_BODY;
	e.path = "body";
	e.mass = 2;
	double J[9] = {0.3, 0.01, -0.02, 0.01, 0.4, 0.03, -0.02, 0.03, 0.5};
	memcpy(e.inertia, J, sizeof J);
	double G[3] = {0.1, -0.2, 0.3};
	memcpy(e.com, G, sizeof G);
	ports3[0] = (Port){"P", {0, 0, 0}, {0}, 0};
	ports3[1] = (Port){"C", {0.5, 0.1, -0.4}, {0}, 0};
	e.ports = ports3;
	e.n_ports = 2;
	return e;
}

/* eq. 6 (in the element convention W = -F_{A/P}): W_P = D_P q''_P - tau_CP^T W_C,
 * q''_C = tau_CP q''_P, with D_P = tau_GP^T D_G tau_GP. */
static void test_body_direct_is_eq6(void **s)
{
	(void)s;
	Element e = plate_like_body();
	unsigned char roles[3] = {ROLE_ACC, ROLE_WRENCH, ROLE_WRENCH};
	pn_ss sys;
	ElementForm form;
	assert_int_equal(elements_model(&e, roles, &sys, &form), 0);
	assert_int_equal(sys.nx, 0);
	double tauCP[36], tauGP[36], DG[36] = {0}, t[36], tT[36], DP[36];
	tau6(e.ports[1].pos, e.ports[0].pos, tauCP);
	tau6(e.com, e.ports[0].pos, tauGP);
	for (int i = 0; i < 3; i++) {
		DG[i * 6 + i] = e.mass;
		for (int j = 0; j < 3; j++)
			DG[(3 + i) * 6 + 3 + j] = e.inertia[i * 3 + j];
	}
	mat6_mul(DG, tauGP, t);
	mat6_transpose(tauGP, tT);
	mat6_mul(tT, t, DP);
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++) {
			assert_close(AT(sys.D, 18, i, j), DP[i * 6 + j], 1e-14, 1e-14);        /* W_P / q''_P */
			assert_close(AT(sys.D, 18, i, 6 + j), -tauCP[j * 6 + i], 0, 1e-15);  /* W_P / W_C */
			assert_close(AT(sys.D, 18, 6 + i, j), tauCP[i * 6 + j], 0, 1e-15);   /* q''_C / q''_P */
			assert_close(AT(sys.D, 18, 6 + i, 6 + j), 0, 0, 0);                 /* q''_C / W_C */
		}
	pn_ss_destroy(&sys);
}

/* free-free (eq. 8): q''_X = tau_XG D_G^-1 sum_Y tau_YG^T W_Y for every pair of ports. */
static void test_body_free_free_is_eq8(void **s)
{
	(void)s;
	Element e = plate_like_body();
	unsigned char roles[3] = {ROLE_WRENCH, ROLE_WRENCH, ROLE_WRENCH};
	pn_ss sys;
	ElementForm form;
	assert_int_equal(elements_model(&e, roles, &sys, &form), 0);
	assert_int_equal(form.inverted_port, 0);
	/* D_G^-1 applied by hand: translations 1/m; rotations by the inverse of J (adjugate) */
	const double *J = e.inertia;
	double det = mat3_det(J), Ji[9] = {
		(J[4] * J[8] - J[5] * J[7]) / det, (J[2] * J[7] - J[1] * J[8]) / det, (J[1] * J[5] - J[2] * J[4]) / det,
		(J[5] * J[6] - J[3] * J[8]) / det, (J[0] * J[8] - J[2] * J[6]) / det, (J[2] * J[3] - J[0] * J[5]) / det,
		(J[3] * J[7] - J[4] * J[6]) / det, (J[1] * J[6] - J[0] * J[7]) / det, (J[0] * J[4] - J[1] * J[3]) / det};
	double DGi[36] = {0};
	for (int i = 0; i < 3; i++) {
		DGi[i * 6 + i] = 1 / e.mass;
		for (int j = 0; j < 3; j++)
			DGi[(3 + i) * 6 + 3 + j] = Ji[i * 3 + j];
	}
	const double *points[3] = {e.ports[0].pos, e.ports[1].pos, e.com};
	for (int x = 0; x < 3; x++)
		for (int y = 0; y < 3; y++) {
			double tXG[36], tYG[36], tYGt[36], m1[36], expect[36];
			tau6(points[x], e.com, tXG);
			tau6(points[y], e.com, tYG);
			mat6_transpose(tYG, tYGt);
			mat6_mul(DGi, tYGt, m1);
			mat6_mul(tXG, m1, expect);
			for (int i = 0; i < 6; i++)
				for (int j = 0; j < 6; j++)
					assert_close(AT(sys.D, 18, 6 * x + i, 6 * y + j), expect[i * 6 + j], 1e-12, 1e-12);
		}
	pn_ss_destroy(&sys);
}

/* eq. 10 with the spin DOF free: 5 elastic DOFs, states [dq; dq'] at G. */
static void test_spring_is_eq10(void **s)
{
	(void)s;
	Element e;
	memset(&e, 0, sizeof e);
	e.kind = EL_SPRING;
	e.path = "bearing";
	double k[6] = {7.861e6, 7.861e6, 7.861e6, 3.7e4, 3.7e4, 0}, c[6] = {40, 40, 40, 0.1884, 0.1884, 0};
	for (int i = 0; i < 6; i++) {
		e.stiffness[i * 7] = k[i];
		e.damping[i * 7] = c[i];
	}
	e.R[0] = e.R[4] = e.R[8] = 1;
	double G[3] = {0, 0, 0.0094};
	memcpy(e.at, G, sizeof G);
	ports3[0] = (Port){"P", {0, 0, 0}, {0}, 0};
	ports3[1] = (Port){"C", {0, 0, 0.0694}, {0}, 0};
	e.ports = ports3;
	e.n_ports = 2;
	unsigned char roles[2] = {ROLE_ACC, ROLE_ACC};
	pn_ss sys;
	ElementForm form;
	assert_int_equal(elements_model(&e, roles, &sys, &form), 0);
	assert_int_equal(form.n_kept, 5);
	assert_int_equal(sys.nx, 10);
	double tGC[36], tGP[36];
	tau6(G, e.ports[1].pos, tGC);
	tau6(G, e.ports[0].pos, tGP);
	for (int s5 = 0; s5 < 5; s5++) {
		int dof = form.kept_dof[s5];
		assert_close(AT(sys.A, 10, s5, 5 + s5), 1, 0, 0);
		for (int j = 0; j < 6; j++) {   /* dq'' = tau_GC q''_C - tau_GP q''_P */
			assert_close(AT(sys.B, 10, 5 + s5, 6 + j), tGC[dof * 6 + j], 0, 1e-15);
			assert_close(AT(sys.B, 10, 5 + s5, j), -tGP[dof * 6 + j], 0, 1e-15);
		}
		for (int i = 0; i < 6; i++) {   /* W_C = tau_GC^T (K dq + C dq'), W_P = -tau_GP^T (...) */
			assert_close(AT(sys.C, 12, 6 + i, s5), tGC[dof * 6 + i] * k[dof], 1e-14, 1e-9);
			assert_close(AT(sys.C, 12, 6 + i, 5 + s5), tGC[dof * 6 + i] * c[dof], 1e-14, 1e-12);
			assert_close(AT(sys.C, 12, i, s5), -tGP[dof * 6 + i] * k[dof], 1e-14, 1e-9);
			assert_close(AT(sys.C, 12, i, 5 + s5), -tGP[dof * 6 + i] * c[dof], 1e-14, 1e-12);
		}
	}
	for (int i = 0; i < 144; i++)
		assert_close(sys.D[i], 0, 0, 0);
	pn_ss_destroy(&sys);
}

/* §8: eta'' + 2 zeta w eta' + w^2 eta = -l q''_P; W_P = (D_P0 - l^T l) q''_P - l^T (w^2 eta + 2 zeta w eta'). */
static void test_appendage_direct(void **s)
{
	(void)s;
	Element e;
	memset(&e, 0, sizeof e);
	e.kind = EL_APPENDAGE;
	e.path = "array";
	e.mass = 31;
	double J[9] = {484.5, 0, 0, 0, 13.5, 0, 0, 0, 498};
	memcpy(e.inertia, J, sizeof J);
	e.com[1] = 8.637569284773267;
	ports3[0] = (Port){"root", {0, 1.7901539494665526, 0}, {0}, 0};
	e.ports = ports3;
	e.n_ports = 1;
	Mode mode = {2 * 3.141592653589793 * 0.6, 0.001, {0, 0, 4.35951359385974, 43.3727298577002, 0, 0}, {0}};
	e.modes = &mode;
	e.n_modes = 1;
	unsigned char roles[1] = {ROLE_ACC};
	pn_ss sys;
	ElementForm form;
	assert_int_equal(elements_model(&e, roles, &sys, &form), 0);
	double w = mode.omega, *l = mode.participation;
	assert_close(AT(sys.A, 2, 1, 0), -w * w, 1e-15, 0);
	assert_close(AT(sys.A, 2, 1, 1), -2 * 0.001 * w, 1e-15, 0);
	/* rigid mass at the root by hand: m at the CoM 6.847 m out along y */
	double d = e.com[1] - e.ports[0].pos[1];
	double DP[6][6] = {{31, 0, 0, 0, 0, -31 * d}, {0, 31, 0, 0, 0, 0}, {0, 0, 31, 31 * d, 0, 0},
	                   {0, 0, 31 * d, 484.5 + 31 * d * d, 0, 0}, {0, 0, 0, 0, 13.5, 0},
	                   {-31 * d, 0, 0, 0, 0, 498 + 31 * d * d}};
	for (int i = 0; i < 6; i++) {
		assert_close(AT(sys.B, 2, 1, i), -l[i], 0, 0);
		assert_close(AT(sys.C, 6, i, 0), -l[i] * w * w, 1e-15, 0);
		for (int j = 0; j < 6; j++)
			assert_close(AT(sys.D, 6, i, j), DP[i][j] - l[i] * l[j], 1e-13, 1e-10);
	}
	pn_ss_destroy(&sys);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_wheel_inverse_is_eq16), cmocka_unit_test(test_wheel_direct_is_eq15),
		cmocka_unit_test(test_body_direct_is_eq6),    cmocka_unit_test(test_body_free_free_is_eq8),
		cmocka_unit_test(test_spring_is_eq10),        cmocka_unit_test(test_appendage_direct),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
