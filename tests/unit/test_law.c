/* test_law.c — the laws' parameter tables (law.h): lookup by name, the
 * defaults against the laws' own default functions, get/set by index and
 * by name with their bound checks, parsing, parameter files, the comment
 * line, and the fitted-diameter range. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

#include "core/ini.h"
#include "core/status.h"
#include "rheo/law.h"
#include "rheo/pries.h"
#include "rheo/twofluid.h"
#include "../testutil.h"

static void test_find(void **state)
{
	(void)state;
	assert_ptr_equal(hct_law_find("vitro"), &hct_law_vitro);
	assert_ptr_equal(hct_law_find("vivo1994"), &hct_law_vivo1994);
	assert_ptr_equal(hct_law_find("vivo2005"), &hct_law_vivo2005);
	assert_ptr_equal(hct_law_find("twofluid"), &hct_law_twofluid);
	assert_null(hct_law_find("vivo"));
	assert_null(hct_law_find(""));
	size_t n = 0;
	while (hct_law_nth(n)) {
		const struct hct_law_type *t = hct_law_nth(n);
		/* every law is found under its own name, has a title and a
		 * section, and its parameters fit the callers' storage */
		assert_ptr_equal(hct_law_find(t->name), t);
		assert_non_null(t->title);
		assert_non_null(t->section);
		assert_true(t->params_size <= HCT_LAW_PARAMS_MAX);
		for (size_t i = 0; i < t->nparam; i++)
			assert_int_equal(hct_law_param_index(t, t->param[i].name), (int)i);
		n++;
	}
	assert_int_equal(n, 4);
}

/* The table's defaults are the laws' default structs, bit for bit. */
static void test_defaults(void **state)
{
	(void)state;
	struct hct_twofluid_params tf, tf0 = hct_twofluid_default();
	struct hct_pries_params pp, pp0 = hct_pries_default();
	memset(&tf, 0x5a, sizeof tf);
	hct_law_params_default(&hct_law_twofluid, &tf);
	assert_true(tf.geometry == tf0.geometry && tf.e0 == tf0.e0 &&
		    tf.intrinsic == tf0.intrinsic && tf.hmax == tf0.hmax);
	assert_ok(hct_law_params_check(&hct_law_twofluid, &tf));
	memset(&pp, 0x5a, sizeof pp);
	hct_law_params_default(&hct_law_vivo1994, &pp);
	assert_true(pp.fahraeus == pp0.fahraeus && pp.w == pp0.w);
	/* a law without w leaves it zero, not garbage */
	memset(&pp, 0x5a, sizeof pp);
	hct_law_params_default(&hct_law_vitro, &pp);
	assert_true(pp.fahraeus == HCT_FAHRAEUS_1992 && pp.w == 0);
	assert_ok(hct_law_params_check(&hct_law_vitro, &pp));
}

static void test_get_set(void **state)
{
	(void)state;
	const struct hct_law_type *t = &hct_law_twofluid;
	struct hct_twofluid_params p = hct_twofluid_default();
	double v;
	int ie0 = hct_law_param_index(t, "e0"), ihm = hct_law_param_index(t, "hmax");
	int ig = hct_law_param_index(t, "geometry");
	assert_true(ie0 >= 0 && ihm >= 0 && ig >= 0);
	assert_int_equal(hct_law_param_index(t, "w"), -1);

	assert_ok(hct_law_param_set(t, &p, (size_t)ie0, 1.385));
	assert_true(p.e0 == 1.385);
	assert_ok(hct_law_param_get(t, &p, (size_t)ie0, &v));
	assert_true(v == 1.385);
	assert_ok(hct_law_param_set_name(t, &p, "intrinsic", 2.385));
	assert_true(p.intrinsic == 2.385);
	assert_ok(hct_law_param_get_name(t, &p, "intrinsic", &v));
	assert_true(v == 2.385);
	assert_ok(hct_law_param_set(t, &p, (size_t)ig, 1));
	assert_true(p.geometry == HCT_GEOM_SLIT);

	/* out of bounds: refused, named, unchanged */
	assert_int_equal(hct_law_param_set(t, &p, (size_t)ie0, -0.5), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "e0"));
	assert_true(p.e0 == 1.385);
	assert_int_equal(hct_law_param_set(t, &p, (size_t)ihm, 1.0000001), HCT_EINVAL);
	assert_int_equal(hct_law_param_set(t, &p, (size_t)ihm, 1e-101), HCT_EINVAL);
	assert_int_equal(hct_law_param_set(t, &p, (size_t)ihm, NAN), HCT_EINVAL);
	assert_true(p.hmax == 1.0);
	assert_int_equal(hct_law_param_set_name(t, &p, "intrinsic", 0), HCT_EINVAL);
	assert_int_equal(hct_law_param_set(t, &p, (size_t)ig, 2), HCT_EINVAL);
	assert_int_equal(hct_law_param_set(t, &p, (size_t)ig, 0.5), HCT_EINVAL);
	assert_true(p.geometry == HCT_GEOM_SLIT);
	/* no such parameter */
	assert_int_equal(hct_law_param_set_name(t, &p, "w", 1), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "'w'"));
	assert_int_equal(hct_law_param_get_name(t, &p, "w", &v), HCT_EINVAL);
	assert_int_equal(hct_law_param_get(t, &p, t->nparam, &v), HCT_EINVAL);
	assert_int_equal(hct_law_param_set(t, &p, t->nparam, 1), HCT_EINVAL);

	/* vivo1994 has the layer width, vitro has not */
	struct hct_pries_params pp = hct_pries_default();
	assert_ok(hct_law_param_set_name(&hct_law_vivo1994, &pp, "w", 0.85));
	assert_true(pp.w == 0.85);
	assert_int_equal(hct_law_param_set_name(&hct_law_vitro, &pp, "w", 0.5), HCT_EINVAL);
	assert_ok(hct_law_param_set_name(&hct_law_vitro, &pp, "fahraeus", 1));
	assert_true(pp.fahraeus == HCT_FAHRAEUS_2005);
}

static void test_parse(void **state)
{
	(void)state;
	const struct hct_law_type *t = &hct_law_twofluid;
	struct hct_twofluid_params p = hct_twofluid_default();
	size_t ig = (size_t)hct_law_param_index(t, "geometry");
	size_t ie0 = (size_t)hct_law_param_index(t, "e0");
	assert_ok(hct_law_param_parse(t, &p, ig, "slit", "--geometry"));
	assert_true(p.geometry == HCT_GEOM_SLIT);
	assert_int_equal(hct_law_param_parse(t, &p, ig, "cone", "--geometry"), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "--geometry: 'cone' is not tube or slit");
	assert_ok(hct_law_param_parse(t, &p, ie0, "0.25", "--e0"));
	assert_true(p.e0 == 0.25);
	assert_int_equal(hct_law_param_parse(t, &p, ie0, "1.5x", "--e0"), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "--e0"));
	assert_int_equal(hct_law_param_parse(t, &p, ie0, "-1", "--e0"), HCT_EINVAL);
	assert_true(p.e0 == 0.25);
	assert_int_equal(hct_law_param_parse(t, &p, t->nparam, "1", "x"), HCT_EINVAL);
}

static void test_conf(void **state)
{
	(void)state;
	struct hct_ini *ini;
	struct hct_pries_params pp = hct_pries_default();
	assert_ok(hct_ini_alloc(&ini));
	assert_ok(hct_ini_read_string(ini, "[pries]\nfahraeus = 2005\nw = 0.75\n", "p.params"));
	assert_ok(hct_law_params_conf(&hct_law_vivo1994, ini, &pp));
	assert_true(pp.fahraeus == HCT_FAHRAEUS_2005 && pp.w == 0.75);
	assert_ok(hct_ini_check_unused(ini));
	hct_ini_free(ini);
	/* a bad word names the file, line and key */
	assert_ok(hct_ini_alloc(&ini));
	assert_ok(hct_ini_read_string(ini, "[pries]\nfahraeus = 1994\n", "p.params"));
	assert_int_equal(hct_law_params_conf(&hct_law_vitro, ini, &pp), HCT_ESYNTAX);
	assert_non_null(strstr(hct_errmsg(), "p.params:2"));
	hct_ini_free(ini);
	/* w is not a key of vitro's */
	assert_ok(hct_ini_alloc(&ini));
	assert_ok(hct_ini_read_string(ini, "[pries]\nw = 0.75\n", "p.params"));
	assert_ok(hct_law_params_conf(&hct_law_vitro, ini, &pp));
	assert_int_equal(hct_ini_check_unused(ini), HCT_ESYNTAX);
	hct_ini_free(ini);
}

static void test_describe(void **state)
{
	(void)state;
	char buf[256];
	struct hct_twofluid_params p = hct_twofluid_default();
	struct hct_pries_params pp = hct_pries_default();
	p.e0 = 1.385;
	hct_law_params_describe(&hct_law_twofluid, &p, buf, sizeof buf);
	assert_string_equal(buf, "geometry = tube, e0 = 1.385 um, intrinsic = 2.5, hmax = 1");
	pp.fahraeus = HCT_FAHRAEUS_2005;
	hct_law_params_describe(&hct_law_vivo1994, &pp, buf, sizeof buf);
	assert_string_equal(buf, "fahraeus = 2005 (Pries & Secomb 2005), w = 1.1 um");
	/* a short buffer gets a terminated prefix; the return is the length */
	int n = hct_law_params_describe(&hct_law_twofluid, &p, buf, 10);
	assert_int_equal(strlen(buf), 9);
	assert_true(n > 10);
}

static void test_fitrange(void **state)
{
	(void)state;
	struct hct_fitrange fr = {0, 0, 0};
	char buf[256];
	assert_true(hct_law_fitted(&hct_law_vitro, 3.3));
	assert_true(hct_law_fitted(&hct_law_vitro, 1978));
	assert_false(hct_law_fitted(&hct_law_vitro, 3.29));
	assert_true(hct_law_fitted(&hct_law_twofluid, 0.1));
	assert_false(hct_fitrange_message(&fr, &hct_law_vitro, NULL, buf, sizeof buf));
	assert_string_equal(buf, "");
	hct_fitrange_add(&fr, &hct_law_vitro, 2.385);
	hct_fitrange_add(&fr, &hct_law_vitro, 23.85);
	hct_fitrange_add(&fr, &hct_law_vitro, 2385);
	hct_fitrange_add(&fr, &hct_law_vitro, 1.5);
	hct_fitrange_add(&fr, &hct_law_twofluid, 0.5);
	assert_int_equal(fr.n, 3);
	assert_true(hct_fitrange_message(&fr, &hct_law_vitro, "segments", buf, sizeof buf));
	assert_string_equal(buf, "3 segments in [1.5, 2385] are outside the range 3.3-1978 um "
			    "the vitro law was fitted on: extrapolated");
}

/* Every diameter's admissible interval lies inside the law's limits. */
static void test_limits(void **state)
{
	(void)state;
	struct hct_twofluid_params p = hct_twofluid_default();
	struct hct_pries_params pp = hct_pries_default();
	struct hct_law tf = {&hct_law_twofluid, &p}, vi = {&hct_law_vitro, &pp};
	struct hct_interval lim, iv;
	p.hmax = 0.8385;
	hct_law_limits(&tf, HCT_VAR_HT, &lim);
	assert_true(lim.lo == 0 && lim.hi == 0.8385 && !lim.lo_open && lim.hi_open);
	for (double D = 4.1; D < 1e4; D *= 1.385)
		for (int w = 0; w < 2; w++) {
			enum hct_var v = w ? HCT_VAR_HD : HCT_VAR_HT;
			hct_law_limits(&tf, v, &lim);
			assert_ok(hct_law_interval(&tf, D, v, &iv));
			assert_true(iv.lo >= lim.lo && iv.hi <= lim.hi);
		}
	/* a law without limits: [0, 1] */
	hct_law_limits(&vi, HCT_VAR_HD, &lim);
	assert_true(lim.lo == 0 && lim.hi == 1 && !lim.lo_open && !lim.hi_open);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_find),
		cmocka_unit_test(test_defaults),
		cmocka_unit_test(test_get_set),
		cmocka_unit_test(test_parse),
		cmocka_unit_test(test_conf),
		cmocka_unit_test(test_describe),
		cmocka_unit_test(test_fitrange),
		cmocka_unit_test(test_limits),
	};
	return cmocka_run_group_tests_name("law", tests, NULL, NULL);
}
