/* resolve_share.h — several connections at one port of a rigid element (resolve_share.c),
 * run by resolve_file once every statement is resolved. */
#ifndef PORTNET_RESOLVE_SHARE_H
#define PORTNET_RESOLVE_SHARE_H

#include "scope.h"

/* A port of a body or a flywheel imposes its motion on what is joined there and sums the
 * wrenches it gets back, so any number of connections (and a clamp) may meet at it: each
 * use after the first gets a port of its own at the same point, with the same name
 * (Port.shares), so that every later pass sees one connection per port. A spring's port
 * takes its motion from one element and an appendage is cantilevered on one: a second use
 * there is refused, every use named. So is reading the wrench through a shared port, which
 * no longer names one connection (CLAMP.wrench follows its clamp). Returns 0 or -1. */
int resolve_share_ports(Resolver *r);

#endif
