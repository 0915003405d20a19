/* cli_compare.c — `portnet compare A.csv B.csv [--rtol R] [--atol A]`: golden comparison of
 * two CSV files, for portnet's own golden tests and for users' regression suites.
 *
 * The headers must be equal, the files must have the same number of rows and every row the
 * same number of cells. A cell that reads as a number in both files passes when
 *     |a − b| <= atol + rtol · max(|a|, |b|)        (defaults: rtol 1e-9, atol 0)
 * (symmetric: comparing B with A says the same); NaN equals NaN in the same cell (a golden
 * file that records a NaN is matched by the same NaN, and the summary counts them), but no
 * number; any other cell must be the same text in both. The worst cell (the largest |a − b| / tolerance) is printed with its line and
 * column, on success as on failure. Exit 0 when everything agrees, 1 otherwise. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

typedef struct {
	char *text;         /* the whole file, cells cut in place */
	int n_lines;
	char **line;        /* each line, without its end of line */
} CsvFile;

/* path opened for reading if it is a regular file: O_NONBLOCK first, so that a FIFO nobody
 * writes to cannot block the open (nor /dev/zero be read for ever); NULL after a message. */
static FILE *open_regular(const char *path)
{
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
	struct stat st;
	if (fd >= 0 && fstat(fd, &st) == 0 && !S_ISREG(st.st_mode)) {
		fprintf(stderr, "portnet: error: cannot read '%s': it is %s, not a regular file\n", path,
		        S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISCHR(st.st_mode) ? "a character device"
		        : S_ISDIR(st.st_mode) ? "a directory" : "not a file to read");
		close(fd);
		return NULL;
	}
	int flags = fd >= 0 ? fcntl(fd, F_GETFL) : -1;
	FILE *fp = flags >= 0 && fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) == 0 ? fdopen(fd, "rb") : NULL;
	if (!fp) {
		fprintf(stderr, "portnet: error: cannot read '%s': %s\n", path, strerror(errno));
		if (fd >= 0)
			close(fd);
	}
	return fp;
}

/* The whole file into the arena (NUL-terminated); *len its size. */
static char *slurp(Arena *arena, const char *path, size_t *len)
{
	FILE *fp = open_regular(path);
	if (!fp)
		return NULL;
	size_t cap = 1 << 16, n;
	char *buf = malloc(cap);
	*len = 0;
	while (buf && (n = fread(buf + *len, 1, cap - *len - 1, fp)) > 0) {
		*len += n;
		char *grown = *len + 1 == cap ? realloc(buf, cap *= 2) : buf;
		if (!grown)
			free(buf);
		buf = grown;
	}
	int failed = ferror(fp) || !buf;
	fclose(fp);
	char *text = failed ? NULL : arena_strndup(arena, buf, *len);
	free(buf);
	if (failed)
		fprintf(stderr, "portnet: error: cannot read '%s'\n", path);
	return text;
}

/* Cuts the text into lines in place (without their ends of line, \r\n or \n). */
static int read_csv(Arena *arena, const char *path, CsvFile *f)
{
	size_t len;
	if (!(f->text = slurp(arena, path, &len)))
		return -1;
	int n = 1;
	for (size_t i = 0; i < len; i++)
		n += f->text[i] == '\n';
	f->line = arena_alloc(arena, sizeof(char *) * (size_t)n);
	f->n_lines = 0;
	for (char *p = f->text; *p;) {
		char *end = strchr(p, '\n');
		if (end)
			*end = '\0';
		size_t l = strlen(p);
		if (l && p[l - 1] == '\r')
			p[l - 1] = '\0';
		f->line[f->n_lines++] = p;
		if (!end)
			break;
		p = end + 1;
	}
	return 0;
}

/* Splits a line at commas into cells (in place); returns their number. */
static int cells(Arena *arena, char *line, char ***out)
{
	int n = 1;
	for (char *p = line; *p; p++)
		n += *p == ',';
	char **c = arena_alloc(arena, sizeof(char *) * (size_t)n);
	c[0] = line;
	for (int i = 1; i < n; i++) {
		char *comma = strchr(c[i - 1], ',');
		*comma = '\0';
		c[i] = comma + 1;
	}
	*out = c;
	return n;
}

static int number(const char *s, double *v)
{
	char *end;
	if (!*s)
		return 0;
	*v = strtod(s, &end);
	return *end == '\0';
}

typedef struct {
	double rtol, atol;
	long numbers, bad, nans;   /* nans: cells NaN in both files (equal) */
	double worst;             /* largest |a − b| / tolerance */
	int line, col;            /* of the worst cell, 1-based */
	double a, b;
	const char *name;         /* its column's header */
	const char *text_a, *text_b;   /* a text cell that differs (the first one) */
	int text_line, text_col;
} Tally;

static void compare_cell(Tally *t, const char *ca, const char *cb, int line, int col, const char *name)
{
	double a, b;
	if (number(ca, &a) && number(cb, &b)) {
		t->numbers++;
		if (isnan(a) && isnan(b)) {
			t->nans++;
			return;
		}
		double diff = a == b ? 0.0 : fabs(a - b), tol = t->atol + t->rtol * fmax(fabs(a), fabs(b));
		double ratio = diff == 0.0 ? 0.0 : tol > 0.0 ? diff / tol : HUGE_VAL;
		if (isnan(diff))
			ratio = HUGE_VAL;   /* nan against a number */
		t->bad += !(ratio <= 1.0);
		if (ratio > t->worst || t->line == 0) {
			t->worst = ratio;
			t->line = line;
			t->col = col;
			t->a = a;
			t->b = b;
			t->name = name;
		}
	} else if (strcmp(ca, cb)) {
		t->bad++;
		if (!t->text_a) {
			t->text_a = ca;
			t->text_b = cb;
			t->text_line = line;
			t->text_col = col;
		}
	}
}

static int structure_differs(const char *pa, const char *pb, const CsvFile *fa, const CsvFile *fb)
{
	if (fa->n_lines != fb->n_lines) {
		fprintf(stderr, "portnet: compare: '%s' has %d lines, '%s' has %d\n", pa, fa->n_lines, pb, fb->n_lines);
		return 1;
	}
	if (fa->n_lines == 0 || strcmp(fa->line[0], fb->line[0])) {
		fprintf(stderr, "%s:1: error: the header differs from that of '%s'\n  %s\n  %s\n", pa, pb,
		        fa->n_lines ? fa->line[0] : "(empty file)", fb->n_lines ? fb->line[0] : "(empty file)");
		return 1;
	}
	return 0;
}

static void report(FILE *fp, const char *pa, const char *pb, const Tally *t)
{
	if (t->text_a)
		fprintf(fp, "%s:%d: error: column %d: '%s' here, '%s' in '%s'\n", pa, t->text_line,
		        t->text_col, t->text_a, t->text_b, pb);
	if (t->line)
		fprintf(fp, "%s:%d: %s: worst cell, column %d (%s): %.12e here, %.12e in '%s': "
		        "|diff| %.3g, %.3g of the tolerance\n", pa, t->line, t->bad ? "error" : "note", t->col,
		        t->name, t->a, t->b, pb, fabs(t->a - t->b), t->worst);
	fprintf(fp, "portnet: compare: %ld cell%s of %ld numbers differ%s (rtol %g, atol %g)", t->bad,
	        t->bad == 1 ? "" : "s", t->numbers, t->bad ? "" : ": none", t->rtol, t->atol);
	if (t->nans)
		fprintf(fp, "; %ld NaN in both files at the same place, counted equal", t->nans);
	fprintf(fp, "\n");
}

static int tolerance(const char *text, const char *what, double fallback, double *out)
{
	if (!text) {
		*out = fallback;
		return 0;
	}
	char *end;
	*out = strtod(text, &end);
	if (end == text || *end || !(*out >= 0.0) || isinf(*out)) {
		fprintf(stderr, "portnet: error: %s needs a number >= 0, got '%s'\n", what, text);
		return -1;
	}
	return 0;
}

int cli_compare(const Options *opt, Arena *arena, Diag *diag)
{
	(void)diag;
	Tally t = {0};
	if (tolerance(opt->rtol, "--rtol", 1e-9, &t.rtol) || tolerance(opt->atol, "--atol", 0.0, &t.atol))
		return EXIT_USAGE;
	CsvFile fa, fb;
	if (read_csv(arena, opt->file, &fa) || read_csv(arena, opt->file2, &fb))
		return EXIT_MODEL;
	if (structure_differs(opt->file, opt->file2, &fa, &fb))
		return EXIT_MODEL;
	char **header;
	int n_cols = cells(arena, arena_strdup(arena, fa.line[0]), &header);
	for (int l = 1; l < fa.n_lines; l++) {
		char **ca, **cb;
		int na = cells(arena, fa.line[l], &ca), nb = cells(arena, fb.line[l], &cb);
		if (na != nb || na != n_cols) {
			fprintf(stderr, "%s:%d: error: %d cells here, %d in '%s' and %d in the header\n", opt->file,
			        l + 1, na, nb, opt->file2, n_cols);
			return EXIT_MODEL;
		}
		for (int c = 0; c < na; c++)
			compare_cell(&t, ca[c], cb[c], l + 1, c + 1, header[c]);
	}
	report(t.bad ? stderr : stdout, opt->file, opt->file2, &t);
	return t.bad ? EXIT_MODEL : 0;
}
