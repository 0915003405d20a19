/* fuzz_cli.c — libFuzzer target over the command line and everything after the assembled
 * model: argument parsing, every command's analysis (modes, sweep, campbell, run, pointing,
 * compare) and every writer (CSV, tables, JSON, Octave/MATLAB, generated C, the gnuplot
 * script), through the same entry point as the portnet binary.
 *
 * An input is a command line and the files it reads:
 *   line 1        the arguments after "portnet", split at spaces and tabs (at most 40 words);
 *                 the word "@" is the netlist, "@2" the second file; without "@" the netlist
 *                 is appended last (as tests/run.sh does with a NAME.cmd)
 *   the rest      the netlist, up to a line "#--" after which comes the second file (compare)
 * The files are written to WORKDIR (fuzz_workdir.h), the working directory while an input
 * runs, so every relative output (-o, --plot, an analysis block's output = and plot =) lands there;
 * WORKDIR is emptied after each input. Inputs that could name a file outside it are skipped,
 * not run: a word or a string that starts with '/', and any "../" or "/..".
 *
 * main.c is included, its main renamed, so that the option tables and their parsing (static
 * there) are the ones fuzzed. Its output goes to standard output and error: run with
 * -close_fd_mask=3 (make fuzz-cli does). PATH is emptied at start-up so that --plot does not
 * start gnuplot (an external program, and a fork per input): the script is written, the
 * start fails, and that failure path is exercised instead.
 *
 * Nothing reachable calls exit (main.c returns its status); LeakSanitizer checks that each
 * run frees what it allocates. Build and run: make fuzz-cli (docs/TESTING.md). Reproduce:
 * build/fuzz/fuzz_cli FILE. */
#define main portnet_main
#include "../compiler/cli/main.c"
#undef main

#include <fcntl.h>
#include <stdint.h>
#include <unistd.h>

#include "fuzz_workdir.h"

enum { MAX_WORDS = 40, MAX_LINE = 1024 };

/* The folder libFuzzer was started in (its corpus, artifact and argv[0] paths are relative to
 * it) and WORKDIR: each input runs in WORKDIR and returns to home. */
static int home = -1, work = -1;

static void enter(int dir)
{
	if (fchdir(dir)) {
		perror("fuzz_cli: fchdir");
		abort();
	}
}

/* A word or a netlist string could lead outside WORKDIR. */
static int escapes(const char *text, size_t len)
{
	for (size_t i = 0; i < len; i++) {
		if (text[i] == '/' && (i == 0 || text[i - 1] == '"' || text[i - 1] == '=' || text[i - 1] == ' '
		                       || text[i - 1] == '\t' || text[i - 1] == '\n' || text[i - 1] == '\0'))
			return 1;
		if (i + 2 < len && !memcmp(text + i, "../", 3))
			return 1;
		if (i + 2 < len && !memcmp(text + i, "/..", 3))
			return 1;
	}
	return 0;
}

static int write_file(const char *path, const uint8_t *data, size_t size)
{
	FILE *f = fopen(path, "wb");
	if (!f || fwrite(data, 1, size, f) != size || fclose(f)) {
		perror("fuzz_cli: writing an input file");
		abort();
	}
	return 0;
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	(void)argc;
	(void)argv;
	const char *dir = fuzz_workdir_init();
	home = open(".", O_RDONLY | O_DIRECTORY);
	work = open(dir, O_RDONLY | O_DIRECTORY);
	if (home < 0 || work < 0) {
		perror("fuzz_cli: opening the folders");
		exit(1);
	}
	setenv("PATH", "", 1);
	return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (escapes((const char *)data, size))
		return 0;
	enter(work);
	size_t line_len = 0;
	while (line_len < size && data[line_len] != '\n')
		line_len++;
	if (line_len > MAX_LINE)
		return 0;
	char line[MAX_LINE + 1];
	memcpy(line, data, line_len);
	line[line_len] = '\0';
	const uint8_t *body = data + (line_len < size ? line_len + 1 : size);
	size_t body_len = size - (size_t)(body - data);
	const uint8_t *second = NULL;
	size_t second_len = 0;
	for (size_t i = 0; i + 4 <= body_len; i++)
		if ((i == 0 || body[i - 1] == '\n') && !memcmp(body + i, "#--\n", 4)) {
			second = body + i + 4;
			second_len = body_len - i - 4;
			body_len = i;
			break;
		}
	write_file("fuzz.pn", body, body_len);
	write_file("fuzz2.csv", second ? second : body, second ? second_len : 0);

	char *argv[MAX_WORDS + 3];
	int argc = 0, has_input = 0;
	argv[argc++] = "portnet";
	for (char *w = strtok(line, " \t"); w && argc < MAX_WORDS + 1; w = strtok(NULL, " \t")) {
		if (!strcmp(w, "@")) {
			w = "fuzz.pn";
			has_input = 1;
		} else if (!strcmp(w, "@2"))
			w = "fuzz2.csv";
		argv[argc++] = w;
	}
	if (!has_input)
		argv[argc++] = "fuzz.pn";
	argv[argc] = NULL;
	portnet_main(argc, argv);
	fflush(stdout);
	fuzz_workdir_reset();
	enter(home);
	return 0;
}
