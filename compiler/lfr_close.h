/* lfr_close.h — the LFR closed at one point of the box: the state matrix of Fu(M, Delta),
 * whose eigenvalues are the poles of the model compiled at that point (lfr_close.c). */
#ifndef PORTNET_LFR_CLOSE_H
#define PORTNET_LFR_CLOSE_H

#include "lfr.h"

/* A(Delta) = A + B_w Delta (I - D_zw Delta)^-1 C_z (nx x nx, column-major) into a, at the
 * deltas per channel dc (lfr_expand_delta). 0, PN_ESINGULAR where I - D_zw Delta is singular
 * (rcond below PN_RCOND_TOL: no model at that point), PN_ENOMEM. */
int lfr_close_state(const Lfr *l, const double *dc, double *a);

/* The modes (pn_modes) of A(Delta) into modes (nx entries), *count of them. 0 or a status. */
int lfr_close_modes(const Lfr *l, const double *dc, pn_mode *modes, int *count);

#endif
