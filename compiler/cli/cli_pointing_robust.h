/* cli_pointing_robust.h — the worst-case RPE budget of a pointing block on a netlist with
 * uncertain params (cli_pointing_robust.c says how; docs/ROBUST.md). */
#ifndef PORTNET_CLI_POINTING_ROBUST_H
#define PORTNET_CLI_POINTING_ROBUST_H

#include "vary.h"

enum { CLI_ROBUST_PASS, CLI_ROBUST_FAIL, CLI_ROBUST_UNDECIDED };

typedef struct {
	/* per axis: the least certified margin over the evaluated frequencies (0: no certificate at
	 * some frequency) and where; the least attained margin, where, and the param values (SI,
	 * n_blocks per axis, in netlist order) that attain it; the verdict (CLI_ROBUST_*) */
	double certified[3], certified_hz[3], attained[3], attained_hz[3];
	double *attained_at;
	int verdict[3];
	int n_blocks;
	int *param;                  /* per block: its index into the step's netlist params */
	int n_grid_rows;
	double *lower, *upper;       /* per grid row, 3 each: sigma bounds (rad per unit d~) */
	int n_evaluated;             /* frequencies where the upper bound was computed (certified) */
	int n_attained;              /* frequencies where the lower bound was */
	long n_lower, n_upper, uncertified, split;   /* split: upper bounds found by splitting the box */
} CliRobustBudget;

/* The worst-case budget of pointing block a at vary step k (vary NULL: none) of opt->file,
 * on the block's grid (n_grid frequencies, Hz); speed: the fixed normalisation's (rad/s).
 * Everything in b comes from arena. Returns 0, or -1 after a diagnostic. */
int cli_pointing_robust(Arena *arena, Diag *diag, const Options *opt, const Analysis *a, const Vary *vary, int k,
                        double speed, const double *grid, int n_grid, CliRobustBudget *b);

#endif
