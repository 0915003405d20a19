/* finite.c — the compiler's exit check: no NaN or inf leaves it; see finite.h. */
#include "finite.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* One field of an element as the netlist holds it: its name as written, its numbers, and
 * where to point (a port's own location, else the element's name). */
typedef struct {
	char what[160];
	const double *v;
	int n;
	const Loc *loc;
} Field;

enum { FIELD_FIXED = 13 };   /* the fields before ports and modes, in field_at order */

static int field_count(const Element *e) { return FIELD_FIXED + e->n_ports + 3 * e->n_modes; }

/* Field k of element e (0 <= k < field_count(e)). Fields an element's kind does not use are
 * zero and never fail. */
static void field_at(const Element *e, int k, Field *f)
{
	static const char *const names[FIELD_FIXED] = {"mass", "com", "inertia", "axis", "axis", "axis",
	                                                "Jr", "Jz", "speed", "at", "axes", "stiffness",
	                                                "damping"};
	const double *fixed[FIELD_FIXED] = {&e->mass, e->com, e->inertia, e->axis, e->e1, e->e2, &e->Jr,
	                                    &e->Jz, &e->speed, e->at, e->R, e->stiffness, e->damping};
	static const int sizes[FIELD_FIXED] = {1, 3, 9, 3, 3, 3, 1, 1, 1, 3, 9, 36, 36};
	f->loc = &e->loc;
	if (k < FIELD_FIXED) {
		snprintf(f->what, sizeof f->what, "field '%s'", names[k]);
		f->v = fixed[k];
		f->n = sizes[k];
		return;
	}
	k -= FIELD_FIXED;
	if (k < e->n_ports) {
		snprintf(f->what, sizeof f->what, "the position of port '%s'", e->ports[k].name);
		f->v = e->ports[k].pos;
		f->n = 3;
		f->loc = &e->ports[k].loc;
		return;
	}
	k -= e->n_ports;
	const Mode *m = &e->modes[k / 3];
	static const char *const mode_fields[3] = {"freq", "damping", "participation"};
	snprintf(f->what, sizeof f->what, "field '%s' of mode %d", mode_fields[k % 3], k / 3 + 1);
	f->v = k % 3 == 0 ? &m->omega : k % 3 == 1 ? &m->zeta : m->participation;
	f->n = k % 3 == 2 ? 6 : 1;
	f->loc = &m->loc;
}

static int all_finite(const double *v, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(v[i]))
			return 0;
	return 1;
}

/* How far from 1 the field's most extreme non-zero entry is, in decades; -1 if all are zero. */
static double extremity(const Field *f, double *value)
{
	double worst = -1;
	for (int i = 0; i < f->n; i++) {
		double a = fabs(f->v[i]);
		if (a == 0 || (isfinite(a) && fabs(log10(a)) <= worst))
			continue;
		worst = isfinite(a) ? fabs(log10(a)) : HUGE_VAL;
		*value = f->v[i];
	}
	return worst;
}

/* The field of e farthest from 1 (index, or -1 when every field is zero), and its decades. */
static int most_extreme(const Element *e, double *decades, double *value)
{
	int best = -1;
	*decades = -1;
	for (int k = 0; k < field_count(e); k++) {
		Field f;
		double v = 0, d;
		field_at(e, k, &f);
		if ((d = extremity(&f, &v)) > *decades) {
			*decades = d;
			*value = v;
			best = k;
		}
	}
	return best;
}

static void report_extreme(Diag *diag, const Element *e, const char *head)
{
	double decades, value = 0;
	int k = most_extreme(e, &decades, &value);
	Field f = {"", NULL, 0, &e->loc};
	if (k >= 0)
		field_at(e, k, &f);
	if (k < 0)
		diag_error(diag, &e->loc, "%s %s '%s' is not finite", head, e->kind_name, e->path);
	else
		diag_error(diag, f.loc, "%s %s '%s' is not finite: a product of its numbers overflows; its most extreme is %s, %g in SI units",
		           head, e->kind_name, e->path, f.what, value);
}

int finite_netlist(Diag *diag, const Netlist *net)
{
	int status = 0;
	for (int i = 0; i < net->n_elements; i++) {
		const Element *e = &net->elements[i];
		for (int k = 0; k < field_count(e); k++) {
			Field f;
			field_at(e, k, &f);
			if (all_finite(f.v, (size_t)f.n))
				continue;
			diag_error(diag, f.loc, "%s '%s': %s is not finite once placed in the global frame (an offset or frame overflows)",
			           e->kind_name, e->path, f.what);
			status = -1;
			break;
		}
	}
	for (int b = 0; b < net->n_blocks; b++) {
		const SignalBlock *s = &net->blocks[b];
		size_t nx = (size_t)s->nx, nu = (size_t)s->nu, ny = (size_t)s->ny;
		if (all_finite(s->A, nx * nx) && all_finite(s->B, nx * nu) && all_finite(s->C, ny * nx) && all_finite(s->D, ny * nu))
			continue;
		diag_error(diag, &s->loc, "%s '%s': its state-space realisation is not finite (its coefficients overflow)",
		           s->kind_name, s->path);
		status = -1;
	}
	return status;
}

static int ss_finite(const pn_ss *s)
{
	size_t nx = (size_t)s->nx, nu = (size_t)s->nu, ny = (size_t)s->ny;
	return all_finite(s->A, nx * nx) && all_finite(s->B, nx * nu) && all_finite(s->C, ny * nx) && all_finite(s->D, ny * nu);
}

int finite_element_model(Diag *diag, const Element *e, const pn_ss *sys)
{
	if (ss_finite(sys))
		return 0;
	report_extreme(diag, e, "the model of");
	return -1;
}

/* The first non-finite entry of the rows x cols column-major x, or -1. */
static long first_bad(const double *x, int rows, int cols)
{
	for (size_t i = 0; i < (size_t)rows * (size_t)cols; i++)
		if (!isfinite(x[i]))
			return (long)i;
	return -1;
}

int finite_model(Diag *diag, const Netlist *net, const Model *m)
{
	const pn_ss *s = &m->sys;
	if (ss_finite(s))
		return 0;
	const double *mats[4] = {s->A, s->B, s->C, s->D};
	const int rows[4] = {s->nx, s->nx, s->ny, s->ny}, cols[4] = {s->nx, s->nu, s->nx, s->nu};
	const char *const *row_names[4] = {m->state_names, m->state_names, m->output_names, m->output_names};
	const char *const *col_names[4] = {m->state_names, m->input_names, m->state_names, m->input_names};
	int k = 0;
	long at = -1;
	while (k < 4 && (at = first_bad(mats[k], rows[k], cols[k])) < 0)
		k++;
	int r = (int)(at % rows[k]), c = (int)(at / rows[k]);
	char entry[512];
	double x = mats[k][at];
	snprintf(entry, sizeof entry, "%c(%s, %s) is %s", "ABCD"[k], row_names[k] ? row_names[k][r] : "?",
	         col_names[k] ? col_names[k][c] : "?", isnan(x) ? "NaN" : x > 0 ? "inf" : "-inf");
	/* every element's own model was finite (finite_element_model): closing the loops between
	 * them overflowed; the most extreme field of the netlist is the likely cause */
	int worst = -1, k_worst = -1;
	double worst_decades = -1, value = 0;
	for (int i = 0; i < net->n_elements; i++) {
		double d, v;
		int f = most_extreme(&net->elements[i], &d, &v);
		if (f >= 0 && d > worst_decades) {
			worst_decades = d;
			value = v;
			worst = i;
			k_worst = f;
		}
	}
	if (worst < 0) {
		diag_error(diag, NULL, "the assembled model is not finite: %s", entry);
		return -1;
	}
	const Element *e = &net->elements[worst];
	Field f;
	field_at(e, k_worst, &f);
	diag_error(diag, f.loc, "the assembled model is not finite (%s): closing the loops between the elements overflows; the netlist's most extreme number is %s of %s '%s', %g in SI units",
	           entry, f.what, e->kind_name, e->path, value);
	return -1;
}
