/* diag.h — the only place that prints diagnostics.
 *
 *   file:line:col: error: message
 *      12 | connect bearing.P -- plate.P3;
 *         |                      ^~~~~~~~
 *
 * The Diag keeps the text of every source file it was given (diag_add_source) so it can
 * quote the line; it counts errors so a pass can finish and the caller can stop after it.
 * Output goes to the FILE* given at init (stderr in the CLI, a memory stream in tests). */
#ifndef PORTNET_DIAG_H
#define PORTNET_DIAG_H

#include <stdio.h>

typedef struct {
	const char *file;   /* the path as given or as resolved from an include; NULL: no location */
	int line, col;      /* 1-based */
	int len;            /* characters to underline (at least 1 is drawn) */
} Loc;

typedef struct DiagSource DiagSource;
typedef struct {
	FILE *out;
	int errors, warnings;
	int max_errors;      /* stop printing after this many (a final note says so); 0: no limit */
	DiagSource *sources;
	int muted;           /* the last error or warning was not printed, so neither are its notes */
	unsigned long long *warned;   /* hashes of the warnings printed: a pass run again (once per
	                               * --vary value) does not repeat them */
	int n_warned, cap_warned;
	/* How the run treats uncertain params (docs/LANGUAGE.md, Uncertain parameters): */
	int nominal_only;    /* --nominal: resolve fixes every one at its nominal value, silently */
	int uses_ranges;     /* the command analyses the ranges (worst, --lfr): no warning that
	                        the nominal model is analysed */
	int nominal_warned;  /* that warning was given: once per run, whatever --vary resolves again */
} Diag;

void diag_init(Diag *diag, FILE *out);
void diag_free(Diag *diag);
/* Registers a file's text (copied) so that its lines can be quoted. */
void diag_add_source(Diag *diag, const char *file, const char *text, size_t len);
/* The name of the i-th source registered (newest first, each name once), NULL past the last: the files the
 * run has read (the output guard, outfile.h, refuses to write over them). */
const char *diag_source_file(const Diag *diag, int i);

void diag_error(Diag *diag, const Loc *loc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* A warning identical to one already printed (same place, same text) is neither printed nor
 * counted again, nor are its notes. */
void diag_warning(Diag *diag, const Loc *loc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* A note attached to the previous diagnostic (e.g. "'body plate' opened here"). */
void diag_note(Diag *diag, const Loc *loc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Levenshtein-nearest of candidates[0..n-1] to name, or NULL if none is close enough
 * (distance <= max(1, len/3)). For "did you mean 'X'?" suggestions. */
const char *diag_nearest(const char *name, const char *const *candidates, int n);
/* text as diagnostics show it, into buf (size bytes, cut to fit): control bytes, bytes that
 * are not UTF-8, C1 and bidi controls as escapes (\x1b, \u202e), a tab as \t. For a file
 * name or an option text that the command line prints outside a diagnostic. Returns buf. */
const char *diag_visible(char *buf, size_t size, const char *text);
/* One line outside a diagnostic (the command line's own messages): fmt formatted, shown as
 * diag_visible shows text (cut at 1 KB), then a newline; fmt itself has no newline. */
void diag_line(FILE *out, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif
