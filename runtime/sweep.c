/* sweep.c — frequency sweeps of many models (one per parameter value) on many threads,
 * the peak gain over a band, and magnitude/phase.
 *
 * Paths. Each point is computed by pn_fr_eval: the modal or balanced Hessenberg path for
 * singular values (defined in norm, which those paths keep), the direct path for single
 * entries (PN_SWEEP_RESPONSE, a channel's peak: each entry within 1e-8 of itself); or by
 * the dense-LU oracle (pn_fr_dense) for tests and benchmarks.
 *
 * Threads (pthreads). The work is cut into items, (model, block of frequencies), taken in
 * turn from a shared counter. Every point is computed by the same code from the same
 * workspace state whatever item and thread it falls to, so the results are bitwise
 * identical for any thread count. The workspaces (pn_fr_create: dgebal, dgehrd,
 * dorghr, dgeev) are all made by the calling thread, in item order, while the other workers
 * already evaluate the items whose workspace is made (the setup is a tenth of a
 * 2000-frequency sweep: done first, it would cap two threads near 1.8x); a worker calls
 * no BLAS or LAPACK routine at all: the per-point code is pn_fr_eval (plain C, its condition
 * estimator included) and the plain-C singular values of sigma_jacobi.c and sigma_max.c.
 * The serial OpenBLAS Debian ships (libopenblas0-serial, built without locking) is therefore
 * safe, and so is a threaded OpenBLAS, which never runs inside the threads. The dense-LU
 * oracle (zgetrf, which OpenBLAS reimplements with its own buffers) always runs on the
 * calling thread alone.
 *
 * Failures. The first failing point in (model, frequency) order is reported. A worker skips
 * an item only when an earlier item has already failed, so the item holding the first
 * failure always runs and the report does not depend on the thread count either.
 *
 * Peak gain. The gain (σ̄, or |G_ij| of one channel) is evaluated on the grid, augmented
 * with the damped natural frequency Im λ of every pole inside the band (so that a resonance
 * narrower than the grid spacing still shows as a local maximum, and an undamped pole in the
 * band, damping below UNDAMPED, where the peak is unbounded, is reported as PN_EPOLE at its
 * frequency); each local
 * maximum of the augmented grid is then refined by golden-section search on log ω within
 * its two neighbours, down to a bracket of PEAK_XTOL relative (the gain is flat to second
 * order there: a relative error (PEAK_XTOL/ζ)² in the peak value, 1e-14 at ζ = 1e-3).
 * The largest refined value is the peak; a band edge can be the peak. */
#include "portnet.h"
#include "storage.h"

#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

static const double rad_to_deg = 57.295779513082320876798154814105;

void pn_mag_phase(double re, double im, double *mag, double *phase_deg)
{
	if (mag)
		*mag = hypot(re, im);
	if (phase_deg)
		*phase_deg = atan2(im, re) * rad_to_deg;
}

int pn_sweep_width(int what, int ny, int nu)
{
	if (ny < 0 || nu < 0)
		return -1;
	switch (what) {
	case PN_SWEEP_RESPONSE: return 2 * ny * nu;
	case PN_SWEEP_SIGMA: return ny < nu ? ny : nu;
	case PN_SWEEP_SIGMA_MAX: return 1;
	default: return -1;
	}
}

/* ---- the work of one point ----------------------------------------------------------- */

typedef struct {       /* per worker: buffers for one point */
	double *G;          /* 2 ny nu */
	double *work;       /* pn_sigma_work_size */
} PointBuffers;

static int buffers_init(PointBuffers *b, int ny, int nu)
{
	size_t g = 2 * (size_t)ny * (size_t)nu;
	int failed = 0;
	b->G = pni_storage_alloc(g ? g : 1, sizeof(double), &failed);
	b->work = pni_storage_alloc(pn_sigma_work_size(ny, nu) + 1, sizeof(double), &failed);
	return failed ? PN_ENOMEM : PN_OK;
}

static void buffers_free(PointBuffers *b)
{
	pni_storage_free(b->G);
	pni_storage_free(b->work);
}

/* G at omega by the chosen path, then reduced to what was asked. */
static int point(pn_fr *fr, const pn_ss *sys, double omega, int what, PointBuffers *b,
                 double *value, double *rcond)
{
	int status = fr ? pn_fr_eval(fr, omega, b->G, rcond) : pn_fr_dense(sys, omega, b->G, rcond);
	if (status)
		return status;
	switch (what) {
	case PN_SWEEP_RESPONSE:
		memcpy(value, b->G, sizeof(double) * 2 * (size_t)sys->ny * (size_t)sys->nu);
		return PN_OK;
	case PN_SWEEP_SIGMA:
		return pn_sigma_small(sys->ny, sys->nu, b->G, value, b->work);
	default:
		return pn_sigma_max(sys->ny, sys->nu, b->G, value, b->work);
	}
}

/* ---- items and workers ----------------------------------------------------------------- */

typedef struct {
	int model, first, last;    /* frequencies first .. last-1 */
	pn_fr *fr;                 /* NULL on the dense path, or when pn_fr_create failed */
} Item;

typedef struct {
	const pn_ss *models;
	const double *omega;
	int n_freq, what, width;
	double *values, *rcond;
	Item *items;
	int n_items;
	int dense;
	pthread_mutex_t lock;
	pthread_cond_t made_more;  /* signalled when made grows */
	int made;                  /* items 0 .. made-1 have their workspace (or failed) */
	int next_item;
	int bad_item, bad_freq, bad_status;   /* first failure: lowest item */
} Sweep;

static int take_item(Sweep *s)
{
	pthread_mutex_lock(&s->lock);
	while (s->next_item >= s->made && s->made < s->n_items)
		pthread_cond_wait(&s->made_more, &s->lock);
	int i = s->next_item < s->n_items ? s->next_item++ : -1;
	/* an item without its workspace must not run: it would take the dense path, LAPACK
	 * on a worker thread */
	int skip = i >= 0 && ((s->bad_item >= 0 && i > s->bad_item) || (!s->dense && !s->items[i].fr));
	pthread_mutex_unlock(&s->lock);
	return skip ? -2 : i;
}

/* With the lock held. */
static void note_failure(Sweep *s, int item, int freq, int status)
{
	if (s->bad_item < 0 || item < s->bad_item) {
		s->bad_item = item;
		s->bad_freq = freq;
		s->bad_status = status;
	}
}

static void record_failure(Sweep *s, int item, int freq, int status)
{
	pthread_mutex_lock(&s->lock);
	note_failure(s, item, freq, status);
	pthread_mutex_unlock(&s->lock);
}

/* On the calling thread: each item's workspace in turn, published as it is made; the later
 * blocks of one model get copies of its first (pn_fr_copy: the same bits, without the
 * decompositions). After a failure, the workers' or its own, the later items are not made
 * (nor run: they come after the first failure). */
static void make_workspaces(Sweep *s)
{
	for (int i = 0; i < s->n_items; i++) {
		Item *it = &s->items[i];
		pthread_mutex_lock(&s->lock);
		int stop = s->bad_item >= 0 && s->bad_item < i;
		pthread_mutex_unlock(&s->lock);
		const Item *before = i > 0 ? &s->items[i - 1] : NULL;   /* the same model's last block? */
		int copy = before && before->model == it->model && before->fr;
		/* single entries: accurate each, on the direct path alone (portnet.h) */
		int path = s->what == PN_SWEEP_RESPONSE ? PN_FR_PATH_DIRECT : PN_FR_PATH_AUTO;
		int status = s->dense || stop ? PN_OK
		             : copy ? pn_fr_copy(&it->fr, before->fr)
		                    : pn_fr_create_path(&it->fr, &s->models[it->model], path);
		pthread_mutex_lock(&s->lock);
		if (status)
			note_failure(s, i, it->first, status);
		s->made = status || stop ? s->n_items : i + 1;
		pthread_cond_broadcast(&s->made_more);
		pthread_mutex_unlock(&s->lock);
		if (status || stop)
			return;
	}
}

static void run_item(Sweep *s, int index, PointBuffers *b)
{
	const Item *it = &s->items[index];
	const pn_ss *sys = &s->models[it->model];
	for (int k = it->first; k < it->last; k++) {
		size_t at = (size_t)it->model * (size_t)s->n_freq + (size_t)k;
		double rc = 0.0;
		int status = point(it->fr, sys, s->omega[k], s->what, b, s->values + at * (size_t)s->width, &rc);
		if (s->rcond)
			s->rcond[at] = rc;
		if (status) {
			record_failure(s, index, k, status);
			return;
		}
	}
}

static void *worker(void *arg)
{
	Sweep *s = arg;
	PointBuffers b;
	int status = buffers_init(&b, s->models[0].ny, s->models[0].nu);
	for (int i; (i = take_item(s)) != -1;) {
		if (i == -2)
			continue;
		if (status)
			record_failure(s, i, s->items[i].first, status);
		else
			run_item(s, i, &b);
	}
	buffers_free(&b);
	return NULL;
}

/* Runs the workers while the calling thread makes the workspaces, then joins them; falls
 * back to the calling thread alone when no thread can be started. */
static void run_workers(Sweep *s, int threads)
{
	int failed = 0;   /* without the array, no worker: the calling thread does it all */
	pthread_t *ids = pni_storage_alloc((size_t)threads, sizeof *ids, &failed);
	int started = 0;
	for (int t = 1; ids && t < threads; t++)
		started += pthread_create(&ids[started], NULL, worker, s) == 0;
	make_workspaces(s);
	worker(s);
	for (int t = 0; t < started; t++)
		pthread_join(ids[t], NULL);
	pni_storage_free(ids);
}

/* Items: one per model when there are enough models to keep every thread busy, else
 * each model's frequencies cut into equal blocks (at least two items per thread). */
static int make_items(Sweep *s, int n_models, int threads, int dense)
{
	s->dense = dense;
	int blocks = dense || n_models >= 2 * threads ? 1 : (2 * threads + n_models - 1) / n_models;
	if (blocks > s->n_freq)
		blocks = s->n_freq > 0 ? s->n_freq : 1;
	s->n_items = n_models * blocks;
	int failed = 0;
	s->items = pni_storage_alloc((size_t)s->n_items, sizeof *s->items, &failed);
	if (failed)
		return PN_ENOMEM;
	for (int m = 0, i = 0; m < n_models; m++)
		for (int c = 0; c < blocks; c++, i++) {
			Item *it = &s->items[i];
			it->model = m;
			it->first = (int)((long long)s->n_freq * c / blocks);
			it->last = (int)((long long)s->n_freq * (c + 1) / blocks);
		}
	return PN_OK;
}

static void free_items(Sweep *s)
{
	for (int i = 0; s->items && i < s->n_items; i++)
		pn_fr_destroy(s->items[i].fr);
	pni_storage_free(s->items);
}

static int models_ok(int n_models, const pn_ss *models)
{
	if (n_models < 1 || models == NULL)
		return 0;
	for (int m = 0; m < n_models; m++)
		if (models[m].nu != models[0].nu || models[m].ny != models[0].ny)
			return 0;
	return 1;
}

int pn_sweep(int n_models, const pn_ss *models, int n_freq, const double *omega,
             const pn_sweep_opts *opts, double *values, double *rcond, int *bad_model,
             int *bad_freq)
{
	if (bad_model)
		*bad_model = -1;
	if (bad_freq)
		*bad_freq = -1;
	if (!models_ok(n_models, models) || n_freq < 0 || (n_freq > 0 && (!omega || !values))
	    || !opts || opts->threads < 1)
		return PN_EARG;
	Sweep s = {0};
	s.models = models;
	s.omega = omega;
	s.n_freq = n_freq;
	s.what = opts->what;
	s.width = pn_sweep_width(opts->what, models[0].ny, models[0].nu);
	s.values = values;
	s.rcond = rcond;
	s.bad_item = -1;
	if (s.width < 0)
		return PN_EARG;
	if (n_freq == 0)
		return PN_OK;
	int threads = opts->dense ? 1 : opts->threads;
	int status = make_items(&s, n_models, threads, opts->dense);
	if (status == PN_OK) {
		pthread_mutex_init(&s.lock, NULL);
		pthread_cond_init(&s.made_more, NULL);
		run_workers(&s, threads < s.n_items ? threads : s.n_items);
		pthread_cond_destroy(&s.made_more);
		pthread_mutex_destroy(&s.lock);
		status = s.bad_item >= 0 ? s.bad_status : PN_OK;
	}
	if (status && s.bad_item >= 0 && s.items) {
		if (bad_model)
			*bad_model = s.items[s.bad_item].model;
		if (bad_freq)
			*bad_freq = s.bad_freq;
	}
	free_items(&s);
	return status;
}

/* ---- peak gain --------------------------------------------------------------------------- */

#define PEAK_XTOL 1e-10

typedef struct {
	pn_fr *fr;
	int ny, nu, out, in;
	PointBuffers b;
	double bad_omega;
} Gain;

static int gain_at(Gain *g, double omega, double *gain)
{
	int status = pn_fr_eval(g->fr, omega, g->b.G, NULL);
	if (status) {
		g->bad_omega = omega;
		return status;
	}
	if (g->out < 0)
		return pn_sigma_max(g->ny, g->nu, g->b.G, gain, g->b.work);
	size_t at = (size_t)g->out + (size_t)g->ny * (size_t)g->in;
	*gain = hypot(g->b.G[2 * at], g->b.G[2 * at + 1]);
	return PN_OK;
}

/* Maximum of the gain on [lo, hi] around the grid value (mid, g_mid), by golden section:
 * on log ω when lo > 0, else on ω. */
static int refine(Gain *g, double lo, double mid, double g_mid, double hi, double *w_best,
                  double *g_best)
{
	const double ratio = 0.6180339887498948482;
	int logs = lo > 0.0;
	double a = logs ? log(lo) : lo, b = logs ? log(hi) : hi;
	double tol = PEAK_XTOL * (logs ? 1.0 : fmax(fabs(hi), 1e-300));
	double c = b - ratio * (b - a), d = a + ratio * (b - a), fc, fd;
	*w_best = mid;
	*g_best = g_mid;
	int status = gain_at(g, logs ? exp(c) : c, &fc);
	if (!status)
		status = gain_at(g, logs ? exp(d) : d, &fd);
	while (!status && b - a > tol) {
		if (fc > fd) {
			b = d;
			d = c;
			fd = fc;
			c = b - ratio * (b - a);
			status = gain_at(g, logs ? exp(c) : c, &fc);
		} else {
			a = c;
			c = d;
			fc = fd;
			d = a + ratio * (b - a);
			status = gain_at(g, logs ? exp(d) : d, &fd);
		}
	}
	if (status)
		return status;
	double x = fc > fd ? c : d, f = fc > fd ? fc : fd;
	if (f > *g_best) {
		*w_best = logs ? exp(x) : x;
		*g_best = f;
	}
	return PN_OK;
}

static int by_value(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

/* Damping below which a pole counts as undamped: far above the rounding of dgeev's Re λ
 * (eps ‖A‖ / |λ|, about 1e-11 for the paper's models), far below any structure's damping. */
#define UNDAMPED 1e-10

/* The grid plus Im λ of the poles strictly inside it, sorted; *count receives the size. An
 * undamped pole inside the band makes the peak unbounded: PN_EPOLE, *bad_omega = Im λ. */
static int augmented_grid(const pn_ss *sys, int n, const double *omega, double *grid, int *count,
                          double *bad_omega)
{
	int nx = sys->nx, m = n, undamped = 0;
	memcpy(grid, omega, sizeof(double) * (size_t)n);
	if (nx > 0) {
		int failed = 0;
		double *a = pni_storage_alloc((size_t)nx * (size_t)nx, sizeof(double), &failed);
		double *w = pni_storage_alloc(2 * (size_t)nx, sizeof(double), &failed);
		int status = failed ? PN_ENOMEM : PN_OK;
		if (!status) {
			memcpy(a, sys->A, sizeof(double) * (size_t)nx * (size_t)nx);
			status = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', nx, a, nx, w, w + nx, NULL, 1,
			                       NULL, 1) ? PN_ELAPACK : PN_OK;
		}
		for (int j = 0; !status && j < nx; j++) {
			if (!(w[nx + j] > omega[0] && w[nx + j] < omega[n - 1]))
				continue;
			grid[m++] = w[nx + j];
			if (fabs(w[j]) <= UNDAMPED * hypot(w[j], w[nx + j]) && (!undamped || w[nx + j] < *bad_omega)) {
				*bad_omega = w[nx + j];   /* the lowest, whatever order dgeev chose */
				undamped = 1;
			}
		}
		if (!status && undamped)
			status = PN_EPOLE;
		pni_storage_free(a);
		pni_storage_free(w);
		if (status)
			return status;
	}
	qsort(grid, (size_t)m, sizeof *grid, by_value);
	*count = m;
	return PN_OK;
}

static int peak_of(Gain *g, int n, const double *grid, double *gains, double *w_peak,
                   double *g_peak)
{
	int status = PN_OK;
	for (int k = 0; !status && k < n; k++)
		status = gain_at(g, grid[k], &gains[k]);
	int best = 0;
	for (int k = 1; !status && k < n; k++)
		best = gains[k] > gains[best] ? k : best;
	*w_peak = status ? 0.0 : grid[best];
	*g_peak = status ? 0.0 : gains[best];
	for (int k = 1; !status && k + 1 < n; k++) {
		if (!(gains[k] >= gains[k - 1] && gains[k] >= gains[k + 1]))
			continue;
		double w, v;
		status = refine(g, grid[k - 1], grid[k], gains[k], grid[k + 1], &w, &v);
		if (!status && v > *g_peak) {
			*w_peak = w;
			*g_peak = v;
		}
	}
	return status;
}

typedef struct {       /* one model's peak search */
	Gain g;
	double *grid, *gains;
	int n, status;
	double w_peak, g_peak;
} PeakJob;

typedef struct {
	PeakJob *jobs;
	int n_jobs, next;
	pthread_mutex_t lock;
} PeakQueue;

static void *peak_worker(void *arg)
{
	PeakQueue *q = arg;
	for (;;) {
		pthread_mutex_lock(&q->lock);
		int i = q->next < q->n_jobs ? q->next++ : -1;
		pthread_mutex_unlock(&q->lock);
		if (i < 0)
			return NULL;
		PeakJob *j = &q->jobs[i];
		if (!j->status)
			j->status = peak_of(&j->g, j->n, j->grid, j->gains, &j->w_peak, &j->g_peak);
	}
}

/* Everything that calls LAPACK (pn_fr_create, dgeev for the poles) on this thread. */
static int peak_job_init(PeakJob *j, const pn_ss *sys, int n, const double *omega, int out,
                         int in)
{
	memset(j, 0, sizeof *j);
	j->g = (Gain){NULL, sys->ny, sys->nu, out, in, {NULL, NULL}, 0.0};
	int failed = 0;
	j->grid = pni_storage_alloc((size_t)(n + sys->nx), sizeof(double), &failed);
	j->gains = pni_storage_alloc((size_t)(n + sys->nx), sizeof(double), &failed);
	int status = failed ? PN_ENOMEM : buffers_init(&j->g.b, sys->ny, sys->nu);
	if (!status)   /* one channel: accurate by itself, on the direct path alone (portnet.h) */
		status = pn_fr_create_path(&j->g.fr, sys, out >= 0 ? PN_FR_PATH_DIRECT : PN_FR_PATH_AUTO);
	if (!status)
		status = augmented_grid(sys, n, omega, j->grid, &j->n, &j->g.bad_omega);
	return status;
}

static void peak_job_free(PeakJob *j)
{
	pn_fr_destroy(j->g.fr);
	buffers_free(&j->g.b);
	pni_storage_free(j->grid);
	pni_storage_free(j->gains);
}

static int peak_args_ok(int n_models, const pn_ss *models, int n, const double *omega,
                        int out, int in, int threads)
{
	if (!models_ok(n_models, models) || n < 1 || !omega || threads < 1
	    || (out >= 0) != (in >= 0) || out >= models[0].ny || in >= models[0].nu
	    || models[0].ny < 1 || models[0].nu < 1)
		return 0;
	for (int k = 1; k < n; k++)
		if (!(omega[k] > omega[k - 1]))
			return 0;
	return 1;
}

int pn_sweep_peak(int n_models, const pn_ss *models, int n_freq, const double *omega,
                  const pn_sweep_peak_opts *opts, double *w_peak, double *g_peak, int *bad_model,
                  double *bad_omega)
{
	if (bad_model)
		*bad_model = -1;
	if (bad_omega)
		*bad_omega = 0.0;
	if (!opts || !peak_args_ok(n_models, models, n_freq, omega, opts->out, opts->in, opts->threads)
	    || !w_peak || !g_peak)
		return PN_EARG;
	int out = opts->out, in = opts->in, threads = opts->threads;
	int failed = 0;
	PeakQueue q = {pni_storage_alloc((size_t)n_models, sizeof(PeakJob), &failed), n_models, 0,
	               PTHREAD_MUTEX_INITIALIZER};
	if (failed)
		return PN_ENOMEM;
	for (int m = 0; m < n_models; m++)
		q.jobs[m].status = peak_job_init(&q.jobs[m], &models[m], n_freq, omega, out, in);
	int started = 0, nt = threads < n_models ? threads : n_models;
	pthread_t *ids = pni_storage_alloc((size_t)nt, sizeof *ids, &failed);   /* NULL: no worker */
	for (int t = 1; ids && t < nt; t++)
		started += pthread_create(&ids[started], NULL, peak_worker, &q) == 0;
	peak_worker(&q);
	for (int t = 0; t < started; t++)
		pthread_join(ids[t], NULL);
	pni_storage_free(ids);
	int status = PN_OK;
	for (int m = 0; m < n_models; m++) {
		PeakJob *j = &q.jobs[m];
		if (j->status && !status) {
			status = j->status;
			if (bad_model)
				*bad_model = m;
			if (bad_omega)
				*bad_omega = j->g.bad_omega;
		}
		w_peak[m] = j->w_peak;
		g_peak[m] = j->g_peak;
		peak_job_free(j);
	}
	pthread_mutex_destroy(&q.lock);
	pni_storage_free(q.jobs);
	return status;
}
