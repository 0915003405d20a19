/* fields.h — the table-driven reader of a declaration block (fields.c): each block kind gives
 * a FieldSpec table; fields_read evaluates the block's fields and ports in order, fields_check
 * checks presence, shapes and units against the table. Everything lives in the resolver's
 * arena. */
#ifndef PORTNET_FIELDS_H
#define PORTNET_FIELDS_H

#include "scope.h"

typedef struct {
	const char *name;
	const char *unit;     /* expected unit text; NULL: 6x6 stiffness/damping, or a bare SI vector;
	                         "*": any dimension (signal blocks work on SI numbers) */
	int rows, cols;       /* 0 rows: any shape */
	int required;
} FieldSpec;              /* tables end with a {NULL} entry */

struct LocalField {       /* one field as read, visible by name to the fields after it */
	const char *name;
	Value value;
	Loc loc;
	int used;
};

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

/* Evaluates b's fields and ports in order (each may use those before it; `frame = F;` is read
 * first and sets the coordinates of the others), checking names against specs. bv->what must
 * be set. Returns 0, or -1 after diagnostics (reading goes on past a bad field). */
int fields_read(Resolver *r, Scope *s, const Block *b, const FieldSpec *specs, BlockValues *bv);
/* Presence of required fields (reported at loc), shapes and units. Returns 0 or -1. */
int fields_check(Resolver *r, const Loc *loc, const FieldSpec *specs, const BlockValues *bv);
/* The field read under name, or NULL. */
const LocalField *fields_get(const BlockValues *bv, const char *name);

#endif
