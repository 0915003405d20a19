/* main.c — portnet's entry point: options, then one command; each command runs the pipeline
 * parse -> resolve -> causality -> assemble -> (analyse | emit). Exit status: 0 ok, 1 the
 * model or the input is wrong (diagnostics printed), 2 bad usage.
 *
 * One table says which options exist (options[]) and one which command takes which
 * (commands[]); parsing, `portnet --help` and `portnet CMD --help` all read them, so an
 * option a command does not read is refused instead of silently ignored. docs/portnet.1 and
 * README.md list the same (tests/golden/help.sh compares them with the tables). */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mpi_split.h"
#include "portnet.h"

/* ---- the options ---------------------------------------------------------------------------- */

enum {
	OPT_END, OPT_PARAM, OPT_OUTPUT, OPT_PLOT, OPT_VARY, OPT_FORCE, OPT_THREADS, OPT_FORMAT,
	OPT_DUMP, OPT_JSON, OPT_FROM, OPT_TO, OPT_FREQ, OPT_SIGMA, OPT_CHANNEL, OPT_PEAK, OPT_BAND,
	OPT_ANALYSIS, OPT_RTOL, OPT_ATOL, OPT_RUNTIME_PARAM, OPT_WORST, OPT_KEY, OPT_COLUMNS, OPT_GOLDEN,
	OPT_UPDATE, OPT_JUNIT, OPT_ONLY, OPT_SIGMA_MAX, OPT_INCLUDE, OPT_DT, OPT_DISCRETE,
	OPT_NOMINAL, OPT_LFR, OPT_TYPE, OPT_REFINE, OPT_SAMPLES, OPT_SEED, OPT_DRAWS, N_OPTIONS
};

typedef struct {
	const char *name;          /* as typed: "--param", "-o" */
	const char *metavar;       /* NULL: a flag */
	const char *help;          /* the line `portnet CMD --help` prints, unless CMD says its own */
	int (*set)(Options *opt, const char *value);   /* NULL: stored at offset */
	size_t offset;             /* a const char * field, or an int field for a flag */
} OptionDef;

static int set_param(Options *opt, const char *value);
static int set_runtime_param(Options *opt, const char *value);
static int set_threads(Options *opt, const char *value);
static int set_vary(Options *opt, const char *value);
static int set_include(Options *opt, const char *value);

#define FIELD(f) offsetof(Options, f)
static const OptionDef options[N_OPTIONS] = {
	[OPT_INCLUDE] = {"-I", "DIR", "look for included files in DIR too, after the including file's "
	                 "directory (repeatable, in order; then PORTNET_PATH)", set_include, 0},
	[OPT_PARAM] = {"--param", "NAME=VALUE", "override a top-level param (repeatable; a bare number is in "
	               "its declared unit)", set_param, 0},
	[OPT_OUTPUT] = {"-o", "FILE", "write the result there, whole or not at all (- is stdout)", NULL, FIELD(output)},
	[OPT_PLOT] = {"--plot", "FILE.svg", "draw the result with gnuplot", NULL, FIELD(plot)},
	[OPT_VARY] = {"--vary", "P=A:STEP:B", "one result per value of the top-level param P", set_vary, 0},
	[OPT_FORCE] = {"--force", NULL, "run past the soft limits (1000 --vary values, 100000 frequencies)", NULL, FIELD(force)},
	[OPT_THREADS] = {"--threads", "N", "worker threads (default: one per processor; the results "
	                 "do not depend on it)", set_threads, 0},
	[OPT_FORMAT] = {"--format", "FMT", "output format", NULL, FIELD(format)},
	[OPT_DUMP] = {"--dump", "STAGE", "print the state after a pass", NULL, FIELD(dump)},
	[OPT_JSON] = {"--json", NULL, "as JSON", NULL, FIELD(json)},
	[OPT_FROM] = {"--from", "IN", "the input group", NULL, FIELD(from)},
	[OPT_TO] = {"--to", "OUT", "the output group", NULL, FIELD(to)},
	[OPT_FREQ] = {"--freq", "START:STOP:N[:log|:lin]", "frequencies in Hz (or with a unit: 1kHz); log "
	              "spacing by default", NULL, FIELD(freq)},
	[OPT_SIGMA] = {"--sigma", NULL, "all the singular values (the default)", NULL, FIELD(sigma)},
	[OPT_SIGMA_MAX] = {"--sigma-max", NULL, "only the largest singular value (cheaper than all of them)", NULL,
	                   FIELD(sigma_max)},
	[OPT_CHANNEL] = {"--channel", "I,J", "one channel: input I of IN to output J of OUT (1-based)", NULL, FIELD(channel)},
	[OPT_PEAK] = {"--peak", NULL, "one row per param value: the peak gain, refined around every peak", NULL, FIELD(peak)},
	[OPT_WORST] = {"--worst", NULL, "with --peak --vary: a last row, the worst param value, found between the steps",
	               NULL, FIELD(worst)},
	[OPT_BAND] = {"--band", "FMIN:FMAX", "only the modes in this band (Hz unless a unit is given)", NULL, FIELD(band)},
	[OPT_ANALYSIS] = {"--analysis", "NAME", "only the analysis block NAME", NULL, FIELD(analysis)},
	[OPT_RTOL] = {"--rtol", "R", "relative tolerance (default 1e-9)", NULL, FIELD(rtol)},
	[OPT_ATOL] = {"--atol", "A", "absolute tolerance (default 0)", NULL, FIELD(atol)},
	[OPT_KEY] = {"--key", "COLS", "pair the rows by these columns (Omega,freq_hz), not line by line", NULL, FIELD(key)},
	[OPT_COLUMNS] = {"--columns", "COLS", "compare only these columns (sigma_1,sigma_2)", NULL, FIELD(columns)},
	[OPT_GOLDEN] = {"--golden", "DIR", "the folder of the goldens (default: golden/ beside each netlist)", NULL, FIELD(golden)},
	[OPT_UPDATE] = {"--update", NULL, "write the goldens that are missing or fail, whole or not at all, and say what changed",
	                NULL, FIELD(update)},
	[OPT_JUNIT] = {"--junit", "FILE", "also write the results as JUnit XML", NULL, FIELD(junit)},
	[OPT_ONLY] = {"--only", "NAME", "only the results NAME (an analysis block, or modes; NAME,NAME for several)", NULL,
	              FIELD(only)},
	[OPT_RUNTIME_PARAM] = {"--runtime-param", "P[=MIN:MAX]", "keep param P (affine, like Omega) a run-time "
	                       "parameter over MIN to MAX (default its value -/+ 50 %; repeatable)", set_runtime_param, 0},
	[OPT_DT] = {"--dt", "T", "also a discrete model at step T (a time: 1ms, 1e-3 s), NAME_step", NULL, FIELD(dt)},
	[OPT_DISCRETE] = {"--discrete", "zoh|tustin", "with --dt: the exact zero-order hold (the default) or Tustin",
	                  NULL, FIELD(discrete)},
	[OPT_NOMINAL] = {"--nominal", NULL, "take every uncertain or varying param at its nominal value, "
	                 "without the warning", NULL, FIELD(nominal)},
	[OPT_TYPE] = {"--type", "double|float", "the generated code's real: double (the default), or float with "
	              "its error against double in the header", NULL, FIELD(type)},
	[OPT_LFR] = {"--lfr", NULL, "the linear-fractional representation of the uncertain params (docs/ROBUST.md)",
	             NULL, FIELD(lfr)},
	[OPT_REFINE] = {"--refine", NULL, "rows added between the grid's frequencies: at the refined peaks and "
	                "resonances, and where the bounds disagree most", NULL, FIELD(refine)},
	[OPT_SAMPLES] = {"--samples", "N", "points drawn uniformly in the uncertain params' box", NULL, FIELD(samples)},
	[OPT_SEED] = {"--seed", "S", "the draws' seed (default 0; the same draws for any --threads)", NULL, FIELD(seed)},
	[OPT_DRAWS] = {"--draws", "FILE.csv", "also every sample's gain at every frequency, with its params", NULL,
	               FIELD(draws)},
};
#undef FIELD

/* ---- the commands ----------------------------------------------------------------------------- */

typedef struct {
	int id;                    /* OPT_*; OPT_END ends a list */
	int required;              /* outside brackets in the usage line (the command checks it) */
	const char *metavar, *help;/* NULL: the option's own */
} CommandOption;

enum { MAX_COMMAND_OPTIONS = 18 };

typedef struct {
	const char *name;
	int (*run)(const Options *, Arena *, Diag *);
	int n_files;               /* 1: a netlist; 2: compare's two CSV files; -1: netlists (test) */
	const char *args;
	const char *summary;
	CommandOption options[MAX_COMMAND_OPTIONS];
} Command;

static const Command commands[] = {
	{"check", cli_check, 1, "FILE", "parse and resolve: element inventory, rigid totals, analysis blocks read",
	 {{OPT_DUMP, 0, "resolved", "print the resolved netlist (a netlist of the same model) instead"},
	  {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL}, {OPT_OUTPUT, 0, NULL, "write the report to FILE"}}},
	{"info", cli_info, 1, "FILE", "states, inputs, outputs, each element's form and inversions",
	 {{OPT_JSON, 0, NULL, NULL}, {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL}, {OPT_OUTPUT, 0, NULL, "write the report to FILE"}}},
	{"modes", cli_modes, 1, "FILE", "frequencies, damping and dominant states of the model",
	 {{OPT_VARY, 0, NULL, "the modes for each value of the top-level param P"},
	  {OPT_BAND, 0, NULL, "only the modes in this band (Hz unless a unit is given); a big model's by "
	   "shift-invert Arnoldi"},
	  {OPT_FORMAT, 0, "table|csv", "a table (the default) or CSV"}, {OPT_FORCE, 0, NULL, "more than 1000 --vary values"},
	  {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL}, {OPT_OUTPUT, 0, NULL, NULL}}},
	{"sweep", cli_sweep, 1, "FILE", "frequency response (Hz): singular values, one channel, or the peak gain",
	 {{OPT_FROM, 1, NULL, NULL}, {OPT_TO, 1, NULL, NULL}, {OPT_FREQ, 1, NULL, NULL}, {OPT_SIGMA, 0, NULL, NULL},
	  {OPT_SIGMA_MAX, 0, NULL, NULL}, {OPT_CHANNEL, 0, NULL, NULL}, {OPT_PEAK, 0, NULL, NULL}, {OPT_WORST, 0, NULL, NULL},
	  {OPT_VARY, 0, NULL, "one curve per value of the top-level param P"},
	  {OPT_FORCE, 0, NULL, NULL}, {OPT_THREADS, 0, NULL, NULL}, {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL},
	  {OPT_OUTPUT, 0, "FILE.csv", NULL}, {OPT_PLOT, 0, NULL, NULL}}},
	{"campbell", cli_campbell, 1, "FILE", "modes against a parameter, tracked from value to value; whirl sense",
	 {{OPT_VARY, 1, NULL, "the top-level param P and its values"}, {OPT_BAND, 0, NULL, NULL},
	  {OPT_FORCE, 0, NULL, "more than 1000 --vary values"}, {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL},
	  {OPT_OUTPUT, 0, "FILE.csv", NULL}, {OPT_PLOT, 0, NULL, NULL}}},
	{"export", cli_export, 1, "FILE", "the model as an Octave/MATLAB script or JSON",
	 {{OPT_FORMAT, 1, "m|json", "an Octave/MATLAB script or JSON"},
	  {OPT_FROM, 0, NULL, "keep only the input group IN"}, {OPT_TO, 0, NULL, "keep only the output group OUT"},
	  {OPT_LFR, 0, NULL, NULL},
	  {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL}, {OPT_OUTPUT, 0, NULL, NULL}}},
	{"compare", cli_compare, 2, "A.csv B.csv", "numeric comparison of two CSV files (a golden test)",
	 {{OPT_RTOL, 0, NULL, NULL}, {OPT_ATOL, 0, NULL, NULL}, {OPT_KEY, 0, NULL, NULL}, {OPT_COLUMNS, 0, NULL, NULL}}},
	{"test", cli_test, -1, "NETLIST...", "every analysis block (and the modes) against its golden: PASS/FAIL",
	 {{OPT_GOLDEN, 0, NULL, NULL}, {OPT_UPDATE, 0, NULL, NULL}, {OPT_JUNIT, 0, "FILE.xml", NULL}, {OPT_ONLY, 0, NULL, NULL},
	  {OPT_RTOL, 0, NULL, "relative tolerance where a block declares none, and of the modes (default 1e-9)"},
	  {OPT_ATOL, 0, NULL, "absolute tolerance where a block declares none, and of the modes (default 0)"},
	  {OPT_THREADS, 0, NULL, NULL}, {OPT_PARAM, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL}}},
	{"run", cli_run, 1, "FILE", "the netlist's analysis blocks, each writing the files it names",
	 {{OPT_ANALYSIS, 0, NULL, NULL}, {OPT_THREADS, 0, NULL, NULL}, {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL},
	  {OPT_OUTPUT, 0, NULL, "with --analysis: write its CSV file to FILE instead"},
	  {OPT_PLOT, 0, NULL, "with --analysis: draw its plot into FILE.svg instead"}}},
	{"pointing", cli_pointing, 1, "FILE", "RPE budget per axis (margin, PASS/FAIL) and harmonic response",
	 {{OPT_ANALYSIS, 0, NULL, "only the pointing or harmonic block NAME"}, {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL},
	  {OPT_OUTPUT, 0, "FILE.csv", "with --analysis: write its CSV file to FILE.csv instead"},
	  {OPT_PLOT, 0, NULL, "with --analysis: draw its plot into FILE.svg instead"}}},
	{"worst", cli_worst, 1, "FILE", "worst-case gain over the uncertain params' box: nominal, attained lower bound, upper bound",
	 {{OPT_FROM, 1, NULL, NULL}, {OPT_TO, 1, NULL, NULL}, {OPT_FREQ, 1, NULL, NULL}, {OPT_CHANNEL, 0, NULL, NULL},
	  {OPT_REFINE, 0, NULL, NULL},
	  {OPT_FORCE, 0, NULL, NULL}, {OPT_PARAM, 0, NULL, "fix an uncertain param (repeatable)"}, {OPT_NOMINAL, 0, NULL, NULL},
	  {OPT_OUTPUT, 0, "FILE.csv", NULL}}},
	{"robstab", cli_robstab, 1, "FILE", "robust stability margin of the uncertain params' box: certified and attained",
	 {{OPT_FREQ, 1, NULL, "the band the certificates cover (Hz)"}, {OPT_FORCE, 0, NULL, NULL},
	  {OPT_PARAM, 0, NULL, "fix an uncertain param (repeatable)"}, {OPT_NOMINAL, 0, NULL, NULL},
	  {OPT_OUTPUT, 0, NULL, "write the report to FILE"}}},
	{"mc", cli_mc, 1, "FILE", "Monte Carlo over the uncertain params' box: gain percentiles per frequency",
	 {{OPT_FROM, 1, NULL, NULL}, {OPT_TO, 1, NULL, NULL}, {OPT_FREQ, 1, NULL, NULL}, {OPT_SAMPLES, 1, NULL, NULL},
	  {OPT_SEED, 0, NULL, NULL}, {OPT_CHANNEL, 0, NULL, NULL}, {OPT_THREADS, 0, NULL, NULL}, {OPT_DRAWS, 0, NULL, NULL},
	  {OPT_FORCE, 0, NULL, "more than 1e8 gains"}, {OPT_PARAM, 0, NULL, "fix an uncertain param (repeatable)"},
	  {OPT_NOMINAL, 0, NULL, NULL}, {OPT_OUTPUT, 0, "FILE.csv", NULL}}},
	{"emit-c", cli_emit_c, 1, "FILE", "DIR/NAME.h and DIR/NAME.c: the model as self-contained C99",
	 {{OPT_OUTPUT, 1, "DIR/NAME", "the files to write; NAME prefixes every generated symbol"},
	  {OPT_RUNTIME_PARAM, 0, NULL, NULL}, {OPT_DT, 0, NULL, NULL}, {OPT_DISCRETE, 0, NULL, NULL},
	  {OPT_TYPE, 0, NULL, NULL}, {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL}, {OPT_INCLUDE, 0, NULL, NULL}}},
	{"emit-fmu", cli_emit_fmu, 1, "FILE", "DIR/NAME.fmu: an FMI 2.0 FMU (model exchange, co-simulation at --dt)",
	 {{OPT_OUTPUT, 1, "DIR/NAME.fmu", "the FMU to write; NAME is its model identifier"},
	  {OPT_DT, 1, NULL, "the co-simulation step T (a time: 1ms); a communication step is a whole number of T"},
	  {OPT_RUNTIME_PARAM, 0, NULL, "keep param P a tunable parameter of the FMU"}, {OPT_PARAM, 0, NULL, NULL}, {OPT_NOMINAL, 0, NULL, NULL},
	  {OPT_INCLUDE, 0, NULL, NULL}}},
};
enum { N_COMMANDS = sizeof commands / sizeof commands[0] };

static const Command *find_command(const char *name)
{
	for (int i = 0; i < N_COMMANDS; i++)
		if (!strcmp(commands[i].name, name))
			return &commands[i];
	return NULL;
}

static const CommandOption *command_option(const Command *cmd, int id)
{
	for (const CommandOption *o = cmd->options; o->id != OPT_END; o++)
		if (o->id == id)
			return o;
	return NULL;
}

/* ---- help ------------------------------------------------------------------------------------- */

static void print_usage(FILE *fp)
{
	fprintf(fp, "usage: portnet COMMAND FILE [options]\n"
	            "       portnet COMMAND --help    that command's options, one line each\n\ncommands:\n");
	for (int i = 0; i < N_COMMANDS; i++) {
		const char *head = commands[i].args;
		fprintf(fp, "  %-8s %-12s %s\n", commands[i].name, head, commands[i].summary);
	}
	fprintf(fp, "\nAn option is written --name VALUE or --name=VALUE; a command refuses the options it\n"
	            "does not take. Exit status: 0 ok, 1 the netlist, the model or an input is wrong, 2 bad usage.\n"
	            "  --help, --version\n");
}

static void print_command_usage(FILE *fp, const Command *cmd)
{
	fprintf(fp, "usage: portnet %s %s", cmd->name, cmd->args);
	int width = 0;
	for (const CommandOption *o = cmd->options; o->id != OPT_END; o++) {
		const OptionDef *d = &options[o->id];
		const char *metavar = o->metavar ? o->metavar : d->metavar;
		int w = (int)strlen(d->name) + (metavar ? 1 + (int)strlen(metavar) : 0);
		width = w > width ? w : width;
		if (o->required)
			fprintf(fp, " %s%s%s", d->name, metavar ? " " : "", metavar ? metavar : "");
	}
	fprintf(fp, " [options]\n%s\n\noptions:\n", cmd->summary);
	for (const CommandOption *o = cmd->options; o->id != OPT_END; o++) {
		const OptionDef *d = &options[o->id];
		const char *metavar = o->metavar ? o->metavar : d->metavar;
		char head[64];
		snprintf(head, sizeof head, "%s%s%s", d->name, metavar ? " " : "", metavar ? metavar : "");
		fprintf(fp, "  %-*s  %s\n", width, head, o->help ? o->help : d->help);
	}
}

/* ---- parsing ---------------------------------------------------------------------------------- */

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	char msg[1024];
	vsnprintf(msg, sizeof msg, fmt, ap);
	diag_line(stderr, "portnet: %s", msg);
	fprintf(stderr, "(portnet --help lists the commands and options)\n");
	va_end(ap);
	return EXIT_USAGE;
}

/* A value that only strtod reads as a number, and reads as not finite: nan, inf, infinity
 * (the netlist's expressions have no such words, so the evaluator would call it an unknown
 * name). Numbers too large for a double are reported by the evaluator itself. */
static int is_non_finite_word(const char *text)
{
	char *end;
	double v = strtod(text, &end);
	const char *p = text + (*text == '+' || *text == '-');
	return end != text && !isfinite(v) && isalpha((unsigned char)*p) && !isalnum((unsigned char)*end)
	       && *end != '_';
}

static int set_param(Options *opt, const char *spec)
{
	const char *eq = strchr(spec, '=');
	if (!eq || eq == spec || !eq[1])
		return usage_error("--param needs NAME=VALUE, got '%s'", spec);
	int cap = (int)sizeof opt->override_names[0] - 1, limit = (int)(sizeof opt->overrides / sizeof opt->overrides[0]);
	if (eq - spec > cap)
		return usage_error("--param %.*s...: the name is %d bytes long, more than the limit of %d",
		                   32, spec, (int)(eq - spec), cap);
	if (opt->n_overrides == limit)
		return usage_error("--param %s: more than %d --param options", spec, limit);
	if (is_non_finite_word(eq + 1))
		return usage_error("--param %s: '%s' is not a finite number", spec, eq + 1);
	char *name = opt->override_names[opt->n_overrides];
	memcpy(name, spec, (size_t)(eq - spec));
	name[eq - spec] = '\0';
	opt->overrides[opt->n_overrides++] = (ParamOverride){name, eq + 1};
	return 0;
}

/* The number of ':'-separated parts after NAME= in spec, or 0 when there is no name or a
 * part is empty. */
static int range_parts(const char *spec)
{
	const char *eq = strchr(spec, '=');
	if (!eq || eq == spec)
		return 0;
	int parts = 0;
	for (const char *part = eq + 1;; part++) {
		size_t len = strcspn(part, ":");
		if (len == 0)
			return 0;
		parts++;
		part += len;
		if (!*part)
			break;
	}
	return parts;
}

/* The first part of NAME=A:B:... that is not a finite number in words (nan, inf), copied into
 * text, or NULL. */
static const char *non_finite_part(const char *spec, char *text, size_t size)
{
	for (const char *part = strchr(spec, '='); part; part = strchr(part + 1, ':')) {
		size_t len = strcspn(part + 1, ":");
		snprintf(text, size, "%.*s", (int)(len < size ? len : size - 1), part + 1);
		if (is_non_finite_word(text))
			return text;
	}
	return NULL;
}

/* --vary NAME=START:STEP:STOP is read against the netlist later (vary_parse); the values
 * that are not numbers at all are refused here, as for --param. */
static int set_vary(Options *opt, const char *spec)
{
	char text[64];
	if (range_parts(spec) != 3)
		return usage_error("--vary needs NAME=START:STEP:STOP, got '%s'", spec);
	if (non_finite_part(spec, text, sizeof text))
		return usage_error("--vary %s: '%s' is not a finite number", spec, text);
	opt->vary = spec;
	return 0;
}

/* --runtime-param P or P=MIN:MAX; the range is read against the netlist by emit-c. */
static int set_runtime_param(Options *opt, const char *value)
{
	char text[64];
	int limit = (int)(sizeof opt->runtime_params / sizeof opt->runtime_params[0]);
	if (opt->n_runtime_params == limit)
		return usage_error("--runtime-param %s: more than %d --runtime-param options", value, limit);
	int ranged = strchr(value, '=') != NULL;
	if (!*value || (ranged && range_parts(value) != 2))
		return usage_error("--runtime-param needs P or P=MIN:MAX, got '%s'", value);
	if (ranged && non_finite_part(value, text, sizeof text))
		return usage_error("--runtime-param %s: '%s' is not a finite number", value, text);
	opt->runtime_params[opt->n_runtime_params++] = value;
	return 0;
}

static int set_include(Options *opt, const char *v)
{
	if (opt->n_include_dirs == CLI_MAX_INCLUDE_DIRS) {
		usage_error("more than %d -I directories", CLI_MAX_INCLUDE_DIRS);
		return -1;
	}
	if (!*v) {
		usage_error("-I needs a directory, got ''");
		return -1;
	}
	opt->include_dirs[opt->n_include_dirs++] = v;
	return 0;
}

static int set_threads(Options *opt, const char *v)
{
	char *end;
	long n = strtol(v, &end, 10);
	if (end == v || *end || n < 1 || n > 1024)
		return usage_error("--threads needs a whole number from 1 to 1024, got '%s'", v);
	opt->threads = (int)n;
	return 0;
}

enum { ARG_OPTION, ARG_WORD, ARG_UNKNOWN, ARG_NO_VALUE, ARG_FLAG_VALUE };

/* What argv[*i] is: an option of the table (*def, *value; *i advanced past a separate
 * value), a word (the command or a file), or a mistake. Prints nothing. */
static int classify(int argc, char **argv, int *i, const OptionDef **def, const char **value)
{
	const char *a = argv[*i];
	*def = NULL;
	*value = NULL;
	if (a[0] != '-' || a[1] == '\0')
		return ARG_WORD;
	for (int k = 1; k < N_OPTIONS; k++) {
		size_t len = strlen(options[k].name);
		if (strncmp(a, options[k].name, len) || (a[len] != '\0' && a[len] != '='))
			continue;
		*def = &options[k];
		if (!options[k].metavar)
			return a[len] ? ARG_FLAG_VALUE : ARG_OPTION;
		if (a[len] == '=')
			*value = a + len + 1;
		else if (*i + 1 < argc)
			*value = argv[++*i];
		else
			return ARG_NO_VALUE;
		return ARG_OPTION;
	}
	return ARG_UNKNOWN;
}

static int not_taken(const Command *cmd, const OptionDef *def)
{
	fprintf(stderr, "portnet: '%s' does not take %s; its options:", cmd->name, def->name);
	for (const CommandOption *o = cmd->options; o->id != OPT_END; o++)
		fprintf(stderr, "%s %s", o == cmd->options ? "" : ",", options[o->id].name);
	fprintf(stderr, "\n(portnet %s --help describes them)\n", cmd->name);
	return EXIT_USAGE;
}

static int store(Options *opt, const OptionDef *def, const char *value)
{
	if (def->set)
		return def->set(opt, value) ? EXIT_USAGE : 0;
	char *field = (char *)opt + def->offset;
	if (!def->metavar) {
		*(int *)field = 1;
		return 0;
	}
	if (*(const char **)field)
		return usage_error("%s is given twice ('%s' and '%s')", def->name, *(const char **)field, value);
	*(const char **)field = value;
	return 0;
}

/* The words after the command are its files. */
static int add_file(Options *opt, const Command *cmd, const char *word)
{
	if (cmd->n_files < 0) {   /* test: any number of netlists; file is the first */
		if (opt->n_netlists == CLI_MAX_NETLISTS)
			return usage_error("more than %d netlists", CLI_MAX_NETLISTS);
		opt->netlists[opt->n_netlists++] = word;
		opt->file = opt->file ? opt->file : word;
		return 0;
	}
	if (!opt->file)
		opt->file = word;
	else if (cmd->n_files == 2 && !opt->file2)
		opt->file2 = word;
	else
		return usage_error("unexpected argument '%s'", word);
	return 0;
}

static int parse_options(int argc, char **argv, const Command *cmd, Options *opt)
{
	memset(opt, 0, sizeof *opt);
	for (int i = 1; i < argc; i++) {
		const OptionDef *def;
		const char *value;
		int kind = classify(argc, argv, &i, &def, &value);
		if (def && !command_option(cmd, (int)(def - options)))
			return not_taken(cmd, def);
		switch (kind) {
		case ARG_WORD:
			if (!opt->command)
				opt->command = cmd->name;
			else if (add_file(opt, cmd, argv[i]))
				return EXIT_USAGE;
			break;
		case ARG_UNKNOWN:
			return usage_error("unknown option '%s'", argv[i]);
		case ARG_NO_VALUE:
			return usage_error("%s needs a value (%s %s)", def->name, def->name, def->metavar);
		case ARG_FLAG_VALUE:
			return usage_error("%s takes no value, got '%s'", def->name, argv[i]);
		default:
			if (store(opt, def, value))
				return EXIT_USAGE;
		}
	}
	return 0;
}

/* Before parsing: the command word, and whether --help or --version comes first ('h', 'v'). */
static const char *scan(int argc, char **argv, int *special)
{
	const char *command = NULL;
	*special = 0;
	for (int i = 1; i < argc; i++) {
		const OptionDef *def;
		const char *value;
		if (!*special && (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")))
			*special = 'h';
		else if (!*special && !strcmp(argv[i], "--version"))
			*special = 'v';
		else if (classify(argc, argv, &i, &def, &value) == ARG_WORD && !command)
			command = argv[i];
	}
	return command;
}

/* The commands that split their --vary steps across MPI ranks (mpi_split.h); every other
 * command runs on rank 0 alone. */
static int splits(const Command *cmd)
{
	return !strcmp(cmd->name, "sweep") || !strcmp(cmd->name, "modes");
}

static int run(int argc, char **argv)
{
	int special;
	const char *name = scan(argc, argv, &special);
	const Command *cmd = name ? find_command(name) : NULL;
	if (special == 'v') {
		puts("portnet " PN_VERSION);
		return 0;
	}
	if (!name && special == 'h') {
		print_usage(stdout);
		return 0;
	}
	if (!name)
		return usage_error("%s", "no command given");
	if (!cmd)
		return usage_error("unknown command '%s'", name);
	if (special == 'h') {
		print_command_usage(stdout, cmd);
		return 0;
	}
	if (!splits(cmd) && mpi_split_alone())
		return 0;
	Options opt;
	int status = parse_options(argc, argv, cmd, &opt);
	if (status)
		return status;
	resolve_set_search_path(opt.include_dirs, opt.n_include_dirs);
	if (!opt.file || (cmd->n_files == 2 && !opt.file2)) {
		if (cmd->n_files == 2)
			return usage_error("'%s' needs two CSV files", cmd->name);
		return usage_error("'%s' needs a netlist file", cmd->name);
	}
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	outfile_guard(&diag);
	/* emit-c's -o is a stem, DIR/NAME, not a file: cli_emit_c names its two files */
	if (strcmp(cmd->name, "emit-c"))
		outfile_name(opt.output, "-o", NULL);
	outfile_name(opt.plot, "--plot", NULL);
	diag.nominal_only = opt.nominal;
	status = cmd->run(&opt, &arena, &diag);
	diag_free(&diag);
	arena_free(&arena);
	return status;
}

int main(int argc, char **argv)
{
	mpi_split_init(&argc, &argv);
	return mpi_split_finish(run(argc, argv));
}
