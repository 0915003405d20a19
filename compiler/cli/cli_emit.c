/* cli_emit.c — `portnet emit-c FILE -o DIR/NAME [--param N=V]... [--runtime-param P[=MIN:MAX]]...`.
 *
 * Compiles the netlist at its values; for each runtime parameter p, over its range [MIN, MAX]
 * (given, or the netlist value p0 -/+ 50 %: Omega = 30 Hz gives 15 Hz to 45 Hz; -1 to 1
 * declared unit when p0 = 0), compiles it at the EMIT_C_SAMPLES points of emit_c.h and at two
 * probes beside each, and checks entry by entry that p enters affinely (emit_c_affinity);
 * with several, once more with all moved at once to either end, for cross terms p_j p_k.
 * Then writes DIR/NAME.h and DIR/NAME.c, both or neither, and prints each range on stdout. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analysis.h"
#include "cli.h"
#include "emit_c.h"
#include "resolve.h"
#include "portnet.h"
#include "sha256.h"
#include "units.h"

enum { MAX_RUNTIME = 16 };

/* The user's overrides with name=text added (replacing the user's own value for name). */
static int overrides_with(Arena *arena, const Options *opt, const char *const *names,
                          const char *const *texts, int k, ParamOverride **out)
{
	ParamOverride *ov = arena_alloc(arena, sizeof *ov * (size_t)(opt->n_overrides + k + 1));
	int n = 0;
	for (int i = 0; i < opt->n_overrides; i++) {
		int replaced = 0;
		for (int j = 0; j < k; j++)
			replaced |= !strcmp(opt->overrides[i].name, names[j]);
		if (!replaced)
			ov[n++] = opt->overrides[i];
	}
	for (int j = 0; j < k; j++)
		ov[n++] = (ParamOverride){names[j], texts[j]};
	*out = ov;
	return n;
}

static const Param *find_runtime_param(Arena *arena, Diag *diag, const Netlist *net, const char *name)
{
	const char **names = arena_alloc(arena, sizeof *names * (size_t)(net->n_params + 1));
	for (int i = 0; i < net->n_params; i++) {
		if (!strcmp(net->params[i].name, name))
			return &net->params[i];
		names[i] = net->params[i].name;
	}
	const char *near = diag_nearest(name, names, net->n_params);
	diag_error(diag, NULL, "--runtime-param %s: the netlist has no top-level param '%s'%s%s%s", name, name,
	           near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
	return NULL;
}

/* A value of p for messages: "0.0005 rad/s" (digits: 6, or 17 when 6 would not tell it from
 * other, the other end of its range). */
static const char *declared_digits(Arena *arena, const Param *p, double si, int digits)
{
	return arena_printf(arena, "%.*g%s%s", digits, si / p->unit_scale, p->unit ? " " : "", p->unit ? p->unit : "");
}

static const char *declared(Arena *arena, const Param *p, double si)
{
	return declared_digits(arena, p, si, 6);
}

/* "MIN to MAX" in p's declared unit, with the digits that tell them apart. */
static const char *range_text(Arena *arena, const EmitParam *ep)
{
	const Param *p = ep->param;
	int digits = strcmp(declared(arena, p, ep->range[0]), declared(arena, p, ep->range[1])) ? 6 : 17;
	return arena_printf(arena, "%s to %s", declared_digits(arena, p, ep->range[0], digits),
	                    declared_digits(arena, p, ep->range[1], digits));
}

/* The default range, p0 -/+ 50 % (it keeps p0's sign, so a mass or an inertia still
 * compiles at both ends), or -1 to 1 declared unit when p0 = 0. */
static void default_range(EmitParam *ep)
{
	double p0 = ep->nominal, unit = ep->param->unit_scale;
	ep->range[0] = p0 == 0 ? -unit : p0 > 0 ? p0 / 2 : 1.5 * p0;
	ep->range[1] = p0 == 0 ? unit : p0 > 0 ? 1.5 * p0 : p0 / 2;
}

/* "MIN:MAX" after '=' into ep->range: 0, EXIT_USAGE when the range is wrong in itself (its
 * shape, MIN >= MAX), EXIT_MODEL when it does not fit the netlist (units, p0 outside it). */
static int given_range(Arena *arena, Diag *diag, const char *spec, EmitParam *ep)
{
	const Param *p = ep->param;
	char *lo = arena_strdup(arena, strchr(spec, '=') + 1), *hi = strchr(lo, ':');
	if (!hi || strchr(hi + 1, ':')) {
		diag_error(diag, NULL, "--runtime-param needs P or P=MIN:MAX, got '%s'", spec);
		return EXIT_USAGE;
	}
	*hi++ = '\0';
	if (resolve_option_text(arena, diag, "--runtime-param", p, lo, &ep->range[0]) ||
	    resolve_option_text(arena, diag, "--runtime-param", p, hi, &ep->range[1]))
		return EXIT_MODEL;
	if (!(ep->range[0] < ep->range[1]) || !isfinite(ep->range[1] - ep->range[0])) {
		diag_error(diag, NULL, "--runtime-param %s: MIN must be below MAX, and MAX - MIN a finite number, got '%s'",
		           p->name, spec);
		return EXIT_USAGE;
	}
	if (!(ep->range[0] <= ep->nominal && ep->nominal <= ep->range[1])) {
		diag_error(diag, &p->loc, "--runtime-param %s: the range %s to %s does not hold the netlist value %s",
		           p->name, declared(arena, p, ep->range[0]), declared(arena, p, ep->range[1]),
		           declared(arena, p, ep->nominal));
		diag_note(diag, NULL, "the generated model is exact at the netlist value; move it into the range "
		          "with --param %s=V", p->name);
		return EXIT_MODEL;
	}
	ep->range_given = 1;
	return 0;
}

/* One --runtime-param P[=MIN:MAX], checked, into *ep: 0 or the exit status. */
static int runtime_param(Arena *arena, Diag *diag, const char *spec, const Netlist *net,
                         const EmitParam *before, int n_before, EmitParam *ep)
{
	const char *eq = strchr(spec, '=');
	const char *name = eq ? arena_strndup(arena, spec, (size_t)(eq - spec)) : spec;
	const Param *p = find_runtime_param(arena, diag, net, name);
	if (!p)
		return EXIT_MODEL;
	for (int j = 0; j < n_before; j++)
		if (before[j].param == p) {
			diag_error(diag, NULL, "--runtime-param %s given twice", p->name);
			return EXIT_USAGE;
		}
	if (!value_is_scalar(&p->value)) {
		diag_error(diag, &p->loc, "--runtime-param %s: param '%s' is not a scalar", p->name, p->name);
		return EXIT_MODEL;
	}
	if (emit_c_valid_identifier(p->name)) {
		diag_error(diag, &p->loc, "--runtime-param %s: '%s' is a C or C++ keyword and cannot name a field of the params struct",
		           p->name, p->name);
		return EXIT_MODEL;
	}
	memset(ep, 0, sizeof *ep);
	ep->param = p;
	ep->nominal = p->value.v[0];
	if (eq)
		return given_range(arena, diag, spec, ep);
	default_range(ep);
	return 0;
}

/* The runtime params named on the command line, checked; returns the count or minus the
 * exit status. */
static int runtime_params(Arena *arena, Diag *diag, const Options *opt, const Netlist *net,
                          EmitParam *out)
{
	for (int i = 0; i < opt->n_runtime_params; i++) {
		int status = runtime_param(arena, diag, opt->runtime_params[i], net, out, i, &out[i]);
		if (status)
			return -status;
	}
	return opt->n_runtime_params;
}

/* The model with the given params moved to the values texts[] (as on the command line; the
 * rest as the user gave them). */
static int compile_at(Arena *arena, Diag *diag, const Options *opt, const EmitParam *const *ps,
                      const char *const *texts, int k, Model *model)
{
	const char *names[MAX_RUNTIME];
	for (int j = 0; j < k; j++)
		names[j] = ps[j]->param->name;
	ParamOverride *ov;
	int n = overrides_with(arena, opt, names, texts, k, &ov);
	if (compile_file(arena, diag, opt->file, ov, n, model)) {
		for (int j = 0; j < k; j++)
			diag_note(diag, &ps[j]->param->loc, "while compiling at %s = %s to check that it enters the model affinely",
			          names[j], texts[j]);
		return -1;
	}
	return 0;
}

/* The text the compiler is given for p near si (full precision, in p's declared unit) and,
 * in *at, the SI value that text is read as, so that the check uses exactly the value the
 * model was compiled at. */
static const char *sample(Arena *arena, Diag *diag, const Param *p, double si, double *at)
{
	const char *text = resolve_value_text(arena, p, si);
	if (isfinite(si) && !resolve_param_text(arena, diag, p, text, at))
		return text;
	diag_error(diag, &p->loc, "runtime param '%s': cannot compile at %.17g (SI) to check that it enters the model affinely",
	           p->name, si);
	return NULL;
}

/* The points of one check: k params moved together to values[q][j] (q < n_samples), each
 * sample followed by its three probes, 1, 2 and 3 EMIT_C_PROBE of the range's width from it
 * towards the middle of the range (inside it, where the netlist is meant to compile). */
typedef struct {
	int n;
	Model models[EMIT_C_MAX_POINTS];
	double values[EMIT_C_MAX_POINTS][MAX_RUNTIME];
	EmitPoint points[EMIT_C_MAX_POINTS];
} Points;

static int compile_point(Arena *arena, Diag *diag, const Options *opt, const EmitParam *const *ps, int k,
                         const double *want, int twin, Points *pts)
{
	const char *texts[MAX_RUNTIME];
	double *at = pts->values[pts->n];
	for (int j = 0; j < k; j++)
		if (!(texts[j] = sample(arena, diag, ps[j]->param, want[j], &at[j])))
			return -1;
	if (compile_at(arena, diag, opt, ps, texts, k, &pts->models[pts->n]))
		return -1;
	pts->points[pts->n] = (EmitPoint){&pts->models[pts->n].sys, at, twin};
	pts->n++;
	return 0;
}

static int compile_points(Arena *arena, Diag *diag, const Options *opt, const EmitParam *const *ps, int k,
                          double (*values)[MAX_RUNTIME], int n_samples, Points *pts)
{
	pts->n = 0;
	for (int q = 0; q < n_samples; q++) {
		if (compile_point(arena, diag, opt, ps, k, values[q], -1, pts))
			return -1;
		for (int step = 1; step <= 3; step++) {
			int twin = pts->n - 1;
			double probe[MAX_RUNTIME];
			for (int j = 0; j < k; j++) {
				double mid = (ps[j]->range[0] + ps[j]->range[1]) / 2;
				double width = ps[j]->range[1] - ps[j]->range[0];
				double toward = values[q][j] <= mid ? 1 : -1;
				probe[j] = values[q][j] + toward * step * EMIT_C_PROBE * width;
			}
			if (compile_point(arena, diag, opt, ps, k, probe, twin, pts))
				return -1;
		}
	}
	return 0;
}

static void free_points(Points *pts)
{
	for (int q = 0; q < pts->n; q++)
		model_free(&pts->models[q]);
	pts->n = 0;
}

static const char *const matrix_names[4] = {"A", "B", "C", "D"};

/* "A[4,34] (row sc.hub.dqdot.rx', column angle.x1)": the entry by its place and signals. */
static const char *entry_text(Arena *arena, const Model *m, int matrix, int row, int col)
{
	const char *const *rows = matrix < 2 ? m->state_names : m->output_names;
	const char *const *cols = matrix == 0 || matrix == 2 ? m->state_names : m->input_names;
	return arena_printf(arena, "%s[%d,%d] (row %s%s, column %s)", matrix_names[matrix], row + 1, col + 1,
	                    rows[row], matrix < 2 ? "'" : "", cols[col]);
}

/* What the check found, in words: the worst entry and how far it departs. */
static const char *finding(Arena *arena, const Model *m, const EmitAffinity *a, const Points *pts,
                           const EmitParam *const *ps, int k)
{
	const char *where = "";
	for (int j = 0; j < k; j++)
		where = arena_printf(arena, "%s%s%s = %s", where, j ? ", " : "", ps[j]->param->name,
		                     declared(arena, ps[j]->param, pts->points[a->at].values[j]));
	return arena_printf(arena, "entry %s departs from the line by %.2e at %s, %.1e of the entry's own "
	                    "size %.2e (allowed: %.1e); %d entr%s of A, B, C, D depart%s",
	                    entry_text(arena, m, a->matrix, a->row, a->col), a->deviation, where,
	                    a->deviation / a->scale, a->scale, a->allowance, a->n_bad, a->n_bad == 1 ? "y" : "ies",
	                    a->n_bad == 1 ? "s" : "");
}

static int refuse(Diag *diag, const EmitParam *ep, const char *why)
{
	const Param *p = ep->param;
	diag_error(diag, &p->loc, "runtime param '%s' does not enter the model affinely: %s", p->name, why);
	diag_note(diag, NULL, "only parameters that enter A, B, C and D affinely, like a wheel speed, can stay live; "
	          "fix '%s' with --param and generate again", p->name);
	return -1;
}

/* Every number of the generated code leaves the compiler finite: the slope too (a rounding
 * difference over a range of 1e-300 can overflow). */
static int slope_finite(const pn_ss *s)
{
	const double *m[4] = {s->A, s->B, s->C, s->D};
	size_t n[4] = {(size_t)s->nx * (size_t)s->nx, (size_t)s->nx * (size_t)s->nu, (size_t)s->ny * (size_t)s->nx,
	               (size_t)s->ny * (size_t)s->nu};
	for (int k = 0; k < 4; k++)
		for (size_t i = 0; i < n[k]; i++)
			if (!isfinite(m[k][i]))
				return 0;
	return 1;
}

/* Slope and affinity of one runtime param over its range, the others at their nominal values. */
static int check_affine(Arena *arena, Diag *diag, const Options *opt, const Model *nominal, EmitParam *ep)
{
	double values[EMIT_C_SAMPLES][MAX_RUNTIME];
	for (int q = 0; q < EMIT_C_SAMPLES; q++)
		values[q][0] = ep->range[0] + emit_c_sample_fractions[q] * (ep->range[1] - ep->range[0]);
	values[0][0] = ep->range[0];
	values[EMIT_C_SAMPLES - 1][0] = ep->range[1];
	const EmitParam *ps[1] = {ep};
	Points *pts = arena_alloc(arena, sizeof *pts);
	if (compile_points(arena, diag, opt, ps, 1, values, EMIT_C_SAMPLES, pts)) {
		free_points(pts);
		return -1;
	}
	int last = 4 * (EMIT_C_SAMPLES - 1);
	for (int q = 0; q < EMIT_C_SAMPLES; q++)
		ep->samples[q] = pts->values[4 * q][0];
	EmitAffinity a;
	int status = emit_c_slope(&nominal->sys, pts->points[0].model, pts->points[last].model, ep->samples[0],
	                          ep->samples[EMIT_C_SAMPLES - 1], &ep->slope) ||
	             emit_c_affinity(&nominal->sys, ep, 1, pts->points, pts->n, &a);
	free_points(pts);
	if (status)
		return refuse(diag, ep, "the number of states, inputs or outputs changes with it");
	ep->residual = a.ratio;
	if (a.n_bad)
		return refuse(diag, ep, arena_printf(arena, "over %s, %s", range_text(arena, ep),
		              finding(arena, nominal, &a, pts, ps, 1)));
	if (!slope_finite(&ep->slope))
		return refuse(diag, ep, arena_printf(arena, "over %s its slope is not finite: the range is too narrow "
		              "for the model's rounding", range_text(arena, ep)));
	return 0;
}

/* All runtime params moved at once to either end of their ranges: the affine prediction must
 * hold there too. */
static int check_cross_terms(Arena *arena, Diag *diag, const Options *opt, const Model *nominal,
                             EmitParam *eps, int k)
{
	const EmitParam *ps[MAX_RUNTIME];
	double values[2][MAX_RUNTIME];
	for (int j = 0; j < k; j++) {
		ps[j] = &eps[j];
		values[0][j] = eps[j].range[0];
		values[1][j] = eps[j].range[1];
	}
	Points *pts = arena_alloc(arena, sizeof *pts);
	EmitAffinity a;
	int status = compile_points(arena, diag, opt, ps, k, values, 2, pts) ? -1
	             : emit_c_affinity(&nominal->sys, eps, k, pts->points, pts->n, &a) ? -2 : 0;
	free_points(pts);
	if (status == -2)
		diag_error(diag, NULL, "runtime params moved at once: the number of states, inputs or outputs changes");
	if (status)
		return -1;
	if (!a.n_bad)
		return 0;
	const char *names = "";
	for (int j = 0; j < k; j++)
		names = arena_printf(arena, "%s%s'%s'", names, j == 0 ? "" : j + 1 < k ? ", " : " and ", eps[j].param->name);
	diag_error(diag, NULL, "runtime params %s do not enter the model affinely together: moved at once to the "
	           "ends of their ranges, %s: a product of them appears", names, finding(arena, nominal, &a, pts, ps, k));
	return -1;
}

/* The second rename failed after the first succeeded: put the first file back as it was
 * (from its hard-linked backup), or remove it if it did not exist. */
static void restore(const char *path, const char *backup, int had_backup)
{
	if (had_backup ? rename(backup, path) : unlink(path))
		diag_line(stderr, "portnet: error: could not restore '%s': %s", path, strerror(errno));
}

/* Both files, or neither: each goes to a temporary first, nothing is renamed until both are
 * written and flushed, and if the second rename fails the first is undone. */
static int write_pair(Arena *arena, const char *stem, const EmitC *e)
{
	OutFile h, c;
	const char *path_h = arena_printf(arena, "%s.h", stem), *path_c = arena_printf(arena, "%s.c", stem);
	const char *backup = arena_printf(arena, "%s.h.old.%ld", stem, (long)getpid());
	outfile_name(path_h, "-o", NULL);
	outfile_name(path_c, "-o", NULL);
	if (outfile_open(&h, path_h))
		return -1;
	if (outfile_open(&c, path_c)) {
		outfile_abort(&h);
		return -1;
	}
	emit_c_header(h.fp, e);
	emit_c_source(c.fp, e);
	if (fflush(h.fp) || ferror(h.fp) || fflush(c.fp) || ferror(c.fp)) {
		diag_line(stderr, "portnet: error: writing '%s' and '%s' failed: %s", path_h, path_c, strerror(errno));
		outfile_abort(&h);
		outfile_abort(&c);
		return -1;
	}
	int had_backup = link(path_h, backup) == 0;
	if (outfile_commit(&h)) {
		outfile_abort(&c);
		if (had_backup)
			unlink(backup);
		return -1;
	}
	int status = outfile_commit(&c);
	if (status)
		restore(path_h, backup, had_backup);
	else if (had_backup)
		unlink(backup);
	return status;
}

static const char *command_text(Arena *arena, const Options *opt, const char *name)
{
	const char *text = arena_printf(arena, "portnet emit-c %s -o DIR/%s", opt->file, name);
	for (int i = 0; i < opt->n_overrides; i++)
		text = arena_printf(arena, "%s --param %s=%s", text, opt->overrides[i].name, opt->overrides[i].value);
	for (int i = 0; i < opt->n_runtime_params; i++)
		text = arena_printf(arena, "%s --runtime-param %s", text, opt->runtime_params[i]);
	if (opt->dt)
		text = arena_printf(arena, "%s --dt %s", text, opt->dt);
	if (opt->discrete)
		text = arena_printf(arena, "%s --discrete %s", text, opt->discrete);
	if (opt->type)
		text = arena_printf(arena, "%s --type %s", text, opt->type);
	return text;
}

/* NAME from -o DIR/NAME, or NULL after a usage message. */
static const char *output_name(Arena *arena, const Options *opt, int fmu)
{
	if (!opt->output || !strcmp(opt->output, "-")) {
		if (fmu)
			diag_line(stderr, "portnet: error: emit-fmu needs -o DIR/NAME.fmu");
		else
			diag_line(stderr, "portnet: error: emit-c needs -o DIR/NAME (it writes DIR/NAME.h and DIR/NAME.c)");
		return NULL;
	}
	const char *slash = strrchr(opt->output, '/');
	const char *name = slash ? slash + 1 : opt->output;
	size_t len = strlen(name);
	if (fmu && (len < 5 || strcmp(name + len - 4, ".fmu"))) {
		diag_line(stderr, "portnet: error: emit-fmu -o %s: the file must be NAME.fmu", opt->output);
		return NULL;
	}
	if (fmu)
		name = arena_strndup(arena, name, len - 4);
	if (emit_c_valid_identifier(name) || strlen(name) > 100) {
		diag_line(stderr, "portnet: error: emit-c -o %s: NAME must be a C identifier of letters, digits and '_' "
		        "that starts with a letter and is not a keyword: it prefixes every generated symbol", opt->output);
		return NULL;
	}
	return name;
}

/* ---- --dt, --discrete, --type ------------------------------------------------------------- */

typedef struct {
	double dt;                /* s; 0 without --dt */
	DiscreteMethod method;
	int single;               /* --type float */
} Generation;

/* A time as typed: a number and a time unit ("1ms", "1e-3 s"), > 0 and finite. */
static int parse_time(const char *text, double *seconds)
{
	char *end, bad[32];
	double v = strtod(text, &end), scale, s_scale;
	Dim dim, s_dim;
	if (end == text)
		return -1;
	while (*end == ' ')
		end++;
	if (!*end || units_parse(end, &scale, &dim, bad, sizeof bad) || units_parse("s", &s_scale, &s_dim, bad, sizeof bad) ||
	    !dim_equal(dim, s_dim))
		return -1;
	*seconds = v * scale;
	return *seconds > 0 && isfinite(*seconds) ? 0 : -1;
}

static int generation_options(const Options *opt, Generation *g)
{
	memset(g, 0, sizeof *g);
	if (opt->dt && parse_time(opt->dt, &g->dt)) {
		fprintf(stderr, "portnet: error: --dt %s: a step needs a time with its unit (1ms, 1e-3 s), "
		        "greater than 0 and finite\n", opt->dt);
		return -1;
	}
	if (opt->discrete && strcmp(opt->discrete, "zoh") && strcmp(opt->discrete, "tustin")) {
		fprintf(stderr, "portnet: error: --discrete %s: zoh or tustin\n", opt->discrete);
		return -1;
	}
	if (opt->discrete && !opt->dt) {
		fprintf(stderr, "portnet: error: --discrete %s needs --dt T\n", opt->discrete);
		return -1;
	}
	g->method = opt->discrete && !strcmp(opt->discrete, "tustin") ? DISCRETE_TUSTIN : DISCRETE_ZOH;
	if (opt->type && strcmp(opt->type, "double") && strcmp(opt->type, "float")) {
		diag_line(stderr, "portnet: error: --type %s: double or float", opt->type);
		return -1;
	}
	g->single = opt->type && !strcmp(opt->type, "float");
	return 0;
}

/* The range the discrete model is interpolated over: where the model was checked affine. */
static int runtime_range(Diag *diag, const EmitParam *ep, double *lo, double *hi)
{
	(void)diag;
	*lo = ep->range[0];
	*hi = ep->range[1];
	return 0;
}

/* The discrete model, its one runtime param (if any) interpolated over its declared range. */
static int build_discrete(Diag *diag, const Generation *g, const Model *model, const EmitParam *eps, int k,
                          EmitDiscrete *d)
{
	if (k > 1) {
		diag_error(diag, NULL, "--dt with %d runtime params: the discrete model can follow one (a wheel speed); "
		           "fix the others with --param", k);
		return -1;
	}
	double lo = 0, hi = 0;
	if (k == 1 && runtime_range(diag, &eps[0], &lo, &hi))
		return -1;
	const char *why;
	if (emit_c_discrete_build(model, eps, k, k ? 0 : -1, lo, hi, g->dt, g->method, d, &why) == 0)
		return 0;
	diag_error(diag, k ? &eps[0].param->loc : NULL, "--dt %.17g s: no discrete model: %s", g->dt, why);
	return -1;
}

/* ---- provenance and channel documentation ------------------------------------------------- */

typedef struct {
	int n;
	const char *files[32], *digests[32];
} Sources;

/* path and, recursively, the files it includes ("include \"x.pn\";" lines, relative to the
 * including file), each once, with their SHA-256. The netlist was read already, so a file
 * that cannot be read now is reported, not ignored. */
static int add_source(Arena *arena, Sources *src, const char *path, int depth)
{
	for (int i = 0; i < src->n; i++)
		if (!strcmp(src->files[i], path))
			return 0;
	char hex[65];
	if (src->n == 32 || depth > 16 || sha256_file(path, hex)) {
		fprintf(stderr, "portnet: error: cannot read '%s' again to record its SHA-256\n", path);
		return -1;
	}
	src->files[src->n] = path;
	src->digests[src->n++] = arena_strdup(arena, hex);
	FILE *fp = fopen(path, "r");
	char line[1024];
	const char *slash = strrchr(path, '/');
	int status = 0;
	while (fp && !status && fgets(line, sizeof line, fp)) {
		const char *c = line + strspn(line, " \t");
		if (strncmp(c, "include", 7) || !strchr(" \t\"", c[7]))
			continue;
		c += 7 + strspn(c + 7, " \t");
		const char *end = *c == '"' ? strchr(c + 1, '"') : NULL;
		if (!end)
			continue;
		const char *inc = arena_strndup(arena, c + 1, (size_t)(end - c - 1));
		if (inc[0] != '/' && slash)
			inc = arena_printf(arena, "%.*s%s", (int)(slash - path + 1), path, inc);
		status = add_source(arena, src, inc, depth + 1);
	}
	if (fp)
		fclose(fp);
	return status;
}

static const char *const force_torque[6] = {"N", "N", "N", "N*m", "N*m", "N*m"};
static const char *const acc_units[6] = {"m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2"};

static const char *end_unit(const Netlist *net, const Endpoint *at, int c)
{
	int ch = at->first + c;
	if (at->kind == END_SOURCE)
		return net->sources[at->index].kind == SRC_MOTOR ? "N*m" : ch < 6 ? force_torque[ch] : "";
	if (at->kind == END_PROBE)
		return ch >= 6 ? "" : net->probes[at->index].quantity == OUT_ACC ? acc_units[ch] : force_torque[ch];
	return "";
}

static const char *end_what(Arena *arena, const Netlist *net, const Endpoint *at)
{
	if (at->kind == END_SOURCE) {
		const Source *src = &net->sources[at->index];
		if (src->kind == SRC_DISTURBANCE)
			return arena_printf(arena, "%s: the disturbance of the flywheel at its centre, forces and torques "
			                    "in the wheel axes (e1, e2, spin axis; docs/LANGUAGE.md, flywheel)", src->path);
		if (src->kind == SRC_MOTOR)
			return arena_printf(arena, "%s: motor torque about the spin axis, +Tm on the wheel, -Tm on the "
			                    "body it is mounted on", src->path);
		return arena_printf(arena, "%s: an external wrench on the body at that point (force, and moment about "
		                    "the point; global axes)", src->path);
	}
	if (at->kind == END_PROBE) {
		const Probe *pr = &net->probes[at->index];
		if (pr->quantity == OUT_ACC)
			return arena_printf(arena, "%s: inertial acceleration of that point (linear, then angular; global "
			                    "axes)", pr->path);
		return arena_printf(arena, "%s: the wrench the element applies through that port to what it is "
		                    "connected to (a clamp's: what the structure applies to the clamp), moment about "
		                    "the point, global axes", pr->path);
	}
	return "a signal block's channels, in the block's own units";
}

/* Per channel units and per group descriptions of the model's inputs and outputs. */
static void channel_docs(Arena *arena, const Netlist *net, const Model *m, EmitC *e)
{
	const char **iu = arena_alloc(arena, sizeof *iu * (size_t)(m->sys.nu + 1));
	const char **ou = arena_alloc(arena, sizeof *ou * (size_t)(m->sys.ny + 1));
	const char **iw = arena_alloc(arena, sizeof *iw * (size_t)(m->n_inputs + 1));
	const char **ow = arena_alloc(arena, sizeof *ow * (size_t)(m->n_outputs + 1));
	for (int g = 0; g < m->n_inputs && g < net->n_inputs; g++) {
		iw[g] = end_what(arena, net, &net->inputs[g].at);
		for (int c = 0; c < m->inputs[g].count; c++)
			iu[m->inputs[g].offset + c] = end_unit(net, &net->inputs[g].at, c);
	}
	for (int g = 0; g < m->n_outputs && g < net->n_outputs; g++) {
		ow[g] = end_what(arena, net, &net->outputs[g].at);
		for (int c = 0; c < m->outputs[g].count; c++)
			ou[m->outputs[g].offset + c] = end_unit(net, &net->outputs[g].at, c);
	}
	e->input_units = iu;
	e->output_units = ou;
	e->input_what = iw;
	e->output_what = ow;
}

/* --type float: every number must fit a float; with --dt the error is measured. */
static int single_precision(EmitC *e, EmitFloatError *error)
{
	const char *what;
	double bad;
	if (emit_c_float_fits(e, &what, &bad)) {
		diag_line(stderr, "portnet: error: --type float: %s hold %.17g, beyond a float's range "
		          "(3.4e38 in magnitude)", what, bad);
		return -1;
	}
	e->single = 1;
	if (e->discrete) {
		emit_c_float_measure(e, error);
		e->float_error = error;
	}
	return 0;
}

static int emit(Arena *arena, Diag *diag, const Options *opt, const char *name, const Netlist *net,
                Model *model, EmitParam *eps, int k, int fmu)
{
	Generation g;
	if (generation_options(opt, &g))
		return EXIT_USAGE;
	if (fmu && (g.dt <= 0 || g.method != DISCRETE_ZOH)) {
		diag_line(stderr, "portnet: error: emit-fmu needs --dt T (its co-simulation steps the exact zero-order hold)");
		return EXIT_USAGE;
	}
	for (int j = 0; j < k; j++)
		if (check_affine(arena, diag, opt, model, &eps[j]))
			return EXIT_MODEL;
	if (k > 1 && check_cross_terms(arena, diag, opt, model, eps, k))
		return EXIT_MODEL;
	EmitDiscrete discrete;
	if (g.dt > 0 && build_discrete(diag, &g, model, eps, k, &discrete))
		return EXIT_MODEL;
	Sources src = {0};
	if (add_source(arena, &src, opt->file, 0)) {
		if (g.dt > 0)
			emit_c_discrete_free(&discrete);
		return EXIT_MODEL;
	}
	EmitC e = {name, opt->file, command_text(arena, opt, name), net, model, k, eps, g.dt > 0 ? &discrete : NULL,
	           PN_VERSION, src.n, src.files, src.digests, NULL, NULL, NULL, NULL, 0, NULL};
	channel_docs(arena, net, model, &e);
	EmitFloatError float_error;
	if (g.single && single_precision(&e, &float_error)) {
		if (g.dt > 0)
			emit_c_discrete_free(&discrete);
		return EXIT_MODEL;
	}
	int status = (fmu ? cli_fmu_package(arena, opt->output, &e) : write_pair(arena, opt->output, &e)) ? EXIT_MODEL : 0;
	if (g.dt > 0)
		emit_c_discrete_free(&discrete);
	if (status)
		return status;
	for (int j = 0; j < k; j++) {
		const Param *p = eps[j].param;
		printf("%s: affine over %s%s\n", p->name, range_text(arena, &eps[j]), eps[j].range_given ? ""
		       : " (the default range, the netlist value -/+ 50 %; state another with --runtime-param P=MIN:MAX)");
	}
	return 0;
}

static int run(const Options *opt, Arena *arena, Diag *diag, int fmu)
{
	const char *name = output_name(arena, opt, fmu);
	if (!name)
		return EXIT_USAGE;
	Netlist net;
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	EmitParam eps[MAX_RUNTIME];
	int k = runtime_params(arena, diag, opt, &net, eps);
	if (k < 0)
		return -k;
	Model model;
	if (compile_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &model))
		return EXIT_MODEL;
	int status = emit(arena, diag, opt, name, &net, &model, eps, k, fmu);
	for (int j = 0; j < k; j++)
		pn_ss_destroy(&eps[j].slope);
	model_free(&model);
	return status;
}

int cli_emit_c(const Options *opt, Arena *arena, Diag *diag)
{
	return run(opt, arena, diag, 0);
}

int cli_emit_fmu(const Options *opt, Arena *arena, Diag *diag)
{
	return run(opt, arena, diag, 1);
}
