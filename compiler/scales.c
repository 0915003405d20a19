/* scales.c — see scales.h. */
#include "scales.h"

#include <float.h>
#include <math.h>

typedef struct {
	int element, dof;      /* -1: none seen */
	double value;
} Extreme;

static const char *const dof_names[6] = {"x", "y", "z", "rx", "ry", "rz"};

/* One family: the translational (first = 0) or rotational (first = 3) diagonal of K or C. */
static int check_family(Diag *diag, const Netlist *net, int damping, int first)
{
	Extreme lo = {-1, 0, 0}, hi = {-1, 0, 0};
	for (int e = 0; e < net->n_elements; e++) {
		const Element *el = &net->elements[e];
		if (el->kind != EL_SPRING)
			continue;
		const double *m = damping ? el->damping : el->stiffness;
		for (int d = first; d < first + 3; d++) {
			double v = fabs(m[d * 7]);
			if (!(v > 0))
				continue;
			if (hi.element < 0 || v > hi.value)
				hi = (Extreme){e, d, v};
			if (lo.element < 0 || v < lo.value)
				lo = (Extreme){e, d, v};
		}
	}
	if (hi.element < 0 || !(hi.value > lo.value / DBL_EPSILON))
		return 0;
	static const char *const units[2][2] = {{"N/m", "N*m/rad"}, {"N*s/m", "N*m*s/rad"}};
	const char *field = damping ? "damping" : "stiffness", *unit = units[damping][first / 3];
	const Element *a = &net->elements[hi.element], *b = &net->elements[lo.element];
	diag_error(diag, &a->loc,
	           "%s '%s': %s %s of %g %s is %.3g times the %s %s of %s '%s' (%g %s), more than double precision holds in one model (%.3g): "
	           "the softer is lost in the rounding of the stiffer (for a rigid joint, connect the ports directly)",
	           a->kind_name, a->path, field, dof_names[hi.dof], hi.value, unit, hi.value / lo.value, field,
	           dof_names[lo.dof], b->kind_name, b->path, lo.value, unit, 1 / DBL_EPSILON);
	return -1;
}

int scales_check(Diag *diag, const Netlist *net)
{
	int status = 0;
	for (int damping = 0; damping < 2; damping++)
		for (int first = 0; first < 6; first += 3)
			status |= check_family(diag, net, damping, first);
	return status;
}
