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
 * pointing and harmonic blocks are run by the pointing command (cli_pointing.c).
 * The CSV columns are those of `portnet sweep` and `portnet campbell`. With --analysis NAME
 * only that block runs, and -o / --plot then replace the files it names. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "resolve.h"
#include "units.h"

typedef struct {
	Arena *arena;
	Diag *diag;
	const Netlist *net;
	const Block *b;
	const Options *opt;
} Reader;

static const Item *field(const Block *b, const char *name)
{
	for (int i = 0; i < b->n_items; i++)
		if (b->items[i]->kind == IT_FIELD && !strcmp(b->items[i]->name, name))
			return b->items[i];
	return NULL;
}

/* Every item must be one the kind takes, once (qualified items may repeat). */
static int check_items(Reader *r, const char *const *fields, int n_fields, const char *const *quals, int n_quals)
{
	int bad = 0;
	for (int i = 0; i < r->b->n_items; i++) {
		const Item *it = r->b->items[i];
		const char *const *list = it->kind == IT_QUALIFIED ? quals : fields;
		int n = it->kind == IT_QUALIFIED ? n_quals : n_fields, known = 0;
		const char *word = it->kind == IT_QUALIFIED ? it->qualifier : it->kind == IT_FIELD ? it->name : it->block->keyword;
		const Loc *loc = it->kind == IT_QUALIFIED ? &it->qualifier_loc : it->kind == IT_FIELD ? &it->name_loc : &it->loc;
		for (int k = 0; it->kind != IT_BLOCK && k < n; k++)
			known |= !strcmp(word, list[k]);
		if (!known) {
			const char *near = it->kind == IT_BLOCK ? NULL : diag_nearest(word, list, n);
			diag_error(r->diag, loc, "analysis %s '%s' has no %s '%s'%s%s%s", r->b->keyword, r->b->name,
			           it->kind == IT_QUALIFIED ? "qualified item" : it->kind == IT_FIELD ? "field" : "block",
			           word, near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
			bad = 1;
			continue;
		}
		if (it->kind == IT_FIELD && field(r->b, it->name) != it) {
			diag_error(r->diag, &it->name_loc, "'%s' is given twice", it->name);
			bad = 1;
		}
	}
	return bad ? -1 : 0;
}

static int expect(Reader *r, const Loc *loc, const char *what)
{
	diag_error(r->diag, loc, "%s", what);
	return -1;
}

/* A field that names a signal group: a plain name. */
static int name_field(Reader *r, const char *name, const char **out, const Loc **loc)
{
	const Item *it = field(r->b, name);
	if (!it)
		return expect(r, &r->b->name_loc, arena_printf(r->arena, "analysis %s '%s' needs '%s = NAME;'",
		                                                r->b->keyword, r->b->name, name));
	*loc = &it->value->loc;
	if (it->value->kind != EX_NAME || it->value->path->n != 1)
		return expect(r, &it->value->loc, arena_printf(r->arena, "'%s' is the name of an %s of the netlist",
		                                                name, !strcmp(name, "from") ? "input" : "output"));
	*out = it->value->path->names[0];
	return 0;
}

/* A file name: a string, or a dotted name such as fig14.csv. */
static int file_field(Reader *r, const char *name, const char *fallback, const char **out)
{
	const Item *it = field(r->b, name);
	*out = fallback;
	if (!it)
		return 0;
	const Expr *e = it->value;
	if (e->kind == EX_STRING && e->text[0]) {
		*out = e->text;
		return 0;
	}
	if (e->kind == EX_NAME) {
		const char *text = "";
		for (int i = 0; i < e->path->n; i++)
			text = arena_printf(r->arena, "%s%s%s", text, i ? "." : "", e->path->names[i]);
		*out = text;
		return 0;
	}
	return expect(r, &e->loc, arena_printf(r->arena, "'%s' is a file name, written as a string: %s = \"%s.%s\";",
	                                        name, name, r->b->name, !strcmp(name, "plot") ? "svg" : "csv"));
}

static int value_of(Reader *r, const Expr *e, Value *v)
{
	if (resolve_eval(r->arena, r->diag, r->net, e, v))
		return -1;
	if (!value_is_scalar(v))
		return expect(r, &e->loc, "expected a single number here");
	return 0;
}

static int frequency(Reader *r, const Expr *e, const char *what, double *hz)
{
	Value v;
	double scale;
	Dim dim;
	char bad[32];
	if (value_of(r, e, &v) || units_parse("Hz", &scale, &dim, bad, sizeof bad))
		return -1;
	if (value_check_dim(r->diag, &e->loc, what, &v, dim, "a frequency (Hz)"))
		return -1;
	*hz = v.v[0] / scale;
	return 0;
}

static int whole_number(Reader *r, const Expr *e, const char *what, int lo, int hi, int *out)
{
	Value v;
	if (value_of(r, e, &v))
		return -1;
	double x = v.v[0];
	if (!dim_is_none(v.dim[0]) || x != floor(x) || x < lo || x > hi)
		return expect(r, &e->loc, arena_printf(r->arena, "%s must be a whole number from %d to %d", what, lo, hi));
	*out = (int)x;
	return 0;
}

static int freq_field(Reader *r, FreqGrid *g, const Loc **loc)
{
	const Item *it = field(r->b, "freq");
	const char *form = "freq = log(START, STOP, N); or lin(START, STOP, N);";
	if (!it)
		return expect(r, &r->b->name_loc, arena_printf(r->arena, "analysis %s '%s' needs '%s'", r->b->keyword, r->b->name, form));
	const Expr *e = it->value;
	*loc = &e->loc;
	if (e->kind != EX_CALL || (strcmp(e->text, "log") && strcmp(e->text, "lin")) || e->n != 3)
		return expect(r, &e->loc, arena_printf(r->arena, "expected %s", form));
	g->log = !strcmp(e->text, "log");
	if (frequency(r, e->a[0], "freq START", &g->start) || frequency(r, e->a[1], "freq STOP", &g->stop)
	    || whole_number(r, e->a[2], "the number of frequencies", 1, 10000000, &g->n))
		return -1;
	return analysis_freq_grid_check(r->diag, &e->loc, g);
}

/* show = sigma | channel(I, J) | peak(sigma) | peak(channel(I, J)) */
static int show_field(Reader *r, SweepJob *job)
{
	const Item *it = field(r->b, "show");
	if (!it)
		return 0;
	const Expr *e = it->value;
	job->locs.channel = &e->loc;
	if (e->kind == EX_CALL && !strcmp(e->text, "peak") && e->n == 1) {
		job->peak = 1;
		e = e->a[0];
	}
	if (e->kind == EX_NAME && e->path->n == 1 && !strcmp(e->path->names[0], "sigma"))
		return 0;
	if (e->kind == EX_CALL && !strcmp(e->text, "channel") && e->n == 2)
		return whole_number(r, e->a[0], "the input channel I", 1, 1000000, &job->channel_in)
		       || whole_number(r, e->a[1], "the output channel J", 1, 1000000, &job->channel_out) ? -1 : 0;
	return expect(r, &e->loc, "show is sigma, channel(I, J), peak(sigma) or peak(channel(I, J))");
}

static const Param *find_param(Reader *r, const char *name, const Loc *loc)
{
	for (int i = 0; i < r->net->n_params; i++)
		if (!strcmp(r->net->params[i].name, name))
			return &r->net->params[i];
	const char **names = arena_alloc(r->arena, sizeof *names * (size_t)(r->net->n_params + 1));
	for (int i = 0; i < r->net->n_params; i++)
		names[i] = r->net->params[i].name;
	const char *near = diag_nearest(name, names, r->net->n_params);
	diag_error(r->diag, loc, "the netlist has no top-level param '%s'%s%s%s", name, near ? " (did you mean '" : "",
	           near ? near : "", near ? "'?)" : "");
	return NULL;
}

/* The value of e as text in p's declared unit, full precision, after a dimension check. */
static const char *param_value_text(Reader *r, const Param *p, const Expr *e)
{
	Value v;
	if (value_of(r, e, &v))
		return NULL;
	const char *want = p->unit ? p->unit : "the unit of the param";
	if (!dim_equal(v.dim[0], p->value.dim[0]) && v.v[0] != 0.0) {
		value_check_dim(r->diag, &e->loc, p->name, &v, p->value.dim[0], want);
		return NULL;
	}
	return resolve_value_text(r->arena, p, v.v[0]);
}

static const Item *qualified(const Block *b, const char *qualifier, int nth)
{
	for (int i = 0; i < b->n_items; i++)
		if (b->items[i]->kind == IT_QUALIFIED && !strcmp(b->items[i]->qualifier, qualifier) && nth-- == 0)
			return b->items[i];
	return NULL;
}

/* vary P = START : STEP : STOP, checked here (with locations), then made a Vary by
 * vary_parse from its text (its limit, VARY_MAX_VALUES, is checked here first so that the
 * message can point at the block). */
static int vary_item(Reader *r, Vary *vary, int required, int *present)
{
	const Item *it = qualified(r->b, "vary", 0);
	*present = it != NULL;
	if (!it)
		return required ? expect(r, &r->b->name_loc, arena_printf(r->arena,
		                         "analysis %s '%s' needs 'vary PARAM = START : STEP : STOP;'", r->b->keyword, r->b->name)) : 0;
	if (qualified(r->b, "vary", 1))
		return expect(r, &qualified(r->b, "vary", 1)->qualifier_loc, "an analysis varies one param");
	const Param *p = find_param(r, it->name, &it->name_loc);
	if (!p)
		return -1;
	if (it->value->kind != EX_RANGE)
		return expect(r, &it->value->loc, "vary takes START : STEP : STOP");
	const char *t[3];
	for (int i = 0; i < 3; i++)
		if (!(t[i] = param_value_text(r, p, it->value->a[i])))
			return -1;
	double v[3];
	for (int i = 0; i < 3; i++)
		v[i] = strtod(t[i], NULL);
	if (v[1] == 0.0 || (v[2] - v[0]) / v[1] < -1e-9)
		return expect(r, &it->value->loc, "the step must be non-zero and lead from START to STOP");
	if ((v[2] - v[0]) / v[1] + 1.0 > VARY_MAX_VALUES)   /* said here with a location */
		return expect(r, &it->value->loc, arena_printf(r->arena, "vary %s: %.3g values is more than the limit of %d",
		                                                p->name, floor((v[2] - v[0]) / v[1] + 1e-9) + 1.0, VARY_MAX_VALUES));
	const char *spec = arena_printf(r->arena, "%s=%s:%s:%s", p->name, t[0], t[1], t[2]);
	return vary_parse(r->arena, r->diag, r->net, spec, vary);
}

/* The analysis's own options: its `set` items, then the command line's --param overrides
 * of other params (an analysis's set, or its vary, wins over the command line). */
static int options_for(Reader *r, const char *vary_name, Options *out)
{
	*out = *r->opt;
	out->n_overrides = 0;
	for (int k = 0; qualified(r->b, "set", k); k++) {
		const Item *it = qualified(r->b, "set", k);
		const Param *p = find_param(r, it->name, &it->name_loc);
		const char *text = p ? param_value_text(r, p, it->value) : NULL;
		if (!text)
			return -1;
		if (out->n_overrides == CLI_MAX_OVERRIDES)
			return expect(r, &it->name_loc, arena_printf(r->arena, "more than %d params set in one analysis", CLI_MAX_OVERRIDES));
		for (int j = 0; j < out->n_overrides; j++)
			if (!strcmp(out->overrides[j].name, it->name))
				return expect(r, &it->name_loc, arena_printf(r->arena, "'set %s' is given twice", it->name));
		if (vary_name && !strcmp(vary_name, it->name))
			return expect(r, &it->name_loc, arena_printf(r->arena, "'%s' is varied: it cannot also be set", it->name));
		out->overrides[out->n_overrides++] = (ParamOverride){p->name, text};
	}
	for (int i = 0; i < r->opt->n_overrides; i++) {
		const char *name = r->opt->overrides[i].name;
		int shadowed = vary_name && !strcmp(vary_name, name);
		for (int j = 0; j < out->n_overrides; j++)
			shadowed |= !strcmp(out->overrides[j].name, name);
		if (!shadowed && out->n_overrides == CLI_MAX_OVERRIDES)
			return expect(r, &r->b->name_loc, arena_printf(r->arena, "analysis '%s': its set items and the --param "
			              "options come to more than %d params", r->b->name, CLI_MAX_OVERRIDES));
		if (!shadowed)
			out->overrides[out->n_overrides++] = r->opt->overrides[i];
	}
	return 0;
}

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
	int check_only;           /* portnet check: read every block, run none */
	int n_figs;
	NamedFigure figs[64];
} Run;

static const char *plot_text(Arena *arena, const Block *b)
{
	return analysis_field_text(arena, b, "plot", NULL);
}

/* Legends name the analysis only when its picture holds other analyses too. */
static const char *legend_name(const Run *run, const Block *b)
{
	const char *mine = plot_text(run->arena, b);
	int sharing = 0;
	for (int i = 0; mine && !run->single && i < run->net->n_analyses; i++) {
		const char *other = plot_text(run->arena, run->net->analyses[i]);
		sharing += analysis_selected(run->opt, run->net->analyses[i]) && other && !strcmp(other, mine);
	}
	return sharing > 1 ? b->name : NULL;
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

static int files(Run *run, Reader *r, const char **csv, const char **svg)
{
	const char *def = arena_printf(run->arena, "%s.csv", r->b->name);
	if (file_field(r, "output", def, csv) || file_field(r, "plot", NULL, svg))
		return -1;
	if (run->single && run->opt->output)
		*csv = run->opt->output;
	if (run->single && run->opt->plot)
		*svg = run->opt->plot;
	return 0;
}

/* After a job: a failed one spoils the figure it shares (drawn at the end); a finished one
 * says what it wrote. Returns the job's status. */
static int job_done(Run *run, const Reader *r, NamedFigure *named, const char *csv, const char *svg, int status)
{
	if (status && named)
		named->failed = 1;
	if (!status)
		printf("%s: wrote %s%s%s\n", r->b->name, csv, svg ? " (plot " : "", svg ? arena_printf(run->arena, "%s)", svg) : "");
	return status;
}

/* For check: the sweep's input and output are ones the netlist declares (the model itself is
 * not built, so channels are checked when the sweep runs). */
static int check_groups(Reader *r, const SweepJob *job)
{
	const Netlist *net = r->net;
	const char *names[2] = {job->from, job->to};
	const Loc *locs[2] = {job->locs.from, job->locs.to};
	for (int k = 0; k < 2; k++) {
		int n = k ? net->n_outputs : net->n_inputs, found = 0;
		for (int i = 0; i < n; i++)
			found |= !strcmp(k ? net->outputs[i].name : net->inputs[i].name, names[k]);
		if (!found) {
			diag_error(r->diag, locs[k] ? locs[k] : &r->b->name_loc, "the netlist has no %s '%s'",
			           k ? "output" : "input", names[k]);
			return EXIT_MODEL;
		}
	}
	return 0;
}

static int run_sweep(Run *run, Reader *r, const char *file)
{
	static const char *const fields[] = {"from", "to", "freq", "show", "output", "plot"};
	static const char *const quals[] = {"vary", "set"};
	SweepJob job = {0};
	Vary vary;
	Options opt;
	int has_vary;
	const char *svg;
	job.file = file;
	job.name = legend_name(run, r->b);
	job.locs.block = &r->b->name_loc;
	if (check_items(r, fields, 6, quals, 2) || name_field(r, "from", &job.from, &job.locs.from)
	    || name_field(r, "to", &job.to, &job.locs.to) || freq_field(r, &job.freq, &job.locs.freq)
	    || show_field(r, &job) || vary_item(r, &vary, 0, &has_vary)
	    || options_for(r, has_vary ? vary.name : NULL, &opt) || files(run, r, &job.output, &svg))
		return EXIT_MODEL;
	if (run->check_only)
		return check_groups(r, &job);
	job.vary = has_vary ? &vary : NULL;
	job.opt = &opt;
	NamedFigure *named;
	Figure *fig = figure_for(run, svg, &named);
	return job_done(run, r, named, job.output, svg, cli_sweep_job_run(&job, run->arena, run->diag, fig));
}

static int band_field(Reader *r, CampbellJob *job)
{
	const Item *it = field(r->b, "band");
	if (!it)
		return 0;
	const Expr *e = it->value;
	if (e->kind != EX_TUPLE || e->n != 2)
		return expect(r, &e->loc, "band = (FMIN, FMAX); two frequencies");
	if (frequency(r, e->a[0], "band FMIN", &job->band_lo) || frequency(r, e->a[1], "band FMAX", &job->band_hi))
		return -1;
	if (!(job->band_hi > job->band_lo) || job->band_lo < 0.0)
		return expect(r, &e->loc, "the band needs 0 <= FMIN < FMAX");
	job->has_band = 1;
	return 0;
}

static int run_campbell(Run *run, Reader *r, const char *file)
{
	static const char *const fields[] = {"band", "output", "plot"};
	static const char *const quals[] = {"vary", "set"};
	CampbellJob job = {0};
	Vary vary;
	Options opt;
	int has_vary;
	const char *svg;
	job.file = file;
	job.name = legend_name(run, r->b);
	job.locs.block = &r->b->name_loc;
	if (check_items(r, fields, 3, quals, 2) || vary_item(r, &vary, 1, &has_vary) || band_field(r, &job)
	    || options_for(r, vary.name, &opt) || files(run, r, &job.output, &svg))
		return EXIT_MODEL;
	if (run->check_only)
		return 0;
	job.vary = &vary;
	job.opt = &opt;
	NamedFigure *named;
	Figure *fig = figure_for(run, svg, &named);
	return job_done(run, r, named, job.output, svg, cli_campbell_job_run(&job, run->arena, run->diag, fig));
}

/* pointing and harmonic blocks: the pointing command runs one block by name. */
static int run_pointing_block(Run *run, const Block *b)
{
	Options opt = *run->opt;
	opt.analysis = b->name;
	if (!run->single)
		opt.output = opt.plot = NULL;
	return cli_pointing(&opt, run->arena, run->diag);
}

int cli_run_check_blocks(const Options *opt, Arena *arena, Diag *diag, const Netlist *net)
{
	Run *run = calloc(1, sizeof *run);
	if (!run)
		die("out of memory");
	*run = (Run){arena, diag, opt, net, 0, 1, 0, {{0}}};
	int failed = 0;
	for (int i = 0; i < net->n_analyses; i++) {
		const Block *b = net->analyses[i];
		Reader r = {arena, diag, net, b, opt};
		if (!strcmp(b->keyword, "sweep"))
			failed |= run_sweep(run, &r, opt->file) != 0;
		else if (!strcmp(b->keyword, "campbell"))
			failed |= run_campbell(run, &r, opt->file) != 0;
		else
			failed |= cli_pointing_check_block(arena, diag, net, b) != 0;
	}
	free(run);
	return failed ? -1 : 0;
}

int cli_run(const Options *opt, Arena *arena, Diag *diag)
{
	Netlist net;
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	int n_selected = 0;
	for (int i = 0; i < net.n_analyses; i++)
		n_selected += analysis_selected(opt, net.analyses[i]);
	if (!n_selected) {
		if (opt->analysis)
			fprintf(stderr, "portnet: error: %s has no analysis '%s'\n", opt->file, opt->analysis);
		else
			fprintf(stderr, "portnet: error: %s has no analysis block\n", opt->file);
		return EXIT_MODEL;
	}
	if (n_selected > 1 && (opt->output || opt->plot)) {
		fprintf(stderr, "portnet: error: -o and --plot name one file, and %s has %d analyses: use --analysis NAME\n",
		        opt->file, n_selected);
		return EXIT_USAGE;
	}
	if (analysis_name_outputs(arena, opt, &net))
		return EXIT_MODEL;   /* nothing is written when one output would replace an input */
	Run *run = calloc(1, sizeof *run);
	if (!run)
		die("out of memory");
	*run = (Run){arena, diag, opt, &net, n_selected == 1, 0, 0, {{0}}};
	int failed = 0;
	for (int i = 0; i < net.n_analyses; i++) {
		const Block *b = net.analyses[i];
		if (!analysis_selected(opt, b))
			continue;
		Reader r = {arena, diag, &net, b, opt};
		int status;
		if (!strcmp(b->keyword, "sweep"))
			status = run_sweep(run, &r, opt->file);
		else if (!strcmp(b->keyword, "campbell"))
			status = run_campbell(run, &r, opt->file);
		else
			status = run_pointing_block(run, b);
		failed |= status != 0;
	}
	for (int i = 0; i < run->n_figs; i++)
		if (!run->figs[i].failed && run->figs[i].fig.kind && plot_write_svg(&run->figs[i].fig, run->figs[i].path))
			failed = 1;
	free(run);
	return failed ? EXIT_MODEL : 0;
}
