/* cli_pointing.c — `portnet pointing`: the relative pointing error budget of docs/MODEL.md §10,
 * §13 (Figs. 20–22), and the harmonic response to the fundamental of eq. 18.
 *
 *   analysis pointing NAME { from = d; to = theta; freq = log(0.01 Hz, 1 kHz, 1000);
 *                            coefficients = (...); normalisation = envelope | fixed;
 *                            t_delta = 0.1 s; eps_max = 1e-8 rad; [speed = Omega;]
 *                            [vary Omega = 10 Hz : 20 Hz : 50 Hz;] [output = "x.csv";] [plot = "x.svg";] }
 *   analysis harmonic NAME { from = d; to = theta; Us = 0.785 g*cm; Ud = 0.324 g*cm^2;
 *                            [alpha_z = 0.2;] vary Omega = 10 Hz : 1 Hz : 50 Hz; [output = "y.csv";] }
 *
 * Pointing: for each axis i, sigma_i(w) = |row i of G(jw) N(w)|, the largest singular value of
 * the normalised disturbance -> theta_i transfer, with N = diag(a) W^2, W the model's wheel
 * speed (fixed) or the analysis frequency w (envelope: the fundamental of a wheel spinning at
 * w). The requirement is eps_max / |W_RPE(jw)| (eq. 21); the margin is the smallest ratio of
 * requirement to sigma_i over the band, PASS when it is at least 1: found, not sampled (the
 * grid augmented at every pole, each local minimum refined; docs/ANALYSES.md). The CSV holds
 * the block's grid. The blocks are read and checked with the netlist (declare_analysis.c);
 * this file runs them.
 *
 * Harmonic: the steady-state amplitude per axis at each wheel speed of the block's range, and
 * the largest between them, found where the fundamental crosses a mode (below). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "cli_pointing_robust.h"
#include "escape.h"
#include "cli.h"
#include "plot.h"
#include "resolve.h"
#include "units.h"

#define TWO_PI 6.283185307179586

typedef struct {
	const Block *block;
	const char *name, *from, *to;
	double f_start, f_stop;   /* Hz */
	int n_freq, log;
	double coef[5];           /* a, SI (kg*m, kg*m^2) */
	int envelope;
	double t_delta, eps_max, speed;
	int has_speed;
	double Us, Ud, alpha_z;
	const char *output, *plot;
	const AnalysisVary *vary; /* NULL: none */
	const Analysis *analysis; /* as read */
} Job;

/* The block as the resolver read and checked it (declare_analysis.c). */
static void job_from(const Analysis *a, Job *job)
{
	*job = (Job){a->block, a->name, a->from, a->to, a->freq.start, a->freq.stop, a->freq.n, a->freq.log,
	             {a->coef[0], a->coef[1], a->coef[2], a->coef[3], a->coef[4]}, a->envelope, a->t_delta, a->eps_max,
	             a->speed, a->has_speed, a->Us, a->Ud, a->alpha_z, a->output, a->plot, a->has_vary ? &a->vary : NULL, a};
}

/* ---- numbers ------------------------------------------------------------------------------ */
/* |W_RPE(j w)| of eq. 21: cli_rpe.c (shared with the worst-case budget). */

typedef struct {
	const SignalGroup *in, *out;
	pn_fr *fr;
	double *G;                /* ny*nu complex, interleaved */
	int nu, ny;
} Response;

static const SignalGroup *group(Diag *diag, const Loc *loc, const char *kind, const char *name,
                                const SignalGroup *groups, int n)
{
	for (int i = 0; i < n; i++)
		if (!strcmp(groups[i].name, name))
			return &groups[i];
	diag_error(diag, loc, "the netlist has no %s '%s'", kind, name);
	return NULL;
}

static int open_response(Arena *arena, Diag *diag, const Job *job, const Model *m, Response *r)
{
	r->in = group(diag, &job->block->name_loc, "input", job->from, m->inputs, m->n_inputs);
	r->out = group(diag, &job->block->name_loc, "output", job->to, m->outputs, m->n_outputs);
	if (!r->in || !r->out)
		return -1;
	if (r->in->count != 5 || r->out->count < 3) {
		diag_error(diag, &job->block->name_loc, "analysis '%s': 'from' must be the 5 wheel disturbances and 'to' the attitude (3 or more channels)",
		           job->name);
		return -1;
	}
	r->nu = m->sys.nu;
	r->ny = m->sys.ny;
	r->G = arena_alloc(arena, sizeof(double) * 2 * (size_t)(r->nu * r->ny + 1));
	if (pn_fr_create(&r->fr, &m->sys)) {
		diag_error(diag, NULL, "frequency response: cannot prepare the model");
		return -1;
	}
	pn_fr_set_path(r->fr, PN_FR_PATH_DIRECT);   /* the budget reads single channels, some far below the largest */
	return 0;
}

static int evaluate(Diag *diag, Response *r, double w)
{
	double rcond;
	int status = pn_fr_eval(r->fr, w, r->G, &rcond);
	if (status == PN_EPOLE)
		diag_error(diag, NULL, "%.9g Hz is on an undamped pole of the model (rcond %.2e)", w / TWO_PI, rcond);
	else if (status)
		diag_error(diag, NULL, "frequency response at %.9g Hz: %s", w / TWO_PI, pn_strerror(status));
	return status ? -1 : 0;
}

/* G entry (theta axis i, disturbance j) as re, im. */
static void entry(const Response *r, int i, int j, double *re, double *im)
{
	size_t k = 2 * ((size_t)(r->out->offset + i) + (size_t)r->ny * (size_t)(r->in->offset + j));
	*re = r->G[k];
	*im = r->G[k + 1];
}

/* ---- the pointing budget -------------------------------------------------------------------- */
/* The margin of axis a at w is requirement / sigma_a; its minimum over the band is found as
 * the maximum of the ratio sigma_a |W_RPE| / eps_max (smooth, so Brent's method applies).
 * The grid of the block is augmented with the points that resolve every pole's resonance
 * inside the band (pn_resonance_points), every local maximum of the samples is refined
 * (pn_extremum_max), and a band edge is reported as such. */
enum { EXTREMUM_MAX_EVALS = 200 };
#define EXTREMUM_XTOL 1e-11   /* relative in frequency or speed: 5e-15 of a peak 1e-4 wide (extremum.c) */

typedef struct {
	double margin[3], at_hz[3];
	int where[3];               /* PN_EXTREMUM_*: the band's own edge, or inside */
	double *hz, *sigma, *req;   /* n, 3n (axis-major per point), n */
} Budget;

typedef struct {                 /* what the ratio at one frequency needs */
	Diag *diag;
	const Job *job;
	Response *r;
	double speed;                /* rad/s, the fixed normalisation's */
} Point;

/* sigma_a of the three axes at hz (rad per unit d~). */
static int sigma_at(Point *p, double hz, double sigma[3])
{
	double w = TWO_PI * hz, rate = p->job->envelope ? w : p->speed;
	if (evaluate(p->diag, p->r, w))
		return -1;
	for (int a = 0; a < 3; a++) {
		double s2 = 0;
		for (int j = 0; j < 5; j++) {
			double re, im, scale = p->job->coef[j] * rate * rate;
			entry(p->r, a, j, &re, &im);
			s2 += scale * scale * (re * re + im * im);
		}
		sigma[a] = sqrt(s2);
	}
	return 0;
}

/* The callback of pn_extremum_max: sigma_a / requirement, the reciprocal of the margin. */
static int ratio_at(void *ctx, double hz, double ratio[3])
{
	Point *p = ctx;
	if (sigma_at(p, hz, ratio))
		return -1;
	double gain = cli_pointing_rpe_gain(p->job->t_delta, TWO_PI * hz) / p->job->eps_max;
	for (int a = 0; a < 3; a++)
		ratio[a] *= gain;
	return 0;
}

static int by_value(const void *pa, const void *pb)
{
	double a = *(const double *)pa, b = *(const double *)pb;
	return (a > b) - (a < b);
}

/* The block's grid plus every pole's resonance points inside the band (Hz, ascending). */
static int search_grid(Arena *arena, Diag *diag, const Job *job, const Model *m, const double *hz, double **grid)
{
	int n = job->n_freq, nx = m->sys.nx, count;
	pn_mode *modes = arena_alloc(arena, sizeof *modes * (size_t)(nx + 1));
	if (pn_modes(&m->sys, modes, &count)) {
		diag_error(diag, &job->block->name_loc, "analysis '%s': the poles of the model cannot be computed", job->name);
		return -1;
	}
	double *g = arena_alloc(arena, sizeof(double) * ((size_t)n + (size_t)count * PN_RESONANCE_POINTS));
	memcpy(g, hz, sizeof(double) * (size_t)n);
	int total = n;
	for (int i = 0; i < count; i++)
		if (modes[i].im > 0)
			total += pn_resonance_points(modes[i].im / TWO_PI, fabs(modes[i].re) / TWO_PI, hz[0], hz[n - 1], g + total);
	qsort(g, (size_t)total, sizeof *g, by_value);
	*grid = g;
	return total;
}

static int find_margins(Arena *arena, Point *p, const Model *m, Budget *b)
{
	double *grid;
	int n = search_grid(arena, p->diag, p->job, m, b->hz, &grid);
	if (n < 0)
		return -1;
	double *values = arena_alloc(arena, sizeof(double) * 3 * (size_t)n), work[3], ratio[3];
	for (int k = 0; k < n; k++)
		if (ratio_at(p, grid[k], values + 3 * k))
			return -1;
	pn_extremum_opts o = {3, 1, EXTREMUM_XTOL, EXTREMUM_MAX_EVALS};
	int status = pn_extremum_max(ratio_at, p, &o, n, grid, values, work, b->at_hz, ratio, b->where);
	if (status > 0 || status == PN_EARG)
		diag_error(p->diag, &p->job->block->name_loc, "analysis '%s': the smallest margin: %s", p->job->name, pn_strerror(status));
	if (status)
		return -1;
	for (int a = 0; a < 3; a++)
		b->margin[a] = 1 / ratio[a];
	return 0;
}

/* The budget's rows go to arena (the figure draws them after the last step), the response's
 * workspace and the margin search's grid to scratch. */
static int budget(Arena *arena, Arena *scratch, Diag *diag, const Job *job, const Model *m, double speed,
                  Budget *b)
{
	Response r = {0};
	if (open_response(scratch, diag, job, m, &r))
		return -1;
	int n = job->n_freq, status = 0;
	b->hz = arena_alloc(arena, sizeof(double) * (size_t)n);
	b->sigma = arena_alloc(arena, sizeof(double) * 3 * (size_t)n);
	b->req = arena_alloc(arena, sizeof(double) * (size_t)n);
	Point p = {diag, job, &r, speed};
	for (int k = 0; k < n && !status; k++) {
		double t = (double)k / (n - 1);
		double hz = job->log ? job->f_start * pow(job->f_stop / job->f_start, t)
		                     : job->f_start + t * (job->f_stop - job->f_start);
		b->hz[k] = k == n - 1 ? job->f_stop : hz;   /* the band's edges exactly */
		b->req[k] = job->eps_max / cli_pointing_rpe_gain(job->t_delta, TWO_PI * b->hz[k]);
		status = sigma_at(&p, b->hz[k], b->sigma + 3 * k);
	}
	if (!status)
		status = find_margins(scratch, &p, m, b);
	pn_fr_destroy(r.fr);
	return status;
}

static void print_budget(const Job *job, const Budget *b, const char *step)
{
	static const char axes[3] = {'x', 'y', 'z'};
	printf("pointing '%s'%s%s: RPE window %.3g s, eps_max %.3g rad/sqrt(Hz), %s normalisation (%s)\n",
	       job->name, step[0] ? " at " : "", step, job->t_delta, job->eps_max, job->envelope ? "harmonic envelope" : "fixed speed",
	       job->envelope ? "d = a w^2 d~ at each analysis frequency w" : "d = a Omega^2 d~, Omega the model's wheel speed");
	for (int a = 0; a < 3; a++) {
		/* a minimum on the band's edge may lie beyond it: say so */
		const char *edge = b->where[a] == PN_EXTREMUM_LOWER_EDGE ? "  (at the band's lower edge: widen freq)"
		                   : b->where[a] == PN_EXTREMUM_UPPER_EDGE ? "  (at the band's upper edge: widen freq)" : "";
		printf("  axis %c: margin %.7g at %.6g Hz  %s%s\n", axes[a], b->margin[a], b->at_hz[a],
		       b->margin[a] >= 1 ? "PASS" : "FAIL", edge);
	}
}

/* ---- harmonic response ------------------------------------------------------------------------ */
/* Steady-state attitude amplitude per axis for the fundamental of eq. 18 at speed W (rad/s),
 * phases zero: d = Re(c e^{jWt}) with c = W^2 [j Us, Us, -j az Us, j Ud, -Ud] (the printed signs). */
static int harmonic(Diag *diag, Response *r, const Job *job, double W, double theta[3])
{
	if (evaluate(diag, r, W))
		return -1;
	double w2 = W * W;
	double c_re[5] = {0, job->Us * w2, 0, 0, -job->Ud * w2};
	double c_im[5] = {job->Us * w2, 0, -job->alpha_z * job->Us * w2, job->Ud * w2, 0};
	for (int a = 0; a < 3; a++) {
		double re = 0, im = 0;
		for (int j = 0; j < 5; j++) {
			double g_re, g_im;
			entry(r, a, j, &g_re, &g_im);
			re += g_re * c_re[j] - g_im * c_im[j];
			im += g_re * c_im[j] + g_im * c_re[j];
		}
		theta[a] = sqrt(re * re + im * im);
	}
	return 0;
}

/* ---- running one block ------------------------------------------------------------------------- */
typedef struct {
	const Options *opt;
	Arena *arena;
	Diag *diag;
	OutFile csv;
	int csv_open;
	Figure fig;
} Run;

/* Step k compiles into scratch, which the loop releases after the step. */
static int compile_step(Run *run, Arena *scratch, const Vary *vary, int k, Netlist *net, Model *m)
{
	return analysis_compile_step(scratch, run->diag, run->opt->file, run->opt, vary, k, net, m);
}

/* The CSV goes where -o or the block's `output` says; without either, only the report is
 * printed (the CSV would drown it), into a sink. The header: the varied param's name (NULL:
 * none), then the fixed columns. */
static int open_csv(Run *run, const Job *job, const char *varied, const char *columns)
{
	const char *path = run->opt->output ? run->opt->output : job->output;
	if (outfile_open(&run->csv, path ? path : "/dev/null"))
		return -1;
	run->csv_open = 1;
	if (varied) {
		escape_csv(run->csv.fp, varied);
		fputc(',', run->csv.fp);
	}
	fputs(columns, run->csv.fp);
	return 0;
}

static int vary_of(Run *run, const Job *job, const Netlist *net, Vary *vary)
{
	if (!job->vary)
		return 0;
	return analysis_vary_of(run->arena, run->diag, net, job->vary, vary) ? -1 : 1;
}

/* ---- the worst-case budget (cli_pointing_robust.c) ------------------------------------------- */
/* "NAME = VALUE UNIT" of every uncertain param at axis a's attained point, 7 digits, in the
 * param's declared unit (net: the step's netlist), into the long-lived arena. */
static const char *attained_text(Arena *arena, const Netlist *net, const CliRobustBudget *rb, int a)
{
	const char *s = "";
	for (int q = 0; q < rb->n_blocks; q++) {
		const Param *p = &net->params[rb->param[q]];
		char buf[64];
		const char *unit = p->unit ? p->unit : units_si_text(p->value.dim[0], buf, sizeof buf);
		s = arena_printf(arena, "%s%s%s = %.7g%s%s", s, q ? ", " : "", p->name, rb->attained_at[a * rb->n_blocks + q] / p->unit_scale,
		                 unit && *unit ? " " : "", unit ? unit : "");
	}
	return s;
}

static void print_robust(const CliRobustBudget *rb, const char *const at[3])
{
	static const char axes[3] = {'x', 'y', 'z'};
	static const char *const verdicts[3] = {"PASS", "FAIL", "UNDECIDED"};
	printf("  worst case over %d uncertain param%s (docs/ROBUST.md): certified at %d frequencies (the grid and the "
	       "refined peaks), attained at %d", rb->n_blocks, rb->n_blocks == 1 ? "" : "s", rb->n_evaluated, rb->n_attained);
	if (rb->split)
		printf("; %ld upper bound%s by splitting the box", rb->split, rb->split == 1 ? "" : "s");
	if (rb->uncertified)   /* an axis at a frequency without a certificate: its certified margin is 0 */
		printf("; %ld of %ld without a certificate (inf)", rb->uncertified, rb->n_upper);
	printf("\n");
	for (int a = 0; a < 3; a++) {
		printf("  axis %c: worst margin in [%.7g, %.7g]  %s  certified >= %.7g (least at %.6g Hz), attained %.7g at %.6g Hz\n",
		       axes[a], rb->certified[a], rb->attained[a], verdicts[rb->verdict[a]], rb->certified[a], rb->certified_hz[a],
		       rb->attained[a], rb->attained_hz[a]);
		printf("          attained at %s\n", at[a]);
	}
}

static void write_robust_row(FILE *fp, const CliRobustBudget *rb, int i)
{
	for (int a = 0; a < 3; a++) {
		fprintf(fp, ",%.12e,", rb->lower[3 * i + a]);
		if (isfinite(rb->upper[3 * i + a]))
			fprintf(fp, "%.12e", rb->upper[3 * i + a]);
		else
			fputs("inf", fp);
	}
}

static int run_pointing(Run *run, const Job *job, const Netlist *first)
{
	Vary vary;
	int varied = vary_of(run, job, first, &vary);
	if (varied < 0)
		return EXIT_MODEL;
	int n = varied ? vary.n : 1;
	Arena scratch;
	arena_init(&scratch);
	for (int k = 0; k < n; k++) {
		Netlist net;
		Model m;
		Budget b;
		CliRobustBudget rb;
		const char *at[3];
		double speed = varied ? vary.si[k] : job->speed;
		int status = compile_step(run, &scratch, varied ? &vary : NULL, k, &net, &m), robust = 0;
		if (!status) {
			status = budget(run->arena, &scratch, run->diag, job, &m, speed, &b);
			model_free(&m);
		}
		if (!status && net.n_uncertain) {   /* params left in their ranges: the worst case too */
			robust = 1;
			status = cli_pointing_robust(run->arena, run->diag, run->opt, job->analysis, varied ? &vary : NULL, k, speed,
			                             b.hz, job->n_freq, &rb);
			for (int a = 0; a < 3 && !status; a++)
				at[a] = attained_text(run->arena, &net, &rb, a);
		}
		arena_free(&scratch);
		if (status || (k == 0 && open_csv(run, job, varied ? vary.name : NULL, robust ?
		               "freq_hz,sigma_x,sigma_y,sigma_z,requirement,lower_x,upper_x,lower_y,upper_y,lower_z,upper_z\n" :
		               "freq_hz,sigma_x,sigma_y,sigma_z,requirement\n")))
			return EXIT_MODEL;
		const char *step = varied ? arena_printf(run->arena, "%s = %.6g %s", vary.name, vary.declared[k], vary.unit ? vary.unit : "(SI)") : "";
		if (!run->opt->quiet) {   /* portnet test compares the CSV and prints its own line */
			print_budget(job, &b, step);
			if (robust)
				print_robust(&rb, at);
		}
		for (int i = 0; i < job->n_freq; i++) {
			if (varied)
				fprintf(run->csv.fp, "%.12e,", vary.declared[k]);
			fprintf(run->csv.fp, "%.12e,%.12e,%.12e,%.12e,%.12e", b.hz[i], b.sigma[3 * i], b.sigma[3 * i + 1],
			        b.sigma[3 * i + 2], b.req[i]);
			if (robust)
				write_robust_row(run->csv.fp, &rb, i);
			fputc('\n', run->csv.fp);
		}
		static const char *const names[3] = {"x", "y", "z"};
		for (int a = 0; a < 3; a++)
			plot_add_curve(run->arena, &run->fig.panels[0],
			               &(PlotCurve){arena_printf(run->arena, "sigma %s%s%s", names[a], step[0] ? ", " : "", step),
			                            job->n_freq, b.hz, b.sigma + a, 3, k * 3 + a, 0, 0});
		for (int a = 0; a < 3 && robust; a++) {   /* the worst-case envelopes, in the axis's colour */
			plot_add_curve(run->arena, &run->fig.panels[0],
			               &(PlotCurve){arena_printf(run->arena, "sigma %s certified upper bound%s%s", names[a], step[0] ? ", " : "", step),
			                            job->n_freq, b.hz, rb.upper + a, 3, k * 3 + a, 0, 1});
			plot_add_curve(run->arena, &run->fig.panels[0],
			               &(PlotCurve){arena_printf(run->arena, "sigma %s attained lower bound%s%s", names[a], step[0] ? ", " : "", step),
			                            job->n_freq, b.hz, rb.lower + a, 3, k * 3 + a, 1, 1});
		}
		if (k == n - 1)
			plot_add_curve(run->arena, &run->fig.panels[0],
			               &(PlotCurve){"requirement eps_max / |W_RPE|", job->n_freq, b.hz, b.req, 1, 3 * n, 0, 1});
	}
	return 0;   /* a FAIL is a result, not an error: the exit status stays 0 */
}

/* ---- the worst wheel speed ------------------------------------------------------------------
 * The amplitude against speed peaks where the fundamental, at the wheel speed W itself, meets
 * a mode whose damped frequency Im lambda(W) moves with W (gyroscopic stiffening): the
 * crossings W = Im lambda(W). Each is seeded by a pole of a grid speed's model that lies
 * between that speed's neighbours (which catches every crossing of a mode that moves no faster
 * than the speed, |dIm lambda/dW| <= 1: one of the two grid speeds around the crossing then
 * has the pole within a step of itself), and solved by the secant method on W - Im lambda(W),
 * re-compiling the model at each trial speed and following the pole nearest the last one.
 * The grid of speeds is augmented with the points that resolve each crossing at its own width
 * in W, |Re lambda| / |1 - dIm lambda/dW| (pn_resonance_points), and every local maximum is
 * refined by Brent's method, again on models compiled at the trial speeds. */
enum { CROSSING_ITERATIONS = 12 };
#define CROSSING_TOL 1e-12      /* relative change of W at which the secant iteration stops */
#define CROSSING_SAME 1e-9      /* two crossings this close (relative) are one */
#define MIN_SPEED_RATE 0.1      /* |1 - dIm lambda/dW| below this: a mode that rides the speed */

typedef struct {
	Run *run;
	const Job *job;
	const Vary *vary;           /* the block's speeds; the trial ones are given in SI */
	double unit;                /* SI per declared unit of the varied param */
	double *crossings;          /* those found so far (rad/s): each is resolved once */
	int n_crossings, cap_crossings;
} Speeds;

/* SI per declared unit of the varied param (rad/s per Hz for Omega). */
static double unit_of(const Vary *v)
{
	for (int k = 0; k < v->n; k++)
		if (v->declared[k] != 0)
			return v->si[k] / v->declared[k];
	return 1;
}

/* The model at the trial speed W (rad/s), compiled on a scratch arena the caller frees. */
static int compile_at(Speeds *sp, Arena *scratch, double W, Netlist *net, Model *m)
{
	double declared = W / sp->unit;
	Vary one = *sp->vary;
	one.n = 1;
	one.si = &W;
	one.declared = &declared;
	return analysis_compile_step(scratch, sp->run->diag, sp->run->opt->file, sp->run->opt, &one, 0, net, m);
}

/* theta at speed W, the model compiled at W: the callback of pn_extremum_max. */
static int theta_at(void *ctx, double W, double theta[3])
{
	Speeds *sp = ctx;
	Arena scratch;
	Netlist net;
	Model m;
	Response r = {0};
	arena_init(&scratch);
	int status = compile_at(sp, &scratch, W, &net, &m);
	if (!status) {
		status = open_response(&scratch, sp->run->diag, sp->job, &m, &r) || harmonic(sp->run->diag, &r, sp->job, W, theta);
		pn_fr_destroy(r.fr);
		model_free(&m);
	}
	arena_free(&scratch);
	return status ? -1 : 0;
}

/* Im and |Re| of the pole of the model at W nearest to the damped frequency near (rad/s). */
static int pole_near(Speeds *sp, double W, double near, double *im, double *decay)
{
	Arena scratch;
	Netlist net;
	Model m;
	arena_init(&scratch);
	int status = compile_at(sp, &scratch, W, &net, &m), count = 0;
	if (!status) {
		pn_mode *modes = arena_alloc(&scratch, sizeof *modes * (size_t)(m.sys.nx + 1));
		status = pn_modes(&m.sys, modes, &count) ? -1 : 0;
		*im = -1;
		for (int i = 0; !status && i < count; i++)
			if (modes[i].im > 0 && (*im < 0 || fabs(modes[i].im - near) < fabs(*im - near))) {
				*im = modes[i].im;
				*decay = fabs(modes[i].re);
			}
		status |= *im < 0 ? -1 : 0;
		model_free(&m);
	}
	arena_free(&scratch);
	return status;
}

/* The crossing W = Im lambda(W) from the seed pole (im0 at the grid speed W0), by secant
 * steps; writes the crossing speed and its width in W. 1 when found inside [lo, hi]. */
static int crossing(Speeds *sp, double W0, double im0, double lo, double hi, double *at, double *width)
{
	double wa = W0, ga = W0 - im0, wb = im0, im = im0, decay = 0, slope = 0;
	for (int it = 0; it < CROSSING_ITERATIONS; it++) {
		if (!(wb >= lo && wb <= hi) || pole_near(sp, wb, im, &im, &decay))
			return 0;
		double gb = wb - im;
		slope = wb != wa ? 1 - (gb - ga) / (wb - wa) : slope;   /* d Im lambda / dW */
		if (gb == 0 || fabs(gb - ga) == 0)
			break;
		double next = wb - gb * (wb - wa) / (gb - ga);
		wa = wb, ga = gb, wb = next;
		if (fabs(wb - wa) <= CROSSING_TOL * fabs(wb))
			break;
	}
	if (!(wb >= lo && wb <= hi))
		return 0;
	*at = wb;
	*width = decay / fmax(fabs(1 - slope), MIN_SPEED_RATE);
	return 1;
}

typedef struct {                /* a growing list of speeds (rad/s) to sample */
	double *w;
	int n, cap;
} SpeedList;

static double *speed_room(Arena *arena, SpeedList *l, int more)
{
	if (l->n + more > l->cap) {
		int cap = 2 * (l->n + more);
		double *w = arena_alloc(arena, sizeof(double) * (size_t)cap);
		if (l->n)
			memcpy(w, l->w, sizeof(double) * (size_t)l->n);
		l->w = w;
		l->cap = cap;
	}
	return l->w + l->n;
}

/* 1 for a crossing not found before (seeds from neighbouring grid speeds meet at one), which
 * is then remembered. */
static int is_new(Speeds *sp, double at)
{
	for (int i = 0; i < sp->n_crossings; i++)
		if (fabs(sp->crossings[i] - at) <= CROSSING_SAME * fabs(at))
			return 0;
	SpeedList l = {sp->crossings, sp->n_crossings, sp->cap_crossings};
	*speed_room(sp->run->arena, &l, 1) = at;
	sp->crossings = l.w;
	sp->n_crossings = l.n + 1;
	sp->cap_crossings = l.cap;
	return 1;
}

/* The crossings seeded by the poles of the model at grid speed k (those between the
 * neighbouring grid speeds), each as the speeds that resolve it. */
static int add_crossings(Speeds *sp, Arena *scratch, const Model *m, int k, SpeedList *extra)
{
	const Vary *v = sp->vary;
	double lo = v->si[0], hi = v->si[v->n - 1];
	double near_lo = v->si[k > 0 ? k - 1 : 0], near_hi = v->si[k + 1 < v->n ? k + 1 : k];
	pn_mode *modes = arena_alloc(scratch, sizeof *modes * (size_t)(m->sys.nx + 1));
	int count;
	if (pn_modes(&m->sys, modes, &count))
		return -1;
	for (int i = 0; i < count; i++) {
		double at, width;
		if (!(modes[i].im > 0 && modes[i].im >= near_lo && modes[i].im <= near_hi))
			continue;
		if (crossing(sp, v->si[k], modes[i].im, lo, hi, &at, &width) && is_new(sp, at)) {
			double *room = speed_room(sp->run->arena, extra, PN_RESONANCE_POINTS);
			extra->n += pn_resonance_points(at, width, lo, hi, room);
		}
	}
	return 0;
}

typedef struct {
	double speed, theta[3];
} Sample;

static int by_speed(const void *pa, const void *pb)
{
	double a = ((const Sample *)pa)->speed, b = ((const Sample *)pb)->speed;
	return (a > b) - (a < b);
}

/* The block's speeds with their amplitudes, and the crossings' speeds evaluated now, sorted
 * into grid and theta (3 per speed); returns the count, or -1. */
static int all_samples(Speeds *sp, const double *theta_grid, const SpeedList *extra, double **grid, double **theta)
{
	const Vary *v = sp->vary;
	int n = v->n + extra->n;
	Sample *s = arena_alloc(sp->run->arena, sizeof *s * (size_t)n);
	for (int k = 0; k < v->n; k++) {
		s[k].speed = v->si[k];
		memcpy(s[k].theta, theta_grid + 3 * k, sizeof s[k].theta);
	}
	for (int k = 0; k < extra->n; k++) {
		s[v->n + k].speed = extra->w[k];
		if (theta_at(sp, extra->w[k], s[v->n + k].theta))
			return -1;
	}
	qsort(s, (size_t)n, sizeof *s, by_speed);
	*grid = arena_alloc(sp->run->arena, sizeof(double) * (size_t)n);
	*theta = arena_alloc(sp->run->arena, sizeof(double) * 3 * (size_t)n);
	for (int k = 0; k < n; k++) {
		(*grid)[k] = s[k].speed;
		memcpy(*theta + 3 * k, s[k].theta, sizeof s[k].theta);
	}
	return n;
}

typedef struct {
	double worst[3], at[3];      /* rad; the speed in SI */
	int where[3];                /* PN_EXTREMUM_* */
	int n_extra;                 /* speeds added to resolve the crossings */
} Worst;

/* The block's speeds (their amplitudes into the CSV), then the worst speed per axis. */
static int harmonic_worst(Run *run, const Job *job, const Vary *vary, Worst *w)
{
	Speeds sp = {run, job, vary, unit_of(vary), NULL, 0, 0};
	double *theta_grid = arena_alloc(run->arena, sizeof(double) * 3 * (size_t)vary->n);
	SpeedList extra = {0};
	Arena scratch;
	arena_init(&scratch);
	for (int k = 0; k < vary->n; k++) {
		Netlist net;
		Model m;
		Response r = {0};
		double *theta = theta_grid + 3 * k;
		int status = compile_step(run, &scratch, vary, k, &net, &m);
		if (!status) {
			status = open_response(&scratch, run->diag, job, &m, &r) || harmonic(run->diag, &r, job, vary->si[k], theta) ||
			         add_crossings(&sp, &scratch, &m, k, &extra);
			pn_fr_destroy(r.fr);
			model_free(&m);
		}
		arena_free(&scratch);
		if (status)
			return -1;
		fprintf(run->csv.fp, "%.12e,%.12e,%.12e,%.12e\n", vary->declared[k], theta[0], theta[1], theta[2]);
	}
	double *grid, *theta, work[3];
	int n = all_samples(&sp, theta_grid, &extra, &grid, &theta);
	if (n < 0)
		return -1;
	/* speeds are not all positive (a sweep may start at rest): refine on W itself */
	pn_extremum_opts o = {3, 0, EXTREMUM_XTOL, EXTREMUM_MAX_EVALS};
	int status = pn_extremum_max(theta_at, &sp, &o, n, grid, theta, work, w->at, w->worst, w->where);
	if (status > 0 || status == PN_EARG)
		diag_error(run->diag, &job->block->name_loc, "analysis '%s': the worst wheel speed: %s", job->name, pn_strerror(status));
	w->n_extra = extra.n;
	return status ? -1 : 0;
}

static int run_harmonic(Run *run, const Job *job, const Netlist *first)
{
	Vary vary;
	Worst w;
	if (first->n_uncertain)   /* the ranges are the pointing blocks' (cli_pointing_robust.c) */
		diag_warning(run->diag, &job->block->name_loc, "analysis '%s': the harmonic response analyses the nominal "
		             "model (its %d uncertain params at their nominal values)", job->name, first->n_uncertain);
	if (vary_of(run, job, first, &vary) < 0 || open_csv(run, job, job->vary->param->name, "theta_x,theta_y,theta_z\n")
	    || harmonic_worst(run, job, &vary, &w))
		return EXIT_MODEL;
	if (run->opt->quiet)
		return 0;
	printf("harmonic '%s': fundamental of eq. 18 (Us %.4g kg*m, Ud %.4g kg*m^2, alpha_z %.3g), %d wheel speeds, "
	       "%d more resolving the crossings with modes\n",
	       job->name, job->Us, job->Ud, job->alpha_z, vary.n, w.n_extra);
	static const char axes[3] = {'x', 'y', 'z'};
	double unit = unit_of(&vary);
	for (int a = 0; a < 3; a++)
		printf("  axis %c: largest steady-state amplitude %.7g rad at %s = %.6g %s%s\n", axes[a], w.worst[a], vary.name,
		       w.at[a] / unit, vary.unit ? vary.unit : "(SI)",
		       w.where[a] == PN_EXTREMUM_LOWER_EDGE ? "  (the lowest speed)" : w.where[a] == PN_EXTREMUM_UPPER_EDGE ? "  (the highest speed)" : "");
	return 0;
}

static int run_block(Run *run, const Analysis *a, const Netlist *net)
{
	const Block *b = a->block;
	Job job;
	job_from(a, &job);
	memset(&run->fig, 0, sizeof run->fig);
	run->fig.title = b->name;
	run->fig.kind = "pointing";
	run->fig.n_panels = 1;
	run->fig.panels[0] = (PlotPanel){"frequency (Hz)", "sigma of d~ -> theta (rad per unit d~)", 1, 1, 0, 0, NULL};
	run->csv_open = 0;
	int status = !strcmp(b->keyword, "harmonic") ? run_harmonic(run, &job, net) : run_pointing(run, &job, net);
	if (status) {
		if (run->csv_open)
			outfile_abort(&run->csv);
		return status;
	}
	if (outfile_commit(&run->csv))
		return EXIT_MODEL;
	const char *plot = run->opt->quiet ? NULL : run->opt->plot ? run->opt->plot : job.plot;
	if (plot && strcmp(b->keyword, "harmonic") && plot_write_svg(&run->fig, plot))
		return EXIT_MODEL;
	return 0;
}

int cli_pointing_margins(Arena *arena, Diag *diag, const Analysis *a, const Model *m, double speed,
                         double margin[3], double at_hz[3], int where[3])
{
	Job job;
	Budget budget_of;
	job_from(a, &job);
	if (budget(arena, arena, diag, &job, m, speed, &budget_of))
		return -1;
	memcpy(margin, budget_of.margin, sizeof budget_of.margin);
	memcpy(at_hz, budget_of.at_hz, sizeof budget_of.at_hz);
	memcpy(where, budget_of.where, sizeof budget_of.where);
	return 0;
}

int cli_pointing_harmonic_worst(const Options *opt, Arena *arena, Diag *diag, const Netlist *net, const Analysis *a,
                                double worst[3], double at[3], int where[3])
{
	Job job;
	Vary vary;
	Worst w;
	Run run = {opt, arena, diag, {0}, 0, {0}};
	job_from(a, &job);
	if (vary_of(&run, &job, net, &vary) < 0 || open_csv(&run, &job, NULL, ""))
		return -1;
	int status = harmonic_worst(&run, &job, &vary, &w);
	outfile_abort(&run.csv);
	if (status)
		return -1;
	memcpy(worst, w.worst, sizeof w.worst);
	memcpy(at, w.at, sizeof w.at);
	memcpy(where, w.where, sizeof w.where);
	return 0;
}

int cli_pointing(const Options *opt, Arena *arena, Diag *diag)
{
	Netlist net;
	diag->uses_ranges = 1;   /* uncertain params are analysed over their ranges: no nominal warning */
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	if (analysis_name_outputs(arena, opt, &net))
		return EXIT_MODEL;
	Run run = {opt, arena, diag, {0}, 0, {0}};
	int found = 0;
	for (int pass = 0; pass < 2; pass++)   /* count, then run */
		for (int i = 0; i < net.n_analyses; i++) {
			const Analysis *a = &net.analyses[i];
			if (a->kind != AN_POINTING && a->kind != AN_HARMONIC)
				continue;
			if (opt->analysis && strcmp(opt->analysis, a->name))
				continue;
			if (!pass) {
				found++;
				continue;
			}
			if (found > 1 && (opt->output || opt->plot)) {
				diag_line(stderr, "portnet: error: -o and --plot name one file, and %s has %d analyses: use --analysis NAME",
				        opt->file, found);
				return EXIT_USAGE;
			}
			int status = run_block(&run, a, &net);
			if (status)
				return status;
		}
	if (!found) {
		if (opt->analysis)
			diag_line(stderr, "portnet: error: %s has no pointing or harmonic analysis '%s'", opt->file, opt->analysis);
		else
			diag_line(stderr, "portnet: error: %s has no pointing or harmonic analysis block", opt->file);
		return EXIT_MODEL;
	}
	return 0;
}
