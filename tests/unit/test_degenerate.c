/* test_degenerate.c — the degenerate models portnet accepts (docs/LANGUAGE.md, Degenerate
 * models), each against a closed form:
 *   - a flywheel axis of length 1e300 or 1e-300 is the same direction as the unit axis
 *     (resolved axis and frame to 1 ulp, the assembled A entry for entry);
 *   - a flywheel with Jz > 2 Jr on a free body: the nutation of a free gyrostat is at
 *     h / I_t = Jz Omega / (Jr + J_body), rtol 1e-12 (dgeev on a 2x2 gyroscopic block);
 *   - a spin of 1e9 rpm: the same formula, 1.25e7 Hz for Jz = 1.5, Jr = J_body = 1;
 *   - two free two-body oscillators declared `free`: each relative mode at
 *     sqrt(k (1/m1 + 1/m2)) (translation) and sqrt(k (1/J1 + 1/J2)) (rotation), rtol 1e-12. */
#include "assert_close.h"
#include "compile.h"
#include "portnet.h"
#include "resolve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double two_pi = 6.283185307179586476925286766559;

typedef struct {
	Arena arena;
	Diag diag;
	Netlist net;
	Model model;
} Built;

static void build(Built *b, const char *text)
{
	const char *path = "build_test_degenerate.pn";
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fputs(text, f);
	fclose(f);
	arena_init(&b->arena);
	diag_init(&b->diag, stderr);
	memset(&b->model, 0, sizeof b->model);
	assert_int_equal(resolve_file(&b->arena, &b->diag, path, NULL, 0, &b->net), 0);
	assert_int_equal(compile_netlist(&b->arena, &b->diag, &b->net, &b->model), 0);
	assert_int_equal(b->diag.warnings, 0);
	remove(path);
}

static void release(Built *b)
{
	model_free(&b->model);
	diag_free(&b->diag);
	arena_free(&b->arena);
}

static const Element *element(const Built *b, const char *path)
{
	for (int i = 0; i < b->net.n_elements; i++)
		if (!strcmp(b->net.elements[i].path, path))
			return &b->net.elements[i];
	fail_msg("no element '%s'", path);
	return NULL;
}

/* A body (isotropic J_body = 1 kg*m^2) with a flywheel at its centre, free-free. */
static void wheel_on_body(Built *b, const char *axis, double Jz, const char *speed)
{
	char text[1024];
	snprintf(text, sizeof text,
	         "body hub { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; }\n"
	         "flywheel w { mass = 1 kg; Jr = 1 kg*m^2; Jz = %.17g kg*m^2; centre = (0, 0, 0) m;\n"
	         "             axis = %s; speed = %s; }\n"
	         "connect hub.P -- w.P;\n"
	         "output acc = hub.P.acc;\n",
	         Jz, axis, speed);
	build(b, text);
}

/* The frequencies (Hz) of the model's modes with a non-zero imaginary part, ascending. */
static int oscillating(const Built *b, double *freq_hz, int max)
{
	pn_mode *modes = calloc((size_t)b->model.sys.nx + 1, sizeof *modes);
	int count = 0, n = 0;
	assert_int_equal(pn_modes(&b->model.sys, modes, &count), PN_OK);
	for (int i = 0; i < count && n < max; i++)
		if (modes[i].im > 0) {
			assert_close(modes[i].damping, 0, 0, 1e-12);
			freq_hz[n++] = modes[i].freq_hz;
		}
	free(modes);
	return n;
}

static void test_axis_any_length(void **state)
{
	(void)state;
	Built unit, big, tiny;
	wheel_on_body(&unit, "(1, 1, 0)", 1.5, "10 rad/s");
	wheel_on_body(&big, "(1e300, 1e300, 0)", 1.5, "10 rad/s");
	wheel_on_body(&tiny, "(1e-300, 1e-300, 0)", 1.5, "10 rad/s");
	const Element *u = element(&unit, "w"), *g = element(&big, "w"), *t = element(&tiny, "w");
	for (int i = 0; i < 3; i++) {
		assert_close(u->axis[i], i < 2 ? sqrt(0.5) : 0, 1e-15, 0);
		assert_close(g->axis[i], u->axis[i], 1e-15, 0);
		assert_close(t->axis[i], u->axis[i], 1e-15, 0);
		assert_close(g->e1[i], u->e1[i], 1e-15, 0);
		assert_close(t->e1[i], u->e1[i], 1e-15, 0);
		assert_close(g->e2[i], u->e2[i], 1e-15, 0);
		assert_close(t->e2[i], u->e2[i], 1e-15, 0);
	}
	int nx = unit.model.sys.nx;
	assert_true(nx > 0);
	assert_int_equal(big.model.sys.nx, nx);
	assert_int_equal(tiny.model.sys.nx, nx);
	for (int i = 0; i < nx * nx; i++) {
		assert_close(big.model.sys.A[i], unit.model.sys.A[i], 1e-14, 1e-14);
		assert_close(tiny.model.sys.A[i], unit.model.sys.A[i], 1e-14, 1e-14);
	}
	release(&unit);
	release(&big);
	release(&tiny);
}

/* Jz = 3 Jr: no rigid rotor has it, portnet takes it as given; omega_n = Jz Omega / (Jr + 1). */
static void test_axial_moment_above_twice_transverse(void **state)
{
	(void)state;
	Built b;
	wheel_on_body(&b, "z", 3, "10 rad/s");
	double f[4];
	assert_int_equal(oscillating(&b, f, 4), 1);
	assert_close(f[0] * two_pi, 3 * 10 / (1.0 + 1.0), 1e-12, 0);
	release(&b);
}

static void test_spin_of_a_billion_rpm(void **state)
{
	(void)state;
	Built b;
	wheel_on_body(&b, "z", 1.5, "1e9 rpm");
	double f[4], omega = 1e9 * two_pi / 60;
	assert_int_equal(oscillating(&b, f, 4), 1);
	assert_close(f[0] * two_pi, 1.5 * omega / 2, 1e-12, 0);
	assert_close(f[0], 1.25e7, 1e-12, 0);
	release(&b);
}

/* Two uncoupled free oscillators, `free` on the second: both sets of modes, unchanged by
 * each other. Masses 1 and 3 kg, inertias 2 and 6 kg*m^2 (isotropic). */
static void test_free_parts(void **state)
{
	(void)state;
	static const char text[] =
		"module pair(kt, kr) {\n"
		"  body a { mass = 1 kg; inertia = diag(2, 2, 2) kg*m^2; port P = (0, 0, 0) m; }\n"
		"  body b { mass = 3 kg; inertia = diag(6, 6, 6) kg*m^2; port P = (0, 0, 0) m; }\n"
		"  spring k { stiffness = diag(kt, kt, kt, kr, kr, kr); at = (0, 0, 0) m;\n"
		"             port P = (0, 0, 0) m; port C = (0, 0, 0) m; }\n"
		"  connect a.P -- k.P;\n"
		"  connect k.C -- b.P;\n"
		"  port base = a.P;\n"
		"}\n"
		"instance one = pair(300 N/m, 150 N*m/rad);\n"
		"instance two = pair(1200 N/m, 60 N*m/rad) at (5, 0, 0) m;\n"
		"free two;\n"
		"output a1 = one.base.acc;\n"
		"output a2 = two.base.acc;\n";
	Built b;
	build(&b, text);
	double f[16];
	assert_int_equal(oscillating(&b, f, 16), 12);
	const double pair_t = 1.0 / 1 + 1.0 / 3, pair_r = 1.0 / 2 + 1.0 / 6;
	double want[4] = {sqrt(300 * pair_t), sqrt(150 * pair_r), sqrt(1200 * pair_t), sqrt(60 * pair_r)};
	for (int k = 0; k < 4; k++) {
		int found = 0;
		for (int i = 0; i < 12; i++)
			found += fabs(f[i] * two_pi - want[k]) <= 1e-12 * want[k];
		assert_int_equal(found, 3);   /* three axes each */
	}
	release(&b);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_axis_any_length),
		cmocka_unit_test(test_axial_moment_above_twice_transverse),
		cmocka_unit_test(test_spin_of_a_billion_rpm),
		cmocka_unit_test(test_free_parts),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
