/* test_twofluid_hard.c — the two-fluid model where it is numerically hard:
 * no admissible region (W <= 2 e0), a region cut short (W = 6), the plug
 * limit within 1e-12 of packing, huge and tiny vessels, H_t = 0, tiny e0,
 * and the tolerance ladder of the optimum.  Nothing may come out NaN. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <float.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

#include "core/status.h"
#include "rheo/twofluid.h"
#include "../testutil.h"

static void assert_finite_state(const struct hct_twofluid_state *s)
{
	assert_true(isfinite(s->h_core) && isfinite(s->e) && isfinite(s->eta_core));
	assert_true(isfinite(s->q_rbc) && isfinite(s->q_t) && isfinite(s->h_r));
	assert_true(isfinite(s->dq_rbc) && isfinite(s->dq_t) && isfinite(s->dh_r));
}

static void test_no_region(void **state)
{
	(void)state;
	static const double W[] = {4.0, 3.0, 0.5, 1e-9};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 4; i++) {
			struct hct_twofluid_params p = hct_twofluid_default();
			struct hct_law law = {&hct_law_twofluid, &p};
			struct hct_interval iv;
			struct hct_optimum o;
			struct hct_twofluid_state s;
			p.geometry = g;
			/* each geometry's own width: a tube's D, a slit's W */
			const char *w = g == HCT_GEOM_TUBE ? "D = " : "W = ";
			assert_int_equal(hct_twofluid_domain(&p, W[i], &iv), HCT_EDOMAIN);
			assert_non_null(strstr(hct_errmsg(), "<= 2 e0"));
			assert_true(strncmp(hct_errmsg(), w, 4) == 0);
			assert_non_null(strstr(hct_errmsg(), g == HCT_GEOM_TUBE ? "core radius c = D/2"
								       : "core half-width c = W/2"));
			assert_int_equal(hct_law_optimum(&law, W[i], 1e-10, 500, &o), HCT_EDOMAIN);
			assert_int_equal(hct_twofluid_eval(&p, W[i], 0.3, &s), HCT_EDOMAIN);
			assert_non_null(strstr(hct_errmsg(), w));
		}
	/* Just above W = 2 e0 the slit is admissible up to H_m, the tube only
	 * up to H_m ((1 - k)/k)^2, which vanishes quadratically. */
	struct hct_twofluid_params p = hct_twofluid_default();
	struct hct_interval iv;
	assert_ok(hct_twofluid_domain(&p, 4.0 * (1 + 1e-6), &iv));
	assert_rel(iv.hi, 1e-12, 1e-5);
	p.geometry = HCT_GEOM_SLIT;
	assert_ok(hct_twofluid_domain(&p, 4.0 * (1 + 1e-6), &iv));
	assert_true(iv.hi == 1.0 && iv.hi_open);
}

/* Tube, W = 6, e0 = 2: admissible only for H_t < 0.25, and the flux keeps
 * rising to that end: a boundary optimum, reported as such. */
static void test_w6(void **state)
{
	(void)state;
	struct hct_twofluid_params p = hct_twofluid_default();
	struct hct_law law = {&hct_law_twofluid, &p};
	struct hct_interval iv;
	struct hct_twofluid_state s;
	struct hct_optimum o;
	assert_ok(hct_twofluid_domain(&p, 6.0, &iv));
	assert_close(iv.hi, 0.25, 1e-16);
	assert_true(iv.hi_open && iv.lo == 0 && !iv.lo_open);
	assert_ok(hct_twofluid_eval(&p, 6.0, 0.25 * (1 - 1e-12), &s));
	assert_finite_state(&s);
	assert_true(s.h_core < 1 && s.h_core > 1 - 1e-11);
	assert_int_equal(hct_twofluid_eval(&p, 6.0, 0.25, &s), HCT_EDOMAIN);
	assert_int_equal(hct_twofluid_eval(&p, 6.0, 0.3, &s), HCT_EDOMAIN);
	assert_ok(hct_law_optimum(&law, 6.0, 1e-10, 500, &o));
	assert_int_equal(o.edge, +1);
	assert_close(o.ho, 0.25, 1e-15);
	assert_close(o.ht_max, 0.25, 1e-16);
	/* At the plug end the core does not move relative to... it moves as a
	 * plug inside the plasma layer e = 2 (1 - 0.25) = 1.5: Q_RBC/Q_0 = 2 H_t (1 - gamma^2). */
	double g = 1 - 1.5 / 3;
	assert_rel(o.q_opt, 2 * 0.25 * (1 - g * g), 1e-12);
}

/* H_t within 1e-12 of H_m in a wide tube: eta -> infinity, the core a plug
 * and the layer vanishing; fluxes finite and continuous. */
static void test_plug_limit(void **state)
{
	(void)state;
	static const double hm[] = {1.0, 0.85, 0.6};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 3; i++) {
			struct hct_twofluid_params p = {g, 2.0, 2.5, hm[i]};
			struct hct_twofluid_state a, b;
			double ht = hm[i] * (1 - 1e-12);
			assert_ok(hct_twofluid_eval(&p, 100.0, ht, &a));
			assert_ok(hct_twofluid_eval(&p, 100.0, hm[i] * (1 - 2e-12), &b));
			assert_finite_state(&a);
			assert_finite_state(&b);
			assert_true(a.h_core < hm[i]);
			assert_true(a.eta_core > 1e15);
			/* 1/eta ~ 0: Q_RBC -> H_t 2 (1 - gamma^2) (tube), 3/2 (1 - gamma^2)
			 * (slit); 1 - u from the H_t actually represented, not from 1e-12 */
			double eps = 2.0 / 50 * ((hm[i] - ht) / hm[i]), a2 = eps * (2 - eps);
			/* ... up to the plug's own slip, gamma^2/eta against the layer's a2 */
			assert_rel(a.q_rbc, ht * (g == HCT_GEOM_TUBE ? 2 : 1.5) * a2,
				   1e-12 + 1 / (a.eta_core * a2));
			assert_rel(b.q_rbc, 2 * a.q_rbc, 1e-3);
			assert_true(a.h_r <= 1.0 + 1e-12 && a.h_r >= ht);
		}
}

static void test_extreme_diameters(void **state)
{
	(void)state;
	for (int g = 0; g < 2; g++) {
		struct hct_twofluid_params p = hct_twofluid_default();
		struct hct_law law = {&hct_law_twofluid, &p};
		struct hct_optimum o;
		struct hct_vessel v;
		p.geometry = g;
		/* 1e6 um: the layer is 4e-6 of the radius, H_o -> 1/(1 + 2.5) */
		assert_ok(hct_law_optimum(&law, 1e6, 1e-12, 500, &o));
		assert_int_equal(o.edge, 0);
		assert_rel(o.ho, 1 / 3.5, 1e-4);
		assert_true(o.ho > 1 / 3.5);
		assert_ok(hct_law_at(&law, 1e6, HCT_VAR_HD, 0.45, 1e-12, &v));
		assert_rel(v.ht, 0.45, 1e-5);
		assert_ok(hct_law_optimum(&law, 1e12, 1e-12, 500, &o));
		assert_rel(o.ho, 1 / 3.5, 1e-10);
	}
}

static void test_zero_hematocrit(void **state)
{
	(void)state;
	for (int g = 0; g < 2; g++) {
		struct hct_twofluid_params p = hct_twofluid_default();
		struct hct_twofluid_state s, t;
		p.geometry = g;
		assert_ok(hct_twofluid_eval(&p, 9.7, 0.0, &s));
		assert_finite_state(&s);
		assert_true(s.q_rbc == 0 && s.h_r == 0 && s.h_core == 0 && s.eta_core == 1);
		assert_true(s.q_t == 1 && s.e == 2.0);
		/* H_r/H_t has a finite limit: the slope at 0 */
		assert_ok(hct_twofluid_eval(&p, 9.7, 1e-12, &t));
		assert_rel(t.h_r / 1e-12, s.dh_r, 1e-9);
		assert_true(s.dh_r > 1);
	}
}

/* A tiny cell-free layer tends continuously to the homogeneous optimum. */
static void test_tiny_e0(void **state)
{
	(void)state;
	for (int g = 0; g < 2; g++) {
		struct hct_twofluid_params p = {g, 1e-12, 2.5, 1.0};
		struct hct_law law = {&hct_law_twofluid, &p};
		struct hct_optimum o;
		assert_ok(hct_law_optimum(&law, 8.0, 1e-13, 500, &o));
		assert_rel(o.ho, 1 / 3.5, 1e-10);
		p.e0 = 1e-300;
		assert_ok(hct_law_optimum(&law, 8.0, 1e-13, 500, &o));
		assert_rel(o.ho, 1 / 3.5, 1e-12);
	}
}

/* Each tolerance is met: the optimum against a tighter solve. */
static void test_tolerance_ladder(void **state)
{
	(void)state;
	static const double D[] = {8.0, 23.85, 151.2, 2000.0};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 4; i++) {
			struct hct_twofluid_params p = hct_twofluid_default();
			struct hct_law law = {&hct_law_twofluid, &p};
			struct hct_optimum ref, o;
			p.geometry = g;
			assert_ok(hct_law_optimum(&law, D[i], 1e-15, 500, &ref));
			for (double tol = 1e-3; tol >= 1e-13; tol /= 10) {
				assert_ok(hct_law_optimum(&law, D[i], tol, 500, &o));
				assert_rel(o.ho, ref.ho, 10 * tol);
			}
		}
}

/* The crossing diameter satisfies its defining equation. */
static void test_crossing(void **state)
{
	(void)state;
	struct hct_twofluid_params p = hct_twofluid_default();
	struct hct_law law = {&hct_law_twofluid, &p};
	double d[60], dstar[4];
	size_t n, skip;
	for (int i = 0; i < 60; i++)
		d[i] = 5 * pow(200.0, i / 59.0);
	assert_ok(hct_law_crossings(&law, d, 60, 0.45, 1e-12, 500, dstar, 4, &n, &skip));
	assert_int_equal(n, 1);
	assert_true(skip > 0); /* below W = 4 nothing is admissible */
	struct hct_vessel v;
	struct hct_optimum o;
	assert_ok(hct_law_at(&law, dstar[0], HCT_VAR_HD, 0.45, 1e-14, &v));
	assert_ok(hct_law_optimum(&law, dstar[0], 1e-14, 500, &o));
	assert_close(v.ht, o.ho, 1e-12);
	assert_true(dstar[0] > 20 && dstar[0] < 30);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_no_region),      cmocka_unit_test(test_w6),
		cmocka_unit_test(test_plug_limit),     cmocka_unit_test(test_extreme_diameters),
		cmocka_unit_test(test_zero_hematocrit), cmocka_unit_test(test_tiny_e0),
		cmocka_unit_test(test_tolerance_ladder), cmocka_unit_test(test_crossing),
	};
	return cmocka_run_group_tests_name("twofluid-hard", tests, NULL, NULL);
}
