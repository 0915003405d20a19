/* scope.h — names visible while resolving: one Scope per file top level and per module
 * instance. Shared by resolve.c (statements) and declare.c (element declarations). */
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
	int cap_inputs, cap_outputs, cap_params, cap_exports, cap_analyses, cap_blocks, cap_wires;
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

typedef struct {
	const char *name;
	const char *unit;     /* expected unit text; NULL: 6x6 stiffness/damping, or a bare SI vector;
	                         "*": any dimension (signal blocks work on SI numbers) */
	int rows, cols;       /* 0 rows: any shape */
	int required;
} FieldSpec;

typedef struct {          /* the fields and ports of one block, evaluated in order */
	LocalField *fields;   /* each array holds the block's item count */
	int n_fields;
	const Item **ports;
	Value *port_values;
	int n_ports;
	const Item **blocks;
	int n_blocks;
	Transform frame;
	const char *what;     /* "body 'plate'" for messages */
	int read_failed;      /* a field was unknown or did not evaluate: missing ones not reported */
} BlockValues;

/* declare.c: evaluates a block's fields and ports in order (each may use those before it),
 * checking names against specs; then fields_check checks presence, shapes and units. */
int fields_read(Resolver *r, Scope *s, const Block *b, const FieldSpec *specs, BlockValues *bv);
int fields_check(Resolver *r, const Loc *loc, const FieldSpec *specs, const BlockValues *bv);
const LocalField *fields_get(const BlockValues *bv, const char *name);

/* declare_signals.c: a control block declaration (gain, integrator, pd, ss, tf, rpe_filter, sum).
 * Returns 1 if b's keyword is not a signal block kind (nothing done), 0 ok, -1 error. */
int declare_signals_block(Resolver *r, Scope *s, const Stmt *st);
/* resolve.c: wire FROM -> TO; */
int resolve_wire(Resolver *r, Scope *s, const Stmt *st);

/* declare.c: an element declaration in scope s, appended to r->net. Returns 0 if valid. */
int declare_element(Resolver *r, Scope *s, const Stmt *st);
/* declare.c: a frame declaration: its transform local -> global. */
int declare_frame(Resolver *r, Scope *s, const Block *b, Transform *out);
/* declare.c: a rotation-matrix value, checked orthonormal and right-handed. */
int declare_rotation(Resolver *r, const Loc *loc, const Value *v, double R[9]);

#endif
