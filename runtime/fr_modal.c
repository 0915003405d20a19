/* fr_modal.c — G(jω) as a sum over the modes of a well-conditioned diagonalisable H:
 *
 *   G(jω) = D + Σ_k R_k / (jω − λ_k),   R_k = (C v_k)(w_k B),   W = V⁻¹,
 *
 * O(nx nu ny) per point instead of the Hessenberg path's O(nx² nu). H, B and C are real, so
 * the eigenvalues come in conjugate pairs whose residues are conjugate; one pair adds
 *
 *   a R + conj(b R),   a = 1/(jω − λ),   b = 1/(−jω − λ)
 *
 * (λ the member with positive imaginary part), i.e. four real multiply-adds per entry for
 * the two modes, in split real/imaginary storage that the compiler can vectorise. Used only
 * when κ = |V|_1 |W|_1 is at most the caller's limit, so that the evaluation error stays near
 * eps κ relative to the largest term; a defective or nearly defective H (a double mode at
 * rest) has no modal path and the caller takes the Hessenberg one. */
#include "fr_modal.h"

#include "fr_error.h"
#include "portnet.h"
#include "storage.h"

#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct FrModal {
	int terms;            /* real eigenvalues + conjugate pairs */
	int entries;          /* ny * nu */
	double *lr, *li;      /* terms: the eigenvalue (li > 0: a pair's upper member; 0: real) */
	double *Rr, *Ri;      /* terms * entries: the residue, column-major ny x nu per term */
	double *D;            /* entries */
	double *coef;         /* 4 * terms: this point's multipliers of Rr, Ri (see pni_fr_modal_eval) */
	double *re, *im;      /* entries: this point's sum */
	double *rmax;         /* terms: the largest modulus of the term's residue entries */
	double kappa, hnorm;  /* |V|_1 |W|_1, |H|_1 */
	double dmax;          /* the largest modulus of D's entries */
	double eta;           /* the residues' measured relative accuracy (pni_fr_modal_calibrate) */
};

void pni_fr_modal_destroy(FrModal *m)
{
	if (m == NULL)
		return;
	pni_storage_free(m->lr);
	pni_storage_free(m->li);
	pni_storage_free(m->Rr);
	pni_storage_free(m->Ri);
	pni_storage_free(m->D);
	pni_storage_free(m->coef);
	pni_storage_free(m->re);
	pni_storage_free(m->im);
	pni_storage_free(m->rmax);
	pni_storage_free(m);
}

/* Column k of V as dgeev returns it: real, or a ± jb stored as columns (a, b) of a pair. */
static double complex column_entry(const double *vr, const double *wi, int n, int i, int k)
{
	if (wi[k] == 0.0)
		return vr[i + count(n, k)];
	int first = k > 0 && wi[k - 1] == -wi[k] && wi[k] < 0.0 ? k - 1 : k;
	double complex v = vr[i + count(n, first)] + vr[i + count(n, first + 1)] * I;
	return k == first ? v : conj(v);
}

/* The eigen-decomposition of H: eigenvalues (wr, wi) and V (complex columns). */
typedef struct {
	int n;
	double *wr, *wi;
	double complex *V, *W;   /* V, then W = V⁻¹ */
	double kappa;
} Eigen;

static void eigen_free(Eigen *e)
{
	pni_storage_free(e->wr);
	pni_storage_free(e->wi);
	pni_storage_free(e->V);
	pni_storage_free(e->W);
}

/* Fills e; e->kappa is INFINITY when dgeev or the inversion fails. Returns PN_ENOMEM or
 * PN_OK. */
static int eigen_decompose(Eigen *e, int n, const double *H)
{
	int failed = 0;
	e->n = n;
	e->kappa = INFINITY;
	e->wr = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	e->wi = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	e->V = pni_storage_alloc(count(n, n), sizeof(double complex), &failed);
	e->W = pni_storage_alloc(count(n, n), sizeof(double complex), &failed);
	double *h = pni_storage_alloc(count(n, n), sizeof(double), &failed);
	double *vr = pni_storage_alloc(count(n, n), sizeof(double), &failed);
	lapack_int *ipiv = pni_storage_alloc((size_t)n, sizeof(lapack_int), &failed);
	int ok = !failed;
	if (ok) {
		memcpy(h, H, sizeof(double) * count(n, n));
		ok = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', n, h, n, e->wr, e->wi, NULL, 1, vr, n) == 0;
	}
	for (int k = 0; ok && k < n; k++)
		for (int i = 0; i < n; i++)
			e->V[i + count(n, k)] = column_entry(vr, e->wi, n, i, k);
	if (ok) {
		memcpy(e->W, e->V, sizeof(double complex) * count(n, n));
		ok = LAPACKE_zgetrf(LAPACK_COL_MAJOR, n, n, e->W, n, ipiv) == 0 &&
		     LAPACKE_zgetri(LAPACK_COL_MAJOR, n, e->W, n, ipiv) == 0;
	}
	if (ok)
		e->kappa = LAPACKE_zlange(LAPACK_COL_MAJOR, '1', n, n, e->V, n) *
		           LAPACKE_zlange(LAPACK_COL_MAJOR, '1', n, n, e->W, n);
	pni_storage_free(h);
	pni_storage_free(vr);
	pni_storage_free(ipiv);
	return failed ? PN_ENOMEM : PN_OK;
}

/* Term t's residue (C v_k)(w_k B) for eigenvalue k, and the size of its largest entry;
 * cv holds ny complex numbers of workspace (C v_k, computed once for every input). */
static void residue(FrModal *m, const Eigen *e, int k, int t, int nu, int ny, const double *B,
                    const double *C, double complex *cv)
{
	int n = e->n;
	for (int r = 0; r < ny; r++) {
		cv[r] = 0.0;
		for (int i = 0; i < n; i++)
			cv[r] += C[r + count(ny, i)] * e->V[i + count(n, k)];
	}
	for (int c = 0; c < nu; c++) {
		double complex wb = 0.0;
		for (int i = 0; i < n; i++)
			wb += e->W[k + count(n, i)] * B[i + count(n, c)];
		for (int r = 0; r < ny; r++) {
			size_t at = count(m->entries, t) + r + count(ny, c);
			m->Rr[at] = creal(cv[r] * wb);
			m->Ri[at] = cimag(cv[r] * wb);
			m->rmax[t] = fmax(m->rmax[t], cabs(cv[r] * wb));
		}
	}
}

static int allocate(FrModal *m, int n, int entries)
{
	int failed = 0;
	m->entries = entries;
	m->lr = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	m->li = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	m->Rr = pni_storage_alloc(count(n, entries), sizeof(double), &failed);
	m->Ri = pni_storage_alloc(count(n, entries), sizeof(double), &failed);
	m->D = pni_storage_alloc((size_t)entries, sizeof(double), &failed);
	m->coef = pni_storage_alloc(4 * (size_t)n, sizeof(double), &failed);
	m->re = pni_storage_alloc((size_t)entries, sizeof(double), &failed);
	m->im = pni_storage_alloc((size_t)entries, sizeof(double), &failed);
	m->rmax = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	return failed ? PN_ENOMEM : PN_OK;
}

int pni_fr_modal_create(FrModal **out, int n, int nu, int ny, const double *H, const double *B,
                    const double *C, const double *D, double kappa_limit)
{
	*out = NULL;
	if (n <= 0)
		return PN_OK;
	Eigen e;
	int status = eigen_decompose(&e, n, H);
	if (status != PN_OK || !(e.kappa <= kappa_limit)) {
		eigen_free(&e);
		return status;
	}
	int failed = 0;
	FrModal *m = pni_storage_alloc(1, sizeof *m, &failed);
	status = m ? allocate(m, n, ny * nu) : PN_ENOMEM;
	double complex *cv = pni_storage_alloc((size_t)ny, sizeof(double complex), &failed);
	if (failed)
		status = PN_ENOMEM;
	for (int k = 0; status == PN_OK && k < n; k++) {
		if (e.wi[k] < 0.0)
			continue;   /* the lower member of a pair: its conjugate term carries it */
		m->lr[m->terms] = e.wr[k];
		m->li[m->terms] = e.wi[k];
		residue(m, &e, k, m->terms, nu, ny, B, C, cv);
		m->terms++;
	}
	pni_storage_free(cv);
	if (status == PN_OK) {
		if (m->entries > 0)
			memcpy(m->D, D, sizeof(double) * (size_t)m->entries);
		for (int i = 0; i < m->entries; i++)
			m->dmax = fmax(m->dmax, fabs(D[i]));
		m->kappa = e.kappa;
		m->hnorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', n, n, H, n);
		*out = m;
	} else {
		pni_fr_modal_destroy(m);
	}
	eigen_free(&e);
	return status;
}

static void copy_doubles(double *dst, const double *src, size_t n)
{
	if (n > 0)
		memcpy(dst, src, sizeof(double) * n);
}

int pni_fr_modal_copy(FrModal **out, const FrModal *src)
{
	*out = NULL;
	if (src == NULL)
		return PN_OK;
	int failed = 0;
	FrModal *m = pni_storage_alloc(1, sizeof *m, &failed);
	int status = m ? allocate(m, src->terms, src->entries) : PN_ENOMEM;
	if (status != PN_OK) {
		pni_fr_modal_destroy(m);
		return status;
	}
	m->terms = src->terms;
	m->kappa = src->kappa;
	m->hnorm = src->hnorm;
	m->eta = src->eta;
	m->dmax = src->dmax;
	copy_doubles(m->rmax, src->rmax, (size_t)src->terms);
	copy_doubles(m->lr, src->lr, (size_t)src->terms);
	copy_doubles(m->li, src->li, (size_t)src->terms);
	copy_doubles(m->Rr, src->Rr, count(src->terms, src->entries));
	copy_doubles(m->Ri, src->Ri, count(src->terms, src->entries));
	copy_doubles(m->D, src->D, (size_t)src->entries);
	*out = m;
	return PN_OK;
}

/* Squared distances inside which x / (x² + y²) is computed as written; outside (|ω| or |λ|
 * beyond 1e145, or both below 1e-145) reciprocal() scales. */
#define PLAIN_LO 1e-290
#define PLAIN_HI 1e290

/* 1 / (x + jy) by Smith's scaled division, and |x + jy|: no overflow or underflow on the way. */
static double reciprocal(double x, double y, double *re, double *im)
{
	if (fabs(x) >= fabs(y)) {
		double r = y / x, den = x + y * r;
		*re = 1.0 / den;
		*im = -r / den;
	} else {
		double r = x / y, den = y + x * r;
		*re = r / den;
		*im = -1.0 / den;
	}
	return hypot(x, y);
}

/* 1 / (x + jy) into (re, im); returns the distance |x + jy|, squared when *squared is set
 * (the common case: no square root per term). */
static double inverse(double x, double y, double *re, double *im, int *squared)
{
	double m = x * x + y * y;
	*squared = m >= PLAIN_LO && m <= PLAIN_HI;
	if (!*squared)
		return reciprocal(x, y, re, im);
	*re = x / m;
	*im = -y / m;
	return m;
}

/* The multipliers of term t at jω, and the distance from jω to its nearer pole, squared
 * when *squared is set. Real λ: a R, so Re += ar Rr − ai Ri, Im += ai Rr + ar Ri. A pair:
 * a R + conj(b R), so Re += (ar + br) Rr − (ai + bi) Ri, Im += (ai − bi) Rr + (ar − br) Ri. */
static double multipliers(double lr, double li, double omega, double *coef, int *squared,
                          double *size)
{
	double ar, ai;
	double d1 = inverse(-lr, omega - li, &ar, &ai, squared);   /* jω − λ */
	*size = fabs(ar) + fabs(ai);   /* |a| within a factor √2, without a square root */
	if (li == 0.0) {
		coef[0] = ar;
		coef[1] = -ai;
		coef[2] = ai;
		coef[3] = ar;
		return d1;
	}
	double br, bi;
	int squared2;
	double d2 = inverse(-lr, -omega - li, &br, &bi, &squared2);   /* −jω − λ */
	*size += fabs(br) + fabs(bi);
	coef[0] = ar + br;
	coef[1] = -(ai + bi);
	coef[2] = ai - bi;
	coef[3] = ar - br;
	if (*squared != squared2) {   /* compare distances, not a distance with a square */
		d1 = *squared ? sqrt(d1) : d1;
		d2 = squared2 ? sqrt(d2) : d2;
		*squared = 0;
	}
	return d1 < d2 ? d1 : d2;
}

static void accumulate(int entries, const double *coef, const double *restrict rr,
                       const double *restrict ri, double *restrict re, double *restrict im)
{
	double alpha = coef[0], beta = coef[1], gamma = coef[2], delta = coef[3];
	for (int e = 0; e < entries; e++) {
		re[e] += alpha * rr[e] + beta * ri[e];
		im[e] += gamma * rr[e] + delta * ri[e];
	}
}

int pni_fr_modal_eval(FrModal *m, double omega, double *G, double *rcond, double *error)
{
	double near2 = INFINITY, near = INFINITY;   /* squared distances, and plain ones */
	double scale = m->dmax;   /* Σ_t max|R_t| (|a_t| + |b_t|) + max|D|: what the sum cancels from */
	for (int t = 0; t < m->terms; t++) {
		int squared;
		double size, d = multipliers(m->lr[t], m->li[t], omega, m->coef + 4 * t, &squared, &size);
		if (squared)
			near2 = d < near2 ? d : near2;
		else
			near = d < near ? d : near;
		scale += m->rmax[t] * size;
	}
	*error = PNI_FR_ERROR_SAFETY * (m->eta + sqrt((double)m->terms) * DBL_EPSILON) * scale;
	*rcond = fmin(sqrt(near2), near) / (m->kappa * (fabs(omega) + m->hnorm));
	if (!(*rcond >= PN_FR_RCOND_TOL))
		return PN_EPOLE;
	int entries = m->entries;
	for (int e = 0; e < entries; e++) {
		m->re[e] = m->D[e];
		m->im[e] = 0.0;
	}
	for (int t = 0; t < m->terms; t++)
		accumulate(entries, m->coef + 4 * t, m->Rr + count(entries, t), m->Ri + count(entries, t),
		           m->re, m->im);
	for (int e = 0; e < entries; e++)
		if (!isfinite(m->re[e]) || !isfinite(m->im[e]))
			return PN_EPOLE;   /* overflow on a near-pole point; nothing is written */
	for (int e = 0; e < entries; e++) {
		G[2 * e] = m->re[e];
		G[2 * e + 1] = m->im[e];
	}
	return PN_OK;
}

/* η = the largest defect of the residues' first two moments, Σ R_k and Σ λ_k R_k, against
 * C0 B0 and C0 A0 B0 from the balanced model itself (every structural zero exact there),
 * less the rounding of those products, relative to Σ |R_k| |λ_k|^j. The cancellation that
 * makes G small (far above the modes, or between them) is exactly the one these moments
 * express, so their defect measures how far the residues are from cancelling as they should. */
void pni_fr_modal_calibrate(FrModal *m, int n, int nu, int ny, const double *A0,
                            const double *B0, const double *C0, double *work)
{
	double *x = work, *ax = work + n, *exact = work + 2 * (size_t)n, *size = exact + ny;
	double worst = 0.0;
	for (int j = 0; j <= 1; j++) {
		double scale = 0.0;
		for (int t = 0; t < m->terms; t++) {
			double lam = hypot(m->lr[t], m->li[t]);
			scale += (m->li[t] == 0.0 ? 1.0 : 2.0) * m->rmax[t] * (j ? lam : 1.0);
		}
		for (int c = 0; c < nu; c++) {
			pni_fr_moment(n, ny, A0, B0, C0, j, c, x, ax, exact, size);
			for (int r = 0; r < ny; r++) {
				double sum = 0.0;
				size_t e = (size_t)r + count(ny, c);
				for (int t = 0; t < m->terms; t++) {
					double rr = m->Rr[count(m->entries, t) + e], ri = m->Ri[count(m->entries, t) + e];
					double f = m->li[t] == 0.0 ? 1.0 : 2.0;
					sum += j ? f * (m->lr[t] * rr - m->li[t] * ri) : f * rr;
				}
				double defect = fabs(sum - exact[r]) - 4.0 * n * DBL_EPSILON * size[r];
				if (scale > 0.0 && defect / scale > worst)
					worst = defect / scale;
			}
		}
	}
	m->eta = worst;
}
