/* cli_robstab.c — `portnet robstab`: the robust stability margin of the uncertain params' box
 * (docs/ROBUST.md, Robust stability margin).
 *
 *   portnet robstab FILE --freq START:STOP:N[:log|:lin] [--param ...] [-o REPORT]
 *
 * The margin k_m is the largest scaling of the box about its middle (delta in k [-1, 1]^m,
 * p = mid + half delta) for which the model stays stable. The report brackets it: the
 * certified lower bound (worst_stability.c: mu upper bounds whose certificates cover the band),
 * and the attained upper bound, the destabilising point in physical units, checked by compiling
 * the netlist there (--param for every uncertain param) and computing its modes: the rightmost
 * one must have Re >= 0. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "declare_analysis.h"
#include "worst.h"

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

/* The rightmost non-zero mode of the netlist compiled at the params of delta (per block):
 * *re, *hz. 0, or -1 (it does not compile there: the diagnostic names why). */
static int recompiled(Arena *arena, Diag *diag, const Options *opt, const Lfr *l, const double *delta, double *re,
                      double *hz)
{
	Netlist net;
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return -1;
	int n = opt->n_overrides + l->n_blocks;
	ParamOverride *ov = arena_alloc(arena, sizeof *ov * (size_t)n);
	memcpy(ov, opt->overrides, sizeof *ov * (size_t)opt->n_overrides);
	for (int b = 0; b < l->n_blocks; b++) {
		const Param *p = &net.params[l->blocks[b].param];
		ov[opt->n_overrides + b] = (ParamOverride){p->name, resolve_value_text(arena, p, lfr_value(&l->blocks[b], delta[b]))};
	}
	Model m;
	if (compile_file(arena, diag, opt->file, ov, n, &m))
		return -1;
	pn_mode *modes = malloc(sizeof *modes * (size_t)m.sys.nx + 1);
	int count = 0, status = modes && !pn_modes(&m.sys, modes, &count) ? 0 : -1;
	*re = -INFINITY, *hz = NAN;
	for (int i = 0; !status && i < count; i++)
		if (!modes[i].zero && modes[i].re > *re)
			*re = modes[i].re, *hz = fabs(modes[i].im) / (2 * PN_PI);
	free(modes);
	model_free(&m);
	return status;
}

static void report(FILE *fp, const char *file, const Lfr *l, const FreqGrid *grid, const double *hz, const WorstStability *s, int verified,
                   double re, double re_hz)
{
	fprintf(fp, "robust stability margin of %s (delta in k times the box about its middle):\n", file);
	if (isfinite(s->k_lower)) {
		fprintf(fp, "  certified: k_m >= %.9g (mu <= %.9g at %.9g Hz, the largest of %d certified frequencies)\n",
		        s->k_lower, 1 / s->k_lower, s->peak_hz, s->n_points);
		if (s->covered)
			fprintf(fp, "    every frequency of %g .. %g Hz is covered by a certificate's interval; below and above the "
			            "band nothing is proven\n", hz[0], hz[grid->n - 1]);
		else
			fprintf(fp, "    NOT proven between %.9g and %.9g Hz (the certificates' intervals left that gap when the "
			            "budget of points ran out): the bound holds at the covered frequencies only\n",
			        s->gap_lo, s->gap_hi);
	} else
		fprintf(fp, "  certified: no uncertain param: the model's own stability decides\n");
	if (!isfinite(s->k_upper)) {
		fprintf(fp, "  attained: no destabilising point found up to k = 1000\n");
		return;
	}
	fprintf(fp, "  attained:  k_m <= %.9g: at", s->k_upper);
	for (int b = 0; b < l->n_blocks; b++)
		fprintf(fp, "%s %s=%.12g", b ? "," : "", l->blocks[b].name, lfr_value(&l->blocks[b], s->delta[b]));
	fprintf(fp, " (SI)\n    the LFR closed there has a mode with Re = %.6g 1/s at %.9g Hz (the critical frequency)\n",
	        s->crossing_re, s->crossing_hz);
	if (verified)
		fprintf(fp, "    compiled with those params: the rightmost mode has Re = %.6g 1/s (>= 0: unstable) at %.9g Hz\n",
		        re, re_hz);
	else
		fprintf(fp, "    compiled with those params: %s\n", isfinite(re) ? "the rightmost mode has Re < 0: NOT verified"
		        : "the netlist does not compile there (the diagnostic above: a param past what its element "
		          "accepts, or no model): the LFR closed there is the check");
}

int cli_robstab(const Options *opt, Arena *arena, Diag *diag)
{
	if (!opt->freq)
		return usage("robstab needs --freq START:STOP:N[:log|:lin] (Hz): the band the certificates cover");
	FreqGrid grid;
	if (analysis_freq_grid_parse(opt->freq, &grid) || declare_analysis_freq_grid_check(diag, NULL, &grid))
		return EXIT_USAGE;
	if (analysis_check_size(opt, NULL, grid.n))
		return EXIT_USAGE;
	Lfr l;
	if (lfr_build(arena, diag, opt->file, opt->overrides, opt->n_overrides, &l))
		return EXIT_MODEL;
	double *hz = malloc(sizeof *hz * (size_t)grid.n), *delta = calloc((size_t)l.n_blocks + 1, sizeof *delta);
	if (!hz || !delta)
		die("out of memory");
	analysis_freq_grid_values(&grid, hz);
	WorstStability s;
	memset(&s, 0, sizeof s);
	s.delta = delta;
	int status = worst_stability(&l, grid.n, hz, &s) ? EXIT_MODEL : 0;
	if (status)
		diag_error(diag, NULL, "robstab: a frequency of the band is a pole of the model, or a mu bound failed");
	double re = NAN, re_hz = NAN;
	int verified = 0;
	if (!status && isfinite(s.k_upper)) {
		if (recompiled(arena, diag, opt, &l, s.delta, &re, &re_hz))
			re = INFINITY;   /* reported as not compiling */
		else
			verified = re >= 0;
	}
	if (!status) {
		OutFile out;
		status = outfile_open(&out, opt->output) ? EXIT_MODEL : 0;
		if (!status) {
			report(out.fp, opt->file, &l, &grid, hz, &s, verified, re, re_hz);
			status = outfile_commit(&out) ? EXIT_MODEL : 0;
		}
	}
	free(hz);
	free(delta);
	lfr_free(&l);
	return status;
}
