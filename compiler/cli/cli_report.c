/* cli_report.c — `portnet check` (inventory, rigid totals, --dump=resolved) and
 * `portnet info` (states, inputs, outputs, forms and inversions; --json). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "escape.h"
#include "lfr.h"
#include "resolve.h"
#include "units.h"

static void print_vec(FILE *fp, const double v[3])
{
	fprintf(fp, "(%.6g, %.6g, %.6g)", v[0], v[1], v[2]);
}

static void print_element(FILE *fp, const Element *e)
{
	fprintf(fp, "  %-9s %s\n", e->kind_name, e->path);
	if (element_is_rigid(e)) {
		fprintf(fp, "            mass %.6g kg, CoM ", e->mass);
		print_vec(fp, e->com);
		fprintf(fp, " m\n");
	}
	if (e->kind == EL_FLYWHEEL) {
		fprintf(fp, "            Jr %.6g kg*m^2, Jz %.6g kg*m^2, spin %.6g rad/s (%.6g Hz) about (%.6g, %.6g, %.6g)\n",
		        e->Jr, e->Jz, e->speed, e->speed / (2 * PN_PI), e->axis[0], e->axis[1], e->axis[2]);
		fprintf(fp, "            disturbance axes e1 (%.6g, %.6g, %.6g), e2 (%.6g, %.6g, %.6g)\n", e->e1[0], e->e1[1],
		        e->e1[2], e->e2[0], e->e2[1], e->e2[2]);
	}
	if (e->kind == EL_SPRING) {
		fprintf(fp, "            acting at ");
		print_vec(fp, e->at);
		fprintf(fp, " m, diagonal stiffness");
		for (int i = 0; i < 6; i++)
			fprintf(fp, " %.6g", e->stiffness[i * 7]);
		fprintf(fp, "\n");
	}
	if (e->kind == EL_APPENDAGE)
		for (int m = 0; m < e->n_modes; m++)
			fprintf(fp, "            mode %d: %.6g Hz, damping %.6g\n", m + 1,
			        e->modes[m].omega / (2 * PN_PI), e->modes[m].zeta);
	for (int k = 0; k < e->n_ports; k++) {
		fprintf(fp, "            port %-10s ", e->ports[k].name);
		print_vec(fp, e->ports[k].pos);
		fprintf(fp, " m\n");
	}
}

static const char *port_text(Arena *arena, const Netlist *net, PortRef p)
{
	const Element *e = &net->elements[p.element];
	return arena_printf(arena, "%s.%s", e->path, e->ports[p.port].name);
}

static void print_totals(FILE *fp, const Netlist *net)
{
	RigidTotals t;
	resolve_rigid_totals(net, &t);
	fprintf(fp, "rigid totals (bodies, flywheels, appendages as rigid):\n");
	fprintf(fp, "  mass %.10g kg\n  CoM ", t.mass);
	fprintf(fp, "(%.10g, %.10g, %.10g) m\n", t.com[0], t.com[1], t.com[2]);
	fprintf(fp, "  inertia at the CoM (kg*m^2):\n");
	for (int i = 0; i < 3; i++)
		fprintf(fp, "    [%16.10g %16.10g %16.10g]\n", t.inertia[i * 3], t.inertia[i * 3 + 1], t.inertia[i * 3 + 2]);
}

static const char *endpoint_text(Arena *arena, const Netlist *net, const Endpoint *e)
{
	static const char *const kinds[] = {"wheel disturbance [Fx Fy Fz Tx Ty]", "motor torque", "load wrench"};
	const char *what;
	if (e->kind == END_SOURCE)
		what = arena_printf(arena, "%s on %s", kinds[net->sources[e->index].kind],
		                    net->elements[net->sources[e->index].element].path);
	else if (e->kind == END_PROBE)
		what = arena_printf(arena, "%s at %s", net->probes[e->index].quantity == OUT_ACC ? "acceleration" : "wrench applied through",
		                    port_text(arena, net, net->probes[e->index].at));
	else
		what = arena_printf(arena, "%s of %s '%s'", e->kind == END_BLOCK_IN ? "input" : "output",
		                    net->blocks[e->index].kind_name, net->blocks[e->index].path);
	return arena_printf(arena, "%d channel%s: %s", e->count, e->count == 1 ? "" : "s", what);
}

static void print_signals(FILE *fp, Arena *arena, const Netlist *net)
{
	for (int i = 0; i < net->n_inputs; i++)
		fprintf(fp, "input  %-8s %s\n", net->inputs[i].name, endpoint_text(arena, net, &net->inputs[i].at));
	for (int i = 0; i < net->n_outputs; i++)
		fprintf(fp, "output %-8s %s\n", net->outputs[i].name, endpoint_text(arena, net, &net->outputs[i].at));
	for (int i = 0; i < net->n_blocks; i++)
		fprintf(fp, "block  %-8s %s: %d states, %d inputs, %d outputs\n", net->blocks[i].path,
		        net->blocks[i].kind_name, net->blocks[i].nx, net->blocks[i].nu, net->blocks[i].ny);
	for (int i = 0; i < net->n_wires; i++)
		fprintf(fp, "wire   %s -> %s\n", endpoint_text(arena, net, &net->wires[i].from),
		        endpoint_text(arena, net, &net->wires[i].to));
}

static void print_inventory(FILE *fp, Arena *arena, const Netlist *net, const char *file)
{
	char shown[1024];
	fprintf(fp, "%s: %d element%s, %d connection%s, %d clamp%s\n", diag_visible(shown, sizeof shown, file), net->n_elements,
	        net->n_elements == 1 ? "" : "s", net->n_connections, net->n_connections == 1 ? "" : "s",
	        net->n_clamps, net->n_clamps == 1 ? "" : "s");
	for (int i = 0; i < net->n_params; i++) {
		const Param *p = &net->params[i];
		char buf[64];
		const char *si = units_si_text(p->value.dim[0], buf, sizeof buf);   /* "": dimensionless */
		const char *unit = p->unit ? p->unit : si ? si : "(SI)";
		if (!value_is_scalar(&p->value))
			continue;
		fprintf(fp, "param  %s = %.10g%s%s", p->name, p->value.v[0] / p->unit_scale, *unit ? " " : "", unit);
		if (p->range != PR_NONE)
			fprintf(fp, "%s%s %s[%.10g, %.10g]%s%s%s\n", p->fixed ? " (" : " ",
			        p->range == PR_VARYING ? "varying" : "uncertain",
			        p->range == PR_PERCENT ? arena_printf(arena, "%g %% ", p->percent) : "", p->lo / p->unit_scale,
			        p->hi / p->unit_scale, *unit ? " " : "", unit,
			        !p->fixed ? "" : p->fixed == 2 ? ", fixed at its nominal value by --nominal)" : ", fixed by --param)");
		else
			fputc('\n', fp);
	}
	if (net->n_uncertain)
		fprintf(fp, "%d uncertain param%s: 'portnet worst' analyses the ranges, other commands the nominal model\n",
		        net->n_uncertain, net->n_uncertain == 1 ? "" : "s");
	for (int i = 0; i < net->n_elements; i++)
		print_element(fp, &net->elements[i]);
	for (int i = 0; i < net->n_connections; i++)
		fprintf(fp, "connect %s -- %s\n", port_text(arena, net, net->connections[i].a),
		        port_text(arena, net, net->connections[i].b));
	for (int i = 0; i < net->n_clamps; i++)
		fprintf(fp, "clamp  %s\n", port_text(arena, net, net->clamps[i].at));
	print_signals(fp, arena, net);
	print_totals(fp, net);
}

int cli_check(const Options *opt, Arena *arena, Diag *diag)
{
	if (opt->dump && strcmp(opt->dump, "resolved")) {
		diag_line(stderr, "portnet: unknown --dump stage '%s' (known: resolved)", opt->dump);
		return EXIT_USAGE;
	}
	Netlist net;
	diag->uses_ranges = 1;   /* it prints them */
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	Causality causality;   /* everything short of numbers (the resolver read the analysis blocks) */
	if (compile_check(arena, diag, &net, &causality))
		return EXIT_MODEL;
	OutFile out;
	if (outfile_open(&out, opt->output))
		return EXIT_MODEL;
	if (opt->dump)
		cli_dump_resolved(out.fp, arena, &net, opt->file);
	else
		print_inventory(out.fp, arena, &net, opt->file);
	return outfile_commit(&out) ? EXIT_MODEL : 0;
}

/* ---- info ----------------------------------------------------------------------------- */
static void json_list(FILE *fp, const char *key, const char *const *items, int n, int last)
{
	fprintf(fp, "  \"%s\": [", key);
	for (int i = 0; i < n; i++) {
		fputs(i ? ", " : "", fp);
		escape_json(fp, items[i]);
	}
	fprintf(fp, "]%s\n", last ? "" : ",");
}

static void print_info_json_body(FILE *fp, const Model *m)
{
	fprintf(fp, "  \"nx\": %d, \"nu\": %d, \"ny\": %d,\n", m->sys.nx, m->sys.nu, m->sys.ny);
	json_list(fp, "states", m->state_names, m->sys.nx, 0);
	json_list(fp, "inputs", m->input_names, m->sys.nu, 0);
	json_list(fp, "outputs", m->output_names, m->sys.ny, 0);
	json_list(fp, "removed_states", m->removed, m->n_removed_states, 0);
	fprintf(fp, "  \"smallest_inversion_rcond\": %.6e,\n", m->wellposed_rcond);
	fprintf(fp, "  \"structural_zeros\": %d,\n", m->n_structural_zeros);
	json_list(fp, "exported_ports", m->exported, m->n_exported, 0);
	json_list(fp, "forms", m->forms, m->n_forms, 1);
	fprintf(fp, "}\n");
}

/* The axes a wheel's disturbance channels act along (eq. 17), global: they turn with the
 * instance (e1 = R x for a module's wheel about z), so a rotated module's inputs do too. */
static void print_wheel_axes(FILE *fp, const Netlist *net)
{
	int any = 0;
	for (int i = 0; i < net->n_elements; i++) {
		const Element *e = &net->elements[i];
		if (e->kind != EL_FLYWHEEL)
			continue;
		if (!any++)
			fprintf(fp, "wheel axes (global; the disturbance [dFx dFy dFz dTx dTy] acts along e1, e2, spin):\n");
		fprintf(fp, "  %s: e1 (%.6g, %.6g, %.6g), e2 (%.6g, %.6g, %.6g), spin (%.6g, %.6g, %.6g)\n", e->path, e->e1[0],
		        e->e1[1], e->e1[2], e->e2[0], e->e2[1], e->e2[2], e->axis[0], e->axis[1], e->axis[2]);
	}
}

static void print_info_json(FILE *fp, const Model *m)
{
	fprintf(fp, "{\n");
	print_info_json_body(fp, m);
}

static void print_info_text(FILE *fp, const Model *m, const Netlist *net, const char *file)
{
	char shown[1024];
	fprintf(fp, "%s: %d states, %d inputs, %d outputs\n", diag_visible(shown, sizeof shown, file), m->sys.nx,
	        m->sys.nu, m->sys.ny);
	fprintf(fp, "element forms:\n");
	for (int i = 0; i < m->n_forms; i++)
		fprintf(fp, "  %s\n", m->forms[i]);
	print_wheel_axes(fp, net);
	fprintf(fp, "algebraic loops closed by channel inversion: smallest rcond %.2e\n", m->wellposed_rcond);
	if (m->n_exported) {
		fprintf(fp, "module instances, as super-elements (exported ports):\n");
		for (int i = 0; i < m->n_exported; i++)
			fprintf(fp, "  %s\n", m->exported[i]);
	}
	if (m->n_removed_states) {
		fprintf(fp, "removed %d unobservable states (free spring DOFs: a Jordan block at 0 that no output sees):\n",
		        m->n_removed_states);
		for (int i = 0; i < m->n_removed_states; i++)
			fprintf(fp, "  %s\n", m->removed[i]);
	}
	if (m->n_structural_zeros)
		fprintf(fp, "structural zeros: up to %d eigenvalues at 0 (2 per flywheel, 1 per spring DOF with damping and no stiffness, each block's poles at 0); modes reads them as 0 where each is within its error bound\n",
		        m->n_structural_zeros);
	fprintf(fp, "states:\n");
	for (int i = 0; i < m->sys.nx; i++)
		fprintf(fp, "  %4d %s\n", i + 1, m->state_names[i]);
	fprintf(fp, "inputs:\n");
	for (int i = 0; i < m->sys.nu; i++)
		fprintf(fp, "  %4d %s\n", i + 1, m->input_names[i]);
	fprintf(fp, "outputs:\n");
	for (int i = 0; i < m->sys.ny; i++)
		fprintf(fp, "  %4d %s\n", i + 1, m->output_names[i]);
}

/* The block structure of the linear-fractional representation (docs/ROBUST.md). */
static void print_lfr_text(FILE *fp, Arena *arena, const Netlist *net, const Lfr *l)
{
	fprintf(fp, "uncertain params: the linear-fractional representation (docs/ROBUST.md), delta in [-1, 1] each:\n");
	fprintf(fp, "  %-14s %-10s %-34s %-14s %s\n", "param", "kind", "range", "nominal", "repetitions (as assembled -> reduced)");
	for (int b = 0; b < l->n_blocks; b++) {
		const LfrBlock *k = &l->blocks[b];
		const Param *p = &net->params[k->param];
		char buf[64];
		const char *si = units_si_text(p->value.dim[0], buf, sizeof buf);
		const char *unit = p->unit ? p->unit : si ? si : "";
		fprintf(fp, "  %-14s %-10s %-34s %-14s %d -> %d\n", k->name, k->varying ? "varying" : "uncertain",
		        arena_printf(arena, "[%.6g, %.6g]%s%s", k->lo / p->unit_scale, k->hi / p->unit_scale, *unit ? " " : "", unit),
		        arena_printf(arena, "%.6g", k->nominal / p->unit_scale), k->rep_before, k->rep);
	}
	int before = 0;
	for (int b = 0; b < l->n_blocks; b++)
		before += l->blocks[b].rep_before;
	fprintf(fp, "  Delta: %d channels (%d as assembled; reduction tolerance %.0e); M(s): %d states, %d + %d inputs, %d + %d outputs\n",
	        l->nd, before, l->reduce_tol, l->sys.nx, l->nd, l->sys.nu - l->nd, l->nd, l->sys.ny - l->nd);
}

static void print_lfr_json(FILE *fp, const Lfr *l)
{
	fprintf(fp, "{\n  \"uncertain\": [");
	for (int b = 0; b < l->n_blocks; b++) {
		const LfrBlock *k = &l->blocks[b];
		fprintf(fp, "%s\n    {\"name\": ", b ? "," : "");
		escape_json(fp, k->name);
		fprintf(fp, ", \"kind\": \"%s\", \"lo\": %.17g, \"hi\": %.17g, \"nominal\": %.17g, \"repetitions_assembled\": %d, "
		        "\"repetitions\": %d}", k->varying ? "varying" : "uncertain", k->lo, k->hi, k->nominal, k->rep_before, k->rep);
	}
	fprintf(fp, "\n  ],\n  \"delta_channels\": %d,\n", l->nd);
}

int cli_info(const Options *opt, Arena *arena, Diag *diag)
{
	Model model = {0};
	Netlist net;
	Lfr lfr = {0};
	int uncertain = 0;
	diag->uses_ranges = 1;   /* it prints them, and their representation */
	if (resolve_file(arena, diag, opt->file, opt->overrides, opt->n_overrides, &net))
		return EXIT_MODEL;
	if (net.n_uncertain) {
		if (lfr_build(arena, diag, opt->file, opt->overrides, opt->n_overrides, &lfr))
			return EXIT_MODEL;
		model = lfr.model;
		uncertain = 1;
	} else if (compile_netlist(arena, diag, &net, &model)) {
		return EXIT_MODEL;
	}
	OutFile out;
	int status = outfile_open(&out, opt->output);
	if (!status) {
		if (opt->json && uncertain) {   /* the same object, with the uncertain params first */
			print_lfr_json(out.fp, &lfr);
			print_info_json_body(out.fp, &model);
		} else if (opt->json) {
			print_info_json(out.fp, &model);
		} else {
			print_info_text(out.fp, &model, &net, opt->file);
			if (uncertain)
				print_lfr_text(out.fp, arena, &net, &lfr);
		}
		status = outfile_commit(&out);
	}
	if (uncertain)
		lfr_free(&lfr);
	else
		model_free(&model);
	return status ? EXIT_MODEL : 0;
}
