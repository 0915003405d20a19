/* assemble_signals.c — closing the signal side around the mechanism (issue 6).
 *
 * The mechanism is assembled as a plant whose inputs are every mechanical source that an
 * input or a wire feeds, and whose outputs are every probe that an output or a wire reads.
 * The plant and the control blocks are stacked and closed by one linear-fractional
 * interconnection (docs/MODEL.md §5, pn_ss_interconnect): wires give M, top-level inputs N, top-level
 * outputs P. Its well-posedness check covers algebraic loops through feed-through blocks
 * (a PD on accelerations, say) together with the plant's own feed-through; it is made on the
 * loop gain balanced over the loop's signals (assemble_loop.c), so that the units of a signal
 * do not decide it, and a refusal names a wire of the loop that fails. */
#include <stdlib.h>
#include <string.h>

#include "assemble.h"
#include "assemble_loop.h"
#include "assemble_signals.h"
#include "budget.h"

typedef struct {
	Arena *arena;
	Diag *diag;
	const Netlist *net;
	Model plant;
	int *source_slot, *probe_slot;   /* per source / probe: its group in the plant, or -1 */
	int nu_plant, ny_plant;
	int *block_x, *block_u, *block_y;  /* per block: offsets in the stacked system */
	pn_ss stacked;
	int nw, nz;
	double *M, *N, *P, *Q;
	double *DM;                      /* the loop gain D M, balanced (assemble_loop.h) */
} Loop;

static void use_endpoint(Loop *l, const Endpoint *e, InputDecl *ins, int *n_in, OutputDecl *outs, int *n_out)
{
	const Netlist *net = l->net;
	if (e->kind == END_SOURCE && l->source_slot[e->index] < 0) {
		l->source_slot[e->index] = *n_in;
		ins[(*n_in)++] = (InputDecl){net->sources[e->index].path, e->index, *e, e->loc};
	} else if (e->kind == END_PROBE && l->probe_slot[e->index] < 0) {
		l->probe_slot[e->index] = *n_out;
		outs[(*n_out)++] = (OutputDecl){net->probes[e->index].path, e->index, *e, e->loc};
	}
}

/* The plant: the mechanism with the sources and probes the signal side touches. */
static int assemble_plant(Loop *l, const Causality *c)
{
	const Netlist *net = l->net;
	Netlist plant = *net;
	l->source_slot = arena_alloc(l->arena, sizeof(int) * (size_t)(net->n_sources + 1));
	l->probe_slot = arena_alloc(l->arena, sizeof(int) * (size_t)(net->n_probes + 1));
	for (int i = 0; i < net->n_sources; i++)
		l->source_slot[i] = -1;
	for (int i = 0; i < net->n_probes; i++)
		l->probe_slot[i] = -1;
	plant.inputs = arena_alloc(l->arena, sizeof(InputDecl) * (size_t)(net->n_sources + 1));
	plant.outputs = arena_alloc(l->arena, sizeof(OutputDecl) * (size_t)(net->n_probes + 1));
	plant.n_inputs = plant.n_outputs = 0;
	for (int i = 0; i < net->n_inputs; i++)
		use_endpoint(l, &net->inputs[i].at, plant.inputs, &plant.n_inputs, plant.outputs, &plant.n_outputs);
	for (int i = 0; i < net->n_outputs; i++)
		use_endpoint(l, &net->outputs[i].at, plant.inputs, &plant.n_inputs, plant.outputs, &plant.n_outputs);
	for (int i = 0; i < net->n_wires; i++) {
		use_endpoint(l, &net->wires[i].from, plant.inputs, &plant.n_inputs, plant.outputs, &plant.n_outputs);
		use_endpoint(l, &net->wires[i].to, plant.inputs, &plant.n_inputs, plant.outputs, &plant.n_outputs);
	}
	if (assemble_model(l->arena, l->diag, &plant, c, &l->plant))
		return -1;
	l->nu_plant = l->plant.sys.nu;
	l->ny_plant = l->plant.sys.ny;
	return 0;
}

static void copy_block(double *dst, int ld, int r0, int c0, const double *src, int rows, int cols)
{
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			dst[(size_t)(c0 + j) * (size_t)ld + (size_t)(r0 + i)] = src[(size_t)j * (size_t)rows + (size_t)i];
}

/* The size budget (budget.h) over the plant and every block together, before stacking them. */
static int over_budget(Loop *l)
{
	const pn_ss *p = &l->plant.sys;
	long nx = p->nx, nu = p->nu, ny = p->ny;
	for (int b = 0; b < l->net->n_blocks; b++) {
		nx += l->net->blocks[b].nx;
		nu += l->net->blocks[b].nu;
		ny += l->net->blocks[b].ny;
	}
	if (nx <= BUDGET_MAX_STATES && nu <= BUDGET_MAX_CHANNELS && ny <= BUDGET_MAX_CHANNELS)
		return 0;
	diag_error(l->diag, NULL, "the mechanism and the blocks together would have %ld states, %ld inputs and %ld outputs: the limits are %d states and %d inputs or outputs",
	           nx, nu, ny, BUDGET_MAX_STATES, BUDGET_MAX_CHANNELS);
	return 1;
}

static int stack(Loop *l)
{
	const Netlist *net = l->net;
	const pn_ss *p = &l->plant.sys;
	int nb = net->n_blocks, nx = p->nx, nu = p->nu, ny = p->ny;
	l->block_x = arena_alloc(l->arena, sizeof(int) * (size_t)(nb + 1));
	l->block_u = arena_alloc(l->arena, sizeof(int) * (size_t)(nb + 1));
	l->block_y = arena_alloc(l->arena, sizeof(int) * (size_t)(nb + 1));
	for (int b = 0; b < nb; b++) {
		l->block_x[b] = nx;
		l->block_u[b] = nu;
		l->block_y[b] = ny;
		nx += net->blocks[b].nx;
		nu += net->blocks[b].nu;
		ny += net->blocks[b].ny;
	}
	if (pn_ss_create(&l->stacked, nx, nu, ny))
		return -1;
	pn_ss *s = &l->stacked;
	copy_block(s->A, nx, 0, 0, p->A, p->nx, p->nx);
	copy_block(s->B, nx, 0, 0, p->B, p->nx, p->nu);
	copy_block(s->C, ny, 0, 0, p->C, p->ny, p->nx);
	copy_block(s->D, ny, 0, 0, p->D, p->ny, p->nu);
	for (int b = 0; b < nb; b++) {
		const SignalBlock *k = &net->blocks[b];
		copy_block(s->A, nx, l->block_x[b], l->block_x[b], k->A, k->nx, k->nx);
		copy_block(s->B, nx, l->block_x[b], l->block_u[b], k->B, k->nx, k->nu);
		copy_block(s->C, ny, l->block_y[b], l->block_x[b], k->C, k->ny, k->nx);
		copy_block(s->D, ny, l->block_y[b], l->block_u[b], k->D, k->ny, k->nu);
	}
	return 0;
}

/* First stacked input (or output) index of an endpoint's channels. */
static int stacked_index(const Loop *l, const Endpoint *e)
{
	switch (e->kind) {
	case END_SOURCE:
		return l->plant.inputs[l->source_slot[e->index]].offset + e->first;
	case END_PROBE:
		return l->plant.outputs[l->probe_slot[e->index]].offset + e->first;
	case END_BLOCK_IN:
		return l->block_u[e->index] + e->first;
	case END_BLOCK_OUT:
		return l->block_y[e->index] + e->first;
	}
	return -1;
}

static int wire_up(Loop *l)
{
	const Netlist *net = l->net;
	int nu = l->stacked.nu, ny = l->stacked.ny;
	l->nw = l->nz = 0;
	for (int i = 0; i < net->n_inputs; i++)
		l->nw += net->inputs[i].at.count;
	for (int i = 0; i < net->n_outputs; i++)
		l->nz += net->outputs[i].at.count;
	l->M = calloc((size_t)nu * (size_t)ny + 1, sizeof(double));
	l->N = calloc((size_t)nu * (size_t)l->nw + 1, sizeof(double));
	l->P = calloc((size_t)l->nz * (size_t)ny + 1, sizeof(double));
	l->Q = calloc((size_t)l->nz * (size_t)l->nw + 1, sizeof(double));
	if (!l->M || !l->N || !l->P || !l->Q)
		return -1;
	for (int i = 0; i < net->n_wires; i++) {   /* several wires into one input add up */
		const Wire *w = &net->wires[i];
		int from = stacked_index(l, &w->from), to = stacked_index(l, &w->to);
		for (int c = 0; c < w->from.count; c++)
			l->M[(size_t)(from + c) * (size_t)nu + (size_t)(to + c)] += 1;
	}
	for (int i = 0, w = 0; i < net->n_inputs; w += net->inputs[i].at.count, i++) {
		int to = stacked_index(l, &net->inputs[i].at);
		for (int c = 0; c < net->inputs[i].at.count; c++)
			l->N[(size_t)(w + c) * (size_t)nu + (size_t)(to + c)] += 1;
	}
	for (int i = 0, z = 0; i < net->n_outputs; z += net->outputs[i].at.count, i++) {
		int from = stacked_index(l, &net->outputs[i].at);
		for (int c = 0; c < net->outputs[i].at.count; c++)
			l->P[(size_t)(from + c) * (size_t)l->nz + (size_t)(z + c)] = 1;
	}
	return 0;
}

static const char *channel_name(Loop *l, const char *group, const Endpoint *e, int c)
{
	const Netlist *net = l->net;
	if (e->kind == END_SOURCE)
		return assemble_source_channel(l->arena, group, &net->sources[e->index], e->first + c);
	if (e->kind == END_PROBE)
		return assemble_probe_channel(l->arena, group, &net->probes[e->index], e->first + c);
	return e->count == 1 ? group : arena_printf(l->arena, "%s.%d", group, c + 1);
}

/* The poles of a block at 0 (an integrator's, a tf's with s in its denominator), as
 * pn_modes finds them on the block alone, where the scale is the block's own. */
static int block_zeros(const SignalBlock *k)
{
	pn_ss sys = {0};
	pn_mode *modes = malloc(sizeof *modes * (size_t)(k->nx + 1));
	int count = 0, zeros = 0;
	if (k->nx > 0 && (!modes || pn_ss_create(&sys, k->nx, 0, 0)))
		zeros = k->nx;   /* out of memory: allow them all, the error bounds still decide */
	else if (k->nx > 0) {
		memcpy(sys.A, k->A, sizeof(double) * (size_t)k->nx * (size_t)k->nx);
		if (pn_modes(&sys, modes, &count))
			zeros = k->nx;
		for (int i = 0; i < count; i++)
			zeros += modes[i].zero;
	}
	pn_ss_destroy(&sys);
	free(modes);
	return zeros;
}

static void name_model(Loop *l, Model *m)
{
	const Netlist *net = l->net;
	Arena *arena = l->arena;
	m->state_names = arena_alloc(arena, sizeof(char *) * (size_t)(m->sys.nx + 1));
	memcpy(m->state_names, l->plant.state_names, sizeof(char *) * (size_t)l->plant.sys.nx);
	for (int b = 0; b < net->n_blocks; b++)
		for (int k = 0; k < net->blocks[b].nx; k++)
			m->state_names[l->block_x[b] + k] = arena_printf(arena, "%s.x%d", net->blocks[b].path, k + 1);
	m->input_names = arena_alloc(arena, sizeof(char *) * (size_t)(l->nw + 1));
	m->inputs = arena_alloc(arena, sizeof(SignalGroup) * (size_t)(net->n_inputs + 1));
	m->n_inputs = net->n_inputs;
	for (int i = 0, w = 0; i < net->n_inputs; w += net->inputs[i].at.count, i++) {
		m->inputs[i] = (SignalGroup){net->inputs[i].name, w, net->inputs[i].at.count};
		for (int c = 0; c < net->inputs[i].at.count; c++)
			m->input_names[w + c] = channel_name(l, net->inputs[i].name, &net->inputs[i].at, c);
	}
	m->output_names = arena_alloc(arena, sizeof(char *) * (size_t)(l->nz + 1));
	m->outputs = arena_alloc(arena, sizeof(SignalGroup) * (size_t)(net->n_outputs + 1));
	m->n_outputs = net->n_outputs;
	for (int i = 0, z = 0; i < net->n_outputs; z += net->outputs[i].at.count, i++) {
		m->outputs[i] = (SignalGroup){net->outputs[i].name, z, net->outputs[i].at.count};
		for (int c = 0; c < net->outputs[i].at.count; c++)
			m->output_names[z + c] = channel_name(l, net->outputs[i].name, &net->outputs[i].at, c);
	}
	m->n_forms = l->plant.n_forms + net->n_blocks;
	m->forms = arena_alloc(arena, sizeof(char *) * (size_t)(m->n_forms + 1));
	memcpy(m->forms, l->plant.forms, sizeof(char *) * (size_t)l->plant.n_forms);
	for (int b = 0; b < net->n_blocks; b++) {
		const SignalBlock *k = &net->blocks[b];
		m->forms[l->plant.n_forms + b] = arena_printf(arena, "%s: %s block, %d states, %d inputs, %d outputs",
		                                              k->path, k->kind_name, k->nx, k->nu, k->ny);
	}
	m->n_removed_states = l->plant.n_removed_states;
	m->removed = l->plant.removed;
	m->n_structural_zeros = l->plant.n_structural_zeros;
	for (int b = 0; b < net->n_blocks; b++)
		m->n_structural_zeros += block_zeros(&net->blocks[b]);
	m->n_exported = l->plant.n_exported;
	m->exported = l->plant.exported;
}

/* The outputs of the stacked system balanced over the loop (assemble_loop.h); l->DM keeps the
 * balanced loop gain for report_ill_posed. */
static int balance_loop(Loop *l)
{
	int ny = l->stacked.ny;
	double *d = malloc(sizeof *d * (size_t)(ny + 1));
	l->DM = assemble_loop_gain(&l->stacked, l->M);
	if (!d || !l->DM) {
		free(d);
		return -1;
	}
	assemble_loop_balance(ny, l->DM, d);
	assemble_loop_scale(&l->stacked, l->M, l->P, l->nz, d);
	free(d);
	return 0;
}

/* The first wire of the loop: one whose source signal is in it and whose target feeds (through
 * D) a signal in it. */
static const Wire *loop_wire(const Loop *l, const char *in_loop)
{
	const Netlist *net = l->net;
	const pn_ss *s = &l->stacked;
	for (int w = 0; w < net->n_wires; w++) {
		int from = stacked_index(l, &net->wires[w].from), to = stacked_index(l, &net->wires[w].to);
		for (int c = 0; c < net->wires[w].from.count; c++) {
			if (!in_loop[from + c])
				continue;
			for (int i = 0; i < s->ny; i++)
				if (in_loop[i] && s->D[(size_t)(to + c) * (size_t)s->ny + (size_t)i] != 0)
					return &net->wires[w];
		}
	}
	return NULL;
}

/* An algebraic loop has no unique solution: say where (a wire of the loop) and name the
 * blocks and mechanism signals on it, which pass their inputs straight to their outputs. */
static void report_ill_posed(Loop *l, double rcond)
{
	const Netlist *net = l->net;
	int ny = l->stacked.ny, n = 0, failing = 0;
	char *in_loop = calloc((size_t)ny + 1, 1);
	double worst = rcond;
	const Wire *w = NULL;
	if (in_loop && l->DM && !assemble_loop_worst(ny, l->DM, in_loop, &worst, &failing))
		w = loop_wire(l, in_loop);
	for (int i = 0; in_loop && i < ny; i++)
		n += in_loop[i];
	const char *more = failing > 1 ? arena_printf(l->arena, " (and %d more loop%s like it)", failing - 1,
	                                              failing > 2 ? "s" : "") : "";
	diag_error(l->diag, w ? &w->loc : NULL, "the loop of wires and blocks %sis ill-posed%s: over its %d signals "
	           "(in balanced units) I - D M has rcond %.2e, below %.0e: an algebraic loop through feed-through "
	           "blocks and the mechanism with no unique solution, or one that rounding alone decides",
	           w ? "through this wire " : "", more, n ? n : ny, worst, PN_RCOND_TOL);
	for (int b = 0; b < net->n_blocks; b++) {
		const SignalBlock *k = &net->blocks[b];
		int inside = 0;
		for (int c = 0; c < k->ny && in_loop; c++)
			inside |= in_loop[l->block_y[b] + c];
		if (inside)
			diag_note(l->diag, &k->loc, "%s '%s' passes its input straight to its output, inside the loop", k->kind_name, k->path);
	}
	for (int i = 0; i < l->ny_plant && in_loop; i++)
		if (in_loop[i])
			diag_note(l->diag, NULL, "the mechanism's output '%s' responds at once to its inputs, inside the loop",
			           l->plant.output_names[i]);
	free(in_loop);
}

int assemble_signals_close(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, Model *model)
{
	memset(model, 0, sizeof *model);
	Loop l = {0};
	l.arena = arena;
	l.diag = diag;
	l.net = net;
	int status = assemble_plant(&l, c);
	if (!status && over_budget(&l))
		status = -1;
	else if (!status && (stack(&l) || wire_up(&l) || balance_loop(&l))) {
		diag_error(diag, NULL, "out of memory closing the signal loop");
		status = -1;
	}
	if (!status) {
		double rcond = 0;
		int pn = pn_ss_interconnect(&l.stacked, l.M, l.N, l.P, l.Q, l.nw, l.nz, &model->sys, &rcond);
		if (pn == PN_EILLPOSED)
			report_ill_posed(&l, rcond);
		else if (pn)
			diag_error(diag, NULL, "closing the signal loop: %s", pn_strerror(pn));
		status = pn ? -1 : 0;
		model->wellposed_rcond = rcond < l.plant.wellposed_rcond ? rcond : l.plant.wellposed_rcond;
	}
	if (!status)
		name_model(&l, model);
	free(l.M);
	free(l.N);
	free(l.P);
	free(l.Q);
	free(l.DM);
	pn_ss_destroy(&l.stacked);
	model_free(&l.plant);
	if (status)
		model_free(model);
	return status;
}
