/* outfile.h — every file portnet writes, written whole or not at all, and never over an input.
 *
 * The text goes to a temporary file in the same folder, renamed into place by outfile_commit;
 * outfile_abort (or a failed commit) removes it, so a failing run leaves the previous output
 * untouched. Where the kernel offers it (Linux O_TMPFILE) the temporary has no name until
 * the commit, so not even SIGKILL leaves it behind; otherwise (and for the instant between
 * giving it a name and the rename) it is named, and removed by a handler of SIGINT, SIGTERM,
 * SIGHUP, SIGQUIT and SIGPIPE. Only SIGKILL (or a crash) in that instant, or with a named
 * temporary, leaves a file "PATH.tmp.*" behind. The environment variable PORTNET_NAMED_TEMPS
 * (any value) makes every temporary named, so that tests reach that path on any filesystem.
 *
 * The path "-" (or NULL) is standard output. A symbolic link is followed: the file it leads
 * to is replaced, and the link stays. A character device (/dev/null, /dev/full) is
 * written in place, as is a FIFO that a process is reading (a FIFO nobody reads would block
 * forever: refused); a directory, a block device or a socket is refused.
 *
 * The output guard: before anything is written, every output the run has named (outfile_name)
 * and the one being opened are checked against the run's inputs, which are the files the
 * run's Diag has read (the netlist and everything it includes: parse_file registers each
 * with the Diag to quote it). An output that is an input (the same file: st_dev and st_ino,
 * so symbolic and hard links are seen through), or an existing file without write permission,
 * is refused with a message at the place that named it (the option, or the netlist field's
 * file:line:col). One run per process: the guard and the list of temporaries are static. */
#ifndef PORTNET_OUTFILE_H
#define PORTNET_OUTFILE_H

#include <stdio.h>

#include "diag.h"

typedef struct {
	FILE *fp;
	const char *path;      /* final path as given, NULL for stdout */
	char target[4096];     /* the file replaced: path, or where its symbolic link leads */
	char tmp[4096 + 64];   /* the temporary's name (target + ".tmp.PID.N"), once it has one */
	int direct;            /* writing straight to a device or a pipe */
	int nameless;          /* an O_TMPFILE: linked to tmp only at the commit */
	int slot;              /* its entry in the list the signal handler removes, or -1 */
	int held;              /* standard output held in a scratch file until the commit */
} OutFile;

/* Begins a run: its Diag's files are the inputs, refusals at a netlist field go through it,
 * and the outputs named by an earlier run in the process are forgotten. */
void outfile_guard(Diag *diag);
/* Says where an output path was named: an option ("-o", "--plot") or a netlist field (loc);
 * the guard's messages point there. path NULL or "-" is ignored. */
void outfile_name(const char *path, const char *option, const Loc *loc);
/* Checks every output named so far against the inputs. Returns 0, or -1 after a message. */
int outfile_check_named(void);

/* Returns 0, or -1 with a message printed to stderr (the guard's refusals included). */
int outfile_open(OutFile *out, const char *path);
/* As outfile_open, but standard output too is written whole or not at all: for a writer that
 * streams its rows as it computes them (and may still fail), the text goes to a scratch file
 * (outfile_scratch) that outfile_commit copies to standard output. */
int outfile_open_held(OutFile *out, const char *path);
/* Flushes, checks for write errors (a full disk), renames. Returns 0, or -1 with a message. */
int outfile_commit(OutFile *out);
void outfile_abort(OutFile *out);

/* A scratch file for reading and writing, in $TMPDIR (or /tmp), with no name: removed when
 * closed or when the process ends, even by SIGKILL. NULL on failure (errno set). */
FILE *outfile_scratch(void);

#endif
