/* emit_c_discrete.c — the numbers of emit-c --dt (emit_c.h): the discrete model
 * S = [Ad Bd; Cd Dd] at the netlist's values, and with a live runtime parameter (a wheel
 * speed) its piecewise Chebyshev interpolation over the declared range, with the error of
 * the interpolation measured against fresh discretisations (docs/CODEGEN.md).
 *
 * The continuous model at a parameter value is built the way the generated code builds it,
 * M(p0) + (p - p0) M_p (emit_c.h), so that the fit interpolates exactly what
 * NAME_discretize would discretise. */
#include "emit_c.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
	const Model *model;
	const EmitParam *param;   /* the interpolated one, or NULL */
	double dt;
	DiscreteMethod method;
	pn_ss cont, disc;
	const int *entries;       /* for the fit: which entries of S it returns */
	int n_entries;
	double *S;                /* rows x cols work */
} Context;

/* The continuous model at value (only when ctx->param is set), then S, column-major. */
static int discrete_at(Context *ctx, double value, double *S)
{
	const pn_ss *s = &ctx->model->sys;
	const double *from[4] = {s->A, s->B, s->C, s->D};
	double *to[4] = {ctx->cont.A, ctx->cont.B, ctx->cont.C, ctx->cont.D};
	size_t size[4] = {(size_t)s->nx * s->nx, (size_t)s->nx * s->nu, (size_t)s->ny * s->nx, (size_t)s->ny * s->nu};
	for (int k = 0; k < 4; k++) {
		const double *slope[4] = {NULL, NULL, NULL, NULL};
		double w = 0;
		if (ctx->param) {
			const pn_ss *d = &ctx->param->slope;
			slope[0] = d->A, slope[1] = d->B, slope[2] = d->C, slope[3] = d->D;
			w = value - ctx->param->nominal;
		}
		for (size_t i = 0; i < size[k]; i++)   /* as the generated code: 1 * M0, then + w M_p */
			to[k][i] = w != 0 && slope[k] ? from[k][i] + w * slope[k][i] : from[k][i];
	}
	int status = discrete_model(&ctx->cont, ctx->dt, ctx->method, &ctx->disc);
	if (status)
		return status;
	int nx = s->nx, nu = s->nu, ny = s->ny, cols = nx + nu;
	for (int i = 0; i < nx + ny; i++)
		for (int j = 0; j < cols; j++) {
			int x = i < nx, in_x = j < nx, r = x ? i : i - nx, c = in_x ? j : j - nx;
			const double *M = x ? (in_x ? ctx->disc.A : ctx->disc.B) : (in_x ? ctx->disc.C : ctx->disc.D);
			int ld = x ? nx : ny;
			S[i + (nx + ny) * j] = M[r + ld * c];
		}
	return 0;
}

static int fit_values(void *context, double t, double *values)
{
	Context *ctx = context;
	int status = discrete_at(ctx, t, ctx->S);
	for (int e = 0; e < ctx->n_entries && !status; e++)
		values[e] = ctx->S[ctx->entries[e]];
	return status;
}

/* Which block of S (0 Ad, 1 Bd, 2 Cd, 3 Dd) entry e (column-major, rows rows) is in. */
static int block_of(int e, int nx, int rows)
{
	return 2 * (e % rows >= nx) + (e / rows >= nx);
}

/* The fit against fresh discretisations at 2 (degree + 1) + 1 equally spaced points of each
 * piece, ends included: the largest error relative to the largest entry of its block there. */
static int fit_error(Context *ctx, EmitDiscrete *d, double *fitted)
{
	int rows = d->rows, cols = d->cols, nx = ctx->model->sys.nx, per = 2 * (d->fit.degree + 1) + 1;
	double width = (d->fit.hi - d->fit.lo) / d->fit.pieces;
	d->fit_error = 0;
	d->fit_points = 0;
	for (int piece = 0; piece < d->fit.pieces; piece++)
		for (int i = 0; i < per; i++) {
			double t = d->fit.lo + width * (piece + i / (double)(per - 1));
			if (discrete_at(ctx, t, ctx->S))
				return -1;
			chebyshev_eval(&d->fit, t, fitted);
			double scale[4] = {0, 0, 0, 0}, err[4] = {0, 0, 0, 0};
			for (int e = 0; e < rows * cols; e++)
				scale[block_of(e, nx, rows)] = fmax(scale[block_of(e, nx, rows)], fabs(ctx->S[e]));
			for (int e = 0, k = 0; e < rows * cols; e++) {
				double got = k < d->n_entries && d->entries[k] == e ? fitted[k++] : 0;
				int b = block_of(e, nx, rows);
				err[b] = fmax(err[b], fabs(got - ctx->S[e]));
			}
			for (int b = 0; b < 4; b++)
				if (scale[b] > 0 && err[b] / scale[b] > d->fit_error) {
					d->fit_error = err[b] / scale[b];
					d->fit_at = t;
				}
			d->fit_points++;
		}
	return 0;
}

/* The entries of S nonzero at some of nine points spread over [lo, hi]. */
static int pattern(Context *ctx, EmitDiscrete *d)
{
	int n = d->rows * d->cols;
	char *used = calloc((size_t)n + 1, 1);
	d->entries = malloc(sizeof *d->entries * (size_t)(n + 1));
	if (!used || !d->entries) {
		free(used);
		return -1;
	}
	for (int i = 0; i <= 8; i++) {
		if (discrete_at(ctx, d->fit.lo + (d->fit.hi - d->fit.lo) * i / 8, ctx->S)) {
			free(used);
			return -1;
		}
		for (int e = 0; e < n; e++)
			used[e] |= ctx->S[e] != 0;
	}
	d->n_entries = 0;
	for (int e = 0; e < n; e++)
		if (used[e])
			d->entries[d->n_entries++] = e;
	free(used);
	return 0;
}

/* Pieces 1, 2, 4, ... of degree 4 to 16: the first (fewest pieces, then lowest degree)
 * within EMIT_C_FIT_TOL. A degree is tried only where a lower one came within 1e4 of the
 * target, so that most of the search costs a few discretisations. */
static int fit(Context *ctx, EmitDiscrete *d, const char **why)
{
	ctx->entries = d->entries;
	ctx->n_entries = d->n_entries;
	d->fit.m = d->n_entries;
	for (int pieces = 1; pieces <= 64; pieces *= 2)
		for (int degree = 6; degree <= 16; degree += 2) {
			size_t n = (size_t)pieces * (size_t)d->n_entries * (size_t)(degree + 1);
			double *coef = malloc(sizeof *coef * n + 1);
			double *values = malloc(sizeof *values * (size_t)d->n_entries * (size_t)(degree + 1) + 1);
			double *fitted = malloc(sizeof *fitted * (size_t)d->n_entries + 1);
			d->fit.pieces = pieces;
			d->fit.degree = degree;
			d->fit.coef = coef;
			int status = !coef || !values || !fitted || chebyshev_fit(fit_values, ctx, &d->fit, values) ||
			             fit_error(ctx, d, fitted);
			free(values);
			free(fitted);
			if (!status && d->fit_error <= EMIT_C_FIT_TOL)
				return 0;
			free(coef);
			d->fit.coef = NULL;
			if (status) {
				*why = "the discretisation failed inside the range";
				return -1;
			}
		}
	*why = "no piecewise Chebyshev interpolation of up to 64 pieces of degree 16 reaches 1e-12";
	return -1;
}

int emit_c_discrete_build(const Model *m, const EmitParam *eps, int k, int param, double lo, double hi,
                          double dt, DiscreteMethod method, EmitDiscrete *d, const char **why)
{
	const pn_ss *s = &m->sys;
	memset(d, 0, sizeof *d);
	d->dt = dt;
	d->method = method;
	d->rows = s->nx + s->ny;
	d->cols = s->nx + s->nu;
	d->param = param;
	Context ctx = {m, NULL, dt, method, {0}, {0}, NULL, 0, NULL};
	(void)k;
	d->S = malloc(sizeof *d->S * (size_t)d->rows * (size_t)d->cols + 1);
	ctx.S = malloc(sizeof *ctx.S * (size_t)d->rows * (size_t)d->cols + 1);
	*why = "out of memory";
	int status = -1;
	if (!d->S || !ctx.S || pn_ss_create(&ctx.cont, s->nx, s->nu, s->ny) || pn_ss_create(&ctx.disc, s->nx, s->nu, s->ny))
		goto out;
	*why = method == DISCRETE_TUSTIN ? "I - A dt/2 is singular or the result is not finite"
	                                 : "the exponential is not finite";
	if (discrete_at(&ctx, 0, d->S))
		goto out;
	if (method == DISCRETE_ZOH &&
	    discrete_zoh_check(&ctx.cont, dt, &ctx.disc, &d->check_balanced, &d->check_ad, &d->check_bd))
		goto out;
	status = 0;
	if (param >= 0) {
		ctx.param = &eps[param];
		d->fit.lo = lo;
		d->fit.hi = hi;
		*why = "the discretisation failed inside the range";
		status = pattern(&ctx, d) || fit(&ctx, d, why) ? -1 : 0;
	}
out:
	free(ctx.S);
	pn_ss_destroy(&ctx.cont);
	pn_ss_destroy(&ctx.disc);
	if (status)
		emit_c_discrete_free(d);
	return status;
}

void emit_c_discrete_free(EmitDiscrete *d)
{
	free(d->S);
	free(d->entries);
	free(d->fit.coef);
	d->S = NULL;
	d->entries = NULL;
	d->fit.coef = NULL;
}

/* Above this share of nonzeros the fixed S of the discrete model is stored dense (the
 * products vectorise, no index is loaded); below it by rows (docs/CODEGEN.md, "Speed"). */
#define DENSE_SHARE 0.5

int emit_c_step_sparse(const EmitDiscrete *d)
{
	long n = (long)d->rows * d->cols, nonzeros = 0;
	for (long i = 0; i < n; i++)
		nonzeros += d->S[i] != 0;
	return d->param < 0 && nonzeros < DENSE_SHARE * n;
}
