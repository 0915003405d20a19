/* discrete.h — a continuous model x' = A x + B u, y = C x + D u turned into a discrete one
 *     x[k+1] = Ad x[k] + Bd u[k],    y[k] = Cd x[k] + Dd u[k]
 * at step dt, for `portnet emit-c --dt` (docs/CODEGEN.md "The discrete model").
 *
 * Zero-order hold: Ad = e^(A dt), Bd = integral over [0, dt] of e^(A s) ds B, Cd = C, Dd = D,
 * read off the exponential of the augmented matrix [A B; 0 0] dt (Van Loan 1978), computed by
 * balancing (LAPACK dgebal, powers of two only), scaling and squaring and the [13/13] Pade
 * approximant (Higham 2005, Algorithm 2.3). Tustin: the bilinear map s = (2/dt)(z-1)/(z+1),
 * in the form whose y[k] needs only x[k] and u[k]:
 *     E = (I - A dt/2)^-1,  Ad = E (I + A dt/2),  Bd = E B dt,  Cd = C E,  Dd = D + C E B dt/2.
 * Every result is written into a pn_ss the caller created with the continuous model's sizes. */
#ifndef PORTNET_DISCRETE_H
#define PORTNET_DISCRETE_H

#include "portnet.h"

typedef enum { DISCRETE_ZOH, DISCRETE_TUSTIN } DiscreteMethod;

/* The discrete model of *c at step dt (> 0, finite) into *d (created, c's sizes). Returns 0,
 * -1 for a bad argument (dt, sizes) or no memory, 1 when the result is not finite or
 * (Tustin) I - A dt/2 is singular. */
int discrete_model(const pn_ss *c, double dt, DiscreteMethod method, pn_ss *d);

/* The zero-order hold's accuracy, checked against an independent reference: the same
 * balancing, then a degree-16 Taylor series in long double after scaling the norm below 1/8,
 * and squaring. *balanced: the largest error of [Ad Bd] in the balanced coordinates relative
 * to its largest entry, in units of u max(1, ||M||_1) (u = 2^-53, M the balanced augmented
 * matrix); *ad, *bd: errors of Ad, Bd relative to each one's largest entry, model
 * coordinates. Returns 0, or -1 as discrete_model. */
int discrete_zoh_check(const pn_ss *c, double dt, const pn_ss *d, double *balanced, double *ad, double *bd);

#endif
