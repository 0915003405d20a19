/* chebyshev.h — piecewise Chebyshev interpolation of a vector-valued function of one
 * variable, for emit-c's discrete model with a live wheel speed (docs/CODEGEN.md): the
 * discrete matrices are an entire function of the speed, so their entries are interpolated
 * at the Chebyshev points of each piece and evaluated by Clenshaw's recurrence.
 *
 * A fit of `pieces` equal pieces of [lo, hi], each of `degree`, for m values stores its
 * coefficients as coef[(piece * m + entry) * (degree + 1) + k], the coefficient of T_k on
 * the piece mapped to [-1, 1]; the caller owns coef (pieces * m * (degree + 1) doubles). */
#ifndef PORTNET_CHEBYSHEV_H
#define PORTNET_CHEBYSHEV_H

/* The m values at t into values; 0, or non-zero to stop the fit. */
typedef int (*ChebyshevFn)(void *context, double t, double *values);

typedef struct {
	double lo, hi;
	int pieces, degree, m;
	double *coef;
} ChebyshevFit;

/* Interpolates f at degree + 1 Chebyshev points of the first kind in each piece. values:
 * m * (degree + 1) doubles of work. Returns 0, or f's non-zero status. */
int chebyshev_fit(ChebyshevFn f, void *context, ChebyshevFit *fit, double *values);

/* The fit at t in [lo, hi] (clamped to it) into out (m values); degree at most 63. */
void chebyshev_eval(const ChebyshevFit *fit, double t, double *out);

#endif
