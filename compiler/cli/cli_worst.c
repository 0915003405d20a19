/* cli_worst.c — `portnet worst`: the worst-case gain of IN -> OUT over the uncertain params'
 * box, per frequency (docs/ROBUST.md, The worst case).
 *
 *   portnet worst FILE --from IN --to OUT --freq START:STOP:N[:log|:lin] [--channel I,J] [-o F.csv]
 *
 * writes freq_hz,nominal,lower,upper,P1,...,Pk (a contract: scripts read it). nominal is the
 * gain of the nominal model (sigma-max of the IN -> OUT block, or |G_IJ| with --channel);
 * lower is a gain attained in the box, at the param values P1 .. Pk (SI, netlist order) that
 * follow it: compiling the netlist with those values gives it back; upper is the certified
 * upper bound of the runtime's mu kernel (pn_worst_gain_upper: D-G scalings checked by
 * pn_worst_gain_certify, warm-started from the previous frequency), inf where it found no
 * certificate (stderr counts them).
 *
 * The lower bound is a search on the cheap LFR evaluation: M(jw) once per frequency
 * (lfr_eval_m), then Fu(M, Delta) = M22 + M21 Delta (I - M11 Delta)^-1 M12 at each candidate
 * delta (an nd x nd solve): the nominal point, the previous frequency's best, the vertices
 * (all of them up to 2^6, else 64 drawn from a fixed sequence), 16 interior points, then a
 * pattern search (coordinate steps halved from 0.5 to 1e-3, clamped to the box) from the two
 * best, and from the better of them on down to 1e-7. Between the grid frequencies nothing is claimed; the grid is refined where the lower
 * bound peaks (the lightly damped modes are narrower than any grid): up to 8 local maxima, each
 * by a golden-section search in log-frequency between its neighbours, added as rows. */
#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "declare_analysis.h"
#include "escape.h"
#include "lfr.h"

enum { WORST_VERTICES_ALL = 6, WORST_VERTICES = 64, WORST_INTERIOR = 16, WORST_STARTS = 2,
       WORST_PEAKS = 8, WORST_GOLDEN_STEPS = 12 };

typedef struct {
	const Lfr *l;
	int k;                       /* blocks */
	int row0, rows, col0, cols;  /* the block of Fu asked for */
	double complex *m;           /* M(jw) at the current frequency */
	double *dc;                  /* delta per channel */
	double complex *g;
	double *work;
	unsigned long long seed;
	long evals, freqs;           /* Fu evaluations and M(jw) evaluations, for the report */
	/* the certified upper bound (runtime mu kernel, pn_worst_gain_upper) */
	int n_mu;                    /* blocks with a repetition */
	pn_mu_block *mu;
	double complex *msel;        /* M restricted to the delta channels and the block asked for */
	pn_mu_cert cert;
	int warm;                    /* cert holds the previous frequency's scalings */
	long uncertified;            /* frequencies where no certificate was found (upper = inf) */
	double *mu_work;
} Worst;

typedef struct {
	double hz, nominal, lower, upper;   /* upper: certified; INFINITY when robust stability is not */
	double *delta;               /* k values: where lower is attained */
} Row;

static int usage(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "portnet: error: ");
	vfprintf(stderr, fmt, ap);
	fprintf(stderr, "\n(portnet --help lists the commands and options)\n");
	va_end(ap);
	return EXIT_USAGE;
}

static double uniform(Worst *w)   /* [0, 1), a fixed LCG: every run draws the same points */
{
	w->seed = w->seed * 6364136223846793005ull + 1442695040888963407ull;
	return (double)(w->seed >> 11) / 9007199254740992.0;
}

/* The gain at one delta (per block): sigma-max of the block, or |G_IJ|. -1 where I - M11 Delta
 * is singular (not a point the model exists at). */
static double gain(Worst *w, const double *delta)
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

/* Coordinate pattern search from x (gain gx), steps halved from `from` down to `to`. */
static double pattern_search(Worst *w, double *x, double gx, double from, double to)
{
	double *t = malloc(sizeof *t * (size_t)w->k + 1);
	for (double step = from; step >= to;) {
		int improved = 0;
		for (int i = 0; i < w->k; i++)
			for (int s = -1; s <= 1; s += 2) {
				memcpy(t, x, sizeof *t * (size_t)w->k);
				t[i] = fmin(1, fmax(-1, x[i] + s * step));
				if (t[i] == x[i])
					continue;
				double g = gain(w, t);
				if (g > gx) {
					gx = g;
					x[i] = t[i];
					improved = 1;
				}
			}
		if (!improved)
			step /= 2;
	}
	free(t);
	return gx;
}

/* The worst gain found at the current M(jw); *lower and at[] (k) receive it; warm: a delta to
 * start from (the previous frequency's), or NULL. */
static void search(Worst *w, const double *nominal_delta, const double *warm, double *lower, double *at)
{
	int k = w->k, n_starts = 0;
	double start_gain[WORST_STARTS];
	double *starts = malloc(sizeof *starts * (size_t)(k * WORST_STARTS) + 1), *x = malloc(sizeof *x * (size_t)k + 1);
	/* the WORST_STARTS best candidates start a pattern search each */
	*lower = -1;
	for (int c = -2; ; c++) {
		if (c == -2)
			memcpy(x, nominal_delta, sizeof *x * (size_t)k);
		else if (c == -1) {
			if (!warm)
				continue;
			memcpy(x, warm, sizeof *x * (size_t)k);
		} else if (c < (k <= WORST_VERTICES_ALL ? 1 << k : WORST_VERTICES)) {
			for (int b = 0; b < k; b++)
				x[b] = k <= WORST_VERTICES_ALL ? ((c >> b & 1) ? 1 : -1) : (uniform(w) < 0.5 ? -1 : 1);
		} else if (c < (k <= WORST_VERTICES_ALL ? 1 << k : WORST_VERTICES) + WORST_INTERIOR) {
			for (int b = 0; b < k; b++)
				x[b] = 2 * uniform(w) - 1;
		} else {
			break;
		}
		double g = gain(w, x);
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
		double g = k ? pattern_search(w, p, start_gain[s], 0.5, 1e-3) : start_gain[s];
		if (g > *lower) {
			*lower = g;
			memcpy(at, p, sizeof *at * (size_t)k);
		}
	}
	if (k)   /* the best one, finer */
		*lower = pattern_search(w, at, *lower, 5e-4, 1e-7);
	free(starts);
	free(x);
}

/* The certified upper bound at the current M(jw): the delta channels and the block asked for,
 * as pn_worst_gain_upper takes them (interleaved, column-major, leading dimension nd + rows). */
static int upper_bound(Worst *w, double *upper)
{
	const Lfr *l = w->l;
	int nd = l->nd, ld = l->sys.ny, rows = nd + w->rows, cols = nd + w->cols;
	for (int j = 0; j < cols; j++) {
		int jj = j < nd ? j : nd + w->col0 + (j - nd);
		for (int i = 0; i < rows; i++) {
			int ii = i < nd ? i : nd + w->row0 + (i - nd);
			w->msel[(size_t)j * rows + i] = w->m[(size_t)jj * ld + ii];
		}
	}
	pn_mu_opts o = {0};
	o.warm = w->warm;
	double gamma;
	int status = pn_worst_gain_upper(w->n_mu, w->mu, w->rows, w->cols, (const double *)w->msel, &o, &gamma, &w->cert,
	                                 w->mu_work);
	w->warm = !status && isfinite(gamma);
	*upper = status ? INFINITY : gamma;
	if (status == PN_ECERT || !isfinite(*upper)) {   /* no certificate: inf, the only bound proven */
		w->uncertified++;
		return 0;
	}
	return status;
}

static int at_frequency(Worst *w, double hz, const double *nominal_delta, const double *warm, Row *row)
{
	if (lfr_eval_m(w->l, 2 * PN_PI * hz, w->m))
		return -1;
	w->freqs++;
	row->hz = hz;
	row->nominal = gain(w, nominal_delta);
	search(w, nominal_delta, warm, &row->lower, row->delta);
	row->upper = row->lower;   /* no uncertain param: the gain is certain */
	if (w->n_mu && upper_bound(w, &row->upper))
		return -1;
	return row->nominal < 0 || row->lower < 0 ? -1 : 0;
}

static int by_frequency(const void *a, const void *b)
{
	double x = ((const Row *)a)->hz, y = ((const Row *)b)->hz;
	return x < y ? -1 : x > y;
}

/* Golden-section search of the lower bound in log-frequency on (lo, hi) around a grid peak. */
static int refine_peak(Worst *w, const double *nominal_delta, const Row *peak, double lo, double hi, Row *out)
{
	const double r = 0.6180339887498949;
	double a = log(lo), b = log(hi);
	Row best = *out;
	best.delta = out->delta;
	memcpy(best.delta, peak->delta, sizeof(double) * (size_t)w->k);
	best.lower = -1;
	double *warm = malloc(sizeof *warm * (size_t)w->k + 1);
	memcpy(warm, peak->delta, sizeof *warm * (size_t)w->k);
	Row t = {0};
	t.delta = malloc(sizeof *t.delta * (size_t)w->k + 1);
	int status = 0;
	double c = b - r * (b - a), d = a + r * (b - a), gc = -1, gd = -1;
	for (int it = 0; it < WORST_GOLDEN_STEPS && !status; it++) {
		int first = it == 0;
		if (first || gc < 0) {
			status = at_frequency(w, exp(c), nominal_delta, warm, &t);
			gc = t.lower;
			if (!status && t.lower > best.lower) {
				best.hz = t.hz, best.nominal = t.nominal, best.lower = t.lower, best.upper = t.upper;
				memcpy(best.delta, t.delta, sizeof(double) * (size_t)w->k);
			}
		}
		if (!status && (first || gd < 0)) {
			status = at_frequency(w, exp(d), nominal_delta, warm, &t);
			gd = t.lower;
			if (!status && t.lower > best.lower) {
				best.hz = t.hz, best.nominal = t.nominal, best.lower = t.lower, best.upper = t.upper;
				memcpy(best.delta, t.delta, sizeof(double) * (size_t)w->k);
			}
		}
		if (gc > gd) {
			b = d, d = c, gd = gc, c = b - r * (b - a), gc = -1;
		} else {
			a = c, c = d, gc = gd, d = a + r * (b - a), gd = -1;
		}
		memcpy(warm, best.delta, sizeof *warm * (size_t)w->k);
	}
	*out = best;
	free(warm);
	free(t.delta);
	return status;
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
		return usage("--channel needs I,J (1-based: input I of --from, output J of --to), got '%s'", text);
	*in = (int)i;
	*out = (int)j;
	return 0;
}

static void write_rows(FILE *fp, const Lfr *l, const Row *rows, int n)
{
	fprintf(fp, "freq_hz,nominal,lower,upper");
	for (int b = 0; b < l->n_blocks; b++) {
		fputc(',', fp);
		escape_csv(fp, l->blocks[b].name);
	}
	fputc('\n', fp);
	for (int i = 0; i < n; i++) {
		const Row *r = &rows[i];
		/* upper: certified (inf where robust stability could not be); with no uncertain param
		 * left, the gain is certain and upper = lower = nominal */
		fprintf(fp, "%.12e,%.12e,%.12e,", r->hz, r->nominal, r->lower);
		if (isfinite(r->upper))
			fprintf(fp, "%.12e", r->upper);
		else
			fprintf(fp, "inf");
		for (int b = 0; b < l->n_blocks; b++)
			fprintf(fp, ",%.17g", lfr_value(&l->blocks[b], r->delta[b]));
		fputc('\n', fp);
	}
}

/* Selects the block of Fu: the groups, or one channel of them. */
static int select_block(Diag *diag, const Options *opt, const Lfr *l, Worst *w)
{
	const Model *m = &l->model;
	const SignalGroup *in = analysis_group(diag, NULL, "input", opt->from, m->inputs, m->n_inputs);
	const SignalGroup *out = analysis_group(diag, NULL, "output", opt->to, m->outputs, m->n_outputs);
	if (!in || !out)
		return EXIT_MODEL;
	w->col0 = in->offset, w->cols = in->count, w->row0 = out->offset, w->rows = out->count;
	if (opt->channel) {
		int ci = 0, co = 0;
		if (parse_channel(opt->channel, &ci, &co))
			return EXIT_USAGE;
		if (ci > in->count || co > out->count) {
			diag_error(diag, NULL, "--channel %d,%d: input '%s' has %d channels and output '%s' %d", ci, co, in->name,
			           in->count, out->name, out->count);
			return EXIT_MODEL;
		}
		w->col0 += ci - 1, w->cols = 1, w->row0 += co - 1, w->rows = 1;
	}
	return 0;
}

/* The grid's peaks of the lower bound, refined between their neighbours, appended to rows. */
static int refine(Worst *w, const double *nominal_delta, Row *rows, int n, int *n_out)
{
	int picked[WORST_PEAKS], n_picked = 0;
	for (int i = 1; i + 1 < n; i++) {
		if (!(rows[i].lower >= rows[i - 1].lower && rows[i].lower >= rows[i + 1].lower))
			continue;
		int slot = n_picked < WORST_PEAKS ? n_picked++ : -1;
		if (slot < 0) {
			int weakest = 0;
			for (int s = 1; s < WORST_PEAKS; s++)
				weakest = rows[picked[s]].lower < rows[picked[weakest]].lower ? s : weakest;
			if (rows[i].lower > rows[picked[weakest]].lower)
				slot = weakest;
		}
		if (slot >= 0)
			picked[slot] = i;
	}
	int m = n;
	for (int p = 0; p < n_picked; p++) {
		int i = picked[p];
		Row *r = &rows[m];
		if (refine_peak(w, nominal_delta, &rows[i], rows[i - 1].hz, rows[i + 1].hz, r))
			return -1;
		if (r->lower > rows[i].lower && r->hz != rows[i].hz)
			m++;   /* a higher point between the grid's: a row of its own */
	}
	*n_out = m;
	return 0;
}

/* The structure for the mu kernel: one repeated real block per param that kept a repetition. */
static int mu_setup(Worst *w)
{
	const Lfr *l = w->l;
	w->mu = malloc(sizeof *w->mu * (size_t)(l->n_blocks + 1));
	if (!w->mu)
		return -1;
	for (int b = 0; b < l->n_blocks; b++)
		if (l->blocks[b].rep)
			w->mu[w->n_mu++] = (pn_mu_block){PN_MU_REAL, l->blocks[b].rep};
	if (!w->n_mu)
		return 0;
	size_t n = (size_t)(l->nd + (w->rows > w->cols ? w->rows : w->cols));
	w->msel = malloc(sizeof *w->msel * (size_t)(l->nd + w->rows) * (size_t)(l->nd + w->cols) + 1);
	w->cert.D = malloc(sizeof(double) * 2 * n * n + 1);
	w->cert.G = malloc(sizeof(double) * 2 * n * n + 1);
	w->mu_work = malloc(sizeof(double) * pn_worst_work_size(w->n_mu, w->mu, w->rows, w->cols) + 1);
	return !w->msel || !w->cert.D || !w->cert.G || !w->mu_work ? -1 : 0;
}

int cli_worst(const Options *opt, Arena *arena, Diag *diag)
{
	if (!opt->from || !opt->to)
		return usage("worst needs --from IN and --to OUT (an input and an output of the netlist)");
	if (!opt->freq)
		return usage("worst needs --freq START:STOP:N[:log|:lin] (Hz)");
	FreqGrid grid;
	if (analysis_freq_grid_parse(opt->freq, &grid) || declare_analysis_freq_grid_check(diag, NULL, &grid))
		return EXIT_USAGE;
	if (analysis_check_size(opt, NULL, grid.n))
		return EXIT_USAGE;
	Lfr l;
	if (lfr_build(arena, diag, opt->file, opt->overrides, opt->n_overrides, &l))
		return EXIT_MODEL;
	Worst w;
	memset(&w, 0, sizeof w);
	w.l = &l;
	w.k = l.n_blocks;
	w.seed = 0x243f6a8885a308d3ull;
	int status = select_block(diag, opt, &l, &w);
	if (!status && mu_setup(&w))
		die("out of memory");
	int k = l.n_blocks, cap = grid.n + WORST_PEAKS;
	Row *rows = calloc((size_t)cap, sizeof *rows);
	double *deltas = calloc((size_t)cap * (size_t)(k + 1), sizeof *deltas), *hz = malloc(sizeof *hz * (size_t)grid.n);
	double *nominal_delta = malloc(sizeof *nominal_delta * (size_t)(k + 1));
	w.m = malloc(sizeof *w.m * (size_t)l.sys.nu * (size_t)l.sys.ny + 1);
	w.dc = malloc(sizeof *w.dc * (size_t)(l.nd + 1));
	w.g = malloc(sizeof *w.g * (size_t)(w.rows * w.cols + 1));
	w.work = malloc(sizeof *w.work * pn_sigma_work_size(w.rows > 0 ? w.rows : 1, w.cols > 0 ? w.cols : 1) + 1);
	if (!rows || !deltas || !hz || !nominal_delta || !w.m || !w.dc || !w.g || !w.work)
		die("out of memory");
	for (int b = 0; b < k; b++)
		nominal_delta[b] = lfr_delta(&l.blocks[b], l.blocks[b].nominal);
	for (int i = 0; i < cap; i++)
		rows[i].delta = deltas + (size_t)i * (size_t)(k + 1);
	analysis_freq_grid_values(&grid, hz);
	for (int i = 0; !status && i < grid.n; i++)
		if (at_frequency(&w, hz[i], nominal_delta, i ? rows[i - 1].delta : NULL, &rows[i])) {
			diag_error(diag, NULL, "worst: at %g Hz: a pole of the model, a point of the box where I - M11 Delta "
			           "is singular, or the mu upper bound failed", hz[i]);
			status = EXIT_MODEL;
		}
	int n = grid.n;
	if (!status && k && refine(&w, nominal_delta, rows, grid.n, &n)) {
		diag_error(diag, NULL, "worst: the refinement between grid frequencies met a pole");
		status = EXIT_MODEL;
	}
	if (!status && w.uncertified)
		fprintf(stderr, "portnet: note: worst: at %ld of %ld frequencies the mu upper bound found no certificate "
		                "(robust stability not proven, or the D-G search failed): upper is inf there\n",
		        w.uncertified, w.freqs);
	if (!status) {
		qsort(rows, (size_t)n, sizeof *rows, by_frequency);
		OutFile out;
		status = outfile_open(&out, opt->output) ? EXIT_MODEL : 0;
		if (!status) {
			write_rows(out.fp, &l, rows, n);
			status = outfile_commit(&out) ? EXIT_MODEL : 0;
		}

	}
	free(rows);
	free(deltas);
	free(hz);
	free(nominal_delta);
	free(w.m);
	free(w.dc);
	free(w.g);
	free(w.work);
	free(w.mu);
	free(w.msel);
	free(w.cert.D);
	free(w.cert.G);
	free(w.mu_work);
	lfr_free(&l);
	return status;
}
