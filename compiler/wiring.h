/* wiring.h — does the resolved netlist hang together? Static checks on the whole netlist,
 * after resolution and before causality (wiring.c):
 *
 *   - mechanical components (elements joined by connections; every clamp joins the ground):
 *     one is the model; every other must hold a part declared `free PART;`, or it is refused,
 *     naming its parts (at the `mate` that placed it, with the missing `connect` line);
 *   - a `mate` whose two ports are not connected to each other: refused when that leaves the
 *     instance apart from its target (above), a warning when it hangs on by another path;
 *   - a port an instance exports and nothing uses (connects, clamps, loads, reads or mates):
 *     a warning;
 *   - a `free` part that is connected to the rest anyway: a warning (the keyword says nothing).
 *
 * Diagnostics go to diag; the arena holds scratch arrays. */
#ifndef PORTNET_WIRING_H
#define PORTNET_WIRING_H

#include "arena.h"
#include "diag.h"
#include "netlist.h"

/* Returns 0 when the netlist hangs together (warnings allowed), -1 after an error. */
int wiring_check(Arena *arena, Diag *diag, const Netlist *net);

#endif
