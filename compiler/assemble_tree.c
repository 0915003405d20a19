/* assemble_tree.c — the compiler's assembly route (see assemble.h).
 *
 * Every rigid element is built in direct form at its parent port a (the root of a cluster at
 * its CoM, or at its clamp): its wrench there is W_a = D_aa q''_a + C_a x + sum_c D_ac W_c and
 * its other ports move with it, q''_c = D_ca q''_a. A child subtree hanging at port c is a
 * super-element W = Dsub q'' + K, so, bottom-up,
 *   Dsub_e = D_aa - sum_children D_ac Dsub_child D_ca,   K_e = C_a x + sum D_ac (W_c known or -K_child).
 * At an unclamped root the super-element's channel is inverted: q''_a = Dsub^-1 (W_a - K).
 * Top-down, accelerations then wrenches of every port follow. Each port signal is kept as a
 * sparse affine form over [states; inputs]; the closed-loop matrices are gathered from them. */
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "assemble_internal.h"

typedef struct {          /* 6 rows: signal = sum_j coef[r * n + j] * v[cols[j]], v = [x; w] */
	int n;
	int *cols;
	double *coef;
} Form;

typedef struct {          /* dense scratch over all columns, touched columns listed */
	double *val;          /* val[col * 6 + r] */
	int *pos;             /* col -> slot in touched, -1 */
	int *touched;
	int n;
} Acc;

typedef struct {
	AsmCommon *a;
	int ncols;            /* nx + nw */
	int *owner;           /* per signal port: element */
	int *parent;          /* per element: its parent signal port (rigid), -1 */
	int *root;            /* per cluster: root element */
	double *dsub;         /* per element: 36, row-major */
	Form *k;              /* per element */
	Form *acc, *wrench;   /* per signal port: q'' and W (the wrench applied to the element) */
	Form *known;          /* per signal port: wrench from loads, springs or nothing */
	unsigned char *roles;
	double min_rcond;
	Acc acc_scratch;
} Tree;

static const Form empty_form = {0, NULL, NULL};

/* ---- affine forms ---------------------------------------------------------------------- */
static int acc_init(Acc *acc, int ncols)
{
	acc->val = calloc((size_t)ncols * 6 + 1, sizeof(double));
	acc->pos = malloc(sizeof(int) * ((size_t)ncols + 1));
	acc->touched = malloc(sizeof(int) * ((size_t)ncols + 1));
	acc->n = 0;
	if (!acc->val || !acc->pos || !acc->touched)
		return -1;
	for (int i = 0; i < ncols; i++)
		acc->pos[i] = -1;
	return 0;
}

static void acc_free(Acc *acc)
{
	free(acc->val);
	free(acc->pos);
	free(acc->touched);
}

static double *acc_column(Acc *acc, int col)
{
	if (acc->pos[col] < 0) {
		acc->pos[col] = acc->n;
		acc->touched[acc->n++] = col;
	}
	return acc->val + (size_t)col * 6;
}

/* acc += scale * M f (M 6x6 row-major; NULL is the identity). */
static void acc_add(Acc *acc, const double *M, double scale, const Form *f)
{
	for (int j = 0; j < f->n; j++) {
		double v[6], *out = acc_column(acc, f->cols[j]);
		for (int r = 0; r < 6; r++)
			v[r] = f->coef[r * f->n + j];
		for (int r = 0; r < 6; r++) {
			double s = v[r];
			if (M) {
				s = 0;
				for (int k = 0; k < 6; k++)
					s += M[r * 6 + k] * v[k];
			}
			out[r] += scale * s;
		}
	}
}

static Form acc_take(Acc *acc, Arena *arena)
{
	Form f = {acc->n, arena_alloc(arena, sizeof(int) * (size_t)(acc->n + 1)),
	          arena_alloc(arena, sizeof(double) * 6 * (size_t)(acc->n + 1))};
	for (int j = 0; j < acc->n; j++) {
		int col = acc->touched[j];
		f.cols[j] = col;
		for (int r = 0; r < 6; r++) {
			f.coef[r * f.n + j] = acc->val[(size_t)col * 6 + r];
			acc->val[(size_t)col * 6 + r] = 0;
		}
		acc->pos[col] = -1;
	}
	acc->n = 0;
	return f;
}

/* ---- element blocks --------------------------------------------------------------------- */
static int local_port(const Tree *t, int p) { return p - t->a->c->port_offset[t->owner[p]]; }

/* D block (output port r, input port c) of element e's model, 6x6 row-major. */
static void d_block(const Tree *t, int e, int r, int c, double out[36])
{
	const pn_ss *m = &t->a->models[e];
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++)
			out[i * 6 + j] = m->D[(size_t)(6 * c + j) * (size_t)m->ny + (size_t)(6 * r + i)];
}

/* C rows of port r of element e, as a form over e's states. */
static Form c_rows(Tree *t, int e, int r)
{
	const pn_ss *m = &t->a->models[e];
	Acc *acc = &t->acc_scratch;
	for (int j = 0; j < m->nx; j++) {
		double *out = acc_column(acc, t->a->state_offset[e] + j);
		for (int i = 0; i < 6; i++)
			out[i] += m->C[(size_t)j * (size_t)m->ny + (size_t)(6 * r + i)];
	}
	return acc_take(acc, t->a->arena);
}

static int is_child_link(const Tree *t, int p)
{
	int q = t->a->c->link[p];
	return q >= 0 && t->parent[t->owner[q]] == q && q != p;
}

static void load_into_known(void *ctx, int p, int input, const double *map, int channels)
{
	Tree *t = ctx;
	acc_add(&t->acc_scratch, NULL, 1, &t->known[p]);
	for (int ch = 0; ch < channels; ch++) {
		double *out = acc_column(&t->acc_scratch, t->a->nx + input + ch);
		for (int r = 0; r < 6; r++)
			out[r] += map[ch * 6 + r];
	}
	t->known[p] = acc_take(&t->acc_scratch, t->a->arena);
}

/* Wrench on the element at a port that is not a child link: minus the spring's output, the
 * loads of the top-level inputs, or nothing (a free port). */
static void known_wrenches(Tree *t)
{
	AsmCommon *a = t->a;
	const Netlist *net = a->net;
	for (int p = 0; p < a->c->n_signal_ports; p++) {
		int q = a->c->link[p];
		t->known[p] = empty_form;
		if (q >= 0 && net->elements[t->owner[q]].kind == EL_SPRING) {
			Form spring = c_rows(t, t->owner[q], local_port(t, q));
			acc_add(&t->acc_scratch, NULL, -1, &spring);
			t->known[p] = acc_take(&t->acc_scratch, a->arena);
		}
	}
	assemble_visit_loads(a, load_into_known, t);
}

/* ---- orientation --------------------------------------------------------------------------- */
/* Parent ports from the causality; each unclamped root takes its CoM (load port) as parent. */
static void choose_parents(Tree *t)
{
	AsmCommon *a = t->a;
	const Causality *c = a->c;
	const Netlist *net = a->net;
	memcpy(t->roles, c->role, (size_t)c->n_signal_ports);
	for (int e = 0; e < net->n_elements; e++) {
		t->parent[e] = -1;
		if (!element_is_rigid(&net->elements[e]))
			continue;
		for (int p = c->port_offset[e]; p < c->port_offset[e + 1]; p++)
			if (c->role[p] == ROLE_ACC)
				t->parent[e] = p;
		if (t->parent[e] < 0) {
			int p = element_has_load(&net->elements[e]) ? assemble_load_port(a, e) : c->port_offset[e];
			t->parent[e] = p;
			t->roles[p] = ROLE_ACC;
			t->root[c->cluster[e]] = e;
		} else if (c->link[t->parent[e]] == LINK_CLAMP) {
			t->root[c->cluster[e]] = e;
		}
	}
}

/* Elements of one cluster in pre-order from its root. */
static int cluster_order(Tree *t, int root, int *order)
{
	const Causality *c = t->a->c;
	int n = 0, done = 0;
	order[n++] = root;
	while (done < n) {
		int e = order[done++];
		for (int p = c->port_offset[e]; p < c->port_offset[e + 1]; p++)
			if (p != t->parent[e] && is_child_link(t, p))
				order[n++] = t->owner[c->link[p]];
	}
	return n;
}

/* ---- the two passes ------------------------------------------------------------------------- */
static void collapse(Tree *t, int e)
{
	const Causality *c = t->a->c;
	int a = local_port(t, t->parent[e]);
	double *dsub = t->dsub + 36 * (size_t)e;
	d_block(t, e, a, a, dsub);
	Form own = c_rows(t, e, a);
	acc_add(&t->acc_scratch, NULL, 1, &own);
	for (int p = c->port_offset[e]; p < c->port_offset[e + 1]; p++) {
		if (p == t->parent[e])
			continue;
		double dac[36], dca[36], tmp[36];
		int cp = local_port(t, p);
		d_block(t, e, a, cp, dac);
		if (!is_child_link(t, p)) {
			acc_add(&t->acc_scratch, dac, 1, &t->known[p]);
			continue;
		}
		int child = t->owner[c->link[p]];
		d_block(t, e, cp, a, dca);
		for (int i = 0; i < 6; i++)   /* dsub -= dac * dsub_child * dca */
			for (int j = 0; j < 6; j++) {
				double s = 0;
				for (int k = 0; k < 6; k++)
					s += t->dsub[36 * (size_t)child + i * 6 + k] * dca[k * 6 + j];
				tmp[i * 6 + j] = s;
			}
		for (int i = 0; i < 6; i++)
			for (int j = 0; j < 6; j++) {
				double s = 0;
				for (int k = 0; k < 6; k++)
					s += dac[i * 6 + k] * tmp[k * 6 + j];
				dsub[i * 6 + j] -= s;
			}
		acc_add(&t->acc_scratch, dac, -1, &t->k[child]);
	}
	t->k[e] = acc_take(&t->acc_scratch, t->a->arena);
}

/* q'' at an unclamped root's CoM: the super-element's channel inverted. */
static int invert_root(Tree *t, int e)
{
	double inv[36];
	int ipiv[6];
	memcpy(inv, t->dsub + 36 * (size_t)e, sizeof inv);
	double norm = 0, rcond = 0;
	for (int j = 0; j < 6; j++) {
		double s = 0;
		for (int i = 0; i < 6; i++)
			s += inv[i * 6 + j] < 0 ? -inv[i * 6 + j] : inv[i * 6 + j];
		norm = s > norm ? s : norm;
	}
	int info = LAPACKE_dgetrf(LAPACK_ROW_MAJOR, 6, 6, inv, 6, ipiv);
	if (info == 0)
		info = LAPACKE_dgecon(LAPACK_ROW_MAJOR, '1', 6, inv, 6, norm, &rcond);
	if (info != 0 || rcond < PN_RCOND_TOL) {
		const Element *el = &t->a->net->elements[e];
		diag_error(t->a->diag, &el->loc, "the rigid cluster rooted at %s '%s' has a singular mass matrix (rcond %.2e): its channel cannot be inverted",
		           el->kind_name, el->path, rcond);
		return -1;
	}
	LAPACKE_dgetri(LAPACK_ROW_MAJOR, 6, inv, 6, ipiv);
	t->min_rcond = rcond < t->min_rcond ? rcond : t->min_rcond;
	int p = t->parent[e];
	acc_add(&t->acc_scratch, inv, 1, &t->known[p]);
	acc_add(&t->acc_scratch, inv, -1, &t->k[e]);
	t->acc[p] = acc_take(&t->acc_scratch, t->a->arena);
	return 0;
}

static void propagate(Tree *t, int e)
{
	const Causality *c = t->a->c;
	int pa = t->parent[e], a = local_port(t, pa);
	double *dsub = t->dsub + 36 * (size_t)e;
	acc_add(&t->acc_scratch, dsub, 1, &t->acc[pa]);
	acc_add(&t->acc_scratch, NULL, 1, &t->k[e]);
	t->wrench[pa] = acc_take(&t->acc_scratch, t->a->arena);
	for (int p = c->port_offset[e]; p < c->port_offset[e + 1]; p++) {
		if (p == pa)
			continue;
		double dca[36];
		d_block(t, e, local_port(t, p), a, dca);
		Form own = c_rows(t, e, local_port(t, p));
		acc_add(&t->acc_scratch, dca, 1, &t->acc[pa]);
		acc_add(&t->acc_scratch, NULL, 1, &own);
		t->acc[p] = acc_take(&t->acc_scratch, t->a->arena);
		if (is_child_link(t, p))
			t->acc[c->link[p]] = t->acc[p];
		else
			t->wrench[p] = t->known[p];
	}
}

static int solve_clusters(Tree *t)
{
	AsmCommon *a = t->a;
	const Causality *c = a->c;
	int *order = arena_alloc(a->arena, sizeof(int) * (size_t)(a->net->n_elements + 1));
	for (int k = 0; k < c->n_clusters; k++) {
		int root = t->root[k], n = cluster_order(t, root, order);
		for (int i = n - 1; i >= 0; i--)
			collapse(t, order[i]);
		if (c->link[t->parent[root]] == LINK_CLAMP)
			t->acc[t->parent[root]] = empty_form;
		else if (invert_root(t, root))
			return -1;
		for (int i = 0; i < n; i++)
			propagate(t, order[i]);
	}
	for (int p = 0; p < c->n_signal_ports; p++)   /* child links: action and reaction */
		if (is_child_link(t, p) && p != t->parent[t->owner[p]]) {
			acc_add(&t->acc_scratch, NULL, -1, &t->wrench[c->link[p]]);
			t->wrench[p] = acc_take(&t->acc_scratch, a->arena);
		}
	for (int e = 0; e < a->net->n_elements; e++) {   /* springs: driven by their neighbours */
		if (a->net->elements[e].kind != EL_SPRING)
			continue;
		for (int p = c->port_offset[e]; p < c->port_offset[e + 1]; p++) {
			t->acc[p] = c->link[p] >= 0 ? t->acc[c->link[p]] : empty_form;
			t->wrench[p] = c_rows(t, e, local_port(t, p));
		}
	}
	return 0;
}

/* ---- gathering the model ---------------------------------------------------------------------- */
/* dst (rows x ncols, column-major, ld rows) [row0.., :] += scale * M f, M rows x 6 (col-major, ldm). */
static void scatter(double *A, double *B, int ld, int nx, int row0, const double *M, int rows, int ldm,
                    double scale, const Form *f)
{
	for (int j = 0; j < f->n; j++) {
		int col = f->cols[j];
		double *dst = col < nx ? A + (size_t)col * (size_t)ld : B + (size_t)(col - nx) * (size_t)ld;
		for (int i = 0; i < rows; i++) {
			double s = 0;
			for (int r = 0; r < 6; r++)
				s += (M ? M[(size_t)r * (size_t)ldm + (size_t)i] : (i == r)) * f->coef[r * f->n + j];
			dst[row0 + i] += scale * s;
		}
	}
}

static void gather(Tree *t)
{
	AsmCommon *a = t->a;
	const Causality *c = a->c;
	pn_ss *sys = &a->model->sys;
	for (int e = 0; e < a->net->n_elements; e++) {
		const pn_ss *m = &a->models[e];
		int x0 = a->state_offset[e];
		for (int j = 0; j < m->nx; j++)
			for (int i = 0; i < m->nx; i++)
				sys->A[(size_t)(x0 + j) * (size_t)a->nx + (size_t)(x0 + i)] += m->A[j * m->nx + i];
		for (int p = c->port_offset[e]; p < c->port_offset[e + 1] && m->nx; p++) {
			const Form *u = t->roles[p] == ROLE_ACC ? &t->acc[p] : &t->wrench[p];
			scatter(sys->A, sys->B, a->nx, a->nx, x0, m->B + (size_t)(6 * local_port(t, p)) * (size_t)m->nx,
			        m->nx, m->nx, 1, u);
		}
	}
	for (int o = 0; o < a->net->n_outputs; o++) {
		const Probe *pr = &a->net->probes[a->net->outputs[o].probe];
		int p = c->port_offset[pr->at.element] + pr->at.port;
		if (pr->quantity == OUT_ACC)
			scatter(sys->C, sys->D, a->nz, a->nx, 6 * o, NULL, 6, 0, 1, &t->acc[p]);
		else   /* the wrench the element applies through the port */
			scatter(sys->C, sys->D, a->nz, a->nx, 6 * o, NULL, 6, 0, -1, &t->wrench[p]);
	}
}

/* ---- descriptions for info ----------------------------------------------------------------------- */
static const char *port_label(const Element *e, int k) { return k < e->n_ports ? e->ports[k].name : "CoM"; }

static const char *describe(Tree *t, int e)
{
	AsmCommon *a = t->a;
	const Element *el = &a->net->elements[e];
	const Causality *c = a->c;
	if (el->kind == EL_SPRING)
		return arena_printf(a->arena, "%s: %s, free-free (eq. 10): accelerations in at %s and %s, wrenches out; %d of 6 DOFs elastic",
		                    el->path, el->kind_name, el->ports[0].name, el->ports[1].name, a->forms[e].n_kept);
	int pa = t->parent[e], k = c->cluster[e];
	const char *at = port_label(el, local_port(t, pa));
	if (t->root[k] != e)
		return arena_printf(a->arena, "%s: %s, direct model at parent port %s (acceleration in, wrench out)",
		                    el->path, el->kind_name, at);
	int n = 0;
	for (int i = 0; i < a->net->n_elements; i++)
		n += c->cluster[i] == k;
	if (c->link[pa] == LINK_CLAMP)
		return arena_printf(a->arena, "%s: %s, clamped at %s: direct model, the clamp takes the reaction (root of a rigid cluster of %d)",
		                    el->path, el->kind_name, at, n);
	return arena_printf(a->arena, "%s: %s, free-free: root of a rigid cluster of %d, its super-element's channel inverted at the %s",
	                    el->path, el->kind_name, n, at);
}

/* Each module instance's exported ports, with the causality its super-element got there. */
static void describe_exports(Tree *t)
{
	AsmCommon *a = t->a;
	const Netlist *net = a->net;
	Model *m = a->model;
	m->exported = arena_alloc(a->arena, sizeof(char *) * (size_t)(net->n_exports + 1));
	for (int i = 0; i < net->n_exports; i++) {
		const ExportedPort *x = &net->exports[i];
		const Element *el = &net->elements[x->ref.element];
		int p = a->c->port_offset[x->ref.element] + x->ref.port;
		m->exported[m->n_exported++] = arena_printf(a->arena, "%s = %s.%s: %s", x->path, el->path,
		                                            el->ports[x->ref.port].name,
		                                            t->roles[p] == ROLE_ACC ? "acceleration in, wrench out"
		                                                                    : "wrench in, acceleration out");
	}
}

static int run(Tree *t)
{
	AsmCommon *a = t->a;
	const Netlist *net = a->net;
	int ne = net->n_elements, np = a->c->n_signal_ports;
	t->owner = arena_alloc(a->arena, sizeof(int) * (size_t)(np + 1));
	for (int e = 0; e < ne; e++)
		for (int p = a->c->port_offset[e]; p < a->c->port_offset[e + 1]; p++)
			t->owner[p] = e;
	t->parent = arena_alloc(a->arena, sizeof(int) * (size_t)(ne + 1));
	t->root = arena_alloc(a->arena, sizeof(int) * (size_t)(a->c->n_clusters + 1));
	t->roles = arena_alloc(a->arena, (size_t)np + 1);
	t->dsub = arena_alloc(a->arena, sizeof(double) * 36 * (size_t)(ne + 1));
	t->k = arena_alloc(a->arena, sizeof(Form) * (size_t)(ne + 1));
	t->acc = arena_alloc(a->arena, sizeof(Form) * (size_t)(np + 1));
	t->wrench = arena_alloc(a->arena, sizeof(Form) * (size_t)(np + 1));
	t->known = arena_alloc(a->arena, sizeof(Form) * (size_t)(np + 1));
	t->min_rcond = 1;
	choose_parents(t);
	a->roles = t->roles;
	if (assemble_build_models(a))
		return -1;
	t->ncols = a->nx + a->nw;
	if (acc_init(&t->acc_scratch, t->ncols)) {
		diag_error(a->diag, NULL, "out of memory in the assembly");
		return -1;
	}
	known_wrenches(t);
	if (solve_clusters(t))
		return -1;
	if (pn_ss_create(&a->model->sys, a->nx, a->nw, a->nz)) {
		diag_error(a->diag, NULL, "out of memory for a model of %d states", a->nx);
		return -1;
	}
	gather(t);
	a->model->wellposed_rcond = t->min_rcond;
	a->descriptions = arena_alloc(a->arena, sizeof(char *) * (size_t)(ne + 1));
	for (int e = 0; e < ne; e++)
		a->descriptions[e] = describe(t, e);
	describe_exports(t);
	assemble_name_model(a);
	return 0;
}

int assemble_model(Arena *arena, Diag *diag, const Netlist *net, const Causality *c, Model *model)
{
	memset(model, 0, sizeof *model);
	AsmCommon a = {arena, diag, net, c, model, NULL, NULL, NULL, NULL, 0, 0, 0, NULL, NULL};
	Tree t = {0};
	t.a = &a;
	assemble_count_signals(&a);
	int status = assemble_check_sources(a.diag, net) || run(&t) ? -1 : 0;
	acc_free(&t.acc_scratch);
	assemble_free_models(&a);
	if (status)
		model_free(model);
	return status;
}
