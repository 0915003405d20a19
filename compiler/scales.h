/* scales.h — what double precision can hold in one model (scales.c): the stiffnesses of all
 * springs, translational (N/m) and rotational (N*m/rad) apart, and their dampings, may span at
 * most 1/DBL_EPSILON (4.5e15) from the largest to the smallest non-zero diagonal entry. Past
 * that, the softer one is below the rounding of the stiffer wherever the two meet in a sum
 * (the assembled matrices, the eigenvalue solver's backward error), so what portnet would print
 * for the soft modes is rounding noise. A stiffness that large is a rigid joint: connect the
 * ports directly. */
#ifndef PORTNET_SCALES_H
#define PORTNET_SCALES_H

#include "diag.h"
#include "netlist.h"

/* Returns 0, or -1 after an error at the stiffer element naming both and the ratio. */
int scales_check(Diag *diag, const Netlist *net);

#endif
