/* assemble_lft.c — the dense route: every element in its causality form, stacked, and closed
 * by one linear-fractional interconnection (docs/MODEL.md §5, runtime pn_ss_interconnect).
 * Cubic in the number of signals: the tests use it as an independent check of the tree
 * route (assemble_tree.c), which is what the compiler runs.
 *
 * Signal layout: signal port p owns stacked inputs and outputs 6p .. 6p+5. Wiring
 * u = M y + N w: a port taking a wrench receives minus its neighbour's output wrench, a port
 * taking an acceleration its neighbour's acceleration; loads come through N; clamps and free
 * ports give zero. */
#include <stdlib.h>
#include <string.h>

#include "assemble_internal.h"

typedef struct {
	AsmCommon *a;
	pn_ss stacked;
	double *M, *N, *P, *Q;   /* column-major */
	int ns;                  /* 6 * signal ports */
} Lft;

static int stack_models(Lft *l)
{
	AsmCommon *a = l->a;
	int status = pn_ss_create(&l->stacked, a->nx, l->ns, l->ns);
	for (int e = 0; e < a->net->n_elements && !status; e++) {
		const pn_ss *m = &a->models[e];
		size_t x0 = (size_t)a->state_offset[e], s0 = 6 * (size_t)a->c->port_offset[e];
		size_t nx = (size_t)a->nx, ns = (size_t)l->ns;
		for (int j = 0; j < m->nx; j++)
			for (int i = 0; i < m->nx; i++)
				l->stacked.A[(x0 + j) * nx + x0 + i] = m->A[j * m->nx + i];
		for (int j = 0; j < m->nu; j++) {
			for (int i = 0; i < m->nx; i++)
				l->stacked.B[(s0 + j) * nx + x0 + i] = m->B[j * m->nx + i];
			for (int i = 0; i < m->ny; i++)
				l->stacked.D[(s0 + j) * ns + s0 + i] = m->D[j * m->ny + i];
		}
		for (int j = 0; j < m->nx; j++)
			for (int i = 0; i < m->ny; i++)
				l->stacked.C[(x0 + j) * ns + s0 + i] = m->C[j * m->ny + i];
	}
	return status;
}

static void load_into_n(void *ctx, int p, int input, const double *map, int channels)
{
	Lft *l = ctx;
	size_t ns = (size_t)l->ns;
	for (int ch = 0; ch < channels; ch++)
		for (int r = 0; r < 6; r++)
			l->N[(size_t)(input + ch) * ns + (size_t)(6 * p + r)] += map[ch * 6 + r];
}

static void wire(Lft *l)
{
	AsmCommon *a = l->a;
	const Causality *c = a->c;
	size_t ns = (size_t)l->ns;
	for (int p = 0; p < c->n_signal_ports; p++) {
		int q = c->link[p];
		if (q < 0)
			continue;
		double gain = c->role[p] == ROLE_WRENCH ? -1 : 1;
		for (int i = 0; i < 6; i++)
			l->M[(size_t)(6 * q + i) * ns + (size_t)(6 * p + i)] = gain;
	}
	assemble_visit_loads(a, load_into_n, l);
}

/* z rows of one probe: the port's output, or the wiring rows of M and N that feed it. */
static void observe(Lft *l, const Probe *pr, int z0)
{
	AsmCommon *a = l->a;
	const Causality *c = a->c;
	size_t ns = (size_t)l->ns, nz = (size_t)a->nz;
	int p = c->port_offset[pr->at.element] + pr->at.port;
	int is_output = (pr->quantity == OUT_ACC) == (c->role[p] == ROLE_WRENCH);
	double sign = pr->quantity == OUT_WRENCH ? -1 : 1;   /* the wrench the element applies */
	for (int i = 0; i < 6; i++) {
		size_t z = (size_t)(z0 + i), row = (size_t)(6 * p + i);
		if (is_output) {
			l->P[row * nz + z] = sign;
			continue;
		}
		for (size_t j = 0; j < ns; j++)
			l->P[j * nz + z] = sign * l->M[j * ns + row];
		for (int j = 0; j < a->nw; j++)
			l->Q[(size_t)j * nz + z] = sign * l->N[(size_t)j * ns + row];
	}
}

static int close_loop(Lft *l)
{
	AsmCommon *a = l->a;
	size_t ns = (size_t)l->ns;
	l->M = calloc(ns * ns + 1, sizeof(double));
	l->N = calloc(ns * (size_t)a->nw + 1, sizeof(double));
	l->P = calloc((size_t)a->nz * ns + 1, sizeof(double));
	l->Q = calloc((size_t)a->nz * (size_t)a->nw + 1, sizeof(double));
	if (!l->M || !l->N || !l->P || !l->Q || stack_models(l)) {
		diag_error(a->diag, NULL, "out of memory in the interconnection");
		return -1;
	}
	wire(l);
	for (int o = 0; o < a->net->n_outputs; o++)
		observe(l, &a->net->probes[a->net->outputs[o].probe], 6 * o);
	int pn = pn_ss_interconnect(&l->stacked, l->M, l->N, l->P, l->Q, a->nw, a->nz, &a->model->sys,
	                            &a->model->wellposed_rcond);
	if (pn == PN_EILLPOSED)
		diag_error(a->diag, NULL, "the interconnection is ill-posed (rcond of I - D M = %.2e)", a->model->wellposed_rcond);
	else if (pn)
		diag_error(a->diag, NULL, "interconnection failed: %s", pn_strerror(pn));
	return pn ? -1 : 0;
}

int assemble_model_lft(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, Model *model)
{
	memset(model, 0, sizeof *model);
	AsmCommon a = {arena, diag, net, c, model, c->role, NULL, NULL, NULL, 0, 0, 0, NULL, NULL};
	Lft l = {&a, {0}, NULL, NULL, NULL, NULL, 6 * c->n_signal_ports};
	assemble_count_signals(&a);
	int status = assemble_check_sources(a.diag, net) || assemble_build_models(&a) || close_loop(&l) ? -1 : 0;
	if (!status) {
		a.descriptions = arena_alloc(arena, sizeof(char *) * (size_t)(net->n_elements + 1));
		for (int e = 0; e < net->n_elements; e++)
			a.descriptions[e] = net->elements[e].path;
		assemble_name_model(&a);
	}
	free(l.M);
	free(l.N);
	free(l.P);
	free(l.Q);
	pn_ss_destroy(&l.stacked);
	assemble_free_models(&a);
	return status;
}
