/* lfr_signals.c — the linear-fractional representation of a netlist with control blocks
 * (lfr.h, docs/ROBUST.md): the signal loop closed around the mechanism's LFR exactly as
 * assemble_signals.c closes it around the nominal mechanism.
 *
 * Why this stays exact. The mechanism is assembled (lfr_assemble.c) as the same plant
 * assemble_signals.c builds: its inputs every source an input or a wire feeds, its outputs
 * every probe an output or a wire reads, plus the nd delta channels as further inputs w and
 * outputs z. The control blocks are certain (a block whose matrices depend on an uncertain param
 * is refused: a controller is designed once, on nominal values), so stacking them with the
 * plant and closing the wires by one linear-fractional interconnection (pn_ss_interconnect)
 * only eliminates the wired signals: w and z ride along as external channels, and closing
 * w = Delta z afterwards is the same as closing the loop around the plant compiled at delta.
 * The loop's well-posedness is judged on the same balanced loop gain (assemble_loop.c). */
#include <stdlib.h>
#include <string.h>

#include "assemble_loop.h"
#include "lfr_internal.h"

typedef struct {
	const Netlist *net;
	int nd;
	int *source_slot, *probe_slot;   /* per source / probe: its group in the plant, or -1 */
	int *in_offset, *out_offset;     /* per plant group: first plant input / output (after w, z) */
	int *block_x, *block_u, *block_y;
	pn_ss plant, stacked;
	int nw, nz;                      /* external: nd + the netlist's inputs / outputs */
	double *M, *N, *P, *Q;
} SigLoop;

static void use_endpoint(SigLoop *l, Netlist *plant, const Endpoint *e)
{
	const Netlist *net = l->net;
	if (e->kind == END_SOURCE && l->source_slot[e->index] < 0) {
		l->source_slot[e->index] = plant->n_inputs;
		plant->inputs[plant->n_inputs++] = (InputDecl){net->sources[e->index].path, e->index, *e, e->loc};
	} else if (e->kind == END_PROBE && l->probe_slot[e->index] < 0) {
		l->probe_slot[e->index] = plant->n_outputs;
		plant->outputs[plant->n_outputs++] = (OutputDecl){net->probes[e->index].path, e->index, *e, e->loc};
	}
}

/* The mechanism with the sources and probes the signal side touches, and its delta channels. */
static int assemble_plant(SigLoop *l, Arena *arena, Diag *diag, const Causality *c, const LfrElement *els)
{
	const Netlist *net = l->net;
	Netlist plant = *net;
	l->source_slot = arena_alloc(arena, sizeof(int) * (size_t)(net->n_sources + 1));
	l->probe_slot = arena_alloc(arena, sizeof(int) * (size_t)(net->n_probes + 1));
	for (int i = 0; i < net->n_sources; i++)
		l->source_slot[i] = -1;
	for (int i = 0; i < net->n_probes; i++)
		l->probe_slot[i] = -1;
	plant.inputs = arena_alloc(arena, sizeof(InputDecl) * (size_t)(net->n_sources + 1));
	plant.outputs = arena_alloc(arena, sizeof(OutputDecl) * (size_t)(net->n_probes + 1));
	plant.n_inputs = plant.n_outputs = 0;
	for (int i = 0; i < net->n_inputs; i++)
		use_endpoint(l, &plant, &net->inputs[i].at);
	for (int i = 0; i < net->n_outputs; i++)
		use_endpoint(l, &plant, &net->outputs[i].at);
	for (int i = 0; i < net->n_wires; i++) {
		use_endpoint(l, &plant, &net->wires[i].from);
		use_endpoint(l, &plant, &net->wires[i].to);
	}
	/* the plant's groups as lfr_assemble lays them out: a source's channels, 6 per probe */
	l->in_offset = arena_alloc(arena, sizeof(int) * (size_t)(plant.n_inputs + 1));
	l->out_offset = arena_alloc(arena, sizeof(int) * (size_t)(plant.n_outputs + 1));
	for (int i = 0, off = l->nd; i < plant.n_inputs; off += net->sources[plant.inputs[i].source].channels, i++)
		l->in_offset[i] = off;
	for (int i = 0; i < plant.n_outputs; i++)
		l->out_offset[i] = l->nd + 6 * i;
	return lfr_assemble(arena, diag, &plant, c, els, l->nd, &l->plant);
}

static void copy_block(double *dst, int ld, int r0, int c0, const double *src, int rows, int cols)
{
	for (int j = 0; j < cols; j++)
		for (int i = 0; i < rows; i++)
			dst[(size_t)(c0 + j) * (size_t)ld + (size_t)(r0 + i)] = src[(size_t)j * (size_t)rows + (size_t)i];
}

static int stack(SigLoop *l, Arena *arena)
{
	const Netlist *net = l->net;
	const pn_ss *p = &l->plant;
	int nb = net->n_blocks, nx = p->nx, nu = p->nu, ny = p->ny;
	l->block_x = arena_alloc(arena, sizeof(int) * (size_t)(nb + 1));
	l->block_u = arena_alloc(arena, sizeof(int) * (size_t)(nb + 1));
	l->block_y = arena_alloc(arena, sizeof(int) * (size_t)(nb + 1));
	for (int b = 0; b < nb; b++) {
		l->block_x[b] = nx, l->block_u[b] = nu, l->block_y[b] = ny;
		nx += net->blocks[b].nx, nu += net->blocks[b].nu, ny += net->blocks[b].ny;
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

static int stacked_index(const SigLoop *l, const Endpoint *e)
{
	switch (e->kind) {
	case END_SOURCE:
		return l->in_offset[l->source_slot[e->index]] + e->first;
	case END_PROBE:
		return l->out_offset[l->probe_slot[e->index]] + e->first;
	case END_BLOCK_IN:
		return l->block_u[e->index] + e->first;
	case END_BLOCK_OUT:
		return l->block_y[e->index] + e->first;
	}
	return -1;
}

/* M from the wires, N and P from the inputs and outputs, and w, z passed straight through. */
static int wire_up(SigLoop *l)
{
	const Netlist *net = l->net;
	int nu = l->stacked.nu, ny = l->stacked.ny;
	l->nw = l->nz = l->nd;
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
	for (int d = 0; d < l->nd; d++) {
		l->N[(size_t)d * (size_t)nu + (size_t)d] = 1;
		l->P[(size_t)d * (size_t)l->nz + (size_t)d] = 1;
	}
	for (int i = 0; i < net->n_wires; i++) {   /* several wires into one input add up */
		const Wire *w = &net->wires[i];
		int from = stacked_index(l, &w->from), to = stacked_index(l, &w->to);
		for (int c = 0; c < w->from.count; c++)
			l->M[(size_t)(from + c) * (size_t)nu + (size_t)(to + c)] += 1;
	}
	for (int i = 0, w = l->nd; i < net->n_inputs; w += net->inputs[i].at.count, i++) {
		int to = stacked_index(l, &net->inputs[i].at);
		for (int c = 0; c < net->inputs[i].at.count; c++)
			l->N[(size_t)(w + c) * (size_t)nu + (size_t)(to + c)] += 1;
	}
	for (int i = 0, z = l->nd; i < net->n_outputs; z += net->outputs[i].at.count, i++) {
		int from = stacked_index(l, &net->outputs[i].at);
		for (int c = 0; c < net->outputs[i].at.count; c++)
			l->P[(size_t)(from + c) * (size_t)l->nz + (size_t)(z + c)] = 1;
	}
	return 0;
}

/* The loop's outputs balanced as assemble_signals.c balances them: the same judgement of
 * well-posedness, independent of the signals' units. The closed loop is unchanged. */
static int balance(SigLoop *l)
{
	int ny = l->stacked.ny;
	double *d = malloc(sizeof *d * (size_t)(ny + 1)), *DM = assemble_loop_gain(&l->stacked, l->M);
	int status = !d || !DM ? -1 : 0;
	if (!status) {
		assemble_loop_balance(ny, DM, d);
		assemble_loop_scale(&l->stacked, l->M, l->P, l->nz, d);
	}
	free(d);
	free(DM);
	return status;
}

int lfr_signals_close(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, const LfrElement *els,
                      int nd, pn_ss *out)
{
	SigLoop l;
	memset(&l, 0, sizeof l);
	l.net = net;
	l.nd = nd;
	int status = assemble_plant(&l, arena, diag, c, els);
	if (!status && (stack(&l, arena) || wire_up(&l) || balance(&l))) {
		diag_error(diag, NULL, "out of memory closing the signal loop of the linear-fractional representation");
		status = -1;
	}
	if (!status) {
		double rcond = 0;
		int pn = pn_ss_interconnect(&l.stacked, l.M, l.N, l.P, l.Q, l.nw, l.nz, out, &rcond);
		if (pn == PN_EILLPOSED)
			diag_error(diag, NULL, "the signal loop of the linear-fractional representation is ill-posed at the middle "
			           "of the ranges (rcond %.2e)", rcond);
		else if (pn)
			diag_error(diag, NULL, "closing the signal loop of the linear-fractional representation: %s", pn_strerror(pn));
		status = pn ? -1 : 0;
	}
	free(l.M);
	free(l.N);
	free(l.P);
	free(l.Q);
	pn_ss_destroy(&l.stacked);
	pn_ss_destroy(&l.plant);
	return status;
}
