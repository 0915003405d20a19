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
 * stored pattern (freqresp.c), the same condition estimate and refusal of a pole.
 *
 * The bordered form (pn_border: A = As + U Vt, nb border columns). KLU cannot make a dense A
 * sparse: a free hub carrying a modal appendage couples every modal state to every modal
 * acceleration through the hub's six, and half of A is nonzero. Given the assembly's border,
 * the workspace factors instead the (n + nb)-square
 *     M = [ jωI − As0   −U0 S ]      (As0 = T⁻¹ As T, U0 = T⁻¹ U, Vt0 = Vt T: the closed A's
 *         [ −S⁻¹ Vt0     I    ]       balancing T, and S a power-of-two scaling of the border)
 * whose Schur complement on the border block is jωI − A0 itself, so that (M⁻¹)₁₁ = (jωI − A0)⁻¹
 * and (M⁻ᴴ)₁₁ = (jωI − A0)⁻ᴴ: a solve pads its right-hand side with nb zeros and keeps the first
 * n entries, and the condition estimate, the refinement and the output map of freqresp.c are
 * those of the closed model, unchanged. The residual of the refinement is that of the closed
 * jωI − A0 too, formed through the border (A0 x = As0 x + U0 (Vt0 x)) in O(nnz(M)). KLU pivots
 * on the whole of M (AMD orders the dense border rows and columns last), so the elimination
 * does not need As to be invertible, which it is not near a cantilevered mode. The 1-norm
 * returned by the factorisation is that of jωI − A0, from its column sums kept at creation. */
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
	int n, nnz;              /* n: the model's states */
	int nb, N;               /* border columns (0: the closed A0), N = n + nb: the order */
	int *Ap, *Ai;            /* N + 1, nnz: the pattern in compressed columns */
	int *diag;               /* N: where (j, j) is in Ai */
	double *Av;              /* nnz: −A0 in the pattern's order (0 on an empty diagonal), or
	                            M at ω = 0 when bordered */
	double *Ax;              /* 2 nnz: this point's jωI − A0 (or M), interleaved */
	double *offsum, *adiag;  /* n each, bordered only: the closed A0's column sums of |a_ij|,
	                            i ≠ j, and its diagonal, for the 1-norm of jωI − A0 */
	double complex *pad;     /* N, bordered only: a right-hand side padded with zeros */
	klu_common common;
	klu_symbolic *sym;
	klu_numeric *slot[SLOTS];   /* one decade's (or ω = 0's) kept order, NULL until needed */
	double growth[SLOTS];    /* the reciprocal pivot growth of its pivoted factorisation */
	klu_numeric *fresh;      /* the last point factored with its own pivoting */
	klu_numeric *cur;        /* this point's factors: a slot's or fresh */
	long refactored, fresh_count;
};

int pn_border_create(pn_border *b, int nx, int nb)
{
	if (b == NULL)
		return PN_EARG;
	memset(b, 0, sizeof *b);
	if (nx < 0 || nb < 0)
		return PN_EARG;
	int failed = 0;
	b->As = pni_storage_alloc(count(nx, nx), sizeof(double), &failed);
	b->U = pni_storage_alloc(count(nx, nb), sizeof(double), &failed);
	b->Vt = pni_storage_alloc(count(nb, nx), sizeof(double), &failed);
	b->nx = nx;
	b->nb = nb;
	if (failed) {
		pn_border_destroy(b);
		return PN_ENOMEM;
	}
	return PN_OK;
}

void pn_border_destroy(pn_border *b)
{
	if (b == NULL)
		return;
	pni_storage_free(b->As);
	pni_storage_free(b->U);
	pni_storage_free(b->Vt);
	memset(b, 0, sizeof *b);
}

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
	pni_storage_free(s->offsum);
	pni_storage_free(s->adiag);
	pni_storage_free(s->pad);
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

/* A workspace for an order-N pattern of size entries, n of them states; NULL when memory
 * ran out. */
static FrSparse *new_sparse(int n, int nb, int size)
{
	int failed = 0, N = n + nb;
	FrSparse *s = pni_storage_alloc(1, sizeof *s, &failed);
	if (s == NULL)
		return NULL;
	s->n = n;
	s->nb = nb;
	s->N = N;
	s->nnz = size;
	s->Ap = pni_storage_alloc((size_t)N + 1, sizeof(int), &failed);
	s->Ai = pni_storage_alloc((size_t)size, sizeof(int), &failed);
	s->diag = pni_storage_alloc((size_t)N, sizeof(int), &failed);
	s->Av = pni_storage_alloc((size_t)size, sizeof(double), &failed);
	s->Ax = pni_storage_alloc(2 * (size_t)size, sizeof(double), &failed);
	if (nb > 0) {
		s->offsum = pni_storage_alloc((size_t)n, sizeof(double), &failed);
		s->adiag = pni_storage_alloc((size_t)n, sizeof(double), &failed);
		s->pad = pni_storage_alloc((size_t)N, sizeof(double complex), &failed);
	}
	if (failed) {
		pni_fr_sparse_destroy(s);
		return NULL;
	}
	return s;
}

/* KLU's symbolic analysis of s's pattern; on failure s is destroyed and *out stays NULL. */
static int analyze(FrSparse *s, FrSparse **out, double *lu_nnz, double *nnz)
{
	klu_defaults(&s->common);
	s->sym = klu_analyze(s->N, s->Ap, s->Ai, &s->common);
	if (s->sym == NULL) {
		int status = s->common.status == KLU_OUT_OF_MEMORY ? PN_ENOMEM : PN_OK;
		pni_fr_sparse_destroy(s);
		return status;
	}
	if (lu_nnz)
		*lu_nnz = s->sym->lnz + s->sym->unz;
	if (nnz)
		*nnz = s->nnz;
	*out = s;
	return PN_OK;
}

int pni_fr_sparse_create(FrSparse **out, int n, const double *A0, double *lu_nnz, double *nnz)
{
	*out = NULL;
	int size = pattern_size(n, A0);
	if (n <= 0 || size < 0)
		return PN_OK;
	FrSparse *s = new_sparse(n, 0, size);
	if (s == NULL)
		return PN_ENOMEM;
	fill_pattern(s, A0);
	return analyze(s, out, lu_nnz, nnz);
}

int pni_fr_sparse_copy(FrSparse **out, const FrSparse *src)
{
	*out = NULL;
	if (src == NULL)
		return PN_OK;
	FrSparse *s = new_sparse(src->n, src->nb, src->nnz);
	if (s == NULL)
		return PN_ENOMEM;
	memcpy(s->Ap, src->Ap, sizeof(int) * ((size_t)src->N + 1));
	memcpy(s->Ai, src->Ai, sizeof(int) * (size_t)src->nnz);
	memcpy(s->diag, src->diag, sizeof(int) * (size_t)src->N);
	memcpy(s->Av, src->Av, sizeof(double) * (size_t)src->nnz);
	if (src->nb > 0) {
		memcpy(s->offsum, src->offsum, sizeof(double) * (size_t)src->n);
		memcpy(s->adiag, src->adiag, sizeof(double) * (size_t)src->n);
	}
	/* the same pattern analysed again (deterministic): the same factors */
	int status = analyze(s, out, NULL, NULL);
	return *out == NULL && status == PN_OK ? PN_ENOMEM : status;
}

/* ---- the bordered form ---------------------------------------------------------------------- */

/* The border balanced as the closed A0 is: T e_j = d_j e_from(j), with to[i] the balanced index
 * of state i and d[j] the scale of balanced index j (freqresp.c's balance). U0 (n x nb) and
 * Vt0 (nb x n) are made in balanced order, As0 is read through from[] where it is needed
 * (an n x n copy would cost more than the rest of the setup). */
typedef struct {
	const pn_border *b;
	const double *d;
	int *from;               /* n: the state of each balanced index */
	double *U0, *Vt0;
	double *scale;           /* nb: S, powers of two */
} Balanced;

/* As0(i, j), balanced indices. */
static double as0(int n, const Balanced *z, int i, int j)
{
	return z->b->As[z->from[i] + count(n, z->from[j])] * z->d[j] / z->d[i];
}

static void balance_border(int n, const int *to, const double *d, const pn_border *b, Balanced *z)
{
	int nb = b->nb;
	z->b = b;
	z->d = d;
	for (int ic = 0; ic < n; ic++) {
		int jc = to[ic];
		z->from[jc] = ic;
		for (int k = 0; k < nb; k++)
			z->Vt0[k + count(nb, jc)] = b->Vt[k + count(nb, ic)] * d[jc];
	}
	for (int k = 0; k < nb; k++)
		for (int i = 0; i < n; i++)
			z->U0[to[i] + count(n, k)] = b->U[i + count(n, k)] / d[to[i]];
	for (int k = 0; k < nb; k++) {   /* |U0 e_k s|₁ ≈ |e_kᵀ Vt0 / s|₁, by a power of two */
		double cu = 0.0, rv = 0.0;
		for (int i = 0; i < n; i++) {
			cu += fabs(z->U0[i + count(n, k)]);
			rv += fabs(z->Vt0[k + count(nb, i)]);
		}
		z->scale[k] = cu > 0.0 && rv > 0.0 ? ldexp(1.0, (int)lround(0.5 * log2(rv / cu))) : 1.0;
	}
}

static long bordered_size(int n, int nb, const Balanced *z)
{
	long size = nb;
	for (size_t i = 0; i < count(n, n); i++)
		size += z->b->As[i] != 0.0;
	for (int j = 0; j < n; j++)
		size += z->b->As[j + count(n, j)] == 0.0;   /* the whole diagonal */
	for (size_t i = 0; i < count(n, nb); i++)
		size += (z->U0[i] != 0.0) + (z->Vt0[i] != 0.0);
	return size;
}

/* M at ω = 0 in compressed columns (see the top of the file). */
static void fill_bordered(FrSparse *s, const Balanced *z)
{
	int n = s->n, nb = s->nb, at = 0;
	for (int j = 0; j < n; j++) {
		s->Ap[j] = at;
		for (int i = 0; i < n; i++) {
			double a = as0(n, z, i, j);
			if (i != j && a == 0.0)
				continue;
			if (i == j)
				s->diag[j] = at;
			s->Ai[at] = i;
			s->Av[at++] = -a;
		}
		for (int k = 0; k < nb; k++)
			if (z->Vt0[k + count(nb, j)] != 0.0) {
				s->Ai[at] = n + k;
				s->Av[at++] = -z->Vt0[k + count(nb, j)] / z->scale[k];
			}
	}
	for (int k = 0; k < nb; k++) {
		s->Ap[n + k] = at;
		for (int i = 0; i < n; i++)
			if (z->U0[i + count(n, k)] != 0.0) {
				s->Ai[at] = i;
				s->Av[at++] = -z->U0[i + count(n, k)] * z->scale[k];
			}
		s->diag[n + k] = at;
		s->Ai[at] = n + k;
		s->Av[at++] = 1.0;
	}
	s->Ap[n + nb] = at;
}

static void closed_sums(FrSparse *s, const double *A0)
{
	int n = s->n;
	for (int j = 0; j < n; j++) {
		double sum = 0.0;
		for (int i = 0; i < n; i++)
			sum += i == j ? 0.0 : fabs(A0[i + count(n, j)]);
		s->offsum[j] = sum;
		s->adiag[j] = A0[j + count(n, j)];
	}
}

/* The bordered workspace when its pattern is smaller than the closed A0's (then *bordered = 1),
 * else NULL and PN_OK; PN_ENOMEM when memory ran out. */
static int try_bordered(FrSparse **out, int n, const double *A0, const int *to, const double *d,
                        const pn_border *b, double *lu_nnz, double *nnz)
{
	int failed = 0, nb = b->nb;
	Balanced z;
	z.from = pni_storage_alloc((size_t)n, sizeof(int), &failed);
	z.U0 = pni_storage_alloc(count(n, nb), sizeof(double), &failed);
	z.Vt0 = pni_storage_alloc(count(nb, n), sizeof(double), &failed);
	z.scale = pni_storage_alloc((size_t)nb, sizeof(double), &failed);
	int status = failed ? PN_ENOMEM : PN_OK;
	if (status == PN_OK) {
		balance_border(n, to, d, b, &z);
		long size = bordered_size(n, nb, &z), closed = pattern_size(n, A0);
		if (size <= 2147483647L && (closed < 0 || size < closed)) {
			FrSparse *s = new_sparse(n, nb, (int)size);
			if (s == NULL)
				status = PN_ENOMEM;
			else {
				fill_bordered(s, &z);
				closed_sums(s, A0);
				status = analyze(s, out, lu_nnz, nnz);
			}
		}
	}
	pni_storage_free(z.from);
	pni_storage_free(z.U0);
	pni_storage_free(z.Vt0);
	pni_storage_free(z.scale);
	return status;
}

int pni_fr_sparse_create_bordered(FrSparse **out, int n, const double *A0, const int *to,
                                  const double *d, const pn_border *border, double *lu_nnz,
                                  double *nnz)
{
	*out = NULL;
	if (n <= 0)
		return PN_OK;
	if (border && border->nb > 0 && border->nx == n) {
		int status = try_bordered(out, n, A0, to, d, border, lu_nnz, nnz);
		if (status != PN_OK || *out)
			return status;
	}
	return pni_fr_sparse_create(out, n, A0, lu_nnz, nnz);
}

int pni_fr_sparse_border(const FrSparse *s)
{
	return s ? s->nb : 0;
}

/* Ax = jωI − A0 (or M); returns the 1-norm of jωI − A0. */
static double shift(FrSparse *s, double omega)
{
	double norm = 0.0;
	if (s->nb > 0) {
		for (int p = 0; p < s->nnz; p++) {
			s->Ax[2 * p] = s->Av[p];
			s->Ax[2 * p + 1] = 0.0;
		}
		for (int j = 0; j < s->n; j++) {
			s->Ax[2 * s->diag[j] + 1] = omega;
			double col = s->offsum[j] + hypot(s->adiag[j], omega);
			norm = col > norm ? col : norm;
		}
		return norm;
	}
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

/* The first n entries of M⁻¹ [x; 0] (conj: of M⁻ᴴ [x; 0]) into x. */
static void solve_padded(FrSparse *s, double complex *x, int conj)
{
	memcpy(s->pad, x, sizeof(double complex) * (size_t)s->n);
	memset(s->pad + s->n, 0, sizeof(double complex) * (size_t)s->nb);
	if (conj)
		klu_z_tsolve(s->sym, s->cur, s->N, 1, (double *)s->pad, 1, &s->common);
	else
		klu_z_solve(s->sym, s->cur, s->N, 1, (double *)s->pad, &s->common);
	memcpy(x, s->pad, sizeof(double complex) * (size_t)s->n);
}

void pni_fr_sparse_solve(FrSparse *s, double complex *X, int nrhs)
{
	if (s->nb == 0) {
		klu_z_solve(s->sym, s->cur, s->n, nrhs, (double *)X, &s->common);
		return;
	}
	for (int c = 0; c < nrhs; c++)
		solve_padded(s, X + count(s->n, c), 0);
}

void pni_fr_sparse_solve_h(FrSparse *s, double complex *x)
{
	if (s->nb == 0)
		klu_z_tsolve(s->sym, s->cur, s->n, 1, (double *)x, 1, &s->common);
	else
		solve_padded(s, x, 1);
}

/* The bordered residual r = b − (jωI − A0) x = b − jω x + As0 x + (U0 S)(S⁻¹ Vt0 x), from the
 * stored −As0, −S⁻¹ Vt0 and −U0 S: first y = S⁻¹ Vt0 x (nb entries, in the tail of s->pad,
 * which no solve uses meanwhile), then U0 S y. */
static void residual_bordered(FrSparse *s, double omega, const double *b, const double *x,
                              double *restrict r)
{
	int n = s->n;
	double *y = (double *)(s->pad + n);
	memset(y, 0, sizeof(double) * 2 * (size_t)s->nb);
	for (int i = 0; i < n; i++) {   /* b − jω x */
		r[2 * i] = b[i] + omega * x[2 * i + 1];
		r[2 * i + 1] = -omega * x[2 * i];
	}
	for (int j = 0; j < n; j++) {
		double xr = x[2 * j], xi = x[2 * j + 1];
		for (int p = s->Ap[j]; p < s->Ap[j + 1]; p++) {
			int i = s->Ai[p];
			double *t = i < n ? r + 2 * i : y + 2 * (i - n);
			t[0] -= s->Av[p] * xr;
			t[1] -= s->Av[p] * xi;
		}
	}
	for (int k = 0; k < s->nb; k++) {
		int j = n + k;
		double yr = y[2 * k], yi = y[2 * k + 1];
		for (int p = s->Ap[j]; p < s->Ap[j + 1]; p++) {
			int i = s->Ai[p];
			if (i >= n)
				continue;
			r[2 * i] -= s->Av[p] * yr;
			r[2 * i + 1] -= s->Av[p] * yi;
		}
	}
}

void pni_fr_sparse_residual(FrSparse *s, double omega, const double *B0,
                            const double complex *X, double complex *R, int nrhs)
{
	int n = s->n;
	if (s->nb > 0) {
		for (int c = 0; c < nrhs; c++)
			residual_bordered(s, omega, B0 + count(n, c), (const double *)(X + count(n, c)),
			                  (double *)(R + count(n, c)));
		return;
	}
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
