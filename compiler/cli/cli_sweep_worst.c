/* cli_sweep_worst.c — `sweep --peak --vary P=... --worst`: the value of P at which the peak
 * gain over the band is largest, found between the steps rather than sampled at them.
 *
 * The function searched is g(P) = the refined peak gain of the model compiled at P
 * (pn_sweep_peak on one model). It is smooth in P except where two modes cross in frequency,
 * where their resonances meet and g can have a narrow bump the steps step over. So:
 *   1. the modes of the step models are followed from step to step (pn_campbell_step, by
 *      eigenvector correlation); where two tracks inside the band swap order between steps,
 *      they cross: the crossing P is solved by regula falsi on the difference of their damped
 *      frequencies, the model compiled at each trial P, and its resolving points (width in P:
 *      the larger half-width |Re lambda| over the rate at which the frequencies part) are
 *      added to the steps (pn_resonance_points);
 *   2. every local maximum of the samples is refined by Brent's method (pn_extremum_max), the
 *      model compiled at every trial P; a range edge is said to be one.
 * The accuracy is that of pn_extremum_max (docs/ANALYSES.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"

static const double two_pi = 6.283185307179586476925286766559;

enum { CROSSING_STEPS = 30, WORST_MAX_EVALS = 200 };
#define WORST_XTOL 1e-11          /* relative to the largest |P| of the range (extremum.c) */
#define CROSSING_TOL 1e-12        /* relative width of the bracket at which a crossing is taken */

typedef struct {
	const SweepJob *job;
	Diag *diag;
	const double *omega;          /* the job's grid, rad/s */
	double unit;                  /* SI per declared unit of P */
	double last_hz;               /* the peak frequency of the last evaluation */
} Search;

static double unit_of(const Vary *v)
{
	for (int k = 0; k < v->n; k++)
		if (v->declared[k] != 0)
			return v->si[k] / v->declared[k];
	return 1;
}

/* The job's subsystem (IN -> OUT, or the channel) of the model compiled at P (SI), on a
 * scratch arena the caller frees. */
static int system_at(Search *s, Arena *scratch, double p, pn_ss *sys)
{
	const SweepJob *job = s->job;
	double declared = p / s->unit;
	Vary one = *job->vary;
	one.n = 1;
	one.si = &p;
	one.declared = &declared;
	Netlist net;
	Model m;
	if (analysis_compile_step(scratch, s->diag, job->file, job->opt, &one, 0, &net, &m))
		return -1;
	const SignalGroup *in = analysis_group(s->diag, job->locs.from, "input", job->from, m.inputs, m.n_inputs);
	const SignalGroup *out = analysis_group(s->diag, job->locs.to, "output", job->to, m.outputs, m.n_outputs);
	int ci = job->channel_in, co = job->channel_out, status = -1;
	if (in && out)
		status = analysis_subsystem(&m.sys, in->offset + (ci ? ci - 1 : 0), ci ? 1 : in->count,
		                            out->offset + (co ? co - 1 : 0), co ? 1 : out->count, sys) ? -1 : 0;
	model_free(&m);
	return status;
}

/* g(P): the refined peak gain over the band (the callback of pn_extremum_max). */
static int peak_at(void *ctx, double p, double *gain)
{
	Search *s = ctx;
	Arena scratch;
	pn_ss sys = {0};
	arena_init(&scratch);
	int status = system_at(s, &scratch, p, &sys);
	if (!status) {
		int channel = s->job->channel_in ? 0 : -1, bad_model;
		double w, bad_omega;
		pn_sweep_peak_opts po = {channel, channel, 1};
		int st = pn_sweep_peak(1, &sys, s->job->freq.n, s->omega, &po, &w, gain, &bad_model, &bad_omega);
		if (st)
			diag_error(s->diag, s->job->locs.freq ? s->job->locs.freq : s->job->locs.block,
			           "--worst: the peak at %s = %.12g: %s (at %.12e Hz)", s->job->vary->name, p / s->unit,
			           pn_strerror(st), bad_omega / two_pi);
		s->last_hz = w / two_pi;
		status = st ? -1 : 0;
	}
	pn_ss_destroy(&sys);
	arena_free(&scratch);
	return status;
}

/* ---- crossings of tracked modes ------------------------------------------------------------ */

typedef struct {                 /* one mode at one step, on its track */
	int track;
	double im, decay;            /* rad/s */
} TrackPoint;

struct SweepTracks {
	TrackPoint *points;          /* nx per step: step k's at points[k nx], count[k] of them */
	int *count;
	int nx;
	int status;                  /* the first failure, after which no step is followed */
	pn_campbell *cb;             /* the tracking workspace and its output */
	pn_campbell_point *pts;
};

void cli_sweep_worst_tracks_free(SweepTracks *t)
{
	if (!t)
		return;
	pn_campbell_destroy(t->cb);
	free(t->pts);
	free(t->points);
	free(t->count);
	free(t);
}

/* Step k's oscillatory modes, each on its track (eigenvector correlation). */
void cli_sweep_worst_follow(SweepTracks **tp, int n_steps, int k, const pn_ss *step)
{
	SweepTracks *t = *tp;
	if (!t) {
		int nx = step->nx;
		t = *tp = calloc(1, sizeof *t);
		if (!t)
			die("out of memory");
		t->nx = nx;
		t->pts = malloc(sizeof *t->pts * (size_t)(nx + 1));
		t->points = malloc(sizeof *t->points * (size_t)n_steps * (size_t)(nx + 1));
		t->count = calloc((size_t)n_steps, sizeof *t->count);
		t->status = t->pts && t->points && t->count ? pn_campbell_create(&t->cb, nx) : PN_ENOMEM;
	}
	int count, nx = t->nx;
	if (t->status || (t->status = pn_campbell_step(t->cb, step, 0, NULL, t->pts, &count)))
		return;
	for (int i = 0; i < count; i++)
		if (t->pts[i].mode.im > 0)
			t->points[(size_t)k * nx + t->count[k]++] = (TrackPoint){t->pts[i].track, t->pts[i].mode.im, fabs(t->pts[i].mode.re)};
}

/* Track `track`'s point at step k, or NULL. */
static const TrackPoint *on_track(const SweepTracks *t, int k, int track)
{
	for (int i = 0; i < t->count[k]; i++)
		if (t->points[(size_t)k * t->nx + i].track == track)
			return &t->points[(size_t)k * t->nx + i];
	return NULL;
}

/* d(P) = Im lambda_a - Im lambda_b at P, each mode the one nearest its track's value
 * interpolated from the bracketing steps (a and b distinct modes). */
static int difference_at(Search *s, double p, double near_a, double near_b, double *d, double *decay)
{
	Arena scratch;
	pn_ss sys = {0};
	arena_init(&scratch);
	int status = system_at(s, &scratch, p, &sys), count = 0;
	pn_mode *modes = status ? NULL : arena_alloc(&scratch, sizeof *modes * (size_t)(sys.nx + 1));
	if (!status)
		status = pn_modes(&sys, modes, &count) ? -1 : 0;
	int a = -1, b = -1;
	for (int i = 0; !status && i < count; i++)
		if (modes[i].im > 0 && (a < 0 || fabs(modes[i].im - near_a) < fabs(modes[a].im - near_a)))
			a = i;
	for (int i = 0; !status && i < count; i++)
		if (i != a && modes[i].im > 0 && (b < 0 || fabs(modes[i].im - near_b) < fabs(modes[b].im - near_b)))
			b = i;
	if (!status && (a < 0 || b < 0))
		status = -1;
	if (!status) {
		*d = modes[a].im - modes[b].im;
		*decay = fmax(fabs(modes[a].re), fabs(modes[b].re));
	}
	pn_ss_destroy(&sys);
	arena_free(&scratch);
	return status;
}

/* The crossing of tracks a, b between steps k and k + 1 (their order swaps there), by the
 * Illinois variant of regula falsi; its centre and width in P. */
static int solve_crossing(Search *s, int k, TrackPoint a0, TrackPoint a1, TrackPoint b0, TrackPoint b1, double *at,
                          double *width)
{
	const double *p = s->job->vary->si;
	double lo = p[k], hi = p[k + 1], d_lo = a0.im - b0.im, d_hi = a1.im - b1.im;
	double decay = fmax(fmax(a0.decay, a1.decay), fmax(b0.decay, b1.decay)), x = lo;
	for (int it = 0, side = 0; it < CROSSING_STEPS && fabs(hi - lo) > CROSSING_TOL * fmax(fabs(lo), fabs(hi)); it++) {
		x = lo - d_lo * (hi - lo) / (d_hi - d_lo);
		double t = (x - p[k]) / (p[k + 1] - p[k]), d;
		if (difference_at(s, x, a0.im + t * (a1.im - a0.im), b0.im + t * (b1.im - b0.im), &d, &decay))
			return -1;
		if (d == 0)
			break;
		if ((d < 0) == (d_lo < 0)) {
			lo = x, d_lo = d;
			if (side == -1)
				d_hi /= 2;
			side = -1;
		} else {
			hi = x, d_hi = d;
			if (side == 1)
				d_lo /= 2;
			side = 1;
		}
	}
	double rate = fabs((a1.im - b1.im) - (a0.im - b0.im)) / fabs(p[k + 1] - p[k]);   /* d(d)/dP */
	*at = x;
	*width = rate > 0 ? decay / rate : fabs(p[k + 1] - p[k]) / 8;
	return 0;
}

typedef struct {
	double *p, *g;
	int n, cap;
} Samples;

static void add_sample(Samples *sm, double p, double g)
{
	if (sm->n == sm->cap) {
		sm->cap = 2 * sm->cap + 16;
		sm->p = realloc(sm->p, sizeof(double) * (size_t)sm->cap);
		sm->g = realloc(sm->g, sizeof(double) * (size_t)sm->cap);
		if (!sm->p || !sm->g)
			die("out of memory");
	}
	sm->p[sm->n] = p;
	sm->g[sm->n++] = g;
}

/* The resolving points of every crossing of two tracks inside the band, evaluated. */
static int add_crossings(Search *s, const SweepTracks *t, Samples *sm, int *n_crossings)
{
	const Vary *v = s->job->vary;
	double w_lo = s->omega[0], w_hi = s->omega[s->job->freq.n - 1];
	double p_lo = fmin(v->si[0], v->si[v->n - 1]), p_hi = fmax(v->si[0], v->si[v->n - 1]);
	int status = t->status ? -1 : 0;
	for (int k = 0; !status && k + 1 < v->n; k++)
		for (int i = 0; !status && i < t->count[k]; i++)
			for (int j = i + 1; !status && j < t->count[k]; j++) {
				const TrackPoint *a0 = &t->points[(size_t)k * t->nx + i], *b0 = &t->points[(size_t)k * t->nx + j];
				const TrackPoint *a1 = on_track(t, k + 1, a0->track), *b1 = on_track(t, k + 1, b0->track);
				if (!a1 || !b1 || !((a0->im - b0->im) * (a1->im - b1->im) < 0))
					continue;
				double mid = (a0->im + a1->im + b0->im + b1->im) / 4, at, width, pts[PN_RESONANCE_POINTS], g;
				if (mid < w_lo || mid > w_hi)
					continue;
				if ((status = solve_crossing(s, k, *a0, *a1, *b0, *b1, &at, &width)))
					break;
				int m = pn_resonance_points(at, width, p_lo, p_hi, pts);
				for (int q = 0; !status && q < m; q++)
					if (!(status = peak_at(s, pts[q], &g)))
						add_sample(sm, pts[q], g);
				++*n_crossings;
			}
	return status;
}

static int by_param(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

int cli_sweep_worst(const SweepJob *job, Arena *arena, Diag *diag, const SweepTracks *tracks, const double *omega,
                    const double *step_gain, SweepWorst *w)
{
	const Vary *v = job->vary;
	Search s = {job, diag, omega, unit_of(v), 0};
	Samples sm = {0};
	memset(w, 0, sizeof *w);
	for (int k = 0; k < v->n; k++)
		add_sample(&sm, v->si[k], step_gain[k]);
	int status = add_crossings(&s, tracks, &sm, &w->n_crossings);
	if (!status) {
		/* ascending in P, whichever way the steps went */
		double *pairs = arena_alloc(arena, sizeof(double) * 2 * (size_t)sm.n);
		for (int i = 0; i < sm.n; i++)
			pairs[2 * i] = sm.p[i], pairs[2 * i + 1] = sm.g[i];
		qsort(pairs, (size_t)sm.n, 2 * sizeof(double), by_param);
		for (int i = 0; i < sm.n; i++)
			sm.p[i] = pairs[2 * i], sm.g[i] = pairs[2 * i + 1];
		pn_extremum_opts o = {1, 0, WORST_XTOL, WORST_MAX_EVALS};
		double work[1];
		int st = pn_extremum_max(peak_at, &s, &o, sm.n, sm.p, sm.g, work, &w->param, &w->peak_gain, &w->where);
		if (st > 0 || st == PN_EARG)
			diag_error(diag, job->locs.block, "--worst: %s", pn_strerror(st));
		status = st ? -1 : 0;
	}
	double g;
	if (!status)   /* where the peak is, at the worst value */
		status = peak_at(&s, w->param, &g);
	w->peak_hz = s.last_hz;
	w->declared = w->param / s.unit;
	free(sm.p);
	free(sm.g);
	return status ? EXIT_MODEL : 0;
}
