/* cli_mc.c — `portnet mc`: Monte Carlo over the uncertain params' box (docs/ROBUST.md, Monte
 * Carlo).
 *
 *   portnet mc FILE --from IN --to OUT --freq START:STOP:N[:log|:lin] --samples N [--seed S]
 *              [--channel I,J] [--threads T] [-o F.csv] [--draws D.csv]
 *
 * -o: one row per frequency, freq_hz,nominal,min,p05,p25,p50,p75,p95,max: the nominal gain and
 * the sample percentiles of the gain (nearest rank: the ceil(p N / 100)-th smallest, so each is
 * a sample's own value, attained at a point of the box). --draws: every sample at every
 * frequency, sample,freq_hz,gain,P1,...,Pk (samples from 0, frequency-major within a sample,
 * params in SI, netlist order). Samples are uniform in the box (worst_samples.c), the same for
 * any --threads. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "declare_analysis.h"
#include "escape.h"
#include "worst.h"

#define MC_MAX_SAMPLES 10000000L

static const int percentiles[] = {0, 5, 25, 50, 75, 95, 100};
enum { N_PERCENTILES = sizeof percentiles / sizeof percentiles[0] };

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

/* A whole number in [lo, hi] from text, or -1 after a message naming the option. */
static int parse_count(const char *text, const char *option, unsigned long long lo, unsigned long long hi,
                       unsigned long long *out)
{
	char *end;
	errno = 0;
	unsigned long long v = text[0] == '-' ? 0 : strtoull(text, &end, 10);
	if (text[0] == '-' || errno || end == text || *end || v < lo || v > hi) {
		usage("%s needs a whole number from %llu to %llu, got '%s'", option, lo, hi, text);
		return -1;
	}
	*out = v;
	return 0;
}

static int ascending(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static void write_percentiles(FILE *fp, int n_freq, const double *hz, const double *nominal, long n,
                              const double *gain, double *column)
{
	fprintf(fp, "freq_hz,nominal,min,p05,p25,p50,p75,p95,max\n");
	for (int f = 0; f < n_freq; f++) {
		for (long s = 0; s < n; s++)
			column[s] = gain[(size_t)s * (size_t)n_freq + (size_t)f];
		qsort(column, (size_t)n, sizeof *column, ascending);
		fprintf(fp, "%.12e,%.12e", hz[f], nominal[f]);
		for (int p = 0; p < N_PERCENTILES; p++) {
			long rank = (long)ceil(percentiles[p] / 100.0 * (double)n);
			fprintf(fp, ",%.12e", column[rank > 0 ? rank - 1 : 0]);
		}
		fputc('\n', fp);
	}
}

static void write_draws(FILE *fp, const Lfr *l, int n_freq, const double *hz, long n, const double *gain,
                        const double *delta)
{
	fprintf(fp, "sample,freq_hz,gain");
	for (int b = 0; b < l->n_blocks; b++) {
		fputc(',', fp);
		escape_csv(fp, l->blocks[b].name);
	}
	fputc('\n', fp);
	for (long s = 0; s < n; s++)
		for (int f = 0; f < n_freq; f++) {
			fprintf(fp, "%ld,%.17g,%.17g", s, hz[f], gain[(size_t)s * (size_t)n_freq + (size_t)f]);
			for (int b = 0; b < l->n_blocks; b++)
				fprintf(fp, ",%.17g", lfr_value(&l->blocks[b], delta[(size_t)s * (size_t)l->n_blocks + (size_t)b]));
			fputc('\n', fp);
		}
}

/* The nominal gain per frequency (the LFR at the nominal point). */
static int nominal_gains(Worst *w, int n_freq, const double *hz, double *nominal)
{
	for (int f = 0; f < n_freq; f++) {
		if (lfr_eval_m(w->l, 2 * PN_PI * hz[f], w->m))
			return -1;
		nominal[f] = worst_gain(w, w->nominal_delta);
	}
	return 0;
}

static int write_outputs(const Options *opt, const Lfr *l, int n_freq, const double *hz, const double *nominal, long n,
                         const double *gain, const double *delta)
{
	double *column = malloc(sizeof *column * (size_t)n + 1);
	if (!column)
		die("out of memory");
	OutFile out;
	int status = outfile_open(&out, opt->output) ? EXIT_MODEL : 0;
	if (!status) {
		write_percentiles(out.fp, n_freq, hz, nominal, n, gain, column);
		status = outfile_commit(&out) ? EXIT_MODEL : 0;
	}
	free(column);
	if (!status && opt->draws) {
		OutFile d;
		status = outfile_open(&d, opt->draws) ? EXIT_MODEL : 0;
		if (!status) {
			write_draws(d.fp, l, n_freq, hz, n, gain, delta);
			status = outfile_commit(&d) ? EXIT_MODEL : 0;
		}
	}
	return status;
}

static int run(const Options *opt, Diag *diag, const Lfr *l, Worst *w, const FreqGrid *grid, long n, uint64_t seed)
{
	double *hz = malloc(sizeof *hz * (size_t)grid->n), *nominal = malloc(sizeof *nominal * (size_t)grid->n);
	double *gain = malloc(sizeof *gain * (size_t)n * (size_t)grid->n + 1);
	double *delta = malloc(sizeof *delta * (size_t)n * (size_t)(l->n_blocks + 1) + 1);
	if (!hz || !nominal || !gain || !delta)
		die("out of memory");
	analysis_freq_grid_values(grid, hz);
	int status = nominal_gains(w, grid->n, hz, nominal) ? -1
	             : worst_samples(l, w->row0, w->rows, w->col0, w->cols, grid->n, hz, n, seed, analysis_threads(opt),
	                             gain, delta);
	if (status < 0) {
		diag_error(diag, NULL, "mc: a frequency of the grid is a pole of the model");
		status = EXIT_MODEL;
	} else if (status > 0) {
		long s = 0;
		while (s < n) {
			int bad = 0;
			for (int f = 0; f < grid->n; f++)
				bad |= gain[(size_t)s * (size_t)grid->n + (size_t)f] < 0;
			if (bad)
				break;
			s++;
		}
		diag_error(diag, NULL, "mc: sample %ld is a point of the box where I - M11 Delta is singular (no model "
		           "there: the box is not robustly well posed)", s);
		status = EXIT_MODEL;
	} else
		status = write_outputs(opt, l, grid->n, hz, nominal, n, gain, delta);
	free(hz);
	free(nominal);
	free(gain);
	free(delta);
	return status;
}

int cli_mc(const Options *opt, Arena *arena, Diag *diag)
{
	if (!opt->from || !opt->to)
		return usage("mc needs --from IN and --to OUT (an input and an output of the netlist)");
	if (!opt->freq)
		return usage("mc needs --freq START:STOP:N[:log|:lin] (Hz)");
	if (!opt->samples)
		return usage("mc needs --samples N (points drawn in the box)");
	unsigned long long n = 0, seed = 0;
	if (parse_count(opt->samples, "--samples", 1, MC_MAX_SAMPLES, &n) ||
	    (opt->seed && parse_count(opt->seed, "--seed", 0, UINT64_MAX, &seed)))
		return EXIT_USAGE;
	FreqGrid grid;
	if (analysis_freq_grid_parse(opt->freq, &grid) || declare_analysis_freq_grid_check(diag, NULL, &grid))
		return EXIT_USAGE;
	if (analysis_check_size(opt, NULL, grid.n))
		return EXIT_USAGE;
	if (!opt->force && (double)n * grid.n > 1e8)
		return usage("mc: %llu samples at %d frequencies is more than 1e8 gains (--force to run it)", n, grid.n);
	Lfr l;
	if (lfr_build(arena, diag, opt->file, opt->overrides, opt->n_overrides, &l))
		return EXIT_MODEL;
	int row0 = 0, rows = 0, col0 = 0, cols = 0;
	int status = worst_select(diag, opt, &l, &row0, &rows, &col0, &cols);
	Worst w;
	if (!status && worst_init(&w, &l, row0, rows, col0, cols))
		die("out of memory");
	if (!status) {
		status = run(opt, diag, &l, &w, &grid, (long)n, (uint64_t)seed);
		worst_free(&w);
	}
	lfr_free(&l);
	return status;
}
