/* worst_band.c — `portnet worst` between and beyond the grid (worst.h; docs/ROBUST.md, Between
 * grid frequencies): the band's worst attained gain, found where the grid cannot see it, and,
 * with --refine, extra rows where it matters.
 *
 * A lower bound holds at the frequency where it is attained, and the band maximum of the lower
 * bound is a maximum over frequency too, so it is searched for, not sampled: every local
 * maximum of the grid's lower bound (up to WORST_PEAKS, the highest) is refined by Brent's
 * method in log-frequency between its neighbours (pn_extremum_max), and so is the gain around each
 * lightly damped resonance of the nominal model and of the model at the worst delta found
 * (the poles of the LFR closed there: lfr_close_modes), which a grid steps over when a mode is
 * narrower than its spacing. The upper bound holds only at the frequencies where it was
 * certified; --refine adds rows where the bounds disagree most (the log-midpoints of the grid
 * intervals whose ends have the largest upper / lower) and at the refined points, each with its
 * own certified upper bound. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "lfr_close.h"
#include "worst.h"

enum { WORST_PEAKS = 8, WORST_POLES = 4, WORST_GAPS = 8, WORST_EVALS = 60 };
#define WORST_XTOL 1e-10          /* the refined frequency's bracket, relative (extremum.c) */
#define WORST_POLE_DAMPING 0.3    /* resonances more damped than this are no narrow peaks */

static void row_copy(int k, WorstRow *to, const WorstRow *from)
{
	double *d = to->delta;
	*to = *from;
	to->delta = d;
	memcpy(d, from->delta, sizeof *d * (size_t)k);
}

typedef struct {
	Worst *w;
	WorstRow t, *best;           /* the last probe, and the highest seen */
} BandProbe;

/* The lower bound at hz (lower only), warm from the best point so far; kept in best if higher
 * (the callback of pn_extremum_max). */
static int probe(void *ctx, double hz, double *value)
{
	BandProbe *p = ctx;
	if (worst_at(p->w, hz, p->best->lower >= 0 ? p->best->delta : NULL, 0, &p->t))
		return PN_EPOLE;
	if (p->t.lower > p->best->lower)
		row_copy(p->w->k, p->best, &p->t);
	*value = p->t.lower;
	return 0;
}

/* The maximum of the lower bound over [hz[0], hz[n-1]] from its samples value[] there (hz
 * ascending), every local maximum refined by Brent's method in log-frequency
 * (pn_extremum_max); best (delta allocated, lower -1 or a point already found) receives the
 * highest point seen if higher than it is. */
static int refine(Worst *w, int n, const double *hz, const double *value, WorstRow *best)
{
	BandProbe p = {w, {0, 0, 0, 0, NULL}, best};
	p.t.delta = malloc(sizeof *p.t.delta * (size_t)w->k + 1);
	if (!p.t.delta)
		die("out of memory");
	pn_extremum_opts o = {1, 1, WORST_XTOL, WORST_EVALS};
	double work, x, f;
	int status = pn_extremum_max(probe, &p, &o, n, hz, value, &work, &x, &f, NULL) ? -1 : 0;
	free(p.t.delta);
	return status;
}

static int ascending(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* The samples of refine() at hz[] (n, sorted here), probed. */
static int refine_points(Worst *w, int n, double *hz, WorstRow *best)
{
	qsort(hz, (size_t)n, sizeof *hz, ascending);
	double *value = malloc(sizeof *value * (size_t)n + 1);
	if (!value)
		die("out of memory");
	BandProbe p = {w, {0, 0, 0, 0, NULL}, best};
	p.t.delta = malloc(sizeof *p.t.delta * (size_t)w->k + 1);
	if (!p.t.delta)
		die("out of memory");
	int status = 0;
	for (int i = 0; !status && i < n; i++)
		status = probe(&p, hz[i], &value[i]) ? -1 : 0;
	free(p.t.delta);
	if (!status)
		status = refine(w, n, hz, value, best);
	free(value);
	return status;
}

/* Indices of the up to max highest local maxima of the grid's lower bound (edges included). */
static int grid_peaks(const WorstRow *rows, int n, int *picked, int max)
{
	int n_picked = 0;
	for (int i = 0; i < n; i++) {
		if ((i > 0 && rows[i].lower < rows[i - 1].lower) || (i + 1 < n && rows[i].lower < rows[i + 1].lower))
			continue;
		int slot = n_picked < max ? n_picked++ : -1;
		if (slot < 0) {
			int weakest = 0;
			for (int s = 1; s < max; s++)
				weakest = rows[picked[s]].lower < rows[picked[weakest]].lower ? s : weakest;
			if (rows[i].lower > rows[picked[weakest]].lower)
				slot = weakest;
		}
		if (slot >= 0)
			picked[slot] = i;
	}
	return n_picked;
}

/* Appends a row (delta from the caller's storage) to extra when there is room. */
static void keep_extra(int k, WorstBandExtra *x, const WorstRow *r)
{
	if (x && x->n < x->cap && r->lower >= 0)
		row_copy(k, &x->rows[x->n++], r);
}

/* The resonances of the LFR closed at delta (per block) in [f_lo, f_hi], lightly damped: each
 * probed at its damped frequency, the WORST_POLES highest sampled at their own scale
 * (pn_resonance_points: up to 4 half-power half-widths each side) and refined. */
static int around_poles(Worst *w, const double *delta, double f_lo, double f_hi, WorstRow *best, WorstBandExtra *x)
{
	const Lfr *l = w->l;
	int nx = l->sys.nx, count = 0, status = 0;
	pn_mode *modes = malloc(sizeof *modes * (size_t)nx + 1);
	double *dc = malloc(sizeof *dc * (size_t)(l->nd + 1)), *hz = malloc(sizeof *hz * (size_t)nx + 1);
	double *half = malloc(sizeof *half * (size_t)nx + 1), *at = malloc(sizeof *at * (size_t)nx + 1);
	WorstRow t = {0}, local = {0};
	t.delta = malloc(sizeof *t.delta * (size_t)w->k + 1);
	local.delta = malloc(sizeof *local.delta * (size_t)w->k + 1);
	if (!modes || !dc || !hz || !half || !at || !t.delta || !local.delta)
		die("out of memory");
	lfr_expand_delta(l, delta, dc);
	if (lfr_close_modes(l, dc, modes, &count))
		count = 0;   /* no model there (a singular point): no resonances to look at */
	int n = 0;
	for (int i = 0; i < count; i++) {
		double f = modes[i].im / (2 * PN_PI);
		if (f >= f_lo && f <= f_hi && modes[i].damping > 0 && modes[i].damping < WORST_POLE_DAMPING) {
			hz[n] = f, half[n] = -modes[i].re / (2 * PN_PI);   /* the half-power half-width, Hz */
			n++;
		}
	}
	for (int i = 0; !status && i < n; i++) {
		status = worst_at(w, hz[i], delta, 0, &t);
		at[i] = t.lower;
		if (!status && t.lower > best->lower)
			row_copy(w->k, best, &t);
	}
	for (int p = 0; !status && p < WORST_POLES && p < n; p++) {
		int top = 0;
		for (int i = 1; i < n; i++)
			top = at[i] > at[top] ? i : top;
		if (at[top] < 0)
			break;
		at[top] = -1;
		double pts[PN_RESONANCE_POINTS];
		int n_pts = pn_resonance_points(hz[top], half[top], f_lo, f_hi, pts);
		local.lower = -1;
		if (n_pts >= 2)
			status = refine_points(w, n_pts, pts, &local);
		if (!status && local.lower > best->lower)
			row_copy(w->k, best, &local);
		if (!status)
			keep_extra(w->k, x, &local);
	}
	free(modes);
	free(dc);
	free(hz);
	free(half);
	free(at);
	free(t.delta);
	free(local.delta);
	return status;
}

/* The log-midpoints of the WORST_GAPS grid intervals whose ends disagree most. */
static int at_gaps(Worst *w, const WorstRow *rows, int n, WorstBandExtra *x)
{
	double *gap = malloc(sizeof *gap * (size_t)n + 1);
	WorstRow t = {0};
	t.delta = malloc(sizeof *t.delta * (size_t)w->k + 1);
	if (!gap || !t.delta)
		die("out of memory");
	for (int i = 0; i + 1 < n; i++) {
		double a = rows[i].upper / rows[i].lower, b = rows[i + 1].upper / rows[i + 1].lower;
		gap[i] = isnan(a) || isnan(b) ? 0 : fmax(a, b);   /* inf: the widest */
	}
	int status = 0;
	for (int p = 0; !status && p < WORST_GAPS && n > 1; p++) {
		int top = 0;
		for (int i = 1; i + 1 < n; i++)
			top = gap[i] > gap[top] ? i : top;
		if (!(gap[top] > 1 + WORST_RETRY))
			break;
		gap[top] = 0;
		status = worst_at(w, sqrt(rows[top].hz * rows[top + 1].hz), rows[top].delta, 0, &t);
		if (!status)
			keep_extra(w->k, x, &t);
	}
	free(gap);
	free(t.delta);
	return status;
}

/* 1 when hz is one of rows' frequencies (to 1e-9 relative). */
static int seen(const WorstRow *rows, int n, double hz)
{
	for (int i = 0; i < n; i++)
		if (fabs(rows[i].hz - hz) <= 1e-9 * hz)
			return 1;
	return 0;
}

/* Drops the added rows that repeat a grid frequency or an earlier added one (the resonances
 * of modes the block does not see all refine to the same point). */
static void unique(int k, const WorstRow *rows, int n, WorstBandExtra *x)
{
	int m = 0;
	for (int i = 0; i < x->n; i++)
		if (!seen(rows, n, x->rows[i].hz) && !seen(x->rows, m, x->rows[i].hz))
			row_copy(k, &x->rows[m++], &x->rows[i]);
	x->n = m;
}

int worst_band(Worst *w, const WorstRow *rows, int n, WorstBandExtra *x, WorstBand *band)
{
	int k = w->k, picked[WORST_PEAKS], status = 0;
	WorstRow *best = &band->worst, local = {0};
	local.delta = malloc(sizeof *local.delta * (size_t)k + 1);
	if (!local.delta)
		die("out of memory");
	best->lower = -1;
	for (int i = 0; i < n; i++)
		if (rows[i].lower > best->lower)
			row_copy(k, best, &rows[i]);
	band->grid_hz = best->hz;
	int n_peaks = k ? grid_peaks(rows, n, picked, WORST_PEAKS) : 0;
	for (int p = 0; !status && p < n_peaks; p++) {
		int i = picked[p];
		int a = i > 0 ? i - 1 : i, b = i + 1 < n ? i + 1 : i;
		double hz[3], value[3];
		for (int j = a; j <= b; j++)
			hz[j - a] = rows[j].hz, value[j - a] = rows[j].lower;
		local.lower = -1;
		row_copy(k, &local, &rows[i]);
		if (b > a)
			status = refine(w, b - a + 1, hz, value, &local);
		if (!status && local.lower > best->lower)
			row_copy(k, best, &local);
		if (!status && local.lower > rows[i].lower)
			keep_extra(k, x, &local);
	}
	double f_lo = rows[0].hz, f_hi = rows[n - 1].hz;
	if (!status && k)
		status = around_poles(w, w->nominal_delta, f_lo, f_hi, best, x);
	if (!status && k) {
		memcpy(local.delta, best->delta, sizeof *local.delta * (size_t)k);
		status = around_poles(w, local.delta, f_lo, f_hi, best, x);
	}
	if (!status && k && x)
		status = at_gaps(w, rows, n, x);
	if (!status && x)
		unique(k, rows, n, x);
	for (int i = 0; !status && x && i < x->n; i++)   /* the added rows' own certified bounds */
		if (w->n_mu && worst_at(w, x->rows[i].hz, x->rows[i].delta, 1, &x->rows[i]))
			status = -1;
	free(local.delta);
	return status;
}
