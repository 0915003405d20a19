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
#include <stdlib.h>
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
	long stack;                /* $S: bytes of NAME_discretize's workspace */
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

/* Bytes of one real of the generated code: double, or float with --type float. */
static long real_size(const EmitC *e)
{
	return e->single ? (long)sizeof(float) : (long)sizeof(double);
}

static Words words_of(const EmitC *e, char *up, size_t size)
{
	const pn_ss *s = &e->model->sys;
	return (Words){e->name, upper(up, size, e->name), 7L * s->nx * (s->nx + s->nu) * real_size(e)};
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

/* v as %.17g reads it back, and always as a floating constant ("1.0", not "1"): MISRA C:2012
 * rule 10.3 wants a double initialised from a double (docs/CODEGEN.md, "MISRA"). */
static const char *real_text(char buf[40], double v)
{
	snprintf(buf, 40, "%.17g", v);
	if (!strpbrk(buf, ".eni"))
		strcat(buf, ".0");
	return buf;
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
	" * $p_discretize(p, dt, Ad, Bd, work): the exact zero-order hold x[k+1] = Ad x[k] + Bd u[k],\n"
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
	" * greater than 0 and finite (0, negative, NaN, infinite) or a pointer is NULL; 1 when the\n"
	" * result would not be finite (Ad, Bd untouched). Its work arrays are the caller's:\n"
	" * work holds $P_DISCRETIZE_WORK doubles ($S bytes here), so its own stack is a few\n"
	" * scalars; no heap.\n";

/* ---- the header: provenance, channels, states, contracts ------------------------------- */

static void header_provenance(FILE *fp, const EmitC *e)
{
	fprintf(fp, " * Provenance, so that a copy kept elsewhere can be traced to its source: portnet %s;\n", e->version);
	for (int i = 0; i < e->n_files; i++) {
		fprintf(fp, " *   %s ", i ? "included" : "netlist ");
		escape_c_comment(fp, e->files[i]);
		fprintf(fp, "\n *     SHA-256 %s\n", e->digests[i]);
	}
	fprintf(fp, " * and the value of every parameter, below (the runtime ones, then those fixed here).\n");
}

/* The unit of a state, read off its name as the elements name their states (elements.c). */
static const char *state_unit(const char *name)
{
	static const struct {
		const char *suffix, *unit;
	} units[] = {
		{".dq.x", "m"}, {".dq.y", "m"}, {".dq.z", "m"}, {".dq.rx", "rad"}, {".dq.ry", "rad"}, {".dq.rz", "rad"},
		{".dqdot.x", "m/s"}, {".dqdot.y", "m/s"}, {".dqdot.z", "m/s"}, {".dqdot.rx", "rad/s"},
		{".dqdot.ry", "rad/s"}, {".dqdot.rz", "rad/s"}, {".eta", "kg^(1/2)*m"}, {".etadot", "kg^(1/2)*m/s"},
	};
	size_t len = strlen(name);
	for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
		size_t n = strlen(units[i].suffix);
		if (len > n && !strcmp(name + len - n, units[i].suffix))
			return units[i].unit;
	}
	return "";
}

/* Is state i a flywheel's x1 or x2 (gyroscopic torques, N*m, docs/MODEL.md §4)? */
static int is_wheel_state(const EmitC *e, int i)
{
	const char *name = e->model->state_names[i];
	size_t len = strlen(name);
	if (len < 3 || (strcmp(name + len - 3, ".x1") && strcmp(name + len - 3, ".x2")))
		return 0;
	for (int k = 0; k < e->net->n_elements; k++) {
		const Element *el = &e->net->elements[k];
		if (el->kind == EL_FLYWHEEL && strlen(el->path) == len - 3 && !strncmp(name, el->path, len - 3))
			return 1;
	}
	return 0;
}

const char *emit_c_state_unit(const EmitC *e, int i)
{
	return is_wheel_state(e, i) ? "N*m" : state_unit(e->model->state_names[i]);
}

const char *emit_c_param_unit(const EmitParam *ep, char *buf, size_t size)
{
	return si_unit(ep->param->value.dim[0], buf, size);
}

/* A channel's name as an identifier part: "acc.rx" -> "acc_rx". */
static void channel_identifier(const char *name, char *out, size_t size)
{
	size_t i = 0;
	for (; name[i] && i + 1 < size; i++)
		out[i] = isalnum((unsigned char)name[i]) ? name[i] : '_';
	out[i] = '\0';
}

/* Channel k of kind's n names gets its own macro unless that would repeat a group's macro
 * or another channel's (a one-channel group named like its channel, names that differ
 * only in punctuation). */
static int channel_macro(const EmitC *e, int input, int k, char *out, size_t size)
{
	const char *const *names = input ? e->model->input_names : e->model->output_names;
	int n = input ? e->model->sys.nu : e->model->sys.ny;
	const SignalGroup *groups = input ? e->model->inputs : e->model->outputs;
	int n_groups = input ? e->model->n_inputs : e->model->n_outputs;
	char other[256];
	channel_identifier(names[k], out, size);
	for (int g = 0; g < n_groups; g++) {
		snprintf(other, sizeof other, "%s_SIZE", groups[g].name);
		if (!strcmp(out, groups[g].name) || !strcmp(out, other))
			return 0;
	}
	for (int j = 0; j < n; j++) {
		channel_identifier(names[j], other, sizeof other);
		if (j != k && !strcmp(out, other))
			return 0;
	}
	return 1;
}

static void header_channel_macros(FILE *fp, const EmitC *e, const char *up)
{
	const pn_ss *s = &e->model->sys;
	if (!s->nu && !s->ny)
		return;
	fprintf(fp, "/* The index of each channel in u and y (units and meaning: the comment at the top). */\n");
	for (int input = 1; input >= 0; input--)
		for (int k = 0; k < (input ? s->nu : s->ny); k++) {
			char id[256];
			if (channel_macro(e, input, k, id, sizeof id))
				fprintf(fp, "#define %s_%s_%s %d\n", up, input ? "INPUT" : "OUTPUT", id, k);
		}
	fprintf(fp, "\n");
}

/* " *   NAME: text", the text wrapped at word boundaries into lines of at most 92 columns,
 * continuation lines indented under it. */
static void put_wrapped(FILE *fp, const char *name, const char *text)
{
	int column = fprintf(fp, " *   %s:", name);
	for (const char *c = text; *c;) {
		c += strspn(c, " ");
		size_t word = strcspn(c, " ");
		if (!word)
			break;
		if (column + 1 + (int)word > 92 && column > 12) {
			fprintf(fp, "\n *      ");
			column = 8;
		}
		char buf[512];
		snprintf(buf, sizeof buf, " %.*s", (int)(word < sizeof buf - 2 ? word : sizeof buf - 2), c);
		escape_c_comment(fp, buf);
		column += 1 + (int)word;
		c += word;
	}
	fprintf(fp, "\n");
}

static void header_channel_list(FILE *fp, const EmitC *e, const char *up, int input)
{
	const Model *m = e->model;
	int n_groups = input ? m->n_inputs : m->n_outputs;
	const SignalGroup *groups = input ? m->inputs : m->outputs;
	const char *const *names = input ? m->input_names : m->output_names;
	const char *const *units = input ? e->input_units : e->output_units;
	const char *const *what = input ? e->input_what : e->output_what;
	fprintf(fp, " * %s, by index (macro, unit, name):\n", input ? "Inputs u" : "Outputs y");
	for (int g = 0; g < n_groups; g++) {
		put_wrapped(fp, groups[g].name, what[g]);
		for (int k = groups[g].offset; k < groups[g].offset + groups[g].count; k++) {
			char id[256], macro[512];
			if (channel_macro(e, input, k, id, sizeof id))
				snprintf(macro, sizeof macro, "%s_%s_%s", up, input ? "INPUT" : "OUTPUT", id);
			else
				snprintf(macro, sizeof macro, "%s_%s_%s", up, input ? "INPUT" : "OUTPUT", groups[g].name);
			fprintf(fp, " *     %s[%d]  %-28s %-8s ", input ? "u" : "y", k, macro, units[k][0] ? units[k] : "(SI)");
			escape_c_comment(fp, names[k]);
			fprintf(fp, "\n");
		}
	}
}

static void header_channels(FILE *fp, const EmitC *e, const char *up)
{
	fprintf(fp, " * Conventions (docs/MODEL.md §0): SI units; a 6-DOF quantity lists its translations,\n"
	            " * then its rotations, in the netlist's global axes (small displacements: every body's\n"
	            " * axes coincide with them to first order); accelerations are inertial; a wrench is a\n"
	            " * force and a moment about the named point, its sign (who applies it to whom) given\n"
	            " * with each group below.\n");
	header_channel_list(fp, e, up, 1);
	header_channel_list(fp, e, up, 0);
	fprintf(fp, " * States x, by index (unit, name):\n");
	for (int i = 0; i < e->model->sys.nx; i++) {
		const char *unit = emit_c_state_unit(e, i);
		fprintf(fp, " *     x[%d]  %-14s ", i, unit[0] ? unit : "(SI)");
		escape_c_comment(fp, e->model->state_names[i]);
		fprintf(fp, "\n");
	}
	if (e->model->sys.nx)
		fprintf(fp, " *   (a flywheel's x1, x2 are its gyroscopic torques Jz Omega theta_y', -Jz Omega theta_x',\n"
		            " *   docs/MODEL.md §4; eta are modal coordinates, §8; a block's states are its own.)\n");
}

/* Bytes of the arrays each function keeps on its stack (the header states them with a
 * margin for the frame; tests/codegen measures them with gcc -fstack-usage). */
typedef struct {
	long derivatives, rk4, discretize, step, discrete_matrices;
} StackUse;

static StackUse stack_use(const EmitC *e)
{
	const pn_ss *s = &e->model->sys;
	long d = real_size(e);
	StackUse u;
	u.derivatives = d * (e->n_params + 1 + s->nx + 1 + s->ny + 1);
	u.rk4 = d * 5 * (s->nx + 1) + u.derivatives;
	u.discretize = 0;
	int fit = e->discrete && e->discrete->param >= 0, degree = fit ? e->discrete->fit.degree : 0;
	u.step = e->discrete ? d * (2 * s->nx + s->nu + s->ny + 2 + (fit ? degree + 1 : 0)) : 0;
	u.discrete_matrices = fit ? d * (degree + 1) : 0;
	return u;
}

/* The frames, saved registers and scalars beyond the arrays, the calls included: measured up
 * to 170 bytes with gcc 12 and clang 14 at -O0 and -O2 on x86-64 (tests/codegen checks the
 * statement); discretize, without arrays, 4 times that: at -O0 each of its helpers keeps
 * a frame (912 bytes in all with gcc -O0, measured). */
enum { STACK_MARGIN = 256 };

static void header_contracts(FILE *fp, const EmitC *e, const Words *w)
{
	StackUse u = stack_use(e);
	fprintf(fp, " * Contracts:\n"
	            " * - No heap, no writable globals (only const tables), nothing but C99 and these two\n"
	            " *   files: no library, not even libm.\n"
	            " * - Reentrant and thread-safe: functions write only through their output pointers (and\n"
	            " *   %s_step its state), so threads may share the tables but not an output or a state.\n"
	            " * - Aliasing: %s_derivatives builds its results locally, so x, u, dx, y may overlap\n"
	            " *   (dx = x is safe); %s_discretize's Ad, Bd and work must not overlap%s\n",
	        e->name, e->name, e->name, e->discrete ? ";" : ".");
	if (e->discrete)
		fprintf(fp, " *   %s_step copies x and u before writing, so y may overlap u.\n", e->name);
	fprintf(fp, " * - Stack, in bytes, at most, the calls each makes included (measured with gcc and clang\n"
	            " *   -fstack-usage at -O0 and -O2 in tests/codegen): derivatives %ld, step_rk4 %ld,\n"
	            " *   discretize %d (its work arrays are the caller's: %s_DISCRETIZE_WORK doubles)",
	        u.derivatives + STACK_MARGIN, u.rk4 + 2 * STACK_MARGIN, 4 * STACK_MARGIN, w->upper);
	if (e->discrete)
		fprintf(fp, ", step %ld,\n *   discrete_matrices %ld", u.step + 2 * STACK_MARGIN, u.discrete_matrices + 2 * STACK_MARGIN);
	fprintf(fp, ";\n *   others %d (matrices, default_params%s).\n"
	            " * - A NULL params pointer means the netlist's values.\n",
	        STACK_MARGIN, e->discrete ? ", init" : "");
}

/* ---- the header: the discrete model --------------------------------------------------------- */

static void header_discrete(FILE *fp, const EmitC *e, const Words *w)
{
	const EmitDiscrete *d = e->discrete;
	const pn_ss *s = &e->model->sys;
	fprintf(fp, " * The discrete model (emit-c --dt): at the fixed step %s_DT = %.17g s,\n", w->upper, d->dt);
	fprintf(fp, " *     x[k+1] = Ad x[k] + Bd u[k],    y[k] = Cd x[k] + Dd u[k],\n");
	if (d->method == DISCRETE_ZOH)
		fprintf(fp, " * the exact zero-order hold (u held over each step; Cd = C, Dd = D), computed by portnet\n"
		            " * as %s_discretize computes it (balancing, scaling and squaring, [13/13] Pade) and\n"
		            " * checked against a long-double Taylor reference: at the netlist's values Ad within\n"
		            " * %.1e and Bd within %.1e of each one's largest entry (%.2f u ||M|| balanced).\n",
		        e->name, d->check_ad, d->check_bd, d->check_balanced);
	else
		fprintf(fp, " * Tustin's bilinear map s = (2/dt)(z - 1)/(z + 1): E = (I - A dt/2)^-1, Ad = E (I + A dt/2),\n"
		            " * Bd = E B dt, Cd = C E, Dd = D + C E B dt/2, so that its transfer function is the\n"
		            " * continuous one at s = (2/dt)(z - 1)/(z + 1) (frequencies warped: tan(w dt/2) 2/dt).\n");
	fprintf(fp, " * %s_step(p, s, u, y) writes y[k] (if y is not NULL) and advances s->x by one step;\n"
	            " * it costs (NX + NY) (NX + NU) = %d multiply-adds",
	        e->name, (s->nx + s->ny) * (s->nx + s->nu));
	if (d->param < 0) {
		fprintf(fp, ". The matrices are tables at the netlist's values.\n");
		return;
	}
	const EmitParam *ep = &e->params[d->param];
	const Param *p = ep->param;
	fprintf(fp, ", and when p->%s differs from the\n"
	            " * value it last stepped at, %d Chebyshev evaluations of degree %d (%d multiply-adds)\n"
	            " * to interpolate [Ad Bd; Cd Dd] at the new value. The interpolation: %d piece%s over\n"
	            " * the declared range %s = ",
	        p->name, d->n_entries, d->fit.degree, d->n_entries * (d->fit.degree + 1) + 2 * d->fit.degree, d->fit.pieces,
	        d->fit.pieces == 1 ? "" : "s", p->name);
	put_declared(fp, p, d->fit.lo);
	fprintf(fp, " to ");
	put_declared(fp, p, d->fit.hi);
	fprintf(fp, ", degree %d at the Chebyshev points of\n"
	            " * each, measured against fresh discretisations at %d points: every entry within\n"
	            " * %.1e of the largest entry of its block (Ad, Bd, Cd or Dd), the worst at %s = ",
	        d->fit.degree, d->fit_points, d->fit_error, p->name);
	put_declared(fp, p, d->fit_at);
	fprintf(fp, ".\n * Outside the range (or NaN) %s_step and %s_discrete_matrices return -1 and change\n"
	            " * nothing.\n", e->name, e->name);
}

/* emit-c --type float: what changes and its error against the double model. */
static void header_single(FILE *fp, const EmitC *e, const Words *w)
{
	fprintf(fp, " * Single precision (emit-c --type float): every real of this interface and all of its\n"
	            " * arithmetic is float (no double anywhere); the tables hold portnet's double values\n"
	            " * rounded to the nearest float, each within 2^-24 = 6.0e-8 relative (0 below 1.2e-38).\n"
	            " * The accuracies stated above are the double model's; against the double model\n"
	            " * (docs/CODEGEN.md, \"Single precision\"):\n"
	            " * - %s_derivatives: each component of dx and y within (NX + NU + 4) 2^-24 times\n"
	            " *   sum over j of |M_ij v_j| (v = [x; u], M = [A B; C D], the same float x and u), a\n"
	            " *   bound derived from a dot product's forward error and the tables' rounding, at the\n"
	            " *   netlist's values; a runtime parameter p elsewhere adds the same bound for its\n"
	            " *   term, |p - p0| sum |M_p,ij v_j|, and 2^-24 |p0| sum |M_p,ij v_j| (p - p0 is formed\n"
	            " *   in float).\n"
	            " * - %s_discretize: the same algorithm in float; measured on the paper's netlists at\n"
	            " *   dt = 1 ms (tests/codegen): Ad and Bd within %s_FLOAT_DISCRETIZE_ERROR = %.0e of\n"
	            " *   each one's largest entry.\n",
	        e->name, e->name, w->upper, EMIT_C_FLOAT_DISCRETIZE);
	const EmitFloatError *f = e->float_error;
	if (!e->discrete || !f)
		return;
	fprintf(fp, " * - %s_step, measured by portnet when it wrote this file: from x = 0 with inputs\n"
	            " *   u_j[k] = sin(0.37 k + j) for %d steps at the netlist's values, computed in float\n"
	            " *   as %s_step computes it (its S, its order of products and sums), against the same\n"
	            " *   run in double: the largest error of an output over the run, relative to that\n"
	            " *   output's largest magnitude, is at most %s_FLOAT_ERROR = %.1e",
	        e->name, f->steps, e->name, w->upper, f->stated);
	if (f->channel >= 0) {
		fprintf(fp, " (");
		escape_c_comment(fp, e->model->output_names[f->channel]);
		fprintf(fp, ")");
	}
	fprintf(fp, ".\n *   Lightly damped modes carry the rounding of S from step to step, so it grows with\n"
	            " *   the length of a run.\n");
}

static void header_discrete_api(FILE *fp, const EmitC *e, const char *up)
{
	const EmitDiscrete *d = e->discrete;
	char dt[40];
	fprintf(fp, "/* The discrete model's step, s (SI). */\n#define %s_DT %s\n\n", up, real_text(dt, d->dt));
	if (e->single && e->float_error)
		fprintf(fp, "/* The float model's measured error against the double one (above). */\n"
		            "#define %s_FLOAT_ERROR %.1e\n\n", up, e->float_error->stated);
	fprintf(fp, "/* The state of the discrete model: x, and with a runtime parameter live the matrices at\n"
	            " * the value it last stepped at. One per simulated model (and per thread); set it with\n"
	            " * %s_init before the first step. */\ntypedef struct {\n"
	            "\tdouble x[%s_NX + 1];    /* x[0 .. NX - 1], the states named above; one spare */\n",
	        e->name, up);
	if (d->param >= 0)
		fprintf(fp, "\tdouble S[(%s_NX + %s_NY) * (%s_NX + %s_NU)];   /* [Ad Bd; Cd Dd], row-major */\n"
		            "\tdouble at;               /* the value of %s S is for */\n"
		            "\tint valid;\n",
		        up, up, up, up, e->params[d->param].param->name);
	fprintf(fp, "} %s_state;\n\n", e->name);
	fprintf(fp, "/* s->x = x0 (NULL: zeros); S is evaluated at the first step. */\n"
	            "void %s_init(%s_state *s, const double *x0);\n\n"
	            "/* y = Cd x + Dd u (if y is not NULL), then x = Ad x + Bd u, u NU inputs held over the\n"
	            " * step (the model above). Returns 0, or -1 (nothing changed) when a runtime parameter\n"
	            " * is outside its declared range or NaN. */\n"
	            "int %s_step(const %s_params *p, %s_state *s, const double *u, double *y);\n\n"
	            "/* Ad (NX x NX), Bd (NX x NU), Cd (NY x NX), Dd (NY x NU), column-major: the matrices\n"
	            " * %s_step uses at p. Returns 0, or -1 as %s_step or for a NULL pointer. */\n"
	            "int %s_discrete_matrices(const %s_params *p, double *Ad, double *Bd, double *Cd, double *Dd);\n\n",
	        e->name, e->name, e->name, e->name, e->name, e->name, e->name, e->name, e->name);
}

static void header_comment(FILE *fp, const EmitC *e, const Words *w)
{
	const char *up = w->upper;
	const pn_ss *s = &e->model->sys;
	fprintf(fp, "/* %s.h — generated by portnet %s from ", e->name, e->version);
	escape_c_comment(fp, e->source);
	fprintf(fp, "; do not edit. Regenerate with\n *     ");
	escape_c_comment(fp, e->command);
	fprintf(fp, "\n *\n");
	header_provenance(fp, e);
	fprintf(fp, " *\n"
	            " * The netlist's linear model in SI units (angles in rad, frequencies in rad/s):\n"
	            " *     x' = A x + B u,    y = C x + D u,\n"
	            " * with %d states, %d inputs and %d outputs, named in %s_state_names etc.\n"
	            " * Matrices are column-major: A[i + %s_NX * j] is row i, column j of A.\n",
	        s->nx, s->nu, s->ny, e->name, up);
	header_signals(fp, "Inputs", e->model->inputs, e->model->n_inputs);
	header_signals(fp, "Outputs", e->model->outputs, e->model->n_outputs);
	fprintf(fp, " *\n");
	header_channels(fp, e, up);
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
	if (e->discrete) {
		fprintf(fp, " *\n");
		header_discrete(fp, e, w);
	}
	if (e->single) {
		fprintf(fp, " *\n");
		header_single(fp, e, w);
	}
	fprintf(fp, " *\n");
	header_contracts(fp, e, w);
	fprintf(fp, " */\n");
}

static void header_enums(FILE *fp, const EmitC *e, const char *up)
{
	const pn_ss *s = &e->model->sys;
	fprintf(fp, "/* Sizes: states, inputs, outputs, runtime parameters. */\n"
	            "#define %s_NX %d\n#define %s_NU %d\n#define %s_NY %d\n#define %s_NP %d\n\n",
	        up, s->nx, up, s->nu, up, s->ny, up, e->n_params);
	if (e->single)
		fprintf(fp, "/* The float model's error against the double one, discretize's as measured on the\n"
		            " * paper's netlists (above). */\n#define %s_FLOAT_DISCRETIZE_ERROR %.0e\n\n", up,
		        EMIT_C_FLOAT_DISCRETIZE);
	fprintf(fp, "/* Doubles of work NAME_discretize needs (its argument work). */\n"
	            "#define %s_DISCRETIZE_WORK (7 * (%s_NX * (%s_NX + %s_NU) + 1) + %s_NX + 1)\n\n",
	        up, up, up, up, up);
	const Model *m = e->model;
	if (m->n_inputs || m->n_outputs) {
		fprintf(fp, "/* Where each input and output group starts in u and y, and its size. */\n");
		for (int i = 0; i < m->n_inputs + m->n_outputs; i++) {
			int input = i < m->n_inputs;
			const SignalGroup *g = input ? &m->inputs[i] : &m->outputs[i - m->n_inputs];
			const char *kind = input ? "INPUT" : "OUTPUT";
			fprintf(fp, "#define %s_%s_%s %d\n#define %s_%s_%s_SIZE %d\n", up, kind, g->name, g->offset, up, kind,
			        g->name, g->count);
		}
		fprintf(fp, "\n");
	}
	header_channel_macros(fp, e, up);
}

static void header_params_struct(FILE *fp, const EmitC *e, const char *up)
{
	if (e->n_params)
		fprintf(fp, "/* The range of each runtime parameter, SI: the model is affine there (above). */\n");
	for (int j = 0; j < e->n_params; j++) {
		const EmitParam *ep = &e->params[j];
		char lo[40], hi[40];
		fprintf(fp, "#define %s_MIN_%s %s\n#define %s_MAX_%s %s\n", up, ep->param->name, real_text(lo, ep->range[0]),
		        up, ep->param->name, real_text(hi, ep->range[1]));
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
	"/* dx = A x + B u and y = C x + D u, the nonzeros summed row by row. dx or y may be\n"
	" * NULL; x, u, dx and y may overlap (dx = x is safe: the result is copied out last). */\n"
	"void $p_derivatives(const $p_params *p, const double *x, const double *u,\n"
	"\tdouble *dx, double *y);\n"
	"\n"
	"/* One classical Runge-Kutta step of length dt, u held over the step: x is updated in\n"
	" * place. Its error per step is O((|lambda| dt)^5) for the fastest mode lambda; the\n"
	" * bearing modes make the model stiff, so prefer $p_discretize for large steps. */\n"
	"void $p_step_rk4(const $p_params *p, double *x, const double *u, double dt);\n"
	"\n"
	"/* Ad (NX x NX) and Bd (NX x NU), column-major: the exact zero-order hold of step dt\n"
	" * (method, accuracy and return values above). work: $P_DISCRETIZE_WORK doubles, the\n"
	" * caller's; Ad, Bd and work must not overlap. */\n"
	"int $p_discretize(const $p_params *p, double dt, double *Ad, double *Bd, double *work);\n"
	"\n"
	"/* Signal names, in vector order; a NULL entry ends each table. */\n"
	"extern const char *const $p_state_names[$P_NX + 1];\n"
	"extern const char *const $p_input_names[$P_NU + 1];\n"
	"extern const char *const $p_output_names[$P_NY + 1];\n";

static void header_text(FILE *fp, const EmitC *e)
{
	char up[256];
	Words w = words_of(e, up, sizeof up);
	header_comment(fp, e, &w);
	fprintf(fp, "#ifndef %s_H\n#define %s_H\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n", up, up);
	header_enums(fp, e, up);
	header_params_struct(fp, e, up);
	put_template(fp, header_api, &w);
	if (e->discrete) {
		fprintf(fp, "\n");
		header_discrete_api(fp, e, up);
	}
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
			char text[40];
			int width = fprintf(fp, "\t{%d, %d, %s},", i, j, real_text(text, v));
			fprintf(fp, "%*s/* ", width < 36 ? 36 - width : 1, "");
			escape_c_comment(fp, d->row_names[i]);
			fprintf(fp, "%s <- ", derivative ? "'" : "");
			escape_c_comment(fp, d->col_names[j]);
			fprintf(fp, " */\n");
		}
	fprintf(fp, "};\n");
	fprintf(fp, "static const int %s_start[%d] = {", table, d->rows + 1);
	for (int i = 0, at = 0; i <= d->rows; i++) {
		fprintf(fp, "%s%d", i ? ", " : "", at);
		for (int j = 0; j < d->cols && i < d->rows; j++)
			at += d->v[i + d->rows * j] != 0;
	}
	fprintf(fp, "};   /* where each row starts */\n");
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
	for (int k = 0; k < 4; k++) {
		if (n[k])
			fprintf(fp, "%s%s_start, ", matrix_names[k], suffix);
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
	/* the count as a number: NAME_NP + 1 with no runtime parameter reads to MISRA's checker as
	 * an operation without effect (rule 2.2) */
	fprintf(fp, "#define TERMS %d\nstatic const term terms[TERMS] = {\n", e->n_params + 1);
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
	char text[40];
	fprintf(fp, "static const %s_params defaults = {", e->name);
	for (int j = 0; j < e->n_params; j++)
		fprintf(fp, "%s%s", j ? ", " : "", real_text(text, e->params[j].nominal));
	fprintf(fp, "%s};\n\n", e->n_params ? "" : "0");
	fprintf(fp, "/* The weight of each term for parameters p (NULL: the netlist's values). */\n");
	fprintf(fp, "static void weights(const %s_params *p, double w[TERMS])\n{\n", e->name);
	if (e->n_params)
		fprintf(fp, "\tconst %s_params *q = (p != NULL) ? p : &defaults;\n", e->name);
	else
		fprintf(fp, "\t(void)p;\n");
	fprintf(fp, "\tw[0] = 1.0;\n");
	for (int j = 0; j < e->n_params; j++)
		fprintf(fp, "\tw[%d] = q->%s - defaults.%s;\n", j + 1, e->params[j].param->name,
		        e->params[j].param->name);
	fprintf(fp, "}\n\n");
}

/* The evaluation code, the same for every model: compiler/templates/evaluation.c, one string
 * per line with its $p and $P words (as in put_template), embedded by scripts/embed.sh. */
#include "template_evaluation.h"
#include "template_step.h"

/* The discrete model's tables (compiler/templates/step.c's opening comment says what they
 * are): S at the netlist's values, dense or by rows, or its interpolation. */
static void put_discrete_tables(FILE *fp, const EmitC *e)
{
	const EmitDiscrete *d = e->discrete;
	int n = d->rows * d->cols, nonzeros = count_nonzeros(d->S, n);
	int fit = d->param >= 0, sparse = emit_c_step_sparse(d);
	char text[40];
	fprintf(fp, "/* The discrete model S = [Ad Bd; Cd Dd] at step %.17g s, column-major: %d of %d entries\n"
	            " * nonzero at the netlist's values. */\n#define STEP_FIT %d\n#define STEP_SPARSE %d\n",
	        d->dt, nonzeros, n, fit, sparse);
	if (fit) {
		const EmitParam *ep = &e->params[d->param];
		fprintf(fp, "#define FIT_PIECES %d\n#define FIT_DEGREE %d\n#define FIT_ENTRIES %d\n",
		        d->fit.pieces, d->fit.degree, d->n_entries);
		char lo[40], hi[40];
		fprintf(fp, "static const double fit_lo = %s;\nstatic const double fit_hi = %s;\n", real_text(lo, d->fit.lo),
		        real_text(hi, d->fit.hi));
		fprintf(fp, "static const int fit_entry[FIT_ENTRIES] = {");
		for (int k = 0; k < d->n_entries; k++)
			fprintf(fp, "%s%s%d", k ? "," : "", k % 16 ? " " : "\n\t", d->entries[k]);
		fprintf(fp, "\n};\n/* fit_coef[(piece * FIT_ENTRIES + entry) * (FIT_DEGREE + 1) + k]: the coefficient of T_k. */\n");
		/* the size as a number: 1 * FIT_ENTRIES with one piece reads to MISRA's checker as an
		 * operation without effect (rule 2.2) */
		fprintf(fp, "static const double fit_coef[%ld] = {\n", (long)d->fit.pieces * d->n_entries * (d->fit.degree + 1));
		int m = d->fit.degree + 1;
		for (long k = 0; k < (long)d->fit.pieces * d->n_entries; k++) {
			fprintf(fp, "\t");
			for (int j = 0; j < m; j++)
				fprintf(fp, "%s,%s", real_text(text, d->fit.coef[k * m + j]), j + 1 < m ? " " : "\n");
		}
		fprintf(fp, "};\n\nstatic double fit_value(const %s_params *p)\n{\n\treturn (p != NULL) ? p->%s : defaults.%s;\n}\n\n",
		        e->name, ep->param->name, ep->param->name);
		return;
	}
	if (sparse) {
		fprintf(fp, "static const struct {\n\tint col;\n\tdouble value;\n} S_cells[%d] = {\n", nonzeros ? nonzeros : 1);
		for (int i = 0; i < d->rows; i++)
			for (int j = 0; j < d->cols; j++)
				if (d->S[i + d->rows * j] != 0)
					fprintf(fp, "\t{%d, %s},\n", j, real_text(text, d->S[i + d->rows * j]));
		if (!nonzeros)
			fprintf(fp, "\t{0, 0.0}\n");
		fprintf(fp, "};\nstatic const int S_start[%d] = {", d->rows + 1);
		for (int i = 0, at = 0; i <= d->rows; i++) {
			fprintf(fp, "%s%d", i ? ", " : "", at);
			for (int j = 0; j < d->cols && i < d->rows; j++)
				at += d->S[i + d->rows * j] != 0;
		}
		fprintf(fp, "};\n\n");
		return;
	}
	fprintf(fp, "static const double S_dense[%d] = {\n", n ? n : 1);
	for (int j = 0; j < d->cols; j++) {   /* one column per line */
		fprintf(fp, "\t");
		for (int i = 0; i < d->rows; i++)
			fprintf(fp, "%s,%s", real_text(text, d->S[i + d->rows * j]), i + 1 < d->rows ? " " : "\n");
	}
	fprintf(fp, "%s};\n\n", n ? "" : "\t0.0\n");
}

static const char source_preamble[] =
	"#include <stddef.h>\n"
	"\n"
	"#include \"$p.h\"\n"
	"\n"
	"/* One nonzero matrix entry. */\n"
	"typedef struct {\n"
	"\tint row;\n"
	"\tint col;\n"
	"\tdouble value;\n"
	"} entry;\n"
	"\n"
	"/* One term of M(p) = M0 + sum over k of (p_k - p0_k) M_k, for M = A, B, C, D: term 0 is\n"
	" * the model at the netlist's values (weight 1), term k the slope of runtime parameter k\n"
	" * (weight p_k - p0_k). Each table lists a matrix's nonzeros by rows; its _start array\n"
	" * says where each row starts (compressed sparse rows). */\n"
	"typedef struct {\n"
	"\tconst entry *A;\n"
	"\tconst entry *B;\n"
	"\tconst entry *C;\n"
	"\tconst entry *D;\n"
	"\tconst int *sA;\n"
	"\tconst int *sB;\n"
	"\tconst int *sC;\n"
	"\tconst int *sD;\n"
	"\tint nA;\n"
	"\tint nB;\n"
	"\tint nC;\n"
	"\tint nD;\n"
	"} term;\n"
	"\n";

static void source_text(FILE *fp, const EmitC *e)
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
	if (e->discrete)
		put_discrete_tables(fp, e);
	for (size_t i = 0; i < sizeof template_evaluation / sizeof template_evaluation[0]; i++)
		put_template(fp, template_evaluation[i], &w);
	if (e->discrete)
		for (size_t i = 0; i < sizeof template_step / sizeof template_step[0]; i++)
			put_template(fp, template_step[i], &w);
}

/* With --type float the double text is written to memory and rewritten (emit_c_float.c). A
 * failure of the memory stream or a constant that is no float (emit_c_float_fits refuses that
 * first) leaves an #error in the file, so a broken pair cannot compile. */
static void put_text(FILE *fp, const EmitC *e, void (*text)(FILE *, const EmitC *))
{
	if (!e->single) {
		text(fp, e);
		return;
	}
	char *buf = NULL;
	size_t len = 0;
	FILE *mem = open_memstream(&buf, &len);
	if (mem)
		text(mem, e);
	if (!mem || fclose(mem) || emit_c_float_rewrite(fp, buf, len))
		fprintf(fp, "\n#error \"portnet emit-c --type float could not write this file\"\n");
	free(buf);
}

void emit_c_header(FILE *fp, const EmitC *e)
{
	put_text(fp, e, header_text);
}

void emit_c_source(FILE *fp, const EmitC *e)
{
	put_text(fp, e, source_text);
}
