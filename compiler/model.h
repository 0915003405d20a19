/* model.h — the assembled state-space model of a netlist, with the names of its states,
 * inputs and outputs: what assembly (assemble_tree.c, assemble_signals.c) produces and the
 * analyses and emitters read. Names and groups live in the caller's arena; the pn_ss owns its
 * matrices, which model_free releases. */
#ifndef PORTNET_MODEL_H
#define PORTNET_MODEL_H

#include "portnet.h"

typedef struct {          /* a named group of external signals, e.g. input d (5 channels) */
	const char *name;
	int offset, count;     /* position in the model's input (or output) vector */
} SignalGroup;

typedef struct {
	pn_ss sys;                 /* owns its matrices: pn_ss_destroy in model_free */
	const char **state_names;  /* nx entries, e.g. "rw1.bearing.dq.rx" (arena) */
	const char **input_names;  /* nu entries, e.g. "d.Fx" */
	const char **output_names; /* ny entries, e.g. "acc.ax" */
	int n_inputs, n_outputs;   /* groups */
	SignalGroup *inputs, *outputs;
	int n_removed_states;      /* unobservable states left out (free spring DOFs), see info */
	int n_forms;               /* one line per element: its chosen form and inversions */
	const char **forms;        /* e.g. "plate: free-free, channel P inverted (rcond 2.1e-02)" */
	const char **removed;      /* n_removed_states names of the states left out */
	double wellposed_rcond;    /* smallest rcond of the channel inversions that closed the
	                              algebraic loops (tree route), or of I - D M (dense route) */
	int n_structural_zeros;    /* at most this many eigenvalues of A are zero whatever the
	                              numbers (pn_modes_structural): 2 per flywheel (x1, x2:
	                              zero when its housing is held (docs/MODEL.md §4), a slow gyroscopic pair
	                              when it floats), 1 per spring DOF kept for its damping
	                              alone (its dq feeds nothing), each block's poles at 0 */
	int n_exported;            /* module instances' exported ports, as super-element ports: */
	const char **exported;     /* e.g. "rw.base = rw.plate.P: acceleration in, wrench out" */
} Model;

/* Releases the matrices and empties *model (the names stay with their arena). */
void model_free(Model *model);

#endif
