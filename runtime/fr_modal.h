/* fr_modal.h — the modal path of the frequency response (fr_modal.c), internal to the
 * runtime: freqresp.c builds one beside each pn_fr and asks it first. */
#ifndef PORTNET_FR_MODAL_H
#define PORTNET_FR_MODAL_H

typedef struct FrModal FrModal;

/* Diagonalises H (n x n, column-major; B n x nu, C ny x n, D ny x nu) and keeps one residue
 * matrix per real eigenvalue or conjugate pair. *out is NULL when the eigenvector basis is
 * not well conditioned (|V|_1 |V^-1|_1 > kappa_limit) or dgeev fails: the caller then has
 * no modal path. Returns PN_OK or PN_ENOMEM. */
int pni_fr_modal_create(FrModal **out, int n, int nu, int ny, const double *H, const double *B,
                    const double *C, const double *D, double kappa_limit);
void pni_fr_modal_destroy(FrModal *m);

/* *out = a copy of src (NULL for NULL) with its own workspace. Reads only what
 * pni_fr_modal_eval never writes, so src may be in use by another thread. PN_OK or PN_ENOMEM. */
int pni_fr_modal_copy(FrModal **out, const FrModal *src);

/* G(jω) (2 ny nu doubles, interleaved) for omega != 0. *rcond receives the bound
 * min|jω − λ| / (κ (|ω| + |H|_1)) on the reciprocal condition of jωI − H; below
 * PN_FR_RCOND_TOL, or when the sum is not finite, PN_EPOLE and G untouched. *error receives
 * the estimated error of every entry (fr_error.h): PNI_FR_ERROR_SAFETY (η + sqrt(terms) ε)
 * times Σ_k max|R_k| |1/(jω − λ_k)| + max|D|, the moduli the sum cancels from, with η from
 * pni_fr_modal_calibrate (0 before it). Writes the workspace inside m: one thread at a time. */
int pni_fr_modal_eval(FrModal *m, double omega, double *G, double *rcond, double *error);

/* Measures η, the residues' accuracy, on the balanced model (A0, B0, C0; n x n, n x nu,
 * ny x n) that H, B, C were reduced from: see fr_modal.c. work holds PNI_FR_ETA_WORK(n, ny)
 * doubles (fr_error.h). */
void pni_fr_modal_calibrate(FrModal *m, int n, int nu, int ny, const double *A0,
                            const double *B0, const double *C0, double *work);

#endif
