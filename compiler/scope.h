/* scope.h — names visible while resolving: one Scope per file top level and per module
 * instance. Shared by resolve.c (statements) and declare.c (element declarations). */
#ifndef PORTNET_SCOPE_H
#define PORTNET_SCOPE_H

#include "geom.h"
#include "netlist.h"
#include "resolve.h"

typedef enum {
	SYM_PARAM, SYM_MODULE, SYM_FRAME, SYM_ELEMENT, SYM_INSTANCE,
	SYM_PORT, SYM_INPUT, SYM_OUTPUT, SYM_CLAMP, SYM_MOTOR
} SymbolKind;

typedef struct Scope Scope;

typedef struct {
	const char *name;
	SymbolKind kind;
	Loc loc;
	int index;            /* element, source (input, motor), probe (output), clamp */
	PortRef port;         /* SYM_PORT */
	Param param;          /* SYM_PARAM */
	const Stmt *module;   /* SYM_MODULE */
	Scope *instance;      /* SYM_INSTANCE */
	Transform frame;      /* SYM_FRAME: local -> global */
} Symbol;

struct Scope {
	Scope *lexical;       /* where names not found here are looked up (params, modules, frames) */
	const char *prefix;   /* "" at top level, "rw1." inside instance rw1 */
	Transform frame;      /* the scope's coordinates -> global */
	int n_symbols, cap;
	Symbol *symbols;
};

typedef struct {
	Arena *arena;
	Diag *diag;
	Netlist *net;
	const ParamOverride *overrides;
	int n_overrides;
	int *override_used;
	int depth;                 /* module instantiation depth */
	int n_files;
	const char **files;        /* include stack, for cycle detection */
	int cap_elements, cap_connections, cap_clamps, cap_sources, cap_probes;
	int cap_inputs, cap_outputs, cap_params, cap_exports, cap_analyses;
} Resolver;

enum { RESOLVE_MAX_DEPTH = 32, RESOLVE_MAX_INCLUDES = 64 };

/* Finds name in s only (not its lexical parents). */
Symbol *scope_find_local(Scope *s, const char *name);
/* Finds name in s, then up the lexical chain. */
Symbol *scope_find(Scope *s, const char *name);
/* Adds a symbol; reports a duplicate (with a note at the first) and returns NULL then. */
Symbol *scope_add(Resolver *r, Scope *s, const char *name, SymbolKind kind, const Loc *loc);

/* Evaluates e in scope s, with coordinates in frame (points of ports are returned in it).
 * fields/n_fields: names of the element being declared, visible to later fields. */
typedef struct {
	const char *name;
	Value value;
	Loc loc;
	int used;
} LocalField;
int scope_eval(Resolver *r, Scope *s, const Transform *frame, LocalField *fields, int n_fields,
               const Expr *e, Value *out);

/* Grows an arena array by one element and returns a pointer to it. */
void *resolver_push(Resolver *r, void **array, int *n, int *cap, size_t size);

/* declare.c: an element declaration in scope s, appended to r->net. Returns 0 if valid. */
int declare_element(Resolver *r, Scope *s, const Stmt *st);
/* declare.c: a frame declaration: its transform local -> global. */
int declare_frame(Resolver *r, Scope *s, const Block *b, Transform *out);
/* declare.c: a rotation-matrix value, checked orthonormal and right-handed. */
int declare_rotation(Resolver *r, const Loc *loc, const Value *v, double R[9]);

#endif
