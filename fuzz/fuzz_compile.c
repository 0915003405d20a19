/* fuzz_compile.c — libFuzzer target over the whole front end: netlist text -> parse -> resolve
 * -> causality -> assemble (compile_file), the path every portnet command takes.
 *
 * resolve_file reads a file (includes are relative to it), so each input is written to
 * WORKDIR/fuzz.pn, WORKDIR holding copies of the example netlists (fuzz_workdir.h).
 * Leading lines "#--param NAME=VALUE" (a comment to the parser) become command-line overrides,
 * so the --param path is fuzzed too (fuzz/seeds.sh writes them from tests/errors/ .cmd files).
 * Diagnostics go to /dev/null: formatting them is exercised, printing is not.
 *
 * Everything is freed per input (arena, diag, model) so LeakSanitizer sees real leaks.
 * Build and run: make fuzz (docs/TESTING.md). Reproduce a crash: build/fuzz/fuzz_compile FILE. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"
#include "compile.h"
#include "diag.h"
#include "fuzz_workdir.h"

enum { MAX_OVERRIDES = 4, OVERRIDE_TEXT = 256 };

static char input_path[4200];
static FILE *devnull;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	(void)argc;
	(void)argv;
	snprintf(input_path, sizeof input_path, "%s/fuzz.pn", fuzz_workdir_init());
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
