/* test_ss.c — state-space algebra against hand derivations: channel inversion (docs/MODEL.md §1)
 * on the rigid body (eqs. 6-8) and the wheel (eqs. 15-16), append, the LFT closure (§5) of a
 * mass and a spring, and the failure statuses.
 * Tolerances: results that are a few flops away from exact numbers of order 1 are compared
 * with rtol = atol = 1e-12 (about 5000 ulp; the LU of a 6x6 mass matrix loses a few digits
 * at most); eigenvalues of a 2x2 closed loop with rtol 1e-12. */
#include "assert_close.h"
#include "portnet.h"

#include <stdlib.h>
#include <string.h>

#define TOL 1e-12

/* Column-major element (i, j) of a matrix with ld rows. */
#define AT(M, ld, i, j) ((M)[(i) + (size_t)(ld) * (j)])

static void assert_matrix_close(const double *a, const double *b, int rows, int cols,
                                double tol)
{
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			assert_close(AT(a, rows, i, j), AT(b, rows, i, j), tol, tol);
}

static void assert_ss_close(const pn_ss *a, const pn_ss *b, double tol)
{
	assert_int_equal(a->nx, b->nx);
	assert_int_equal(a->nu, b->nu);
	assert_int_equal(a->ny, b->ny);
	assert_matrix_close(a->A, b->A, a->nx, a->nx, tol);
	assert_matrix_close(a->B, b->B, a->nx, a->nu, tol);
	assert_matrix_close(a->C, b->C, a->ny, a->nx, tol);
	assert_matrix_close(a->D, b->D, a->ny, a->nu, tol);
}

/* C (m x n) = A (m x k) * B (k x n), all with ld = row count. */
static void matmul(int m, int n, int k, const double *A, const double *B, double *C)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++) {
			double s = 0.0;
			for (int p = 0; p < k; p++)
				s += AT(A, m, i, p) * AT(B, k, p, j);
			AT(C, m, i, j) = s;
		}
}

static void transpose(int rows, int cols, const double *A, double *At)
{
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			AT(At, cols, j, i) = AT(A, rows, i, j);
}

/* Copies the r x c block src into dst (ld rows) at (i0, j0), multiplied by sign. */
static void put_block(double *dst, int ld, int i0, int j0, const double *src, int r, int c,
                      double sign)
{
	for (int j = 0; j < c; j++)
		for (int i = 0; i < r; i++)
			AT(dst, ld, i0 + i, j0 + j) = sign * AT(src, r, i, j);
}

/* Deterministic pseudo-random numbers in [-1, 1) (a 64-bit LCG), so failures reproduce. */
static double rnd(unsigned long long *state)
{
	*state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*state >> 11) / 4503599627370496.0 - 1.0;
}

static void fill_random(double *m, size_t n, unsigned long long *state)
{
	for (size_t i = 0; i < n; i++)
		m[i] = rnd(state);
}

/* ---- rigid body (docs/MODEL.md §0, §2) ----------------------------------------------- */

/* τ_XY = [I3 [XY]x; 0 I3] with XY = r_Y - r_X. */
static void tau(const double X[3], const double Y[3], double t[36])
{
	double v[3] = {Y[0] - X[0], Y[1] - X[1], Y[2] - X[2]};
	memset(t, 0, 36 * sizeof(double));
	for (int i = 0; i < 6; i++)
		AT(t, 6, i, i) = 1.0;
	AT(t, 6, 0, 4) = v[2];
	AT(t, 6, 0, 5) = -v[1];
	AT(t, 6, 1, 3) = -v[2];
	AT(t, 6, 1, 5) = v[0];
	AT(t, 6, 2, 3) = v[1];
	AT(t, 6, 2, 4) = -v[0];
}

/* The test body: P, G, C distinct and off-axis, full (SPD) inertia at G. */
static const double point_P[3] = {0.1, -0.2, 0.05};
static const double point_G[3] = {0.3, 0.1, -0.15};
static const double point_C[3] = {-0.25, 0.4, 0.2};
static const double body_mass = 2.5;
static const double body_inertia[9] = {0.8, 0.05, -0.03, 0.05, 0.6, 0.02, -0.03, 0.02, 0.9};

/* D_G = blkdiag(m I3, J_G) and its inverse, J_G^-1 by the adjugate (no LAPACK in the oracle). */
static void mass_matrix(double DG[36], double DGinv[36])
{
	const double *J = body_inertia;
	double adj[9], det;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
			/* cofactor of (j, i) lands at (i, j): adj = cof^T */
			adj[i + 3 * j] = AT(J, 3, j1, i1) * AT(J, 3, j2, i2) - AT(J, 3, j1, i2) * AT(J, 3, j2, i1);
		}
	det = J[0] * adj[0] + AT(J, 3, 0, 1) * adj[1] + AT(J, 3, 0, 2) * adj[2];
	memset(DG, 0, 36 * sizeof(double));
	memset(DGinv, 0, 36 * sizeof(double));
	for (int i = 0; i < 3; i++) {
		AT(DG, 6, i, i) = body_mass;
		AT(DGinv, 6, i, i) = 1.0 / body_mass;
		for (int j = 0; j < 3; j++) {
			AT(DG, 6, 3 + i, 3 + j) = AT(J, 3, i, j);
			AT(DGinv, 6, 3 + i, 3 + j) = adj[i + 3 * j] / det;
		}
	}
}

/* Eq. (6): D^A_PC = [0 τ_CP; τ_CP^T −τ_GP^T D_G τ_GP], static 12 x 12. */
static void rigid_direct(pn_ss *sys)
{
	double tCP[36], tGP[36], tGPt[36], tCPt[36], DG[36], DGinv[36], tmp[36], DP[36];
	tau(point_C, point_P, tCP);
	tau(point_G, point_P, tGP);
	transpose(6, 6, tGP, tGPt);
	transpose(6, 6, tCP, tCPt);
	mass_matrix(DG, DGinv);
	matmul(6, 6, 6, DG, tGP, tmp);
	matmul(6, 6, 6, tGPt, tmp, DP);
	assert_int_equal(pn_ss_create(sys, 0, 12, 12), PN_OK);
	put_block(sys->D, 12, 0, 6, tCP, 6, 6, 1.0);
	put_block(sys->D, 12, 6, 0, tCPt, 6, 6, 1.0);
	put_block(sys->D, 12, 6, 6, DP, 6, 6, -1.0);
}

static const int channel2[6] = {6, 7, 8, 9, 10, 11};
static const int channel1[6] = {0, 1, 2, 3, 4, 5};
static const int both_channels[12] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};

/* Eq. (8): [τ_CG; τ_PG] D_G^-1 [τ_CG^T, −τ_PG^T]. */
static void test_rigid_body_free_free_is_eq8(void **state)
{
	(void)state;
	pn_ss direct, freefree;
	double rcond;
	rigid_direct(&direct);
	assert_int_equal(pn_ss_invert_channels(&direct, channel2, channel2, 6, &freefree, &rcond),
	                 PN_OK);
	assert_true(rcond > 1e-4 && rcond <= 1.0);

	double tCG[36], tPG[36], DG[36], DGinv[36], left[72], right[72], tmp[36], expected[144];
	tau(point_C, point_G, tCG);
	tau(point_P, point_G, tPG);
	mass_matrix(DG, DGinv);
	put_block(left, 12, 0, 0, tCG, 6, 6, 1.0);
	put_block(left, 12, 6, 0, tPG, 6, 6, 1.0);
	transpose(6, 6, tCG, tmp);
	put_block(right, 6, 0, 0, tmp, 6, 6, 1.0);
	transpose(6, 6, tPG, tmp);
	put_block(right, 6, 0, 6, tmp, 6, 6, -1.0);
	double DGinv_right[72];
	matmul(6, 12, 6, DGinv, right, DGinv_right);
	matmul(12, 12, 6, left, DGinv_right, expected);

	assert_int_equal(freefree.nx, 0);
	assert_int_equal(freefree.nu, 12);
	assert_int_equal(freefree.ny, 12);
	assert_matrix_close(freefree.D, expected, 12, 12, TOL);
	pn_ss_destroy(&direct);
	pn_ss_destroy(&freefree);
}

/* Eq. (7): inverting both channels gives [τ_GC^T D_G τ_GC, τ_PC^T; τ_PC, 0]. */
static void test_rigid_body_global_inverse_is_eq7(void **state)
{
	(void)state;
	pn_ss direct, inverse;
	rigid_direct(&direct);
	assert_int_equal(pn_ss_invert_channels(&direct, both_channels, both_channels, 12, &inverse,
	                                       NULL), PN_OK);
	double tGC[36], tGCt[36], tPC[36], tPCt[36], DG[36], DGinv[36], tmp[36], DC[36];
	double expected[144] = {0};
	tau(point_G, point_C, tGC);
	tau(point_P, point_C, tPC);
	transpose(6, 6, tGC, tGCt);
	transpose(6, 6, tPC, tPCt);
	mass_matrix(DG, DGinv);
	matmul(6, 6, 6, DG, tGC, tmp);
	matmul(6, 6, 6, tGCt, tmp, DC);
	put_block(expected, 12, 0, 0, DC, 6, 6, 1.0);
	put_block(expected, 12, 0, 6, tPCt, 6, 6, 1.0);
	put_block(expected, 12, 6, 0, tPC, 6, 6, 1.0);
	assert_matrix_close(inverse.D, expected, 12, 12, TOL);
	pn_ss_destroy(&direct);
	pn_ss_destroy(&inverse);
}

/* Channel 1 of eq. (6) has D11 = 0: exactly singular, rcond 0, and *out owns nothing. */
static void test_rigid_body_channel1_is_singular(void **state)
{
	(void)state;
	pn_ss direct, out;
	double rcond = -1.0;
	rigid_direct(&direct);
	assert_int_equal(pn_ss_invert_channels(&direct, channel1, channel1, 6, &out, &rcond),
	                 PN_ESINGULAR);
	assert_true(rcond == 0.0);
	assert_null(out.D);
	pn_ss_destroy(&direct);
}

/* D22 = [1 1; 1 1+1e-15]: invertible in floating point, but rcond ~ 2.5e-16 < PN_RCOND_TOL. */
static void test_nearly_singular_channel(void **state)
{
	(void)state;
	pn_ss sys, out;
	double rcond = -1.0;
	int idx[2] = {0, 1};
	assert_int_equal(pn_ss_create(&sys, 1, 2, 2), PN_OK);
	sys.D[0] = 1.0;
	sys.D[1] = 1.0;
	sys.D[2] = 1.0;
	sys.D[3] = 1.0 + 1e-15;
	assert_int_equal(pn_ss_invert_channels(&sys, idx, idx, 2, &out, &rcond), PN_ESINGULAR);
	assert_true(rcond > 0.0 && rcond < 1e-14);
	pn_ss_destroy(&sys);
}

/* ---- general partial inversion --------------------------------------------------------- */

static void random_system(pn_ss *sys, int nx, int nu, int ny, unsigned long long seed)
{
	assert_int_equal(pn_ss_create(sys, nx, nu, ny), PN_OK);
	fill_random(sys->A, (size_t)nx * nx, &seed);
	fill_random(sys->B, (size_t)nx * nu, &seed);
	fill_random(sys->C, (size_t)ny * nx, &seed);
	fill_random(sys->D, (size_t)ny * nu, &seed);
	for (int i = 0; i < nu && i < ny; i++)
		AT(sys->D, ny, i, i) += 3.0;   /* keeps every square block well conditioned */
}

/* Inverting a channel twice gives the system back; the channel pairs inputs and outputs at
 * different positions, so the position convention is exercised too. */
static void test_invert_twice_is_identity(void **state)
{
	(void)state;
	pn_ss sys, once, twice;
	int in_idx[2] = {1, 3}, out_idx[2] = {2, 0};
	random_system(&sys, 3, 4, 5, 42);
	assert_int_equal(pn_ss_invert_channels(&sys, in_idx, out_idx, 2, &once, NULL), PN_OK);
	assert_int_equal(pn_ss_invert_channels(&once, in_idx, out_idx, 2, &twice, NULL), PN_OK);
	assert_ss_close(&twice, &sys, TOL);
	pn_ss_destroy(&sys);
	pn_ss_destroy(&once);
	pn_ss_destroy(&twice);
}

/* One scalar channel, input 1 with output 0 (d = D(0,1)): by docs/MODEL.md §1, with u1 = u0,
 * y1 = y1, the new input 1 is y0 and the new output 0 is u1 = (y0 − C0 x − D00 u0)/d. */
static void test_invert_scalar_channel_positions(void **state)
{
	(void)state;
	pn_ss sys, inv;
	int in_idx[1] = {1}, out_idx[1] = {0};
	random_system(&sys, 2, 2, 2, 7);
	assert_int_equal(pn_ss_invert_channels(&sys, in_idx, out_idx, 1, &inv, NULL), PN_OK);
	const double *A = sys.A, *B = sys.B, *C = sys.C, *D = sys.D;
	double d = AT(D, 2, 0, 1);
	for (int i = 0; i < 2; i++) {
		for (int j = 0; j < 2; j++)
			assert_close(AT(inv.A, 2, i, j), AT(A, 2, i, j) - AT(B, 2, i, 1) * AT(C, 2, 0, j) / d, TOL, TOL);
		assert_close(AT(inv.B, 2, i, 0), AT(B, 2, i, 0) - AT(B, 2, i, 1) * AT(D, 2, 0, 0) / d, TOL, TOL);
		assert_close(AT(inv.B, 2, i, 1), AT(B, 2, i, 1) / d, TOL, TOL);
		assert_close(AT(inv.C, 2, 1, i), AT(C, 2, 1, i) - AT(D, 2, 1, 1) * AT(C, 2, 0, i) / d, TOL, TOL);
		assert_close(AT(inv.C, 2, 0, i), -AT(C, 2, 0, i) / d, TOL, TOL);
	}
	assert_close(AT(inv.D, 2, 1, 0), AT(D, 2, 1, 0) - AT(D, 2, 1, 1) * AT(D, 2, 0, 0) / d, TOL, TOL);
	assert_close(AT(inv.D, 2, 1, 1), AT(D, 2, 1, 1) / d, TOL, TOL);
	assert_close(AT(inv.D, 2, 0, 0), -AT(D, 2, 0, 0) / d, TOL, TOL);
	assert_close(AT(inv.D, 2, 0, 1), 1.0 / d, TOL, TOL);
	pn_ss_destroy(&sys);
	pn_ss_destroy(&inv);
}

/* ---- spinning wheel (docs/MODEL.md §4) ------------------------------------------------- */

static const double wheel_mass = 5.9, wheel_Jr = 63e-3, wheel_Jz = 75e-3;
static const double wheel_speed = 2.0 * 3.14159265358979323846 * 30.0;   /* 30 Hz in rad/s */

/* Eq. (15), fully inverted, must be eq. (16). */
static void test_wheel_inverse_is_eq16(void **state)
{
	(void)state;
	pn_ss direct, inverse;
	double h = wheel_Jz * wheel_speed, n = h / wheel_Jr;
	assert_int_equal(pn_ss_create(&direct, 2, 6, 6), PN_OK);
	AT(direct.B, 2, 0, 4) = h;
	AT(direct.B, 2, 1, 3) = -h;
	AT(direct.C, 6, 3, 0) = 1.0;
	AT(direct.C, 6, 4, 1) = 1.0;
	double diag[6] = {wheel_mass, wheel_mass, wheel_mass, wheel_Jr, wheel_Jr, wheel_Jz};
	for (int i = 0; i < 6; i++)
		AT(direct.D, 6, i, i) = diag[i];
	assert_int_equal(pn_ss_invert_channels(&direct, channel1, channel1, 6, &inverse, NULL),
	                 PN_OK);

	pn_ss expected;
	assert_int_equal(pn_ss_create(&expected, 2, 6, 6), PN_OK);
	AT(expected.A, 2, 0, 1) = -n;
	AT(expected.A, 2, 1, 0) = n;
	AT(expected.B, 2, 0, 4) = n;
	AT(expected.B, 2, 1, 3) = -n;
	AT(expected.C, 6, 3, 0) = -1.0 / wheel_Jr;
	AT(expected.C, 6, 4, 1) = -1.0 / wheel_Jr;
	for (int i = 0; i < 6; i++)
		AT(expected.D, 6, i, i) = 1.0 / diag[i];
	assert_ss_close(&inverse, &expected, TOL);

	/* The nutation of the free wheel: ±j Jz Ω / Jr, undamped. */
	pn_mode modes[2];
	int count;
	assert_int_equal(pn_modes(&inverse, modes, &count), PN_OK);
	assert_int_equal(count, 1);
	assert_close(modes[0].im, n, TOL, 0.0);
	assert_close(modes[0].damping, 0.0, 0.0, TOL);
	pn_ss_destroy(&direct);
	pn_ss_destroy(&inverse);
	pn_ss_destroy(&expected);
}

/* ---- append ------------------------------------------------------------------------------ */

static void test_append_blocks(void **state)
{
	(void)state;
	pn_ss a, b, s;
	random_system(&a, 1, 2, 1, 1);
	random_system(&b, 2, 1, 3, 2);
	assert_int_equal(pn_ss_append(&s, &a, &b), PN_OK);
	assert_int_equal(s.nx, 3);
	assert_int_equal(s.nu, 3);
	assert_int_equal(s.ny, 4);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double e = i < 1 && j < 1 ? AT(a.A, 1, i, j)
			         : i >= 1 && j >= 1 ? AT(b.A, 2, i - 1, j - 1) : 0.0;
			assert_true(AT(s.A, 3, i, j) == e);
			e = i < 1 && j < 2 ? AT(a.B, 1, i, j) : i >= 1 && j >= 2 ? AT(b.B, 2, i - 1, j - 2) : 0.0;
			assert_true(AT(s.B, 3, i, j) == e);
		}
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 3; j++) {
			double e = i < 1 && j < 1 ? AT(a.C, 1, i, j)
			         : i >= 1 && j >= 1 ? AT(b.C, 3, i - 1, j - 1) : 0.0;
			assert_true(AT(s.C, 4, i, j) == e);
			e = i < 1 && j < 2 ? AT(a.D, 1, i, j) : i >= 1 && j >= 2 ? AT(b.D, 3, i - 1, j - 2) : 0.0;
			assert_true(AT(s.D, 4, i, j) == e);
		}
	pn_ss_destroy(&a);
	pn_ss_destroy(&b);
	pn_ss_destroy(&s);
}

static void test_create_copy_destroy(void **state)
{
	(void)state;
	pn_ss a, c, empty;
	random_system(&a, 2, 3, 1, 3);
	assert_int_equal(pn_ss_copy(&c, &a), PN_OK);
	assert_ptr_not_equal(c.A, a.A);
	assert_ss_close(&c, &a, 0.0);
	assert_int_equal(pn_ss_create(&empty, 0, 0, 0), PN_OK);
	assert_null(empty.A);
	pn_ss_destroy(&a);
	pn_ss_destroy(&c);
	pn_ss_destroy(&empty);
	pn_ss_destroy(&empty);   /* safe on a zeroed pn_ss */
	pn_ss_destroy(NULL);
}

/* ---- interconnection (docs/MODEL.md §5) -------------------------------------------------- */

/* Mass m (static: acc = F/m) wired to a spring-damper (states Δq, Δq'; input acc; output
 * force −kΔq − cΔq'). Stacked inputs [F; acc_in], outputs [acc; force]; wiring F = force +
 * w, acc_in = acc; output z = acc. By hand: A_cl = [0 1; −k/m −c/m], B_cl = [0; 1/m],
 * C_cl = [−k/m −c/m], D_cl = 1/m, eigenvalues −c/2m ± j sqrt(k/m − (c/2m)^2). */
static void test_interconnect_mass_spring(void **state)
{
	(void)state;
	const double m = 2.0, k = 800.0, c = 4.0;
	pn_ss mass, spring, stacked, closed;
	assert_int_equal(pn_ss_create(&mass, 0, 1, 1), PN_OK);
	mass.D[0] = 1.0 / m;
	assert_int_equal(pn_ss_create(&spring, 2, 1, 1), PN_OK);
	AT(spring.A, 2, 0, 1) = 1.0;
	spring.B[1] = 1.0;
	spring.C[0] = -k;
	spring.C[1] = -c;
	assert_int_equal(pn_ss_append(&stacked, &mass, &spring), PN_OK);

	double M[4] = {0.0, 1.0, 1.0, 0.0};   /* u0 = y1, u1 = y0 */
	double N[2] = {1.0, 0.0}, P[2] = {1.0, 0.0}, Q[1] = {0.0};
	double rcond;
	assert_int_equal(pn_ss_interconnect(&stacked, M, N, P, Q, 1, 1, &closed, &rcond), PN_OK);
	assert_true(rcond > 0.1);
	double A[4] = {0.0, -k / m, 1.0, -c / m}, B[2] = {0.0, 1.0 / m}, C[2] = {-k / m, -c / m};
	assert_int_equal(closed.nx, 2);
	assert_matrix_close(closed.A, A, 2, 2, TOL);
	assert_matrix_close(closed.B, B, 2, 1, TOL);
	assert_matrix_close(closed.C, C, 1, 2, TOL);
	assert_close(closed.D[0], 1.0 / m, TOL, TOL);

	pn_mode modes[2];
	int count;
	assert_int_equal(pn_modes(&closed, modes, &count), PN_OK);
	assert_int_equal(count, 1);
	double sigma = c / (2.0 * m);
	assert_close(modes[0].re, -sigma, TOL, TOL);
	assert_close(modes[0].im, sqrt(k / m - sigma * sigma), TOL, 0.0);
	assert_close(modes[0].freq_hz, sqrt(k / m) / (2.0 * 3.14159265358979323846), TOL, 0.0);
	assert_close(modes[0].damping, c / (2.0 * sqrt(k * m)), TOL, 0.0);
	pn_ss_destroy(&mass);
	pn_ss_destroy(&spring);
	pn_ss_destroy(&stacked);
	pn_ss_destroy(&closed);
}

/* D = [2 1; 1 1] and M = D^-1 = [1 -1; -1 2]: D M = I exactly, no loop solution. */
static void test_interconnect_ill_posed(void **state)
{
	(void)state;
	pn_ss sys, out;
	double M[4] = {1.0, -1.0, -1.0, 2.0}, rcond = -1.0;
	assert_int_equal(pn_ss_create(&sys, 1, 2, 2), PN_OK);
	double D[4] = {2.0, 1.0, 1.0, 1.0};
	memcpy(sys.D, D, sizeof D);
	assert_int_equal(pn_ss_interconnect(&sys, M, NULL, NULL, NULL, 0, 0, &out, &rcond),
	                 PN_EILLPOSED);
	assert_true(rcond == 0.0);
	assert_null(out.A);
	pn_ss_destroy(&sys);
}

/* D M = 1 − 1e-14: I − D M = 1e-14 is perfectly conditioned by itself, but the loop gain is
 * one to 14 digits; the reported measure is rcond · |I − DM| / max(1, |DM|) = 1e-14. */
static void test_interconnect_nearly_ill_posed(void **state)
{
	(void)state;
	pn_ss sys, out;
	double M[1] = {1.0 - 1e-14}, rcond = -1.0;
	assert_int_equal(pn_ss_create(&sys, 0, 1, 1), PN_OK);
	sys.D[0] = 1.0;
	assert_int_equal(pn_ss_interconnect(&sys, M, NULL, NULL, NULL, 0, 0, &out, &rcond),
	                 PN_EILLPOSED);
	assert_close(rcond, 1e-14, 1e-2, 0.0);
	pn_ss_destroy(&sys);
}

/* ---- argument checking and status text ------------------------------------------------- */

static void test_bad_arguments(void **state)
{
	(void)state;
	pn_ss sys, out;
	double rcond, M[4] = {0};
	int idx[2] = {0, 0}, ok_idx[2] = {0, 1}, far[1] = {5};
	pn_mode modes[2];
	int count;
	assert_int_equal(pn_ss_create(NULL, 1, 1, 1), PN_EARG);
	assert_int_equal(pn_ss_create(&sys, -1, 1, 1), PN_EARG);
	random_system(&sys, 2, 2, 2, 9);
	assert_int_equal(pn_ss_invert_channels(NULL, ok_idx, ok_idx, 2, &out, &rcond), PN_EARG);
	assert_int_equal(pn_ss_invert_channels(&sys, ok_idx, ok_idx, 2, NULL, &rcond), PN_EARG);
	assert_int_equal(pn_ss_invert_channels(&sys, idx, ok_idx, 2, &out, &rcond), PN_EARG);
	assert_int_equal(pn_ss_invert_channels(&sys, far, ok_idx, 1, &out, &rcond), PN_EARG);
	assert_int_equal(pn_ss_invert_channels(&sys, ok_idx, ok_idx, 3, &out, &rcond), PN_EARG);
	assert_int_equal(pn_ss_invert_channels(&sys, NULL, NULL, 1, &out, &rcond), PN_EARG);
	assert_int_equal(pn_ss_invert_channels(&sys, ok_idx, ok_idx, -1, &out, &rcond), PN_EARG);
	assert_int_equal(pn_ss_interconnect(&sys, NULL, NULL, NULL, NULL, 0, 0, &out, &rcond),
	                 PN_EARG);
	assert_int_equal(pn_ss_interconnect(&sys, M, NULL, NULL, NULL, 1, 0, &out, &rcond),
	                 PN_EARG);
	assert_int_equal(pn_ss_interconnect(&sys, M, NULL, NULL, NULL, -1, 0, &out, &rcond),
	                 PN_EARG);
	assert_int_equal(pn_ss_append(&out, &sys, NULL), PN_EARG);
	assert_int_equal(pn_ss_copy(NULL, &sys), PN_EARG);
	assert_int_equal(pn_modes(&sys, modes, NULL), PN_EARG);
	assert_int_equal(pn_modes(&sys, NULL, &count), PN_EARG);
	double *saved = sys.A;
	sys.A = NULL;
	assert_int_equal(pn_ss_copy(&out, &sys), PN_EARG);
	sys.A = saved;
	pn_ss_destroy(&sys);
}

/* k = 0 inverts nothing: a copy, rcond 1. */
static void test_invert_empty_channel(void **state)
{
	(void)state;
	pn_ss sys, out;
	double rcond = 0.0;
	random_system(&sys, 2, 1, 1, 11);
	assert_int_equal(pn_ss_invert_channels(&sys, NULL, NULL, 0, &out, &rcond), PN_OK);
	assert_true(rcond == 1.0);
	assert_ss_close(&out, &sys, 0.0);
	pn_ss_destroy(&sys);
	pn_ss_destroy(&out);
}

static void test_strerror(void **state)
{
	(void)state;
	int codes[] = {PN_OK, PN_EARG, PN_ENOMEM, PN_ESINGULAR, PN_EILLPOSED, PN_ELAPACK, PN_EPOLE};
	int n = (int)(sizeof codes / sizeof codes[0]);
	for (int i = 0; i < n; i++) {
		assert_non_null(pn_strerror(codes[i]));
		for (int j = 0; j < i; j++)
			assert_string_not_equal(pn_strerror(codes[i]), pn_strerror(codes[j]));
		assert_string_not_equal(pn_strerror(codes[i]), pn_strerror(999));
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rigid_body_free_free_is_eq8),
		cmocka_unit_test(test_rigid_body_global_inverse_is_eq7),
		cmocka_unit_test(test_rigid_body_channel1_is_singular),
		cmocka_unit_test(test_nearly_singular_channel),
		cmocka_unit_test(test_invert_twice_is_identity),
		cmocka_unit_test(test_invert_scalar_channel_positions),
		cmocka_unit_test(test_invert_empty_channel),
		cmocka_unit_test(test_wheel_inverse_is_eq16),
		cmocka_unit_test(test_append_blocks),
		cmocka_unit_test(test_create_copy_destroy),
		cmocka_unit_test(test_interconnect_mass_spring),
		cmocka_unit_test(test_interconnect_ill_posed),
		cmocka_unit_test(test_interconnect_nearly_ill_posed),
		cmocka_unit_test(test_bad_arguments),
		cmocka_unit_test(test_strerror),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
