/* fields.h — the table-driven reader of every block (fields.c): elements, frames, modes, signal
 * blocks and analyses. Each block kind gives a FieldSpec table; fields_read evaluates the
 * block's fields and ports in order, fields_check checks presence, shapes, units and each
 * field's own rule against the table. Everything lives in the resolver's arena. */
#ifndef PORTNET_FIELDS_H
#define PORTNET_FIELDS_H

#include "scope.h"

typedef enum {
	FIELD_VALUE,      /* evaluated; shape and unit checked (the default) */
	FIELD_NAME,       /* a plain name or a string, not evaluated: an input, an option word */
	FIELD_FILE,       /* a file name: a non-empty string, or a dotted name such as fig14.csv */
	FIELD_FORM,       /* an expression of the kind's own form, log(...), peak(...): its rule reads it */
	FIELD_QUALIFIED   /* `NAME PARAM = EXPR;` items with this qualifier (vary, set), repeatable,
	                     read by the rule; only in analysis blocks */
} FieldForm;

typedef struct BlockValues BlockValues;
/* A field's own rule, run by fields_check once the field has its form (an evaluated value of the
 * right shape and unit, a name, a file name); it may write into bv->target. 0 or -1. */
typedef int (*FieldRule)(Resolver *r, BlockValues *bv, LocalField *f);

typedef struct {
	const char *name;
	const char *unit;     /* FIELD_VALUE: the expected unit text; NULL: 6x6 stiffness/damping, or a
	                         bare SI vector; "*": any dimension (signal blocks work on SI numbers).
	                         Other forms: what is expected, for messages */
	int rows, cols;       /* 0 rows: any shape */
	int required;
	FieldForm form;
	FieldRule rule;       /* may be NULL */
} FieldSpec;              /* tables end with FIELD_SPEC_END */

/* An evaluated field (most of them), and the end of a table. */
#define FIELD_SPEC(name, unit, rows, cols, required) {name, unit, rows, cols, required, FIELD_VALUE, NULL}
#define FIELD_SPEC_END {NULL, NULL, 0, 0, 0, FIELD_VALUE, NULL}

struct LocalField {       /* one field as read, visible by name to the fields after it */
	const char *name;     /* the field's name; a qualified item's PARAM */
	Value value;          /* FIELD_VALUE only */
	Loc loc;              /* where messages about it point */
	int used;
	const Item *item;     /* as written */
	const char *text;     /* FIELD_NAME, FIELD_FILE: the name or file, after fields_check */
};

struct BlockValues {      /* the fields and ports of one block, evaluated in order */
	LocalField *fields;   /* evaluated fields; each array holds the block's item count */
	int n_fields;
	LocalField *forms;    /* fields kept as written (names, files, forms) */
	int n_forms;
	LocalField *quals;    /* qualified items of an analysis block */
	int n_quals;
	const Item **ports;
	Value *port_values;
	int n_ports;
	const Item **blocks;
	int n_blocks;
	Transform frame;
	Scope *scope;         /* where the block is read */
	const char *what;     /* "body 'plate'" for messages */
	int analysis;         /* set by the caller: an analysis block. It takes the qualified items its
	                         table lists instead of ports, no `frame` field, and messages about a
	                         field point at its value rather than its name */
	void *target;         /* what the rules fill (an Analysis), set by the caller */
	int read_failed;      /* a field was unknown or did not evaluate: missing ones not reported */
};

/* Evaluates b's fields and ports in order (each may use those before it; `frame = F;` is read
 * first and sets the coordinates of the others), checking names against specs. bv->what must
 * be set. Returns 0, or -1 after diagnostics (reading goes on past a bad field). */
int fields_read(Resolver *r, Scope *s, const Block *b, const FieldSpec *specs, BlockValues *bv);
/* Presence of required fields (reported at loc), shapes and units, names and files, then each
 * field's rule, in table order. Returns 0 or -1. */
int fields_check(Resolver *r, const Loc *loc, const FieldSpec *specs, BlockValues *bv);
/* The field read under name, or NULL. */
const LocalField *fields_get(const BlockValues *bv, const char *name);

#endif
