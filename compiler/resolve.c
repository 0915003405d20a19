/* resolve.c — statements to the resolved netlist: params (with command-line overrides),
 * includes, modules, instances and their placement, connections, clamps, motors, ports, inputs
 * and outputs. A block statement goes to declare.c (elements, frames) or declare_signals.c
 * (control blocks, wires); analysis blocks, once everything else is resolved, to
 * declare_analysis.c; names, paths and expressions are scope.c's. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "resolve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "budget.h"
#include "declare.h"
#include "declare_analysis.h"
#include "declare_signals.h"
#include "resolve_share.h"
#include "scope.h"

enum { RESOLVE_MAX_DEPTH = 32, RESOLVE_MAX_INCLUDES = 64 };

/* ---- params ------------------------------------------------------------------------------ */
/* The unit a param was written in, so that a bare command-line value can use it. */
static void declared_unit(const Expr *e, Param *p)
{
	p->unit = NULL;
	p->unit_scale = 1;
	if (e->kind == EX_NEG)
		e = e->a[0];
	if (e->kind != EX_WITHUNIT)
		return;
	Dim dim;
	char bad[32];
	if (units_parse(e->a[1]->text, &p->unit_scale, &dim, bad, sizeof bad) == 0)
		p->unit = e->a[1]->text;
	else
		p->unit_scale = 1;
}

static const ParamOverride *find_override(Resolver *r, const char *name)
{
	for (int i = 0; i < r->n_overrides; i++)
		if (!strcmp(r->overrides[i].name, name)) {
			r->override_used[i] = 1;
			return &r->overrides[i];
		}
	return NULL;
}

/* Names for the dimensions a param commonly has, and the unit to suggest writing. */
static const struct {
	signed char half[DIM_N];     /* m, kg, s, rad, times two */
	const char *name, *suggest;
} quantities[] = {
	{{0, 0, -2, 2}, "a frequency", "Hz"},        {{0, 0, 2, 0}, "a time", "s"},
	{{2, 0, 0, 0}, "a length", "m"},             {{0, 2, 0, 0}, "a mass", "kg"},
	{{0, 0, 0, 2}, "an angle", "deg"},           {{2, 2, -4, 0}, "a force", "N"},
	{{4, 2, -4, 0}, "a torque", "N*m"},          {{0, 2, -4, 0}, "a stiffness", "N/m"},
	{{4, 2, -4, -2}, "an angular stiffness", "N*m/rad"}, {{0, 2, -2, 0}, "a damping", "N*s/m"},
	{{4, 2, 0, 0}, "an inertia", "kg*m^2"},      {{2, 0, -2, 0}, "a velocity", "m/s"},
	{{2, 0, -4, 0}, "an acceleration", "m/s^2"},
};

/* "--param Omega1=20: 'Omega1' is a frequency (rad/s) declared without a unit; write the
 * unit, e.g. Omega1=20Hz": a bare number for such a param would silently be SI. */
static void refuse_bare_number(Resolver *r, const Param *p, const char *option, const char *text)
{
	char buf[64];
	const char *si = units_si_text(p->value.dim[0], buf, sizeof buf);
	const char *name = NULL, *suggest = si;
	for (size_t i = 0; i < sizeof quantities / sizeof quantities[0]; i++)
		if (!memcmp(quantities[i].half, p->value.dim[0].half, sizeof quantities[i].half)) {
			name = quantities[i].name;
			suggest = quantities[i].suggest;
		}
	if (!si)
		si = dim_format(p->value.dim[0], buf, sizeof buf);   /* a half power: no unit to write */
	const char *what = name ? arena_printf(r->arena, "%s (%s)", name, si) : arena_printf(r->arena, "a quantity in %s", si);
	const char *example = suggest ? arena_printf(r->arena, ", e.g. %s=%s%s", p->name, text, suggest) : "";
	diag_error(r->diag, NULL, "%s %s=%s: '%s' is %s declared without a unit; write the unit%s", option, p->name,
	           text, p->name, what, example);
	if (p->loc.file)
		diag_note(r->diag, &p->loc, "'%s' is declared here", p->name);
}

/* VALUE text as typed on the command line, parsed as an expression in scope s; a bare
 * number is read in the unit p was declared with, and refused if p has a dimension but was
 * declared without a unit (0 is 0 in every unit). */
static int value_from_text(Resolver *r, Scope *s, const Param *p, const char *option, const char *text,
                           Value *out)
{
	char *label = arena_printf(r->arena, "%s %s", option, p->name);
	int errors = r->diag->errors;
	Expr *e = parse_expr_string(r->arena, r->diag, label, text);
	if (!e) {
		if (r->diag->errors == errors)   /* not already explained by the parser */
			diag_error(r->diag, NULL, "%s %s=%s: not a value", option, p->name, text);
		return -1;
	}
	Value v;
	if (scope_eval(r, s, &s->frame, NULL, 0, e, &v))
		return -1;
	if (value_is_scalar(&v) && dim_is_none(v.dim[0]) && value_is_scalar(&p->value) &&
	    !dim_is_none(p->value.dim[0])) {
		if (!p->unit && v.v[0] != 0.0) {
			refuse_bare_number(r, p, option, text);
			return -1;
		}
		v.v[0] *= p->unit_scale;
		v.dim[0] = p->value.dim[0];
	}
	if (v.rows != p->value.rows || v.cols != p->value.cols ||
	    (value_is_scalar(&v) && !dim_equal(v.dim[0], p->value.dim[0]))) {
		char want[64], got[64];
		diag_error(r->diag, NULL, "%s %s=%s: expected %s%s%s%s, found %s", option, p->name, text,
		           p->unit ? p->unit : dim_format(p->value.dim[0], want, sizeof want),
		           p->unit ? " (" : "", p->unit ? dim_format(p->value.dim[0], want, sizeof want) : "",
		           p->unit ? ")" : "", dim_format(v.dim[0], got, sizeof got));
		return -1;
	}
	*out = v;
	return 0;
}

int resolve_option_text(Arena *arena, Diag *diag, const char *option, const Param *p, const char *text,
                        double *si)
{
	Resolver r = {0};
	r.arena = arena;
	r.diag = diag;
	Scope top = {0};
	top.prefix = "";
	transform_identity(&top.frame);
	Value v;
	if (!value_is_scalar(&p->value)) {
		diag_error(diag, NULL, "%s %s: param '%s' is not a scalar", option, p->name, p->name);
		return -1;
	}
	if (value_from_text(&r, &top, p, option, text, &v))
		return -1;
	*si = v.v[0];
	return 0;
}

const char *resolve_value_text(Arena *arena, const Param *p, double si)
{
	char buf[64];
	const char *unit = p->unit ? p->unit : units_si_text(p->value.dim[0], buf, sizeof buf);
	return arena_printf(arena, "%.17g%s%s", si / p->unit_scale, unit && *unit ? " " : "", unit ? unit : "");
}

int resolve_param_text(Arena *arena, Diag *diag, const Param *p, const char *text, double *si)
{
	return resolve_option_text(arena, diag, "--param", p, text, si);
}

static int apply_override(Resolver *r, Scope *s, const ParamOverride *ov, Param *p)
{
	return value_from_text(r, s, p, "--param", ov->value, &p->value);
}

enum { RESOLVE_MAX_UNCERTAIN = 64 };   /* one bit each in a ValueDeps */

/* One end of `uncertain (LO, HI)`: a scalar in the param's dimension. */
static int range_end(Resolver *r, Scope *s, const Param *p, const Expr *e, double *si)
{
	Value v;
	if (scope_eval(r, s, &s->frame, NULL, 0, e, &v))
		return -1;
	if (v.dep) {
		diag_error(r->diag, &e->loc, "the range of '%s' depends on an uncertain param", p->name);
		return -1;
	}
	char want[64];
	const char *unit = p->unit ? p->unit : dim_format(p->value.dim[0], want, sizeof want);
	if (!value_is_scalar(&v) || value_check_dim(r->diag, &e->loc, arena_printf(r->arena, "the range of '%s'", p->name),
	                                            &v, p->value.dim[0], unit))
		return value_is_scalar(&v) ? -1 : (diag_error(r->diag, &e->loc, "the range of '%s' needs scalars", p->name), -1);
	*si = v.v[0];
	return 0;
}

/* `uncertain 20 %` (0 < 20 < 100, symmetric about the value), `uncertain (LO, HI)` or
 * `varying (LO, HI)` in the param's unit, the value inside. Sets p->range, lo, hi. */
/* "50 Hz": a value in the unit the param was written in, for messages. */
static const char *in_unit(Resolver *r, const Param *p, double si)
{
	char buf[64];
	const char *unit = p->unit ? p->unit : units_si_text(p->value.dim[0], buf, sizeof buf);
	return arena_printf(r->arena, "%g%s%s", si / p->unit_scale, unit && *unit ? " " : "", unit ? unit : "");
}

static int read_range(Resolver *r, Scope *s, const Stmt *st, Param *p)
{
	const Expr *e = st->range;
	const char *word = st->range_kind == PR_VARYING ? "varying" : "uncertain";
	if (!value_is_scalar(&p->value)) {
		diag_error(r->diag, &st->value->loc, "an %s param must be a scalar", word);
		return -1;
	}
	if (p->value.dep) {
		diag_error(r->diag, &st->value->loc, "the value of %s param '%s' depends on an uncertain param",
		           word, p->name);
		return -1;
	}
	double x = p->value.v[0];
	if (st->range_kind == PR_PERCENT) {
		Value v;
		if (scope_eval(r, s, &s->frame, NULL, 0, e, &v))
			return -1;
		if (!value_is_scalar(&v) || !dim_is_none(v.dim[0]) || v.dep) {
			diag_error(r->diag, &e->loc, "'uncertain ... %%' needs a plain number of percent");
			return -1;
		}
		if (!(v.v[0] > 0 && v.v[0] < 100)) {
			diag_error(r->diag, &e->loc, "an uncertainty of %g %% is outside (0 %%, 100 %%)", v.v[0]);
			return -1;
		}
		if (x == 0) {
			diag_error(r->diag, &e->loc, "'%s' is 0: a relative uncertainty needs a non-zero value; write (LO, HI)", p->name);
			return -1;
		}
		double d = fabs(x) * v.v[0] / 100;
		p->lo = x - d;
		p->hi = x + d;
		p->percent = v.v[0];
	} else {
		if (e->kind != EX_TUPLE || e->n != 2) {
			diag_error(r->diag, &e->loc, "'%s' needs a range (LO, HI) in the unit of '%s'%s", word, p->name,
			           st->range_kind == PR_VARYING ? "" : ", or a percentage (20 %)");
			return -1;
		}
		if (range_end(r, s, p, e->a[0], &p->lo) || range_end(r, s, p, e->a[1], &p->hi))
			return -1;
		if (!(p->lo < p->hi)) {
			diag_error(r->diag, &e->loc, "the range of '%s' is empty: LO = %s is not below HI = %s", p->name,
			           in_unit(r, p, p->lo), in_unit(r, p, p->hi));
			return -1;
		}
		if (x < p->lo || x > p->hi) {
			diag_error(r->diag, &st->value->loc, "the value of '%s', %s, is outside its range (%s, %s)",
			           p->name, in_unit(r, p, x), in_unit(r, p, p->lo), in_unit(r, p, p->hi));
			return -1;
		}
	}
	p->range = st->range_kind;
	p->range_loc = e->loc;
	return 0;
}

/* An uncertain param not fixed by --param gets its bit: every value computed from it knows. */
static int add_uncertain(Resolver *r, Param *p)
{
	Netlist *net = r->net;
	if (net->n_uncertain == RESOLVE_MAX_UNCERTAIN) {
		diag_error(r->diag, &p->range_loc, "more than %d uncertain params", RESOLVE_MAX_UNCERTAIN);
		return -1;
	}
	if (!net->uncertain)
		net->uncertain = arena_alloc(r->arena, sizeof(int) * RESOLVE_MAX_UNCERTAIN);
	p->uncertain = net->n_uncertain;
	net->uncertain[net->n_uncertain++] = net->n_params;   /* the index it is about to take */
	p->value.dep = 1ull << p->uncertain;
	p->value.nonlin = 0;
	return 0;
}

static int resolve_param(Resolver *r, Scope *s, const Stmt *st, int top)
{
	Value v;
	int failed = scope_eval(r, s, &s->frame, NULL, 0, st->value, &v);
	Symbol *sym = scope_add(r, s, st->name, SYM_PARAM, &st->name_loc);
	if (!sym)
		return -1;
	if (failed) {
		sym->poisoned = 1;
		return -1;
	}
	sym->param.name = st->name;
	sym->param.value = v;
	sym->param.loc = st->name_loc;
	declared_unit(st->value, &sym->param);
	top &= !s->owner;   /* a loop body's params are the iteration's, not the netlist's */
	if (st->range_kind != PR_NONE && !top) {
		diag_error(r->diag, &st->range->loc, "'%s' can only be %s at the top level of the netlist", st->name,
		           st->range_kind == PR_VARYING ? "varying" : "uncertain");
		sym->poisoned = 1;
		return -1;
	}
	if (st->range_kind != PR_NONE && read_range(r, s, st, &sym->param)) {
		sym->poisoned = 1;
		return -1;
	}
	const ParamOverride *ov = top ? find_override(r, st->name) : NULL;
	if (ov && apply_override(r, s, ov, &sym->param))
		return -1;
	sym->param.fixed = sym->param.range == PR_NONE ? 0 : ov ? 1 : r->diag->nominal_only ? 2 : 0;
	if (sym->param.range != PR_NONE && !sym->param.fixed && add_uncertain(r, &sym->param))
		return -1;
	if (top) {
		Netlist *net = r->net;
		Param *p = scope_push(r, (void **)&net->params, &net->n_params, &r->cap_params, sizeof *p);
		*p = sym->param;
	}
	return 0;
}

/* ---- statements ---------------------------------------------------------------------------- */
static int resolve_stmts(Resolver *r, Scope *s, Stmt **stmts, int n, int top);

static const char *dir_of(Resolver *r, const char *path)
{
	const char *slash = strrchr(path, '/');
	return slash ? arena_strndup(r->arena, path, (size_t)(slash - path + 1)) : "";
}

/* The include search path (resolve.h): set once by the command line, like the environment. */
static const char *const *search_dirs;
static int n_search_dirs;

void resolve_set_search_path(const char *const *dirs, int n)
{
	search_dirs = dirs;
	n_search_dirs = n;
}

static const char *in_dir(Resolver *r, const char *dir, size_t len, const char *name)
{
	if (len == 0)
		return NULL;
	return arena_printf(r->arena, "%.*s%s%s", (int)len, dir, dir[len - 1] == '/' ? "" : "/", name);
}

/* The file an include names: the first of the search path (resolve.h) that exists, else NULL
 * after an error naming every path tried. */
static const char *find_include(Resolver *r, const Stmt *st)
{
	if (st->name[0] == '/')
		return st->name;
	const char *from = st->loc.file ? st->loc.file : "";
	const char *env = getenv(RESOLVE_PATH_ENV);
	const char *tried = "";
	for (int i = -1; ; i++) {
		const char *path;
		if (i < 0)
			path = arena_printf(r->arena, "%s%s", dir_of(r, from), st->name);
		else if (i < n_search_dirs)
			path = in_dir(r, search_dirs[i], strlen(search_dirs[i]), st->name);
		else if (env && *env) {
			const char *colon = strchr(env, ':');
			size_t len = colon ? (size_t)(colon - env) : strlen(env);
			path = in_dir(r, env, len, st->name);
			env = colon ? colon + 1 : NULL;
		} else
			break;
		if (!path)
			continue;
		if (access(path, F_OK) == 0)
			return path;
		tried = arena_printf(r->arena, "%s%s'%s'", tried, *tried ? ", " : "", path);
	}
	diag_error(r->diag, &st->loc, "cannot find '%s': tried %s (-I DIR and %s=DIR:DIR add places to look)",
	           st->name, tried, RESOLVE_PATH_ENV);
	return NULL;
}

static int resolve_include(Resolver *r, Scope *s, const Stmt *st, int top)
{
	const char *path = find_include(r, st);
	if (!path)
		return -1;
	char *real = realpath(path, NULL);
	const char *key = real ? arena_strdup(r->arena, real) : path;
	free(real);
	for (int i = 0; i < r->n_files; i++)
		if (!strcmp(r->files[i], key)) {
			if (i == r->n_files - 1) {
				diag_error(r->diag, &st->loc, "include cycle: '%s' includes itself", st->name);
				return -1;
			}
			const char *chain = "";   /* the files of the cycle, by their last path part */
			for (int k = i; k < r->n_files; k++) {
				const char *base = strrchr(r->files[k], '/');
				chain = arena_printf(r->arena, "%s'%s' -> ", chain, base ? base + 1 : r->files[k]);
			}
			diag_error(r->diag, &st->loc, "include cycle: %s'%s'", chain, st->name);
			return -1;
		}
	if (r->n_files >= RESOLVE_MAX_INCLUDES) {
		diag_error(r->diag, &st->loc, "includes nested too deeply (limit %d)", RESOLVE_MAX_INCLUDES);
		return -1;
	}
	Unit unit;
	if (parse_file(r->arena, r->diag, path, &st->loc, &unit))
		return -1;
	r->files[r->n_files++] = key;
	int status = resolve_stmts(r, s, unit.stmts, unit.n_stmts, top);
	r->n_files--;
	return status;
}

static int resolve_connect(Resolver *r, Scope *s, const Stmt *st)
{
	PortRef a, b;
	if (scope_port(r, s, st->a, &a) | scope_port(r, s, st->b, &b))
		return -1;
	const Element *ea = &r->net->elements[a.element], *eb = &r->net->elements[b.element];
	const Port *pa = &ea->ports[a.port], *pb = &eb->ports[b.port];
	double dist = vec3_dist(pa->pos, pb->pos);
	if (dist > 1e-9 * fmax(1, fmax(fabs(pa->pos[0]) + fabs(pa->pos[1]) + fabs(pa->pos[2]), 1))) {
		diag_error(r->diag, &st->loc,
		           "ports do not coincide: %s.%s is at (%.6g, %.6g, %.6g) m and %s.%s at (%.6g, %.6g, %.6g) m, %.6g m apart",
		           ea->path, pa->name, pa->pos[0], pa->pos[1], pa->pos[2], eb->path, pb->name,
		           pb->pos[0], pb->pos[1], pb->pos[2], dist);
		return -1;
	}
	if (a.element == b.element) {
		diag_error(r->diag, &st->loc, "%s '%s' is connected to itself", ea->kind_name, ea->path);
		return -1;
	}
	Netlist *net = r->net;
	Connection *c = scope_push(r, (void **)&net->connections, &net->n_connections,
	                              &r->cap_connections, sizeof *c);
	*c = (Connection){a, b, st->loc};
	return 0;
}

static int resolve_clamp(Resolver *r, Scope *s, const Stmt *st)
{
	PortRef at;
	if (scope_port(r, s, st->a, &at))
		return -1;
	Netlist *net = r->net;
	Clamp *c = scope_push(r, (void **)&net->clamps, &net->n_clamps, &r->cap_clamps, sizeof *c);
	*c = (Clamp){st->name ? arena_printf(r->arena, "%s%s", s->prefix, st->name) : NULL, at, st->loc};
	if (st->name) {
		Symbol *sym = scope_add(r, s, st->name, SYM_CLAMP, &st->name_loc);
		if (!sym)
			return -1;
		sym->index = net->n_clamps - 1;
	}
	return 0;
}

static int check_motor(Resolver *r, const Stmt *st, int wheel, int body)
{
	const Element *w = &r->net->elements[wheel], *b = &r->net->elements[body];
	if (w->kind != EL_FLYWHEEL) {
		diag_error(r->diag, &st->a->loc, "motor '%s' must drive a flywheel, and '%s' is a %s",
		           st->name, w->path, w->kind_name);
		return -1;
	}
	if (wheel == body) {
		diag_error(r->diag, &st->b->loc, "motor '%s' must react on another body than its wheel '%s'", st->name, w->path);
		return -1;
	}
	if (!element_is_rigid(b) || b->kind == EL_APPENDAGE) {
		diag_error(r->diag, &st->b->loc, "motor '%s' must react on a body, and '%s' is a %s",
		           st->name, b->path, b->kind_name);
		return -1;
	}
	return 0;
}

static int resolve_motor(Resolver *r, Scope *s, const Stmt *st)
{
	Symbol *sym = scope_add(r, s, st->name, SYM_MOTOR, &st->name_loc);
	if (!sym)
		return -1;
	int wheel, body;
	if ((scope_element(r, s, st->a, &wheel) | scope_element(r, s, st->b, &body)) ||
	    check_motor(r, st, wheel, body)) {
		sym->poisoned = 1;
		return -1;
	}
	sym->index = scope_add_source(r, SRC_MOTOR, arena_printf(r->arena, "%s%s", s->prefix, st->name), wheel,
	                        -1, 1, &st->loc);
	r->net->sources[sym->index].reaction = body;
	return 0;
}

static int resolve_export_port(Resolver *r, Scope *s, const Stmt *st)
{
	PortRef ref;
	if (scope_port(r, s, st->a, &ref))
		return -1;
	Symbol *sym = scope_add(r, s, st->name, SYM_PORT, &st->name_loc);
	if (!sym)
		return -1;
	sym->port = ref;
	Netlist *net = r->net;
	ExportedPort *e = scope_push(r, (void **)&net->exports, &net->n_exports, &r->cap_exports, sizeof *e);
	*e = (ExportedPort){arena_printf(r->arena, "%s%s", s->prefix, st->name), ref, st->loc, !s->prefix[0]};
	return 0;
}

/* The dotted text of a path, as written. */
static const char *path_as_written(Resolver *r, const Path *p)
{
	const char *text = p->names[0];
	for (int i = 1; i < p->n; i++)
		text = arena_printf(r->arena, "%s.%s", text, p->names[i]);
	return text;
}

/* free PART;  PART is an instance (all its elements) or an element. */
static int resolve_free(Resolver *r, Scope *s, const Stmt *st)
{
	const Path *p = scope_bind(r, s, st->a);
	if (!p)
		return -1;
	FreePart part = {arena_printf(r->arena, "%s%s", s->prefix, path_as_written(r, p)), NULL, -1, st->loc};
	for (int i = 0; i < p->n; i++) {
		Symbol *sym = scope_find_local(s, p->names[i]);
		if (sym && sym->poisoned)
			return -1;   /* its declaration failed and was reported */
		if (sym && sym->kind == SYM_INSTANCE) {
			s = sym->instance;
			part.prefix = s->prefix;
			if (i + 1 < p->n)
				continue;
		} else if (sym && sym->kind == SYM_ELEMENT && i + 1 == p->n) {
			if (sym->index < 0)
				return -1;
			part.element = sym->index;
			part.prefix = NULL;
		} else if (!sym) {
			scope_error_unknown(r, s, &p->locs[i], "instance or element", p->names[i]);
			return -1;
		} else {
			diag_error(r->diag, &p->loc, "free: '%s' is not an instance or an element", part.path);
			return -1;
		}
		break;
	}
	Netlist *net = r->net;
	FreePart *slot = scope_push(r, (void **)&net->free_parts, &net->n_free, &r->cap_free, sizeof *slot);
	*slot = part;
	return 0;
}

static int input_needs_source(Resolver *r, const Stmt *st)
{
	diag_error(r->diag, &st->a->loc, "input '%s' needs a source: a flywheel's disturbance, a motor, a port's load, or a block's input",
	           st->name);
	return -1;
}

static int resolve_input(Resolver *r, Scope *s, const Stmt *st, int top)
{
	Endpoint end;
	if (!st->a) {   /* input NAME;  exports the motor NAME of this scope */
		Symbol *sym = scope_find_local(s, st->name);
		if (sym && sym->poisoned)
			return -1;   /* the motor's own error says why */
		if (!sym || sym->kind != SYM_MOTOR) {
			diag_error(r->diag, &st->name_loc, "input '%s' names no motor here; write 'input %s = SOURCE;'",
			           st->name, st->name);
			return -1;
		}
		Ref ref = {REF_SOURCE, {0, 0}, sym->index, {0}, 1};
		end = scope_endpoint(r, &ref, &st->loc);
		sym->kind = SYM_INPUT;   /* the motor is now seen under its input name */
		sym->end = end;
	} else {
		Ref ref;
		if (scope_path(r, s, st->a, &ref) || scope_expect_consumed(r, st->a, &ref))
			return -1;
		if (ref.kind != REF_SOURCE && ref.kind != REF_BLOCK_IN)
			return input_needs_source(r, st);
		end = scope_endpoint(r, &ref, &st->a->loc);
		Symbol *sym = scope_add(r, s, st->name, SYM_INPUT, &st->name_loc);
		if (!sym)
			return -1;
		sym->end = end;
	}
	if (top) {
		Netlist *net = r->net;
		for (int i = 0; i < net->n_inputs; i++)
			if (!strcmp(net->inputs[i].name, st->name)) {
				diag_error(r->diag, &st->name_loc, "input '%s' is declared twice", st->name);
				return -1;
			}
		InputDecl *in = scope_push(r, (void **)&net->inputs, &net->n_inputs, &r->cap_inputs, sizeof *in);
		*in = (InputDecl){st->name, end.kind == END_SOURCE ? end.index : -1, end, st->name_loc};
	}
	return 0;
}

static int resolve_output(Resolver *r, Scope *s, const Stmt *st, int top)
{
	Ref ref;
	if (scope_path(r, s, st->a, &ref) || scope_expect_consumed(r, st->a, &ref))
		return -1;
	if (ref.kind != REF_PROBE && ref.kind != REF_BLOCK_OUT) {
		diag_error(r->diag, &st->a->loc, "output '%s' needs a signal: PORT.acc, PORT.wrench, CLAMP.wrench or a block's output",
		           st->name);
		return -1;
	}
	Endpoint end = scope_endpoint(r, &ref, &st->a->loc);
	Symbol *sym = scope_add(r, s, st->name, SYM_OUTPUT, &st->name_loc);
	if (!sym)
		return -1;
	sym->end = end;
	if (top) {
		Netlist *net = r->net;
		OutputDecl *o = scope_push(r, (void **)&net->outputs, &net->n_outputs, &r->cap_outputs, sizeof *o);
		*o = (OutputDecl){st->name, end.kind == END_PROBE ? end.index : -1, end, st->name_loc};
	}
	return 0;
}

/* ---- instances ------------------------------------------------------------------------- */
static int bind_arguments(Resolver *r, Scope *caller, Scope *inner, const Stmt *st, const Module *m)
{
	int status = 0;
	for (int i = 0; i < m->n_formals; i++) {
		const Arg *formal = &m->formals[i];
		const Expr *value = i < st->n_args && !st->args[i].name ? st->args[i].value : NULL;
		for (int j = 0; j < st->n_args; j++)
			if (st->args[j].name && !strcmp(st->args[j].name, formal->name))
				value = st->args[j].value;
		Scope *where = value ? caller : inner->lexical;
		if (!value)
			value = formal->value;
		if (!value) {
			diag_error(r->diag, &st->name_loc, "instance '%s': module '%s' needs a value for '%s'",
			           st->name, st->module_name, formal->name);
			status = -1;
			continue;
		}
		Value v;
		Symbol *sym;
		if (scope_eval(r, where, &where->frame, NULL, 0, value, &v) ||
		    !(sym = scope_add(r, inner, formal->name, SYM_PARAM, &formal->name_loc))) {
			status = -1;
			continue;
		}
		sym->param = (Param){.name = formal->name, .value = v, .unit_scale = 1, .loc = formal->name_loc};
	}
	for (int j = 0; j < st->n_args; j++) {
		const Arg *arg = &st->args[j];
		if (!arg->name && j >= m->n_formals) {
			diag_error(r->diag, &arg->value->loc, "module '%s' takes %d parameter%s, %d given", st->module_name,
			           m->n_formals, m->n_formals == 1 ? "" : "s", st->n_args);
			status = -1;
			break;
		}
		int known = !arg->name;
		const char **names = arena_alloc(r->arena, sizeof(char *) * (size_t)(m->n_formals + 1));
		for (int i = 0; i < m->n_formals; i++) {
			names[i] = m->formals[i].name;
			known |= arg->name && !strcmp(arg->name, names[i]);
		}
		if (!known) {
			const char *near = diag_nearest(arg->name, names, m->n_formals);
			diag_error(r->diag, &arg->name_loc, "module '%s' has no parameter '%s'%s%s%s", st->module_name,
			           arg->name, near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
			status = -1;
		}
	}
	return status;
}

/* The placement clauses compose in one way only (LANGUAGE.md, Placement): `frame F` first, as
 * it sets the whole frame; `at` once (the origin, in the caller's coordinates); any number of
 * `rotate`, each about the instance origin in the caller's axes (so `rotate A rotate B` is
 * B A); `mate` once, and not with `at`, as it moves the instance where its port must go.
 * Every other combination would drop or override a clause without a word: refused. */
static int check_placements(Resolver *r, const Stmt *st)
{
	const Placement *first[4] = {NULL, NULL, NULL, NULL};
	static const char *const word[] = {"at", "rotate", "frame", "mate"};
	for (int i = 0; i < st->n_placements; i++) {
		const Placement *pl = &st->placements[i];
		const Placement *before = NULL;
		const char *why = NULL;
		if (pl->kind == PL_IN_FRAME && (first[PL_AT] || first[PL_ROTATE] || first[PL_IN_FRAME])) {
			before = first[PL_IN_FRAME] ? first[PL_IN_FRAME] : first[PL_AT] && (!first[PL_ROTATE] ||
			         first[PL_AT] < first[PL_ROTATE]) ? first[PL_AT] : first[PL_ROTATE];
			why = "'frame' sets the whole placement and would discard the clause before it: write 'frame' first";
		} else if ((pl->kind == PL_AT || pl->kind == PL_MATE) && first[pl->kind]) {
			before = first[pl->kind];
			why = pl->kind == PL_AT ? "an instance has one origin: 'at' is written once"
			                        : "an instance is moved by one 'mate': connect its other ports";
		} else if ((pl->kind == PL_MATE && first[PL_AT]) || (pl->kind == PL_AT && first[PL_MATE])) {
			before = first[pl->kind == PL_AT ? PL_MATE : PL_AT];
			why = "'mate' moves the instance so that its port lands on the target: an 'at' has no effect with it";
		}
		if (why) {
			diag_error(r->diag, &pl->loc, "instance '%s': %s", st->name, why);
			diag_note(r->diag, &before->loc, "the '%s' here", word[before->kind]);
			return -1;
		}
		if (!first[pl->kind])
			first[pl->kind] = pl;
	}
	return 0;
}

/* at/rotate/frame clauses, in order, give the instance frame in the caller's coordinates. */
static int place_instance(Resolver *r, Scope *caller, const Stmt *st, Transform *local)
{
	transform_identity(local);
	if (check_placements(r, st))
		return -1;
	for (int i = 0; i < st->n_placements; i++) {
		const Placement *pl = &st->placements[i];
		Value v;
		if (pl->kind == PL_MATE)
			continue;
		if (pl->kind == PL_IN_FRAME) {
			Symbol *f = scope_find(caller, pl->name);
			if (f && f->poisoned)
				return -1;   /* reported where it was declared */
			if (!f || f->kind != SYM_FRAME) {
				scope_error_unknown(r, caller, &pl->name_loc, "frame", pl->name);
				return -1;
			}
			Transform in_caller = f->frame;   /* global; bring it to caller coordinates */
			Transform inv;
			mat3_transpose(caller->frame.R, inv.R);
			transform_point_inverse(&caller->frame, f->frame.origin, inv.origin);
			mat3_mul(inv.R, f->frame.R, in_caller.R);
			memcpy(in_caller.origin, inv.origin, sizeof inv.origin);
			*local = in_caller;
			continue;
		}
		if (scope_eval(r, caller, &caller->frame, NULL, 0, pl->value, &v))
			return -1;
		if (v.dep && !r->net->geometry_dep) {   /* the instance moves with a param */
			r->net->geometry_dep = v.dep;
			r->net->geometry_loc = pl->value->loc;
		}
		if (pl->kind == PL_AT) {
			Dim metre = {{2, 0, 0, 0}};
			if (v.rows != 3 || v.cols != 1) {
				diag_error(r->diag, &pl->value->loc, "'at' needs a point (x, y, z) or a port");
				return -1;
			}
			if (value_check_dim(r->diag, &pl->value->loc, "at", &v, metre, "m"))
				return -1;
			memcpy(local->origin, v.v, sizeof local->origin);
		} else {
			double R[9];
			if (declare_rotation(r, &pl->value->loc, &v, R))
				return -1;
			mat3_mul(R, local->R, local->R);   /* about the origin, in the caller's axes */
		}
	}
	return 0;
}

/* mate PORT on TARGET: shift the whole instance so that its port lands on the target. */
static int mate_instance(Resolver *r, Scope *caller, Scope *inner, const Stmt *st, int first_element)
{
	for (int i = 0; i < st->n_placements; i++) {
		const Placement *pl = &st->placements[i];
		if (pl->kind != PL_MATE)
			continue;
		Symbol *own = scope_find_local(inner, pl->name);
		PortRef target;
		if (own && own->poisoned)
			return -1;   /* reported where it was declared */
		if (!own || own->kind != SYM_PORT) {
			scope_error_unknown(r, inner, &pl->name_loc, "exported port", pl->name);
			return -1;
		}
		if (scope_port(r, caller, pl->target, &target))
			return -1;
		Netlist *net = r->net;
		if (target.element >= first_element) {
			diag_error(r->diag, &pl->target->loc,
			           "instance '%s' is mated on '%s', one of its own ports: the target moves with the instance (mate it on a port of another part)",
			           st->name, path_as_written(r, pl->target));
			return -1;
		}
		Mate *mate = scope_push(r, (void **)&net->mates, &net->n_mates, &r->cap_mates, sizeof *mate);
		*mate = (Mate){arena_printf(r->arena, "%s%s", caller->prefix, st->name), inner->prefix,
		               arena_printf(r->arena, "%s%s.%s", caller->prefix, st->name, pl->name),
		               path_as_written(r, pl->target), own->port, target, pl->loc};
		const double *from = net->elements[own->port.element].ports[own->port.port].pos;
		const double *to = net->elements[target.element].ports[target.port].pos;
		double shift[3] = {to[0] - from[0], to[1] - from[1], to[2] - from[2]};
		for (int e = first_element; e < net->n_elements; e++) {
			Element *el = &net->elements[e];
			for (int k = 0; k < 3; k++) {
				el->com[k] += shift[k];
				el->at[k] += shift[k];
				for (int p = 0; p < el->n_ports; p++)
					el->ports[p].pos[k] += shift[k];
			}
		}
	}
	return 0;
}

static int resolve_instance(Resolver *r, Scope *s, const Stmt *st)
{
	Symbol *msym = scope_find(s, st->module_name);
	if (!msym || msym->kind != SYM_MODULE) {
		scope_error_unknown(r, s, &st->module_loc, "module", st->module_name);
		return -1;
	}
	if (r->depth >= RESOLVE_MAX_DEPTH) {
		diag_error(r->diag, &st->loc, "modules nested too deeply (limit %d): is '%s' instantiating itself?",
		           RESOLVE_MAX_DEPTH, st->module_name);
		return -1;
	}
	const Module *m = msym->module->module;
	msym->index = 1;                   /* instantiated at least once */
	Scope *inner = arena_alloc(r->arena, sizeof *inner);
	inner->lexical = s;
	inner->prefix = arena_printf(r->arena, "%s%s.", s->prefix, st->name);
	Transform local;
	if (place_instance(r, s, st, &local))
		return -1;
	transform_compose(&s->frame, &local, &inner->frame);
	Symbol *sym = scope_add(r, s, st->name, SYM_INSTANCE, &st->name_loc);
	if (!sym)
		return -1;
	sym->instance = inner;
	if (bind_arguments(r, s, inner, st, m)) {
		sym->poisoned = 1;   /* its body was never read: no "unknown name" for what it declares */
		return -1;
	}
	int first = r->net->n_elements, errors = r->diag->errors;
	if (!s->prefix[0]) {
		Netlist *net = r->net;
		TopInstance *t = scope_push(r, (void **)&net->top_instances, &net->n_top_instances,
		                            &r->cap_top_instances, sizeof *t);
		*t = (TopInstance){inner->prefix, st->loc};
	}
	r->depth++;
	int status = resolve_stmts(r, inner, m->stmts, m->n_stmts, 0);
	r->depth--;
	if (status) {
		if (r->diag->errors > errors && r->depth == 0)   /* the outermost: the line the user wrote */
			diag_note(r->diag, &st->loc, "in instance '%s' of module '%s'", st->name, st->module_name);
		return -1;
	}
	/* after the body: names inside stay reachable through the instance, params do not leak */
	return mate_instance(r, s, inner, st, first);
}

static int resolve_frame(Resolver *r, Scope *s, const Stmt *st)
{
	Transform t;
	if (declare_frame(r, s, st->block, &t))
		return -1;
	Symbol *sym = scope_add(r, s, st->block->name, SYM_FRAME, &st->block->name_loc);
	if (!sym)
		return -1;
	sym->frame = t;
	return 0;
}

/* The size budget (budget.h): every statement resolved counts, a module's body once per
 * instance, and elements count again. Past a limit, one diagnostic at the statement that
 * crossed it; then every statement fails at once, so a fan-out of instances stops in time
 * linear in its text instead of expanding to 2^32 elements. */
static int over_budget(Resolver *r, const Stmt *st)
{
	if (r->over_budget)
		return 1;
	int element = st->kind == ST_ELEMENT && !declare_signals_is_block(st->block->keyword);
	if (++r->n_statements > BUDGET_MAX_STATEMENTS)
		diag_error(r->diag, &st->loc, "the netlist expands to more than %d statements (the limit; a module's body counts once per instance): is a module instantiated in a fan-out?",
		           BUDGET_MAX_STATEMENTS);
	else if (element && r->net->n_elements >= BUDGET_MAX_ELEMENTS)
		diag_error(r->diag, &st->loc, "the netlist expands to more than %d elements (the limit)", BUDGET_MAX_ELEMENTS);
	else
		return 0;
	r->over_budget = 1;
	return 1;
}

/* An analysis block is only noted here: it is read once the whole netlist is resolved (its
 * fields may name any top-level param, with the overrides applied). */
static int resolve_analysis(Resolver *r, const Stmt *st, int top)
{
	if (!top) {
		diag_error(r->diag, &st->loc, "analysis blocks belong at the top level, not inside a module");
		return -1;
	}
	if (declare_analysis_kind(st->block->keyword) < 0) {
		int n;
		const char *const *kinds = declare_analysis_kind_names(&n);
		const char *near = diag_nearest(st->block->keyword, kinds, n);
		diag_error(r->diag, &st->block->keyword_loc, "unknown analysis kind '%s'%s%s%s (known: sweep, campbell, pointing, harmonic)",
		           st->block->keyword, near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
		return -1;
	}
	const Block **slot = scope_push(r, (void **)&r->analysis_blocks, &r->n_analysis_blocks,
	                                &r->cap_analysis_blocks, sizeof *slot);
	*slot = st->block;
	return 0;
}

static int resolve_stmt_as_named(Resolver *r, Scope *s, const Stmt *st, int top)
{
	switch (st->kind) {
	case ST_PARAM:
		return resolve_param(r, s, st, top);
	case ST_INCLUDE:
		return resolve_include(r, s, st, top);
	case ST_MODULE: {
		Symbol *sym = scope_add(r, s, st->name, SYM_MODULE, &st->name_loc);
		if (sym)
			sym->module = st;
		return sym ? 0 : -1;
	}
	case ST_ELEMENT:
		if (declare_signals_is_block(st->block->keyword))
			return declare_signals_block(r, s, st);
		return declare_element(r, s, st);
	case ST_FRAME:
		return resolve_frame(r, s, st);
	case ST_INSTANCE:
		return resolve_instance(r, s, st);
	case ST_CONNECT:
		return resolve_connect(r, s, st);
	case ST_CLAMP:
		return resolve_clamp(r, s, st);
	case ST_MOTOR:
		return resolve_motor(r, s, st);
	case ST_PORT:
		return resolve_export_port(r, s, st);
	case ST_INPUT:
		return resolve_input(r, s, st, top);
	case ST_OUTPUT:
		return resolve_output(r, s, st, top);
	case ST_WIRE:
		return declare_signals_wire(r, s, st);
	case ST_FREE:
		return resolve_free(r, s, st);
	case ST_ANALYSIS:
		return resolve_analysis(r, st, top);
	case ST_FOR:
		break;   /* resolve_pass runs loops */
	}
	die("unknown statement kind %d", (int)st->kind);
}

/* After a statement is refused, the name it declares is still entered, unusable: its uses
 * fail without a word instead of "unknown name 'rw1' (did you mean 'rwa'?)". Elements, signal
 * blocks and params do this themselves. */
static void poison(Resolver *r, Scope *s, const Stmt *st)
{
	static const struct { StmtKind stmt; SymbolKind sym; } kinds[] = {
		{ST_INSTANCE, SYM_INSTANCE}, {ST_CLAMP, SYM_CLAMP}, {ST_MOTOR, SYM_MOTOR}, {ST_PORT, SYM_PORT},
		{ST_INPUT, SYM_INPUT}, {ST_OUTPUT, SYM_OUTPUT}, {ST_FRAME, SYM_FRAME},
	};
	for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
		if (kinds[i].stmt == st->kind && st->name && !scope_find_local(s, st->name)) {
			Symbol *sym = scope_add(r, s, st->name, kinds[i].sym, &st->name_loc);
			if (sym) {
				sym->poisoned = 1;
				sym->index = -1;
			}
		}
}

/* A statement whose name carries an index (`instance rw[k]`) declares the name with the index
 * evaluated: "rw[2]". */
static int resolve_stmt(Resolver *r, Scope *s, const Stmt *st, int top)
{
	if (over_budget(r, st))
		return -1;
	Stmt named;
	if (st->name_index) {
		named = *st;
		named.name_index = NULL;
		if (!(named.name = scope_declared_name(r, s, st->name, st->name_index)))
			return -1;
		st = &named;
	}
	if (resolve_stmt_as_named(r, s, st, top) == 0)
		return 0;
	poison(r, s, st);
	return -1;
}

/* Wiring statements name things; they run after every declaration of their statement list,
 * so a connection may come before the elements it joins. Declarations run in order (a param
 * or a field may only use what is written before it). */
static int is_wiring(StmtKind kind)
{
	return kind == ST_CONNECT || kind == ST_CLAMP || kind == ST_MOTOR || kind == ST_PORT ||
	       kind == ST_INPUT || kind == ST_OUTPUT || kind == ST_WIRE || kind == ST_FREE;
}

static int resolve_pass(Resolver *r, Scope *s, Stmt **stmts, int n, int top, int pass);

/* ---- for loops ---------------------------------------------------------------------------- */
struct LoopRun {          /* one loop of a scope: its iterations, for the wiring pass */
	const Stmt *stmt;
	int n, ok;             /* iterations; those whose declarations resolved */
	Scope **iterations;
	LoopRun *next;
};

/* What a loop runs over: a range start : step : stop (its step's sign decides the direction,
 * and stop is reached within a rounding), or any value, taken entry by entry. */
static int loop_values(Resolver *r, Scope *s, const Expr *e, Value *out)
{
	if (e->kind != EX_RANGE)
		return scope_eval(r, s, &s->frame, NULL, 0, e, out);
	Value v[3];
	for (int i = 0; i < 3; i++)
		if (scope_eval(r, s, &s->frame, NULL, 0, e->a[i], &v[i]))
			return -1;
	for (int i = 0; i < 3; i++)
		if (!value_is_scalar(&v[i]) || !dim_equal(v[i].dim[0], v[0].dim[0])) {
			diag_error(r->diag, &e->a[i]->loc, "the parts of a range are scalars of one unit");
			return -1;
		}
	double start = v[0].v[0], step = v[1].v[0], stop = v[2].v[0];
	double count = step != 0 ? floor((stop - start) / step + 1e-9) + 1 : 0;
	if (!(count >= 1) || !isfinite(count)) {
		diag_error(r->diag, &e->loc, "the range %s: it has no value", step == 0 ? "has a step of 0" :
		           "runs away from its stop");
		return -1;
	}
	if (count > BUDGET_MAX_STATEMENTS) {
		diag_error(r->diag, &e->loc, "the range has %.0f values, more than the loop limit %d", count, BUDGET_MAX_STATEMENTS);
		return -1;
	}
	*out = value_matrix(r->arena, (int)count, 1);
	for (int i = 0; i < (int)count; i++) {
		out->v[i] = start + i * step;
		out->dim[i] = v[0].dim[0];
	}
	return 0;
}

/* "k = 2", "az = 2.35619449 rad": the loop variable of the iteration a note names. */
static const char *iteration_text(Resolver *r, const Param *p)
{
	char buf[64];
	const char *unit = units_si_text(p->value.dim[0], buf, sizeof buf);
	return arena_printf(r->arena, "%s = %.10g%s%s", p->name, p->value.v[0], unit && *unit ? " " : "", unit ? unit : "");
}

static LoopRun *start_loop(Resolver *r, Scope *s, const Stmt *st)
{
	LoopRun *run = arena_alloc(r->arena, sizeof *run);
	run->stmt = st;
	run->next = s->loops;
	s->loops = run;
	Value v;
	if (over_budget(r, st) || loop_values(r, s, st->value, &v))
		return run;
	if (v.rows != 1 && v.cols != 1) {
		diag_error(r->diag, &st->value->loc, "a loop runs over a list (a, b, c), a vector or a range start : step : stop, not a %dx%d matrix",
		           v.rows, v.cols);
		return run;
	}
	run->n = v.rows * v.cols;
	run->iterations = arena_alloc(r->arena, sizeof *run->iterations * (size_t)run->n);
	for (int i = 0; i < run->n; i++) {
		Scope *it = arena_alloc(r->arena, sizeof *it);
		it->lexical = it->owner = s;
		it->prefix = s->prefix;
		it->frame = s->frame;
		Symbol *var = scope_add(r, it, st->name, SYM_PARAM, &st->name_loc);
		if (!var) {
			run->n = 0;
			return run;
		}
		var->param = (Param){.name = st->name, .value = value_scalar(r->arena, v.v[i], v.dim[i]), .unit_scale = 1,
		                     .loc = st->name_loc};
		run->iterations[i] = it;
	}
	return run;
}

/* The body once per value, declarations with the declarations of the scope, wiring with its
 * wiring. An iteration that fails is named in a note; the loop stops there (the next ones
 * would most likely repeat the error). */
static int resolve_for(Resolver *r, Scope *s, const Stmt *st, int top, int pass)
{
	LoopRun *run = s->loops;
	while (pass && run && run->stmt != st)
		run = run->next;
	if (!pass)
		run = start_loop(r, s, st);
	if (!run)
		die("loop at line %d has no run", st->loc.line);
	int status = run->n ? 0 : -1, last = pass ? run->ok : run->n;
	for (int i = 0; i < last; i++) {
		int errors = r->diag->errors;
		if (resolve_pass(r, run->iterations[i], st->module->stmts, st->module->n_stmts, top, pass) == 0) {
			run->ok = pass ? run->ok : i + 1;
			continue;
		}
		if (r->diag->errors > errors)
			diag_note(r->diag, &st->name_loc, "in iteration %d of %d of 'for %s', %s", i + 1, run->n, st->name,
			          iteration_text(r, &scope_find_local(run->iterations[i], st->name)->param));
		status = -1;
		break;
	}
	return status;
}

static int resolve_pass(Resolver *r, Scope *s, Stmt **stmts, int n, int top, int pass)
{
	int status = 0;
	for (int i = 0; i < n; i++)
		if (stmts[i]->kind == ST_FOR)
			status |= resolve_for(r, s, stmts[i], top, pass);
		else if (is_wiring(stmts[i]->kind) == pass && resolve_stmt(r, s, stmts[i], top))
			status = -1;
	return status;
}

static int resolve_stmts(Resolver *r, Scope *s, Stmt **stmts, int n, int top)
{
	int status = resolve_pass(r, s, stmts, n, top, 0);
	return resolve_pass(r, s, stmts, n, top, 1) | status;
}

/* ---- entry point ------------------------------------------------------------------------ */
/* A module nobody instantiates is still checked, once, with its defaults, in a scratch
 * netlist: an error in a library module should not wait for its first user. Modules with a
 * formal that has no default cannot be instantiated alone and are left out. */
static void check_unused_modules(Resolver *r, Scope *top)
{
	for (int i = 0; i < top->n_symbols; i++) {
		Symbol *sym = &top->symbols[i];
		if (sym->kind != SYM_MODULE || sym->index)
			continue;
		const Module *m = sym->module->module;
		int defaults = 1;
		for (int k = 0; k < m->n_formals; k++)
			defaults &= m->formals[k].value != NULL;
		if (!defaults)
			continue;
		Netlist scratch = {0};
		Resolver sr = *r;
		sr.net = &scratch;
		sr.cap_elements = sr.cap_connections = sr.cap_clamps = sr.cap_sources = sr.cap_probes = 0;
		sr.cap_inputs = sr.cap_outputs = sr.cap_params = sr.cap_exports = sr.cap_analyses = 0;
		sr.cap_blocks = sr.cap_wires = sr.cap_mates = sr.cap_free = sr.cap_top_instances = 0;
		Scope *inner = arena_alloc(r->arena, sizeof *inner);
		inner->lexical = top;
		inner->prefix = arena_printf(r->arena, "%s.", sym->name);
		transform_identity(&inner->frame);
		Stmt call = *sym->module;
		call.kind = ST_INSTANCE;
		call.name = sym->name;
		call.module_name = sym->name;
		call.n_args = 0;
		call.n_placements = 0;
		int errors = r->diag->errors;
		if (bind_arguments(&sr, top, inner, &call, m) == 0)
			resolve_stmts(&sr, inner, m->stmts, m->n_stmts, 0);
		if (r->diag->errors > errors)
			diag_note(r->diag, &sym->loc, "in module '%s', checked with its defaults (it is never instantiated)", sym->name);
	}
}

/* Once per run (diag_warning does not repeat itself): a command that analyses one model
 * analyses the nominal one, and says so. */
static void warn_nominal(Arena *arena, Diag *diag, const Netlist *net)
{
	const char *names = "";
	for (int i = 0; i < net->n_uncertain && i < 4; i++)
		names = arena_printf(arena, "%s%s%s", names, i ? ", " : "", net->params[net->uncertain[i]].name);
	diag_warning(diag, NULL, "%d uncertain param%s (%s%s) taken at %s nominal value%s: this command analyses the "
	             "nominal model ('portnet worst' uses the ranges; --nominal says so and silences this)",
	             net->n_uncertain, net->n_uncertain == 1 ? "" : "s", names, net->n_uncertain > 4 ? ", ..." : "",
	             net->n_uncertain == 1 ? "its" : "their", net->n_uncertain == 1 ? "" : "s");
}

int resolve_file(Arena *arena, Diag *diag, const char *path, const ParamOverride *overrides,
                 int n_overrides, Netlist *net)
{
	memset(net, 0, sizeof *net);
	Resolver r = {0};
	r.arena = arena;
	r.diag = diag;
	r.net = net;
	r.overrides = overrides;
	r.n_overrides = n_overrides;
	r.override_used = arena_alloc(arena, sizeof(int) * (size_t)(n_overrides + 1));
	r.files = arena_alloc(arena, sizeof(char *) * (RESOLVE_MAX_INCLUDES + 1));
	for (int i = 0; i < n_overrides; i++)
		for (int j = 0; j < i; j++)
			if (!strcmp(overrides[i].name, overrides[j].name)) {
				diag_error(diag, NULL, "--param %s is given twice (%s and %s)", overrides[i].name,
				           overrides[j].value, overrides[i].value);
				return -1;
			}
	Unit unit;
	if (parse_file(arena, diag, path, NULL, &unit))
		return -1;
	if (unit.n_stmts == 0) {
		Loc whole = {path, 0, 0, 0};
		diag_error(diag, &whole, "the netlist is empty: no declaration, nothing to check or compile");
		return -1;
	}
	char *real = realpath(path, NULL);
	r.files[r.n_files++] = real ? arena_strdup(arena, real) : path;
	free(real);
	Scope *top = arena_alloc(arena, sizeof *top);
	top->prefix = "";
	transform_identity(&top->frame);
	int status = resolve_stmts(&r, top, unit.stmts, unit.n_stmts, 1);
	if (!status && !diag->errors)
		status = resolve_share_ports(&r);
	if (!status && !diag->errors)
		check_unused_modules(&r, top);
	for (int i = 0; i < n_overrides; i++)
		if (!r.override_used[i]) {
			const char **names = arena_alloc(arena, sizeof *names * (size_t)(net->n_params + 1));
			for (int k = 0; k < net->n_params; k++)
				names[k] = net->params[k].name;
			const char *near = diag_nearest(overrides[i].name, names, net->n_params);
			diag_error(diag, NULL, "--param %s: the netlist has no top-level param '%s'%s%s%s",
			           overrides[i].name, overrides[i].name, near ? " (did you mean '" : "",
			           near ? near : "", near ? "'?)" : "");
			status = -1;
		}
	if (!status && !diag->errors)   /* every name and param is known now */
		for (int i = 0; i < r.n_analysis_blocks; i++)
			status |= declare_analysis_block(&r, top, r.analysis_blocks[i]);
	if (!status && !diag->errors && net->n_uncertain && !diag->uses_ranges && !diag->nominal_warned) {
		warn_nominal(arena, diag, net);
		diag->nominal_warned = 1;
	}
	return status || diag->errors ? -1 : 0;
}

void resolve_rigid_totals(const Netlist *net, RigidTotals *t)
{
	memset(t, 0, sizeof *t);
	for (int i = 0; i < net->n_elements; i++) {
		const Element *e = &net->elements[i];
		if (!element_is_rigid(e))
			continue;
		t->mass += e->mass;
		for (int k = 0; k < 3; k++)
			t->com[k] += e->mass * e->com[k];
	}
	if (t->mass > 0)
		for (int k = 0; k < 3; k++)
			t->com[k] /= t->mass;
	for (int i = 0; i < net->n_elements; i++) {
		const Element *e = &net->elements[i];
		if (!element_is_rigid(e))
			continue;
		double d[3] = {e->com[0] - t->com[0], e->com[1] - t->com[1], e->com[2] - t->com[2]};
		double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
		for (int a = 0; a < 3; a++)   /* parallel-axis theorem */
			for (int b = 0; b < 3; b++)
				t->inertia[a * 3 + b] += e->inertia[a * 3 + b] + e->mass * ((a == b ? d2 : 0) - d[a] * d[b]);
	}
}
