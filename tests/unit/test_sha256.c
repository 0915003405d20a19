/* test_sha256.c — compiler/sha256.c against the examples of FIPS 180-4 (NIST's
 * "SHA256.pdf" example values): one block, two blocks, a million 'a' fed in uneven pieces,
 * the empty message, and a file. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sha256.h"

static void digest_of(const char *text, char out[65])
{
	Sha256 s;
	sha256_init(&s);
	sha256_update(&s, text, strlen(text));
	sha256_hex(&s, out);
}

static void test_standard_messages(void **state)
{
	(void)state;
	char hex[65];
	digest_of("abc", hex);
	assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	digest_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", hex);
	assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
	digest_of("", hex);
	assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

static void test_million_a_in_pieces(void **state)
{
	(void)state;
	char chunk[1000], hex[65];
	memset(chunk, 'a', sizeof chunk);
	Sha256 s;
	sha256_init(&s);
	size_t left = 1000000, piece = 1;
	while (left > 0) {            /* pieces of 1, 2, ... 999 bytes cross every block boundary */
		size_t n = piece < left ? piece : left;
		sha256_update(&s, chunk, n);
		left -= n;
		piece = piece % 999 + 1;
	}
	sha256_hex(&s, hex);
	assert_string_equal(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

static void test_file(void **state)
{
	(void)state;
	char path[] = "/tmp/test_sha256_XXXXXX", hex[65] = "untouched";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	FILE *fp = fdopen(fd, "w");
	assert_non_null(fp);
	fputs("abc", fp);
	fclose(fp);
	assert_int_equal(sha256_file(path, hex), 0);
	assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	remove(path);
	strcpy(hex, "untouched");
	assert_int_equal(sha256_file(path, hex), -1);
	assert_string_equal(hex, "untouched");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_standard_messages),
		cmocka_unit_test(test_million_a_in_pieces),
		cmocka_unit_test(test_file),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
