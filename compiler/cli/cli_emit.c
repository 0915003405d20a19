/* cli_emit.c — `portnet emit-c FILE -o DIR/NAME [--param N=V]... [--runtime-param P]...`.
 *
 * Compiles the netlist at its values; for each runtime parameter p compiles it twice more,
 * at p0 / 2 and 2 p0 (-1 and 2 declared units when p0 = 0): Omega = 30 Hz gives 15, 30 and
 * 60 Hz. The samples keep p0's sign, so a parameter that must be positive (a mass, an
 * inertia) still compiles, and they are not symmetric about p0, so a term odd about p0,
 * like (p - p0)^3, cannot pass. From them: the check that p enters affinely and its slope
 * (emit_c.h); with several, once more with all moved at once, for cross terms p_j p_k.
 * Then writes DIR/NAME.h and DIR/NAME.c, both or neither. */
#include <errno.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "emit_c.h"
#include "resolve.h"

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

/* The runtime params named on the command line, checked; returns the count or -1. */
static int runtime_params(Arena *arena, Diag *diag, const Options *opt, const Netlist *net,
                          EmitParam *out)
{
	for (int i = 0; i < opt->n_runtime_params; i++) {
		const Param *p = find_runtime_param(arena, diag, net, opt->runtime_params[i]);
		if (!p)
			return -1;
		for (int j = 0; j < i; j++)
			if (out[j].param == p) {
				diag_error(diag, NULL, "--runtime-param %s given twice", p->name);
				return -1;
			}
		if (!value_is_scalar(&p->value)) {
			diag_error(diag, &p->loc, "--runtime-param %s: param '%s' is not a scalar", p->name, p->name);
			return -1;
		}
		if (emit_c_valid_identifier(p->name)) {
			diag_error(diag, &p->loc, "--runtime-param %s: '%s' is a C or C++ keyword and cannot name a field of the params struct",
			           p->name, p->name);
			return -1;
		}
		memset(&out[i], 0, sizeof out[i]);
		out[i].param = p;
		out[i].nominal = p->value.v[0];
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

/* A sample of p near si: the text the compiler is given (a bare number, in p's declared
 * unit) and the SI value that text is read as, so that the slope uses exactly the value the
 * model was compiled at. */
static int sample(Arena *arena, Diag *diag, EmitParam *ep, int k, double si)
{
	const Param *p = ep->param;
	ep->texts[k] = resolve_value_text(arena, p, si);
	if (isfinite(si) && !resolve_param_text(arena, diag, p, ep->texts[k], &ep->samples[k]))
		return 0;
	diag_error(diag, &p->loc, "runtime param '%s': cannot compile at %.17g (SI) to check that it enters the model affinely",
	           p->name, si);
	return -1;
}

static int refuse(Diag *diag, const EmitParam *ep, const char *why)
{
	const Param *p = ep->param;
	diag_error(diag, &p->loc, "runtime param '%s' does not enter the model affinely: %s", p->name, why);
	diag_note(diag, NULL, "only parameters that enter A, B, C and D affinely, like a wheel speed, can stay live; "
	          "fix '%s' with --param and generate again", p->name);
	return -1;
}

/* Slope and affinity of one runtime param, the others at their nominal values. */
static int check_affine(Arena *arena, Diag *diag, const Options *opt, const Model *nominal, EmitParam *ep)
{
	const Param *p = ep->param;
	double lo = ep->nominal / 2, hi = 2 * ep->nominal;
	if (ep->nominal == 0) {
		lo = -p->unit_scale;
		hi = 2 * p->unit_scale;
	}
	if (lo > hi) {
		double t = lo;
		lo = hi;
		hi = t;
	}
	ep->samples[1] = ep->nominal;
	if (sample(arena, diag, ep, 0, lo) || sample(arena, diag, ep, 2, hi))
		return -1;
	Model low, high;
	const EmitParam *ps[1] = {ep};
	if (compile_at(arena, diag, opt, ps, &ep->texts[0], 1, &low))
		return -1;
	if (compile_at(arena, diag, opt, ps, &ep->texts[2], 1, &high)) {
		model_free(&low);
		return -1;
	}
	int status = emit_c_slope(&low.sys, &nominal->sys, &high.sys, ep->samples, &ep->slope, &ep->residual);
	model_free(&low);
	model_free(&high);
	if (status)
		return refuse(diag, ep, "the number of states, inputs or outputs changes with it");
	if (!(ep->residual <= EMIT_C_AFFINE_TOL)) {
		const char *unit = p->unit ? p->unit : "(SI)";
		return refuse(diag, ep, arena_printf(arena, "at its netlist value the model departs from the line through "
		              "its values at %s = %.6g %s and %.6g %s by %.1e of a matrix's largest entry (limit %.0e)",
		              p->name, ep->samples[0] / p->unit_scale, unit, ep->samples[2] / p->unit_scale, unit,
		              ep->residual, EMIT_C_AFFINE_TOL));
	}
	return 0;
}

/* All runtime params moved at once to their upper samples: the affine prediction must hold. */
static int check_cross_terms(Arena *arena, Diag *diag, const Options *opt, const Model *nominal,
                             EmitParam *eps, int k)
{
	const EmitParam *ps[MAX_RUNTIME];
	const char *texts[MAX_RUNTIME];
	double step[MAX_RUNTIME];
	for (int j = 0; j < k; j++) {
		ps[j] = &eps[j];
		texts[j] = eps[j].texts[2];
		step[j] = eps[j].samples[2] - eps[j].nominal;
	}
	Model moved;
	if (compile_at(arena, diag, opt, ps, texts, k, &moved))
		return -1;
	double residual = emit_c_cross_residual(&nominal->sys, &moved.sys, eps, step, k);
	model_free(&moved);
	if (residual <= EMIT_C_AFFINE_TOL)
		return 0;
	const char *names = "";
	for (int j = 0; j < k; j++)
		names = arena_printf(arena, "%s%s'%s'", names, j == 0 ? "" : j + 1 < k ? ", " : " and ", eps[j].param->name);
	diag_error(diag, NULL, "runtime params %s do not enter the model affinely together: moved at once, the "
	           "model departs from the sum of their separate slopes by %.1e of a matrix's largest entry "
	           "(limit %.0e): a product of them appears", names, residual, EMIT_C_AFFINE_TOL);
	return -1;
}

/* The second rename failed after the first succeeded: put the first file back as it was
 * (from its hard-linked backup), or remove it if it did not exist. */
static void restore(const char *path, const char *backup, int had_backup)
{
	if (had_backup ? rename(backup, path) : unlink(path))
		fprintf(stderr, "portnet: error: could not restore '%s': %s\n", path, strerror(errno));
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
		fprintf(stderr, "portnet: error: writing '%s' and '%s' failed: %s\n", path_h, path_c, strerror(errno));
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
	return text;
}

/* NAME from -o DIR/NAME, or NULL after a usage message. */
static const char *output_name(const Options *opt)
{
	if (!opt->output || !strcmp(opt->output, "-")) {
		fprintf(stderr, "portnet: error: emit-c needs -o DIR/NAME (it writes DIR/NAME.h and DIR/NAME.c)\n");
		return NULL;
	}
	const char *slash = strrchr(opt->output, '/');
	const char *name = slash ? slash + 1 : opt->output;
	if (emit_c_valid_identifier(name) || strlen(name) > 100) {
		fprintf(stderr, "portnet: error: emit-c -o %s: NAME must be a C identifier of letters, digits and '_' "
		        "that starts with a letter and is not a keyword: it prefixes every generated symbol\n", opt->output);
		return NULL;
	}
	return name;
}

static int emit(Arena *arena, Diag *diag, const Options *opt, const char *name, const Netlist *net,
                Model *model, EmitParam *eps, int k)
{
	for (int j = 0; j < k; j++)
		if (check_affine(arena, diag, opt, model, &eps[j]))
			return EXIT_MODEL;
	if (k > 1 && check_cross_terms(arena, diag, opt, model, eps, k))
		return EXIT_MODEL;
	EmitC e = {name, opt->file, command_text(arena, opt, name), net, model, k, eps};
	return write_pair(arena, opt->output, &e) ? EXIT_MODEL : 0;
}

int cli_emit_c(const Options *opt, Arena *arena, Diag *diag)
{
	const char *name = output_name(opt);
	if (!name)
		return EXIT_USAGE;
	Netlist net;
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	EmitParam eps[MAX_RUNTIME];
	int k = runtime_params(arena, diag, opt, &net, eps);
	if (k < 0)
		return EXIT_MODEL;
	Model model;
	if (compile_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &model))
		return EXIT_MODEL;
	int status = emit(arena, diag, opt, name, &net, &model, eps, k);
	for (int j = 0; j < k; j++)
		pn_ss_destroy(&eps[j].slope);
	model_free(&model);
	return status;
}
