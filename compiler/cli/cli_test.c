/* cli_test.c — `portnet test NETLIST... [--golden DIR] [--update] [--junit FILE] [--only NAME]`:
 * a regression suite over the user's own netlists. For each netlist, its modes (the first
 * thing to check), then every analysis block, each run as `portnet modes --format csv` and
 * `portnet run --analysis NAME` would run it, into a scratch folder; each result is compared
 * with its golden by csvdiff.c (the comparison of `portnet compare`: a mode table as modes, a
 * Campbell table by tracked identity, any other line by line) and gets one line:
 *
 *   PASS rwa.pn fig14: 70000 numbers (rtol 1e-07, atol 0); worst line 12, column 3 ...
 *   FAIL rwa.pn modes: 2 of 30 cells differ (rtol 1e-09, atol 0); worst line 4, column 2 ...
 *
 * then a summary; exit 1 when any result fails (or did not run), 0 otherwise.
 *
 * Goldens: the folder is --golden DIR, else golden/ beside each netlist. A block's golden is
 * its `golden = "FILE";` (relative to that folder), else the file name of its `output`, else
 * NAME.csv; the modes' is NETLIST-STEM.modes.csv. Tolerances: the block's rtol and atol, else
 * --rtol and --atol, else 1e-9 and 0 (those of compare); the modes take --rtol/--atol. A block
 * with golden_every = N compares (and --update writes) rows 1, 1 + N, ... of its result.
 * --update writes every golden that is missing or fails, each whole or not at all (outfile.c),
 * and says what changed; a golden within its tolerance is left as it is, so that a rerun on
 * another machine does not rewrite files for rounding. --junit FILE writes the same results
 * as JUnit XML (one testsuite per netlist, one testcase per result). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "csvdiff.h"
#include "escape.h"
#include "resolve.h"

enum { RESULT_PASS, RESULT_FAIL, RESULT_ERROR };

typedef struct {
	const char *netlist;
	const char *name;          /* "modes" or the analysis block's name */
	const char *golden;        /* its path */
	int status;                /* RESULT_* */
	const char *summary;       /* the line's text after the name */
	const char *detail;        /* more lines (a failure's cells, rows without a partner), or NULL */
	int printed;
} Result;

typedef struct {
	const Options *opt;
	Arena *arena;
	Diag *diag;
	double rtol, atol;         /* the defaults: --rtol, --atol, else compare's */
	char scratch[4096];        /* the folder the runs write into */
	int n_scratch;             /* files made there */
	Result *results;
	int n_results, cap_results;
	int n_written;             /* goldens written by --update */
} Test;

/* ---- names ------------------------------------------------------------------------------------ */

static const char *base_name(const char *path)
{
	const char *slash = strrchr(path, '/');
	return slash ? slash + 1 : path;
}

/* The folder of the goldens of netlist: --golden, else golden/ beside it. */
static const char *golden_folder(const Test *t, const char *netlist)
{
	if (t->opt->golden)
		return t->opt->golden;
	const char *slash = strrchr(netlist, '/');
	return slash ? arena_printf(t->arena, "%.*s/golden", (int)(slash - netlist), netlist) : "golden";
}

static const char *golden_path(const Test *t, const char *netlist, const char *file)
{
	return file[0] == '/' ? file : arena_printf(t->arena, "%s/%s", golden_folder(t, netlist), file);
}

static const char *modes_golden(const Test *t, const char *netlist)
{
	const char *base = base_name(netlist), *dot = strrchr(base, '.');
	int stem = dot && dot != base ? (int)(dot - base) : (int)strlen(base);
	return golden_path(t, netlist, arena_printf(t->arena, "%.*s.modes.csv", stem, base));
}

static const char *block_golden(const Test *t, const char *netlist, const Analysis *a)
{
	const char *file = a->golden ? a->golden : a->output ? base_name(a->output) : arena_printf(t->arena, "%s.csv", a->name);
	return golden_path(t, netlist, file);
}

/* --only lists the results to run (NAME,NAME); none: all of them. */
static int selected(const Test *t, const char *name)
{
	const char *list = t->opt->only;
	if (!list)
		return 1;
	size_t len = strlen(name);
	for (const char *p = list; *p;) {
		size_t n = strcspn(p, ",");
		if (n == len && !strncmp(p, name, n))
			return 1;
		p += n + (p[n] == ',');
	}
	return 0;
}

/* ---- results ----------------------------------------------------------------------------------- */

static Result *add_result(Test *t, const char *netlist, const char *name, const char *golden)
{
	if (t->n_results == t->cap_results) {
		int cap = t->cap_results ? 2 * t->cap_results : 16;
		Result *grown = arena_alloc(t->arena, sizeof *grown * (size_t)cap);
		if (t->n_results)
			memcpy(grown, t->results, sizeof *grown * (size_t)t->n_results);
		t->results = grown;
		t->cap_results = cap;
	}
	Result *r = &t->results[t->n_results++];
	*r = (Result){netlist, name, golden, RESULT_ERROR, "", NULL, 0};
	return r;
}

/* Two results of one run must not share a golden: one would be compared with the other's. */
static int golden_clash(const Test *t, const Result *r)
{
	for (const Result *o = t->results; o < r; o++)
		if (o->golden && !strcmp(o->golden, r->golden)) {
			diag_line(stderr, "portnet: error: %s %s and %s %s have the same golden '%s': give one `golden = \"...\";`",
			        o->netlist, o->name, r->netlist, r->name, r->golden);
			return 1;
		}
	return 0;
}

static void print_result(Result *r)
{
	static const char *const word[] = {"PASS", "FAIL", "FAIL"};
	printf("%s %s %s: %s\n", word[r->status], r->netlist, r->name, r->summary);
	if (r->detail && r->status != RESULT_PASS)
		printf("  %s\n", r->detail);
	fflush(stdout);   /* in order with the diagnostics of the runs, on stderr */
	r->printed = 1;
}

/* ---- the comparison ------------------------------------------------------------------------------ */

static const char *tolerances(Arena *arena, const CsvDiffSpec *spec)
{
	return arena_printf(arena, "rtol %g, atol %g", spec->rtol, spec->atol);
}

/* What the comparison found, as the result's summary and detail. */
static void describe(Test *t, Result *r, const CsvDiff *d, const CsvDiffSpec *spec)
{
	Arena *arena = t->arena;
	const char *worst = csvdiff_worst_text(arena, d, "now", arena_printf(arena, "'%s'", r->golden));
	const char *how = d->how == CSVDIFF_MODES ? " as modes" : d->how == CSVDIFF_KEYED ? " by key" : "";
	const char *zeros = d->how == CSVDIFF_MODES && (d->zeros_a || d->zeros_b)
	                    ? arena_printf(arena, "; rigid-body lines left out: %d now, %d in the golden", d->zeros_a, d->zeros_b) : "";
	r->status = csvdiff_failed(d) ? RESULT_FAIL : RESULT_PASS;
	if (d->structure) {
		r->summary = arena_printf(arena, "does not compare with its golden (%s)", tolerances(arena, spec));
		r->detail = d->structure;
		return;
	}
	if (r->status == RESULT_PASS)   /* the worst cell, briefly: where it is and how close */
		r->summary = arena_printf(arena, "%ld numbers%s agree (%s)%s%s", d->numbers, how, tolerances(arena, spec),
		                          d->line && d->worst > 0
		                          ? arena_printf(arena, "; worst line %d, column %d (%s)%s%s: %.3g of the tolerance",
		                                         d->line, d->col, d->name, d->row ? ", " : "", d->row ? d->row : "", d->worst)
		                          : d->line ? "; every number as in the golden" : "", zeros);
	else
		r->summary = arena_printf(arena, "%ld of %ld cells differ%s%s%s (%s)%s%s%s", d->bad, d->numbers,
		                          d->bad ? arena_printf(arena, " [%s]", csvdiff_columns_text(arena, d)) : "", how,
		                          d->unpaired ? arena_printf(arena, ", %ld rows without a partner", d->unpaired) : "",
		                          tolerances(arena, spec), worst ? "; worst " : "", worst ? worst : "", zeros);
	const char *text = d->text_a ? arena_printf(arena, "line %d, column %d%s%s: '%s' now, '%s' in the golden", d->text_line,
	                                            d->text_col, d->text_row ? " (shape), " : "", d->text_row ? d->text_row : "",
	                                            d->text_a, d->text_b) : NULL;
	if (text && d->unpaired_text)
		r->detail = arena_printf(arena, "%s\n  %s", text, d->unpaired_text);
	else
		r->detail = text ? text : d->unpaired_text;
}

/* mkdir -p of the folder that path is in (for --update into a new golden folder). */
static int make_parents(Arena *arena, const char *path)
{
	char *dir = arena_strdup(arena, path);
	for (char *p = dir + 1; (p = strchr(p, '/')); p++) {
		*p = '\0';
		if (mkdir(dir, 0777) && errno != EEXIST) {
			diag_line(stderr, "portnet: error: cannot make the folder '%s': %s", dir, strerror(errno));
			return -1;
		}
		*p = '/';
	}
	return 0;
}

/* --update: the result's table into its golden, whole or not at all. */
static int write_golden(Test *t, Result *r, const CsvTable *result, const char *why)
{
	OutFile out = {0};
	if (make_parents(t->arena, r->golden) || outfile_open(&out, r->golden))
		return -1;
	fputs(csvdiff_text(t->arena, result), out.fp);
	if (outfile_commit(&out))
		return -1;
	t->n_written++;
	printf("UPDATED %s %s: wrote '%s' (%s)\n", r->netlist, r->name, r->golden, why);
	fflush(stdout);
	return 0;
}

/* The result in file (every-th row kept) against r's golden. */
static void compare(Test *t, Result *r, const char *file, int every, const CsvDiffSpec *spec)
{
	CsvTable now, golden;
	if (csvdiff_read(t->arena, file, &now)) {
		r->summary = "its result could not be read";
		return;
	}
	if (every > 1)
		csvdiff_thin(&now, every);
	if (access(r->golden, F_OK)) {
		r->status = RESULT_FAIL;
		r->summary = arena_printf(t->arena, "no golden '%s' (portnet test --update writes it)", r->golden);
		if (t->opt->update && !write_golden(t, r, &now, "new")) {
			r->status = RESULT_PASS;
			r->summary = "a new golden";
			r->printed = 1;   /* the UPDATED line said it */
		}
		return;
	}
	CsvDiff d;
	if (csvdiff_read(t->arena, r->golden, &golden) || csvdiff_compare(t->arena, &now, &golden, spec, &d)) {
		r->summary = "its golden could not be read";
		return;
	}
	describe(t, r, &d, spec);
	if (t->opt->update && r->status != RESULT_PASS) {
		print_result(r);   /* what changed, before it is overwritten */
		if (!write_golden(t, r, &now, d.structure ? "its shape changed" : arena_printf(t->arena, "%ld cells changed", d.bad + d.unpaired))) {
			r->status = RESULT_PASS;
			r->summary = "updated";
			r->detail = NULL;
		}
	}
}

/* ---- running ------------------------------------------------------------------------------------- */

static const char *scratch_file(Test *t)
{
	return arena_printf(t->arena, "%s/%d.csv", t->scratch, t->n_scratch++);
}

/* The options of one run: the netlist, its CSV into file, nothing printed or drawn. */
static Options run_options(Test *t, const char *netlist, const char *file)
{
	Options o = *t->opt;
	t->diag->errors = 0;   /* resolve refuses to go on after errors: those of an earlier run are said */
	o.file = netlist;
	o.output = file;
	o.plot = NULL;
	o.vary = NULL;
	o.quiet = 1;
	return o;
}

static void run_modes(Test *t, const char *netlist)
{
	Result *r = add_result(t, netlist, "modes", modes_golden(t, netlist));
	if (golden_clash(t, r)) {
		r->summary = "its golden is another result's";
		return;
	}
	const char *file = scratch_file(t);
	Options o = run_options(t, netlist, file);
	o.format = "csv";
	CsvDiffSpec spec = {t->rtol, t->atol, NULL, NULL};
	if (cli_modes(&o, t->arena, t->diag)) {
		r->summary = "the modes could not be computed (the messages above say why)";
		return;
	}
	compare(t, r, file, 1, &spec);
	unlink(file);
}

static void run_block(Test *t, const char *netlist, const Analysis *a)
{
	Result *r = add_result(t, netlist, a->name, block_golden(t, netlist, a));
	if (golden_clash(t, r)) {
		r->summary = "its golden is another result's";
		return;
	}
	const char *file = scratch_file(t);
	Options o = run_options(t, netlist, file);
	o.analysis = a->name;
	CsvDiffSpec spec = {a->has_rtol ? a->rtol : t->rtol, a->has_atol ? a->atol : t->atol, NULL, NULL};
	if (cli_run(&o, t->arena, t->diag)) {
		r->summary = "the analysis did not run (the messages above say why)";
		unlink(file);
		return;
	}
	compare(t, r, file, a->golden_every, &spec);
	unlink(file);
}

static void run_netlist(Test *t, const char *netlist)
{
	Netlist net;
	t->diag->errors = 0;   /* a netlist that failed before does not fail this one */
	int first = t->n_results;
	if (resolve_file(t->arena, t->diag, netlist, t->opt->overrides, t->opt->n_overrides, &net)) {
		Result *r = add_result(t, netlist, "netlist", NULL);
		r->summary = "does not resolve (the messages above say why)";
	} else {
		if (selected(t, "modes"))
			run_modes(t, netlist);
		for (int i = 0; i < net.n_analyses; i++)
			if (selected(t, net.analyses[i].name))
				run_block(t, netlist, &net.analyses[i]);
	}
	for (int i = first; i < t->n_results; i++)
		if (!t->results[i].printed)
			print_result(&t->results[i]);
}

/* ---- JUnit ------------------------------------------------------------------------------------------ */

static void xml_attribute(FILE *fp, const char *name, const char *value)
{
	fprintf(fp, " %s=\"", name);
	escape_xml(fp, value);
	fputc('"', fp);
}

static void junit_case(FILE *fp, const Result *r)
{
	fprintf(fp, "    <testcase");
	xml_attribute(fp, "classname", r->netlist);
	xml_attribute(fp, "name", r->name);
	if (r->status == RESULT_PASS) {
		fprintf(fp, "/>\n");
		return;
	}
	fprintf(fp, ">\n      <%s", r->status == RESULT_FAIL ? "failure" : "error");
	xml_attribute(fp, "message", r->summary);
	fprintf(fp, ">");
	escape_xml(fp, r->detail ? r->detail : r->summary);
	fprintf(fp, "</%s>\n    </testcase>\n", r->status == RESULT_FAIL ? "failure" : "error");
}

static void count(const Test *t, const char *netlist, int *n, int *failures, int *errors)
{
	*n = *failures = *errors = 0;
	for (int i = 0; i < t->n_results; i++)
		if (!netlist || !strcmp(t->results[i].netlist, netlist)) {
			++*n;
			*failures += t->results[i].status == RESULT_FAIL;
			*errors += t->results[i].status == RESULT_ERROR;
		}
}

static int write_junit(const Test *t, const char *path)
{
	OutFile out = {0};
	if (outfile_open(&out, path))
		return -1;
	FILE *fp = out.fp;
	int n, failures, errors;
	count(t, NULL, &n, &failures, &errors);
	fprintf(fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"portnet test\" tests=\"%d\" "
	        "failures=\"%d\" errors=\"%d\">\n", n, failures, errors);
	for (int k = 0; k < t->opt->n_netlists; k++) {
		const char *netlist = t->opt->netlists[k];
		int seen = 0;   /* a netlist named twice is one suite */
		for (int j = 0; j < k; j++)
			seen |= !strcmp(t->opt->netlists[j], netlist);
		count(t, netlist, &n, &failures, &errors);
		if (seen || !n)
			continue;
		fprintf(fp, "  <testsuite");
		xml_attribute(fp, "name", netlist);
		fprintf(fp, " tests=\"%d\" failures=\"%d\" errors=\"%d\">\n", n, failures, errors);
		for (int i = 0; i < t->n_results; i++)
			if (!strcmp(t->results[i].netlist, netlist))
				junit_case(fp, &t->results[i]);
		fprintf(fp, "  </testsuite>\n");
	}
	fprintf(fp, "</testsuites>\n");
	return outfile_commit(&out);
}

/* ---- the command --------------------------------------------------------------------------------- */

static int make_scratch(Test *t)
{
	const char *tmp = getenv("TMPDIR");
	snprintf(t->scratch, sizeof t->scratch, "%s/portnet-test.XXXXXX", tmp && *tmp ? tmp : "/tmp");
	if (!mkdtemp(t->scratch)) {
		diag_line(stderr, "portnet: error: cannot make a scratch folder '%s': %s", t->scratch, strerror(errno));
		return -1;
	}
	return 0;
}

int cli_test(const Options *opt, Arena *arena, Diag *diag)
{
	Test t = {opt, arena, diag, 0, 0, {0}, 0, NULL, 0, 0, 0};
	if (cli_tolerance(opt->rtol, "--rtol", 1e-9, &t.rtol) || cli_tolerance(opt->atol, "--atol", 0.0, &t.atol))
		return EXIT_USAGE;
	outfile_name(opt->junit, "--junit", NULL);
	if (make_scratch(&t))
		return EXIT_MODEL;
	for (int k = 0; k < opt->n_netlists; k++)
		run_netlist(&t, opt->netlists[k]);
	rmdir(t.scratch);
	int n, failures, errors;
	count(&t, NULL, &n, &failures, &errors);
	if (opt->only && !n) {
		diag_line(stderr, "portnet: error: --only %s: no such result in the netlists (a block's name, or modes)", opt->only);
		return EXIT_MODEL;
	}
	/* a result whose golden --update wrote counts as written, not as passed */
	printf("portnet test: %d result%s, %d passed, %d failed", n, n == 1 ? "" : "s", n - failures - errors - t.n_written,
	       failures + errors);
	if (opt->update)
		printf(", %d golden%s written", t.n_written, t.n_written == 1 ? "" : "s");
	printf("\n");
	if (opt->junit && write_junit(&t, opt->junit))
		return EXIT_MODEL;
	return failures + errors ? EXIT_MODEL : 0;
}
