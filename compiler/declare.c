/* declare.c — element and frame declarations: the field table of each kind (read and checked
 * for dimensions and shapes by fields.c), physical sanity (positive mass, positive-definite
 * inertia, non-negative stiffness, positive residual mass of appendages), and the
 * transformation of everything to the global frame. Control blocks are declare_signals.c's. */
#include "declare.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "fields.h"

static const FieldSpec body_fields[] = {
	FIELD_SPEC("mass", "kg", 1, 1, 1), FIELD_SPEC("inertia", "kg*m^2", 3, 3, 1), FIELD_SPEC("com", "m", 3, 1, 0),
	FIELD_SPEC_END};
static const FieldSpec spring_fields[] = {
	FIELD_SPEC("stiffness", NULL, 6, 6, 1), FIELD_SPEC("damping", NULL, 6, 6, 0), FIELD_SPEC("at", "m", 3, 1, 1),
	FIELD_SPEC("axes", "1", 3, 3, 0), FIELD_SPEC_END};
static const FieldSpec flywheel_fields[] = {
	FIELD_SPEC("mass", "kg", 1, 1, 1), FIELD_SPEC("Jr", "kg*m^2", 1, 1, 1), FIELD_SPEC("Jz", "kg*m^2", 1, 1, 1),
	FIELD_SPEC("centre", "m", 3, 1, 1), FIELD_SPEC("axis", "1", 3, 1, 0), FIELD_SPEC("speed", "rad/s", 1, 1, 1),
	FIELD_SPEC_END};
static const FieldSpec appendage_fields[] = {
	FIELD_SPEC("mass", "kg", 1, 1, 1), FIELD_SPEC("inertia", "kg*m^2", 3, 3, 1), FIELD_SPEC("com", "m", 3, 1, 1),
	FIELD_SPEC_END};
static const FieldSpec mode_fields[] = {
	FIELD_SPEC("freq", "rad/s", 1, 1, 1), FIELD_SPEC("damping", "1", 1, 1, 1), FIELD_SPEC("participation", NULL, 6, 1, 1),
	FIELD_SPEC_END};
static const FieldSpec frame_fields[] = {
	FIELD_SPEC("origin", "m", 3, 1, 0), FIELD_SPEC("rotation", "1", 3, 3, 0), FIELD_SPEC_END};

static const Dim dim_metre = {{2, 0, 0, 0}};

static double scalar(const BlockValues *bv, const char *name, double fallback)
{
	const LocalField *f = fields_get(bv, name);
	return f ? f->value.v[0] : fallback;
}

static void vector3(const BlockValues *bv, const char *name, double out[3])
{
	const LocalField *f = fields_get(bv, name);
	for (int i = 0; i < 3; i++)
		out[i] = f ? f->value.v[i] : 0;
}

/* ---- physical checks ------------------------------------------------------------------ */
/* Smallest eigenvalue of a symmetric n x n (row-major) matrix, n <= 6. */
static double min_eigenvalue(const double *a, int n)
{
	double w[6], copy[36];
	memcpy(copy, a, sizeof(double) * (size_t)(n * n));
	if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', n, copy, n, w) != 0)
		return NAN;
	return w[0];
}

static double asymmetry(const double *a, int n)
{
	double worst = 0, scale = 0;
	for (int i = 0; i < n * n; i++)
		scale = fmax(scale, fabs(a[i]));
	for (int i = 0; i < n; i++)
		for (int j = 0; j < i; j++)
			worst = fmax(worst, fabs(a[i * n + j] - a[j * n + i]));
	return scale > 0 ? worst / scale : 0;
}

static int check_mass(Resolver *r, const BlockValues *bv, const Loc *fallback, double mass)
{
	if (mass > 0)
		return 0;
	const LocalField *f = fields_get(bv, "mass");
	diag_error(r->diag, f ? &f->loc : fallback, "%s: mass must be positive, found %g kg", bv->what, mass);
	return -1;
}

static int check_inertia(Resolver *r, const Loc *loc, const char *what, const double J[9])
{
	if (asymmetry(J, 3) > 1e-12) {
		diag_error(r->diag, loc, "%s: inertia is not symmetric", what);
		return -1;
	}
	double lmin = min_eigenvalue(J, 3);
	if (!(lmin > 0)) {
		diag_error(r->diag, loc, "%s: inertia is not positive definite (smallest principal moment %g kg*m^2)",
		           what, lmin);
		return -1;
	}
	return 0;
}

static int check_stiffness(Resolver *r, const LocalField *f, const char *what)
{
	if (!f)
		return 0;
	const double *k = f->value.v;
	if (asymmetry(k, 6) > 1e-12)
		diag_warning(r->diag, &f->loc, "%s: %s is not symmetric (the model uses it as given)", what, f->name);
	double scale = 0;
	for (int i = 0; i < 36; i++)
		scale = fmax(scale, fabs(k[i]));
	double sym[36];
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++)
			sym[i * 6 + j] = 0.5 * (k[i * 6 + j] + k[j * 6 + i]);
	double lmin = min_eigenvalue(sym, 6);
	if (lmin < -1e-12 * scale) {
		diag_error(r->diag, &f->loc, "%s: %s is negative in some direction (smallest eigenvalue %g): a passive element cannot have negative %s",
		           what, f->name, lmin, f->name);
		return -1;
	}
	return 0;
}

/* ---- rotations and frames ------------------------------------------------------------- */
int declare_rotation(Resolver *r, const Loc *loc, const Value *v, double R[9])
{
	if (v->rows != 3 || v->cols != 3) {
		diag_error(r->diag, loc, "a rotation must be a 3x3 matrix, e.g. rot(z, 45 deg)");
		return -1;
	}
	memcpy(R, v->v, 9 * sizeof *R);
	double err = mat3_orthonormal_error(R);
	if (err > 1e-9) {
		diag_error(r->diag, loc, "rotation matrix is not orthonormal (|R^T R - I| = %.3g)", err);
		return -1;
	}
	if (mat3_det(R) < 0) {
		diag_error(r->diag, loc, "rotation matrix is a reflection (determinant -1)");
		return -1;
	}
	return 0;
}

int declare_frame(Resolver *r, Scope *s, const Block *b, Transform *out)
{
	BlockValues *bv = arena_alloc(r->arena, sizeof *bv);
	bv->what = arena_printf(r->arena, "frame '%s'", b->name);
	if (fields_read(r, s, b, frame_fields, bv) || fields_check(r, &b->name_loc, frame_fields, bv))
		return -1;
	Transform local;
	transform_identity(&local);
	vector3(bv, "origin", local.origin);
	const LocalField *rot = fields_get(bv, "rotation");
	if (rot && declare_rotation(r, &rot->loc, &rot->value, local.R))
		return -1;
	transform_compose(&bv->frame, &local, out);
	for (int i = 0; i < bv->n_fields; i++)   /* a frame that moves with a param */
		if (bv->fields[i].value.dep && !r->net->geometry_dep) {
			r->net->geometry_dep = bv->fields[i].value.dep;
			r->net->geometry_loc = bv->fields[i].loc;
		}
	return 0;
}

/* ---- elements ------------------------------------------------------------------------- */
static int add_ports(Resolver *r, const BlockValues *bv, Element *e)
{
	e->n_ports = bv->n_ports;
	e->ports = arena_alloc(r->arena, sizeof *e->ports * (size_t)(bv->n_ports + 1));
	for (int i = 0; i < bv->n_ports; i++) {
		const Value *v = &bv->port_values[i];
		if (v->rows != 3 || v->cols != 1 || value_check_dim(r->diag, &bv->ports[i]->value->loc,
		                                                   arena_printf(r->arena, "%s: port %s", bv->what, bv->ports[i]->name),
		                                                   v, dim_metre, "m")) {
			if (v->rows != 3 || v->cols != 1)
				diag_error(r->diag, &bv->ports[i]->value->loc, "%s: port '%s' must be a point (x, y, z)",
				           bv->what, bv->ports[i]->name);
			return -1;
		}
		e->ports[i].name = bv->ports[i]->name;
		e->ports[i].loc = bv->ports[i]->name_loc;
		transform_point(&bv->frame, v->v, e->ports[i].pos);
	}
	return 0;
}

static void rigid_data(const BlockValues *bv, Element *e, const double J_local[9])
{
	double com[3];
	vector3(bv, e->kind == EL_FLYWHEEL ? "centre" : "com", com);
	transform_point(&bv->frame, com, e->com);
	e->mass = scalar(bv, "mass", 0);
	mat3_rotate(bv->frame.R, J_local, e->inertia);
}

static int declare_body(Resolver *r, const BlockValues *bv, Element *e)
{
	const LocalField *J = fields_get(bv, "inertia");
	rigid_data(bv, e, J->value.v);
	return check_mass(r, bv, &J->loc, e->mass) || check_inertia(r, &J->loc, bv->what, J->value.v) ? -1 : 0;
}

static int declare_spring(Resolver *r, const BlockValues *bv, Element *e, const Loc *loc)
{
	if (e->n_ports != 2) {
		diag_error(r->diag, loc, "%s needs exactly two ports (the first is its P side, the second its C side), found %d",
		           bv->what, e->n_ports);
		return -1;
	}
	const LocalField *K = fields_get(bv, "stiffness"), *C = fields_get(bv, "damping"), *axes = fields_get(bv, "axes");
	double local_at[3], R_local[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
	vector3(bv, "at", local_at);
	transform_point(&bv->frame, local_at, e->at);
	if (axes && declare_rotation(r, &axes->loc, &axes->value, R_local))
		return -1;
	mat3_mul(bv->frame.R, R_local, e->R);
	memcpy(e->stiffness, K->value.v, sizeof e->stiffness);
	if (C)
		memcpy(e->damping, C->value.v, sizeof e->damping);
	return check_stiffness(r, K, bv->what) | check_stiffness(r, C, bv->what);
}

/* e1, e2 complete the spin axis n to a right-handed frame: the disturbance axes (a, b, c).
 * e1 is the element frame's axis least aligned with the local spin axis, made orthogonal to
 * it: for axis = z that is the frame's x axis, and e2 its y axis. */
static void spin_frame(const double R[9], const double axis_local[3], Element *e)
{
	/* a direction: scaled by its largest entry first, so that neither (1e300, 1e300, 0)
	 * overflows nor (1e-300, 0, 1e-300) underflows on the way to unit length */
	double big = fmax(fabs(axis_local[0]), fmax(fabs(axis_local[1]), fabs(axis_local[2])));
	double a[3] = {axis_local[0] / big, axis_local[1] / big, axis_local[2] / big};
	double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
	for (int i = 0; i < 3; i++)
		a[i] /= len;
	int k = 0;
	for (int i = 1; i < 3; i++)
		if (fabs(a[i]) < fabs(a[k]))
			k = i;
	double seed[3] = {0, 0, 0}, e1_local[3], e1[3], n[3];
	seed[k] = 1;
	for (int i = 0; i < 3; i++)
		e1_local[i] = seed[i] - a[k] * a[i];
	len = sqrt(e1_local[0] * e1_local[0] + e1_local[1] * e1_local[1] + e1_local[2] * e1_local[2]);
	for (int i = 0; i < 3; i++)
		e1_local[i] /= len;
	mat3_vec(R, a, n);
	mat3_vec(R, e1_local, e1);
	double e2[3] = {n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]};
	memcpy(e->axis, n, sizeof n);
	memcpy(e->e1, e1, sizeof e1);
	memcpy(e->e2, e2, sizeof e2);
}

/* Jr, Jz > 0 (Jz = 0 would leave the spin without inertia). Jz > 2 Jr, which no rigid
 * rotor has (a thin disc has Jz = 2 Jr), is taken as given, like the paper's plate with
 * Jz > Jx + Jy: the linear model needs only positive moments (LANGUAGE.md, Degenerate models). */
static int check_moments(Resolver *r, const BlockValues *bv, const Element *e)
{
	if (e->Jr > 0 && e->Jz > 0)
		return 0;
	const LocalField *bad = fields_get(bv, !(e->Jr > 0) ? "Jr" : "Jz");
	diag_error(r->diag, &bad->loc, "%s: %s must be positive, found %g kg*m^2", bv->what, bad->name, bad->value.v[0]);
	return -1;
}

static int declare_flywheel(Resolver *r, const BlockValues *bv, Element *e, const Loc *loc)
{
	double axis[3] = {0, 0, 1};
	const LocalField *a = fields_get(bv, "axis");
	if (a) {
		memcpy(axis, a->value.v, sizeof axis);
		if (axis[0] == 0 && axis[1] == 0 && axis[2] == 0) {
			diag_error(r->diag, &a->loc, "%s: the spin axis is the zero vector", bv->what);
			return -1;
		}
	}
	spin_frame(bv->frame.R, axis, e);
	e->Jr = scalar(bv, "Jr", 0);
	e->Jz = scalar(bv, "Jz", 0);
	e->speed = scalar(bv, "speed", 0);
	/* J = Jr (I - n n^T) + Jz n n^T in global axes */
	double J[9];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			J[i * 3 + j] = e->Jr * ((i == j) - e->axis[i] * e->axis[j]) + e->Jz * e->axis[i] * e->axis[j];
	double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
	rigid_data(bv, e, identity);
	memcpy(e->inertia, J, sizeof J);   /* already global: built from the global axis */
	if (e->n_ports == 0) {   /* the wheel's own port at its centre */
		e->n_ports = 1;
		e->ports[0] = (Port){"P", {e->com[0], e->com[1], e->com[2]}, *loc, 0};
	}
	if (check_moments(r, bv, e))
		return -1;
	return check_mass(r, bv, loc, e->mass) || check_inertia(r, loc, bv->what, J) ? -1 : 0;
}

/* D_P0 - sum l^T l must stay positive definite: the modes cannot carry more than the mass. */
static int check_residual_mass(Resolver *r, const Loc *loc, const char *what, const Element *e)
{
	double tau[36], D[36] = {0}, tmp[36], tauT[36], DP[36];
	for (int i = 0; i < 3; i++) {
		D[i * 6 + i] = e->mass;
		for (int j = 0; j < 3; j++)
			D[(3 + i) * 6 + 3 + j] = e->inertia[i * 3 + j];
	}
	tau6(e->com, e->ports[0].pos, tau);   /* tau_{G P} */
	mat6_transpose(tau, tauT);
	mat6_mul(D, tau, tmp);
	mat6_mul(tauT, tmp, DP);
	for (int m = 0; m < e->n_modes; m++)
		for (int i = 0; i < 6; i++)
			for (int j = 0; j < 6; j++)
				DP[i * 6 + j] -= e->modes[m].participation[i] * e->modes[m].participation[j];
	double lmin = min_eigenvalue(DP, 6);
	if (!(lmin > 0)) {
		diag_error(r->diag, loc, "%s: the participation factors exceed the rigid mass (residual mass D_P0 - L^T L is not positive definite, smallest eigenvalue %g)",
		           what, lmin);
		return -1;
	}
	return 0;
}

/* ---- dependence on uncertain params ---------------------------------------------------- */
static void add_dep(Element *e, const char *field, const Value *v, const Loc *loc)
{
	if (v->dep)
		e->deps[e->n_deps++] = (FieldDeps){field, v->dep, v->nonlin, *loc};
}

/* The fields and ports of e that depend on uncertain params (modes add theirs as they are read). */
static void record_deps(Resolver *r, const BlockValues *bv, Element *e)
{
	e->deps = arena_alloc(r->arena, sizeof *e->deps * (size_t)(bv->n_fields + bv->n_ports + 3 * bv->n_blocks + 1));
	e->n_deps = 0;
	for (int i = 0; i < bv->n_fields; i++)
		add_dep(e, bv->fields[i].name, &bv->fields[i].value, &bv->fields[i].loc);
	for (int i = 0; i < bv->n_ports; i++)
		add_dep(e, arena_printf(r->arena, "port %s", bv->ports[i]->name), &bv->port_values[i],
		        &bv->ports[i]->value->loc);
}

static int declare_mode(Resolver *r, Scope *s, const BlockValues *owner, const Item *it, Mode *m, Element *e)
{
	BlockValues *bv = arena_alloc(r->arena, sizeof *bv);
	bv->what = arena_printf(r->arena, "%s, mode", owner->what);
	bv->frame = owner->frame;
	if (strcmp(it->block->keyword, "mode")) {
		diag_error(r->diag, &it->block->keyword_loc, "%s: unexpected block '%s' (only 'mode { }' blocks)",
		           owner->what, it->block->keyword);
		return -1;
	}
	if (fields_read(r, s, it->block, mode_fields, bv) || fields_check(r, &it->block->keyword_loc, mode_fields, bv))
		return -1;
	m->omega = scalar(bv, "freq", 0);
	m->zeta = scalar(bv, "damping", 0);
	for (int i = 0; i < bv->n_fields; i++)   /* "mode 2 freq": the caller has counted this mode */
		add_dep(e, arena_printf(r->arena, "mode %d %s", e->n_modes, bv->fields[i].name), &bv->fields[i].value,
		        &bv->fields[i].loc);
	m->loc = it->block->keyword_loc;
	if (!(m->omega > 0) || m->zeta < 0) {
		diag_error(r->diag, &it->block->keyword_loc, "%s: frequency must be positive and damping non-negative",
		           bv->what);
		return -1;
	}
	const double *l = fields_get(bv, "participation")->value.v, *R = owner->frame.R;
	for (int b = 0; b < 2; b++)   /* l_global = blkdiag(R, R) l_local */
		for (int i = 0; i < 3; i++)
			m->participation[3 * b + i] = R[i * 3] * l[3 * b] + R[i * 3 + 1] * l[3 * b + 1] + R[i * 3 + 2] * l[3 * b + 2];
	return 0;
}

static int declare_appendage(Resolver *r, Scope *s, const BlockValues *bv, Element *e, const Loc *loc)
{
	if (e->n_ports != 1) {
		diag_error(r->diag, loc, "%s needs exactly one port (its root), found %d", bv->what, e->n_ports);
		return -1;
	}
	const LocalField *J = fields_get(bv, "inertia");
	rigid_data(bv, e, J->value.v);
	if (check_mass(r, bv, &J->loc, e->mass) || check_inertia(r, &J->loc, bv->what, J->value.v))
		return -1;
	e->modes = arena_alloc(r->arena, sizeof *e->modes * (size_t)(bv->n_blocks + 1));
	int status = 0;
	for (int i = 0; i < bv->n_blocks; i++)
		status |= declare_mode(r, s, bv, bv->blocks[i], &e->modes[e->n_modes++], e);
	return status ? -1 : check_residual_mass(r, loc, bv->what, e);
}

static const struct {
	const char *keyword;
	ElementKind kind;
	const FieldSpec *fields;
} element_kinds[] = {
	{"body", EL_BODY, body_fields},           {"spring", EL_SPRING, spring_fields},
	{"isolator", EL_SPRING, spring_fields},   {"flywheel", EL_FLYWHEEL, flywheel_fields},
	{"appendage", EL_APPENDAGE, appendage_fields},
};
enum { N_KINDS = sizeof element_kinds / sizeof element_kinds[0] };

static int find_kind(Resolver *r, const Block *b)
{
	const char *names[N_KINDS + 7] = {0};
	for (int i = 0; i < N_KINDS; i++) {
		names[i] = element_kinds[i].keyword;
		if (!strcmp(b->keyword, names[i]))
			return i;
	}
	static const char *const signal_kinds[7] = {"gain", "integrator", "pd", "ss", "tf", "rpe_filter", "sum"};
	memcpy(names + N_KINDS, signal_kinds, sizeof signal_kinds);
	const char *near = diag_nearest(b->keyword, names, N_KINDS + 7);
	if (near)
		diag_error(r->diag, &b->keyword_loc, "unknown element kind '%s' (did you mean '%s'?)", b->keyword, near);
	else
		diag_error(r->diag, &b->keyword_loc, "unknown element kind '%s' (known: body, spring, isolator, flywheel, appendage; signal blocks: gain, integrator, pd, ss, tf, rpe_filter, sum)",
		           b->keyword);
	return -1;
}

static int declare_kind(Resolver *r, Scope *s, const Block *b, int kind, BlockValues *bv, Element *e)
{
	const FieldSpec *specs = element_kinds[kind].fields;
	if (fields_read(r, s, b, specs, bv) | fields_check(r, &b->name_loc, specs, bv) | add_ports(r, bv, e))
		return -1;
	record_deps(r, bv, e);
	if (e->kind != EL_APPENDAGE && bv->n_blocks) {
		diag_error(r->diag, &bv->blocks[0]->block->keyword_loc, "%s: unexpected block '%s'", bv->what,
		           bv->blocks[0]->block->keyword);
		return -1;
	}
	switch (e->kind) {
	case EL_BODY:
		return declare_body(r, bv, e);
	case EL_SPRING:
		return declare_spring(r, bv, e, &b->name_loc);
	case EL_FLYWHEEL:
		return declare_flywheel(r, bv, e, &b->name_loc);
	case EL_APPENDAGE:
		return declare_appendage(r, s, bv, e, &b->name_loc);
	}
	return -1;
}

int declare_element(Resolver *r, Scope *s, const Stmt *st)
{
	const Block *b = st->block;
	int kind = find_kind(r, b);
	if (kind < 0) {
		Symbol *sym = scope_add(r, s, b->name, SYM_ELEMENT, &b->name_loc);
		if (sym)
			sym->index = -1;   /* known but unusable: no cascade of unknown names */
		return -1;
	}
	BlockValues *bv = arena_alloc(r->arena, sizeof *bv);
	bv->what = arena_printf(r->arena, "%s '%s%s'", b->keyword, s->prefix, b->name);
	Element e = {0};
	e.kind = element_kinds[kind].kind;
	e.kind_name = element_kinds[kind].keyword;
	e.path = arena_printf(r->arena, "%s%s", s->prefix, b->name);
	e.loc = b->name_loc;
	int status = declare_kind(r, s, b, kind, bv, &e);
	Symbol *sym = scope_add(r, s, b->name, SYM_ELEMENT, &b->name_loc);
	if (!sym)
		return -1;
	if (status) {   /* known but unusable: later references fail silently, without a cascade */
		sym->index = -1;
		return -1;
	}
	Netlist *net = r->net;
	Element *slot = scope_push(r, (void **)&net->elements, &net->n_elements, &r->cap_elements, sizeof *slot);
	*slot = e;
	sym->index = net->n_elements - 1;
	return 0;
}
