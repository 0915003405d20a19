/* modes_band.c — pn_modes_band: the modes whose frequency |λ|/2π lies in a band, for models
 * too big for dgeev (O(n³) time, O(n²) memory: a chain of 300 bodies took 20 s, 1500 ran out
 * of memory), by shift-invert Arnoldi on the sparse A: ARPACK's znaupd/zneupd on
 * (A_bal − σI)⁻¹, applied with KLU's factors of A_bal − σI (A_bal: A scaled by powers of two
 * as dgebal scales it, so that the conditions and error bounds are those pn_modes reports).
 * Small models, and any call that asks for it, take dgeev (pn_modes_structural) instead.
 *
 * Completeness. For a non-symmetric A there is no inertia count of the eigenvalues in a
 * region, so every eigenvalue of the band is found by covering the band's region of the
 * upper half plane, R_lo <= |λ| <= R_hi, 0 <= arg λ <= π (2π R = the band's edges), with
 * certified disks:
 *  - the region is split into cells in (log |λ|, arg λ), a quadtree grown where needed;
 *  - a cell is covered by a shift σ when the nev eigenvalues of A nearest to σ, all converged
 *    and each with a residual |A v − λ v| <= 1e-10 |A_bal|₁ |v| checked here, reach out to a
 *    distance d at least the cell's farthest point from σ: every eigenvalue closer than d is
 *    then among them (the wanted set of shift-invert Arnoldi with which = "LM"), so every
 *    eigenvalue inside the cell is;
 *  - a cell not yet inside an earlier shift's disk gets a shift at its centre; if its disk
 *    falls short, the cell holds nev eigenvalues or more (nev is doubled, up to NEV_MAX) or
 *    it is too big for one shift (it is split in four);
 *  - each eigenvalue is taken from the shift that covered its own cell, so none is counted
 *    twice however the disks overlap, and repeated eigenvalues keep their multiplicity.
 * What the argument rests on is the Arnoldi process finding the nev eigenvalues nearest to σ
 * (a start vector with a component along each of them: a seeded random one; repeated
 * eigenvalues come out of the restarts as ARPACK's locking lets them). It is cross-checked
 * against dgeev in tests/unit/test_modes_band.c, a few hundred states with ζ = 0.001 and
 * double eigenvalues.
 *
 * Each mode then gets what pn_modes gives it: left eigenvectors by inverse iteration with
 * (A_bal − λI)ᴴ (KLU's transposed solve), made biorthonormal to the right ones within a
 * cluster of repeated eigenvalues; the condition 1/s, s = |lᴴr| / (|l| |r|); the error bound
 * n eps |A_bal|₁ cond; the dominant states by participation |conj(l_i) r_i|; the zero and
 * damping-floor decisions of modes.c; the same order. */
#include "portnet.h"
#include "storage.h"

#include <arpack/arpack.h>
#include <complex.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <suitesparse/klu.h>

static const double two_pi = 6.283185307179586476925286766559;
static const double pi = 3.14159265358979323846264338327950;

enum {
	NEV_START = 16,     /* eigenvalues wanted per shift at first */
	NEV_MAX = 64,       /* at most; a cell with more is split */
	MAX_DEPTH = 24,     /* quadtree depth: a cell 2^-24 of the band wide is a failure */
	MAX_SHIFTS = 4000,
	MAX_ITER = 40       /* Arnoldi restarts per shift: near eigenvalues it converges in
	                       5 .. 40; far from all, the empty disk certifies instead */
};

/* The residual an accepted eigenpair may have, relative to |A_bal|₁ |v|. */
#define RESIDUAL_TOL 1e-10
/* |Im λ| below this times |λ| reads as a real eigenvalue (complex arithmetic gives a real
 * eigenvalue of a real A an imaginary part of rounding). */
#define REAL_TOL 1e-9
/* Relative distance within which eigenvalues form a cluster for the left eigenvectors. */
#define CLUSTER_TOL 1e-6

/* ---- A_bal in compressed columns, and A_bal − σI factored ----------------------------- */

typedef struct {
	int n, nnz;
	int *Ap, *Ai, *diag;   /* pattern of A with the whole diagonal */
	double *Av;            /* A_bal's values */
	double *scale;         /* A_bal = S⁻¹ A S, S = diag(scale) */
	double *Ax;            /* 2 nnz: A_bal − σI */
	double norm1;          /* |A_bal|₁ */
	klu_common common;
	klu_symbolic *sym;
	klu_numeric *num;
} Op;

static void op_free(Op *op)
{
	if (op->num)
		klu_z_free_numeric(&op->num, &op->common);
	if (op->sym)
		klu_free_symbolic(&op->sym, &op->common);
	pni_storage_free(op->Ap);
	pni_storage_free(op->Ai);
	pni_storage_free(op->diag);
	pni_storage_free(op->Av);
	pni_storage_free(op->scale);
	pni_storage_free(op->Ax);
}

/* Column and row 2-norms of A_bal (diagonal included, as dgebal has them). */
static void norms(const Op *op, double *c, double *r)
{
	for (int i = 0; i < op->n; i++)
		c[i] = r[i] = 0.0;
	for (int j = 0; j < op->n; j++)
		for (int p = op->Ap[j]; p < op->Ap[j + 1]; p++) {
			double a = op->Av[p];
			c[j] += a * a;
			r[op->Ai[p]] += a * a;
		}
	for (int i = 0; i < op->n; i++) {
		c[i] = sqrt(c[i]);
		r[i] = sqrt(r[i]);
	}
}

/* dgebal's scaling loop (radix 2, accept when it lowers c + r below 0.95 of itself), on all
 * indices at once per sweep; at most 40 sweeps. Powers of two: no digit of A changes. */
static void balance(Op *op, double *c, double *r)
{
	int n = op->n;
	for (int i = 0; i < n; i++)
		op->scale[i] = 1.0;
	for (int sweep = 0; sweep < 40; sweep++) {
		norms(op, c, r);
		int changed = 0;
		for (int i = 0; i < n; i++) {
			double ci = c[i], ri = r[i], f = 1.0, s = ci + ri;
			if (ci == 0.0 || ri == 0.0)
				continue;
			while (ci < ri / 2.0 && f < 0x1p500) {
				f *= 2.0;
				ci *= 2.0;
				ri /= 2.0;
			}
			while (ci / 2.0 >= ri && f > 0x1p-500) {
				f /= 2.0;
				ci /= 2.0;
				ri *= 2.0;
			}
			if (ci + ri >= 0.95 * s)
				f = 1.0;
			c[i] = f;   /* this sweep's factor */
			changed |= f != 1.0;
		}
		if (!changed)
			break;
		for (int i = 0; i < n; i++)
			op->scale[i] *= c[i];
		for (int j = 0; j < n; j++)   /* column j times f_j, row i over f_i */
			for (int p = op->Ap[j]; p < op->Ap[j + 1]; p++)
				op->Av[p] *= c[j] / c[op->Ai[p]];
	}
	op->norm1 = 0.0;
	for (int j = 0; j < n; j++) {
		double s = 0.0;
		for (int p = op->Ap[j]; p < op->Ap[j + 1]; p++)
			s += fabs(op->Av[p]);
		op->norm1 = s > op->norm1 ? s : op->norm1;
	}
}

static int op_make(Op *op, const pn_ss *sys)
{
	int n = sys->nx, failed = 0;
	long nnz = 0;
	memset(op, 0, sizeof *op);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			nnz += i == j || sys->A[i + count(n, j)] != 0.0;
	if (nnz > INT_MAX / 2)
		return PN_ENOMEM;
	op->n = n;
	op->nnz = (int)nnz;
	op->Ap = pni_storage_alloc((size_t)n + 1, sizeof(int), &failed);
	op->Ai = pni_storage_alloc((size_t)nnz, sizeof(int), &failed);
	op->diag = pni_storage_alloc((size_t)n, sizeof(int), &failed);
	op->Av = pni_storage_alloc((size_t)nnz, sizeof(double), &failed);
	op->scale = pni_storage_alloc((size_t)n, sizeof(double), &failed);
	op->Ax = pni_storage_alloc(2 * (size_t)nnz, sizeof(double), &failed);
	double *c = pni_storage_alloc(2 * (size_t)n, sizeof(double), &failed);
	if (failed) {
		pni_storage_free(c);
		return PN_ENOMEM;
	}
	int at = 0;
	for (int j = 0; j < n; j++) {
		op->Ap[j] = at;
		for (int i = 0; i < n; i++) {
			double a = sys->A[i + count(n, j)];
			if (i != j && a == 0.0)
				continue;
			if (i == j)
				op->diag[j] = at;
			op->Ai[at] = i;
			op->Av[at++] = a;
		}
	}
	op->Ap[n] = at;
	balance(op, c, c + n);
	pni_storage_free(c);
	klu_defaults(&op->common);
	op->sym = klu_analyze(n, op->Ap, op->Ai, &op->common);
	return op->sym ? PN_OK : op->common.status == KLU_OUT_OF_MEMORY ? PN_ENOMEM : PN_ELAPACK;
}

/* op->num = the factors of A_bal − σI (conj: of its conjugate transpose's conjugate, i.e.
 * the same matrix; the transposed solve gives the left vectors). 1 when singular. */
static int op_factor(Op *op, double complex sigma)
{
	for (int p = 0; p < op->nnz; p++) {
		op->Ax[2 * p] = op->Av[p];
		op->Ax[2 * p + 1] = 0.0;
	}
	for (int j = 0; j < op->n; j++) {
		op->Ax[2 * op->diag[j]] -= creal(sigma);
		op->Ax[2 * op->diag[j] + 1] -= cimag(sigma);
	}
	if (op->num)
		klu_z_free_numeric(&op->num, &op->common);
	op->num = klu_z_factor(op->Ap, op->Ai, op->Ax, op->sym, &op->common);
	if (op->num == NULL)
		return op->common.status == KLU_OUT_OF_MEMORY ? PN_ENOMEM : 1;
	return PN_OK;
}

/* y = A_bal x */
static void op_apply(const Op *op, const double complex *x, double complex *y)
{
	for (int i = 0; i < op->n; i++)
		y[i] = 0.0;
	for (int j = 0; j < op->n; j++)
		for (int p = op->Ap[j]; p < op->Ap[j + 1]; p++)
			y[op->Ai[p]] += op->Av[p] * x[j];
}

static double vnorm(int n, const double complex *x)
{
	double s = 0.0;
	for (int i = 0; i < n; i++)
		s += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
	return sqrt(s);
}

/* ---- one shift ------------------------------------------------------------------------- */

typedef struct {
	double complex sigma;
	double radius;          /* certified: every eigenvalue nearer than this was found */
	int found;              /* eigenpairs kept (those in the band's region) */
	double complex *lambda; /* found */
	double complex *vec;    /* n x found, right eigenvectors of A_bal */
} Shift;

/* A seeded pseudo-random start vector (Park-Miller): the same runs on every machine. */
static void start_vector(int n, double complex *v, unsigned long seed)
{
	unsigned long s = seed % 2147483647UL + 1;
	for (int i = 0; i < n; i++) {
		s = (16807UL * s) % 2147483647UL;
		double re = (double)s / 2147483647.0 - 0.5;
		s = (16807UL * s) % 2147483647UL;
		double im = (double)s / 2147483647.0 - 0.5;
		v[i] = re + im * I;
	}
}

typedef struct {
	double r_lo, r_hi;   /* rad/s; r_lo may be 0 */
	double u_lo, u_hi;   /* their logarithms (u_lo of a band from 0: the first ring's) */
} Band;

static int in_region(const Band *b, double complex z)
{
	double m = hypot(creal(z), cimag(z));
	return m >= b->r_lo && m <= b->r_hi && cimag(z) >= 0.0;
}

/* A real eigenvalue of a real A, computed in complex arithmetic: its imaginary part is
 * rounding. */
static double complex clean(double complex z)
{
	return fabs(cimag(z)) <= REAL_TOL * hypot(creal(z), cimag(z)) ? creal(z) + 0.0 * I : z;
}

/* A disk around σ with no eigenvalue in it. With R = (A − σI)⁻¹, every eigenvalue λ has
 * 1 / |λ − σ| <= ρ(R) <= |R^k|₂^(1/k) for every k (Gelfand): the powers see through the
 * non-normality that makes |R|₂ alone useless here (a stiff oscillator in state form has
 * |R|₂ ~ 1 where 1 / |λ − σ| ~ 1/40). |R^k|₂ is estimated by a few steps of power iteration on
 * (R^k)ᴴ R^k with the factors of A − σI, rescaled at every solve; it approaches the norm from
 * below, and EMPTY_SAFETY allows for the estimate being short of it. Where Arnoldi does not
 * converge, σ is far from every eigenvalue (behind a crowd of them at much the same
 * distance), and this certificate covers it instead. x, y: n complex each. */
enum { POWER_STEPS = 4 };
#define EMPTY_SAFETY 0.5

static double unit(int n, double complex *x)
{
	double s = vnorm(n, x);
	for (int i = 0; s > 0.0 && i < n; i++)
		x[i] /= s;
	return s;
}

static double empty_radius(Op *op, double complex *x, double complex *y, unsigned long seed)
{
	static const int powers[2] = {8, 24};
	int n = op->n;
	double best = 0.0;
	for (int q = 0; q < 2; q++) {
		int k = powers[q];
		start_vector(n, x, seed + 99991UL + (unsigned long)q);
		unit(n, x);
		double log_est = -INFINITY;
		for (int step = 0; step < POWER_STEPS; step++) {
			double lg = 0.0;
			memcpy(y, x, sizeof *y * (size_t)n);
			for (int i = 0; i < k; i++) {   /* y = R^k x, scaled */
				klu_z_solve(op->sym, op->num, n, 1, (double *)y, &op->common);
				double s = unit(n, y);
				if (!(s > 0.0) || !isfinite(s))
					return best;
				lg += log(s);
			}
			log_est = fmax(log_est, lg);   /* log |R^k x|, x unit: a lower bound of log |R^k| */
			memcpy(x, y, sizeof *x * (size_t)n);
			for (int i = 0; i < k; i++) {   /* x = (R^k)ᴴ y, direction only */
				klu_z_tsolve(op->sym, op->num, n, 1, (double *)x, 1, &op->common);
				if (!(unit(n, x) > 0.0))
					return best;
			}
		}
		double radius = exp((log(EMPTY_SAFETY) - log_est) / k);
		best = isfinite(radius) && radius > best ? radius : best;
	}
	return best;
}

/* nev eigenvalues of A_bal nearest to sigma by ARPACK (shift-invert, mode 3), checked;
 * sh->radius = the distance of the farthest of them when all converged and passed, else 0.
 * Keeps those in the band's region. Returns PN_OK, PN_ENOMEM or PN_ELAPACK. */
static int run_empty(Op *op, double complex sigma, unsigned long seed, Shift *sh)
{
	int n = op->n, failed = 0;
	memset(sh, 0, sizeof *sh);
	sh->sigma = sigma;
	int status = op_factor(op, sigma);
	if (status != PN_OK)
		return status == 1 ? PN_OK : status;   /* on an eigenvalue: certifies nothing */
	double complex *x = pni_storage_alloc(2 * (size_t)n, sizeof *x, &failed);
	if (failed)
		return PN_ENOMEM;
	sh->radius = empty_radius(op, x, x + n, seed);
	pni_storage_free(x);
	return PN_OK;
}

static int run_shift(Op *op, const Band *band, double complex sigma, int nev, unsigned long seed,
                     Shift *sh)
{
	int n = op->n, failed = 0;
	nev = nev < n - 2 ? nev : n - 2;
	int ncv = 2 * nev + 1 < n ? 2 * nev + 1 : n;
	int lworkl = 3 * ncv * ncv + 5 * ncv;
	memset(sh, 0, sizeof *sh);
	sh->sigma = sigma;
	int status = op_factor(op, sigma);
	if (status == 1) {   /* σ is an eigenvalue to working precision: move it a little */
		sigma += 1e-8 * (op->norm1 + cabs(sigma)) * (1.0 + I);
		sh->sigma = sigma;
		status = op_factor(op, sigma);
	}
	if (status != PN_OK)
		return status == 1 ? PN_ELAPACK : status;
	double complex *resid = pni_storage_alloc((size_t)n, sizeof *resid, &failed);
	double complex *v = pni_storage_alloc(count(n, ncv), sizeof *v, &failed);
	double complex *workd = pni_storage_alloc(3 * (size_t)n, sizeof *workd, &failed);
	double complex *workl = pni_storage_alloc((size_t)lworkl, sizeof *workl, &failed);
	double complex *workev = pni_storage_alloc(2 * (size_t)ncv, sizeof *workev, &failed);
	double *rwork = pni_storage_alloc((size_t)ncv, sizeof *rwork, &failed);
	double complex *d = pni_storage_alloc((size_t)nev + 1, sizeof *d, &failed);
	double complex *z = pni_storage_alloc(count(n, nev + 1), sizeof *z, &failed);
	double complex *w = pni_storage_alloc((size_t)n, sizeof *w, &failed);
	int *select = pni_storage_alloc((size_t)ncv, sizeof *select, &failed);
	sh->lambda = pni_storage_alloc((size_t)nev, sizeof *sh->lambda, &failed);
	sh->vec = pni_storage_alloc(count(n, nev), sizeof *sh->vec, &failed);
	status = failed ? PN_ENOMEM : PN_OK;
	int iparam[11] = {1, 0, MAX_ITER, 1, 0, 0, 3, 0, 0, 0, 0}, ipntr[14] = {0}, ido = 0, info = 1;
	if (status == PN_OK)
		start_vector(n, resid, seed);
	while (status == PN_OK) {
		znaupd_c(&ido, "I", n, "LM", nev, 0.0, resid, ncv, v, n, iparam, ipntr, workd, workl,
		         lworkl, rwork, &info);
		if (ido != -1 && ido != 1)
			break;
		double complex *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
		memcpy(y, x, sizeof *y * (size_t)n);
		klu_z_solve(op->sym, op->num, n, 1, (double *)y, &op->common);
	}
	int nconv = 0;
	if (status == PN_OK && info >= 0) {
		zneupd_c(1, "A", select, d, z, n, sigma, workev, "I", n, "LM", nev, 0.0, resid, ncv, v, n,
		         iparam, ipntr, workd, workl, lworkl, rwork, &info);
		nconv = info == 0 ? iparam[4] : 0;
	}
	double far = 0.0;
	int good = status == PN_OK && nconv >= nev;
	for (int k = 0; status == PN_OK && k < nconv; k++) {
		double complex *x = z + count(n, k), lambda = d[k];
		op_apply(op, x, w);
		for (int i = 0; i < n; i++)
			w[i] -= lambda * x[i];
		double vn = vnorm(n, x);
		if (!(vn > 0.0) || !(vnorm(n, w) <= RESIDUAL_TOL * op->norm1 * vn)) {
			good = 0;   /* not trusted: the disk certifies nothing */
			continue;
		}
		far = fmax(far, cabs(lambda - sigma));
		lambda = clean(lambda);
		if (in_region(band, lambda) && sh->found < nev) {
			sh->lambda[sh->found] = lambda;
			memcpy(sh->vec + count(n, sh->found), x, sizeof *x * (size_t)n);
			sh->found++;
		}
	}
	sh->radius = good ? far * (1.0 - 1e-6) : 0.0;   /* strictly inside: the found ones */
	pni_storage_free(resid);
	pni_storage_free(v);
	pni_storage_free(workd);
	pni_storage_free(workl);
	pni_storage_free(workev);
	pni_storage_free(rwork);
	pni_storage_free(d);
	pni_storage_free(z);
	pni_storage_free(w);
	pni_storage_free(select);
	return status;
}

static void shift_free(Shift *sh)
{
	pni_storage_free(sh->lambda);
	pni_storage_free(sh->vec);
}

/* ---- cells of the band's region ------------------------------------------------------ */

/* An annular sector [u0, u1) x [p0, p1) in (log |λ|, arg λ), closed where it meets the band's
 * upper edge or the negative real axis; or, for a band from 0, the half disk |λ| < exp(u1). */
typedef struct {
	int disk;
	double u0, u1, p0, p1;
	int nev, depth;
	int skipped;   /* made by a split without an Arnoldi run: the next one runs it */
} Cell;

static double complex point(double u, double p)
{
	return exp(u) * (cos(p) + sin(p) * I);
}

static double complex centre(const Cell *c)
{
	if (c->disk)
		return 0.5 * exp(c->u1) * I;
	return point(0.5 * (c->u0 + c->u1), 0.5 * (c->p0 + c->p1));
}

/* Half the cell's diameter, about. */
static double size(const Cell *c)
{
	double r = exp(c->u1);
	return c->disk ? r : 0.5 * r * hypot(c->u1 - c->u0, c->p1 - c->p0);
}

/* Does λ (in the band's region) belong to the cell? The cells partition the region. */
static int owns(const Cell *c, const Band *b, double complex z)
{
	double m = hypot(creal(z), cimag(z)), p = atan2(cimag(z), creal(z));
	if (c->disk)
		return m < exp(c->u1) || (c->u1 == b->u_hi && m <= b->r_hi);
	if (m == 0.0)
		return 0;
	double u = log(m);
	int u_ok = (u >= c->u0 || c->u0 == b->u_lo) && (u < c->u1 || c->u1 == b->u_hi);
	int p_ok = p >= c->p0 && (p < c->p1 || c->p1 == pi);
	return u_ok && p_ok;
}

/* The four (or, for a half disk, two: an inner half disk and the ring around it) cells of c. */
static int split(const Cell *c, int nev, Cell *out)
{
	int d = c->depth + 1;
	if (c->disk) {
		double inner = c->u1 - log(4.0);
		out[0] = (Cell){1, 0.0, inner, 0.0, pi, nev, d, 0};
		out[1] = (Cell){0, inner, c->u1, 0.0, pi, nev, d, 0};
		return 2;
	}
	double um = 0.5 * (c->u0 + c->u1), pm = 0.5 * (c->p0 + c->p1);
	out[0] = (Cell){0, c->u0, um, c->p0, pm, nev, d, 0};
	out[1] = (Cell){0, um, c->u1, c->p0, pm, nev, d, 0};
	out[2] = (Cell){0, c->u0, um, pm, c->p1, nev, d, 0};
	out[3] = (Cell){0, um, c->u1, pm, c->p1, nev, d, 0};
	return 4;
}

/* ---- the modes -------------------------------------------------------------------------- */

typedef struct {
	pn_mode mode;
	int pair;               /* a complex pair, reported once */
	double complex lambda;
	double complex *r, *l;  /* n each, in the collection's storage */
} BandMode;

typedef struct {
	int n, count, cap;
	BandMode *m;
	double complex *store;  /* 2 n per mode: r then l */
} Collection;

static int collect(Collection *col, double complex lambda, const double complex *r)
{
	if (col->count == col->cap) {
		int cap = col->cap ? 2 * col->cap : 64, failed = 0;
		BandMode *m = pni_storage_alloc((size_t)cap, sizeof *m, &failed);
		double complex *store = pni_storage_alloc(2 * count(col->n, cap), sizeof *store, &failed);
		if (failed) {
			pni_storage_free(m);
			pni_storage_free(store);
			return PN_ENOMEM;
		}
		if (col->count) {
			memcpy(m, col->m, sizeof *m * (size_t)col->count);
			memcpy(store, col->store, sizeof *store * 2 * count(col->n, col->count));
		}
		pni_storage_free(col->m);
		pni_storage_free(col->store);
		col->m = m;
		col->store = store;
		col->cap = cap;
	}
	BandMode *b = &col->m[col->count];
	memset(b, 0, sizeof *b);
	b->lambda = lambda;
	b->pair = cimag(lambda) > 0.0;
	memcpy(col->store + 2 * count(col->n, col->count), r, sizeof *r * (size_t)col->n);
	col->count++;
	return PN_OK;
}

static void collection_free(Collection *col)
{
	pni_storage_free(col->m);
	pni_storage_free(col->store);
}

/* Is every point of the cell inside some shift's certified disk? A grid of GRID x GRID nodes,
 * each inside a disk by at least the grid's own spacing h: every point of the cell is within h
 * of a node, hence inside that node's disk. */
enum { GRID = 16 };

static int covered(const Cell *c, const Shift *shifts, int n_shifts)
{
	double du = c->disk ? 0.0 : c->u1 - c->u0, dp = c->p1 - c->p0, r1 = exp(c->u1);
	double h = c->disk ? r1 * (1.0 / GRID + pi / GRID) : r1 * hypot(du / GRID, dp / GRID);
	for (int a = 0; a <= GRID; a++)
		for (int b = 0; b <= GRID; b++) {
			double p = c->p0 + dp * b / GRID;
			double complex z = c->disk ? r1 * a / GRID * (cos(p) + sin(p) * I) : point(c->u0 + du * a / GRID, p);
			int in = 0;
			for (int s = 0; !in && s < n_shifts; s++)
				in = cabs(z - shifts[s].sigma) + h < shifts[s].radius;
			if (!in)
				return 0;
		}
	return 1;
}

/* The shifts' covering of the region (see the top of the file), then every eigenvalue of the
 * region from the first shift whose disk holds it, into col. */
static int cover(Op *op, const Band *band, Collection *col)
{
	int failed = 0, n_shifts = 0, n_cells = 0, cap_cells = 256, status = PN_OK;
	Shift *shifts = pni_storage_alloc(MAX_SHIFTS, sizeof *shifts, &failed);
	Cell *cells = pni_storage_alloc((size_t)cap_cells, sizeof *cells, &failed);
	int *tried = pni_storage_alloc((size_t)cap_cells, sizeof *tried, &failed);
	if (failed) {
		pni_storage_free(shifts);
		pni_storage_free(cells);
		pni_storage_free(tried);
		return PN_ENOMEM;
	}
	if (band->r_lo > 0.0)
		cells[n_cells++] = (Cell){0, band->u_lo, band->u_hi, 0.0, pi, NEV_START, 0, 0};
	else
		cells[n_cells++] = (Cell){1, 0.0, band->u_hi, 0.0, pi, NEV_START, 0, 0};
	tried[0] = -1;
	while (status == PN_OK && n_cells > 0) {
		Cell c = cells[--n_cells];
		int t = tried[n_cells];
		if (covered(&c, shifts, n_shifts))
			continue;
		if (n_cells + 4 > cap_cells) {
			int cap = 2 * cap_cells;
			Cell *more = pni_storage_alloc((size_t)cap, sizeof *more, &failed);
			int *more_tried = pni_storage_alloc((size_t)cap, sizeof *more_tried, &failed);
			if (failed) {
				pni_storage_free(more);
				pni_storage_free(more_tried);
				status = PN_ENOMEM;
				break;
			}
			memcpy(more, cells, sizeof *cells * (size_t)n_cells);
			memcpy(more_tried, tried, sizeof *tried * (size_t)n_cells);
			pni_storage_free(cells);
			pni_storage_free(tried);
			cells = more;
			tried = more_tried;
			cap_cells = cap;
		}
		if (t < 0) {   /* a shift at its centre first (-1: not yet its empty disk either) */
			if (n_shifts == MAX_SHIFTS || c.depth > MAX_DEPTH) {
				status = PN_ELAPACK;
				break;
			}
			/* the cheap certificate first: far from the eigenvalues it covers the cell alone */
			if (n_shifts + 1 < MAX_SHIFTS && t == -1) {
				status = run_empty(op, centre(&c), 777UL + (unsigned long)n_shifts, &shifts[n_shifts]);
				n_shifts++;
				if (status == PN_OK && covered(&c, shifts, n_shifts))
					continue;
				/* no eigenvalue near the centre, only too big a cell: smaller ones will do */
				if (status == PN_OK && !c.skipped && shifts[n_shifts - 1].radius > 0.25 * size(&c)) {
					int k = split(&c, NEV_START, cells + n_cells);
					for (int j = n_cells; j < n_cells + k; j++) {
						tried[j] = -1;
						cells[j].skipped = 1;
					}
					n_cells += k;
					continue;
				}
			}
			if (status == PN_OK)
				status = run_shift(op, band, centre(&c), c.nev, 12345UL + (unsigned long)n_shifts,
				                   &shifts[n_shifts]);
			tried[n_cells] = n_shifts++;
			cells[n_cells++] = c;
			continue;
		}
		/* its own shift fell short: more eigenvalues than nev in it, or too big a cell */
		const Shift *sh = &shifts[t];
		int inside = 0;
		for (int k = 0; k < sh->found; k++)
			inside += owns(&c, band, sh->lambda[k]);
		if (sh->radius > 0.0 && inside * 2 >= c.nev && c.nev < NEV_MAX) {
			c.nev *= 2;
			tried[n_cells] = -2;
			cells[n_cells++] = c;
			continue;
		}
		int k = split(&c, c.nev > NEV_START ? c.nev / 2 : NEV_START, cells + n_cells);
		for (int j = 0; j < k; j++)
			tried[n_cells + j] = -1;
		n_cells += k;
	}
	/* each eigenvalue from the first shift whose certified disk holds it */
	for (int s = 0; status == PN_OK && s < n_shifts; s++)
		for (int k = 0; status == PN_OK && k < shifts[s].found; k++) {
			double complex z = shifts[s].lambda[k];
			int earlier = 0;
			for (int e = 0; !earlier && e < s; e++)
				earlier = cabs(z - shifts[e].sigma) < shifts[e].radius;
			if (!earlier && cabs(z - shifts[s].sigma) < shifts[s].radius && in_region(band, z))
				status = collect(col, z, shifts[s].vec + count(op->n, k));
		}
	for (int s = 0; s < n_shifts; s++)
		shift_free(&shifts[s]);
	pni_storage_free(shifts);
	pni_storage_free(cells);
	pni_storage_free(tried);
	return status;
}

/* ---- left eigenvectors, conditions, participations -------------------------------------- */

/* x ← M⁻¹ x for the k x k complex M (column-major), by elimination with partial pivoting on
 * a copy; returns 1 when M is singular. */
static int small_solve(int k, const double complex *M, double complex *x, double complex *work)
{
	memcpy(work, M, sizeof *work * (size_t)k * (size_t)k);
	for (int c = 0; c < k; c++) {
		int p = c;
		for (int i = c + 1; i < k; i++)
			p = cabs(work[i + k * c]) > cabs(work[p + k * c]) ? i : p;
		if (work[p + k * c] == 0.0)
			return 1;
		for (int j = 0; j < k; j++) {
			double complex t = work[c + k * j];
			work[c + k * j] = work[p + k * j];
			work[p + k * j] = t;
		}
		double complex t = x[c];
		x[c] = x[p];
		x[p] = t;
		for (int i = c + 1; i < k; i++) {
			double complex f = work[i + k * c] / work[c + k * c];
			for (int j = c; j < k; j++)
				work[i + k * j] -= f * work[c + k * j];
			x[i] -= f * x[c];
		}
	}
	for (int c = k - 1; c >= 0; c--) {
		double complex s = x[c];
		for (int j = c + 1; j < k; j++)
			s -= work[c + k * j] * x[j];
		x[c] = s / work[c + k * c];
	}
	return 0;
}

static double complex dotc(int n, const double complex *a, const double complex *b)
{
	double complex s = 0.0;
	for (int i = 0; i < n; i++)
		s += conj(a[i]) * b[i];
	return s;
}

/* The left eigenvectors of one cluster (members idx[0..k-1] of col, eigenvalues within
 * CLUSTER_TOL of each other): three steps of block inverse iteration with (A_bal − μI)ᴴ from
 * seeded random vectors, orthonormalised, then L ← L (Lᴴ R)⁻ᴴ so that Lᴴ R = I (the left
 * vector of each right one; a defective eigenvalue, Lᴴ R singular, keeps unit vectors).
 * work: 3 k² + k, tmp: n k complex. */
static int left_vectors(Op *op, Collection *col, const int *idx, int k, double complex *work,
                        double complex *tmp)
{
	int n = op->n;
	double complex mu = 0.0;
	for (int a = 0; a < k; a++)
		mu += col->m[idx[a]].lambda / k;
	int status = op_factor(op, mu);
	if (status == 1)
		status = op_factor(op, mu + 1e-12 * (op->norm1 + cabs(mu)) * (1.0 + I));
	if (status != PN_OK)
		return status == 1 ? PN_ELAPACK : status;
	for (int a = 0; a < k; a++)
		start_vector(n, col->m[idx[a]].l, 777UL + (unsigned long)a);
	for (int step = 0; step < 3; step++)
		for (int a = 0; a < k; a++) {
			double complex *l = col->m[idx[a]].l;
			klu_z_tsolve(op->sym, op->num, n, 1, (double *)l, 1, &op->common);
			for (int b = 0; b < a; b++) {   /* Gram-Schmidt against the earlier ones */
				const double complex *q = col->m[idx[b]].l;
				double complex h = dotc(n, q, l);
				for (int i = 0; i < n; i++)
					l[i] -= h * q[i];
			}
			double nl = vnorm(n, l);
			for (int i = 0; nl > 0.0 && i < n; i++)
				l[i] /= nl;
		}
	/* L' = L (Lᴴ R)⁻ᴴ: column b of L' is L y_b with (Lᴴ R)ᴴ y_b = e_b */
	double complex *Mh = work, *x = Mh + k * k, *lu = x + k, *ys = lu + k * k;
	for (int a = 0; a < k; a++)
		for (int b = 0; b < k; b++)
			Mh[b + k * a] = conj(dotc(n, col->m[idx[a]].l, col->m[idx[b]].r));
	for (int b = 0; b < k; b++) {
		for (int a = 0; a < k; a++)
			x[a] = a == b;
		if (small_solve(k, Mh, x, lu))
			return PN_OK;   /* defective: unit left vectors, and lᴴr ≈ 0 says so */
		memcpy(ys + k * b, x, sizeof *x * (size_t)k);
	}
	for (int b = 0; b < k; b++)
		for (int i = 0; i < n; i++) {
			double complex t = 0.0;
			for (int a = 0; a < k; a++)
				t += col->m[idx[a]].l[i] * ys[a + k * b];
			tmp[i + count(n, b)] = t;
		}
	for (int b = 0; b < k; b++)
		memcpy(col->m[idx[b]].l, tmp + count(n, b), sizeof *tmp * (size_t)n);
	return PN_OK;
}

static pn_mode make_mode(double re, double im)
{
	pn_mode m;
	double mod = hypot(re, im);
	m.re = re;
	m.im = im;
	m.freq_hz = mod / two_pi;
	m.damping = re != 0.0 ? -re / mod : 0.0;
	m.dominant[0] = m.dominant[1] = m.dominant[2] = -1;
	m.cond = 1.0;
	m.error = 0.0;
	m.zero = 0;
	return m;
}

#define PARTICIPATION_TIE 1e-9

/* modes.c's ranking: participation, then |r_i| in the model's units, then the index. */
static int ranks_before(const double *part, const double *rmod, int a, int b)
{
	double pa = part[a], pb = part[b];
	if (fabs(pa - pb) > PARTICIPATION_TIE * fmax(pa, pb))
		return pa > pb;
	if (fabs(rmod[a] - rmod[b]) > PARTICIPATION_TIE * fmax(rmod[a], rmod[b]))
		return rmod[a] > rmod[b];
	return a < b;
}

/* The three largest by ranks_before, in one pass. */
static void dominant_states(int n, const double *part, const double *rmod, int dominant[3])
{
	dominant[0] = dominant[1] = dominant[2] = -1;
	for (int i = 0; i < n; i++) {
		int at = 3;
		while (at > 0 && (dominant[at - 1] < 0 || ranks_before(part, rmod, i, dominant[at - 1])))
			at--;
		if (at >= 3)
			continue;
		for (int q = 2; q > at; q--)
			dominant[q] = dominant[q - 1];
		dominant[at] = i;
	}
}

/* Condition, error bound and dominant states of mode m (r, l of A_bal; l scaled, lᴴr = 1
 * unless defective). part, rmod: n doubles each. */
static void describe(const Op *op, BandMode *b, double *part, double *rmod)
{
	int n = op->n;
	double complex lr = dotc(n, b->l, b->r);
	double s = cabs(lr) / (vnorm(n, b->l) * vnorm(n, b->r));
	b->mode = make_mode(creal(b->lambda), cimag(b->lambda));
	b->mode.cond = s > 1e-300 ? 1.0 / s : INFINITY;
	b->mode.error = isfinite(b->mode.cond) ? n * DBL_EPSILON * op->norm1 * b->mode.cond : INFINITY;
	double total = 0.0;
	for (int i = 0; i < n; i++) {
		part[i] = cabs(b->l[i]) * cabs(b->r[i]);
		rmod[i] = op->scale[i] * cabs(b->r[i]);
		total += part[i];
	}
	for (int i = 0; total > 0.0 && i < n; i++)
		part[i] /= total;
	dominant_states(n, part, rmod, b->mode.dominant);
}

static int by_modulus(const void *pa, const void *pb)
{
	const pn_mode *a = &(*(const BandMode *const *)pa)->mode, *b = &(*(const BandMode *const *)pb)->mode;
	double ma = hypot(a->re, a->im), mb = hypot(b->re, b->im);
	return (ma > mb) - (ma < mb);
}

/* modes.c's decide_zeros on the band's modes: at most n_zero (a pair counts 2) of the
 * smallest, each within its error bound of 0, read 0; a pair whose real part is below the
 * backward error n eps |A_bal|₁ reads damping 0. */
static void decide_zeros(BandMode *m, int count, int n_zero, double floor, BandMode **order)
{
	for (int k = 0; k < count; k++)
		order[k] = &m[k];
	qsort(order, (size_t)count, sizeof *order, by_modulus);
	int budget = n_zero < 0 ? INT_MAX : n_zero;
	for (int k = 0; k < count; k++) {
		pn_mode *md = &order[k]->mode;
		int weight = order[k]->pair ? 2 : 1;
		if (weight > budget || hypot(md->re, md->im) > md->error)
			break;
		budget -= weight;
		double cond = md->cond, error = md->error;
		int dom[3] = {md->dominant[0], md->dominant[1], md->dominant[2]};
		*md = make_mode(0.0, 0.0);
		md->cond = cond;
		md->error = error;
		md->zero = 1;
		memcpy(md->dominant, dom, sizeof dom);
	}
	for (int k = 0; k < count; k++) {
		pn_mode *md = &m[k].mode;
		if (!md->zero && m[k].pair && fabs(md->re) <= floor) {
			pn_mode keep = *md;
			*md = make_mode(0.0, keep.im);
			md->cond = keep.cond;
			md->error = keep.error;
			memcpy(md->dominant, keep.dominant, sizeof keep.dominant);
		}
	}
}

static int mode_by_frequency(const void *pa, const void *pb)
{
	const pn_mode *a = pa, *b = pb;
	return (a->freq_hz > b->freq_hz) - (a->freq_hz < b->freq_hz);
}

static int mode_by_damping(const void *pa, const void *pb)
{
	const pn_mode *a = pa, *b = pb;
	if (a->damping != b->damping)
		return a->damping < b->damping ? -1 : 1;
	if (a->re != b->re)
		return a->re < b->re ? -1 : 1;
	return (a->im > b->im) - (a->im < b->im);
}

/* modes.c's order: frequency, then damping among frequencies equal to PN_MODE_FREQ_TIE. */
static void sort_modes(pn_mode *m, int count)
{
	qsort(m, (size_t)count, sizeof *m, mode_by_frequency);
	for (int start = 0; start < count;) {
		int end = start + 1;
		double limit = m[start].freq_hz * (1.0 + PN_MODE_FREQ_TIE);
		while (end < count && m[end].freq_hz <= limit)
			end++;
		qsort(m + start, (size_t)(end - start), sizeof *m, mode_by_damping);
		start = end;
	}
}

/* Every collected mode described; written to modes, in band order. */
static int finish(Op *op, Collection *col, int n_zero, pn_mode *modes, int *n_out)
{
	int n = op->n, m = col->count, failed = 0;
	for (int k = 0; k < m; k++) {
		col->m[k].r = col->store + 2 * count(n, k);
		col->m[k].l = col->m[k].r + n;
	}
	int *cluster = pni_storage_alloc((size_t)m + 1, sizeof *cluster, &failed);
	int *idx = pni_storage_alloc((size_t)m + 1, sizeof *idx, &failed);
	double *part = pni_storage_alloc(2 * (size_t)n, sizeof *part, &failed);
	BandMode **order = pni_storage_alloc((size_t)m + 1, sizeof *order, &failed);
	int status = failed ? PN_ENOMEM : PN_OK;
	for (int i = 0; status == PN_OK && i < m; i++) {
		cluster[i] = i;
		for (int j = 0; j < i; j++) {
			double complex a = col->m[i].lambda, b = col->m[j].lambda;
			if (cabs(a - b) <= CLUSTER_TOL * fmax(cabs(a), cabs(b)) && cluster[j] < cluster[i])
				cluster[i] = cluster[j];
		}
	}
	for (int c = 0; status == PN_OK && c < m; c++) {
		int k = 0;
		for (int i = 0; i < m; i++)
			if (cluster[i] == c)
				idx[k++] = i;
		if (k == 0)
			continue;
		double complex *work = pni_storage_alloc(3 * (size_t)k * (size_t)k + (size_t)k, sizeof *work, &failed);
		double complex *tmp = pni_storage_alloc(count(n, k), sizeof *tmp, &failed);
		status = failed ? PN_ENOMEM : left_vectors(op, col, idx, k, work, tmp);
		pni_storage_free(work);
		pni_storage_free(tmp);
	}
	for (int k = 0; status == PN_OK && k < m; k++)
		describe(op, &col->m[k], part, part + n);
	if (status == PN_OK) {
		decide_zeros(col->m, m, n_zero, n * DBL_EPSILON * op->norm1, order);
		for (int k = 0; k < m; k++)
			modes[k] = col->m[k].mode;
		sort_modes(modes, m);
		*n_out = m;
	}
	pni_storage_free(cluster);
	pni_storage_free(idx);
	pni_storage_free(part);
	pni_storage_free(order);
	return status;
}

static int arnoldi_band(const pn_ss *sys, int n_zero, double f_lo, double f_hi, pn_mode *modes, int *n_out)
{
	Op op;
	int status = op_make(&op, sys);
	Band band = {two_pi * f_lo, two_pi * f_hi, f_lo > 0.0 ? log(two_pi * f_lo) : -INFINITY, log(two_pi * f_hi)};
	Collection col = {sys->nx, 0, 0, NULL, NULL};
	if (status == PN_OK)
		status = cover(&op, &band, &col);
	if (status == PN_OK)
		status = col.count <= sys->nx ? finish(&op, &col, n_zero, modes, n_out) : PN_ELAPACK;
	collection_free(&col);
	op_free(&op);
	return status;
}

static int dense_band(const pn_ss *sys, int n_zero, double f_lo, double f_hi, pn_mode *modes, int *n_out)
{
	int all, status = pn_modes_structural(sys, n_zero, modes, NULL, NULL, NULL, &all);
	int kept = 0;
	for (int k = 0; status == PN_OK && k < all; k++)
		if (modes[k].freq_hz >= f_lo && modes[k].freq_hz <= f_hi)
			modes[kept++] = modes[k];
	*n_out = status == PN_OK ? kept : 0;
	return status;
}

int pn_modes_band(const pn_ss *sys, int n_zero, double f_lo, double f_hi, int method,
                  pn_mode *modes, int *n_out)
{
	if (n_out)
		*n_out = 0;
	if (sys == NULL || n_out == NULL || sys->nx < 0 || (sys->nx > 0 && (sys->A == NULL || modes == NULL))
	    || !(f_lo >= 0.0) || !(f_hi > f_lo) || !isfinite(f_hi)
	    || (method != PN_MODES_AUTO && method != PN_MODES_DENSE && method != PN_MODES_ARNOLDI))
		return PN_EARG;
	int n = sys->nx;
	if (n == 0)
		return PN_OK;
	for (size_t i = 0; i < count(n, n); i++)
		if (!isfinite(sys->A[i]))
			return PN_EARG;
	int arnoldi = method == PN_MODES_ARNOLDI || (method == PN_MODES_AUTO && n >= PN_MODES_ARNOLDI_MIN);
	if (!arnoldi || n < 8)   /* ARPACK needs ncv > nev + 1 <= n: tiny models take dgeev */
		return dense_band(sys, n_zero, f_lo, f_hi, modes, n_out);
	return arnoldi_band(sys, n_zero, f_lo, f_hi, modes, n_out);
}
