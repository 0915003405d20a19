/* diag.c — prints diagnostics gcc-style, quoting the source line under a caret:
 *
 *   netlists/rwa.pn:12:17: error: unknown port 'P3' of body 'plate' (it has P, C)
 *      12 | connect bearing.P -- plate.P3;
 *         |                      ^~~~~~~~
 *
 * Columns count bytes (a tab is one column; the caret line copies tabs so it lines up).
 * When quoting, a valid UTF-8 sequence is shown as is and takes one column of the caret
 * line; control characters, bytes that are not valid UTF-8, and the characters a terminal
 * or an editor acts on rather than shows (C1 controls U+0080-U+009F, among them CSI, and the
 * bidirectional overrides and isolates U+202A-U+202E, U+2066-U+2069) are shown as '?'.
 * The file name and the message go through the same test and show such a character as an
 * escape, \x1b or \u202e (tabs too, \t): a file named with an escape sequence cannot drive
 * the terminal, a newline in it cannot forge a line of output (issue 17). A backslash is
 * left as it is (messages quote the netlist's own escapes).
 * A line longer than QUOTE_WIDTH bytes is quoted as a QUOTE_WIDTH-byte window that starts
 * QUOTE_LEAD bytes before the column (shifted left near the end of the line), with "..."
 * where the line was cut. */
#include "diag.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"

enum { QUOTE_WIDTH = 200, QUOTE_LEAD = 80, DEFAULT_MAX_ERRORS = 20 };

struct DiagSource {
	DiagSource *next;
	char *file;
	char *text;
	size_t len;
	size_t *line_start;   /* byte offset of each line */
	int n_lines;
};

void diag_init(Diag *diag, FILE *out)
{
	memset(diag, 0, sizeof *diag);
	diag->out = out;
	diag->max_errors = DEFAULT_MAX_ERRORS;
}

void diag_free(Diag *diag)
{
	DiagSource *s = diag->sources;
	while (s) {
		DiagSource *next = s->next;
		free(s->file);
		free(s->text);
		free(s->line_start);
		free(s);
		s = next;
	}
	diag->sources = NULL;
	free(diag->warned);
	diag->warned = NULL;
	diag->n_warned = diag->cap_warned = 0;
}

static void *xmalloc(size_t n)
{
	void *p = malloc(n ? n : 1);
	if (!p)
		die("out of memory (%zu bytes)", n);
	return p;
}

static DiagSource *find_source(const Diag *diag, const char *file)
{
	for (DiagSource *s = diag->sources; s; s = s->next)
		if (strcmp(s->file, file) == 0)
			return s;
	return NULL;
}

/* s's text becomes a copy of text[0 .. len-1], with its line index. */
static void set_text(DiagSource *s, const char *text, size_t len)
{
	s->text = xmalloc(len + 1);
	memcpy(s->text, text, len);
	s->text[len] = '\0';
	s->len = len;
	int n = 1;
	for (size_t i = 0; i < len; i++)
		n += text[i] == '\n';
	s->line_start = xmalloc((size_t)n * sizeof *s->line_start);
	s->line_start[0] = 0;
	s->n_lines = 1;
	for (size_t i = 0; i < len; i++)
		if (text[i] == '\n')
			s->line_start[s->n_lines++] = i + 1;
}

/* A file registered again replaces its text (one registration per name: a file is parsed
 * once per --vary step, and an option's text such as "--param Omega" changes each step), so
 * a Diag does not grow with the number of steps. The same text again is not copied. */
void diag_add_source(Diag *diag, const char *file, const char *text, size_t len)
{
	if (!file)
		return;
	DiagSource *s = find_source(diag, file);
	if (s && s->len == len && !memcmp(s->text, text, len))
		return;
	if (s) {
		free(s->text);
		free(s->line_start);
	} else {
		s = xmalloc(sizeof *s);
		s->file = xmalloc(strlen(file) + 1);
		strcpy(s->file, file);
		s->next = diag->sources;
		diag->sources = s;
	}
	set_text(s, text, len);
}

const char *diag_source_file(const Diag *diag, int i)
{
	const DiagSource *s = diag->sources;
	while (s && i-- > 0)
		s = s->next;
	return s ? s->file : NULL;
}

/* The code point of the valid UTF-8 sequence of k bytes at s. */
static unsigned long code_point(const unsigned char *s, size_t k)
{
	unsigned long cp = s[0] & (k == 2 ? 0x1f : k == 3 ? 0x0f : 0x07);
	for (size_t j = 1; j < k; j++)
		cp = cp << 6 | (s[j] & 0x3f);
	return cp;
}

/* What a terminal or an editor acts on instead of showing: C1 controls, bidi controls. */
static int is_control_point(unsigned long cp)
{
	return (cp >= 0x80 && cp <= 0x9f) || (cp >= 0x202a && cp <= 0x202e) || (cp >= 0x2066 && cp <= 0x2069);
}

/* Length of the character at s[i] (i < n): a whole valid UTF-8 sequence, else one byte.
 * *shown says whether it can be printed as is (a tab can). */
static size_t char_at(const unsigned char *s, size_t i, size_t n, int *shown)
{
	unsigned char c = s[i];
	*shown = c == '\t' || (c >= 0x20 && c < 0x7f);
	if (c < 0xc2 || c > 0xf4)
		return 1;
	size_t k = c < 0xe0 ? 2 : c < 0xf0 ? 3 : 4;
	if (i + k > n)
		return 1;
	for (size_t j = 1; j < k; j++)
		if ((s[i + j] & 0xc0) != 0x80)
			return 1;
	*shown = !is_control_point(code_point(s + i, k));
	return k;
}

/* s as the terminal may show it: what char_at would not show (and a tab) as an escape. */
static void put_visible(FILE *out, const char *text)
{
	const unsigned char *s = (const unsigned char *)text;
	size_t n = strlen(text);
	for (size_t i = 0; i < n;) {
		int shown;
		size_t k = char_at(s, i, n, &shown);
		if (shown && s[i] != '\t')
			fwrite(s + i, 1, k, out);
		else if (s[i] == '\t')
			fputs("\\t", out);
		else if (k > 1)
			fprintf(out, "\\u%04lx", code_point(s + i, k));
		else
			fprintf(out, "\\x%02x", s[i]);
		i += k;
	}
}

const char *diag_visible(char *buf, size_t size, const char *text)
{
	FILE *fp = fmemopen(buf, size, "w");
	if (!fp) {
		snprintf(buf, size, "?");
		return buf;
	}
	setvbuf(fp, NULL, _IONBF, 0);
	put_visible(fp, text);
	fputc('\0', fp);
	fclose(fp);
	buf[size - 1] = '\0';
	return buf;
}

static void put_line(FILE *out, const unsigned char *line, size_t from, size_t to)
{
	for (size_t i = from; i < to;) {
		int shown;
		size_t k = char_at(line, i, to, &shown);
		if (shown)
			fwrite(line + i, 1, k, out);
		else
			fputc('?', out);
		i += k;
	}
}

/* The caret line: padding that copies tabs, '^' at col, '~' under the rest of len. */
static void put_caret(FILE *out, const unsigned char *line, size_t from, size_t to,
                      size_t col, size_t len)
{
	size_t i = from;
	while (i < to && i < col) {
		int shown;
		size_t k = char_at(line, i, to, &shown);
		fputc(line[i] == '\t' ? '\t' : ' ', out);
		i += k;
	}
	for (; i < col; i++)          /* the column is past the end of the line */
		fputc(' ', out);
	fputc('^', out);
	size_t end = col + len < to ? col + len : to;
	int first = 1;
	for (i = col; i < end;) {
		int shown;
		i += char_at(line, i, to, &shown);
		if (!first)
			fputc('~', out);
		first = 0;
	}
}

static void quote(const Diag *diag, const Loc *loc)
{
	const DiagSource *src = find_source(diag, loc->file);
	if (!src || loc->line < 1 || loc->line > src->n_lines)
		return;
	const unsigned char *line = (const unsigned char *)src->text + src->line_start[loc->line - 1];
	size_t n = 0, rest = src->len - src->line_start[loc->line - 1];
	while (n < rest && line[n] != '\n')
		n++;
	if (n > 0 && line[n - 1] == '\r')
		n--;
	size_t col = loc->col > 1 ? (size_t)loc->col - 1 : 0;
	size_t len = loc->len > 1 ? (size_t)loc->len : 1;
	size_t from = 0, to = n;
	if (n > QUOTE_WIDTH) {
		from = col > QUOTE_LEAD ? col - QUOTE_LEAD : 0;
		if (from + QUOTE_WIDTH > n)
			from = n - QUOTE_WIDTH;
		to = from + QUOTE_WIDTH;
	}
	fprintf(diag->out, "%5d | %s", loc->line, from > 0 ? "..." : "");
	put_line(diag->out, line, from, to);
	fputs(to < n ? "...\n" : "\n", diag->out);
	fputs(from > 0 ? "      |    " : "      | ", diag->out);
	put_caret(diag->out, line, from, to, col, len);
	fputc('\n', diag->out);
}

static void report(Diag *diag, const char *kind, const Loc *loc, const char *fmt, va_list ap)
{
	if (loc && loc->file) {
		put_visible(diag->out, loc->file);
		if (loc->line > 0)
			fprintf(diag->out, ":%d:%d", loc->line, loc->col);
		fprintf(diag->out, ": %s: ", kind);
	} else
		fprintf(diag->out, "portnet: %s: ", kind);
	/* A message quotes names and values the user wrote; a 5 MB name must not make a 5 MB
	 * message. The source line itself is quoted as a window (quote). */
	char msg[1024];
	int n = vsnprintf(msg, sizeof msg, fmt, ap);
	put_visible(diag->out, msg);
	if (n >= (int)sizeof msg)
		fputs("...", diag->out);
	fputc('\n', diag->out);
	if (loc && loc->file)
		quote(diag, loc);
}

void diag_line(FILE *out, const char *fmt, ...)
{
	char msg[1024];
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	put_visible(out, msg);
	fputs(n >= (int)sizeof msg ? "...\n" : "\n", out);
}

static int over_limit(const Diag *diag)
{
	return diag->max_errors > 0 && diag->errors > diag->max_errors;
}

void diag_error(Diag *diag, const Loc *loc, const char *fmt, ...)
{
	diag->errors++;
	diag->muted = over_limit(diag);
	if (diag->muted) {
		if (diag->errors == diag->max_errors + 1)
			fprintf(diag->out, "portnet: note: stopping after %d errors\n", diag->max_errors);
		return;
	}
	va_list ap;
	va_start(ap, fmt);
	report(diag, "error", loc, fmt, ap);
	va_end(ap);
}

/* FNV-1a over the place and the text of a warning. */
static unsigned long long warning_hash(const Loc *loc, const char *text)
{
	unsigned long long h = 1469598103934665603ull;
	char place[64];
	snprintf(place, sizeof place, ":%d:%d:", loc ? loc->line : 0, loc ? loc->col : 0);
	const char *parts[3] = {loc && loc->file ? loc->file : "", place, text};
	for (int k = 0; k < 3; k++)
		for (const unsigned char *c = (const unsigned char *)parts[k]; *c; c++)
			h = (h ^ *c) * 1099511628211ull;
	return h;
}

/* Records the warning; returns 1 if the same one was printed before. */
static int warned_before(Diag *diag, const Loc *loc, const char *fmt, va_list ap)
{
	char text[1024];
	vsnprintf(text, sizeof text, fmt, ap);
	unsigned long long h = warning_hash(loc, text);
	for (int i = 0; i < diag->n_warned; i++)
		if (diag->warned[i] == h)
			return 1;
	if (diag->n_warned == diag->cap_warned) {
		diag->cap_warned = diag->cap_warned ? 2 * diag->cap_warned : 16;
		unsigned long long *grown = realloc(diag->warned, sizeof *grown * (size_t)diag->cap_warned);
		if (!grown)
			die("out of memory (%d warnings)", diag->cap_warned);
		diag->warned = grown;
	}
	diag->warned[diag->n_warned++] = h;
	return 0;
}

void diag_warning(Diag *diag, const Loc *loc, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int again = warned_before(diag, loc, fmt, ap);
	va_end(ap);
	if (again) {
		diag->muted = 1;
		return;
	}
	diag->warnings++;
	diag->muted = over_limit(diag);
	if (diag->muted)
		return;
	va_start(ap, fmt);
	report(diag, "warning", loc, fmt, ap);
	va_end(ap);
}

void diag_note(Diag *diag, const Loc *loc, const char *fmt, ...)
{
	if (diag->muted)
		return;
	va_list ap;
	va_start(ap, fmt);
	report(diag, "note", loc, fmt, ap);
	va_end(ap);
}

/* Edit distance with two rows; gives up (returns limit + 1) once every entry of a row
 * exceeds limit. */
/* Edit distance with adjacent transpositions (optimal string alignment): "Omgea" is one
 * edit from "Omega", as a typist would count it. Stops early past limit. */
static size_t levenshtein(const char *a, const char *b, size_t limit)
{
	size_t na = strlen(a), nb = strlen(b);
	if ((na > nb ? na - nb : nb - na) > limit)
		return limit + 1;
	size_t *prev = xmalloc((nb + 1) * sizeof *prev), *row = xmalloc((nb + 1) * sizeof *row),
	       *next = xmalloc((nb + 1) * sizeof *next);
	for (size_t j = 0; j <= nb; j++)
		row[j] = prev[j] = j;
	for (size_t i = 1; i <= na; i++) {
		next[0] = i;
		size_t best = next[0];
		for (size_t j = 1; j <= nb; j++) {
			size_t sub = row[j - 1] + (a[i - 1] != b[j - 1]);
			size_t del = row[j] + 1, ins = next[j - 1] + 1;
			next[j] = sub < del ? sub : del;
			if (ins < next[j])
				next[j] = ins;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && prev[j - 2] + 1 < next[j])
				next[j] = prev[j - 2] + 1;
			if (next[j] < best)
				best = next[j];
		}
		size_t *t = prev;
		prev = row;
		row = next;
		next = t;
		if (best > limit)
			break;
	}
	size_t d = row[nb];
	free(prev);
	free(row);
	free(next);
	return d;
}

const char *diag_nearest(const char *name, const char *const *candidates, int n)
{
	size_t len = strlen(name);
	if (len > 128)
		return NULL;   /* no one mistypes a name that long; and the distance is quadratic */
	size_t limit = len / 3;
	if (limit < 1)
		limit = 1;
	const char *best = NULL;
	size_t best_d = limit + 1;
	for (int i = 0; i < n; i++) {
		if (!candidates[i] || strlen(candidates[i]) > 128)
			continue;
		size_t d = levenshtein(name, candidates[i], limit);
		if (d < best_d) {
			best_d = d;
			best = candidates[i];
		}
	}
	return best;
}
