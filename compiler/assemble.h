/* assemble.h — one state-space model from the oriented netlist.
 *
 * assemble_model, the compiler's route, works bottom-up along each rigid cluster's tree: every
 * subtree collapses into a super-element in direct form at its parent port (W = D q'' + K),
 * the root's super-element is inverted at its CoM (or held by its clamp), and accelerations
 * and wrenches are then propagated down. Massless springs have no feed-through, so the only
 * algebraic loops are inside rigid clusters and this is exact; cost grows with the size of
 * the result, not with the cube of the signal count.
 * assemble_model_lft stacks every element in its causality form and closes one dense
 * linear-fractional interconnection (MODEL §5): the independent check used by the tests. */
#ifndef PORTNET_ASSEMBLE_H
#define PORTNET_ASSEMBLE_H

#include "causality.h"
#include "model.h"

int assemble_model(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, Model *model);
/* Channel names: "d.Fx", "Tm", "acc.rx", "F.Tz". */
const char *assemble_source_channel(Arena *arena, const char *group, const Source *src, int ch);
const char *assemble_probe_channel(Arena *arena, const char *group, const Probe *pr, int ch);

/* Every input's load acts on an element that can take one (a body or a flywheel): the part of
 * assembly that needs no numbers, run by `portnet check` too. Returns 0 or -1. */
int assemble_check_sources(Diag *diag, const Netlist *net);

int assemble_model_lft(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, Model *model);

#endif
