/* emit_c_float.c — emit-c --type float (emit_c.h, docs/CODEGEN.md "Single precision"): the
 * pair's text rewritten token by token to single precision, the check that every number it
 * holds is a normal float, and the error of the float model against the double one, measured
 * when the pair is written.
 *
 * The rewrite works on the text emit_c.c writes for double, so that the two precisions share
 * every line of the emitter and of the templates: outside comments, string and character
 * literals, the keyword double becomes float and every floating constant becomes the nearest
 * float (0 below FLT_MIN), written with 9 significant digits (enough to read back the same float) and the f
 * suffix, so no arithmetic is promoted to double (tests/codegen compiles the result with
 * -Wdouble-promotion -Werror). Comments keep their text but for the word "doubles" (a count
 * of work elements). */
#include "emit_c.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the numbers must fit a float ---------------------------------------------------------- */

/* Finite and at most FLT_MAX in magnitude once rounded. A value below FLT_MIN (the fit's last
 * Chebyshev coefficients reach 5e-39) is written as 0: an absolute change of less than
 * 1.2e-38, where subnormals would cost more on some FPUs and say no more. */
static int fits(double v)
{
	return isfinite(v) && fabs(v) <= FLT_MAX;
}

static float as_float(double v)
{
	return fabs(v) < FLT_MIN ? 0.0f : (float)v;
}

static int all_fit(const double *v, long n, double *bad)
{
	for (long i = 0; i < n; i++)
		if (!fits(v[i])) {
			*bad = v[i];
			return 0;
		}
	return 1;
}

static int model_fits(const pn_ss *s, double *bad)
{
	return all_fit(s->A, (long)s->nx * s->nx, bad) && all_fit(s->B, (long)s->nx * s->nu, bad) &&
	       all_fit(s->C, (long)s->ny * s->nx, bad) && all_fit(s->D, (long)s->ny * s->nu, bad);
}

int emit_c_float_fits(const EmitC *e, const char **what, double *bad)
{
	*what = "the model's matrices";
	if (!model_fits(&e->model->sys, bad))
		return -1;
	for (int j = 0; j < e->n_params; j++) {
		const EmitParam *ep = &e->params[j];
		*what = "a runtime parameter's slope, value or range";
		double values[3] = {ep->nominal, ep->range[0], ep->range[1]};
		if (!model_fits(&ep->slope, bad) || !all_fit(values, 3, bad))
			return -1;
	}
	const EmitDiscrete *d = e->discrete;
	if (d) {
		*what = "the discrete model S";
		double ends[3] = {d->dt, d->param >= 0 ? d->fit.lo : 0, d->param >= 0 ? d->fit.hi : 0};
		if (!all_fit(d->S, (long)d->rows * d->cols, bad) || !all_fit(ends, 3, bad))
			return -1;
		*what = "the interpolation of S";
		if (d->param >= 0 && !all_fit(d->fit.coef, (long)d->fit.pieces * d->n_entries * (d->fit.degree + 1), bad))
			return -1;
	}
	return 0;
}

/* ---- the rewrite --------------------------------------------------------------------------- */

/* The constants of the templates that are no float: the balancing's bounds on a scaling
 * factor (2^+-498 in double), which in float become bounds well inside its range. */
static const struct {
	const char *as_double, *as_float;
} bounds[] = {{"1e150", "1e30f"}, {"1e-150", "1e-30f"}};

/* A floating constant (a pp-number with a '.' or an exponent, not hexadecimal) as a float. */
static int put_float_constant(FILE *out, const char *token, size_t n)
{
	char text[64], buf[64];
	if (n >= sizeof text)
		return -1;
	memcpy(text, token, n);
	text[n] = '\0';
	for (size_t i = 0; i < sizeof bounds / sizeof bounds[0]; i++)
		if (!strcmp(text, bounds[i].as_double)) {
			fputs(bounds[i].as_float, out);
			return 0;
		}
	double v = strtod(text, NULL);
	if (!fits(v))
		return -1;
	snprintf(buf, sizeof buf, "%.9g", (double)as_float(v));
	fprintf(out, "%s%sf", buf, strpbrk(buf, ".e") ? "" : ".0");
	return 0;
}

static size_t pp_number(const char *s, size_t i, size_t n, int *floating)
{
	size_t j = i;
	int hex = n - i > 1 && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X');
	*floating = 0;
	while (j < n) {
		char c = s[j];
		if ((c == 'e' || c == 'E') && !hex && j + 1 < n && (s[j + 1] == '+' || s[j + 1] == '-')) {
			*floating = 1;
			j += 2;
		} else if (isalnum((unsigned char)c) || c == '_' || c == '.') {
			*floating |= !hex && (c == '.' || c == 'e' || c == 'E');
			j++;
		} else
			break;
	}
	return j;
}

/* A comment's text, the word "doubles" as "floats" ("Doubles" as "Floats"). */
static void put_comment(FILE *out, const char *s, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		if (n - i >= 7 && (!strncmp(s + i, "doubles", 7) || !strncmp(s + i, "Doubles", 7)) &&
		    (i == 0 || !isalnum((unsigned char)s[i - 1])) && (n - i == 7 || !isalnum((unsigned char)s[i + 7]))) {
			fputs(s[i] == 'D' ? "Floats" : "floats", out);
			i += 6;
		} else
			fputc(s[i], out);
	}
}

/* A comment, string or character literal from s[i] (its opening), copied; returns its end. */
static size_t copy_literal(FILE *out, const char *s, size_t i, size_t n)
{
	size_t j = i + 1;
	if (s[i] == '/' && s[j] == '*') {
		for (j++; j + 1 < n && !(s[j] == '*' && s[j + 1] == '/'); j++)
			;
		j = j + 2 < n ? j + 2 : n;
		put_comment(out, s + i, j - i);
		return j;
	}
	if (s[i] == '/') {
		while (j < n && s[j] != '\n')
			j++;
		put_comment(out, s + i, j - i);
		return j;
	}
	while (j < n && s[j] != s[i])
		j += s[j] == '\\' ? 2 : 1;
	j = j + 1 < n ? j + 1 : n;
	fwrite(s + i, 1, j - i, out);
	return j;
}

int emit_c_float_rewrite(FILE *out, const char *s, size_t n)
{
	size_t i = 0;
	while (i < n) {
		char c = s[i];
		if ((c == '/' && i + 1 < n && (s[i + 1] == '*' || s[i + 1] == '/')) || c == '"' || c == '\'') {
			i = copy_literal(out, s, i, n);
		} else if (isalpha((unsigned char)c) || c == '_') {
			size_t j = i;
			while (j < n && (isalnum((unsigned char)s[j]) || s[j] == '_'))
				j++;
			if (j - i == 6 && !strncmp(s + i, "double", 6))
				fputs("float", out);
			else
				fwrite(s + i, 1, j - i, out);
			i = j;
		} else if (isdigit((unsigned char)c) || (c == '.' && i + 1 < n && isdigit((unsigned char)s[i + 1]))) {
			int floating;
			size_t j = pp_number(s, i, n, &floating);
			if (!floating)
				fwrite(s + i, 1, j - i, out);
			else if (put_float_constant(out, s + i, j - i))
				return -1;
			i = j;
		} else {
			fputc(c, out);
			i++;
		}
	}
	return 0;
}

/* ---- the error against double -------------------------------------------------------------- */

/* Input j at step k of the stated run. */
static double input_at(long k, int j)
{
	return sin(0.37 * (double)k + j);
}

/* S of NAME_step at the netlist's values as the float code forms it: the table rounded, or
 * the interpolation evaluated in float in the order of compiler/templates/step.c
 * (polynomials, fitted), from the rounded coefficients. */
static void float_S(const EmitC *e, float *Sf)
{
	const EmitDiscrete *d = e->discrete;
	long n = (long)d->rows * d->cols;
	if (d->param < 0) {
		for (long i = 0; i < n; i++)
			Sf[i] = as_float(d->S[i]);
		return;
	}
	float T[64], lo = as_float(d->fit.lo), hi = as_float(d->fit.hi), v = as_float(e->params[d->param].nominal);
	int degree = d->fit.degree < 63 ? d->fit.degree : 63, pieces = d->fit.pieces;
	float width = (hi - lo) / (float)pieces;
	int piece = (int)((v - lo) / width);
	if (piece > pieces - 1)
		piece = pieces - 1;
	float t = 2.0f * (v - (lo + (float)piece * width)) / width - 1.0f;
	T[0] = 1.0f;
	for (int k = 1; k <= degree; k++)
		T[k] = k == 1 ? t : 2.0f * t * T[k - 1] - T[k - 2];
	for (long i = 0; i < n; i++)
		Sf[i] = 0.0f;
	for (int entry = 0; entry < d->n_entries; entry++) {
		const double *c = d->fit.coef + ((long)piece * d->n_entries + entry) * (d->fit.degree + 1);
		float sum = 0.0f;
		for (int k = 0; k <= degree; k++)
			sum += as_float(c[k]) * T[k];
		Sf[d->entries[entry]] = sum;
	}
}

/* One step of the float code: next = S v, by rows for the sparse table, else by columns. */
static void float_product(const float *Sf, int rows, int cols, int sparse, const float *v, float *next)
{
	if (sparse) {
		for (int i = 0; i < rows; i++) {
			float sum = 0.0f;
			for (int j = 0; j < cols; j++)
				if (Sf[i + rows * j] != 0.0f)
					sum += Sf[i + rows * j] * v[j];
			next[i] = sum;
		}
		return;
	}
	for (int i = 0; i < rows; i++)
		next[i] = 0.0f;
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			next[i] += Sf[i + rows * j] * v[j];
}

/* The double code's step, for the reference. */
static void double_product(const double *S, int rows, int cols, const double *v, double *next)
{
	for (int i = 0; i < rows; i++)
		next[i] = 0;
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			next[i] += S[i + rows * j] * v[j];
}

void emit_c_float_measure(const EmitC *e, EmitFloatError *out)
{
	const EmitDiscrete *d = e->discrete;
	int nx = e->model->sys.nx, nu = e->model->sys.nu, ny = e->model->sys.ny;
	int rows = d->rows, cols = d->cols, sparse = emit_c_step_sparse(d);
	memset(out, 0, sizeof *out);
	out->steps = EMIT_C_FLOAT_STEPS;
	out->channel = -1;
	double *x = calloc((size_t)cols + 1, sizeof *x), *next = calloc((size_t)rows + 1, sizeof *next);
	double *err = calloc((size_t)ny + 1, sizeof *err), *size = calloc((size_t)ny + 1, sizeof *size);
	float *xf = calloc((size_t)cols + 1, sizeof *xf), *nextf = calloc((size_t)rows + 1, sizeof *nextf);
	float *Sf = calloc((size_t)rows * cols + 1, sizeof *Sf);
	if (!x || !next || !err || !size || !xf || !nextf || !Sf) {
		out->error = INFINITY;
		goto done;
	}
	float_S(e, Sf);
	for (long k = 0; k < EMIT_C_FLOAT_STEPS; k++) {
		for (int j = 0; j < nu; j++) {
			x[nx + j] = input_at(k, j);
			xf[nx + j] = (float)x[nx + j];
		}
		double_product(d->S, rows, cols, x, next);
		float_product(Sf, rows, cols, sparse, xf, nextf);
		for (int i = 0; i < ny; i++) {
			err[i] = fmax(err[i], fabs((double)nextf[nx + i] - next[nx + i]));
			size[i] = fmax(size[i], fabs(next[nx + i]));
		}
		for (int i = 0; i < nx; i++) {
			x[i] = next[i];
			xf[i] = nextf[i];
		}
	}
	for (int i = 0; i < ny; i++)
		if (size[i] > 0 && err[i] / size[i] > out->error) {
			out->error = err[i] / size[i];
			out->channel = i;
		}
	/* two significant digits, rounded up, so the figure stated is a bound on the run */
	if (out->error > 0 && isfinite(out->error)) {
		double q = pow(10, floor(log10(out->error)) - 1);
		out->stated = ceil(out->error / q) * q;
		if (out->stated < out->error)
			out->stated = nextafter(out->stated, INFINITY);
	} else
		out->stated = out->error;
done:
	free(x);
	free(next);
	free(err);
	free(size);
	free(xf);
	free(nextf);
	free(Sf);
}
