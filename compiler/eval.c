/* eval.c — expression evaluation with dimensions; see eval.h. */
#include "eval.h"

#include <math.h>
#include <string.h>

Value value_matrix(Arena *arena, int rows, int cols)
{
	Value v = {rows, cols, arena_alloc(arena, sizeof(double) * (size_t)(rows * cols)),
	           arena_alloc(arena, sizeof(Dim) * (size_t)(rows * cols)), 0, 0};
	return v;
}

Value value_scalar(Arena *arena, double x, Dim dim)
{
	Value v = value_matrix(arena, 1, 1);
	v.v[0] = x;
	v.dim[0] = dim;
	return v;
}

int value_is_scalar(const Value *v) { return v->rows == 1 && v->cols == 1; }

static int count(const Value *v) { return v->rows * v->cols; }

int value_check_dim(Diag *diag, const Loc *loc, const char *what, const Value *v, Dim want,
                    const char *want_text)
{
	for (int i = 0; i < count(v); i++) {
		if (v->v[i] == 0.0 || dim_equal(v->dim[i], want))
			continue;
		char found[64];
		dim_format(v->dim[i], found, sizeof found);
		if (count(v) > 1)
			diag_error(diag, loc, "%s: entry %d has the wrong dimension: expected %s, found %s",
			           what, i + 1, want_text, dim_is_none(v->dim[i]) ? "a bare number" : found);
		else
			diag_error(diag, loc, "%s: expected %s, found %s", what, want_text,
			           dim_is_none(v->dim[i]) ? "a bare number" : found);
		return -1;
	}
	return 0;
}

static int fail(EvalEnv *env, const Loc *loc, const char *msg, const char *arg)
{
	diag_error(env->diag, loc, msg, arg);
	return -1;
}

static int finite_or_fail(EvalEnv *env, const Expr *e, const Value *v)
{
	for (int i = 0; i < count(v); i++)
		if (!isfinite(v->v[i]))
			return fail(env, &e->loc, "%s is not a finite number (overflow or a domain error)",
			            "this expression");
	return 0;
}

/* ---- names and builtins ---------------------------------------------------------- */
static int eval_name(EvalEnv *env, const Expr *e, Value *out)
{
	int found = env->lookup ? env->lookup(env->ctx, e->path, out) : 0;
	if (found)
		return found < 0 ? -1 : 0;
	const char *name = e->path->names[0];
	if (e->path->n == 1 && !strcmp(name, "pi")) {
		*out = value_scalar(env->arena, PN_PI, dim_none);
		return 0;
	}
	if (e->path->n == 1 && name[1] == '\0' && name[0] >= 'x' && name[0] <= 'z') {
		*out = value_matrix(env->arena, 3, 1);
		out->v[name[0] - 'x'] = 1;
		return 0;
	}
	char full[256];
	int len = 0;
	for (int i = 0; i < e->path->n && len < (int)sizeof full - 1; i++)
		len += snprintf(full + len, sizeof full - (size_t)len, "%s%s", i ? "." : "",
		                e->path->names[i]);
	const char *near = env->nearest ? env->nearest(env->ctx, full) : NULL;
	if (near) {
		diag_error(env->diag, &e->loc, "unknown name '%s' (did you mean '%s'?)", full, near);
		return -1;
	}
	return fail(env, &e->loc, "unknown name '%s'", full);
}

static int eval_unit(EvalEnv *env, const Expr *e, Value *out)
{
	double scale;
	Dim dim;
	char bad[32];
	int status = units_parse(e->text, &scale, &dim, bad, sizeof bad);
	if (status == -2)
		return fail(env, &e->loc, "unit exponent out of range in '%s' (limit 20)", bad);
	if (status == -3) {
		diag_error(env->diag, &e->loc, "a dimension exponent of this unit would exceed %d",
		           DIM_MAX_EXPONENT);
		return -1;
	}
	if (status)
		return fail(env, &e->loc, "unknown unit '%s'", bad);
	*out = value_scalar(env->arena, scale, dim);
	return 0;
}

/* ---- arithmetic ------------------------------------------------------------------- */
static int same_shape(const Value *a, const Value *b) { return a->rows == b->rows && a->cols == b->cols; }

static int add_sub(EvalEnv *env, const Expr *e, const Value *a, const Value *b, Value *out)
{
	if (!same_shape(a, b))
		return fail(env, &e->loc, "'%s' needs operands of the same shape", e->op == '+' ? "+" : "-");
	*out = value_matrix(env->arena, a->rows, a->cols);
	for (int i = 0; i < count(a); i++) {
		int a_zero = a->v[i] == 0.0, b_zero = b->v[i] == 0.0;
		if (!a_zero && !b_zero && !dim_equal(a->dim[i], b->dim[i])) {
			char da[64], db[64];
			diag_error(env->diag, &e->loc, "cannot %s %s and %s", e->op == '+' ? "add" : "subtract",
			           dim_format(a->dim[i], da, sizeof da), dim_format(b->dim[i], db, sizeof db));
			return -1;
		}
		out->v[i] = e->op == '+' ? a->v[i] + b->v[i] : a->v[i] - b->v[i];
		out->dim[i] = a_zero ? b->dim[i] : a->dim[i];
	}
	return 0;
}

/* The diagnostic for a product whose dimension would leave the exponent range. */
static int exponent_range(EvalEnv *env, const Loc *loc, const char *op)
{
	diag_error(env->diag, loc, "'%s': a dimension exponent of the result would exceed %d",
	           op, DIM_MAX_EXPONENT);
	return -1;
}

static int scale_by(EvalEnv *env, const Loc *loc, const char *op, const Value *s, const Value *m,
                    int divide, Value *out)
{
	for (int i = 0; i < count(m); i++) {
		out->v[i] = divide ? m->v[i] / s->v[0] : m->v[i] * s->v[0];
		if (!(divide ? dim_div(m->dim[i], s->dim[0], &out->dim[i])
		             : dim_mul(m->dim[i], s->dim[0], &out->dim[i])))
			return exponent_range(env, loc, op);
	}
	return 0;
}

/* Matrix product; each term of an entry must agree in dimension. */
static int mat_mul(EvalEnv *env, const Expr *e, const Value *a, const Value *b, Value *out)
{
	if (a->cols != b->rows)
		return fail(env, &e->loc, "%s: inner dimensions of the product do not agree", "'*'");
	if ((double)a->rows * b->cols > EVAL_MAX_ENTRIES)
		return fail(env, &e->loc, "%s: the product would have more than 2^20 entries", "'*'");
	*out = value_matrix(env->arena, a->rows, b->cols);
	for (int r = 0; r < a->rows; r++)
		for (int c = 0; c < b->cols; c++) {
			double sum = 0;
			int have = 0;
			Dim d = dim_none;
			for (int k = 0; k < a->cols; k++) {
				double x = a->v[r * a->cols + k], y = b->v[k * b->cols + c];
				if (x == 0.0 || y == 0.0)
					continue;
				Dim dk;
				if (!dim_mul(a->dim[r * a->cols + k], b->dim[k * b->cols + c], &dk))
					return exponent_range(env, &e->loc, "*");
				if (have && !dim_equal(d, dk))
					return fail(env, &e->loc, "%s: the terms of a matrix product mix dimensions", "'*'");
				d = dk;
				have = 1;
				sum += x * y;
			}
			out->v[r * out->cols + c] = sum;
			out->dim[r * out->cols + c] = d;
		}
	return 0;
}

static int power(EvalEnv *env, const Expr *e, const Value *a, const Value *b, Value *out)
{
	if (!value_is_scalar(a) || !value_is_scalar(b))
		return fail(env, &e->loc, "%s needs scalar operands", "'^'");
	if (!dim_is_none(b->dim[0]))
		return fail(env, &e->loc, "%s: the exponent must be a bare number", "'^'");
	double p = b->v[0];
	Dim d = dim_none;
	if (!dim_is_none(a->dim[0])) {
		double twice = 2 * p;
		if (twice != floor(twice))
			return fail(env, &e->loc, "%s: a dimensioned value can only be raised to a multiple of 1/2", "'^'");
		if (fabs(twice) > DIM_MAX_HALF || !dim_pow(a->dim[0], (int)twice, 2, &d))
			return exponent_range(env, &e->loc, "^");
	}
	*out = value_scalar(env->arena, pow(a->v[0], p), d);
	return 0;
}

static int binop(EvalEnv *env, const Expr *e, Value *out)
{
	Value a, b;
	if (eval_expr(env, e->a[0], &a) || eval_expr(env, e->a[1], &b))
		return -1;
	switch (e->op) {
	case '+':
	case '-':
		return add_sub(env, e, &a, &b, out);
	case '^':
		return power(env, e, &a, &b, out);
	case '*':
		if (value_is_scalar(&a) || value_is_scalar(&b)) {
			const Value *s = value_is_scalar(&a) ? &a : &b, *m = value_is_scalar(&a) ? &b : &a;
			*out = value_matrix(env->arena, m->rows, m->cols);
			return scale_by(env, &e->loc, "*", s, m, 0, out);
		}
		return mat_mul(env, e, &a, &b, out);
	case '/':
		if (!value_is_scalar(&b))
			return fail(env, &e->loc, "%s: can only divide by a scalar", "'/'");
		if (b.v[0] == 0.0)
			return fail(env, &e->loc, "%s", "division by zero");
		*out = value_matrix(env->arena, a.rows, a.cols);
		return scale_by(env, &e->loc, "/", &b, &a, 1, out);
	}
	die("unknown operator '%c'", e->op);
}

/* ---- constructors and functions ---------------------------------------------------- */
static int eval_tuple(EvalEnv *env, const Expr *e, Value *out)
{
	*out = value_matrix(env->arena, e->n, 1);
	for (int i = 0; i < e->n; i++) {
		Value x;
		if (eval_expr(env, e->a[i], &x))
			return -1;
		if (!value_is_scalar(&x))
			return fail(env, &e->a[i]->loc, "%s", "a vector entry must be a scalar");
		out->v[i] = x.v[0];
		out->dim[i] = x.dim[0];
	}
	return 0;
}

static int eval_matrix(EvalEnv *env, const Expr *e, Value *out)
{
	*out = value_matrix(env->arena, e->rows, e->cols);
	for (int i = 0; i < e->rows * e->cols; i++) {
		Value x;
		if (eval_expr(env, e->a[i], &x))
			return -1;
		if (!value_is_scalar(&x))
			return fail(env, &e->a[i]->loc, "%s", "a matrix entry must be a scalar");
		out->v[i] = x.v[0];
		out->dim[i] = x.dim[0];
	}
	return 0;
}

static int eval_with_unit(EvalEnv *env, const Expr *e, Value *out)
{
	Value x, u;
	if (eval_expr(env, e->a[0], &x) || eval_unit(env, e->a[1], &u))
		return -1;
	*out = value_matrix(env->arena, x.rows, x.cols);
	return scale_by(env, &e->a[1]->loc, "*", &u, &x, 0, out);
}

static int args_scalar(EvalEnv *env, const Expr *e, int n, Value *args)
{
	if (e->n != n) {
		diag_error(env->diag, &e->loc, "%s() takes %d argument%s, %d given", e->text, n,
		           n == 1 ? "" : "s", e->n);
		return -1;
	}
	for (int i = 0; i < n; i++) {
		if (eval_expr(env, e->a[i], &args[i]))
			return -1;
		if (!value_is_scalar(&args[i]))
			return fail(env, &e->a[i]->loc, "%s() takes scalar arguments", e->text);
	}
	return 0;
}

static int is_angle_or_none(Dim d)
{
	Dim rad = {{0, 0, 0, 2}};
	return dim_is_none(d) || dim_equal(d, rad);
}

static int call_math(EvalEnv *env, const Expr *e, Value *out)
{
	Value a[2];
	const char *f = e->text;
	if (!strcmp(f, "atan2")) {
		if (args_scalar(env, e, 2, a))
			return -1;
		if (!dim_equal(a[0].dim[0], a[1].dim[0]) && a[0].v[0] != 0 && a[1].v[0] != 0)
			return fail(env, &e->loc, "%s() needs arguments of the same dimension", f);
		*out = value_scalar(env->arena, atan2(a[0].v[0], a[1].v[0]), (Dim){{0, 0, 0, 2}});
		return 0;
	}
	if (args_scalar(env, e, 1, a))
		return -1;
	if (!strcmp(f, "sqrt")) {
		if (a[0].v[0] < 0)
			return fail(env, &e->loc, "%s() of a negative number", f);
		Dim d;
		if (!dim_pow(a[0].dim[0], 1, 2, &d))
			return fail(env, &e->loc, "%s() of this dimension is not a multiple of 1/2", f);
		*out = value_scalar(env->arena, sqrt(a[0].v[0]), d);
		return 0;
	}
	if (!is_angle_or_none(a[0].dim[0]))
		return fail(env, &e->loc, "%s() needs an angle (rad, deg) or a bare number", f);
	double x = a[0].v[0];
	double r = !strcmp(f, "sin") ? sin(x) : !strcmp(f, "cos") ? cos(x) : tan(x);
	*out = value_scalar(env->arena, r, dim_none);
	return 0;
}

/* diag(a, b, ...) or diag(vector): a square matrix with that diagonal. */
static int call_diag(EvalEnv *env, const Expr *e, Value *out)
{
	Value entries;
	if (e->n == 1) {
		if (eval_expr(env, e->a[0], &entries))
			return -1;
		if (entries.cols != 1)
			return fail(env, &e->loc, "%s() takes a vector or a list of scalars", "diag");
	} else {
		Expr t = *e;
		t.kind = EX_TUPLE;
		if (e->n == 0 || eval_tuple(env, &t, &entries))
			return e->n == 0 ? fail(env, &e->loc, "%s() needs at least one entry", "diag") : -1;
	}
	int n = entries.rows;
	if ((double)n * n > EVAL_MAX_ENTRIES)
		return fail(env, &e->loc, "diag() of %s entries: a matrix that large is not a netlist's (limit 1024)",
		            arena_printf(env->arena, "%d", n));
	*out = value_matrix(env->arena, n, n);
	for (int i = 0; i < n; i++) {
		out->v[i * n + i] = entries.v[i];
		out->dim[i * n + i] = entries.dim[i];
	}
	return 0;
}

/* rot(axis, angle): rotation matrix about a 3-vector axis (x, y, z or any non-zero vector). */
static int call_rot(EvalEnv *env, const Expr *e, Value *out)
{
	if (e->n != 2)
		return fail(env, &e->loc, "%s() takes an axis and an angle", "rot");
	Value axis, angle;
	if (eval_expr(env, e->a[0], &axis) || eval_expr(env, e->a[1], &angle))
		return -1;
	if (axis.rows != 3 || axis.cols != 1)
		return fail(env, &e->a[0]->loc, "%s: the axis must be a 3-vector (x, y, z or (ax, ay, az))", "rot");
	if (!value_is_scalar(&angle) || !dim_equal(angle.dim[0], (Dim){{0, 0, 0, 2}}))
		return fail(env, &e->a[1]->loc, "%s: the angle needs a unit (deg or rad)", "rot");
	double n = sqrt(axis.v[0] * axis.v[0] + axis.v[1] * axis.v[1] + axis.v[2] * axis.v[2]);
	if (n == 0)
		return fail(env, &e->a[0]->loc, "%s: the axis is the zero vector", "rot");
	double u[3] = {axis.v[0] / n, axis.v[1] / n, axis.v[2] / n};
	double c = cos(angle.v[0]), s = sin(angle.v[0]);
	*out = value_matrix(env->arena, 3, 3);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double r = (1 - c) * u[i] * u[j] + (i == j ? c : 0);
			int k = 3 - i - j; /* the third index when i != j */
			if (i != j)
				r += ((j == (i + 1) % 3) ? -1 : 1) * s * u[k];
			out->v[i * 3 + j] = r;
		}
	return 0;
}

/* diagonal(M): the diagonal of a square matrix, as a vector. */
static int call_diagonal(EvalEnv *env, const Expr *e, Value *out)
{
	Value m;
	if (e->n != 1)
		return fail(env, &e->loc, "%s() takes one square matrix", "diagonal");
	if (eval_expr(env, e->a[0], &m))
		return -1;
	if (m.rows != m.cols)
		return fail(env, &e->a[0]->loc, "%s() takes a square matrix", "diagonal");
	*out = value_matrix(env->arena, m.rows, 1);
	for (int i = 0; i < m.rows; i++) {
		out->v[i] = m.v[i * m.cols + i];
		out->dim[i] = m.dim[i * m.cols + i];
	}
	return 0;
}

static int eval_call(EvalEnv *env, const Expr *e, Value *out)
{
	static const char *const known[] = {"sqrt", "sin", "cos", "tan", "atan2", "diag", "rot",
	                                    "diagonal", "total_inertia"};
	const char *f = e->text;
	if (!strcmp(f, "diag"))
		return call_diag(env, e, out);
	if (!strcmp(f, "rot"))
		return call_rot(env, e, out);
	if (!strcmp(f, "diagonal"))
		return call_diagonal(env, e, out);
	for (int i = 0; i < 5; i++)
		if (!strcmp(f, known[i]))
			return call_math(env, e, out);
	int handled = env->call ? env->call(env->ctx, e, out) : 0;
	if (handled)
		return handled < 0 ? -1 : 0;
	const char *near = diag_nearest(f, known, 9);
	if (near)
		diag_error(env->diag, &e->loc, "unknown function '%s' (did you mean '%s'?)", f, near);
	else
		diag_error(env->diag, &e->loc, "unknown function '%s'", f);
	return -1;
}

static int eval_inner(EvalEnv *env, const Expr *e, Value *out)
{
	switch (e->kind) {
	case EX_NUM:
		*out = value_scalar(env->arena, e->num, dim_none);
		return 0;
	case EX_NAME:
		return eval_name(env, e, out);
	case EX_UNIT:
		return eval_unit(env, e, out);
	case EX_WITHUNIT:
		return eval_with_unit(env, e, out);
	case EX_NEG: {
		if (eval_expr(env, e->a[0], out))
			return -1;
		Value neg = value_matrix(env->arena, out->rows, out->cols);
		for (int i = 0; i < count(out); i++) {
			neg.v[i] = -out->v[i];
			neg.dim[i] = out->dim[i];
		}
		*out = neg;
		return 0;
	}
	case EX_BINOP:
		return binop(env, e, out);
	case EX_CALL:
		return eval_call(env, e, out);
	case EX_TUPLE:
		return eval_tuple(env, e, out);
	case EX_MATRIX:
		return eval_matrix(env, e, out);
	case EX_RANGE:
		return fail(env, &e->loc, "%s", "a range (start : step : stop) is only allowed in 'vary'");
	case EX_STRING:
		return fail(env, &e->loc, "%s", "a string is not a number (strings name files in analysis blocks)");
	}
	die("unknown expression kind %d", (int)e->kind);
}

/* How a node's value depends on the uncertain params, from its operands': affine through
 * sums, scalings by a certain factor, tuples, matrices, diag(); non-affine through a product of
 * two uncertain operands, a quotient by an uncertain one, a power, any other function. A name
 * and a netlist function (total_inertia) bring their own deps in *out. */
static void node_deps(const EvalEnv *env, const Expr *e, Value *out)
{
	ValueDeps extra = 0;
	const ValueDeps *c = env->child_dep;
	if (e->kind == EX_BINOP && e->op == '*' && env->n_child >= 2 && c[0] && c[1])
		extra = c[0] | c[1];
	else if (e->kind == EX_BINOP && e->op == '/' && env->n_child >= 2)
		extra = c[1];
	else if (e->kind == EX_BINOP && e->op == '^')
		extra = env->acc_dep;
	else if (e->kind == EX_CALL && strcmp(e->text, "diag") && strcmp(e->text, "diagonal") &&
	         strcmp(e->text, "total_inertia"))
		extra = env->acc_dep;
	out->dep |= env->acc_dep;
	out->nonlin |= env->acc_nonlin | extra;
}

int eval_expr(EvalEnv *env, const Expr *e, Value *out)
{
	if (env->depth >= EVAL_MAX_DEPTH)
		return fail(env, &e->loc, "expression nested too deeply (limit %s)", "256");
	ValueDeps saved_dep = env->acc_dep, saved_nonlin = env->acc_nonlin;
	ValueDeps saved_child[2] = {env->child_dep[0], env->child_dep[1]};
	int saved_n = env->n_child;
	env->acc_dep = env->acc_nonlin = 0;
	env->child_dep[0] = env->child_dep[1] = 0;
	env->n_child = 0;
	env->depth++;
	int status = eval_inner(env, e, out);
	env->depth--;
	if (status == 0)
		node_deps(env, e, out);
	env->acc_dep = saved_dep;
	env->acc_nonlin = saved_nonlin;
	env->child_dep[0] = saved_child[0];
	env->child_dep[1] = saved_child[1];
	env->n_child = saved_n;
	if (status == 0 && finite_or_fail(env, e, out))
		return -1;
	if (status == 0) {   /* the caller's node sees this operand's deps */
		env->acc_dep |= out->dep;
		env->acc_nonlin |= out->nonlin;
		if (env->n_child < 2)
			env->child_dep[env->n_child] = out->dep;
		env->n_child++;
	}
	return status;
}
