/* freqresp.c — frequency response G(jω) = C (jωI − A)^-1 B + D and its singular values.
 *
 * pn_fr is the fast path (as SLICOT TB05AD and MATLAB freqresp): once per model, balance A
 * (dgebal, permute and scale) and reduce it to upper Hessenberg form H = Qᵀ T⁻¹ A T Q
 * (dgehrd, dorghr), carrying B and C along; then each frequency costs one pivoted complex
 * Hessenberg LU of jωI − H, O(nx²), and O(nx²) per input column for the solves.
 * A 1-norm condition estimate (Hager/Higham, the steps of zlacn2) of jωI − H is computed at
 * every point:
 * a point on or numerically at a pole is refused with PN_EPOLE instead of producing inf/NaN.
 * When the eigenvector basis of H is well conditioned, pn_fr_eval sums the modes instead
 * (fr_modal.c), except at ω = 0. Either fast result is kept only where its error estimate
 * (fr_error.c) allows; elsewhere the point is solved on the direct path.
 * pn_fr_dense is the dense-LU oracle (zgetrf/zgecon/zgetrs of jωI − A) for the tests. */
#include "portnet.h"

#include "fr_direct.h"
#include "fr_error.h"
#include "fr_modal.h"
#include "fr_sparse.h"
#include "small_matrix.h"
#include "storage.h"

#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct pn_fr {
	int nx, nu, ny;
	double *H;              /* nx*nx upper Hessenberg (zeros below the subdiagonal) */
	double *B, *C, *D;      /* Qᵀ T⁻¹ B (nx*nu), C T Q (ny*nx), D (ny*nu) */
	double complex *Z;      /* nx*nx: jωI − H, then its LU factors */
	double complex *mult;   /* nx: elimination multiplier of step k */
	double complex *rpiv;   /* nx: 1 / U(k, k), so that the solves multiply instead of divide */
	unsigned char *swapped; /* nx: rows k and k+1 were interchanged at step k */
	double complex *X;      /* nx*nu: (jωI − H)^-1 B */
	double complex *w;      /* nx: the condition estimate's vector */
	double complex *G;      /* ny*nu: the response before it is checked and copied out */
	FrModal *modal;         /* the modal path, when the eigenvector basis of H is well
	                           conditioned (fr_modal.c); NULL otherwise */
	int path;               /* PN_FR_PATH_AUTO, _HESSENBERG or _DIRECT (fr_direct.c, on the
	                           model as given) */
	double *A0, *B0, *C0;   /* the model balanced (permuted, scaled), for the direct path */
	double complex *R;      /* nx*nu: the direct path's residual, then its correction */
	int *piv;               /* nx: the direct path's row interchanges */
	int reduced;            /* 1: H, B, C hold the Hessenberg form (and modal is made);
	                           0: a workspace for the direct path only (pn_fr_create_path) */
	FrSparse *sparse;       /* the direct path by sparse LU (fr_sparse.c), or NULL */
	int sparse_pays;        /* the cost rule chose it for PN_FR_PATH_DIRECT */
	double eta;             /* the Hessenberg form's measured accuracy (fr_error.h) */
	long fallbacks;         /* points where PN_FR_PATH_AUTO took the direct path */
};

static int from_lapack(lapack_int info)
{
	if (info == LAPACK_WORK_MEMORY_ERROR || info == LAPACK_TRANSPOSE_MEMORY_ERROR)
		return PN_ENOMEM;
	if (info < 0)
		return PN_EARG;   /* sizes are validated: LAPACKE's NaN check refused a matrix */
	return info > 0 ? PN_ELAPACK : PN_OK;
}

/* CMPLX is C11 but glibc hides it from clang. re + im*I differs from it only when im is
 * infinite or NaN, and every value that reaches here is finite (inputs are checked). */
static double complex make_complex(double re, double im) { return re + im * I; }

static int ld(int rows) { return rows > 0 ? rows : 1; }

static int matrix_ok(const double *m, int rows, int cols)
{
	return rows >= 0 && cols >= 0 && (m != NULL || rows == 0 || cols == 0);
}

static int all_finite(const double *a, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

/* A model whose matrices exist and hold only finite numbers: LAPACK would otherwise turn
 * a NaN into a silent garbage response. */
static int ss_ok(const pn_ss *s)
{
	return s != NULL && matrix_ok(s->A, s->nx, s->nx) && matrix_ok(s->B, s->nx, s->nu)
	       && matrix_ok(s->C, s->ny, s->nx) && matrix_ok(s->D, s->ny, s->nu)
	       && all_finite(s->A, count(s->nx, s->nx)) && all_finite(s->B, count(s->nx, s->nu))
	       && all_finite(s->C, count(s->ny, s->nx)) && all_finite(s->D, count(s->ny, s->nu));
}

static int response_to_user(int ny, int nu, const double complex *G, double *out)
{
	size_t n = count(ny, nu);
	for (size_t i = 0; i < n; i++)
		if (!isfinite(creal(G[i])) || !isfinite(cimag(G[i])))
			return PN_EPOLE;   /* overflow on a near-pole point; nothing is written */
	for (size_t i = 0; i < n; i++) {
		out[2 * i] = creal(G[i]);
		out[2 * i + 1] = cimag(G[i]);
	}
	return PN_OK;
}

/* G = C X + D, X complex nx*nu. */
static void output_map(int nx, int nu, int ny, const double *C, const double complex *X,
                       const double *D, double complex *G)
{
	for (int j = 0; j < nu; j++)
		for (int i = 0; i < ny; i++) {
			double complex s = D[i + count(ny, j)];
			for (int p = 0; p < nx; p++)
				s += C[i + count(ny, p)] * X[p + count(nx, j)];
			G[i + count(ny, j)] = s;
		}
}

/* ---- balancing and Hessenberg reduction (once per model) ------------------------------ */

/* The direct path's model: A, B, C after dgebal's permutation and power-of-two scaling, which
 * change no entry's digits and keep every structural zero (an orthogonal reduction keeps
 * neither), and make the condition of jωI − A that of the balanced matrix: unbalanced, it is
 * up to 1e5 times worse on the netlists, and points far from any pole were refused. */
static void keep_balanced(struct pn_fr *fr)
{
	int n = fr->nx;
	memcpy(fr->A0, fr->H, sizeof(double) * count(n, n));
	if (fr->nu > 0)
		memcpy(fr->B0, fr->B, sizeof(double) * count(n, fr->nu));
	if (fr->ny > 0)
		memcpy(fr->C0, fr->C, sizeof(double) * count(fr->ny, n));
}

/* B ← Qᵀ B and C ← C Q, through tmp (nx * max(nu, ny)). */
static void transform_inputs_outputs(struct pn_fr *fr, const double *Q, double *tmp)
{
	int n = fr->nx, nu = fr->nu, ny = fr->ny;
	for (int c = 0; c < nu; c++)
		for (int i = 0; i < n; i++) {
			double s = 0.0;
			for (int p = 0; p < n; p++)
				s += Q[p + count(n, i)] * fr->B[p + count(n, c)];
			tmp[i + count(n, c)] = s;
		}
	if (nu > 0)
		memcpy(fr->B, tmp, sizeof(double) * count(n, nu));
	for (int j = 0; j < n; j++)
		for (int r = 0; r < ny; r++) {
			double s = 0.0;
			for (int p = 0; p < n; p++)
				s += fr->C[r + count(ny, p)] * Q[p + count(n, j)];
			tmp[r + count(ny, j)] = s;
		}
	if (ny > 0)
		memcpy(fr->C, tmp, sizeof(double) * count(ny, n));
}

/* H = Qᵀ A_bal Q (dgehrd, then dorghr for Q), and B, C follow. dgehrd works on rows and
 * columns ilo..ihi only: dgebal has already made the rest triangular. */
static int hessenberg(struct pn_fr *fr, lapack_int ilo, lapack_int ihi)
{
	int n = fr->nx, nu = fr->nu, ny = fr->ny, failed = 0;
	double *tau = pni_storage_alloc((size_t)ld(n - 1), sizeof(double), &failed);
	double *Q = pni_storage_alloc(count(n, n), sizeof(double), &failed);
	double *tmp = pni_storage_alloc(count(n, nu > ny ? nu : ny), sizeof(double), &failed);
	int status = failed ? PN_ENOMEM : PN_OK;
	if (status == PN_OK)
		status = from_lapack(LAPACKE_dgehrd(LAPACK_COL_MAJOR, n, ilo, ihi, fr->H, n, tau));
	if (status == PN_OK) {
		memcpy(Q, fr->H, sizeof(double) * count(n, n));
		status = from_lapack(LAPACKE_dorghr(LAPACK_COL_MAJOR, n, ilo, ihi, Q, n, tau));
	}
	if (status == PN_OK) {
		for (int j = 0; j < n; j++)   /* dgehrd leaves its reflectors below the subdiagonal */
			for (int i = j + 2; i < n; i++)
				fr->H[i + count(n, j)] = 0.0;
		transform_inputs_outputs(fr, Q, tmp);
	}
	pni_storage_free(tau);
	pni_storage_free(Q);
	pni_storage_free(tmp);
	return status;
}

/* dgebal gives A_bal = T⁻¹ A T with T = P Ds (a permutation times a diagonal scaling), so
 * T e_j = d_j e_perm(j). Rather than replaying dgebal's interchange order, the permutation is
 * read back by applying dgebak (permutation only, right side) to the vector (0, 1, ..., n−1). */
static int balance(struct pn_fr *fr, const pn_ss *sys, int reduce)
{
	int n = fr->nx, failed = 0;
	double *scale = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	double *where = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	lapack_int ilo, ihi;
	int status = failed ? PN_ENOMEM : PN_OK;
	if (status == PN_OK)
		status = from_lapack(LAPACKE_dgebal(LAPACK_COL_MAJOR, 'B', n, fr->H, n, &ilo, &ihi,
		                                    scale));
	for (int i = 0; status == PN_OK && i < n; i++)
		where[i] = i;
	if (status == PN_OK)
		status = from_lapack(LAPACKE_dgebak(LAPACK_COL_MAJOR, 'P', 'R', n, ilo, ihi, scale,
		                                    1, where, n));
	for (int i = 0; status == PN_OK && i < n; i++) {
		int j = (int)where[i];   /* (P v)_i = v_j: row i of P is e_j, i.e. perm(j) = i */
		double d = j >= ilo - 1 && j <= ihi - 1 ? scale[j] : 1.0;
		for (int c = 0; c < fr->nu; c++)
			fr->B[j + count(n, c)] = sys->B[i + count(n, c)] / d;
		for (int r = 0; r < fr->ny; r++)
			fr->C[r + count(fr->ny, j)] = sys->C[r + count(fr->ny, i)] * d;
	}
	pni_storage_free(scale);
	pni_storage_free(where);
	if (status == PN_OK)
		keep_balanced(fr);
	if (status == PN_OK && reduce)
		status = hessenberg(fr, ilo, ihi);
	return status;
}

/* ---- pivoted complex Hessenberg LU (once per frequency) ------------------------------- */

/* Z = jωI − M for the n x n real M; rows below the first subdiagonal are left alone when
 * M is upper Hessenberg (hess_factor never fills them in). Returns the 1-norm of Z. Only the
 * diagonal is complex, so the modulus (a hypot) is needed once per column. */
static double shift_into(const double *M, int n, int hessenberg, double omega, double complex *Z)
{
	double norm = 0.0;
	for (int j = 0; j < n; j++) {
		const double *m = M + count(n, j);
		double complex *z = Z + count(n, j);
		int last = hessenberg && j + 1 < n ? j + 1 : n - 1;
		double colsum = hypot(m[j], omega);   /* |jω − m_jj|, at any scale */
		for (int i = 0; i <= last; i++) {
			z[i] = -m[i];
			colsum += i != j ? fabs(m[i]) : 0.0;
		}
		z[j] = make_complex(-m[j], omega);
		norm = colsum > norm ? colsum : norm;
	}
	return norm;
}

/* Gaussian elimination with partial pivoting of the upper Hessenberg Z (n x n), in place:
 * at step k only rows k and k+1 can hold the pivot, so the whole LU costs O(n²) and keeps
 * one multiplier per step, and the reciprocals of U's diagonal. Returns 1 when a pivot of U is
 * exactly zero (Z singular). */
static int hess_factor(int n, double complex *Z, double complex *mult, unsigned char *swapped,
                       double complex *rpiv)
{
	for (int k = 0; k + 1 < n; k++) {
		double complex *row = Z + k + count(n, k), *below = row + 1;
		swapped[k] = cabs1(*below) > cabs1(*row);
		for (int j = 0; swapped[k] && j < n - k; j++) {
			double complex t = row[count(n, j)];
			row[count(n, j)] = below[count(n, j)];
			below[count(n, j)] = t;
		}
		/* A zero pivot here means column k is already eliminated: nothing to do. */
		mult[k] = *row != 0.0 ? *below / *row : 0.0;
		*below = 0.0;
		for (int j = 1; j < n - k; j++)
			below[count(n, j)] -= mult[k] * row[count(n, j)];
	}
	for (int k = 0; k < n; k++) {
		double complex u = Z[k + count(n, k)];
		if (u == 0.0)
			return 1;
		double m2 = creal(u) * creal(u) + cimag(u) * cimag(u);
		rpiv[k] = make_complex(creal(u) / m2, -cimag(u) / m2);
		if (!isfinite(creal(rpiv[k])) || !isfinite(cimag(rpiv[k])))
			return 1;   /* |u|² under- or overflowed: as good as singular here */
	}
	return 0;
}

/* X ← Z^-1 X for nrhs columns of X (leading dimension n) with the factors of hess_factor:
 * the row operations, then back substitution column by column of U (each column of U is
 * read once for all right-hand sides). Written with real arithmetic on the parts: every
 * value is finite here, so C99's Annex G checks of complex * and / are not needed. */
static void hess_solve(int n, const double complex *U, const double complex *mult,
                       const unsigned char *swapped, const double complex *rpiv,
                       double complex *X, int nrhs)
{
	/* restrict: X is never one of the factors, so the inner loops may be vectorised */
	double *restrict x = (double *)X;
	const double *restrict u = (const double *)U;
	const double *restrict mu = (const double *)mult, *restrict rp = (const double *)rpiv;
	size_t ld = 2 * (size_t)n;
	for (int c = 0; c < nrhs; c++) {
		double *xc = x + ld * (size_t)c;
		for (int k = 0; k + 1 < n; k++) {
			if (swapped[k]) {
				double tr = xc[2 * k], ti = xc[2 * k + 1];
				xc[2 * k] = xc[2 * k + 2];
				xc[2 * k + 1] = xc[2 * k + 3];
				xc[2 * k + 2] = tr;
				xc[2 * k + 3] = ti;
			}
			double mr = mu[2 * k], mi = mu[2 * k + 1], ar = xc[2 * k], ai = xc[2 * k + 1];
			xc[2 * k + 2] -= mr * ar - mi * ai;
			xc[2 * k + 3] -= mr * ai + mi * ar;
		}
	}
	for (int j = n - 1; j >= 0; j--) {
		const double *uj = u + ld * (size_t)j;
		double pr = rp[2 * j], pi = rp[2 * j + 1];
		for (int c = 0; c < nrhs; c++) {
			double *restrict xc = x + ld * (size_t)c;
			double ar = xc[2 * j], ai = xc[2 * j + 1];
			double br = ar * pr - ai * pi, bi = ar * pi + ai * pr;
			xc[2 * j] = br;
			xc[2 * j + 1] = bi;
			for (int i = 0; i < j; i++) {
				xc[2 * i] -= uj[2 * i] * br - uj[2 * i + 1] * bi;
				xc[2 * i + 1] -= uj[2 * i] * bi + uj[2 * i + 1] * br;
			}
		}
	}
}

/* x ← Z^-H x. With E = M_{n-2} P_{n-2} ... M_0 P_0 the row operations, Z = E^-1 U, so
 * Z^-H = E^H U^-H: forward-substitute with U^H, then apply M_k^H and P_k for k descending.
 * Real arithmetic on the parts, as in hess_solve. */
static void hess_solve_h(int n, const double complex *U, const double complex *mult,
                         const unsigned char *swapped, const double complex *rpiv,
                         double complex *X)
{
	double *restrict x = (double *)X;
	const double *restrict u = (const double *)U;
	const double *restrict mu = (const double *)mult, *restrict rp = (const double *)rpiv;
	for (int j = 0; j < n; j++) {
		const double *uj = u + 2 * (size_t)n * (size_t)j;
		double sr = x[2 * j], si = x[2 * j + 1];
		for (int i = 0; i < j; i++) {   /* s −= conj(u_ij) x_i */
			sr -= uj[2 * i] * x[2 * i] + uj[2 * i + 1] * x[2 * i + 1];
			si -= uj[2 * i] * x[2 * i + 1] - uj[2 * i + 1] * x[2 * i];
		}
		double pr = rp[2 * j], pi = -rp[2 * j + 1];   /* conj(1 / u_jj) */
		x[2 * j] = sr * pr - si * pi;
		x[2 * j + 1] = sr * pi + si * pr;
	}
	for (int k = n - 2; k >= 0; k--) {   /* x_k −= conj(m_k) x_{k+1} */
		double mr = mu[2 * k], mi = -mu[2 * k + 1], br = x[2 * k + 2], bi = x[2 * k + 3];
		x[2 * k] -= mr * br - mi * bi;
		x[2 * k + 1] -= mr * bi + mi * br;
		if (swapped[k]) {
			double tr = x[2 * k], ti = x[2 * k + 1];
			x[2 * k] = x[2 * k + 2];
			x[2 * k + 1] = x[2 * k + 3];
			x[2 * k + 2] = tr;
			x[2 * k + 3] = ti;
		}
	}
}

/* ---- the condition estimate (Hager 1984, Higham 1988: the algorithm of LAPACK's zlacn2) -- */

static double sum_moduli(int n, const double complex *x)
{
	double s = 0.0;
	for (int i = 0; i < n; i++)
		s += modulus(x[i]);
	return s;
}

/* x_i ← x_i / |x_i| (1 where x_i is 0): the subgradient of the 1-norm. */
static void signs(int n, double complex *x)
{
	for (int i = 0; i < n; i++) {
		double m = modulus(x[i]);
		x[i] = m > DBL_MIN ? make_complex(creal(x[i]) / m, cimag(x[i]) / m) : 1.0;
	}
}

static int largest(int n, const double complex *x)
{
	int j = 0;
	for (int i = 1; i < n; i++)
		j = modulus(x[i]) > modulus(x[j]) ? i : j;
	return j;
}

/* x ← Z⁻¹ x and x ← Z⁻ᴴ x with the factors of this point's path. */
/* The direct path's elimination: 1 by sparse LU (fr_sparse.c), 0 dense (fr_direct.c). */
static int sparse_now(const struct pn_fr *fr)
{
	return fr->sparse && (fr->path == PN_FR_PATH_SPARSE
	                      || (fr->path == PN_FR_PATH_DIRECT && fr->sparse_pays));
}

static int direct_now(const struct pn_fr *fr)
{
	return fr->path == PN_FR_PATH_DIRECT || fr->path == PN_FR_PATH_SPARSE
	       || fr->path == PN_FR_PATH_DENSE_LU;
}

static void solve_vector(struct pn_fr *fr, double complex *x)
{
	if (sparse_now(fr))
		pni_fr_sparse_solve(fr->sparse, x, 1);
	else if (direct_now(fr))
		pni_fr_direct_solve(fr->nx, fr->Z, fr->piv, fr->rpiv, x, 1);
	else
		hess_solve(fr->nx, fr->Z, fr->mult, fr->swapped, fr->rpiv, x, 1);
}

static void solve_vector_h(struct pn_fr *fr, double complex *x)
{
	if (sparse_now(fr))
		pni_fr_sparse_solve_h(fr->sparse, x);
	else if (direct_now(fr))
		pni_fr_direct_solve_h(fr->nx, fr->Z, fr->piv, fr->rpiv, x);
	else
		hess_solve_h(fr->nx, fr->Z, fr->mult, fr->swapped, fr->rpiv, x);
}

/* A lower bound of ||Z^-1||_1, usually within a factor 3 of it, from a few solves with the
 * factors (Hessenberg or direct) and their conjugate transpose. The same steps as zlacn2, written out
 * instead of by reverse communication, so that no LAPACK or BLAS routine runs per point. */
static double inverse_norm_estimate(struct pn_fr *fr)
{
	int n = fr->nx;
	double complex *x = fr->w;
	for (int i = 0; i < n; i++)
		x[i] = 1.0 / n;
	solve_vector(fr, x);
	if (n == 1)
		return modulus(x[0]);
	double est = sum_moduli(n, x);
	signs(n, x);
	solve_vector_h(fr, x);
	int j = largest(n, x);
	for (int iter = 2;; iter++) {   /* x = Z^-1 e_j: a column of the inverse */
		for (int i = 0; i < n; i++)
			x[i] = i == j ? 1.0 : 0.0;
		solve_vector(fr, x);
		double old = est;
		est = sum_moduli(n, x);
		if (est <= old)
			break;
		signs(n, x);
		solve_vector_h(fr, x);
		int last = j;
		j = largest(n, x);
		if (modulus(x[last]) == modulus(x[j]) || iter >= 5)
			break;
	}
	for (int i = 0; i < n; i++)   /* a last, alternating-sign test vector guards the estimate */
		x[i] = (i % 2 ? -1.0 : 1.0) * (1.0 + (double)i / (n - 1));
	solve_vector(fr, x);
	double alt = 2.0 * sum_moduli(n, x) / (3.0 * n);
	return alt > est ? alt : est;
}

/* 1 / (||Z||_1 est(||Z^-1||_1)), the estimate zgecon would give, from this point's factors. */
static double factor_rcond(struct pn_fr *fr, double anorm)
{
	double est = inverse_norm_estimate(fr);
	return est > 0.0 && anorm > 0.0 && isfinite(est) ? 1.0 / (anorm * est) : 0.0;
}

/* ---- the workspace --------------------------------------------------------------------- */

void pn_fr_destroy(pn_fr *fr)
{
	if (fr == NULL)
		return;
	pni_storage_free(fr->H);
	pni_storage_free(fr->B);
	pni_storage_free(fr->C);
	pni_storage_free(fr->D);
	pni_storage_free(fr->Z);
	pni_storage_free(fr->mult);
	pni_storage_free(fr->rpiv);
	pni_storage_free(fr->swapped);
	pni_storage_free(fr->X);
	pni_storage_free(fr->w);
	pni_storage_free(fr->G);
	pni_fr_modal_destroy(fr->modal);
	pni_storage_free(fr->A0);
	pni_storage_free(fr->B0);
	pni_storage_free(fr->C0);
	pni_storage_free(fr->piv);
	pni_storage_free(fr->R);
	pni_fr_sparse_destroy(fr->sparse);
	pni_storage_free(fr);
}

static int allocate(struct pn_fr *fr)
{
	int n = fr->nx, failed = 0;
	fr->H = pni_storage_alloc(count(n, n), sizeof(double), &failed);
	fr->B = pni_storage_alloc(count(n, fr->nu), sizeof(double), &failed);
	fr->C = pni_storage_alloc(count(fr->ny, n), sizeof(double), &failed);
	fr->D = pni_storage_alloc(count(fr->ny, fr->nu), sizeof(double), &failed);
	fr->Z = pni_storage_alloc(count(n, n), sizeof(double complex), &failed);
	fr->mult = pni_storage_alloc((size_t)n, sizeof(double complex), &failed);
	fr->rpiv = pni_storage_alloc((size_t)n, sizeof(double complex), &failed);
	fr->swapped = pni_storage_alloc((size_t)n, 1, &failed);
	fr->X = pni_storage_alloc(count(n, fr->nu), sizeof(double complex), &failed);
	fr->w = pni_storage_alloc((size_t)n, sizeof(double complex), &failed);
	fr->G = pni_storage_alloc(count(fr->ny, fr->nu), sizeof(double complex), &failed);
	fr->A0 = pni_storage_alloc(count(n, n), sizeof(double), &failed);
	fr->B0 = pni_storage_alloc(count(n, fr->nu), sizeof(double), &failed);
	fr->C0 = pni_storage_alloc(count(fr->ny, n), sizeof(double), &failed);
	fr->piv = pni_storage_alloc((size_t)n, sizeof(int), &failed);
	fr->R = pni_storage_alloc(count(n, fr->nu), sizeof(double complex), &failed);
	return failed ? PN_ENOMEM : PN_OK;
}

/* A workspace of these sizes, zeroed: *out, or NULL and PN_ENOMEM. */
static int new_workspace(struct pn_fr **out, int nx, int nu, int ny)
{
	*out = NULL;
	int failed = 0;
	struct pn_fr *fr = pni_storage_alloc(1, sizeof *fr, &failed);
	if (fr == NULL)
		return PN_ENOMEM;
	fr->nx = nx;
	fr->nu = nu;
	fr->ny = ny;
	int status = allocate(fr);
	if (status != PN_OK) {
		pn_fr_destroy(fr);
		return status;
	}
	*out = fr;
	return PN_OK;
}

/* The rule of PN_FR_PATH_DIRECT (docs/DESIGN.md, "Frequency response", has the figures):
 * KLU was measured faster than the dense direct LU at every size from 200 states up, on
 * sparse chains (10x at 204 states, 90x at 1008) and on the half-dense A of a free hub with a
 * modal appendage alike (1.5x at 212, 2.2x at 1012: KLU's left-looking kernel against the
 * plain-C right-looking one), so the fill estimate does not decide; below
 * PNI_SPARSE_MIN_STATES the dense LU stays, which keeps the small netlists' results (the
 * goldens) bit for bit. */
#define PNI_SPARSE_MIN_STATES 100

/* fr->sparse for the balanced A0, and whether the rule takes it for PN_FR_PATH_DIRECT. */
static int make_sparse(struct pn_fr *fr)
{
	double lu_nnz = 0.0, nnz = 0.0;
	int status = pni_fr_sparse_create(&fr->sparse, fr->nx, fr->A0, &lu_nnz, &nnz);
	fr->sparse_pays = fr->sparse && fr->nx >= PNI_SPARSE_MIN_STATES;
	return status;
}

int pn_fr_copy(pn_fr **out, const pn_fr *src)
{
	if (out == NULL)
		return PN_EARG;
	*out = NULL;
	if (src == NULL)
		return PN_EARG;
	struct pn_fr *fr;
	int n = src->nx, status = new_workspace(&fr, src->nx, src->nu, src->ny);
	if (status == PN_OK) {
		const struct { double *dst; const double *src; size_t n; } parts[7] = {
			{fr->H, src->H, count(n, n)}, {fr->B, src->B, count(n, fr->nu)},
			{fr->C, src->C, count(fr->ny, n)}, {fr->D, src->D, count(fr->ny, fr->nu)},
			{fr->A0, src->A0, count(n, n)}, {fr->B0, src->B0, count(n, fr->nu)},
			{fr->C0, src->C0, count(fr->ny, n)}};
		fr->path = src->path;
		fr->reduced = src->reduced;
		fr->eta = src->eta;
		for (int i = 0; i < 7; i++)
			if (parts[i].n > 0)
				memcpy(parts[i].dst, parts[i].src, sizeof(double) * parts[i].n);
		status = pni_fr_modal_copy(&fr->modal, src->modal);
		/* the same pattern and analysis again (deterministic): the same factors */
		if (status == PN_OK && src->sparse)
			status = make_sparse(fr);
		if (status != PN_OK)
			pn_fr_destroy(fr);
	}
	if (status == PN_OK)
		*out = fr;
	return status;
}

int pn_fr_set_path(pn_fr *fr, int path)
{
	if (fr == NULL || (path != PN_FR_PATH_AUTO && path != PN_FR_PATH_HESSENBERG
	                   && path != PN_FR_PATH_DIRECT && path != PN_FR_PATH_SPARSE
	                   && path != PN_FR_PATH_DENSE_LU))
		return PN_EARG;
	if (!fr->reduced && fr->nx > 0 && (path == PN_FR_PATH_AUTO || path == PN_FR_PATH_HESSENBERG))
		return PN_EARG;   /* made for the direct path alone: no Hessenberg form, no modes */
	if (path == PN_FR_PATH_SPARSE && !fr->sparse && fr->nx > 0) {
		int status = make_sparse(fr);
		if (status != PN_OK || !fr->sparse)
			return status != PN_OK ? status : PN_EARG;
	}
	/* The direct LU fills Z below the subdiagonal; the Hessenberg solver expects zeros there. */
	if (direct_now(fr) && (path == PN_FR_PATH_AUTO || path == PN_FR_PATH_HESSENBERG) && fr->nx > 0)
		memset(fr->Z, 0, sizeof(double complex) * count(fr->nx, fr->nx));
	fr->path = path;
	return PN_OK;
}

int pn_fr_get_path(const pn_fr *fr)
{
	if (fr == NULL)
		return PN_EARG;
	if (fr->path == PN_FR_PATH_AUTO)
		return fr->modal ? PN_FR_PATH_MODAL : PN_FR_PATH_HESSENBERG;
	if (direct_now(fr))
		return sparse_now(fr) ? PN_FR_PATH_SPARSE : PN_FR_PATH_DIRECT;
	return fr->path;
}

/* The fast paths' measured accuracy (fr_error.h): η of the Hessenberg form and of the modes. */
static int calibrate(struct pn_fr *fr)
{
	int failed = 0;
	double *work = pni_storage_alloc(PNI_FR_ETA_WORK(fr->nx, fr->ny), sizeof(double), &failed);
	if (failed)
		return PN_ENOMEM;
	fr->eta = pni_fr_hessenberg_eta(fr->nx, fr->nu, fr->ny, fr->H, fr->B, fr->C, fr->A0, fr->B0,
	                                fr->C0, work);
	if (fr->modal)
		pni_fr_modal_calibrate(fr->modal, fr->nx, fr->nu, fr->ny, fr->A0, fr->B0, fr->C0, work);
	pni_storage_free(work);
	return PN_OK;
}

int pn_fr_create_path(pn_fr **out, const pn_ss *sys, int path)
{
	if (out == NULL)
		return PN_EARG;
	*out = NULL;
	int direct_only = path == PN_FR_PATH_DIRECT || path == PN_FR_PATH_SPARSE || path == PN_FR_PATH_DENSE_LU;
	if (!ss_ok(sys) || (!direct_only && path != PN_FR_PATH_AUTO && path != PN_FR_PATH_HESSENBERG))
		return PN_EARG;
	struct pn_fr *fr;
	int status = new_workspace(&fr, sys->nx, sys->nu, sys->ny);
	if (status != PN_OK)
		return status;
	fr->reduced = !direct_only;
	if (fr->nx > 0)
		memcpy(fr->H, sys->A, sizeof(double) * count(fr->nx, fr->nx));
	if (fr->ny > 0 && fr->nu > 0)
		memcpy(fr->D, sys->D, sizeof(double) * count(fr->ny, fr->nu));
	if (fr->nx > 0)
		status = balance(fr, sys, fr->reduced);
	if (status == PN_OK && fr->nx > 0 && fr->reduced)
		status = pni_fr_modal_create(&fr->modal, fr->nx, fr->nu, fr->ny, fr->H, fr->B, fr->C, fr->D,
		                         PN_FR_MODAL_KAPPA);
	if (status == PN_OK && fr->nx > 0 && fr->reduced)
		status = calibrate(fr);
	if (status == PN_OK && fr->nx >= PNI_SPARSE_MIN_STATES && path != PN_FR_PATH_DENSE_LU)
		status = make_sparse(fr);
	if (status == PN_OK)
		status = pn_fr_set_path(fr, path);
	if (status != PN_OK) {
		pn_fr_destroy(fr);
		return status;
	}
	*out = fr;
	return PN_OK;
}

int pn_fr_create(pn_fr **out, const pn_ss *sys)
{
	return pn_fr_create_path(out, sys, PN_FR_PATH_AUTO);
}

/* One step of iterative refinement of X = (jωI − A0)⁻¹ B0: R = B0 − (jωI − A0) X from the real,
 * sparse A0, X += (jωI − A0)⁻¹ R. Fixed-precision refinement makes the solve backward stable
 * entry by entry (Skeel 1980), which the elimination alone is not next to a lightly damped
 * mode: 3e-6 of a small entry there, 7e-12 refined (against a long-double solve). */
static void refine_once(struct pn_fr *fr, double omega)
{
	int n = fr->nx;
	if (sparse_now(fr)) {
		pni_fr_sparse_residual(fr->sparse, omega, fr->B0, fr->X, fr->R, fr->nu);
		pni_fr_sparse_solve(fr->sparse, fr->R, fr->nu);
	} else {
		for (int c = 0; c < fr->nu; c++) {   /* real arithmetic on the interleaved parts */
			const double *x = (const double *)(fr->X + count(n, c)), *b = fr->B0 + count(n, c);
			double *restrict r = (double *)(fr->R + count(n, c));
			for (int i = 0; i < n; i++) {   /* b − jω x */
				r[2 * i] = b[i] + omega * x[2 * i + 1];
				r[2 * i + 1] = -omega * x[2 * i];
			}
			for (int j = 0; j < n; j++) {   /* + A0 x, column by column */
				const double *restrict a = fr->A0 + count(n, j);
				double xr = x[2 * j], xi = x[2 * j + 1];
				for (int i = 0; i < n; i++) {
					r[2 * i] += a[i] * xr;
					r[2 * i + 1] += a[i] * xi;
				}
			}
		}
		pni_fr_direct_solve(n, fr->Z, fr->piv, fr->rpiv, fr->R, fr->nu);
	}
	for (size_t i = 0; i < count(n, fr->nu); i++)
		fr->X[i] += fr->R[i];
}

/* The direct path: elimination on jωI − A in the balanced model's coordinates (fr_direct.c
 * dense, fr_sparse.c sparse), refined once, with the same condition estimate and refusal of
 * a pole as the Hessenberg path. */
static int direct_eval(struct pn_fr *fr, double omega, double *G, double *rcond)
{
	int n = fr->nx, singular;
	double anorm;
	if (sparse_now(fr)) {
		singular = pni_fr_sparse_factor(fr->sparse, omega, &anorm);
		if (singular == PN_ENOMEM)
			return PN_ENOMEM;
	} else {
		anorm = shift_into(fr->A0, n, 0, omega, fr->Z);
		singular = pni_fr_direct_factor(n, fr->Z, fr->piv, fr->rpiv);
	}
	double rc = singular ? 0.0 : factor_rcond(fr, anorm);
	if (rcond)
		*rcond = rc;
	if (!(rc >= PN_FR_RCOND_TOL))
		return PN_EPOLE;
	for (size_t i = 0; i < count(n, fr->nu); i++)
		fr->X[i] = fr->B0[i];
	if (fr->nu > 0) {
		if (sparse_now(fr))
			pni_fr_sparse_solve(fr->sparse, fr->X, fr->nu);
		else
			pni_fr_direct_solve(n, fr->Z, fr->piv, fr->rpiv, fr->X, fr->nu);
		refine_once(fr, omega);
	}
	output_map(n, fr->nu, fr->ny, fr->C0, fr->X, fr->D, fr->G);
	return response_to_user(fr->ny, fr->nu, fr->G, G);
}

void pni_freqresp_sparse_stats(const pn_fr *fr, long *refactored, long *fresh)
{
	pni_fr_sparse_counts(fr ? fr->sparse : NULL, refactored, fresh);
}

/* Whether a fast path's G (interleaved, as the user gets it) with this estimated error of
 * every entry is accurate to PN_FR_FAST_RTOL in norm: |δG|_2 <= sqrt(ny nu) max|δG_ij| against
 * max|G_ij| <= σ̄(G) (a part of an entry stands for its modulus within a factor √2). */
static int fast_enough(const struct pn_fr *fr, const double *G, double error)
{
	size_t entries = count(fr->ny, fr->nu);
	double largest = 0.0;
	for (size_t e = 0; e < 2 * entries; e++)
		largest = fabs(G[e]) > largest ? fabs(G[e]) : largest;
	return error * sqrt((double)entries) <= PN_FR_FAST_RTOL * largest;
}

/* The direct path at one point of a PN_FR_PATH_AUTO workspace, which keeps its path. */
static int fall_back(struct pn_fr *fr, double omega, double *G, double *rcond)
{
	fr->fallbacks++;
	fr->path = PN_FR_PATH_DIRECT;
	int dense = !sparse_now(fr);
	int status = direct_eval(fr, omega, G, rcond);
	fr->path = PN_FR_PATH_AUTO;
	if (dense)   /* the Hessenberg solver expects zeros below the subdiagonal of Z */
		memset(fr->Z, 0, sizeof(double complex) * count(fr->nx, fr->nx));
	return status;
}

long pni_freqresp_fallbacks(const pn_fr *fr)
{
	return fr ? fr->fallbacks : 0;
}

int pn_fr_eval(pn_fr *fr, double omega, double *G, double *rcond)
{
	if (rcond)
		*rcond = 0.0;
	if (fr == NULL || !isfinite(omega) || (G == NULL && count(fr->ny, fr->nu) > 0))
		return PN_EARG;
	int n = fr->nx;
	double rc = 1.0;   /* no states: G = D, nothing to invert */
	if (direct_now(fr) && n > 0)
		return direct_eval(fr, omega, G, rcond);
	if (fr->path == PN_FR_PATH_AUTO && fr->modal && omega != 0.0) {   /* at DC the solve keeps exact static zeros */
		double error;
		int status = pni_fr_modal_eval(fr->modal, omega, G, &rc, &error);
		if (status == PN_OK && !fast_enough(fr, G, error))
			return fall_back(fr, omega, G, rcond);
		if (rcond)
			*rcond = rc;
		return status;
	}
	if (n > 0) {
		double anorm = shift_into(fr->H, n, 1, omega, fr->Z);
		int singular = hess_factor(n, fr->Z, fr->mult, fr->swapped, fr->rpiv);
		rc = singular ? 0.0 : factor_rcond(fr, anorm);
	}
	if (rcond)
		*rcond = rc;
	if (!(rc >= PN_FR_RCOND_TOL))   /* also catches a NaN estimate */
		return PN_EPOLE;
	for (size_t i = 0; n > 0 && i < count(n, fr->nu); i++)
		fr->X[i] = fr->B[i];
	if (n > 0 && fr->nu > 0)
		hess_solve(n, fr->Z, fr->mult, fr->swapped, fr->rpiv, fr->X, fr->nu);
	output_map(n, fr->nu, fr->ny, fr->C, fr->X, fr->D, fr->G);
	int status = response_to_user(fr->ny, fr->nu, fr->G, G);
	if (status == PN_OK && fr->path == PN_FR_PATH_AUTO && omega != 0.0 && n > 0
	    && !fast_enough(fr, G, pni_fr_output_error(n, fr->nu, fr->ny, fr->C, fr->X, fr->D, fr->eta)))
		return fall_back(fr, omega, G, rcond);
	return status;
}

/* ---- the dense oracle ------------------------------------------------------------------ */

/* LU of Z = jωI − A (n x n, complex) with its rcond (0 when exactly singular). */
static int dense_factor(int n, const double *A, double omega, double complex *Z,
                        lapack_int *ipiv, double *rcond)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			Z[i + count(n, j)] = make_complex(-A[i + count(n, j)], i == j ? omega : 0.0);
	double anorm = LAPACKE_zlange(LAPACK_COL_MAJOR, '1', n, n, Z, n);
	lapack_int info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, n, n, Z, n, ipiv);
	*rcond = 0.0;
	if (info != 0)
		return info > 0 ? PN_OK : from_lapack(info);
	return from_lapack(LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', n, Z, n, anorm, rcond));
}

int pn_fr_dense(const pn_ss *sys, double omega, double *G, double *rcond)
{
	if (rcond)
		*rcond = 0.0;
	if (!ss_ok(sys) || !isfinite(omega) || (G == NULL && count(sys->ny, sys->nu) > 0))
		return PN_EARG;
	int n = sys->nx, nu = sys->nu, ny = sys->ny, failed = 0;
	double complex *Z = pni_storage_alloc(count(n, n), sizeof *Z, &failed);
	double complex *X = pni_storage_alloc(count(n, nu), sizeof *X, &failed);
	double complex *Gc = pni_storage_alloc(count(ny, nu), sizeof *Gc, &failed);
	lapack_int *ipiv = pni_storage_alloc((size_t)n, sizeof *ipiv, &failed);
	double rc = 1.0;
	int status = failed ? PN_ENOMEM : PN_OK;
	if (status == PN_OK && n > 0)
		status = dense_factor(n, sys->A, omega, Z, ipiv, &rc);
	if (status == PN_OK && !(rc >= PN_FR_RCOND_TOL))
		status = PN_EPOLE;
	if (status == PN_OK && n > 0 && nu > 0) {
		for (size_t i = 0; i < count(n, nu); i++)
			X[i] = sys->B[i];
		status = from_lapack(LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', n, nu, Z, n, ipiv, X, n));
	}
	if (status == PN_OK) {
		output_map(n, nu, ny, sys->C, X, sys->D, Gc);
		status = response_to_user(ny, nu, Gc, G);
	}
	if (rcond)
		*rcond = rc;
	pni_storage_free(Z);
	pni_storage_free(X);
	pni_storage_free(Gc);
	pni_storage_free(ipiv);
	return status;
}

/* ---- singular values ------------------------------------------------------------------- */

int pn_sigma(int ny, int nu, const double *G, double *sv)
{
	if (ny < 0 || nu < 0 || (count(ny, nu) > 0 && (G == NULL || sv == NULL)))
		return PN_EARG;
	int k = ny < nu ? ny : nu, failed = 0;
	if (k == 0)
		return PN_OK;
	if (!all_finite(G, 2 * count(ny, nu)))
		return PN_EARG;
	double complex *a = pni_storage_alloc(count(ny, nu), sizeof *a, &failed);
	double *superb = pni_storage_alloc((size_t)ld(k - 1), sizeof *superb, &failed);
	int status = failed ? PN_ENOMEM : PN_OK;
	for (size_t i = 0; status == PN_OK && i < count(ny, nu); i++)
		a[i] = make_complex(G[2 * i], G[2 * i + 1]);   /* zgesvd overwrites its input */
	if (status == PN_OK)
		status = from_lapack(LAPACKE_zgesvd(LAPACK_COL_MAJOR, 'N', 'N', ny, nu, a, ny, sv,
		                                    NULL, 1, NULL, 1, superb));
	pni_storage_free(a);
	pni_storage_free(superb);
	return status;
}
