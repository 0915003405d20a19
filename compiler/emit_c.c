/* emit_c.c — the C emitter (emit_c.h): NAME.h declares the model's sizes, parameters and
 * functions and documents their accuracy; NAME.c holds the nonzeros as const tables (one
 * entry per line, named by its row and column signals, so a change to the model reads as a
 * diff of entries) followed by evaluation code that is the same for every model
 * (compiler/templates/evaluation.c, embedded at build time).
 *
 * Numbers that are data are printed with %.17g, which reads back to the same double, so the
 * emitted model is the compiler's bit for bit; numbers in comments use %.15g. Text from the
 * netlist or the command line goes into comments and string literals only through escape.h;
 * identifiers are the checked NAME and runtime params, and group names (lexer words). */
#include "emit_c.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "escape.h"

/* ---- identifiers ------------------------------------------------------------------------- */

static const char *const reserved_words[] = {
	/* C99 */
	"auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
	"enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
	"restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch",
	"typedef", "union", "unsigned", "void", "volatile", "while",
	/* C++ (the header is included from C++) */
	"alignas", "alignof", "and", "and_eq", "asm", "bitand", "bitor", "bool", "catch",
	"char16_t", "char32_t", "class", "compl", "concept", "constexpr", "const_cast",
	"decltype", "delete", "dynamic_cast", "explicit", "export", "false", "friend",
	"mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr", "operator", "or",
	"or_eq", "private", "protected", "public", "reinterpret_cast", "requires",
	"static_assert", "static_cast", "template", "this", "thread_local", "throw", "true",
	"try", "typeid", "typename", "using", "virtual", "wchar_t", "xor", "xor_eq",
};

int emit_c_valid_identifier(const char *name)
{
	if (!isalpha((unsigned char)name[0]))
		return -1;
	for (const char *c = name; *c; c++)
		if (!isalnum((unsigned char)*c) && *c != '_')
			return -1;
	for (size_t i = 0; i < sizeof reserved_words / sizeof reserved_words[0]; i++)
		if (!strcmp(name, reserved_words[i]))
			return -1;
	return 0;
}

/* ---- affinity ---------------------------------------------------------------------------- */

typedef struct {
	double *v;
	int n;
} Span;

/* The four matrices of a model as flat spans, in the order A, B, C, D. */
static void spans_of(const pn_ss *s, Span out[4])
{
	out[0] = (Span){s->A, s->nx * s->nx};
	out[1] = (Span){s->B, s->nx * s->nu};
	out[2] = (Span){s->C, s->ny * s->nx};
	out[3] = (Span){s->D, s->ny * s->nu};
}

static double largest(const Span *s)
{
	double m = 0;
	for (int i = 0; i < s->n; i++)
		m = fmax(m, fabs(s->v[i]));
	return m;
}

const double emit_c_sample_fractions[EMIT_C_SAMPLES] = {0, 0.2, 0.5, 0.7, 1};

static int same_size(const pn_ss *a, const pn_ss *b)
{
	return a->nx == b->nx && a->nu == b->nu && a->ny == b->ny;
}

int emit_c_slope(const pn_ss *nominal, const pn_ss *lo, const pn_ss *hi, double p_lo, double p_hi,
                 pn_ss *slope)
{
	memset(slope, 0, sizeof *slope);
	if (!same_size(lo, nominal) || !same_size(hi, nominal) ||
	    pn_ss_create(slope, nominal->nx, nominal->nu, nominal->ny))
		return -1;
	Span l[4], h[4], d[4];
	spans_of(lo, l);
	spans_of(hi, h);
	spans_of(slope, d);
	for (int k = 0; k < 4; k++)
		for (int i = 0; i < d[k].n; i++)
			d[k].v[i] = (h[k].v[i] - l[k].v[i]) / (p_hi - p_lo);
	return 0;
}

/* M_ij at a point minus what the generated code gives there. */
static double departure(const Span *nominal, const Span *at, int k, int i, const EmitParam *params,
                        int n_params, const double *values)
{
	double predicted = nominal[k].v[i];
	for (int j = 0; j < n_params; j++) {
		Span s[4];
		spans_of(&params[j].slope, s);
		predicted += (values[j] - params[j].nominal) * s[k].v[i];
	}
	return at[k].v[i] - predicted;
}

/* One entry over every point: its departure, magnitude and noise, into *out when it is the
 * worst so far. */
static void check_entry(const Span *nominal, Span (*at)[4], int k, int i, double cap, const EmitParam *params,
                        int n_params, const EmitPoint *points, int n_points, EmitAffinity *out)
{
	double deviation = 0, scale = fabs(nominal[k].v[i]), noise = 0, dep[EMIT_C_MAX_POINTS];
	int worst_at = -1;
	for (int q = 0; q < n_points; q++) {
		dep[q] = departure(nominal, at[q], k, i, params, n_params, points[q].values);
		scale = fmax(scale, fabs(at[q][k].v[i]));
		if (fabs(dep[q]) > deviation || worst_at < 0) {
			deviation = fmax(deviation, fabs(dep[q]));
			worst_at = q;
		}
	}
	/* the second difference along a chain sample, probe, probe: anything smooth in p cancels
	 * to the square of the probe step, rounding does not */
	for (int q = 0; q < n_points; q++) {
		int t = points[q].twin, tt = t >= 0 ? points[t].twin : -1;
		if (tt >= 0)
			noise = fmax(noise, fabs(dep[q] - 2 * dep[t] + dep[tt]));
	}
	double allowance = EMIT_C_AFFINE_TOL * scale + EMIT_C_NOISE_FACTOR * fmin(noise, cap);
	double ratio = deviation == 0 ? 0 : allowance == 0 ? INFINITY : deviation / allowance;
	out->n_bad += ratio > 1;
	if (ratio > out->ratio || out->matrix < 0) {
		out->matrix = k;
		out->row = i;
		out->deviation = deviation;
		out->scale = scale;
		out->allowance = allowance;
		out->at = worst_at;
		out->ratio = ratio;
	}
}

int emit_c_affinity(const pn_ss *nominal, const EmitParam *params, int n_params,
                    const EmitPoint *points, int n_points, EmitAffinity *out)
{
	memset(out, 0, sizeof *out);
	out->matrix = -1;
	Span n[4], at[EMIT_C_MAX_POINTS][4];
	if (n_points > EMIT_C_MAX_POINTS)
		return -1;
	spans_of(nominal, n);
	for (int q = 0; q < n_points; q++) {
		if (!same_size(points[q].model, nominal))
			return -1;
		spans_of(points[q].model, at[q]);
	}
	for (int k = 0; k < 4; k++) {
		double top = largest(&n[k]);
		for (int q = 0; q < n_points; q++)
			top = fmax(top, largest(&at[q][k]));
		double cap = EMIT_C_NOISE_CAP * DBL_EPSILON * top;
		for (int i = 0; i < n[k].n; i++)
			check_entry(n, at, k, i, cap, params, n_params, points, n_points, out);
	}
	/* the flat index as row and column (all four matrices are column-major) */
	const int rows[4] = {nominal->nx, nominal->nx, nominal->ny, nominal->ny};
	if (out->matrix >= 0) {
		int r = rows[out->matrix];
		out->col = out->row / r;
		out->row = out->row % r;
	}
	return 0;
}

/* ---- text helpers ------------------------------------------------------------------------ */

static const char *upper(char *buf, size_t size, const char *name)
{
	size_t i = 0;
	for (; name[i] && i + 1 < size; i++)
		buf[i] = (char)toupper((unsigned char)name[i]);
	buf[i] = '\0';
	return buf;
}

/* What a code template's $-words stand for. */
typedef struct {
	const char *prefix;        /* $p: the symbol prefix, NAME */
	const char *upper;         /* $P: NAME in upper case */
	long stack;                /* $S: bytes of stack taken by NAME_discretize */
} Words;

static void put_template(FILE *fp, const char *text, const Words *w)
{
	for (const char *c = text; *c; c++) {
		if (c[0] == '$' && c[1] == 'p')
			fputs(w->prefix, fp);
		else if (c[0] == '$' && c[1] == 'P')
			fputs(w->upper, fp);
		else if (c[0] == '$' && c[1] == 'S')
			fprintf(fp, "%ld", w->stack);
		else {
			fputc(*c, fp);
			continue;
		}
		c++;
	}
}

static Words words_of(const EmitC *e, char *up, size_t size)
{
	const pn_ss *s = &e->model->sys;
	return (Words){e->name, upper(up, size, e->name), 7L * s->nx * (s->nx + s->nu) * (long)sizeof(double)};
}

/* A param's value in its declared unit, for comments: "30 Hz". */
static void put_declared(FILE *fp, const Param *p, double si)
{
	fprintf(fp, "%.15g", si / p->unit_scale);
	if (p->unit)
		fprintf(fp, " %s", p->unit);
}

/* An SI unit as an engineer writes it, for comments: "rad/s", "kg*m^2", "kg/(s^2*rad)". */
static const char *si_unit(Dim d, char *buf, size_t size)
{
	static const char *const base[DIM_N] = {"m", "kg", "s", "rad"};
	static const int order[DIM_N] = {DIM_KG, DIM_M, DIM_RAD, DIM_S};
	char part[2][96] = {"", ""};
	int count[2] = {0, 0};
	for (int k = 0; k < DIM_N; k++) {
		int h = d.half[order[k]], side = h < 0, e = h < 0 ? -h : h;
		if (!h)
			continue;
		size_t len = strlen(part[side]);
		char *at = part[side] + len;
		size_t room = sizeof part[side] - len;
		const char *sep = count[side]++ ? "*" : "";
		if (e == 2)
			snprintf(at, room, "%s%s", sep, base[order[k]]);
		else if (e % 2 == 0)
			snprintf(at, room, "%s%s^%d", sep, base[order[k]], e / 2);
		else
			snprintf(at, room, "%s%s^(%d/2)", sep, base[order[k]], e);
	}
	const char *num = count[0] ? part[0] : "1";
	if (!count[1])
		snprintf(buf, size, "%s", num);
	else
		snprintf(buf, size, count[1] > 1 ? "%s/(%s)" : "%s/%s", num, part[1]);
	return buf;
}

static int count_nonzeros(const double *v, int n)
{
	int count = 0;
	for (int i = 0; i < n; i++)
		count += v[i] != 0;
	return count;
}

typedef struct {
	int nonzeros[4];          /* A, B, C, D */
	int total;
} Counts;

static Counts counts_of(const pn_ss *s)
{
	Span sp[4];
	spans_of(s, sp);
	Counts c = {{0}, 0};
	for (int k = 0; k < 4; k++) {
		c.nonzeros[k] = count_nonzeros(sp[k].v, sp[k].n);
		c.total += c.nonzeros[k];
	}
	return c;
}

/* ---- the header -------------------------------------------------------------------------- */

static const char *const matrix_names[4] = {"A", "B", "C", "D"};

static void header_counts(FILE *fp, const EmitC *e)
{
	const pn_ss *s = &e->model->sys;
	Counts c = counts_of(s);
	int sizes[4] = {s->nx * s->nx, s->nx * s->nu, s->ny * s->nx, s->ny * s->nu};
	fprintf(fp, " * Nonzeros at the netlist's values:");
	for (int k = 0; k < 4; k++)
		fprintf(fp, " %s %d of %d%s", matrix_names[k], c.nonzeros[k], sizes[k], k < 3 ? "," : ".\n");
	fprintf(fp, " * %s_derivatives multiplies only these: %d multiply-adds", e->name, c.total);
	if (!e->n_params) {
		fprintf(fp, ".\n");
		return;
	}
	fprintf(fp, ", plus, for each runtime\n * parameter away from its netlist value, the nonzeros of its slope:");
	for (int j = 0; j < e->n_params; j++) {
		Counts d = counts_of(&e->params[j].slope);
		fprintf(fp, "%s %s %d (", j ? ";" : "", e->params[j].param->name, d.total);
		for (int k = 0, first = 1; k < 4; k++)
			if (d.nonzeros[k]) {
				fprintf(fp, "%s%s %d", first ? "" : ", ", matrix_names[k], d.nonzeros[k]);
				first = 0;
			}
		fprintf(fp, ")");
	}
	fprintf(fp, ".\n");
}

static void header_param(FILE *fp, const EmitParam *ep)
{
	char unit[64];
	const Param *p = ep->param;
	fprintf(fp, " *   %s (%s): netlist value %.17g (", p->name, si_unit(p->value.dim[0], unit, sizeof unit),
	        ep->nominal);
	put_declared(fp, p, ep->nominal);
	fprintf(fp, "),\n *     range ");
	put_declared(fp, p, ep->range[0]);
	fprintf(fp, " to ");
	put_declared(fp, p, ep->range[1]);
	fprintf(fp, "%s;\n *     the worst entry used %.1e of its allowance\n",
	        ep->range_given ? "" : " (the default: the netlist value -/+ 50 %)", ep->residual);
}

static int is_runtime(const EmitC *e, const Param *p)
{
	for (int j = 0; j < e->n_params; j++)
		if (e->params[j].param == p)
			return 1;
	return 0;
}

static void header_fixed_params(FILE *fp, const EmitC *e)
{
	int any = 0;
	for (int i = 0; i < e->net->n_params; i++) {
		const Param *p = &e->net->params[i];
		if (is_runtime(e, p))
			continue;
		if (!any)
			fprintf(fp, " * Parameters fixed when the code was generated (change with --param, regenerate):\n");
		any = 1;
		fprintf(fp, " *   %s = ", p->name);
		if (value_is_scalar(&p->value))
			put_declared(fp, p, p->value.v[0]);
		else
			fprintf(fp, "(a %dx%d matrix)", p->value.rows, p->value.cols);
		fprintf(fp, "\n");
	}
}

static void header_signals(FILE *fp, const char *what, const SignalGroup *g, int n)
{
	fprintf(fp, " * %s:", what);
	for (int i = 0; i < n; i++)
		fprintf(fp, "%s %s (%d)", i ? "," : "", g[i].name, g[i].count);
	fprintf(fp, "%s\n", n ? "" : " none");
}

static const char header_discretize_doc[] =
	" * $p_discretize(p, dt, Ad, Bd): the exact zero-order hold x[k+1] = Ad x[k] + Bd u[k],\n"
	" * Ad = e^(A dt), Bd = (integral over [0, dt] of e^(A s) ds) B, read off the exponential\n"
	" * of the augmented matrix M = [A B; 0 0] dt (Van Loan 1978). The exponential: an exact\n"
	" * power-of-two diagonal balancing (Parlett-Reinsch, as LAPACK dgebal without\n"
	" * permutations), scaling by 2^-s until the 1-norm is at most theta_13 = 5.37, the [13/13]\n"
	" * Pade approximant solved by Gaussian elimination with partial pivoting, and s squarings\n"
	" * (Higham, SIAM J. Matrix Anal. Appl. 26(4), 2005, Algorithm 2.3). The Pade truncation\n"
	" * error is a backward error of at most u = 2^-53 relative to ||M||; rounding in the\n"
	" * squarings is not bounded a priori. Measured against a long-double reference on the\n"
	" * paper's netlists (tests/codegen, docs/CODEGEN.md): [Ad Bd] within 10 u max(1, ||M||_1)\n"
	" * in the balanced coordinates (||M|| about 5e3 dt/s there), the exponential's own\n"
	" * conditioning; in the model's coordinates, relative to each matrix's largest entry, Ad\n"
	" * within 1e-14 and Bd within 5e-14 for dt up to 0.01 s; for dt of 1 s to 10 s, Ad within\n"
	" * 2e-11 and Bd, by then the small static deflection left once the bearing modes have\n"
	" * decayed (a difference of much larger terms), within 1e-8. Returns 0; -1 when dt is not\n"
	" * finite or a pointer is NULL; 1 when the result would not be finite (Ad, Bd untouched).\n"
	" * Stack: about 7 NX (NX + NU) doubles of work arrays ($S bytes here); no heap.\n";

static void header_comment(FILE *fp, const EmitC *e, const Words *w)
{
	const char *up = w->upper;
	const pn_ss *s = &e->model->sys;
	fprintf(fp, "/* %s.h — generated by portnet from ", e->name);
	escape_c_comment(fp, e->source);
	fprintf(fp, "; do not edit. Regenerate with\n *     ");
	escape_c_comment(fp, e->command);
	fprintf(fp, "\n *\n"
	            " * The netlist's linear model in SI units (angles in rad, frequencies in rad/s):\n"
	            " *     x' = A x + B u,    y = C x + D u,\n"
	            " * with %d states, %d inputs and %d outputs, named in %s_state_names etc.\n"
	            " * Matrices are column-major: A[i + %s_NX * j] is row i, column j of A.\n",
	        s->nx, s->nu, s->ny, e->name, up);
	header_signals(fp, "Inputs", e->model->inputs, e->model->n_inputs);
	header_signals(fp, "Outputs", e->model->outputs, e->model->n_outputs);
	fprintf(fp, " *\n");
	header_counts(fp, e);
	fprintf(fp, " *\n");
	if (e->n_params) {
		fprintf(fp, " * Runtime parameters (fields of %s_params, SI units) enter affinely:\n"
		            " *     M(p) = M(p0) + (p - p0) M_p    for M = A, B, C, D; p0 the netlist's value,\n"
		            " * so at p = p0 the matrices are portnet's bit for bit. M_p is the chord through\n"
		            " * portnet's models at the ends of p's range, %s_MIN_p to %s_MAX_p, and portnet\n"
		            " * checked at %d points across the range and at p0 that every entry lies on the line\n"
		            " * within %.0e of its own largest magnitude there plus %.0f times the rounding noise\n"
		            " * measured in that entry%s. Outside the range nothing is promised.\n",
		        e->name, w->upper, w->upper, EMIT_C_SAMPLES, EMIT_C_AFFINE_TOL, EMIT_C_NOISE_FACTOR,
		        e->n_params > 1 ? ",\n * and likewise with all the parameters moved at once to either end" : "");
		for (int j = 0; j < e->n_params; j++)
			header_param(fp, &e->params[j]);
	} else
		fprintf(fp, " * No runtime parameters (portnet emit-c --runtime-param P keeps one live).\n");
	header_fixed_params(fp, e);
	fprintf(fp, " *\n");
	put_template(fp, header_discretize_doc, w);
	fprintf(fp, " *\n"
	            " * Every function is reentrant: no heap, no writable globals, nothing but C99 and\n"
	            " * its own tables (not even libm). A NULL params pointer means the netlist's values. */\n");
}

static void header_enums(FILE *fp, const EmitC *e, const char *up)
{
	const pn_ss *s = &e->model->sys;
	fprintf(fp, "enum { %s_NX = %d, %s_NU = %d, %s_NY = %d, %s_NP = %d };\n\n", up, s->nx, up, s->nu,
	        up, s->ny, up, e->n_params);
	const Model *m = e->model;
	if (!m->n_inputs && !m->n_outputs)
		return;
	fprintf(fp, "/* Where each input and output group starts in u and y, and its size. */\nenum {");
	for (int i = 0; i < m->n_inputs + m->n_outputs; i++) {
		int input = i < m->n_inputs;
		const SignalGroup *g = input ? &m->inputs[i] : &m->outputs[i - m->n_inputs];
		const char *kind = input ? "INPUT" : "OUTPUT";
		fprintf(fp, "%s\n\t%s_%s_%s = %d, %s_%s_%s_SIZE = %d", i ? "," : "", up, kind, g->name, g->offset, up,
		        kind, g->name, g->count);
	}
	fprintf(fp, "\n};\n\n");
}

static void header_params_struct(FILE *fp, const EmitC *e, const char *up)
{
	if (e->n_params)
		fprintf(fp, "/* The range of each runtime parameter, SI: the model is affine there (above). */\n");
	for (int j = 0; j < e->n_params; j++) {
		const EmitParam *ep = &e->params[j];
		fprintf(fp, "#define %s_MIN_%s %.17g\n#define %s_MAX_%s %.17g\n", up, ep->param->name, ep->range[0],
		        up, ep->param->name, ep->range[1]);
	}
	fprintf(fp, "%s/* Runtime parameters, SI units. */\ntypedef struct {\n", e->n_params ? "\n" : "");
	for (int j = 0; j < e->n_params; j++) {
		char unit[64];
		const Param *p = e->params[j].param;
		fprintf(fp, "\tdouble %s;    /* %s; netlist value ", p->name, si_unit(p->value.dim[0], unit, sizeof unit));
		put_declared(fp, p, e->params[j].nominal);
		fprintf(fp, " */\n");
	}
	if (!e->n_params)
		fprintf(fp, "\tchar unused;    /* the model has no runtime parameters */\n");
	fprintf(fp, "} %s_params;\n\n", e->name);
}

static const char header_api[] =
	"/* Sets *p to the netlist's values. */\n"
	"void $p_default_params($p_params *p);\n"
	"\n"
	"/* A (NX x NX), B (NX x NU), C (NY x NX), D (NY x NU), column-major, for parameters p.\n"
	" * Any of the four pointers may be NULL (that matrix is skipped). */\n"
	"void $p_matrices(const $p_params *p, double *A, double *B, double *C, double *D);\n"
	"\n"
	"/* dx = A x + B u and y = C x + D u, multiplying nonzeros only. dx or y may be NULL. */\n"
	"void $p_derivatives(const $p_params *p, const double *x, const double *u,\n"
	"\tdouble *dx, double *y);\n"
	"\n"
	"/* One classical Runge-Kutta step of length dt, u held over the step: x is updated in\n"
	" * place. Its error per step is O((|lambda| dt)^5) for the fastest mode lambda; the\n"
	" * bearing modes make the model stiff, so prefer $p_discretize for large steps. */\n"
	"void $p_step_rk4(const $p_params *p, double *x, const double *u, double dt);\n"
	"\n"
	"/* Ad (NX x NX) and Bd (NX x NU), column-major: the exact zero-order hold of step dt\n"
	" * (method, accuracy and return values above). */\n"
	"int $p_discretize(const $p_params *p, double dt, double *Ad, double *Bd);\n"
	"\n"
	"/* Signal names, in vector order; a NULL entry ends each table. */\n"
	"extern const char *const $p_state_names[$P_NX + 1];\n"
	"extern const char *const $p_input_names[$P_NU + 1];\n"
	"extern const char *const $p_output_names[$P_NY + 1];\n";

void emit_c_header(FILE *fp, const EmitC *e)
{
	char up[256];
	Words w = words_of(e, up, sizeof up);
	header_comment(fp, e, &w);
	fprintf(fp, "#ifndef %s_H\n#define %s_H\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n", up, up);
	header_enums(fp, e, up);
	header_params_struct(fp, e, up);
	put_template(fp, header_api, &w);
	fprintf(fp, "\n#ifdef __cplusplus\n}\n#endif\n#endif\n");
}

/* ---- the source: tables ------------------------------------------------------------------ */

typedef struct {
	const double *v;
	int rows, cols;
	const char *const *row_names, *const *col_names;
} DenseMatrix;

static void dense_of(const Model *m, const pn_ss *s, DenseMatrix out[4])
{
	out[0] = (DenseMatrix){s->A, s->nx, s->nx, m->state_names, m->state_names};
	out[1] = (DenseMatrix){s->B, s->nx, s->nu, m->state_names, m->input_names};
	out[2] = (DenseMatrix){s->C, s->ny, s->nx, m->output_names, m->state_names};
	out[3] = (DenseMatrix){s->D, s->ny, s->nu, m->output_names, m->input_names};
}

/* The nonzeros of one matrix, by rows, one entry per line: {row, column, value}, commented
 * "state' <- signal" for A and B, "output <- signal" for C and D. */
static void put_entries(FILE *fp, const char *table, const char *what, const DenseMatrix *d, int derivative)
{
	int n = count_nonzeros(d->v, d->rows * d->cols);
	fprintf(fp, "/* %s: %d nonzero%s */\n", what, n, n == 1 ? "" : "s");
	if (!n)
		return;
	fprintf(fp, "static const entry %s[%d] = {\n", table, n);
	for (int i = 0; i < d->rows; i++)
		for (int j = 0; j < d->cols; j++) {
			double v = d->v[i + d->rows * j];
			if (v == 0)
				continue;
			int width = fprintf(fp, "\t{%d, %d, %.17g},", i, j, v);
			fprintf(fp, "%*s/* ", width < 36 ? 36 - width : 1, "");
			escape_c_comment(fp, d->row_names[i]);
			fprintf(fp, "%s <- ", derivative ? "'" : "");
			escape_c_comment(fp, d->col_names[j]);
			fprintf(fp, " */\n");
		}
	fprintf(fp, "};\n");
}

/* The tables of one term: the model (suffix "0", param NULL) or the slope of a runtime
 * parameter. */
static void put_term_tables(FILE *fp, const Model *m, const pn_ss *s, const char *suffix, const char *param)
{
	DenseMatrix d[4];
	dense_of(m, s, d);
	for (int k = 0; k < 4; k++) {
		char table[160], label[200];
		snprintf(table, sizeof table, "%s%s", matrix_names[k], suffix);
		if (param)
			snprintf(label, sizeof label, "d%s/d%s, the slope", matrix_names[k], param);
		else
			snprintf(label, sizeof label, "%s at the netlist's values", matrix_names[k]);
		put_entries(fp, table, label, &d[k], k < 2);
	}
	fprintf(fp, "\n");
}

static void put_term(FILE *fp, const pn_ss *s, const char *suffix, int last)
{
	Span sp[4];
	spans_of(s, sp);
	int n[4];
	fprintf(fp, "\t{");
	for (int k = 0; k < 4; k++) {
		n[k] = count_nonzeros(sp[k].v, sp[k].n);
		if (n[k])
			fprintf(fp, "%s%s, ", matrix_names[k], suffix);
		else
			fprintf(fp, "0, ");
	}
	fprintf(fp, "%d, %d, %d, %d}%s\n", n[0], n[1], n[2], n[3], last ? "" : ",");
}

static void put_names(FILE *fp, const Words *w, const char *what, const char *count,
                      const char *const *names, int n)
{
	fprintf(fp, "const char *const %s_%s_names[%s_%s + 1] = {\n", w->prefix, what, w->upper, count);
	for (int i = 0; i < n; i++) {
		fputc('\t', fp);
		escape_c_string(fp, names[i]);
		fprintf(fp, ",\n");
	}
	fprintf(fp, "\t0\n};\n");
}

static void put_tables(FILE *fp, const EmitC *e)
{
	const Model *m = e->model;
	put_term_tables(fp, m, &m->sys, "0", NULL);
	for (int j = 0; j < e->n_params; j++) {
		char suffix[160];
		snprintf(suffix, sizeof suffix, "_%s", e->params[j].param->name);
		put_term_tables(fp, m, &e->params[j].slope, suffix, e->params[j].param->name);
	}
	fprintf(fp, "/* The terms of M(p) = sum over t of w_t M_t: the model, then each slope. */\n");
	char up[256];
	fprintf(fp, "static const term terms[%s_NP + 1] = {\n", upper(up, sizeof up, e->name));
	put_term(fp, &m->sys, "0", e->n_params == 0);
	for (int j = 0; j < e->n_params; j++) {
		char suffix[160];
		snprintf(suffix, sizeof suffix, "_%s", e->params[j].param->name);
		put_term(fp, &e->params[j].slope, suffix, j + 1 == e->n_params);
	}
	fprintf(fp, "};\n\n");
}

static void put_defaults_and_weights(FILE *fp, const EmitC *e)
{
	fprintf(fp, "static const %s_params defaults = {", e->name);
	for (int j = 0; j < e->n_params; j++)
		fprintf(fp, "%s%.17g", j ? ", " : "", e->params[j].nominal);
	fprintf(fp, "%s};\n\n", e->n_params ? "" : "0");
	fprintf(fp, "/* The weight of each term for parameters p (NULL: the netlist's values). */\n");
	char up[256];
	fprintf(fp, "static void weights(const %s_params *p, double w[%s_NP + 1])\n{\n", e->name,
	        upper(up, sizeof up, e->name));
	if (e->n_params)
		fprintf(fp, "\tif (!p)\n\t\tp = &defaults;\n");
	else
		fprintf(fp, "\t(void)p;\n");
	fprintf(fp, "\tw[0] = 1;\n");
	for (int j = 0; j < e->n_params; j++)
		fprintf(fp, "\tw[%d] = p->%s - defaults.%s;\n", j + 1, e->params[j].param->name,
		        e->params[j].param->name);
	fprintf(fp, "}\n\n");
}

/* The evaluation code, the same for every model: compiler/templates/evaluation.c, one string
 * per line with its $p and $P words (as in put_template), embedded by scripts/embed.sh. */
#include "template_evaluation.h"

static const char source_preamble[] =
	"#include \"$p.h\"\n"
	"\n"
	"/* One nonzero matrix entry. */\n"
	"typedef struct {\n"
	"\tint row, col;\n"
	"\tdouble value;\n"
	"} entry;\n"
	"\n"
	"/* One term of M(p) = M0 + sum over k of (p_k - p0_k) M_k, for M = A, B, C, D: term 0 is\n"
	" * the model at the netlist's values (weight 1), term k the slope of runtime parameter k\n"
	" * (weight p_k - p0_k). Each table lists a matrix's nonzeros by rows. */\n"
	"typedef struct {\n"
	"\tconst entry *A, *B, *C, *D;\n"
	"\tint nA, nB, nC, nD;\n"
	"} term;\n"
	"\n";

void emit_c_source(FILE *fp, const EmitC *e)
{
	char up[256];
	Words w = words_of(e, up, sizeof up);
	const Model *m = e->model;
	fprintf(fp, "/* %s.c — generated by portnet from ", e->name);
	escape_c_comment(fp, e->source);
	fprintf(fp, "; do not edit.\n * The model, its units, and each function's contract and accuracy: %s.h. */\n", e->name);
	put_template(fp, source_preamble, &w);
	put_tables(fp, e);
	put_names(fp, &w, "state", "NX", m->state_names, m->sys.nx);
	put_names(fp, &w, "input", "NU", m->input_names, m->sys.nu);
	put_names(fp, &w, "output", "NY", m->output_names, m->sys.ny);
	fprintf(fp, "\n");
	put_defaults_and_weights(fp, e);
	for (size_t i = 0; i < sizeof template_evaluation / sizeof template_evaluation[0]; i++)
		put_template(fp, template_evaluation[i], &w);
}
