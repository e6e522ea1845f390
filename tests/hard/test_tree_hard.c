/* test_tree_hard.c — the symmetric tree where it is easy to get
 * wrong: 4a - b - 1 of either sign and within 1e-15 of 0 (the textbook
 * geometric sum cancels), 60 levels (weights spanning 2^49), b = 0, a
 * tree deeper than the law admits (the error must name the level), and
 * levels whose admissible hematocrits do not overlap.
 *
 * Reference values are sums over the levels in long double, with the
 * weights 2^(c(i-1)) computed directly: no closed form, no scaling.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/status.h"
#include "net/tree.h"
#include "rheo/law.h"
#include "rheo/pries.h"
#include "rheo/twofluid.h"
#include "../testutil.h"

/* Q_T/Q_0 of the tree by direct summation in long double. */
static double reference_qt(const struct hct_tree_params *p, size_t n, const struct hct_law *law,
			   double hr)
{
	const long double c = 4 * (long double)p->a - p->b - 1;
	long double S = 0, P = 0;
	for (size_t i = 1; i <= n; i++) {
		struct hct_vessel v;
		if (hct_law_at(law, hct_tree_diameter(p, i), HCT_VAR_HD, hr, 1e-15, &v))
			return NAN;
		const long double w = exp2l(c * (long double)(i - 1));
		S += w / v.qt;
		P += w;
	}
	return (double)(P / S);
}

static struct hct_tree_params params(double a, double b, long levels)
{
	struct hct_tree_params p = hct_tree_default();
	p.a = a;
	p.b = b;
	p.levels = levels;
	return p;
}

/* 4a - b - 1 from +0.83 down through 0 to -0.77: a = 3/8 and b = 1/2 - c
 * hits c = 0 exactly; the others cover both signs, near 0 and far. */
static void test_exponent_sign(void **state)
{
	(void)state;
	struct hct_pries_params pp = hct_pries_default();
	const struct hct_law law = {&hct_law_vitro, &pp};
	const double cs[] = {0.83, 0.3, 1e-6, 1e-9, 1e-15, 0, -1e-15, -1e-9, -1e-6, -0.3, -0.77};
	for (size_t k = 0; k < sizeof cs / sizeof cs[0]; k++) {
		/* b = 0.5 - c would be negative for c = 0.83: a = 1/2 there. */
		struct hct_tree_params p = cs[k] > 0.5 ? params(0.5, 1 - cs[k], 24)
						       : params(0.375, 0.5 - cs[k], 24);
		struct hct_tree *t;
		struct hct_tree_state s;
		p.d1 = 2000;
		assert_ok(hct_tree_alloc(&p, &law, &t));
		assert_close(hct_tree_exponent(t), cs[k], 4e-16);
		for (double hr = 0.1; hr < 0.9; hr += 0.2017) {
			assert_ok(hct_tree_eval(t, hr, 1e-13, &s));
			assert_rel(s.q_t, reference_qt(&p, 24, &law, hr), 2e-14);
		}
		hct_tree_free(t);
	}
	/* The plasma sum itself: the textbook closed form loses digits as
	 * c -> 0 (here more than 5), the expm1 form none. */
	const double c = 1e-12;
	const size_t n = 40;
	long double ref = 0;
	for (size_t j = 0; j < n; j++)
		ref += exp2l((long double)c * (long double)j);
	const double naive = (exp2(c * (double)n) - 1) / (exp2(c) - 1);
	assert_true(fabs(naive - (double)ref) > 1e-6 * (double)ref);
	assert_rel(hct_tree_geomsum(c, n), (double)ref, 1e-15);
	assert_rel(hct_tree_geomsum(-c, n), (double)ref * exp2(-c * (double)(n - 1)), 1e-15);
}

/* 60 levels: with a = 1/2, b = 0.17 the weights span 2^49 and the last
 * levels carry almost all the resistance. */
static void test_deep(void **state)
{
	(void)state;
	struct hct_pries_params pp = hct_pries_default();
	struct hct_twofluid_params tf = hct_twofluid_default();
	const struct hct_law laws[] = {{&hct_law_vitro, &pp}, {&hct_law_twofluid, &tf}};
	const double ab[][2] = {{0.1, 0.5}, {0.1, 0.17}, {0.12, 1.4}};
	for (size_t l = 0; l < 2; l++)
		for (size_t k = 0; k < 3; k++) {
			struct hct_tree_params p = params(ab[k][0], ab[k][1], 60);
			struct hct_tree *t;
			struct hct_tree_state s;
			struct hct_tree_optimum m;
			assert_ok(hct_tree_alloc(&p, &laws[l], &t));
			assert_int_equal(hct_tree_size(t), 60);
			for (double hr = 0.05; hr < 0.6; hr += 0.1313) {
				assert_ok(hct_tree_eval(t, hr, 1e-13, &s));
				assert_rel(s.q_t, reference_qt(&p, 60, &laws[l], hr), 2e-14);
			}
			assert_ok(hct_tree_optimum(t, 1e-11, 500, &m));
			assert_int_equal(m.edge, 0);
			assert_ok(hct_tree_eval(t, m.ho, 1e-11, &s));
			struct hct_tree_state sp, sm;
			const double h = 1e-4;
			assert_ok(hct_tree_eval(t, m.ho + h, 1e-11, &sp));
			assert_ok(hct_tree_eval(t, m.ho - h, 1e-11, &sm));
			const double f2 = (sp.dq_rbc - sm.dq_rbc) / (2 * h);
			assert_true(fabs(s.dq_rbc) <= 4 * fabs(f2) * 1e-11 * m.ho);
			hct_tree_free(t);
		}

	/* Weights 2^(0.83 i) up to 2^49, a law without D: the optimum is the
	 * vessel's, 1/(1 + [eta]) for a homogeneous Krieger-Dougherty fluid. */
	tf.e0 = 0;
	tf.intrinsic = 2.385;
	struct hct_law kd = {&hct_law_twofluid, &tf};
	struct hct_tree_params p = params(0.5, 0.17, 60);
	struct hct_tree *t;
	struct hct_tree_optimum m;
	assert_ok(hct_tree_alloc(&p, &kd, &t));
	assert_rel(hct_tree_exponent(t), 0.83, 1e-15);
	assert_ok(hct_tree_optimum(t, 1e-12, 500, &m));
	assert_rel(m.ho, 1 / (1 + 2.385), 1e-11);
	struct hct_tree_level *lv = malloc(60 * sizeof *lv);
	assert_non_null(lv);
	assert_ok(hct_tree_levels(t, m.ho, 1e-12, lv));
	double sum = 0;
	for (size_t i = 0; i < 60; i++)
		sum += lv[i].share;
	assert_close(sum, 1, 1e-14);
	/* Same viscosity everywhere: the shares are the normalised weights. */
	assert_rel(lv[59].share, exp2(0.83 * 59) / hct_tree_geomsum(0.83, 60), 1e-13);
	assert_rel(lv[59].weight, exp2(0.83 * 59), 1e-13);
	free(lv);
	hct_tree_free(t);
}

/* b = 0: every level as long as the first; 4a - b - 1 = 4a - 1. */
static void test_b_zero(void **state)
{
	(void)state;
	struct hct_pries_params pp = hct_pries_default();
	const struct hct_law law = {&hct_law_vivo2005, &pp};
	const double as[] = {0.1, 0.25, 1.0 / 3, 0.5};
	for (size_t k = 0; k < 4; k++) {
		struct hct_tree_params p = params(as[k], 0, 0);
		struct hct_tree *t;
		struct hct_tree_state s;
		size_t n;
		assert_ok(hct_tree_count(&p, &n));
		assert_ok(hct_tree_alloc(&p, &law, &t));
		assert_rel(hct_tree_length(&p, n), 1, 0);
		for (double hr = 0.05; hr < 0.9; hr += 0.211) {
			assert_ok(hct_tree_eval(t, hr, 1e-13, &s));
			assert_rel(s.q_t, reference_qt(&p, n, &law, hr), 2e-14);
		}
		hct_tree_free(t);
	}
}

/* Deeper than the law admits: the error names the level and D. */
static void test_below_domain(void **state)
{
	(void)state;
	struct hct_twofluid_params tf = hct_twofluid_default();   /* W > 2 e0 = 4 um */
	struct hct_pries_params pp = hct_pries_default();         /* vivo1994: D > W = 1.1 */
	const struct hct_law two = {&hct_law_twofluid, &tf}, vivo = {&hct_law_vivo1994, &pp};
	struct hct_tree_params p = hct_tree_default();
	struct hct_tree *t = (struct hct_tree *)&p;
	p.a = 1;       /* 1000, 500, ..., 3.90625 (level 9), 1.953125 (level 10) */
	p.dmin = 1.5;
	assert_int_equal(hct_tree_alloc(&p, &two, &t), HCT_EDOMAIN);
	assert_null(t);
	assert_non_null(strstr(hct_errmsg(), "level 9 of 10 (D = 3.90625 um)"));
	assert_non_null(strstr(hct_errmsg(), "twofluid"));
	p.dmin = 0.9;  /* 0.9765625 at level 11 */
	assert_int_equal(hct_tree_alloc(&p, &vivo, &t), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "level 11 of 11 (D = 0.9765625 um)"));
	assert_non_null(strstr(hct_errmsg(), "vivo1994"));
	/* One level less and both are admissible. */
	p.dmin = 1.9;
	assert_ok(hct_tree_alloc(&p, &vivo, &t));
	hct_tree_free(t);
	p.dmin = 7.8;
	assert_ok(hct_tree_alloc(&p, &two, &t));
	hct_tree_free(t);
}

/* A law whose admissible H_d slides with D: [D/2000, 0.1 + D/10000). */
static int slide_domain(const void *p, double D, struct hct_interval *iv)
{
	(void)p;
	*iv = (struct hct_interval){D / 2000, 0.1 + D / 10000, false, true};
	return HCT_OK;
}

static int slide_eval(const void *p, double D, double hd, struct hct_vessel *v)
{
	(void)p;
	(void)D;
	*v = (struct hct_vessel){hd, hd, 1 - hd, 1, 1, -1};
	return HCT_OK;
}

static const struct hct_law_type slide = {.name = "slide", .var = HCT_VAR_HD, .fit_dmin = NAN,
					  .fit_dmax = NAN, .domain = slide_domain,
					  .eval = slide_eval};

static void test_no_overlap(void **state)
{
	(void)state;
	const struct hct_law law = {&slide, NULL};
	struct hct_tree_params p = hct_tree_default();
	struct hct_tree *t;
	struct hct_interval iv;
	assert_int_equal(hct_tree_alloc(&p, &law, &t), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "no H_r is admissible at every level: level 1 "));
	assert_non_null(strstr(hct_errmsg(), "level 23 "));
	/* One level whose own interval is empty: [0.155, 0.131). */
	p.d1 = 310;
	p.dmin = 300;
	assert_int_equal(hct_tree_alloc(&p, &law, &t), HCT_EDOMAIN);
	/* 150 um down to 23.6 um: [0.075, 0.1024) overlaps. */
	p.d1 = 150;
	p.dmin = 20;
	assert_ok(hct_tree_alloc(&p, &law, &t));
	hct_tree_hr_domain(t, &iv);
	assert_rel(iv.lo, 0.075, 1e-15);
	assert_rel(iv.hi, 0.1 + hct_tree_diameter(&p, hct_tree_size(t)) / 10000, 1e-15);
	hct_tree_free(t);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_exponent_sign),
		cmocka_unit_test(test_deep),
		cmocka_unit_test(test_b_zero),
		cmocka_unit_test(test_below_domain),
		cmocka_unit_test(test_no_overlap),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
