/* csvdiff.h — two CSV tables compared under a tolerance (csvdiff.c): the one comparison that
 * `portnet compare` and `portnet test` both run.
 *
 * A cell that reads as a number in both tables passes when
 *     |a − b| <= atol + rtol · max(|a|, |b|)
 * (symmetric); NaN equals NaN in the same cell, but no number; any other cell must be the same
 * text. How rows are paired depends on the table:
 *   - rows: line by line (the headers equal, the same number of lines);
 *   - keyed: by the values of the key columns (spec key, or a Campbell table's tracked identity,
 *     its columns up to mode_id): numbers of a key agree under the tolerance, text exactly.
 *     A row without a partner, or two rows of one key, fails;
 *   - modes: a table with the columns mode, freq_hz and damping (portnet modes --format csv;
 *     the columns before `mode` are the values of a --vary, one group of modes per value) is
 *     compared as modes: lines at zero frequency (within atol) are rigid-body lines, counted
 *     but not compared (their number changes with the orientation of the model); the others
 *     are paired by frequency and shape: within a run of modes that may have crossed (near-
 *     degenerate, within twice the tolerance of each other; or, where both tables have a
 *     shape column, within 1e-3 relative) by the pairing with the smallest worst cell among
 *     those that pair alike shapes, so their order does not matter. freq_hz and damping are
 *     compared as numbers; the shapes (each element's share of the mode, cli_modes.c) must
 *     overlap by at least half (sum over elements of the smaller share >= 0.5), those of a
 *     near-degenerate run together (its vectors are any basis of its space); the dominant
 *     states name coordinates (they change with a rotation), cond is a property of the
 *     algorithm: neither is compared. A table without the shape column (an older golden) is
 *     paired by frequency alone.
 * Without columns every column is compared and the headers must be equal; with columns
 * ("a,b") only those, found by name in each table. Everything lives in the caller's arena. */
#ifndef PORTNET_CSVDIFF_H
#define PORTNET_CSVDIFF_H

#include "arena.h"

typedef struct {
	const char *path;
	int n_lines;          /* the header included */
	char **line;          /* each line as read, without its end of line */
	int n_cols;
	char **header;        /* the cells of line 1 */
	int n_rows;           /* data rows: lines 2 .. n_lines */
	char ***cells;        /* cells[r][c], r a data row */
	int *n_cells;         /* cells in each data row */
	int *line_of;         /* the file line (1-based) of each data row */
} CsvTable;

/* Reads path (a regular file) into *t. Returns 0, or -1 after a message on stderr. */
int csvdiff_read(Arena *arena, const char *path, CsvTable *t);
/* Keeps data rows 0, every, 2 every, ... (a thinned golden of a long sweep). every >= 1. */
void csvdiff_thin(CsvTable *t, int every);
/* The table as CSV text again (after csvdiff_thin, what a thinned golden holds). */
char *csvdiff_text(Arena *arena, const CsvTable *t);

typedef struct {
	double rtol, atol;
	const char *key;        /* "Omega,freq_hz": rows paired by these columns; NULL: by kind */
	const char *columns;    /* "sigma_1,sigma_2": only these compared; NULL: all */
} CsvDiffSpec;

typedef enum { CSVDIFF_ROWS, CSVDIFF_KEYED, CSVDIFF_MODES } CsvDiffHow;

typedef struct {
	CsvDiffHow how;
	long numbers;             /* numeric cells compared */
	long bad;                 /* cells that differ (numbers and text) */
	long nans;                /* NaN in both at the same place (equal) */
	long unpaired;            /* rows (or modes) of either table without a partner */
	int zeros_a, zeros_b;     /* modes: rigid-body lines left out */
	char *structure;          /* what makes the tables incomparable (a header, a line count):
	                             NULL when there is nothing of the kind */
	char *unpaired_text;      /* the first rows without a partner, or NULL */
	/* the worst numeric cell (largest |a − b| / tolerance); line 0: none compared */
	double worst, a, b;
	int line, line_b, col;    /* file lines in a and b, column in a (1-based) */
	const char *name;         /* its column */
	const char *row;          /* keyed: the key's values; modes: "mode N"; else NULL */
	const char *text_a, *text_b;   /* the first text cell that differs */
	int text_line, text_col;
	const char *text_row;     /* modes: "mode N" for a shape; else NULL */
	int n_cols;               /* the columns of a, and how many cells of each differ */
	long *bad_in_col;
	const char *const *col_name;
} CsvDiff;

/* Compares a with b under spec into *d. Returns 0 (d says whether they agree), or -1 after a
 * message when the spec cannot apply (a column or key the tables do not have). */
int csvdiff_compare(Arena *arena, const CsvTable *a, const CsvTable *b, const CsvDiffSpec *spec, CsvDiff *d);
/* "sigma_1 80, sigma_2 87": the columns where cells differ and how many, or NULL. */
const char *csvdiff_columns_text(Arena *arena, const CsvDiff *d);
/* 1 when d records any difference. */
int csvdiff_failed(const CsvDiff *d);
/* "line 12, column 3 (freq_hz), mode 4: 1.2e+02 here, 1.2e+02 in B: |diff| 3e-07, 12 of the
 * tolerance" for the worst cell, or NULL when no number was compared. */
const char *csvdiff_worst_text(Arena *arena, const CsvDiff *d, const char *here, const char *there);

#endif
