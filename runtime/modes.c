/* modes.c — pn_modes and pn_modes_vectors: the eigenvalues of A as modes (frequency,
 * damping, dominant states), by dgeevx (balanced) with left and right eigenvectors and each
 * eigenvalue's condition number.
 * docs/MODEL.md §0 fixes f_n = |λ|/2π and ζ = −Re λ/|λ|.
 *
 * Dominant states are ranked by modal participation factors (Pérez-Arriaga, Verghese and
 * Schweppe 1982): with r the right and l the left eigenvector of λ (lᴴA = λlᴴ),
 * p_i = conj(l_i) r_i / (lᴴr). Under a change of state units x = S z, r becomes S⁻¹r and l
 * becomes S l, so |p_i| does not change: a gyroscopic state measured in large units (the
 * wheel's x1 = Jz Ω θ̇y, docs/MODEL.md §4) no longer looks dominant merely because its numbers
 * are big, as it did when states were ranked by the modulus of r alone. */
#include "portnet.h"
#include "storage.h"

#include <lapacke.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int from_lapack(lapack_int info)
{
	if (info == LAPACK_WORK_MEMORY_ERROR || info == LAPACK_TRANSPOSE_MEMORY_ERROR)
		return PN_ENOMEM;
	if (info < 0)
		return PN_EARG;   /* sizes are validated: LAPACKE's NaN check refused A */
	return info > 0 ? PN_ELAPACK : PN_OK;
}

/* M_PI is XSI, not C11. */
static const double two_pi = 6.283185307179586476925286766559;

/* One eigenvalue as dgeev returned it: column j of VL and VR, and, for a complex pair,
 * column j + 1 holding the imaginary parts. */
typedef struct {
	pn_mode mode;
	int col;
	int complex_pair;
} Entry;

/* Entry i of the eigenvector in column col (imaginary part 0 for a real eigenvalue). */
static void entry_of(const double *v, int n, const Entry *e, int i, double *re, double *im)
{
	*re = v[(size_t)n * (size_t)e->col + (size_t)i];
	*im = e->complex_pair ? v[(size_t)n * (size_t)(e->col + 1) + (size_t)i] : 0.0;
}

/* |conj(l_i) r_i| for every state, normalised to sum 1. A defective eigenvalue (a Jordan
 * block, such as a free double integrator) can have left and right eigenvectors with
 * disjoint supports: every product is then 0 and the fractions are left at 0. */
static void participation_of(int n, const double *vl, const double *vr, const Entry *e,
                             double *part)
{
	double total = 0.0;
	for (int i = 0; i < n; i++) {
		double lr, li, rr, ri;
		entry_of(vl, n, e, i, &lr, &li);
		entry_of(vr, n, e, i, &rr, &ri);
		part[i] = hypot(lr, li) * hypot(rr, ri);
		total += part[i];
	}
	for (int i = 0; total > 0.0 && i < n; i++)
		part[i] /= total;
}

/* Relative difference below which two participation factors count as equal. */
#define PARTICIPATION_TIE 1e-9

/* Does state a rank before state b? By participation; equal participations (the position
 * and velocity of an oscillator share its mode equally, and every product of a defective
 * mode is 0) by the modulus of the right eigenvector; then the lower index, so that the
 * answer does not depend on rounding in the last bits. */
static int ranks_before(const double *part, const double *rmod, int a, int b)
{
	double pa = part[a], pb = part[b];
	if (fabs(pa - pb) > PARTICIPATION_TIE * fmax(pa, pb))
		return pa > pb;
	if (fabs(rmod[a] - rmod[b]) > PARTICIPATION_TIE * fmax(rmod[a], rmod[b]))
		return rmod[a] > rmod[b];
	return a < b;
}

static void dominant_states(int n, const double *part, const double *rmod, int dominant[3])
{
	for (int r = 0; r < 3; r++) {
		int best = -1;
		for (int i = 0; i < n; i++) {
			int taken = 0;
			for (int q = 0; q < r; q++)
				taken |= dominant[q] == i;
			if (!taken && (best < 0 || ranks_before(part, rmod, i, best)))
				best = i;
		}
		dominant[r] = best;
	}
}

static pn_mode make_mode(double re, double im)
{
	pn_mode m;
	double mod = hypot(re, im);
	m.re = re;
	m.im = im;
	m.freq_hz = mod / two_pi;
	m.damping = re != 0.0 ? -re / mod : 0.0;   /* +0, not −0, for a pure imaginary λ */
	m.dominant[0] = m.dominant[1] = m.dominant[2] = -1;
	m.cond = 1.0;
	m.error = 0.0;
	m.zero = 0;
	return m;
}

static int by_frequency(const void *pa, const void *pb)
{
	const pn_mode *a = &((const Entry *)pa)->mode, *b = &((const Entry *)pb)->mode;
	return (a->freq_hz > b->freq_hz) - (a->freq_hz < b->freq_hz);
}

/* Damping, then the eigenvalue itself, so that equal modes sort reproducibly. */
static int by_damping(const void *pa, const void *pb)
{
	const pn_mode *a = &((const Entry *)pa)->mode, *b = &((const Entry *)pb)->mode;
	if (a->damping != b->damping)
		return a->damping < b->damping ? -1 : 1;
	if (a->re != b->re)
		return a->re < b->re ? -1 : 1;
	return (a->im > b->im) - (a->im < b->im);
}

/* Sorts by frequency, then by damping among frequencies equal to PN_MODE_FREQ_TIE: |λ| of
 * ±2j may come out as 2(1 + eps) while that of −2 is exact, and a tie must not depend on
 * that rounding. Groups are formed after an exact sort, so the order is well defined. */
static void sort_entries(Entry *e, int count)
{
	qsort(e, (size_t)count, sizeof *e, by_frequency);
	for (int start = 0; start < count;) {
		int end = start + 1;
		double limit = e[start].mode.freq_hz * (1.0 + PN_MODE_FREQ_TIE);
		while (end < count && e[end].mode.freq_hz <= limit)
			end++;
		qsort(e + start, (size_t)(end - start), sizeof *e, by_damping);
		start = end;
	}
}

/* Every eigenvalue with its own error bound, before any is read as zero. dgeevx balances A
 * (permutation and scaling, dgebal) and returns the 1-norm of the balanced matrix and, for
 * each eigenvalue, the reciprocal of its condition number s_j = |lᴴr| / (|l| |r|). The
 * computed λ_j is then within about eps |A_bal|_1 / s_j of an exact eigenvalue (LAPACK
 * Users' Guide §4.8, EERRBD); the factor n covers the growth of dgeev's backward error. A
 * defective eigenvalue (s_j = 0, a Jordan block) has an unbounded first-order error. */
static double error_bound(int n, double abnrm, double rconde)
{
	return rconde > 0.0 ? n * DBL_EPSILON * abnrm / rconde : INFINITY;
}

/* dgeev stores a complex pair as consecutive eigenvalues, positive imaginary part first,
 * with eigenvector VR(:,j) ± i VR(:,j+1): the pair becomes one mode, as computed. */
static int collect_entries(int n, const double *wr, const double *wi, const double *rconde,
                           double abnrm, Entry *e)
{
	int count = 0;
	for (int j = 0; j < n; j++) {
		int pair = wi[j] > 0.0 && j + 1 < n;
		Entry *x = &e[count++];
		*x = (Entry){make_mode(wr[j], wi[j]), j, pair};
		x->mode.cond = rconde[j] > 0.0 ? 1.0 / rconde[j] : INFINITY;
		x->mode.error = error_bound(n, abnrm, rconde[j]);
		j += pair;
	}
	return count;
}

static int by_modulus(const void *pa, const void *pb)
{
	const pn_mode *a = &(*(const Entry *const *)pa)->mode, *b = &(*(const Entry *const *)pb)->mode;
	double ma = hypot(a->re, a->im), mb = hypot(b->re, b->im);
	return (ma > mb) - (ma < mb);
}

/* The structural zeros: at most n_zero eigenvalues (a pair counts 2), the smallest in
 * modulus, each only if it is zero to within its own error bound; they read re = im = 0.
 * The first one that is not small stops the count: a gyroscopic pair that a spinning wheel
 * makes of two would-be zeros stays the pair it is. n_zero < 0: no count is known, and
 * every eigenvalue within its bound of 0 reads 0.
 * Every other eigenvalue keeps its value, real part included, with one exception: a complex
 * pair whose real part is below the backward error itself, floor = n eps |A_bal|_1 (the
 * error bound of a perfectly conditioned eigenvalue, below its own bound whatever its
 * condition), reads damping 0: that real part is rounding whatever the conditioning (the
 * undamped gyroscopic pair of a free spacecraft computes as 1e-16 ± 4.9e-4 j). A real part
 * above the floor but within the eigenvalue's own bound is reported as computed, not zeroed:
 * dgeevx resolves such dampings far better than the first-order bound promises (a spring
 * 100 m from its body: 4.99976e-6 computed, 4.99975e-6 exact, bound 6e-5), and the bound
 * travels with the mode for the caller to print. */
static void decide_zeros(Entry *e, int count, int n_zero, double floor, Entry **order)
{
	for (int k = 0; k < count; k++)
		order[k] = &e[k];
	qsort(order, (size_t)count, sizeof *order, by_modulus);
	int budget = n_zero < 0 ? INT_MAX : n_zero;
	for (int k = 0; k < count; k++) {
		pn_mode *m = &order[k]->mode;
		int weight = order[k]->complex_pair ? 2 : 1;
		if (weight > budget || hypot(m->re, m->im) > m->error)
			break;
		budget -= weight;
		double cond = m->cond, error = m->error;
		*m = make_mode(0.0, 0.0);
		m->cond = cond;
		m->error = error;
		m->zero = 1;
	}
	for (int k = 0; k < count; k++) {
		pn_mode *m = &e[k].mode;
		if (!m->zero && e[k].complex_pair && fabs(m->re) <= floor) {
			double cond = m->cond, error = m->error;
			*m = make_mode(0.0, m->im);
			m->cond = cond;
			m->error = error;
		}
	}
}

/* The right eigenvector of e as interleaved complex numbers, scaled to unit 2-norm and
 * rotated so that its largest entry (the first of equal ones) is real and positive: the
 * same mode then gives the same vector whatever phase dgeev happened to return. */
static void normalised_vector(int n, const double *vr, const Entry *e, double *out)
{
	double norm = 0.0, big = -1.0, cr = 1.0, ci = 0.0;
	for (int i = 0; i < n; i++) {
		double re, im;
		entry_of(vr, n, e, i, &re, &im);
		double mod = hypot(re, im);
		norm = hypot(norm, mod);
		if (mod > big * (1.0 + PARTICIPATION_TIE)) {
			big = mod;
			cr = re;
			ci = im;
		}
	}
	double scale = big > 0.0 ? 1.0 / (norm * big) : 0.0;   /* times conj(v_big)/|v_big| */
	for (int i = 0; i < n; i++) {
		double re, im;
		entry_of(vr, n, e, i, &re, &im);
		out[2 * i] = (re * cr + im * ci) * scale;
		out[2 * i + 1] = (im * cr - re * ci) * scale;
	}
}

/* The left eigenvector of e, scaled so that lᴴr = 1 with r as normalised_vector wrote it
 * (r_unit, interleaved): l ← l / conj(lᴴr). A defective eigenvalue has lᴴr = 0 (to
 * rounding): l is then left at unit norm, and lᴴr says so. */
static void biorthonormal_left(int n, const double *vl, const Entry *e, const double *r_unit,
                               double *out)
{
	double norm = 0.0, dr = 0.0, di = 0.0;
	for (int i = 0; i < n; i++) {
		double lr, li;
		entry_of(vl, n, e, i, &lr, &li);
		out[2 * i] = lr;
		out[2 * i + 1] = li;
		norm = hypot(norm, hypot(lr, li));
		dr += lr * r_unit[2 * i] + li * r_unit[2 * i + 1];   /* lᴴr = Σ conj(l_i) r_i */
		di += lr * r_unit[2 * i + 1] - li * r_unit[2 * i];
	}
	double d2 = dr * dr + di * di;
	if (d2 > 1e-24 * norm * norm) {   /* l / conj(d) = l d / |d|² */
		for (int i = 0; i < n; i++) {
			double lr = out[2 * i], li = out[2 * i + 1];
			out[2 * i] = (lr * dr - li * di) / d2;
			out[2 * i + 1] = (lr * di + li * dr) / d2;
		}
	} else if (norm > 0.0) {
		for (int i = 0; i < 2 * n; i++)
			out[i] /= norm;
	}
}

typedef struct {
	double *right, *left, *participation;   /* caller's, may be NULL */
	double *part, *rmod, *r_unit;           /* work: n, n, 2n */
} Outputs;

static void fill_outputs(int n, const double *vl, const double *vr, const Entry *e, int count,
                         pn_mode *modes, const Outputs *o)
{
	for (int k = 0; k < count; k++) {
		participation_of(n, vl, vr, &e[k], o->part);
		for (int i = 0; i < n; i++) {
			double re, im;
			entry_of(vr, n, &e[k], i, &re, &im);
			o->rmod[i] = hypot(re, im);
		}
		modes[k] = e[k].mode;
		dominant_states(n, o->part, o->rmod, modes[k].dominant);
		size_t at = 2 * (size_t)n * (size_t)k;
		normalised_vector(n, vr, &e[k], o->r_unit);
		if (o->right)
			memcpy(o->right + at, o->r_unit, sizeof(double) * 2 * (size_t)n);
		if (o->left)
			biorthonormal_left(n, vl, &e[k], o->r_unit, o->left + at);
		if (o->participation)
			memcpy(o->participation + (size_t)n * (size_t)k, o->part, sizeof(double) * (size_t)n);
	}
}

/* dgeev on NaN or Inf entries loops or returns garbage; refuse them as bad arguments. */
static int all_finite(const double *a, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

int pn_modes_structural(const pn_ss *sys, int n_zero, pn_mode *modes, double *right,
                        double *left, double *participation, int *count)
{
	if (count)
		*count = 0;
	if (sys == NULL || count == NULL || sys->nx < 0
	    || (sys->nx > 0 && (sys->A == NULL || modes == NULL)))
		return PN_EARG;
	int n = sys->nx;
	if (n == 0)
		return PN_OK;
	size_t nn = (size_t)n * (size_t)n;
	if (!all_finite(sys->A, nn))
		return PN_EARG;
	int failed = 0;
	double *a = pni_storage_alloc(nn, sizeof(double), &failed);
	double *vl = pni_storage_alloc(nn, sizeof(double), &failed);
	double *vr = pni_storage_alloc(nn, sizeof(double), &failed);
	double *w = pni_storage_alloc(8 * (size_t)n, sizeof(double), &failed);
	Entry *e = pni_storage_alloc((size_t)n, sizeof *e, &failed);
	Entry **order = pni_storage_alloc((size_t)n, sizeof *order, &failed);
	int status = failed ? PN_ENOMEM : PN_OK;
	double abnrm = 0.0;
	if (status == PN_OK) {
		lapack_int ilo, ihi;
		memcpy(a, sys->A, sizeof(double) * nn);   /* dgeevx destroys its input */
		/* w: wr, wi, then the balancing scale, rconde, rcondv; 2n..5n are reused below */
		status = from_lapack(LAPACKE_dgeevx(LAPACK_COL_MAJOR, 'B', 'V', 'V', 'E', n, a, n,
		                                    w, w + n, vl, n, vr, n, &ilo, &ihi, w + 5 * n,
		                                    &abnrm, w + 6 * n, w + 7 * n));
	}
	if (status == PN_OK) {
		int m = collect_entries(n, w, w + n, w + 6 * n, abnrm, e);
		decide_zeros(e, m, n_zero, error_bound(n, abnrm, 1.0), order);
		sort_entries(e, m);
		Outputs o = {right, left, participation, w + 2 * n, w + 3 * n, w + 4 * n};
		fill_outputs(n, vl, vr, e, m, modes, &o);
		*count = m;
	}
	pni_storage_free(a);
	pni_storage_free(vl);
	pni_storage_free(vr);
	pni_storage_free(w);
	pni_storage_free(e);
	pni_storage_free(order);
	return status;
}

int pn_modes_vectors(const pn_ss *sys, pn_mode *modes, double *right, double *left,
                     double *participation, int *count)
{
	return pn_modes_structural(sys, -1, modes, right, left, participation, count);
}

int pn_modes(const pn_ss *sys, pn_mode *modes, int *count)
{
	return pn_modes_vectors(sys, modes, NULL, NULL, NULL, count);
}
