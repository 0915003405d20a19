/* ast.h — the syntax tree the parser builds and the compiler reads.
 *
 * The tree knows no physics: an element is a keyword, a name and a list of items
 * (fields, qualified fields such as `port P = ...`, nested blocks such as `mode { }`).
 * Every node carries the location of the text it came from. All nodes live in the
 * Arena given to the parser and are freed with it; nothing frees a node. */
#ifndef PORTNET_AST_H
#define PORTNET_AST_H

#include "arena.h"
#include "diag.h"

/* ---- expressions ---------------------------------------------------------------- */
typedef enum {
	EX_NUM,      /* num */
	EX_NAME,     /* path: a dotted name (param, port, field, or axis x/y/z) */
	EX_UNIT,     /* text: a unit expression such as "N*m/rad", "g*m^2", "Hz" */
	EX_WITHUNIT, /* a[0] followed by the unit a[1] (an EX_UNIT): `31.6 g*m^2`, `diag(...) kg` */
	EX_NEG,      /* -a[0] */
	EX_BINOP,    /* a[0] op a[1], op one of + - * / ^ */
	EX_CALL,     /* text(args...): sqrt sin cos tan atan2 diag rot log lin ... */
	EX_TUPLE,    /* (a0, a1, ...): a vector, n >= 2 */
	EX_MATRIX,   /* [r0c0, r0c1; r1c0, r1c1]: rows x cols entries in row order */
	EX_RANGE,    /* a[0] : a[1] : a[2]  (start : step : stop) */
	EX_STRING    /* text: "a file name", read by analysis blocks (output = "fig15.csv") */
} ExprKind;

typedef struct Path Path;
typedef struct Expr Expr;
struct Path {            /* a.b.c */
	int n;
	const char **names;
	Loc *locs;           /* location of each part */
	Expr **index;        /* NULL, or n entries: part i written names[i][index[i]] (NULL: none);
	                      * an index is an expression, or in a wire a channel range (EX_RANGE
	                      * of two parts: first, last) */
	Loc loc;             /* the whole path */
};

struct Expr {
	ExprKind kind;
	Loc loc;             /* whole expression */
	double num;          /* EX_NUM */
	const char *text;    /* EX_UNIT: unit text; EX_CALL: function name; EX_NUM: literal text */
	char op;             /* EX_BINOP */
	Path *path;          /* EX_NAME */
	int n;               /* number of entries in a[] */
	int rows, cols;      /* EX_MATRIX */
	Expr **a;            /* operands / arguments / entries */
	int depth;           /* height of this subtree, 1 for a leaf; the parser reports trees
	                      * deeper than 256, so passes may recurse on expressions */
};

/* ---- items inside a block ------------------------------------------------------- */
typedef struct Item Item;
typedef struct Block Block;

typedef enum {
	IT_FIELD,     /* name = value;                 e.g. mass = 2.02 kg; */
	IT_QUALIFIED, /* qualifier name = value;       e.g. port P = (0,0,0);  vary Omega = 0 Hz:10 Hz:50 Hz; */
	IT_BLOCK      /* block                          e.g. mode { freq = 8 Hz; ... } */
} ItemKind;

struct Item {
	ItemKind kind;
	Loc loc;
	const char *qualifier; /* IT_QUALIFIED: "port", "vary", ... */
	Loc qualifier_loc;
	const char *name;      /* IT_FIELD, IT_QUALIFIED */
	Loc name_loc;
	Expr *value;           /* IT_FIELD, IT_QUALIFIED */
	Block *block;          /* IT_BLOCK */
};

struct Block {           /* keyword [name] { items } */
	const char *keyword;  /* "body", "mode", "frame", "sweep", ... */
	Loc keyword_loc;
	const char *name;     /* may be NULL (e.g. `mode { }`) */
	Loc name_loc;
	Loc loc;              /* from keyword to closing brace */
	int n_items;
	Item **items;
};

/* ---- statements ----------------------------------------------------------------- */
typedef enum {
	ST_PARAM,     /* param name = value; */
	ST_INCLUDE,   /* include "text"; */
	ST_ELEMENT,   /* body|spring|isolator|flywheel|appendage NAME { items } -> block */
	ST_FRAME,     /* frame NAME { items }                                 -> block */
	ST_ANALYSIS,  /* analysis KIND NAME { items }: block->keyword = KIND   -> block */
	ST_MODULE,    /* module NAME(formals) { body } */
	ST_INSTANCE,  /* instance NAME = MODULE(args) placement...; */
	ST_CONNECT,   /* connect a -- b; */
	ST_CLAMP,     /* clamp NAME = a;   or   clamp a; (name NULL) */
	ST_MOTOR,     /* motor NAME : a on b;   (a the wheel, b the body taking the reaction) */
	ST_PORT,      /* port NAME = a;    (a module exports one of its ports) */
	ST_INPUT,     /* input NAME [= a]; */
	ST_OUTPUT,    /* output NAME = a; */
	ST_WIRE,      /* wire from -> to;  (signal side: from an output, to an input) */
	ST_FREE,      /* free a;  (a part meant to float free of the rest of the model) */
	ST_FOR        /* for NAME in value { body }: name, value, module->stmts (no formals) */
} StmtKind;

typedef struct {          /* a signal and the channels taken from it: acc, acc[4], acc[4:6] */
	Path *path;
	int first, last;       /* 1-based, inclusive; 0 and 0 for every channel */
	Loc loc;
} Selection;

typedef struct Stmt Stmt;
typedef struct Module Module;

typedef struct {          /* module formal `name [= default]` or instance actual `[name =] value` */
	const char *name;      /* actual: NULL when positional */
	Loc name_loc;
	Expr *value;           /* formal: default, may be NULL */
} Arg;

typedef enum { PL_AT, PL_ROTATE, PL_IN_FRAME, PL_MATE } PlacementKind;
typedef struct {          /* one clause of an instance's placement, applied in order */
	PlacementKind kind;
	Loc loc;
	Expr *value;           /* PL_AT: origin (vector or port path); PL_ROTATE: rotation matrix */
	const char *name;      /* PL_IN_FRAME: frame name; PL_MATE: the instance's own port */
	Loc name_loc;
	Path *target;          /* PL_MATE: the port it is mated onto */
} Placement;

struct Module {
	int n_formals;
	Arg *formals;
	int n_stmts;
	Stmt **stmts;
	Loc close_loc;         /* the closing brace */
};

/* `param k = EXPR uncertain 20 %;`, `... uncertain (LO, HI);`, `... varying (LO, HI);` */
typedef enum { PR_NONE, PR_PERCENT, PR_INTERVAL, PR_VARYING } ParamRangeKind;

struct Stmt {
	StmtKind kind;
	Loc loc;               /* whole statement */
	const char *name;      /* param, module, instance, clamp, motor, port, input, output; include: file text */
	Loc name_loc;
	Expr *name_index;      /* instance, clamp, motor, port, input, output: the [i] of `rw[i]`, or NULL */
	Expr *value;           /* ST_PARAM; ST_FOR: what the loop runs over */
	ParamRangeKind range_kind; /* ST_PARAM: PR_NONE, or how `range` reads */
	Expr *range;           /* ST_PARAM: the percentage, or the (LO, HI) tuple */
	Block *block;          /* ST_ELEMENT, ST_FRAME, ST_ANALYSIS */
	Path *a, *b;           /* connect a -- b; clamp = a; motor a on b; port/input/output = a */
	Module *module;        /* ST_MODULE; ST_FOR: the loop body */
	const char *module_name; /* ST_INSTANCE */
	Loc module_loc;
	int n_args;            /* ST_INSTANCE actuals */
	Arg *args;
	int n_placements;      /* ST_INSTANCE */
	Placement *placements;
	Selection *from, *to;  /* ST_WIRE */
};

typedef struct {          /* one parsed file */
	const char *path;      /* as opened */
	int n_stmts;
	Stmt **stmts;
} Unit;

/* Parses the file at path into *unit, allocating from arena. Syntax errors are reported
 * through diag (several per file: the parser resynchronises at ';' and '}') and counted
 * there; returns 0 when the file parsed without error, -1 otherwise. A file that cannot be
 * read is reported as an error at from_loc (the include statement; NULL for the command line). */
int parse_file(Arena *arena, Diag *diag, const char *path, const Loc *from_loc, Unit *unit);

/* Same from a string already in memory (tests); name is used in diagnostics. */
int parse_string(Arena *arena, Diag *diag, const char *name, const char *text, Unit *unit);

/* Parses text as one expression (e.g. the VALUE of --param NAME=VALUE, "30 Hz"); name is
 * used in diagnostics. Returns NULL after reporting an error. */
Expr *parse_expr_string(Arena *arena, Diag *diag, const char *name, const char *text);

#endif
