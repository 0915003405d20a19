/* main.c — portnet's entry point: options, then one command; each command runs the pipeline
 * parse -> resolve -> causality -> assemble -> (analyse | emit). Exit status: 0 ok, 1 the
 * model or the input is wrong (diagnostics printed), 2 bad usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "portnet.h"


static const char usage[] =
	"usage: portnet COMMAND FILE [options]\n"
	"\n"
	"commands:\n"
	"  check FILE [--dump=resolved]   parse and resolve: element inventory, rigid totals\n"
	"  info  FILE [--json]            states, inputs, outputs, each element's form and inversions\n"
	"  modes FILE [--vary P=A:STEP:B] [--format table|csv]\n"
	"                                 frequencies, damping and dominant states of the model\n"
	"  sweep FILE --from IN --to OUT --freq START:STOP:N[:log|:lin] [--sigma | --channel I,J]\n"
	"        [--peak] [--vary P=A:STEP:B] [--plot FILE.svg]\n"
	"                                 frequency response (Hz): singular values, one channel\n"
	"                                 (input I of IN, output J of OUT), or the peak gain\n"
	"  campbell FILE --vary P=A:STEP:B [--band FMIN:FMAX] [--plot FILE.svg]\n"
	"                                 modes against a parameter, tracked; whirl sense\n"
	"  export FILE --format m|json [--from IN --to OUT]\n"
	"                                 the model as an Octave/MATLAB script or JSON\n"
	"  compare A.csv B.csv [--rtol R] [--atol A]\n"
	"                                 numeric comparison of two CSV files\n"
	"  run FILE [--analysis NAME]     the netlist's analysis blocks, each writing the files it\n"
	"                                 names (in the current directory)\n"
	"  pointing FILE [--analysis NAME] [-o CSV] [--plot SVG]\n"
	"                                 RPE budget per axis (margin, PASS/FAIL) and harmonic response\n"
	"  emit-c FILE -o DIR/NAME [--runtime-param P]...\n"
	"                                 DIR/NAME.h + DIR/NAME.c: the model as self-contained C99;\n"
	"                                 each P (affine, like Omega) stays a run-time parameter\n"
	"\n"
	"options:\n"
	"  --param NAME=VALUE   override a top-level param (VALUE may carry a unit: 2400rpm;\n"
	"                       a bare number is in the param's declared unit)\n"
	"  -o FILE              write the result to FILE (whole or not at all; - is stdout)\n"
	"  --force              run a sweep past the soft limits (1000 --vary values, 100000 frequencies)\n"
	"  --plot FILE.svg      draw the result with gnuplot (sweep, campbell; run --analysis)\n"
	"  --threads N          worker threads for sweeps (default: one per processor;\n"
	"                       the results do not depend on it)\n"
	"  --help, --version\n";

static int usage_error(const char *fmt, const char *arg)
{
	fprintf(stderr, "portnet: ");
	fprintf(stderr, fmt, arg);
	fprintf(stderr, "\n(portnet --help lists the commands and options)\n");
	return EXIT_USAGE;
}

/* "--name=value" or "--name value": returns the value, advancing *i as needed. */
static const char *option_value(int argc, char **argv, int *i, const char *name)
{
	size_t len = strlen(name);
	if (strncmp(argv[*i], name, len))
		return NULL;
	if (argv[*i][len] == '=')
		return argv[*i] + len + 1;
	if (argv[*i][len] == '\0' && *i + 1 < argc)
		return argv[++*i];
	return NULL;
}

static int add_override(Options *opt, const char *spec)
{
	const char *eq = strchr(spec, '=');
	if (!eq || eq == spec || !eq[1])
		return usage_error("--param needs NAME=VALUE, got '%s'", spec);
	if (opt->n_overrides == 64)
		return usage_error("too many --param options (limit %s)", "64");
	char *name = opt->override_names[opt->n_overrides];
	size_t cap = sizeof opt->override_names[0] - 1;
	size_t len = (size_t)(eq - spec) < cap ? (size_t)(eq - spec) : cap;
	memcpy(name, spec, len);
	name[len] = '\0';
	opt->overrides[opt->n_overrides++] = (ParamOverride){name, eq + 1};
	return 0;
}

static int parse_threads(Options *opt, const char *v)
{
	char *end;
	long n = strtol(v, &end, 10);
	if (end == v || *end || n < 1 || n > 1024)
		return usage_error("--threads needs a whole number from 1 to 1024, got '%s'", v);
	opt->threads = (int)n;
	return 0;
}

static int parse_options(int argc, char **argv, Options *opt)
{
	memset(opt, 0, sizeof *opt);
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i], *v;
		if ((v = option_value(argc, argv, &i, "--param"))) {
			if (add_override(opt, v))
				return EXIT_USAGE;
		} else if ((v = option_value(argc, argv, &i, "--runtime-param"))) {
			if (opt->n_runtime_params == 16)
				return usage_error("too many --runtime-param options (limit %s)", "16");
			opt->runtime_params[opt->n_runtime_params++] = v;
		} else if ((v = option_value(argc, argv, &i, "--format")))
			opt->format = v;
		else if ((v = option_value(argc, argv, &i, "--from")))
			opt->from = v;
		else if ((v = option_value(argc, argv, &i, "--to")))
			opt->to = v;
		else if ((v = option_value(argc, argv, &i, "--freq")))
			opt->freq = v;
		else if ((v = option_value(argc, argv, &i, "--channel")))
			opt->channel = v;
		else if ((v = option_value(argc, argv, &i, "--band")))
			opt->band = v;
		else if ((v = option_value(argc, argv, &i, "--plot")))
			opt->plot = v;
		else if ((v = option_value(argc, argv, &i, "--analysis")))
			opt->analysis = v;
		else if ((v = option_value(argc, argv, &i, "--rtol")))
			opt->rtol = v;
		else if ((v = option_value(argc, argv, &i, "--atol")))
			opt->atol = v;
		else if ((v = option_value(argc, argv, &i, "--threads"))) {
			if (parse_threads(opt, v))
				return EXIT_USAGE;
		} else if (!strcmp(a, "--sigma"))
			opt->sigma = 1;
		else if (!strcmp(a, "--peak"))
			opt->peak = 1;
		else if ((v = option_value(argc, argv, &i, "--vary")))
			opt->vary = v;
		else if (!strncmp(a, "--dump=", 7))
			opt->dump = a + 7;
		else if (!strcmp(a, "--force"))
			opt->force = 1;
		else if (!strcmp(a, "--json"))
			opt->json = 1;
		else if (!strcmp(a, "-o") && i + 1 < argc)
			opt->output = argv[++i];
		else if (a[0] == '-' && a[1] != '\0')
			return usage_error("unknown option '%s'", a);
		else if (!opt->command)
			opt->command = a;
		else if (!opt->file)
			opt->file = a;
		else if (!opt->file2 && !strcmp(opt->command, "compare"))
			opt->file2 = a;
		else
			return usage_error("unexpected argument '%s'", a);
	}
	return 0;
}

int main(int argc, char **argv)
{
	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
			fputs(usage, stdout);
			return 0;
		}
		if (!strcmp(argv[i], "--version")) {
			puts("portnet " PN_VERSION);
			return 0;
		}
	}
	Options opt;
	int status = parse_options(argc, argv, &opt);
	if (status)
		return status;
	if (!opt.command)
		return usage_error("%s", "no command given");
	static const struct {
		const char *name;
		int (*run)(const Options *, Arena *, Diag *);
	} commands[] = {{"check", cli_check}, {"info", cli_info}, {"modes", cli_modes},
	               {"emit-c", cli_emit_c}, {"sweep", cli_sweep}, {"campbell", cli_campbell},
	               {"export", cli_export}, {"compare", cli_compare}, {"run", cli_run},
	               {"pointing", cli_pointing}};
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
		if (strcmp(opt.command, commands[i].name))
			continue;
		if (!opt.file || (!strcmp(opt.command, "compare") && !opt.file2)) {
			if (!strcmp(opt.command, "compare"))
				return usage_error("'%s' needs two CSV files", opt.command);
			return usage_error("'%s' needs a netlist file", opt.command);
		}
		Arena arena;
		Diag diag;
		arena_init(&arena);
		diag_init(&diag, stderr);
		status = commands[i].run(&opt, &arena, &diag);
		diag_free(&diag);
		arena_free(&arena);
		return status;
	}
	return usage_error("unknown command '%s'", opt.command);
}
