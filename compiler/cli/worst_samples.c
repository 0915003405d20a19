/* worst_samples.c — Monte Carlo over the uncertain params' box (worst.h; docs/ROBUST.md,
 * Monte Carlo): samples uniform in the box, the gain of the block at every frequency of the
 * grid for each, on worker threads, the bytes independent of their number.
 *
 * Reproducibility: sample s's coordinate i is a function of (seed, s, i) alone (splitmix64 of
 * a key that mixes the three: a counter-based generator, not one sequential stream), so a
 * thread takes any run of samples and draws the same numbers. M(jw) is evaluated once per
 * frequency on the calling thread (LAPACK: portnet.h's rule, one thread at a time); the
 * workers evaluate Fu(M, Delta) = M22 + M21 Delta (I - M11 Delta)^-1 M12 in plain C (Gaussian
 * elimination with partial pivoting) and pn_sigma_max (plain C), each into its own slot of the
 * result: the same operations in the same order whatever thread runs them. */
#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "worst.h"

static uint64_t splitmix64(uint64_t z)
{
	z += 0x9e3779b97f4a7c15ull;
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	return z ^ (z >> 31);
}

double worst_sample_delta(uint64_t seed, long sample, int coordinate)
{
	uint64_t key = splitmix64(seed ^ splitmix64((uint64_t)sample * 0x100000001b3ull + (uint64_t)coordinate));
	return (double)(key >> 11) * 0x1.0p-52 - 1.0;   /* [-1, 1) */
}

typedef struct {
	const Lfr *l;
	const double complex *m;     /* n_freq matrices M(jw), (nd + ny) x (nd + nu) each */
	int n_freq, k, row0, rows, col0, cols;
	uint64_t seed;
	long lo, hi;                 /* samples of this run */
	double *gain;                /* n_freq per sample, sample-major (all samples) */
	double *delta;               /* k per sample (all samples) */
	int failed;                  /* a singular I - M11 Delta met (gain -1 there) */
} SampleRun;

/* Fu's block at one M and delta per channel dc into g (rows x cols, column-major); 0, or -1
 * when a pivot of I - M11 Delta vanishes (relative to the matrix). a, x: scratch. */
static int fu(const SampleRun *r, const double complex *m, const double *dc, double complex *a, double complex *x,
              double complex *g)
{
	int nd = r->l->nd, ld = r->l->sys.ny, cols = r->cols;
	double scale = 0;
	for (int j = 0; j < nd; j++)           /* A = I - M11 Delta, X = M12 (the block's columns) */
		for (int i = 0; i < nd; i++) {
			a[(size_t)j * nd + i] = (i == j) - m[(size_t)j * ld + i] * dc[j];
			scale = fmax(scale, cabs(a[(size_t)j * nd + i]));
		}
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < nd; i++)
			x[(size_t)j * nd + i] = m[(size_t)(nd + r->col0 + j) * ld + i];
	for (int c = 0; c < nd; c++) {
		int p = c;
		for (int i = c + 1; i < nd; i++)
			p = cabs(a[(size_t)c * nd + i]) > cabs(a[(size_t)c * nd + p]) ? i : p;
		if (!(cabs(a[(size_t)c * nd + p]) > 1e-13 * scale))
			return -1;
		for (int j = c; j < nd; j++) {
			double complex t = a[(size_t)j * nd + c];
			a[(size_t)j * nd + c] = a[(size_t)j * nd + p], a[(size_t)j * nd + p] = t;
		}
		for (int j = 0; j < cols; j++) {
			double complex t = x[(size_t)j * nd + c];
			x[(size_t)j * nd + c] = x[(size_t)j * nd + p], x[(size_t)j * nd + p] = t;
		}
		for (int i = c + 1; i < nd; i++) {
			double complex f = a[(size_t)c * nd + i] / a[(size_t)c * nd + c];
			if (f == 0)
				continue;
			for (int j = c + 1; j < nd; j++)
				a[(size_t)j * nd + i] -= f * a[(size_t)j * nd + c];
			for (int j = 0; j < cols; j++)
				x[(size_t)j * nd + i] -= f * x[(size_t)j * nd + c];
		}
	}
	for (int j = 0; j < cols; j++)         /* back substitution */
		for (int i = nd - 1; i >= 0; i--) {
			double complex s = x[(size_t)j * nd + i];
			for (int q = i + 1; q < nd; q++)
				s -= a[(size_t)q * nd + i] * x[(size_t)j * nd + q];
			x[(size_t)j * nd + i] = s / a[(size_t)i * nd + i];
		}
	for (int j = 0; j < cols; j++)         /* G = M22 + M21 Delta X */
		for (int i = 0; i < r->rows; i++) {
			int ii = nd + r->row0 + i;
			double complex s = m[(size_t)(nd + r->col0 + j) * ld + ii];
			for (int q = 0; q < nd; q++)
				s += m[(size_t)q * ld + ii] * dc[q] * x[(size_t)j * nd + q];
			g[(size_t)j * r->rows + i] = s;
		}
	return 0;
}

static void *sample_thread(void *arg)
{
	SampleRun *r = arg;
	const Lfr *l = r->l;
	int nd = l->nd;
	size_t msize = (size_t)(nd + l->sys.ny) * (size_t)(nd + l->sys.nu);
	double *dc = malloc(sizeof *dc * (size_t)(nd + 1));
	double complex *a = malloc(sizeof *a * (size_t)nd * nd + 1), *x = malloc(sizeof *x * (size_t)nd * r->cols + 1);
	double complex *g = malloc(sizeof *g * (size_t)r->rows * r->cols + 1);
	double *work = malloc(sizeof *work * pn_sigma_work_size(r->rows, r->cols) + 1);
	if (!dc || !a || !x || !g || !work)
		die("out of memory");
	for (long s = r->lo; s < r->hi; s++) {
		double *delta = r->delta + (size_t)s * (size_t)r->k;
		for (int b = 0; b < r->k; b++)
			delta[b] = worst_sample_delta(r->seed, s, b);
		lfr_expand_delta(l, delta, dc);
		for (int f = 0; f < r->n_freq; f++) {
			double v = -1;
			if (!fu(r, r->m + msize * (size_t)f, dc, a, x, g)) {
				if (r->rows == 1 && r->cols == 1)
					v = cabs(g[0]);
				else if (pn_sigma_max(r->rows, r->cols, (const double *)g, &v, work))
					v = -1;
			}
			if (v < 0)
				r->failed = 1;
			r->gain[(size_t)s * (size_t)r->n_freq + (size_t)f] = v;
		}
	}
	free(dc);
	free(a);
	free(x);
	free(g);
	free(work);
	return NULL;
}

int worst_samples(const Lfr *l, int row0, int rows, int col0, int cols, int n_freq, const double *hz, long n_samples,
                  uint64_t seed, int threads, double *gain, double *delta)
{
	int nd = l->nd;
	size_t msize = (size_t)(nd + l->sys.ny) * (size_t)(nd + l->sys.nu);
	double complex *m = malloc(sizeof *m * msize * (size_t)n_freq + 1);
	if (!m)
		die("out of memory");
	for (int f = 0; f < n_freq; f++)
		if (lfr_eval_m(l, 2 * PN_PI * hz[f], m + msize * (size_t)f)) {
			free(m);
			return -1;
		}
	if (threads < 1)
		threads = 1;
	if (threads > n_samples)
		threads = n_samples > 0 ? (int)n_samples : 1;
	SampleRun *runs = calloc((size_t)threads, sizeof *runs);
	pthread_t *ids = calloc((size_t)threads, sizeof *ids);
	int *started = calloc((size_t)threads, sizeof *started);
	if (!runs || !ids || !started)
		die("out of memory");
	for (int t = 0; t < threads; t++) {
		runs[t] = (SampleRun){l, m, n_freq, l->n_blocks, row0, rows, col0, cols, seed,
		                      n_samples * t / threads, n_samples * (t + 1) / threads, gain, delta, 0};
		started[t] = t > 0 && pthread_create(&ids[t], NULL, sample_thread, &runs[t]) == 0;
	}
	sample_thread(&runs[0]);
	int failed = runs[0].failed;
	for (int t = 1; t < threads; t++) {
		if (started[t])
			pthread_join(ids[t], NULL);
		else
			sample_thread(&runs[t]);   /* no thread to be had: run here */
		failed |= runs[t].failed;
	}
	free(runs);
	free(ids);
	free(started);
	free(m);
	return failed ? 1 : 0;
}
