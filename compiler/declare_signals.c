/* declare_signals.c — the signal side of a netlist: control blocks (gain, integrator, pd, ss, tf,
 * rpe_filter, sum) declared like elements (their fields read by fields.c), their state-space
 * models on SI signals, and the wires between blocks and the mechanism. */
#include "declare_signals.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#include "budget.h"
#include "fields.h"

static const FieldSpec gain_fields[] = {
	FIELD_SPEC("value", "*", 0, 0, 1), FIELD_SPEC("channels", "1", 1, 1, 0), FIELD_SPEC_END};
static const FieldSpec integrator_fields[] = {FIELD_SPEC("channels", "1", 1, 1, 0), FIELD_SPEC_END};
static const FieldSpec pd_fields[] = {FIELD_SPEC("kp", "*", 0, 0, 1), FIELD_SPEC("kd", "*", 0, 0, 1), FIELD_SPEC_END};
static const FieldSpec ss_fields[] = {
	FIELD_SPEC("A", "*", 0, 0, 1), FIELD_SPEC("B", "*", 0, 0, 1), FIELD_SPEC("C", "*", 0, 0, 1),
	FIELD_SPEC("D", "*", 0, 0, 0), FIELD_SPEC_END};
static const FieldSpec tf_fields[] = {FIELD_SPEC("num", "*", 0, 0, 1), FIELD_SPEC("den", "*", 0, 0, 1), FIELD_SPEC_END};
static const FieldSpec rpe_fields[] = {
	FIELD_SPEC("t_delta", "s", 1, 1, 1), FIELD_SPEC("channels", "1", 1, 1, 0), FIELD_SPEC_END};
static const FieldSpec sum_fields[] = {
	FIELD_SPEC("signs", "1", 0, 0, 1), FIELD_SPEC("channels", "1", 1, 1, 0), FIELD_SPEC_END};

static const struct {
	const char *keyword;
	BlockKind kind;
	const FieldSpec *fields;
} block_kinds[] = {
	{"gain", BLK_GAIN, gain_fields},     {"integrator", BLK_INTEGRATOR, integrator_fields},
	{"pd", BLK_PD, pd_fields},           {"ss", BLK_SS, ss_fields},
	{"tf", BLK_TF, tf_fields},           {"rpe_filter", BLK_RPE_FILTER, rpe_fields},
	{"sum", BLK_SUM, sum_fields},
};
enum { N_BLOCK_KINDS = sizeof block_kinds / sizeof block_kinds[0] };

typedef struct {
	Resolver *r;
	const BlockValues *bv;
	SignalBlock *blk;
	const Loc *loc;
} Build;

static int alloc_model(Build *b, int nx, int nu, int ny)
{
	SignalBlock *k = b->blk;
	Arena *arena = b->r->arena;
	if (nx > BUDGET_MAX_BLOCK_SIGNALS || nu > BUDGET_MAX_BLOCK_SIGNALS || ny > BUDGET_MAX_BLOCK_SIGNALS) {
		diag_error(b->r->diag, b->loc, "%s would have %d states, %d inputs and %d outputs: a block has at most %d of each",
		           b->bv->what, nx, nu, ny, BUDGET_MAX_BLOCK_SIGNALS);
		return -1;
	}
	k->nx = nx;
	k->nu = nu;
	k->ny = ny;
	k->A = arena_alloc(arena, sizeof(double) * (size_t)(nx * nx + 1));
	k->B = arena_alloc(arena, sizeof(double) * (size_t)(nx * nu + 1));
	k->C = arena_alloc(arena, sizeof(double) * (size_t)(ny * nx + 1));
	k->D = arena_alloc(arena, sizeof(double) * (size_t)(ny * nu + 1));
	return 0;
}

static void ports(Build *b, int n_in, const char *const *in_names, const int *in_counts,
                  const char *out_name, int out_count)
{
	SignalBlock *k = b->blk;
	k->n_in = n_in;
	k->in = arena_alloc(b->r->arena, sizeof *k->in * (size_t)(n_in + 1));
	for (int i = 0, off = 0; i < n_in; off += in_counts[i], i++)
		k->in[i] = (BlockPort){in_names[i], off, in_counts[i]};
	k->n_out = 1;
	k->out = arena_alloc(b->r->arena, sizeof *k->out);
	k->out[0] = (BlockPort){out_name, 0, out_count};
}

static void single_ports(Build *b)
{
	static const char *const in[] = {"in"};
	int n = b->blk->nu;
	ports(b, 1, in, &n, "out", b->blk->ny);
}

static int channels(Build *b)
{
	const LocalField *f = fields_get(b->bv, "channels");
	double n = f ? f->value.v[0] : 1;
	if (n < 1 || n > 1000 || n != floor(n)) {
		diag_error(b->r->diag, f ? &f->loc : b->loc, "%s: channels must be a whole number from 1 to 1000", b->bv->what);
		return -1;
	}
	return (int)n;
}

/* A value as a vector (n x 1 or 1 x n); returns its length, or -1 after an error. */
static int as_vector(Build *b, const char *name, const double **v)
{
	const LocalField *f = fields_get(b->bv, name);
	if (f->value.rows != 1 && f->value.cols != 1) {
		diag_error(b->r->diag, &f->loc, "%s: '%s' must be a vector", b->bv->what, name);
		return -1;
	}
	*v = f->value.v;
	return f->value.rows * f->value.cols;
}

static int build_gain(Build *b)
{
	const LocalField *f = fields_get(b->bv, "value");
	const Value *v = &f->value;
	int n = channels(b);
	if (n < 0)
		return -1;
	int scalar = v->rows == 1 && v->cols == 1;
	int ny = scalar ? n : v->rows, nu = scalar ? n : v->cols;
	if (alloc_model(b, 0, nu, ny))
		return -1;
	for (int i = 0; i < ny; i++)
		for (int j = 0; j < nu; j++)
			b->blk->D[j * ny + i] = scalar ? (i == j ? v->v[0] : 0) : v->v[i * v->cols + j];
	single_ports(b);
	return 0;
}

static int build_integrator(Build *b)
{
	int n = channels(b);
	if (n < 0)
		return -1;
	if (alloc_model(b, n, n, n))
		return -1;
	for (int i = 0; i < n; i++) {
		b->blk->B[i * n + i] = 1;
		b->blk->C[i * n + i] = 1;
	}
	single_ports(b);
	return 0;
}

/* u = -kp theta - kd rate (MODEL eq. 20). */
static int build_pd(Build *b)
{
	const double *kp, *kd;
	int n = as_vector(b, "kp", &kp), m = as_vector(b, "kd", &kd);
	if (n < 0 || m < 0)
		return -1;
	if (n != m) {
		diag_error(b->r->diag, b->loc, "%s: kp has %d entries and kd %d", b->bv->what, n, m);
		return -1;
	}
	if (alloc_model(b, 0, 2 * n, n))
		return -1;
	for (int i = 0; i < n; i++) {
		b->blk->D[i * n + i] = -kp[i];
		b->blk->D[(n + i) * n + i] = -kd[i];
	}
	static const char *const in[] = {"theta", "rate"};
	int counts[2] = {n, n};
	ports(b, 2, in, counts, "u", n);
	return 0;
}

static int copy_matrix(Build *b, const char *name, int rows, int cols, double *dst)
{
	const LocalField *f = fields_get(b->bv, name);
	if (!f)
		return 0;   /* D defaults to zero */
	if (f->value.rows != rows || f->value.cols != cols) {
		diag_error(b->r->diag, &f->loc, "%s: %s must be %dx%d, found %dx%d", b->bv->what, name, rows, cols,
		           f->value.rows, f->value.cols);
		return -1;
	}
	for (int i = 0; i < rows; i++)
		for (int j = 0; j < cols; j++)
			dst[j * rows + i] = f->value.v[i * cols + j];
	return 0;
}

static int build_ss(Build *b)
{
	const Value *A = &fields_get(b->bv, "A")->value, *B = &fields_get(b->bv, "B")->value,
	            *C = &fields_get(b->bv, "C")->value;
	int nx = A->rows, nu = B->cols, ny = C->rows;
	if (alloc_model(b, nx, nu, ny))
		return -1;
	if (copy_matrix(b, "A", nx, nx, b->blk->A) || copy_matrix(b, "B", nx, nu, b->blk->B) ||
	    copy_matrix(b, "C", ny, nx, b->blk->C) || copy_matrix(b, "D", ny, nu, b->blk->D))
		return -1;
	single_ports(b);
	return 0;
}

/* One proper transfer function num/den (descending powers of s) in controllable canonical
 * form, written at state offset x0 and channel ch of a block with nx states and n channels. */
static void tf_realise(SignalBlock *k, int x0, int ch, const double *num, int nn, const double *den, int nd)
{
	int n = nd - 1, nx = k->nx, nch = k->nu;
	double lead = den[0], b[64] = {0};
	for (int i = 0; i < nn; i++)
		b[n - (nn - 1) + i] = num[i] / lead;   /* b[0] multiplies s^n */
	double d0 = b[0];
	k->D[ch * nch + ch] = d0;
	for (int i = 0; i < n; i++) {
		if (i + 1 < n)
			k->A[(size_t)(x0 + i + 1) * (size_t)nx + (size_t)(x0 + i)] = 1;
		k->A[(size_t)(x0 + i) * (size_t)nx + (size_t)(x0 + n - 1)] = -den[n - i] / lead;
		k->C[(size_t)(x0 + i) * (size_t)nch + (size_t)ch] = b[n - i] - (den[n - i] / lead) * d0;
	}
	if (n)
		k->B[(size_t)ch * (size_t)nx + (size_t)(x0 + n - 1)] = 1;
}

static int build_tf(Build *b)
{
	const double *num, *den;
	int nn = as_vector(b, "num", &num), nd = as_vector(b, "den", &den);
	if (nn < 0 || nd < 0)
		return -1;
	if (nd > 32 || nn > nd || den[0] == 0) {
		diag_error(b->r->diag, b->loc, "%s: needs a proper transfer function (degree of num <= degree of den <= 31, leading den coefficient non-zero)",
		           b->bv->what);
		return -1;
	}
	if (alloc_model(b, nd - 1, 1, 1))
		return -1;
	tf_realise(b->blk, 0, 0, num, nn, den, nd);
	single_ports(b);
	return 0;
}

/* W_RPE(s) = t s (t s + sqrt 12) / ((t s)^2 + 6 t s + 12), MODEL eq. 21, per channel. */
static int build_rpe_filter(Build *b)
{
	double t = fields_get(b->bv, "t_delta")->value.v[0];
	int n = channels(b);
	if (n < 0)
		return -1;
	if (!(t > 0)) {
		diag_error(b->r->diag, &fields_get(b->bv, "t_delta")->loc, "%s: t_delta must be positive", b->bv->what);
		return -1;
	}
	double num[3] = {t * t, sqrt(12.0) * t, 0}, den[3] = {t * t, 6 * t, 12};
	if (alloc_model(b, 2 * n, n, n))
		return -1;
	for (int ch = 0; ch < n; ch++)
		tf_realise(b->blk, 2 * ch, ch, num, 3, den, 3);
	single_ports(b);
	return 0;
}

static int build_sum(Build *b)
{
	const double *signs;
	int k = as_vector(b, "signs", &signs), n = channels(b);
	if (k < 0 || n < 0)
		return -1;
	if (alloc_model(b, 0, (int)fmin((double)k * n, INT_MAX), n))
		return -1;
	const char **names = arena_alloc(b->r->arena, sizeof(char *) * (size_t)k);
	int *counts = arena_alloc(b->r->arena, sizeof(int) * (size_t)k);
	for (int i = 0; i < k; i++) {
		names[i] = arena_printf(b->r->arena, "in%d", i + 1);
		counts[i] = n;
		for (int c = 0; c < n; c++)
			b->blk->D[(i * n + c) * n + c] = signs[i];
	}
	ports(b, k, names, counts, "out", n);
	return 0;
}

static int find_block_kind(const char *keyword)
{
	for (int i = 0; i < N_BLOCK_KINDS; i++)
		if (!strcmp(keyword, block_kinds[i].keyword))
			return i;
	return -1;
}

int declare_signals_is_block(const char *keyword)
{
	return find_block_kind(keyword) >= 0;
}

int declare_signals_block(Resolver *r, Scope *s, const Stmt *st)
{
	const Block *bl = st->block;
	int kind = find_block_kind(bl->keyword);
	if (kind < 0)
		die("declare_signals_block: '%s' is not a signal block kind", bl->keyword);
	BlockValues *bv = arena_alloc(r->arena, sizeof *bv);
	bv->what = arena_printf(r->arena, "%s '%s%s'", bl->keyword, s->prefix, bl->name);
	SignalBlock blk = {0};
	blk.kind = block_kinds[kind].kind;
	blk.kind_name = block_kinds[kind].keyword;
	blk.path = arena_printf(r->arena, "%s%s", s->prefix, bl->name);
	blk.loc = bl->name_loc;
	const FieldSpec *specs = block_kinds[kind].fields;
	int status = fields_read(r, s, bl, specs, bv) | fields_check(r, &bl->name_loc, specs, bv);
	if (!status && bv->n_ports) {
		diag_error(r->diag, &bv->ports[0]->name_loc, "%s: a signal block has no mechanical ports", bv->what);
		status = -1;
	}
	if (!status) {   /* the fields that depend on uncertain params, for the LFR (lfr.c) */
		blk.deps = arena_alloc(r->arena, sizeof *blk.deps * (size_t)(bv->n_fields + 1));
		for (int i = 0; i < bv->n_fields; i++)
			if (bv->fields[i].value.dep)
				blk.deps[blk.n_deps++] = (FieldDeps){bv->fields[i].name, bv->fields[i].value.dep,
				                                     bv->fields[i].value.nonlin, bv->fields[i].loc};
	}
	if (!status) {
		Build b = {r, bv, &blk, &bl->name_loc};
		static int (*const build[])(Build *) = {build_gain, build_integrator, build_pd, build_ss,
		                                         build_tf, build_rpe_filter, build_sum};
		status = build[blk.kind](&b);
	}
	Symbol *sym = scope_add(r, s, bl->name, SYM_BLOCK, &bl->name_loc);
	if (!sym)
		return -1;
	if (status) {
		sym->index = -1;
		return -1;
	}
	Netlist *net = r->net;
	SignalBlock *slot = scope_push(r, (void **)&net->blocks, &net->n_blocks, &r->cap_blocks, sizeof *slot);
	*slot = blk;
	sym->index = net->n_blocks - 1;
	return 0;
}

/* ---- wires ----------------------------------------------------------------------------- */
static const char *endpoint_what(EndKind k)
{
	static const char *const what[] = {"a mechanical input", "a mechanical output", "a block input", "a block output"};
	return what[k];
}

/* Narrows an endpoint to the selected channels [first:last] (1-based). */
static int select_channels(Resolver *r, const Selection *sel, Endpoint *e)
{
	if (!sel->first)
		return 0;
	if (sel->last > e->count) {
		diag_error(r->diag, &sel->loc, "channels [%d:%d] asked of a signal with %d channel%s", sel->first, sel->last,
		           e->count, e->count == 1 ? "" : "s");
		return -1;
	}
	e->first += sel->first - 1;
	e->count = sel->last - sel->first + 1;
	return 0;
}

static int wire_end(Resolver *r, Scope *s, const Selection *sel, int is_from, Endpoint *e)
{
	Ref ref;
	if (scope_path(r, s, sel->path, &ref) || scope_expect_consumed(r, sel->path, &ref))
		return -1;
	int ok = is_from ? ref.kind == REF_PROBE || ref.kind == REF_BLOCK_OUT
	                 : ref.kind == REF_SOURCE || ref.kind == REF_BLOCK_IN;
	if (!ok) {
		int is_signal = ref.kind == REF_PROBE || ref.kind == REF_BLOCK_OUT || ref.kind == REF_SOURCE || ref.kind == REF_BLOCK_IN;
		diag_error(r->diag, &sel->loc, "a wire runs from an output (PORT.acc, PORT.wrench, BLOCK.out) to an input (a motor, PORT.load, a disturbance, BLOCK.in); this %s is %s",
		           is_from ? "start" : "end", is_signal ? endpoint_what(scope_endpoint(r, &ref, &sel->loc).kind) : "not a signal");
		return -1;
	}
	*e = scope_endpoint(r, &ref, &sel->loc);
	return select_channels(r, sel, e);
}

int declare_signals_wire(Resolver *r, Scope *s, const Stmt *st)
{
	Wire w = {{0}, {0}, st->loc};
	if (wire_end(r, s, st->from, 1, &w.from) | wire_end(r, s, st->to, 0, &w.to))
		return -1;
	if (w.from.count != w.to.count) {
		diag_error(r->diag, &st->loc, "wire joins %d channel%s to %d: select channels with [first:last]", w.from.count,
		           w.from.count == 1 ? "" : "s", w.to.count);
		return -1;
	}
	Netlist *net = r->net;
	Wire *slot = scope_push(r, (void **)&net->wires, &net->n_wires, &r->cap_wires, sizeof *slot);
	*slot = w;
	return 0;
}
