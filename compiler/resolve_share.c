/* resolve_share.c — see resolve_share.h. */
#include "resolve_share.h"

#include <string.h>

typedef struct {
	Resolver *r;
	int *offset;          /* per element: its first port in uses[] */
	int *uses;            /* per port: connections and clamps there so far */
	int *clamped;         /* per port: a clamp there (its index + 1) */
} Share;

static int shareable(const Element *e) { return e->kind == EL_BODY || e->kind == EL_FLYWHEEL; }

/* A new port of e at port k's point, named like it. */
static int repeat_port(Share *sh, Element *e, int k)
{
	Port *ports = arena_alloc(sh->r->arena, sizeof *ports * (size_t)(e->n_ports + 1));
	memcpy(ports, e->ports, sizeof *ports * (size_t)e->n_ports);
	ports[e->n_ports] = e->ports[k];
	ports[e->n_ports].shares = k + 1;
	e->ports = ports;
	return e->n_ports++;
}

/* The connections and clamps at port p, noted (but the one at skip), and counted. */
static int note_uses(Share *sh, PortRef p, const Loc *skip, int note)
{
	const Netlist *net = sh->r->net;
	int n = 0;
	for (int i = 0; i < net->n_connections; i++) {
		const Connection *c = &net->connections[i];
		if ((c->a.element == p.element && c->a.port == p.port) || (c->b.element == p.element && c->b.port == p.port)) {
			n++;
			if (note && &c->loc != skip)
				diag_note(sh->r->diag, &c->loc, "connected here");
		}
	}
	for (int i = 0; i < net->n_clamps; i++)
		if (net->clamps[i].at.element == p.element && net->clamps[i].at.port == p.port) {
			n++;
			if (note && &net->clamps[i].loc != skip)
				diag_note(sh->r->diag, &net->clamps[i].loc, "clamped here");
		}
	return n;
}

/* The second use of a port that cannot be shared: reported once, with every use. */
static int refuse(Share *sh, PortRef p, const Loc *loc)
{
	const Element *e = &sh->r->net->elements[p.element];
	const char *port = e->ports[p.port].name;
	int n = note_uses(sh, p, loc, 0);
	const char *times = n == 2 ? "twice" : arena_printf(sh->r->arena, "%d times", n);
	if (e->kind == EL_SPRING)
		diag_error(sh->r->diag, loc, "port '%s.%s' is used %s: a %s's port takes its motion from one element "
		           "(join the others to that element, or give it a port for each)", e->path, port, times, e->kind_name);
	else
		diag_error(sh->r->diag, loc, "port '%s.%s' is used %s: an appendage is cantilevered at its root on one element",
		           e->path, port, times);
	note_uses(sh, p, loc, 1);
	return -1;
}

/* One more use of port *p (a connection's end, or a clamp): a port of its own after the
 * first on a body or a flywheel. Two clamps at one port stay for causality to refuse. */
static int use(Share *sh, PortRef *p, const Loc *loc, int clamp)
{
	Element *e = &sh->r->net->elements[p->element];
	int at = sh->offset[p->element] + p->port;
	if (clamp && sh->clamped[at]) {   /* with the first clamp: causality refuses the pair */
		*p = sh->r->net->clamps[sh->clamped[at] - 1].at;
		return 0;
	}
	if (clamp)
		sh->clamped[at] = clamp;
	if (sh->uses[at]++ == 0)
		return 0;
	if (!shareable(e))
		return sh->uses[at] == 2 ? refuse(sh, *p, loc) : -1;
	p->port = repeat_port(sh, e, p->port);
	return 0;
}

/* E.P.wrench through a shared port no longer names one connection. */
static int check_probes(Share *sh)
{
	const Netlist *net = sh->r->net;
	int status = 0;
	for (int i = 0; i < net->n_probes; i++) {
		Probe *pr = &net->probes[i];
		if (pr->quantity != OUT_WRENCH)
			continue;
		if (pr->clamp) {
			pr->at = net->clamps[pr->clamp - 1].at;
			continue;
		}
		const Element *e = &net->elements[pr->at.element];
		if (sh->uses[sh->offset[pr->at.element] + pr->at.port] < 2)
			continue;
		diag_error(sh->r->diag, &pr->loc, "'%s' is ambiguous: %d connections meet at port '%s.%s'; read the wrench at the other end of one of them",
		           pr->path, sh->uses[sh->offset[pr->at.element] + pr->at.port], e->path, e->ports[pr->at.port].name);
		status = -1;
	}
	return status;
}

int resolve_share_ports(Resolver *r)
{
	Netlist *net = r->net;
	Share sh = {r, NULL, NULL, NULL};
	sh.offset = arena_alloc(r->arena, sizeof(int) * (size_t)(net->n_elements + 1));
	int ports = 0;
	for (int e = 0; e < net->n_elements; e++) {
		sh.offset[e] = ports;
		ports += net->elements[e].n_ports;
	}
	sh.uses = arena_alloc(r->arena, sizeof(int) * (size_t)(ports + 1));
	sh.clamped = arena_alloc(r->arena, sizeof(int) * (size_t)(ports + 1));
	int status = 0;
	for (int i = 0; i < net->n_connections; i++) {
		Connection *c = &net->connections[i];
		status |= use(&sh, &c->a, &c->loc, 0) | use(&sh, &c->b, &c->loc, 0);
	}
	for (int i = 0; i < net->n_clamps; i++)
		status |= use(&sh, &net->clamps[i].at, &net->clamps[i].loc, i + 1);
	return status | check_probes(&sh);
}
