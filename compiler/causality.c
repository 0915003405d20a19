/* causality.c — see causality.h. */
#include "causality.h"

#include <string.h>

#include "elements.h"

typedef struct {
	Arena *arena;
	Diag *diag;
	const Netlist *net;
	Causality *c;
	int *owner;   /* per signal port: its element */
} Ctx;

static int sp(const Causality *c, PortRef p) { return c->port_offset[p.element] + p.port; }

static const char *port_name(Ctx *x, int signal_port)
{
	int e = x->owner[signal_port];
	const Element *el = &x->net->elements[e];
	int k = signal_port - x->c->port_offset[e];
	return arena_printf(x->arena, "%s.%s", el->path, k < el->n_ports ? el->ports[k].name : "load");
}

static void setup(Ctx *x)
{
	const Netlist *net = x->net;
	Causality *c = x->c;
	c->port_offset = arena_alloc(x->arena, sizeof(int) * (size_t)(net->n_elements + 1));
	int n = 0;
	for (int e = 0; e < net->n_elements; e++) {
		c->port_offset[e] = n;
		n += element_signal_ports(&net->elements[e]);
	}
	c->port_offset[net->n_elements] = n;
	c->n_signal_ports = n;
	c->role = arena_alloc(x->arena, (size_t)n + 1);
	c->link = arena_alloc(x->arena, sizeof(int) * (size_t)(n + 1));
	c->link_connection = arena_alloc(x->arena, sizeof(int) * (size_t)(n + 1));
	c->cluster = arena_alloc(x->arena, sizeof(int) * (size_t)(net->n_elements + 1));
	x->owner = arena_alloc(x->arena, sizeof(int) * (size_t)(n + 1));
	for (int e = 0; e < net->n_elements; e++)
		for (int k = c->port_offset[e]; k < c->port_offset[e + 1]; k++)
			x->owner[k] = e;
	for (int i = 0; i < n; i++) {
		c->link[i] = LINK_NONE;
		c->link_connection[i] = -1;
	}
}

/* A port connected more than once: one error at its second connection, with the others as
 * notes. A port joins two elements; more meet at one point through a body with a port each. */
static void report_connected_again(Ctx *x, int p, int second, const int *count)
{
	const Netlist *net = x->net;
	const Connection *cn = &net->connections[second];
	if (count[p] == 2)
		diag_error(x->diag, &cn->loc, "port '%s' is connected twice", port_name(x, p));
	else
		diag_error(x->diag, &cn->loc,
		           "port '%s' is connected %d times: a port joins two elements (to join more at one point, give a body a port for each)",
		           port_name(x, p), count[p]);
	diag_note(x->diag, &net->connections[x->c->link_connection[p]].loc, "first connected here");
	for (int i = second + 1; i < net->n_connections; i++)
		if (sp(x->c, net->connections[i].a) == p || sp(x->c, net->connections[i].b) == p)
			diag_note(x->diag, &net->connections[i].loc, "and here");
}

static int link_ports(Ctx *x)
{
	const Netlist *net = x->net;
	Causality *c = x->c;
	int status = 0;
	int *count = arena_alloc(x->arena, sizeof(int) * (size_t)(c->n_signal_ports + 1));
	unsigned char *reported = arena_alloc(x->arena, (size_t)c->n_signal_ports + 1);
	for (int i = 0; i < net->n_connections; i++) {
		count[sp(c, net->connections[i].a)]++;
		count[sp(c, net->connections[i].b)]++;
	}
	for (int i = 0; i < net->n_connections; i++) {
		const Connection *cn = &net->connections[i];
		int a = sp(c, cn->a), b = sp(c, cn->b);
		int ends[2] = {a, b};
		for (int k = 0; k < 2; k++) {
			int p = ends[k];
			if (c->link[p] == LINK_NONE)
				continue;
			if (!reported[p])
				report_connected_again(x, p, i, count);
			reported[p] = 1;
			status = -1;
		}
		if (status)
			continue;
		c->link[a] = b;
		c->link[b] = a;
		c->link_connection[a] = c->link_connection[b] = i;
	}
	for (int i = 0; i < net->n_clamps; i++) {
		int p = sp(c, net->clamps[i].at);
		if (c->link[p] != LINK_NONE) {
			if (c->link[p] == LINK_CLAMP) {
				diag_error(x->diag, &net->clamps[i].loc, "port '%s' is clamped twice", port_name(x, p));
				for (int k = 0; k < i; k++)
					if (sp(c, net->clamps[k].at) == p)
						diag_note(x->diag, &net->clamps[k].loc, "first clamped here");
			} else {
				diag_error(x->diag, &net->clamps[i].loc, "port '%s' is clamped and also connected", port_name(x, p));
				diag_note(x->diag, &net->connections[c->link_connection[p]].loc, "connected here");
			}
			status = -1;
			continue;
		}
		c->link[p] = LINK_CLAMP;
	}
	return status;
}

/* Springs take accelerations at both ends: a mass (or a clamp) must sit at each. */
static int check_springs(Ctx *x)
{
	const Netlist *net = x->net;
	Causality *c = x->c;
	int status = 0;
	for (int e = 0; e < net->n_elements; e++) {
		const Element *el = &net->elements[e];
		if (el->kind != EL_SPRING)
			continue;
		for (int k = 0; k < 2; k++) {
			int p = c->port_offset[e] + k, other = c->link[p];
			c->role[p] = ROLE_ACC;
			if (other == LINK_NONE) {
				diag_error(x->diag, &el->ports[k].loc,
				           "port '%s' of %s '%s' is not connected: a massless element needs a mass or a clamp at both ports",
				           el->ports[k].name, el->kind_name, el->path);
				status = -1;
			} else if (other >= 0 && net->elements[x->owner[other]].kind == EL_SPRING) {
				if (other < p)
					continue;   /* reported once */
				const Element *o = &net->elements[x->owner[other]];
				diag_error(x->diag, &net->connections[c->link_connection[p]].loc,
				           "two massless elements meet with no mass between them: %s '%s' and %s '%s' (%s -- %s)",
				           el->kind_name, el->path, o->kind_name, o->path, port_name(x, p), port_name(x, other));
				status = -1;
			} else if (other >= 0) {
				c->role[other] = ROLE_WRENCH;
			}
		}
	}
	return status;
}

static int find_root(int *parent, int i)
{
	while (parent[i] != i)
		i = parent[i] = parent[parent[i]];
	return i;
}

/* Rigid clusters by union-find over rigid-rigid connections; a connection joining two
 * elements already in one cluster closes a rigid loop. */
static int build_clusters(Ctx *x, int *uf)
{
	const Netlist *net = x->net;
	int status = 0;
	for (int e = 0; e < net->n_elements; e++)
		uf[e] = e;
	for (int i = 0; i < net->n_connections; i++) {
		const Connection *cn = &net->connections[i];
		const Element *a = &net->elements[cn->a.element], *b = &net->elements[cn->b.element];
		if (!element_is_rigid(a) || !element_is_rigid(b))
			continue;
		int ra = find_root(uf, cn->a.element), rb = find_root(uf, cn->b.element);
		if (ra == rb) {
			diag_error(x->diag, &cn->loc,
			           "closed rigid loop: %s '%s' and %s '%s' are already rigidly connected; a loop of rigid connections has no consistent causality (put a spring in it)",
			           a->kind_name, a->path, b->kind_name, b->path);
			status = -1;
			continue;
		}
		uf[ra] = rb;
	}
	return status;
}

/* A spring whose two ends are held by one rigid cluster (one body, rigidly joined bodies)
 * or by two clamps never deflects: no wrench, states nothing can excite or see. */
static int check_spring_ends(Ctx *x, int *uf)
{
	const Netlist *net = x->net;
	Causality *c = x->c;
	int status = 0;
	for (int e = 0; e < net->n_elements; e++) {
		const Element *el = &net->elements[e];
		if (el->kind != EL_SPRING)
			continue;
		int p = c->link[c->port_offset[e]], q = c->link[c->port_offset[e] + 1];
		if (p == LINK_CLAMP && q == LINK_CLAMP) {
			diag_error(x->diag, &el->loc, "%s '%s' is clamped at both ports: it can never deflect (clamp one side of it, connect the other to a mass)",
			           el->kind_name, el->path);
			status = -1;
		} else if (p >= 0 && q >= 0 && find_root(uf, x->owner[p]) == find_root(uf, x->owner[q])) {
			int same = x->owner[p] == x->owner[q];
			diag_error(x->diag, &el->loc, "%s '%s' joins '%s' and '%s', which are %s: it can never deflect (connect one side to another part)",
			           el->kind_name, el->path, port_name(x, p), port_name(x, q),
			           same ? "on one rigid element" : "rigidly connected");
			status = -1;
		}
	}
	return status;
}

/* Orients one cluster's tree away from its root: each child takes the acceleration at the
 * port facing its parent. */
static void orient_from(Ctx *x, int root, int root_clamp_port)
{
	Causality *c = x->c;
	const Netlist *net = x->net;
	int *stack = arena_alloc(x->arena, sizeof(int) * (size_t)(net->n_elements + 1));
	int top = 0;
	stack[top++] = root;
	if (root_clamp_port >= 0)
		c->role[root_clamp_port] = ROLE_ACC;
	while (top) {
		int e = stack[--top];
		for (int p = c->port_offset[e]; p < c->port_offset[e + 1]; p++) {
			int other = c->link[p];
			if (other < 0 || c->role[p] == ROLE_ACC)
				continue;
			int child = x->owner[other];
			if (!element_is_rigid(&net->elements[child]) || c->role[other] == ROLE_ACC)
				continue;
			c->role[other] = ROLE_ACC;   /* p keeps ROLE_WRENCH: it gives the acceleration */
			stack[top++] = child;
		}
	}
}

static const Loc *clamp_loc(Ctx *x, int signal_port)
{
	for (int i = 0; i < x->net->n_clamps; i++)
		if (sp(x->c, x->net->clamps[i].at) == signal_port)
			return &x->net->clamps[i].loc;
	return NULL;
}

static int assign_clusters(Ctx *x, int *uf)
{
	const Netlist *net = x->net;
	Causality *c = x->c;
	int status = 0;
	int *root = arena_alloc(x->arena, sizeof(int) * (size_t)(net->n_elements + 1));
	int *clamp_port = arena_alloc(x->arena, sizeof(int) * (size_t)(net->n_elements + 1));
	for (int e = 0; e < net->n_elements; e++) {
		root[e] = -1;
		clamp_port[e] = -1;
		c->cluster[e] = -1;
	}
	for (int e = 0; e < net->n_elements; e++) {
		if (!element_is_rigid(&net->elements[e]))
			continue;
		int r = find_root(uf, e);
		if (c->cluster[r] < 0)
			c->cluster[r] = c->n_clusters++;
		c->cluster[e] = c->cluster[r];
		for (int p = c->port_offset[e]; p < c->port_offset[e + 1]; p++) {
			if (c->link[p] != LINK_CLAMP)
				continue;
			if (clamp_port[r] >= 0) {
				diag_error(x->diag, clamp_loc(x, p),
				           "rigid body driven by accelerations at two ports: '%s' and '%s' are both clamped and rigidly connected",
				           port_name(x, clamp_port[r]), port_name(x, p));
				diag_note(x->diag, clamp_loc(x, clamp_port[r]), "the other clamp");
				status = -1;
				continue;
			}
			clamp_port[r] = p;
			root[r] = e;
		}
		if (clamp_port[r] < 0 && (root[r] < 0 || net->elements[e].mass > net->elements[root[r]].mass))
			root[r] = e;
	}
	for (int e = 0; e < net->n_elements; e++)
		if (element_is_rigid(&net->elements[e]) && find_root(uf, e) == e)
			orient_from(x, root[e], clamp_port[e]);
	return status;
}

int causality_assign(Arena *arena, Diag *diag, const Netlist *net, Causality *c)
{
	memset(c, 0, sizeof *c);
	Ctx x = {arena, diag, net, c, NULL};
	setup(&x);
	if (link_ports(&x))
		return -1;
	int status = check_springs(&x);
	int *uf = arena_alloc(arena, sizeof(int) * (size_t)(net->n_elements + 1));
	status |= build_clusters(&x, uf);
	if (status || check_spring_ends(&x, uf))
		return -1;
	return assign_clusters(&x, uf);
}
