/* vary.c — see vary.h. */
#include "vary.h"

#include <math.h>
#include <string.h>

#include "resolve.h"

static const Param *find_param(const Netlist *net, const char *name)
{
	for (int i = 0; i < net->n_params; i++)
		if (!strcmp(net->params[i].name, name))
			return &net->params[i];
	return NULL;
}

/* Splits "NAME=A:B:C" into the name and three parts (arena copies); -1 if it has another shape. */
static int split_spec(Arena *arena, const char *spec, const char **name, char *parts[3])
{
	const char *eq = strchr(spec, '=');
	parts[0] = parts[1] = parts[2] = NULL;
	if (!eq)
		return -1;
	char *rest = arena_strdup(arena, eq + 1);
	for (int i = 0; i < 3 && rest; i++) {
		parts[i] = rest;
		rest = strchr(rest, ':');
		if (rest)
			*rest++ = '\0';
		if (i == 2 && rest)
			parts[2] = NULL;
	}
	*name = arena_strndup(arena, spec, (size_t)(eq - spec));
	return parts[2] ? 0 : -1;
}

int vary_parse(Arena *arena, Diag *diag, const Netlist *net, const char *spec, Vary *vary)
{
	memset(vary, 0, sizeof *vary);
	char *parts[3];
	if (split_spec(arena, spec, &vary->name, parts)) {
		diag_error(diag, NULL, "--vary needs NAME=START:STEP:STOP, got '%s'", spec);
		return -2;
	}
	const Param *p = find_param(net, vary->name);
	if (!p) {
		diag_error(diag, NULL, "--vary %s: the netlist has no top-level param '%s'", vary->name, vary->name);
		return -1;
	}
	double v[3];
	for (int i = 0; i < 3; i++)
		if (resolve_option_text(arena, diag, "--vary", p, parts[i], &v[i]))
			return -1;
	if (v[1] == 0 || (v[2] - v[0]) / v[1] < -1e-9) {
		diag_error(diag, NULL, "--vary %s: the step must be non-zero and lead from START to STOP", vary->name);
		return -2;
	}
	double count = floor((v[2] - v[0]) / v[1] + 1e-9) + 1;
	if (count > VARY_MAX_VALUES) {
		diag_error(diag, NULL, count < 1e15 ? "--vary %s: %.0f values is more than the limit of %d"
		                                     : "--vary %s: %.3g values is more than the limit of %d",
		           vary->name, count, VARY_MAX_VALUES);
		return -2;
	}
	vary->n = (int)count;
	vary->unit = p->unit;
	vary->param = p;
	vary->si = arena_alloc(arena, sizeof(double) * (size_t)vary->n);
	vary->declared = arena_alloc(arena, sizeof(double) * (size_t)vary->n);
	for (int k = 0; k < vary->n; k++) {
		vary->si[k] = v[0] + k * v[1];
		vary->declared[k] = vary->si[k] / p->unit_scale;
	}
	return 0;
}

int vary_overrides(Arena *arena, const Options *opt, const Vary *vary, int k, ParamOverride **out)
{
	int n = opt->n_overrides;
	if (!vary) {
		*out = (ParamOverride *)opt->overrides;
		return n;
	}
	ParamOverride *ov = arena_alloc(arena, sizeof *ov * (size_t)(n + 1));
	memcpy(ov, opt->overrides, sizeof *ov * (size_t)n);
	ov[n].name = vary->name;
	ov[n].value = resolve_value_text(arena, vary->param, vary->si[k]);
	*out = ov;
	return n + 1;
}

const char *vary_step_text(Arena *arena, const Vary *vary, int k)
{
	if (!vary)
		return "";
	return arena_printf(arena, "%s = %.6g%s%s", vary->name, vary->declared[k], vary->unit ? " " : "",
	                    vary->unit ? vary->unit : "");
}

int vary_from_options(Arena *arena, Diag *diag, const Options *opt, Vary *vary)
{
	Netlist net;
	int bad = resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net) ? -1
	          : vary_parse(arena, diag, &net, opt->vary, vary);
	if (!bad)
		return 0;
	return bad == -2 ? EXIT_USAGE : EXIT_MODEL;
}
