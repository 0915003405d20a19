/* units.c — unit names, their SI scale and dimension; see units.h. */
#include "units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"

const Dim dim_none = {{0, 0, 0, 0}};

typedef struct {
	const char *name;
	double scale;
	signed char m, kg, s, rad;   /* whole exponents */
} UnitDef;

/* One table: the lexer's unit list (grammar/lexer.l) must name the same units. */
static const UnitDef unit_table[] = {
	{"m", 1, 1, 0, 0, 0},        {"mm", 1e-3, 1, 0, 0, 0},   {"cm", 1e-2, 1, 0, 0, 0},
	{"km", 1e3, 1, 0, 0, 0},     {"um", 1e-6, 1, 0, 0, 0},
	{"kg", 1, 0, 1, 0, 0},       {"g", 1e-3, 0, 1, 0, 0},
	{"s", 1, 0, 0, 1, 0},        {"ms", 1e-3, 0, 0, 1, 0},   {"us", 1e-6, 0, 0, 1, 0},
	{"min", 60, 0, 0, 1, 0},     {"h", 3600, 0, 0, 1, 0},
	{"N", 1, 1, 1, -2, 0},       {"mN", 1e-3, 1, 1, -2, 0},
	{"rad", 1, 0, 0, 0, 1},      {"mrad", 1e-3, 0, 0, 0, 1}, {"urad", 1e-6, 0, 0, 0, 1},
	{"deg", PN_PI / 180, 0, 0, 0, 1},
	/* a cycle is 2 pi rad: frequencies are held as angular rates */
	{"Hz", 2 * PN_PI, 0, 0, -1, 1}, {"kHz", 2e3 * PN_PI, 0, 0, -1, 1},
	{"rpm", 2 * PN_PI / 60, 0, 0, -1, 1},
};

int dim_equal(Dim a, Dim b) { return memcmp(a.half, b.half, sizeof a.half) == 0; }
int dim_is_none(Dim a) { return dim_equal(a, dim_none); }

/* a + sign * b exponent by exponent, refused if any leaves the range. */
static int combine(Dim a, Dim b, int sign, Dim *out)
{
	Dim r;
	for (int i = 0; i < DIM_N; i++) {
		int h = a.half[i] + sign * b.half[i];
		if (h > DIM_MAX_HALF || h < -DIM_MAX_HALF)
			return 0;
		r.half[i] = (signed char)h;
	}
	*out = r;
	return 1;
}

int dim_mul(Dim a, Dim b, Dim *out) { return combine(a, b, 1, out); }
int dim_div(Dim a, Dim b, Dim *out) { return combine(a, b, -1, out); }

int dim_pow(Dim a, int num, int den, Dim *out)
{
	Dim r;
	for (int i = 0; i < DIM_N; i++) {
		long h = (long)a.half[i] * num;
		if (h % den != 0 || labs(h / den) > DIM_MAX_HALF)
			return 0;
		r.half[i] = (signed char)(h / den);
	}
	*out = r;
	return 1;
}

const char *dim_format(Dim a, char *buf, int size)
{
	static const char *const base[DIM_N] = {"kg", "m", "s", "rad"};
	static const int order[DIM_N] = {DIM_KG, DIM_M, DIM_S, DIM_RAD};
	int len = 0;
	buf[0] = '\0';
	for (int k = 0; k < DIM_N; k++) {
		int h = a.half[order[k]];
		if (h == 0)
			continue;
		const char *sep = len ? "*" : "";
		if (h == 2)
			len += snprintf(buf + len, (size_t)(size - len), "%s%s", sep, base[k]);
		else if (h % 2 == 0)
			len += snprintf(buf + len, (size_t)(size - len), "%s%s^%d", sep, base[k], h / 2);
		else
			len += snprintf(buf + len, (size_t)(size - len), "%s%s^(%d/2)", sep, base[k], h);
		if (len >= size)
			break;
	}
	if (!len)
		snprintf(buf, (size_t)size, "1");
	return buf;
}

static const UnitDef *find_unit(const char *name, size_t len)
{
	for (size_t i = 0; i < sizeof unit_table / sizeof unit_table[0]; i++)
		if (strlen(unit_table[i].name) == len && !strncmp(unit_table[i].name, name, len))
			return &unit_table[i];
	return NULL;
}

/* One atom "name" or "name^k" starting at *p; advances *p. */
static int parse_atom(const char **p, double *scale, Dim *dim, char *bad, int bad_size)
{
	const char *start = *p;
	while (**p && **p != '*' && **p != '/' && **p != '^')
		(*p)++;
	const UnitDef *u = find_unit(start, (size_t)(*p - start));
	if (!u) {
		snprintf(bad, (size_t)bad_size, "%.*s", (int)(*p - start), start);
		return -1;
	}
	long power = 1;
	if (**p == '^') {
		char *end;
		power = strtol(*p + 1, &end, 10);
		if (end == *p + 1 || labs(power) > 20) {
			snprintf(bad, (size_t)bad_size, "%.*s", (int)(end - start), start);
			return end == *p + 1 ? -1 : -2;
		}
		*p = end;
	}
	*scale = pow(u->scale, (double)power);
	Dim d = {{(signed char)(2 * u->m * power), (signed char)(2 * u->kg * power),
	          (signed char)(2 * u->s * power), (signed char)(2 * u->rad * power)}};
	*dim = d;
	return 0;
}

int units_parse(const char *text, double *scale, Dim *dim, char *bad, int bad_size)
{
	const char *p = text;
	*scale = 1;
	*dim = dim_none;
	char op = '*';
	for (;;) {
		double s;
		Dim d;
		int status = parse_atom(&p, &s, &d, bad, bad_size);
		if (status)
			return status;
		if (!(op == '*' ? dim_mul(*dim, d, dim) : dim_div(*dim, d, dim))) {
			snprintf(bad, (size_t)bad_size, "%s", text);
			return -3;
		}
		*scale = op == '*' ? *scale * s : *scale / s;
		if (!*p)
			return 0;
		op = *p++;
	}
}

Dim units_dim(const char *text)
{
	double scale;
	Dim dim;
	char bad[32];
	if (units_parse(text, &scale, &dim, bad, sizeof bad))
		die("bad unit '%s' in a field table", text);
	return dim;
}

/* "rad/s", "kg*m^2", "kg/s^2/rad": base units, those with positive exponents first, each
 * negative one after a '/' (units_parse reads '/' left to right, so a/b/c is a*b^-1*c^-1). */
const char *units_si_text(Dim a, char *buf, int size)
{
	static const char *const base[DIM_N] = {"kg", "m", "s", "rad"};
	static const int order[DIM_N] = {DIM_KG, DIM_M, DIM_S, DIM_RAD};
	int len = 0, any_positive = 0;
	buf[0] = '\0';
	for (int k = 0; k < DIM_N; k++) {
		if (a.half[order[k]] % 2 || abs(a.half[order[k]]) > 40)   /* a half, or past units_parse's ^20 */
			return NULL;
		any_positive |= a.half[order[k]] > 0;
	}
	for (int sign = 1; sign >= -1; sign -= 2)
		for (int k = 0; k < DIM_N && len < size; k++) {
			int e = a.half[order[k]] / 2 * sign;
			if (e <= 0)
				continue;
			const char *sep = sign < 0 && any_positive ? "/" : len ? "*" : "";
			int shown = sign < 0 && !any_positive ? -e : e;
			len += snprintf(buf + len, (size_t)(size - len), shown == 1 ? "%s%s" : "%s%s^%d", sep, base[k], shown);
		}
	return len < size ? buf : NULL;
}
