/* declare_analysis.c — analysis blocks (sweep, campbell, pointing, harmonic) into typed jobs on
 * the resolved netlist (Analysis, netlist.h). They are read by the same table-driven reader as
 * element declarations (fields.c): each kind is a FieldSpec table, and each field has one rule
 * and one message whichever kind it appears in. resolve.c runs this after every statement, in
 * the top-level scope, with the --param overrides applied. Nothing here builds a model: the
 * channels of the groups are checked when an analysis runs.
 *
 *   analysis sweep NAME    { from; to; freq; [show]; [vary]; [set...]; [output]; [plot] }
 *   analysis campbell NAME { vary; [band]; [set...]; [output]; [plot] }
 *   analysis pointing NAME { from; to; freq; coefficients; normalisation; eps_max; [t_delta];
 *                            [speed]; [vary]; [output]; [plot] }
 *   analysis harmonic NAME { from; to; Us; Ud; [alpha_z]; vary; [output]; [plot] }
 * and in every kind, for `portnet test`: [golden]; [rtol]; [atol]; [golden_every]. */
#include "declare_analysis.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "budget.h"
#include "fields.h"

/* The most values a vary may take: the tool's --vary limit, said here with a location. */
enum { VARY_LIMIT = 10000 };

/* ---- values inside a setting --------------------------------------------------------------- */
static int number(Resolver *r, BlockValues *bv, const Expr *e, Value *v)
{
	if (scope_eval(r, bv->scope, &bv->frame, bv->fields, bv->n_fields, e, v))
		return -1;
	if (!value_is_scalar(v)) {
		diag_error(r->diag, &e->loc, "expected a single number here");
		return -1;
	}
	return 0;
}

static int frequency(Resolver *r, BlockValues *bv, const Expr *e, const char *what, double *hz)
{
	Value v;
	double scale;
	Dim dim;
	char bad[32];
	if (number(r, bv, e, &v) || units_parse("Hz", &scale, &dim, bad, sizeof bad))
		return -1;
	if (value_check_dim(r->diag, &e->loc, what, &v, dim, "a frequency (Hz)"))
		return -1;
	*hz = v.v[0] / scale;
	return 0;
}

static int whole_number(Resolver *r, BlockValues *bv, const Expr *e, const char *what, int lo, int hi, int *out)
{
	Value v;
	if (number(r, bv, e, &v))
		return -1;
	double x = v.v[0];
	if (!dim_is_none(v.dim[0]) || x != floor(x) || x < lo || x > hi) {
		diag_error(r->diag, &e->loc, "%s must be a whole number from %d to %d", what, lo, hi);
		return -1;
	}
	*out = (int)x;
	return 0;
}

int declare_analysis_freq_grid_check(Diag *diag, const Loc *loc, const FreqGrid *g)
{
	if (g->log && !(g->start > 0.0 && g->stop > 0.0)) {
		diag_error(diag, loc, "a logarithmic frequency grid needs START > 0 and STOP > 0 (got %g Hz, %g Hz)", g->start, g->stop);
		return -1;
	}
	if (!(g->stop > g->start) && !(g->n == 1 && g->stop == g->start)) {
		diag_error(diag, loc, "the frequency grid must rise: STOP (%g Hz) > START (%g Hz)", g->stop, g->start);
		return -1;
	}
	if (g->start < 0.0) {
		diag_error(diag, loc, "frequencies must not be negative (START %g Hz)", g->start);
		return -1;
	}
	return 0;
}

/* ---- the rules of the fields ----------------------------------------------------------------- */
/* freq = log(START, STOP, N); or lin(START, STOP, N); */
static int read_freq(Resolver *r, BlockValues *bv, LocalField *f)
{
	Analysis *a = bv->target;
	const Expr *e = f->item->value;
	FreqGrid *g = &a->freq;
	a->freq_loc = e->loc;
	if (e->kind != EX_CALL || (strcmp(e->text, "log") && strcmp(e->text, "lin")) || e->n != 3) {
		diag_error(r->diag, &e->loc, "expected freq = log(START, STOP, N); or lin(START, STOP, N);");
		return -1;
	}
	g->log = !strcmp(e->text, "log");
	if (frequency(r, bv, e->a[0], "freq START", &g->start) || frequency(r, bv, e->a[1], "freq STOP", &g->stop)
	    || whole_number(r, bv, e->a[2], "the number of frequencies", 1, 10000000, &g->n))
		return -1;
	return declare_analysis_freq_grid_check(r->diag, &e->loc, g);
}

/* show = sigma | channel(I, J) | peak(sigma) | peak(channel(I, J)) */
static int read_show(Resolver *r, BlockValues *bv, LocalField *f)
{
	Analysis *a = bv->target;
	const Expr *e = f->item->value;
	a->has_show = 1;
	a->show_loc = e->loc;
	if (e->kind == EX_CALL && !strcmp(e->text, "peak") && e->n == 1) {
		a->peak = 1;
		e = e->a[0];
	}
	if (e->kind == EX_NAME && e->path->n == 1 && !strcmp(e->path->names[0], "sigma"))
		return 0;
	if (e->kind == EX_CALL && !strcmp(e->text, "channel") && e->n == 2)
		return whole_number(r, bv, e->a[0], "the input channel I", 1, 1000000, &a->channel_in)
		       || whole_number(r, bv, e->a[1], "the output channel J", 1, 1000000, &a->channel_out) ? -1 : 0;
	diag_error(r->diag, &e->loc, "show is sigma, channel(I, J), peak(sigma) or peak(channel(I, J))");
	return -1;
}

/* band = (FMIN, FMAX); */
static int read_band(Resolver *r, BlockValues *bv, LocalField *f)
{
	Analysis *a = bv->target;
	const Expr *e = f->item->value;
	if (e->kind != EX_TUPLE || e->n != 2) {
		diag_error(r->diag, &e->loc, "band = (FMIN, FMAX); two frequencies");
		return -1;
	}
	if (frequency(r, bv, e->a[0], "band FMIN", &a->band_lo) || frequency(r, bv, e->a[1], "band FMAX", &a->band_hi))
		return -1;
	if (!(a->band_hi > a->band_lo) || a->band_lo < 0.0) {
		diag_error(r->diag, &e->loc, "the band needs 0 <= FMIN < FMAX");
		return -1;
	}
	a->has_band = 1;
	return 0;
}

/* coefficients = (dFx, dFy, dFz, dTx, dTy); kg*m for the forces, kg*m^2 for the torques, or
 * bare SI numbers (MODEL §13). */
static int read_coefficients(Resolver *r, BlockValues *bv, LocalField *f)
{
	Analysis *a = bv->target;
	Value v;
	if (scope_eval(r, bv->scope, &bv->frame, bv->fields, bv->n_fields, f->item->value, &v))
		return -1;
	if (v.rows * v.cols != 5) {
		diag_error(r->diag, &f->loc, "%s: coefficients needs 5 entries (dFx dFy dFz dTx dTy)", bv->what);
		return -1;
	}
	for (int i = 0; i < 5; i++) {
		Dim want = i < 3 ? units_dim("kg*m") : units_dim("kg*m^2");
		if (v.v[i] != 0 && !dim_is_none(v.dim[i]) && !dim_equal(v.dim[i], want)) {
			diag_error(r->diag, &f->loc, "%s: coefficient %d expected %s", bv->what, i + 1,
			           i < 3 ? "kg*m (g*cm)" : "kg*m^2 (g*cm^2)");
			return -1;
		}
		a->coef[i] = v.v[i];
	}
	return 0;
}

static const Param *find_param(Resolver *r, const char *name, const Loc *loc)
{
	const Netlist *net = r->net;
	for (int i = 0; i < net->n_params; i++)
		if (!strcmp(net->params[i].name, name))
			return &net->params[i];
	const char **names = arena_alloc(r->arena, sizeof *names * (size_t)(net->n_params + 1));
	for (int i = 0; i < net->n_params; i++)
		names[i] = net->params[i].name;
	const char *near = diag_nearest(name, names, net->n_params);
	diag_error(r->diag, loc, "the netlist has no top-level param '%s'%s%s%s", name, near ? " (did you mean '" : "",
	           near ? near : "", near ? "'?)" : "");
	return NULL;
}

/* The value of e in SI after a dimension check against p. */
static int param_value(Resolver *r, BlockValues *bv, const Param *p, const Expr *e, double *si)
{
	Value v;
	if (number(r, bv, e, &v))
		return -1;
	const char *want = p->unit ? p->unit : "the unit of the param";
	if (!dim_equal(v.dim[0], p->value.dim[0]) && v.v[0] != 0.0) {
		value_check_dim(r->diag, &e->loc, p->name, &v, p->value.dim[0], want);
		return -1;
	}
	*si = v.v[0];
	return 0;
}

/* vary P = START : STEP : STOP;  one per analysis */
static int read_vary(Resolver *r, BlockValues *bv, LocalField *q)
{
	Analysis *a = bv->target;
	const Item *it = q->item;
	for (const LocalField *before = bv->quals; before < q; before++)
		if (!strcmp(before->item->qualifier, "vary")) {
			diag_error(r->diag, &it->qualifier_loc, "an analysis varies one param");
			return -1;
		}
	const Param *p = find_param(r, it->name, &it->name_loc);
	if (!p)
		return -1;
	if (!value_is_scalar(&p->value)) {
		diag_error(r->diag, &it->name_loc, "vary %s: param '%s' is not a scalar", p->name, p->name);
		return -1;
	}
	if (it->value->kind != EX_RANGE) {
		diag_error(r->diag, &it->value->loc, "vary takes START : STEP : STOP");
		return -1;
	}
	AnalysisVary vary = {p, {0, 0, 0}, it->name_loc};
	double v[3];   /* in the declared unit, as --vary reads them */
	for (int i = 0; i < 3; i++) {
		if (param_value(r, bv, p, it->value->a[i], &vary.si[i]))
			return -1;
		v[i] = vary.si[i] / p->unit_scale;
	}
	if (v[1] == 0.0 || (v[2] - v[0]) / v[1] < -1e-9) {
		diag_error(r->diag, &it->value->loc, "the step must be non-zero and lead from START to STOP");
		return -1;
	}
	if ((v[2] - v[0]) / v[1] + 1.0 > VARY_LIMIT) {
		diag_error(r->diag, &it->value->loc, "vary %s: %.3g values is more than the limit of %d", p->name,
		           floor((v[2] - v[0]) / v[1] + 1e-9) + 1.0, VARY_LIMIT);
		return -1;
	}
	a->vary = vary;
	a->has_vary = 1;
	return 0;
}

/* set P = VALUE;  a param for this analysis only */
static int read_set(Resolver *r, BlockValues *bv, LocalField *q)
{
	Analysis *a = bv->target;
	const Item *it = q->item;
	const Param *p = find_param(r, it->name, &it->name_loc);
	double si;
	if (!p || param_value(r, bv, p, it->value, &si))
		return -1;
	if (a->n_sets == DECLARE_ANALYSIS_MAX_SETS) {
		diag_error(r->diag, &it->name_loc, "more than %d params set in one analysis", DECLARE_ANALYSIS_MAX_SETS);
		return -1;
	}
	for (int j = 0; j < a->n_sets; j++)
		if (a->sets[j].param == p) {
			diag_error(r->diag, &it->name_loc, "'set %s' is given twice", it->name);
			return -1;
		}
	if (a->has_vary && a->vary.param == p) {
		diag_error(r->diag, &it->name_loc, "'%s' is varied: it cannot also be set", it->name);
		return -1;
	}
	if (!a->sets)
		a->sets = arena_alloc(r->arena, sizeof *a->sets * (size_t)(bv->n_quals + 1));
	a->sets[a->n_sets++] = (AnalysisSet){p, si, it->name_loc};
	return 0;
}

/* rtol = R; atol = A;  a tolerance of portnet test: finite, not negative */
static int read_tolerance(Resolver *r, BlockValues *bv, LocalField *f)
{
	Analysis *a = bv->target;
	double v = f->value.v[0];
	if (!(v >= 0.0) || isinf(v)) {
		diag_error(r->diag, &f->loc, "%s: %s must be a finite number >= 0", bv->what, f->name);
		return -1;
	}
	if (!strcmp(f->name, "rtol")) {
		a->rtol = v;
		a->has_rtol = 1;
	} else {
		a->atol = v;
		a->has_atol = 1;
	}
	return 0;
}

/* golden_every = N;  the golden keeps rows 1, 1 + N, 1 + 2N, ... of the result */
static int read_golden_every(Resolver *r, BlockValues *bv, LocalField *f)
{
	Analysis *a = bv->target;
	return whole_number(r, bv, f->item->value, "golden_every", 1, 1000000, &a->golden_every);
}

/* ---- the kinds ------------------------------------------------------------------------------ */
#define FROM {"from", "an input of the netlist", 0, 0, 1, FIELD_NAME, NULL}
#define TO {"to", "an output of the netlist", 0, 0, 1, FIELD_NAME, NULL}
#define FREQ {"freq", "log(START, STOP, N) or lin(START, STOP, N)", 0, 0, 1, FIELD_FORM, read_freq}
#define VARY(required) {"vary", "vary PARAM = START : STEP : STOP;", 0, 0, required, FIELD_QUALIFIED, read_vary}
#define SET {"set", "set PARAM = VALUE;", 0, 0, 0, FIELD_QUALIFIED, read_set}
#define FILES {"output", "NAME.csv", 0, 0, 0, FIELD_FILE, NULL}, {"plot", "NAME.svg", 0, 0, 0, FIELD_FILE, NULL}, GOLDEN
/* portnet test: the golden file and its tolerances (atol in the units of the CSV's columns,
 * which are SI and Hz: any dimension) */
#define GOLDEN {"golden", "NAME.csv", 0, 0, 0, FIELD_FILE, NULL}, {"rtol", "1", 1, 1, 0, FIELD_VALUE, read_tolerance}, \
	{"atol", "*", 1, 1, 0, FIELD_VALUE, read_tolerance}, {"golden_every", "1", 1, 1, 0, FIELD_FORM, read_golden_every}

/* Table order is the order of the checks, hence of the messages. */
static const FieldSpec sweep_fields[] = {
	FROM, TO, FREQ,
	{"show", "sigma, channel(I, J), peak(sigma) or peak(channel(I, J))", 0, 0, 0, FIELD_FORM, read_show},
	VARY(0), SET, FILES, FIELD_SPEC_END};
static const FieldSpec campbell_fields[] = {
	VARY(1), {"band", "(FMIN, FMAX)", 0, 0, 0, FIELD_FORM, read_band}, SET, FILES, FIELD_SPEC_END};
static const FieldSpec pointing_fields[] = {
	FROM, TO, FILES, VARY(0), FREQ,
	{"coefficients", "5 harmonic coefficients a, MODEL §13", 0, 0, 1, FIELD_FORM, read_coefficients},
	{"t_delta", "s", 1, 1, 0, FIELD_VALUE, NULL}, {"eps_max", "rad", 1, 1, 1, FIELD_VALUE, NULL},
	{"normalisation", "fixed or envelope", 0, 0, 1, FIELD_NAME, NULL}, {"speed", "rad/s", 1, 1, 0, FIELD_VALUE, NULL},
	FIELD_SPEC_END};
static const FieldSpec harmonic_fields[] = {
	FROM, TO, FILES, VARY(1), {"Us", "kg*m", 1, 1, 1, FIELD_VALUE, NULL}, {"Ud", "kg*m^2", 1, 1, 1, FIELD_VALUE, NULL},
	{"alpha_z", "1", 1, 1, 0, FIELD_VALUE, NULL}, FIELD_SPEC_END};

static double scalar(const BlockValues *bv, const char *name, double fallback)
{
	const LocalField *f = fields_get(bv, name);
	return f ? f->value.v[0] : fallback;
}

static const char *text(const BlockValues *bv, const char *name)
{
	const LocalField *f = fields_get(bv, name);
	return f ? f->text : NULL;
}

/* What the rules did not already write, once every field has been read and checked. */
static int finish_pointing(Resolver *r, const BlockValues *bv, Analysis *a)
{
	a->t_delta = scalar(bv, "t_delta", 0.1);
	a->eps_max = scalar(bv, "eps_max", 0);
	a->has_speed = fields_get(bv, "speed") != NULL;
	a->speed = scalar(bv, "speed", 0);
	a->speed_uncertain = a->has_speed && fields_get(bv, "speed")->value.dep != 0;
	const LocalField *norm = fields_get(bv, "normalisation");
	if (strcmp(norm->text, "fixed") && strcmp(norm->text, "envelope")) {
		diag_error(r->diag, &norm->loc, "%s: normalisation is 'fixed' or 'envelope', not '%s'", bv->what, norm->text);
		return -1;
	}
	a->envelope = !strcmp(norm->text, "envelope");
	if (!a->envelope && !a->has_speed && !a->has_vary) {
		diag_error(r->diag, &a->loc, "%s: the fixed normalisation needs the wheel speed: 'speed = Omega;' or a 'vary'", bv->what);
		return -1;
	}
	/* the margin is eps_max / (|W_RPE| sigma): a zero requirement or window leaves none */
	if (!(a->eps_max > 0)) {
		diag_error(r->diag, &fields_get(bv, "eps_max")->loc, "%s: eps_max must be positive", bv->what);
		return -1;
	}
	if (!(a->t_delta > 0)) {
		diag_error(r->diag, &fields_get(bv, "t_delta")->loc, "%s: t_delta must be positive", bv->what);
		return -1;
	}
	return 0;
}

/* from and to name a top-level input and output (the model's groups). The wording of the two
 * cases is the one tests pin (check and run said them before the resolver read the blocks). */
static int check_group(Resolver *r, int input, const char *name, const Loc *loc)
{
	const Netlist *net = r->net;
	int n = input ? net->n_inputs : net->n_outputs;
	const char **names = arena_alloc(r->arena, sizeof *names * (size_t)(n + 1));
	const char *list = "";
	for (int i = 0; i < n; i++) {
		names[i] = input ? net->inputs[i].name : net->outputs[i].name;
		if (!strcmp(names[i], name))
			return 0;
		list = arena_printf(r->arena, "%s%s%s", list, i ? ", " : "", names[i]);
	}
	const char *kind = input ? "input" : "output", *near = diag_nearest(name, names, n);
	if (near)
		diag_error(r->diag, loc, "no %s '%s' in the netlist; did you mean '%s'? (it has %s)", kind, name, near, list);
	else
		diag_error(r->diag, loc, "the netlist has no %s '%s'", kind, name);
	return -1;
}

static const struct {
	const char *keyword;
	AnalysisKind kind;
	const FieldSpec *fields;
	const char *what;     /* how messages name a block of the kind (the wording tests pin) */
} analysis_kinds[] = {
	{"sweep", AN_SWEEP, sweep_fields, "analysis sweep '%s'"},
	{"campbell", AN_CAMPBELL, campbell_fields, "analysis campbell '%s'"},
	{"pointing", AN_POINTING, pointing_fields, "analysis '%s'"},
	{"harmonic", AN_HARMONIC, harmonic_fields, "harmonic analysis '%s'"},
};
enum { N_ANALYSIS_KINDS = sizeof analysis_kinds / sizeof analysis_kinds[0] };

int declare_analysis_kind(const char *keyword)
{
	for (int i = 0; i < N_ANALYSIS_KINDS; i++)
		if (!strcmp(keyword, analysis_kinds[i].keyword))
			return i;
	return -1;
}

const char *const *declare_analysis_kind_names(int *n)
{
	static const char *names[N_ANALYSIS_KINDS];
	for (int i = 0; i < N_ANALYSIS_KINDS; i++)
		names[i] = analysis_kinds[i].keyword;
	*n = N_ANALYSIS_KINDS;
	return names;
}

/* The frequency points of the block's curves together, against the budget (budget.h). */
static int over_budget(Resolver *r, const Analysis *a)
{
	if (!a->has_vary || a->freq.n <= 0)
		return 0;
	const AnalysisVary *v = &a->vary;
	double values = floor((v->si[2] - v->si[0]) / v->si[1] + 1e-9) + 1, points = values * a->freq.n;
	if (points <= BUDGET_MAX_EVALUATIONS)
		return 0;
	diag_error(r->diag, &a->loc, "analysis '%s': %.0f values of %s times %d frequencies is %.3g points, more than "
	           "the limit of %d", a->name, values, v->param->name, a->freq.n, points, BUDGET_MAX_EVALUATIONS);
	return 1;
}

int declare_analysis_block(Resolver *r, Scope *s, const Block *b)
{
	int kind = declare_analysis_kind(b->keyword);
	if (kind < 0)
		die("declare_analysis_block: '%s' is not an analysis kind", b->keyword);
	/* --analysis NAME picks blocks by name: two of one name would both run */
	for (int i = 0; i < r->net->n_analyses; i++)
		if (!strcmp(r->net->analyses[i].name, b->name)) {
			diag_error(r->diag, &b->name_loc, "analysis '%s' is declared twice", b->name);
			diag_note(r->diag, &r->net->analyses[i].loc, "the first '%s' is here", b->name);
			return -1;
		}
	Analysis a = {0};
	a.kind = analysis_kinds[kind].kind;
	a.block = b;
	a.name = b->name;
	a.loc = b->name_loc;
	BlockValues *bv = arena_alloc(r->arena, sizeof *bv);
	bv->what = arena_printf(r->arena, analysis_kinds[kind].what, b->name);
	bv->analysis = 1;
	bv->target = &a;
	const FieldSpec *specs = analysis_kinds[kind].fields;
	int status = fields_read(r, s, b, specs, bv) | fields_check(r, &b->name_loc, specs, bv);
	if (!status && bv->n_blocks) {
		diag_error(r->diag, &bv->blocks[0]->block->keyword_loc, "%s: unexpected block '%s'", bv->what,
		           bv->blocks[0]->block->keyword);
		status = -1;
	}
	if (status)
		return -1;
	const LocalField *from = fields_get(bv, "from"), *to = fields_get(bv, "to");
	a.from = text(bv, "from");
	a.to = text(bv, "to");
	if (from)
		a.from_loc = from->loc;
	if (to)
		a.to_loc = to->loc;
	const LocalField *output = fields_get(bv, "output"), *plot = fields_get(bv, "plot");
	a.output = text(bv, "output");
	a.plot = text(bv, "plot");
	a.golden = text(bv, "golden");
	if (a.golden)
		a.golden_loc = fields_get(bv, "golden")->loc;
	if (!a.golden_every)
		a.golden_every = 1;
	if (output)
		a.output_loc = output->loc;
	if (plot)
		a.plot_loc = plot->loc;
	if (a.kind == AN_POINTING && finish_pointing(r, bv, &a))
		return -1;
	if (a.kind == AN_HARMONIC) {
		a.Us = scalar(bv, "Us", 0);
		a.Ud = scalar(bv, "Ud", 0);
		a.alpha_z = scalar(bv, "alpha_z", 0.2);   /* MODEL §7 */
	}
	if (a.from && (check_group(r, 1, a.from, &a.from_loc) || check_group(r, 0, a.to, &a.to_loc)))
		return -1;
	if (over_budget(r, &a))
		return -1;
	Netlist *net = r->net;
	Analysis *slot = scope_push(r, (void **)&net->analyses, &net->n_analyses, &r->cap_analyses, sizeof *slot);
	*slot = a;
	return 0;
}
