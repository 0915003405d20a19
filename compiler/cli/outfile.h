/* outfile.h — output files written whole or not at all: the text goes to a temporary file
 * in the same folder, renamed into place by outfile_commit; outfile_abort (or a failed
 * commit) removes it, so a failing run leaves the previous output untouched.
 * The path "-" (or NULL) is standard output; a path that is not a regular file (/dev/null,
 * /dev/full, a pipe) is written in place, since renaming over it would replace the device. */
#ifndef PORTNET_OUTFILE_H
#define PORTNET_OUTFILE_H

#include <stdio.h>

typedef struct {
	FILE *fp;
	const char *path;      /* final path, NULL for stdout */
	char tmp[4096];
	int direct;            /* writing straight to a device or pipe */
} OutFile;

/* Returns 0, or -1 with a message printed to stderr. */
int outfile_open(OutFile *out, const char *path);
/* Flushes, checks for write errors (a full disk), renames. Returns 0, or -1 with a message. */
int outfile_commit(OutFile *out);
void outfile_abort(OutFile *out);

/* A scratch file for reading and writing, in $TMPDIR (or /tmp), with no name: removed when
 * closed or when the process ends, even by SIGKILL. NULL on failure (errno set). */
FILE *outfile_scratch(void);

#endif
