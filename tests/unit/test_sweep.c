/* test_sweep.c — the sweep engine (sweep.c, sigma_jacobi.c, sigma_max.c) and the Hessenberg path on a paper
 * netlist:
 *  - balanced Hessenberg against dense LU on netlists/rwa_on_spacecraft.pn (Omega = 30 Hz) at
 *    every lightly damped mode (the spacecraft's at ζ = 1e-3, the bearings' at 1.6e-3 ..
 *    3.6e-3): at the damped frequency Im λ and at the half-power points. Tolerance 1e-10 of
 *    max |G_ij| at the point, as issue 4 asks; measured worst 3.4e-11 (0.6 Hz array mode).
 *    It is justified by the condition estimates: the balanced Hessenberg problem has
 *    rcond >= 6e-7 at all these points (eps/rcond <= 3.4e-10 bounds its relative error), and
 *    the two paths agree far better than the dense path's own bound (its rcond, unbalanced,
 *    is ~1e-11). The undamped gyroscopic pair (7.7e-5 Hz) is a pole: PN_EPOLE.
 *  - pn_sweep: bitwise identical results for 1, 2, 3 and 8 threads; the first failing point
 *    reported whatever the thread count; the dense path through pn_sweep.
 *  - singular values of a diagonal system through pn_sweep (σ_i = 1/|jω + k_i|, rtol 1e-14),
 *    and pn_sigma_small / pn_sigma_max on G = U Σ Vᴴ built from known unitary factors, Σ
 *    graded to 1e-9 (1e-14 of σ̄: the rounding of the construction and of the methods, both
 *    backward stable to a few ulps of σ̄).
 *  - the peak of a mass-spring-damper, |G| = 1/|k − mω² + jcω|, at ωn sqrt(1 − 2ζ²) with the
 *    value 1/(2ζk sqrt(1 − ζ²)), from a 7-point grid that misses the resonance by far
 *    (the pole's Im λ joins the grid): frequency to 1e-9 relative, value to 1e-12; without
 *    damping, PN_EPOLE at ωn.
 *  - pn_mag_phase. */
#include "assert_close.h"
#include "compile.h"
#include "portnet.h"

#include <complex.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#define AT(M, ld, i, j) ((M)[(i) + (size_t)(ld) * (j)])

static const double two_pi = 6.283185307179586476925286766559;

static void compile_paper(pn_ss *sys, const char *omega)
{
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	ParamOverride ov = {"Omega", omega};
	Model m;
	assert_int_equal(compile_file(&arena, &diag, "netlists/rwa_on_spacecraft.pn", &ov, 1, &m), 0);
	assert_int_equal(pn_ss_copy(sys, &m.sys), PN_OK);
	model_free(&m);
	diag_free(&diag);
	arena_free(&arena);
}

static double response_error(int n, const double *Ga, const double *Gb)
{
	double scale = 0.0, err = 0.0;
	for (int i = 0; i < n; i++) {
		scale = fmax(scale, hypot(Gb[2 * i], Gb[2 * i + 1]));
		err = fmax(err, hypot(Ga[2 * i] - Gb[2 * i], Ga[2 * i + 1] - Gb[2 * i + 1]));
	}
	return err / scale;
}

static void test_hessenberg_matches_dense_on_paper_netlist(void **state)
{
	(void)state;
	pn_ss sys;
	compile_paper(&sys, "30 Hz");
	pn_mode modes[64];
	int count, n = sys.ny * sys.nu, checked = 0, poles = 0;
	assert_true(sys.nx <= 64);
	assert_int_equal(pn_modes(&sys, modes, &count), PN_OK);
	double *Gh = malloc(sizeof(double) * 2 * (size_t)n), *Gd = malloc(sizeof(double) * 2 * (size_t)n);
	/* path 0: the Hessenberg path, forced (its rcond estimate is the one asserted below);
	 * path 1: whatever pn_fr_create chose (the modal path here), against the same oracle */
	for (int path = 0; path < 2; path++) {
	pn_fr *fr;
	assert_int_equal(pn_fr_create(&fr, &sys), PN_OK);
	if (path == 0)
		pn_fr_set_path(fr, PN_FR_PATH_HESSENBERG);
	checked = poles = 0;
	for (int k = 0; k < count; k++) {
		const pn_mode *m = &modes[k];
		if (m->im <= 0.0)
			continue;
		if (fabs(m->damping) < 1e-9) {   /* the free gyroscopic pair: on the pole */
			double rc;
			assert_int_equal(pn_fr_eval(fr, m->im, Gh, &rc), PN_EPOLE);
			assert_true(rc < PN_FR_RCOND_TOL);
			poles++;
			continue;
		}
		double wn = hypot(m->re, m->im), z = m->damping;
		double ws[3] = {m->im, wn * (1.0 - z), wn * (1.0 + z)};
		for (int q = 0; q < 3; q++) {
			double rc;
			assert_int_equal(pn_fr_eval(fr, ws[q], Gh, &rc), PN_OK);
			assert_int_equal(pn_fr_dense(&sys, ws[q], Gd, NULL), PN_OK);
			assert_true(path ? rc > 0.0 : rc > 5e-7);
			/* Hessenberg: 1e-10 of max|G|. Modal: 1e-9, the agreement goal: its error
			 * is eps |V| |V^-1| (<= 1e4) times the resonant amplification (~1e3 here). */
			assert_close(response_error(n, Gh, Gd), 0.0, 0.0, path ? 1e-9 : 1e-10);
			checked++;
		}
	}
	assert_int_equal(poles, 1);
	assert_true(checked >= 3 * 14);   /* 9 spacecraft modes and 5 bearing modes at least */
	pn_fr_destroy(fr);
	}
	free(Gh);
	free(Gd);
	pn_ss_destroy(&sys);
}

/* G(jω) in long double by Gaussian elimination with partial pivoting on jωI − A as given:
 * 11 more bits than any double path, the reference for single entries below. */
static void long_double_response(const pn_ss *s, double omega, long double *G)
{
	typedef long double complex lc;
	int n = s->nx, nu = s->nu, ny = s->ny;
	lc *M = malloc(sizeof(lc) * (size_t)(n * n)), *X = malloc(sizeof(lc) * (size_t)(n * nu));
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			M[i + n * j] = (i == j ? omega * I : 0) - (long double)s->A[i + n * j];
	for (int i = 0; i < n * nu; i++)
		X[i] = s->B[i];
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			p = cabsl(M[i + n * k]) > cabsl(M[p + n * k]) ? i : p;
		for (int j = 0; j < n && p != k; j++) {
			lc t = M[k + n * j];
			M[k + n * j] = M[p + n * j];
			M[p + n * j] = t;
		}
		for (int j = 0; j < nu && p != k; j++) {
			lc t = X[k + n * j];
			X[k + n * j] = X[p + n * j];
			X[p + n * j] = t;
		}
		for (int i = k + 1; i < n; i++) {
			lc f = M[i + n * k] / M[k + n * k];
			for (int j = k; j < n; j++)
				M[i + n * j] -= f * M[k + n * j];
			for (int j = 0; j < nu; j++)
				X[i + n * j] -= f * X[k + n * j];
		}
	}
	for (int c = 0; c < nu; c++)
		for (int k = n - 1; k >= 0; k--) {
			lc t = X[k + n * c];
			for (int j = k + 1; j < n; j++)
				t -= M[k + n * j] * X[j + n * c];
			X[k + n * c] = t / M[k + n * k];
		}
	for (int c = 0; c < nu; c++)
		for (int r = 0; r < ny; r++) {
			lc t = s->D[r + ny * c];
			for (int i = 0; i < n; i++)
				t += (long double)s->C[r + ny * i] * X[i + n * c];
			G[2 * (r + ny * c)] = creall(t);
			G[2 * (r + ny * c) + 1] = cimagl(t);
		}
	free(M);
	free(X);
}

/* Single entries on the pointing loop with the isolator (Omega = 25 Hz: θ of the 5 wheel
 * disturbances, 36 states), 0.01 Hz .. 1 kHz: the direct path, through a response sweep,
 * keeps every entry above 1e-6 of the largest to 1e-8 of itself against the long-double
 * solve (measured 7e-10). The Hessenberg and modal paths, stable only in norm, were 7e-2 off
 * on the cross-axis entries at 1 kHz, which roll off by cancellation. */
static void test_single_entries_against_long_double(void **state)
{
	(void)state;
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	ParamOverride ov = {"Omega", "25 Hz"};
	Model m;
	assert_int_equal(compile_file(&arena, &diag, "netlists/pointing_isolator.pn", &ov, 1, &m), 0);
	enum { NF = 41 };
	double omega[NF];
	for (int k = 0; k < NF; k++)
		omega[k] = two_pi * pow(10.0, -2.0 + 5.0 * k / (NF - 1));
	int n = m.sys.ny * m.sys.nu;
	double *G = malloc(sizeof(double) * 2 * (size_t)(n * NF));
	long double *ref = malloc(sizeof(long double) * 2 * (size_t)n);
	pn_sweep_opts o = {PN_SWEEP_RESPONSE, 0, 2};
	assert_int_equal(pn_sweep(1, &m.sys, NF, omega, &o, G, NULL, NULL, NULL), PN_OK);
	int checked = 0;
	for (int k = 0; k < NF; k++) {
		long_double_response(&m.sys, omega[k], ref);
		long double top = 0.0L;
		for (int i = 0; i < n; i++)
			top = fmaxl(top, hypotl(ref[2 * i], ref[2 * i + 1]));
		for (int i = 0; i < n; i++) {
			long double mag = hypotl(ref[2 * i], ref[2 * i + 1]);
			const double *g = G + 2 * ((size_t)k * n + i);
			if (mag < 1e-6L * top)
				continue;
			assert_close((double)(hypotl(g[0] - ref[2 * i], g[1] - ref[2 * i + 1]) / mag), 0.0, 0.0, 1e-8);
			checked++;
		}
	}
	assert_true(checked > NF * 5);
	free(G);
	free(ref);
	model_free(&m);
	diag_free(&diag);
	arena_free(&arena);
}

/* Three speeds of the paper netlist, 300 log frequencies: every thread count gives the same
 * bits, for singular values and for the full response. */
static void test_threads_give_identical_results(void **state)
{
	(void)state;
	pn_ss models[3];
	compile_paper(&models[0], "10 Hz");
	compile_paper(&models[1], "30 Hz");
	compile_paper(&models[2], "50 Hz");
	enum { NF = 300 };
	double omega[NF];
	for (int k = 0; k < NF; k++)
		omega[k] = two_pi * pow(10.0, 3.0 * k / (NF - 1));
	int whats[2] = {PN_SWEEP_SIGMA, PN_SWEEP_RESPONSE}, threads[4] = {1, 2, 3, 8};
	for (int w = 0; w < 2; w++) {
		int width = pn_sweep_width(whats[w], models[0].ny, models[0].nu);
		size_t size = sizeof(double) * 3 * NF * (size_t)width;
		double *ref = malloc(size), *out = malloc(size);
		for (int t = 0; t < 4; t++) {
			pn_sweep_opts o = {whats[w], 0, threads[t]};
			int bm, bf;
			assert_int_equal(pn_sweep(3, models, NF, omega, &o, t ? out : ref, NULL, &bm, &bf), PN_OK);
			assert_int_equal(bm, -1);
			assert_int_equal(bf, -1);
			if (t)
				assert_memory_equal(ref, out, size);
		}
		free(ref);
		free(out);
	}
	for (int m = 0; m < 3; m++)
		pn_ss_destroy(&models[m]);
}

/* x'' + w² x = u (undamped): grid points on its pole fail. Model 0 has no pole on the grid,
 * model 1 has one at grid point 4 and model 2 at grid point 2: the report is (model 1,
 * point 4) for every thread count (the first in model, then frequency, order), and a model
 * whose workspace cannot be made is reported in the same order. */
static void test_pole_reported_first_in_order(void **state)
{
	(void)state;
	pn_ss models[3];
	double omega[8] = {1, 2, 3, 4, 5, 6, 7, 8}, values[3 * 8];
	const double pole[3] = {10.5, 5.0, 3.0};
	for (int m = 0; m < 3; m++) {
		assert_int_equal(pn_ss_create(&models[m], 2, 1, 1), PN_OK);
		AT(models[m].A, 2, 0, 1) = 1.0;
		AT(models[m].A, 2, 1, 0) = -pole[m] * pole[m];
		models[m].B[1] = 1.0;
		models[m].C[0] = 1.0;
	}
	for (int threads = 1; threads <= 4; threads++) {
		pn_sweep_opts o = {PN_SWEEP_SIGMA_MAX, 0, threads};
		int bm = 7, bf = 7;
		assert_int_equal(pn_sweep(3, models, 8, omega, &o, values, NULL, &bm, &bf), PN_EPOLE);
		assert_int_equal(bm, 1);
		assert_int_equal(bf, 4);
		o.dense = 1;
		assert_int_equal(pn_sweep(3, models, 8, omega, &o, values, NULL, &bm, &bf), PN_EPOLE);
		assert_int_equal(bm, 1);
		assert_int_equal(bf, 4);
	}
	/* A workspace that cannot be made (a NaN in model 2's A: PN_EARG from pn_fr_create, made
	 * while the other threads already run) comes after model 1's pole: still (1, 4). With
	 * model 1 undamped no more, it is the first failure: (2, 0). */
	AT(models[2].A, 2, 1, 1) = NAN;
	for (int pass = 0; pass < 2; pass++) {
		for (int threads = 1; threads <= 4; threads++) {
			pn_sweep_opts o = {PN_SWEEP_SIGMA_MAX, 0, threads};
			int bm = 7, bf = 7;
			assert_int_equal(pn_sweep(3, models, 8, omega, &o, values, NULL, &bm, &bf), pass ? PN_EARG : PN_EPOLE);
			assert_int_equal(bm, pass ? 2 : 1);
			assert_int_equal(bf, pass ? 0 : 4);
		}
		AT(models[1].A, 2, 1, 1) = -0.1;   /* damped: no pole on the grid */
	}
	for (int m = 0; m < 3; m++)
		pn_ss_destroy(&models[m]);
}

/* A = diag(−1, −2, −3), B = C = I: σ = 1/|jω + k| sorted descending, for both routes. */
static void test_sigma_of_diagonal_system(void **state)
{
	(void)state;
	pn_ss sys;
	assert_int_equal(pn_ss_create(&sys, 3, 3, 3), PN_OK);
	for (int i = 0; i < 3; i++) {
		AT(sys.A, 3, i, i) = -(i + 1.0);
		AT(sys.B, 3, i, i) = 1.0;
		AT(sys.C, 3, i, i) = 1.0;
	}
	double omega[4] = {0.0, 0.5, 1.5, 40.0}, sv[4 * 3], smax[4];
	pn_sweep_opts o = {PN_SWEEP_SIGMA, 0, 2};
	assert_int_equal(pn_sweep(1, &sys, 4, omega, &o, sv, NULL, NULL, NULL), PN_OK);
	o.what = PN_SWEEP_SIGMA_MAX;
	assert_int_equal(pn_sweep(1, &sys, 4, omega, &o, smax, NULL, NULL, NULL), PN_OK);
	for (int k = 0; k < 4; k++) {
		for (int i = 0; i < 3; i++)
			assert_close(sv[3 * k + i], 1.0 / hypot(omega[k], i + 1.0), 1e-14, 0.0);
		assert_close(smax[k], 1.0 / hypot(omega[k], 1.0), 1e-14, 0.0);
	}
	pn_ss_destroy(&sys);
}

static double rnd(unsigned long long *s)
{
	*s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

/* Q (n x n, interleaved complex) ← a product of three random Householder reflectors
 * I − 2 v vᴴ / vᴴv: unitary, and known to be so without any library. */
static void random_unitary(int n, double *Q, unsigned long long *seed)
{
	memset(Q, 0, sizeof(double) * 2 * (size_t)(n * n));
	for (int i = 0; i < n; i++)
		Q[2 * (i + n * i)] = 1.0;
	for (int r = 0; r < 3; r++) {
		double v[16], vv = 0.0;
		for (int i = 0; i < 2 * n; i++) {
			v[i] = rnd(seed);
			vv += v[i] * v[i];
		}
		for (int j = 0; j < n; j++) {   /* column j of Q ← (I − 2vvᴴ/vv) q_j */
			double *q = Q + 2 * (size_t)n * j, dr = 0.0, di = 0.0;
			for (int i = 0; i < n; i++) {   /* vᴴ q */
				dr += v[2 * i] * q[2 * i] + v[2 * i + 1] * q[2 * i + 1];
				di += v[2 * i] * q[2 * i + 1] - v[2 * i + 1] * q[2 * i];
			}
			for (int i = 0; i < n; i++) {
				q[2 * i] -= 2.0 * (v[2 * i] * dr - v[2 * i + 1] * di) / vv;
				q[2 * i + 1] -= 2.0 * (v[2 * i] * di + v[2 * i + 1] * dr) / vv;
			}
		}
	}
}

/* G = U Σ Vᴴ with U, V unitary (Householder products) and Σ chosen, graded down to 1e-9,
 * with σ̄ single, double, triple or in a cluster 1e-15 .. 1e-4 wide (where root-finding on a
 * characteristic polynomial loses digits): pn_sigma_small must return Σ, and pn_sigma_max
 * its first entry, to the rounding of the construction (a few eps σ̄). zgesvd is not the reference here: OpenBLAS's zgemv kernels,
 * which it calls, read past their arrays under valgrind. */
static void test_small_svd_of_known_matrices(void **state)
{
	(void)state;
	unsigned long long seed = 4;
	double work[256];
	assert_true(pn_sigma_work_size(7, 6) <= 256);
	for (int trial = 0; trial < 3000; trial++) {
		int ny = 1 + trial % 7, nu = 1 + (trial / 7) % 6, k = ny < nu ? ny : nu;
		double U[2 * 49], V[2 * 36], sigma[6], G[2 * 42], sv[6], smax;
		random_unitary(ny, U, &seed);
		random_unitary(nu, V, &seed);
		for (int i = 0; i < k; i++)
			sigma[i] = (trial % 3 == 0 && i == k - 1 && k > 1) ? 1e-9 : 3.0 - i * (2.5 / k);
		static const double cluster[] = {0.0, 0.0, 1e-15, 1e-12, 1e-8, 1e-4};
		for (int i = 1; i < k && i <= (trial / 2) % 3; i++)   /* σ̄ double or triple, or a close pair */
			sigma[i] = sigma[0] * (1.0 - cluster[(trial / 6) % 6] * i);
		for (int c = 0; c < nu; c++)
			for (int r = 0; r < ny; r++) {   /* G(r, c) = Σ_i U(r, i) σ_i conj(V(c, i)) */
				double gr = 0.0, gi = 0.0;
				for (int i = 0; i < k; i++) {
					double ur = U[2 * (r + ny * i)], ui = U[2 * (r + ny * i) + 1];
					double vr = V[2 * (c + nu * i)], vi = -V[2 * (c + nu * i) + 1];
					gr += sigma[i] * (ur * vr - ui * vi);
					gi += sigma[i] * (ur * vi + ui * vr);
				}
				G[2 * (r + ny * c)] = gr;
				G[2 * (r + ny * c) + 1] = gi;
			}
		assert_int_equal(pn_sigma_small(ny, nu, G, sv, work), PN_OK);
		assert_int_equal(pn_sigma_max(ny, nu, G, &smax, trial % 2 ? work : NULL), PN_OK);
		for (int i = 0; i < k; i++)
			assert_close(sv[i], sigma[i], 0.0, 1e-14 * sigma[0]);
		assert_close(smax, sigma[0], 1e-14, 0.0);
	}
	double zero[8] = {0}, s = 1.0;
	assert_int_equal(pn_sigma_max(2, 2, zero, &s, NULL), PN_OK);
	assert_true(s == 0.0);
	assert_int_equal(pn_sigma_small(-1, 2, zero, zero, NULL), PN_EARG);
}

enum { GRAM_MAXK = 50 };

/* σ̄ of G = R, R the Cholesky factor of H = T + sI (s puts λ_min(H) at 0.1), T the symmetric
 * tridiagonal (d, e) of k rows: GᴴG = H is (to rounding) tridiagonal already, so
 * pn_sigma_max meets T's eigenvalue structure itself. Reference: λ_max(H) by LAPACK's dsterf
 * (QL, an independent algorithm), and σ̄ of R by one-sided Jacobi; 1e-14 of σ̄. */
static void check_gram_of_tridiagonal(int k, const double *d, const double *e)
{
	static double work[2 * (2 * GRAM_MAXK * GRAM_MAXK + 4 * GRAM_MAXK)];
	double H[GRAM_MAXK * GRAM_MAXK] = {0}, G[2 * GRAM_MAXK * GRAM_MAXK] = {0};
	double ev[GRAM_MAXK], off[GRAM_MAXK];
	assert_true(k <= GRAM_MAXK && pn_sigma_work_size(k, k) <= sizeof work / sizeof work[0]);
	memcpy(ev, d, sizeof(double) * k);
	memcpy(off, e, sizeof(double) * (k - 1));
	assert_int_equal(LAPACKE_dsterf(k, ev, off), 0);   /* ascending */
	double shift = 0.1 - ev[0];
	for (int i = 0; i < k; i++) {
		AT(H, k, i, i) = d[i] + shift;
		if (i + 1 < k)
			AT(H, k, i, i + 1) = AT(H, k, i + 1, i) = e[i];
	}
	assert_int_equal(LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', k, H, k), 0);
	for (int j = 0; j < k; j++)
		for (int i = 0; i <= j; i++)
			G[2 * (i + k * j)] = AT(H, k, i, j);
	double smax, sv[GRAM_MAXK];
	assert_int_equal(pn_sigma_max(k, k, G, &smax, work), PN_OK);
	assert_int_equal(pn_sigma_small(k, k, G, sv, work), PN_OK);
	assert_close(smax, sqrt(ev[k - 1] + shift), 1e-14, 0.0);
	assert_close(smax, sv[0], 1e-14, 0.0);
}

/* Where Laguerre's step on det(xI − T) goes wrong in floating point:
 *  - two equal random blocks joined by a coupling c = 0, 1e-15 .. 1e-4 (close eigenvalue
 *    pairs: a step can stop short or jump past the pair, found so, 0.4 relative, before the
 *    Sturm counts that confirm it);
 *  - long blocks (k = 10 .. 50) of d ≈ 1 and e = 1e-14 .. 1e-10 (a tight cluster, where q
 *    and q' underflowed to zero and stopped the iteration 90 eps short before the
 *    recurrence rescaled upwards too). */
static void test_sigma_max_with_close_pairs(void **state)
{
	(void)state;
	static const double coupling[] = {0.0, 1e-300, 1e-17, 1e-15, 1e-13, 1e-8, 1e-4};
	unsigned long long seed = 11;
	double d[GRAM_MAXK], e[GRAM_MAXK];
	for (int trial = 0; trial < 2000; trial++) {
		int half = 1 + trial % 12, k = 2 * half;
		for (int i = 0; i < half; i++)
			d[i] = d[i + half] = fabs(rnd(&seed));
		for (int i = 0; i + 1 < half; i++)
			e[i] = e[i + half] = fabs(rnd(&seed));
		e[half - 1] = coupling[(trial / 12) % 7];
		check_gram_of_tridiagonal(k, d, e);
	}
	static double G[2 * GRAM_MAXK * GRAM_MAXK], work[2 * (2 * GRAM_MAXK * GRAM_MAXK + 4 * GRAM_MAXK)];
	for (int trial = 0; trial < 4000; trial++) {
		/* G upper bidiagonal, diagonal 1 + 1e-13 r, superdiagonal 1e-14 .. 1e-10: GᴴG is the
		 * tight tridiagonal itself. Reference: Jacobi on G, 4e-15 (18 eps; the cases the
		 * underflow spoiled were off by 40 eps in σ̄, about one in a thousand). */
		int k = 10 + trial % 41;
		memset(G, 0, sizeof(double) * 2 * k * k);
		for (int i = 0; i < k; i++) {
			G[2 * (i + k * i)] = 1.0 + 1e-13 * fabs(rnd(&seed));
			if (i + 1 < k)
				G[2 * (i + k * (i + 1))] = pow(10.0, -12.0 + 2.0 * rnd(&seed));
		}
		double smax, sv[GRAM_MAXK];
		assert_int_equal(pn_sigma_max(k, k, G, &smax, work), PN_OK);
		assert_int_equal(pn_sigma_small(k, k, G, sv, work), PN_OK);
		assert_close(smax, sv[0], 4e-15, 0.0);
	}
}

/* Scale. G = [1 e; 0 e]: σ₁σ₂ = |det G| = e and σ₁² + σ₂² = 1 + 2e², so σ₂ = e / σ₁ to the
 * last bit for e = 1e-100 .. 1e-200 (the squared norms leave the range of doubles: the
 * rotation must come from norms and cosines). Gram matrices with entries near 1e-160.
 * diag(1e300, 1e-20) exactly. A matrix of
 * subnormal entries against the same one times 2^1100 (exact, so σ scales exactly), and σ̄
 * of a random matrix times 2^±990. All 1e-14 relative. */
static void test_sigma_at_extreme_scales(void **state)
{
	(void)state;
	double sv[4], smax;
	for (double e = 1e-100; e > 1e-201; e *= 1e-10) {
		double G[8] = {1, 0, 0, 0, e, 0, e, 0};
		assert_int_equal(pn_sigma_small(2, 2, G, sv, NULL), PN_OK);
		double s1 = sqrt(0.5 * (1 + 2 * e * e + sqrt((1 + 2 * e * e) * (1 + 2 * e * e) - 4 * e * e)));
		assert_close(sv[0], s1, 1e-14, 0.0);
		assert_close(sv[1], e / s1, 1e-14, 0.0);
		assert_int_equal(pn_sigma_max(2, 2, G, &smax, NULL), PN_OK);
		assert_close(smax, s1, 1e-14, 0.0);
	}
	/* Gram entries near 1e-160: the reflectors of the tridiagonal reduction must not be built
	 * on them (a subnormal vᴴv gave σ̄ = inf). Against Jacobi. */
	for (double e = 1e-150; e > 1e-170; e *= 0.7) {
		double G[18] = {1, 0, 0, 0, 0, 0, e, 0, 0.9, 0, 0, 0, 0, 0, e, 0, 0.5, 0};
		assert_int_equal(pn_sigma_max(3, 3, G, &smax, NULL), PN_OK);
		assert_int_equal(pn_sigma_small(3, 3, G, sv, NULL), PN_OK);
		assert_close(smax, sv[0], 1e-14, 0.0);
	}
	/* The review's cases (expected values from a long-double Jacobi, checked with mpmath):
	 * a subnormal pivot, whose phase from an underflowed square was not unit (1.414 for 1,
	 * 1.414 for the golden ratio); a pivot column of norm 1e-310, whose reflector's scale
	 * overflowed (NaN); a wide G graded by columns, whose transpose the QR must take by
	 * rows sorted by size (σ₂ 2e-7 wrong); a subnormal singular value, whose cosine noise
	 * kept Jacobi rotating (PN_ELAPACK); entries near 1e308 (|x0| + |x| overflowed). */
	double tiny_pivot[4] = {5e-324, 5e-324, 1, 0};
	assert_int_equal(pn_sigma_small(2, 1, tiny_pivot, sv, NULL), PN_OK);
	assert_close(sv[0], 1.0, 1e-15, 0.0);
	const double t = 2e-323;
	double golden[18] = {1, 0, 0, 0, 0, 0, t, t, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
	assert_int_equal(pn_sigma_max(3, 3, golden, &smax, NULL), PN_OK);
	assert_close(smax, 1.6180339887498949, 1e-15, 0.0);
	assert_int_equal(pn_sigma_small(3, 3, golden, sv, NULL), PN_OK);
	assert_close(sv[0], 1.6180339887498949, 1e-15, 0.0);
	assert_close(sv[2], 0.6180339887498949, 1e-15, 0.0);
	double small_column[18] = {1, 0, 0, 0, 0, 0, 0, 0, 1e-310, 0, 1e-310, 0, 0, 0, 0, 0, 0, 0};
	assert_int_equal(pn_sigma_small(3, 3, small_column, sv, NULL), PN_OK);
	assert_close(sv[0], 1.0, 1e-15, 0.0);
	assert_close(sv[1], 1.4142135623730951e-310, 1e-12, 0.0);   /* subnormal: 1e-13 digits */
	assert_true(sv[2] == 0.0);
	double wide[12] = {-1e-9, 0, 3e-9, 0, -1e-3, 0, 1e-3, 0, -2, 0, 2, 0};
	assert_int_equal(pn_sigma_small(2, 3, wide, sv, NULL), PN_OK);
	assert_close(sv[0], 2.8284274782995586, 1e-15, 0.0);
	assert_close(sv[1], 1.4142135623730950e-09, 1e-14, 0.0);
	double sub[18] = {0x1.00e4687a9998dp+1, -0x1.c6f47ffa260f4p-1, 0x1.75254ece78ad7p+0,
	                  0x1.412e0e00d8177p-6, 0x1.2de563ee19b15p+0, 0x1.bf97bbe70aaf2p-1,
	                  0x1.7b8ccd0586aa9p-1020, -0x1.859b0c96bbd23p-1020, -0x1.e6e880aae68b2p-1021,
	                  0x1.e40bdd3687085p-1021, -0x1.cea70e9e12802p-1020, -0x1.b2a666db300b2p-1021,
	                  -0x0.000000001a459p-1022, -0x0.000000002a04fp-1022, -0x0.000000000e1e3p-1022,
	                  0x0.000000000d199p-1022, 0x0.00000000129cp-1022, -0x0.0000000013426p-1022};
	assert_int_equal(pn_sigma_small(3, 3, sub, sv, NULL), PN_OK);
	assert_close(sv[0], 3.0161953005108098, 1e-14, 0.0);
	assert_close(sv[1], 2.8553441932978815e-307, 1e-14, 0.0);
	assert_close(sv[2], 7.2386384079307059e-319, 0.0, 1e-323);
	double huge[8] = {1e308, 0, 1e308, 0, 1e308, 0, -1e308, 0};
	assert_int_equal(pn_sigma_small(2, 2, huge, sv, NULL), PN_OK);
	assert_close(sv[0], 1.4142135623730951e308, 1e-15, 0.0);
	assert_close(sv[1], 1.4142135623730951e308, 1e-15, 0.0);
	assert_int_equal(pn_sigma_max(2, 2, huge, &smax, NULL), PN_OK);
	assert_close(smax, 1.4142135623730951e308, 1e-15, 0.0);
	double D[8] = {1e300, 0, 0, 0, 0, 0, 1e-20, 0};
	assert_int_equal(pn_sigma_small(2, 2, D, sv, NULL), PN_OK);
	assert_close(sv[0], 1e300, 1e-15, 0.0);
	assert_close(sv[1], 1e-20, 1e-15, 0.0);
	unsigned long long seed = 99;
	double T[12], big[12], ref[3], tv[3];
	for (int i = 0; i < 12; i++) {
		T[i] = rnd(&seed) * 1e-309;            /* subnormal */
		big[i] = ldexp(T[i], 1100);
	}
	assert_int_equal(pn_sigma_small(3, 2, T, tv, NULL), PN_OK);
	assert_int_equal(pn_sigma_small(3, 2, big, ref, NULL), PN_OK);
	for (int i = 0; i < 2; i++)
		assert_close(ldexp(tv[i], 1100), ref[i], 1e-14, 0.0);
	for (int i = 0; i < 12; i++)
		T[i] = rnd(&seed);
	assert_int_equal(pn_sigma_max(3, 2, T, &ref[0], NULL), PN_OK);
	for (int x = -990; x <= 990; x += 1980) {
		for (int i = 0; i < 12; i++)
			big[i] = ldexp(T[i], x);
		assert_int_equal(pn_sigma_max(3, 2, big, &smax, NULL), PN_OK);
		assert_close(ldexp(smax, -x), ref[0], 1e-14, 0.0);
	}
}

/* m x'' + c x' + k x = u, y = x: 1/|k − mω² + jcω| peaks at ωn sqrt(1 − 2ζ²). */
static void test_peak_of_mass_spring_damper(void **state)
{
	(void)state;
	const double m = 2.0, k = 8.0e4, zeta = 1e-3, wn = sqrt(k / m), c = 2.0 * zeta * sqrt(k * m);
	pn_ss sys;
	assert_int_equal(pn_ss_create(&sys, 2, 1, 1), PN_OK);
	AT(sys.A, 2, 0, 1) = 1.0;
	AT(sys.A, 2, 1, 0) = -k / m;
	AT(sys.A, 2, 1, 1) = -c / m;
	sys.B[1] = 1.0 / m;
	sys.C[0] = 1.0;
	double grid[7] = {1.0, 10.0, 60.0, 150.0, 230.0, 400.0, 1000.0};   /* ωn = 200 */
	double w_peak, g_peak, bad;
	int bm;
	const pn_sweep_peak_opts norm = {-1, -1, 1}, channel = {0, 0, 2};
	assert_int_equal(pn_sweep_peak(1, &sys, 7, grid, &norm, &w_peak, &g_peak, &bm, &bad), PN_OK);
	assert_close(w_peak, wn * sqrt(1.0 - 2.0 * zeta * zeta), 1e-9, 0.0);
	assert_close(g_peak, 1.0 / (2.0 * zeta * k * sqrt(1.0 - zeta * zeta)), 1e-12, 0.0);
	assert_int_equal(pn_sweep_peak(1, &sys, 7, grid, &channel, &w_peak, &g_peak, &bm, &bad), PN_OK);
	assert_close(w_peak, wn * sqrt(1.0 - 2.0 * zeta * zeta), 1e-9, 0.0);
	assert_int_equal(pn_sweep_peak(1, &sys, 7, grid, NULL, &w_peak, &g_peak, &bm, &bad), PN_EARG);
	/* no damping: the peak is unbounded; the pole joins the grid and is reported */
	AT(sys.A, 2, 1, 1) = 0.0;
	assert_int_equal(pn_sweep_peak(1, &sys, 7, grid, &norm, &w_peak, &g_peak, &bm, &bad), PN_EPOLE);
	assert_close(bad, wn, 1e-12, 0.0);
	double on_pole[3] = {100.0, wn, 300.0};
	assert_int_equal(pn_sweep_peak(1, &sys, 3, on_pole, &norm, &w_peak, &g_peak, &bm, &bad), PN_EPOLE);
	assert_int_equal(bm, 0);
	assert_close(bad, wn, 1e-15, 0.0);
	pn_ss_destroy(&sys);
}

static void test_mag_phase(void **state)
{
	(void)state;
	double mag, ph;
	pn_mag_phase(-1.0, 0.0, &mag, &ph);
	assert_close(mag, 1.0, 0.0, 0.0);
	assert_close(ph, 180.0, 1e-15, 0.0);
	pn_mag_phase(0.0, -2.0, &mag, &ph);
	assert_close(mag, 2.0, 0.0, 0.0);
	assert_close(ph, -90.0, 1e-15, 0.0);
	pn_mag_phase(3.0, 4.0, &mag, NULL);
	assert_close(mag, 5.0, 1e-15, 0.0);
	assert_int_equal(pn_sweep_width(PN_SWEEP_RESPONSE, 6, 5), 60);
	assert_int_equal(pn_sweep_width(PN_SWEEP_SIGMA, 6, 5), 5);
	assert_int_equal(pn_sweep_width(PN_SWEEP_SIGMA_MAX, 6, 5), 1);
	assert_int_equal(pn_sweep_width(9, 6, 5), -1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_hessenberg_matches_dense_on_paper_netlist),
		cmocka_unit_test(test_single_entries_against_long_double),
		cmocka_unit_test(test_threads_give_identical_results),
		cmocka_unit_test(test_pole_reported_first_in_order),
		cmocka_unit_test(test_sigma_of_diagonal_system),
		cmocka_unit_test(test_small_svd_of_known_matrices),
		cmocka_unit_test(test_sigma_max_with_close_pairs),
		cmocka_unit_test(test_sigma_at_extreme_scales),
		cmocka_unit_test(test_peak_of_mass_spring_damper),
		cmocka_unit_test(test_mag_phase),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
