/* declare.h — element and frame declarations (declare.c), called by resolve.c for each
 * `KIND NAME { ... }` of a mechanical kind and each frame. Signal blocks are declared on the
 * signal side (declare_signals.h). */
#ifndef PORTNET_DECLARE_H
#define PORTNET_DECLARE_H

#include "scope.h"

/* An element declaration in scope s, appended to r->net and named in s (an element whose
 * declaration failed is named too, unusable, so that its uses raise no second error).
 * Returns 0 if valid. */
int declare_element(Resolver *r, Scope *s, const Stmt *st);
/* A frame declaration: its transform local -> global. */
int declare_frame(Resolver *r, Scope *s, const Block *b, Transform *out);
/* A rotation-matrix value, checked orthonormal and right-handed. */
int declare_rotation(Resolver *r, const Loc *loc, const Value *v, double R[9]);

#endif
