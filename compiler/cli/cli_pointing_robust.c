/* cli_pointing_robust.c — the worst-case RPE budget: `analysis pointing` on a netlist with
 * uncertain params (docs/ROBUST.md, The worst-case RPE budget).
 *
 * The budget's quantity as a worst-case gain. For axis a at frequency w the nominal budget
 * compares sigma_a(w) = |row a of G(jw) N(w)| with eps_max / |W_RPE(jw)|; its margin is the
 * reciprocal of the ratio r_a(w) = sigma_a(w) |W_RPE(jw)| / eps_max. N(w) and W_RPE are certain
 * (the envelope normalisation's rate is the analysis frequency; the fixed one's a certain
 * speed), so r_a(w, delta) is exactly the gain of one output row and the 5 disturbance columns
 * of Fu(M, Delta)(jw) with each column scaled by a_j rate^2 |W_RPE| / eps_max: the runtime's
 * worst-case gain problem (n_out = 1, n_in = 5). Hence, at each evaluated frequency,
 *   upper  (pn_worst_gain_upper, certified): r_a(w, delta) <= upper for every delta in the box,
 *          so the certified margin 1 / upper is a lower bound of the margin over the box;
 *   lower  (pn_worst_gain_lower, attained at a printed delta): the margin 1 / lower is reached.
 * The worst margin over the band lies in [min 1/upper, min 1/lower] (the first over the
 * evaluated frequencies). PASS: min 1/upper >= 1; FAIL: min 1/lower < 1 (a delta and a
 * frequency that violate the requirement, printed; compiling with them reproduces it);
 * UNDECIDED otherwise (both bounds printed).
 *
 * Where it is evaluated: the block's grid, the resonance points of every pole of the nominal
 * model (as the nominal budget), then the lower bound's largest local maxima refined by
 * golden-section search in log-frequency between their neighbours, each refined point
 * certified too. Between evaluated frequencies the mu bound proves nothing (docs/ROBUST.md
 * says what supports the verdict there). The wheel speed, when varying, is one coordinate of
 * the box: the worst speed is that of the attained delta, found by the kernel's search (vertices,
 * samples, coordinate search with parabola steps), not a grid sample. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "cli_pointing_robust.h"
#include "lfr.h"
#include "worst_split.h"

#define TWO_PI 6.283185307179586

enum { ROBUST_PEAKS = 3, ROBUST_GOLDEN_STEPS = 14, ROBUST_TIGHTEN = 4, ROBUST_LEAVES = 16,
       ROBUST_QUICK_VERTICES_LOG2 = 6, ROBUST_QUICK_SAMPLES = 16 };

typedef struct {
	Arena *arena;
	Diag *diag;
	const Analysis *a;
	Lfr l;
	double rate;                 /* the fixed normalisation's speed (rad/s); 0: envelope */
	int in0, out0;               /* the disturbances' first input, the attitude's first output */
	int n_mu;
	pn_mu_block *mu;
	int *mu_of;                  /* per mu block: its LFR block */
	double complex *m, *msel;
	double *nominal_delta;       /* per LFR block */
	double *kernel_delta;        /* per mu block */
	pn_mu_cert cert[3];
	int warm[3];
	double *work;
	long n_lower, n_upper, uncertified, split;
} Robust;

typedef struct {                 /* one evaluated frequency */
	double hz, lower[3], upper[3];   /* upper NAN: not computed there (a resonance point) */
	double *delta;               /* 3 x n_blocks: where lower is attained, per axis (delta units) */
} Point;

/* M(jw) restricted to the delta channels, output a and the 5 disturbances, the columns scaled
 * so that the gain is the budget's ratio (top of file). */
static int select_axis(Robust *r, double hz, int a)
{
	const Lfr *l = &r->l;
	int nd = l->nd, ld = l->sys.ny, rows = nd + 1;
	double w = TWO_PI * hz, rate = r->a->envelope ? w : r->rate;
	double req = cli_pointing_rpe_gain(r->a->t_delta, w) / r->a->eps_max;
	for (int j = 0; j < nd + 5; j++) {
		int jj = j < nd ? j : nd + r->in0 + (j - nd);
		double s = j < nd ? 1 : r->a->coef[j - nd] * rate * rate * req;
		for (int i = 0; i < rows; i++) {
			int ii = i < nd ? i : nd + r->out0 + a;
			r->msel[(size_t)j * rows + i] = s * r->m[(size_t)jj * ld + ii];
		}
	}
	/* Fu is unchanged by M12 / t, M21 t (Delta commutes with the scalar t): balancing the two
	 * keeps the D-G search's scalings near 1, where its range lies (the disturbance columns
	 * carry a w^2 |W_RPE| / eps_max of 1e10 and more, the attitude row 1e-10 rad per N) */
	double n12 = 0, n21 = 0;
	for (int j = nd; j < nd + 5; j++)
		for (int i = 0; i < nd; i++)
			n12 += creal(r->msel[(size_t)j * rows + i] * conj(r->msel[(size_t)j * rows + i]));
	for (int j = 0; j < nd; j++)
		n21 += creal(r->msel[(size_t)j * rows + nd] * conj(r->msel[(size_t)j * rows + nd]));
	if (n12 > 0 && n21 > 0) {
		double t = pow(n12 / n21, 0.25);   /* sqrt of the ratio of the norms */
		for (int j = nd; j < nd + 5; j++)
			for (int i = 0; i < nd; i++)
				r->msel[(size_t)j * rows + i] /= t;
		for (int j = 0; j < nd; j++)
			r->msel[(size_t)j * rows + nd] *= t;
	}
	return 0;
}

static void to_blocks(const Robust *r, const double *kernel, double *delta)
{
	memcpy(delta, r->nominal_delta, sizeof *delta * (size_t)r->l.n_blocks);
	for (int q = 0; q < r->n_mu; q++)
		delta[r->mu_of[q]] = kernel[q];
}

/* The attained ratio of axis a at the current M(jw) (select_axis done); delta per LFR block. */
static int lower_of(Robust *r, int thorough, double *ratio, double *delta)
{
	pn_mu_opts o = {0};
	o.seed = 0x5eed;
	if (!thorough)   /* the grid: 2^6 vertices at random and 16 samples; the peaks get all 2^10 */
		o.vertices_log2 = ROBUST_QUICK_VERTICES_LOG2, o.samples = ROBUST_QUICK_SAMPLES;
	r->n_lower++;
	int status = pn_worst_gain_lower(r->n_mu, r->mu, 1, 5, (const double *)r->msel, &o, ratio, r->kernel_delta, r->work);
	if (status == PN_EILLPOSED) {
		diag_error(r->diag, &r->a->loc, "analysis '%s': the box contains a point where the model is not well-posed "
		           "(I - M11 Delta singular): no worst case exists", r->a->name);
		return -1;
	}
	if (status) {
		diag_error(r->diag, &r->a->loc, "analysis '%s': the worst-case lower bound: %s", r->a->name, pn_strerror(status));
		return -1;
	}
	to_blocks(r, r->kernel_delta, delta);
	return 0;
}

/* The certified ratio of axis a (INFINITY where no certificate was found); attained: the
 * lower bound there. Where the box's bound has no certificate, or is above 1 while the attained
 * ratio is below (the verdict at this frequency undecided), the box is split (worst_split.c)
 * until every sub-box's bound is at most 1, and the smaller bound kept. */
static int upper_of(Robust *r, int a, int full, double attained, double *ratio)
{
	pn_mu_opts o = {0};
	o.warm = r->warm[a];
	o.diagonal = !full;   /* diagonal scalings on the whole grid, full ones where it is tightest */
	r->n_upper++;
	int status = pn_worst_gain_upper(r->n_mu, r->mu, 1, 5, (const double *)r->msel, &o, ratio, &r->cert[a], r->work);
	r->warm[a] = !status && isfinite(*ratio);
	if (status == PN_ECERT)
		status = 0, *ratio = INFINITY;
	if (!status && (!isfinite(*ratio) || (*ratio > 1 && attained < 1))) {
		int leaves;
		double split;
		status = worst_split_upper(r->n_mu, r->mu, 1, 5, r->msel, ROBUST_LEAVES, 1, &split, &leaves);
		r->split++;
		if (status == PN_ESINGULAR)
			status = 0;   /* a sub-box centre where I - M11 Delta is singular: no bound */
		*ratio = fmin(*ratio, split);
	}
	if (!status && !isfinite(*ratio))
		r->uncertified++;
	if (status)
		diag_error(r->diag, &r->a->loc, "analysis '%s': the worst-case upper bound: %s", r->a->name, pn_strerror(status));
	return status ? -1 : 0;
}

/* The quick lower bound at hz for the axes asked (mask: bit a) into p, and the diagonal upper
 * one (with_upper). */
static int evaluate(Robust *r, double hz, int mask, int with_upper, Point *p)
{
	int status = lfr_eval_m(&r->l, TWO_PI * hz, r->m);
	if (status) {
		diag_error(r->diag, &r->a->loc, "analysis '%s': M(jw) of the linear-fractional representation at %.9g Hz: %s",
		           r->a->name, hz, pn_strerror(status));
		return -1;
	}
	p->hz = hz;
	for (int a = 0; a < 3; a++) {
		if (!(mask >> a & 1))
			continue;
		select_axis(r, hz, a);
		p->upper[a] = NAN;
		if (lower_of(r, 0, &p->lower[a], p->delta + (size_t)a * r->l.n_blocks) ||
		    (with_upper && upper_of(r, a, 0, p->lower[a], &p->upper[a])))
			return -1;
	}
	return 0;
}

static int by_hz(const void *pa, const void *pb)
{
	double a = ((const Point *)pa)->hz, b = ((const Point *)pb)->hz;
	return (a > b) - (a < b);
}

static int by_value(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

/* Golden-section search of axis a's attained ratio in log-frequency on (lo, hi); the best
 * point, certified, into out (when higher than the peak it started from). */
static int refine_peak(Robust *r, int a, double lo, double hi, Point *best, Point *t)
{
	const double g = 0.6180339887498949;
	double x0 = log(lo), x1 = log(hi), c = x1 - g * (x1 - x0), d = x0 + g * (x1 - x0), fc = -1, fd = -1;
	int nb = r->l.n_blocks;
	best->lower[a] = -1;
	for (int it = 0; it < ROBUST_GOLDEN_STEPS; it++) {
		for (int side = 0; side < 2; side++) {
			double x = side ? d : c, *f = side ? &fd : &fc;
			if (*f >= 0)
				continue;
			if (evaluate(r, exp(x), 1 << a, 0, t))
				return -1;
			*f = t->lower[a];
			if (t->lower[a] > best->lower[a]) {
				best->hz = t->hz;
				best->lower[a] = t->lower[a];
				memcpy(best->delta + (size_t)a * nb, t->delta + (size_t)a * nb, sizeof(double) * (size_t)nb);
			}
		}
		if (fc > fd)
			x1 = d, d = c, fd = fc, c = x1 - g * (x1 - x0), fc = -1;
		else
			x0 = c, c = d, fc = fd, d = x0 + g * (x1 - x0), fd = -1;
	}
	/* the best point searched thoroughly and certified (full scalings): it joins the evaluated
	 * frequencies */
	if (lfr_eval_m(&r->l, TWO_PI * best->hz, r->m))
		return -1;
	select_axis(r, best->hz, a);
	double thorough;
	if (lower_of(r, 1, &thorough, t->delta + (size_t)a * nb))
		return -1;
	if (thorough > best->lower[a]) {
		best->lower[a] = thorough;
		memcpy(best->delta + (size_t)a * nb, t->delta + (size_t)a * nb, sizeof(double) * (size_t)nb);
	}
	r->warm[a] = 0;
	return upper_of(r, a, 1, best->lower[a], &best->upper[a]);
}

/* Points of axis a that are local maxima of the attained ratio, largest first (at most k). */
static int peaks_of(const Point *p, int n, int a, int *picked, int k)
{
	int m = 0;
	for (int i = 1; i + 1 < n; i++) {
		if (!(p[i].lower[a] >= p[i - 1].lower[a] && p[i].lower[a] >= p[i + 1].lower[a]))
			continue;
		if (m == k && p[picked[k - 1]].lower[a] >= p[i].lower[a])
			continue;
		int s = m < k ? m++ : k - 1;   /* insert, keeping the k largest in order */
		for (; s > 0 && p[picked[s - 1]].lower[a] < p[i].lower[a]; s--)
			picked[s] = picked[s - 1];
		picked[s] = i;
	}
	return m;
}

/* The frequencies: the grid, and for every nominal pole inside the band its peak and its two
 * half-power points (of pn_resonance_points, those within one half-width: the poles move with
 * delta, so the nominal model's finer points resolve nothing the box keeps). */
static int frequencies(Robust *r, const double *grid, int n, double **out)
{
	const pn_ss *s = &r->l.model.sys;
	int count = 0;
	pn_mode *modes = arena_alloc(r->arena, sizeof *modes * (size_t)(s->nx + 1));
	if (pn_modes(s, modes, &count)) {
		diag_error(r->diag, &r->a->loc, "analysis '%s': the poles of the model cannot be computed", r->a->name);
		return -1;
	}
	double *f = arena_alloc(r->arena, sizeof *f * ((size_t)n + (size_t)count * PN_RESONANCE_POINTS + 1));
	memcpy(f, grid, sizeof *f * (size_t)n);
	int total = n;
	for (int i = 0; i < count; i++) {
		double c = modes[i].im / TWO_PI, hw = fabs(modes[i].re) / TWO_PI, pts[PN_RESONANCE_POINTS];
		int np = modes[i].im > 0 ? pn_resonance_points(c, hw, grid[0], grid[n - 1], pts) : 0;
		for (int q = 0; q < np; q++)
			if (fabs(pts[q] - c) <= 1.0000001 * hw)
				f[total++] = pts[q];
	}
	qsort(f, (size_t)total, sizeof *f, by_value);
	*out = f;
	return total;
}

static int setup(Robust *r, const ParamOverride *ov, int n_ov, const char *file)
{
	if (lfr_build(r->arena, r->diag, file, ov, n_ov, &r->l))
		return -1;
	const Model *m = &r->l.model;
	const SignalGroup *in = analysis_group(r->diag, &r->a->loc, "input", r->a->from, m->inputs, m->n_inputs);
	const SignalGroup *out = analysis_group(r->diag, &r->a->loc, "output", r->a->to, m->outputs, m->n_outputs);
	if (!in || !out)
		return -1;
	r->in0 = in->offset;
	r->out0 = out->offset;
	int nb = r->l.n_blocks, nd = r->l.nd;
	r->mu = arena_alloc(r->arena, sizeof *r->mu * (size_t)(nb + 1));
	r->mu_of = arena_alloc(r->arena, sizeof *r->mu_of * (size_t)(nb + 1));
	r->nominal_delta = arena_alloc(r->arena, sizeof(double) * (size_t)(nb + 1));
	r->kernel_delta = arena_alloc(r->arena, sizeof(double) * (size_t)(nb + 1));
	for (int b = 0; b < nb; b++) {
		r->nominal_delta[b] = lfr_delta(&r->l.blocks[b], r->l.blocks[b].nominal);
		if (r->l.blocks[b].rep) {
			r->mu_of[r->n_mu] = b;
			r->mu[r->n_mu++] = (pn_mu_block){PN_MU_REAL, r->l.blocks[b].rep};
		}
	}
	size_t n = (size_t)nd + 5;
	r->m = arena_alloc(r->arena, sizeof *r->m * (size_t)r->l.sys.nu * (size_t)r->l.sys.ny + 1);
	r->msel = arena_alloc(r->arena, sizeof *r->msel * (size_t)(nd + 1) * (size_t)(nd + 5) + 1);
	for (int a = 0; a < 3; a++) {
		r->cert[a].D = arena_alloc(r->arena, sizeof(double) * 2 * n * n + 1);
		r->cert[a].G = arena_alloc(r->arena, sizeof(double) * 2 * n * n + 1);
	}
	r->work = arena_alloc(r->arena, sizeof(double) * (pn_worst_work_size(r->n_mu, r->mu, 1, 5) + 1));
	return 0;
}

/* Full scalings at the ROBUST_TIGHTEN frequencies of each axis with the largest finite diagonal
 * bound (the least certified margins): each point keeps the smaller of its two certified bounds. */
static int tighten(Robust *r, Point *p, int n)
{
	for (int a = 0; a < 3; a++) {
		char *done = arena_alloc(r->arena, (size_t)n + 1);
		memset(done, 0, (size_t)n + 1);
		for (int t = 0; t < ROBUST_TIGHTEN; t++) {
			int worst = -1;
			for (int i = 0; i < n; i++)
				if (!done[i] && isfinite(p[i].upper[a]) && !isnan(p[i].upper[a]) && (worst < 0 || p[i].upper[a] > p[worst].upper[a]))
					worst = i;
			if (worst < 0)
				break;
			done[worst] = 1;
			double full;
			if (lfr_eval_m(&r->l, TWO_PI * p[worst].hz, r->m))
				return -1;
			select_axis(r, p[worst].hz, a);
			r->warm[a] = 0;
			if (upper_of(r, a, 1, p[worst].lower[a], &full))
				return -1;
			p[worst].upper[a] = fmin(p[worst].upper[a], full);
		}
	}
	return 0;
}

/* The summary of the evaluated points into b. */
static void conclude(const Robust *r, const Point *p, int n, CliRobustBudget *b)
{
	int nb = r->l.n_blocks;
	for (int a = 0; a < 3; a++) {
		int ic = -1, ia = 0;
		for (int i = 0; i < n; i++) {
			if (!isnan(p[i].upper[a]) && (ic < 0 || p[i].upper[a] > p[ic].upper[a]))
				ic = i;
			ia = p[i].lower[a] > p[ia].lower[a] ? i : ia;
		}
		b->certified[a] = 1 / p[ic].upper[a];   /* 0 where no certificate */
		b->certified_hz[a] = p[ic].hz;
		b->attained[a] = 1 / p[ia].lower[a];
		b->attained_hz[a] = p[ia].hz;
		for (int k = 0; k < nb; k++)
			b->attained_at[a * nb + k] = lfr_value(&r->l.blocks[k], p[ia].delta[(size_t)a * nb + k]);
		b->verdict[a] = b->attained[a] < 1 ? CLI_ROBUST_FAIL : b->certified[a] >= 1 ? CLI_ROBUST_PASS : CLI_ROBUST_UNDECIDED;
	}
}

int cli_pointing_robust(Arena *arena, Diag *diag, const Options *opt, const Analysis *a, const Vary *vary, int k,
                        double speed, const double *grid, int n_grid, CliRobustBudget *b)
{
	Robust r;
	memset(&r, 0, sizeof r);
	r.arena = arena;
	r.diag = diag;
	r.a = a;
	r.rate = speed;
	if (!a->envelope && a->speed_uncertain && !vary) {
		diag_error(diag, &a->loc, "analysis '%s': the fixed normalisation's speed depends on an uncertain param: the "
		           "worst case needs it certain (a 'vary' of the speed, or normalisation = envelope)", a->name);
		return -1;
	}
	ParamOverride *ov;
	int n_ov = vary_overrides(arena, opt, vary, k, &ov);
	int status = setup(&r, ov, n_ov, opt->file);
	double *f = NULL;
	int n = status ? -1 : frequencies(&r, grid, n_grid, &f);
	if (n < 0) {
		if (!status)
			lfr_free(&r.l);
		return -1;
	}
	int nb = r.l.n_blocks, cap = n + 3 * ROBUST_PEAKS + 1;
	Point *p = arena_alloc(arena, sizeof *p * (size_t)cap);
	for (int i = 0; i < cap; i++)
		p[i].delta = arena_alloc(arena, sizeof(double) * 3 * (size_t)(nb + 1));
	for (int i = 0, g = 0; i < n && !status; i++) {   /* certified on the grid, attained everywhere */
		int on_grid = g < n_grid && f[i] == grid[g];
		g += on_grid;
		status = evaluate(&r, f[i], 7, on_grid, &p[i]);
	}
	if (!status)
		status = tighten(&r, p, n);
	b->n_grid_rows = n_grid;
	b->lower = arena_alloc(arena, sizeof(double) * 3 * (size_t)n_grid);
	b->upper = arena_alloc(arena, sizeof(double) * 3 * (size_t)n_grid);
	for (int i = 0, g = 0; i < n && !status; i++)   /* the grid's rows, as sigma (rad per unit d~) */
		if (g < n_grid && p[i].hz == grid[g]) {
			double scale = a->eps_max / cli_pointing_rpe_gain(a->t_delta, TWO_PI * grid[g]);
			for (int ax = 0; ax < 3; ax++) {
				b->lower[3 * g + ax] = p[i].lower[ax] * scale;
				b->upper[3 * g + ax] = p[i].upper[ax] * scale;
			}
			g++;
		}
	int m = n;
	for (int ax = 0; ax < 3 && !status; ax++) {
		int picked[ROBUST_PEAKS], np = peaks_of(p, n, ax, picked, ROBUST_PEAKS);
		for (int q = 0; q < np && !status; q++) {
			Point *best = &p[m], t = {0};
			int i = picked[q];
			t.delta = p[cap - 1].delta;
			for (int other = 0; other < 3; other++)   /* the other axes do not take part: never the worst */
				best->lower[other] = 0, best->upper[other] = NAN;
			status = refine_peak(&r, ax, p[i - 1].hz, p[i + 1].hz, best, &t);
			if (!status && best->lower[ax] > p[i].lower[ax])
				m++;
		}
	}
	if (!status) {
		qsort(p, (size_t)m, sizeof *p, by_hz);
		b->n_blocks = nb;
		b->param = arena_alloc(arena, sizeof(int) * (size_t)(nb + 1));
		b->attained_at = arena_alloc(arena, sizeof(double) * 3 * (size_t)(nb + 1));
		for (int q = 0; q < nb; q++)
			b->param[q] = r.l.blocks[q].param;
		conclude(&r, p, m, b);
		b->n_evaluated = 0;
		for (int i = 0; i < m; i++)
			b->n_evaluated += !isnan(p[i].upper[0]) || !isnan(p[i].upper[1]) || !isnan(p[i].upper[2]);
		b->n_attained = m;
		b->split = r.split;
		b->n_lower = r.n_lower;
		b->n_upper = r.n_upper;
		b->uncertified = r.uncertified;
	}
	lfr_free(&r.l);
	return status ? -1 : 0;
}
