/* mu_bench.c — time per frequency point of the worst-case gain bounds (mu*.c) on a
 * structure of the size the paper's isolated RWA with its uncertainties will have: 8 real
 * parameters repeated 4,4,4,4,4,4,3,3 times (n = 30), sigma_max of a 3 x 3 channel, along a
 * smooth path of 500 matrices M(t) = A + t B + t^2 C (seeded), as a frequency sweep gives.
 * Baseline: one evaluation of Fu at a point (the LU and sigma_max of the lower bound's
 * search), timed in the same run; the bounds are reported as that many evaluations, and
 * the own D-G search against SLICOT's AB13MD on the same order with unrepeated blocks. */
#include "portnet.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { NP = 8, N = 30, NOUT = 3, NIN = 3, POINTS = 500 };

static uint64_t state = 2026;
static double uniform(void)
{
	uint64_t z = (state += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-52 - 1.0;
}

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);   /* CPU time: the machine is shared */
	return t.tv_sec + 1e-9 * t.tv_nsec;
}

enum { ROWS = N + NOUT, COLS = N + NIN };
static double complex A[ROWS * COLS], B[ROWS * COLS], C[ROWS * COLS];

static void at(double t, double complex *M)
{
	for (int k = 0; k < ROWS * COLS; k++)
		M[k] = A[k] + t * B[k] + t * t * C[k];
}

int main(void)
{
	pn_mu_block blocks[NP];
	int reps[NP] = {4, 4, 4, 4, 4, 4, 3, 3};
	for (int k = 0; k < NP; k++)
		blocks[k] = (pn_mu_block){PN_MU_REAL, reps[k]};
	for (int j = 0; j < COLS; j++)
		for (int i = 0; i < ROWS; i++) {
			double s = (i < N && j < N) ? 0.04 : 0.5;    /* M11 small: robustly stable */
			A[i + ROWS * j] = s * (uniform() + I * uniform());
			B[i + ROWS * j] = 0.5 * s * (uniform() + I * uniform());
			C[i + ROWS * j] = 0.5 * s * (uniform() + I * uniform());
		}
	size_t wsize = pn_worst_work_size(NP, blocks, NOUT, NIN);
	int Naug = N + (NOUT > NIN ? NOUT : NIN);
	double *work = malloc(wsize * sizeof *work);
	double *D = calloc(2 * (size_t)Naug * Naug, sizeof *D), *G = calloc(2 * (size_t)Naug * Naug, sizeof *G);
	double complex *M = malloc(sizeof *M * ROWS * COLS);
	pn_mu_cert cert = {0, D, G};
	double *D2 = calloc(2 * (size_t)Naug * Naug, sizeof *D2), *G2 = calloc(2 * (size_t)Naug * Naug, sizeof *G2);
	pn_mu_cert dcert = {0, D2, G2};
	pn_mu_opts cold = {0}, warm = {0}, dcold = {0}, dwarm = {0};
	warm.warm = 1;
	dcold.diagonal = dwarm.diagonal = dwarm.warm = 1;
	double t_dcold = 0, t_dwarm = 0, worst_dgap = 0;
	double t_lower = 0, t_cold = 0, t_warm = 0, t_cert = 0, worst_gap = 0;
	int finite = 0, ok = 1;
	for (int p = 0; p < POINTS; p++) {
		double t = (double)p / POINTS, lo, up, upw, again, deltas[NP];
		at(t, M);
		double t0 = now();
		ok &= pn_worst_gain_lower(NP, blocks, NOUT, NIN, (double *)M, NULL, &lo, deltas, work) == PN_OK;
		double t1 = now();
		ok &= pn_worst_gain_upper(NP, blocks, NOUT, NIN, (double *)M, &cold, &up, &cert, work) == PN_OK;
		double t2 = now();
		ok &= pn_worst_gain_upper(NP, blocks, NOUT, NIN, (double *)M, &warm, &upw, &cert, work) == PN_OK;
		double t3 = now();
		if (isfinite(upw))
			ok &= pn_worst_gain_certify(NP, blocks, NOUT, NIN, (double *)M, upw, &cert, &again, work) == PN_OK;
		double t4 = now(), upd;
		double *Dd = D + 0;                 /* the diagonal search: its own certificate */
		(void)Dd;
		double t5 = now();
		ok &= pn_worst_gain_upper(NP, blocks, NOUT, NIN, (double *)M, p ? &dwarm : &dcold, &upd, &dcert, work) == PN_OK;
		double t6 = now();
		if (p)
			t_dwarm += t6 - t5;
		else
			t_dcold += t6 - t5;
		worst_dgap = fmax(worst_dgap, upd / lo - 1);
		t_lower += t1 - t0;
		t_cold += t2 - t1;
		t_warm += t3 - t2;
		t_cert += t4 - t3;
		ok &= lo <= up * (1 + 1e-12) && lo <= upw * (1 + 1e-12);
		if (isfinite(upw)) {
			finite++;
			worst_gap = fmax(worst_gap, upw / lo - 1);
		}
	}
	/* Baseline: one Fu evaluation (the lower bound's unit of work) at a vertex: the LU
	 * solve of (I - M11 Delta) X = M12 (zgesv), Fu, and pn_sigma_max. */
	at(0.5, M);
	int reps_b = 2000;
	double t0 = now(), sink = 0;
	for (int r = 0; r < reps_b; r++) {
		static double complex Aw[N * N], X[N * NIN], F[NOUT * NIN];
		static int ipiv[N];
		double sw[64], g;
		for (int j = 0; j < N; j++)
			for (int i = 0; i < N; i++)
				Aw[i + N * j] = (i == j) - M[i + ROWS * j] * ((j + r) % 2 ? 1.0 : -1.0);
		for (int j = 0; j < NIN; j++)
			for (int i = 0; i < N; i++)
				X[i + N * j] = M[i + ROWS * (N + j)];
		LAPACKE_zgesv(LAPACK_COL_MAJOR, N, NIN, Aw, N, ipiv, X, N);
		for (int j = 0; j < NIN; j++)
			for (int i = 0; i < NOUT; i++) {
				double complex a = M[(N + i) + ROWS * (N + j)];
				for (int k = 0; k < N; k++)
					a += M[(N + i) + ROWS * k] * ((k + r) % 2 ? 1.0 : -1.0) * X[k + N * j];
				F[i + NOUT * j] = a;
			}
		pn_sigma_max(NOUT, NIN, (const double *)F, &g, sw);
		sink += g;
	}
	double t_eval = (now() - t0) / reps_b;
	if (!(sink > 0))
		ok = 0;
	/* The own mu search against AB13MD, order N, N unrepeated real blocks + a 3x3 full. */
	pn_mu_block flat[N - NIN + 1];
	for (int k = 0; k < N - NIN; k++)
		flat[k] = (pn_mu_block){PN_MU_REAL, 1};
	flat[N - NIN] = (pn_mu_block){PN_MU_FULL, NIN};
	double complex *Ms = malloc(sizeof *Ms * N * N);
	for (int j = 0; j < N; j++)
		for (int i = 0; i < N; i++)
			Ms[i + N * j] = M[i + ROWS * j];
	size_t msize = pn_mu_work_size(N - NIN + 1, flat);
	double *mwork = malloc(msize * sizeof *mwork);
	double *Dm = calloc(2 * N * N, sizeof *Dm), *Gm = calloc(2 * N * N, sizeof *Gm);
	pn_mu_cert mc = {0, Dm, Gm};
	pn_mu_opts own = {0}, slicot = {0};
	slicot.method = PN_MU_METHOD_SLICOT;
	double t5 = now();
	pn_mu_upper(N - NIN + 1, flat, (double *)Ms, &own, &mc, mwork);
	double t6 = now(), b_own = mc.beta;
	pn_mu_upper(N - NIN + 1, flat, (double *)Ms, &slicot, &mc, mwork);
	double t7 = now(), b_slicot = mc.beta;

	printf("structure: %d real parameters, n = %d, channel %d x %d, %d points\n", NP, N, NOUT, NIN, POINTS);
	printf("per point: lower %.2f ms, upper cold %.2f ms, upper warm %.2f ms, certify %.2f ms\n",
	       1e3 * t_lower / POINTS, 1e3 * t_cold / POINTS, 1e3 * t_warm / POINTS, 1e3 * t_cert / POINTS);
	printf("diagonal scalings only (opts.diagonal): upper cold %.2f ms (first point), warm %.2f ms a point (from the previous point), largest upper/lower - 1 = %.3g\n",
	       1e3 * t_dcold, 1e3 * t_dwarm / (POINTS - 1), worst_dgap);
	printf("one Fu evaluation %.1f us: lower = %.0f evaluations, upper warm = %.0f\n",
	       1e6 * t_eval, t_lower / POINTS / t_eval, t_warm / POINTS / t_eval);
	printf("%d points: lower + upper (warm) %.2f s; upper finite at %d, largest upper/lower - 1 = %.3g\n",
	       POINTS, t_lower + t_warm, finite, worst_gap);
	printf("mu upper, %d unrepeated real + one %dx%d full: own %.1f ms (%.6f), AB13MD %.1f ms (%.6f), ratio %.2f\n",
	       N - NIN, NIN, NIN, 1e3 * (t6 - t5), b_own, 1e3 * (t7 - t6), b_slicot, (t7 - t6) / (t6 - t5));
	printf("%s\n", ok ? "checks: ok (statuses, lower <= upper)" : "checks: FAILED");
	free(work); free(D); free(G); free(D2); free(G2); free(M); free(Ms); free(mwork); free(Dm); free(Gm);
	return ok ? 0 : 1;
}
