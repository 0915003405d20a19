/* cli.h — the command line: options shared by every command, and the commands. */
#ifndef PORTNET_CLI_H
#define PORTNET_CLI_H

#include "compile.h"
#include "emit_c.h"
#include "netlist.h"
#include "outfile.h"

enum { EXIT_MODEL = 1, EXIT_USAGE = 2 };
enum { CLI_MAX_OVERRIDES = 64, CLI_MAX_NAME = 128 };   /* --param options, bytes of a name + 1 */
enum { CLI_MAX_NETLISTS = 256 };                       /* netlists of one `portnet test` */
enum { CLI_MAX_INCLUDE_DIRS = 64 };                    /* -I options */

typedef struct {
	const char *command;
	const char *file;
	const char *output;          /* -o */
	const char *format;          /* --format */
	const char *dump;            /* --dump= */
	const char *vary;            /* --vary NAME=START:STEP:STOP */
	const char *file2;           /* compare: the second CSV file */
	const char *from, *to;       /* --from IN, --to OUT: input and output groups */
	const char *freq;            /* --freq START:STOP:N[:log|:lin] */
	const char *channel;         /* --channel I,J */
	const char *band;            /* --band FMIN:FMAX */
	const char *plot;            /* --plot FILE.svg */
	const char *analysis;        /* --analysis NAME: run only that analysis block */
	const char *rtol, *atol;     /* compare tolerances, as typed */
	const char *key, *columns;   /* compare: --key COLS, --columns COLS */
	const char *golden;          /* test: --golden DIR */
	const char *junit;           /* test: --junit FILE */
	const char *only;            /* test: --only NAME[,NAME...] */
	int update;                  /* test: --update */
	int quiet;                   /* set by `portnet test` for the runs it makes: no report lines,
	                                no plots (run, pointing) */
	int n_netlists;              /* test: every netlist named (file is the first) */
	const char *netlists[CLI_MAX_NETLISTS];
	int sigma, sigma_max;        /* --sigma, --sigma-max */
	int peak, worst;             /* --peak, --worst */
	int threads;                 /* --threads N; 0: one per online processor */
	int json;
	int force;                   /* --force: past the soft limits on sweep sizes */
	int nominal;                 /* --nominal: every uncertain param at its nominal value */
	int lfr;                     /* export --lfr: the linear-fractional representation */
	int refine;                  /* worst --refine: rows added between the grid's frequencies */
	const char *samples, *seed;  /* mc --samples N --seed S, as typed */
	const char *draws;           /* mc --draws FILE.csv */
	int n_overrides;
	ParamOverride overrides[CLI_MAX_OVERRIDES];
	char override_names[CLI_MAX_OVERRIDES][CLI_MAX_NAME];
	int n_include_dirs;          /* -I DIR (repeatable), in order */
	const char *include_dirs[CLI_MAX_INCLUDE_DIRS];
	int n_runtime_params;        /* emit-c --runtime-param NAME (repeatable) */
	const char *runtime_params[16];
	const char *dt;              /* emit-c --dt T: a time, with its unit */
	const char *discrete;        /* emit-c --discrete zoh|tustin */
	const char *type;            /* emit-c --type double|float */
} Options;

int cli_check(const Options *opt, Arena *arena, Diag *diag);
int cli_info(const Options *opt, Arena *arena, Diag *diag);
/* check --dump=resolved: net written back as a netlist that compiles to the same model, at its
 * params' values (cli_dump.c); file names the source in the heading. */
void cli_dump_resolved(FILE *fp, Arena *arena, const Netlist *net, const char *file);
int cli_modes(const Options *opt, Arena *arena, Diag *diag);
int cli_sweep(const Options *opt, Arena *arena, Diag *diag);
int cli_campbell(const Options *opt, Arena *arena, Diag *diag);
int cli_export(const Options *opt, Arena *arena, Diag *diag);
int cli_export_lfr(const Options *opt, Arena *arena, Diag *diag);   /* export --lfr */
int cli_compare(const Options *opt, Arena *arena, Diag *diag);
int cli_test(const Options *opt, Arena *arena, Diag *diag);     /* cli_test.c */
/* A tolerance as typed (text NULL: fallback) into *out: 0, or -1 after a message naming
 * what (cli_compare.c; test reads its --rtol and --atol alike). */
int cli_tolerance(const char *text, const char *what, double fallback, double *out);
int cli_run(const Options *opt, Arena *arena, Diag *diag);
int cli_emit_c(const Options *opt, Arena *arena, Diag *diag);   /* cli_emit.c */
int cli_emit_fmu(const Options *opt, Arena *arena, Diag *diag); /* cli_emit.c */
/* The FMU of e (emit-c --dt, zero-order hold) at path, whole or not at all (cli_fmu.c). */
int cli_fmu_package(Arena *arena, const char *path, const EmitC *e);
int cli_pointing(const Options *opt, Arena *arena, Diag *diag); /* cli_pointing.c */
int cli_worst(const Options *opt, Arena *arena, Diag *diag);    /* cli_worst.c */
int cli_mc(const Options *opt, Arena *arena, Diag *diag);       /* cli_mc.c */
int cli_robstab(const Options *opt, Arena *arena, Diag *diag);  /* cli_robstab.c */
/* The smallest RPE margin per axis of the pointing block a on model m (speed: the wheel
 * speed of the fixed normalisation, rad/s), found as `portnet pointing` finds it: margin,
 * its frequency (Hz) and PN_EXTREMUM_* (a band edge or inside). Returns 0, or -1 after a
 * diagnostic. */
int cli_pointing_margins(Arena *arena, Diag *diag, const Analysis *a, const Model *m, double speed,
                         double margin[3], double at_hz[3], int where[3]);
/* The worst wheel speed per axis of the harmonic block a of opt->file (net: that file
 * resolved): the amplitude (rad), the speed (SI) and PN_EXTREMUM_*. 0, or -1. */
int cli_pointing_harmonic_worst(const Options *opt, Arena *arena, Diag *diag, const Netlist *net, const Analysis *a,
                                double worst[3], double at[3], int where[3]);
/* |W_RPE(j w)| of MODEL eq. 21 (cli_rpe.c). */
double cli_pointing_rpe_gain(double t_delta, double w);

#endif
