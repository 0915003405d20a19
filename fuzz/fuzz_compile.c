/* fuzz_compile.c — libFuzzer target over the whole front end: netlist text -> parse -> resolve
 * -> causality -> assemble (compile_file), the path every portnet command takes.
 *
 * resolve_file reads a file (includes are relative to it), so each input is written to
 * WORKDIR/fuzz.pn, where WORKDIR is portnet-fuzz.PID under $TMPDIR (/dev/shm if it exists),
 * holding copies of the .pn files of netlists/: an input that includes "rwa_module.pn" reaches
 * the real modules. libFuzzer's fork-mode workers end with _Exit, so atexit is not enough: each
 * process also removes the folders of processes that no longer exist.
 * Leading lines "#--param NAME=VALUE" (a comment to the parser) become command-line overrides,
 * so the --param path is fuzzed too (fuzz/seeds.sh writes them from tests/errors/ .cmd files).
 * Diagnostics go to /dev/null: formatting them is exercised, printing is not.
 *
 * Everything is freed per input (arena, diag, model) so LeakSanitizer sees real leaks.
 * Build and run: make fuzz (docs/TESTING.md). Reproduce a crash: build/fuzz/fuzz_compile FILE. */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "arena.h"
#include "compile.h"
#include "diag.h"

enum { MAX_OVERRIDES = 4, OVERRIDE_TEXT = 256 };

static char workdir[4096];
static char input_path[4200];
static FILE *devnull;

static void remove_dir(const char *dir)
{
	DIR *d = opendir(dir);
	if (!d)
		return;
	struct dirent *de;
	char path[4400];
	while ((de = readdir(d)))
		if (de->d_name[0] != '.') {
			snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
			unlink(path);
		}
	closedir(d);
	rmdir(dir);
}

static void remove_workdir(void) { remove_dir(workdir); }

/* Folders portnet-fuzz.PID in tmp whose process is gone. */
static void remove_stale(const char *tmp)
{
	DIR *d = opendir(tmp);
	if (!d)
		return;
	struct dirent *de;
	char path[4400];
	while ((de = readdir(d))) {
		char *end;
		if (strncmp(de->d_name, "portnet-fuzz.", 13))
			continue;
		long pid = strtol(de->d_name + 13, &end, 10);
		if (*end || pid <= 0 || kill((pid_t)pid, 0) == 0 || errno != ESRCH)
			continue;
		snprintf(path, sizeof path, "%s/%s", tmp, de->d_name);
		remove_dir(path);
	}
	closedir(d);
}

static void copy_file(const char *from, const char *to)
{
	FILE *in = fopen(from, "rb"), *out = in ? fopen(to, "wb") : NULL;
	char buf[8192];
	size_t n;
	while (out && (n = fread(buf, 1, sizeof buf, in)) > 0)
		fwrite(buf, 1, n, out);
	if (out)
		fclose(out);
	if (in)
		fclose(in);
}

/* Copies the example netlists so that includes in the inputs find them. PORTNET_NETLISTS
 * overrides the folder (default: netlists, relative to where make runs). */
static void copy_netlists(void)
{
	const char *dir = getenv("PORTNET_NETLISTS");
	if (!dir)
		dir = "netlists";
	DIR *d = opendir(dir);
	if (!d)
		return;
	struct dirent *de;
	char from[4400], to[4400];
	while ((de = readdir(d))) {
		size_t len = strlen(de->d_name);
		if (len < 4 || strcmp(de->d_name + len - 3, ".pn") || !strcmp(de->d_name, "fuzz.pn"))
			continue;
		snprintf(from, sizeof from, "%s/%s", dir, de->d_name);
		snprintf(to, sizeof to, "%s/%s", workdir, de->d_name);
		copy_file(from, to);
	}
	closedir(d);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	(void)argc;
	(void)argv;
	const char *tmp = getenv("TMPDIR");
	if (!tmp)
		tmp = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
	remove_stale(tmp);
	snprintf(workdir, sizeof workdir, "%s/portnet-fuzz.%ld", tmp, (long)getpid());
	remove_dir(workdir);
	if (mkdir(workdir, 0700)) {
		perror("fuzz_compile: mkdir");
		exit(1);
	}
	atexit(remove_workdir);
	snprintf(input_path, sizeof input_path, "%s/fuzz.pn", workdir);
	copy_netlists();
	devnull = fopen("/dev/null", "w");
	if (!devnull) {
		perror("fuzz_compile: /dev/null");
		exit(1);
	}
	return 0;
}

/* "#--param NAME=VALUE\n" lines at the very start of the input. */
static int read_overrides(const uint8_t *data, size_t size, ParamOverride *ov,
                          char text[][OVERRIDE_TEXT])
{
	static const char tag[] = "#--param ";
	size_t pos = 0;
	int n = 0;
	while (n < MAX_OVERRIDES && size - pos > sizeof tag - 1 &&
	       !memcmp(data + pos, tag, sizeof tag - 1)) {
		pos += sizeof tag - 1;
		size_t len = 0;
		while (pos + len < size && data[pos + len] != '\n' && len < OVERRIDE_TEXT - 1)
			len++;
		memcpy(text[n], data + pos, len);
		text[n][len] = '\0';
		pos += len;
		char *eq = strchr(text[n], '=');
		if (eq && eq != text[n] && eq[1] && !memchr(text[n], '\0', len)) {
			*eq = '\0';
			ov[n] = (ParamOverride){text[n], eq + 1};
			n++;
		}
		while (pos < size && data[pos] != '\n')
			pos++;
		if (pos < size)
			pos++;
	}
	return n;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f = fopen(input_path, "wb");
	if (!f || fwrite(data, 1, size, f) != size || fclose(f)) {
		perror("fuzz_compile: writing the input");
		abort();
	}
	ParamOverride overrides[MAX_OVERRIDES];
	char text[MAX_OVERRIDES][OVERRIDE_TEXT];
	int n_overrides = read_overrides(data, size, overrides, text);

	Arena arena;
	Diag diag;
	Model model;
	arena_init(&arena);
	diag_init(&diag, devnull);
	compile_file(&arena, &diag, input_path, overrides, n_overrides, &model);
	model_free(&model);
	diag_free(&diag);
	arena_free(&arena);
	return 0;
}
