/* portnet.h — libportnet, the numerical runtime: linear state-space algebra and analyses.
 *
 * Numbers only: no netlist, no printing, no exit. Every function returns an int status:
 * 0 ok, < 0 bad argument (PN_EARG), > 0 numerical failure; pn_strerror() names it.
 * Matrices are column-major doubles (LAPACK_COL_MAJOR), leading dimension = row count.
 * Ownership: a pn_ss made by pn_ss_create owns its four arrays and is released with
 * pn_ss_destroy; every other buffer passed in is the caller's, and every result is written
 * into a caller-supplied pn_ss or array. */
#ifndef PORTNET_H
#define PORTNET_H

#ifdef __cplusplus
extern "C" {
#endif

enum {
	PN_OK = 0,
	PN_EARG = -1,       /* bad argument: sizes, indices, NULL */
	PN_ENOMEM = 1,      /* allocation failed */
	PN_ESINGULAR = 2,   /* D block of an inverted channel is singular (rcond below tolerance) */
	PN_EILLPOSED = 3,   /* interconnection: I - D M is singular (algebraic loop with no solution) */
	PN_ELAPACK = 4,     /* a LAPACK routine reported failure (e.g. dgeev did not converge) */
	PN_EPOLE = 5        /* a frequency lies on (or numerically at) a pole */
};

const char *pn_strerror(int status);

/* Reciprocal condition number (1-norm, dgecon) below which a D block is called singular
 * by pn_ss_invert_channels, and I - D M ill-posed by pn_ss_interconnect. */
#define PN_RCOND_TOL 1e-12

/* A continuous-time linear model  x' = A x + B u,  y = C x + D u.
 * A is nx*nx, B nx*nu, C ny*nx, D ny*nu, all column-major. Arrays of size 0 may be NULL. */
typedef struct {
	int nx, nu, ny;
	double *A, *B, *C, *D;
} pn_ss;

/* Allocates zeroed matrices of the given sizes into *sys. */
int pn_ss_create(pn_ss *sys, int nx, int nu, int ny);
/* Frees what pn_ss_create allocated and zeroes *sys; safe on a zeroed pn_ss. */
void pn_ss_destroy(pn_ss *sys);
/* Deep copy; *dst must not own memory (it is created). */
int pn_ss_copy(pn_ss *dst, const pn_ss *src);

/* Block-diagonal append: states [a; b], inputs [a; b], outputs [a; b]. *out is created. */
int pn_ss_append(pn_ss *out, const pn_ss *a, const pn_ss *b);

/* Partial channel inversion (MODEL.md §1). The channel is formed by inputs in_idx[0..k-1]
 * and outputs out_idx[0..k-1] (0-based, distinct); the input in_idx[i] swaps place with the
 * output out_idx[i], keeping the positions of every signal in the input and output vectors.
 * D22 = D(out_idx, in_idx) must be invertible: its reciprocal condition number (1-norm,
 * dgecon; 0 when exactly singular, 1 for k = 0) is written to *rcond (may be NULL) and
 * PN_ESINGULAR is returned when it is below PN_RCOND_TOL.
 * *out is created (same nx, nu, ny); on any failure it is zeroed and owns nothing. */
int pn_ss_invert_channels(const pn_ss *sys, const int *in_idx, const int *out_idx, int k,
                          pn_ss *out, double *rcond);

/* Linear-fractional closure (MODEL.md §5): the stacked blocks sys are wired by
 * u = M y + N w and observed by z = P y + Q w, with w the nw external inputs and z the nz
 * external outputs. M is nu*ny, N nu*nw, P nz*ny, Q nz*nw (column-major; NULL when empty).
 * The loop is well posed when E = I - D M is invertible. *rcond (may be NULL) receives
 * rcond_1(E) * ||E||_1 / max(1, ||D M||_1) = 1 / (||E^-1||_1 max(1, ||D M||_1)): plain
 * rcond is scale-invariant and would accept E = 1e-15 I, a loop gain of one up to
 * rounding. PN_EILLPOSED is returned below PN_RCOND_TOL (0 when E is exactly singular).
 * *out is created (nx, nw, nz); on any failure it is zeroed and owns nothing. */
int pn_ss_interconnect(const pn_ss *sys, const double *M, const double *N, const double *P,
                       const double *Q, int nw, int nz, pn_ss *out, double *rcond);

/* One eigenvalue of A, as a mode. Complex pairs are reported once (positive imaginary part). */
typedef struct {
	double re, im;        /* the eigenvalue */
	double freq_hz;       /* |lambda| / 2 pi */
	double damping;       /* -Re(lambda) / |lambda|; 0 for lambda = 0 */
	int dominant[3];      /* indices of the states with the largest eigenvector entries
	                         (by modulus, descending); -1 where fewer states exist */
} pn_mode;

/* Relative tolerance within which two mode frequencies count as equal for sorting. */
#define PN_MODE_FREQ_TIE 1e-9

/* Eigenvalues of A (dgeev) as modes sorted by frequency, then by damping (frequencies equal
 * to PN_MODE_FREQ_TIE relative are ordered by damping). modes must hold nx entries (may be
 * NULL when nx = 0); *count receives the number written (pairs counted once). A with a NaN
 * or Inf entry is PN_EARG; PN_ELAPACK when dgeev does not converge. */
int pn_modes(const pn_ss *sys, pn_mode *modes, int *count);

/* ---- frequency response ----------------------------------------------------------------
 * Complex matrices are interleaved doubles, column-major: element (i, j) of an r x c matrix
 * G is G[2*(i + r*j)] (real part) and G[2*(i + r*j) + 1] (imaginary part), so the same
 * buffer is a double _Complex[] in C99 and a std::complex<double>[] in C++.
 * A frequency omega is in rad/s. */

/* Reciprocal condition number (1-norm) of j*omega*I - A below which a frequency is taken to
 * be on a pole (PN_EPOLE): the relative error bound of the solve, eps / rcond, is then
 * above 2 %. */
#define PN_FR_RCOND_TOL 1e-14

/* Workspace for many frequencies of one model: A balanced (dgebal) and reduced to upper
 * Hessenberg form once, then O(nx^2 (1 + nu)) per frequency. Holds a copy of the model, so
 * sys may change or be freed after pn_fr_create. One pn_fr must not be used by two threads
 * at once (pn_fr_eval writes its workspace); pn_fr_destroy frees it. */
typedef struct pn_fr pn_fr;

/* *fr is set to a new workspace (NULL on failure). Non-finite entries in sys are PN_EARG. */
int pn_fr_create(pn_fr **fr, const pn_ss *sys);
/* Frees a workspace; NULL is allowed. */
void pn_fr_destroy(pn_fr *fr);

/* G(j omega) = C (j omega I - A)^-1 B + D into G (ny*nu complex, 2*ny*nu doubles).
 * *rcond (may be NULL) receives the estimated reciprocal 1-norm condition number of
 * j omega I - H (H the balanced Hessenberg form of A; 1 when nx = 0). When it is below
 * PN_FR_RCOND_TOL, or the result would not be finite, PN_EPOLE is returned and G is left
 * untouched: never an inf or NaN. */
int pn_fr_eval(pn_fr *fr, double omega, double *G, double *rcond);

/* The same G by a dense complex LU of j omega I - A (zgetrf, zgecon, zgetrs): O(nx^3) per
 * frequency, no balancing. The test oracle for pn_fr_eval; same statuses and rcond meaning
 * (here of j omega I - A itself). */
int pn_fr_dense(const pn_ss *sys, double omega, double *G, double *rcond);

/* Singular values of the ny*nu complex matrix G (interleaved, as above), descending, into
 * sv[0 .. min(ny, nu) - 1] (zgesvd, values only). */
int pn_sigma(int ny, int nu, const double *G, double *sv);

#ifdef __cplusplus
}
#endif
#endif
