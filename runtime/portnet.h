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
 * D22 = D(out_idx, in_idx) must be invertible: its reciprocal condition number is written to
 * *rcond (may be NULL) and PN_ESINGULAR is returned when it is below PN_RCOND_TOL.
 * *out is created (same nx, nu, ny). */
int pn_ss_invert_channels(const pn_ss *sys, const int *in_idx, const int *out_idx, int k,
                          pn_ss *out, double *rcond);

/* Linear-fractional closure (MODEL.md §5): the stacked blocks sys are wired by
 * u = M y + N w and observed by z = P y + Q w, with w the nw external inputs and z the nz
 * external outputs. M is nu*ny, N nu*nw, P nz*ny, Q nz*nw (column-major).
 * The loop is well posed when I - D M is invertible; its rcond goes to *rcond (may be NULL)
 * and PN_EILLPOSED is returned below PN_RCOND_TOL. *out is created (nx, nw, nz). */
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

/* Eigenvalues of A (dgeev) as modes sorted by frequency, then by damping. modes must hold
 * nx entries; *count receives the number written (pairs counted once). */
int pn_modes(const pn_ss *sys, pn_mode *modes, int *count);

#ifdef __cplusplus
}
#endif
#endif
