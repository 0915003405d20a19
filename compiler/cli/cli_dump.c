/* cli_dump.c — `portnet check --dump=resolved`: the resolved netlist written back in the
 * language, so that it parses and compiles to the same model (tests/golden/dump_roundtrip.sh).
 *
 * What it is: the model at one point of its params (those of the file, --param, uncertain ones
 * at their nominal values), every number SI with its unit written, every element in the
 * global frame. Loops are expanded; each instance becomes a module of its own, instantiated
 * where it was and placed nowhere (its elements are already global), so that every path and
 * state name is the original's (rw[2].bearing.dq.x). Blocks keep their kind where their model
 * gives back its fields (gain, integrator, pd, sum), the others are written as ss. What the
 * numbers no longer depend on is said in comments: the params (a value written in is no longer
 * a param: `--param` on the dump is refused rather than ignored) and the analysis blocks that
 * vary or set one (they would run on one model only), which stay with the source netlist. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "escape.h"
#include "units.h"

enum { ENTRY_ELEMENT, ENTRY_BLOCK, ENTRY_SCOPE };
typedef struct {
	int kind, index;
} Entry;

typedef struct {            /* one instance (or the file itself: prefix "") */
	const char *prefix;       /* "sc.rw[1]." */
	const char *name;         /* "rw[1]" */
	const char *module;       /* the module written for it */
	int parent;               /* -1 for the file */
	int in_elements, in_blocks;   /* listed already in the parent's entries */
	Entry *elements, *blocks; /* its own elements, blocks and child instances, in the order of
	                           * the netlist's elements and of its blocks */
	int n_elements, n_blocks, cap_elements, cap_blocks;
} DumpScope;

typedef struct {
	FILE *fp;
	Arena *arena;
	const Netlist *net;
	DumpScope *scopes;
	int n_scopes, cap_scopes, last;
} Dump;

static void push_entry(Arena *arena, Entry **list, int *n, int *cap, Entry e)
{
	if (*n == *cap) {
		int grown = *cap ? 2 * *cap : 8;
		Entry *bigger = arena_alloc(arena, sizeof *bigger * (size_t)grown);
		if (*n)
			memcpy(bigger, *list, sizeof *bigger * (size_t)*n);
		*list = bigger;
		*cap = grown;
	}
	(*list)[(*n)++] = e;
}

/* The scope of prefix (length len), made with its parents when it is new. */
static int scope_of_prefix(Dump *d, const char *prefix, size_t len)
{
	if (d->last >= 0 && strlen(d->scopes[d->last].prefix) == len && !strncmp(d->scopes[d->last].prefix, prefix, len))
		return d->last;
	for (int i = 0; i < d->n_scopes; i++)
		if (strlen(d->scopes[i].prefix) == len && !strncmp(d->scopes[i].prefix, prefix, len))
			return d->last = i;
	size_t start = len - 1;   /* the parent: the prefix without its last part */
	while (start > 0 && prefix[start - 1] != '.')
		start--;
	int parent = scope_of_prefix(d, prefix, start);
	if (d->n_scopes == d->cap_scopes) {
		int grown = 2 * d->cap_scopes;
		DumpScope *bigger = arena_alloc(d->arena, sizeof *bigger * (size_t)grown);
		memcpy(bigger, d->scopes, sizeof *bigger * (size_t)d->n_scopes);
		d->scopes = bigger;
		d->cap_scopes = grown;
	}
	DumpScope *s = &d->scopes[d->n_scopes];
	memset(s, 0, sizeof *s);
	s->prefix = arena_strndup(d->arena, prefix, len);
	s->name = arena_strndup(d->arena, prefix + start, len - start - 1);
	s->parent = parent;
	char *module = arena_printf(d->arena, "resolved_%d_%s", d->n_scopes, s->name);
	for (char *c = module; *c; c++)   /* rw[1] -> rw_1_ */
		if (*c == '[' || *c == ']')
			*c = '_';
	s->module = module;
	return d->last = d->n_scopes++;
}

/* The scope a dotted path (element, block, motor, clamp) was declared in. */
static int scope_of(Dump *d, const char *path)
{
	const char *dot = strrchr(path, '.');
	return dot ? scope_of_prefix(d, path, (size_t)(dot - path + 1)) : 0;
}

/* Files entry under scope s, and s (then its parents) under theirs the first time. */
static void add_entry(Dump *d, int s, Entry e, int blocks)
{
	for (;;) {
		DumpScope *sc = &d->scopes[s];
		if (blocks)
			push_entry(d->arena, &sc->blocks, &sc->n_blocks, &sc->cap_blocks, e);
		else
			push_entry(d->arena, &sc->elements, &sc->n_elements, &sc->cap_elements, e);
		int *listed = blocks ? &sc->in_blocks : &sc->in_elements;
		if (sc->parent < 0 || *listed)
			return;
		*listed = 1;
		e = (Entry){ENTRY_SCOPE, s};
		s = sc->parent;
	}
}

static void build_scopes(Dump *d)
{
	d->cap_scopes = 16;
	d->scopes = arena_alloc(d->arena, sizeof *d->scopes * (size_t)d->cap_scopes);
	d->scopes[0] = (DumpScope){.prefix = "", .name = "", .module = "", .parent = -1};
	d->n_scopes = 1;
	d->last = 0;
	for (int i = 0; i < d->net->n_elements; i++)
		add_entry(d, scope_of(d, d->net->elements[i].path), (Entry){ENTRY_ELEMENT, i}, 0);
	for (int i = 0; i < d->net->n_blocks; i++)
		add_entry(d, scope_of(d, d->net->blocks[i].path), (Entry){ENTRY_BLOCK, i}, 1);
}

/* ---- numbers ------------------------------------------------------------------------------- */
static void number(FILE *fp, double v)
{
	fprintf(fp, "%.17g", v == 0 ? 0.0 : v);   /* -0 is 0 in every unit */
}

static void vector3(FILE *fp, const double v[3], const char *unit)
{
	fputc('(', fp);
	for (int i = 0; i < 3; i++) {
		number(fp, v[i]);
		fputs(i < 2 ? ", " : ")", fp);
	}
	if (unit)
		fprintf(fp, " %s", unit);
}

/* rows x cols, row-major (col_major: the block models' layout), one unit for all. */
static void matrix(FILE *fp, int rows, int cols, const double *v, int col_major, const char *unit)
{
	fputc('[', fp);
	for (int i = 0; i < rows; i++)
		for (int j = 0; j < cols; j++) {
			number(fp, col_major ? v[j * rows + i] : v[i * cols + j]);
			fputs(j + 1 < cols ? ", " : i + 1 < rows ? "; " : "]", fp);
		}
	if (unit)
		fprintf(fp, " %s", unit);
}

/* A spring's 6x6 K or C, each entry with the unit of its block (a 0 fits every unit). */
static void six_by_six(FILE *fp, const char *field, const double *v, int per_second)
{
	static const char *const stiff[4] = {"N/m", "N/rad", "N", "N*m/rad"};
	static const char *const damp[4] = {"N*s/m", "N*s/rad", "N*s", "N*m*s/rad"};
	fprintf(fp, "  %s = [", field);
	for (int i = 0; i < 36; i++) {
		int row = i / 6, col = i % 6, k = (row < 3 ? 0 : 2) + (col < 3 ? 0 : 1);
		number(fp, v[i]);
		if (v[i] != 0)
			fprintf(fp, " %s", per_second ? damp[k] : stiff[k]);
		fputs(col < 5 ? ", " : row < 5 ? ";\n    " : "];\n", fp);
	}
}

/* ---- elements ------------------------------------------------------------------------------ */
static void ports(FILE *fp, const Element *e, const double origin[3], const double *R)
{
	for (int k = 0; k < e->n_ports; k++) {
		const Port *p = &e->ports[k];
		if (p->shares)
			continue;   /* made again for the further connections at that point */
		double pos[3];
		for (int i = 0; i < 3; i++)   /* R^T (p - origin): in the element's frame */
			pos[i] = R ? R[i] * (p->pos[0] - origin[0]) + R[3 + i] * (p->pos[1] - origin[1]) +
			             R[6 + i] * (p->pos[2] - origin[2])
			           : p->pos[i];
		fprintf(fp, "  port %s = ", p->name);
		vector3(fp, pos, "m");
		fputs(";\n", fp);
	}
}

static void rigid(FILE *fp, const Element *e)
{
	fputs("  mass = ", fp);
	number(fp, e->mass);
	fputs(" kg;\n  com = ", fp);
	vector3(fp, e->com, "m");
	fputs(";\n  inertia = ", fp);
	matrix(fp, 3, 3, e->inertia, 0, "kg*m^2");
	fputs(";\n", fp);
}

/* The e1 the resolver makes of a global spin axis (declare.c, spin_frame): the global axis
 * least aligned with it, made orthogonal to it. */
static void global_e1(const double n[3], double e1[3])
{
	int k = 0;
	for (int i = 1; i < 3; i++)
		if (fabs(n[i]) < fabs(n[k]))
			k = i;
	double len = 0;
	for (int i = 0; i < 3; i++) {
		e1[i] = (i == k) - n[k] * n[i];
		len += e1[i] * e1[i];
	}
	for (int i = 0; i < 3; i++)
		e1[i] /= sqrt(len);
}

/* A wheel whose disturbance axes are not those of its global axis (a wheel in a rotated
 * module: e1 = R x) is written in a frame of its own, (e1, e2, spin) at its centre. */
static void flywheel(FILE *fp, const Element *e, const char *name)
{
	double e1[3];
	global_e1(e->axis, e1);
	int own_frame = fabs(e1[0] - e->e1[0]) + fabs(e1[1] - e->e1[1]) + fabs(e1[2] - e->e1[2]) > 1e-12;
	double R[9] = {e->e1[0], e->e2[0], e->axis[0], e->e1[1], e->e2[1], e->axis[1], e->e1[2], e->e2[2], e->axis[2]};
	if (own_frame) {
		fprintf(fp, "frame %s_spin_axes {\n  origin = ", name);
		vector3(fp, e->com, "m");
		fputs(";\n  rotation = ", fp);   /* columns e1, e2, spin */
		matrix(fp, 3, 3, R, 0, NULL);
		fputs(";\n}\n", fp);
	}
	fprintf(fp, "%s %s {\n", e->kind_name, name);
	if (own_frame)
		fprintf(fp, "  frame = %s_spin_axes;\n  centre = (0, 0, 0) m;\n  axis = z;\n", name);
	else {
		fputs("  centre = ", fp);
		vector3(fp, e->com, "m");
		fputs(";\n  axis = ", fp);
		vector3(fp, e->axis, NULL);
		fputs(";\n", fp);
	}
	fputs("  mass = ", fp);
	number(fp, e->mass);
	fputs(" kg;\n  Jr = ", fp);
	number(fp, e->Jr);
	fputs(" kg*m^2;\n  Jz = ", fp);
	number(fp, e->Jz);
	fputs(" kg*m^2;\n  speed = ", fp);
	number(fp, e->speed);
	fputs(" rad/s;\n", fp);
	ports(fp, e, e->com, own_frame ? R : NULL);
	fputs("}\n", fp);
}

static void spring(FILE *fp, const Element *e)
{
	fputs("  at = ", fp);
	vector3(fp, e->at, "m");
	fputs(";\n  axes = ", fp);
	matrix(fp, 3, 3, e->R, 0, NULL);
	fputs(";\n", fp);
	six_by_six(fp, "stiffness", e->stiffness, 0);
	six_by_six(fp, "damping", e->damping, 1);
}

static void appendage_modes(FILE *fp, const Element *e)
{
	for (int m = 0; m < e->n_modes; m++) {
		const double *l = e->modes[m].participation;
		fputs("  mode { freq = ", fp);
		number(fp, e->modes[m].omega);
		fputs(" rad/s; damping = ", fp);
		number(fp, e->modes[m].zeta);
		fputs("; participation = (", fp);
		for (int i = 0; i < 6; i++) {
			number(fp, l[i]);
			fputs(i < 5 ? ", " : "); }\n", fp);
		}
	}
}

static void element(FILE *fp, const Element *e, const char *name)
{
	if (e->kind == EL_FLYWHEEL) {
		flywheel(fp, e, name);
		return;
	}
	fprintf(fp, "%s %s {\n", e->kind_name, name);
	if (e->kind == EL_SPRING)
		spring(fp, e);
	else
		rigid(fp, e);
	if (e->kind == EL_APPENDAGE)
		appendage_modes(fp, e);
	ports(fp, e, e->com, NULL);
	fputs("}\n", fp);
}

/* ---- signal blocks ------------------------------------------------------------------------- */
/* The kinds whose fields the model gives back exactly; the others (tf, rpe_filter, an ss)
 * are written as their state space. A block without states is a gain. */
static void block(FILE *fp, const SignalBlock *b, const char *name)
{
	int n = b->ny;
	if (b->kind == BLK_INTEGRATOR) {
		fprintf(fp, "integrator %s { channels = %d; }\n", name, n);
	} else if (b->kind == BLK_PD) {   /* D = [-diag(kp), -diag(kd)] */
		fprintf(fp, "pd %s {\n  kp = (", name);
		for (int i = 0; i < n; i++) {
			number(fp, -b->D[i * n + i]);
			fputs(i + 1 < n ? ", " : ");\n  kd = (", fp);
		}
		for (int i = 0; i < n; i++) {
			number(fp, -b->D[(n + i) * n + i]);
			fputs(i + 1 < n ? ", " : ");\n}\n", fp);
		}
	} else if (b->kind == BLK_SUM) {   /* D = [s1 I, s2 I, ...] */
		fprintf(fp, "sum %s {\n  signs = [", name);
		for (int i = 0; i < b->n_in; i++) {
			number(fp, b->D[(i * n) * n]);
			fputs(i + 1 < b->n_in ? ", " : "];\n", fp);
		}
		fprintf(fp, "  channels = %d;\n}\n", n);
	} else if (b->nx == 0) {
		fprintf(fp, "gain %s {\n  value = ", name);
		matrix(fp, b->ny, b->nu, b->D, 1, NULL);
		fputs(";\n}\n", fp);
	} else {
		if (b->kind != BLK_SS)
			fprintf(fp, "# %s '%s', as its state space\n", b->kind_name, name);
		fprintf(fp, "ss %s {\n  A = ", name);
		matrix(fp, b->nx, b->nx, b->A, 1, NULL);
		fputs(";\n  B = ", fp);
		matrix(fp, b->nx, b->nu, b->B, 1, NULL);
		fputs(";\n  C = ", fp);
		matrix(fp, b->ny, b->nx, b->C, 1, NULL);
		fputs(";\n  D = ", fp);
		matrix(fp, b->ny, b->nu, b->D, 1, NULL);
		fputs(";\n}\n", fp);
	}
}

/* ---- signals ------------------------------------------------------------------------------- */
static const char *source_path(Dump *d, const Source *src)
{
	const Element *e = &d->net->elements[src->element];
	if (src->kind == SRC_DISTURBANCE)
		return arena_printf(d->arena, "%s.disturbance", e->path);
	if (src->kind == SRC_LOAD)
		return arena_printf(d->arena, "%s.%s.load", e->path, e->ports[src->port].name);
	return src->path;   /* a motor: exported by its instance under its own name */
}

static const char *probe_path(Dump *d, const Probe *p)
{
	if (p->clamp)
		return arena_printf(d->arena, "%s.wrench", d->net->clamps[p->clamp - 1].name);
	const Element *e = &d->net->elements[p->at.element];
	return arena_printf(d->arena, "%s.%s.%s", e->path, e->ports[p->at.port].name,
	                    p->quantity == OUT_ACC ? "acc" : "wrench");
}

/* An endpoint as a wire names it: the signal, then [i] or [i:j] when it is not all of it. */
static const char *endpoint_path(Dump *d, const Endpoint *end)
{
	const Netlist *net = d->net;
	const char *path;
	int offset = 0, whole = end->count;
	if (end->kind == END_SOURCE) {
		path = source_path(d, &net->sources[end->index]);
		whole = net->sources[end->index].channels;
	} else if (end->kind == END_PROBE) {
		path = probe_path(d, &net->probes[end->index]);
		whole = 6;
	} else {
		const SignalBlock *b = &net->blocks[end->index];
		int n = end->kind == END_BLOCK_IN ? b->n_in : b->n_out;
		const BlockPort *ports = end->kind == END_BLOCK_IN ? b->in : b->out, *p = &ports[0];
		for (int i = 0; i < n; i++)
			if (end->first >= ports[i].offset && end->first < ports[i].offset + ports[i].count)
				p = &ports[i];
		path = arena_printf(d->arena, "%s.%s", b->path, p->name);
		offset = p->offset;
		whole = p->count;
	}
	int first = end->first - offset + 1, last = first + end->count - 1;
	if (first == 1 && end->count == whole)
		return path;
	return first == last ? arena_printf(d->arena, "%s[%d]", path, first)
	                     : arena_printf(d->arena, "%s[%d:%d]", path, first, last);
}

/* ---- the instances, as modules -------------------------------------------------------------- */
static const char *relative(const char *path, const DumpScope *s)
{
	return path + strlen(s->prefix);
}

static void entry(Dump *d, const DumpScope *s, Entry e)
{
	if (e.kind == ENTRY_ELEMENT)
		element(d->fp, &d->net->elements[e.index], relative(d->net->elements[e.index].path, s));
	else if (e.kind == ENTRY_BLOCK)
		block(d->fp, &d->net->blocks[e.index], relative(d->net->blocks[e.index].path, s));
	else
		fprintf(d->fp, "instance %s = %s();\n", d->scopes[e.index].name, d->scopes[e.index].module);
}

static int scope_has(const DumpScope *s, int child, int blocks)
{
	const Entry *list = blocks ? s->blocks : s->elements;
	int n = blocks ? s->n_blocks : s->n_elements;
	for (int i = 0; i < n; i++)
		if (list[i].kind == ENTRY_SCOPE && list[i].index == child)
			return 1;
	return 0;
}

/* The declarations of s in an order that keeps both the elements' order and the blocks'
 * (the order of the states): two lists merged, an instance written when it heads both. */
static void declarations(Dump *d, const DumpScope *s)
{
	int i = 0, j = 0;
	char *done = arena_alloc(d->arena, (size_t)d->n_scopes);
	while (i < s->n_elements || j < s->n_blocks) {
		const Entry *a = i < s->n_elements ? &s->elements[i] : NULL, *b = j < s->n_blocks ? &s->blocks[j] : NULL;
		if (a && a->kind == ENTRY_SCOPE && done[a->index]) {
			i++;
			continue;
		}
		if (b && b->kind == ENTRY_SCOPE && done[b->index]) {
			j++;
			continue;
		}
		const Entry *next = a && (a->kind != ENTRY_SCOPE || !scope_has(s, a->index, 1)) ? a
		                  : b && (b->kind != ENTRY_SCOPE || !scope_has(s, b->index, 0)) ? b
		                  : a ? a : b;
		entry(d, s, *next);
		if (next->kind == ENTRY_SCOPE)
			done[next->index] = 1;
		if (next == a)
			i++;
		else
			j++;
	}
}

/* Motors and named clamps, where they were declared (a clamp's name reaches its wrench). */
static void scope_wiring(Dump *d, int si)
{
	const DumpScope *s = &d->scopes[si];
	const Netlist *net = d->net;
	for (int i = 0; i < net->n_sources; i++) {
		const Source *src = &net->sources[i];
		if (src->kind != SRC_MOTOR || scope_of(d, src->path) != si)
			continue;
		fprintf(d->fp, "motor %s: %s on %s;\n", relative(src->path, s), relative(net->elements[src->element].path, s),
		        relative(net->elements[src->reaction].path, s));
		if (si)   /* exported, for the inputs and wires that name it from outside */
			fprintf(d->fp, "input %s;\n", relative(src->path, s));
	}
	for (int i = 0; i < net->n_clamps; i++) {
		const Clamp *c = &net->clamps[i];
		const Element *e = &net->elements[c->at.element];
		if (!c->name ? !si : scope_of(d, c->name) == si) {
			const char *at = arena_printf(d->arena, "%s.%s", relative(e->path, s), e->ports[c->at.port].name);
			if (c->name)
				fprintf(d->fp, "clamp %s = %s;\n", relative(c->name, s), at);
			else
				fprintf(d->fp, "clamp %s;\n", at);
		}
	}
}

/* Children first: a module is declared before it is instantiated. */
static void modules(Dump *d, int si)
{
	for (int i = 1; i < d->n_scopes; i++)
		if (d->scopes[i].parent == si)
			modules(d, i);
	if (!si)
		return;
	fprintf(d->fp, "module %s() {   # instance %.*s\n", d->scopes[si].module,
	        (int)strlen(d->scopes[si].prefix) - 1, d->scopes[si].prefix);
	declarations(d, &d->scopes[si]);
	scope_wiring(d, si);
	fputs("}\n", d->fp);
}

/* ---- the file's own statements -------------------------------------------------------------- */
static void string(FILE *fp, const char *field, const char *s)
{
	if (!s)
		return;
	fprintf(fp, "  %s = \"", field);
	for (; *s; s++)
		fprintf(fp, *s == '"' || *s == '\\' ? "\\%c" : "%c", *s);
	fputs("\";\n", fp);
}

static void hz(FILE *fp, double f)
{
	number(fp, f);
	fputs(" Hz", fp);
}

static void analysis_fields(FILE *fp, const Analysis *a)
{
	fprintf(fp, "  from = %s;\n  to = %s;\n", a->from, a->to);
	if (a->kind == AN_SWEEP || a->kind == AN_POINTING) {
		fprintf(fp, "  freq = %s(", a->freq.log ? "log" : "lin");
		hz(fp, a->freq.start);
		fputs(", ", fp);
		hz(fp, a->freq.stop);
		fprintf(fp, ", %d);\n", a->freq.n);
	}
	if (a->has_show) {
		const char *what = a->channel_in ? "channel" : "sigma";
		fprintf(fp, "  show = %s%s", a->peak ? "peak(" : "", what);
		if (a->channel_in)
			fprintf(fp, "(%d, %d)", a->channel_in, a->channel_out);
		fputs(a->peak ? ");\n" : ";\n", fp);
	}
	if (a->kind == AN_POINTING) {
		fputs("  coefficients = (", fp);
		for (int i = 0; i < 5; i++) {
			number(fp, a->coef[i]);
			fputs(i < 3 ? " kg*m, " : i < 4 ? " kg*m^2, " : " kg*m^2);\n", fp);
		}
		fprintf(fp, "  normalisation = %s;\n  t_delta = ", a->envelope ? "envelope" : "fixed");
		number(fp, a->t_delta);
		fputs(" s;\n  eps_max = ", fp);
		number(fp, a->eps_max);
		fputs(" rad;\n", fp);
		if (a->has_speed) {
			fputs("  speed = ", fp);
			number(fp, a->speed);
			fputs(" rad/s;\n", fp);
		}
	}
}

static void analysis(FILE *fp, const Netlist *net, const Analysis *a)
{
	static const char *const kinds[] = {"sweep", "campbell", "pointing", "harmonic"};
	if (a->kind == AN_POINTING && net->n_uncertain) {   /* a robust budget (cli_pointing.c) */
		fprintf(fp, "# analysis pointing %s runs over the ranges of the uncertain params, which the numbers above hold at "
		        "their nominal values; run it on the source netlist\n", a->name);
		return;
	}
	if (a->has_vary || a->n_sets) {
		fprintf(fp, "# analysis %s %s %s '%s': the numbers above hold one value of it; run it on the source netlist\n",
		        kinds[a->kind], a->name, a->has_vary ? "varies" : "sets", a->has_vary ? a->vary.param->name : a->sets[0].param->name);
		return;
	}
	fprintf(fp, "analysis %s %s {\n", kinds[a->kind], a->name);
	analysis_fields(fp, a);
	string(fp, "output", a->output);
	string(fp, "plot", a->plot);
	string(fp, "golden", a->golden);
	if (a->has_rtol) {
		fputs("  rtol = ", fp);
		number(fp, a->rtol);
		fputs(";\n", fp);
	}
	if (a->has_atol) {
		fputs("  atol = ", fp);
		number(fp, a->atol);
		fputs(";\n", fp);
	}
	if (a->golden_every > 1)
		fprintf(fp, "  golden_every = %d;\n", a->golden_every);
	fputs("}\n", fp);
}

static void params_comment(FILE *fp, const Netlist *net)
{
	if (!net->n_params)
		return;
	fputs("# params, held in the numbers below at these values:\n", fp);
	for (int i = 0; i < net->n_params; i++) {
		const Param *p = &net->params[i];
		char buf[64];
		const char *si = units_si_text(p->value.dim[0], buf, sizeof buf);   /* "": dimensionless */
		const char *unit = p->unit ? p->unit : si ? si : "(SI)";
		if (!value_is_scalar(&p->value))
			continue;
		fprintf(fp, "#   %s = %.10g%s%s", p->name, p->value.v[0] / p->unit_scale, *unit ? " " : "", unit);
		if (p->range != PR_NONE)
			fprintf(fp, " (%s%s)", p->range == PR_VARYING ? "varying" : "uncertain",
			        p->fixed ? ", fixed" : ": its nominal value");
		fputc('\n', fp);
	}
}

static void top_wiring(Dump *d)
{
	const Netlist *net = d->net;
	FILE *fp = d->fp;
	for (int i = 0; i < net->n_connections; i++) {
		const PortRef a = net->connections[i].a, b = net->connections[i].b;
		fprintf(fp, "connect %s.%s -- %s.%s;\n", net->elements[a.element].path, net->elements[a.element].ports[a.port].name,
		        net->elements[b.element].path, net->elements[b.element].ports[b.port].name);
	}
	scope_wiring(d, 0);
	for (int i = 0; i < net->n_exports; i++)
		if (net->exports[i].top_level) {
			const Element *e = &net->elements[net->exports[i].ref.element];
			fprintf(fp, "port %s = %s.%s;\n", net->exports[i].path, e->path, e->ports[net->exports[i].ref.port].name);
		}
	for (int i = 0; i < net->n_inputs; i++) {
		const InputDecl *in = &net->inputs[i];
		const char *path = endpoint_path(d, &in->at);
		if (!strcmp(path, in->name))   /* a motor of the file, exported under its own name */
			fprintf(fp, "input %s;\n", in->name);
		else
			fprintf(fp, "input %s = %s;\n", in->name, path);
	}
	for (int i = 0; i < net->n_outputs; i++)
		fprintf(fp, "output %s = %s;\n", net->outputs[i].name, endpoint_path(d, &net->outputs[i].at));
	for (int i = 0; i < net->n_wires; i++)
		fprintf(fp, "wire %s -> %s;\n", endpoint_path(d, &net->wires[i].from), endpoint_path(d, &net->wires[i].to));
	for (int i = 0; i < net->n_free; i++)
		fprintf(fp, "free %s;\n", net->free_parts[i].element >= 0 ? net->elements[net->free_parts[i].element].path
		                                                          : net->free_parts[i].path);
}

void cli_dump_resolved(FILE *fp, Arena *arena, const Netlist *net, const char *file)
{
	char shown[1024];
	fprintf(fp, "# resolved netlist of %s: global frame, SI units; it compiles to the same model\n",
	        diag_visible(shown, sizeof shown, file));
	params_comment(fp, net);
	if (!net->n_elements && !net->n_blocks) {   /* modules and params only: nothing was made */
		fputs("# the file declares no element and no block: its resolved netlist is empty\n", fp);
		return;
	}
	Dump d = {fp, arena, net, NULL, 0, 0, 0};
	build_scopes(&d);
	modules(&d, 0);
	declarations(&d, &d.scopes[0]);
	top_wiring(&d);
	for (int i = 0; i < net->n_analyses; i++)
		analysis(fp, net, &net->analyses[i]);
}
