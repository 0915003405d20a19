/* cli_run.c — `portnet run FILE [--analysis NAME]`: executes the netlist's analysis blocks in
 * order, each writing the files it names (relative to the current directory, as SPICE does).
 *
 *   analysis sweep NAME {
 *     from = IN; to = OUT;                     # an input and an output of the netlist
 *     freq = log(1 Hz, 1 kHz, 2000);           # or lin(START, STOP, N)
 *     show = sigma;                            # or channel(I, J), peak(sigma), peak(channel(I, J))
 *     vary P = START : STEP : STOP;            # optional: one curve per value of param P
 *     set P = VALUE;                           # optional, repeatable: a param for this analysis
 *     output = "NAME.csv";                     # optional (default NAME.csv)
 *     plot = "NAME.svg";                       # optional: analyses naming one plot share it
 *   }
 *   analysis campbell NAME {
 *     vary P = START : STEP : STOP;            # required
 *     band = (50 Hz, 300 Hz);                  # optional
 *     set ...; output = ...; plot = ...;
 *   }
 * The blocks are read and checked by the resolver (declare_analysis.c) into typed jobs;
 * pointing and harmonic ones are run by the pointing command (cli_pointing.c).
 * The CSV columns are those of `portnet sweep` and `portnet campbell`. With --analysis NAME
 * only that block runs, and -o / --plot then replace the files it names. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "declare_analysis.h"
#include "resolve.h"

/* The analysis's own options: its `set` items, then the command line's --param overrides
 * of other params (an analysis's set, or its vary, wins over the command line). */
static int options_for(Arena *arena, Diag *diag, const Options *cmd, const Analysis *a, const char *vary_name,
                       Options *out)
{
	*out = *cmd;
	out->n_overrides = 0;
	for (int k = 0; k < a->n_sets; k++)   /* at most DECLARE_ANALYSIS_MAX_SETS */
		out->overrides[out->n_overrides++] =
			(ParamOverride){a->sets[k].param->name, resolve_value_text(arena, a->sets[k].param, a->sets[k].si)};
	for (int i = 0; i < cmd->n_overrides; i++) {
		const char *name = cmd->overrides[i].name;
		int shadowed = vary_name && !strcmp(vary_name, name);
		for (int j = 0; j < out->n_overrides; j++)
			shadowed |= !strcmp(out->overrides[j].name, name);
		if (!shadowed && out->n_overrides == CLI_MAX_OVERRIDES) {
			diag_error(diag, &a->loc, "analysis '%s': its set items and the --param options come to more than %d params",
			           a->name, CLI_MAX_OVERRIDES);
			return -1;
		}
		if (!shadowed)
			out->overrides[out->n_overrides++] = cmd->overrides[i];
	}
	return 0;
}

_Static_assert((int)DECLARE_ANALYSIS_MAX_SETS <= (int)CLI_MAX_OVERRIDES, "a block's set items fit the overrides");

/* ---- the two kinds ------------------------------------------------------------------------- */

typedef struct {          /* a figure, by the path it is written to */
	const char *path;
	Figure fig;
	int failed;
} NamedFigure;

typedef struct {
	Arena *arena;
	Diag *diag;
	const Options *opt;
	const Netlist *net;
	int single;               /* --analysis selected one block: -o and --plot apply to it */
	int n_figs;
	NamedFigure figs[64];
} Run;

/* Legends name the analysis only when its picture holds other analyses too. */
static const char *legend_name(const Run *run, const Analysis *a)
{
	int sharing = 0;
	for (int i = 0; a->plot && !run->single && i < run->net->n_analyses; i++) {
		const Analysis *other = &run->net->analyses[i];
		sharing += analysis_selected(run->opt, other) && other->plot && !strcmp(other->plot, a->plot);
	}
	return sharing > 1 ? a->name : NULL;
}

static Figure *figure_for(Run *run, const char *path, NamedFigure **named)
{
	*named = NULL;
	if (!path)
		return NULL;
	for (int i = 0; i < run->n_figs; i++)
		if (!strcmp(run->figs[i].path, path))
			return &(*named = &run->figs[i])->fig;
	if (run->n_figs == 64)
		die("more than 64 plots in one run");
	*named = &run->figs[run->n_figs++];
	(*named)->path = path;
	return &(*named)->fig;
}

static void files(const Run *run, const Analysis *a, const char **csv, const char **svg)
{
	*csv = a->output ? a->output : arena_printf(run->arena, "%s.csv", a->name);
	*svg = a->plot;
	if (run->single && run->opt->output)
		*csv = run->opt->output;
	if (run->single && run->opt->plot)
		*svg = run->opt->plot;
	if (run->opt->quiet)   /* portnet test compares the CSV only */
		*svg = NULL;
}

/* After a job: a failed one spoils the figure it shares (drawn at the end); a finished one
 * says what it wrote. Returns the job's status. */
static int job_done(Run *run, const Analysis *a, NamedFigure *named, const char *csv, const char *svg, int status)
{
	if (status && named)
		named->failed = 1;
	if (!status && !run->opt->quiet)
		diag_line(stdout, "%s: wrote %s%s%s", a->name, csv, svg ? " (plot " : "", svg ? arena_printf(run->arena, "%s)", svg) : "");
	return status;
}

/* The block's vary as a Vary, and its options. Returns 0 or EXIT_MODEL. */
static int vary_and_options(Run *run, const Analysis *a, Vary *vary, Options *opt)
{
	if (a->has_vary && analysis_vary_of(run->arena, run->diag, run->net, &a->vary, vary))
		return EXIT_MODEL;
	return options_for(run->arena, run->diag, run->opt, a, a->has_vary ? vary->name : NULL, opt) ? EXIT_MODEL : 0;
}

static int run_sweep(Run *run, const Analysis *a, const char *file)
{
	SweepJob job = {0};
	Vary vary;
	Options opt;
	const char *svg;
	job.file = file;
	job.name = legend_name(run, a);
	job.locs.block = &a->loc;
	job.from = a->from;
	job.to = a->to;
	job.locs.from = &a->from_loc;
	job.locs.to = &a->to_loc;
	job.freq = a->freq;
	job.locs.freq = &a->freq_loc;
	if (a->has_show) {
		job.locs.channel = &a->show_loc;
		job.peak = a->peak;
		job.channel_in = a->channel_in;
		job.channel_out = a->channel_out;
	}
	if (vary_and_options(run, a, &vary, &opt))
		return EXIT_MODEL;
	files(run, a, &job.output, &svg);
	job.vary = a->has_vary ? &vary : NULL;
	job.opt = &opt;
	NamedFigure *named;
	Figure *fig = figure_for(run, svg, &named);
	return job_done(run, a, named, job.output, svg, cli_sweep_job_run(&job, run->arena, run->diag, fig));
}

static int run_campbell(Run *run, const Analysis *a, const char *file)
{
	CampbellJob job = {0};
	Vary vary;
	Options opt;
	const char *svg;
	job.file = file;
	job.name = legend_name(run, a);
	job.locs.block = &a->loc;
	job.has_band = a->has_band;
	job.band_lo = a->band_lo;
	job.band_hi = a->band_hi;
	if (vary_and_options(run, a, &vary, &opt))
		return EXIT_MODEL;
	files(run, a, &job.output, &svg);
	job.vary = &vary;
	job.opt = &opt;
	NamedFigure *named;
	Figure *fig = figure_for(run, svg, &named);
	return job_done(run, a, named, job.output, svg, cli_campbell_job_run(&job, run->arena, run->diag, fig));
}

/* pointing and harmonic blocks: the pointing command runs one block by name. */
static int run_pointing_block(Run *run, const Analysis *a)
{
	Options opt = *run->opt;
	opt.analysis = a->name;
	if (!run->single)
		opt.output = opt.plot = NULL;
	return cli_pointing(&opt, run->arena, run->diag);
}

int cli_run(const Options *opt, Arena *arena, Diag *diag)
{
	Netlist net;
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	int n_selected = 0;
	for (int i = 0; i < net.n_analyses; i++)
		n_selected += analysis_selected(opt, &net.analyses[i]);
	if (!n_selected) {
		if (opt->analysis)
			diag_line(stderr, "portnet: error: %s has no analysis '%s'", opt->file, opt->analysis);
		else
			diag_line(stderr, "portnet: error: %s has no analysis block", opt->file);
		return EXIT_MODEL;
	}
	if (n_selected > 1 && (opt->output || opt->plot)) {
		diag_line(stderr, "portnet: error: -o and --plot name one file, and %s has %d analyses: use --analysis NAME",
		        opt->file, n_selected);
		return EXIT_USAGE;
	}
	if (analysis_name_outputs(arena, opt, &net))
		return EXIT_MODEL;   /* nothing is written when one output would replace an input */
	Run *run = calloc(1, sizeof *run);
	if (!run)
		die("out of memory");
	*run = (Run){arena, diag, opt, &net, n_selected == 1, 0, {{0}}};
	int failed = 0;
	for (int i = 0; i < net.n_analyses; i++) {
		const Analysis *a = &net.analyses[i];
		if (!analysis_selected(opt, a))
			continue;
		int status;
		if (a->kind == AN_SWEEP)
			status = run_sweep(run, a, opt->file);
		else if (a->kind == AN_CAMPBELL)
			status = run_campbell(run, a, opt->file);
		else
			status = run_pointing_block(run, a);
		failed |= status != 0;
	}
	for (int i = 0; i < run->n_figs; i++)
		if (!run->figs[i].failed && run->figs[i].fig.kind && plot_write_svg(&run->figs[i].fig, run->figs[i].path))
			failed = 1;
	free(run);
	return failed ? EXIT_MODEL : 0;
}
