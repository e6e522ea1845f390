/* test_pries_hard.c — the numerically hard places of the Pries laws and
 * the Fåhræus relation (rheo/pries.h):
 *
 * - the inverse Fåhræus relation as x -> 1 (large D), where the textbook
 *   closed form cancels completely (x - 1 = -2.2e-44 at D = 1e4 um), and
 *   near x = 2 (D = 0.175 um), where the inverse is ill-conditioned;
 * - 1e-11 D^12 for large D (it overflows near D = 1e25.6);
 * - the sign change of C(D) near 8.05 um, where F is 0/0;
 * - H_d -> 1, where eta diverges (C < 0) or stays finite (C > 0);
 * - the endothelial surface layer never closing the lumen.
 *
 * Reference numbers: mpmath at 40 digits on the published formula text,
 * as in tests/unit/test_pries.c.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "core/status.h"
#include "rheo/pries.h"
#include "../testutil.h"

#define N(a) (sizeof(a) / sizeof((a)[0]))

/* H_d(H_t(H_d)) = H_d to 1e-13 relative over the whole (D, H_d) range,
 * both sets of constants, including D = 1e4 um where x - 1 = -2e-44.
 * Below D = 0.3 um the inverse itself is ill-conditioned near the top
 * (at x = 2, D = 0.175 um, dH_t/dH_d = 0 at H_d = 1): a rounding of H_t
 * moves H_d by eps/(dH_t/dH_d).  There the bound is that conditioning,
 * and the backward error, H_t(H_d(H_t)) = H_t, is checked instead. */
static void test_fahraeus_roundtrip(void **state)
{
	static const enum hct_fahraeus fs[] = {HCT_FAHRAEUS_1992, HCT_FAHRAEUS_2005};
	double worst = 0;
	long n = 0;
	(void)state;
	for (size_t k = 0; k < 2; k++)
		for (int i = 0; i <= 400; i++) {
			/* D from 1e-3 to 1e4 um, then 1e30. */
			double D = i == 400 ? 1e30 : pow(10, -3 + 7.0 * i / 399);
			double top = hct_fahraeus_hdmax(fs[k], D);
			for (int j = 0; j <= 200; j++) {
				double hd = j == 200 ? nextafter(top, 0) : top * j / 200.0 * 0.99999;
				if (j == 1)
					hd = 1e-300;
				double dht, ht = hct_fahraeus_ht(fs[k], D, hd, &dht);
				double back = hct_fahraeus_hd(fs[k], D, ht);
				double err = hd == 0 ? fabs(back) : fabs(back - hd) / hd;
				double tol = 1e-13;
				if (D < 0.3) {
					if (hd > 0)
						tol += 4 * DBL_EPSILON * (ht / hd) / dht;
					near_abs(hct_fahraeus_ht(fs[k], D, back, NULL), ht, 4 * DBL_EPSILON,
						 "backward error");
				} else {
					worst = fmax(worst, err);
				}
				n++;
				if (!(err <= tol)) {
					print_error("D = %.17g H_d = %.17g: H_t = %.17g, back %.17g\n", D, hd,
						    ht, back);
					fail();
				}
			}
		}
	assert_true(n == 2 * 401 * 201 && worst <= 1e-13);
}

/* The textbook closed form cancels catastrophically in large vessels;
 * the conjugate form does not. */
static void test_fahraeus_naive_form_fails(void **state)
{
	const double D = 2000, hd = 0.2385;
	double x = 1 + hct_fahraeus_excess(HCT_FAHRAEUS_1992, D);
	double ht = hct_fahraeus_ht(HCT_FAHRAEUS_1992, D, hd, NULL);
	double a = x / (2 - 2 * x);
	double naive = -a + sqrt(a * a + ht / (1 - x));
	(void)state;
	assert_true(fabs(naive - hd) > 1e-10);
	near_rel(hct_fahraeus_hd(HCT_FAHRAEUS_1992, D, ht), hd, 1e-15, "stable inverse");
	/* Exact where y = 0: H_d = H_t. */
	near_rel(hct_fahraeus_hd(HCT_FAHRAEUS_1992, 1e4, 0.6173), 0.6173, 0, "D = 1e4");
}

/* 1e-11 D^12 overflows near D = 1e25.6: C(D) must not. */
static void test_large_diameters(void **state)
{
	static const double Ds[] = {1e4, 1e20, 1e26, 1e30, 1e300};
	(void)state;
	for (size_t i = 0; i < N(Ds); i++) {
		double C = hct_pries_c(Ds[i]), d;
		near_rel(C, -0.8, 1e-15, "C at large D");
		double e = hct_pries_eta_vitro(Ds[i], 0.45, &d);
		assert_true(isfinite(e) && isfinite(d));
		/* F(0.45) = 1: eta_vitro(D, 0.45) = eta45(D) -> 3.2 */
		near_rel(e, hct_pries_eta45_vitro(Ds[i]), 1e-15, "eta_vitro(D, 0.45) = eta45");
		if (Ds[i] >= 1e20)
			near_rel(e, 3.2, 1e-15, "eta45 -> 3.2");
		assert_true(isfinite(hct_pries_eta_vivo2005(Ds[i], 0.6173, &d)) && isfinite(d));
		near_rel(hct_fahraeus_hd(HCT_FAHRAEUS_2005, Ds[i], 0.2385), 0.2385, 1e-15, "inverse");
	}
	/* Up to the largest double: W_max (D - D_off) alone would overflow
	 * above 6.9e307 and made the ESL law NaN there; every law has its
	 * optimum up to DBL_MAX. */
	static const double Dbig[] = {6.8e307, 8e307, 1e308, DBL_MAX};
	const struct hct_law_type *types[] = {&hct_law_vitro, &hct_law_vivo1994,
					      &hct_law_vivo2005};
	struct hct_pries_params p = hct_pries_default();
	for (size_t i = 0; i < N(Dbig); i++) {
		double d;
		near_rel(hct_pries_w_as(Dbig[i]), 2.6, 1e-15, "W_as -> W_max");
		near_rel(hct_pries_w_ph(Dbig[i]), 2.6, 1e-15, "W_ph -> W_max");
		assert_true(isfinite(hct_pries_eta_vivo2005(Dbig[i], 0.6173, &d)) && isfinite(d));
		near_rel(hct_pries_eta_vivo2005(Dbig[i], 0.45, NULL), 3.2, 1e-15, "ESL -> 3.2");
		for (size_t k = 0; k < N(types); k++) {
			struct hct_law law = {types[k], &p};
			struct hct_optimum o;
			assert_int_equal(hct_law_optimum(&law, Dbig[i], 1e-10, 500, &o), HCT_OK);
			assert_true(isfinite(o.ho) && o.ho > 0 && o.ho < 1 && isfinite(o.q_opt));
		}
	}

	/* Where the 1e-11 D^12 branch switches (D = 10^(11/12)): continuous. */
	double Dsw = pow(10, 11.0 / 12);
	near_rel(hct_pries_c(nextafter(Dsw, 0)), hct_pries_c(nextafter(Dsw, 20)), 1e-13,
		 "C at the branch switch");
}

/* C(D) changes sign near 8.05 µm: F is 0/0 there; its limit is
 * ln(1 - H)/ln(0.55), and F is continuous through it. */
static void test_c_sign_change(void **state)
{
	double lo = 8.0, hi = 8.1;
	(void)state;
	assert_true(hct_pries_c(lo) > 0 && hct_pries_c(hi) < 0);
	for (int i = 0; i < 200 && hi > lo; i++) {
		double mid = 0.5 * (lo + hi);
		if (mid == lo || mid == hi)
			break;
		if (hct_pries_c(mid) > 0)
			lo = mid;
		else
			hi = mid;
	}
	/* mpmath: C = 0 at D = 8.0519... */
	near_abs(lo, 8.05189, 1e-4, "root of C");
	assert_true(fabs(hct_pries_c(lo)) < 1e-14);
	static const double hs[] = {0.2385, 0.6173, 0.9871};
	for (size_t i = 0; i < N(hs); i++) {
		double lim = log1p(-hs[i]) / log(0.55), dlim = -1 / ((1 - hs[i]) * log(0.55)), dF;
		near_rel(hct_pries_shape(lo, hs[i], &dF), lim, 1e-12, "F at C ~ 0");
		near_rel(dF, dlim, 1e-12, "dF at C ~ 0");
		near_rel(hct_pries_shape(hi, hs[i], NULL), lim, 1e-12, "F at C ~ -0");
		/* 1e-9 µm either side: F moves by O(1e-9), no jump. */
		near_rel(hct_pries_shape(lo - 1e-9, hs[i], NULL), lim, 1e-8, "F below");
		near_rel(hct_pries_shape(hi + 1e-9, hs[i], NULL), lim, 1e-8, "F above");
	}
}

/* H_d -> 1: the flux goes to 0 where C < 0 and stays finite where C > 0. */
static void test_packing_limit(void **state)
{
	struct hct_pries_params p = hct_pries_default();
	struct hct_interval iv, hv;
	struct hct_vessel v;
	struct hct_law law = {&hct_law_vitro, &p};
	(void)state;
	assert_int_equal(hct_law_domain(&law, 23.85, &iv, &hv), HCT_OK);
	assert_true(iv.lo == 0 && !iv.lo_open && iv.hi == 1 && iv.hi_open);
	/* H_t at the largest H_d the solvers use, 1 - 4 eps. */
	assert_true(hv.hi > 1 - 1e-14 && hv.hi <= 1 && hv.hi_open);
	double top = hct_interval_top(&iv);
	assert_int_equal(hct_law_at(&law, 23.85, HCT_VAR_HD, top, 1e-12, &v), HCT_OK);
	/* eta ~ (1 - H_d)^C, C = -0.967: Q_rbc of order 1e-15. */
	assert_true(v.qt > 0 && hct_vessel_qrbc(&v) < 1e-13 && isfinite(v.dqt));
	assert_int_equal(hct_law_at(&law, 23.85, HCT_VAR_HD, 1.0, 1e-12, &v), HCT_EDOMAIN);
	assert_int_equal(law.type->eval(&p, 23.85, 1.0, &v), HCT_EDOMAIN);
	/* C(4.137) > 0: the limit eta(1) = 1 + (eta45 - 1)/(1 - 0.55^C). */
	double C = hct_pries_c(4.137), e1 = 1 + (hct_pries_eta45_vitro(4.137) - 1) /
						   (1 - pow(0.55, C));
	assert_int_equal(hct_law_at(&law, 4.137, HCT_VAR_HD, top, 1e-12, &v), HCT_OK);
	near_rel(hct_vessel_eta(&v), e1, 1e-12, "eta at H_d -> 1, C > 0");
	assert_true(isfinite(v.dqt));
}

/* The ESL never closes the lumen: D - 2 W_eff(H_d = 1) >= 0.505 D for
 * every D, the tightest at D_crit = 10.5 um (mpmath: 2 W_eff/D = 0.49471). */
static void test_esl_never_closes(void **state)
{
	double worst = 0, at = 0;
	(void)state;
	for (int i = 0; i <= 200000; i++) {
		double D = pow(10, -3 + 9.0 * i / 200000);
		double r = 2 * hct_pries_w_eff(D, 1.0) / D;
		if (r > worst)
			worst = r, at = D;
	}
	near_abs(2 * hct_pries_w_eff(10.5, 1.0) / 10.5, 0.49471297923142765, 1e-15, "at D_crit");
	assert_true(worst <= 0.49471297923142765 + 1e-15);
	near_abs(at, 10.5, 1e-3, "where the layer is widest relative to D");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_fahraeus_roundtrip),
		cmocka_unit_test(test_fahraeus_naive_form_fails),
		cmocka_unit_test(test_large_diameters),
		cmocka_unit_test(test_c_sign_change),
		cmocka_unit_test(test_packing_limit),
		cmocka_unit_test(test_esl_never_closes),
	};
	gsl_set_error_handler_off();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
