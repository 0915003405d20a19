/* cli.h — the command line: options shared by every command, and the commands. */
#ifndef PORTNET_CLI_H
#define PORTNET_CLI_H

#include "compile.h"
#include "netlist.h"
#include "outfile.h"

enum { EXIT_MODEL = 1, EXIT_USAGE = 2 };

typedef struct {
	const char *command;
	const char *file;
	const char *output;          /* -o */
	const char *format;          /* --format */
	const char *dump;            /* --dump= */
	const char *vary;            /* --vary NAME=START:STEP:STOP */
	int json;
	int n_overrides;
	ParamOverride overrides[64];
	char override_names[64][128];
} Options;

/* A --vary sweep: values of one top-level param, in SI and in its declared unit. */
typedef struct {
	const char *name;
	const char *unit;            /* declared unit text or NULL */
	int n;
	double *si, *declared;
} Vary;

/* Parses --vary against the netlist's params; prints a diagnostic and returns -1 if bad. */
int cli_parse_vary(Arena *arena, Diag *diag, const Netlist *net, const char *spec, Vary *vary);
/* Overrides of opt plus NAME=value (SI, written with full precision in the declared unit). */
int cli_overrides_with(Arena *arena, const Options *opt, const Vary *vary, int k, ParamOverride **out);

int cli_check(const Options *opt, Arena *arena, Diag *diag);
int cli_info(const Options *opt, Arena *arena, Diag *diag);
int cli_modes(const Options *opt, Arena *arena, Diag *diag);

#endif
