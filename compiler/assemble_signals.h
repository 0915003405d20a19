/* assemble_signals.h — the model of a netlist with a signal side: the mechanism assembled as a plant,
 * closed with the control blocks through the wires (assemble_signals.c). */
#ifndef PORTNET_ASSEMBLE_SIGNALS_H
#define PORTNET_ASSEMBLE_SIGNALS_H

#include "causality.h"
#include "model.h"

int assemble_signals_close(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, Model *model);

#endif
