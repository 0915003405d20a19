/* analysis.h — the frequency-domain analyses as jobs: a sweep (singular values, one channel,
 * or the peak gain) and a Campbell diagram. The commands `portnet sweep` and
 * `portnet campbell` fill a job from their options, `portnet run` from a netlist's
 * analysis blocks (read into typed jobs by the resolver, netlist.h); both then run the same
 * code (cli_sweep.c, cli_campbell.c). Grids are FreqGrid (netlist.h), checked by
 * declare_analysis_freq_grid_check.
 * Everything a job keeps comes from the arena, except the models (freed by the job); each
 * parameter step compiles into a scratch arena released after the step. */
#ifndef PORTNET_ANALYSIS_H
#define PORTNET_ANALYSIS_H

#include "cli.h"
#include "plot.h"
#include "vary.h"

/* Where a job's settings came from, for diagnostics: locations in the netlist when the job
 * is an analysis block, all NULL when it comes from the command line. */
typedef struct {
	const Loc *block, *from, *to, *channel, *freq;
} JobLocs;

typedef struct {
	const char *file;          /* the netlist */
	const char *name;          /* legend prefix: the analysis block's name when its figure is
	                              shared with other analyses (run), else NULL */
	const char *from, *to;     /* input and output group names */
	int channel_in, channel_out; /* 1-based within the groups; 0: singular values */
	int sigma_max;             /* the largest singular value only (PN_SWEEP_SIGMA_MAX) */
	int peak;                  /* one row per parameter value: the refined peak gain */
	int worst;                 /* with peak and vary: one more row, the worst value of the
	                              param, found between the steps (cli_sweep_worst.c) */
	FreqGrid freq;
	const Vary *vary;          /* NULL: a single model */
	const Options *opt;        /* --param overrides (plus the block's `set` items), threads */
	const char *output;        /* CSV path; NULL or "-" for standard output */
	JobLocs locs;
} SweepJob;

typedef struct {
	const char *file;
	const char *name;
	const Vary *vary;          /* required */
	int has_band;
	double band_lo, band_hi;   /* Hz */
	const Options *opt;
	const char *output;
	JobLocs locs;
} CampbellJob;

/* Run a job; its plot (when fig is not NULL) is added to *fig. Return an exit status
 * (0, EXIT_MODEL) after printing any diagnostic. */
int cli_sweep_job_run(const SweepJob *job, Arena *arena, Diag *diag, Figure *fig);
int cli_campbell_job_run(const CampbellJob *job, Arena *arena, Diag *diag, Figure *fig);

/* The worst value of a --peak sweep's param: where the peak gain over the band is largest,
 * found between the steps (cli_sweep_worst.c; docs/ANALYSES.md). The step models' modes are
 * followed as the sweep builds them, step by step in order (cli_sweep_worst_follow: *tracks
 * is created at step 0, freed by cli_sweep_worst_tracks_free), so the models need not be kept;
 * cli_sweep_worst then takes omega, the job's grid (rad/s), and step_gain, the steps' refined
 * peaks. Returns 0, or EXIT_MODEL after a diagnostic. */
typedef struct {
	double param, declared;    /* the worst value: SI, and in the param's declared unit */
	double peak_hz, peak_gain; /* the peak there */
	int where;                 /* PN_EXTREMUM_*: an end of the param's range, or inside */
	int n_crossings;           /* crossings of two modes that seeded the search */
} SweepWorst;
typedef struct SweepTracks SweepTracks;
void cli_sweep_worst_follow(SweepTracks **tracks, int n_steps, int k, const pn_ss *step);
void cli_sweep_worst_tracks_free(SweepTracks *tracks);
int cli_sweep_worst(const SweepJob *job, Arena *arena, Diag *diag, const SweepTracks *tracks, const double *omega,
                    const double *step_gain, SweepWorst *w);

/* ---- helpers shared by the analysis commands (analysis.c) ----------------------------- */

/* Number of worker threads: --threads, else the number of online processors. */
int analysis_threads(const Options *opt);

/* Grid values in Hz into hz[0 .. n-1]; the ends are exactly start and stop. */
void analysis_freq_grid_values(const FreqGrid *grid, double *hz);
/* "START:STOP:N[:log|:lin]" (START, STOP numbers in Hz, or with a frequency unit such as
 * 1kHz). Returns 0, or -1 after a usage message naming what is wrong. */
int analysis_freq_grid_parse(const char *text, FreqGrid *grid);
/* "FMIN:FMAX" (Hz, or with units) for --band. Returns 0, or -1 after a usage message. */
int analysis_parse_band(const char *text, double *lo, double *hi);

/* The group called name among groups (inputs or outputs of a model); reports "no input 'x'
 * in the netlist (it has ...)" at loc when there is none. kind is "input" or "output". */
const SignalGroup *analysis_group(Diag *diag, const Loc *loc, const char *kind, const char *name,
                                  const SignalGroup *groups, int n_groups);

/* *out (created) keeps inputs in_off .. in_off+nu-1 and outputs out_off .. out_off+ny-1. */
int analysis_subsystem(const pn_ss *sys, int in_off, int nu, int out_off, int ny, pn_ss *out);

/* The SI unit of channel ch of the net's input (or output) group called name: "N", "N*m",
 * "m/s^2", "rad/s^2". */
const char *analysis_input_unit(const Netlist *net, const char *name, int ch);
const char *analysis_output_unit(const Netlist *net, const char *name, int ch);
/* The distinct units of a whole group, "N, N*m". */
const char *analysis_group_units(Arena *arena, const Netlist *net, const char *name, int input);

/* Resolves and compiles file with overrides into *net and *model (EXIT_MODEL on error). */
int analysis_compile(Arena *arena, Diag *diag, const char *file, const ParamOverride *ov,
                     int n_ov, Netlist *net, Model *model);
/* analysis_compile at parameter step k: opt's overrides with vary's value k (vary may be
 * NULL: step 0 of no variation). Everything the step allocates (its overrides, netlist and
 * model names) comes from arena: a loop over the steps passes a scratch arena that it frees
 * after each step, so that memory does not grow with the number of steps, and copies what
 * must outlive the step (rows, labels) to its long-lived arena. */
int analysis_compile_step(Arena *arena, Diag *diag, const char *file, const Options *opt,
                          const Vary *vary, int k, Netlist *net, Model *model);

/* Soft limits on the size of a command-line analysis, past which --force is needed: --vary
 * values, --freq points, and the points of all the curves of a --vary together. The hard
 * limits stay: VARY_MAX_VALUES --vary values, 10^7 frequencies, and BUDGET_MAX_EVALUATIONS
 * points of all the curves (budget.h). Returns 0, or EXIT_USAGE after a message. n_freq 0:
 * no frequency grid. */
enum { SOFT_VARY_VALUES = 1000, SOFT_FREQ_POINTS = 100000, SOFT_CURVE_POINTS = 1000000 };
int analysis_check_size(const Options *opt, const Vary *vary, int n_freq);
/* The Vary of an analysis block's `vary` item (-1 after a message). */
int analysis_vary_of(Arena *arena, Diag *diag, const Netlist *net, const AnalysisVary *block, Vary *vary);

/* 1 when --analysis is not given or names analysis a. */
int analysis_selected(const Options *opt, const Analysis *a);
/* Names to the output guard (outfile.h) the files that the blocks selected by --analysis
 * (all without it) will write, where -o and --plot do not replace them, and checks them:
 * 0, or -1 after a message at the field. Run and pointing call it before any block runs. */
int analysis_name_outputs(Arena *arena, const Options *opt, const Netlist *net);

#endif
