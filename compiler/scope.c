/* scope.c — names while resolving: scopes and their symbols, dotted paths through instances
 * down to elements, ports and signals, and expressions evaluated in a scope (params, port
 * positions, total_inertia). The leaf of resolution: resolve.c, declare.c, declare_signals.c
 * and fields.c call it, it calls none of them. */
#include "scope.h"

#include <string.h>

#include "fields.h"

/* ---- scopes -------------------------------------------------------------------------- */
/* Names are found through a hash per scope (FNV-1a, linear probing), so that a netlist of
 * 100,000 params resolves in linear time; a scanned list made that quadratic (minutes). */
static unsigned name_hash(const char *name)
{
	unsigned h = 2166136261u;
	for (const unsigned char *c = (const unsigned char *)name; *c; c++)
		h = (h ^ *c) * 16777619u;
	return h;
}

static void slot_insert(Scope *s, int index)
{
	unsigned mask = (unsigned)s->n_slots - 1, i = name_hash(s->symbols[index].name) & mask;
	while (s->slots[i])
		i = (i + 1) & mask;
	s->slots[i] = index + 1;
}

/* Keeps the table at most half full, rebuilt at twice the size from the symbols. */
static void slots_reserve(Resolver *r, Scope *s)
{
	if (2 * (s->n_symbols + 1) <= s->n_slots)
		return;
	int n = s->n_slots ? 2 * s->n_slots : 16;
	s->slots = arena_alloc(r->arena, sizeof(int) * (size_t)n);   /* zeroed: all empty */
	s->n_slots = n;
	for (int i = 0; i < s->n_symbols; i++)
		slot_insert(s, i);
}

Symbol *scope_find_local(Scope *s, const char *name)
{
	for (; s; s = s->owner) {
		if (!s->n_slots)
			continue;
		unsigned mask = (unsigned)s->n_slots - 1;
		for (unsigned i = name_hash(name) & mask; s->slots[i]; i = (i + 1) & mask)
			if (!strcmp(s->symbols[s->slots[i] - 1].name, name))
				return &s->symbols[s->slots[i] - 1];
	}
	return NULL;
}

Symbol *scope_find(Scope *s, const char *name)
{
	for (; s; s = s->lexical) {
		Symbol *sym = scope_find_local(s, name);
		if (sym)
			return sym;
	}
	return NULL;
}

void *scope_push(Resolver *r, void **array, int *n, int *cap, size_t size)
{
	if (*n == *cap) {
		int grown = *cap ? 2 * *cap : 8;
		void *bigger = arena_alloc(r->arena, size * (size_t)grown);
		if (*n)
			memcpy(bigger, *array, size * (size_t)*n);
		*array = bigger;
		*cap = grown;
	}
	return (char *)*array + size * (size_t)(*n)++;
}

Symbol *scope_add(Resolver *r, Scope *s, const char *name, SymbolKind kind, const Loc *loc)
{
	Symbol *old = scope_find_local(s, name);
	if (old && s->owner && old->loc.file == loc->file && old->loc.line == loc->line && old->loc.col == loc->col) {
		diag_error(r->diag, loc, "'%s' is declared again by the next iteration of the loop: index it with the loop variable, %s[i]",
		           name, name);
		return NULL;
	}
	if (old) {
		diag_error(r->diag, loc, "'%s' is already defined in this scope", name);
		diag_note(r->diag, &old->loc, "'%s' was defined here", name);
		return NULL;
	}
	while (s->owner && kind != SYM_PARAM)   /* a loop body's names belong where the loop is */
		s = s->owner;
	slots_reserve(r, s);
	Symbol *sym = scope_push(r, (void **)&s->symbols, &s->n_symbols, &s->cap, sizeof *sym);
	sym->name = name;
	sym->kind = kind;
	sym->loc = *loc;
	slot_insert(s, s->n_symbols - 1);
	return sym;
}

/* Names of one scope and its lexical parents, for "did you mean". */
static const char *nearest_in_scope(Resolver *r, Scope *s, const char *name)
{
	int n = 0;
	for (Scope *t = s; t; t = t->lexical)
		n += t->n_symbols;
	const char **names = arena_alloc(r->arena, sizeof *names * (size_t)(n + 1));
	n = 0;
	for (Scope *t = s; t; t = t->lexical)
		for (int i = 0; i < t->n_symbols; i++)
			names[n++] = t->symbols[i].name;
	return diag_nearest(name, names, n);
}

void scope_error_unknown(Resolver *r, Scope *s, const Loc *loc, const char *what, const char *name)
{
	const char *near = nearest_in_scope(r, s, name);
	if (near)
		diag_error(r->diag, loc, "unknown %s '%s' (did you mean '%s'?)", what, name, near);
	else
		diag_error(r->diag, loc, "unknown %s '%s'", what, name);
}

/* ---- indexed names ---------------------------------------------------------------------- */
/* An index is a whole number without a unit, evaluated where the name is written. */
static int eval_index(Resolver *r, Scope *s, const Expr *index, long *out)
{
	if (index->kind == EX_RANGE) {
		diag_error(r->diag, &index->loc, "a range [a:b] selects channels of a signal in a wire; an index is one whole number");
		return -1;
	}
	Value v;
	if (scope_eval(r, s, &s->frame, NULL, 0, index, &v))
		return -1;
	double x = v.v[0];
	if (!value_is_scalar(&v) || !dim_is_none(v.dim[0]) || !(x >= 0 && x <= 1e9) || x != (double)(long)x) {
		char dim[64];
		if (value_is_scalar(&v) && !dim_is_none(v.dim[0]))
			diag_error(r->diag, &index->loc, "an index must be a whole number without a unit, found a value in %s",
			           dim_format(v.dim[0], dim, sizeof dim));
		else if (value_is_scalar(&v))
			diag_error(r->diag, &index->loc, "an index must be a whole number from 0, found %.17g", x);
		else
			diag_error(r->diag, &index->loc, "an index must be a whole number, found a %dx%d value", v.rows, v.cols);
		return -1;
	}
	*out = (long)x;
	return 0;
}

const char *scope_declared_name(Resolver *r, Scope *s, const char *name, const Expr *index)
{
	long i;
	if (!index)
		return name;
	return eval_index(r, s, index, &i) ? NULL : arena_printf(r->arena, "%s[%ld]", name, i);
}

const Path *scope_bind(Resolver *r, Scope *s, const Path *p)
{
	if (!p->index)
		return p;
	Path *bound = arena_alloc(r->arena, sizeof *bound);
	*bound = *p;
	bound->index = NULL;
	bound->names = arena_alloc(r->arena, sizeof *bound->names * (size_t)p->n);
	for (int i = 0; i < p->n; i++)
		if (!(bound->names[i] = scope_declared_name(r, s, p->names[i], p->index[i])))
			return NULL;
	return bound;
}

/* ---- paths ---------------------------------------------------------------------------- */
/* The signal a reference names, as the endpoint of an input, output or wire. */
Endpoint scope_endpoint(const Resolver *r, const Ref *ref, const Loc *loc)
{
	Endpoint e = ref->end;
	if (ref->kind == REF_SOURCE)
		e = (Endpoint){END_SOURCE, ref->index, 0, r->net->sources[ref->index].channels, *loc};
	else if (ref->kind == REF_PROBE)
		e = (Endpoint){END_PROBE, ref->index, 0, 6, *loc};
	e.loc = *loc;
	return e;
}

static void ref_from_endpoint(const Endpoint *e, Ref *ref)
{
	ref->kind = e->kind == END_SOURCE ? REF_SOURCE : e->kind == END_PROBE ? REF_PROBE
	          : e->kind == END_BLOCK_IN ? REF_BLOCK_IN : REF_BLOCK_OUT;
	ref->index = e->index;
	ref->end = *e;
}

/* BLOCK.PORT: one of a signal block's named inputs or outputs. */
static int resolve_block_port(Resolver *r, const Path *p, int i, int block, Ref *ref)
{
	const SignalBlock *b = &r->net->blocks[block];
	if (i >= p->n) {
		diag_error(r->diag, &p->loc, "name one of the ports of %s '%s' (e.g. '%s.%s')", b->kind_name, b->path,
		           p->names[p->n - 1], b->out[0].name);
		return -1;
	}
	for (int dir = 0; dir < 2; dir++) {
		const BlockPort *ports = dir ? b->out : b->in;
		int n = dir ? b->n_out : b->n_in;
		for (int k = 0; k < n; k++)
			if (!strcmp(ports[k].name, p->names[i])) {
				ref->kind = dir ? REF_BLOCK_OUT : REF_BLOCK_IN;
				ref->index = block;
				ref->end = (Endpoint){dir ? END_BLOCK_OUT : END_BLOCK_IN, block, ports[k].offset, ports[k].count, p->loc};
				ref->consumed = i + 1;
				return 0;
			}
	}
	char list[256] = "";
	size_t len = 0;
	for (int k = 0; k < b->n_in && len < 200; k++)
		len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", b->in[k].name);
	for (int k = 0; k < b->n_out && len < 200; k++)
		len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", b->out[k].name);
	diag_error(r->diag, &p->locs[i], "unknown port '%s' of %s '%s' (it has %s)", p->names[i], b->kind_name, b->path, list);
	return -1;
}

static const char *path_text(Resolver *r, const Path *p, int n)
{
	size_t len = 0;
	for (int i = 0; i < n; i++)
		len += strlen(p->names[i]) + 1;
	char *text = arena_alloc(r->arena, len + 1);
	for (int i = 0; i < n; i++) {
		if (i)
			strcat(text, ".");
		strcat(text, p->names[i]);
	}
	return text;
}

static int element_port_index(const Element *e, const char *name)
{
	for (int i = 0; i < e->n_ports; i++)
		if (!strcmp(e->ports[i].name, name))
			return i;
	return -1;
}

static void error_unknown_port(Resolver *r, const Loc *loc, const Element *e, const char *name)
{
	char list[256] = "";
	size_t len = 0;
	for (int i = 0; i < e->n_ports && len < sizeof list - 40; i++)
		len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", e->ports[i].name);
	diag_error(r->diag, loc, "unknown port '%s' of %s '%s' (it has %s)", name, e->kind_name,
	           e->path, e->n_ports ? list : "no ports");
}

int scope_add_source(Resolver *r, SourceKind kind, const char *path, int element, int port,
                      int channels, const Loc *loc)
{
	Netlist *net = r->net;
	Source *src = scope_push(r, (void **)&net->sources, &net->n_sources, &r->cap_sources, sizeof *src);
	*src = (Source){kind, path, element, -1, port, channels, *loc};
	return net->n_sources - 1;
}

static int add_probe(Resolver *r, OutputQuantity q, PortRef at, const char *path, const Loc *loc)
{
	Netlist *net = r->net;
	Probe *p = scope_push(r, (void **)&net->probes, &net->n_probes, &r->cap_probes, sizeof *p);
	*p = (Probe){q, at, path, *loc, 0};
	return net->n_probes - 1;
}

/* What follows an element's port in a path: acc, wrench, load. */
static int resolve_port_suffix(Resolver *r, const Path *p, int i, Ref *ref)
{
	const char *what = p->names[i];
	const char *path = path_text(r, p, i + 1);
	if (!strcmp(what, "acc") || !strcmp(what, "wrench")) {
		ref->kind = REF_PROBE;
		ref->index = add_probe(r, what[0] == 'a' ? OUT_ACC : OUT_WRENCH, ref->port, path, &p->loc);
	} else if (!strcmp(what, "load")) {
		ref->kind = REF_SOURCE;
		ref->index = scope_add_source(r, SRC_LOAD, path, ref->port.element, ref->port.port, 6, &p->loc);
	} else {
		diag_error(r->diag, &p->locs[i], "unknown signal '%s' of port '%s' (it has acc, wrench, load)",
		           what, path_text(r, p, i));
		return -1;
	}
	ref->consumed = i + 1;
	return 0;
}

/* Inside an element: a port, the flywheel's disturbance, or (one port) the element itself. */
static int resolve_in_element(Resolver *r, const Path *p, int i, int element, Ref *ref)
{
	const Element *e = &r->net->elements[element];
	ref->kind = REF_ELEMENT;
	ref->index = element;
	ref->consumed = i;
	if (i == p->n)
		return 0;
	const char *name = p->names[i];
	if (e->kind == EL_FLYWHEEL && !strcmp(name, "disturbance")) {
		ref->kind = REF_SOURCE;
		ref->index = scope_add_source(r, SRC_DISTURBANCE, path_text(r, p, i + 1), element, -1, 5, &p->loc);
		ref->consumed = i + 1;
		return 0;
	}
	int port = element_port_index(e, name);
	if (port < 0) {
		error_unknown_port(r, &p->locs[i], e, name);
		return -1;
	}
	ref->kind = REF_PORT;
	ref->port = (PortRef){element, port};
	ref->consumed = i + 1;
	if (i + 1 < p->n)
		return resolve_port_suffix(r, p, i + 1, ref);
	return 0;
}

/* Walks a dotted path through instances down to an element, port, source or probe. */
int scope_path(Resolver *r, Scope *s, const Path *p, Ref *ref)
{
	memset(ref, 0, sizeof *ref);
	if (!(p = scope_bind(r, s, p)))
		return -1;
	for (int i = 0; i < p->n; i++) {
		Symbol *sym = scope_find_local(s, p->names[i]);
		if (!sym && i) {
			const char *near = nearest_in_scope(r, s, p->names[i]);
			diag_error(r->diag, &p->locs[i], "unknown name '%s' in instance '%s'%s%s%s", p->names[i],
			           path_text(r, p, i), near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
			return -1;
		}
		if (!sym) {
			scope_error_unknown(r, s, &p->locs[i], "name", p->names[i]);
			return -1;
		}
		if (sym->poisoned)
			return -1;   /* its declaration failed and was reported */
		switch (sym->kind) {
		case SYM_INSTANCE:
			s = sym->instance;
			continue;
		case SYM_ELEMENT:
			if (sym->index < 0)
				return -1;   /* its declaration failed and was reported */
			return resolve_in_element(r, p, i + 1, sym->index, ref);
		case SYM_PORT:
			ref->kind = REF_PORT;
			ref->port = sym->port;
			ref->consumed = i + 1;
			return i + 1 < p->n ? resolve_port_suffix(r, p, i + 1, ref) : 0;
		case SYM_MOTOR:
			ref->kind = REF_SOURCE;
			ref->index = sym->index;
			ref->consumed = i + 1;
			return 0;
		case SYM_INPUT:
		case SYM_OUTPUT:
			ref_from_endpoint(&sym->end, ref);
			ref->consumed = i + 1;
			return 0;
		case SYM_BLOCK:
			if (sym->index < 0)
				return -1;   /* its declaration failed and was reported */
			return resolve_block_port(r, p, i + 1, sym->index, ref);
		case SYM_CLAMP:
			ref->kind = REF_CLAMP;
			ref->index = sym->index;
			ref->port = r->net->clamps[sym->index].at;
			ref->consumed = i + 1;
			if (i + 1 < p->n && !strcmp(p->names[i + 1], "wrench")) {
				ref->kind = REF_PROBE;
				ref->index = add_probe(r, OUT_WRENCH, ref->port, path_text(r, p, i + 2), &p->loc);
				r->net->probes[ref->index].clamp = sym->index + 1;   /* it follows the clamp */
				ref->consumed = i + 2;
			} else if (i + 1 < p->n) {
				diag_error(r->diag, &p->locs[i + 1], "unknown signal '%s' of clamp '%s' (it has wrench)",
				           p->names[i + 1], p->names[i]);
				return -1;
			}
			return 0;
		default:
			diag_error(r->diag, &p->locs[i], "'%s' is a %s, not a part or a signal", p->names[i],
			           sym->kind == SYM_PARAM ? "param" : sym->kind == SYM_MODULE ? "module" : "frame");
			return -1;
		}
	}
	diag_error(r->diag, &p->loc, "'%s' is an instance; name one of its ports or signals",
	           path_text(r, p, p->n));
	return -1;
}

int scope_expect_consumed(Resolver *r, const Path *p, const Ref *ref)
{
	if (ref->consumed == p->n)
		return 0;
	diag_error(r->diag, &p->locs[ref->consumed], "unexpected '%s' after '%s'",
	           p->names[ref->consumed], path_text(r, p, ref->consumed));
	return -1;
}

/* A path that must name a port (connect, clamp, port, mate, motor bodies). */
int scope_port(Resolver *r, Scope *s, const Path *p, PortRef *out)
{
	Ref ref;
	if (!(p = scope_bind(r, s, p)))
		return -1;
	if (scope_path(r, s, p, &ref))
		return -1;
	if (ref.kind == REF_ELEMENT) {
		const Element *e = &r->net->elements[ref.index];
		if (e->n_ports != 1) {
			diag_error(r->diag, &p->loc, "%s '%s' has %d ports: name one", e->kind_name, e->path, e->n_ports);
			return -1;
		}
		ref.kind = REF_PORT;
		ref.port = (PortRef){ref.index, 0};
	}
	if (ref.kind == REF_CLAMP)
		ref.kind = REF_PORT;
	if (ref.kind != REF_PORT) {
		diag_error(r->diag, &p->loc, "'%s' is not a port", path_text(r, p, p->n));
		return -1;
	}
	*out = ref.port;
	return scope_expect_consumed(r, p, &ref);
}

int scope_element(Resolver *r, Scope *s, const Path *p, int *element)
{
	Ref ref;
	if (!(p = scope_bind(r, s, p)))
		return -1;
	if (scope_path(r, s, p, &ref))
		return -1;
	if (ref.kind != REF_ELEMENT) {
		diag_error(r->diag, &p->loc, "'%s' is not an element", path_text(r, p, p->n));
		return -1;
	}
	*element = ref.index;
	return 0;
}

/* ---- expression names ------------------------------------------------------------------ */
typedef struct {
	Resolver *r;
	Scope *s;
	const Transform *frame;
	LocalField *fields;
	int n_fields;
} LookupCtx;

static Value port_position_value(LookupCtx *c, PortRef ref)
{
	const double *g = c->r->net->elements[ref.element].ports[ref.port].pos;
	Value v = value_matrix(c->r->arena, 3, 1);
	Dim metre = {{2, 0, 0, 0}};
	transform_point_inverse(c->frame, g, v.v);
	for (int i = 0; i < 3; i++)
		v.dim[i] = metre;
	return v;
}

static int lookup_name(void *ctx, const Path *p, Value *out)
{
	LookupCtx *c = ctx;
	const Path *written = p;
	if (p->index && !(p = scope_bind(c->r, c->s, p)))
		return -1;
	if (p != written && !scope_find_local(c->s, p->names[0])) {
		Symbol *plain = scope_find(c->s, written->names[0]);
		if (plain && plain->kind == SYM_PARAM)
			diag_error(c->r->diag, &written->loc, "'%s' is a param: an index names one of several parts "
			           "declared as %s[i], a value is not indexed", written->names[0], written->names[0]);
		else
			scope_error_unknown(c->r, c->s, &written->locs[0], "name", p->names[0]);
		return -1;
	}
	if (p->n == 1) {
		for (int i = c->n_fields - 1; i >= 0; i--)
			if (!strcmp(c->fields[i].name, p->names[0])) {
				c->fields[i].used = 1;
				*out = c->fields[i].value;
				return 1;
			}
		Symbol *sym = scope_find(c->s, p->names[0]);
		if (sym && sym->poisoned)
			return -1;   /* reported where it was declared */
		if (sym && sym->kind == SYM_PARAM) {
			*out = sym->param.value;
			return 1;
		}
		if (!sym || (sym->kind != SYM_ELEMENT && sym->kind != SYM_PORT && sym->kind != SYM_INSTANCE))
			return 0;
	}
	Symbol *first = scope_find_local(c->s, p->names[0]);
	if (!first || (first->kind != SYM_ELEMENT && first->kind != SYM_PORT &&
	               first->kind != SYM_INSTANCE && first->kind != SYM_CLAMP))
		return 0;
	PortRef ref;
	if (scope_port(c->r, c->s, p, &ref))
		return -1;
	*out = port_position_value(c, ref);
	return 1;
}

static const char *nearest_name(void *ctx, const char *name);

/* The elements a name covers: one element, or every element of an instance. */
static int elements_of(LookupCtx *c, const Expr *arg, int *first, int *last)
{
	if (arg->kind != EX_NAME) {
		diag_error(c->r->diag, &arg->loc, "total_inertia(): name an instance or an element here");
		return -1;
	}
	Scope *s = c->s;
	const Path *p = scope_bind(c->r, s, arg->path);
	for (int i = 0; p && i < p->n; i++) {
		Symbol *sym = scope_find_local(s, p->names[i]);
		if (sym && sym->poisoned)
			return -1;   /* reported where it was declared */
		if (sym && sym->kind == SYM_INSTANCE && i + 1 < p->n) {
			s = sym->instance;
			continue;
		}
		if (sym && sym->kind == SYM_ELEMENT && i + 1 == p->n && sym->index >= 0) {
			*first = sym->index;
			*last = sym->index + 1;
			return 0;
		}
		if (sym && sym->kind == SYM_INSTANCE && i + 1 == p->n) {
			*first = *last = -1;   /* the instance's elements: by path prefix */
			return 1;
		}
		break;
	}
	if (p)
		diag_error(c->r->diag, &arg->loc, "total_inertia(): '%s' is not an instance or an element", p->names[p->n - 1]);
	return -1;
}

static int covers(const Netlist *net, int e, const char *prefix)
{
	return !strncmp(net->elements[e].path, prefix, strlen(prefix));
}

/* total_inertia(POINT, PART...): the 3x3 rigid inertia of the parts about POINT (kg*m^2),
 * parts being instances or elements; appendages count as rigid. */
static int call_total_inertia(LookupCtx *c, const Expr *e, Value *out)
{
	if (e->n < 2) {
		diag_error(c->r->diag, &e->loc, "total_inertia() takes a point and at least one instance or element");
		return -1;
	}
	Value point;
	EvalEnv env = {c->r->arena, c->r->diag, lookup_name, c, 0, NULL, nearest_name, 0, 0, {0, 0}, 0};
	if (eval_expr(&env, e->a[0], &point))
		return -1;
	if (point.rows != 3 || point.cols != 1) {
		diag_error(c->r->diag, &e->a[0]->loc, "total_inertia(): the first argument is the point (x, y, z) or a port");
		return -1;
	}
	double o[3];
	transform_point(c->frame, point.v, o);
	const Netlist *net = c->r->net;
	double J[9] = {0};
	ValueDeps dep = 0, nonlin = 0;
	for (int k = 1; k < e->n; k++) {
		int first, last, whole = elements_of(c, e->a[k], &first, &last);
		if (whole < 0)
			return -1;
		const char *prefix = whole ? arena_printf(c->r->arena, "%s%s.", c->s->prefix,
		                                          path_text(c->r, scope_bind(c->r, c->s, e->a[k]->path), e->a[k]->path->n)) : "";
		for (int i = 0; i < net->n_elements; i++) {
			const Element *el = &net->elements[i];
			if (!element_is_rigid(el) || (whole ? !covers(net, i, prefix) : (i < first || i >= last)))
				continue;
			double d[3] = {el->com[0] - o[0], el->com[1] - o[1], el->com[2] - o[2]};
			double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
			for (int a = 0; a < 3; a++)
				for (int b = 0; b < 3; b++)
					J[a * 3 + b] += el->inertia[a * 3 + b] + el->mass * ((a == b ? d2 : 0) - d[a] * d[b]);
			for (int q = 0; q < el->n_deps; q++) {   /* affine in masses and inertias, not in places */
				const FieldDeps *fd = &el->deps[q];
				dep |= fd->dep;
				int inertial = !strcmp(fd->field, "mass") || !strcmp(fd->field, "inertia") ||
				               !strcmp(fd->field, "Jr") || !strcmp(fd->field, "Jz");
				nonlin |= inertial ? fd->nonlin : fd->dep;
			}
		}
	}
	/* in the coordinates of the caller: R^T J R */
	double Rt[9];
	mat3_transpose(c->frame->R, Rt);
	mat3_rotate(Rt, J, J);
	*out = value_matrix(c->r->arena, 3, 3);
	out->dep = dep;
	out->nonlin = nonlin;
	Dim inertia = {{4, 2, 0, 0}};
	for (int i = 0; i < 9; i++) {
		out->v[i] = J[i];
		out->dim[i] = inertia;
	}
	return 0;
}

/* Params, fields of the element being read, and the scope's names, for "did you mean". */
static const char *nearest_name(void *ctx, const char *name)
{
	LookupCtx *c = ctx;
	int n = c->n_fields;
	for (Scope *t = c->s; t; t = t->lexical)
		n += t->n_symbols;
	const char **names = arena_alloc(c->r->arena, sizeof *names * (size_t)(n + 1));
	n = 0;
	for (int i = 0; i < c->n_fields; i++)
		names[n++] = c->fields[i].name;
	for (Scope *t = c->s; t; t = t->lexical)
		for (int i = 0; i < t->n_symbols; i++)
			names[n++] = t->symbols[i].name;
	return diag_nearest(name, names, n);
}

static int call_hook(void *ctx, const Expr *e, Value *out)
{
	if (strcmp(e->text, "total_inertia"))
		return 0;
	return call_total_inertia(ctx, e, out) ? -1 : 1;
}

int scope_eval(Resolver *r, Scope *s, const Transform *frame, LocalField *fields, int n_fields,
               const Expr *e, Value *out)
{
	LookupCtx ctx = {r, s, frame, fields, n_fields};
	EvalEnv env = {r->arena, r->diag, lookup_name, &ctx, 0, call_hook, nearest_name, 0, 0, {0, 0}, 0};
	return eval_expr(&env, e, out);
}
