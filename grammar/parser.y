/* parser.y — the portnet grammar (bison: pure, with locations, LAC for exact expectations).
 *
 * Each action is one builder call (compiler/ast_build.c). The context (ParseCtx) carries
 * the arena, the diagnostics, the file name, the blocks still open and the statements
 * read so far. Syntax errors are worded by yyreport_syntax_error below; the error
 * productions resynchronise at ';', at '}' and at the start of the next item or statement,
 * so one run reports several errors. See docs/LANGUAGE.md for the language. */
%code requires {
#include "ast_build.h"
}

%code {
#include <stdio.h>
#include <string.h>

#include "lexer.h"

#define SCANNER (ctx->scanner)

/* Spans run from the first symbol's start to the last one's end; an empty rule sits at
 * the end of the symbol before it. */
#define YYLLOC_DEFAULT(Cur, Rhs, N)                                           \
	do {                                                                      \
		if (N) {                                                              \
			(Cur) = ast_join(YYRHSLOC(Rhs, 1), YYRHSLOC(Rhs, N));             \
		} else {                                                              \
			(Cur) = YYRHSLOC(Rhs, 0);                                         \
			(Cur).first_line = (Cur).last_line;                               \
			(Cur).first_column = (Cur).last_column;                           \
			(Cur).first_offset = (Cur).last_offset;                           \
		}                                                                     \
	} while (0)

static void yyerror(const Span *span, ParseCtx *ctx, const char *msg);

/* An empty statement or item (`;`) also ends error recovery: after it the parser is back
 * in step, and may report the next error at once, unless that ';' was inside brackets
 * (as in a matrix [1, 2; 3, 4]) that the recovery skipped. */
static int in_step(const ParseCtx *ctx)
{
	return ctx->depth <= ctx->n_open;
}
}

%define api.pure full
%define api.location.type {Span}
%define api.token.prefix {TOK_}
%define parse.error custom
%define parse.lac full
%locations
%expect 0
%parse-param {ParseCtx *ctx}
%lex-param {void *SCANNER}

%initial-action { @$ = (Span){ ctx->file, 1, 1, 1, 1, 0, 0 }; }

%union {
	const char *str;
	Number number;
	Expr *expr;
	Path *path;
	Item *item;
	Stmt *stmt;
	Arg *arg;
	ArgList *args;
	Placement *placement;
	PlacementList *placements;
	Selection *sel;
}

%token START_EXPR "start of expression"
%token <str> IDENT "name"
%token <number> NUMBER "number"
%token <str> STRING "string"
%token <str> UNIT "unit"
%token <str> PARAM "param" INCLUDE "include" MODULE "module" INSTANCE "instance"
%token <str> CONNECT "connect" CLAMP "clamp" MOTOR "motor" PORT "port"
%token <str> INPUT "input" OUTPUT "output" ANALYSIS "analysis" FRAME "frame"
%token <str> AT "at" ROTATE "rotate" MATE "mate" ON "on" WIRE "wire" FREE "free" FOR "for"
%token <str> UNCERTAIN "uncertain" VARYING "varying"
%token DASHDASH "--"
%token ARROW "->"

%type <stmt> stmt
%type <item> item
%type <str> fieldname
%type <args> formals formal_list actuals actual_list
%type <arg> formal actual
%type <placements> placements
%type <placement> placement
%type <path> path
%type <sel> selection
%type <expr> index
%type <expr> expr sum term unary power postfix primary list rows

%%

start
	: file
	| START_EXPR expr                          { ctx->expr = $2; }
	;

file
	: %empty
	| file stmt                                { ast_stmt_add(ctx, $2); }
	| file error '}'                           { yyerrok; }
	;

/* ---- statements ------------------------------------------------------------------- */
stmt
	: "param" IDENT '=' expr ';'               { $$ = ast_param(ctx, @$, $2, @2, $4); }
	| "param" IDENT '=' expr "uncertain" expr '%' ';'
	                                           { $$ = ast_param_range(ctx, @$, $2, @2, $4, PR_PERCENT, $6); }
	| "param" IDENT '=' expr "uncertain" expr ';'
	                                           { $$ = ast_param_range(ctx, @$, $2, @2, $4, PR_INTERVAL, $6); }
	| "param" IDENT '=' expr "varying" expr ';'
	                                           { $$ = ast_param_range(ctx, @$, $2, @2, $4, PR_VARYING, $6); }
	| "include" STRING ';'                     { $$ = ast_include(ctx, @$, $2, @2); }
	| IDENT IDENT '{'                          { ast_open(ctx, ast_join(@1, @3), $1, @1, $2, @2); }
	  items '}'                                { $$ = ast_block_stmt(ctx, @$, ST_ELEMENT); }
	| "frame" IDENT '{'                        { ast_open(ctx, ast_join(@1, @3), $1, @1, $2, @2); }
	  items '}'                                { $$ = ast_block_stmt(ctx, @$, ST_FRAME); }
	| "analysis" IDENT IDENT '{'               { ast_open(ctx, ast_join(@1, @4), $2, @2, $3, @3); }
	  items '}'                                { $$ = ast_block_stmt(ctx, @$, ST_ANALYSIS); }
	| "module" IDENT '(' formals ')' '{'       { ast_open_module(ctx, ast_join(@1, @6), $2, @2, $4); }
	  stmts '}'                                { $$ = ast_module(ctx, @$, @9); }
	| "for" IDENT IDENT expr '{'               { ast_open_for(ctx, ast_join(@1, @5), $2, @2, $3, @3, $4); }
	  stmts '}'                                { $$ = ast_for(ctx, @$); }
	| "instance" path '=' IDENT '(' actuals ')' placements ';'
	                                           { $$ = ast_named(ctx, ast_instance(ctx, @$, NULL, @2, $4, @4, $6, $8), $2); }
	| "connect" path "--" path ';'             { $$ = ast_link(ctx, @$, ST_CONNECT, NULL, @$, $2, $4); }
	| "wire" selection "->" selection ';'      { $$ = ast_wire(ctx, @$, $2, $4); }
	| "clamp" path '=' path ';'                { $$ = ast_named(ctx, ast_link(ctx, @$, ST_CLAMP, NULL, @2, $4, NULL), $2); }
	| "clamp" path ';'                         { $$ = ast_link(ctx, @$, ST_CLAMP, NULL, @$, $2, NULL); }
	| "motor" path ':' path "on" path ';'      { $$ = ast_named(ctx, ast_link(ctx, @$, ST_MOTOR, NULL, @2, $4, $6), $2); }
	| "free" path ';'                          { $$ = ast_link(ctx, @$, ST_FREE, NULL, @$, $2, NULL); }
	| "port" path '=' path ';'                 { $$ = ast_named(ctx, ast_link(ctx, @$, ST_PORT, NULL, @2, $4, NULL), $2); }
	| "input" path ';'                         { $$ = ast_named(ctx, ast_link(ctx, @$, ST_INPUT, NULL, @2, NULL, NULL), $2); }
	| "input" path '=' path ';'                { $$ = ast_named(ctx, ast_link(ctx, @$, ST_INPUT, NULL, @2, $4, NULL), $2); }
	| "output" path '=' path ';'               { $$ = ast_named(ctx, ast_link(ctx, @$, ST_OUTPUT, NULL, @2, $4, NULL), $2); }
	| ';'                                      { $$ = NULL; if (in_step(ctx)) yyerrok; }
	| error                                    { $$ = NULL; }
	;

stmts
	: %empty
	| stmts stmt                               { ast_stmt_add(ctx, $2); }
	;

formals
	: %empty                                   { $$ = ast_args(ctx); }
	| formal_list
	;

formal_list
	: formal                                   { $$ = ast_args_add(ctx, ast_args(ctx), $1); }
	| formal_list ',' formal                   { $$ = ast_args_add(ctx, $1, $3); }
	;

formal
	: IDENT                                    { $$ = ast_arg(ctx, $1, @1, NULL); }
	| IDENT '=' expr                           { $$ = ast_arg(ctx, $1, @1, $3); }
	;

actuals
	: %empty                                   { $$ = ast_args(ctx); }
	| actual_list
	;

actual_list
	: actual                                   { $$ = ast_args_add(ctx, ast_args(ctx), $1); }
	| actual_list ',' actual                   { $$ = ast_args_add(ctx, $1, $3); }
	;

actual
	: expr                                     { $$ = ast_arg(ctx, NULL, @1, $1); }
	| IDENT '=' expr                           { $$ = ast_arg(ctx, $1, @1, $3); }
	;

placements
	: %empty                                   { $$ = ast_placements(ctx); }
	| placements placement                     { $$ = ast_placements_add(ctx, $1, $2); }
	;

placement
	: "at" expr                                { $$ = ast_placement(ctx, @$, PL_AT, $2, NULL, @$, NULL); }
	| "rotate" expr                            { $$ = ast_placement(ctx, @$, PL_ROTATE, $2, NULL, @$, NULL); }
	| "frame" IDENT                            { $$ = ast_placement(ctx, @$, PL_IN_FRAME, NULL, $2, @2, NULL); }
	| "mate" IDENT "on" path                   { $$ = ast_placement(ctx, @$, PL_MATE, NULL, $2, @2, $4); }
	;

/* a signal, optionally a channel or a range of channels of it: d, acc[4], acc[4:6] */
selection
	: path                                     { $$ = ast_selection(ctx, @$, $1); }
	;

/* ---- items inside { } --------------------------------------------------------------- */
items
	: %empty
	| items item                               { ast_item_add(ctx, $2); }
	;

item
	: fieldname '=' expr ';'                   { $$ = ast_field(ctx, @$, $1, @1, $3); }
	| IDENT IDENT '=' expr ';'                 { $$ = ast_qualified(ctx, @$, $1, @1, $2, @2, $4); }
	| "port" IDENT '=' expr ';'                { $$ = ast_qualified(ctx, @$, $1, @1, $2, @2, $4); }
	| "port" IDENT '[' NUMBER ']' '=' expr ';' { $$ = ast_qualified(ctx, @$, $1, @1, ast_indexed_name(ctx, $2, @4, &$4), ast_join(@2, @5), $7); }
	| IDENT '{'                                { ast_open(ctx, ast_join(@1, @2), $1, @1, NULL, @1); }
	  items '}'                                { $$ = ast_item_block(ctx, @$); }
	| IDENT IDENT '{'                          { ast_open(ctx, ast_join(@1, @3), $1, @1, $2, @2); }
	  items '}'                                { $$ = ast_item_block(ctx, @$); }
	| ';'                                      { $$ = NULL; if (in_step(ctx)) yyerrok; }
	| error                                    { $$ = NULL; }
	;

/* A field may be named by one of the keywords that make sense as field names. */
fieldname
	: IDENT | "at" | "frame" | "input" | "output" | "port" | "on"
	;

/* ---- expressions, loosest first ----------------------------------------------------- */
expr
	: sum
	| sum ':' sum ':' sum                      { $$ = ast_range(ctx, @$, $1, $3, $5); }
	| sum ':' sum                              { $$ = ast_range(ctx, @$, $1, NULL, $3); }
	;

sum
	: term
	| sum '+' term                             { $$ = ast_binop(ctx, @$, '+', $1, $3); }
	| sum '-' term                             { $$ = ast_binop(ctx, @$, '-', $1, $3); }
	;

term
	: unary
	| term '*' unary                           { $$ = ast_binop(ctx, @$, '*', $1, $3); }
	| term '/' unary                           { $$ = ast_binop(ctx, @$, '/', $1, $3); }
	;

/* '^' binds tighter than a sign: -2^2 is -(2^2). Its right operand may carry a sign. */
unary
	: power
	| '-' unary                                { $$ = ast_neg(ctx, @$, $2); }
	| '+' unary                                { $$ = $2; }
	;

power
	: postfix
	| postfix '^' unary                        { $$ = ast_binop(ctx, @$, '^', $1, $3); }
	;

postfix
	: primary
	| primary UNIT                             { $$ = ast_with_unit(ctx, @$, $1, @2, $2); }
	;

primary
	: NUMBER                                   { $$ = ast_num(ctx, @$, $1); }
	| STRING                                   { $$ = ast_string(ctx, @$, $1); }
	| UNIT                                     { $$ = ast_unit(ctx, @$, $1); }
	| path                                     { $$ = ast_name(ctx, @$, $1); }
	| IDENT '(' ')'                            { $$ = ast_call(ctx, @$, $1, NULL); }
	| IDENT '(' list ')'                       { $$ = ast_call(ctx, @$, $1, $3); }
	| '(' expr ')'                             { $$ = $2; }
	| '(' expr ',' list ')'                    { $$ = ast_tuple(ctx, @$, $2, $4); }
	| '[' rows ']'                             { $$ = ast_matrix_end(ctx, @$, $2); }
	;

list
	: expr                                     { $$ = ast_list(ctx, $1); }
	| list ',' expr                            { $$ = ast_list_add(ctx, $1, $3); }
	;

rows
	: list                                     { $$ = ast_matrix(ctx, $1); }
	| rows ';' list                            { $$ = ast_matrix_add(ctx, $1, @3, $3); }
	;

/* a[i]: an element of an array (instance rw[k]); in a wire, channels of a signal: acc[4:6] */
path
	: IDENT                                    { $$ = ast_path(ctx, @1, $1); }
	| IDENT '[' index ']'                      { $$ = ast_path_index(ctx, ast_path(ctx, @1, $1), @$, $3); }
	| path '.' IDENT                           { $$ = ast_path_add(ctx, $1, @$, @3, $3); }
	| path '.' IDENT '[' index ']'             { $$ = ast_path_index(ctx, ast_path_add(ctx, $1, @$, @3, $3), @$, $5); }
	;

index
	: sum
	| sum ':' sum                              { $$ = ast_channels(ctx, @$, $1, $3); }
	;

%%

/* ---- syntax error messages -----------------------------------------------------------
 * Tokens are named as the user wrote them ("identifier 'plate'", "'connect'", "end of
 * file"). The expected tokens are condensed: expression starters become "an expression",
 * statement starters "a statement", and tokens that would only continue what is already
 * there (operators, '.', a unit) are left out when something else is expected too. */

static int is(yysymbol_kind_t kind, const char *name)
{
	return strcmp(yysymbol_name(kind), name) == 0;
}

static int is_expression_start(yysymbol_kind_t k)
{
	return k == YYSYMBOL_NUMBER || k == YYSYMBOL_UNIT || k == YYSYMBOL_IDENT || is(k, "'('")
	    || is(k, "'['") || is(k, "'-'") || is(k, "'+'") || k == YYSYMBOL_STRING;
}

static int is_statement_start(yysymbol_kind_t k)
{
	switch (k) {
	case YYSYMBOL_PARAM: case YYSYMBOL_INCLUDE: case YYSYMBOL_MODULE: case YYSYMBOL_INSTANCE:
	case YYSYMBOL_CONNECT: case YYSYMBOL_CLAMP: case YYSYMBOL_MOTOR: case YYSYMBOL_PORT:
	case YYSYMBOL_INPUT: case YYSYMBOL_OUTPUT: case YYSYMBOL_ANALYSIS: case YYSYMBOL_FRAME:
	case YYSYMBOL_WIRE: case YYSYMBOL_FREE: case YYSYMBOL_FOR: case YYSYMBOL_IDENT:
		return 1;
	default:
		return 0;
	}
}

static int is_field_keyword(yysymbol_kind_t k)
{
	return k == YYSYMBOL_AT || k == YYSYMBOL_FRAME || k == YYSYMBOL_INPUT || k == YYSYMBOL_OUTPUT
	    || k == YYSYMBOL_PORT || k == YYSYMBOL_ON;
}

static int is_continuation(yysymbol_kind_t k)
{
	return k == YYSYMBOL_UNIT || is(k, "'.'") || is(k, "'+'") || is(k, "'-'") || is(k, "'*'")
	    || is(k, "'/'") || is(k, "'^'") || is(k, "':'") || is(k, "'('") || is(k, "'['");
}

/* Appends a quoted token name ("'param'", "';'") or a description of a token class. */
static void describe_kind(char *buf, size_t size, yysymbol_kind_t k)
{
	const char *name = yysymbol_name(k);
	switch (k) {
	case YYSYMBOL_IDENT: snprintf(buf, size, "a name"); break;
	case YYSYMBOL_NUMBER: snprintf(buf, size, "a number"); break;
	case YYSYMBOL_STRING: snprintf(buf, size, "a string"); break;
	case YYSYMBOL_UNIT: snprintf(buf, size, "a unit"); break;
	case YYSYMBOL_YYEOF: snprintf(buf, size, "end of file"); break;
	default:
		snprintf(buf, size, name[0] == '\'' ? "%s" : "'%s'", name);
	}
}

/* The lookahead as written: kind and text, truncated if long. */
static void describe_token(char *buf, size_t size, const ParseCtx *ctx, yysymbol_kind_t k,
                           const Span *span)
{
	int len = span->last_offset - span->first_offset;
	const char *text = ctx->src + span->first_offset;
	const char *more = len > 40 ? "..." : "";
	if (len > 40)
		len = 40;
	switch (k) {
	case YYSYMBOL_YYEOF: snprintf(buf, size, "end of file"); break;
	case YYSYMBOL_IDENT: snprintf(buf, size, "identifier '%.*s%s'", len, text, more); break;
	case YYSYMBOL_NUMBER: snprintf(buf, size, "number '%.*s%s'", len, text, more); break;
	case YYSYMBOL_UNIT: snprintf(buf, size, "unit '%.*s%s'", len, text, more); break;
	case YYSYMBOL_STRING: snprintf(buf, size, "string %.*s%s", len, text, more); break;
	default: snprintf(buf, size, "'%.*s%s'", len, text, more);
	}
}

/* Writes "x, y or z" for the condensed expected set (empty when that is still more than
 * five things); *semicolon says whether ';' is among them. */
static void describe_expected(char *buf, size_t size, const yysymbol_kind_t *exp, int n,
                              int *semicolon)
{
	int expression = 0, statement = 0, name = 0, other = 0;
	for (int i = 0; i < n; i++) {
		expression |= exp[i] == YYSYMBOL_NUMBER;
		statement |= exp[i] == YYSYMBOL_PARAM;
		name |= exp[i] == YYSYMBOL_IDENT;
	}
	/* Where a name may start an item or a statement, so may an empty `;`: not worth saying. */
	int keep[YYNTOKENS];
	for (int i = 0; i < n; i++) {
		yysymbol_kind_t e = exp[i];
		keep[i] = !(expression && is_expression_start(e)) && !(statement && is_statement_start(e))
		       && !(name && (is_field_keyword(e) || is(e, "';'"))) && e != YYSYMBOL_YYEOF
		       && e != YYSYMBOL_START_EXPR;
		other |= keep[i] && !is_continuation(e);
	}
	const char *part[YYNTOKENS + 2];
	char names[YYNTOKENS][24];
	int k = 0;
	if (expression)
		part[k++] = "an expression";
	if (statement)
		part[k++] = "a statement";
	*semicolon = 0;
	for (int i = 0; i < n; i++) {
		if (!keep[i] || ((other || expression || statement) && is_continuation(exp[i])))
			continue;
		*semicolon |= is(exp[i], "';'");
		describe_kind(names[i], sizeof names[i], exp[i]);
		part[k++] = names[i];
	}
	buf[0] = '\0';
	if (k > 5)
		return;
	size_t used = 0;
	for (int i = 0; i < k && used < size; i++) {
		const char *sep = i == 0 ? "" : i == k - 1 ? " or " : ", ";
		used += (size_t)snprintf(buf + used, size - used, "%s%s", sep, part[i]);
	}
}

/* `conect a -- b;` reads as the element `conect a` until '{' is missing: when a
 * statement-level `NAME NAME` lacks its '{' and the first name is close to a keyword,
 * say so. */
static void suggest_keyword(ParseCtx *ctx, const yysymbol_kind_t *exp, int n)
{
	static const char *const keywords[] = { "param", "include", "module", "instance", "connect", "wire",
		"clamp", "motor", "port", "input", "output", "analysis", "frame", "free", "for" };
	const LexToken *first = &ctx->tok[2], *second = &ctx->tok[1];
	int in_block = ctx->n_open > 0 && ctx->open[ctx->n_open - 1].block;
	if (n != 1 || !is(exp[0], "'{'") || in_block || first->kind != TOK_IDENT
	    || second->kind != TOK_IDENT)
		return;
	int len = first->span.last_offset - first->span.first_offset;
	char *word = arena_strndup(ctx->arena, ctx->src + first->span.first_offset, (size_t)len);
	const char *near = diag_nearest(word, keywords, (int)(sizeof keywords / sizeof *keywords));
	Loc loc = ast_loc(ctx, first->span);
	if (near)
		diag_note(ctx->diag, &loc, "'%s' is not a keyword: did you mean '%s'?", word, near);
}

static int yyreport_syntax_error(const yypcontext_t *yyctx, ParseCtx *ctx)
{
	if (ctx->aborted)
		return 0;
	yysymbol_kind_t got = yypcontext_token(yyctx);
	const Span *at = yypcontext_location(yyctx);
	if (got == YYSYMBOL_YYEOF && ctx->n_open > 0) {
		ast_report_unclosed(ctx, *at);
		return 0;
	}
	yysymbol_kind_t exp[YYNTOKENS];
	int n = yypcontext_expected_tokens(yyctx, exp, YYNTOKENS);
	char want[256], what[96];
	int wants_semicolon;
	describe_expected(want, sizeof want, exp, n < 0 ? 0 : n, &wants_semicolon);
	describe_token(what, sizeof what, ctx, got, at);
	const Span *prev = &ctx->tok[1].span;
	Loc loc = ast_loc(ctx, *at);
	if (got == YYSYMBOL_IDENT && ctx->tok[1].kind == TOK_NUMBER && prev->last_line == at->first_line) {
		/* a name right after a number can only have been meant as its unit */
		int len = at->last_offset - at->first_offset;
		diag_error(ctx->diag, &loc, "unknown unit '%.*s' (units: m mm cm km um, kg g, s ms us min h, "
		           "N mN, rad mrad urad deg, Hz kHz rpm, and products such as N*m/rad)",
		           len > 40 ? 40 : len, ctx->src + at->first_offset);
		return 0;
	}
	if (wants_semicolon && got != YYSYMBOL_YYEOF && prev->file && at->first_line > prev->last_line) {
		/* A ';' missing at the end of a line: point there, not at the next line. */
		Loc end = { prev->file, prev->last_line, prev->last_column, 1 };
		int len = at->last_offset - at->first_offset;
		diag_error(ctx->diag, &end, "syntax error: expected ';' before '%.*s%s'",
		           len > 40 ? 40 : len, ctx->src + at->first_offset, len > 40 ? "..." : "");
		return 0;
	}
	if (want[0])
		diag_error(ctx->diag, &loc, "syntax error: unexpected %s, expected %s", what, want);
	else
		diag_error(ctx->diag, &loc, "syntax error: unexpected %s", what);
	suggest_keyword(ctx, exp, n);
	for (int i = 0; got == YYSYMBOL_UNIT && i < n; i++)
		if (exp[i] == YYSYMBOL_IDENT)
			diag_note(ctx->diag, &loc, "unit names (m, s, g, N, h, ...) are reserved: "
			          "they cannot be used as names");
	return 0;
}

/* Bison calls this only when its stack is full, which only deep nesting can cause. */
static void yyerror(const Span *span, ParseCtx *ctx, const char *msg)
{
	if (ctx->aborted)
		return;
	Loc loc = ast_loc(ctx, *span);
	if (strcmp(msg, "memory exhausted") == 0)
		diag_error(ctx->diag, &loc, "expression nested too deeply (limit %d)", PARSE_MAX_DEPTH);
	else
		diag_error(ctx->diag, &loc, "%s", msg);
}
