/* fr_sparse.h — the direct path of the frequency response by sparse LU (fr_sparse.c, KLU),
 * internal to the runtime: freqresp.c builds one beside a pn_fr whose A is sparse enough. */
#ifndef PORTNET_FR_SPARSE_H
#define PORTNET_FR_SPARSE_H

#include "portnet.h"

#include <complex.h>

typedef struct FrSparse FrSparse;

/* The pattern of jωI − A0 (A0 n x n, column-major, dense storage: its nonzeros and the whole
 * diagonal) in compressed columns, and KLU's symbolic analysis of it (one per model).
 * *out is NULL and PN_OK returned when KLU refuses the pattern; PN_ENOMEM when memory ran
 * out. *lu_nnz receives KLU's estimate of nnz(L) + nnz(U), *nnz the pattern's entries. */
int pni_fr_sparse_create(FrSparse **out, int n, const double *A0, double *lu_nnz, double *nnz);
void pni_fr_sparse_destroy(FrSparse *s);

/* Factors jωI − A0 (see fr_sparse.c for the pivot orders) and writes its 1-norm to *anorm.
 * Returns PN_OK, 1 when a pivot is zero (singular to working precision) or PN_ENOMEM. */
int pni_fr_sparse_factor(FrSparse *s, double omega, double *anorm);
/* X ← Z⁻¹ X (nrhs columns of n), and x ← Z⁻ᴴ x, with this point's factors. */
void pni_fr_sparse_solve(FrSparse *s, double complex *X, int nrhs);
void pni_fr_sparse_solve_h(FrSparse *s, double complex *x);
/* R = B0 − (jωI − A0) X for nrhs columns (B0 real n x nrhs), from the stored pattern:
 * O(nnz) per column. */
void pni_fr_sparse_residual(const FrSparse *s, double omega, const double *B0,
                            const double complex *X, double complex *R, int nrhs);

/* Counters for benchmarks and tests: points refactored in a kept pivot order, and points
 * that needed their own pivoting (the kept order grew the elements too much). */
void pni_fr_sparse_counts(const FrSparse *s, long *refactored, long *fresh);
/* The same for the sparse direct path of a workspace (0, 0 when it has none); freqresp.c. */
void pni_freqresp_sparse_stats(const pn_fr *fr, long *refactored, long *fresh);

#endif
