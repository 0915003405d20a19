/* worst_split.h — a certified upper bound of the worst-case gain over the box by splitting it
 * into sub-boxes, for frequencies where the D-G bound of the whole box has no certificate
 * (worst_split.c says why and how). */
#ifndef PORTNET_WORST_SPLIT_H
#define PORTNET_WORST_SPLIT_H

#include <complex.h>

#include "portnet.h"

/* M as pn_worst_gain_upper takes it (the parameter blocks all PN_MU_REAL, delta in [-1, 1]).
 * Splits the box, the leaf of largest bound first, until every leaf's certified bound is at
 * most target or there are max_leaves leaves; *gamma = the largest leaf bound (INFINITY when a
 * leaf has no certificate), *n_leaves how many. Returns 0 or a pn status (gamma INFINITY). */
int worst_split_upper(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in, const double complex *M,
                      int max_leaves, double target, double *gamma, int *n_leaves);

#endif
