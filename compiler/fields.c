/* fields.c — the table-driven reader of every block: evaluates its fields and ports in order
 * (each may use the fields before it), checks every name against the block kind's FieldSpec
 * table, then presence, shapes, units and each field's own rule. Elements, frames, modes,
 * signal blocks and analysis blocks are all read through it. */
#include "fields.h"

#include <string.h>

/* ---- reading a block ----------------------------------------------------------------- */
/* The entry for a field (qualified 0) or for a qualifier (qualified 1). */
static const FieldSpec *find_spec(const FieldSpec *specs, const char *name, int qualified)
{
	for (; specs->name; specs++)
		if ((specs->form == FIELD_QUALIFIED) == qualified && !strcmp(specs->name, name))
			return specs;
	return NULL;
}

static void error_unknown_item(Resolver *r, const Item *it, const FieldSpec *specs, const BlockValues *bv)
{
	int qualified = it->kind == IT_QUALIFIED;
	const char *word = qualified ? it->qualifier : it->name;
	const char *names[32];
	int n = 0;
	for (const FieldSpec *s = specs; s->name && n < 31; s++)
		if ((s->form == FIELD_QUALIFIED) == qualified)
			names[n++] = s->name;
	if (!bv->analysis)
		names[n++] = "frame";
	const char *near = diag_nearest(word, names, n);
	const Loc *loc = qualified ? &it->qualifier_loc : &it->name_loc;
	const char *kind = qualified ? "qualified item" : "field";
	if (near)
		diag_error(r->diag, loc, "%s has no %s '%s' (did you mean '%s'?)", bv->what, kind, word, near);
	else
		diag_error(r->diag, loc, "%s has no %s '%s'", bv->what, kind, word);
}

/* `frame = F;` is read before the other fields: it sets the coordinates they are written in. */
static int read_frame_field(Resolver *r, Scope *s, const Block *b, BlockValues *bv)
{
	bv->frame = s->frame;
	for (int i = 0; i < b->n_items && !bv->analysis; i++) {
		const Item *it = b->items[i];
		if (it->kind != IT_FIELD || strcmp(it->name, "frame"))
			continue;
		const Expr *e = it->value;
		Symbol *f = e->kind == EX_NAME && e->path->n == 1 ? scope_find(s, e->path->names[0]) : NULL;
		if (f && f->poisoned)
			return -1;   /* the frame's own error says why */
		if (!f || f->kind != SYM_FRAME) {
			diag_error(r->diag, &e->loc, "%s: 'frame' must name a frame declared before", bv->what);
			return -1;
		}
		bv->frame = f->frame;
	}
	return 0;
}

static LocalField *find_field(const BlockValues *bv, const char *name)
{
	for (int i = 0; i < bv->n_fields; i++)
		if (!strcmp(bv->fields[i].name, name))
			return &bv->fields[i];
	for (int i = 0; i < bv->n_forms; i++)
		if (!strcmp(bv->forms[i].name, name))
			return &bv->forms[i];
	return NULL;
}

/* A qualified item: a port of an element, or (analysis blocks) one the table lists. Returns 1
 * when it is done with (kept unevaluated, or refused), 0 when it is a port to evaluate; sets
 * *status to -1 after an error. */
static int read_qualified(Resolver *r, const Item *it, const FieldSpec *specs, BlockValues *bv, int *status)
{
	if (bv->analysis) {
		if (!find_spec(specs, it->qualifier, 1)) {
			error_unknown_item(r, it, specs, bv);
			*status = -1;
			return 1;
		}
		bv->quals[bv->n_quals++] = (LocalField){it->name, {0}, it->name_loc, 0, it, NULL};
		return 1;
	}
	if (strcmp(it->qualifier, "port")) {
		diag_error(r->diag, &it->qualifier_loc, "%s: unexpected '%s %s' (only 'port NAME = point;' is qualified here)",
		           bv->what, it->qualifier, it->name);
		*status = -1;
		return 1;
	}
	for (int k = 0; k < bv->n_ports; k++)
		if (!strcmp(bv->ports[k]->name, it->name)) {
			diag_error(r->diag, &it->name_loc, "%s: port '%s' is declared twice", bv->what, it->name);
			*status = -1;
		}
	return 0;
}

static void *items_array(Resolver *r, size_t size, const Block *b)
{
	return arena_alloc(r->arena, size * ((size_t)b->n_items + 1));
}

int fields_read(Resolver *r, Scope *s, const Block *b, const FieldSpec *specs, BlockValues *bv)
{
	bv->fields = items_array(r, sizeof *bv->fields, b);
	bv->forms = items_array(r, sizeof *bv->forms, b);
	bv->quals = items_array(r, sizeof *bv->quals, b);
	bv->ports = items_array(r, sizeof *bv->ports, b);
	bv->port_values = items_array(r, sizeof *bv->port_values, b);
	bv->blocks = items_array(r, sizeof *bv->blocks, b);
	bv->scope = s;
	int status = read_frame_field(r, s, b, bv);
	for (int i = 0; i < b->n_items; i++) {
		const Item *it = b->items[i];
		if (it->kind == IT_BLOCK) {
			bv->blocks[bv->n_blocks++] = it;
			continue;
		}
		if (it->kind == IT_FIELD && !bv->analysis && !strcmp(it->name, "frame"))
			continue;
		const FieldSpec *spec = it->kind == IT_FIELD ? find_spec(specs, it->name, 0) : NULL;
		if (it->kind == IT_QUALIFIED) {
			if (read_qualified(r, it, specs, bv, &status))
				continue;
		} else if (!spec) {
			error_unknown_item(r, it, specs, bv);
			status = -1;
			continue;
		} else if (find_field(bv, it->name)) {
			diag_error(r->diag, &it->name_loc, "%s: field '%s' is given twice", bv->what, it->name);
			status = -1;
		}
		/* messages about an analysis setting point at its value, about an element's field at its name */
		const Loc *loc = bv->analysis ? &it->value->loc : &it->name_loc;
		if (spec && spec->form != FIELD_VALUE) {   /* kept as written, for its rule */
			bv->forms[bv->n_forms++] = (LocalField){it->name, {0}, *loc, 0, it, NULL};
			continue;
		}
		Value v;
		if (scope_eval(r, s, &bv->frame, bv->fields, bv->n_fields, it->value, &v)) {
			status = -1;
			continue;
		}
		if (it->kind == IT_FIELD)
			bv->fields[bv->n_fields++] = (LocalField){it->name, v, *loc, 0, it, NULL};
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
	return find_field(bv, name);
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

/* Shape and unit of an evaluated field. Returns 0 or -1. */
static int check_value(Resolver *r, const FieldSpec *s, const LocalField *f, const BlockValues *bv)
{
	if (s->rows && (f->value.rows != s->rows || f->value.cols != s->cols)) {
		diag_error(r->diag, &f->loc, "%s: '%s' must be %s, found a %dx%d value", bv->what, s->name,
		           s->rows == 1 && s->cols == 1 ? "a scalar" : s->cols == 1 ? (s->rows == 3 ? "a 3-vector" : "a 6-vector")
		           : s->rows == 3 ? "a 3x3 matrix (or diag(a, b, c))" : "a 6x6 matrix (or diag(...) of 6)",
		           f->value.rows, f->value.cols);
		return -1;
	}
	if (!s->unit) {
		if (!strcmp(s->name, "participation"))
			return check_participation(r, f, bv->what);
		return check_six_by_six(r, f, bv->what, !strcmp(s->name, "damping"));
	}
	if (!strcmp(s->unit, "*"))
		return 0;   /* signal-block coefficients: SI numbers of any dimension */
	char what[128];
	snprintf(what, sizeof what, "%s: %s", bv->what, s->name);
	return value_check_dim(r->diag, &f->loc, what, &f->value, strcmp(s->unit, "1") ? units_dim(s->unit) : dim_none, s->unit);
}

/* A name field (a plain name or a string) or a file field (a non-empty string, or a dotted name
 * such as fig14.csv): its text into f->text. Returns 0 or -1. */
static int check_text(Resolver *r, const FieldSpec *s, LocalField *f, const BlockValues *bv)
{
	const Expr *e = f->item->value;
	if (e->kind == EX_STRING && (s->form == FIELD_NAME || e->text[0])) {
		f->text = e->text;
		return 0;
	}
	if (e->kind == EX_NAME && (s->form == FIELD_FILE || e->path->n == 1)) {
		const char *text = "";
		for (int i = 0; i < e->path->n; i++)
			text = arena_printf(r->arena, "%s%s%s", text, i ? "." : "", e->path->names[i]);
		f->text = text;
		return 0;
	}
	if (s->form == FIELD_NAME)
		diag_error(r->diag, &e->loc, "%s: '%s' must be a name (%s)", bv->what, s->name, s->unit);
	else
		diag_error(r->diag, &e->loc, "%s: '%s' is a file name, written as a string: %s = \"%s\";", bv->what,
		           s->name, s->name, s->unit);
	return -1;
}

/* Every item of a qualifier the table lists, through its rule. */
static int check_qualified(Resolver *r, const Loc *loc, const FieldSpec *s, BlockValues *bv)
{
	int status = 0, n = 0;
	for (int i = 0; i < bv->n_quals; i++) {
		if (strcmp(bv->quals[i].item->qualifier, s->name))
			continue;
		n++;
		if (s->rule)
			status |= s->rule(r, bv, &bv->quals[i]);
	}
	if (!n && s->required && !bv->read_failed) {
		diag_error(r->diag, loc, "%s needs '%s'", bv->what, s->unit);
		status = -1;
	}
	return status;
}

int fields_check(Resolver *r, const Loc *loc, const FieldSpec *specs, BlockValues *bv)
{
	int status = 0;
	for (const FieldSpec *s = specs; s->name; s++) {
		if (s->form == FIELD_QUALIFIED) {
			status |= check_qualified(r, loc, s, bv);
			continue;
		}
		LocalField *f = find_field(bv, s->name);
		if (!f) {
			if (s->required && !bv->read_failed) {   /* a misspelt field is not also missing */
				diag_error(r->diag, loc, "%s needs a field '%s' (%s)", bv->what, s->name, s->unit ? s->unit : "see docs/LANGUAGE.md");
				status = -1;
			}
			continue;
		}
		int bad = s->form == FIELD_VALUE ? check_value(r, s, f, bv)
		        : s->form == FIELD_FORM ? 0 : check_text(r, s, f, bv);
		if (!bad && s->rule)
			bad = s->rule(r, bv, f);
		status |= bad;
	}
	return status;
}
