/* outfile.c — see outfile.h. */
#define _GNU_SOURCE /* O_TMPFILE, AT_EMPTY_PATH; where they are missing, the named temporary serves */
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- the guard ----------------------------------------------------------------------------- */

enum { MAX_NAMED = 256 };

typedef struct {
	const char *path;
	const char *option;    /* "-o", "--plot", or the field ("output", "plot") */
	Loc loc;               /* the field's value; loc.file NULL for an option */
	int reported;
} Named;

static Diag *run_diag;
static int n_named;
static Named named[MAX_NAMED];

void outfile_guard(Diag *diag)
{
	run_diag = diag;
	n_named = 0;   /* a new run: the names of an earlier one (fuzz/fuzz_cli.c) are gone */
}

static Named *named_for(const char *path)
{
	for (int i = 0; i < n_named; i++)
		if (!strcmp(named[i].path, path))
			return &named[i];
	return NULL;
}

void outfile_name(const char *path, const char *option, const Loc *loc)
{
	if (!path || !strcmp(path, "-") || named_for(path) || n_named == MAX_NAMED)
		return;   /* the first naming is the one the messages point at */
	named[n_named++] = (Named){path, option, loc ? *loc : (Loc){0}, 0};
}

/* The input of the run that path is (the same file), or NULL. */
static const char *input_at(const struct stat *out)
{
	const char *file;
	for (int i = 0; run_diag && (file = diag_source_file(run_diag, i)); i++) {
		struct stat in;
		if (stat(file, &in) == 0 && in.st_dev == out->st_dev && in.st_ino == out->st_ino)
			return file;
	}
	return NULL;
}

static void refuse(Named *where, const char *path, const char *why)
{
	if (where && where->reported)
		return;
	if (where)
		where->reported = 1;
	if (where && where->loc.file)
		diag_error(run_diag, &where->loc, "%s '%s' %s", where->option, path, why);
	else
		diag_line(stderr, "portnet: error: %s%s'%s' %s", where ? where->option : "", where ? " " : "", path, why);
}

/* 0 when path may be written; -1 after a message at the place that named it. */
static int check(const char *path)
{
	struct stat st;
	if (stat(path, &st))
		return 0;   /* a new file cannot be an input */
	const char *input = input_at(&st);
	char why[8300];
	if (input && !strcmp(input, path))
		snprintf(why, sizeof why, "is an input of this run (the netlist or a file it includes): refusing to replace it");
	else if (input)
		snprintf(why, sizeof why, "is the same file as '%s', an input of this run: refusing to replace it", input);
	else if (S_ISREG(st.st_mode) && (!(st.st_mode & 0222) || access(path, W_OK)))
		snprintf(why, sizeof why, "is write-protected: refusing to replace it");
	else
		return 0;
	refuse(named_for(path), path, why);
	return -1;
}

int outfile_check_named(void)
{
	int status = 0;
	for (int i = 0; i < n_named; i++)
		status |= check(named[i].path);
	return status;
}

/* ---- temporaries a signal must not leave behind -------------------------------------------- */

enum { MAX_TEMPS = 16 };
static char temp_path[MAX_TEMPS][4096];
static volatile sig_atomic_t temp_used[MAX_TEMPS];

/* Async-signal-safe: unlink and raise only. SA_RESETHAND restored the default action, which
 * the raised signal then takes (the exit status says the signal, as without the handler). */
static void on_signal(int sig)
{
	for (int i = 0; i < MAX_TEMPS; i++)
		if (temp_used[i])
			unlink(temp_path[i]);
	raise(sig);
}

static void install_handlers(void)
{
	static int done;
	static const int signals[] = {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGPIPE};
	if (done)
		return;
	done = 1;
	for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++) {
		struct sigaction old, sa;
		if (sigaction(signals[i], NULL, &old) || old.sa_handler != SIG_DFL)
			continue;   /* ignored (nohup) or handled by someone else: left alone */
		memset(&sa, 0, sizeof sa);
		sa.sa_handler = on_signal;
		sa.sa_flags = SA_RESETHAND;
		sigfillset(&sa.sa_mask);
		sigaction(signals[i], &sa, NULL);
	}
}

/* Signals are held while a temporary is created and listed, so none can come between. */
static void hold_signals(sigset_t *old)
{
	sigset_t all;
	sigfillset(&all);
	pthread_sigmask(SIG_BLOCK, &all, old);
}

static void release_signals(const sigset_t *old)
{
	pthread_sigmask(SIG_SETMASK, old, NULL);
}

/* Lists path (signals held by the caller); returns its slot, -1 when the list is full. */
static int temp_add(const char *path)
{
	install_handlers();
	for (int i = 0; i < MAX_TEMPS; i++)
		if (!temp_used[i] && strlen(path) < sizeof temp_path[i]) {
			strcpy(temp_path[i], path);
			temp_used[i] = 1;
			return i;
		}
	return -1;
}

static void temp_remove(OutFile *out)
{
	if (out->slot >= 0)
		temp_used[out->slot] = 0;
	out->slot = -1;
}

/* ---- opening ------------------------------------------------------------------------------- */

static int cannot(const char *path, const char *why)
{
	diag_line(stderr, "portnet: error: cannot write '%s': %s", path, why);
	return -1;
}

/* A device or a pipe, written in place: O_NONBLOCK so that a FIFO nobody reads fails (ENXIO)
 * instead of blocking, then blocking writes as usual. Returns 1 when path turned out to be a
 * regular file after all (replaced since the stat): the caller takes the atomic path. */
static int open_direct(OutFile *out, const char *path, const struct stat *st)
{
	if (S_ISDIR(st->st_mode) || S_ISBLK(st->st_mode) || S_ISSOCK(st->st_mode))
		return cannot(path, S_ISDIR(st->st_mode) ? "it is a directory" : S_ISBLK(st->st_mode)
		                    ? "it is a block device (portnet writes files, character devices and pipes)"
		                    : "it is a socket");
	int fd = open(path, O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
	if (fd < 0)
		return cannot(path, errno == ENXIO && S_ISFIFO(st->st_mode)
		                    ? "it is a FIFO that no process is reading (portnet does not wait for one)" : strerror(errno));
	struct stat now;
	int flags = fcntl(fd, F_GETFL);
	if (fstat(fd, &now) || S_ISREG(now.st_mode) || flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK)) {
		int regular = S_ISREG(now.st_mode);
		close(fd);
		return regular ? 1 : cannot(path, strerror(errno));
	}
	if (!(out->fp = fdopen(fd, "w"))) {
		close(fd);
		return cannot(path, strerror(errno));
	}
	out->path = path;
	out->direct = 1;
	return 0;
}

/* The folder path is in ("." for a bare name), into buf. */
static const char *folder_of(char *buf, size_t size, const char *path)
{
	const char *slash = strrchr(path, '/');
	if (!slash)
		return ".";
	size_t n = slash == path ? 1 : (size_t)(slash - path);
	if (n >= size)
		return NULL;
	memcpy(buf, path, n);
	buf[n] = '\0';
	return buf;
}

/* An unnamed file in path's folder (O_TMPFILE), or -1 where the kernel or filesystem has none. */
static int open_nameless(const char *path)
{
#ifdef O_TMPFILE
	if (getenv("PORTNET_NAMED_TEMPS"))
		return -1;   /* the tests reach the named temporaries and the signal handler this way */
	char buf[4096];
	const char *dir = folder_of(buf, sizeof buf, path);
	return dir ? open(dir, O_TMPFILE | O_RDWR | O_CLOEXEC, 0666) : -1;   /* 0666 less the umask */
#else
	(void)path;
	return -1;
#endif
}

/* A named temporary PATH.tmp.XXXXXX, listed for the signal handler. */
static int open_named(OutFile *out, const char *path)
{
	if (snprintf(out->tmp, sizeof out->tmp, "%s.tmp.XXXXXX", path) >= (int)sizeof out->tmp)
		return -1;
	sigset_t old;
	hold_signals(&old);
	int fd = mkstemp(out->tmp);
	if (fd >= 0)
		out->slot = temp_add(out->tmp);
	else
		out->tmp[0] = '\0';
	release_signals(&old);
	if (fd < 0)
		return -1;
	/* mkstemp makes the file 0600; an output is an ordinary file: 0666 less the umask */
	mode_t mask = umask(0);
	umask(mask);
	fchmod(fd, 0666 & ~mask);
	return fd;
}

int outfile_open(OutFile *out, const char *path)
{
	memset(out, 0, sizeof *out);
	out->slot = -1;
	if (!path || !strcmp(path, "-")) {
		out->fp = stdout;
		return 0;
	}
	if (outfile_check_named() || check(path))
		return -1;
	struct stat st;
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
		int status = open_direct(out, path, &st);
		if (status <= 0)
			return status;
	}
	/* through a symbolic link, the file it leads to is replaced, not the link (-o /dev/stdout
	 * with standard output redirected to a file replaces that file, not the link in /dev) */
	struct stat lst;
	char *real = lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode) ? realpath(path, NULL) : NULL;
	snprintf(out->target, sizeof out->target, "%s", real ? real : path);
	int too_long = strlen(real ? real : path) >= sizeof out->target;
	free(real);
	if (too_long)
		return cannot(path, "the path is too long");
	out->path = path;
	int fd = open_nameless(out->target);
	out->nameless = fd >= 0;
	if (fd < 0)
		fd = open_named(out, out->target);
	if (fd < 0 || !(out->fp = fdopen(fd, "w"))) {
		int saved = errno;
		if (fd >= 0)
			close(fd);
		if (out->tmp[0])
			unlink(out->tmp);
		temp_remove(out);
		return cannot(path, strerror(saved));
	}
	return 0;
}

int outfile_open_held(OutFile *out, const char *path)
{
	if (path && strcmp(path, "-"))
		return outfile_open(out, path);
	memset(out, 0, sizeof *out);
	out->slot = -1;
	if (!(out->fp = outfile_scratch())) {
		fprintf(stderr, "portnet: error: cannot make a scratch file for standard output: %s\n", strerror(errno));
		return -1;
	}
	out->held = 1;
	return 0;
}

/* ---- committing ---------------------------------------------------------------------------- */

/* The held text (a scratch file) copied to standard output, the scratch file closed. */
static int release_held(OutFile *out)
{
	int failed = fflush(out->fp) || ferror(out->fp) || fseek(out->fp, 0, SEEK_SET);
	char buf[1 << 16];
	size_t n;
	while (!failed && (n = fread(buf, 1, sizeof buf, out->fp)) > 0)
		failed = fwrite(buf, 1, n, stdout) != n;
	failed |= ferror(out->fp);
	fclose(out->fp);
	out->fp = NULL;
	return failed ? -1 : 0;
}

/* Copies the nameless file fd into a named temporary (where it cannot be linked: no /proc). */
static int copy_to_named(OutFile *out, int fd)
{
	int to = open_named(out, out->target);
	if (to < 0)
		return -1;
	char buf[1 << 16];
	ssize_t n;
	off_t at = 0;
	while ((n = pread(fd, buf, sizeof buf, at)) > 0) {
		for (ssize_t done = 0, w; done < n; done += w)
			if ((w = write(to, buf + done, (size_t)(n - done))) < 0)
				n = -1;
		if (n < 0)
			break;
		at += n;
	}
	return close(to) || n < 0 ? -1 : 0;
}

/* Gives the nameless file a temporary name next to the destination (listed for the signal
 * handler), ready for the rename. */
static int name_nameless(OutFile *out, int fd)
{
	static unsigned counter;
	char proc[64];
	snprintf(proc, sizeof proc, "/proc/self/fd/%d", fd);
	for (int attempt = 0; attempt < 100; attempt++) {
		snprintf(out->tmp, sizeof out->tmp, "%s.tmp.%ld.%u", out->target, (long)getpid(), counter++);
		sigset_t old;
		hold_signals(&old);
		out->slot = temp_add(out->tmp);
		int linked = linkat(fd, "", AT_FDCWD, out->tmp, AT_EMPTY_PATH) == 0
		             || (errno != EEXIST && linkat(AT_FDCWD, proc, AT_FDCWD, out->tmp, AT_SYMLINK_FOLLOW) == 0);
		int saved = errno;
		if (!linked) {
			temp_remove(out);
			out->tmp[0] = '\0';
		}
		release_signals(&old);
		if (linked)
			return 0;
		if (saved != EEXIST)
			return copy_to_named(out, fd);
	}
	return -1;
}

int outfile_commit(OutFile *out)
{
	if (!out->path) {
		if ((out->held && release_held(out)) || fflush(stdout) || ferror(stdout)) {
			diag_line(stderr, "portnet: error: writing standard output failed: %s", strerror(errno));
			return -1;
		}
		return 0;
	}
	int failed = fflush(out->fp) != 0 || ferror(out->fp);
	int saved = errno;
	if (!failed && out->nameless && name_nameless(out, fileno(out->fp))) {
		failed = 1;
		saved = errno;
	}
	failed |= fclose(out->fp) != 0;
	out->fp = NULL;
	if (out->direct) {
		if (failed)
			diag_line(stderr, "portnet: error: writing '%s' failed: %s", out->path, strerror(saved));
		return failed ? -1 : 0;
	}
	if (failed || rename(out->tmp, out->target)) {
		diag_line(stderr, "portnet: error: writing '%s' failed: %s", out->path, strerror(failed ? saved : errno));
		if (out->tmp[0])
			unlink(out->tmp);
		temp_remove(out);
		return -1;
	}
	temp_remove(out);
	return 0;
}

void outfile_abort(OutFile *out)
{
	if (out->held && out->fp) {
		fclose(out->fp);
		out->fp = NULL;
	}
	if (!out->path || !out->fp)
		return;
	fclose(out->fp);
	out->fp = NULL;
	if (!out->direct && out->tmp[0])
		unlink(out->tmp);
	temp_remove(out);
}

FILE *outfile_scratch(void)
{
	const char *dir = getenv("TMPDIR") && *getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
	char path[4096];
	if (snprintf(path, sizeof path, "%s/portnet.XXXXXX", dir) >= (int)sizeof path)
		return NULL;
	sigset_t old;
	hold_signals(&old);   /* no signal between the file's creation and its unlinking */
	int fd = mkstemp(path);
	if (fd >= 0)
		unlink(path);
	release_signals(&old);
	if (fd < 0)
		return NULL;
	FILE *fp = fdopen(fd, "w+");
	if (!fp)
		close(fd);
	return fp;
}
