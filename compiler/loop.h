/* loop.h — the model of a netlist with a signal side: the mechanism assembled as a plant,
 * closed with the control blocks through the wires (loop.c). */
#ifndef PORTNET_LOOP_H
#define PORTNET_LOOP_H

#include "causality.h"
#include "compile.h"

int loop_close(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, Model *model);

#endif
