/* fr_direct.h — dense complex LU with partial pivoting for the direct path of the frequency
 * response (fr_direct.c), internal to the runtime. */
#ifndef PORTNET_FR_DIRECT_H
#define PORTNET_FR_DIRECT_H

#include <complex.h>

/* P Z = L U in place (Z n x n, column-major; L unit lower below the diagonal, U on and above
 * it); piv[k] is the row interchanged with row k at step k, rpiv[k] = 1 / U(k, k), so that
 * the solves multiply instead of divide. Returns 1 when a pivot is zero. */
int pni_fr_direct_factor(int n, double complex *Z, int *piv, double complex *rpiv);
/* X ← Z⁻¹ X for nrhs columns of X (n rows each), from pni_fr_direct_factor's factors. */
void pni_fr_direct_solve(int n, const double complex *LU, const int *piv, const double complex *rpiv,
                  double complex *X, int nrhs);
/* x ← Z⁻ᴴ x. */
void pni_fr_direct_solve_h(int n, const double complex *LU, const int *piv, const double complex *rpiv,
                    double complex *x);

#endif
