/* assemble_common.c — element models, signal counts and names shared by both assembly
 * routes (assemble_internal.h). */
#include <stdlib.h>
#include <string.h>

#include "assemble_internal.h"
#include "budget.h"
#include "finite.h"

static const char *const wrench_names[6] = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};
static const char *const disturbance_names[5] = {"Fx", "Fy", "Fz", "Tx", "Ty"};

static const char *port_label(const Element *e, int k) { return k < e->n_ports ? e->ports[k].name : "load"; }

int assemble_load_port(const AsmCommon *a, int e)
{
	return a->c->port_offset[e] + a->net->elements[e].n_ports;
}

void assemble_visit_loads(const AsmCommon *a, LoadVisit visit, void *ctx)
{
	const Netlist *net = a->net;
	double map[36];
	for (int i = 0; i < net->n_inputs; i++) {
		if (net->inputs[i].source < 0)
			continue;   /* it feeds a block */
		const Source *src = &net->sources[net->inputs[i].source];
		for (int e = 0; e < net->n_elements; e++)
			if (elements_source_load_map(net, src, e, map))
				visit(ctx, assemble_load_port(a, e), a->input_offset[i], map, src->channels);
	}
}

int assemble_build_models(AsmCommon *a)
{
	const Netlist *net = a->net;
	int n = net->n_elements;
	a->models = calloc((size_t)n + 1, sizeof *a->models);
	a->forms = arena_alloc(a->arena, sizeof *a->forms * (size_t)(n + 1));
	a->state_offset = arena_alloc(a->arena, sizeof(int) * (size_t)(n + 1));
	if (!a->models) {
		diag_error(a->diag, NULL, "out of memory building element models");
		return -1;
	}
	a->nx = 0;
	for (int e = 0; e < n; e++) {
		const Element *el = &net->elements[e];
		int status = elements_model(el, a->roles + a->c->port_offset[e], &a->models[e], &a->forms[e]);
		if (status == PN_ESINGULAR) {
			diag_error(a->diag, &el->loc, "channel inversion of %s '%s' at port %s is singular (rcond %.2e): its mass matrix there is not invertible",
			           el->kind_name, el->path, port_label(el, a->forms[e].inverted_port < 0 ? 0 : a->forms[e].inverted_port),
			           a->forms[e].rcond);
			return -1;
		}
		if (status) {
			diag_error(a->diag, &el->loc, "model of %s '%s': %s", el->kind_name, el->path, pn_strerror(status));
			return -1;
		}
		if (finite_element_model(a->diag, el, &a->models[e]))
			return -1;
		a->state_offset[e] = a->nx;
		a->nx += a->models[e].nx;
	}
	a->state_offset[n] = a->nx;
	if (a->nx > BUDGET_MAX_STATES || a->nw > BUDGET_MAX_CHANNELS || a->nz > BUDGET_MAX_CHANNELS) {
		diag_error(a->diag, NULL, "the model would have %d states, %d inputs and %d outputs: the limits are %d states and %d inputs or outputs",
		           a->nx, a->nw, a->nz, BUDGET_MAX_STATES, BUDGET_MAX_CHANNELS);
		return -1;
	}
	return 0;
}

void assemble_free_models(AsmCommon *a)
{
	if (!a->models)
		return;
	for (int e = 0; e < a->net->n_elements; e++)
		pn_ss_destroy(&a->models[e]);
	free(a->models);
	a->models = NULL;
}

void assemble_count_signals(AsmCommon *a)
{
	const Netlist *net = a->net;
	a->input_offset = arena_alloc(a->arena, sizeof(int) * (size_t)(net->n_inputs + 1));
	a->nw = 0;
	for (int i = 0; i < net->n_inputs; i++) {
		a->input_offset[i] = a->nw;
		a->nw += net->sources[net->inputs[i].source].channels;
	}
	a->nz = 6 * net->n_outputs;
}

int assemble_check_sources(Diag *diag, const Netlist *net)
{
	double map[36];
	int status = 0;
	for (int i = 0; i < net->n_inputs; i++) {
		if (net->inputs[i].source < 0)
			continue;   /* it feeds a block */
		const Source *src = &net->sources[net->inputs[i].source];
		for (int e = 0; e < net->n_elements; e++)
			if (elements_source_load_map(net, src, e, map) && !element_has_load(&net->elements[e])) {
				diag_error(diag, &net->inputs[i].loc, "input '%s': a load needs a body or flywheel, and '%s' is a %s",
				           net->inputs[i].name, net->elements[e].path, net->elements[e].kind_name);
				status = -1;
			}
	}
	for (int k = 0; k < net->n_sources; k++) {   /* loads that a wire feeds */
		const Source *src = &net->sources[k];
		int named = 0;
		for (int i = 0; i < net->n_inputs; i++)
			named |= net->inputs[i].source == k;
		const Element *e = &net->elements[src->element];
		if (src->kind != SRC_LOAD || named || element_has_load(e))
			continue;
		diag_error(diag, &src->loc, "'%s': a load needs a body or flywheel, and '%s' is a %s", src->path, e->path, e->kind_name);
		status = -1;
	}
	return status;
}

const char *assemble_source_channel(Arena *arena, const char *group, const Source *src, int ch)
{
	if (src->channels == 1)
		return group;
	return arena_printf(arena, "%s.%s", group, src->kind == SRC_DISTURBANCE ? disturbance_names[ch] : wrench_names[ch]);
}

const char *assemble_probe_channel(Arena *arena, const char *group, const Probe *pr, int ch)
{
	return arena_printf(arena, "%s.%s", group, pr->quantity == OUT_ACC ? elements_dof_names[ch] : wrench_names[ch]);
}

static void name_signals(AsmCommon *a)
{
	const Netlist *net = a->net;
	Model *m = a->model;
	m->input_names = arena_alloc(a->arena, sizeof(char *) * (size_t)(a->nw + 1));
	m->inputs = arena_alloc(a->arena, sizeof(SignalGroup) * (size_t)(net->n_inputs + 1));
	m->n_inputs = net->n_inputs;
	for (int i = 0; i < net->n_inputs; i++) {
		const Source *src = &net->sources[net->inputs[i].source];
		m->inputs[i] = (SignalGroup){net->inputs[i].name, a->input_offset[i], src->channels};
		for (int ch = 0; ch < src->channels; ch++)
			m->input_names[a->input_offset[i] + ch] = assemble_source_channel(a->arena, net->inputs[i].name, src, ch);
	}
	m->output_names = arena_alloc(a->arena, sizeof(char *) * (size_t)(a->nz + 1));
	m->outputs = arena_alloc(a->arena, sizeof(SignalGroup) * (size_t)(net->n_outputs + 1));
	m->n_outputs = net->n_outputs;
	for (int o = 0; o < net->n_outputs; o++) {
		const Probe *pr = &net->probes[net->outputs[o].probe];
		m->outputs[o] = (SignalGroup){net->outputs[o].name, 6 * o, 6};
		for (int i = 0; i < 6; i++)
			m->output_names[6 * o + i] = assemble_probe_channel(a->arena, net->outputs[o].name, pr, i);
	}
}

/* A kept spring DOF with no stiffness on its row or column: its dq integrates dq' and
 * feeds nothing back, an eigenvalue at 0 whatever the damping. */
static int undamped_integrators(const Element *el, const ElementForm *form)
{
	int count = 0;
	for (int s = 0; s < form->n_kept; s++) {
		int d = form->kept_dof[s], stiff = 0;
		for (int j = 0; j < 6; j++)
			stiff |= el->stiffness[d * 6 + j] != 0 || el->stiffness[j * 6 + d] != 0;
		count += !stiff;
	}
	return count;
}

void assemble_name_model(AsmCommon *a)
{
	const Netlist *net = a->net;
	Model *m = a->model;
	name_signals(a);
	m->state_names = arena_alloc(a->arena, sizeof(char *) * (size_t)(a->nx + 1));
	m->forms = a->descriptions;
	m->removed = arena_alloc(a->arena, sizeof(char *) * (size_t)(12 * net->n_elements + 1));
	m->n_forms = net->n_elements;
	for (int e = 0; e < net->n_elements; e++) {
		const Element *el = &net->elements[e];
		elements_state_names(a->arena, el, &a->forms[e], m->state_names + a->state_offset[e]);
		m->n_structural_zeros += el->kind == EL_FLYWHEEL ? 2 : 0;
		if (el->kind != EL_SPRING)
			continue;
		m->n_structural_zeros += undamped_integrators(el, &a->forms[e]);
		for (int d = 0, s = 0; d < 6; d++) {
			if (s < a->forms[e].n_kept && a->forms[e].kept_dof[s] == d) {
				s++;
				continue;
			}
			m->removed[m->n_removed_states++] = arena_printf(a->arena, "%s.dq.%s", el->path, elements_dof_names[d]);
			m->removed[m->n_removed_states++] = arena_printf(a->arena, "%s.dqdot.%s", el->path, elements_dof_names[d]);
		}
	}
}
