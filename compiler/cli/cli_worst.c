/* cli_worst.c — `portnet worst`: the worst-case gain of IN -> OUT over the uncertain params'
 * box, per frequency (docs/ROBUST.md, The worst case).
 *
 *   portnet worst FILE --from IN --to OUT --freq START:STOP:N[:log|:lin] [--channel I,J]
 *                 [--refine] [-o F.csv]
 *
 * writes freq_hz,nominal,lower,upper,P1,...,Pk (a contract: scripts read it), one row per
 * grid frequency; --refine adds rows (still in frequency order) where the grid cannot see:
 * worst_band.c. nominal is the gain of the nominal model (sigma-max of the IN -> OUT block, or
 * |G_IJ| with --channel); lower is a gain attained in the box, at the param values P1 .. Pk
 * (SI, netlist order) that follow it: compiling the netlist with those values gives it back;
 * upper is the certified upper bound of the runtime's mu kernel (worst.c), inf where it found no
 * certificate. stderr gets the band summary: the worst gain attained in the band (refined
 * between the grid frequencies, with its params) and the largest certified upper bound, with
 * what it covers. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "declare_analysis.h"
#include "escape.h"
#include "worst.h"

enum { WORST_EXTRA = 48 };   /* --refine: rows added at most */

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

static int by_frequency(const void *a, const void *b)
{
	double x = ((const WorstRow *)a)->hz, y = ((const WorstRow *)b)->hz;
	return x < y ? -1 : x > y;
}

static void write_bound(FILE *fp, double v)
{
	if (isfinite(v))
		fprintf(fp, "%.12e", v);
	else
		fprintf(fp, "inf");
}

static void write_rows(FILE *fp, const Lfr *l, const WorstRow *rows, int n)
{
	fprintf(fp, "freq_hz,nominal,lower,upper");
	for (int b = 0; b < l->n_blocks; b++) {
		fputc(',', fp);
		escape_csv(fp, l->blocks[b].name);
	}
	fputc('\n', fp);
	for (int i = 0; i < n; i++) {
		const WorstRow *r = &rows[i];
		/* upper: certified (inf where robust stability could not be); with no uncertain param
		 * left, the gain is certain and upper = lower = nominal */
		fprintf(fp, "%.12e,%.12e,%.12e,", r->hz, r->nominal, r->lower);
		write_bound(fp, r->upper);
		for (int b = 0; b < l->n_blocks; b++)
			fprintf(fp, ",%.17g", lfr_value(&l->blocks[b], r->delta[b]));
		fputc('\n', fp);
	}
}

/* The band summary on stderr: what the CSV's rows prove, and the band's worst attained gain. */
static void summary(const Worst *w, const WorstRow *rows, int n, const WorstBand *band)
{
	const Lfr *l = w->l;
	const WorstRow *b = &band->worst;
	fprintf(stderr, "portnet: worst: band %g .. %g Hz: worst gain attained %.9g at %.9g Hz", rows[0].hz,
	        rows[n - 1].hz, b->lower, b->hz);
	if (fabs(b->hz - band->grid_hz) > 1e-9 * b->hz)
		fprintf(stderr, " (between the grid frequencies; the grid's highest is at %.9g Hz)", band->grid_hz);
	for (int k = 0; k < l->n_blocks; k++)
		fprintf(stderr, "%s %s=%.9g", k ? "," : ", at", l->blocks[k].name, lfr_value(&l->blocks[k], b->delta[k]));
	fputc('\n', stderr);
	if (!w->n_mu)
		return;
	int top = 0, n_inf = 0;
	for (int i = 0; i < n; i++) {
		n_inf += !isfinite(rows[i].upper);
		top = rows[i].upper > rows[top].upper ? i : top;
	}
	fprintf(stderr, "portnet: worst: certified upper bound at each of the %d rows' frequencies, at most ", n);
	write_bound(stderr, rows[top].upper);
	fprintf(stderr, " (at %.9g Hz; the worst attained is %.9g); it is proven at those frequencies only, "
	                "not between them", rows[top].hz, b->lower);
	if (n_inf)
		fprintf(stderr, "; %d rows inf (no certificate found there: robust stability not proven, or the D-G "
		                "search failed)", n_inf);
	fputc('\n', stderr);
}

static int run(const Options *opt, Diag *diag, const Lfr *l, Worst *w, const FreqGrid *grid)
{
	int k = l->n_blocks, cap = grid->n + (opt->refine ? WORST_EXTRA : 0);
	WorstRow *rows = calloc((size_t)cap + 1, sizeof *rows);
	double *deltas = calloc(((size_t)cap + 1) * (size_t)(k + 1), sizeof *deltas);
	double *hz = malloc(sizeof *hz * (size_t)grid->n);
	if (!rows || !deltas || !hz)
		die("out of memory");
	for (int i = 0; i <= cap; i++)
		rows[i].delta = deltas + (size_t)i * (size_t)(k + 1);
	analysis_freq_grid_values(grid, hz);
	int status = 0;
	for (int i = 0; !status && i < grid->n; i++)
		if (worst_at(w, hz[i], i ? rows[i - 1].delta : NULL, 1, &rows[i])) {
			diag_error(diag, NULL, "worst: at %g Hz: a pole of the model, a point of the box where I - M11 Delta "
			           "is singular, or the mu upper bound failed", hz[i]);
			status = EXIT_MODEL;
		}
	WorstBand band = {{0}, 0};
	band.worst.delta = rows[cap].delta;   /* the spare row's storage */
	WorstBandExtra extra = {rows + grid->n, 0, cap - grid->n};
	if (!status && worst_band(w, rows, grid->n, opt->refine ? &extra : NULL, &band)) {
		diag_error(diag, NULL, "worst: the refinement between grid frequencies met a pole or a singular point");
		status = EXIT_MODEL;
	}
	int n = grid->n + extra.n;
	if (!status) {
		qsort(rows, (size_t)n, sizeof *rows, by_frequency);
		summary(w, rows, n, &band);
		fprintf(stderr, "portnet: worst: %ld M(jw), %ld Fu evaluations, %ld mu route calls (%ld improved a bound)\n",
		        w->freqs, w->evals, w->mu_calls, w->mu_used);
		OutFile out;
		status = outfile_open(&out, opt->output) ? EXIT_MODEL : 0;
		if (!status) {
			write_rows(out.fp, l, rows, n);
			status = outfile_commit(&out) ? EXIT_MODEL : 0;
		}
	}
	free(rows);
	free(deltas);
	free(hz);
	return status;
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
	int row0 = 0, rows = 0, col0 = 0, cols = 0;
	int status = worst_select(diag, opt, &l, &row0, &rows, &col0, &cols);
	Worst w;
	if (!status && worst_init(&w, &l, row0, rows, col0, cols))
		die("out of memory");
	if (!status)
		w.mu_route = opt->refine;
	if (!status) {
		status = run(opt, diag, &l, &w, &grid);
		worst_free(&w);
	}
	lfr_free(&l);
	return status;
}
