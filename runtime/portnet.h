/* portnet.h — libportnet, the numerical runtime: linear state-space algebra and analyses.
 *
 * Numbers only: no netlist, no printing, no exit. Every function returns an int status:
 * 0 ok, < 0 bad argument (PN_EARG), > 0 a failure that is not the caller's: out of memory
 * (PN_ENOMEM) or numerical; pn_strerror() names it.
 * Matrices are column-major doubles (LAPACK_COL_MAJOR), leading dimension = row count.
 * Ownership: a pn_ss made by pn_ss_create owns its four arrays and is released with
 * pn_ss_destroy; every other buffer passed in is the caller's, and every result is written
 * into a caller-supplied pn_ss or array.
 *
 * Threads. The library keeps no global mutable state: a call works on its arguments alone.
 * These calls use LAPACK (through LAPACKE, and so BLAS): pn_ss_invert_channels and
 * pn_ss_interconnect (dgetrf, dgecon, dgetrs), pn_modes, pn_modes_vectors and
 * pn_campbell_step (dgeev), pn_fr_create and pn_fr_create_path (dgebal, dgebak, dgehrd,
 * dorghr, dgeev, zgetrf, zgetri), pn_fr_dense (zgetrf, zgecon, zgetrs) and pn_sigma (zgesvd), with the norms
 * dlange and zlange beside them; pn_sweep and pn_sweep_peak too, but only on the calling
 * thread (the workspaces, the poles): their worker threads run plain C. Every other call is
 * plain C (pn_ss_create, _copy, _append, pn_fr_copy, pn_fr_eval, pn_sigma_small,
 * pn_sigma_max, pn_mac, pn_whirl_ratio, ...).
 * The serial OpenBLAS that Debian ships (libopenblas0-serial; 0.3.21 in Debian 12 reports
 * "SINGLE_THREADED" and imports no pthread function: it is built without locking, and its
 * buffer pool is shared) must not be entered by two threads at once: call the functions of
 * the LAPACK list, pn_sweep and pn_sweep_peak included, from one thread at a time. A pthreads
 * OpenBLAS (libopenblas0-pthread) locks its shared state, so they may run on several threads
 * at once, each call then perhaps starting OpenBLAS's own threads as well (OpenBLAS advises
 * OPENBLAS_NUM_THREADS=1 in a program with threads of its own). The plain-C calls may run on
 * any number of threads at once, each on its own objects. Sharing: a pn_ss that nobody
 * writes may be read by any number of threads (models are taken as const); a pn_fr is one
 * thread's at a time (pn_fr_eval and pn_fr_set_path write it), so give each thread its own
 * with pn_fr_copy, which reads only what pn_fr_eval never writes and may therefore copy a
 * workspace in use (pn_fr_create, the LAPACK part, runs once); a pn_campbell is stepped by
 * one thread at a time; pn_sigma_small and pn_sigma_max take a work array per thread (or
 * NULL: their own). */
#ifndef PORTNET_H
#define PORTNET_H

#include <stddef.h>

/* The version of libportnet (and of the portnet tool built with it). */
#define PN_VERSION "0.1.0"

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
	PN_EPOLE = 5,       /* a frequency lies on (or numerically at) a pole */
	PN_ECERT = 6        /* a mu certificate fails its check (pn_mu_certify) */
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

/* Block-diagonal append: states [a; b], inputs [a; b], outputs [a; b]. *out is created (it
 * is not a or b); when that fails (PN_ENOMEM) it is zeroed and owns nothing. */
int pn_ss_append(pn_ss *out, const pn_ss *a, const pn_ss *b);

/* Partial channel inversion (docs/MODEL.md §1). The channel is formed by inputs in_idx[0..k-1]
 * and outputs out_idx[0..k-1] (0-based, distinct); the input in_idx[i] swaps place with the
 * output out_idx[i], keeping the positions of every signal in the input and output vectors.
 * D22 = D(out_idx, in_idx) must be invertible: its reciprocal condition number (1-norm,
 * dgecon; 0 when exactly singular, 1 for k = 0) is written to *rcond (may be NULL) and
 * PN_ESINGULAR is returned when it is below PN_RCOND_TOL.
 * *out is created (same nx, nu, ny); on any failure it is zeroed and owns nothing. */
int pn_ss_invert_channels(const pn_ss *sys, const int *in_idx, const int *out_idx, int k,
                          pn_ss *out, double *rcond);

/* Linear-fractional closure (docs/MODEL.md §5): the stacked blocks sys are wired by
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
	int dominant[3];      /* the states that participate most in the mode, descending:
	                         by modal participation |conj(l_i) r_i| (l, r the left and
	                         right eigenvectors), which does not depend on the units of the
	                         states; equal participations by |r_i|, then by index.
	                         -1 where fewer states exist */
	double cond;          /* condition number of the eigenvalue, 1/s (s = |lᴴr|/(|l||r|), of
	                         the balanced A); Inf for a defective one (a Jordan block) */
	double error;         /* its error bound: nx eps |A_bal|_1 cond (Inf when cond is) */
	int zero;             /* 1: a structural zero (re = im = 0 as reported; it was within
	                         its error bound of 0 as computed) */
} pn_mode;

/* Relative tolerance within which two mode frequencies count as equal for sorting. */
#define PN_MODE_FREQ_TIE 1e-9

/* Eigenvalues of A (dgeevx, balanced, with each eigenvalue's condition number) as modes
 * sorted by frequency, then by damping (frequencies equal to PN_MODE_FREQ_TIE relative are
 * ordered by damping). modes must hold nx entries (may be NULL when nx = 0); *count receives
 * the number written (pairs counted once). A with a NaN or Inf entry is PN_EARG; PN_ELAPACK
 * when dgeevx does not converge. What reads as zero is decided by each eigenvalue's own
 * error bound (pn_mode.error), never by a threshold on |A|: an eigenvalue within its bound
 * of 0 is reported as exactly 0 (zero = 1); a complex pair whose real part is below the
 * backward error nx eps |A_bal|_1 (the bound of a perfectly conditioned eigenvalue) reads
 * damping 0, and any larger real part is reported as computed, its uncertainty in error. */
int pn_modes(const pn_ss *sys, pn_mode *modes, int *count);

/* pn_modes with, for mode k (in the same order), its right eigenvector r in
 * right[2 nx k .. 2 nx (k+1) - 1] (nx complex entries, interleaved re, im; unit 2-norm, the
 * largest entry real and positive), its left eigenvector l (lᴴA = λlᴴ) in the same place of
 * left, scaled so that lᴴr = 1 (a defective eigenvalue, lᴴr = 0, leaves l at unit norm), and
 * its participation fractions |conj(l_i) r_i| / sum_j |conj(l_j) r_j| in
 * participation[nx k .. nx (k+1) - 1] (all 0 when the left and right eigenvectors of a
 * defective eigenvalue have disjoint supports). right, left (2 nx² doubles each) and
 * participation (nx² doubles) may each be NULL. */
int pn_modes_vectors(const pn_ss *sys, pn_mode *modes, double *right, double *left,
                     double *participation, int *count);

/* pn_modes_vectors when the model's structure says how many eigenvalues are zero whatever
 * the parameter values (free rigid-body motions, conserved quantities): at most n_zero
 * eigenvalues (a pair counts 2), the smallest in modulus, are reported as 0, and each only
 * if it is within its error bound of 0; every other eigenvalue keeps its frequency and
 * damping however small. n_zero < 0 means the count is not known (pn_modes_vectors). */
int pn_modes_structural(const pn_ss *sys, int n_zero, pn_mode *modes, double *right,
                        double *left, double *participation, int *count);

/* The modes whose frequency |lambda| / 2 pi lies in [f_lo, f_hi] Hz (0 <= f_lo < f_hi), as
 * pn_modes_structural reports them (n_zero likewise; the same fields, decisions and order)
 * into modes (nx entries); *count receives how many. method PN_MODES_DENSE: dgeevx on the
 * whole A, the modes outside the band dropped; PN_MODES_ARNOLDI: shift-invert Arnoldi
 * (ARPACK, with KLU's factors of A - sigma I) on the sparse A, shifts spread over the band
 * until certified disks cover it (modes_band.c says how every mode of the band is found),
 * O(nnz) memory and about O(nnz (modes in the band)) time; PN_MODES_AUTO: Arnoldi from
 * PN_MODES_ARNOLDI_MIN states, dgeevx below (and so the same numbers as pn_modes there).
 * PN_ELAPACK when dgeevx or ARPACK fails, or the band cannot be covered. Uses LAPACK and
 * ARPACK (Fortran with saved state): one call at a time in a process. */
enum { PN_MODES_AUTO = 0, PN_MODES_DENSE = 1, PN_MODES_ARNOLDI = 2 };
#define PN_MODES_ARNOLDI_MIN 800
int pn_modes_band(const pn_ss *sys, int n_zero, double f_lo, double f_hi, int method,
                  pn_mode *modes, int *count);

/* ---- Campbell diagrams (campbell.c) -----------------------------------------------------
 * Modes at successive parameter values, each on a track (a line of the diagram) followed by
 * eigenvector correlation, and labelled forward or backward whirl where that can be told. */

/* Modal assurance criterion |aᴴb|² / (|a|² |b|²) of two complex n-vectors (interleaved):
 * 1 for the same shape, 0 for orthogonal shapes (and when either vector is zero). */
double pn_mac(int n, const double *a, const double *b);

/* Whirl coordinates of one rotor: x and y are the state indices of two components of its
 * motion along axes e1, e2 of the plane normal to the spin axis n = e1 x e2 (two
 * translations, or two rotations, of one point; or any pair obtained from those by a fixed
 * rotation in that plane, such as a flywheel's x1, x2 of docs/MODEL.md §4); sense is the sign of
 * the spin about n (+1, -1; 0 for a rotor at rest, which is then left out). */
typedef struct {
	int x, y;
	int sense;
} pn_whirl_axes;

/* The whirl ratio of a mode with right eigenvector v (nx complex, interleaved): the motion
 * of a component pair is x(t) = Re(X e^{λt}), y(t) = Re(Y e^{λt}) with Im λ > 0, an ellipse
 * swept at the rate ω = Im λ, whose mean angular momentum x ẏ − y ẋ is −ω Im(conj(X) Y).
 *   w = Σ_k sense_k (−2 Im(conj(X_k) Y_k)) / Σ_k (|X_k|² + |Y_k|²)        in [−1, 1]
 * w = +1: a circular orbit in the sense of the spin (forward whirl); −1: circular against it
 * (backward whirl); 0: a straight-line orbit, which has no sense. For an ellipse of semi-axes
 * a >= b, |w| = 2ab / (a² + b²). Returns 0 when every pair is zero or has sense 0. */
double pn_whirl_ratio(int nx, const double *v, int n_axes, const pn_whirl_axes *axes);

enum { PN_WHIRL_BACKWARD = -1, PN_WHIRL_UNKNOWN = 0, PN_WHIRL_FORWARD = 1 };

/* A mode is labelled forward or backward only when it is oscillatory, the whirl coordinates
 * take part in it (at least PN_WHIRL_MIN_SHARE of its participation: far above rounding,
 * small because the gyroscopic states' share grows from 0 with the spin), and
 * |w| >= PN_WHIRL_MIN_RATIO (an orbit at least 0.27 as wide as it is long): elsewhere the
 * sense cannot be told. */
#define PN_WHIRL_MIN_SHARE 1e-6
#define PN_WHIRL_MIN_RATIO 0.5

/* Eigenvalues within this relative distance of each other count as repeated (their
 * eigenvectors are then any basis of a shared eigenspace). */
#define PN_CAMPBELL_DEGENERATE 1e-6
/* A mode whose best assignment has a correlation below this starts a new track. */
#define PN_CAMPBELL_MIN_MAC 0.1

typedef struct {
	pn_mode mode;
	int track;       /* the line: the same id at every step for one physical mode (0, 1, ...) */
	double mac;      /* correlation with the track's reference shape (the left-right MAC of
	                    campbell.c, in [0, 1]); 1 for a new track */
	double whirl;    /* pn_whirl_ratio of the eigenvector */
	double share;    /* participation fraction of the whirl coordinates */
	int sense;       /* PN_WHIRL_FORWARD, PN_WHIRL_BACKWARD or PN_WHIRL_UNKNOWN */
} pn_campbell_point;

/* Workspace for one diagram of models with nx states; pn_campbell_destroy frees it. */
typedef struct pn_campbell pn_campbell;
int pn_campbell_create(pn_campbell **cb, int nx);
void pn_campbell_destroy(pn_campbell *cb);

/* The modes of sys (the next parameter value; sys->nx must be the workspace's nx), sorted as
 * pn_modes sorts them, each on its track, into points (nx entries; *count written). The
 * first step starts one track per mode. See campbell.c for the tracking rules. */
int pn_campbell_step(pn_campbell *cb, const pn_ss *sys, int n_axes, const pn_whirl_axes *axes,
                     pn_campbell_point *points, int *count);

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
/* *fr = a second workspace for the same model (another thread's), without redoing the
 * balancing, Hessenberg reduction and eigen-decomposition: it gives bitwise the same
 * results. Reads only what pn_fr_eval never writes, so src may be in use meanwhile. */
int pn_fr_copy(pn_fr **fr, const pn_fr *src);

/* The path pn_fr_eval takes. pn_fr_create also diagonalises the balanced A; when the
 * eigenvector basis V is well conditioned (|V|_1 |V^-1|_1 <= PN_FR_MODAL_KAPPA) the modal
 * path sums the modes, O(nx nu ny) per point, with an error near eps times that bound;
 * otherwise (a defective or nearly defective A), and at omega = 0, the Hessenberg path runs.
 * The direct path: complex LU with partial pivoting of j omega I - A in the model's own
 * coordinates (permuted and scaled by powers of two only), refined once, O(nx^3) per point
 * (as the dense oracle, but plain C and thread-safe). The Hessenberg and modal paths change
 * coordinates first, which is stable only in norm: an entry of G far below the largest
 * carries an error near eps kappa max|G|, and where all of G rolls off by cancellation (an
 * angle driven by a force at high frequency) the fast result alone can be off by more than
 * G itself (a factor 8 on pointing.pn at 100 kHz). PN_FR_PATH_AUTO therefore checks every
 * point (PN_FR_FAST_RTOL below) and takes the direct path where the fast one would not keep
 * σ̄ to 1e-10; the sweeps take the direct path throughout whenever single entries are
 * returned (PN_SWEEP_RESPONSE, a channel's peak). */
#define PN_FR_MODAL_KAPPA 1e4
/* On PN_FR_PATH_AUTO every point's fast result (modal or Hessenberg) comes with an estimate
 * of its error, from the measured defect of the first two moments (C B, C A B) of the
 * transformed model against the model itself, times the sum of the moduli the point's
 * result cancels from. Where that estimate exceeds PN_FR_FAST_RTOL of the largest entry of G
 * (times sqrt(ny nu), so that it bounds the relative error of σ̄ as well), pn_fr_eval takes
 * the direct path at that point instead: so singular values too keep about 10 digits where G
 * rolls off by cancellation (pointing.pn's angles above 100 Hz). */
#define PN_FR_FAST_RTOL 1e-10
/* The direct path's elimination is dense (fr_direct.c, O(nx^3) per point) or sparse (KLU,
 * fr_sparse.c: O(nnz(L + U)) per point, nnz(A) on the chains and appendage models); the
 * two give the same accuracy (the same coordinates, refinement and condition estimate).
 * PN_FR_PATH_DIRECT chooses: sparse from nx >= 100 (faster at every size measured from
 * there, sparse or not; docs/DESIGN.md gives the figures), dense below. */
enum {
	PN_FR_PATH_AUTO = 0,        /* modal when V is well conditioned, else Hessenberg: what
	                               pn_fr_create sets */
	PN_FR_PATH_MODAL = 1,       /* reported by pn_fr_get_path only: AUTO chose the modes */
	PN_FR_PATH_HESSENBERG = 2,  /* the balanced Hessenberg form (tests, benchmarks) */
	PN_FR_PATH_DIRECT = 3,      /* the model's own coordinates: every entry accurate; dense
	                               or sparse LU by the rule above */
	PN_FR_PATH_SPARSE = 4,      /* the direct path by sparse LU whatever the rule says (and
	                               what pn_fr_get_path reports when DIRECT chose it) */
	PN_FR_PATH_DENSE_LU = 5     /* the direct path by dense LU whatever the rule says
	                               (reported as DIRECT) */
};
/* Sets the path of fr: PN_FR_PATH_AUTO, _HESSENBERG, _DIRECT, _SPARSE or _DENSE_LU, any
 * number of times and in any order (no path loses what the workspace holds). PN_EARG for a
 * NULL fr or another value, and for AUTO or HESSENBERG on a workspace made for the direct
 * path alone (pn_fr_create_path). pn_fr_copy gives the copy the source's path. */
int pn_fr_set_path(pn_fr *fr, int path);
/* The path pn_fr_eval takes at omega != 0: PN_FR_PATH_MODAL, _HESSENBERG, _DIRECT or
 * _SPARSE (never AUTO or DENSE_LU); PN_EARG for a NULL fr. With nx = 0 every path is G = D
 * (reported as HESSENBERG, or DIRECT when a direct path is set). */
int pn_fr_get_path(const pn_fr *fr);
/* pn_fr_create, then pn_fr_set_path(path). For PN_FR_PATH_DIRECT, _SPARSE or _DENSE_LU the
 * workspace is made for the direct path alone: no Hessenberg reduction and no
 * eigen-decomposition, the O(nx^3) setup a per-entry sweep does not use (1.3 s of CPU at
 * 1012 states, 0.1 s left). */
int pn_fr_create_path(pn_fr **fr, const pn_ss *sys, int path);

/* G(j omega) = C (j omega I - A)^-1 B + D into G (ny*nu complex, 2*ny*nu doubles).
 * *rcond (may be NULL) receives the estimated reciprocal 1-norm condition number of
 * j omega I - A in the path's coordinates: H, the balanced Hessenberg form, on the
 * Hessenberg path; the balanced A on the direct path; a lower bound from the eigenvalues on
 * the modal path (1 when nx = 0). When it is below
 * PN_FR_RCOND_TOL, or the result would not be finite, PN_EPOLE is returned and G is left
 * untouched: never an inf or NaN (one exception: where a fast result was refused as
 * inaccurate and the direct path then finds the point on a pole, G holds that refused
 * result; the status says not to use it). */
int pn_fr_eval(pn_fr *fr, double omega, double *G, double *rcond);

/* The same G by a dense complex LU of j omega I - A (zgetrf, zgecon, zgetrs): O(nx^3) per
 * frequency, no balancing. The test oracle for pn_fr_eval; same statuses and rcond meaning
 * (here of j omega I - A itself). */
int pn_fr_dense(const pn_ss *sys, double omega, double *G, double *rcond);

/* Singular values of the ny*nu complex matrix G (interleaved, as above), descending, into
 * sv[0 .. min(ny, nu) - 1] (zgesvd, values only). */
int pn_sigma(int ny, int nu, const double *G, double *sv);

/* The same singular values by QR-preconditioned one-sided Jacobi in plain C (sigma_jacobi.c): no
 * BLAS or LAPACK, so safe to call from any number of threads. Every value is within about
 * 10 eps σ̄ for the sizes of a sweep (measured up to 12 x 12; the rounding of the rotations
 * grows like sqrt(k sweeps): 24 eps σ̄ at 40 x 40), and the small ones keep high relative
 * accuracy when G is well conditioned after scaling its columns (or its rows). work holds
 * pn_sigma_work_size(ny, nu) doubles, or is NULL (then it is allocated and freed). */
int pn_sigma_small(int ny, int nu, const double *G, double *sv, double *work);
/* σ̄ alone, the largest singular value, exactly (within 3 eps, measured) and more cheaply:
 * the largest eigenvalue of the min(ny, nu)-square Gram matrix, by tridiagonal reduction and
 * Laguerre's iteration checked by Sturm counts (bisection where they disagree). Plain C,
 * thread-safe; work as for pn_sigma_small. */
int pn_sigma_max(int ny, int nu, const double *G, double *smax, double *work);
size_t pn_sigma_work_size(int ny, int nu);

/* |z| and arg z in degrees, in (−180, 180], of z = re + j im; either output may be NULL. */
void pn_mag_phase(double re, double im, double *mag, double *phase_deg);

/* ---- sweeps (sweep.c) ---------------------------------------------------------------------
 * Many models (one per parameter value; all with the same nu and ny) at many frequencies,
 * on threads. Results are bitwise identical for every thread count. */

enum {
	PN_SWEEP_RESPONSE = 0,   /* G: 2 ny nu doubles per point, interleaved as above */
	PN_SWEEP_SIGMA = 1,      /* the min(ny, nu) singular values, descending */
	PN_SWEEP_SIGMA_MAX = 2   /* σ̄ alone: 1 double */
};

typedef struct {
	int what;      /* PN_SWEEP_* */
	int dense;     /* 0: balanced Hessenberg (pn_fr_eval); 1: the dense-LU oracle
	                  (pn_fr_dense), which always runs on the calling thread only */
	int threads;   /* >= 1: the calling thread plus threads - 1 workers */
} pn_sweep_opts;

/* Doubles per point for what, or -1 for an unknown what. */
int pn_sweep_width(int what, int ny, int nu);

/* The point (model m, frequency k) goes to values + width (k + n_freq m) and, when rcond is
 * not NULL, its condition estimate to rcond[k + n_freq m]. omega[] in rad/s. On failure
 * (PN_EPOLE: a frequency on a pole) *bad_model and *bad_freq (may be NULL) name the first
 * failing point in (model, frequency) order, and the values are unspecified; else both are
 * set to -1. */
int pn_sweep(int n_models, const pn_ss *models, int n_freq, const double *omega,
             const pn_sweep_opts *opts, double *values, double *rcond, int *bad_model,
             int *bad_freq);

/* What pn_sweep_peak measures, and on how many threads. */
typedef struct {
	int out, in;   /* the gain |G(out, in)| of one channel (0-based), or both -1 for σ̄(G) */
	int threads;   /* >= 1: the calling thread plus threads - 1 workers */
} pn_sweep_peak_opts;

/* Peak gain of each model over the band of the ascending grid omega[0 .. n_freq-1] (rad/s),
 * of what opts names. w_peak[m] and g_peak[m] receive the refined peak of model m (see
 * sweep.c for the method). On PN_EPOLE, *bad_model and *bad_omega name the first model and
 * the frequency that fell on a pole. */
int pn_sweep_peak(int n_models, const pn_ss *models, int n_freq, const double *omega,
                  const pn_sweep_peak_opts *opts, double *w_peak, double *g_peak, int *bad_model,
                  double *bad_omega);

/* ---- extrema of functions of one variable (extremum.c) ------------------------------------
 * For results that must be the true extremum, not a sample of it: the caller samples on a
 * grid that resolves the shape (augmented with pn_resonance_points where it knows the
 * poles), and every local maximum of the samples is refined between its neighbours. */

/* f at x into values[0 .. n_values-1]; returns 0, or a status that stops the search and is
 * returned as it is. A value that is not finite stops it too (PN_EARG). */
typedef int (*pn_extremum_fn)(void *ctx, double x, double *values);

typedef struct {
	int n_values;    /* functions of x (all computed by one call), each maximised on its own */
	int log_x;       /* 1: refine on log x (a positive grid), 0: on x */
	double xtol;     /* the final bracket, relative to x (log_x) or to the band's largest |x|,
	                    on top of sqrt(eps) |u| in the search variable u; 0 is allowed */
	int max_evals;   /* calls per refinement at most; 0: 200 */
} pn_extremum_opts;

enum { PN_EXTREMUM_INTERIOR = 0, PN_EXTREMUM_LOWER_EDGE = 1, PN_EXTREMUM_UPPER_EDGE = 2 };

/* The largest value of each function over [grid[0], grid[n-1]], from the caller's samples
 * values[n_values k + j] = f_j(grid[k]) (grid ascending; ties allowed): every interior local
 * maximum of the samples is refined by Brent's method between its two neighbours, each edge
 * between itself and its neighbour; the largest result is x_max[j], f_max[j] (n_values each),
 * and where[j] (may be NULL) says whether it is a band edge's own value (PN_EXTREMUM_*).
 * work holds n_values doubles. Accuracy: see extremum.c. Plain C; f is called on the
 * calling thread, one call at a time. */
int pn_extremum_max(pn_extremum_fn f, void *ctx, const pn_extremum_opts *opts, int n,
                    const double *grid, const double *values, double *work, double *x_max,
                    double *f_max, int *where);

/* Points that resolve a resonance at its own scale: center + k half_width for
 * k = 0, +-1/4, +-1/2, +-1, +-2, +-4, those strictly inside (lo, hi), into points
 * (PN_RESONANCE_POINTS at most); returns how many. For a pole lambda of a frequency
 * response: center Im lambda, half_width |Re lambda|. */
#define PN_RESONANCE_POINTS 11
int pn_resonance_points(double center, double half_width, double lo, double hi, double *points);

/* ---- structured singular value and worst-case gain (mu.c, mu_descent.c, mu_upper.c,
 * mu_lower.c, mu_slicot.c, mu_worst.c, mu_worst_lower.c; docs/ROBUST.md) -------------------
 * The loop is w = Delta z, z = M w. Delta = blockdiag(Delta_1, ..., Delta_m), in the order of
 * the blocks given, block k of size r_k:
 *   PN_MU_REAL     delta_k I_{r_k}, delta_k real (a repeated real scalar: an uncertain param)
 *   PN_MU_COMPLEX  delta_k I_{r_k}, delta_k complex (a repeated complex scalar)
 *   PN_MU_FULL     a full complex r_k x r_k block (unmodelled dynamics, a performance block)
 * n = r_1 + ... + r_m. mu(M) = 1 / min{ sigma_max(Delta) : Delta structured, det(I - M Delta)
 * = 0 } (0 when no structured Delta makes I - M Delta singular).
 * Matrices are complex, interleaved, column-major as in the frequency response section: M
 * (n x n) element (i, j) is M[2 (i + n j)] + j M[2 (i + n j) + 1]; leading dimension n.
 *
 * Certificate (Fan, Tits & Doyle 1991; Young, Newlin & Doyle 1995): beta with D, G (n x n,
 * same layout) such that
 *     M^H D M + j (G M - M^H G) - beta^2 D  <=  0                                  (LMI)
 * where D is Hermitian positive definite and G Hermitian, both block-diagonal in the
 * structure: on a PN_MU_REAL block D_k and G_k are any Hermitian r_k x r_k blocks; on a
 * PN_MU_COMPLEX block D_k is any Hermitian positive definite r_k x r_k block and G_k = 0; on a
 * PN_MU_FULL block D_k = d_k I (d_k > 0) and G_k = 0; every entry outside the diagonal
 * blocks is 0. (LMI) implies mu(M) <= beta: a bound, whatever the optimiser did, once it is
 * checked. "Certified" means: pn_mu_certify accepted it. Every upper bound these functions
 * return has been through pn_mu_certify (or, for a gain, pn_worst_gain_certify) before it
 * is returned.
 * Threads: every pn_mu_* and pn_worst_* call uses LAPACK (zheevd; zgesvd, zgeev, zpotrf,
 * zgetrf and SLICOT's AB13MD as stated below), so the rule of the LAPACK list at the top of
 * this header applies to them. They keep no state between calls. */

enum { PN_MU_REAL = 1, PN_MU_COMPLEX = 2, PN_MU_FULL = 3 };

typedef struct {
	int type;   /* PN_MU_REAL, PN_MU_COMPLEX or PN_MU_FULL */
	int size;   /* r_k >= 1 */
} pn_mu_block;

/* A certificate. D and G are the caller's, 2 n^2 doubles each (n x n complex). */
typedef struct {
	double beta;
	double *D, *G;
} pn_mu_cert;

/* How far above the claimed beta pn_mu_certify may move it to absorb rounding: a
 * certificate tight to the last bit (beta = sigma_max for one full block) has lambda_max of
 * (LMI) at 0 up to rounding, and is accepted at beta (1 + PN_MU_CERT_SLACK) at most. */
#define PN_MU_CERT_SLACK 1e-8

/* Options; NULL means every field 0 (the defaults). */
typedef struct {
	int method;       /* PN_MU_METHOD_*: the upper-bound optimiser */
	int warm;         /* 1: cert->D and cert->G on entry hold a start (a certificate of a
	                     nearby matrix: the previous frequency); 0: start from scratch */
	int max_iter;     /* optimiser iterations at most; 0: 300 (40 from a warm start) */
	unsigned seed;    /* the random starts and samples of the lower bounds (reproducible) */
	int samples;      /* pn_worst_gain_lower: random points in the box; 0: 64 */
	int vertices_log2;/* pn_worst_gain_lower: all 2^k vertices when k <= this (at most 16);
	                     0: 10. Beyond, 2^this vertices at random */
	int diagonal;     /* upper bounds: 1 searches diagonal D and G only (faster, and a
	                     repeated scalar is then bounded as independent ones); 0: full
	                     Hermitian D_k, G_k on scalar blocks up to 8 x 8 */
} pn_mu_opts;

enum {
	PN_MU_METHOD_AUTO = 0,   /* own D-G descent (mu_upper.c) for every structure */
	PN_MU_METHOD_OWN = 1,    /* the same, explicitly */
	PN_MU_METHOD_SLICOT = 2  /* SLICOT AB13MD (Fan-Tits-Doyle), which takes real blocks of
	                            size 1 and PN_MU_FULL blocks only (PN_EARG otherwise): the
	                            cross-check of the own optimiser; its D, G still go through
	                            pn_mu_certify */
};

/* Doubles of work that any pn_mu_* call on this structure needs (pn_mu_upper with
 * PN_MU_METHOD_SLICOT included); 0 for an invalid structure. work may also be NULL in every
 * call: it is then allocated and freed (PN_ENOMEM when that fails). */
size_t pn_mu_work_size(int n_blocks, const pn_mu_block *blocks);

/* The independent check of a certificate. Checks, in this order and exactly (bit for bit):
 * the structure of D and G (zero outside the blocks, Hermitian, d_k I on full blocks,
 * G = 0 off the real blocks); D > 0 (each block's smallest eigenvalue, zheevd, above its
 * rounding margin); then (LMI) at beta: H = the left side is formed in double precision,
 * congruence-scaled by S = diag(2^-e_i) (e_i = round(log2 D_ii / 2): exact, so H <= 0 iff
 * S H S <= 0), and its largest eigenvalue (zheevd) must satisfy
 *     lambda_max(S H S) + margin <= 0,
 *     margin = 4 (n + 2) eps || S (|M|^T|D||M| + |G||M| + (|G||M|)^T + beta^2|D|) S ||_F
 *              + 2 n eps ||S H S||_F
 * (the first term bounds the rounding of forming H entry by entry, the second zheevd's
 * backward error; eps = DBL_EPSILON). When the test fails by less than the slack, beta is
 * raised to the smallest value that the eigenvalues say passes, at most
 * beta (1 + PN_MU_CERT_SLACK), and the whole test is run again there.
 * PN_OK: *beta_checked (>= cert->beta) is a proven upper bound of mu(M). PN_ECERT: the
 * certificate is wrong (structure, D not positive definite, or the LMI fails), and
 * *beta_checked is INFINITY. PN_EARG for a bad structure, NULL, a non-finite entry or a
 * negative beta; PN_ELAPACK when zheevd fails. */
int pn_mu_certify(int n_blocks, const pn_mu_block *blocks, const double *M,
                  const pn_mu_cert *cert, double *beta_checked, double *work);

/* What a certificate (cert->D, cert->G; cert->beta ignored) leaves at beta: (LMI) is checked
 * as pn_mu_certify does (S from D, then S equilibrating H), without raising beta, and
 * *room = -(lambda_max(S H S) + margin), > 0 when it is proven; norms receive ||S D S||_F,
 * ||S G S||_F and ||S^-1 M S||_F and exponents (n ints) the e of S = diag(2^-e). Then for any
 * E with ||S^-1 E S||_2 <= x, where 2 norms[0] norms[2] x + norms[0] x^2 + 2 norms[1] x <= *room,
 * (LMI) still holds for M + E at beta (the change of S H S is bounded by that sum): the room
 * covers a neighbourhood of M (docs/ROBUST.md, Robust stability margin). PN_OK when proven,
 * PN_ECERT otherwise (*room <= 0 then, -INFINITY for a bad structure or D not > 0). */
int pn_mu_certify_room(int n_blocks, const pn_mu_block *blocks, const double *M, const pn_mu_cert *cert,
                       double beta, double *room, double norms[3], int *exponents, double *work);

/* An upper bound of mu(M) with its certificate: cert->beta, cert->D, cert->G are written,
 * and cert->beta is the bound pn_mu_certify returned for them (certified). The scalings are
 * searched over full Hermitian D_k, G_k on scalar blocks up to 8 x 8 (diagonal ones beyond,
 * and everywhere with opts->diagonal: a repeated scalar delta I_r is then bounded as r
 * independent ones, which diagonal scalings cannot tell apart), d_k I on full blocks: valid
 * always, the least bound of that set as far as the search gets (docs/ROBUST.md). When the search's certificate fails
 * the check at beta (1 + r) for every r of 0, 1e-9, 1e-8, .., 1e-3 (a certificate at the
 * edge of the scalings' range is tight only to what forming the LMI rounds), the unscaled
 * one (D = I, G = 0, beta = sigma_max(M)) is certified instead. Statuses as
 * pn_mu_certify's; PN_ECERT only when no certificate passed. */
int pn_mu_upper(int n_blocks, const pn_mu_block *blocks, const double *M,
                const pn_mu_opts *opts, pn_mu_cert *cert, double *work);

/* A lower bound of mu(M), attained: *lower = 1 / sigma_max(Delta) for the structured Delta
 * written to delta (n x n complex, 2 n^2 doubles; may be NULL) at which I - M Delta is
 * singular, checked: sigma_min(I - M Delta) <= PN_MU_LOWER_TOL (1 + ||M||_2 ||Delta||_2)
 * (zgesvd). scalars (2 n_blocks doubles, interleaved; may be NULL) receives each scalar
 * block's delta_k (real blocks: imaginary part 0) and 0 for full blocks. When no such Delta
 * was found, *lower = 0 (a valid bound) and delta, scalars are 0. Method: a power iteration
 * of Young & Doyle's kind for mixed mu (mu_lower.c) from opts->seed's starts. Real mu is not
 * continuous in M: on a purely real structure a complex M generically has real mu 0, and 0
 * is then the right answer. */
#define PN_MU_LOWER_TOL 1e-8
int pn_mu_lower(int n_blocks, const pn_mu_block *blocks, const double *M,
                const pn_mu_opts *opts, double *lower, double *delta, double *scalars,
                double *work);

/* ---- worst-case gain over a box of real parameters (mu_worst.c, mu_worst_lower.c) ----
 * M = [M11 M12; M21 M22] at one frequency: (n + n_out) x (n + n_in) complex, interleaved,
 * column-major, leading dimension n + n_out; M11 is n x n with n = sum of the block sizes,
 * M22 (n_out x n_in) the nominal response from the n_in inputs to the n_out outputs. The
 * uncertain response at Delta (the structure's blocks; for parameters all PN_MU_REAL with
 * delta_k in [-1, 1]) is
 *     Fu(M, Delta) = M22 + M21 Delta (I - M11 Delta)^-1 M12,
 * and its gain sigma_max(Fu) (|Fu| for n_out = n_in = 1, one channel).
 *
 * The upper bound gamma: sigma_max(Fu(M, Delta)) <= gamma for every structured Delta with
 * sigma_max(Delta) < 1 (every delta in the open box (-1, 1)^m, and by continuity in the
 * closed one wherever I - M11 Delta stays invertible), and I - M11 Delta is invertible
 * there. By the main loop theorem it is certified as mu of the augmented problem: with
 * p = max(n_out, n_in), the square matrix of order N = n + p
 *     M_gamma = [M11  M12; M21/gamma  M22/gamma]   padded with zero rows (n_out < n_in) or
 *               zero columns (n_in < n_out) of the performance part to N x N,
 * and the structure (blocks, then one PN_MU_FULL block of size p), the certificate is
 * (beta = 1, D, G) for M_gamma (N x N each; D's last block is gamma^2 I, G's 0): what
 * pn_mu_certify accepts. pn_worst_gain_certify does that construction and check. */

/* Doubles of work for pn_worst_gain_upper, _lower and _certify on this problem; 0 for an
 * invalid one. work may be NULL as for pn_mu_* (allocated and freed). */
size_t pn_worst_work_size(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in);

/* Checks that (1, cert->D, cert->G) certifies gamma (cert->beta is ignored): builds M_gamma
 * and calls pn_mu_certify on it. When the check passes at 1 (1 + s) only (s <= the slack),
 * gamma is raised to the value at which it passes at 1 exactly, and checked again there.
 * PN_OK: *gamma_checked (>= gamma) is a proven bound of the gain. PN_ECERT otherwise
 * (*gamma_checked = INFINITY). gamma must be finite and > 0. */
int pn_worst_gain_certify(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                          const double *M, double gamma, const pn_mu_cert *cert,
                          double *gamma_checked, double *work);

/* The least gamma the search finds with its certificate: *gamma is what
 * pn_worst_gain_certify returned for (gamma, cert), so certified; cert->D and cert->G
 * (N x N, N = n + max(n_out, n_in)) are written and cert->beta = 1. The scalings: as for
 * pn_mu_upper on the parameter blocks (full D_k, G_k, or diagonal with opts->diagonal:
 * cheaper, looser on repeated parameters; docs/ROBUST.md has both measured); gamma is minimised directly
 * (the LMI is linear in D, G and gamma^2: one Schur complement per step, no bisection).
 * When robust stability itself cannot be certified (mu of M11 not below 1 by the same
 * scalings: the box may contain a singular point), *gamma = INFINITY, cert->beta = INFINITY,
 * and PN_OK is returned: an infinite bound is the honest answer there. PN_ECERT (gamma
 * INFINITY) when the search's certificate fails the check even at gamma (1 + 1e-3). The
 * search keeps a relative margin of 1e-7 of robust stability (mu_descent.c), and the
 * certified gamma may sit up to 1e-5 above the least one the scalings reach where that is
 * approached only as a d_i -> 0 (a parameter whose worst value is inside its range:
 * measured on the mass-spring-damper of tests/unit/test_mu_worst.c). opts->warm: cert
 * holds the scalings of a previous successful call on the same structure (the previous
 * frequency's); a cert with beta INFINITY is not a start. */
int pn_worst_gain_upper(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                        const double *M, const pn_mu_opts *opts, double *gamma,
                        pn_mu_cert *cert, double *work);

/* Certifies the gain bound gamma through the mu upper bound of the augmented problem itself
 * (the robust-performance formulation): pn_mu_upper on M_gamma with the structure plus one
 * PN_MU_FULL block of size max(n_out, n_in) (opts as for pn_mu_upper; opts->warm: cert holds
 * a previous call's scalings on the same structure). When its certified bound is at most 1,
 * the scalings, scaled so that D's last block is gamma^2 I (the LMI is homogeneous in D, G),
 * go through pn_worst_gain_certify: PN_OK and *gamma_checked (>= gamma) proven, cert then
 * the gain certificate (N x N, beta 1). PN_ECERT (*gamma_checked INFINITY) when the mu bound
 * is above 1 or the check fails. A second route to the same guarantee as
 * pn_worst_gain_upper: the gain search minimises gamma directly, and can stall far above the
 * optimum where a real parameter's worst value lies inside its range (docs/ROBUST.md); the mu
 * search at a gamma just above an attained lower bound does not. work: as for
 * pn_worst_gain_certify (may be NULL); the mu search allocates its own (PN_ENOMEM). */
int pn_worst_gain_upper_mu(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                           const double *M, const pn_mu_opts *opts, double gamma,
                           pn_mu_cert *cert, double *gamma_checked, double *work);

/* An attained gain: *gain = sigma_max(Fu(M, Delta)) at the deltas written to deltas
 * (n_blocks values in [-1, 1]), which are the best of: every vertex of the box (2^m of them
 * for m <= opts->vertices_log2, else 2^vertices_log2 at random), the centre, opts->samples
 * uniform random points (seeded: reproducible), then a local search from the best of those
 * (coordinate steps of 0.25 halved to 1e-2, with a parabola step where neither side gains). Every block must be PN_MU_REAL (PN_EARG
 * otherwise). *gain <= the certified upper bound always (a test). PN_EILLPOSED when a
 * visited point makes I - M11 Delta singular (rcond below PN_RCOND_TOL): deltas then holds
 * that point and *gain = INFINITY (the box is not robustly stable). */
int pn_worst_gain_lower(int n_blocks, const pn_mu_block *blocks, int n_out, int n_in,
                        const double *M, const pn_mu_opts *opts, double *gain,
                        double *deltas, double *work);

#ifdef __cplusplus
}
#endif
#endif
