/* test_escape.c — the escaping layer (compiler/escape.c), one language at a time, on the
 * characters that end a literal or a comment in that language, on line ends, on bytes that
 * are not UTF-8, and on the language's own escape and substitution characters. Each
 * expectation is written out by hand from the language's rules (cited in escape.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "escape.h"

typedef void (*Writer)(FILE *, const char *);

/* What writer makes of s, in a buffer the test frees. */
static char *written(Writer w, const char *s)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&buf, &len);
	assert_non_null(fp);
	w(fp, s);
	assert_int_equal(fclose(fp), 0);
	return buf;
}

static void expect(Writer w, const char *in, const char *out)
{
	char *got = written(w, in);
	if (strcmp(got, out)) {
		print_error("input   [%s]\nwritten [%s]\nwanted  [%s]\n", in, got, out);
		free(got);
		fail();
	}
	free(got);
}

static void test_utf8_length(void **state)
{
	(void)state;
	assert_int_equal(escape_utf8_length("a"), 1);
	assert_int_equal(escape_utf8_length(""), 0);
	assert_int_equal(escape_utf8_length("\xc3\xa9"), 2);          /* e acute */
	assert_int_equal(escape_utf8_length("\xe2\x82\xac"), 3);      /* euro sign */
	assert_int_equal(escape_utf8_length("\xf0\x9f\x98\x80"), 4);  /* U+1F600 */
	assert_int_equal(escape_utf8_length("\xf4\x8f\xbf\xbf"), 4);  /* U+10FFFF, the last */
	assert_int_equal(escape_utf8_length("\x80"), 0);              /* a stray continuation */
	assert_int_equal(escape_utf8_length("\xff"), 0);
	assert_int_equal(escape_utf8_length("\xc0\xaf"), 0);          /* overlong '/' */
	assert_int_equal(escape_utf8_length("\xe0\x80\xaf"), 0);      /* overlong '/' */
	assert_int_equal(escape_utf8_length("\xf0\x80\x80\xaf"), 0);  /* overlong '/' */
	assert_int_equal(escape_utf8_length("\xed\xa0\x80"), 0);      /* surrogate U+D800 */
	assert_int_equal(escape_utf8_length("\xf4\x90\x80\x80"), 0);  /* U+110000 */
	assert_int_equal(escape_utf8_length("\xe2\x82"), 0);          /* cut short by the end */
	assert_int_equal(escape_utf8_length("\xe2\x82x"), 0);
	assert_int_equal(escape_utf8_length("\xef\xbf\xbe"), 0);      /* U+FFFE */
	assert_int_equal(escape_utf8_length("\xef\xbf\xbf"), 0);      /* U+FFFF */
	assert_int_equal(escape_utf8_length("\xef\xbf\xbd"), 3);      /* U+FFFD */
}

static void test_gnuplot(void **state)
{
	(void)state;
	expect(escape_gnuplot, "plain", "'plain'");
	expect(escape_gnuplot, "", "''");
	expect(escape_gnuplot, "it's", "'it''s'");
	expect(escape_gnuplot, "'", "''''");
	/* in single quotes: no backslash escapes, no `command` or @macro substitution, no comment */
	expect(escape_gnuplot, "a\\b `touch PWNED` @m # c; d \"q\" %s", "'a\\b `touch PWNED` @m # c; d \"q\" %s'");
	/* a line end would end the command: shown as text */
	expect(escape_gnuplot, "x'\nsystem \"touch PWNED\"\n'", "'x''\\012system \"touch PWNED\"\\012'''");
	expect(escape_gnuplot, "cr\rtab\tdel\x7f", "'cr\\015tab\\011del\\177'");
	/* the SVG is XML: bytes that are not UTF-8 are shown, valid UTF-8 kept */
	expect(escape_gnuplot, "\xff\xfe \xe2\x82\xac \xc0\xaf", "'\\377\\376 \xe2\x82\xac \\300\\257'");
}

static void test_octave(void **state)
{
	(void)state;
	expect(escape_octave, "rw1.bearing.dq.rx", "'rw1.bearing.dq.rx'");
	expect(escape_octave, "", "''");
	expect(escape_octave, "it's", "'it''s'");
	/* % and ... are text inside quotes; \ is not an escape there */
	expect(escape_octave, "50% ... \\n", "'50% ... \\n'");
	/* what quotes cannot hold is spliced in exactly */
	expect(escape_octave, "a\nsystem('x')", "['a' char(10) 'system(''x'')']");
	expect(escape_octave, "\nb", "[char(10) 'b']");
	expect(escape_octave, "a\n", "['a' char(10)]");
	expect(escape_octave, "\n\r", "[char(10) char(13)]");
	expect(escape_octave, "\xff\xe2\x82\xac", "[char(255) '\xe2\x82\xac']");
}

static void test_octave_comment(void **state)
{
	(void)state;
	expect(escape_octave_comment, "netlists/rwa.pn", "netlists/rwa.pn");
	expect(escape_octave_comment, "x\nsystem('touch PWNED')\n%{", "x\\012system('touch PWNED')\\012%{");
	expect(escape_octave_comment, "a\rb\xff", "a\\015b\\377");
	expect(escape_octave_comment, "it's 50% ...", "it's 50% ...");
}

static void test_json(void **state)
{
	(void)state;
	expect(escape_json, "d.Fx", "\"d.Fx\"");
	expect(escape_json, "q\"b\\s/", "\"q\\\"b\\\\s/\"");
	expect(escape_json, "a\nb\x01\x1f\x7f", "\"a\\u000ab\\u0001\\u001f\\u007f\"");
	/* not UTF-8: the replacement character; valid UTF-8 kept; JavaScript's line ends escaped */
	expect(escape_json, "\xff" "a\xc0\xaf" "\xe2\x82\xac", "\"\\ufffda\\ufffd\\ufffd\xe2\x82\xac\"");
	expect(escape_json, "\xe2\x80\xa8\xe2\x80\xa9", "\"\\u2028\\u2029\"");
	expect(escape_json, "\xe2\x82", "\"\\ufffd\\ufffd\"");
}

static void test_csv(void **state)
{
	(void)state;
	expect(escape_csv, "Omega", "Omega");
	expect(escape_csv, "rw1.dq.rx rw2.dq.ry", "rw1.dq.rx rw2.dq.ry");
	expect(escape_csv, "a,b", "\"a,b\"");
	expect(escape_csv, "say \"hi\"", "\"say \"\"hi\"\"\"");
	expect(escape_csv, "two\nlines\r", "\"two\nlines\r\"");
	expect(escape_csv, "", "");
}

/* XML 1.0 (section 2.4, 2.2): & < > " ' as entities; tab, LF, CR as references (an attribute
 * value would normalise them to spaces); other C0 characters are not Chars at all. */
static void test_xml(void **state)
{
	(void)state;
	expect(escape_xml, "a<b>&c\"d'e", "a&lt;b&gt;&amp;c&quot;d&apos;e");
	expect(escape_xml, "tab\tlf\ncr\r", "tab&#9;lf&#10;cr&#13;");
	expect(escape_xml, "x\001y\037z", "x\\001y\\037z");
	expect(escape_xml, "caf\xc3\xa9 \xff \xef\xbf\xbe", "caf\xc3\xa9 \\377 \\357\\277\\276");
	expect(escape_xml, "]]>", "]]&gt;");
}

static void test_c_string(void **state)
{
	(void)state;
	expect(escape_c_string, "rw1.bearing.dq.rx", "\"rw1.bearing.dq.rx\"");
	expect(escape_c_string, "q\"b\\", "\"q\\\"b\\\\\"");
	/* octal always three digits, so a following digit stays a character */
	expect(escape_c_string, "\n1\xff" "7", "\"\\0121\\3777\"");
	/* no trigraph: ??/ would be a backslash under -trigraphs */
	expect(escape_c_string, "a?\?/", "\"a?\\?/\"");   /* the input is a??/ */
	expect(escape_c_string, "?\?\?", "\"?\\?\\?\"");   /* ??? */
	expect(escape_c_string, "*/ /* //", "\"*/ /* //\"");
}

static void test_c_comment(void **state)
{
	(void)state;
	expect(escape_c_comment, "netlists/rwa.pn", "netlists/rwa.pn");
	expect(escape_c_comment, "a*/b", "a* /b");
	expect(escape_c_comment, "a/*b", "a/ *b");
	expect(escape_c_comment, "ends with *", "ends with * ");
	expect(escape_c_comment, "**/", "** /");
	expect(escape_c_comment, "x?\?/", "x? ?/");   /* the input is x??/ */
	expect(escape_c_comment, "line\\\nsplice", "line\\\\012splice");
	expect(escape_c_comment, "x\r*/\nint pwned;", "x\\015* /\\012int pwned;");
	expect(escape_c_comment, "\xff\xe2\x82\xac", "\\377\xe2\x82\xac");
}

/* The C compiler as the oracle: literals written by escape_c_string, compiled as C99 (which
 * has trigraphs) with warnings as errors, must hold the original bytes, and text written by
 * escape_c_comment must stay inside its comment. Skipped when no cc is found. */
static void test_c_compiled(void **state)
{
	(void)state;
	static const char *const hostile[] = {
		"a\"b\\c", "x?\?/\n", "?\?=?\?(?\?)", "*/ int pwned; /*", "\xff\xfe\x01\x7f" "9", "tab\tend\\",
	};
	int n = (int)(sizeof hostile / sizeof hostile[0]);
	if (system("command -v cc > /dev/null 2>&1"))
		skip();
	char dir[] = "/tmp/test_escape.XXXXXX";
	assert_non_null(mkdtemp(dir));
	char path[256], cmd[1024];
	snprintf(path, sizeof path, "%s/t.c", dir);
	FILE *fp = fopen(path, "w");
	assert_non_null(fp);
	fprintf(fp, "#include <stdio.h>\n#include <string.h>\n");
	for (int i = 0; i < n; i++) {
		fprintf(fp, "/* ");
		escape_c_comment(fp, hostile[i]);
		fprintf(fp, " */\nstatic const char s%d[] = ", i);
		escape_c_string(fp, hostile[i]);
		fprintf(fp, ";\n");
	}
	fprintf(fp, "int main(void)\n{\n");
	for (int i = 0; i < n; i++) {
		fprintf(fp, "\tfor (size_t k = 0; k < sizeof s%d - 1; k++)\n\t\tprintf(\"%%02x\", (unsigned char)s%d[k]);\n", i, i);
		fprintf(fp, "\tputs(\"\");\n");
	}
	fprintf(fp, "\treturn 0;\n}\n");
	assert_int_equal(fclose(fp), 0);
	snprintf(cmd, sizeof cmd, "cc -std=c99 -pedantic -Wall -Wextra -Werror -o %s/t %s 2>&1 && %s/t > %s/out", dir, path, dir, dir);
	assert_int_equal(system(cmd), 0);
	snprintf(path, sizeof path, "%s/out", dir);
	fp = fopen(path, "r");
	assert_non_null(fp);
	char line[256];
	for (int i = 0; i < n; i++) {
		char want[256] = "";
		for (const char *c = hostile[i]; *c; c++)
			snprintf(want + strlen(want), sizeof want - strlen(want), "%02x", (unsigned char)*c);
		assert_non_null(fgets(line, sizeof line, fp));
		line[strcspn(line, "\n")] = 0;
		assert_string_equal(line, want);
	}
	fclose(fp);
	snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
	assert_int_equal(system(cmd), 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_utf8_length),
		cmocka_unit_test(test_gnuplot),
		cmocka_unit_test(test_octave),
		cmocka_unit_test(test_octave_comment),
		cmocka_unit_test(test_json),
		cmocka_unit_test(test_csv),
		cmocka_unit_test(test_xml),
		cmocka_unit_test(test_c_string),
		cmocka_unit_test(test_c_comment),
		cmocka_unit_test(test_c_compiled),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
