/* fields.c — the table-driven reader of a declaration block: evaluates its fields and ports in
 * order (each may use the fields before it), checks every name against the block kind's
 * FieldSpec table, then presence, shapes and units. Elements, frames, modes and signal blocks
 * are all read through it. */
#include "fields.h"

#include <string.h>

/* ---- reading a block ----------------------------------------------------------------- */
static const FieldSpec *find_spec(const FieldSpec *specs, const char *name)
{
	for (; specs->name; specs++)
		if (!strcmp(specs->name, name))
			return specs;
	return NULL;
}

static void error_unknown_field(Resolver *r, const Item *it, const FieldSpec *specs, const char *what)
{
	const char *names[16];
	int n = 0;
	for (const FieldSpec *s = specs; s->name && n < 15; s++)
		names[n++] = s->name;
	names[n++] = "frame";
	const char *near = diag_nearest(it->name, names, n);
	if (near)
		diag_error(r->diag, &it->name_loc, "%s has no field '%s' (did you mean '%s'?)", what, it->name, near);
	else
		diag_error(r->diag, &it->name_loc, "%s has no field '%s'", what, it->name);
}

/* `frame = F;` is read before the other fields: it sets the coordinates they are written in. */
static int read_frame_field(Resolver *r, Scope *s, const Block *b, BlockValues *bv)
{
	bv->frame = s->frame;
	for (int i = 0; i < b->n_items; i++) {
		const Item *it = b->items[i];
		if (it->kind != IT_FIELD || strcmp(it->name, "frame"))
			continue;
		const Expr *e = it->value;
		Symbol *f = e->kind == EX_NAME && e->path->n == 1 ? scope_find(s, e->path->names[0]) : NULL;
		if (!f || f->kind != SYM_FRAME) {
			diag_error(r->diag, &e->loc, "%s: 'frame' must name a frame declared before", bv->what);
			return -1;
		}
		bv->frame = f->frame;
	}
	return 0;
}

int fields_read(Resolver *r, Scope *s, const Block *b, const FieldSpec *specs, BlockValues *bv)
{
	size_t n = (size_t)b->n_items + 1;
	bv->fields = arena_alloc(r->arena, sizeof *bv->fields * n);
	bv->ports = arena_alloc(r->arena, sizeof *bv->ports * n);
	bv->port_values = arena_alloc(r->arena, sizeof *bv->port_values * n);
	bv->blocks = arena_alloc(r->arena, sizeof *bv->blocks * n);
	int status = read_frame_field(r, s, b, bv);
	for (int i = 0; i < b->n_items; i++) {
		const Item *it = b->items[i];
		if (it->kind == IT_BLOCK) {
			bv->blocks[bv->n_blocks++] = it;
			continue;
		}
		if (it->kind == IT_FIELD && !strcmp(it->name, "frame"))
			continue;
		if (it->kind == IT_QUALIFIED && strcmp(it->qualifier, "port")) {
			diag_error(r->diag, &it->qualifier_loc, "%s: unexpected '%s %s' (only 'port NAME = point;' is qualified here)",
			           bv->what, it->qualifier, it->name);
			status = -1;
			continue;
		}
		if (it->kind == IT_FIELD && !find_spec(specs, it->name)) {
			error_unknown_field(r, it, specs, bv->what);
			status = -1;
			continue;
		}
		for (int k = 0; k < bv->n_fields && it->kind == IT_FIELD; k++)
			if (!strcmp(bv->fields[k].name, it->name)) {
				diag_error(r->diag, &it->name_loc, "%s: field '%s' is given twice", bv->what, it->name);
				status = -1;
			}
		for (int k = 0; k < bv->n_ports && it->kind == IT_QUALIFIED; k++)
			if (!strcmp(bv->ports[k]->name, it->name)) {
				diag_error(r->diag, &it->name_loc, "%s: port '%s' is declared twice", bv->what, it->name);
				status = -1;
			}
		Value v;
		if (scope_eval(r, s, &bv->frame, bv->fields, bv->n_fields, it->value, &v)) {
			status = -1;
			continue;
		}
		if (it->kind == IT_FIELD)
			bv->fields[bv->n_fields++] = (LocalField){it->name, v, it->name_loc, 0};
		else {
			bv->ports[bv->n_ports] = it;
			bv->port_values[bv->n_ports++] = v;
		}
	}
	bv->read_failed = status != 0;
	return status;
}

const LocalField *fields_get(const BlockValues *bv, const char *name)
{
	for (int i = 0; i < bv->n_fields; i++)
		if (!strcmp(bv->fields[i].name, name))
			return &bv->fields[i];
	return NULL;
}

/* Expected dimension of entry (row, col) of a 6x6 stiffness (or, with per_second, damping):
 * rows are forces then torques, columns displacements then rotations. */
static Dim six_by_six_dim(int row, int col, int per_second)
{
	Dim d = {{(signed char)(row < 3 ? 2 : 4), 2, (signed char)(per_second ? -2 : -4), 0}};
	d.half[DIM_M] = (signed char)(d.half[DIM_M] - (col < 3 ? 2 : 0));
	d.half[DIM_RAD] = (signed char)(col < 3 ? 0 : -2);
	return d;
}

static int check_six_by_six(Resolver *r, const LocalField *f, const char *what, int per_second)
{
	for (int i = 0; i < 36; i++) {
		int row = i / 6, col = i % 6;
		Dim want = six_by_six_dim(row, col, per_second);
		if (f->value.v[i] == 0.0 || dim_equal(f->value.dim[i], want))
			continue;
		static const char *const stiff[4] = {"N/m", "N/rad", "N", "N*m/rad"};
		static const char *const damp[4] = {"N*s/m", "N*s/rad", "N*s", "N*m*s/rad"};
		int k = (row < 3 ? 0 : 2) + (col < 3 ? 0 : 1);
		char found[64];
		diag_error(r->diag, &f->loc, "%s: %s entry (%d, %d) expected %s, found %s", what, f->name,
		           row + 1, col + 1, per_second ? damp[k] : stiff[k],
		           dim_is_none(f->value.dim[i]) ? "a bare number" : dim_format(f->value.dim[i], found, sizeof found));
		return -1;
	}
	return 0;
}

/* Participation factors: sqrt(kg) for translations, sqrt(kg)*m for rotations; bare numbers
 * are read as SI (the only documented place where a bare number means SI units). */
static int check_participation(Resolver *r, const LocalField *f, const char *what)
{
	for (int i = 0; i < 6; i++) {
		Dim want = {{(signed char)(i < 3 ? 0 : 2), 1, 0, 0}};
		Dim d = f->value.dim[i];
		if (f->value.v[i] == 0.0 || dim_is_none(d) || dim_equal(d, want))
			continue;
		char found[64];
		diag_error(r->diag, &f->loc, "%s: participation entry %d expected %s, found %s", what, i + 1,
		           i < 3 ? "kg^(1/2)" : "kg^(1/2)*m", dim_format(d, found, sizeof found));
		return -1;
	}
	return 0;
}

int fields_check(Resolver *r, const Loc *loc, const FieldSpec *specs, const BlockValues *bv)
{
	int status = 0;
	for (const FieldSpec *s = specs; s->name; s++) {
		const LocalField *f = fields_get(bv, s->name);
		if (!f) {
			if (s->required && !bv->read_failed) {   /* a misspelt field is not also missing */
				diag_error(r->diag, loc, "%s needs a field '%s' (%s)", bv->what, s->name, s->unit ? s->unit : "see docs/LANGUAGE.md");
				status = -1;
			}
			continue;
		}
		if (s->rows && (f->value.rows != s->rows || f->value.cols != s->cols)) {
			diag_error(r->diag, &f->loc, "%s: '%s' must be %s, found a %dx%d value", bv->what, s->name,
			           s->rows == 1 && s->cols == 1 ? "a scalar" : s->cols == 1 ? (s->rows == 3 ? "a 3-vector" : "a 6-vector")
			           : s->rows == 3 ? "a 3x3 matrix (or diag(a, b, c))" : "a 6x6 matrix (or diag(...) of 6)",
			           f->value.rows, f->value.cols);
			status = -1;
			continue;
		}
		if (!s->unit) {
			if (!strcmp(s->name, "participation"))
				status |= check_participation(r, f, bv->what);
			else
				status |= check_six_by_six(r, f, bv->what, !strcmp(s->name, "damping"));
			continue;
		}
		if (!strcmp(s->unit, "*"))
			continue;   /* signal-block coefficients: SI numbers of any dimension */
		char what[128];
		snprintf(what, sizeof what, "%s: %s", bv->what, s->name);
		status |= value_check_dim(r->diag, &f->loc, what, &f->value, strcmp(s->unit, "1") ? units_dim(s->unit) : dim_none, s->unit);
	}
	return status;
}
