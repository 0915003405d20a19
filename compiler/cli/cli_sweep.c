/* cli_sweep.c — `portnet sweep`: the frequency response from one input group to one output
 * group, for each value of a --vary sweep: its singular values (--sigma, the default), one
 * channel (--channel I,J), or the peak gain over the band (--peak). The job runs on
 * libportnet's threaded sweep (pn_sweep, pn_sweep_peak); see docs/ANALYSES.md.
 *
 * CSV columns (a contract: scripts read them):
 *   --sigma    [PARAM,]freq_hz,sigma_1,...,sigma_k      (descending, k = min(#IN, #OUT))
 *   --channel  [PARAM,]freq_hz,re,im,mag,phase_deg
 *   --peak     [PARAM,]peak_freq_hz,peak_gain          (σ̄, or |G_IJ| with --channel)
 * PARAM is the --vary name, its values in the param's declared unit; rows go parameter
 * value by parameter value, frequencies ascending. Numbers %.12e. With --peak --vary
 * --worst, one more row last: the worst value of PARAM, found between the steps. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "declare_analysis.h"
#include "escape.h"
#include "resolve.h"

static const double two_pi = 6.283185307179586476925286766559;

/* Models swept at a time: at least this many, and four per thread. */
enum { MIN_BATCH = 64 };

typedef struct {           /* what every step shares, from the first */
	int n;                  /* steps computed */
	Netlist net;            /* of the first step: the units of the signals */
	const SignalGroup *in, *out;
	const char *in_label, *out_label;   /* "d", "acc" or "d.Tx", "acc.rx" */
} Steps;

typedef struct {
	double *hz, *omega;     /* the grid */
	int width;              /* doubles per point */
	double *values;         /* n_models * n_freq * width */
	double *peak_hz, *peak_gain;
	SweepWorst worst;       /* job->worst */
} Results;

/* Finds the groups and checks the channel against them (first step only: every step has
 * the same structure). */
static int check_signals(const SweepJob *job, Diag *diag, const Model *m, Steps *st)
{
	st->in = analysis_group(diag, job->locs.from, "input", job->from, m->inputs, m->n_inputs);
	st->out = analysis_group(diag, job->locs.to, "output", job->to, m->outputs, m->n_outputs);
	if (!st->in || !st->out)
		return EXIT_MODEL;
	int ci = job->channel_in, co = job->channel_out;
	if (ci > st->in->count || co > st->out->count) {
		diag_error(diag, job->locs.channel, "channel %d,%d: input '%s' has %d channel%s and output '%s' %d",
		           ci, co, st->in->name, st->in->count, st->in->count == 1 ? "" : "s", st->out->name, st->out->count);
		return EXIT_MODEL;
	}
	st->in_label = ci ? m->input_names[st->in->offset + ci - 1] : st->in->name;
	st->out_label = co ? m->output_names[st->out->offset + co - 1] : st->out->name;
	return 0;
}

/* Step k's subsystem IN -> OUT (or the one channel) into *sys. The first step compiles into
 * the job's arena, because its netlist and model names label the whole job (Steps); every
 * other step into scratch, which the caller releases after the step. */
static int build_step(const SweepJob *job, Arena *arena, Arena *scratch, Diag *diag, int k, Steps *st,
                      pn_ss *sys)
{
	Netlist net;
	Model model;
	if (analysis_compile_step(k ? scratch : arena, diag, job->file, job->opt, job->vary, k, &net, &model))
		return EXIT_MODEL;
	if (k == 0) {
		st->net = net;
		if (check_signals(job, diag, &model, st)) {
			model_free(&model);
			return EXIT_MODEL;
		}
	}
	int ci = job->channel_in, co = job->channel_out;
	int status = analysis_subsystem(&model.sys, st->in->offset + (ci ? ci - 1 : 0), ci ? 1 : st->in->count,
	                                st->out->offset + (co ? co - 1 : 0), co ? 1 : st->out->count, sys);
	model_free(&model);
	if (status)
		die("subsystem: %s", pn_strerror(status));
	return 0;
}

/* ---- computing ------------------------------------------------------------------------ */

static int report_failure(const SweepJob *job, Arena *arena, Diag *diag, int status, int model,
                          double hz)
{
	const Loc *loc = job->locs.freq ? job->locs.freq : job->locs.block;
	const char *step = model >= 0 ? vary_step_text(arena, job->vary, model) : "";
	if (status == PN_EPOLE)
		diag_error(diag, loc, "the frequency %.12e Hz lies on a pole of the model%s%s%s: "
		           "j*omega*I - A is singular to working precision; move the grid off it",
		           hz, *step ? " (" : "", step, *step ? ")" : "");
	else
		diag_error(diag, loc, "frequency response at %.12e Hz%s%s%s: %s", hz, *step ? " (" : "", step,
		           *step ? ")" : "", pn_strerror(status));
	return EXIT_MODEL;
}

static int what_of(const SweepJob *job)
{
	return job->channel_in ? PN_SWEEP_RESPONSE : PN_SWEEP_SIGMA;
}

/* The grid, and the result arrays for n models like model (every step's subsystem has its
 * inputs and outputs). They stay in arena: the figure draws from them. */
static void start_results(const SweepJob *job, Arena *arena, int n, const pn_ss *model, Results *r)
{
	int nf = job->freq.n;
	r->hz = arena_alloc(arena, sizeof(double) * (size_t)nf);
	r->omega = arena_alloc(arena, sizeof(double) * (size_t)nf);
	analysis_freq_grid_values(&job->freq, r->hz);
	for (int k = 0; k < nf; k++)
		r->omega[k] = two_pi * r->hz[k];
	if (job->peak) {
		r->peak_hz = arena_alloc(arena, sizeof(double) * (size_t)n);
		r->peak_gain = arena_alloc(arena, sizeof(double) * (size_t)n);
		return;
	}
	r->width = pn_sweep_width(what_of(job), model->ny, model->nu);
	r->values = arena_alloc(arena, sizeof(double) * (size_t)n * (size_t)nf * (size_t)r->width);
}

typedef struct {           /* the first failing point: its status, step and frequency */
	int status, model;
	double hz;
} Failure;

/* Sweeps the nm models sys[], which are steps first .. first+nm-1, into r; on a failure
 * fills *f and returns its status. */
static int sweep_batch(const SweepJob *job, int first, int nm, const pn_ss *sys, Results *r,
                       Failure *f)
{
	int nf = job->freq.n, threads = analysis_threads(job->opt), bad_model, bad_freq, status;
	double bad_hz;
	if (job->peak) {
		double bad_omega;
		int channel = job->channel_in ? 0 : -1;
		pn_sweep_peak_opts po = {channel, channel, threads};
		status = pn_sweep_peak(nm, sys, nf, r->omega, &po, r->peak_hz + first, r->peak_gain + first, &bad_model,
		                       &bad_omega);
		for (int m = first; !status && m < first + nm; m++)
			r->peak_hz[m] /= two_pi;
		bad_hz = status ? bad_omega / two_pi : 0.0;
	} else {
		pn_sweep_opts o = {what_of(job), 0, threads};
		status = pn_sweep(nm, sys, nf, r->omega, &o, r->values + (size_t)first * nf * (size_t)r->width, NULL,
		                  &bad_model, &bad_freq);
		bad_hz = status && bad_freq >= 0 ? r->hz[bad_freq] : 0.0;
	}
	if (status)
		*f = (Failure){status, bad_model >= 0 ? first + bad_model : -1, bad_hz};
	return status;
}

/* Models are built and swept a batch at a time, each step compiled into a scratch arena
 * released after it, so that memory does not grow with the number of steps beyond the
 * results (and --worst's mode tracks, followed as the models are built). The results do not
 * depend on the batching (pn_sweep's are bitwise independent of how its work is cut). As
 * when every model was built before any was swept, a step that fails to compile is reported
 * rather than an earlier step's failing point: after a failing batch the remaining steps are
 * still compiled, no longer swept. */
static int build_and_sweep(const SweepJob *job, Arena *arena, Diag *diag, Steps *st, Results *r,
                           SweepTracks **tracks)
{
	memset(st, 0, sizeof *st);
	int n = job->vary ? job->vary->n : 1, threads = analysis_threads(job->opt);
	int batch = 4 * threads > MIN_BATCH ? 4 * threads : MIN_BATCH;
	batch = batch < n ? batch : n;
	pn_ss *sys = calloc((size_t)batch, sizeof *sys);
	if (!sys)
		die("out of memory");
	Arena scratch;
	arena_init(&scratch);
	Failure failed = {0};
	int status = 0;
	for (int first = 0; !status && first < n; first += batch) {
		int nm = n - first < batch ? n - first : batch, built;
		for (built = 0; !status && built < nm; built++) {
			status = build_step(job, arena, &scratch, diag, first + built, st, &sys[built]);
			arena_free(&scratch);
		}
		built -= status != 0;   /* the failed step made no model */
		if (!status && first == 0)
			start_results(job, arena, n, &sys[0], r);
		if (!status && !failed.status)
			sweep_batch(job, first, nm, sys, r, &failed);
		for (int m = 0; !status && job->worst && m < nm; m++)
			cli_sweep_worst_follow(tracks, n, first + m, &sys[m]);
		for (int m = 0; m < built; m++)
			pn_ss_destroy(&sys[m]);
	}
	free(sys);
	if (!status && failed.status)
		status = report_failure(job, arena, diag, failed.status, failed.model, failed.hz);
	st->n = status ? 0 : n;
	return status;
}

/* The job's models swept into r, and for --worst the worst value of the param. */
static int compute(const SweepJob *job, Arena *arena, Diag *diag, Steps *st, Results *r)
{
	SweepTracks *tracks = NULL;
	int status = build_and_sweep(job, arena, diag, st, r, &tracks);
	if (!status && job->worst)
		status = cli_sweep_worst(job, arena, diag, tracks, r->omega, r->peak_gain, &r->worst);
	cli_sweep_worst_tracks_free(tracks);
	return status;
}

/* ---- the CSV -------------------------------------------------------------------------- */

static void write_header(FILE *fp, const SweepJob *job, int width)
{
	if (job->vary) {
		escape_csv(fp, job->vary->name);
		fputc(',', fp);
	}
	if (job->peak)
		fprintf(fp, "peak_freq_hz,peak_gain\n");
	else if (job->channel_in)
		fprintf(fp, "freq_hz,re,im,mag,phase_deg\n");
	else {
		fprintf(fp, "freq_hz");
		for (int i = 1; i <= width; i++)
			fprintf(fp, ",sigma_%d", i);
		fprintf(fp, "\n");
	}
}

static void write_rows(FILE *fp, const SweepJob *job, const Steps *st, const Results *r)
{
	int nf = job->freq.n;
	for (int m = 0; m < st->n; m++) {
		if (job->peak) {
			if (job->vary)
				fprintf(fp, "%.12e,", job->vary->declared[m]);
			fprintf(fp, "%.12e,%.12e\n", r->peak_hz[m], r->peak_gain[m]);
			if (job->worst && m == st->n - 1)
				fprintf(fp, "%.12e,%.12e,%.12e\n", r->worst.declared, r->worst.peak_hz, r->worst.peak_gain);
			continue;
		}
		for (int k = 0; k < nf; k++) {
			const double *v = r->values + ((size_t)m * nf + (size_t)k) * (size_t)r->width;
			if (job->vary)
				fprintf(fp, "%.12e,", job->vary->declared[m]);
			fprintf(fp, "%.12e", r->hz[k]);
			if (job->channel_in) {
				double mag, phase;
				pn_mag_phase(v[0], v[1], &mag, &phase);
				fprintf(fp, ",%.12e,%.12e,%.12e,%.12e", v[0], v[1], mag, phase);
			} else {
				for (int i = 0; i < r->width; i++)
					fprintf(fp, ",%.12e", v[i]);
			}
			fprintf(fp, "\n");
		}
	}
}

static int write_csv(const SweepJob *job, const Steps *st, const Results *r)
{
	OutFile out;
	if (outfile_open(&out, job->output))
		return EXIT_MODEL;
	write_header(out.fp, job, r->width);
	write_rows(out.fp, job, st, r);
	return outfile_commit(&out) ? EXIT_MODEL : 0;
}

/* ---- the figure ------------------------------------------------------------------------ */

static const char *file_base(const char *path)
{
	const char *slash = strrchr(path, '/');
	return slash ? slash + 1 : path;
}

/* The legend entry of step m: the analysis name (when figures are merged) and the value. */
static const char *curve_label(Arena *arena, const SweepJob *job, const Steps *st, int m)
{
	const char *step = vary_step_text(arena, job->vary, m);
	if (job->name)
		return *step ? arena_printf(arena, "%s, %s", job->name, step) : job->name;
	return *step ? step : arena_printf(arena, "%s -> %s", st->in_label, st->out_label);
}

/* Returns 1 for a new figure (whose title and axes the caller sets), 0 when merging into
 * one that already has them. */
static int start_figure(Figure *fig, const char *kind, int panels, const char *title)
{
	if (fig->kind)
		return 0;
	fig->kind = kind;
	fig->title = title;
	fig->n_panels = panels;
	return 1;
}

static void sigma_figure(Arena *arena, const SweepJob *job, const Steps *st, const Results *r, Figure *fig)
{
	PlotPanel *p = &fig->panels[0];
	if (start_figure(fig, "sigma", 1, arena_printf(arena, "singular values of %s -> %s (%s)", st->in_label,
	                                                 st->out_label, file_base(job->file)))) {
		p->xlabel = "frequency (Hz)";
		p->ylabel = arena_printf(arena, "singular values (%s per %s)",
		                         analysis_group_units(arena, &st->net, st->out->name, 0),
		                         analysis_group_units(arena, &st->net, st->in->name, 1));
		p->logx = p->logy = 1;
	}
	for (int m = 0; m < st->n; m++)
		for (int i = 0; i < r->width; i++) {
			PlotCurve c = {i == 0 ? curve_label(arena, job, st, m) : NULL, job->freq.n, r->hz,
			               r->values + (size_t)m * job->freq.n * r->width + i, r->width, fig->n_colors + m, 0, 0};
			plot_add_curve(arena, p, &c);
		}
	fig->n_colors += st->n;
}

static void bode_figure(Arena *arena, const SweepJob *job, const Steps *st, const Results *r, Figure *fig)
{
	int nf = job->freq.n;
	PlotPanel *mag = &fig->panels[0], *phase = &fig->panels[1];
	if (start_figure(fig, "bode", 2, arena_printf(arena, "%s -> %s (%s)", st->in_label, st->out_label,
	                                                file_base(job->file)))) {
		mag->xlabel = phase->xlabel = "frequency (Hz)";
		mag->ylabel = arena_printf(arena, "|%s / %s| (%s per %s)", st->out_label, st->in_label,
		                           analysis_output_unit(&st->net, st->out->name, job->channel_out - 1),
		                           analysis_input_unit(&st->net, st->in->name, job->channel_in - 1));
		phase->ylabel = "phase (deg)";
		mag->logx = mag->logy = phase->logx = 1;
	}
	for (int m = 0; m < st->n; m++) {
		double *mg = arena_alloc(arena, sizeof(double) * (size_t)nf);
		double *ph = arena_alloc(arena, sizeof(double) * (size_t)nf);
		for (int k = 0; k < nf; k++)
			pn_mag_phase(r->values[2 * ((size_t)m * nf + k)], r->values[2 * ((size_t)m * nf + k) + 1], &mg[k], &ph[k]);
		PlotCurve c = {curve_label(arena, job, st, m), nf, r->hz, mg, 1, fig->n_colors + m, 0, 0};
		plot_add_curve(arena, mag, &c);
		c.y = ph;
		c.label = NULL;
		plot_add_curve(arena, phase, &c);
	}
	fig->n_colors += st->n;
}

static void peak_figure(Arena *arena, const SweepJob *job, const Steps *st, const Results *r, Figure *fig)
{
	const char *gain = job->channel_in ? arena_printf(arena, "|%s / %s|", st->out_label, st->in_label)
	                                   : arena_printf(arena, "max singular value of %s -> %s", st->in_label, st->out_label);
	PlotPanel *p = &fig->panels[0];
	if (start_figure(fig, "peak", 1, arena_printf(arena, "peak %s over %g..%g Hz (%s)", gain, job->freq.start,
	                                                job->freq.stop, file_base(job->file)))) {
		p->xlabel = job->vary ? arena_printf(arena, "%s (%s)", job->vary->name, job->vary->unit ? job->vary->unit : "SI")
		                      : "(no parameter)";
		p->ylabel = "peak gain (SI)";
		p->logy = 1;
	}
	double *x = arena_alloc(arena, sizeof(double) * (size_t)st->n);
	for (int m = 0; m < st->n; m++)
		x[m] = job->vary ? job->vary->declared[m] : 0.0;
	PlotCurve c = {job->name ? job->name : gain, st->n, x, r->peak_gain, 1, fig->n_colors, 1, 0};
	plot_add_curve(arena, p, &c);
	fig->n_colors++;
	if (job->worst) {   /* the worst value, found between the steps: a point of its own */
		double *point = arena_alloc(arena, 2 * sizeof(double));   /* the figure outlives *r */
		point[0] = r->worst.declared;
		point[1] = r->worst.peak_gain;
		PlotCurve w = {arena_printf(arena, "worst %s = %.7g", job->vary->name, r->worst.declared), 1, &point[0],
		               &point[1], 1, fig->n_colors++, 1, 0};
		plot_add_curve(arena, p, &w);
	}
}

static int same_kind(const SweepJob *job, Diag *diag, const Figure *fig, const char *kind)
{
	if (!fig->kind || !strcmp(fig->kind, kind))
		return 0;
	diag_error(diag, job->locs.block, "this analysis draws a %s plot into a figure that already holds a %s plot",
	           kind, fig->kind);
	return EXIT_MODEL;
}

int cli_sweep_job_run(const SweepJob *job, Arena *arena, Diag *diag, Figure *fig)
{
	const char *kind = job->peak ? "peak" : job->channel_in ? "bode" : "sigma";
	if (fig && same_kind(job, diag, fig, kind))
		return EXIT_MODEL;
	Steps st;
	Results r = {0};
	int status = compute(job, arena, diag, &st, &r);
	if (!status)
		status = write_csv(job, &st, &r);
	if (!status && fig) {
		if (job->peak)
			peak_figure(arena, job, &st, &r, fig);
		else if (job->channel_in)
			bode_figure(arena, job, &st, &r, fig);
		else
			sigma_figure(arena, job, &st, &r, fig);
	}
	return status;
}

/* ---- the command ---------------------------------------------------------------------- */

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

int cli_sweep(const Options *opt, Arena *arena, Diag *diag)
{
	if (!opt->from || !opt->to)
		return usage("sweep needs --from IN and --to OUT (an input and an output of the netlist)");
	if (!opt->freq)
		return usage("sweep needs --freq START:STOP:N[:log|:lin] (Hz)");
	if (opt->sigma && opt->channel)
		return usage("--sigma and --channel exclude each other");
	if (opt->worst && (!opt->peak || !opt->vary))
		return usage("--worst needs --peak and --vary (it is the worst value of the varied param)");
	SweepJob job = {0};
	job.file = opt->file;
	job.from = opt->from;
	job.to = opt->to;
	job.peak = opt->peak;
	job.worst = opt->worst;
	job.opt = opt;
	job.output = opt->output;
	if (analysis_freq_grid_parse(opt->freq, &job.freq))
		return EXIT_USAGE;
	if (declare_analysis_freq_grid_check(diag, NULL, &job.freq))
		return EXIT_USAGE;
	if (opt->channel && parse_channel(opt->channel, &job.channel_in, &job.channel_out))
		return EXIT_USAGE;
	Vary vary;
	if (opt->vary) {
		int status = vary_from_options(arena, diag, opt, &vary);
		if (status)
			return status;
		job.vary = &vary;
	}
	if (analysis_check_size(opt, job.vary, job.freq.n))
		return EXIT_USAGE;
	Figure fig = {0};
	int status = cli_sweep_job_run(&job, arena, diag, opt->plot ? &fig : NULL);
	if (!status && opt->plot && plot_write_svg(&fig, opt->plot))
		status = EXIT_MODEL;
	return status;
}
