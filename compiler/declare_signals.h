/* declare_signals.h — the signal side of resolution (declare_signals.c): control block
 * declarations and the wires between blocks and the mechanism, called by resolve.c. */
#ifndef PORTNET_DECLARE_SIGNALS_H
#define PORTNET_DECLARE_SIGNALS_H

#include "scope.h"

/* 1 when keyword names a control block kind (gain, integrator, pd, ss, tf, rpe_filter, sum). */
int declare_signals_is_block(const char *keyword);
/* A control block declaration, appended to r->net and named in s. Returns 0 ok, -1 error. */
int declare_signals_block(Resolver *r, Scope *s, const Stmt *st);
/* wire FROM -> TO;  appended to r->net. Returns 0 ok, -1 error. */
int declare_signals_wire(Resolver *r, Scope *s, const Stmt *st);

#endif
