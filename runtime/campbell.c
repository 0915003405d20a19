/* campbell.c — Campbell diagrams: the modes of a model at successive parameter values,
 * each labelled with the line (track) it belongs to, and its whirl sense.
 *
 * Tracking. Frequency order does not follow a physical mode: where two lines cross, the
 * mode that was second becomes first. Each track keeps a reference shape; the modes of the
 * new step are assigned to tracks so that the sum of their correlations with the references
 * is largest (Hungarian algorithm, exact), a tiny frequency-distance term breaking exact ties.
 *
 * The correlation is the modal assurance criterion of a non-self-adjoint system, built on
 * left and right eigenvectors (A r = λ r, lᴴA = λ lᴴ):
 *     MAC_lr(a, b) = |l_aᴴ r_b| |l_bᴴ r_a| / (|l_aᴴ r_a| |l_bᴴ r_b|)
 * It is 1 for the same mode and 0 for two modes of one system (bi-orthogonality), and unlike
 * the plain MAC |r_aᴴ r_b|² / (|r_a|² |r_b|²) it does not depend on the units of the states
 * (x = S z changes r into S⁻¹r and l into Sᴴl). That matters here: a flywheel's states are
 * Jz Ω θ̇ (docs/MODEL.md §4), so they grow with the wheel speed being swept and would swamp a
 * plain MAC between two speeds. Where a left eigenvector is unusable (a defective eigenvalue,
 * lᴴr = 0) the plain MAC is used.
 *
 * Two refinements make tracking hold through an exact crossing and from a degenerate start:
 *  - a mode whose eigenvalue is (numerically) repeated at this step has eigenvectors that are
 *    any basis of a shared eigenspace; it does not replace its track's reference, so the next
 *    step is matched against the last well-defined shape;
 *  - tracks that have only ever seen such a repeated eigenvalue (the first step at zero spin,
 *    where whirl pairs are double) form a group, matched through the spectral projector of
 *    the group's whole eigenspace, P = R (LᴴR)⁻¹ Lᴴ: the correlation is |l_bᴴ P r_b|.
 * An assignment with a correlation below PN_CAMPBELL_MIN_MAC is refused: the mode starts a
 * new track.
 *
 * Whirl. See pn_whirl_ratio in portnet.h for the definition; a mode's sense is told when the
 * whirl coordinates take a share of at least PN_WHIRL_MIN_SHARE of its participation and the
 * orbit is clearly round (|w| >= PN_WHIRL_MIN_RATIO), otherwise it is PN_WHIRL_UNKNOWN. */
#include "portnet.h"
#include "storage.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct pn_campbell {
	int nx;
	int n_tracks;          /* tracks alive at the last step */
	int next_id;
	int *id, *group;       /* per live track: its id, its degenerate group (-1: none) */
	double *ref, *refl;    /* per live track: reference right and left eigenvectors (2 nx) */
	double *last_freq;     /* per live track: frequency at the last step, Hz */
	/* work for one step */
	pn_mode *modes;
	double *vec, *lvec, *part; /* right, left eigenvectors (2 nx each), participation (nx) */
	int *cluster;          /* per mode: the lowest index of its repeated-eigenvalue cluster */
	double *score, *cost, *small;
	double *gscore;        /* per degenerate group and mode: its projector's correlation */
	int *pivot;            /* the interchanges of the group's factored LᴴR */
	double *hu, *hv, *minv;
	int *hp, *way, *members;
	unsigned char *used;
	int *match;            /* per mode: live track index, -1 */
	int *new_id, *new_group;
	double *new_ref, *new_refl, *new_freq;
};

void pn_campbell_destroy(pn_campbell *cb)
{
	if (!cb)
		return;
	void *all[] = {cb->id, cb->group, cb->ref, cb->refl, cb->last_freq, cb->modes, cb->vec,
	               cb->lvec, cb->part, cb->cluster, cb->score, cb->cost, cb->small, cb->gscore, cb->pivot, cb->hu,
	               cb->hv, cb->minv, cb->hp, cb->way, cb->members, cb->used, cb->match,
	               cb->new_id, cb->new_group, cb->new_ref, cb->new_refl, cb->new_freq};
	for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
		pni_storage_free(all[i]);
	pni_storage_free(cb);
}

/* At least one element even at nx = 0: the step's pointer arithmetic needs real storage. */
static void *take(size_t n, size_t size, int *failed)
{
	return pni_storage_alloc(n ? n : 1, size, failed);
}

int pn_campbell_create(pn_campbell **out, int nx)
{
	if (out == NULL)
		return PN_EARG;
	*out = NULL;
	if (nx < 0)
		return PN_EARG;
	int f = 0, n1 = nx + 1;
	pn_campbell *cb = pni_storage_alloc(1, sizeof *cb, &f);
	if (!cb)
		return PN_ENOMEM;
	size_t vn = 2 * (size_t)nx;
	cb->nx = nx;
	cb->id = take((size_t)nx, sizeof(int), &f);
	cb->group = take((size_t)nx, sizeof(int), &f);
	cb->ref = take(vn * (size_t)nx, sizeof(double), &f);
	cb->refl = take(vn * (size_t)nx, sizeof(double), &f);
	cb->last_freq = take((size_t)nx, sizeof(double), &f);
	cb->modes = take((size_t)nx, sizeof(pn_mode), &f);
	cb->vec = take(vn * (size_t)nx, sizeof(double), &f);
	cb->lvec = take(vn * (size_t)nx, sizeof(double), &f);
	cb->part = take(count(nx, nx), sizeof(double), &f);
	cb->cluster = take((size_t)nx, sizeof(int), &f);
	cb->score = take(count(nx, nx), sizeof(double), &f);
	cb->cost = take(count(n1, n1), sizeof(double), &f);
	cb->small = take(2 * count(nx, nx + 1), sizeof(double), &f);
	cb->gscore = take(count(nx, nx), sizeof(double), &f);
	cb->pivot = take((size_t)n1, sizeof(int), &f);
	cb->hu = take((size_t)n1, sizeof(double), &f);
	cb->hv = take((size_t)n1, sizeof(double), &f);
	cb->minv = take((size_t)n1, sizeof(double), &f);
	cb->hp = take((size_t)n1, sizeof(int), &f);
	cb->way = take((size_t)n1, sizeof(int), &f);
	cb->members = take((size_t)n1, sizeof(int), &f);
	cb->used = take((size_t)n1, 1, &f);
	cb->match = take((size_t)nx, sizeof(int), &f);
	cb->new_id = take((size_t)nx, sizeof(int), &f);
	cb->new_group = take((size_t)nx, sizeof(int), &f);
	cb->new_ref = take(vn * (size_t)nx, sizeof(double), &f);
	cb->new_refl = take(vn * (size_t)nx, sizeof(double), &f);
	cb->new_freq = take((size_t)nx, sizeof(double), &f);
	if (f) {
		pn_campbell_destroy(cb);
		return PN_ENOMEM;
	}
	*out = cb;
	return PN_OK;
}

/* ---- complex vectors (interleaved) --------------------------------------------------- */

/* aᴴ b */
static void dot(int n, const double *a, const double *b, double *re, double *im)
{
	double sr = 0.0, si = 0.0;
	for (int i = 0; i < n; i++) {
		sr += a[2 * i] * b[2 * i] + a[2 * i + 1] * b[2 * i + 1];
		si += a[2 * i] * b[2 * i + 1] - a[2 * i + 1] * b[2 * i];
	}
	*re = sr;
	*im = si;
}

static double norm2(int n, const double *a)
{
	double re, im;
	dot(n, a, a, &re, &im);
	return re;
}

double pn_mac(int n, const double *a, const double *b)
{
	double re, im, na = norm2(n, a), nb = norm2(n, b);
	if (n <= 0 || a == NULL || b == NULL || na == 0.0 || nb == 0.0)
		return 0.0;
	dot(n, a, b, &re, &im);
	double mac = (re * re + im * im) / (na * nb);
	return mac < 1.0 ? mac : 1.0;   /* Cauchy-Schwarz, up to rounding */
}

double pn_whirl_ratio(int nx, const double *v, int n_axes, const pn_whirl_axes *axes)
{
	double num = 0.0, den = 0.0;
	for (int k = 0; v && axes && k < n_axes; k++) {
		int x = axes[k].x, y = axes[k].y, s = axes[k].sense;
		if (s == 0 || x < 0 || y < 0 || x >= nx || y >= nx)
			continue;
		double xr = v[2 * x], xi = v[2 * x + 1], yr = v[2 * y], yi = v[2 * y + 1];
		num += (s > 0 ? -2.0 : 2.0) * (xr * yi - xi * yr);   /* ∓2 Im(conj(X) Y) */
		den += xr * xr + xi * xi + yr * yr + yi * yi;
	}
	if (!(den > 0.0))
		return 0.0;
	double w = num / den;
	return w > 1.0 ? 1.0 : w < -1.0 ? -1.0 : w;
}

/* ---- one step ---------------------------------------------------------------------- */

/* cluster[i]: the lowest index of the modes whose eigenvalues are within
 * PN_CAMPBELL_DEGENERATE (relative) of mode i's, transitively. */
static void find_clusters(pn_campbell *cb, int m)
{
	for (int i = 0; i < m; i++)
		cb->cluster[i] = i;
	for (int i = 0; i < m; i++)
		for (int j = i + 1; j < m; j++) {
			const pn_mode *a = &cb->modes[i], *b = &cb->modes[j];
			double size = fmax(hypot(a->re, a->im), hypot(b->re, b->im));
			if (hypot(a->re - b->re, a->im - b->im) > PN_CAMPBELL_DEGENERATE * size
			    || cb->cluster[j] == cb->cluster[i])
				continue;
			int from = cb->cluster[j], to = cb->cluster[i];
			if (from < to) {
				int t = from;
				from = to;
				to = t;
			}
			for (int k = 0; k < m; k++)
				if (cb->cluster[k] == from)
					cb->cluster[k] = to;
		}
}

static int is_repeated(const pn_campbell *cb, int m, int i)
{
	for (int j = 0; j < m; j++)
		if (j != i && cb->cluster[j] == cb->cluster[i])
			return 1;
	return 0;
}

/* A left eigenvector is usable when it was scaled to lᴴr = 1 (pn_modes_vectors). */
static int left_ok(int n, const double *l, const double *r)
{
	double re, im;
	dot(n, l, r, &re, &im);
	return fabs(re - 1.0) < 1e-6 && fabs(im) < 1e-6;
}

static double mac_lr(int n, const double *la, const double *ra, const double *lb, const double *rb)
{
	double r1, i1, r2, i2;
	dot(n, la, rb, &r1, &i1);
	dot(n, lb, ra, &r2, &i2);
	return hypot(r1, i1) * hypot(r2, i2);   /* both pairs are scaled to lᴴr = 1 */
}

/* LU factorisation of the g x g complex M in place (interleaved, column-major), partial
 * pivoting: the multiplier of row i at step k is left in M[i, k] and the interchange in
 * pivot[k]. Columns left of k are not swapped, so that small_solve replays the elimination
 * on a right-hand side in exactly the order it was done. Returns -1 when M is singular. */
static int small_factor(int g, double *M, int *pivot)
{
	for (int k = 0; k < g; k++) {
		int p = k;
		for (int i = k + 1; i < g; i++)
			if (hypot(M[2 * (i + g * k)], M[2 * (i + g * k) + 1]) > hypot(M[2 * (p + g * k)], M[2 * (p + g * k) + 1]))
				p = i;
		pivot[k] = p;
		for (int j = k; p != k && j < g; j++)
			for (int c = 0; c < 2; c++) {
				double t = M[2 * (k + g * j) + c];
				M[2 * (k + g * j) + c] = M[2 * (p + g * j) + c];
				M[2 * (p + g * j) + c] = t;
			}
		double pr = M[2 * (k + g * k)], pi = M[2 * (k + g * k) + 1], d = pr * pr + pi * pi;
		if (!(d > 0.0))
			return -1;
		for (int i = k + 1; i < g; i++) {
			double ar = M[2 * (i + g * k)], ai = M[2 * (i + g * k) + 1];
			double fr = (ar * pr + ai * pi) / d, fi = (ai * pr - ar * pi) / d;   /* a / p */
			for (int j = k + 1; j < g; j++) {
				double br = M[2 * (k + g * j)], bi = M[2 * (k + g * j) + 1];
				M[2 * (i + g * j)] -= fr * br - fi * bi;
				M[2 * (i + g * j) + 1] -= fr * bi + fi * br;
			}
			M[2 * (i + g * k)] = fr;
			M[2 * (i + g * k) + 1] = fi;
		}
	}
	return 0;
}

/* Solves M y = u in place (y in u) with the factors of small_factor: O(g²). */
static void small_solve(int g, const double *M, const int *pivot, double *u)
{
	for (int k = 0; k < g; k++) {
		int p = pivot[k];
		for (int c = 0; p != k && c < 2; c++) {
			double t = u[2 * k + c];
			u[2 * k + c] = u[2 * p + c];
			u[2 * p + c] = t;
		}
		for (int i = k + 1; i < g; i++) {
			double fr = M[2 * (i + g * k)], fi = M[2 * (i + g * k) + 1];
			u[2 * i] -= fr * u[2 * k] - fi * u[2 * k + 1];
			u[2 * i + 1] -= fr * u[2 * k + 1] + fi * u[2 * k];
		}
	}
	for (int k = g - 1; k >= 0; k--) {
		double sr = u[2 * k], si = u[2 * k + 1];
		for (int j = k + 1; j < g; j++) {
			sr -= M[2 * (k + g * j)] * u[2 * j] - M[2 * (k + g * j) + 1] * u[2 * j + 1];
			si -= M[2 * (k + g * j)] * u[2 * j + 1] + M[2 * (k + g * j) + 1] * u[2 * j];
		}
		double pr = M[2 * (k + g * k)], pi = M[2 * (k + g * k) + 1], d = pr * pr + pi * pi;
		u[2 * k] = (sr * pr + si * pi) / d;
		u[2 * k + 1] = (si * pr - sr * pi) / d;
	}
}

/* |l_bᴴ P r_b| with P = R (LᴴR)⁻¹ Lᴴ the spectral projector of the g tracks in members,
 * M = LᴴR already factored: O(g n) for the two sets of products, O(g²) for the solve. */
static double group_score(const pn_campbell *cb, int g, const int *members, const double *M,
                          const int *pivot, int b, double *u)
{
	int n = cb->nx;
	size_t vn = 2 * (size_t)n;
	const double *rb = cb->vec + vn * (size_t)b, *lb = cb->lvec + vn * (size_t)b;
	for (int p = 0; p < g; p++)
		dot(n, cb->refl + vn * (size_t)members[p], rb, &u[2 * p], &u[2 * p + 1]);
	small_solve(g, M, pivot, u);
	double tr = 0.0, ti = 0.0;
	for (int q = 0; q < g; q++) {
		double vr, vi;
		dot(n, lb, cb->ref + vn * (size_t)members[q], &vr, &vi);
		tr += vr * u[2 * q] - vi * u[2 * q + 1];
		ti += vr * u[2 * q + 1] + vi * u[2 * q];
	}
	return hypot(tr, ti);
}

/* gscore[G m + b]: the correlation of group G with mode b, or -1 where the projector is
 * unusable (a member's or b's left eigenvector, or a singular LᴴR). The projector depends on
 * the group only, so it is factored once per group and step: tracking costs O(n³) per step
 * whatever the multiplicity, where a projector per (track, mode) pair cost O(n⁵) (ten identical
 * oscillators, nx = 120: seconds per step; forty: hours). */
static void score_groups(pn_campbell *cb, int m)
{
	int n = cb->nx, n_groups = 0;
	size_t vn = 2 * (size_t)n;
	for (int t = 0; t < cb->n_tracks; t++)
		if (cb->group[t] >= n_groups)
			n_groups = cb->group[t] + 1;
	for (int G = 0; G < n_groups; G++) {
		int g = 0, usable = 1;
		for (int t = 0; t < cb->n_tracks; t++)
			if (cb->group[t] == G) {
				cb->members[g++] = t;
				usable = usable && left_ok(n, cb->refl + vn * (size_t)t, cb->ref + vn * (size_t)t);
			}
		double *M = cb->small, *u = cb->small + 2 * (size_t)g * (size_t)g;
		for (int p = 0; usable && p < g; p++)
			for (int q = 0; q < g; q++)
				dot(n, cb->refl + vn * (size_t)cb->members[p], cb->ref + vn * (size_t)cb->members[q],
				    &M[2 * (p + g * q)], &M[2 * (p + g * q) + 1]);
		usable = usable && g > 0 && small_factor(g, M, cb->pivot) == 0;
		for (int b = 0; b < m; b++) {
			int ok = usable && left_ok(n, cb->lvec + vn * (size_t)b, cb->vec + vn * (size_t)b);
			cb->gscore[(size_t)G * (size_t)m + (size_t)b] =
			    ok ? group_score(cb, g, cb->members, M, cb->pivot, b, u) : -1.0;
		}
	}
}

/* Correlation of live track a with mode b (see the top of the file), clamped to [0, 1];
 * score_groups has run for this step. */
static double correlation(pn_campbell *cb, int m, int a, int b)
{
	int n = cb->nx;
	size_t vn = 2 * (size_t)n;
	const double *ra = cb->ref + vn * (size_t)a, *la = cb->refl + vn * (size_t)a;
	const double *rb = cb->vec + vn * (size_t)b, *lb = cb->lvec + vn * (size_t)b;
	double s = -1.0;
	if (cb->group[a] >= 0)
		s = cb->gscore[(size_t)cb->group[a] * (size_t)m + (size_t)b];
	else if (left_ok(n, la, ra) && left_ok(n, lb, rb))
		s = mac_lr(n, la, ra, lb, rb);
	if (s < 0.0)
		s = pn_mac(n, ra, rb);
	return s < 1.0 ? s : 1.0;
}

/* Weight of the frequency distance in the assignment cost: far below any MAC difference
 * that matters, it only decides between shapes that are exactly as good. */
#define FREQ_TIE_WEIGHT 1e-6

static void fill_costs(pn_campbell *cb, int m, int size)
{
	score_groups(cb, m);
	for (int a = 0; a < cb->n_tracks; a++)
		for (int i = 0; i < m; i++)
			cb->score[(size_t)a * (size_t)cb->nx + (size_t)i] = correlation(cb, m, a, i);
	for (int a = 0; a < size; a++)
		for (int i = 0; i < size; i++) {
			double c = 1.0;   /* padding: no track or no mode */
			if (a < cb->n_tracks && i < m) {
				double fa = cb->last_freq[a], fi = cb->modes[i].freq_hz;
				double dist = fabs(fa - fi) / fmax(fmax(fa, fi), 1e-300);
				c = 1.0 - cb->score[(size_t)a * (size_t)cb->nx + (size_t)i] + FREQ_TIE_WEIGHT * dist;
			}
			cb->cost[(size_t)(a + 1) * (size_t)(size + 1) + (size_t)(i + 1)] = c;
		}
}

static double track_mac(const pn_campbell *cb, int a, int i)
{
	return cb->score[(size_t)a * (size_t)cb->nx + (size_t)i];
}

/* Minimum-cost perfect matching of the size x size matrix cost (1-based, row-major, with
 * leading dimension size + 1): Kuhn-Munkres with potentials, O(size³). On return
 * hp[j] (j = 1..size) is the row given column j. */
static void hungarian(pn_campbell *cb, int size)
{
	const double *a = cb->cost;
	size_t ld = (size_t)size + 1;
	double *u = cb->hu, *v = cb->hv, *minv = cb->minv;
	int *p = cb->hp, *way = cb->way;
	for (int j = 0; j <= size; j++) {
		u[j] = v[j] = 0.0;
		p[j] = way[j] = 0;
	}
	for (int i = 1; i <= size; i++) {
		int j0 = 0;
		p[0] = i;
		for (int j = 0; j <= size; j++) {
			minv[j] = HUGE_VAL;
			cb->used[j] = 0;
		}
		do {
			cb->used[j0] = 1;
			int i0 = p[j0], j1 = 0;
			double delta = HUGE_VAL;
			for (int j = 1; j <= size; j++) {
				if (cb->used[j])
					continue;
				double cur = a[(size_t)i0 * ld + (size_t)j] - u[i0] - v[j];
				if (cur < minv[j]) {
					minv[j] = cur;
					way[j] = j0;
				}
				if (minv[j] < delta) {
					delta = minv[j];
					j1 = j;
				}
			}
			for (int j = 0; j <= size; j++) {
				if (cb->used[j]) {
					u[p[j]] += delta;
					v[j] -= delta;
				} else {
					minv[j] -= delta;
				}
			}
			j0 = j1;
		} while (p[j0] != 0);
		do {
			int j1 = way[j0];
			p[j0] = p[j1];
			j0 = j1;
		} while (j0);
	}
}

static void assign(pn_campbell *cb, int m)
{
	int size = cb->n_tracks > m ? cb->n_tracks : m;
	for (int i = 0; i < m; i++)
		cb->match[i] = -1;
	if (cb->n_tracks == 0 || m == 0)
		return;
	fill_costs(cb, m, size);
	hungarian(cb, size);
	for (int j = 1; j <= size; j++) {
		int a = cb->hp[j] - 1, i = j - 1;
		if (i < m && a >= 0 && a < cb->n_tracks && track_mac(cb, a, i) >= PN_CAMPBELL_MIN_MAC)
			cb->match[i] = a;
	}
}

/* Group numbers of the new live tracks, made compact (0, 1, ... by first appearance):
 * code i < m is this step's cluster i, code m + g the earlier group g a track kept. */
static void compact_groups(pn_campbell *cb, int m)
{
	int next = 0;
	for (int i = 0; i < m; i++) {
		int code = cb->new_group[i];
		if (code < 0 || code >= 2 * cb->nx + m)
			continue;   /* alone, or already renumbered */
		for (int k = i; k < m; k++)
			if (cb->new_group[k] == code)
				cb->new_group[k] = 2 * cb->nx + m + next;
		next++;
	}
	for (int i = 0; i < m; i++)
		if (cb->new_group[i] >= 0)
			cb->new_group[i] -= 2 * cb->nx + m;
}

/* The new live tracks: one per mode, keeping the old reference where the mode is repeated
 * (its vector is then arbitrary within the eigenspace) and the track already had one. */
static void update_tracks(pn_campbell *cb, int m, pn_campbell_point *points)
{
	size_t vn = 2 * (size_t)cb->nx;
	for (int i = 0; i < m; i++) {
		int a = cb->match[i], repeated = is_repeated(cb, m, i), keep = a >= 0 && repeated;
		points[i].mac = a >= 0 ? track_mac(cb, a, i) : 1.0;
		points[i].track = cb->new_id[i] = a >= 0 ? cb->id[a] : cb->next_id++;
		cb->new_freq[i] = cb->modes[i].freq_hz;
		if (keep)
			cb->new_group[i] = cb->group[a] >= 0 ? m + cb->group[a] : -1;
		else
			cb->new_group[i] = repeated ? cb->cluster[i] : -1;
		const double *shape = keep ? cb->ref + vn * (size_t)a : cb->vec + vn * (size_t)i;
		const double *lshape = keep ? cb->refl + vn * (size_t)a : cb->lvec + vn * (size_t)i;
		memcpy(cb->new_ref + vn * (size_t)i, shape, sizeof(double) * vn);
		memcpy(cb->new_refl + vn * (size_t)i, lshape, sizeof(double) * vn);
	}
	compact_groups(cb, m);
	memcpy(cb->id, cb->new_id, sizeof(int) * (size_t)m);
	memcpy(cb->group, cb->new_group, sizeof(int) * (size_t)m);
	memcpy(cb->last_freq, cb->new_freq, sizeof(double) * (size_t)m);
	memcpy(cb->ref, cb->new_ref, sizeof(double) * vn * (size_t)m);
	memcpy(cb->refl, cb->new_refl, sizeof(double) * vn * (size_t)m);
	cb->n_tracks = m;
}

static void label_whirl(const pn_campbell *cb, int i, int n_axes, const pn_whirl_axes *axes,
                        pn_campbell_point *pt)
{
	int n = cb->nx;
	const double *part = cb->part + (size_t)n * (size_t)i;
	double share = 0.0;
	for (int k = 0; k < n_axes; k++) {
		if (axes[k].sense == 0)
			continue;
		if (axes[k].x >= 0 && axes[k].x < n)
			share += part[axes[k].x];
		if (axes[k].y >= 0 && axes[k].y < n)
			share += part[axes[k].y];
	}
	pt->whirl = pn_whirl_ratio(n, cb->vec + 2 * (size_t)n * (size_t)i, n_axes, axes);
	pt->share = share;
	pt->sense = PN_WHIRL_UNKNOWN;
	if (pt->mode.im > 0.0 && share >= PN_WHIRL_MIN_SHARE && fabs(pt->whirl) >= PN_WHIRL_MIN_RATIO)
		pt->sense = pt->whirl > 0.0 ? PN_WHIRL_FORWARD : PN_WHIRL_BACKWARD;
}

static int axes_ok(int n_axes, const pn_whirl_axes *axes)
{
	return n_axes >= 0 && (n_axes == 0 || axes != NULL);
}

int pn_campbell_step(pn_campbell *cb, const pn_ss *sys, int n_axes, const pn_whirl_axes *axes,
                     pn_campbell_point *points, int *count)
{
	if (count)
		*count = 0;
	if (!cb || !sys || !count || sys->nx != cb->nx || !axes_ok(n_axes, axes)
	    || (cb->nx > 0 && !points))
		return PN_EARG;
	int m;
	int status = pn_modes_vectors(sys, cb->modes, cb->vec, cb->lvec, cb->part, &m);
	if (status)
		return status;
	find_clusters(cb, m);
	assign(cb, m);
	for (int i = 0; i < m; i++) {
		points[i].mode = cb->modes[i];
		label_whirl(cb, i, n_axes, axes, &points[i]);
	}
	update_tracks(cb, m, points);
	*count = m;
	return PN_OK;
}
