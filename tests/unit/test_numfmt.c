/* test_numfmt.c — numfmt_e against the oracle it must equal byte for byte: glibc's
 * snprintf("%.*e"), which converts exactly. On random bit patterns (every exponent, subnormals
 * included), on the cases the fast path must hand over or get right by itself (exact ties,
 * powers of ten and their neighbours, 9.99...95 rounding up into the next decade, the ends of
 * the double range, signed zeros, NaN and infinities), and on every number printed in
 * "%.Ne" form in the goldens (tests/golden, tests/errors): parsed back with strtod and
 * formatted again, each must give its own text. Run from the repository root (make test). */
#include <dirent.h>
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "numfmt.h"

static int mismatches;

static void check(double x, int prec)
{
	char want[64], got[NUMFMT_MAX];
	int n_want = snprintf(want, sizeof want, "%.*e", prec, x);
	int n_got = numfmt_e(got, x, prec);
	if (n_want != n_got || strcmp(want, got)) {
		if (mismatches++ < 10)
			print_error("%%.%de of %a: snprintf '%s', numfmt_e '%s' (length %d)\n", prec, x, want, got, n_got);
	}
}

static uint64_t state = 0x9e3779b97f4a7c15ull;
static uint64_t next_random(void)   /* xorshift64*: reproducible, no libc rand() */
{
	state ^= state >> 12;
	state ^= state << 25;
	state ^= state >> 27;
	return state * 0x2545f4914f6cdd1dull;
}

static double from_bits(uint64_t bits)
{
	double x;
	memcpy(&x, &bits, sizeof x);
	return x;
}

static void test_random_bits(void **unused)
{
	(void)unused;
	mismatches = 0;
	for (int i = 0; i < 400000; i++) {
		double x = from_bits(next_random());
		check(x, 12);
		if (i % 8 == 0)
			check(x, (int)(next_random() % 18));
	}
	assert_int_equal(mismatches, 0);
}

/* Doubles of the size a sweep prints: random mantissas, exponents of ten from -30 to 30. */
static void test_random_moderate(void **unused)
{
	(void)unused;
	mismatches = 0;
	for (int i = 0; i < 400000; i++) {
		double m = (double)(next_random() >> 11) / 9007199254740992.0;   /* [0, 1) */
		double x = (1.0 + 9.0 * m) * pow(10.0, (double)((int)(next_random() % 61) - 30));
		check(i % 2 ? -x : x, 12);
		check(x, 6);
	}
	assert_int_equal(mismatches, 0);
}

static void test_chosen(void **unused)
{
	(void)unused;
	mismatches = 0;
	const double special[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, -NAN, DBL_MAX, -DBL_MAX, DBL_MIN,
	                          DBL_TRUE_MIN, -DBL_TRUE_MIN, 1.0, -1.0, 0.5, 0.1, 1.0 / 3.0, 2.0 / 3.0,
	                          12345678901235.0,       /* an exact tie at 13 digits: to even (3 -> 4) */
	                          12345678901225.0,       /* and the other way (2 stays) */
	                          9999999999999.5, 99999999999995.0, 9.9999999999995, 0.99999999999995,
	                          1e22, 1e23, 5e-324, 2.2250738585072009e-308, 4.9406564584124654e-324};
	for (size_t i = 0; i < sizeof special / sizeof special[0]; i++)
		for (int prec = 0; prec <= 17; prec++)
			check(special[i], prec);
	for (int p = -323; p <= 308; p++) {   /* every power of ten, its neighbours, and just below */
		char text[16];
		snprintf(text, sizeof text, "1e%d", p);
		double x = strtod(text, NULL);
		for (int prec = 0; prec <= 15; prec += 3) {
			check(x, prec);
			check(nextafter(x, 0.0), prec);
			check(nextafter(x, INFINITY), prec);
			check(x * (1.0 - 0.5 * pow(10.0, -prec - 1)), prec);   /* 9.99..95: rounds into the decade */
		}
	}
	for (long k = 1; k < 200000; k += 7)   /* ties k + 1/2 at every precision they fit */
		for (int prec = 0; prec <= 15; prec++)
			check((double)k + 0.5, prec);
	assert_int_equal(mismatches, 0);
}

/* Each "-?D.DDDe[+-]DD" in text: its double formatted again at its precision is itself. */
static int check_numbers_in(const char *text, int *count)
{
	int bad = 0;
	for (const char *p = text; *p; p++) {
		if (!(*p >= '0' && *p <= '9') || (p > text && ((p[-1] >= '0' && p[-1] <= '9') || p[-1] == '.')))
			continue;
		const char *start = p > text && p[-1] == '-' ? p - 1 : p, *q = p + 1;
		if (*q != '.')
			continue;
		const char *digits = ++q;
		while (*q >= '0' && *q <= '9')
			q++;
		int prec = (int)(q - digits);
		if (*q != 'e' || (q[1] != '+' && q[1] != '-') || !(q[2] >= '0' && q[2] <= '9') || prec > 17)
			continue;
		q += 2;
		while (*q >= '0' && *q <= '9')
			q++;
		char token[64], again[NUMFMT_MAX];
		size_t len = (size_t)(q - start);
		if (len >= sizeof token)
			continue;
		memcpy(token, start, len);
		token[len] = '\0';
		numfmt_e(again, strtod(token, NULL), prec);
		if (strcmp(token, again) && bad++ < 5)
			print_error("golden number '%s' formats again as '%s'\n", token, again);
		++*count;
		p = q - 1;
	}
	return bad;
}

static char *slurp(const char *path)
{
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return NULL;
	char *buf = NULL;
	size_t len = 0, cap = 0, n;
	char chunk[65536];
	while ((n = fread(chunk, 1, sizeof chunk, fp)) > 0) {
		if (len + n + 1 > cap) {
			cap = 2 * (len + n + 1);
			buf = realloc(buf, cap);
			assert_non_null(buf);
		}
		memcpy(buf + len, chunk, n);
		len += n;
	}
	fclose(fp);
	if (buf)
		buf[len] = '\0';
	return buf;
}

static int golden_file(const char *name)
{
	const char *dot = strrchr(name, '.');
	return dot && (!strcmp(dot, ".csv") || !strcmp(dot, ".out") || !strcmp(dot, ".expected"));
}

static int check_folder(const char *folder, int *count, int *files)
{
	DIR *dir = opendir(folder);
	assert_non_null(dir);
	int bad = 0;
	struct dirent *e;
	while ((e = readdir(dir))) {
		char path[4096];
		snprintf(path, sizeof path, "%s/%s", folder, e->d_name);
		if (e->d_name[0] == '.')
			continue;
		struct stat st;
		if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {   /* figures/, data/ */
			bad += check_folder(path, count, files);
			continue;
		}
		if (!golden_file(e->d_name))
			continue;
		char *text = slurp(path);
		assert_non_null(text);
		bad += check_numbers_in(text, count);
		++*files;
		free(text);
	}
	closedir(dir);
	return bad;
}

static void test_goldens(void **unused)
{
	(void)unused;
	int count = 0, files = 0;
	int bad = check_folder("tests/golden", &count, &files) + check_folder("tests/errors", &count, &files);
	assert_int_equal(bad, 0);
	assert_true(files >= 8);
	assert_true(count >= 10000);   /* the figure CSV files alone hold more: the scan did read them */
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_random_bits),
		cmocka_unit_test(test_random_moderate),
		cmocka_unit_test(test_chosen),
		cmocka_unit_test(test_goldens),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
