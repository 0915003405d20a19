/* eval.h — evaluation of expressions to dimensioned values.
 *
 * A Value is a matrix (scalars are 1x1, vectors n x 1) of SI numbers, each entry with its own
 * dimension, so that diag(k N/m, ..., kt N*m/rad) keeps both. Entries are row-major. Names are
 * looked up through a callback (params, fields of the element being read, port positions);
 * after it, the builtins pi and the axes x, y, z. Errors are reported through diag at the
 * offending sub-expression; the value is then unusable. Values live in the arena. */
#ifndef PORTNET_EVAL_H
#define PORTNET_EVAL_H

#include "ast.h"
#include "units.h"

/* dep: the uncertain params (bit i: the i-th uncertain param of the netlist, Param.uncertain)
 * the value depends on, for the whole matrix; nonlin: those among them it depends on other than
 * affinely (through a product of two uncertain factors, a quotient by one, a power, a function).
 * Set by eval_expr from the operands; the linear-fractional representation (lfr.c) reads them
 * off each element's fields (Element.deps). */
typedef unsigned long long ValueDeps;
typedef struct {
	int rows, cols;
	double *v;    /* rows*cols, row-major */
	Dim *dim;     /* per entry */
	ValueDeps dep, nonlin;
} Value;

/* Returns 1 (found: *out set), 0 (not a known name), or -1 (error already reported). */
typedef int (*NameLookup)(void *ctx, const Path *path, Value *out);

/* Functions that need the netlist (total_inertia): 1 handled, 0 unknown, -1 error reported. */
typedef int (*CallHook)(void *ctx, const Expr *call, Value *out);

typedef struct {
	Arena *arena;
	Diag *diag;
	NameLookup lookup;
	void *ctx;
	int depth;          /* recursion guard */
	CallHook call;      /* may be NULL */
	const char *(*nearest)(void *ctx, const char *name);   /* "did you mean"; may be NULL */
	/* eval_expr's own: the deps of the operands evaluated so far at the current node */
	ValueDeps acc_dep, acc_nonlin, child_dep[2];
	int n_child;
} EvalEnv;

enum { EVAL_MAX_DEPTH = 256, EVAL_MAX_ENTRIES = 1 << 20 };   /* a value has at most 2^20 entries */

int eval_expr(EvalEnv *env, const Expr *e, Value *out);

Value value_scalar(Arena *arena, double v, Dim dim);
Value value_matrix(Arena *arena, int rows, int cols);   /* zero, dimensionless */
int value_is_scalar(const Value *v);

/* Checks that every non-zero entry has dimension want (a literal 0 fits every unit);
 * reports "FIELD: expected WANT_TEXT, found ..." at loc otherwise. Returns 0 if it fits. */
int value_check_dim(Diag *diag, const Loc *loc, const char *what, const Value *v, Dim want,
                    const char *want_text);

#endif
