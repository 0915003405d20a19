/* csvdiff.c — see csvdiff.h: reading a CSV table, pairing the rows of two (line by line, by
 * key, or as modes) and tallying the cells that differ. Prints only the messages of reading
 * and of a spec that cannot apply; what differs is for the caller to say. */
#include "csvdiff.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "diag.h"

/* ---- reading ------------------------------------------------------------------------------- */

/* path opened for reading if it is a regular file: O_NONBLOCK first, so that a FIFO nobody
 * writes to cannot block the open (nor /dev/zero be read for ever); NULL after a message. */
static FILE *open_regular(const char *path)
{
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
	struct stat st;
	if (fd >= 0 && fstat(fd, &st) == 0 && !S_ISREG(st.st_mode)) {
		diag_line(stderr, "portnet: error: cannot read '%s': it is %s, not a regular file", path,
		        S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISCHR(st.st_mode) ? "a character device"
		        : S_ISDIR(st.st_mode) ? "a directory" : "not a file to read");
		close(fd);
		return NULL;
	}
	int flags = fd >= 0 ? fcntl(fd, F_GETFL) : -1;
	FILE *fp = flags >= 0 && fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) == 0 ? fdopen(fd, "rb") : NULL;
	if (!fp) {
		diag_line(stderr, "portnet: error: cannot read '%s': %s", path, strerror(errno));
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
		diag_line(stderr, "portnet: error: cannot read '%s'", path);
	return text;
}

/* Splits a line at commas into cells (a copy, cut in place); returns their number. */
static int split_cells(Arena *arena, const char *line, char ***out)
{
	char *copy = arena_strdup(arena, line);
	int n = 1;
	for (char *p = copy; *p; p++)
		n += *p == ',';
	char **c = arena_alloc(arena, sizeof(char *) * (size_t)n);
	c[0] = copy;
	for (int i = 1; i < n; i++) {
		char *comma = strchr(c[i - 1], ',');
		*comma = '\0';
		c[i] = comma + 1;
	}
	*out = c;
	return n;
}

int csvdiff_read(Arena *arena, const char *path, CsvTable *t)
{
	size_t len;
	char *text = slurp(arena, path, &len);
	if (!text)
		return -1;
	memset(t, 0, sizeof *t);
	t->path = path;
	int n = 1;
	for (size_t i = 0; i < len; i++)
		n += text[i] == '\n';
	t->line = arena_alloc(arena, sizeof(char *) * (size_t)n);
	for (char *p = text; *p;) {   /* lines without their ends, \r\n or \n */
		char *end = strchr(p, '\n');
		if (end)
			*end = '\0';
		size_t l = strlen(p);
		if (l && p[l - 1] == '\r')
			p[l - 1] = '\0';
		t->line[t->n_lines++] = p;
		if (!end)
			break;
		p = end + 1;
	}
	if (t->n_lines)
		t->n_cols = split_cells(arena, t->line[0], &t->header);
	t->n_rows = t->n_lines > 1 ? t->n_lines - 1 : 0;
	t->cells = arena_alloc(arena, sizeof *t->cells * (size_t)(t->n_rows + 1));
	t->n_cells = arena_alloc(arena, sizeof *t->n_cells * (size_t)(t->n_rows + 1));
	t->line_of = arena_alloc(arena, sizeof *t->line_of * (size_t)(t->n_rows + 1));
	for (int r = 0; r < t->n_rows; r++) {
		t->n_cells[r] = split_cells(arena, t->line[r + 1], &t->cells[r]);
		t->line_of[r] = r + 2;
	}
	return 0;
}

void csvdiff_thin(CsvTable *t, int every)
{
	int kept = 0;
	for (int r = 0; r < t->n_rows; r += every) {
		t->cells[kept] = t->cells[r];
		t->n_cells[kept] = t->n_cells[r];
		t->line_of[kept] = t->line_of[r];
		t->line[kept + 1] = t->line[r + 1];
		kept++;
	}
	t->n_rows = kept;
	t->n_lines = t->n_lines ? kept + 1 : 0;
}

char *csvdiff_text(Arena *arena, const CsvTable *t)
{
	size_t len = 1;
	for (int i = 0; i < t->n_lines; i++)
		len += strlen(t->line[i]) + 1;
	char *text = arena_alloc(arena, len), *p = text;
	for (int i = 0; i < t->n_lines; i++) {
		size_t l = strlen(t->line[i]);
		memcpy(p, t->line[i], l);
		p += l;
		*p++ = '\n';
	}
	*p = '\0';
	return text;
}

/* ---- cells ----------------------------------------------------------------------------------- */

static int number(const char *s, double *v)
{
	char *end;
	if (!*s)
		return 0;
	*v = strtod(s, &end);
	return *end == '\0';
}

/* |a − b| in units of the tolerance: 0 when equal, HUGE_VAL for NaN against a number. */
static double ratio_of(double rtol, double atol, double a, double b)
{
	double diff = a == b ? 0.0 : fabs(a - b), tol = atol + rtol * fmax(fabs(a), fabs(b));
	if (isnan(diff))
		return isnan(a) && isnan(b) ? 0.0 : HUGE_VAL;
	return diff == 0.0 ? 0.0 : tol > 0.0 ? diff / tol : HUGE_VAL;
}

typedef struct {          /* a pair of cells, and where they are */
	const char *a, *b;
	int line, line_b, col;
	const char *name, *row;
} CellPair;

static void tally(const CsvDiffSpec *spec, CsvDiff *d, const CellPair *p)
{
	double a, b;
	if (number(p->a, &a) && number(p->b, &b)) {
		d->numbers++;
		if (isnan(a) && isnan(b)) {
			d->nans++;
			return;
		}
		double ratio = ratio_of(spec->rtol, spec->atol, a, b);
		d->bad += !(ratio <= 1.0);
		d->bad_in_col[p->col - 1] += !(ratio <= 1.0);
		if (ratio > d->worst || d->line == 0) {
			d->worst = ratio;
			d->line = p->line;
			d->line_b = p->line_b;
			d->col = p->col;
			d->a = a;
			d->b = b;
			d->name = p->name;
			d->row = p->row;
		}
	} else if (strcmp(p->a, p->b)) {
		d->bad++;
		d->bad_in_col[p->col - 1]++;
		if (!d->text_a) {
			d->text_a = p->a;
			d->text_b = p->b;
			d->text_line = p->line;
			d->text_col = p->col;
		}
	}
}

/* ---- columns ------------------------------------------------------------------------------- */

typedef struct {          /* the columns compared: indices in a and in b */
	int n;
	int *ia, *ib;
	const char **name;
} Columns;

static int column_index(const CsvTable *t, const char *name)
{
	for (int c = 0; c < t->n_cols; c++)
		if (!strcmp(t->header[c], name))
			return c;
	return -1;
}

static void add_column(Columns *cols, int ia, int ib, const char *name)
{
	cols->ia[cols->n] = ia;
	cols->ib[cols->n] = ib;
	cols->name[cols->n++] = name;
}

static void columns_alloc(Arena *arena, Columns *cols, int n)
{
	cols->n = 0;
	cols->ia = arena_alloc(arena, sizeof(int) * (size_t)(n + 1));
	cols->ib = arena_alloc(arena, sizeof(int) * (size_t)(n + 1));
	cols->name = arena_alloc(arena, sizeof(char *) * (size_t)(n + 1));
}

/* The columns named in list ("a,b"), found in both tables; what names them (--key, --columns)
 * for messages. Returns 0, or -1 after a message. */
static int named_columns(Arena *arena, const CsvTable *a, const CsvTable *b, const char *list, const char *what,
                         Columns *cols)
{
	char **names;
	int n = split_cells(arena, list, &names);
	columns_alloc(arena, cols, n);
	for (int i = 0; i < n; i++) {
		int ia = column_index(a, names[i]), ib = column_index(b, names[i]);
		if (ia < 0 || ib < 0) {
			const CsvTable *t = ia < 0 ? a : b;
			diag_line(stderr, "portnet: error: %s %s: '%s' has no column '%s' (its header: %s)", what, list, t->path,
			        names[i], t->n_lines ? t->line[0] : "(empty file)");
			return -1;
		}
		add_column(cols, ia, ib, names[i]);
	}
	return 0;
}

/* Every column of a (the headers are equal). */
static void all_columns(Arena *arena, const CsvTable *a, Columns *cols)
{
	columns_alloc(arena, cols, a->n_cols);
	for (int c = 0; c < a->n_cols; c++)
		add_column(cols, c, c, a->header[c]);
}

static void compare_rows(const CsvDiffSpec *spec, CsvDiff *d, const CsvTable *a, int ra, const CsvTable *b, int rb,
                         const Columns *cols, const char *row)
{
	for (int k = 0; k < cols->n; k++) {
		CellPair p = {a->cells[ra][cols->ia[k]], b->cells[rb][cols->ib[k]], a->line_of[ra], b->line_of[rb],
		              cols->ia[k] + 1, cols->name[k], row};
		tally(spec, d, &p);
	}
}

/* ---- structure ------------------------------------------------------------------------------ */

static void structure(Arena *arena, CsvDiff *d, const char *text)
{
	if (!d->structure)
		d->structure = arena_strdup(arena, text);
}

/* Every row has the header's number of cells. 0, or -1 with d->structure said. */
static int check_shape(Arena *arena, const CsvTable *t, CsvDiff *d)
{
	if (t->n_lines == 0) {
		structure(arena, d, arena_printf(arena, "%s: error: the file is empty", t->path));
		return -1;
	}
	for (int r = 0; r < t->n_rows; r++)
		if (t->n_cells[r] != t->n_cols) {
			structure(arena, d, arena_printf(arena, "%s:%d: error: %d cells here, %d in the header", t->path,
			                                 t->line_of[r], t->n_cells[r], t->n_cols));
			return -1;
		}
	return 0;
}

static void unpaired(Arena *arena, CsvDiff *d, const CsvTable *t, int line, const char *what, const char *other)
{
	d->unpaired++;
	if (d->unpaired > 3)
		return;
	const char *text = arena_printf(arena, "%s:%d: error: %s has no partner in '%s'", t->path, line, what, other);
	d->unpaired_text = d->unpaired_text ? arena_printf(arena, "%s\n%s", d->unpaired_text, text) : (char *)text;
}

/* ---- line by line ----------------------------------------------------------------------------- */

static void by_rows(Arena *arena, const CsvTable *a, const CsvTable *b, const CsvDiffSpec *spec, const Columns *cols,
                    CsvDiff *d)
{
	if (a->n_lines != b->n_lines) {
		structure(arena, d, arena_printf(arena, "portnet: compare: '%s' has %d lines, '%s' has %d", a->path, a->n_lines,
		                                 b->path, b->n_lines));
		return;
	}
	for (int r = 0; r < a->n_rows; r++)
		compare_rows(spec, d, a, r, b, r, cols, NULL);
}

/* ---- keyed rows ------------------------------------------------------------------------------- */

typedef struct {          /* the qsort context: a table and its key columns */
	const CsvTable *t;
	const int *key;
	int n_key;
} KeyOrder;

static const KeyOrder *key_order;   /* qsort has no context argument */

/* Numbers in numeric order before text, text in byte order. */
static int cell_order(const char *x, const char *y)
{
	double u, v;
	int nx = number(x, &u), ny = number(y, &v);
	if (nx && ny)
		return u < v ? -1 : u > v ? 1 : 0;
	if (nx != ny)
		return nx ? -1 : 1;
	return strcmp(x, y);
}

static int row_order(const void *p, const void *q)
{
	int r = *(const int *)p, s = *(const int *)q;
	for (int k = 0; k < key_order->n_key; k++) {
		int o = cell_order(key_order->t->cells[r][key_order->key[k]], key_order->t->cells[s][key_order->key[k]]);
		if (o)
			return o;
	}
	return r - s;
}

static int *sorted_rows(Arena *arena, const CsvTable *t, const int *key, int n_key)
{
	int *rows = arena_alloc(arena, sizeof(int) * (size_t)(t->n_rows + 1));
	for (int r = 0; r < t->n_rows; r++)
		rows[r] = r;
	KeyOrder order = {t, key, n_key};
	key_order = &order;
	qsort(rows, (size_t)t->n_rows, sizeof *rows, row_order);
	key_order = NULL;
	return rows;
}

/* The keys of row r of a and row s of b, cell by cell: -1, 0 (equal under the tolerance), 1. */
static int key_compare(const CsvDiffSpec *spec, const CsvTable *a, int r, const CsvTable *b, int s, const Columns *key)
{
	for (int k = 0; k < key->n; k++) {
		const char *x = a->cells[r][key->ia[k]], *y = b->cells[s][key->ib[k]];
		double u, v;
		if (number(x, &u) && number(y, &v) && ratio_of(spec->rtol, spec->atol, u, v) <= 1.0)
			continue;
		int o = cell_order(x, y);
		if (o)
			return o;
	}
	return 0;
}

static const char *key_text(Arena *arena, const CsvTable *t, int r, const Columns *key, int in_b)
{
	const char *text = "";
	for (int k = 0; k < key->n; k++)
		text = arena_printf(arena, "%s%s%s=%s", text, k ? ", " : "", key->name[k],
		                    t->cells[r][in_b ? key->ib[k] : key->ia[k]]);
	return text;
}

/* Two rows of one table with the same key cannot be paired. 0, or -1 with d->structure said. */
static int unique_keys(Arena *arena, const CsvDiffSpec *spec, const CsvTable *t, const int *rows, const Columns *key,
                       int in_b, CsvDiff *d)
{
	Columns same = *key;   /* t against itself */
	if (in_b)
		same.ia = key->ib;
	for (int i = 1; i < t->n_rows; i++)
		if (!key_compare(spec, t, rows[i - 1], t, rows[i], &same)) {
			structure(arena, d, arena_printf(arena, "%s:%d: error: the key %s is not unique: line %d has it too", t->path,
			                                 t->line_of[rows[i]], key_text(arena, t, rows[i], key, in_b),
			                                 t->line_of[rows[i - 1]]));
			return -1;
		}
	return 0;
}

static void by_key(Arena *arena, const CsvTable *a, const CsvTable *b, const CsvDiffSpec *spec, const Columns *key,
                   const Columns *cols, CsvDiff *d)
{
	if (a->n_lines != b->n_lines)   /* said, and the rows are paired all the same */
		d->unpaired_text = arena_printf(arena, "portnet: compare: '%s' has %d lines, '%s' has %d", a->path, a->n_lines,
		                                b->path, b->n_lines);
	int *ra = sorted_rows(arena, a, key->ia, key->n), *rb = sorted_rows(arena, b, key->ib, key->n);
	if (unique_keys(arena, spec, a, ra, key, 0, d) || unique_keys(arena, spec, b, rb, key, 1, d))
		return;
	int i = 0, j = 0;
	while (i < a->n_rows || j < b->n_rows) {
		int o = i == a->n_rows ? 1 : j == b->n_rows ? -1 : key_compare(spec, a, ra[i], b, rb[j], key);
		if (o < 0) {
			unpaired(arena, d, a, a->line_of[ra[i]], arena_printf(arena, "the row %s", key_text(arena, a, ra[i], key, 0)), b->path);
			i++;
		} else if (o > 0) {
			unpaired(arena, d, b, b->line_of[rb[j]], arena_printf(arena, "the row %s", key_text(arena, b, rb[j], key, 1)), a->path);
			j++;
		} else {
			compare_rows(spec, d, a, ra[i], b, rb[j], cols, NULL);
			d->row = d->line == a->line_of[ra[i]] ? key_text(arena, a, ra[i], key, 0) : d->row;
			i++, j++;
		}
	}
}

/* ---- modes ------------------------------------------------------------------------------------ */

typedef struct {          /* one group of modes of a table: the data rows of one --vary value */
	int first, n;         /* rows first .. first + n - 1 */
} Group;

typedef struct {
	const CsvTable *t;
	int freq, damping;    /* column indices */
	int shape;            /* its shape column, when both tables have one; else -1 */
	int check_shape;      /* the shapes are compared (else only used to pair) */
	int n_group_cols;     /* the columns before `mode` */
} ModeTable;

static double cell_value(const CsvTable *t, int r, int c)
{
	double v;
	return number(t->cells[r][c], &v) ? v : NAN;
}

/* The next group of rows from *r on: those whose columns before `mode` are the same text. */
static Group next_group(const ModeTable *m, int r)
{
	Group g = {r, 0};
	while (r + g.n < m->t->n_rows) {
		int same = 1;
		for (int c = 0; c < m->n_group_cols; c++)
			same &= !strcmp(m->t->cells[r][c], m->t->cells[r + g.n][c]);
		if (!same)
			break;
		g.n++;
	}
	return g;
}

/* The rows of group g that are not rigid-body lines (frequency within atol of zero), in
 * order; *zeros counts the others. */
static int moving_rows(Arena *arena, const ModeTable *m, Group g, double atol, int **rows, int *zeros)
{
	*rows = arena_alloc(arena, sizeof(int) * (size_t)(g.n + 1));
	int n = 0;
	for (int k = 0; k < g.n; k++) {
		double f = cell_value(m->t, g.first + k, m->freq);
		if (fabs(f) <= atol)
			++*zeros;
		else
			(*rows)[n++] = g.first + k;
	}
	return n;
}

/* ---- shapes: "rw.bearing:0.909 rw.wheel:0.091", each part's share of the mode (cli_modes.c) */

/* The share of part (name, len) in a shape cell, 0 when it is not listed. */
static double share_of(const char *shape, const char *name, size_t len)
{
	for (const char *p = shape; *p;) {
		const char *colon = strchr(p, ':'), *end = strchr(p, ' ');
		if (!colon)
			return 0;
		if ((size_t)(colon - p) == len && !strncmp(p, name, len))
			return strtod(colon + 1, NULL);
		if (!end)
			return 0;
		p = end + 1;
	}
	return 0;
}

/* How much of two shapes is the same: sum over parts of the smaller share, from 0 (no part
 * in common) to 1 (the same shares); each shape weighted by w (a run of n modes: 1/n each). */
static double overlap(const char *const *a, const char *const *b, int n)
{
	double sum = 0;
	for (int k = 0; k < n; k++)
		for (const char *p = a[k]; *p;) {
			const char *colon = strchr(p, ':'), *end = strchr(p, ' ');
			if (!colon)
				break;
			size_t len = (size_t)(colon - p);
			double in_a = 0, in_b = 0;
			int first = 1;
			for (int j = 0; j < k && first; j++)   /* each part once: at its first mode */
				first = share_of(a[j], p, len) == 0;
			for (int j = 0; j < n && first; j++) {
				in_a += share_of(a[j], p, len);
				in_b += share_of(b[j], p, len);
			}
			sum += fmin(in_a, in_b) / n;
			if (!end)
				break;
			p = end + 1;
		}
	return sum;
}

/* Below this overlap two modes are not the same mode: less than half of each is where the
 * other is. */
#define SHAPE_SAME 0.5

static const char *shape_cell(const ModeTable *m, int r)
{
	return m->shape >= 0 ? m->t->cells[r][m->shape] : "";
}

/* The worst ratio of a pairing of mode rows r (of a) and s (of b): frequency and damping;
 * a pairing of two different shapes comes after every pairing of alike ones. */
static double pair_ratio(const CsvDiffSpec *spec, const ModeTable *ma, int r, const ModeTable *mb, int s)
{
	double rf = ratio_of(spec->rtol, spec->atol, cell_value(ma->t, r, ma->freq), cell_value(mb->t, s, mb->freq));
	double rd = ratio_of(spec->rtol, spec->atol, cell_value(ma->t, r, ma->damping), cell_value(mb->t, s, mb->damping));
	const char *x = shape_cell(ma, r), *y = shape_cell(mb, s);
	double worst = fmax(rf, rd);
	if (*x && *y && overlap(&x, &y, 1) < SHAPE_SAME)
		worst = 1e300 + fmin(worst, 1e300);
	return worst;
}

enum { MAX_CLUSTER = 8 };   /* exhaustive pairing up to 8! = 40320 orders */

typedef struct {
	const CsvDiffSpec *spec;
	const ModeTable *ma, *mb;
	const int *ra, *rb;   /* the cluster's rows */
	int n;
	int order[MAX_CLUSTER], best[MAX_CLUSTER];
	int used[MAX_CLUSTER];
	double best_worst;
} Pairing;

/* Depth-first over the pairings, cutting those already worse than the best found. */
static void search(Pairing *p, int depth, double worst)
{
	if (worst >= p->best_worst)
		return;
	if (depth == p->n) {
		p->best_worst = worst;
		memcpy(p->best, p->order, sizeof p->order);
		return;
	}
	for (int j = 0; j < p->n; j++) {
		if (p->used[j])
			continue;
		p->used[j] = 1;
		p->order[depth] = j;
		search(p, depth + 1, fmax(worst, pair_ratio(p->spec, p->ma, p->ra[depth], p->mb, p->rb[j])));
		p->used[j] = 0;
	}
}

/* rb[0 .. n-1] reordered to the pairing with ra that has the smallest worst cell. */
static void best_pairing(const CsvDiffSpec *spec, const ModeTable *ma, const int *ra, const ModeTable *mb, int *rb, int n)
{
	Pairing p = {spec, ma, mb, ra, rb, n, {0}, {0}, {0}, HUGE_VAL};
	for (int j = 0; j < n; j++)
		p.best[j] = j;
	search(&p, 0, 0.0);
	int copy[MAX_CLUSTER];
	for (int j = 0; j < n; j++)
		copy[j] = rb[p.best[j]];
	memcpy(rb, copy, sizeof(int) * (size_t)n);
}

/* Frequencies of rows r and s of one table near-degenerate: within twice the tolerance. */
static int near(const CsvDiffSpec *spec, const ModeTable *m, int r, int s)
{
	return ratio_of(spec->rtol, spec->atol, cell_value(m->t, r, m->freq), cell_value(m->t, s, m->freq)) <= 2.0;
}

/* Modes close enough that a change of the model may have moved one past the other: paired
 * by shape where the tables have shapes (within SHAPE_WINDOW relative), else when near. */
#define SHAPE_WINDOW 1e-3
static int may_cross(const CsvDiffSpec *spec, const ModeTable *m, int r, int s)
{
	if (near(spec, m, r, s))
		return 1;
	return m->shape >= 0 && ratio_of(SHAPE_WINDOW, 0, cell_value(m->t, r, m->freq), cell_value(m->t, s, m->freq)) <= 1.0;
}

/* A pair of modes (or a run of near-degenerate ones, whose vectors are any basis of their
 * space: their shapes are compared together) whose shapes differ is a differing cell of
 * the shape column. */
static void compare_shapes(Arena *arena, CsvDiff *d, const ModeTable *ma, const int *ra, const ModeTable *mb,
                           const int *rb, int n)
{
	const char **x = arena_alloc(arena, sizeof(char *) * (size_t)n), **y = arena_alloc(arena, sizeof(char *) * (size_t)n);
	for (int k = 0; k < n; k++) {
		x[k] = shape_cell(ma, ra[k]);
		y[k] = shape_cell(mb, rb[k]);
		if (!*x[k] || !*y[k])
			return;   /* a shape not computed (modes --band, a large model): nothing to compare */
	}
	if (overlap(x, y, n) >= SHAPE_SAME)
		return;
	d->bad++;
	d->bad_in_col[ma->shape]++;
	if (!d->text_a) {
		d->text_a = x[0];
		d->text_b = y[0];
		d->text_line = ma->t->line_of[ra[0]];
		d->text_col = ma->shape + 1;
		d->text_row = arena_printf(arena, "mode %s%s", ma->t->cells[ra[0]][ma->n_group_cols], n > 1 ? " and the modes degenerate with it" : "");
	}
}

/* Pairs the moving modes of one group (sorted by frequency in both): by position, each run
 * of modes that may have crossed (in either table) by its best pairing; then compares the
 * pairs' cells and their shapes (a near-degenerate run's together). */
static void pair_group(Arena *arena, const CsvDiffSpec *spec, const ModeTable *ma, const int *ra, const ModeTable *mb,
                       int *rb, int n, const Columns *cols, CsvDiff *d)
{
	for (int i = 0; i < n;) {
		int e = i + 1;
		while (e < n && e - i < MAX_CLUSTER && (may_cross(spec, ma, ra[e - 1], ra[e]) || may_cross(spec, mb, rb[e - 1], rb[e])))
			e++;
		if (e - i > 1)
			best_pairing(spec, ma, ra + i, mb, rb + i, e - i);
		i = e;
	}
	for (int i = 0; i < n; i++) {
		const char *row = arena_printf(arena, "mode %s", ma->t->cells[ra[i]][ma->n_group_cols]);
		compare_rows(spec, d, ma->t, ra[i], mb->t, rb[i], cols, row);
	}
	if (ma->shape < 0 || !ma->check_shape)
		return;
	for (int i = 0; i < n;) {
		int e = i + 1;
		while (e < n && (near(spec, ma, ra[e - 1], ra[e]) || near(spec, mb, rb[e - 1], rb[e])))
			e++;
		compare_shapes(arena, d, ma, ra + i, mb, rb + i, e - i);
		i = e;
	}
}

static const char *group_text(Arena *arena, const ModeTable *m, Group g)
{
	const char *text = "";
	for (int c = 0; c < m->n_group_cols; c++)
		text = arena_printf(arena, "%s%s%s=%s", text, c ? ", " : " at ", m->t->header[c], m->t->cells[g.first][c]);
	return text;
}

/* Modes without a partner: the surplus of the longer list (the lists are paired from the
 * lowest frequency, so a mode missing in the middle shows as a shift, in the worst cell). */
static void surplus(Arena *arena, CsvDiff *d, const ModeTable *m, const int *rows, int from, int to, const char *other)
{
	for (int k = from; k < to; k++)
		unpaired(arena, d, m->t, m->t->line_of[rows[k]],
		         arena_printf(arena, "mode %s (%s Hz)", m->t->cells[rows[k]][m->n_group_cols], m->t->cells[rows[k]][m->freq]),
		         other);
}

/* Groups ga and gb are for the same param values (numbers under the tolerance, text exactly). */
static int same_group(const CsvDiffSpec *spec, const ModeTable *ma, Group ga, const ModeTable *mb, Group gb)
{
	for (int c = 0; c < ma->n_group_cols; c++) {
		const char *x = ma->t->cells[ga.first][c], *y = mb->t->cells[gb.first][c];
		double u, v;
		if (number(x, &u) && number(y, &v) ? !(ratio_of(spec->rtol, spec->atol, u, v) <= 1.0) : strcmp(x, y) != 0)
			return 0;
	}
	return 1;
}

static void by_modes(Arena *arena, const ModeTable *ma, const ModeTable *mb, const CsvDiffSpec *spec, const Columns *cols,
                     CsvDiff *d)
{
	int r = 0, s = 0;
	while (r < ma->t->n_rows || s < mb->t->n_rows) {
		Group ga = next_group(ma, r), gb = next_group(mb, s);
		if (!ga.n || !gb.n) {
			const ModeTable *m = ga.n ? ma : mb;
			Group g = ga.n ? ga : gb;
			structure(arena, d, arena_printf(arena, "%s:%d: error: the modes%s have no partner in '%s'", m->t->path,
			                                 m->t->line_of[g.first], group_text(arena, m, g), (ga.n ? mb : ma)->t->path));
			return;
		}
		if (!same_group(spec, ma, ga, mb, gb)) {
			structure(arena, d, arena_printf(arena, "%s:%d: error: the modes%s have no partner in '%s' (its line %d has the modes%s)",
			                                 ma->t->path, ma->t->line_of[ga.first], group_text(arena, ma, ga), mb->t->path,
			                                 mb->t->line_of[gb.first], group_text(arena, mb, gb)));
			return;
		}
		int *ra, *rb;
		int na = moving_rows(arena, ma, ga, spec->atol, &ra, &d->zeros_a);
		int nb = moving_rows(arena, mb, gb, spec->atol, &rb, &d->zeros_b);
		int n = na < nb ? na : nb;
		pair_group(arena, spec, ma, ra, mb, rb, n, cols, d);
		surplus(arena, d, ma, ra, n, na, mb->t->path);
		surplus(arena, d, mb, rb, n, nb, ma->t->path);
		r += ga.n;
		s += gb.n;
	}
}

/* a and b are mode tables (the columns mode, freq_hz, damping; the same columns before mode). */
static int mode_tables(const CsvTable *a, const CsvTable *b, ModeTable *ma, ModeTable *mb)
{
	int mode = column_index(a, "mode");
	if (mode < 0 || column_index(b, "mode") != mode || column_index(a, "freq_hz") < 0 || column_index(a, "damping") < 0
	    || column_index(b, "freq_hz") < 0 || column_index(b, "damping") < 0)
		return 0;
	for (int c = 0; c < mode; c++)
		if (strcmp(a->header[c], b->header[c]))
			return 0;
	int shape = column_index(a, "shape") >= 0 && column_index(b, "shape") >= 0;
	*ma = (ModeTable){a, column_index(a, "freq_hz"), column_index(a, "damping"), shape ? column_index(a, "shape") : -1, 1, mode};
	*mb = (ModeTable){b, column_index(b, "freq_hz"), column_index(b, "damping"), shape ? column_index(b, "shape") : -1, 1, mode};
	return 1;
}

/* ---- the comparison ---------------------------------------------------------------------------- */

/* A Campbell table's rows are keyed by their tracked identity: the columns up to mode_id. */
static const char *campbell_key(Arena *arena, const CsvTable *a, const CsvTable *b)
{
	int id = column_index(a, "mode_id");
	if (id < 0 || column_index(b, "mode_id") != id)
		return NULL;
	const char *key = "";
	for (int c = 0; c <= id; c++) {
		if (strcmp(a->header[c], b->header[c]))
			return NULL;   /* not the same identity: the headers differ */
		key = arena_printf(arena, "%s%s%s", key, c ? "," : "", a->header[c]);
	}
	return key;
}

static int header_differs(Arena *arena, const CsvTable *a, const CsvTable *b, CsvDiff *d)
{
	if (!strcmp(a->line[0], b->line[0]))
		return 0;
	structure(arena, d, arena_printf(arena, "%s:1: error: the header differs from that of '%s'\n  %s\n  %s", a->path, b->path,
	                                 a->line[0], b->line[0]));
	return 1;
}

/* The mode columns compared: freq_hz and damping (and the shapes, when both tables have
 * them), or those of them that columns names (the shapes pair the modes in any case). */
static int mode_columns(Arena *arena, const CsvTable *a, const CsvTable *b, ModeTable *ma, ModeTable *mb,
                        const char *list, Columns *cols)
{
	if (!list) {
		columns_alloc(arena, cols, 2);
		add_column(cols, ma->freq, mb->freq, "freq_hz");
		add_column(cols, ma->damping, mb->damping, "damping");
		return 0;
	}
	Columns named;
	if (named_columns(arena, a, b, list, "--columns", &named))
		return -1;
	int shape = 0;
	columns_alloc(arena, cols, named.n);
	for (int k = 0; k < named.n; k++)
		if (!strcmp(named.name[k], "shape"))
			shape = 1;
		else if (!strcmp(named.name[k], "freq_hz") || !strcmp(named.name[k], "damping"))
			add_column(cols, named.ia[k], named.ib[k], named.name[k]);
		else {
			diag_line(stderr, "portnet: error: --columns %s: mode tables are compared on freq_hz, damping and shape, not '%s'",
			        list, named.name[k]);
			return -1;
		}
	ma->check_shape = mb->check_shape = shape;
	return 0;
}

int csvdiff_compare(Arena *arena, const CsvTable *a, const CsvTable *b, const CsvDiffSpec *spec, CsvDiff *d)
{
	memset(d, 0, sizeof *d);
	if (check_shape(arena, a, d) || check_shape(arena, b, d))
		return 0;
	d->n_cols = a->n_cols;
	d->bad_in_col = arena_alloc(arena, sizeof *d->bad_in_col * (size_t)(a->n_cols + 1));
	memset(d->bad_in_col, 0, sizeof *d->bad_in_col * (size_t)(a->n_cols + 1));
	d->col_name = (const char *const *)a->header;
	Columns cols, key;
	ModeTable ma, mb;
	const char *key_list = spec->key ? spec->key : campbell_key(arena, a, b);
	if (!spec->key && mode_tables(a, b, &ma, &mb)) {
		d->how = CSVDIFF_MODES;
		if (mode_columns(arena, a, b, &ma, &mb, spec->columns, &cols))
			return -1;
		by_modes(arena, &ma, &mb, spec, &cols, d);
		return 0;
	}
	if (key_list && named_columns(arena, a, b, key_list, "--key", &key))
		return -1;
	if (spec->columns && named_columns(arena, a, b, spec->columns, "--columns", &cols))
		return -1;
	if (!spec->columns && header_differs(arena, a, b, d))
		return 0;
	if (!spec->columns)
		all_columns(arena, a, &cols);   /* the keys too: they agree within the tolerance */
	d->how = key_list ? CSVDIFF_KEYED : CSVDIFF_ROWS;
	if (key_list)
		by_key(arena, a, b, spec, &key, &cols, d);
	else
		by_rows(arena, a, b, spec, &cols, d);
	return 0;
}

const char *csvdiff_columns_text(Arena *arena, const CsvDiff *d)
{
	const char *text = NULL;
	for (int c = 0; c < d->n_cols; c++)
		if (d->bad_in_col[c])
			text = arena_printf(arena, "%s%s%s %ld", text ? text : "", text ? ", " : "", d->col_name[c], d->bad_in_col[c]);
	return text;
}

int csvdiff_failed(const CsvDiff *d)
{
	return d->structure || d->bad || d->unpaired;
}

const char *csvdiff_worst_text(Arena *arena, const CsvDiff *d, const char *here, const char *there)
{
	if (!d->line)
		return NULL;
	return arena_printf(arena, "line %d, column %d (%s)%s%s: %.12e %s, %.12e in %s (line %d): |diff| %.3g, %.3g of the tolerance",
	                    d->line, d->col, d->name, d->row ? ", " : "", d->row ? d->row : "", d->a, here, d->b, there,
	                    d->line_b, fabs(d->a - d->b), d->worst);
}
