/* test_diag.c — the exact text of diagnostics: the format and caret of diag.c itself, and
 * the messages of the lexer and parser (several errors per file, resynchronisation, the
 * unclosed block, stray bytes, numbers out of range, nesting limits). Diagnostics are
 * written to a memory stream and compared whole. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "ast.h"
#include "diag.h"

typedef struct {
	Arena arena;
	Diag diag;
	char *text;
	size_t size;
	FILE *out;
	Unit unit;
} Fixture;

static int setup(void **state)
{
	Fixture *fx = calloc(1, sizeof *fx);
	arena_init(&fx->arena);
	fx->out = open_memstream(&fx->text, &fx->size);
	diag_init(&fx->diag, fx->out);
	*state = fx;
	return 0;
}

static int teardown(void **state)
{
	Fixture *fx = *state;
	fclose(fx->out);
	free(fx->text);
	diag_free(&fx->diag);
	arena_free(&fx->arena);
	free(fx);
	return 0;
}

static const char *output(Fixture *fx)
{
	fflush(fx->out);
	return fx->text;
}

/* Starts the output afresh (the Diag keeps its sources and counts). */
static void restart_output(Fixture *fx)
{
	fclose(fx->out);
	free(fx->text);
	fx->out = open_memstream(&fx->text, &fx->size);
	fx->diag.out = fx->out;
}

static void add_source(Fixture *fx, const char *file, const char *text)
{
	diag_add_source(&fx->diag, file, text, strlen(text));
}

/* Parses text as t.pn: it must fail; returns what was printed. */
static const char *parse_errors(Fixture *fx, const char *text)
{
	assert_int_equal(parse_string(&fx->arena, &fx->diag, "t.pn", text, &fx->unit), -1);
	return output(fx);
}

/* ---- diag.c ------------------------------------------------------------------------- */
static void test_error_format(void **state)
{
	Fixture *fx = *state;
	add_source(fx, "netlists/rwa.pn", "# 1\n# 2\n# 3\n# 4\n# 5\n# 6\n# 7\n# 8\n# 9\n# 10\n# 11\n"
	                                  "connect bearing.P -- plate.P3;\n");
	Loc loc = { "netlists/rwa.pn", 12, 22, 8 };
	diag_error(&fx->diag, &loc, "unknown port '%s' of body '%s' (it has P, C)", "P3", "plate");
	assert_string_equal(output(fx),
		"netlists/rwa.pn:12:22: error: unknown port 'P3' of body 'plate' (it has P, C)\n"
		"   12 | connect bearing.P -- plate.P3;\n"
		"      |                      ^~~~~~~~\n");
	assert_int_equal(fx->diag.errors, 1);
}

static void test_warning_note_and_tabs(void **state)
{
	Fixture *fx = *state;
	add_source(fx, "a.pn", "body b {\n\tmass =\t2;\r\n}\n");
	Loc mass = { "a.pn", 2, 2, 4 }, two = { "a.pn", 2, 9, 1 };
	diag_warning(&fx->diag, &mass, "field '%s' is set twice", "mass");
	diag_note(&fx->diag, &two, "value %d here", 2);
	assert_string_equal(output(fx),
		"a.pn:2:2: warning: field 'mass' is set twice\n"
		"    2 | \tmass =\t2;\n"
		"      | \t^~~~\n"
		"a.pn:2:9: note: value 2 here\n"
		"    2 | \tmass =\t2;\n"
		"      | \t      \t^\n");
	assert_int_equal(fx->diag.warnings, 1);
	assert_int_equal(fx->diag.errors, 0);
}

static void test_without_location(void **state)
{
	Fixture *fx = *state;
	Loc nowhere = { NULL, 0, 0, 0 }, unquoted = { "other.pn", 3, 4, 1 };
	diag_error(&fx->diag, NULL, "no input file");
	diag_error(&fx->diag, &nowhere, "bad option '%s'", "--x");
	diag_note(&fx->diag, &unquoted, "the file was not read");
	assert_string_equal(output(fx),
		"portnet: error: no input file\n"
		"portnet: error: bad option '--x'\n"
		"other.pn:3:4: note: the file was not read\n");
}

/* A file name, a message and a source line that carry what a terminal acts on: ESC (a colour,
 * a window title), BEL, a newline (a forged line), CSI as a C1 control in UTF-8 (U+009B), the
 * right-to-left override U+202E, a byte that is not UTF-8. Each is shown as an escape in the
 * name and the message and as '?' in the quoted line; plain UTF-8 (e acute) stays (issue 17). */
static void test_terminal_controls_made_visible(void **state)
{
	Fixture *fx = *state;
	const char *file = "a\033[31m\n\302\233\342\200\256\377\303\251.pn";
	add_source(fx, file, "x \033]0;t\007 \302\233 \342\200\256 y;\n");
	Loc loc = { file, 1, 1, 1 };
	diag_error(&fx->diag, &loc, "unknown name '%s'", "b\033[2J\tc");
	assert_string_equal(output(fx),
		"a\\x1b[31m\\x0a\\u009b\\u202e\\xff\303\251.pn:1:1: error: unknown name 'b\\x1b[2J\\tc'\n"
		"    1 | x ?]0;t? ? ? y;\n"
		"      | ^\n");
	char buf[16];
	assert_string_equal(diag_visible(buf, sizeof buf, "\033\033\033\033\033"), "\\x1b\\x1b\\x1b\\x1");   /* cut to 15 bytes */
	assert_string_equal(diag_visible(buf, sizeof buf, "plain \\x1b"), "plain \\x1b");
}

static void test_caret_past_end_and_utf8(void **state)
{
	Fixture *fx = *state;
	add_source(fx, "u.pn", "# µ-radians: ± 3\nmass = 2\n");
	Loc end = { "u.pn", 2, 9, 1 }, pm = { "u.pn", 1, 15, 3 };
	diag_error(&fx->diag, &end, "expected ';'");
	diag_error(&fx->diag, &pm, "here");
	assert_string_equal(output(fx),
		"u.pn:2:9: error: expected ';'\n"
		"    2 | mass = 2\n"
		"      |         ^\n"
		"u.pn:1:15: error: here\n"
		"    1 | # µ-radians: ± 3\n"
		"      |              ^~\n");
}

/* A line over 200 bytes is shown as 200 bytes from 80 before the column, "..." at cuts. */
static void test_long_line_window(void **state)
{
	Fixture *fx = *state;
	char line[501], want[1024];
	for (int i = 0; i < 500; i++)
		line[i] = (char)('a' + i % 26);
	line[500] = '\0';
	add_source(fx, "long.pn", line);
	Loc middle = { "long.pn", 1, 150, 3 };
	diag_error(&fx->diag, &middle, "middle");
	snprintf(want, sizeof want, "long.pn:1:150: error: middle\n    1 | ...%.200s...\n"
	         "      |    %80s^~~\n", line + 69, "");
	assert_string_equal(output(fx), want);

	restart_output(fx);
	Loc near_end = { "long.pn", 1, 490, 20 };
	diag_error(&fx->diag, &near_end, "end");
	snprintf(want, sizeof want, "long.pn:1:490: error: end\n    1 | ...%s\n"
	         "      |    %189s^~~~~~~~~~~\n", line + 300, "");
	assert_string_equal(output(fx), want);
}

static void test_error_limit(void **state)
{
	Fixture *fx = *state;
	fx->diag.max_errors = 2;
	Loc loc = { NULL, 0, 0, 0 };
	for (int i = 1; i <= 4; i++) {
		diag_error(&fx->diag, &loc, "error %d", i);
		diag_note(&fx->diag, &loc, "note %d", i);
	}
	assert_string_equal(output(fx),
		"portnet: error: error 1\n"
		"portnet: note: note 1\n"
		"portnet: error: error 2\n"
		"portnet: note: note 2\n"
		"portnet: note: stopping after 2 errors\n");
	assert_int_equal(fx->diag.errors, 4);
}

static void test_nearest(void **state)
{
	(void)state;
	const char *const fields[] = { "stiffness", "damping", "at", "mass", NULL, "inertia" };
	assert_string_equal(diag_nearest("stiffnes", fields, 6), "stiffness");
	assert_string_equal(diag_nearest("dampign", fields, 6), "damping");
	assert_string_equal(diag_nearest("mas", fields, 6), "mass");
	assert_string_equal(diag_nearest("inertai", fields, 6), "inertia");
	assert_null(diag_nearest("speed", fields, 6));
	assert_null(diag_nearest("stif", fields, 6));
	const char *const ports[] = { "P", "C" };
	assert_string_equal(diag_nearest("P3", ports, 2), "P");
	assert_null(diag_nearest("Q12", ports, 2));
	assert_null(diag_nearest("x", ports, 0));
}

/* ---- lexer and parser messages ------------------------------------------------------ */
static void test_several_errors_resynchronised(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx,
		"body plate {\n"
		"  mass = 2 kg\n"
		"  inertia = diag(1, 2, 3) g*m^2;\n"
		"  port P = (0, 0, );\n"
		"}\n"
		"connect bearing.P -- plate.P3\n"
		"connect a -- b;\n"
		"param = 3;\n"
		"param ok = [1, 2; 3];\n"
		"connect c d;\n"),
		"t.pn:2:14: error: syntax error: expected ';' before 'inertia'\n"
		"    2 |   mass = 2 kg\n"
		"      |              ^\n"
		"t.pn:4:19: error: syntax error: unexpected ')', expected an expression\n"
		"    4 |   port P = (0, 0, );\n"
		"      |                   ^\n"
		"t.pn:6:30: error: syntax error: expected ';' before 'connect'\n"
		"    6 | connect bearing.P -- plate.P3\n"
		"      |                              ^\n"
		"t.pn:8:7: error: syntax error: unexpected '=', expected a name\n"
		"    8 | param = 3;\n"
		"      |       ^\n"
		"t.pn:9:19: error: matrix row 2 has 1 entry but row 1 has 2\n"
		"    9 | param ok = [1, 2; 3];\n"
		"      |                   ^\n"
		"t.pn:10:11: error: syntax error: unexpected identifier 'd', expected '--'\n"
		"   10 | connect c d;\n"
		"      |           ^\n");
	assert_int_equal(fx->diag.errors, 6);
	/* what parsed around the errors is kept */
	assert_int_equal(fx->unit.n_stmts, 3);
	assert_int_equal(fx->unit.stmts[0]->block->n_items, 1);
	assert_string_equal(fx->unit.stmts[0]->block->items[0]->name, "inertia");
	assert_string_equal(fx->unit.stmts[1]->a->names[0], "a");
	assert_string_equal(fx->unit.stmts[2]->name, "ok");
}

static void test_unclosed_block(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx,
		"param a = 1;\n"
		"body plate {\n"
		"  mass = 2 kg;\n"
		"  mode {\n"
		"    freq = 1 Hz;\n"
		"  }\n"
		"\n"),
		"t.pn:6:4: error: expected '}' to close 'body plate' opened at line 2\n"
		"    6 |   }\n"
		"      |    ^\n"
		"t.pn:2:1: note: 'body plate' opened here\n"
		"    2 | body plate {\n"
		"      | ^~~~~~~~~~~~\n");
}

/* An error just before the end still lets the unclosed block be named. */
static void test_unclosed_block_after_error(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx, "body plate {\n  mass = 2 kg;\n)\n"),
		"t.pn:3:1: error: syntax error: unexpected ')', expected a name or '}'\n"
		"    3 | )\n"
		"      | ^\n"
		"t.pn:3:2: error: expected '}' to close 'body plate' opened at line 1\n"
		"    3 | )\n"
		"      |  ^\n"
		"t.pn:1:1: note: 'body plate' opened here\n"
		"    1 | body plate {\n"
		"      | ^~~~~~~~~~~~\n");
}

static void test_unclosed_module(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx, "module rwa(Omega) {\n  input Tm;\n"),
		"t.pn:2:12: error: expected '}' to close 'module rwa' opened at line 1\n"
		"    2 |   input Tm;\n"
		"      |            ^\n"
		"t.pn:1:1: note: 'module rwa' opened here\n"
		"    1 | module rwa(Omega) {\n"
		"      | ^~~~~~~~~~~~~~~~~~~\n");
}

static void test_end_of_file_and_stray_brace(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx, "body b { }\n}\nparam x = (1, 2"),
		"t.pn:2:1: error: syntax error: unexpected '}', expected a statement\n"
		"    2 | }\n"
		"      | ^\n"
		"t.pn:3:16: error: syntax error: unexpected end of file, expected ')' or ','\n"
		"    3 | param x = (1, 2\n"
		"      |                ^\n");
}

static void test_keyword_typo_and_reserved_unit(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx, "conect a -- b;\nbody b { m = 1 kg; }\n"),
		"t.pn:1:10: error: syntax error: unexpected '--', expected '{'\n"
		"    1 | conect a -- b;\n"
		"      |          ^~\n"
		"t.pn:1:1: note: 'conect' is not a keyword: did you mean 'connect'?\n"
		"    1 | conect a -- b;\n"
		"      | ^~~~~~\n"
		"t.pn:2:10: error: syntax error: unexpected unit 'm', expected a name or '}'\n"
		"    2 | body b { m = 1 kg; }\n"
		"      |          ^\n"
		"t.pn:2:10: note: unit names (m, s, g, N, h, ...) are reserved: they cannot be used as names\n"
		"    2 | body b { m = 1 kg; }\n"
		"      |          ^\n");
}

static void test_range_needs_three_parts(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx, "analysis sweep sw { vary Omega = 10 Hz : 50 Hz; }"),
		"t.pn:1:34: error: a range has three parts, start : step : stop\n"
		"    1 | analysis sweep sw { vary Omega = 10 Hz : 50 Hz; }\n"
		"      |                                  ^~~~~~~~~~~~~\n");
}

static void test_number_out_of_range(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx, "param big = 1e400;\nparam fine = 1e-400;"),
		"t.pn:1:13: error: number '1e400' is out of range\n"
		"    1 | param big = 1e400;\n"
		"      |             ^~~~~\n");
	assert_int_equal(fx->unit.n_stmts, 2);
}

static void test_strings(void **state)
{
	Fixture *fx = *state;
	assert_string_equal(parse_errors(fx, "include \"a\\q.pn\";\ninclude \"b.pn;\nparam x = 1;\n"),
		"t.pn:1:11: error: unknown escape '\\q' in string (only \\\" and \\\\ are escapes)\n"
		"    1 | include \"a\\q.pn\";\n"
		"      |           ^~\n"
		"t.pn:2:9: error: unterminated string: missing '\"' before the end of the line\n"
		"    2 | include \"b.pn;\n"
		"      |         ^~~~~~\n");   /* the ';' it swallowed is not reported missing */
}

/* A file with NUL and other bytes that start no token: one error per run. */
static void test_stray_bytes(void **state)
{
	Fixture *fx = *state;
	char path[] = "/tmp/test_diag_XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	static const char bytes[] = "param a\0\x01\xff = 1;\nparam b = 2 \xc2\xb5m; @ $\n";
	FILE *f = fdopen(fd, "wb");
	fwrite(bytes, 1, sizeof bytes - 1, f);
	fclose(f);
	assert_int_equal(parse_file(&fx->arena, &fx->diag, path, NULL, &fx->unit), -1);
	remove(path);
	char want[1024];
	snprintf(want, sizeof want,
		"%s:1:8: error: stray character '\\x00'\n"
		"    1 | param a??? = 1;\n"
		"      |        ^~~\n"
		"%s:2:13: error: stray character '\xc2\xb5'\n"
		"    2 | param b = 2 \xc2\xb5m; @ $\n"
		"      |             ^\n"
		"%s:2:18: error: stray character '@'\n"          /* µ is 2 bytes, one column */
		"    2 | param b = 2 \xc2\xb5m; @ $\n"
		"      |                 ^\n"
		"%s:2:20: error: stray character '$'\n"
		"    2 | param b = 2 \xc2\xb5m; @ $\n"
		"      |                   ^\n", path, path, path, path);
	assert_string_equal(output(fx), want);
	assert_int_equal(fx->unit.n_stmts, 2);
}

static void test_unreadable_file(void **state)
{
	Fixture *fx = *state;
	assert_int_equal(parse_file(&fx->arena, &fx->diag, "/nonexistent/x.pn", NULL, &fx->unit), -1);
	add_source(fx, "main.pn", "param a = 1;\ninclude \"/nonexistent/x.pn\";\n");
	Loc include = { "main.pn", 2, 9, 19 };
	assert_int_equal(parse_file(&fx->arena, &fx->diag, "/nonexistent/x.pn", &include, &fx->unit), -1);
	assert_int_equal(parse_file(&fx->arena, &fx->diag, "/tmp", NULL, &fx->unit), -1);
	assert_string_equal(output(fx),
		"portnet: error: cannot read '/nonexistent/x.pn': No such file or directory\n"
		"main.pn:2:9: error: cannot read '/nonexistent/x.pn': No such file or directory\n"
		"    2 | include \"/nonexistent/x.pn\";\n"
		"      |         ^~~~~~~~~~~~~~~~~~~\n"
		"portnet: error: cannot read '/tmp': it is a directory, not a regular file\n");
	assert_int_equal(fx->unit.n_stmts, 0);
}

/* Text of n lines "prefix" + a final line: nesting put one level per line, so that the
 * quoted line is short. */
static char *lines(const char *head, const char *each, int n, const char *tail)
{
	size_t size = strlen(head) + (size_t)n * strlen(each) + strlen(tail) + 1;
	char *text = malloc(size), *p = text;
	p += sprintf(p, "%s", head);
	for (int i = 0; i < n; i++)
		p += sprintf(p, "%s", each);
	sprintf(p, "%s", tail);
	return text;
}

static void test_nesting_limits(void **state)
{
	Fixture *fx = *state;
	char *text = lines("param x =\n", "(\n", 300, "1;\n");
	assert_string_equal(parse_errors(fx, text),
		"t.pn:258:1: error: expression nested too deeply (limit 256)\n"
		"  258 | (\n"
		"      | ^\n");
	free(text);

	restart_output(fx);
	text = lines("body b {\n", "x {\n", 300, "\n");
	assert_string_equal(parse_errors(fx, text),
		"t.pn:257:3: error: blocks nested too deeply (limit 256)\n"
		"  257 | x {\n"
		"      |   ^\n");
	free(text);

	/* 300 signs: the tree is too deep from the 256th sign from the inside */
	restart_output(fx);
	text = lines("param x =\n", "-\n", 300, "1;\nparam y = 2;\n");
	assert_string_equal(parse_errors(fx, text),
		"t.pn:46:1: error: expression nested too deeply (limit 256)\n"
		"   46 | -\n"
		"      | ^\n");
	assert_int_equal(fx->unit.n_stmts, 2);
	free(text);
}

/* Far past the limit the parser stack itself fills up: still one clean message. */
static void test_parser_stack_overflow(void **state)
{
	Fixture *fx = *state;
	char *text = lines("param x = ", "- ", 200000, "1;\n");
	parse_errors(fx, text);
	free(text);
	assert_int_equal(fx->diag.errors, 1);
	assert_true(strstr(output(fx), ": error: expression nested too deeply (limit 256)\n") != NULL);
	assert_true(strncmp(output(fx), "t.pn:1:", 7) == 0);
}

static void test_parse_stops_at_error_limit(void **state)
{
	Fixture *fx = *state;
	fx->diag.max_errors = 3;
	char *text = lines("", "param = 1;\n", 10, "");
	const char *out = parse_errors(fx, text);
	free(text);
	assert_int_equal(fx->diag.errors, 4);
	const char *last = strstr(out, "t.pn:3:7:");
	assert_non_null(last);
	assert_string_equal(strchr(strstr(last, "^\n"), '\n') + 1,
	                    "portnet: note: stopping after 3 errors\n");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_error_format, setup, teardown),
		cmocka_unit_test_setup_teardown(test_warning_note_and_tabs, setup, teardown),
		cmocka_unit_test_setup_teardown(test_without_location, setup, teardown),
		cmocka_unit_test_setup_teardown(test_terminal_controls_made_visible, setup, teardown),
		cmocka_unit_test_setup_teardown(test_caret_past_end_and_utf8, setup, teardown),
		cmocka_unit_test_setup_teardown(test_long_line_window, setup, teardown),
		cmocka_unit_test_setup_teardown(test_error_limit, setup, teardown),
		cmocka_unit_test_setup_teardown(test_nearest, setup, teardown),
		cmocka_unit_test_setup_teardown(test_several_errors_resynchronised, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unclosed_block, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unclosed_block_after_error, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unclosed_module, setup, teardown),
		cmocka_unit_test_setup_teardown(test_end_of_file_and_stray_brace, setup, teardown),
		cmocka_unit_test_setup_teardown(test_keyword_typo_and_reserved_unit, setup, teardown),
		cmocka_unit_test_setup_teardown(test_range_needs_three_parts, setup, teardown),
		cmocka_unit_test_setup_teardown(test_number_out_of_range, setup, teardown),
		cmocka_unit_test_setup_teardown(test_strings, setup, teardown),
		cmocka_unit_test_setup_teardown(test_stray_bytes, setup, teardown),
		cmocka_unit_test_setup_teardown(test_unreadable_file, setup, teardown),
		cmocka_unit_test_setup_teardown(test_nesting_limits, setup, teardown),
		cmocka_unit_test_setup_teardown(test_parser_stack_overflow, setup, teardown),
		cmocka_unit_test_setup_teardown(test_parse_stops_at_error_limit, setup, teardown),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
