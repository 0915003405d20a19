/* causality.h — which side of every connection drives the acceleration.
 *
 * Like causality assignment in bond graphs: a massless spring takes accelerations at both
 * ports; a rigid element (body, flywheel, appendage) takes an acceleration at one port at
 * most (its parent) and wrenches at the others. Rigid elements joined directly form a rigid
 * cluster, a tree: clamped at one port (the clamp drives it) or, unclamped, rooted at its
 * heaviest element, which is free-free. Every refusal names the elements and ports. */
#ifndef PORTNET_CAUSALITY_H
#define PORTNET_CAUSALITY_H

#include "netlist.h"

enum { LINK_NONE = -1, LINK_CLAMP = -2 };

typedef struct {
	int *port_offset;        /* per element: first index of its signal ports in role/link */
	unsigned char *role;     /* per signal port: ROLE_ACC or ROLE_WRENCH (elements.h) */
	int *link;               /* per signal port: the connected signal port, LINK_NONE, LINK_CLAMP */
	int *link_connection;    /* per signal port: index of the connection, -1 */
	int *cluster;            /* per element: rigid cluster id, -1 for springs */
	int n_clusters;
	int n_signal_ports;
} Causality;

/* Returns 0 when a consistent assignment exists; reports every conflict otherwise. */
int causality_assign(Arena *arena, Diag *diag, const Netlist *net, Causality *c);

#endif
