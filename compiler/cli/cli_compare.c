/* cli_compare.c — `portnet compare A.csv B.csv [--rtol R] [--atol A] [--key COLS] [--columns COLS]`:
 * golden comparison of two CSV files, for portnet's own golden tests and for users' regression
 * suites. The comparison itself is csvdiff.c's (the same as `portnet test`'s):
 *     |a − b| <= atol + rtol · max(|a|, |b|)        (defaults: rtol 1e-9, atol 0)
 * cell by cell, NaN equal to NaN in the same cell, text cells exactly; rows line by line, or
 * by --key (a Campbell table by its tracked identity), a mode table as modes (csvdiff.h).
 * The worst cell (the largest |a − b| / tolerance) is printed with its line and column, on
 * success as on failure, and the number of cells that differ. Exit 0 when everything agrees,
 * 1 otherwise, 2 for bad usage. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "csvdiff.h"

static const char *how_text(const CsvDiff *d)
{
	return d->how == CSVDIFF_MODES ? "; compared as modes" : d->how == CSVDIFF_KEYED ? "; rows paired by key" : "";
}

/* Text of several lines (csvdiff joins its messages with line ends), each shown as
 * diag_line shows it. */
static void put_lines(FILE *fp, const char *text)
{
	for (const char *line = text;; line++) {
		size_t len = strcspn(line, "\n");
		diag_line(fp, "%.*s", (int)len, line);
		line += len;
		if (!*line)
			break;
	}
}

static void report(FILE *fp, Arena *arena, const char *pa, const char *pb, const CsvDiffSpec *spec, const CsvDiff *d)
{
	if (d->text_a)
		diag_line(fp, "%s:%d: error: column %d%s%s: '%s' here, '%s' in '%s'", pa, d->text_line, d->text_col,
		        d->text_row ? " (shape), " : "", d->text_row ? d->text_row : "", d->text_a, d->text_b, pb);
	if (d->unpaired_text)
		put_lines(fp, d->unpaired_text);
	if (d->unpaired > 3)
		diag_line(fp, "portnet: compare: %ld more without a partner", d->unpaired - 3);
	if (d->line)
		diag_line(fp, "%s:%d: %s: worst cell, column %d (%s)%s%s: %.12e here, %.12e in '%s' (line %d): "
		        "|diff| %.3g, %.3g of the tolerance", pa, d->line, d->bad ? "error" : "note", d->col, d->name,
		        d->row ? ", " : "", d->row ? d->row : "", d->a, d->b, pb, d->line_b, fabs(d->a - d->b), d->worst);
	if (d->how == CSVDIFF_MODES && (d->zeros_a || d->zeros_b))
		diag_line(fp, "portnet: compare: rigid-body lines (frequency within atol of 0) left out: %d here, %d in '%s'",
		        d->zeros_a, d->zeros_b, pb);
	fprintf(fp, "portnet: compare: %ld cell%s of %ld numbers differ%s (rtol %g, atol %g)", d->bad,
	        d->bad == 1 ? "" : "s", d->numbers, d->bad ? "" : ": none", spec->rtol, spec->atol);
	if (d->bad)
		fprintf(fp, " [%s]", csvdiff_columns_text(arena, d));
	if (d->unpaired)
		fprintf(fp, "; %ld without a partner", d->unpaired);
	if (d->nans)
		fprintf(fp, "; %ld NaN in both files at the same place, counted equal", d->nans);
	diag_line(fp, "%s", how_text(d));
}

int cli_tolerance(const char *text, const char *what, double fallback, double *out)
{
	if (!text) {
		*out = fallback;
		return 0;
	}
	char *end;
	*out = strtod(text, &end);
	if (end == text || *end || !(*out >= 0.0) || isinf(*out)) {
		diag_line(stderr, "portnet: error: %s needs a number >= 0, got '%s'", what, text);
		return -1;
	}
	return 0;
}

int cli_compare(const Options *opt, Arena *arena, Diag *diag)
{
	(void)diag;
	CsvDiffSpec spec = {0, 0, opt->key, opt->columns};
	if (cli_tolerance(opt->rtol, "--rtol", 1e-9, &spec.rtol) || cli_tolerance(opt->atol, "--atol", 0.0, &spec.atol))
		return EXIT_USAGE;
	CsvTable a, b;
	if (csvdiff_read(arena, opt->file, &a) || csvdiff_read(arena, opt->file2, &b))
		return EXIT_MODEL;
	CsvDiff d;
	if (csvdiff_compare(arena, &a, &b, &spec, &d))
		return EXIT_USAGE;
	if (d.structure) {
		put_lines(stderr, d.structure);
		return EXIT_MODEL;
	}
	int failed = csvdiff_failed(&d);
	report(failed ? stderr : stdout, arena, opt->file, opt->file2, &spec, &d);
	return failed ? EXIT_MODEL : 0;
}
