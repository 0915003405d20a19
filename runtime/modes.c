/* modes.c — pn_modes: the eigenvalues of A as modes (frequency, damping, dominant states),
 * by dgeev with right eigenvectors. MODEL.md §0 fixes f_n = |λ|/2π and ζ = −Re λ/|λ|. */
#include "portnet.h"

#include <lapacke.h>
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

/* The states where |v_i| is largest, descending; ties go to the lower index so that the
 * answer does not depend on the sort. vi may be NULL (real eigenvector). */
static void dominant_states(int n, const double *vr, const double *vi, int dominant[3])
{
	for (int r = 0; r < 3; r++) {
		int best = -1;
		double best_mod = -1.0;
		for (int i = 0; i < n; i++) {
			int taken = 0;
			for (int q = 0; q < r; q++)
				taken |= dominant[q] == i;
			double mod = vi ? hypot(vr[i], vi[i]) : fabs(vr[i]);
			if (!taken && mod > best_mod) {
				best = i;
				best_mod = mod;
			}
		}
		dominant[r] = best;
	}
}

/* M_PI is XSI, not C11. */
static const double two_pi = 6.283185307179586476925286766559;

static pn_mode make_mode(int n, double re, double im, const double *vr, const double *vi)
{
	pn_mode m;
	double mod = hypot(re, im);
	m.re = re;
	m.im = im;
	m.freq_hz = mod / two_pi;
	m.damping = re != 0.0 ? -re / mod : 0.0;   /* +0, not −0, for a pure imaginary λ */
	dominant_states(n, vr, vi, m.dominant);
	return m;
}

static int by_frequency(const void *pa, const void *pb)
{
	const pn_mode *a = pa, *b = pb;
	return (a->freq_hz > b->freq_hz) - (a->freq_hz < b->freq_hz);
}

/* Damping, then the eigenvalue itself, so that equal modes sort reproducibly. */
static int by_damping(const void *pa, const void *pb)
{
	const pn_mode *a = pa, *b = pb;
	if (a->damping != b->damping)
		return a->damping < b->damping ? -1 : 1;
	if (a->re != b->re)
		return a->re < b->re ? -1 : 1;
	return (a->im > b->im) - (a->im < b->im);
}

/* Sorts by frequency, then by damping among frequencies equal to PN_MODE_FREQ_TIE: |λ| of
 * ±2j may come out as 2(1 + eps) while that of −2 is exact, and a tie must not depend on
 * that rounding. Groups are formed after an exact sort, so the order is well defined. */
static void sort_modes(pn_mode *modes, int count)
{
	qsort(modes, (size_t)count, sizeof *modes, by_frequency);
	for (int start = 0; start < count;) {
		int end = start + 1;
		double limit = modes[start].freq_hz * (1.0 + PN_MODE_FREQ_TIE);
		while (end < count && modes[end].freq_hz <= limit)
			end++;
		qsort(modes + start, (size_t)(end - start), sizeof *modes, by_damping);
		start = end;
	}
}

/* dgeev stores a complex pair as consecutive eigenvalues, positive imaginary part first,
 * with eigenvector VR(:,j) ± i VR(:,j+1): the pair becomes one mode. */
static int collect_modes(int n, const double *wr, const double *wi, const double *vr,
                         pn_mode *modes)
{
	int count = 0;
	for (int j = 0; j < n; j++) {
		const double *v = vr + (size_t)n * j;
		if (wi[j] > 0.0 && j + 1 < n) {
			modes[count++] = make_mode(n, wr[j], wi[j], v, v + n);
			j++;
		} else {
			modes[count++] = make_mode(n, wr[j], wi[j], v, NULL);
		}
	}
	return count;
}

/* dgeev on NaN or Inf entries loops or returns garbage; refuse them as bad arguments. */
static int all_finite(const double *a, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

int pn_modes(const pn_ss *sys, pn_mode *modes, int *count)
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
	double *a = malloc(sizeof(double) * nn), *vr = malloc(sizeof(double) * nn);
	double *w = malloc(sizeof(double) * 2 * (size_t)n);
	int status = a && vr && w ? PN_OK : PN_ENOMEM;
	if (status == PN_OK) {
		memcpy(a, sys->A, sizeof(double) * nn);   /* dgeev destroys its input */
		status = from_lapack(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', n, a, n, w, w + n,
		                                   NULL, 1, vr, n));
	}
	if (status == PN_OK) {
		*count = collect_modes(n, w, w + n, vr, modes);
		sort_modes(modes, *count);
	}
	free(a);
	free(vr);
	free(w);
	return status;
}
