/* assemble_internal.h — what the two assembly routes share: the tree route (assemble_tree.c,
 * the compiler's) and the dense linear-fractional route (assemble_lft.c, its test oracle). */
#ifndef PORTNET_ASSEMBLE_INTERNAL_H
#define PORTNET_ASSEMBLE_INTERNAL_H

#include "assemble.h"
#include "elements.h"

typedef struct {
	Arena *arena;
	Diag *diag;
	const Netlist *net;
	const Causality *c;
	Model *model;
	const unsigned char *roles;  /* per signal port: the roles the element models are built with */
	pn_ss *models;               /* per element (malloc'ed, freed by assemble_free_models) */
	ElementForm *forms;          /* per element */
	int *state_offset;           /* per element, and nx at [n_elements] */
	int nx, nw, nz;
	int *input_offset;           /* per top-level input */
	const char **descriptions;   /* per element, for info */
} AsmCommon;

/* Builds every element's model with a->roles; reports failures. Returns 0 or -1. */
int assemble_build_models(AsmCommon *a);
void assemble_free_models(AsmCommon *a);
/* Input offsets, nw and nz from the netlist's top-level inputs and outputs. */
void assemble_count_signals(AsmCommon *a);
/* Checks that every source acts on elements that can take a load. Returns 0 or -1. */
/* Calls visit once per (top-level input, element it loads): p the element's load port,
 * input the first model input of the source, map its 6 x channels wrench map (elements.h). */
typedef void (*LoadVisit)(void *ctx, int p, int input, const double *map, int channels);
void assemble_visit_loads(const AsmCommon *a, LoadVisit visit, void *ctx);

/* The load port's signal-port index of element e (bodies and flywheels). */
int assemble_load_port(const AsmCommon *a, int e);
/* State, input and output names, element forms and removed states into the model. */
void assemble_name_model(AsmCommon *a);

#endif
