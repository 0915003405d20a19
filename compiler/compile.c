/* compile.c — the pipeline in one call: parse -> resolve -> wiring -> causality -> assemble.
 * The driver: it calls the passes, none of them calls it. */
#include "compile.h"

#include <string.h>

#include "assemble.h"
#include "causality.h"
#include "assemble_signals.h"
#include "finite.h"
#include "scales.h"
#include "wiring.h"

int compile_check(Arena *arena, Diag *diag, const Netlist *net, Causality *causality)
{
	if (finite_netlist(diag, net) || (wiring_check(arena, diag, net) | scales_check(diag, net)))
		return -1;
	if (causality_assign(arena, diag, net, causality))
		return -1;
	return assemble_check_sources(diag, net);
}

int compile_netlist(Arena *arena, Diag *diag, const Netlist *net, Model *model)
{
	Causality causality;
	if (compile_check(arena, diag, net, &causality))
		return -1;
	int status = net->n_blocks || net->n_wires ? assemble_signals_close(arena, diag, net, &causality, model)
	                                           : assemble_model(arena, diag, net, &causality, model);
	if (status == 0 && finite_model(diag, net, model)) {   /* nothing non-finite leaves */
		model_free(model);
		return -1;
	}
	return status;
}

int compile_file(Arena *arena, Diag *diag, const char *path, const ParamOverride *overrides,
                 int n_overrides, Model *model)
{
	memset(model, 0, sizeof *model);
	Netlist net;
	if (resolve_file(arena, diag, path, overrides, n_overrides, &net))
		return -1;
	return compile_netlist(arena, diag, &net, model);
}
