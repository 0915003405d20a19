/* scope.h — names visible while resolving (scope.c): one Scope per file top level and per
 * module instance, the paths that walk them down to elements, ports and signals, and the
 * evaluation of expressions in a scope. Every part of resolution (resolve.c, declare.c,
 * declare_signals.c, declare_analysis.c, fields.c) works through these; scope.c calls none of
 * them. */
#ifndef PORTNET_SCOPE_H
#define PORTNET_SCOPE_H

#include "geom.h"
#include "netlist.h"
#include "resolve.h"

typedef enum {
	SYM_PARAM, SYM_MODULE, SYM_FRAME, SYM_ELEMENT, SYM_INSTANCE,
	SYM_PORT, SYM_INPUT, SYM_OUTPUT, SYM_CLAMP, SYM_MOTOR, SYM_BLOCK
} SymbolKind;

typedef struct Scope Scope;
typedef struct LoopRun LoopRun;

typedef struct {
	const char *name;
	SymbolKind kind;
	Loc loc;
	int index;            /* element, source (input, motor), probe (output), clamp, block */
	Endpoint end;         /* SYM_INPUT / SYM_OUTPUT of a module: where the signal goes or comes from */
	PortRef port;         /* SYM_PORT */
	Param param;          /* SYM_PARAM */
	const Stmt *module;   /* SYM_MODULE */
	Scope *instance;      /* SYM_INSTANCE */
	Transform frame;      /* SYM_FRAME: local -> global */
	int poisoned;         /* its declaration failed (reported): uses fail silently, no cascade */
} Symbol;

struct Scope {
	Scope *lexical;       /* where names not found here are looked up (params, modules, frames) */
	Scope *owner;         /* an iteration of a `for` loop: the scope the loop is written in, which
	                       * holds every name the body declares except its params (and the loop
	                       * variable); the iteration sees those names as its own */
	const char *prefix;   /* "" at top level, "rw1." inside instance rw1 */
	Transform frame;      /* the scope's coordinates -> global */
	int n_symbols, cap;
	Symbol *symbols;
	LoopRun *loops;       /* the `for` loops of this scope, run for their declarations, kept
	                       * for their wiring (resolve.c) */
	int n_slots;          /* hash of the names: 0 (none yet) or a power of two */
	int *slots;           /* symbol index + 1, 0 empty; open addressing, at most half full */
};

/* The state of one resolution (resolve_file), handed to every part of it: where nodes come
 * from, where errors go, the netlist being built and the capacities of its arrays. */
typedef struct {
	Arena *arena;
	Diag *diag;
	Netlist *net;
	const ParamOverride *overrides;
	int n_overrides;
	int *override_used;
	int depth;                 /* module instantiation depth */
	long n_statements;         /* resolved so far, module bodies once per instance (budget.h) */
	int over_budget;           /* the budget was exceeded (reported): every statement fails */
	int n_files;
	const char **files;        /* include stack, for cycle detection */
	int cap_elements, cap_connections, cap_clamps, cap_sources, cap_probes;
	int cap_inputs, cap_outputs, cap_params, cap_exports, cap_analyses, cap_blocks, cap_wires;
	int cap_mates, cap_free, cap_top_instances;
	const Block **analysis_blocks;   /* noted in order, read after every other statement */
	int n_analysis_blocks, cap_analysis_blocks;
} Resolver;

/* Finds name in s only (not its lexical parents; an iteration scope's owner counts as s). */
Symbol *scope_find_local(Scope *s, const char *name);
/* Finds name in s, then up the lexical chain. */
Symbol *scope_find(Scope *s, const char *name);
/* Adds a symbol; reports a duplicate (with a note at the first) and returns NULL then. */
Symbol *scope_add(Resolver *r, Scope *s, const char *name, SymbolKind kind, const Loc *loc);
/* The name a statement declares in s: name itself, or with its index evaluated in s, "rw[2]".
 * NULL after a diagnostic (the index is not a whole number). */
const char *scope_declared_name(Resolver *r, Scope *s, const char *name, const Expr *index);
/* The path with the index of each part evaluated in s and written into that part's name
 * ("rw[2]", then "base"): p itself when it has none, NULL after a diagnostic. */
const Path *scope_bind(Resolver *r, Scope *s, const Path *p);
/* "unknown WHAT 'name'", with the nearest name of s and its lexical parents as a suggestion. */
void scope_error_unknown(Resolver *r, Scope *s, const Loc *loc, const char *what, const char *name);

/* Grows an arena array by one element and returns a pointer to it. */
void *scope_push(Resolver *r, void **array, int *n, int *cap, size_t size);

/* ---- paths ---- */
typedef enum { REF_NONE, REF_PORT, REF_SOURCE, REF_PROBE, REF_ELEMENT, REF_CLAMP, REF_BLOCK_IN, REF_BLOCK_OUT } RefKind;
typedef struct {          /* what a dotted path names */
	RefKind kind;
	PortRef port;
	int index;        /* source, probe, element, clamp or block */
	Endpoint end;     /* REF_BLOCK_IN, REF_BLOCK_OUT: the block port's channels */
	int consumed;     /* path parts used */
} Ref;

/* Walks a dotted path through instances down to an element, port, source or probe. A path to
 * PORT.acc, PORT.wrench, PORT.load or a disturbance adds that probe or source to the netlist.
 * Returns 0, or -1 after a diagnostic (or silently when the name's declaration failed). */
int scope_path(Resolver *r, Scope *s, const Path *p, Ref *ref);
/* Reports what follows the part of p that ref used, if anything. Returns 0 or -1. */
int scope_expect_consumed(Resolver *r, const Path *p, const Ref *ref);
/* A path that must name a port (connect, clamp, port, mate, points in expressions). */
int scope_port(Resolver *r, Scope *s, const Path *p, PortRef *out);
/* A path that must name an element. */
int scope_element(Resolver *r, Scope *s, const Path *p, int *element);
/* The signal a source, probe or block port reference names, as an endpoint at loc. */
Endpoint scope_endpoint(const Resolver *r, const Ref *ref, const Loc *loc);
/* Appends a source to the netlist; returns its index. */
int scope_add_source(Resolver *r, SourceKind kind, const char *path, int element, int port,
                     int channels, const Loc *loc);

/* ---- expressions ---- */
typedef struct LocalField LocalField;   /* fields.h: a field of the block being read */

/* Evaluates e in scope s, with coordinates in frame (points of ports are returned in it).
 * fields/n_fields: the fields read so far of the block being declared, visible by name (the
 * later one wins) and marked used. Returns 0, or -1 after a diagnostic. */
int scope_eval(Resolver *r, Scope *s, const Transform *frame, LocalField *fields, int n_fields,
               const Expr *e, Value *out);

#endif
