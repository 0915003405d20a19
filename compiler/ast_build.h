/* ast_build.h — what grammar/lexer.l and grammar/parser.y share with the compiler: the
 * parser context, the location type of tokens and rules, and the builders that grammar
 * actions call (one call per action). Only the parser uses this header; the rest of the
 * compiler reads the tree through ast.h.
 *
 * Everything a builder returns lives in ctx->arena. Builders that find an error (a matrix
 * with rows of different lengths, an expression nested too deeply) report it through
 * ctx->diag and still return a node, so the parse goes on. */
#ifndef PORTNET_AST_BUILD_H
#define PORTNET_AST_BUILD_H

#include "ast.h"

/* Deepest nesting of ( [ { the lexer accepts, and highest expression tree the builders
 * accept: guards the parser stack and every recursive pass after it. */
enum { PARSE_MAX_DEPTH = 256, PARSE_MAX_LIST = 1 << 20, PARSE_MAX_FILE_BYTES = 64 << 20 };

/* Location of a token or a rule (bison's YYLTYPE). Lines and columns are 1-based, offsets
 * 0-based into the source text; "last" is one past the last byte, so an empty rule has
 * first == last (at the end of the symbol before it). */
typedef struct {
	const char *file;
	int first_line, first_column, last_line, last_column;
	int first_offset, last_offset;
} Span;

typedef struct {       /* a NUMBER token: its value (strtod) and its text as written */
	double value;
	const char *text;
} Number;

typedef struct { int n; Arg *a; } ArgList;
typedef struct { int n; Placement *a; } PlacementList;

typedef struct {       /* a token the lexer returned, kept for error messages */
	int kind;          /* token number (TOK_...); 0, end of file, also before the first */
	Span span;
} LexToken;

typedef struct {       /* a block or module whose '}' has not been read yet */
	const char *label; /* "body plate", "mode", "module rwa" */
	Loc loc;           /* from the keyword to the '{' */
	Block *block;      /* items go here ... */
	Stmt *module;      /* ... or statements here (ST_MODULE) */
} OpenBlock;

typedef struct ParseCtx {
	Arena *arena;
	Diag *diag;
	const char *file;      /* arena copy of the name; every Loc points at it */
	const char *src;       /* the text being parsed, src_len bytes */
	int src_len;
	void *scanner;         /* the flex scanner (yyscan_t) */
	int start_token;       /* sent once before the text: selects a file or an expression */
	/* lexer */
	int line, col, offset; /* where the next token starts */
	LexToken tok[3];       /* tok[0] the parser's lookahead, tok[1] and tok[2] before it */
	int depth;             /* ( [ { open, as the lexer counts them */
	int aborted;           /* nesting limit or error limit hit: the lexer sends end of file */
	int pending_semicolon; /* after an unterminated string: one ';' to send */
	int unclosed_reported;
	/* parser */
	int n_open;
	OpenBlock *open;       /* innermost last */
	int n_stmts;           /* the file's top-level statements */
	Stmt **stmts;
	Expr *expr;            /* the result of parse_expr_string */
} ParseCtx;

Loc ast_loc(const ParseCtx *ctx, Span span);
Span ast_join(Span first, Span last);

/* ---- expressions ---------------------------------------------------------------- */
Expr *ast_num(ParseCtx *ctx, Span span, Number num);
Expr *ast_unit(ParseCtx *ctx, Span span, const char *text);
Expr *ast_string(ParseCtx *ctx, Span span, const char *text);
Expr *ast_with_unit(ParseCtx *ctx, Span span, Expr *value, Span unit_span, const char *unit);
Expr *ast_name(ParseCtx *ctx, Span span, Path *path);
Expr *ast_neg(ParseCtx *ctx, Span span, Expr *operand);
Expr *ast_binop(ParseCtx *ctx, Span span, int op, Expr *left, Expr *right);
/* step NULL: the two-part `a : b`, an error. */
Expr *ast_range(ParseCtx *ctx, Span span, Expr *start, Expr *step_or_null, Expr *stop);
/* An expression list being read (arguments, tuple entries, a matrix row): an Expr whose
 * a[0..n-1] are the entries; the call, tuple and matrix builders take it over. */
Expr *ast_list(ParseCtx *ctx, Expr *first);
Expr *ast_list_add(ParseCtx *ctx, Expr *list, Expr *next);
Expr *ast_call(ParseCtx *ctx, Span span, const char *name, Expr *args_or_null);
Expr *ast_tuple(ParseCtx *ctx, Span span, Expr *first, Expr *rest);
Expr *ast_matrix(ParseCtx *ctx, Expr *first_row);
Expr *ast_matrix_add(ParseCtx *ctx, Expr *matrix, Span row_span, Expr *row);
Expr *ast_matrix_end(ParseCtx *ctx, Span span, Expr *matrix);

Path *ast_path(ParseCtx *ctx, Span span, const char *name);
Path *ast_path_add(ParseCtx *ctx, Path *path, Span whole, Span span, const char *name);
/* The last part of path carries the index [index]: rw[k]. */
Path *ast_path_index(ParseCtx *ctx, Path *path, Span whole, Expr *index);
/* The channel range [first : last] of a signal in a wire (an EX_RANGE of two parts). */
Expr *ast_channels(ParseCtx *ctx, Span span, Expr *first, Expr *last);
/* "m[1]": the name of a port item written `port m[1] = ...` (a whole number literal). */
const char *ast_indexed_name(ParseCtx *ctx, const char *name, Span number_span, const Number *number);

/* ---- blocks and items --------------------------------------------------------------
 * ast_open pushes a block on ctx->open when its '{' has been read; ast_item_add appends to
 * the innermost open block; ast_item_block and ast_block_stmt pop it. */
void ast_open(ParseCtx *ctx, Span opener, const char *keyword, Span keyword_span,
              const char *name, Span name_span);
void ast_item_add(ParseCtx *ctx, Item *item_or_null);
Item *ast_field(ParseCtx *ctx, Span span, const char *name, Span name_span, Expr *value);
Item *ast_qualified(ParseCtx *ctx, Span span, const char *qualifier, Span qualifier_span,
                    const char *name, Span name_span, Expr *value);
Item *ast_item_block(ParseCtx *ctx, Span span);

/* At the end of the input with blocks still open: "expected '}' to close 'body plate'
 * opened at line 4" for the innermost, with a note at its opener; only once per parse
 * (parse.c calls it again after an error recovery that hit the end of the input). */
void ast_report_unclosed(ParseCtx *ctx, Span at);

/* ---- statements ----------------------------------------------------------------------
 * ast_stmt_add appends to the innermost open module, else to the file. Both list builders
 * (items and statements) also tell the lexer that no bracket is open at this point, which
 * keeps its nesting count right after error recovery. NULL (an empty `;` or an error) is
 * skipped. */
void ast_stmt_add(ParseCtx *ctx, Stmt *stmt_or_null);
Stmt *ast_block_stmt(ParseCtx *ctx, Span span, StmtKind kind);
Stmt *ast_param(ParseCtx *ctx, Span span, const char *name, Span name_span, Expr *value);
Stmt *ast_param_range(ParseCtx *ctx, Span span, const char *name, Span name_span, Expr *value,
                      ParamRangeKind kind, Expr *range);
Stmt *ast_include(ParseCtx *ctx, Span span, const char *text, Span text_span);
void ast_open_module(ParseCtx *ctx, Span opener, const char *name, Span name_span,
                     ArgList *formals);
Stmt *ast_module(ParseCtx *ctx, Span span, Span close);
/* for NAME in VALUE { body }: in_word must be "in" (not a keyword: `in` names block ports). */
void ast_open_for(ParseCtx *ctx, Span opener, const char *name, Span name_span, const char *in_word,
                  Span in_span, Expr *value);
Stmt *ast_for(ParseCtx *ctx, Span span);
/* The statement declares the one-part path `name` or `name[index]`: sets its name. */
Stmt *ast_named(ParseCtx *ctx, Stmt *stmt, Path *name);
Stmt *ast_instance(ParseCtx *ctx, Span span, const char *name, Span name_span,
                   const char *module, Span module_span, ArgList *args, PlacementList *placements);
/* connect, clamp, motor, port, input, output: a name (or NULL) and one or two paths. */
/* A wire's end: an index on the last part of path selects channels ([4], [4:6], whole
 * numbers written as such); it is taken off the path. */
Selection *ast_selection(ParseCtx *ctx, Span span, Path *path);
Stmt *ast_wire(ParseCtx *ctx, Span span, Selection *from, Selection *to);
Stmt *ast_link(ParseCtx *ctx, Span span, StmtKind kind, const char *name, Span name_span,
               Path *a, Path *b);

ArgList *ast_args(ParseCtx *ctx);
ArgList *ast_args_add(ParseCtx *ctx, ArgList *list, Arg *arg);
Arg *ast_arg(ParseCtx *ctx, const char *name_or_null, Span name_span, Expr *value);
PlacementList *ast_placements(ParseCtx *ctx);
PlacementList *ast_placements_add(ParseCtx *ctx, PlacementList *list, Placement *placement);
Placement *ast_placement(ParseCtx *ctx, Span span, PlacementKind kind, Expr *value,
                         const char *name, Span name_span, Path *target);

#endif
