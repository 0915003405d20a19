/* fr_error.h — the error estimates of the fast frequency-response paths (fr_error.c),
 * internal to the runtime: the modal and Hessenberg paths change coordinates, which is
 * stable only in norm, so where G is small by cancellation (an angle driven by a force far
 * above the modes falls as 1/ω³ or faster) their error can exceed G itself. Each point's
 * estimate decides whether pn_fr_eval keeps the fast result or takes the direct path there. */
#ifndef PORTNET_FR_ERROR_H
#define PORTNET_FR_ERROR_H

#include "portnet.h"

/* The factor on the estimates. Measured against 40-digit references (tests/unit/test_freqresp.c,
 * docs/DESIGN.md): the actual error was 1e-4 to 1e-2 of the unscaled estimate on pointing.pn
 * and at most 7 times it at one resonance of the isolator model, where both are below 1e-13;
 * 8 covers that with the rest of the margin on the safe side (a direct solve too many). */
#define PNI_FR_ERROR_SAFETY 8.0

/* Column c of the moment C A^j B (j = 0 or 1; A n x n, B n x nu, C ny x n, column-major)
 * into value[0 .. ny-1], and the same sums of moduli, |C| |A|^j |B|, the scale of their
 * rounding, into size[]; x and ax are n doubles of workspace each. */
void pni_fr_moment(int n, int ny, const double *A, const double *B, const double *C, int j,
                   int c, double *x, double *ax, double *value, double *size);

/* The workspace, in doubles, of pni_fr_hessenberg_eta and pni_fr_modal_calibrate. */
#define PNI_FR_ETA_WORK(n, ny) (2 * (size_t)(n) + 4 * (size_t)(ny))

/* η of the Hessenberg form (H, B, C) of the balanced model (A0, B0, C0): the largest defect
 * of C B and C H B against C0 B0 and C0 A0 B0, less their rounding, relative to |C| |H|^j |B|.
 * The reduction's own error in the directions where the model's structure cancels. work
 * holds PNI_FR_ETA_WORK(n, ny) doubles. */
double pni_fr_hessenberg_eta(int n, int nu, int ny, const double *H, const double *B,
                             const double *C, const double *A0, const double *B0,
                             const double *C0, double *work);

/* The estimated error of every entry of G = C X + D (X = (jωI − H)⁻¹ B, nx x nu complex):
 * PNI_FR_ERROR_SAFETY (η + 2 nx ε) max_ij (Σ_l |C_il| |X_lj| + |D_ij|). */
double pni_fr_output_error(int n, int nu, int ny, const double *C, const double _Complex *X,
                           const double *D, double eta);

/* How many points of fr took the direct path because the fast one's estimate was too large
 * (tests and benchmarks; pn_fr_copy starts the copy at 0). */
long pni_freqresp_fallbacks(const pn_fr *fr);

#endif
