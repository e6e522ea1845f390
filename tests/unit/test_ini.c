/* test_ini.c — the INI reader: sections, keys, errors with file:line:key. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/ini.h"
#include "core/status.h"
#include "../testutil.h"

static struct hct_ini *parse(const char *text, int want)
{
	struct hct_ini *ini;
	assert_ok(hct_ini_alloc(&ini));
	assert_int_equal(hct_ini_read_string(ini, text, "scene.ini"), want);
	return ini;
}

static void test_good(void **state)
{
	(void)state;
	struct hct_ini *ini = parse("# a scene\n[lattice]\nW = 32   # width\n tau=0.8\n\n"
				    "[run]\nsteps = 1000\nname = poiseuille\ncollision = trt\n"
				    "[output]\n; empty but present\n", HCT_OK);
	static const char *const known[] = {"lattice", "run", "output", NULL};
	static const char *const coll[] = {"bgk", "trt", NULL};
	double W, tau, g = 7;
	long steps;
	const char *name;
	int c;
	bool found;
	struct hct_bounds pos = {NULL, 0.5, NAN, true, false};
	assert_ok(hct_ini_check_sections(ini, known));
	assert_true(hct_ini_has_section(ini, "output"));
	assert_false(hct_ini_has_section(ini, "cells"));
	assert_ok(hct_ini_get_double(ini, "lattice", "W", NULL, &W, NULL));
	assert_ok(hct_ini_get_double(ini, "lattice", "tau", &pos, &tau, NULL));
	assert_true(W == 32 && tau == 0.8);
	assert_ok(hct_ini_get_double(ini, "drive", "g", NULL, &g, &found));
	assert_false(found);
	assert_true(g == 7);
	assert_ok(hct_ini_get_long(ini, "run", "steps", 1, 1000000, &steps, NULL));
	assert_int_equal(steps, 1000);
	assert_ok(hct_ini_get_string(ini, "run", "name", &name, NULL));
	assert_string_equal(name, "poiseuille");
	assert_ok(hct_ini_get_choice(ini, "run", "collision", coll, &c, NULL));
	assert_int_equal(c, 1);
	assert_ok(hct_ini_check_unused(ini));

	/* -s overrides replace, add and create sections. */
	assert_ok(hct_ini_override(ini, "lattice.tau=0.9"));
	assert_ok(hct_ini_override(ini, "cells.count=40"));
	assert_ok(hct_ini_get_double(ini, "lattice", "tau", &pos, &tau, NULL));
	assert_true(tau == 0.9);
	assert_true(hct_ini_has_section(ini, "cells"));
	assert_int_equal(hct_ini_check_sections(ini, known), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "[cells]"));
	assert_int_equal(hct_ini_check_unused(ini), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "cells.count"));
	assert_int_equal(hct_ini_override(ini, "nodot=1"), HCT_EINVAL);
	assert_int_equal(hct_ini_override(ini, "a.b="), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "-s 'a.b=': no value for a.b");
	assert_int_equal(hct_ini_override(ini, ".b=1"), HCT_EINVAL);
	hct_ini_free(ini);
}

/* Each malformed input names the file, the line and the key. */
static void test_errors(void **state)
{
	(void)state;
	static const struct {
		const char *text, *want;
	} cases[] = {
		{"W = 3\n", "scene.ini:1: W: key outside any [section]"},
		{"[a]\nW = 3\nW = 4\n", "scene.ini:3: [a] W: duplicate key (first at line 2)"},
		{"[a]\n[a]\n", "scene.ini:2: [a]: duplicate section"},
		{"[a]\njunk\n", "scene.ini:2: expected 'key = value'"},
		{"[a\n", "scene.ini:1: malformed section header"},
		{"[a b]\n", "scene.ini:1: bad section name"},
		{"[a]\nx y = 1\n", "scene.ini:2: bad key name"},
		{"[a]\nx =\n", "scene.ini:2: [a] x: empty value"},
	};
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		struct hct_ini *ini = parse(cases[i].text, HCT_ESYNTAX);
		if (!strstr(hct_errmsg(), cases[i].want)) {
			print_error("case %zu: got '%s', want '%s'\n", i, hct_errmsg(), cases[i].want);
			fail();
		}
		hct_ini_free(ini);
	}
	struct hct_ini *ini = parse("[lattice]\nW = 3x\ntau = 0.4\nn = 2.5\nc = foo\n"
				    "typo = 1\n", HCT_OK);
	double x;
	long n;
	int c;
	struct hct_bounds b = {NULL, 0.5, NAN, true, false};
	static const char *const coll[] = {"bgk", "trt", NULL};
	assert_int_equal(hct_ini_get_double(ini, "lattice", "W", NULL, &x, NULL), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "scene.ini:2: [lattice] W: '3x': trailing garbage"));
	assert_int_equal(hct_ini_get_double(ini, "lattice", "tau", &b, &x, NULL), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "scene.ini:3: [lattice] tau: value: 0.4 must be > 0.5"));
	assert_int_equal(hct_ini_get_long(ini, "lattice", "n", 1, 9, &n, NULL), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "scene.ini:4: [lattice] n:"));
	assert_int_equal(hct_ini_get_choice(ini, "lattice", "c", coll, &c, NULL), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "'foo' is not one of bgk|trt"));
	assert_int_equal(hct_ini_get_double(ini, "lattice", "L", NULL, &x, NULL), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "[lattice] L: missing required key"));
	assert_int_equal(hct_ini_check_unused(ini), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "scene.ini:6: [lattice] typo: unknown key"));
	hct_ini_free(ini);
}

/* Messages about accepted values that do not go together: the place of
 * the key (file and line, -s, or only the file when it is absent) and of
 * a second key. */
static void test_key_errors(void **state)
{
	(void)state;
	struct hct_ini *ini = parse("[drive]\numax = 1\ng = 2\n[run]\n", HCT_OK);
	char at[64];
	assert_int_equal(hct_ini_error(ini, "drive", "g", HCT_EINVAL, "conflicts with %s", "umax"),
			 HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "scene.ini:3: [drive] g: conflicts with umax");
	assert_int_equal(hct_ini_error(ini, "run", NULL, HCT_ESYNTAX, "empty"), HCT_ESYNTAX);
	assert_string_equal(hct_errmsg(), "scene.ini:4: [run]: empty");
	hct_ini_error(ini, "run", "steps", HCT_ESYNTAX, "needed");
	assert_string_equal(hct_errmsg(), "scene.ini: [run] steps: needed");
	hct_ini_error(ini, "cells", NULL, HCT_ESYNTAX, "needed");
	assert_string_equal(hct_errmsg(), "scene.ini: [cells]: needed");
	assert_string_equal(hct_ini_where(ini, "drive", "umax", at, sizeof at), "scene.ini:2");
	assert_string_equal(hct_ini_where(ini, "drive", "reynolds", at, sizeof at), "");
	assert_string_equal(hct_ini_where(ini, "cells", "n", at, sizeof at), "");
	assert_ok(hct_ini_override(ini, "drive.g=3"));
	assert_ok(hct_ini_override(ini, "cells.n=3"));
	assert_string_equal(hct_ini_where(ini, "drive", "g", at, sizeof at), "-s");
	hct_ini_error(ini, "drive", "g", HCT_EINVAL, "too big");
	assert_string_equal(hct_errmsg(), "-s drive.g: too big");
	hct_ini_error(ini, "cells", NULL, HCT_EINVAL, "unused");
	assert_string_equal(hct_errmsg(), "-s: [cells]: unused");
	hct_ini_free(ini);
}

static void test_files(void **state)
{
	(void)state;
	struct hct_ini *ini;
	char path[] = "/tmp/hct-test-iniXXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	FILE *f = fdopen(fd, "w");
	fputs("[twofluid]\ne0 = 1.85\n", f);
	fclose(f);
	assert_ok(hct_ini_alloc(&ini));
	assert_ok(hct_ini_read_file(ini, path));
	double e0;
	assert_ok(hct_ini_get_double(ini, "twofluid", "e0", NULL, &e0, NULL));
	assert_true(e0 == 1.85);
	hct_ini_free(ini);
	unlink(path);
	assert_ok(hct_ini_alloc(&ini));
	assert_int_equal(hct_ini_read_file(ini, "/nonexistent/x.params"), HCT_EIO);
	assert_non_null(strstr(hct_errmsg(), "/nonexistent/x.params: cannot open"));
	hct_ini_free(ini);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_good),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_key_errors),
		cmocka_unit_test(test_files),
	};
	return cmocka_run_group_tests_name("ini", tests, NULL, NULL);
}
