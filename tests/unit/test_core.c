/* test_core.c — strict parsing, lists and ranges, tables, status messages. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/mem.h"
#include "core/parse.h"
#include "core/status.h"
#include "core/table.h"
#include "../testutil.h"

static void test_numbers(void **state)
{
	(void)state;
	double x;
	long n;
	assert_int_equal(hct_parse_double("2.385", &x), HCT_OK);
	assert_true(x == 2.385);
	assert_int_equal(hct_parse_double("-1e-3", &x), HCT_OK);
	assert_true(x == -1e-3);
	assert_int_equal(hct_parse_double("+.5E2", &x), HCT_OK);
	assert_true(x == 50.0);
	static const char *const bad[] = {"", " 1", "1 ", "1x", "nan", "NaN", "inf", "-inf",
					  "infinity", "0x10", "1e", "e5", "--1", "1e999", "1e-400",
					  ".", "1,2", NULL};
	for (int i = 0; bad[i]; i++) {
		x = 42;
		assert_int_not_equal(hct_parse_double(bad[i], &x), HCT_OK);
		assert_true(x == 42);
		assert_true(strlen(hct_errmsg()) > 0);
	}
	/* Subnormal numbers are doubles (strtod's ERANGE there is no
	 * overflow); overflow and underflow to 0 are refused, saying the range. */
	assert_int_equal(hct_parse_double("1e-310", &x), HCT_OK);
	assert_true(x == 1e-310 && x > 0);
	assert_int_equal(hct_parse_double("-4.9e-324", &x), HCT_OK);
	assert_true(x < 0 && x == -4.9e-324);
	assert_int_equal(hct_parse_double("1.7976931348623157e308", &x), HCT_OK);
	assert_int_equal(hct_parse_double("0e-400", &x), HCT_OK);
	assert_true(x == 0);
	assert_int_equal(hct_parse_double("1e999", &x), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "'1e999' is outside the range of a double (magnitude at "
			    "most 1.797693135e+308)");
	assert_int_equal(hct_parse_double("-1e-400", &x), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "'-1e-400' is too small for a double (nonzero "
			    "magnitudes from 4.9e-324)");
	assert_int_equal(hct_parse_long("96", &n), HCT_OK);
	assert_int_equal(n, 96);
	assert_int_not_equal(hct_parse_long("9.6", &n), HCT_OK);
	assert_int_not_equal(hct_parse_long("1e3", &n), HCT_OK);
	assert_int_not_equal(hct_parse_long("99999999999999999999999", &n), HCT_OK);
	assert_int_not_equal(hct_parse_long(" 1", &n), HCT_OK);
}

static void test_bounds(void **state)
{
	(void)state;
	struct hct_bounds b = {"--hmax", 0, 1, true, false};
	double x;
	assert_int_equal(hct_parse_bounded("1", &b, &x), HCT_OK);
	assert_int_equal(hct_parse_bounded("0", &b, &x), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "--hmax"));
	assert_int_equal(hct_parse_bounded("1.0000001", &b, &x), HCT_EINVAL);
	assert_int_equal(hct_parse_bounded("-0.5", &b, &x), HCT_EINVAL);
	struct hct_bounds nob = {"x", NAN, NAN, false, false};
	assert_int_equal(hct_parse_bounded("-1e300", &nob, &x), HCT_OK);
	/* A value from a computation, not a string: named without "nan". */
	assert_int_equal(hct_check_value(NAN, &b), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "--hmax: the value is not a number");
	assert_int_equal(hct_check_value(-INFINITY, &b), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "--hmax: the value is negative infinity");
	assert_string_equal(hct_nonfinite_name(2.385), "finite");
}

static void test_lists(void **state)
{
	(void)state;
	struct hct_list l;
	assert_int_equal(hct_list_parse("0.1,0.2,0.35", NULL, &l), HCT_OK);
	assert_int_equal(l.n, 3);
	assert_true(l.v[2] == 0.35 && !l.is_range);
	hct_list_free(&l);

	assert_int_equal(hct_list_parse("0:0.95:96", NULL, &l), HCT_OK);
	assert_int_equal(l.n, 96);
	assert_true(l.v[0] == 0 && l.v[95] == 0.95);
	assert_close(l.v[1], 0.01, 1e-16);
	assert_close(l.v[48], 0.48, 1e-15);
	hct_list_free(&l);

	assert_int_equal(hct_list_parse("5:2000:1000:log", NULL, &l), HCT_OK);
	assert_true(l.v[0] == 5 && l.v[999] == 2000 && l.log);
	for (size_t i = 1; i < l.n; i++)
		assert_true(l.v[i] > l.v[i - 1]);
	assert_close(l.v[1] / l.v[0], pow(400.0, 1.0 / 999), 1e-13);
	hct_list_free(&l);

	/* Ends whose difference overflows: every point finite, the ends exact. */
	assert_int_equal(hct_list_parse("-1.5e308:1.7e308:5", NULL, &l), HCT_OK);
	assert_true(l.v[0] == -1.5e308 && l.v[4] == 1.7e308);
	assert_close(l.v[2], 0.1e308, 1e293);
	for (size_t i = 0; i < l.n; i++)
		assert_true(isfinite(l.v[i]));
	hct_list_free(&l);

	assert_int_equal(hct_list_parse("7:7:1", NULL, &l), HCT_OK);
	assert_int_equal(l.n, 1);
	hct_list_free(&l);

	static const char *const bad[] = {"", ",", "1,", ",1", "1,,2", "1:2", "1:2:", "1:2:0",
					  "1:2:-3", "1:2:3.5", "1:2:3:lin", "1:2:3:log:x", "0:2:3:log",
					  "-1:2:3:log", "1:2:1", "1:2:100000001", "a:2:3", "1:nan:3",
					  "1:2:3log", NULL};
	for (int i = 0; bad[i]; i++) {
		assert_int_not_equal(hct_list_parse(bad[i], NULL, &l), HCT_OK);
		assert_null(l.v);
	}
	struct hct_bounds b = {"--diameter", 0, NAN, true, false};
	assert_int_equal(hct_list_parse("8,0,3", &b, &l), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "--diameter"));
	assert_int_equal(hct_list_parse("-5:5:3", &b, &l), HCT_EINVAL);
}

static void test_table(void **state)
{
	(void)state;
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	struct hct_table t;
	static const char *const cols[] = {"D", "Q"};
	hct_table_init(&t, f);
	assert_int_equal(hct_table_comment(&t, "tool %d", 1), HCT_OK);
	assert_int_equal(hct_table_columns(&t, 2, cols), HCT_OK);
	assert_int_equal(hct_table_row(&t, (double[]){8, 1.0 / 3}), HCT_OK);
	assert_int_equal(hct_table_row(&t, (double[]){8, NAN}), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "column Q: the value is not a number");
	assert_int_equal(hct_table_row(&t, (double[]){8, -NAN}), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "column Q: the value is not a number");
	assert_int_equal(hct_table_row(&t, (double[]){INFINITY, 1}), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "column D: the value is positive infinity");
	assert_int_equal(hct_table_finish(&t), HCT_OK);
	fclose(f);
	assert_string_equal(buf, "# tool 1\n# D Q\n8 0.3333333333\n");
	free(buf);

	/* A full disk is an error. */
	f = fopen("/dev/full", "w");
	if (f) {
		hct_table_init(&t, f);
		hct_table_columns(&t, 2, cols);
		for (int i = 0; i < 2000; i++)
			hct_table_row(&t, (double[]){i, i});
		assert_int_equal(hct_table_finish(&t), HCT_EIO);
		fclose(f);
	}
}

/* A buffered table reaches its destination whole, or not at all. */
static void test_table_buffered(void **state)
{
	(void)state;
	static const char *const cols[] = {"x"};
	struct hct_table t;
	char *buf = NULL;
	size_t len = 0;
	FILE *dst = open_memstream(&buf, &len);
	assert_ok(hct_table_buffered(&t));
	hct_table_columns(&t, 1, cols);
	assert_ok(hct_table_row(&t, (double[]){2.385}));
	fflush(dst);
	assert_int_equal(len, 0);
	assert_ok(hct_table_commit(&t, dst));
	fflush(dst);
	assert_string_equal(buf, "# x\n2.385\n");
	assert_ok(hct_table_buffered(&t));
	hct_table_columns(&t, 1, cols);
	hct_table_discard(&t);
	fclose(dst);
	assert_string_equal(buf, "# x\n2.385\n");
	free(buf);
	dst = fopen("/dev/full", "w");
	if (dst) {
		assert_ok(hct_table_buffered(&t));
		hct_table_columns(&t, 1, cols);
		for (int i = 0; i < 5000; i++)
			hct_table_row(&t, (double[]){i});
		assert_int_equal(hct_table_commit(&t, dst), HCT_EIO);
		fclose(dst);
	}
}

/* Notes first: comments written while rows are computed still go above
 * the column line; blocks are separated by two blank lines, written only
 * between blocks that have rows. */
static void test_table_blocks(void **state)
{
	(void)state;
	static const char *const cols[] = {"D", "H"};
	struct hct_table t;
	char *buf = NULL;
	size_t len = 0;
	FILE *dst = open_memstream(&buf, &len);
	assert_ok(hct_table_buffered_notes_first(&t));
	hct_table_comment(&t, "tool");
	hct_table_columns(&t, 2, cols);
	hct_table_block(&t);              /* no separator before the first */
	assert_ok(hct_table_row(&t, (double[]){6, 0.1}));
	assert_ok(hct_table_row(&t, (double[]){6, 0.2}));
	hct_table_comment(&t, "note %d", 1);
	hct_table_block(&t);              /* an empty block: no separator */
	hct_table_block(&t);
	assert_ok(hct_table_row(&t, (double[]){8, 0.1}));
	hct_table_block(&t);              /* a trailing empty block: nothing */
	hct_table_comment(&t, "note 2");
	assert_ok(hct_table_commit(&t, dst));
	fclose(dst);
	assert_string_equal(buf, "# tool\n# note 1\n# note 2\n# D H\n6 0.1\n6 0.2\n\n\n8 0.1\n");
	free(buf);

	/* A plain table: blocks alike, comments where they are written. */
	buf = NULL;
	dst = open_memstream(&buf, &len);
	hct_table_init(&t, dst);
	hct_table_columns(&t, 2, cols);
	assert_ok(hct_table_row(&t, (double[]){6, 0.1}));
	hct_table_block(&t);
	assert_ok(hct_table_row(&t, (double[]){8, 0.1}));
	assert_ok(hct_table_finish(&t));
	fclose(dst);
	assert_string_equal(buf, "# D H\n6 0.1\n\n\n8 0.1\n");
	free(buf);

	/* Discarded, and a full disk. */
	assert_ok(hct_table_buffered_notes_first(&t));
	hct_table_columns(&t, 2, cols);
	hct_table_row(&t, (double[]){6, 0.1});
	hct_table_discard(&t);
	dst = fopen("/dev/full", "w");
	if (dst) {
		assert_ok(hct_table_buffered_notes_first(&t));
		hct_table_columns(&t, 2, cols);
		for (int i = 0; i < 5000; i++)
			hct_table_row(&t, (double[]){i, i});
		assert_int_equal(hct_table_commit(&t, dst), HCT_EIO);
		fclose(dst);
	}
}

static void test_status(void **state)
{
	(void)state;
	assert_string_equal(hct_strerror(HCT_OK), "success");
	assert_string_equal(hct_status_name(HCT_EDOMAIN), "HCT_EDOMAIN");
	assert_string_equal(hct_strerror(-1), "unknown status");
	assert_int_equal(hct_error(HCT_ENOCONV, "after %d steps", 12), HCT_ENOCONV);
	assert_string_equal(hct_errmsg(), "after 12 steps");
	hct_error_prefix(HCT_ENOCONV, "D = %g: ", 8.5);
	assert_string_equal(hct_errmsg(), "D = 8.5: after 12 steps");
	hct_error_clear();
	assert_string_equal(hct_errmsg(), "");
}

/* The first failure of a parallel loop: every third index fails with a
 * message naming it, on two threads, in either order; the one reported
 * is the lowest, its message the noting thread's, moved to the caller's
 * thread; none noted is success. */
static void test_first_failure(void **state)
{
	(void)state;
	struct hct_first_failure f;
	hct_first_failure_init(&f);
	hct_error_clear();
	assert_int_equal(hct_first_failure_status(&f), HCT_OK);
	for (int rep = 0; rep < 20; rep++) {
		hct_first_failure_init(&f);
#pragma omp parallel for schedule(dynamic, 1) num_threads(2)
		for (size_t k = 0; k < 300; k++) {
			/* the high indices first, then the low ones: neither the
			 * first nor the last noted is the answer every time */
			size_t j = rep % 2 ? k : 299 - k;
			if (j % 3 == 1)
				hct_first_failure_note(&f, j, hct_error(HCT_EDOMAIN, "index %zu", j));
		}
		hct_error_clear();
		assert_int_equal(hct_first_failure_status(&f), HCT_EDOMAIN);
		assert_string_equal(hct_errmsg(), "index 1");
		assert_int_equal(f.at, 1);
	}
}

/* Arrays resized in place: contents kept; an overflowing size refused
 * with the array untouched. */
static void test_resize(void **state)
{
	int *a = NULL;
	assert_ok(hct_mem_resize((void **)&a, 3, sizeof *a, "test"));
	a[0] = 1, a[1] = 2, a[2] = 3;
	assert_ok(hct_mem_resize((void **)&a, 1000, sizeof *a, "test"));
	assert_true(a[0] == 1 && a[1] == 2 && a[2] == 3);
	int *keep = a;
	assert_int_equal(hct_mem_resize((void **)&a, SIZE_MAX / 2, sizeof *a, "the test array"),
			 HCT_ENOMEM);
	assert_true(a == keep && a[2] == 3);
	assert_non_null(strstr(hct_errmsg(), "the test array"));
	free(a);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_numbers), cmocka_unit_test(test_bounds),
		cmocka_unit_test(test_lists),   cmocka_unit_test(test_table),
		cmocka_unit_test(test_table_buffered), cmocka_unit_test(test_table_blocks),
		cmocka_unit_test(test_status),
		cmocka_unit_test(test_first_failure),
		cmocka_unit_test(test_resize),
	};
	return cmocka_run_group_tests_name("core", tests, NULL, NULL);
}
