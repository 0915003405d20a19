/* test_parse.c — the parser on every construct of the language: each case parses a string
 * and compares the tree, printed as an S-expression, with the expected one; further cases
 * check numbers, unit text and locations field by field. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "assert_close.h"
#include "ast.h"
#include "units.h"

/* ---- printing the tree -------------------------------------------------------------
 * Numbers print as written, units in brackets ([N*m/rad]), paths dotted, blocks in braces,
 * everything else as (head operands...). */
static void put_path(FILE *f, const Path *p)
{
	for (int i = 0; i < p->n; i++)
		fprintf(f, "%s%s", i ? "." : "", p->names[i]);
}

static void put_expr(FILE *f, const Expr *e)
{
	switch (e->kind) {
	case EX_NUM: fputs(e->text, f); return;
	case EX_NAME: put_path(f, e->path); return;
	case EX_UNIT: fprintf(f, "[%s]", e->text); return;
	case EX_WITHUNIT: fputs("(unit", f); break;
	case EX_NEG: fputs("(neg", f); break;
	case EX_BINOP: fprintf(f, "(%c", e->op); break;
	case EX_CALL: fprintf(f, "(%s", e->text); break;
	case EX_TUPLE: fputs("(tuple", f); break;
	case EX_MATRIX: fprintf(f, "(matrix %dx%d", e->rows, e->cols); break;
	case EX_RANGE: fputs("(range", f); break;
	case EX_STRING: fprintf(f, "\"%s\"", e->text); return;
	}
	for (int i = 0; i < e->n; i++) {
		fputc(' ', f);
		put_expr(f, e->a[i]);
	}
	fputc(')', f);
}

static void put_block(FILE *f, const Block *b)
{
	fprintf(f, "{%s", b->keyword);
	if (b->name)
		fprintf(f, " %s", b->name);
	for (int i = 0; i < b->n_items; i++) {
		const Item *it = b->items[i];
		fputc(' ', f);
		if (it->kind == IT_BLOCK) {
			put_block(f, it->block);
			continue;
		}
		fprintf(f, "(%s%s%s ", it->kind == IT_QUALIFIED ? it->qualifier : "",
		        it->kind == IT_QUALIFIED ? " " : "", it->name);
		put_expr(f, it->value);
		fputc(')', f);
	}
	fputc('}', f);
}

static void put_stmts(FILE *f, int n, Stmt *const *stmts);

static void put_stmt(FILE *f, const Stmt *s)
{
	static const char *const kinds[] = { "param", "include", "element", "frame", "analysis",
		"module", "instance", "connect", "clamp", "motor", "port", "input", "output" };
	static const char *const placements[] = { "at", "rotate", "frame", "mate" };
	fprintf(f, "(%s", kinds[s->kind]);
	switch (s->kind) {
	case ST_PARAM:
		fprintf(f, " %s ", s->name);
		put_expr(f, s->value);
		break;
	case ST_INCLUDE:
		fprintf(f, " \"%s\"", s->name);
		break;
	case ST_ELEMENT: case ST_FRAME: case ST_ANALYSIS:
		fputc(' ', f);
		put_block(f, s->block);
		break;
	case ST_MODULE:
		fprintf(f, " %s (", s->name);
		for (int i = 0; i < s->module->n_formals; i++) {
			const Arg *a = &s->module->formals[i];
			fprintf(f, "%s%s", i ? " " : "", a->name);
			if (a->value) {
				fputc('=', f);
				put_expr(f, a->value);
			}
		}
		fputc(')', f);
		if (s->module->n_stmts) {
			fputc(' ', f);
			put_stmts(f, s->module->n_stmts, s->module->stmts);
		}
		break;
	case ST_INSTANCE:
		fprintf(f, " %s %s (", s->name, s->module_name);
		for (int i = 0; i < s->n_args; i++) {
			fputs(i ? " " : "", f);
			if (s->args[i].name)
				fprintf(f, "%s=", s->args[i].name);
			put_expr(f, s->args[i].value);
		}
		fputc(')', f);
		for (int i = 0; i < s->n_placements; i++) {
			const Placement *p = &s->placements[i];
			fprintf(f, " %s ", placements[p->kind]);
			if (p->value)
				put_expr(f, p->value);
			if (p->name)
				fputs(p->name, f);
			if (p->target) {
				fputs(" on ", f);
				put_path(f, p->target);
			}
		}
		break;
	default:
		fprintf(f, " %s", s->name ? s->name : "-");
		if (s->a) {
			fputc(' ', f);
			put_path(f, s->a);
		}
		if (s->b) {
			fputc(' ', f);
			put_path(f, s->b);
		}
	}
	fputc(')', f);
}

static void put_stmts(FILE *f, int n, Stmt *const *stmts)
{
	for (int i = 0; i < n; i++) {
		if (i)
			fputc(' ', f);
		put_stmt(f, stmts[i]);
	}
}

/* ---- fixtures ------------------------------------------------------------------------ */
typedef struct {
	Arena arena;
	Diag diag;
	char *messages;
	size_t size;
	FILE *out;
	Unit unit;
	char *printed;
} Fixture;

static int setup(void **state)
{
	Fixture *fx = calloc(1, sizeof *fx);
	arena_init(&fx->arena);
	fx->out = open_memstream(&fx->messages, &fx->size);
	diag_init(&fx->diag, fx->out);
	*state = fx;
	return 0;
}

static int teardown(void **state)
{
	Fixture *fx = *state;
	fclose(fx->out);
	free(fx->messages);
	free(fx->printed);
	diag_free(&fx->diag);
	arena_free(&fx->arena);
	free(fx);
	return 0;
}

static const char *messages(Fixture *fx)
{
	fflush(fx->out);
	return fx->messages;
}

/* Parses text, which must be correct, and returns the tree printed. */
static const char *parse(Fixture *fx, const char *text)
{
	int status = parse_string(&fx->arena, &fx->diag, "t.pn", text, &fx->unit);
	assert_string_equal(messages(fx), "");
	assert_int_equal(status, 0);
	free(fx->printed);
	size_t size;
	FILE *f = open_memstream(&fx->printed, &size);
	put_stmts(f, fx->unit.n_stmts, fx->unit.stmts);
	fclose(f);
	return fx->printed;
}

/* The printed value of `param x = text;`. */
static const char *expr(Fixture *fx, const char *text)
{
	char buf[512];
	snprintf(buf, sizeof buf, "param x = %s;", text);
	const char *printed = parse(fx, buf);
	assert_true(strncmp(printed, "(param x ", 9) == 0);
	static char value[512];
	snprintf(value, sizeof value, "%.*s", (int)strlen(printed) - 10, printed + 9);
	return value;
}

static const Expr *param_value(Fixture *fx, int i)
{
	assert_true(i < fx->unit.n_stmts);
	assert_int_equal(fx->unit.stmts[i]->kind, ST_PARAM);
	return fx->unit.stmts[i]->value;
}

/* A macro, so that a failure names the line of the check. */
#define assert_loc(where, want_line, want_col, want_len) \
	do { \
		Loc loc_ = (where); \
		assert_string_equal(loc_.file, "t.pn"); \
		assert_int_equal(loc_.line, (want_line)); \
		assert_int_equal(loc_.col, (want_col)); \
		assert_int_equal(loc_.len, (want_len)); \
	} while (0)

/* ---- lexical structure ------------------------------------------------------------ */
static void test_numbers(void **state)
{
	Fixture *fx = *state;
	parse(fx, "param a = 1; param b = 2.5; param c = .5; param d = 7.861e6; param e = 1e-3;"
	          " param f = 3.; param p7 = 2E+2; param p8 = 1.5e-310;");
	static const double want[] = { 1, 2.5, .5, 7.861e6, 1e-3, 3., 2e2, 1.5e-310 };
	static const char *const text[] = { "1", "2.5", ".5", "7.861e6", "1e-3", "3.", "2E+2", "1.5e-310" };
	for (int i = 0; i < 8; i++) {
		const Expr *e = param_value(fx, i);
		assert_int_equal(e->kind, EX_NUM);
		assert_close(e->num, want[i], 0, 0);
		assert_string_equal(e->text, text[i]);
		assert_int_equal(e->depth, 1);
	}
}

static void test_units_are_one_token(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(expr(fx, "31.6 g*m^2"), "(unit 31.6 [g*m^2])");
	assert_string_equal(expr(fx, "2.026e3 N*m/rad"), "(unit 2.026e3 [N*m/rad])");
	assert_string_equal(expr(fx, "512 N*s/m"), "(unit 512 [N*s/m])");
	assert_string_equal(expr(fx, "63e-3 kg*m^2"), "(unit 63e-3 [kg*m^2])");
	assert_string_equal(expr(fx, "3 rad/s"), "(unit 3 [rad/s])");
	assert_string_equal(expr(fx, "2 s^-1"), "(unit 2 [s^-1])");
	assert_string_equal(expr(fx, "1 kHz"), "(unit 1 [kHz])");
	assert_string_equal(expr(fx, "5 mN"), "(unit 5 [mN])");
	assert_string_equal(expr(fx, "2m"), "(unit 2 [m])");
	assert_string_equal(expr(fx, "10 min + 1 h"), "(+ (unit 10 [min]) (unit 1 [h]))");
	/* a unit alone means one of it, so it can multiply */
	assert_string_equal(expr(fx, "x*m"), "(* x [m])");
	assert_string_equal(expr(fx, "1e-3*m/s"), "(* 1e-3 [m/s])");
	/* longest match: a name that starts like a unit is a name */
	assert_string_equal(expr(fx, "mass"), "mass");
	assert_string_equal(expr(fx, "Nm"), "Nm");
	assert_string_equal(expr(fx, "m_2"), "m_2");
	assert_string_equal(expr(fx, "g*mass"), "(* [g] mass)");
	assert_string_equal(expr(fx, "N*m/radius"), "(/ [N*m] radius)");
	assert_string_equal(expr(fx, "g*mm"), "[g*mm]");
	assert_string_equal(expr(fx, "mass*m"), "(* mass [m])");
	assert_string_equal(expr(fx, "m^2*kg*x"), "(* [m^2*kg] x)");
}

/* units_si_text (the unit portnet writes for a param declared without one) reads back as one
 * unit token with the same dimension and an SI scale of exactly 1. */
static void test_si_unit_text_reads_back(void **state)
{
	Fixture *fx = *state;
	static const char *const from[] = {"Hz", "N/m", "N*m/rad", "kg*m^2", "s^-1", "m/s/kg", "rad^-1*s^-2", "mN*s/m"};
	static const char *const want[] = {"rad/s", "kg/s^2", "kg*m^2/s^2/rad", "kg*m^2", "s^-1", "m/kg/s", "s^-2*rad^-1", "kg/s"};
	for (size_t i = 0; i < sizeof from / sizeof from[0]; i++) {
		double scale;
		Dim dim, back;
		char bad[32], buf[64], lexed[96];
		assert_int_equal(units_parse(from[i], &scale, &dim, bad, sizeof bad), 0);
		const char *si = units_si_text(dim, buf, sizeof buf);
		assert_non_null(si);
		assert_string_equal(si, want[i]);
		assert_int_equal(units_parse(si, &scale, &back, bad, sizeof bad), 0);
		assert_true(dim_equal(dim, back));
		assert_true(scale == 1.0);
		snprintf(lexed, sizeof lexed, "2 %s", si);
		char expected[96];
		snprintf(expected, sizeof expected, "(unit 2 [%s])", si);
		assert_string_equal(expr(fx, lexed), expected);
	}
	char buf[64];
	assert_string_equal(units_si_text(dim_none, buf, sizeof buf), "");
	Dim root_kg = dim_none;
	root_kg.half[DIM_KG] = 1;   /* sqrt(kg): no unit text for it */
	assert_null(units_si_text(root_kg, buf, sizeof buf));
	assert_null(units_si_text((Dim){{42, 0, 0, 0}}, buf, sizeof buf));   /* m^21: units_parse stops at ^20 */
	assert_non_null(units_si_text((Dim){{40, 0, 0, 0}}, buf, sizeof buf));
	assert_null(units_si_text((Dim){{4, 2, -4, -2}}, buf, 8));   /* too small a buffer */
}

static void test_unit_location(void **state)
{
	Fixture *fx = *state;
	parse(fx, "param i = diag(31.6, 31.6, 128.9) g*m^2;");
	const Expr *e = param_value(fx, 0);
	assert_int_equal(e->kind, EX_WITHUNIT);
	assert_loc(e->loc, 1, 11, 29);
	assert_int_equal(e->a[1]->kind, EX_UNIT);
	assert_string_equal(e->a[1]->text, "g*m^2");
	assert_loc(e->a[1]->loc, 1, 35, 5);
	assert_int_equal(e->a[0]->kind, EX_CALL);
	assert_loc(e->a[0]->loc, 1, 11, 23);
}

static void test_comments_and_whitespace(void **state)
{
	Fixture *fx = *state;
	const char *printed = parse(fx, "# a comment\r\n\tparam a = 1;  # another\r\n\f# x = ;\n"
	                                "param\tb\t=\t2 ;");
	assert_string_equal(printed, "(param a 1) (param b 2)");
	/* a tab is one column */
	assert_loc(fx->unit.stmts[0]->loc, 2, 2, 12);
	assert_loc(fx->unit.stmts[1]->name_loc, 4, 7, 1);
	assert_loc(fx->unit.stmts[1]->value->loc, 4, 11, 1);
}

static void test_empty_input(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse(fx, ""), "");
	assert_string_equal(parse(fx, "# nothing\n\n"), "");
	assert_string_equal(parse(fx, ";;"), "");
	assert_int_equal(fx->unit.n_stmts, 0);
	assert_string_equal(fx->unit.path, "t.pn");
}

/* ---- expressions ------------------------------------------------------------------ */
static void test_precedence(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(expr(fx, "1 + 2 * 3"), "(+ 1 (* 2 3))");
	assert_string_equal(expr(fx, "a - b - c"), "(- (- a b) c)");
	assert_string_equal(expr(fx, "a / b * c"), "(* (/ a b) c)");
	assert_string_equal(expr(fx, "(1 + 2) * 3"), "(* (+ 1 2) 3)");
	assert_string_equal(expr(fx, "-2^2"), "(neg (^ 2 2))");
	assert_string_equal(expr(fx, "2^3^2"), "(^ 2 (^ 3 2))");
	assert_string_equal(expr(fx, "2^-1"), "(^ 2 (neg 1))");
	assert_string_equal(expr(fx, "-a * b"), "(* (neg a) b)");
	assert_string_equal(expr(fx, "a - -b"), "(- a (neg b))");
	assert_string_equal(expr(fx, "+a"), "a");
	assert_string_equal(expr(fx, "a_i * Omega^2"), "(* a_i (^ Omega 2))");
	/* a unit binds to what is right before it */
	assert_string_equal(expr(fx, "-4.2 cm"), "(neg (unit 4.2 [cm]))");
	assert_string_equal(expr(fx, "1 / 2 s"), "(/ 1 (unit 2 [s]))");
	assert_string_equal(expr(fx, "2 m * 3"), "(* (unit 2 [m]) 3)");
}

static void test_calls_tuples_matrices(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(expr(fx, "f()"), "(f)");
	assert_string_equal(expr(fx, "sqrt(2)"), "(sqrt 2)");
	assert_string_equal(expr(fx, "log(1 Hz, 1 kHz, 2000)"),
	                    "(log (unit 1 [Hz]) (unit 1 [kHz]) 2000)");
	assert_string_equal(expr(fx, "rot(z, 45 deg)"), "(rot z (unit 45 [deg]))");
	assert_string_equal(expr(fx, "(x)"), "x");
	assert_string_equal(expr(fx, "(0, 0, -9.18 cm)"), "(tuple 0 0 (neg (unit 9.18 [cm])))");
	assert_string_equal(expr(fx, "(1, 2, 3) cm"), "(unit (tuple 1 2 3) [cm])");
	assert_string_equal(expr(fx, "diag(1, 2, 3) kg"), "(unit (diag 1 2 3) [kg])");
	assert_string_equal(expr(fx, "[1, 2; 3, 4; 5, 6]"), "(matrix 3x2 1 2 3 4 5 6)");
	assert_string_equal(expr(fx, "[1, 2, 3]"), "(matrix 1x3 1 2 3)");
	assert_string_equal(expr(fx, "[1; 2]"), "(matrix 2x1 1 2)");
	assert_string_equal(expr(fx, "[(1, 2), f(x)]"), "(matrix 1x2 (tuple 1 2) (f x))");
}

static void test_range(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(expr(fx, "0 Hz : 10 Hz : 50 Hz"),
	                    "(range (unit 0 [Hz]) (unit 10 [Hz]) (unit 50 [Hz]))");
	assert_string_equal(expr(fx, "1 + 1 : 2 * 1 : 10"), "(range (+ 1 1) (* 2 1) 10)");
	assert_string_equal(expr(fx, "(0 : 1 : 2, 3)"), "(tuple (range 0 1 2) 3)");
}

static void test_paths(void **state)
{
	Fixture *fx = *state;
	parse(fx, "param p = hub.O.acc;");
	const Expr *e = param_value(fx, 0);
	assert_int_equal(e->kind, EX_NAME);
	const Path *p = e->path;
	assert_int_equal(p->n, 3);
	assert_string_equal(p->names[0], "hub");
	assert_string_equal(p->names[1], "O");
	assert_string_equal(p->names[2], "acc");
	assert_loc(p->locs[0], 1, 11, 3);
	assert_loc(p->locs[1], 1, 15, 1);
	assert_loc(p->locs[2], 1, 17, 3);
	assert_loc(p->loc, 1, 11, 9);
	assert_loc(e->loc, 1, 11, 9);
}

static void test_expression_locations_and_depth(void **state)
{
	Fixture *fx = *state;
	parse(fx, "param x =\n  a + b * -c;");
	const Expr *e = param_value(fx, 0);
	assert_int_equal(e->kind, EX_BINOP);
	assert_int_equal(e->op, '+');
	assert_loc(e->loc, 2, 3, 10);
	assert_loc(e->a[1]->loc, 2, 7, 6);
	assert_loc(e->a[1]->a[1]->loc, 2, 11, 2);
	assert_int_equal(e->depth, 4);
	/* a statement over several lines underlines the rest of its first line */
	assert_loc(fx->unit.stmts[0]->loc, 1, 1, 9);
}

static void test_deep_but_within_limits(void **state)
{
	Fixture *fx = *state;
	char text[4096];
	int n = snprintf(text, sizeof text, "param x = ");
	for (int i = 0; i < 256; i++)
		text[n++] = '(';
	text[n++] = '1';
	for (int i = 0; i < 256; i++)
		text[n++] = ')';
	snprintf(text + n, sizeof text - (size_t)n, ";");
	assert_string_equal(parse(fx, text), "(param x 1)");
	n = snprintf(text, sizeof text, "param x = ");
	for (int i = 0; i < 255; i++)
		n += snprintf(text + n, sizeof text - (size_t)n, "- ");
	snprintf(text + n, sizeof text - (size_t)n, "1;");
	parse(fx, text);
	assert_int_equal(param_value(fx, 0)->depth, 256);
}

static void test_parse_expr_string(void **state)
{
	Fixture *fx = *state;
	Expr *e = parse_expr_string(&fx->arena, &fx->diag, "--param Omega", "30 Hz");
	assert_non_null(e);
	assert_int_equal(e->kind, EX_WITHUNIT);
	assert_close(e->a[0]->num, 30, 0, 0);
	assert_string_equal(e->a[1]->text, "Hz");
	assert_string_equal(e->loc.file, "--param Omega");
	assert_string_equal(messages(fx), "");
	assert_null(parse_expr_string(&fx->arena, &fx->diag, "--param Omega", "30 Hz;"));
	assert_int_equal(fx->diag.errors, 1);
}

/* ---- statements ------------------------------------------------------------------- */
static void test_param_and_include(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse(fx, "param Omega = 30 Hz;\ninclude \"lib/rwa.pn\";\n"
	                              "include \"a \\\"q\\\" \\\\ b\";"),
	                    "(param Omega (unit 30 [Hz])) (include \"lib/rwa.pn\") "
	                    "(include \"a \"q\" \\ b\")");
	const Stmt *s = fx->unit.stmts[1];
	assert_loc(s->loc, 2, 1, 21);
	assert_loc(s->name_loc, 2, 9, 12);
}

static void test_elements_and_items(void **state)
{
	Fixture *fx = *state;
	const char *printed = parse(fx,
		"body plate { mass = 2.02 kg; inertia = diag(31.6, 31.6, 128.9) g*m^2;\n"
		"             com = (0, 0, 0); port P = com; port C = com; }\n"
		"spring bearing { at = (0, 0, 0.94 cm); frame = F; on = x; input = u; output = y;"
		" port = p; }\n"
		"appendage solar { mode { freq = 0.6 Hz; } mode second { damping = 0.001; } }\n");
	assert_string_equal(printed,
		"(element {body plate (mass (unit 2.02 [kg])) (inertia (unit (diag 31.6 31.6 128.9) [g*m^2]))"
		" (com (tuple 0 0 0)) (port P com) (port C com)}) "
		"(element {spring bearing (at (tuple 0 0 (unit 0.94 [cm]))) (frame F) (on x) (input u)"
		" (output y) (port p)}) "
		"(element {appendage solar {mode (freq (unit 0.6 [Hz]))} {mode second (damping 0.001)}})");
	const Stmt *s = fx->unit.stmts[0];
	assert_int_equal(s->kind, ST_ELEMENT);
	assert_string_equal(s->block->keyword, "body");
	assert_loc(s->block->keyword_loc, 1, 1, 4);
	assert_string_equal(s->block->name, "plate");
	assert_loc(s->block->name_loc, 1, 6, 5);
	assert_loc(s->block->loc, 1, 1, 69);
	assert_int_equal(s->block->n_items, 5);
	const Item *it = s->block->items[3];
	assert_int_equal(it->kind, IT_QUALIFIED);
	assert_string_equal(it->qualifier, "port");
	assert_loc(it->qualifier_loc, 2, 31, 4);
	assert_string_equal(it->name, "P");
	assert_loc(it->name_loc, 2, 36, 1);
	assert_loc(it->loc, 2, 31, 13);
	it = s->block->items[0];
	assert_int_equal(it->kind, IT_FIELD);
	assert_null(it->qualifier);
	assert_loc(it->name_loc, 1, 14, 4);
	const Block *mode = fx->unit.stmts[2]->block->items[0]->block;
	assert_int_equal(fx->unit.stmts[2]->block->items[0]->kind, IT_BLOCK);
	assert_string_equal(mode->keyword, "mode");
	assert_null(mode->name);
	assert_loc(mode->loc, 4, 19, 23);
}

static void test_qualified_items(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse(fx, "analysis sweep fig15 { from = rw1.d; to = acc;"
	                              " freq = log(1 Hz, 1 kHz, 2000);"
	                              " vary Omega = 10 Hz : 10 Hz : 50 Hz; show = sigma; }"),
	                    "(analysis {sweep fig15 (from rw1.d) (to acc)"
	                    " (freq (log (unit 1 [Hz]) (unit 1 [kHz]) 2000))"
	                    " (vary Omega (range (unit 10 [Hz]) (unit 10 [Hz]) (unit 50 [Hz])))"
	                    " (show sigma)})");
	const Stmt *s = fx->unit.stmts[0];
	assert_int_equal(s->kind, ST_ANALYSIS);
	assert_string_equal(s->block->keyword, "sweep");
	assert_loc(s->block->keyword_loc, 1, 10, 5);
	assert_string_equal(s->name, "fig15");
	assert_loc(s->loc, 1, 1, 129);
}

static void test_frame(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse(fx, "frame F { origin = (1, 2, 3) m; rotation = rot(z, 45 deg); }"),
	                    "(frame {frame F (origin (unit (tuple 1 2 3) [m]))"
	                    " (rotation (rot z (unit 45 [deg])))})");
	assert_int_equal(fx->unit.stmts[0]->kind, ST_FRAME);
}

static void test_module_and_instance(void **state)
{
	Fixture *fx = *state;
	const char *printed = parse(fx,
		"module rwa_isolated(Omega, k = 2 N/m) {\n"
		"  body plate { mass = 2 kg; }\n"
		"  connect plate.C -- bearing.P;\n"
		"  port base = iso.P;\n"
		"}\n"
		"module empty() { }\n"
		"instance rw1 = rwa_isolated(Omega, k = 3 N/m) at hub.O rotate rot(z, 45 deg)\n"
		"    frame F mate base on hub.O;\n"
		"instance rw2 = empty();\n");
	assert_string_equal(printed,
		"(module rwa_isolated (Omega k=(unit 2 [N/m])) (element {body plate (mass (unit 2 [kg]))})"
		" (connect - plate.C bearing.P) (port base iso.P)) "
		"(module empty ()) "
		"(instance rw1 rwa_isolated (Omega k=(unit 3 [N/m])) at hub.O"
		" rotate (rot z (unit 45 [deg])) frame F mate base on hub.O) "
		"(instance rw2 empty ())");
	const Stmt *m = fx->unit.stmts[0];
	assert_int_equal(m->kind, ST_MODULE);
	assert_loc(m->name_loc, 1, 8, 12);
	assert_int_equal(m->module->n_formals, 2);
	assert_null(m->module->formals[0].value);
	assert_loc(m->module->formals[1].name_loc, 1, 28, 1);
	assert_loc(m->module->close_loc, 5, 1, 1);
	assert_loc(m->loc, 1, 1, 39);
	const Stmt *in = fx->unit.stmts[2];
	assert_int_equal(in->kind, ST_INSTANCE);
	assert_loc(in->module_loc, 7, 16, 12);
	assert_int_equal(in->n_args, 2);
	assert_null(in->args[0].name);
	assert_string_equal(in->args[1].name, "k");
	assert_loc(in->args[1].name_loc, 7, 36, 1);
	assert_int_equal(in->n_placements, 4);
	assert_int_equal(in->placements[0].kind, PL_AT);
	assert_loc(in->placements[0].loc, 7, 47, 8);
	assert_int_equal(in->placements[1].kind, PL_ROTATE);
	assert_int_equal(in->placements[2].kind, PL_IN_FRAME);
	assert_loc(in->placements[2].name_loc, 8, 11, 1);
	assert_int_equal(in->placements[3].kind, PL_MATE);
	assert_string_equal(in->placements[3].name, "base");
	assert_loc(in->placements[3].target->loc, 8, 26, 5);
	assert_int_equal(fx->unit.stmts[3]->n_args, 0);
	assert_int_equal(fx->unit.stmts[3]->n_placements, 0);
}

static void test_connections_and_signals(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse(fx,
		"connect iso.C -- plate.P;\n"
		"clamp base = hub.O;\n"
		"clamp hub.P;\n"
		"motor Tm: wheel on plate;\n"
		"port base = iso.P;\n"
		"input d = wheel.disturbance;\n"
		"input Tm;\n"
		"output acc = hub.O.acc;\n"),
		"(connect - iso.C plate.P) (clamp base hub.O) (clamp - hub.P) (motor Tm wheel plate)"
		" (port base iso.P) (input d wheel.disturbance) (input Tm) (output acc hub.O.acc)");
	const Stmt *s = fx->unit.stmts[0];
	assert_loc(s->loc, 1, 1, 25);
	assert_loc(s->a->loc, 1, 9, 5);
	assert_loc(s->b->loc, 1, 18, 7);
	assert_null(fx->unit.stmts[2]->name);
	s = fx->unit.stmts[3];
	assert_int_equal(s->kind, ST_MOTOR);
	assert_string_equal(s->a->names[0], "wheel");
	assert_string_equal(s->b->names[0], "plate");
	assert_null(fx->unit.stmts[6]->a);
	assert_int_equal(fx->unit.stmts[7]->kind, ST_OUTPUT);
}

static void test_element_kinds_are_not_keywords(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse(fx, "flywheel wheel { speed = Omega; }\nparam body = 1;\n"
	                              "gain k { value = body; }"),
	                    "(element {flywheel wheel (speed Omega)}) (param body 1)"
	                    " (element {gain k (value body)})");
}

static void test_parse_file(void **state)
{
	Fixture *fx = *state;
	char path[] = "/tmp/test_parse_XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	const char text[] = "param a = 1;\nconnect a.P -- b.P;\n";
	FILE *f = fdopen(fd, "w");
	fputs(text, f);
	fclose(f);
	assert_int_equal(parse_file(&fx->arena, &fx->diag, path, NULL, &fx->unit), 0);
	remove(path);
	assert_int_equal(fx->unit.n_stmts, 2);
	assert_string_equal(fx->unit.path, path);
	assert_string_equal(fx->unit.stmts[1]->loc.file, path);
	assert_string_equal(messages(fx), "");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_numbers, setup, teardown),
		cmocka_unit_test_setup_teardown(test_units_are_one_token, setup, teardown),
		cmocka_unit_test_setup_teardown(test_si_unit_text_reads_back, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unit_location, setup, teardown),
		cmocka_unit_test_setup_teardown(test_comments_and_whitespace, setup, teardown),
		cmocka_unit_test_setup_teardown(test_empty_input, setup, teardown),
		cmocka_unit_test_setup_teardown(test_precedence, setup, teardown),
		cmocka_unit_test_setup_teardown(test_calls_tuples_matrices, setup, teardown),
		cmocka_unit_test_setup_teardown(test_range, setup, teardown),
		cmocka_unit_test_setup_teardown(test_paths, setup, teardown),
		cmocka_unit_test_setup_teardown(test_expression_locations_and_depth, setup, teardown),
		cmocka_unit_test_setup_teardown(test_deep_but_within_limits, setup, teardown),
		cmocka_unit_test_setup_teardown(test_parse_expr_string, setup, teardown),
		cmocka_unit_test_setup_teardown(test_param_and_include, setup, teardown),
		cmocka_unit_test_setup_teardown(test_elements_and_items, setup, teardown),
		cmocka_unit_test_setup_teardown(test_qualified_items, setup, teardown),
		cmocka_unit_test_setup_teardown(test_frame, setup, teardown),
		cmocka_unit_test_setup_teardown(test_module_and_instance, setup, teardown),
		cmocka_unit_test_setup_teardown(test_connections_and_signals, setup, teardown),
		cmocka_unit_test_setup_teardown(test_element_kinds_are_not_keywords, setup, teardown),
		cmocka_unit_test_setup_teardown(test_parse_file, setup, teardown),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
