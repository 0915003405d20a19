/* wiring.c — see wiring.h. */
#include "wiring.h"

#include <stdlib.h>
#include <string.h>

typedef struct {
	Arena *arena;
	Diag *diag;
	const Netlist *net;
	int ground;              /* the union-find node every clamp joins: index n_elements */
	int *parent;             /* union-find over the elements and the ground */
	int *free_part;          /* per element: a FreePart covering it, or -1 */
	int *port_offset;        /* per element: its first port in used[] */
	unsigned char *used;     /* per port: connected, clamped, loaded, read or mated */
	/* per union-find root: */
	int *first;              /* its first element, or -1 when the root heads no component */
	int *free_of;            /* a FreePart in it, or -1 */
	double *mass;            /* its rigid mass, kg */
	int n_components;
	const char **top;        /* per element: how component_names shows it (lazily) */
} Wiring;

static int find(int *parent, int i)
{
	while (parent[i] != i)
		i = parent[i] = parent[parent[i]];
	return i;
}

static void join(int *parent, int a, int b)
{
	parent[find(parent, a)] = find(parent, b);
}

static int covers(const FreePart *part, const Element *e, int index)
{
	if (!part->prefix)
		return part->element == index;
	return !strncmp(e->path, part->prefix, strlen(part->prefix));
}

/* A port made for a further connection at a rigid element's port (Port.shares) is that port. */
static PortRef own_port(const Netlist *net, PortRef p)
{
	int shares = net->elements[p.element].ports[p.port].shares;
	if (shares)
		p.port = shares - 1;
	return p;
}

static void mark(Wiring *w, PortRef p)
{
	p = own_port(w->net, p);
	w->used[w->port_offset[p.element] + p.port] = 1;
}

static void setup(Wiring *w)
{
	const Netlist *net = w->net;
	int n = net->n_elements;
	w->ground = n;
	w->parent = arena_alloc(w->arena, sizeof(int) * (size_t)(n + 2));
	w->free_part = arena_alloc(w->arena, sizeof(int) * (size_t)(n + 1));
	w->port_offset = arena_alloc(w->arena, sizeof(int) * (size_t)(n + 1));
	int ports = 0;
	for (int e = 0; e <= n; e++) {
		w->parent[e] = e;
		if (e == n)
			break;
		w->port_offset[e] = ports;
		ports += net->elements[e].n_ports;
		w->free_part[e] = -1;
		for (int f = net->n_free - 1; f >= 0; f--)
			if (covers(&net->free_parts[f], &net->elements[e], e))
				w->free_part[e] = f;
	}
	w->used = arena_alloc(w->arena, (size_t)ports + 1);
	for (int i = 0; i < net->n_connections; i++) {
		join(w->parent, net->connections[i].a.element, net->connections[i].b.element);
		mark(w, net->connections[i].a);
		mark(w, net->connections[i].b);
	}
	for (int i = 0; i < net->n_clamps; i++) {
		join(w->parent, net->clamps[i].at.element, w->ground);
		mark(w, net->clamps[i].at);
	}
	for (int i = 0; i < net->n_probes; i++)
		mark(w, net->probes[i].at);
	for (int i = 0; i < net->n_sources; i++)
		if (net->sources[i].kind == SRC_LOAD)
			mark(w, (PortRef){net->sources[i].element, net->sources[i].port});
	for (int i = 0; i < net->n_mates; i++) {
		mark(w, net->mates[i].own);
		mark(w, net->mates[i].onto);
	}
}

static int component(Wiring *w, int element) { return find(w->parent, element); }

static void summarise(Wiring *w)
{
	const Netlist *net = w->net;
	int n = net->n_elements;
	w->first = arena_alloc(w->arena, sizeof(int) * (size_t)(n + 2));
	w->free_of = arena_alloc(w->arena, sizeof(int) * (size_t)(n + 2));
	w->mass = arena_alloc(w->arena, sizeof(double) * (size_t)(n + 2));
	for (int i = 0; i <= n; i++)
		w->first[i] = w->free_of[i] = -1;
	for (int e = 0; e < n; e++) {
		int root = component(w, e);
		if (w->first[root] < 0) {
			w->first[root] = e;
			w->n_components++;
		}
		if (w->free_of[root] < 0)
			w->free_of[root] = w->free_part[e];
		if (element_is_rigid(&net->elements[e]))
			w->mass[root] += net->elements[e].mass;
	}
}

/* The first part of an element's path: the top-level instance or element it belongs to. */
static const char *top_part(Wiring *w, const Element *e)
{
	const char *dot = strchr(e->path, '.');
	return dot ? arena_strndup(w->arena, e->path, (size_t)(dot - e->path)) : e->path;
}

typedef struct {
	const char *name;
	int element;
} Named;

static int by_name(const void *a, const void *b)
{
	return strcmp(((const Named *)a)->name, ((const Named *)b)->name);
}

/* Each element's display name: its top-level part, or its own path where that part is
 * split over several components. Sorted once, so that big netlists stay n log n. */
static void name_elements(Wiring *w)
{
	int n = w->net->n_elements;
	w->top = arena_alloc(w->arena, sizeof(char *) * (size_t)(n + 1));
	Named *order = arena_alloc(w->arena, sizeof *order * (size_t)(n + 1));
	for (int e = 0; e < n; e++)
		order[e] = (Named){top_part(w, &w->net->elements[e]), e};
	qsort(order, (size_t)n, sizeof *order, by_name);
	for (int i = 0, j; i < n; i = j) {
		int split = 0;
		for (j = i; j < n && !strcmp(order[j].name, order[i].name); j++)
			split |= component(w, order[j].element) != component(w, order[i].element);
		for (int k = i; k < j; k++)
			w->top[order[k].element] = split ? w->net->elements[order[k].element].path : order[k].name;
	}
}

/* The parts of a component, "'rw'" or "'sc.hub', 'sc.antenna'": at most four, then a count. */
static const char *component_names(Wiring *w, int root)
{
	if (!w->top)
		name_elements(w);
	const char *text = "", *last = "";
	int shown = 0, more = 0;
	for (int e = 0; e < w->net->n_elements; e++) {
		if (component(w, e) != root || !strcmp(w->top[e], last))
			continue;
		last = w->top[e];   /* an instance's elements are contiguous: one name each */
		if (shown == 4) {
			more++;
			continue;
		}
		text = arena_printf(w->arena, "%s%s'%s'", text, shown ? ", " : "", w->top[e]);
		shown++;
	}
	return more ? arena_printf(w->arena, "%s and %d more", text, more) : text;
}

/* The model proper: the grounded component if it holds no free part, else the heaviest
 * component without a free part; -1 when every component has one. */
static int main_component(Wiring *w)
{
	int ground = component(w, w->ground), best = -1;
	if (w->first[ground] >= 0 && w->free_of[ground] < 0)
		return ground;
	for (int root = 0; root <= w->net->n_elements; root++)
		if (w->first[root] >= 0 && w->free_of[root] < 0 && (best < 0 || w->mass[root] > w->mass[best]))
			best = root;
	return best;
}

static int directly_connected(const Netlist *net, PortRef a, PortRef b)
{
	for (int i = 0; i < net->n_connections; i++) {
		Connection own = net->connections[i];
		const Connection *c = &own;
		own.a = own_port(net, own.a);
		own.b = own_port(net, own.b);
		if ((c->a.element == a.element && c->a.port == a.port && c->b.element == b.element && c->b.port == b.port) ||
		    (c->b.element == a.element && c->b.port == a.port && c->a.element == b.element && c->a.port == b.port))
			return 1;
	}
	return 0;
}

/* A component apart from the model, and no free part in it: said at the mate that put it
 * there if there is one, else at its first element. */
static void report_apart(Wiring *w, int root, int model)
{
	const Netlist *net = w->net;
	const char *parts = component_names(w, root), *rest = component_names(w, model);
	for (int i = 0; i < net->n_mates; i++) {
		const Mate *m = &net->mates[i];
		if (component(w, m->own.element) != root || component(w, m->onto.element) == root)
			continue;
		diag_error(w->diag, &m->loc, "instance '%s' is mated on '%s' but not connected to it: %s %s no mechanical path to %s",
		           m->instance, m->target, parts, strchr(parts, ',') ? "have" : "has", rest);
		diag_note(w->diag, &m->loc, "add 'connect %s -- %s;' (or 'free %s;' if it is meant to float free)",
		          m->port, m->target, m->instance);
		return;
	}
	const Element *e = &net->elements[w->first[root]];

	const Loc *loc = &e->loc;   /* the line the user wrote: the top-level instance, if any */
	for (int i = 0; i < net->n_top_instances; i++)
		if (!strncmp(e->path, net->top_instances[i].prefix, strlen(net->top_instances[i].prefix)))
			loc = &net->top_instances[i].loc;
	diag_error(w->diag, loc, "%s %s no mechanical path to the rest of the model (%s): connect %s, or declare 'free %s;' if %s meant to float free",
	           parts, strchr(parts, ',') ? "have" : "has", rest, strchr(parts, ',') ? "them" : "it",
	           w->top[w->first[root]], strchr(parts, ',') ? "they are" : "it is");
}

static int is_apart(Wiring *w, int model, int root)
{
	return model >= 0 && root != model && w->first[root] >= 0 && w->free_of[root] < 0;
}

/* A body without ports: nothing can connect, clamp, load or read it (a flywheel without
 * ports has one at its centre, an appendage or a spring needs theirs). */
static int check_portless(Wiring *w)
{
	int status = 0;
	for (int e = 0; e < w->net->n_elements; e++) {
		const Element *el = &w->net->elements[e];
		if (el->n_ports)
			continue;
		diag_error(w->diag, &el->loc, "%s '%s' has no ports: nothing can connect, clamp, load or read it (give it one: 'port P = com;')",
		           el->kind_name, el->path);
		status = -1;
	}
	return status;
}

static int check_components(Wiring *w, int model)
{
	int status = 0, reported = 0;
	for (int root = 0; root <= w->net->n_elements && reported < 20; root++)
		if (is_apart(w, model, root)) {
			report_apart(w, root, model);
			reported++;
			status = -1;
		}
	return status;
}

static void check_mates(Wiring *w, int model)
{
	const Netlist *net = w->net;
	for (int i = 0; i < net->n_mates; i++) {
		const Mate *m = &net->mates[i];
		int own = component(w, m->own.element), onto = component(w, m->onto.element);
		if (directly_connected(net, m->own, m->onto) || w->free_part[m->own.element] >= 0)
			continue;
		if (own != onto && (is_apart(w, model, own) || is_apart(w, model, onto)))
			continue;   /* refused above */
		diag_warning(w->diag, &m->loc, "instance '%s' is mated on '%s' but '%s' is not connected to it (the mate only places the instance)",
		             m->instance, m->target, m->port);
	}
}

static void check_exports(Wiring *w)
{
	const Netlist *net = w->net;
	for (int i = 0; i < net->n_exports; i++) {
		const ExportedPort *x = &net->exports[i];
		if (x->top_level || w->free_part[x->ref.element] >= 0 || w->used[w->port_offset[x->ref.element] + x->ref.port])
			continue;
		diag_warning(w->diag, &x->loc, "port '%s' is exported but never used: nothing connects, clamps, loads, reads or mates it",
		             x->path);
	}
}

static void check_free_parts(Wiring *w)
{
	const Netlist *net = w->net;
	if (w->n_components != 1)
		return;
	for (int f = 0; f < net->n_free; f++)
		diag_warning(w->diag, &net->free_parts[f].loc, "'%s' is declared free, but the model is all one piece: 'free' changes nothing",
		             net->free_parts[f].path);
}

int wiring_check(Arena *arena, Diag *diag, const Netlist *net)
{
	Wiring w = {0};
	w.arena = arena;
	w.diag = diag;
	w.net = net;
	setup(&w);
	if (check_portless(&w))
		return -1;
	summarise(&w);
	int model = main_component(&w);
	int status = check_components(&w, model);
	check_mates(&w, model);
	check_exports(&w);
	check_free_parts(&w);
	return status;
}
