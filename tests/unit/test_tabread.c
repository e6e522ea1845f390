/* test_tabread.c — the toolkit's tables read back (core/tabread.h) and
 * the SHA-256 digest of the provenance lines (core/sha256.h) against the
 * test vectors of FIPS 180-4. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>

#include "core/sha256.h"
#include "core/status.h"
#include "core/tabread.h"
#include "../testutil.h"

static int read_text(const char *text, struct hct_tabread *t)
{
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	assert_non_null(f);
	int st = hct_tabread_stream(f, "t.tsv", t);
	fclose(f);
	return st;
}

static void test_read(void **state)
{
	struct hct_tabread t;
	(void)state;
	assert_ok(read_text("# tool 1.0: a table\n# x = 2\n# a b  c\n1 2 3\n\n\n"
			    "4.5 -6e-3\t7\n", &t));
	assert_int_equal(t.ncol, 3);
	assert_int_equal(t.nrow, 2);
	assert_string_equal(t.cols[2], "c");
	assert_int_equal(hct_tabread_col(&t, "b"), 1);
	assert_int_equal(hct_tabread_col(&t, "d"), -1);
	assert_true(hct_tabread_at(&t, 1, 1) == -6e-3);
	assert_int_equal(t.line[0], 4);
	assert_int_equal(t.line[1], 7);
	hct_tabread_free(&t);
	/* two tables concatenated, the same columns: one table */
	assert_ok(read_text("# one\n# a b\n1 2\n# two\n# a b\n3 4\n5 6\n", &t));
	assert_int_equal(t.nrow, 3);
	assert_int_equal(t.line[2], 7);
	hct_tabread_free(&t);
}

static void expect(const char *text, int want, const char *msg)
{
	struct hct_tabread t;
	int st = read_text(text, &t);
	if (st != want || !strstr(hct_errmsg(), msg)) {
		print_error("want %d '%s', got %d '%s'\n", want, msg, st, hct_errmsg());
		fail();
	}
	assert_int_equal(t.nrow, 0);
	assert_null(t.cols);
}

static void test_errors(void **state)
{
	struct hct_tabread t;
	(void)state;
	expect("", HCT_ESYNTAX, "t.tsv: no rows");
	expect("# a b\n", HCT_ESYNTAX, "t.tsv: no rows");
	expect("1 2\n", HCT_ESYNTAX, "t.tsv:1: a row before any column line");
	expect("# a b\n1 2 3\n", HCT_ESYNTAX, "t.tsv:2: more than the 2 fields");
	expect("# a b\n1 2\n3\n", HCT_ESYNTAX, "t.tsv:3: 1 fields, but the column line names 2");
	expect("# a b\n1 nan\n", HCT_ESYNTAX, "t.tsv:2: column b: 'nan' is not a number");
	expect("# a b\n1 2x\n", HCT_ESYNTAX, "t.tsv:2: column b: '2x': trailing garbage");
	expect("# a a\n1 2\n", HCT_ESYNTAX, "t.tsv:1: column 'a' named twice");
	expect("#\n1 2\n", HCT_ESYNTAX, "t.tsv:1: the comment line before the first row names "
	       "no columns");
	expect("# a b\n1 2\n# a c\n3 4\n", HCT_ESYNTAX, "t.tsv:3: the column line differs from "
	       "the first one (line 1)");
	expect("# a b\n1 2\n# a b c\n3 4 5\n", HCT_ESYNTAX, "differs");
	static const char nul[] = "# a b\n1\0 2\n";
	FILE *f = fmemopen((void *)nul, sizeof nul - 1, "r");
	assert_int_equal(hct_tabread_stream(f, "t.tsv", &t), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "t.tsv:2: a NUL byte"));
	fclose(f);
	assert_int_equal(hct_tabread_file("/nonexistent/x.tsv", &t), HCT_EIO);
	assert_non_null(strstr(hct_errmsg(), "/nonexistent/x.tsv: cannot open"));
	assert_int_equal(hct_tabread_file("/", &t), HCT_EIO);
	assert_non_null(strstr(hct_errmsg(), "/: read error"));
}

static void digest(const char *msg, size_t n, size_t chunk, const char *want)
{
	struct hct_sha256 c;
	char hex[65];
	hct_sha256_init(&c);
	for (size_t i = 0; i < n; i += chunk)
		hct_sha256_update(&c, msg + i, n - i < chunk ? n - i : chunk);
	hct_sha256_hex(&c, hex);
	assert_string_equal(hex, want);
}

static void test_sha256(void **state)
{
	static char a[1000000];
	(void)state;
	digest("", 0, 1, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
	digest("abc", 3, 1, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
	/* 56 bytes: the padding spills into a second block */
	digest("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 56, 7,
	       "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
	memset(a, 'a', sizeof a);
	digest(a, sizeof a, 4096, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
	digest(a, sizeof a, 999999, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
	char hex[65];
	assert_int_equal(hct_sha256_file("/nonexistent/x", hex), HCT_EIO);
	assert_non_null(strstr(hct_errmsg(), "/nonexistent/x: cannot open"));
	assert_int_equal(hct_sha256_file("/", hex), HCT_EIO);
	assert_non_null(strstr(hct_errmsg(), "/: read error"));
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_read),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_sha256),
	};
	return cmocka_run_group_tests_name("tabread", tests, NULL, NULL);
}
