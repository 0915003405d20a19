/* outfile.c — see outfile.h. */
#define _XOPEN_SOURCE 700 /* mkstemp, fdopen */
#include "outfile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int outfile_open(OutFile *out, const char *path)
{
	memset(out, 0, sizeof *out);
	if (!path || !strcmp(path, "-")) {
		out->fp = stdout;
		return 0;
	}
	struct stat st;
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
		/* a device or a pipe (/dev/null, /dev/full, a FIFO): written in place, never replaced */
		out->fp = fopen(path, "w");
		if (!out->fp) {
			fprintf(stderr, "portnet: error: cannot write '%s': %s\n", path, strerror(errno));
			return -1;
		}
		out->path = path;
		out->direct = 1;
		return 0;
	}
	out->path = path;
	if (snprintf(out->tmp, sizeof out->tmp, "%s.tmp.XXXXXX", path) >= (int)sizeof out->tmp) {
		fprintf(stderr, "portnet: error: output path too long: %s\n", path);
		return -1;
	}
	int fd = mkstemp(out->tmp);
	/* mkstemp makes the file 0600; an output is an ordinary file: 0666 less the umask */
	mode_t mask = umask(0);
	umask(mask);
	if (fd >= 0)
		fchmod(fd, 0666 & ~mask);
	if (fd < 0 || !(out->fp = fdopen(fd, "w"))) {
		fprintf(stderr, "portnet: error: cannot write '%s': %s\n", path, strerror(errno));
		if (fd >= 0) {
			close(fd);
			unlink(out->tmp);
		}
		return -1;
	}
	return 0;
}

int outfile_commit(OutFile *out)
{
	if (!out->path) {
		if (fflush(stdout) || ferror(stdout)) {
			fprintf(stderr, "portnet: error: writing standard output failed: %s\n", strerror(errno));
			return -1;
		}
		return 0;
	}
	int failed = fflush(out->fp) != 0 || ferror(out->fp);
	int saved = errno;
	failed |= fclose(out->fp) != 0;
	out->fp = NULL;
	if (out->direct) {
		if (failed)
			fprintf(stderr, "portnet: error: writing '%s' failed: %s\n", out->path, strerror(saved));
		return failed ? -1 : 0;
	}
	if (failed || rename(out->tmp, out->path)) {
		fprintf(stderr, "portnet: error: writing '%s' failed: %s\n", out->path, strerror(failed ? saved : errno));
		unlink(out->tmp);
		return -1;
	}
	return 0;
}

FILE *outfile_scratch(void)
{
	const char *dir = getenv("TMPDIR") && *getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
	char path[4096];
	if (snprintf(path, sizeof path, "%s/portnet.XXXXXX", dir) >= (int)sizeof path)
		return NULL;
	int fd = mkstemp(path);
	if (fd < 0)
		return NULL;
	unlink(path);   /* nameless from here on: gone when closed, however the process ends */
	FILE *fp = fdopen(fd, "w+");
	if (!fp)
		close(fd);
	return fp;
}

void outfile_abort(OutFile *out)
{
	if (!out->path || !out->fp)
		return;
	fclose(out->fp);
	out->fp = NULL;
	if (!out->direct)
		unlink(out->tmp);
}
