/* assemble_loop.h — the signal loop's gain D M, balanced so that its well-posedness is judged
 * independently of the units of the loop's signals, and the loop to name when it is refused
 * (assemble_loop.c says why). Used by assemble_signals.c. Returned arrays are malloc'ed; the
 * caller frees them. */
#ifndef PORTNET_ASSEMBLE_LOOP_H
#define PORTNET_ASSEMBLE_LOOP_H

#include "portnet.h"

/* D M (ny x ny, column-major) of the stacked system s closed by the wiring M (nu x ny); NULL
 * when out of memory. */
double *assemble_loop_gain(const pn_ss *s, const double *M);
/* Balances DM (n x n) in place by a diagonal similarity of powers of two, DM -> S DM S^-1,
 * and sets d (n) to 1 / diag(S). */
void assemble_loop_balance(int n, double *DM, double *d);
/* Applies that scaling to the loop: the rows of C and D over d, the columns of the wiring M
 * (nu x ny) and of the output map P (nz x ny) times d. The closed loop is unchanged. */
void assemble_loop_scale(pn_ss *s, double *M, double *P, int nz, const double *d);
/* The strongly connected loop of DM (n x n) with the smallest measure (that of
 * pn_ss_interconnect, on its own block of I - DM): in_loop[i] = 1 for its signals, *worst its
 * measure, *n_failing how many loops measure below PN_RCOND_TOL. Returns -1 when DM has no
 * loop at all (or memory ran out), 0 otherwise. */
int assemble_loop_worst(int n, const double *DM, char *in_loop, double *worst, int *n_failing);

#endif
