/* lfr.c — the linear-fractional representation of a netlist with uncertain params (lfr.h,
 * docs/ROBUST.md): which dependences can be pulled out, and each element's model with its
 * delta channels.
 *
 * Why this is exact and not a fit. Every field carries the uncertain params it depends on and
 * whether affinely (eval.c). The element models of docs/MODEL.md are, in their direct form,
 * affine in the fields this file lets be uncertain: a body's and a flywheel's D in mass and
 * inertia (D_a = tau^T D_G tau, the geometry certain); a spring's C in its stiffness and damping
 * matrices; a flywheel's gyroscopic B in Jz Omega, affine in either of them while the other is
 * certain; an appendage's residual mass in its mass and inertia, and its modal part in each
 * mode's frequency or damping ratio once its states are (w eta, eta') instead of (eta, eta')
 * (then A = [0 w; -w -2 zeta w], C = -L^T [w, 2 zeta w]: a similarity, the transfer is the
 * same). So the direct model S(delta) of an element is S(0) + sum_i delta_i dS_i with
 * dS_i = S(delta = e_i) - S(0): two evaluations of an affine map give it exactly, up to the
 * rounding of the difference. Each dS_i = L_i R_i^T (an SVD; its rank is the element's
 * repetition of param i) becomes a delta channel: z = R^T [x; u], [x'; y] += L w, w = delta z.
 * The channel inversion that gives the element its causality form then acts on the augmented
 * model (the delta channels ride along as further inputs and outputs), and so does the
 * interconnection (lfr_assemble.c): both only re-read the same linear equations, so closing
 * w = Delta z afterwards gives the model compiled at delta. */
#include "lfr_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "compile.h"
#include "elements.h"

/* memcpy of n bytes that may be 0 (an array of size 0 may be NULL: pn_ss, no overrides) */
static void copy(void *dst, const void *src, size_t n)
{
	if (n)
		memcpy(dst, src, n);
}

static const double element_rank_tol = 1e-13;   /* of an element's dS_i, relative to its largest σ */
static const double reduce_rank_tol = 1e-11;    /* lfr_reduce.c's, relative to each block's largest σ */

double lfr_value(const LfrBlock *b, double delta) { return b->mid + b->half * delta; }
double lfr_delta(const LfrBlock *b, double value) { return (value - b->mid) / b->half; }

/* ---- which dependences can be pulled out ---------------------------------------------- */
static const char *names_of(Arena *arena, const Netlist *net, ValueDeps dep)
{
	const char *s = "";
	int n = 0;
	for (int i = 0; i < net->n_uncertain; i++)
		if (dep >> i & 1)
			s = arena_printf(arena, "%s%s'%s'", s, n++ ? ", " : "", net->params[net->uncertain[i]].name);
	return s;
}

static int is(const char *field, const char *name) { return !strcmp(field, name); }

static int mode_field(const char *field, const char *what, int *mode)
{
	char tail[32];
	return sscanf(field, "mode %d %31s", mode, tail) == 2 && !strcmp(tail, what);
}

/* The fields an element's direct model is affine in (see the top of this file). */
static int field_pullable(const Element *e, const char *field)
{
	int m;
	switch (e->kind) {
	case EL_BODY:
		return is(field, "mass") || is(field, "inertia");
	case EL_SPRING:
		return is(field, "stiffness") || is(field, "damping");
	case EL_FLYWHEEL:
		return is(field, "mass") || is(field, "Jr") || is(field, "Jz") || is(field, "speed");
	case EL_APPENDAGE:
		return is(field, "mass") || is(field, "inertia") || mode_field(field, "freq", &m) ||
		       mode_field(field, "damping", &m);
	}
	return 0;
}

static ValueDeps deps_of(const Element *e, const char *field)
{
	ValueDeps d = 0;
	for (int k = 0; k < e->n_deps; k++)
		if (is(e->deps[k].field, field))
			d |= e->deps[k].dep;
	return d;
}

/* Products of two uncertain fields: Jz Omega, zeta_j w_j. */
static int check_products(Arena *arena, Diag *diag, const Netlist *net, const Element *e)
{
	if (e->kind == EL_FLYWHEEL && deps_of(e, "Jz") && deps_of(e, "speed")) {
		diag_error(diag, &e->loc, "flywheel '%s': Jz (%s) and speed (%s) are both uncertain, and their product is the "
		           "gyroscopic term: the linear-fractional representation takes one of them uncertain, not both",
		           e->path, names_of(arena, net, deps_of(e, "Jz")), names_of(arena, net, deps_of(e, "speed")));
		return -1;
	}
	for (int m = 0; e->kind == EL_APPENDAGE && m < e->n_modes; m++) {
		ValueDeps f = deps_of(e, arena_printf(arena, "mode %d freq", m + 1)),   /* 1-based, as declare.c names them */
		          z = deps_of(e, arena_printf(arena, "mode %d damping", m + 1));
		if (f && z) {
			diag_error(diag, &e->modes[m].loc, "appendage '%s', mode %d: its frequency (%s) and damping (%s) are both "
			           "uncertain, and 2 zeta w is their product: take one of them uncertain", e->path, m + 1,
			           names_of(arena, net, f), names_of(arena, net, z));
			return -1;
		}
	}
	return 0;
}

static int check_element(Arena *arena, Diag *diag, const Netlist *net, const Element *e)
{
	int status = 0;
	for (int k = 0; k < e->n_deps; k++) {
		const FieldDeps *fd = &e->deps[k];
		if (fd->nonlin) {
			diag_error(diag, &fd->loc, "%s '%s': '%s' depends on %s other than affinely (a product of two uncertain "
			           "factors, a quotient, a power or a function of it): the linear-fractional representation "
			           "pulls out affine dependences only", e->kind_name, e->path, fd->field,
			           names_of(arena, net, fd->nonlin));
			status = -1;
		} else if (!field_pullable(e, fd->field)) {
			diag_error(diag, &fd->loc, "%s '%s': '%s' depends on %s: a %s cannot be uncertain (only masses, "
			           "inertias, stiffness and damping, mode frequencies and damping ratios, and the wheel speed)",
			           e->kind_name, e->path, fd->field, names_of(arena, net, fd->dep),
			           strncmp(fd->field, "port", 4) && !is(fd->field, "com") && !is(fd->field, "at") &&
			           !is(fd->field, "centre") ? "direction or participation factor" : "position");
			status = -1;
		}
	}
	return status ? -1 : check_products(arena, diag, net, e);
}

static int check_netlist(Arena *arena, Diag *diag, const Netlist *net)
{
	if (net->geometry_dep) {
		diag_error(diag, &net->geometry_loc, "this frame or placement depends on %s: geometric uncertainty is not "
		           "supported by the linear-fractional representation", names_of(arena, net, net->geometry_dep));
		return -1;
	}
	int status = 0;
	for (int b = 0; b < net->n_blocks; b++) {   /* lfr_signals.c closes the loop of certain blocks */
		const SignalBlock *k = &net->blocks[b];
		for (int f = 0; f < k->n_deps; f++) {
			diag_error(diag, &k->deps[f].loc, "%s block '%s': '%s' depends on %s: the linear-fractional representation "
			           "takes certain control blocks only (a controller designed on nominal values)",
			           k->kind_name, k->path, k->deps[f].field, names_of(arena, net, k->deps[f].dep));
			status = -1;
		}
	}
	for (int e = 0; e < net->n_elements; e++)
		status |= check_element(arena, diag, net, &net->elements[e]);
	return status;
}

/* ---- the netlist at a point of the box --------------------------------------------------- */
/* The user's overrides plus one per uncertain param of net0 at values[i] (SI). */
static int resolve_at(Arena *arena, Diag *diag, const char *file, const ParamOverride *ov, int n_ov,
                      const Netlist *net0, const double *values, Netlist *net)
{
	ParamOverride *all = arena_alloc(arena, sizeof *all * (size_t)(n_ov + net0->n_uncertain + 1));
	copy(all, ov, sizeof *all * (size_t)n_ov);
	for (int i = 0; i < net0->n_uncertain; i++) {
		const Param *p = &net0->params[net0->uncertain[i]];
		all[n_ov + i] = (ParamOverride){p->name, resolve_value_text(arena, p, values[i])};
	}
	return resolve_file(arena, diag, file, all, n_ov + net0->n_uncertain, net);
}

/* ---- element models ------------------------------------------------------------------------ */
/* States (w eta, eta') for every mode: the modal part becomes affine in each w (top of file). */
static void scale_appendage(const Element *e, pn_ss *s)
{
	int nm = e->n_modes, nx = s->nx;
	for (int m = 0; m < nm; m++) {
		double w = e->modes[m].omega;
		for (int j = 0; j < nx; j++) {
			s->A[(size_t)j * nx + m] *= w;          /* row m times w */
			s->A[(size_t)m * nx + j] /= w;          /* column m over w */
		}
		for (int j = 0; j < s->nu; j++)
			s->B[(size_t)j * nx + m] *= w;
		for (int i = 0; i < s->ny; i++)
			s->C[(size_t)m * s->ny + i] /= w;
	}
}

static int direct_model(const Element *e, const unsigned char *roles, pn_ss *s, int *invert_at)
{
	ElementForm form;
	int status = elements_direct_model(e, roles, s, &form, invert_at);
	if (!status && e->kind == EL_APPENDAGE)
		scale_appendage(e, s);
	return status;
}

/* S = [A B; C D], (nx + ny) x (nx + nu), column-major. */
static void pack(const pn_ss *s, double *S)
{
	int rows = s->nx + s->ny;
	for (int j = 0; j < s->nx + s->nu; j++)
		for (int i = 0; i < rows; i++) {
			double v;
			if (j < s->nx)
				v = i < s->nx ? s->A[(size_t)j * s->nx + i] : s->C[(size_t)j * s->ny + (i - s->nx)];
			else
				v = i < s->nx ? s->B[(size_t)(j - s->nx) * s->nx + i] : s->D[(size_t)(j - s->nx) * s->ny + (i - s->nx)];
			S[(size_t)j * rows + i] = v;
		}
}

typedef struct {           /* dS of one element for one block: L R^T, rank r */
	int r;
	double *L, *R;         /* rows x r and cols x r, column-major (malloc'ed) */
} Factor;

/* dS (rows x cols, overwritten) = L R^T by an SVD, keeping the singular values above
 * element_rank_tol times the largest; each factor takes sqrt(sigma). */
static int low_rank(double *dS, int rows, int cols, Factor *f)
{
	memset(f, 0, sizeof *f);
	int k = rows < cols ? rows : cols, any = 0;
	for (size_t i = 0; i < (size_t)rows * cols && !any; i++)
		any = dS[i] != 0;
	if (!any || k == 0)
		return 0;
	double *U = malloc(sizeof *U * (size_t)rows * k), *VT = malloc(sizeof *VT * (size_t)k * cols),
	       *sv = malloc(sizeof *sv * (size_t)k), *sup = malloc(sizeof *sup * (size_t)k);
	int status = !U || !VT || !sv || !sup ? PN_ENOMEM : 0;
	if (!status && LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'S', 'S', rows, cols, dS, rows, sv, U, rows, VT, k, sup))
		status = PN_ELAPACK;
	if (!status) {
		while (f->r < k && sv[f->r] > element_rank_tol * sv[0])
			f->r++;
		f->L = malloc(sizeof *f->L * (size_t)rows * f->r + 1);
		f->R = malloc(sizeof *f->R * (size_t)cols * f->r + 1);
		status = !f->L || !f->R ? PN_ENOMEM : 0;
	}
	for (int j = 0; !status && j < f->r; j++) {
		double s = sqrt(sv[j]);
		for (int i = 0; i < rows; i++)
			f->L[(size_t)j * rows + i] = U[(size_t)j * rows + i] * s;
		for (int i = 0; i < cols; i++)
			f->R[(size_t)j * cols + i] = VT[(size_t)i * k + j] * s;
	}
	free(U);
	free(VT);
	free(sv);
	free(sup);
	return status;
}

/* The direct model s with nd delta channels, from the factors of its blocks: inputs [u; w],
 * outputs [y; z], [x'; y] += L w, z = R^T [x; u]. */
static int augment(const pn_ss *s, const Factor *f, int n_blocks, int nd, pn_ss *out)
{
	int nx = s->nx, nu = s->nu, ny = s->ny, rows = nx + ny, cols = nx + nu;
	int status = pn_ss_create(out, nx, nu + nd, ny + nd);
	if (status)
		return status;
	copy(out->A, s->A, sizeof(double) * (size_t)nx * nx);
	copy(out->B, s->B, sizeof(double) * (size_t)nx * nu);
	for (int j = 0; j < nx; j++)
		copy(out->C + (size_t)j * (ny + nd), s->C + (size_t)j * ny, sizeof(double) * (size_t)ny);
	for (int j = 0; j < nu; j++)
		copy(out->D + (size_t)j * (ny + nd), s->D + (size_t)j * ny, sizeof(double) * (size_t)ny);
	int ch = 0;
	for (int b = 0; b < n_blocks; b++)
		for (int k = 0; k < f[b].r; k++, ch++) {
			const double *L = f[b].L + (size_t)k * rows, *R = f[b].R + (size_t)k * cols;
			for (int i = 0; i < nx; i++)
				out->B[(size_t)(nu + ch) * nx + i] = L[i];
			for (int i = 0; i < ny; i++)
				out->D[(size_t)(nu + ch) * (ny + nd) + i] = L[nx + i];
			for (int j = 0; j < nx; j++)
				out->C[(size_t)j * (ny + nd) + ny + ch] = R[j];
			for (int j = 0; j < nu; j++)
				out->D[(size_t)j * (ny + nd) + ny + ch] = R[nx + j];
		}
	return 0;
}

typedef struct {
	Arena *arena;
	Diag *diag;
	const char *file;
	const ParamOverride *ov;
	int n_ov;
	Netlist net0, mid;
	Netlist *at;             /* per block: mid with that block at its upper end */
	Causality c;
	Lfr *lfr;
	Factor *f;               /* per element and block, [e * n_blocks + b] */
	LfrElement *els;
} Build;

static int element_factors(Build *b, int e)
{
	const Element *el = &b->mid.elements[e];
	int nb = b->lfr->n_blocks, invert_at;
	pn_ss s0 = {0}, s1 = {0};
	const unsigned char *roles = b->c.role + b->c.port_offset[e];
	int status = direct_model(el, roles, &s0, &invert_at);
	double *S0 = NULL, *S1 = NULL;
	int rows = s0.nx + s0.ny, cols = s0.nx + s0.nu;
	if (!status) {
		S0 = malloc(sizeof *S0 * (size_t)rows * cols + 1);
		S1 = malloc(sizeof *S1 * (size_t)rows * cols + 1);
		status = !S0 || !S1 ? PN_ENOMEM : 0;
	}
	if (!status)
		pack(&s0, S0);
	ValueDeps dep = 0;
	for (int k = 0; k < b->net0.elements[e].n_deps; k++)
		dep |= b->net0.elements[e].deps[k].dep;
	for (int i = 0; !status && i < nb; i++) {
		if (!(dep >> i & 1))
			continue;
		int inv1;
		status = direct_model(&b->at[i].elements[e], roles, &s1, &inv1);
		if (!status && (s1.nx != s0.nx || s1.nu != s0.nu || s1.ny != s0.ny)) {
			diag_error(b->diag, &el->loc, "%s '%s' changes its structure (its states) at the end of the range of '%s'",
			           el->kind_name, el->path, b->lfr->blocks[i].name);
			status = -1;
		}
		if (!status) {
			pack(&s1, S1);
			for (size_t q = 0; q < (size_t)rows * cols; q++)
				S1[q] -= S0[q];
			status = low_rank(S1, rows, cols, &b->f[(size_t)e * nb + i]);
		}
		pn_ss_destroy(&s1);
	}
	free(S0);
	free(S1);
	pn_ss_destroy(&s0);
	if (status > 0)
		diag_error(b->diag, &el->loc, "%s '%s': its parameter dependence could not be factored: %s", el->kind_name,
		           el->path, pn_strerror(status));
	return status ? -1 : 0;
}

/* Channel numbers grouped by block, elements in order inside a block; the repetitions. */
static void number_channels(Build *b)
{
	Lfr *l = b->lfr;
	int nb = l->n_blocks, ne = b->mid.n_elements, offset = 0;
	for (int i = 0; i < nb; i++) {
		l->blocks[i].offset = offset;
		for (int e = 0; e < ne; e++)
			offset += b->f[(size_t)e * nb + i].r;
		l->blocks[i].rep_before = l->blocks[i].rep = offset - l->blocks[i].offset;
	}
	l->nd = offset;
}

static int element_channels(Build *b, int e)
{
	Lfr *l = b->lfr;
	int nb = l->n_blocks, nd = 0;
	for (int i = 0; i < nb; i++)
		nd += b->f[(size_t)e * nb + i].r;
	LfrElement *le = &b->els[e];
	le->nd = nd;
	le->channel = malloc(sizeof(int) * (size_t)(nd + 1));
	if (!le->channel)
		return PN_ENOMEM;
	int k = 0;
	for (int i = 0; i < nb; i++) {
		int first = l->blocks[i].offset;
		for (int e2 = 0; e2 < e; e2++)
			first += b->f[(size_t)e2 * nb + i].r;
		for (int q = 0; q < b->f[(size_t)e * nb + i].r; q++)
			le->channel[k++] = first + q;
	}
	return 0;
}

static int element_model(Build *b, int e)
{
	const Element *el = &b->mid.elements[e];
	int invert_at;
	pn_ss s0 = {0}, aug = {0};
	int status = direct_model(el, b->c.role + b->c.port_offset[e], &s0, &invert_at);
	if (!status)
		status = element_channels(b, e);
	if (!status)
		status = augment(&s0, b->f + (size_t)e * b->lfr->n_blocks, b->lfr->n_blocks, b->els[e].nd, &aug);
	pn_ss_destroy(&s0);
	if (!status && invert_at >= 0) {
		int idx[6];
		double rcond;
		for (int i = 0; i < 6; i++)
			idx[i] = 6 * invert_at + i;
		status = pn_ss_invert_channels(&aug, idx, idx, 6, &b->els[e].sys, &rcond);
		pn_ss_destroy(&aug);
		if (status == PN_ESINGULAR)
			diag_error(b->diag, &el->loc, "channel inversion of %s '%s' is singular at the middle of the ranges (rcond %.2e)",
			           el->kind_name, el->path, rcond);
	} else if (!status) {
		b->els[e].sys = aug;
	}
	if (status > 0 && status != PN_ESINGULAR)
		diag_error(b->diag, &el->loc, "model of %s '%s': %s", el->kind_name, el->path, pn_strerror(status));
	return status ? -1 : 0;
}

static void fill_blocks(Build *b)
{
	Lfr *l = b->lfr;
	const Netlist *n0 = &b->net0;
	l->n_blocks = n0->n_uncertain;
	l->blocks = arena_alloc(b->arena, sizeof *l->blocks * (size_t)(l->n_blocks + 1));
	for (int i = 0; i < l->n_blocks; i++) {
		const Param *p = &n0->params[n0->uncertain[i]];
		l->blocks[i] = (LfrBlock){n0->uncertain[i], p->name, p->range == PR_VARYING, p->value.v[0], p->lo, p->hi,
		                          0, 0, 0, 0, 0};
	}
}

/* The netlist at the middle of the box and at each block's upper end; mid and half as the
 * resolver read them back. */
static int resolve_points(Build *b)
{
	Lfr *l = b->lfr;
	int nb = l->n_blocks;
	double *v = arena_alloc(b->arena, sizeof *v * (size_t)(nb + 1));
	for (int i = 0; i < nb; i++)
		v[i] = 0.5 * (l->blocks[i].lo + l->blocks[i].hi);
	if (resolve_at(b->arena, b->diag, b->file, b->ov, b->n_ov, &b->net0, v, &b->mid))
		return -1;
	b->at = arena_alloc(b->arena, sizeof *b->at * (size_t)(nb + 1));
	for (int i = 0; i < nb; i++) {
		double keep = v[i];
		v[i] = l->blocks[i].hi;
		if (resolve_at(b->arena, b->diag, b->file, b->ov, b->n_ov, &b->net0, v, &b->at[i]))
			return -1;
		v[i] = keep;
		l->blocks[i].mid = b->mid.params[l->blocks[i].param].value.v[0];
		l->blocks[i].half = b->at[i].params[l->blocks[i].param].value.v[0] - l->blocks[i].mid;
	}
	return 0;
}

int lfr_build(Arena *arena, Diag *diag, const char *file, const ParamOverride *ov, int n_ov, Lfr *lfr)
{
	memset(lfr, 0, sizeof *lfr);
	diag->uses_ranges = 1;
	Build b;
	memset(&b, 0, sizeof b);
	b.arena = arena;
	b.diag = diag;
	b.file = file;
	b.ov = ov;
	b.n_ov = n_ov;
	b.lfr = lfr;
	if (resolve_file(arena, diag, file, ov, n_ov, &b.net0) || check_netlist(arena, diag, &b.net0))
		return -1;
	fill_blocks(&b);
	if (compile_netlist(arena, diag, &b.net0, &lfr->model))
		return -1;
	int status = resolve_points(&b) || compile_check(arena, diag, &b.mid, &b.c) ? -1 : 0;
	int ne = b.mid.n_elements, nb = lfr->n_blocks;
	if (!status) {
		b.f = calloc((size_t)ne * nb + 1, sizeof *b.f);
		b.els = calloc((size_t)ne + 1, sizeof *b.els);
		if (!b.f || !b.els) {
			diag_error(diag, NULL, "out of memory building the linear-fractional representation");
			status = -1;
		}
	}
	for (int e = 0; !status && e < ne; e++)
		status = element_factors(&b, e);
	if (!status)
		number_channels(&b);
	for (int e = 0; !status && e < ne; e++)
		status = element_model(&b, e);
	if (!status)
		status = b.mid.n_blocks || b.mid.n_wires ? lfr_signals_close(arena, diag, &b.mid, &b.c, b.els, lfr->nd, &lfr->sys)
		                                         : lfr_assemble(arena, diag, &b.mid, &b.c, b.els, lfr->nd, &lfr->sys);
	lfr->n_states_before = lfr->sys.nx;
	lfr->reduce_tol = reduce_rank_tol;
	if (!status && lfr_reduce(&lfr->sys, lfr->blocks, nb, &lfr->nd, reduce_rank_tol)) {
		diag_error(diag, NULL, "the reduction of the linear-fractional representation failed");
		status = -1;
	}
	for (size_t q = 0; b.f && q < (size_t)ne * nb; q++) {
		free(b.f[q].L);
		free(b.f[q].R);
	}
	for (int e = 0; b.els && e < ne; e++) {
		pn_ss_destroy(&b.els[e].sys);
		free(b.els[e].channel);
	}
	free(b.f);
	free(b.els);
	if (status)
		lfr_free(lfr);
	return status;
}

void lfr_free(Lfr *lfr)
{
	pn_ss_destroy(&lfr->sys);
	model_free(&lfr->model);
}
