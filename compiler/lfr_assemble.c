/* lfr_assemble.c — the element models with their delta channels (lfr.c), closed by one dense
 * linear-fractional interconnection as assemble_lft.c closes the nominal ones (docs/MODEL.md
 * §5): the same wiring u = M y + N w of the port signals, with every delta channel a further
 * external input (w) and output (z). The interconnection only eliminates the port signals,
 * which is the same elimination whatever Delta later closes around w and z.
 *
 * Stacked layout: port signals first (signal port p owns 6p .. 6p+5, inputs and outputs), then
 * the nd delta channels in their global order (lfr.c numbers them by block). External inputs
 * [w (nd); the model's inputs], outputs [z (nd); the model's outputs]. */
#include <stdlib.h>
#include <string.h>

#include "assemble_internal.h"
#include "lfr_internal.h"

typedef struct {
	AsmCommon a;
	const LfrElement *els;
	int nd, ns, nx;
	pn_ss stacked;
	double *M, *N, *P, *Q;   /* column-major */
	int nw, nz;              /* external: nd + the model's */
} Closure;

static int stacked_index(const Closure *k, int e, int j)
{
	int ports = 6 * element_signal_ports(&k->a.net->elements[e]);
	return j < ports ? 6 * k->a.c->port_offset[e] + j : k->ns + k->els[e].channel[j - ports];
}

static int stack(Closure *k)
{
	int n = k->ns + k->nd, status = pn_ss_create(&k->stacked, k->nx, n, n);
	for (int e = 0, x0 = 0; e < k->a.net->n_elements && !status; e++) {
		const pn_ss *m = &k->els[e].sys;
		size_t nx = (size_t)k->nx, ns = (size_t)n;
		for (int j = 0; j < m->nx; j++)
			for (int i = 0; i < m->nx; i++)
				k->stacked.A[(size_t)(x0 + j) * nx + (size_t)(x0 + i)] = m->A[(size_t)j * m->nx + i];
		for (int j = 0; j < m->nu; j++) {
			size_t col = (size_t)stacked_index(k, e, j);
			for (int i = 0; i < m->nx; i++)
				k->stacked.B[col * nx + (size_t)(x0 + i)] = m->B[(size_t)j * m->nx + i];
			for (int i = 0; i < m->ny; i++)
				k->stacked.D[col * ns + (size_t)stacked_index(k, e, i)] = m->D[(size_t)j * m->ny + i];
		}
		for (int j = 0; j < m->nx; j++)
			for (int i = 0; i < m->ny; i++)
				k->stacked.C[(size_t)(x0 + j) * ns + (size_t)stacked_index(k, e, i)] = m->C[(size_t)j * m->ny + i];
		x0 += m->nx;
	}
	return status;
}

static void load_into_n(void *ctx, int p, int input, const double *map, int channels)
{
	Closure *k = ctx;
	size_t n = (size_t)(k->ns + k->nd);
	for (int ch = 0; ch < channels; ch++)
		for (int r = 0; r < 6; r++)
			k->N[(size_t)(k->nd + input + ch) * n + (size_t)(6 * p + r)] += map[ch * 6 + r];
}

static void wire(Closure *k)
{
	const Causality *c = k->a.c;
	size_t n = (size_t)(k->ns + k->nd);
	for (int p = 0; p < c->n_signal_ports; p++) {
		int q = c->link[p];
		if (q < 0)
			continue;
		double gain = c->role[p] == ROLE_WRENCH ? -1 : 1;
		for (int i = 0; i < 6; i++)
			k->M[(size_t)(6 * q + i) * n + (size_t)(6 * p + i)] = gain;
	}
	for (int d = 0; d < k->nd; d++) {   /* w -> the delta inputs, z <- the delta outputs */
		k->N[(size_t)d * n + (size_t)(k->ns + d)] = 1;
		k->P[(size_t)(k->ns + d) * (size_t)k->nz + (size_t)d] = 1;
	}
	assemble_visit_loads(&k->a, load_into_n, k);
}

/* z rows of one probe (after the nd delta rows): the port's output, or the wiring that feeds it. */
static void observe(Closure *k, const Probe *pr, int z0)
{
	const Causality *c = k->a.c;
	size_t n = (size_t)(k->ns + k->nd), nz = (size_t)k->nz;
	int p = c->port_offset[pr->at.element] + pr->at.port;
	int is_output = (pr->quantity == OUT_ACC) == (c->role[p] == ROLE_WRENCH);
	double sign = pr->quantity == OUT_WRENCH ? -1 : 1;
	for (int i = 0; i < 6; i++) {
		size_t z = (size_t)(k->nd + z0 + i), row = (size_t)(6 * p + i);
		if (is_output) {
			k->P[row * nz + z] = sign;
			continue;
		}
		for (size_t j = 0; j < n; j++)
			k->P[j * nz + z] = sign * k->M[j * n + row];
		for (int j = 0; j < k->nw; j++)
			k->Q[(size_t)j * nz + z] = sign * k->N[(size_t)j * n + row];
	}
}

int lfr_assemble(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, const LfrElement *els,
                 int nd, pn_ss *out)
{
	Closure k = {{arena, diag, net, c, NULL, c->role, NULL, NULL, NULL, 0, 0, 0, NULL, NULL}, els, nd,
	             6 * c->n_signal_ports, 0, {0}, NULL, NULL, NULL, NULL, 0, 0};
	assemble_count_signals(&k.a);
	for (int e = 0; e < net->n_elements; e++)
		k.nx += els[e].sys.nx;
	k.nw = nd + k.a.nw;
	k.nz = nd + k.a.nz;
	size_t n = (size_t)(k.ns + nd);
	k.M = calloc(n * n + 1, sizeof(double));
	k.N = calloc(n * (size_t)k.nw + 1, sizeof(double));
	k.P = calloc((size_t)k.nz * n + 1, sizeof(double));
	k.Q = calloc((size_t)k.nz * (size_t)k.nw + 1, sizeof(double));
	int status = !k.M || !k.N || !k.P || !k.Q || stack(&k) ? PN_ENOMEM : 0;
	if (!status) {
		wire(&k);
		for (int o = 0; o < net->n_outputs; o++)
			observe(&k, &net->probes[net->outputs[o].probe], 6 * o);
		double rcond;
		status = pn_ss_interconnect(&k.stacked, k.M, k.N, k.P, k.Q, k.nw, k.nz, out, &rcond);
		if (status == PN_EILLPOSED)
			diag_error(diag, NULL, "the interconnection of the linear-fractional representation is ill-posed (rcond %.2e)", rcond);
	}
	if (status && status != PN_EILLPOSED)
		diag_error(diag, NULL, "the interconnection of the linear-fractional representation failed: %s", pn_strerror(status));
	free(k.M);
	free(k.N);
	free(k.P);
	free(k.Q);
	pn_ss_destroy(&k.stacked);
	return status ? -1 : 0;
}
