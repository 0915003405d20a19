/* fr_sparse.c — the direct path of the frequency response by sparse LU: jωI − A0 (the model
 * balanced by dgebal's permutation and power-of-two scaling, as the dense direct path of
 * fr_direct.c takes it) in compressed columns, factored by KLU (SuiteSparse, Davis and
 * Palamadai Natarajan 2010: the sparse LU of circuit simulators, made for one pattern
 * factored again at every frequency of an AC analysis).
 *
 * Why sparse: A of a multibody model is sparse (second-order structure, modal appendages
 * coupled to a few rigid DOFs, chains), and the dense direct LU costs O(n³) per point:
 * 280-440 ms at 1012 states. KLU's fill-reducing order (BTF, then AMD) is computed once per
 * model (klu_analyze); the numbers are factored per point in O(nnz(L + U)).
 *
 * Pivot orders. klu_refactor reuses a factorisation's row order without pivoting: cheap,
 * but the order good at one frequency is not good at all: jω on the diagonal is the natural
 * pivot far above the modes and far too small below them. Each decade of |ω| therefore
 * keeps its own order, that of a pivoted factorisation (klu_factor, threshold partial
 * pivoting) at the decade's geometric centre, made when the decade is first needed. A point
 * is refactored in its decade's order, and its reciprocal pivot growth (klu_rgrowth) is
 * compared with the one the pivoted factorisation had at the centre: more than
 * GROWTH_LIMIT times worse, and the point is factored afresh with its own pivoting. The
 * factors of a point thus depend on ω alone, never on the points a workspace saw before,
 * which keeps a sweep bitwise identical for every thread count.
 *
 * Accuracy is that of the dense direct path: the same coordinates (no change of basis, so
 * structural zeros stay zero), one step of iterative refinement with the residual from the
 * stored pattern (freqresp.c), the same condition estimate and refusal of a pole. */
#include "fr_sparse.h"

#include "portnet.h"
#include "storage.h"

#include <math.h>
#include <string.h>
#include <suitesparse/klu.h>

/* Decades of |ω| with a kept pivot order: 10^(FIRST_DECADE) .. 10^(FIRST_DECADE + DECADES)
 * rad/s; frequencies outside use the nearest end decade's order, and ω = 0 has its own. */
enum { FIRST_DECADE = -8, DECADES = 18, SLOTS = DECADES + 1 };

/* A refactorisation whose reciprocal pivot growth is below 1 / GROWTH_LIMIT of the pivoted
 * one at the decade's centre is done again with pivoting. */
#define GROWTH_LIMIT 100.0

struct FrSparse {
	int n, nnz;
	int *Ap, *Ai;            /* n + 1, nnz: the pattern in compressed columns */
	int *diag;               /* n: where (j, j) is in Ai */
	double *Av;              /* nnz: −A0 in the pattern's order (0 on an empty diagonal) */
	double *Ax;              /* 2 nnz: this point's jωI − A0, interleaved */
	klu_common common;
	klu_symbolic *sym;
	klu_numeric *slot[SLOTS];   /* one decade's (or ω = 0's) kept order, NULL until needed */
	double growth[SLOTS];    /* the reciprocal pivot growth of its pivoted factorisation */
	klu_numeric *fresh;      /* the last point factored with its own pivoting */
	klu_numeric *cur;        /* this point's factors: a slot's or fresh */
	long refactored, fresh_count;
};

void pni_fr_sparse_destroy(FrSparse *s)
{
	if (s == NULL)
		return;
	for (int k = 0; k < SLOTS; k++)
		if (s->slot[k])
			klu_z_free_numeric(&s->slot[k], &s->common);
	if (s->fresh)
		klu_z_free_numeric(&s->fresh, &s->common);
	if (s->sym)
		klu_free_symbolic(&s->sym, &s->common);
	pni_storage_free(s->Ap);
	pni_storage_free(s->Ai);
	pni_storage_free(s->diag);
	pni_storage_free(s->Av);
	pni_storage_free(s->Ax);
	pni_storage_free(s);
}

static int pattern_size(int n, const double *A0)
{
	long nnz = 0;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			nnz += i == j || A0[i + count(n, j)] != 0.0;
	return nnz > 2147483647L ? -1 : (int)nnz;
}

static void fill_pattern(FrSparse *s, const double *A0)
{
	int n = s->n, at = 0;
	for (int j = 0; j < n; j++) {
		s->Ap[j] = at;
		for (int i = 0; i < n; i++) {
			double a = A0[i + count(n, j)];
			if (i != j && a == 0.0)
				continue;
			if (i == j)
				s->diag[j] = at;
			s->Ai[at] = i;
			s->Av[at++] = -a;
		}
	}
	s->Ap[n] = at;
}

int pni_fr_sparse_create(FrSparse **out, int n, const double *A0, double *lu_nnz, double *nnz)
{
	*out = NULL;
	int size = pattern_size(n, A0), failed = 0;
	if (n <= 0 || size < 0)
		return PN_OK;
	FrSparse *s = pni_storage_alloc(1, sizeof *s, &failed);
	if (s == NULL)
		return PN_ENOMEM;
	s->n = n;
	s->nnz = size;
	s->Ap = pni_storage_alloc((size_t)n + 1, sizeof(int), &failed);
	s->Ai = pni_storage_alloc((size_t)size, sizeof(int), &failed);
	s->diag = pni_storage_alloc((size_t)n, sizeof(int), &failed);
	s->Av = pni_storage_alloc((size_t)size, sizeof(double), &failed);
	s->Ax = pni_storage_alloc(2 * (size_t)size, sizeof(double), &failed);
	if (failed) {
		pni_fr_sparse_destroy(s);
		return PN_ENOMEM;
	}
	fill_pattern(s, A0);
	klu_defaults(&s->common);
	s->sym = klu_analyze(n, s->Ap, s->Ai, &s->common);
	if (s->sym == NULL) {
		int status = s->common.status == KLU_OUT_OF_MEMORY ? PN_ENOMEM : PN_OK;
		pni_fr_sparse_destroy(s);
		return status;
	}
	*lu_nnz = s->sym->lnz + s->sym->unz;
	*nnz = size;
	*out = s;
	return PN_OK;
}

/* Ax = jωI − A0; returns its 1-norm. */
static double shift(FrSparse *s, double omega)
{
	double norm = 0.0;
	for (int j = 0; j < s->n; j++) {
		double col = 0.0;
		for (int p = s->Ap[j]; p < s->Ap[j + 1]; p++) {
			s->Ax[2 * p] = s->Av[p];
			s->Ax[2 * p + 1] = 0.0;
			col += p == s->diag[j] ? 0.0 : fabs(s->Av[p]);
		}
		s->Ax[2 * s->diag[j] + 1] = omega;
		col += hypot(s->Av[s->diag[j]], omega);
		norm = col > norm ? col : norm;
	}
	return norm;
}

static int slot_of(double omega)
{
	if (omega == 0.0)
		return 0;
	int d = (int)floor(log10(fabs(omega)));
	d = d < FIRST_DECADE ? FIRST_DECADE : d >= FIRST_DECADE + DECADES ? FIRST_DECADE + DECADES - 1 : d;
	return 1 + d - FIRST_DECADE;
}

/* A pivoted factorisation of the current Ax into *num (freed first), with its growth. */
static int factor_pivoted(FrSparse *s, klu_numeric **num, double *growth)
{
	if (*num)
		klu_z_free_numeric(num, &s->common);
	*num = klu_z_factor(s->Ap, s->Ai, s->Ax, s->sym, &s->common);
	if (*num == NULL)
		return s->common.status == KLU_OUT_OF_MEMORY ? PN_ENOMEM : 1;
	if (!klu_z_rgrowth(s->Ap, s->Ai, s->Ax, s->sym, *num, &s->common))
		return 1;
	*growth = s->common.rgrowth;
	return PN_OK;
}

/* Slot k's kept order, made at its decade's centre on first use; Ax is left at the centre. */
static int make_slot(FrSparse *s, int k, double omega)
{
	double centre = k == 0 ? 0.0 : pow(10.0, FIRST_DECADE + (k - 1) + 0.5);
	shift(s, omega < 0.0 ? -centre : centre);
	int status = factor_pivoted(s, &s->slot[k], &s->growth[k]);
	if (status != PN_OK && s->slot[k])
		klu_z_free_numeric(&s->slot[k], &s->common);
	return status;
}

int pni_fr_sparse_factor(FrSparse *s, double omega, double *anorm)
{
	int k = slot_of(omega);
	s->cur = NULL;
	if (s->slot[k] == NULL) {
		int status = make_slot(s, k, omega);
		if (status == PN_ENOMEM)
			return status;
	}
	*anorm = shift(s, omega);
	if (s->slot[k] && klu_z_refactor(s->Ap, s->Ai, s->Ax, s->sym, s->slot[k], &s->common)
	    && klu_z_rgrowth(s->Ap, s->Ai, s->Ax, s->sym, s->slot[k], &s->common)
	    && s->common.rgrowth * GROWTH_LIMIT >= s->growth[k]) {
		s->cur = s->slot[k];
		s->refactored++;
		return PN_OK;
	}
	double growth;
	int status = factor_pivoted(s, &s->fresh, &growth);
	s->fresh_count++;
	if (status == PN_OK)
		s->cur = s->fresh;
	return status;
}

void pni_fr_sparse_solve(FrSparse *s, double complex *X, int nrhs)
{
	klu_z_solve(s->sym, s->cur, s->n, nrhs, (double *)X, &s->common);
}

void pni_fr_sparse_solve_h(FrSparse *s, double complex *x)
{
	klu_z_tsolve(s->sym, s->cur, s->n, 1, (double *)x, 1, &s->common);
}

void pni_fr_sparse_residual(const FrSparse *s, double omega, const double *B0,
                            const double complex *X, double complex *R, int nrhs)
{
	int n = s->n;
	for (int c = 0; c < nrhs; c++) {   /* real arithmetic on the interleaved parts */
		const double *x = (const double *)(X + count(n, c)), *b = B0 + count(n, c);
		double *restrict r = (double *)(R + count(n, c));
		for (int i = 0; i < n; i++) {   /* b − jω x */
			r[2 * i] = b[i] + omega * x[2 * i + 1];
			r[2 * i + 1] = -omega * x[2 * i];
		}
		for (int j = 0; j < n; j++) {   /* + A0 x = −(−A0) x, column by column */
			double xr = x[2 * j], xi = x[2 * j + 1];
			for (int p = s->Ap[j]; p < s->Ap[j + 1]; p++) {
				r[2 * s->Ai[p]] -= s->Av[p] * xr;
				r[2 * s->Ai[p] + 1] -= s->Av[p] * xi;
			}
		}
	}
}

void pni_fr_sparse_counts(const FrSparse *s, long *refactored, long *fresh)
{
	*refactored = s ? s->refactored : 0;
	*fresh = s ? s->fresh_count : 0;
}
