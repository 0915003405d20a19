/* test_fr_border.c — the bordered form of A (pn_border: A = As + U Vt, assemble_tree.c) and the
 * sparse direct path that factors it (fr_sparse.c), on tests/unit/data/appendage_44.pn
 * (bench/gen_appendage.sh 44: a free hub, an appendage of 44 modes, an RWA; 100 states, the
 * closed A half dense through the hub's six accelerations):
 *  - the assembly borders the hub (6 columns) and not the wheel; As + U Vt equals the closed A
 *    to 1e-13 of |As| + |U||Vt| entry by entry, and has a fourth of its entries or fewer;
 *  - the direct path takes the border, and every entry above 1e-6 of the largest is within
 *    1e-8 of itself against a long-double solve of the closed A, 0.01 Hz .. 1 kHz and at the
 *    lightly damped resonances (ζ = 0.002), the test the closed KLU path passes too;
 *  - the dense direct LU of the closed A agrees to 1e-9 on every such entry;
 *  - a bordered sweep gives the same bits on 1 and 2 threads, and pn_fr_eval's bits;
 *  - a border of the wrong size is refused (PN_EARG). */
#include "assert_close.h"
#include "compile.h"
#include "fr_sparse.h"
#include "portnet.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

static const double two_pi = 6.283185307179586476925286766559;

/* G(jω) in long double by Gaussian elimination with partial pivoting on jωI − A as given. */
static void long_double_response(const pn_ss *s, double omega, long double *G)
{
	typedef long double complex lc;
	int n = s->nx, nu = s->nu, ny = s->ny;
	lc *M = malloc(sizeof(lc) * (size_t)n * (size_t)n), *X = malloc(sizeof(lc) * (size_t)n * (size_t)nu);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			M[i + (size_t)n * j] = (i == j ? omega * I : 0) - (long double)s->A[i + (size_t)n * j];
	for (int i = 0; i < n * nu; i++)
		X[i] = s->B[i];
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			p = cabsl(M[i + (size_t)n * k]) > cabsl(M[p + (size_t)n * k]) ? i : p;
		for (int j = 0; j < n && p != k; j++) {
			lc t = M[k + (size_t)n * j];
			M[k + (size_t)n * j] = M[p + (size_t)n * j];
			M[p + (size_t)n * j] = t;
		}
		for (int j = 0; j < nu && p != k; j++) {
			lc t = X[k + (size_t)n * j];
			X[k + (size_t)n * j] = X[p + (size_t)n * j];
			X[p + (size_t)n * j] = t;
		}
		for (int i = k + 1; i < n; i++) {
			if (M[i + (size_t)n * k] == 0)
				continue;
			lc f = M[i + (size_t)n * k] / M[k + (size_t)n * k];
			for (int j = k; j < n; j++)
				M[i + (size_t)n * j] -= f * M[k + (size_t)n * j];
			for (int j = 0; j < nu; j++)
				X[i + (size_t)n * j] -= f * X[k + (size_t)n * j];
		}
	}
	for (int c = 0; c < nu; c++)
		for (int k = n - 1; k >= 0; k--) {
			lc t = X[k + (size_t)n * c];
			for (int j = k + 1; j < n; j++)
				t -= M[k + (size_t)n * j] * X[j + (size_t)n * c];
			X[k + (size_t)n * c] = t / M[k + (size_t)n * k];
		}
	for (int c = 0; c < nu; c++)
		for (int r = 0; r < ny; r++) {
			lc t = s->D[r + ny * c];
			for (int i = 0; i < n; i++)
				t += (long double)s->C[r + (size_t)ny * i] * X[i + (size_t)n * c];
			G[2 * (r + ny * c)] = creall(t);
			G[2 * (r + ny * c) + 1] = cimagl(t);
		}
	free(M);
	free(X);
}

/* The worst relative error of fr's entries above 1e-6 of the largest against the long-double
 * solve at omega; *checked counts them. */
static double worst_entry(pn_fr *fr, const pn_ss *sys, double omega, int *checked)
{
	int n = sys->ny * sys->nu;
	double *G = malloc(sizeof(double) * 2 * (size_t)n), worst = 0.0, rc;
	long double *ref = malloc(sizeof(long double) * 2 * (size_t)n), top = 0.0L;
	assert_int_equal(pn_fr_eval(fr, omega, G, &rc), PN_OK);
	long_double_response(sys, omega, ref);
	for (int i = 0; i < n; i++)
		top = fmaxl(top, hypotl(ref[2 * i], ref[2 * i + 1]));
	for (int i = 0; i < n; i++) {
		long double mag = hypotl(ref[2 * i], ref[2 * i + 1]);
		if (mag < 1e-6L * top)
			continue;
		double e = (double)(hypotl(G[2 * i] - ref[2 * i], G[2 * i + 1] - ref[2 * i + 1]) / mag);
		worst = e > worst ? e : worst;
		(*checked)++;
	}
	free(G);
	free(ref);
	return worst;
}

typedef struct {
	Arena arena;
	Diag diag;
	Model m;
} Fixture;

static int setup(void **state)
{
	Fixture *f = calloc(1, sizeof *f);
	arena_init(&f->arena);
	diag_init(&f->diag, stderr);
	if (compile_file(&f->arena, &f->diag, "tests/unit/data/appendage_44.pn", NULL, 0, &f->m))
		return -1;
	*state = f;
	return 0;
}

static int teardown(void **state)
{
	Fixture *f = *state;
	model_free(&f->m);
	diag_free(&f->diag);
	arena_free(&f->arena);
	free(f);
	return 0;
}

static long nonzeros(const double *a, size_t n)
{
	long k = 0;
	for (size_t i = 0; i < n; i++)
		k += a[i] != 0.0;
	return k;
}

static void test_border_equals_closed_a(void **state)
{
	const Model *m = &((Fixture *)*state)->m;
	const pn_border *b = &m->border;
	int n = m->sys.nx;
	assert_int_equal(n, 100);
	assert_int_equal(b->nx, n);
	assert_int_equal(b->nb, 6);   /* the hub; the wheel's q'' spans its bearing's states only */
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double sum = b->As[i + (size_t)n * j], mag = fabs(sum);
			for (int k = 0; k < b->nb; k++) {
				double t = b->U[i + (size_t)n * k] * b->Vt[k + (size_t)b->nb * j];
				sum += t;
				mag += fabs(t);
			}
			assert_close(sum - m->sys.A[i + (size_t)n * j], 0.0, 0.0, 1e-13 * mag);
		}
	long closed = nonzeros(m->sys.A, (size_t)n * n);
	long border = nonzeros(b->As, (size_t)n * n) + nonzeros(b->U, (size_t)n * 6) + nonzeros(b->Vt, (size_t)n * 6);
	printf("nonzeros: closed A %ld, As + U + Vt %ld\n", closed, border);
	assert_true(4 * border <= closed);
}

static void test_bordered_entries(void **state)
{
	const Model *m = &((Fixture *)*state)->m;
	pn_fr *fr, *closed, *dense;
	assert_int_equal(pn_fr_create_bordered(&fr, &m->sys, &m->border, PN_FR_PATH_DIRECT), PN_OK);
	assert_int_equal(pn_fr_get_path(fr), PN_FR_PATH_SPARSE);
	assert_int_equal(pni_freqresp_sparse_border(fr), 6);
	assert_int_equal(pn_fr_create_path(&closed, &m->sys, PN_FR_PATH_SPARSE), PN_OK);
	assert_int_equal(pni_freqresp_sparse_border(closed), 0);
	assert_int_equal(pn_fr_create_path(&dense, &m->sys, PN_FR_PATH_DENSE_LU), PN_OK);
	pn_mode *modes = malloc(sizeof *modes * (size_t)m->sys.nx);
	int n_modes;
	assert_int_equal(pn_modes(&m->sys, modes, &n_modes), PN_OK);
	int checked = 0, points = 0;
	double worst = 0.0, worst_closed = 0.0;
	double *G = malloc(sizeof(double) * 2 * 30), *Gd = malloc(sizeof(double) * 2 * 30);
	for (int k = 0; k < 41 + n_modes; k++) {
		double omega = k < 41 ? two_pi * pow(10.0, -2.0 + 5.0 * k / 40) : modes[k - 41].im;
		if (omega <= 1e-3)
			continue;   /* the rigid-body and wheel modes at 0 */
		points++;
		double e = worst_entry(fr, &m->sys, omega, &checked);
		worst = e > worst ? e : worst;
		int dummy = 0;
		e = worst_entry(closed, &m->sys, omega, &dummy);
		worst_closed = e > worst_closed ? e : worst_closed;
		assert_int_equal(pn_fr_eval(fr, omega, G, NULL), PN_OK);
		assert_int_equal(pn_fr_eval(dense, omega, Gd, NULL), PN_OK);
		double top = 0.0;
		for (int i = 0; i < 30; i++)
			top = fmax(top, hypot(Gd[2 * i], Gd[2 * i + 1]));
		for (int i = 0; i < 30; i++) {
			double mag = hypot(Gd[2 * i], Gd[2 * i + 1]);
			if (mag >= 1e-6 * top)
				assert_close(hypot(G[2 * i] - Gd[2 * i], G[2 * i + 1] - Gd[2 * i + 1]), 0.0, 0.0, 1e-9 * mag);
		}
	}
	printf("bordered: %d entries at %d frequencies, worst %.2e (closed KLU %.2e)\n", checked, points, worst,
	       worst_closed);
	assert_true(points > 41 + 40);
	assert_true(checked > points * 10);
	assert_close(worst, 0.0, 0.0, 1e-8);
	free(G);
	free(Gd);
	free(modes);
	pn_fr_destroy(fr);
	pn_fr_destroy(closed);
	pn_fr_destroy(dense);
}

static void test_bordered_sweep_threads(void **state)
{
	const Model *m = &((Fixture *)*state)->m;
	enum { NF = 90 };
	double omega[NF];
	for (int k = 0; k < NF; k++)
		omega[k] = two_pi * pow(10.0, -1.0 + 4.0 * k / (NF - 1));
	int width = 2 * m->sys.ny * m->sys.nu;
	size_t size = sizeof(double) * (size_t)width * NF;
	double *one = malloc(size), *two = malloc(size), *each = malloc(size);
	pn_sweep_opts o1 = {PN_SWEEP_RESPONSE, 0, 1}, o2 = {PN_SWEEP_RESPONSE, 0, 2};
	assert_int_equal(pn_sweep_bordered(1, &m->sys, &m->border, NF, omega, &o1, one, NULL, NULL, NULL), PN_OK);
	assert_int_equal(pn_sweep_bordered(1, &m->sys, &m->border, NF, omega, &o2, two, NULL, NULL, NULL), PN_OK);
	assert_memory_equal(one, two, size);
	pn_fr *fr;
	assert_int_equal(pn_fr_create_bordered(&fr, &m->sys, &m->border, PN_FR_PATH_DIRECT), PN_OK);
	for (int k = 0; k < NF; k++)
		assert_int_equal(pn_fr_eval(fr, omega[k], each + (size_t)width * k, NULL), PN_OK);
	assert_memory_equal(one, each, size);
	pn_fr_destroy(fr);
	free(one);
	free(two);
	free(each);
}

static void test_bad_border(void **state)
{
	const Model *m = &((Fixture *)*state)->m;
	pn_border b = m->border;
	b.nx = m->sys.nx - 1;
	pn_fr *fr;
	assert_int_equal(pn_fr_create_bordered(&fr, &m->sys, &b, PN_FR_PATH_DIRECT), PN_EARG);
	assert_null(fr);
	b = m->border;
	b.U = NULL;
	assert_int_equal(pn_fr_create_bordered(&fr, &m->sys, &b, PN_FR_PATH_DIRECT), PN_EARG);
	assert_null(fr);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_border_equals_closed_a),
		cmocka_unit_test(test_bordered_entries),
		cmocka_unit_test(test_bordered_sweep_threads),
		cmocka_unit_test(test_bad_border),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
