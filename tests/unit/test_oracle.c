/* test_oracle.c — the hand-written second-order oracle (oracle.h), in two groups:
 *
 *   A. self-checks against docs/MODEL.md's published numbers and exact identities (always built);
 *   B. the compiler's assembled models against the oracle: eigenvalues and frequency
 *      responses (built with -DORACLE_WITH_COMPILER, linked with libpncompiler/libportnet).
 *
 * Standalone build of group A (from the repository root):
 *   gcc -std=c11 -D_POSIX_C_SOURCE=200809L -Iruntime -Icompiler -Itests/unit \
 *       tests/unit/test_oracle.c tests/unit/oracle.c -lcmocka -llapacke -llapack -lblas -lm */
#include <complex.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "assert_close.h"
#include "oracle.h"

#ifdef ORACLE_WITH_COMPILER
#include "compile.h"
#endif

static const double pi = 3.14159265358979323846;

static double hz_to_rad(double f_hz) { return 2.0 * pi * f_hz; }

/* ---- Spectra ---------------------------------------------------------------------------- */

typedef struct {
	int n;
	double re[ORACLE_MAX_STATES], im[ORACLE_MAX_STATES];
} Spectrum;

static void oracle_spectrum(OracleConfig config, double wheel_speed, Spectrum *s)
{
	assert_int_equal(oracle_eigenvalues(config, wheel_speed, s->re, s->im, ORACLE_MAX_STATES,
	                                    &s->n), 0);
}

static double natural_hz(double re, double im) { return hypot(re, im) / (2.0 * pi); }

/* Index of the eigenvalue (Im >= 0) whose natural frequency is nearest to f_hz. */
static int nearest_mode(const Spectrum *s, double f_hz)
{
	int best = -1;
	for (int i = 0; i < s->n; i++)
		if (s->im[i] >= 0.0 && (best < 0 || fabs(natural_hz(s->re[i], s->im[i]) - f_hz) <
		                                        fabs(natural_hz(s->re[best], s->im[best]) - f_hz)))
			best = i;
	assert_true(best >= 0);
	return best;
}

/* Smallest positive imaginary part: the gyroscopic (nutation) pair of a free-floating model. */
static double slowest_oscillation(const Spectrum *s)
{
	double slowest = INFINITY;
	for (int i = 0; i < s->n; i++)
		if (s->im[i] > 0.0 && s->im[i] < slowest)
			slowest = s->im[i];
	return slowest;
}

/* |lambda|^2 of the mode nearest to f_hz. */
static double mode_modulus2(const Spectrum *s, double f_hz)
{
	int i = nearest_mode(s, f_hz);
	return s->re[i] * s->re[i] + s->im[i] * s->im[i];
}

/* ---- Frequency responses of a state-space model ---------------------------------------- */

/* re + j im (CMPLX is C11 but glibc hides it from clang). */
static double complex make_complex(double re, double im) { return re + im * I; }

typedef struct {              /* a borrowed state-space model, column-major, ld = rows */
	int nx, nu, ny;
	const double *A, *B, *C, *D;
} StateSpaceView;

/* G(jw) = C (jw I - A)^-1 B + D restricted to inputs in[0..5] and outputs out[0..5]
 * (ORACLE_NY x ORACLE_NU, column-major), by complex LU (zgesv). */
static void state_space_response(const StateSpaceView *sys, const int *in, const int *out, double w,
                                 double *G_re, double *G_im)
{
	int nx = sys->nx;
	double complex *Z = calloc((size_t)nx * nx + 1, sizeof *Z);
	double complex *X = calloc((size_t)nx * ORACLE_NU + 1, sizeof *X);
	lapack_int *pivots = calloc((size_t)nx + 1, sizeof *pivots);
	assert_non_null(Z);
	assert_non_null(X);
	assert_non_null(pivots);
	for (int i = 0; i < nx * nx; i++)
		Z[i] = -sys->A[i];
	for (int i = 0; i < nx; i++)
		Z[i + nx * i] += make_complex(0.0, w);
	for (int u = 0; u < ORACLE_NU; u++)
		for (int i = 0; i < nx; i++)
			X[i + nx * u] = sys->B[i + nx * in[u]];
	int info = nx > 0 ? LAPACKE_zgesv(LAPACK_COL_MAJOR, nx, ORACLE_NU, Z, nx, pivots, X, nx) : 0;
	for (int u = 0; u < ORACLE_NU && info == 0; u++)
		for (int y = 0; y < ORACLE_NY; y++) {
			double complex g = sys->D[out[y] + sys->ny * in[u]];
			for (int j = 0; j < nx; j++)
				g += sys->C[out[y] + sys->ny * j] * X[j + nx * u];
			G_re[y + ORACLE_NY * u] = creal(g);
			G_im[y + ORACLE_NY * u] = cimag(g);
		}
	free(Z);
	free(X);
	free(pivots);
	assert_int_equal(info, 0);
}

/* Entry-wise |G - G_ref| <= rtol |G_ref| + floor * max|G_ref| (the floor covers entries that
 * are structurally zero, whose computed value is round-off). */
static void assert_responses_close(const double *G_re, const double *G_im, const double *ref_re,
                                   const double *ref_im, double rtol, double floor, double w)
{
	double largest = 0.0;
	for (int i = 0; i < ORACLE_NY * ORACLE_NU; i++)
		largest = fmax(largest, hypot(ref_re[i], ref_im[i]));
	for (int i = 0; i < ORACLE_NY * ORACLE_NU; i++) {
		double ref = hypot(ref_re[i], ref_im[i]);
		double err = hypot(G_re[i] - ref_re[i], G_im[i] - ref_im[i]);
		if (!(err <= rtol * ref + floor * largest))
			print_error("at %.6f Hz, output %d, input %d: G = %.17g%+.17gj, oracle %.17g%+.17gj\n",
			            w / (2.0 * pi), i % ORACLE_NY, i / ORACLE_NY, G_re[i], G_im[i], ref_re[i],
			            ref_im[i]);
		assert_close(err, 0.0, 0.0, rtol * ref + floor * largest);
	}
}

enum { MAX_FREQUENCIES = 12 + ORACLE_MAX_STATES };

/* 12 log-spaced points from 0.1 Hz to 1 kHz, plus 3 mHz above the damped frequency of
 * every lightly damped (zeta < 0.01) mode in that band: rad/s. */
static int analysis_frequencies(OracleConfig config, double wheel_speed, double *w)
{
	Spectrum s;
	int count = 0;
	oracle_spectrum(config, wheel_speed, &s);
	for (int k = 0; k < 12; k++)
		w[count++] = hz_to_rad(0.1 * pow(1e4, k / 11.0));
	for (int i = 0; i < s.n; i++) {
		double modulus = hypot(s.re[i], s.im[i]);
		double damped_hz = s.im[i] / (2.0 * pi);
		if (s.im[i] > 0.0 && -s.re[i] < 0.01 * modulus && damped_hz > 0.1 && damped_hz < 1000.0)
			w[count++] = hz_to_rad(damped_hz + 0.003);
	}
	return count;
}

/* =========================================================================================
 * Group A — the oracle against docs/MODEL.md
 * ========================================================================================= */

static const OracleConfig all_configs[] = {ORACLE_RWA_CLAMPED, ORACLE_RWA_ISOLATOR_CLAMPED,
                                           ORACLE_SC_RWA, ORACLE_SC_RWA_ISOLATOR,
                                           ORACLE_RIGID_HUB_RWA};
enum { N_CONFIGS = sizeof all_configs / sizeof all_configs[0] };

/* Table 1 (docs/MODEL.md §11), repeated here for the hand computations. */
static const double wheel_mass = 5.9, wheel_jr = 63e-3, wheel_jz = 75e-3;
static const double bearing_k = 7.861e6, bearing_ktheta = 3.7e4;
static const double isolator_k = 1.013e5, isolator_kthetaz = 4.052e3;
static const double plate_mass = 2.02, plate_jx = 31.6e-3, plate_jz = 128.9e-3;
static const double wheel_height = 0.0694;      /* Ow above Op */

/* M symmetric positive definite, C and K symmetric, G skew and proportional to Omega. */
static void test_matrix_structure(void **state)
{
	(void)state;
	OracleModel model, at_rest;
	for (int c = 0; c < N_CONFIGS; c++) {
		assert_int_equal(oracle_model(all_configs[c], hz_to_rad(30.0), &model), 0);
		assert_int_equal(oracle_model(all_configs[c], 0.0, &at_rest), 0);
		int n = model.n;
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++) {
				int ij = i + n * j, ji = j + n * i;
				assert_close(model.M[ij], model.M[ji], 1e-14, 1e-14);
				assert_close(model.K[ij], model.K[ji], 0.0, 0.0);
				assert_close(model.C[ij], model.C[ji], 0.0, 0.0);
				assert_close(model.G[ij], -model.G[ji], 1e-14, 1e-14);
				assert_close(at_rest.G[ij], 0.0, 0.0, 0.0);
			}
		double chol[ORACLE_MAX_DOF * ORACLE_MAX_DOF];
		memcpy(chol, model.M, sizeof chol);
		assert_int_equal(LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', n, chol, n), 0);
	}
}

/* Config 1, Omega = 0 (docs/MODEL.md §11): double whirl modes near 100.25 Hz and 223.5 Hz (within
 * 0.01 Hz; the paper's "221 Hz" is a figure reading), and exact identities of the damped
 * 2-DOF rocking system (x, theta_y): |l1 l2|^2 = det K / det M = k ktheta / (m Jr) whatever
 * the bearing height; the axial mode |l|^2 = k / m. */
static void test_clamped_modes_at_rest(void **state)
{
	(void)state;
	Spectrum s;
	oracle_spectrum(ORACLE_RWA_CLAMPED, 0.0, &s);
	int low = nearest_mode(&s, 100.25), high = nearest_mode(&s, 223.5);
	assert_close(natural_hz(s.re[low], s.im[low]), 100.25, 0.0, 0.01);
	assert_close(natural_hz(s.re[high], s.im[high]), 223.5, 0.0, 0.01);
	int low_count = 0, high_count = 0;
	for (int i = 0; i < s.n; i++) {
		low_count += s.im[i] > 0 && fabs(s.im[i] - s.im[low]) <= 1e-9 * s.im[low];
		high_count += s.im[i] > 0 && fabs(s.im[i] - s.im[high]) <= 1e-9 * s.im[high];
	}
	assert_int_equal(low_count, 2);
	assert_int_equal(high_count, 2);
	assert_close(mode_modulus2(&s, 100.25) * mode_modulus2(&s, 223.5),
	             bearing_k * bearing_ktheta / (wheel_mass * wheel_jr), 1e-12, 0.0);
	assert_close(mode_modulus2(&s, 183.7), bearing_k / wheel_mass, 1e-12, 0.0);
}

/* Config 1 at Omega = 30 Hz: the gyroscopic terms split the whirl pairs but do not change
 * the constant term det K of det(M s^2 + (C + G) s + K): the product of the four radial
 * |lambda|^2 is still (k ktheta / (m Jr))^2. */
static void test_clamped_modes_spinning(void **state)
{
	(void)state;
	Spectrum s;
	oracle_spectrum(ORACLE_RWA_CLAMPED, hz_to_rad(30.0), &s);
	double product = 1.0;
	const double radial_hz[4] = {89.9, 111.0, 217.2, 231.9};
	for (int k = 0; k < 4; k++)
		product *= mode_modulus2(&s, radial_hz[k]);
	double rocking = bearing_k * bearing_ktheta / (wheel_mass * wheel_jr);
	assert_close(product, rocking * rocking, 1e-12, 0.0);
}

/* Config 2: torsion about z is one DOF (the wheel spins freely): |l|^2 = kthetaz / Jz,plate.
 * Axial: plate on the isolator, wheel on the bearing, 2 DOF: product = k_iso k / (m_p m_w). */
static void test_isolator_identities(void **state)
{
	(void)state;
	Spectrum s;
	oracle_spectrum(ORACLE_RWA_ISOLATOR_CLAMPED, hz_to_rad(30.0), &s);
	assert_close(mode_modulus2(&s, 28.2), isolator_kthetaz / plate_jz, 1e-12, 0.0);
	assert_close(mode_modulus2(&s, 17.96) * mode_modulus2(&s, 364.6),
	             isolator_k * bearing_k / (plate_mass * wheel_mass), 1e-12, 0.0);
}

/* Config 3 at Omega = 30 Hz (docs/MODEL.md §11): bearing modes within 0.1 Hz of the paper's
 * 89.9, 111, 217.2, 231.9 Hz; axial mode within 0.5 Hz of 184 Hz; docs/MODEL.md §8: the
 * gyroscopic pair at 7.7e-5 Hz (two digits). */
static void test_spacecraft_bearing_modes(void **state)
{
	(void)state;
	Spectrum s;
	const double paper_hz[4] = {89.9, 111.0, 217.2, 231.9};
	oracle_spectrum(ORACLE_SC_RWA, hz_to_rad(30.0), &s);
	for (int k = 0; k < 4; k++) {
		int i = nearest_mode(&s, paper_hz[k]);
		assert_close(natural_hz(s.re[i], s.im[i]), paper_hz[k], 0.0, 0.1);
	}
	int axial = nearest_mode(&s, 184.0);
	assert_close(natural_hz(s.re[axial], s.im[axial]), 184.0, 0.0, 0.5);
	assert_close(slowest_oscillation(&s) / (2.0 * pi), 7.7e-5, 0.0, 0.05e-5);
}

/* Rigid totals of config 5 at the system CoM, by hand: hub and plate at z = 0, wheel at
 * z = 6.94 cm, so the parallel-axis term is the reduced mass times the offset squared.
 * rotor_free = the inertia without the rotor's own Jr (what the bearing tilt acts against). */
static void test_hub_totals(double jtot[2], double rotor_free[2])
{
	double body = ORACLE_TEST_HUB_MASS + plate_mass;
	double reduced = body * wheel_mass / (body + wheel_mass);
	double offset = reduced * wheel_height * wheel_height;
	jtot[0] = ORACLE_TEST_HUB_JX + plate_jx + wheel_jr + offset;
	jtot[1] = ORACLE_TEST_HUB_JY + plate_jx + wheel_jr + offset;
	rotor_free[0] = jtot[0] - wheel_jr;
	rotor_free[1] = jtot[1] - wheel_jr;
}

/* Nutation with a compliant bearing tilt (ktheta): the rotor carries h = Jz Omega and the
 * bearing passes its gyroscopic torque quasi-statically, Dtheta = J_A theta''/ktheta. The
 * 2-DOF determinant gives the fixed point
 *   w^2 = h^2 (1 - e w^2 J_Ax)(1 - e w^2 J_Ay) / ((J_x - e Jr J_Ax w^2)(J_y - e Jr J_Ay w^2)),
 * e = 1/ktheta; e = 0 is the rigid formula h / sqrt(Jx Jy). */
static double nutation_with_compliance(double h, const double jtot[2], const double ja[2])
{
	double e = 1.0 / bearing_ktheta, w2 = h * h / (jtot[0] * jtot[1]);
	for (int k = 0; k < 60; k++)
		w2 = h * h * (1 - e * w2 * ja[0]) * (1 - e * w2 * ja[1]) /
		     ((jtot[0] - e * wheel_jr * ja[0] * w2) * (jtot[1] - e * wheel_jr * ja[1] * w2));
	return sqrt(w2);
}

/* Config 5 (docs/MODEL.md §8): the gyroscopic pair at Jz Omega / sqrt(Jx,tot Jy,tot).
 * That formula is the rigid-bearing limit: the bearing tilt lowers the pair by a relative
 * ~ (h^2 / ktheta)(1/Jx + 1/Jy)/2, 1.3e-7 at Omega = 0.5 Hz (checked at 1e-6) but 4.8e-4 at
 * 30 Hz (checked at 1e-3, and the compliant formula above at 1e-5). No pair at Omega = 0. */
static void test_gyroscopic_pair(void **state)
{
	(void)state;
	Spectrum s;
	double jtot[2], ja[2];
	test_hub_totals(jtot, ja);
	double slow_hz = 0.5, fast_hz = 30.0;
	double h = wheel_jz * hz_to_rad(slow_hz);
	oracle_spectrum(ORACLE_RIGID_HUB_RWA, hz_to_rad(slow_hz), &s);
	assert_close(slowest_oscillation(&s), h / sqrt(jtot[0] * jtot[1]), 1e-6, 0.0);
	h = wheel_jz * hz_to_rad(fast_hz);
	oracle_spectrum(ORACLE_RIGID_HUB_RWA, hz_to_rad(fast_hz), &s);
	assert_close(slowest_oscillation(&s), h / sqrt(jtot[0] * jtot[1]), 1e-3, 0.0);
	assert_close(slowest_oscillation(&s), nutation_with_compliance(h, jtot, ja), 1e-5, 0.0);
	oracle_spectrum(ORACLE_RIGID_HUB_RWA, 0.0, &s);
	assert_true(slowest_oscillation(&s) > hz_to_rad(50.0));
}

/* Rigid mass at point O of a body (mass m, principal J at its CoM c_abs), written directly:
 * [m I, -m [c]x; m [c]x, J + m (|c|^2 I - c c')], c = CoM - O. */
static void add_rigid_at(double mass, const double J[3], const double com[3], const double O[3],
                         double D[36])
{
	double c[3] = {com[0] - O[0], com[1] - O[1], com[2] - O[2]};
	double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
	double cross[9] = {0, c[2], -c[1], -c[2], 0, c[0], c[1], -c[0], 0}; /* [c]x, col-major */
	for (int i = 0; i < 3; i++) {
		D[i + 6 * i] += mass;
		for (int j = 0; j < 3; j++) {
			D[i + 6 * (j + 3)] -= mass * cross[i + 3 * j];
			D[(i + 3) + 6 * j] += mass * cross[i + 3 * j];
			D[(i + 3) + 6 * (j + 3)] += mass * ((i == j) * cc - c[i] * c[j]) + (i == j) * J[i];
		}
	}
}

/* docs/MODEL.md §12 data, repeated for the hand computation: rigid mass of the whole spacecraft
 * with the RWA (plate at O_SC, wheel 6.94 cm above) at O_SC. */
static void spacecraft_rigid_total(const double O[3], double D[36])
{
	static const struct { double mass, J[3], com[3]; } bodies[] = {
		{5160.0, {25541.0, 26514.0, 11997.0}, {0, 0, 0}},
		{31.0, {484.5, 13.5, 498.0}, {0, 8.637569284773267, 0}},
		{31.0, {484.5, 13.5, 498.0}, {0, -8.637569284773267, 0}},
		{18.3, {16.41, 72.71, 73.04}, {3.4524878176682305, 0, 3.412443031298906}},
	};
	memset(D, 0, 36 * sizeof *D);
	for (size_t b = 0; b < sizeof bodies / sizeof bodies[0]; b++)
		add_rigid_at(bodies[b].mass, bodies[b].J, bodies[b].com, O, D);
	add_rigid_at(plate_mass, (double[3]){plate_jx, plate_jx, plate_jz}, O, O, D);
	add_rigid_at(wheel_mass, (double[3]){wheel_jr, wheel_jr, wheel_jz},
	             (double[3]){O[0], O[1], O[2] + wheel_height}, O, D);
}

/* Config 3 well below the first flexible mode (0.60 Hz): for each disturbance input, the
 * response is that of the rigid totals, D_tot,O acc = wrench reduced at O_SC. Omega = 0 at
 * 1 mHz (flexible residue ~ (f/0.6)^2 x 12 % = 3e-7: checked at 1e-5 of the wrench), and at
 * Omega = 30 Hz at 10 mHz, where the nutation (7.7e-5 Hz) adds ~ (7.7e-3)^2: checked at 1e-3. */
static void check_static_limit(double wheel_speed, double f_hz, double rtol)
{
	static const double O[3] = {0.012056662226080303, 0.0, 0.011916819165461896};
	double D[36], G_re[ORACLE_NY * ORACLE_NU], G_im[ORACLE_NY * ORACLE_NU];
	spacecraft_rigid_total(O, D);
	assert_close(D[0], 5240.3 + 2.02 + 5.9, 1e-12, 0.0);
	assert_int_equal(oracle_freqresp(ORACLE_SC_RWA, wheel_speed, hz_to_rad(f_hz), G_re, G_im), 0);
	for (int u = 1; u < ORACLE_NU; u++) {
		double wrench[6] = {0};
		wrench[u - 1] = 1.0;
		wrench[3] += -wheel_height * wrench[1];   /* (Ow - O) x F, Ow - O = h z */
		wrench[4] += wheel_height * wrench[0];
		for (int i = 0; i < 6; i++) {
			double load = 0.0;
			for (int j = 0; j < 6; j++)
				load += D[i + 6 * j] * G_re[j + ORACLE_NY * u];
			assert_close(load, wrench[i], 0.0, rtol);
		}
	}
}

static void test_spacecraft_static_limit(void **state)
{
	(void)state;
	check_static_limit(0.0, 1e-3, 1e-5);
	check_static_limit(hz_to_rad(30.0), 1e-2, 1e-3);
}

/* Configs 1 and 2 at Omega = 0, 1 mHz (first mode >= 13.7 Hz, residue < 1e-8): the clamp
 * takes the disturbance wrench moved from Ow to the clamp point, and -Tm about z. And with
 * no isolator the motor reaction reaches the clamp unfiltered at every frequency:
 * Tm -> Tz = -1 exactly (the bearing carries no spin torque). */
static void test_clamped_static_limit(void **state)
{
	(void)state;
	double G_re[ORACLE_NY * ORACLE_NU], G_im[ORACLE_NY * ORACLE_NU];
	const OracleConfig clamped[2] = {ORACLE_RWA_CLAMPED, ORACLE_RWA_ISOLATOR_CLAMPED};
	const double lever[2] = {wheel_height, wheel_height + 0.0918};   /* Ow above the clamp */
	for (int c = 0; c < 2; c++) {
		assert_int_equal(oracle_freqresp(clamped[c], 0.0, hz_to_rad(1e-3), G_re, G_im), 0);
		for (int u = 0; u < ORACLE_NU; u++) {
			double wrench[6] = {0};
			if (u == 0)
				wrench[5] = -1.0;
			else
				wrench[u - 1] = 1.0;
			wrench[3] += -lever[c] * wrench[1];
			wrench[4] += lever[c] * wrench[0];
			for (int i = 0; i < 6; i++)
				assert_close(G_re[i + ORACLE_NY * u], wrench[i], 0.0, 1e-7);
		}
	}
	for (int k = 0; k < 5; k++) {
		assert_int_equal(oracle_freqresp(ORACLE_RWA_CLAMPED, hz_to_rad(30.0),
		                                 hz_to_rad(0.3 * pow(10.0, k)), G_re, G_im), 0);
		for (int i = 0; i < 6; i++) {
			assert_close(G_re[i], i == 5 ? -1.0 : 0.0, 0.0, 1e-12);
			assert_close(G_im[i], 0.0, 0.0, 1e-12);
		}
	}
}

/* The first-order form (the one the eigenvalues come from), evaluated as C (jwI - A)^-1 B + D
 * by the same routine group B applies to the compiler, equals the second-order solve. */
static void test_state_space_matches_second_order(void **state)
{
	(void)state;
	OracleStateSpace ss;
	static const int identity[6] = {0, 1, 2, 3, 4, 5};
	double w[MAX_FREQUENCIES];
	double G_re[ORACLE_NY * ORACLE_NU], G_im[ORACLE_NY * ORACLE_NU];
	double ref_re[ORACLE_NY * ORACLE_NU], ref_im[ORACLE_NY * ORACLE_NU];
	for (int c = 0; c < N_CONFIGS; c++)
		for (int spin = 0; spin < 2; spin++) {
			double wheel_speed = hz_to_rad(30.0 * spin);
			assert_int_equal(oracle_state_space(all_configs[c], wheel_speed, &ss), 0);
			StateSpaceView view = {ss.nx, ORACLE_NU, ORACLE_NY, ss.A, ss.B, ss.C, ss.D};
			int nw = analysis_frequencies(all_configs[c], wheel_speed, w);
			for (int k = 0; k < nw; k++) {
				state_space_response(&view, identity, identity, w[k], G_re, G_im);
				assert_int_equal(oracle_freqresp(all_configs[c], wheel_speed, w[k], ref_re,
				                                 ref_im), 0);
				assert_responses_close(G_re, G_im, ref_re, ref_im, 1e-10, 1e-13, w[k]);
			}
		}
}

/* =========================================================================================
 * Group B — the compiler against the oracle
 * ========================================================================================= */
#ifdef ORACLE_WITH_COMPILER

typedef struct {
	const char *netlist;
	OracleConfig config;
	const char *output;      /* output group: "F" (clamped) or "acc" (spacecraft) */
	double wheel_speed_hz;
} CompilerCase;

static const CompilerCase compiler_cases[] = {
	{"netlists/rwa.pn", ORACLE_RWA_CLAMPED, "F", 0.0},
	{"netlists/rwa.pn", ORACLE_RWA_CLAMPED, "F", 30.0},
	{"netlists/rwa_isolator.pn", ORACLE_RWA_ISOLATOR_CLAMPED, "F", 0.0},
	{"netlists/rwa_isolator.pn", ORACLE_RWA_ISOLATOR_CLAMPED, "F", 30.0},
	{"netlists/rwa_on_spacecraft.pn", ORACLE_SC_RWA, "acc", 0.0},
	{"netlists/rwa_on_spacecraft.pn", ORACLE_SC_RWA, "acc", 30.0},
	{"netlists/rwa_isolator_on_spacecraft.pn", ORACLE_SC_RWA_ISOLATOR, "acc", 0.0},
	{"netlists/rwa_isolator_on_spacecraft.pn", ORACLE_SC_RWA_ISOLATOR, "acc", 30.0},
};
enum { N_COMPILER_CASES = sizeof compiler_cases / sizeof compiler_cases[0] };

typedef struct {
	Arena arena;
	Diag diag;
	Model model;
} Compiled;

static void release(Compiled *c)
{
	model_free(&c->model);
	diag_free(&c->diag);
	arena_free(&c->arena);
}

static void compile_case(const CompilerCase *cc, Compiled *out)
{
	char speed[64];
	snprintf(speed, sizeof speed, "%.17g Hz", cc->wheel_speed_hz);
	const ParamOverride omega = {"Omega", speed};
	memset(out, 0, sizeof *out);
	arena_init(&out->arena);
	diag_init(&out->diag, stderr);
	if (compile_file(&out->arena, &out->diag, cc->netlist, &omega, 1, &out->model) != 0) {
		release(out);
		fail_msg("%s (Omega = %s) did not compile", cc->netlist, speed);
	}
}

static const SignalGroup *find_group(const SignalGroup *groups, int n, const char *name)
{
	for (int i = 0; i < n; i++)
		if (strcmp(groups[i].name, name) == 0)
			return &groups[i];
	print_error("no signal group '%s'\n", name);
	fail();
	return NULL;
}

/* Model indices of the oracle's inputs [Tm, d1..d5] and outputs (F or acc). */
static void signal_indices(const Model *model, const char *output, int in[6], int out[6])
{
	const SignalGroup *tm = find_group(model->inputs, model->n_inputs, "Tm");
	const SignalGroup *d = find_group(model->inputs, model->n_inputs, "d");
	const SignalGroup *y = find_group(model->outputs, model->n_outputs, output);
	assert_int_equal(tm->count, 1);
	assert_int_equal(d->count, 5);
	assert_int_equal(y->count, 6);
	in[0] = tm->offset;
	for (int k = 0; k < 5; k++)
		in[1 + k] = d->offset + k;
	for (int k = 0; k < 6; k++)
		out[k] = y->offset + k;
}

#define ZERO_EIGENVALUE_RAD_S 1e-6   /* |lambda| at or below this counts as zero */

/* Every eigenvalue of a with |lambda| > 1e-6 has one of b within rtol |lambda| (b's own zeros
 * included in the search). Returns the number of such eigenvalues of a. */
static int match_spectrum(const double *a_re, const double *a_im, int na, const double *b_re,
                          const double *b_im, int nb, double rtol, const char *what)
{
	int nonzero = 0;
	for (int i = 0; i < na; i++) {
		double size = hypot(a_re[i], a_im[i]), best = INFINITY;
		if (size <= ZERO_EIGENVALUE_RAD_S)
			continue;
		nonzero++;
		for (int j = 0; j < nb; j++)
			best = fmin(best, hypot(a_re[i] - b_re[j], a_im[i] - b_im[j]));
		if (!(best <= rtol * size))
			print_error("%s: eigenvalue %.17g%+.17gj (%.9g Hz) unmatched\n", what, a_re[i],
			            a_im[i], size / (2.0 * pi));
		assert_close(best, 0.0, 0.0, rtol * size);
	}
	return nonzero;
}

/* Eigenvalues agree to 1e-9 relative. Zeros (|lambda| <= 1e-6 rad/s) are not compared: the
 * oracle keeps the velocities of cyclic coordinates (rigid-body velocities of a free hub, the
 * bearing spin rate), the compiler has no rigid-body states but carries the two gyroscopic
 * states per wheel, which are redundant (eigenvalues 0) when the wheel is clamped. The
 * number of non-zero eigenvalues must be equal; the zero counts are printed. */
static void test_compiler_eigenvalues(void **state)
{
	const CompilerCase *cc = *state;
	Compiled compiled;
	Spectrum oracle;
	compile_case(cc, &compiled);
	const pn_ss *sys = &compiled.model.sys;
	int nx = sys->nx;
	double *A = malloc(((size_t)nx * nx + 1) * sizeof *A);
	double *re = malloc(((size_t)nx + 1) * sizeof *re), *im = malloc(((size_t)nx + 1) * sizeof *im);
	double dummy[1];
	assert_non_null(A);
	assert_non_null(re);
	assert_non_null(im);
	memcpy(A, sys->A, (size_t)nx * nx * sizeof *A);
	int info = nx > 0 ? LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', nx, A, nx, re, im, dummy, 1,
	                                  dummy, 1) : 0;
	oracle_spectrum(cc->config, hz_to_rad(cc->wheel_speed_hz), &oracle);
	int ours = 0, theirs = 0;
	if (info == 0) {
		ours = match_spectrum(oracle.re, oracle.im, oracle.n, re, im, nx, 1e-9, "oracle");
		theirs = match_spectrum(re, im, nx, oracle.re, oracle.im, oracle.n, 1e-9, "compiler");
		print_message("%s at %g Hz: %d non-zero eigenvalues; zeros: oracle %d, compiler %d "
		              "(%d states removed)\n", cc->netlist, cc->wheel_speed_hz, ours,
		              oracle.n - ours, nx - theirs, compiled.model.n_removed_states);
	}
	free(A);
	free(re);
	free(im);
	release(&compiled);
	assert_int_equal(info, 0);
	assert_int_equal(ours, theirs);
}

/* d -> F/acc and Tm -> F/acc agree to 1e-9 relative, with a floor of 1e-8 of the largest
 * entry at that frequency, at 12 log-spaced points from 0.1 Hz to 1 kHz and 3 mHz above every
 * lightly damped mode. The floor is the forward error of either linear solve: eps times the
 * condition of (jw I - A), about |A| / |jw - lambda| = (2 pi 380 Hz)^2 / 0.07 ~ 1e8 within
 * 3 mHz of an 8 Hz mode with damping 1e-3 (the bearing modes make |A| large), so entries eight
 * orders below the largest (Tm -> lateral acceleration) carry percent-level rounding. */
static void test_compiler_freqresp(void **state)
{
	const CompilerCase *cc = *state;
	Compiled compiled;
	int in[6], out[6];
	double w[MAX_FREQUENCIES];
	double G_re[ORACLE_NY * ORACLE_NU], G_im[ORACLE_NY * ORACLE_NU];
	double ref_re[ORACLE_NY * ORACLE_NU], ref_im[ORACLE_NY * ORACLE_NU];
	double wheel_speed = hz_to_rad(cc->wheel_speed_hz);
	compile_case(cc, &compiled);
	const pn_ss *sys = &compiled.model.sys;
	StateSpaceView view = {sys->nx, sys->nu, sys->ny, sys->A, sys->B, sys->C, sys->D};
	signal_indices(&compiled.model, cc->output, in, out);
	int nw = analysis_frequencies(cc->config, wheel_speed, w);
	for (int k = 0; k < nw; k++) {
		state_space_response(&view, in, out, w[k], G_re, G_im);
		assert_int_equal(oracle_freqresp(cc->config, wheel_speed, w[k], ref_re, ref_im), 0);
		assert_responses_close(G_re, G_im, ref_re, ref_im, 1e-9, 1e-8, w[k]);
	}
	release(&compiled);
}

#endif /* ORACLE_WITH_COMPILER */

int main(void)
{
	const struct CMUnitTest oracle_tests[] = {
		cmocka_unit_test(test_matrix_structure),
		cmocka_unit_test(test_clamped_modes_at_rest),
		cmocka_unit_test(test_clamped_modes_spinning),
		cmocka_unit_test(test_isolator_identities),
		cmocka_unit_test(test_spacecraft_bearing_modes),
		cmocka_unit_test(test_gyroscopic_pair),
		cmocka_unit_test(test_spacecraft_static_limit),
		cmocka_unit_test(test_clamped_static_limit),
		cmocka_unit_test(test_state_space_matches_second_order),
	};
	int failed = cmocka_run_group_tests_name("oracle", oracle_tests, NULL, NULL);
#ifdef ORACLE_WITH_COMPILER
	struct CMUnitTest compiler_tests[2 * N_COMPILER_CASES];
	char names[2 * N_COMPILER_CASES][96];
	for (int i = 0; i < N_COMPILER_CASES; i++) {
		const CompilerCase *cc = &compiler_cases[i];
		for (int k = 0; k < 2; k++) {
			snprintf(names[2 * i + k], sizeof names[0], "%s %s Omega=%g Hz", cc->netlist,
			         k == 0 ? "eigenvalues" : "freqresp", cc->wheel_speed_hz);
			compiler_tests[2 * i + k] = (struct CMUnitTest){
				.name = names[2 * i + k],
				.test_func = k == 0 ? test_compiler_eigenvalues : test_compiler_freqresp,
				.initial_state = (void *)cc,
			};
		}
	}
	failed += _cmocka_run_group_tests("compiler vs oracle", compiler_tests,
	                                  2 * N_COMPILER_CASES, NULL, NULL);
#endif
	return failed;
}
