/* cli_pointing.c — `portnet pointing`: the relative pointing error budget of MODEL.md §10,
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
 * requirement to sigma_i over the grid, PASS when it is at least 1. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "escape.h"
#include "cli.h"
#include "plot.h"
#include "resolve.h"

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
	const char *vary_name;
	const Expr *vary_range;
	Loc vary_loc;
} Job;

/* ---- reading the block ------------------------------------------------------------------- */
static const Item *item(const Block *b, const char *name)
{
	for (int i = 0; i < b->n_items; i++)
		if (b->items[i]->kind == IT_FIELD && !strcmp(b->items[i]->name, name))
			return b->items[i];
	return NULL;
}

static int scalar_field(Arena *arena, Diag *diag, const Netlist *net, const Block *b, const char *name,
                        const char *unit, int required, double *out)
{
	const Item *it = item(b, name);
	if (!it) {
		if (required)
			diag_error(diag, &b->name_loc, "analysis '%s' needs '%s' (%s)", b->name, name, unit);
		return required ? -1 : 0;
	}
	Value v;
	if (resolve_eval(arena, diag, net, it->value, &v))
		return -1;
	Dim want = strcmp(unit, "1") ? units_dim(unit) : dim_none;
	char what[96];
	snprintf(what, sizeof what, "analysis '%s': %s", b->name, name);
	if (!value_is_scalar(&v)) {
		diag_error(diag, &it->value->loc, "%s must be a scalar", what);
		return -1;
	}
	if (value_check_dim(diag, &it->value->loc, what, &v, want, unit))
		return -1;
	*out = v.v[0];
	return 0;
}

static int name_field(Diag *diag, const Block *b, const char *name, int required, const char **out)
{
	const Item *it = item(b, name);
	if (!it) {
		if (required)
			diag_error(diag, &b->name_loc, "analysis '%s' needs '%s'", b->name, name);
		return required ? -1 : 0;
	}
	const Expr *e = it->value;
	if (e->kind == EX_STRING || (e->kind == EX_NAME && e->path->n == 1)) {
		*out = e->kind == EX_STRING ? e->text : e->path->names[0];
		return 0;
	}
	diag_error(diag, &e->loc, "analysis '%s': '%s' must be a name%s", b->name, name,
	           strcmp(name, "output") && strcmp(name, "plot") ? "" : " or a \"file\"");
	return -1;
}

/* freq = log(START, STOP, N) or lin(START, STOP, N), frequencies with a unit. */
static int freq_field(Arena *arena, Diag *diag, const Netlist *net, const Block *b, Job *job)
{
	const Item *it = item(b, "freq");
	if (!it) {
		diag_error(diag, &b->name_loc, "analysis '%s' needs 'freq = log(START, STOP, N)'", b->name);
		return -1;
	}
	const Expr *e = it->value;
	if (e->kind != EX_CALL || e->n != 3 || (strcmp(e->text, "log") && strcmp(e->text, "lin"))) {
		diag_error(diag, &e->loc, "analysis '%s': freq must be log(START, STOP, N) or lin(START, STOP, N)", b->name);
		return -1;
	}
	Value v[3];
	for (int i = 0; i < 3; i++)
		if (resolve_eval(arena, diag, net, e->a[i], &v[i]))
			return -1;
	Dim rate = units_dim("Hz");
	if (value_check_dim(diag, &e->a[0]->loc, "freq start", &v[0], rate, "Hz") ||
	    value_check_dim(diag, &e->a[1]->loc, "freq stop", &v[1], rate, "Hz"))
		return -1;
	job->f_start = v[0].v[0] / TWO_PI;
	job->f_stop = v[1].v[0] / TWO_PI;
	double n = v[2].v[0];
	job->log = !strcmp(e->text, "log");
	if (!(job->f_start > 0) || !(job->f_stop > job->f_start) || n < 2 || n > 100000 || n != floor(n)) {
		diag_error(diag, &e->loc, "analysis '%s': freq needs 0 < START < STOP and 2 <= N <= 100000 points", b->name);
		return -1;
	}
	job->n_freq = (int)n;
	return 0;
}

static int coefficients_field(Arena *arena, Diag *diag, const Netlist *net, const Block *b, Job *job)
{
	const Item *it = item(b, "coefficients");
	if (!it) {
		diag_error(diag, &b->name_loc, "analysis '%s' needs 'coefficients' (5 harmonic coefficients a, MODEL §13)", b->name);
		return -1;
	}
	Value v;
	if (resolve_eval(arena, diag, net, it->value, &v))
		return -1;
	if (v.rows * v.cols != 5) {
		diag_error(diag, &it->value->loc, "analysis '%s': coefficients needs 5 entries (dFx dFy dFz dTx dTy)", b->name);
		return -1;
	}
	for (int i = 0; i < 5; i++) {
		Dim want = i < 3 ? units_dim("kg*m") : units_dim("kg*m^2");
		if (v.v[i] != 0 && !dim_is_none(v.dim[i]) && !dim_equal(v.dim[i], want)) {
			diag_error(diag, &it->value->loc, "analysis '%s': coefficient %d expected %s", b->name, i + 1,
			           i < 3 ? "kg*m (g*cm)" : "kg*m^2 (g*cm^2)");
			return -1;
		}
		job->coef[i] = v.v[i];
	}
	return 0;
}

static int vary_item(Diag *diag, const Block *b, Job *job)
{
	for (int i = 0; i < b->n_items; i++) {
		const Item *it = b->items[i];
		if (it->kind != IT_QUALIFIED || strcmp(it->qualifier, "vary"))
			continue;
		if (it->value->kind != EX_RANGE) {
			diag_error(diag, &it->value->loc, "analysis '%s': vary needs START : STEP : STOP", b->name);
			return -1;
		}
		job->vary_name = it->name;
		job->vary_range = it->value;
		job->vary_loc = it->name_loc;
	}
	return 0;
}

/* Every item of the block must be one this kind reads: a misspelt field is not ignored. */
static int known_items(Diag *diag, const Block *b, int harmonic)
{
	static const char *const pointing[] = {"from", "to", "freq", "coefficients", "normalisation", "t_delta",
	                                       "eps_max", "speed", "output", "plot"};
	static const char *const harmonic_fields[] = {"from", "to", "Us", "Ud", "alpha_z", "output", "plot"};
	const char *const *names = harmonic ? harmonic_fields : pointing;
	int n = harmonic ? 7 : 10, status = 0;
	for (int i = 0; i < b->n_items; i++) {
		const Item *it = b->items[i];
		if (it->kind == IT_QUALIFIED && !strcmp(it->qualifier, "vary"))
			continue;
		int known = 0;
		for (int k = 0; it->kind == IT_FIELD && k < n; k++)
			known |= !strcmp(it->name, names[k]);
		if (known)
			continue;
		const Loc *loc = it->kind == IT_BLOCK ? &it->block->keyword_loc : &it->name_loc;
		const char *name = it->kind == IT_BLOCK ? it->block->keyword : it->name;
		const char *near = diag_nearest(name, names, n);
		diag_error(diag, loc, "%s analysis '%s' has no field '%s'%s%s%s", b->keyword, b->name, name,
		           near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
		status = -1;
	}
	return status;
}

static int read_job(Arena *arena, Diag *diag, const Netlist *net, const Block *b, Job *job)
{
	memset(job, 0, sizeof *job);
	job->block = b;
	job->name = b->name;
	int harmonic = !strcmp(b->keyword, "harmonic");
	if (known_items(diag, b, harmonic))
		return -1;
	const char *norm = NULL;
	int status = name_field(diag, b, "from", 1, &job->from) | name_field(diag, b, "to", 1, &job->to) |
	             name_field(diag, b, "output", 0, &job->output) | name_field(diag, b, "plot", 0, &job->plot) |
	             vary_item(diag, b, job);
	if (harmonic) {
		job->alpha_z = 0.2;   /* MODEL §7 */
		status |= scalar_field(arena, diag, net, b, "Us", "kg*m", 1, &job->Us) |
		          scalar_field(arena, diag, net, b, "Ud", "kg*m^2", 1, &job->Ud) |
		          scalar_field(arena, diag, net, b, "alpha_z", "1", 0, &job->alpha_z);
		if (!status && !job->vary_name) {
			diag_error(diag, &b->name_loc, "analysis '%s' needs 'vary SPEED = START : STEP : STOP' (the wheel speeds)", b->name);
			status = -1;
		}
		return status ? -1 : 0;
	}
	job->t_delta = 0.1;
	status |= freq_field(arena, diag, net, b, job) | coefficients_field(arena, diag, net, b, job) |
	          scalar_field(arena, diag, net, b, "t_delta", "s", 0, &job->t_delta) |
	          scalar_field(arena, diag, net, b, "eps_max", "rad", 1, &job->eps_max) |
	          name_field(diag, b, "normalisation", 1, &norm);
	job->has_speed = item(b, "speed") != NULL;
	status |= scalar_field(arena, diag, net, b, "speed", "rad/s", 0, &job->speed);
	if (!status && strcmp(norm, "fixed") && strcmp(norm, "envelope")) {
		diag_error(diag, &item(b, "normalisation")->value->loc, "analysis '%s': normalisation is 'fixed' or 'envelope', not '%s'",
		           b->name, norm);
		status = -1;
	}
	if (!status)
		job->envelope = !strcmp(norm, "envelope");
	if (!status && !job->envelope && !job->has_speed && !job->vary_name) {
		diag_error(diag, &b->name_loc, "analysis '%s': the fixed normalisation needs the wheel speed: 'speed = Omega;' or a 'vary'", b->name);
		status = -1;
	}
	return status ? -1 : 0;
}

int cli_pointing_check_block(Arena *arena, Diag *diag, const Netlist *net, const Block *b)
{
	Job job;
	return read_job(arena, diag, net, b, &job);
}

/* ---- numbers ------------------------------------------------------------------------------ */
/* |W_RPE(j w)| of eq. 21: t s (t s + sqrt 12) / ((t s)^2 + 6 t s + 12). */
double cli_pointing_rpe_gain(double t_delta, double w)
{
	double x = t_delta * w;   /* t s = j x */
	double num = x * sqrt(x * x + 12);
	double re = 12 - x * x, im = 6 * x;
	return num / sqrt(re * re + im * im);
}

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
typedef struct {
	double margin[3], at_hz[3];
	double *hz, *sigma, *req;   /* n, 3n (axis-major per point), n */
} Budget;

static int budget(Arena *arena, Diag *diag, const Job *job, const Model *m, double speed, Budget *b)
{
	Response r = {0};
	if (open_response(arena, diag, job, m, &r))
		return -1;
	int n = job->n_freq;
	b->hz = arena_alloc(arena, sizeof(double) * (size_t)n);
	b->sigma = arena_alloc(arena, sizeof(double) * 3 * (size_t)n);
	b->req = arena_alloc(arena, sizeof(double) * (size_t)n);
	for (int a = 0; a < 3; a++)
		b->margin[a] = INFINITY;
	int status = 0;
	for (int k = 0; k < n && !status; k++) {
		double t = n == 1 ? 0 : (double)k / (n - 1);
		double hz = job->log ? job->f_start * pow(job->f_stop / job->f_start, t)
		                     : job->f_start + t * (job->f_stop - job->f_start);
		double w = TWO_PI * hz, rate = job->envelope ? w : speed;
		b->hz[k] = hz;
		b->req[k] = job->eps_max / cli_pointing_rpe_gain(job->t_delta, w);
		if ((status = evaluate(diag, &r, w)))
			break;
		for (int a = 0; a < 3; a++) {
			double s2 = 0;
			for (int j = 0; j < 5; j++) {
				double re, im, scale = job->coef[j] * rate * rate;
				entry(&r, a, j, &re, &im);
				s2 += scale * scale * (re * re + im * im);
			}
			double sigma = sqrt(s2);
			b->sigma[3 * k + a] = sigma;
			if (b->req[k] / sigma < b->margin[a]) {
				b->margin[a] = b->req[k] / sigma;
				b->at_hz[a] = hz;
			}
		}
	}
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
		/* a minimum on the grid's first or last point may lie beyond it: say so */
		int edge = b->at_hz[a] == job->f_start || b->at_hz[a] == b->hz[job->n_freq - 1];
		printf("  axis %c: margin %10.4g at %10.5g Hz  %s%s\n", axes[a], b->margin[a], b->at_hz[a],
		       b->margin[a] >= 1 ? "PASS" : "FAIL", edge ? "  (at the edge of the grid: widen freq)" : "");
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

static int compile_step(Run *run, const Vary *vary, int k, Netlist *net, Model *m)
{
	return analysis_compile_step(run->arena, run->diag, run->opt->file, run->opt, vary, k, net, m);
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
	if (!job->vary_name)
		return 0;
	const Expr *r = job->vary_range;
	/* the range's parts as command-line text would be: evaluate each, write it in SI */
	Value v[3];
	for (int i = 0; i < 3; i++)
		if (resolve_eval(run->arena, run->diag, net, r->a[i], &v[i]))
			return -1;
	const char *spec = arena_printf(run->arena, "%s=%.17g rad/s:%.17g rad/s:%.17g rad/s", job->vary_name, v[0].v[0],
	                                v[1].v[0], v[2].v[0]);
	return cli_parse_vary(run->arena, run->diag, net, spec, vary) ? -1 : 1;
}

static int run_pointing(Run *run, const Job *job, const Netlist *first)
{
	Vary vary;
	int varied = vary_of(run, job, first, &vary);
	if (varied < 0)
		return EXIT_MODEL;
	int n = varied ? vary.n : 1;
	for (int k = 0; k < n; k++) {
		Netlist net;
		Model m;
		if (compile_step(run, varied ? &vary : NULL, k, &net, &m))
			return EXIT_MODEL;
		double speed = varied ? vary.si[k] : job->speed;
		Budget b;
		int status = budget(run->arena, run->diag, job, &m, speed, &b);
		model_free(&m);
		if (status || (k == 0 && open_csv(run, job, varied ? vary.name : NULL, "freq_hz,sigma_x,sigma_y,sigma_z,requirement\n")))
			return EXIT_MODEL;
		const char *step = varied ? arena_printf(run->arena, "%s = %.6g %s", vary.name, vary.declared[k], vary.unit ? vary.unit : "(SI)") : "";
		print_budget(job, &b, step);
		for (int i = 0; i < job->n_freq; i++) {
			if (varied)
				fprintf(run->csv.fp, "%.12e,", vary.declared[k]);
			fprintf(run->csv.fp, "%.12e,%.12e,%.12e,%.12e,%.12e\n", b.hz[i], b.sigma[3 * i], b.sigma[3 * i + 1],
			        b.sigma[3 * i + 2], b.req[i]);
		}
		static const char *const names[3] = {"x", "y", "z"};
		for (int a = 0; a < 3; a++)
			plot_add_curve(run->arena, &run->fig.panels[0],
			               &(PlotCurve){arena_printf(run->arena, "sigma %s%s%s", names[a], step[0] ? ", " : "", step),
			                            job->n_freq, b.hz, b.sigma + a, 3, k * 3 + a, 0, 0});
		if (k == n - 1)
			plot_add_curve(run->arena, &run->fig.panels[0],
			               &(PlotCurve){"requirement eps_max / |W_RPE|", job->n_freq, b.hz, b.req, 1, 3 * n, 0, 1});
	}
	return 0;   /* a FAIL is a result, not an error: the exit status stays 0 */
}

static int run_harmonic(Run *run, const Job *job, const Netlist *first)
{
	Vary vary;
	if (vary_of(run, job, first, &vary) < 0 || open_csv(run, job, job->vary_name, "theta_x,theta_y,theta_z\n"))
		return EXIT_MODEL;
	double worst[3] = {0}, at[3] = {0};
	for (int k = 0; k < vary.n; k++) {
		Netlist net;
		Model m;
		Response r = {0};
		double theta[3];
		if (compile_step(run, &vary, k, &net, &m))
			return EXIT_MODEL;
		int status = open_response(run->arena, run->diag, job, &m, &r) || harmonic(run->diag, &r, job, vary.si[k], theta);
		pn_fr_destroy(r.fr);
		model_free(&m);
		if (status)
			return EXIT_MODEL;
		fprintf(run->csv.fp, "%.12e,%.12e,%.12e,%.12e\n", vary.declared[k], theta[0], theta[1], theta[2]);
		for (int a = 0; a < 3; a++)
			if (theta[a] > worst[a]) {
				worst[a] = theta[a];
				at[a] = vary.declared[k];
			}
	}
	printf("harmonic '%s': fundamental of eq. 18 (Us %.4g kg*m, Ud %.4g kg*m^2, alpha_z %.3g), %d wheel speeds\n",
	       job->name, job->Us, job->Ud, job->alpha_z, vary.n);
	static const char axes[3] = {'x', 'y', 'z'};
	for (int a = 0; a < 3; a++)
		printf("  axis %c: largest steady-state amplitude %.4g rad at %s = %.6g %s\n", axes[a], worst[a], vary.name, at[a],
		       vary.unit ? vary.unit : "(SI)");
	return 0;
}

static int run_block(Run *run, const Block *b, const Netlist *net)
{
	Job job;
	if (read_job(run->arena, run->diag, net, b, &job))
		return EXIT_MODEL;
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
	const char *plot = run->opt->plot ? run->opt->plot : job.plot;
	if (plot && strcmp(b->keyword, "harmonic") && plot_write_svg(&run->fig, plot))
		return EXIT_MODEL;
	return 0;
}

int cli_pointing(const Options *opt, Arena *arena, Diag *diag)
{
	Netlist net;
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	Run run = {opt, arena, diag, {0}, 0, {0}};
	int found = 0;
	for (int pass = 0; pass < 2; pass++)   /* count, then run */
		for (int i = 0; i < net.n_analyses; i++) {
			const Block *b = net.analyses[i];
			if (strcmp(b->keyword, "pointing") && strcmp(b->keyword, "harmonic"))
				continue;
			if (opt->analysis && strcmp(opt->analysis, b->name))
				continue;
			if (!pass) {
				found++;
				continue;
			}
			if (found > 1 && (opt->output || opt->plot)) {
				fprintf(stderr, "portnet: error: -o and --plot name one file, and %s has %d analyses: use --analysis NAME\n",
				        opt->file, found);
				return EXIT_USAGE;
			}
			int status = run_block(&run, b, &net);
			if (status)
				return status;
		}
	if (!found) {
		if (opt->analysis)
			fprintf(stderr, "portnet: error: %s has no pointing or harmonic analysis '%s'\n", opt->file, opt->analysis);
		else
			fprintf(stderr, "portnet: error: %s has no pointing or harmonic analysis block\n", opt->file);
		return EXIT_MODEL;
	}
	return 0;
}
