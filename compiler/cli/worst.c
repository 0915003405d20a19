/* worst.c — the worst-case gain of one block of an LFR at one frequency (worst.h): an attained
 * lower bound by search on the cheap LFR evaluation, and the certified upper bound of the
 * runtime's mu kernel (docs/ROBUST.md, The worst case).
 *
 * The lower bound: M(jw) once (lfr_eval_m), then Fu(M, Delta) = M22 + M21 Delta (I - M11 Delta)^-1
 * M12 at each candidate delta (an nd x nd solve): the nominal point, the caller's warm point, the
 * vertices (all of them up to 2^6, else 64 drawn from a fixed sequence), 16 interior points, then
 * a pattern search (coordinate steps halved from 0.5 to 1e-2, clamped to the box) from the two
 * best, and from the better of them on from 5e-3 down to 1e-7. A probe of the band refinement
 * (lower only, warm from a neighbour's worst point) searches locally: from the better of the
 * nominal and the warm point, steps 0.05 to 1e-7.
 * The upper bound: pn_worst_gain_upper (the gain minimised directly), warm-started from the
 * last certificate, and cold too where the warm start came from a tight certificate and this
 * one is not; where that bound stays above the lower by more than WORST_RETRY and
 * w->mu_route is set (--refine), the mu route (pn_worst_gain_upper_mu: mu of the augmented problem at gamma just above the lower
 * bound, then higher), which does not stall where a parameter's worst value is interior. Both
 * are certified; the smaller is kept. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "worst.h"

enum { WORST_VERTICES_ALL = 6, WORST_VERTICES = 64, WORST_INTERIOR = 16, WORST_STARTS = 2, WORST_SWEEPS = 4,
       WORST_BISECT = 2 };

static double uniform(Worst *w)   /* [0, 1), a fixed LCG: every run draws the same points */
{
	w->seed = w->seed * 6364136223846793005ull + 1442695040888963407ull;
	return (double)(w->seed >> 11) / 9007199254740992.0;
}

double worst_gain(Worst *w, const double *delta)
{
	w->evals++;
	lfr_expand_delta(w->l, delta, w->dc);
	if (lfr_eval_fu(w->l, w->m, w->dc, w->row0, w->rows, w->col0, w->cols, w->g))
		return -1;
	if (w->rows == 1 && w->cols == 1)
		return cabs(w->g[0]);
	double s;
	if (pn_sigma_max(w->rows, w->cols, (const double *)w->g, &s, w->work))
		return -1;
	return s;
}

/* Coordinate pattern search from x (gain gx), steps halved from `from` down to `to`, at most
 * WORST_SWEEPS improving sweeps at one step (a ridge the coordinates cross obliquely would
 * otherwise be crept along at the finest step, thousands of sweeps). */
static double pattern_search(Worst *w, double *x, double gx, double from, double to)
{
	double *t = malloc(sizeof *t * (size_t)w->k + 1);
	if (!t)
		die("out of memory");
	int sweeps = 0;
	for (double step = from; step >= to;) {
		int improved = 0;
		for (int i = 0; i < w->k; i++)
			for (int s = -1; s <= 1; s += 2) {
				memcpy(t, x, sizeof *t * (size_t)w->k);
				t[i] = fmin(1, fmax(-1, x[i] + s * step));
				if (t[i] == x[i])
					continue;
				double g = worst_gain(w, t);
				if (g > gx) {
					gx = g;
					x[i] = t[i];
					improved = 1;
				}
			}
		if (!improved || ++sweeps >= WORST_SWEEPS)
			step /= 2, sweeps = 0;
	}
	free(t);
	return gx;
}

/* Candidate c of the search (0 past the last, -1 for none at c): the nominal point, the warm
 * one, vertices, interior points. */
static int candidate(Worst *w, int c, const double *warm, double *x)
{
	int k = w->k, n_vertices = k <= WORST_VERTICES_ALL ? 1 << k : WORST_VERTICES;
	if (c == 0)
		memcpy(x, w->nominal_delta, sizeof *x * (size_t)k);
	else if (c == 1) {
		if (!warm)
			return -1;
		memcpy(x, warm, sizeof *x * (size_t)k);
	}
	else if (c - 2 < n_vertices)
		for (int b = 0; b < k; b++)
			x[b] = k <= WORST_VERTICES_ALL ? (((c - 2) >> b & 1) ? 1 : -1) : (uniform(w) < 0.5 ? -1 : 1);
	else if (c - 2 - n_vertices < WORST_INTERIOR)
		for (int b = 0; b < k; b++)
			x[b] = 2 * uniform(w) - 1;
	else
		return 0;
	return 1;
}

/* A local search from warm (the refinement's probes, a neighbour's worst point at hand): the
 * nominal point and warm, then the pattern search from the better, steps 0.05 to 1e-7. */
static void search_local(Worst *w, const double *warm, double *lower, double *at)
{
	double g0 = worst_gain(w, w->nominal_delta), g1 = worst_gain(w, warm);
	memcpy(at, g1 >= g0 ? warm : w->nominal_delta, sizeof *at * (size_t)w->k);
	*lower = pattern_search(w, at, g1 >= g0 ? g1 : g0, 0.05, 1e-7);
}

/* The worst gain found at the current M(jw) into *lower, attained at at[] (k). */
static void search(Worst *w, const double *warm, double *lower, double *at)
{
	int k = w->k, n_starts = 0;
	double start_gain[WORST_STARTS];
	double *starts = malloc(sizeof *starts * (size_t)(k * WORST_STARTS) + 1), *x = malloc(sizeof *x * (size_t)k + 1);
	if (!starts || !x)
		die("out of memory");
	*lower = -1;
	for (int c = 0, more; (more = candidate(w, c, warm, x)); c++) {
		if (more < 0)
			continue;
		double g = worst_gain(w, x);
		int slot = n_starts < WORST_STARTS ? n_starts++ : -1;
		if (slot < 0) {   /* replace the weakest start if this one is better */
			int weakest = 0;
			for (int s = 1; s < WORST_STARTS; s++)
				weakest = start_gain[s] < start_gain[weakest] ? s : weakest;
			if (g > start_gain[weakest])
				slot = weakest;
		}
		if (slot >= 0) {
			start_gain[slot] = g;
			memcpy(starts + (size_t)slot * k, x, sizeof *x * (size_t)k);
		}
	}
	for (int s = 0; s < n_starts; s++) {
		double *p = starts + (size_t)s * k;
		double g = k ? pattern_search(w, p, start_gain[s], 0.5, 1e-2) : start_gain[s];
		if (g > *lower) {
			*lower = g;
			memcpy(at, p, sizeof *at * (size_t)k);
		}
	}
	if (k)   /* the best one, finer */
		*lower = pattern_search(w, at, *lower, 5e-3, 1e-7);
	free(starts);
	free(x);
}

/* M restricted to the delta channels and the block asked for, as pn_worst_gain_upper takes it
 * (interleaved, column-major, leading dimension nd + rows). */
static void select_m(Worst *w)
{
	int nd = w->l->nd, ld = w->l->sys.ny, rows = nd + w->rows, cols = nd + w->cols;
	for (int j = 0; j < cols; j++) {
		int jj = j < nd ? j : nd + w->col0 + (j - nd);
		for (int i = 0; i < rows; i++) {
			int ii = i < nd ? i : nd + w->row0 + (i - nd);
			w->msel[(size_t)j * rows + i] = w->m[(size_t)jj * ld + ii];
		}
	}
}

/* One call of the kernel into cert: the certified bound, or INFINITY (none found). */
static int kernel(Worst *w, pn_mu_cert *cert, int warm, double *gamma)
{
	pn_mu_opts o = {0};
	o.warm = warm;
	int status = pn_worst_gain_upper(w->n_mu, w->mu, w->rows, w->cols, (const double *)w->msel, &o, gamma, cert,
	                                 w->mu_work);
	if (status == PN_ECERT)
		*gamma = INFINITY, status = 0;
	return status;
}

/* The mu route (pn_worst_gain_upper_mu) at gamma = lower (1 + r) for the rising r of
 * mu_steps, while below the bound already proven: the first certified replaces it, and then
 * WORST_BISECT geometric bisections between it and the last step that failed. */
static int mu_route(Worst *w, double lower, double *upper)
{
	static const double mu_steps[] = {WORST_RETRY, 3e-2, 0.3, 3.0};
	double failed = 0;   /* the largest gamma tried that did not certify */
	for (int s = 0; s < (int)(sizeof mu_steps / sizeof mu_steps[0]) + WORST_BISECT; s++) {
		int bisect = s >= (int)(sizeof mu_steps / sizeof mu_steps[0]);
		if (bisect && !(failed > 0 && isfinite(*upper)))
			break;
		double gamma = bisect ? sqrt(failed * *upper) : lower * (1 + mu_steps[s]), checked;
		if (!(gamma < *upper) || !(gamma > 0)) {
			if (bisect)
				break;
			continue;   /* the bound already proven is below this step: bisect below it */
		}
		int status = PN_ECERT;
		for (int warm = w->mu_warm; status == PN_ECERT && warm >= 0; warm--) {   /* warm, then cold */
			pn_mu_opts o = {0};
			o.warm = warm;
			status = pn_worst_gain_upper_mu(w->n_mu, w->mu, w->rows, w->cols, (const double *)w->msel, &o, gamma,
			                                &w->spare, &checked, w->mu_work);
			w->mu_calls++;
		}
		if (status == PN_OK) {
			if (checked < *upper)
				*upper = checked, w->mu_used++;
			w->mu_warm = 1;
			if (!failed)
				return 0;   /* certified at the first step: 1e-3 above the lower */
			if (!bisect)
				s = (int)(sizeof mu_steps / sizeof mu_steps[0]) - 1;   /* now between failed and upper */
			continue;
		}
		w->mu_warm = 0;   /* a failed search leaves no start worth keeping */
		if (status != PN_ECERT)
			return -1;
		failed = gamma;
	}
	return 0;
}

int worst_upper(Worst *w, double lower, double *upper)
{
	select_m(w);
	double a = INFINITY;
	int was_tight = w->tight;
	if (kernel(w, &w->cert, w->warm, &a))
		return -1;
	if (w->warm && was_tight && !(a <= lower * (1 + WORST_RETRY))) {
		/* from a tight neighbour whose worst parameter sat inside its range (d near 0), a
		 * poor start where the worst is at a vertex: cold too, the smaller kept */
		double b = INFINITY;
		if (kernel(w, &w->spare, 0, &b))
			return -1;
		if (b < a) {
			pn_mu_cert t = w->cert;
			w->cert = w->spare, w->spare = t;
			w->mu_warm = 0;   /* spare no longer holds the mu route's scalings */
			a = b;
		}
	}
	w->warm = isfinite(a);
	w->tight = a <= lower * (1 + WORST_RETRY);
	if (w->mu_route && !(a <= lower * (1 + WORST_RETRY)) && mu_route(w, lower, &a))
		return -1;
	if (!isfinite(a))
		w->uncertified++;
	*upper = a;
	return 0;
}

int worst_at(Worst *w, double hz, const double *warm, int upper, WorstRow *row)
{
	if (lfr_eval_m(w->l, 2 * PN_PI * hz, w->m))
		return -1;
	w->freqs++;
	row->hz = hz;
	row->nominal = worst_gain(w, w->nominal_delta);
	if (!upper && warm && w->k)
		search_local(w, warm, &row->lower, row->delta);
	else
		search(w, warm, &row->lower, row->delta);
	row->upper = row->lower;   /* no uncertain param: the gain is certain */
	if (upper && w->n_mu && worst_upper(w, row->lower, &row->upper))
		return -1;
	if (!upper && w->n_mu)
		row->upper = NAN;      /* not computed */
	return row->nominal < 0 || row->lower < 0 ? -1 : 0;
}

static int parse_channel(const char *text, int *in, int *out)
{
	char *end;
	long i = strtol(text, &end, 10), j = 0;
	int ok = end != text && *end == ',';
	if (ok) {
		const char *second = end + 1;
		j = strtol(second, &end, 10);
		ok = end != second && *end == '\0';
	}
	if (!ok || i < 1 || j < 1 || i > 1000000 || j > 1000000)
		{
		fprintf(stderr, "portnet: error: --channel needs I,J (1-based: input I of --from, output J of --to), got '%s'\n"
		                "(portnet --help lists the commands and options)\n", text);
		return EXIT_USAGE;
	}
	*in = (int)i;
	*out = (int)j;
	return 0;
}

/* Selects the block of Fu: the groups, or one channel of them. */
int worst_select(Diag *diag, const Options *opt, const Lfr *l, int *row0, int *rows, int *col0, int *cols)
{
	const Model *m = &l->model;
	const SignalGroup *in = analysis_group(diag, NULL, "input", opt->from, m->inputs, m->n_inputs);
	const SignalGroup *out = analysis_group(diag, NULL, "output", opt->to, m->outputs, m->n_outputs);
	if (!in || !out)
		return EXIT_MODEL;
	*col0 = in->offset, *cols = in->count, *row0 = out->offset, *rows = out->count;
	if (opt->channel) {
		int ci = 0, co = 0;
		if (parse_channel(opt->channel, &ci, &co))
			return EXIT_USAGE;
		if (ci > in->count || co > out->count) {
			diag_error(diag, NULL, "--channel %d,%d: input '%s' has %d channels and output '%s' %d", ci, co, in->name,
			           in->count, out->name, out->count);
			return EXIT_MODEL;
		}
		*col0 += ci - 1, *cols = 1, *row0 += co - 1, *rows = 1;
	}
	return 0;
}

/* The structure for the mu kernel: one repeated real block per param that kept a repetition. */
static int mu_setup(Worst *w)
{
	const Lfr *l = w->l;
	for (int b = 0; b < l->n_blocks; b++)
		if (l->blocks[b].rep)
			w->mu[w->n_mu++] = (pn_mu_block){PN_MU_REAL, l->blocks[b].rep};
	if (!w->n_mu)
		return 0;
	size_t n = (size_t)(l->nd + (w->rows > w->cols ? w->rows : w->cols));
	w->msel = malloc(sizeof *w->msel * (size_t)(l->nd + w->rows) * (size_t)(l->nd + w->cols) + 1);
	w->cert.D = malloc(sizeof(double) * 2 * n * n + 1);
	w->cert.G = malloc(sizeof(double) * 2 * n * n + 1);
	w->spare.D = malloc(sizeof(double) * 2 * n * n + 1);
	w->spare.G = malloc(sizeof(double) * 2 * n * n + 1);
	w->mu_work = malloc(sizeof(double) * pn_worst_work_size(w->n_mu, w->mu, w->rows, w->cols) + 1);
	return !w->msel || !w->cert.D || !w->cert.G || !w->spare.D || !w->spare.G || !w->mu_work ? -1 : 0;
}

int worst_init(Worst *w, const Lfr *l, int row0, int rows, int col0, int cols)
{
	memset(w, 0, sizeof *w);
	w->l = l;
	w->k = l->n_blocks;
	w->row0 = row0, w->rows = rows, w->col0 = col0, w->cols = cols;
	w->seed = 0x243f6a8885a308d3ull;
	w->nominal_delta = malloc(sizeof *w->nominal_delta * (size_t)(w->k + 1));
	w->mu = malloc(sizeof *w->mu * (size_t)(l->n_blocks + 1));
	w->m = malloc(sizeof *w->m * (size_t)l->sys.nu * (size_t)l->sys.ny + 1);
	w->dc = malloc(sizeof *w->dc * (size_t)(l->nd + 1));
	w->g = malloc(sizeof *w->g * (size_t)(rows * cols + 1));
	w->work = malloc(sizeof *w->work * pn_sigma_work_size(rows > 0 ? rows : 1, cols > 0 ? cols : 1) + 1);
	if (!w->nominal_delta || !w->mu || !w->m || !w->dc || !w->g || !w->work)
		return -1;
	for (int b = 0; b < w->k; b++)
		w->nominal_delta[b] = lfr_delta(&l->blocks[b], l->blocks[b].nominal);
	return mu_setup(w);
}

void worst_free(Worst *w)
{
	free(w->nominal_delta);
	free(w->mu);
	free(w->m);
	free(w->dc);
	free(w->g);
	free(w->work);
	free(w->msel);
	free(w->cert.D);
	free(w->cert.G);
	free(w->spare.D);
	free(w->spare.G);
	free(w->mu_work);
	memset(w, 0, sizeof *w);
}
