/* cli_sweep.c — `portnet sweep`: the frequency response from one input group to one output
 * group, for each value of a --vary sweep: its singular values (--sigma, the default), one
 * channel (--channel I,J), or the peak gain over the band (--peak). The job runs on
 * libportnet's threaded sweep (pn_sweep, pn_sweep_peak); see docs/ANALYSES.md.
 *
 * CSV columns (a contract: scripts read them):
 *   --sigma    [PARAM,]freq_hz,sigma_1,...,sigma_k      (descending, k = min(#IN, #OUT))
 *   --sigma-max [PARAM,]freq_hz,sigma_max              (σ̄ alone: cheaper than all k)
 *   --channel  [PARAM,]freq_hz,re,im,mag,phase_deg
 *   --peak     [PARAM,]peak_freq_hz,peak_gain          (σ̄, or |G_IJ| with --channel)
 * PARAM is the --vary name, its values in the param's declared unit; rows go parameter
 * value by parameter value, frequencies ascending. Numbers %.12e (numfmt.c: the same bytes,
 * formatted on the threads in row order). With --peak --vary
 * --worst, one more row last: the worst value of PARAM, found between the steps. */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "declare_analysis.h"
#include "escape.h"
#include "mpi_split.h"
#include "numfmt.h"
#include "resolve.h"

static const double two_pi = 6.283185307179586476925286766559;

/* Models swept at a time: at least this many, and four per thread. With the rows streamed
 * to the output, fewer when their points would pass CHUNK_POINTS, and a model's grid cut
 * into chunks of CHUNK_POINTS when it alone passes it: memory does not grow with the number
 * of frequencies (nor of steps). */
enum { MIN_BATCH = 64, CHUNK_POINTS = 65536 };
/* Rows a formatting thread takes at least (fewer: not worth a thread). */
enum { MIN_ROWS_PER_THREAD = 512 };

typedef struct {           /* what every step shares, from the first */
	int n;                  /* steps computed */
	int first;              /* the first step computed here (MPI: this rank's first) */
	Netlist net;            /* of the first step: the units of the signals */
	const SignalGroup *in, *out;
	const char *in_label, *out_label;   /* "d", "acc" or "d.Tx", "acc.rx" */
} Steps;

typedef struct {
	double *hz, *omega;     /* the grid */
	int width;              /* doubles per point */
	double *values;         /* held: n_models * n_freq * width (arena); streamed: one chunk (malloc) */
	double *peak_hz, *peak_gain;
	SweepWorst worst;       /* job->worst */
} Results;

/* The CSV, its rows formatted on threads (numfmt.c), each thread a run of rows into its own
 * buffer, the buffers then written in row order: the bytes do not depend on the threads. */
typedef struct {
	OutFile out;
	int open;
	int threads;
	NumfmtBuf *bufs;        /* one per thread */
} Csv;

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
	if (analysis_compile_step(k != st->first ? scratch : arena, diag, job->file, job->opt, job->vary, k, &net,
	                          &model))
		return EXIT_MODEL;
	if (k == st->first) {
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

/* ---- the CSV -------------------------------------------------------------------------- */

static int what_of(const SweepJob *job)
{
	return job->channel_in ? PN_SWEEP_RESPONSE : job->sigma_max ? PN_SWEEP_SIGMA_MAX : PN_SWEEP_SIGMA;
}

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
	else if (job->sigma_max)
		fprintf(fp, "freq_hz,sigma_max\n");
	else {
		fprintf(fp, "freq_hz");
		for (int i = 1; i <= width; i++)
			fprintf(fp, ",sigma_%d", i);
		fprintf(fp, "\n");
	}
}

/* Opens the output and writes the header; 0, or EXIT_MODEL after a message. An MPI rank
 * other than 0 writes its rows to a scratch file instead, which mpi_split_join sends to 0. */
static int csv_open(Csv *csv, const SweepJob *job, int width)
{
	int rank = mpi_split_rank();
	memset(&csv->out, 0, sizeof csv->out);
	csv->out.held = rank > 0;
	if (rank > 0 ? !(csv->out.fp = mpi_split_sink()) : outfile_open_held(&csv->out, job->output) != 0)
		return EXIT_MODEL;
	csv->open = 1;
	csv->threads = analysis_threads(job->opt);
	csv->bufs = calloc((size_t)csv->threads, sizeof *csv->bufs);
	if (!csv->bufs)
		die("out of memory");
	if (rank == 0)
		write_header(csv->out.fp, job, width);
	return 0;
}

/* Commits (or, after a failure, aborts) the output; returns status, or EXIT_MODEL when the
 * commit fails. */
static int csv_close(Csv *csv, int status)
{
	for (int t = 0; csv->bufs && t < csv->threads; t++)
		free(csv->bufs[t].text);
	free(csv->bufs);
	csv->bufs = NULL;
	if (!csv->open)
		return status;
	csv->open = 0;
	if (status || mpi_split_rank() > 0) {   /* a rank's scratch file has been sent */
		outfile_abort(&csv->out);
		return status;
	}
	return outfile_commit(&csv->out) ? EXIT_MODEL : 0;
}

typedef struct {           /* a run of rows of one block of results */
	const SweepJob *job;
	const Results *r;
	const double *values;   /* the block: row j at values + j width */
	int first_model, first_freq, n_freq;   /* row j is model first_model + j / n_freq,
	                                          frequency first_freq + j % n_freq */
	size_t lo, hi;          /* rows lo .. hi-1 */
	NumfmtBuf *buf;
} RowRun;

static void format_rows(const RowRun *run)
{
	const SweepJob *job = run->job;
	const Results *r = run->r;
	NumfmtBuf *b = run->buf;
	b->len = 0;
	for (size_t j = run->lo; j < run->hi; j++) {
		int m = run->first_model + (int)(j / (size_t)run->n_freq);
		int k = run->first_freq + (int)(j % (size_t)run->n_freq);
		const double *v = run->values + j * (size_t)r->width;
		if (job->vary) {
			numfmt_buf_e12(b, job->vary->declared[m]);
			numfmt_buf_char(b, ',');
		}
		numfmt_buf_e12(b, r->hz[k]);
		if (job->channel_in) {
			double mag, phase;
			pn_mag_phase(v[0], v[1], &mag, &phase);
			double cols[4] = {v[0], v[1], mag, phase};
			for (int i = 0; i < 4; i++) {
				numfmt_buf_char(b, ',');
				numfmt_buf_e12(b, cols[i]);
			}
		} else {
			for (int i = 0; i < r->width; i++) {
				numfmt_buf_char(b, ',');
				numfmt_buf_e12(b, v[i]);
			}
		}
		numfmt_buf_char(b, '\n');
	}
}

static void *format_thread(void *run)
{
	format_rows(run);
	return NULL;
}

/* Rows lo .. hi-1 of a block, formatted on up to csv->threads threads and written in order. */
static void write_run(Csv *csv, RowRun run, size_t lo, size_t hi)
{
	size_t rows = hi - lo;
	int threads = csv->threads;
	while (threads > 1 && rows / (size_t)threads < MIN_ROWS_PER_THREAD)
		threads--;
	RowRun runs[threads];
	pthread_t ids[threads];
	int started[threads];
	for (int t = 0; t < threads; t++) {
		runs[t] = run;
		runs[t].lo = lo + rows * (size_t)t / (size_t)threads;
		runs[t].hi = lo + rows * (size_t)(t + 1) / (size_t)threads;
		runs[t].buf = &csv->bufs[t];
		started[t] = t > 0 && pthread_create(&ids[t], NULL, format_thread, &runs[t]) == 0;
	}
	format_rows(&runs[0]);
	for (int t = 1; t < threads; t++) {
		if (started[t])
			pthread_join(ids[t], NULL);
		else
			format_rows(&runs[t]);   /* no thread to be had: formatted here */
	}
	for (int t = 0; t < threads; t++)
		fwrite(csv->bufs[t].text ? csv->bufs[t].text : "", 1, csv->bufs[t].len, csv->out.fp);
}

/* The rows of a block: models first_model .. first_model + n_models - 1 at frequencies
 * first_freq .. first_freq + n_freq - 1, values in pn_sweep's order; CHUNK_POINTS at a time,
 * so that the text held does not grow with the block. */
static void write_block(Csv *csv, const SweepJob *job, const Results *r, const double *values,
                        int first_model, int n_models, int first_freq, int n_freq)
{
	RowRun run = {job, r, values, first_model, first_freq, n_freq, 0, 0, NULL};
	size_t rows = (size_t)n_models * (size_t)n_freq;
	for (size_t lo = 0; lo < rows; lo += CHUNK_POINTS)
		write_run(csv, run, lo, rows - lo < CHUNK_POINTS ? rows : lo + CHUNK_POINTS);
}

static void write_peak_rows(FILE *fp, const SweepJob *job, const Steps *st, const Results *r)
{
	for (int m = 0; m < st->n; m++) {
		if (job->vary)
			fprintf(fp, "%.12e,", job->vary->declared[m]);
		fprintf(fp, "%.12e,%.12e\n", r->peak_hz[m], r->peak_gain[m]);
		if (job->worst && m == st->n - 1)
			fprintf(fp, "%.12e,%.12e,%.12e\n", r->worst.declared, r->worst.peak_hz, r->worst.peak_gain);
	}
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

typedef struct {           /* how the steps are cut into batches, and a batch's grid into chunks */
	int batch;              /* models per batch */
	int chunk;              /* frequencies per pn_sweep call */
	Csv *csv;               /* NULL: the results are held for the figure */
} Plan;

static Plan plan_of(const SweepJob *job, int n, Csv *csv)
{
	int threads = analysis_threads(job->opt), nf = job->freq.n;
	int batch = 4 * threads > MIN_BATCH ? 4 * threads : MIN_BATCH;
	if (csv && !job->peak && batch > CHUNK_POINTS / nf)
		batch = CHUNK_POINTS / nf > 0 ? CHUNK_POINTS / nf : 1;
	batch = batch < n ? batch : n;
	int chunk = csv && !job->peak && batch == 1 && nf > CHUNK_POINTS ? CHUNK_POINTS : nf;
	return (Plan){batch, chunk, csv};
}

/* The grid, and the result arrays for n models like model (every step's subsystem has its
 * inputs and outputs). Held, they stay in arena: the figure draws from them. */
static void start_results(const SweepJob *job, Arena *arena, int n, const pn_ss *model, const Plan *plan,
                          Results *r)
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
	size_t points = plan->csv ? (size_t)plan->batch * (size_t)plan->chunk : (size_t)n * (size_t)nf;
	size_t bytes = sizeof(double) * points * (size_t)r->width;
	r->values = plan->csv ? malloc(bytes) : arena_alloc(arena, bytes);
	if (!r->values)
		die("out of memory");
}

typedef struct {           /* the first failing point: its status, step and frequency */
	int status, model;
	double hz;
} Failure;

static int sweep_peaks(const SweepJob *job, int first, int nm, const pn_ss *sys, Results *r, Failure *f)
{
	int threads = analysis_threads(job->opt), bad_model, channel = job->channel_in ? 0 : -1;
	double bad_omega;
	pn_sweep_peak_opts po = {channel, channel, threads};
	int status = pn_sweep_peak(nm, sys, job->freq.n, r->omega, &po, r->peak_hz + first, r->peak_gain + first,
	                           &bad_model, &bad_omega);
	for (int m = first; !status && m < first + nm; m++)
		r->peak_hz[m] /= two_pi;
	if (status)
		*f = (Failure){status, bad_model >= 0 ? first + bad_model : -1, bad_omega / two_pi};
	return status;
}

/* Sweeps the nm models sys[], which are steps first .. first+nm-1, into r, a chunk of the
 * grid at a time, streaming each chunk's rows when the plan has a CSV; on a failure fills *f
 * and returns its status. */
static int sweep_batch(const SweepJob *job, const Plan *plan, int first, int nm, const pn_ss *sys,
                       Results *r, Failure *f)
{
	if (job->peak)
		return sweep_peaks(job, first, nm, sys, r, f);
	int nf = job->freq.n, bad_model, bad_freq;
	pn_sweep_opts o = {what_of(job), 0, analysis_threads(job->opt)};
	for (int f0 = 0; f0 < nf; f0 += plan->chunk) {
		int fc = nf - f0 < plan->chunk ? nf - f0 : plan->chunk;
		double *values = plan->csv ? r->values : r->values + (size_t)first * nf * (size_t)r->width;
		int status = pn_sweep(nm, sys, fc, r->omega + f0, &o, values, NULL, &bad_model, &bad_freq);
		if (status) {
			*f = (Failure){status, bad_model >= 0 ? first + bad_model : -1, bad_freq >= 0 ? r->hz[f0 + bad_freq] : 0.0};
			return status;
		}
		if (plan->csv)
			write_block(plan->csv, job, r, values, first, nm, f0, fc);
	}
	return 0;
}

/* Models are built and swept a batch at a time, each step compiled into a scratch arena
 * released after it, so that memory does not grow with the number of steps beyond the
 * results (and --worst's mode tracks, followed as the models are built). The results do not
 * depend on the batching (pn_sweep's are bitwise independent of how its work is cut). As
 * when every model was built before any was swept, a step that fails to compile is reported
 * rather than an earlier step's failing point: after a failing batch the remaining steps are
 * still compiled, no longer swept. With a CSV in the plan, the output opens once the first
 * step has compiled and the rows go to it batch by batch. */
static int build_and_sweep(const SweepJob *job, Arena *arena, Diag *diag, const Plan *plan, Steps *st,
                           Results *r, SweepTracks **tracks)
{
	memset(st, 0, sizeof *st);
	int n = job->vary ? job->vary->n : 1, batch = plan->batch, last = n;
	if (plan->csv)   /* streamed: this MPI rank's steps (all of them in one process) */
		mpi_split_range(n, &st->first, &last);
	pn_ss *sys = calloc((size_t)batch, sizeof *sys);
	if (!sys)
		die("out of memory");
	Arena scratch;
	arena_init(&scratch);
	Failure failed = {0};
	int status = 0;
	for (int first = st->first; !status && first < last; first += batch) {
		int nm = last - first < batch ? last - first : batch, built;
		for (built = 0; !status && built < nm; built++) {
			status = build_step(job, arena, &scratch, diag, first + built, st, &sys[built]);
			arena_free(&scratch);
		}
		built -= status != 0;   /* the failed step made no model */
		if (!status && first == st->first) {
			start_results(job, arena, n, &sys[0], plan, r);
			if (plan->csv)
				status = csv_open(plan->csv, job, r->width);
		}
		if (!status && !failed.status)
			sweep_batch(job, plan, first, nm, sys, r, &failed);
		for (int m = 0; !status && job->worst && m < nm; m++)
			cli_sweep_worst_follow(tracks, n, first + m, &sys[m]);
		for (int m = 0; m < built; m++)
			pn_ss_destroy(&sys[m]);
	}
	free(sys);
	if (plan->csv)
		free(r->values);
	if (!status && failed.status)
		status = report_failure(job, arena, diag, failed.status, failed.model, failed.hz);
	st->n = status ? 0 : n;
	return status;
}

/* The job's models swept into r, and for --worst the worst value of the param. */
static int compute(const SweepJob *job, Arena *arena, Diag *diag, const Plan *plan, Steps *st, Results *r)
{
	SweepTracks *tracks = NULL;
	int status = build_and_sweep(job, arena, diag, plan, st, r, &tracks);
	if (!status && job->worst)
		status = cli_sweep_worst(job, arena, diag, tracks, r->omega, r->peak_gain, &r->worst);
	cli_sweep_worst_tracks_free(tracks);
	return status;
}

/* The held results (a figure's, or --peak's one row a step) written whole. */
static int write_held(const SweepJob *job, const Steps *st, const Results *r)
{
	Csv csv = {0};
	int status = csv_open(&csv, job, r->width);
	if (!status && job->peak)
		write_peak_rows(csv.out.fp, job, st, r);
	else if (!status)
		write_block(&csv, job, r, r->values, 0, st->n, 0, job->freq.n);
	return csv_close(&csv, status);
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
	Csv csv = {0};
	/* rows are streamed as they are computed, unless the figure needs them all, or --peak
	 * (one row a step, --worst's last) */
	Plan plan = plan_of(job, job->vary ? job->vary->n : 1, fig || job->peak ? NULL : &csv);
	if (!plan.csv && mpi_split_alone())
		return 0;   /* held results are not split across MPI ranks: rank 0 computes them all */
	int status = compute(job, arena, diag, &plan, &st, &r);
	if (plan.csv)
		status = csv_close(&csv, mpi_split_join(csv.open ? csv.out.fp : NULL, status));
	else if (!status)
		status = write_held(job, &st, &r);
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
	char msg[1024];
	vsnprintf(msg, sizeof msg, fmt, ap);
	diag_line(stderr, "portnet: error: %s", msg);
	fprintf(stderr, "(portnet --help lists the commands and options)\n");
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
	if (opt->sigma + opt->sigma_max + (opt->channel != NULL) > 1)
		return usage("--sigma, --sigma-max and --channel exclude each other");
	if (opt->sigma_max && opt->peak)
		return usage("--peak is the peak of the largest singular value already: drop --sigma-max");
	if (opt->worst && (!opt->peak || !opt->vary))
		return usage("--worst needs --peak and --vary (it is the worst value of the varied param)");
	SweepJob job = {0};
	job.file = opt->file;
	job.from = opt->from;
	job.to = opt->to;
	job.peak = opt->peak;
	job.sigma_max = opt->sigma_max;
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
