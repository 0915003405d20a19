/* ast_build.c — the builders grammar actions call (see ast_build.h): each one allocates a
 * node in the arena, converts bison spans to Locs and links the node into the tree. */
#include "ast_build.h"

#include <string.h>

/* Arrays grow by doubling in the arena. The capacity is not stored: it is 4 up to n = 4,
 * then the next power of two, so an array is full exactly when n is 0 or a power of 2 >= 4. */
static void *grow(Arena *arena, void *array, int n, size_t size)
{
	if (n > 0 && (n < 4 || (n & (n - 1)) != 0))
		return array;
	if (n > (1 << 29))
		die("list of %d entries is too long", n);
	void *bigger = arena_alloc(arena, (size_t)(n == 0 ? 4 : 2 * n) * size);
	if (n > 0)
		memcpy(bigger, array, (size_t)n * size);
	return bigger;
}

#define PUSH(ctx, array, n, value) \
	((array) = grow((ctx)->arena, (array), (n), sizeof *(array)), (array)[(n)++] = (value))

/* A span on one line underlines itself; one that runs over several lines underlines the
 * rest of its first line. */
Loc ast_loc(const ParseCtx *ctx, Span span)
{
	Loc loc = { span.file, span.first_line, span.first_column, 1 };
	int end = span.last_offset;
	if (span.last_line != span.first_line) {
		end = span.first_offset;
		while (end < ctx->src_len && ctx->src[end] != '\n' && ctx->src[end] != '\r')
			end++;
	}
	if (end - span.first_offset > 1)
		loc.len = end - span.first_offset;
	return loc;
}

Span ast_join(Span first, Span last)
{
	first.last_line = last.last_line;
	first.last_column = last.last_column;
	first.last_offset = last.last_offset;
	return first;
}

/* ---- expressions ---------------------------------------------------------------- */
static Expr *expr_new(ParseCtx *ctx, ExprKind kind, Span span)
{
	Expr *e = arena_alloc(ctx->arena, sizeof *e);
	e->kind = kind;
	e->loc = ast_loc(ctx, span);
	e->depth = 1;
	return e;
}

/* Sets e->depth from its operands; reports the node that first crosses the limit (its
 * parents are deeper still but are not reported again). */
static Expr *finish(ParseCtx *ctx, Expr *e)
{
	int depth = 0;
	for (int i = 0; i < e->n; i++)
		if (e->a[i]->depth > depth)
			depth = e->a[i]->depth;
	e->depth = depth + 1;
	if (e->depth == PARSE_MAX_DEPTH + 1)
		diag_error(ctx->diag, &e->loc, "expression nested too deeply (limit %d)", PARSE_MAX_DEPTH);
	return e;
}

static Expr *operands(ParseCtx *ctx, Expr *e, int n, Expr *a0, Expr *a1, Expr *a2)
{
	Expr *given[3] = { a0, a1, a2 };
	e->n = n;
	e->a = arena_alloc(ctx->arena, (size_t)n * sizeof *e->a);
	for (int i = 0; i < n; i++)
		e->a[i] = given[i];
	return finish(ctx, e);
}

Expr *ast_num(ParseCtx *ctx, Span span, Number num)
{
	Expr *e = expr_new(ctx, EX_NUM, span);
	e->num = num.value;
	e->text = num.text;
	return e;
}

Expr *ast_string(ParseCtx *ctx, Span span, const char *text)
{
	Expr *e = expr_new(ctx, EX_STRING, span);
	e->text = text;
	return e;
}

Expr *ast_unit(ParseCtx *ctx, Span span, const char *text)
{
	Expr *e = expr_new(ctx, EX_UNIT, span);
	e->text = text;
	return e;
}

Expr *ast_with_unit(ParseCtx *ctx, Span span, Expr *value, Span unit_span, const char *unit)
{
	Expr *e = expr_new(ctx, EX_WITHUNIT, span);
	return operands(ctx, e, 2, value, ast_unit(ctx, unit_span, unit), NULL);
}

Expr *ast_name(ParseCtx *ctx, Span span, Path *path)
{
	Expr *e = expr_new(ctx, EX_NAME, span);
	e->path = path;
	return e;
}

Expr *ast_neg(ParseCtx *ctx, Span span, Expr *operand)
{
	return operands(ctx, expr_new(ctx, EX_NEG, span), 1, operand, NULL, NULL);
}

Expr *ast_binop(ParseCtx *ctx, Span span, int op, Expr *left, Expr *right)
{
	Expr *e = expr_new(ctx, EX_BINOP, span);
	e->op = (char)op;
	return operands(ctx, e, 2, left, right, NULL);
}

/* `a : b` is read so that the message can say what is missing. */
Expr *ast_range(ParseCtx *ctx, Span span, Expr *start, Expr *step, Expr *stop)
{
	if (!step) {
		Loc loc = ast_loc(ctx, span);
		diag_error(ctx->diag, &loc, "a range has three parts, start : step : stop");
		return start;
	}
	return operands(ctx, expr_new(ctx, EX_RANGE, span), 3, start, step, stop);
}

Expr *ast_list(ParseCtx *ctx, Expr *first)
{
	Expr *list = arena_alloc(ctx->arena, sizeof *list);
	list->kind = EX_TUPLE;
	list->loc = first->loc;
	return ast_list_add(ctx, list, first);
}

/* A list stops growing at PARSE_MAX_LIST entries (said once): a 10 MB tuple would otherwise
 * take a gigabyte of tree before anything could refuse it. */
Expr *ast_list_add(ParseCtx *ctx, Expr *list, Expr *next)
{
	if (list->n >= PARSE_MAX_LIST) {
		if (list->rows != -1)   /* a tuple's rows are unused: -1 marks "already said" */
			diag_error(ctx->diag, &next->loc, "a list of more than %d entries is not a netlist's", PARSE_MAX_LIST);
		list->rows = -1;
		return list;
	}
	PUSH(ctx, list->a, list->n, next);
	return list;
}

Expr *ast_call(ParseCtx *ctx, Span span, const char *name, Expr *args_or_null)
{
	Expr *e = args_or_null ? args_or_null : arena_alloc(ctx->arena, sizeof *e);
	e->kind = EX_CALL;
	e->loc = ast_loc(ctx, span);
	e->text = name;
	return finish(ctx, e);
}

Expr *ast_tuple(ParseCtx *ctx, Span span, Expr *first, Expr *rest)
{
	Expr *e = expr_new(ctx, EX_TUPLE, span);
	e->n = rest->n + 1;
	e->a = arena_alloc(ctx->arena, (size_t)e->n * sizeof *e->a);
	e->a[0] = first;
	memcpy(e->a + 1, rest->a, (size_t)rest->n * sizeof *e->a);
	return finish(ctx, e);
}

/* While a matrix is read, num counts the rows read (accepted or not), for messages. */
Expr *ast_matrix(ParseCtx *ctx, Expr *first_row)
{
	(void)ctx;
	Expr *m = first_row;
	m->kind = EX_MATRIX;
	m->rows = 1;
	m->cols = first_row->n;
	m->num = 1;
	return m;
}

/* A row of the wrong length is reported and left out, so that n == rows * cols holds. */
Expr *ast_matrix_add(ParseCtx *ctx, Expr *matrix, Span row_span, Expr *row)
{
	matrix->num++;
	if (row->n != matrix->cols) {
		Loc loc = ast_loc(ctx, row_span);
		diag_error(ctx->diag, &loc, "matrix row %d has %d entr%s but row 1 has %d",
		           (int)matrix->num, row->n, row->n == 1 ? "y" : "ies", matrix->cols);
		return matrix;
	}
	for (int i = 0; i < row->n; i++)
		PUSH(ctx, matrix->a, matrix->n, row->a[i]);
	matrix->rows++;
	return matrix;
}

Expr *ast_matrix_end(ParseCtx *ctx, Span span, Expr *matrix)
{
	matrix->loc = ast_loc(ctx, span);
	matrix->num = 0;
	return finish(ctx, matrix);
}

Path *ast_path(ParseCtx *ctx, Span span, const char *name)
{
	Path *p = arena_alloc(ctx->arena, sizeof *p);
	p->loc = ast_loc(ctx, span);
	return ast_path_add(ctx, p, span, span, name);
}

Path *ast_path_add(ParseCtx *ctx, Path *path, Span whole, Span span, const char *name)
{
	int n = path->n, k = path->n;
	PUSH(ctx, path->names, n, name);
	if (path->index)
		PUSH(ctx, path->index, k, NULL);
	PUSH(ctx, path->locs, path->n, ast_loc(ctx, span));
	path->loc = ast_loc(ctx, whole);
	return path;
}

Path *ast_path_index(ParseCtx *ctx, Path *path, Span whole, Expr *index)
{
	if (!path->index) {   /* as grow() would have sized it, every part so far without an index */
		int cap = 4;
		while (cap < path->n)
			cap *= 2;
		path->index = arena_alloc(ctx->arena, sizeof *path->index * (size_t)cap);
	}
	path->index[path->n - 1] = index;
	path->loc = ast_loc(ctx, whole);
	return path;
}

Expr *ast_channels(ParseCtx *ctx, Span span, Expr *first, Expr *last)
{
	return operands(ctx, expr_new(ctx, EX_RANGE, span), 2, first, last, NULL);
}

const char *ast_indexed_name(ParseCtx *ctx, const char *name, Span number_span, const Number *number)
{
	double v = number->value;
	if (!(v >= 0 && v <= 1e9 && v == (double)(long)v)) {
		Loc loc = ast_loc(ctx, number_span);
		diag_error(ctx->diag, &loc, "an index must be a whole number from 0, found '%s'", number->text);
		v = 0;
	}
	return arena_printf(ctx->arena, "%s[%ld]", name, (long)v);
}

/* ---- blocks and items ------------------------------------------------------------- */
static void push_open(ParseCtx *ctx, OpenBlock open)
{
	PUSH(ctx, ctx->open, ctx->n_open, open);
}

static OpenBlock pop_open(ParseCtx *ctx, int want_module)
{
	if (ctx->n_open == 0 || (ctx->open[ctx->n_open - 1].module != NULL) != want_module)
		die("parser closed a %s that is not open", want_module ? "module" : "block");
	return ctx->open[--ctx->n_open];
}

void ast_open(ParseCtx *ctx, Span opener, const char *keyword, Span keyword_span,
              const char *name, Span name_span)
{
	Block *b = arena_alloc(ctx->arena, sizeof *b);
	b->keyword = keyword;
	b->keyword_loc = ast_loc(ctx, keyword_span);
	b->name = name;
	if (name)
		b->name_loc = ast_loc(ctx, name_span);
	OpenBlock open = { name ? arena_printf(ctx->arena, "%s %s", keyword, name) : keyword,
	                   ast_loc(ctx, opener), b, NULL };
	push_open(ctx, open);
}

void ast_report_unclosed(ParseCtx *ctx, Span at)
{
	if (ctx->n_open == 0 || ctx->unclosed_reported)
		return;
	ctx->unclosed_reported = 1;
	const OpenBlock *open = &ctx->open[ctx->n_open - 1];
	Loc loc = ast_loc(ctx, at);
	diag_error(ctx->diag, &loc, "expected '}' to close '%s' opened at line %d", open->label,
	           open->loc.line);
	diag_note(ctx->diag, &open->loc, "'%s' opened here", open->label);
}

/* A complete item or statement ends with ';' or '}' read with no lookahead after it, so
 * no bracket can be open there: the lexer's count is set right, in case error recovery
 * skipped a bracket. An error (NULL) may have a lookahead already counted: no reset. */
void ast_item_add(ParseCtx *ctx, Item *item_or_null)
{
	if (!item_or_null)
		return;
	ctx->depth = ctx->n_open;
	if (ctx->n_open == 0 || !ctx->open[ctx->n_open - 1].block)
		die("item outside a block");
	Block *b = ctx->open[ctx->n_open - 1].block;
	PUSH(ctx, b->items, b->n_items, item_or_null);
}

static Item *item_new(ParseCtx *ctx, ItemKind kind, Span span)
{
	Item *it = arena_alloc(ctx->arena, sizeof *it);
	it->kind = kind;
	it->loc = ast_loc(ctx, span);
	return it;
}

Item *ast_field(ParseCtx *ctx, Span span, const char *name, Span name_span, Expr *value)
{
	Item *it = item_new(ctx, IT_FIELD, span);
	it->name = name;
	it->name_loc = ast_loc(ctx, name_span);
	it->value = value;
	return it;
}

Item *ast_qualified(ParseCtx *ctx, Span span, const char *qualifier, Span qualifier_span,
                    const char *name, Span name_span, Expr *value)
{
	Item *it = ast_field(ctx, span, name, name_span, value);
	it->kind = IT_QUALIFIED;
	it->qualifier = qualifier;
	it->qualifier_loc = ast_loc(ctx, qualifier_span);
	return it;
}

Item *ast_item_block(ParseCtx *ctx, Span span)
{
	Item *it = item_new(ctx, IT_BLOCK, span);
	it->block = pop_open(ctx, 0).block;
	it->block->loc = it->loc;
	return it;
}

/* ---- statements ------------------------------------------------------------------- */
void ast_stmt_add(ParseCtx *ctx, Stmt *stmt_or_null)
{
	if (!stmt_or_null)
		return;
	ctx->depth = ctx->n_open;
	if (ctx->n_open == 0) {
		PUSH(ctx, ctx->stmts, ctx->n_stmts, stmt_or_null);
		return;
	}
	Stmt *m = ctx->open[ctx->n_open - 1].module;
	if (!m)
		die("statement inside a block");
	PUSH(ctx, m->module->stmts, m->module->n_stmts, stmt_or_null);
}

static Stmt *stmt_new(ParseCtx *ctx, StmtKind kind, Span span)
{
	Stmt *s = arena_alloc(ctx->arena, sizeof *s);
	s->kind = kind;
	s->loc = ast_loc(ctx, span);
	return s;
}

/* Also copies the block's name into the statement, for passes that list names. */
Stmt *ast_block_stmt(ParseCtx *ctx, Span span, StmtKind kind)
{
	Stmt *s = stmt_new(ctx, kind, span);
	s->block = pop_open(ctx, 0).block;
	s->block->loc = s->loc;
	s->name = s->block->name;
	s->name_loc = s->block->name_loc;
	return s;
}

Stmt *ast_param(ParseCtx *ctx, Span span, const char *name, Span name_span, Expr *value)
{
	Stmt *s = stmt_new(ctx, ST_PARAM, span);
	s->name = name;
	s->name_loc = ast_loc(ctx, name_span);
	s->value = value;
	return s;
}

Stmt *ast_param_range(ParseCtx *ctx, Span span, const char *name, Span name_span, Expr *value,
                      ParamRangeKind kind, Expr *range)
{
	Stmt *s = ast_param(ctx, span, name, name_span, value);
	s->range_kind = kind;
	s->range = range;
	return s;
}

Stmt *ast_include(ParseCtx *ctx, Span span, const char *text, Span text_span)
{
	Stmt *s = stmt_new(ctx, ST_INCLUDE, span);
	s->name = text;
	s->name_loc = ast_loc(ctx, text_span);
	return s;
}

void ast_open_module(ParseCtx *ctx, Span opener, const char *name, Span name_span,
                     ArgList *formals)
{
	Stmt *s = stmt_new(ctx, ST_MODULE, opener);
	s->name = name;
	s->name_loc = ast_loc(ctx, name_span);
	s->module = arena_alloc(ctx->arena, sizeof *s->module);
	s->module->n_formals = formals->n;
	s->module->formals = formals->a;
	OpenBlock open = { arena_printf(ctx->arena, "module %s", name), ast_loc(ctx, opener), NULL, s };
	push_open(ctx, open);
}

void ast_open_for(ParseCtx *ctx, Span opener, const char *name, Span name_span, const char *in_word,
                  Span in_span, Expr *value)
{
	if (strcmp(in_word, "in")) {
		Loc loc = ast_loc(ctx, in_span);
		diag_error(ctx->diag, &loc, "syntax error: expected 'in' after 'for %s', found '%s'", name, in_word);
	}
	Stmt *s = stmt_new(ctx, ST_FOR, opener);
	s->name = name;
	s->name_loc = ast_loc(ctx, name_span);
	s->value = value;
	s->module = arena_alloc(ctx->arena, sizeof *s->module);
	OpenBlock open = { arena_printf(ctx->arena, "for %s", name), ast_loc(ctx, opener), NULL, s };
	push_open(ctx, open);
}

Stmt *ast_for(ParseCtx *ctx, Span span)
{
	Stmt *s = pop_open(ctx, 1).module;
	s->loc = ast_loc(ctx, span);
	return s;
}

Stmt *ast_named(ParseCtx *ctx, Stmt *stmt, Path *name)
{
	stmt->name = name->names[0];
	stmt->name_loc = name->locs[0];
	stmt->name_index = name->index ? name->index[0] : NULL;
	if (name->n > 1)
		diag_error(ctx->diag, &name->loc, "a name is declared without dots: '%s' is not '%s.%s'", name->names[0],
		           name->names[0], name->names[1]);
	else if (stmt->name_index && stmt->name_index->kind == EX_RANGE)
		diag_error(ctx->diag, &stmt->name_index->loc, "an index is one whole number, not a range");
	return stmt;
}

Stmt *ast_module(ParseCtx *ctx, Span span, Span close)
{
	Stmt *s = pop_open(ctx, 1).module;
	s->loc = ast_loc(ctx, span);
	s->module->close_loc = ast_loc(ctx, close);
	return s;
}

Stmt *ast_instance(ParseCtx *ctx, Span span, const char *name, Span name_span,
                   const char *module, Span module_span, ArgList *args, PlacementList *placements)
{
	Stmt *s = stmt_new(ctx, ST_INSTANCE, span);
	s->name = name;
	s->name_loc = ast_loc(ctx, name_span);
	s->module_name = module;
	s->module_loc = ast_loc(ctx, module_span);
	s->n_args = args->n;
	s->args = args->a;
	s->n_placements = placements->n;
	s->placements = placements->a;
	return s;
}

/* A channel number must be a whole number >= 1 written as a number; a bad one is reported
 * and taken as 1. */
static int channel_number(ParseCtx *ctx, const Expr *e)
{
	if (e->kind == EX_NUM && e->num >= 1 && e->num <= 1e6 && e->num == (double)(int)e->num)
		return (int)e->num;
	if (e->kind == EX_NUM)
		diag_error(ctx->diag, &e->loc, "channel '%s' must be a whole number from 1", e->text);
	else
		diag_error(ctx->diag, &e->loc, "a channel of a wire is written as a number: acc[4], acc[4:6]");
	return 1;
}

Selection *ast_selection(ParseCtx *ctx, Span span, Path *path)
{
	Selection *sel = arena_alloc(ctx->arena, sizeof *sel);
	sel->path = path;
	sel->loc = ast_loc(ctx, span);
	Expr *index = path->index ? path->index[path->n - 1] : NULL;
	if (!index)
		return sel;
	int range = index->kind == EX_RANGE;
	sel->first = channel_number(ctx, range ? index->a[0] : index);
	sel->last = range ? channel_number(ctx, index->a[1]) : sel->first;
	if (sel->last < sel->first) {
		diag_error(ctx->diag, &sel->loc, "channel range [%d:%d] runs backwards", sel->first, sel->last);
		sel->last = sel->first;
	}
	path->index[path->n - 1] = NULL;
	int any = 0;
	for (int i = 0; i < path->n; i++)
		any |= path->index[i] != NULL;
	if (!any)
		path->index = NULL;
	return sel;
}

Stmt *ast_wire(ParseCtx *ctx, Span span, Selection *from, Selection *to)
{
	Stmt *s = stmt_new(ctx, ST_WIRE, span);
	s->from = from;
	s->to = to;
	return s;
}

Stmt *ast_link(ParseCtx *ctx, Span span, StmtKind kind, const char *name, Span name_span,
               Path *a, Path *b)
{
	Stmt *s = stmt_new(ctx, kind, span);
	s->name = name;
	if (name)
		s->name_loc = ast_loc(ctx, name_span);
	s->a = a;
	s->b = b;
	return s;
}

ArgList *ast_args(ParseCtx *ctx)
{
	return arena_alloc(ctx->arena, sizeof(ArgList));
}

ArgList *ast_args_add(ParseCtx *ctx, ArgList *list, Arg *arg)
{
	PUSH(ctx, list->a, list->n, *arg);
	return list;
}

Arg *ast_arg(ParseCtx *ctx, const char *name_or_null, Span name_span, Expr *value)
{
	Arg *arg = arena_alloc(ctx->arena, sizeof *arg);
	arg->name = name_or_null;
	if (name_or_null)
		arg->name_loc = ast_loc(ctx, name_span);
	arg->value = value;
	return arg;
}

PlacementList *ast_placements(ParseCtx *ctx)
{
	return arena_alloc(ctx->arena, sizeof(PlacementList));
}

PlacementList *ast_placements_add(ParseCtx *ctx, PlacementList *list, Placement *placement)
{
	PUSH(ctx, list->a, list->n, *placement);
	return list;
}

Placement *ast_placement(ParseCtx *ctx, Span span, PlacementKind kind, Expr *value,
                         const char *name, Span name_span, Path *target)
{
	Placement *p = arena_alloc(ctx->arena, sizeof *p);
	p->kind = kind;
	p->loc = ast_loc(ctx, span);
	p->value = value;
	p->name = name;
	if (name)
		p->name_loc = ast_loc(ctx, name_span);
	p->target = target;
	return p;
}
