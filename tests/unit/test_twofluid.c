/* test_twofluid.c — the two-fluid model against independent routes:
 * quadrature of the Stokes velocity profile, the homogeneous (e0 = 0)
 * closed-form optimum, finite differences of the analytic derivatives,
 * the stationarity of the reported optimum, and the Fåhræus inequalities. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>

#include "core/solve.h"
#include "core/status.h"
#include "rheo/twofluid.h"
#include "../testutil.h"

static const double PI = 3.14159265358979323846;

/* Velocity profile of the core-annulus flow at unit pressure gradient,
 * plasma viscosity 1, written from the Stokes equation itself:
 *   tube: v = (R0^2 - r^2)/4 in the plasma, v(c) + (c^2 - r^2)/(4 eta) in the core
 *   slit: v = (h^2 - y^2)/2 in the plasma,  v(c) + (c^2 - y^2)/(2 eta) in the core */
struct profile {
	bool tube;
	double R0, c, eta;
};

static double vel(const struct profile *p, double r)
{
	double n = p->tube ? 4 : 2;
	if (r >= p->c)
		return (p->R0 * p->R0 - r * r) / n;
	return (p->R0 * p->R0 - p->c * p->c) / n + (p->c * p->c - r * r) / (n * p->eta);
}

static double flux_density(double r, void *pp)
{
	const struct profile *p = pp;
	return (p->tube ? 2 * PI * r : 1.0) * vel(p, r);
}

static void check_quadrature(enum hct_geometry g, double D, double ht, double e0, double kk,
			     double hm)
{
	struct hct_twofluid_params par = {g, e0, kk, hm};
	struct hct_twofluid_state s;
	assert_ok(hct_twofluid_eval(&par, D, ht, &s));
	struct profile p = {g == HCT_GEOM_TUBE, D / 2, D / 2 - s.e, s.eta_core};
	double qc, qa, err;
	assert_ok(hct_integrate(flux_density, &p, 0, p.c, 0, 2e-14, &qc, &err));
	assert_ok(hct_integrate(flux_density, &p, p.c, p.R0, 0, 2e-14, &qa, &err));
	double R = p.R0, q0 = p.tube ? PI * R * R * R * R / 8 : R * R * R / 3;
	assert_rel(s.q_t, (qc + qa) / q0, 1e-12);
	assert_rel(s.q_rbc, s.h_core * qc / q0, 1e-12);
	assert_rel(s.h_r, s.h_core * qc / (qc + qa), 1e-12);
	/* cell volume: H c^d = H_t R0^d */
	assert_rel(s.h_core * pow(p.c / R, p.tube ? 2 : 1), ht, 1e-14);
}

static void test_quadrature(void **state)
{
	(void)state;
	static const double D[] = {6.35, 7.3, 23.85, 151.2, 2385.0};
	static const double H[] = {0.0137, 0.2385, 0.4171, 0.6618};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 5; i++)
			for (size_t j = 0; j < 4; j++) {
				struct hct_twofluid_params par = {g, 2.0, 2.5, 1.0};
				struct hct_interval iv;
				assert_ok(hct_twofluid_domain(&par, D[i], &iv));
				if (H[j] < iv.hi)
					check_quadrature(g, D[i], H[j], 2.0, 2.5, 1.0);
			}
	check_quadrature(HCT_GEOM_TUBE, 31.7, 0.3173, 1.385, 3.17, 0.853);
	check_quadrature(HCT_GEOM_SLIT, 12.9, 0.5512, 0.913, 1.73, 0.742);
}

/* e0 = 0: a homogeneous Krieger–Dougherty fluid, Q_RBC/Q_0 = H (1 - H/H_m)^([eta] H_m),
 * maximal at H_o = H_m / (1 + [eta] H_m). */
static void test_homogeneous_optimum(void **state)
{
	(void)state;
	static const double kk[] = {2.5, 2.385, 1.17, 4.2};
	static const double hm[] = {1.0, 0.83, 0.641, 0.97};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 4; i++) {
			struct hct_twofluid_params par = {g, 0.0, kk[i], hm[i]};
			struct hct_law law = {&hct_law_twofluid, &par};
			struct hct_optimum o;
			assert_ok(hct_law_optimum(&law, 17.3, 1e-12, 500, &o));
			double want = hm[i] / (1 + kk[i] * hm[i]);
			assert_rel(o.ho, want, 1e-11);
			assert_rel(o.q_opt, want * pow(1 - want / hm[i], kk[i] * hm[i]), 1e-13);
			assert_int_equal(o.edge, 0);
			assert_rel(o.hr_opt, o.ho, 1e-15);
		}
}

/* Analytic derivatives against a 4th-order central difference. */
static void test_derivatives(void **state)
{
	(void)state;
	static const double D[] = {7.3, 23.85, 151.2};
	static const double H[] = {0.0513, 0.2385, 0.4171, 0.7317};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 3; i++)
			for (size_t j = 0; j < 4; j++) {
				struct hct_twofluid_params par = {g, 1.73, 2.385, 0.93};
				struct hct_interval iv;
				struct hct_twofluid_state s, a, b, c, d;
				double x = H[j], h = 1e-3 * x;
				assert_ok(hct_twofluid_domain(&par, D[i], &iv));
				if (x + 2 * h >= iv.hi)
					continue;
				assert_ok(hct_twofluid_eval(&par, D[i], x, &s));
				assert_ok(hct_twofluid_eval(&par, D[i], x - 2 * h, &a));
				assert_ok(hct_twofluid_eval(&par, D[i], x - h, &b));
				assert_ok(hct_twofluid_eval(&par, D[i], x + h, &c));
				assert_ok(hct_twofluid_eval(&par, D[i], x + 2 * h, &d));
#define FD(f) ((a.f - 8 * b.f + 8 * c.f - d.f) / (12 * h))
				assert_rel(s.dq_rbc, FD(q_rbc), 1e-7);
				assert_rel(s.dq_t, FD(q_t), 1e-7);
				assert_rel(s.dh_r, FD(h_r), 1e-7);
#undef FD
			}
}

/* At the reported optimum the derivative of the flux vanishes, relative to
 * its scale Q/H, to the tolerance asked for. */
static void test_optimum_stationary(void **state)
{
	(void)state;
	static const double D[] = {8.0, 12.7, 23.85, 151.2, 1000.0, 1e5};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 6; i++) {
			struct hct_twofluid_params par = hct_twofluid_default();
			par.geometry = g;
			struct hct_law law = {&hct_law_twofluid, &par};
			struct hct_optimum o;
			struct hct_twofluid_state s, lo, hi;
			assert_ok(hct_law_optimum(&law, D[i], 1e-10, 500, &o));
			assert_int_equal(o.edge, 0);
			assert_ok(hct_twofluid_eval(&par, D[i], o.ho, &s));
			assert_true(fabs(s.dq_rbc) * o.ho / o.q_opt < 1e-8);
			/* and it is a maximum */
			assert_ok(hct_twofluid_eval(&par, D[i], o.ho * (1 - 1e-4), &lo));
			assert_ok(hct_twofluid_eval(&par, D[i], o.ho * (1 + 1e-4), &hi));
			assert_true(lo.q_rbc < s.q_rbc && hi.q_rbc < s.q_rbc);
			assert_rel(o.q_opt, s.q_rbc, 1e-15);
		}
}

/* The Fåhræus effect: H_r >= H_t, H_r increasing in H_t, H_r -> H_t for
 * large vessels. */
static void test_fahraeus(void **state)
{
	(void)state;
	static const double D[] = {6.0, 8.0, 23.85, 151.2, 1e4};
	for (int g = 0; g < 2; g++)
		for (size_t i = 0; i < 5; i++) {
			struct hct_twofluid_params par = hct_twofluid_default();
			par.geometry = g;
			struct hct_interval iv;
			double prev = -1;
			assert_ok(hct_twofluid_domain(&par, D[i], &iv));
			for (int j = 0; j < 2000; j++) {
				double ht = iv.hi * j / 2000.0;
				struct hct_twofluid_state s;
				assert_ok(hct_twofluid_eval(&par, D[i], ht, &s));
				assert_true(s.h_r >= ht);
				assert_true(s.h_r > prev);
				assert_true(s.dh_r > 0);
				prev = s.h_r;
			}
		}
	struct hct_twofluid_params par = hct_twofluid_default();
	struct hct_twofluid_state s;
	assert_ok(hct_twofluid_eval(&par, 1e6, 0.45, &s));
	assert_rel(s.h_r, 0.45, 1e-5);
}

/* The law interface: H_d -> H_t inversion and back. */
static void test_law_inverse(void **state)
{
	(void)state;
	struct hct_twofluid_params par = hct_twofluid_default();
	struct hct_law law = {&hct_law_twofluid, &par};
	static const double D[] = {6.5, 9.1, 23.85, 151.2, 1e6};
	for (size_t i = 0; i < 5; i++)
		for (double hd = 0.013; hd < 0.95; hd += 0.0917) {
			struct hct_vessel v, w;
			int st = hct_law_at(&law, D[i], HCT_VAR_HD, hd, 1e-14, &v);
			if (st == HCT_EDOMAIN)
				continue;
			assert_ok(st);
			assert_rel(v.hd, hd, 1e-13);
			assert_ok(hct_law_at(&law, D[i], HCT_VAR_HT, v.ht, 1e-14, &w));
			assert_rel(w.hd, hd, 1e-13);
		}
	struct hct_vessel v;
	assert_int_equal(hct_law_at(&law, 10, HCT_VAR_HT, 1.0, 1e-12, &v), HCT_EDOMAIN);
	assert_int_equal(hct_law_at(&law, 10, HCT_VAR_HT, -0.1, 1e-12, &v), HCT_EDOMAIN);
	assert_int_equal(hct_law_at(&law, 10, HCT_VAR_HT, NAN, 1e-12, &v), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "H_t is not a number");
	/* Non-finite numbers from a caller are named, never printed. */
	struct hct_twofluid_params bad = hct_twofluid_default();
	struct hct_twofluid_state s;
	assert_int_equal(hct_twofluid_eval(&bad, 10, NAN, &s), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "H_t is not a number at D = 10");
	assert_int_equal(hct_twofluid_eval(&bad, NAN, 0.3, &s), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "diameter is not a number");
	bad.hmax = NAN;
	assert_int_equal(hct_twofluid_check(&bad), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "hmax is not a number");
	bad.hmax = HCT_TWOFLUID_HMAX_MIN;
	assert_ok(hct_twofluid_check(&bad));
	bad.hmax = 1e-310;  /* subnormal: out of what the optimiser can step in */
	assert_int_equal(hct_twofluid_check(&bad), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "hmax = 1e-310 must be in [1e-100, 1]");
	bad = hct_twofluid_default();
	bad.e0 = INFINITY;
	assert_int_equal(hct_twofluid_check(&bad), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "e0 is positive infinity");
}

static void test_conf(void **state)
{
	(void)state;
	struct hct_ini *ini;
	struct hct_twofluid_params p = hct_twofluid_default();
	assert_ok(hct_ini_alloc(&ini));
	assert_ok(hct_ini_read_string(ini, "[twofluid]\ne0 = 1.385\ngeometry = slit\n", "t.params"));
	assert_ok(hct_twofluid_conf(ini, &p));
	assert_true(p.e0 == 1.385 && p.geometry == HCT_GEOM_SLIT && p.intrinsic == 2.5);
	assert_ok(hct_ini_check_unused(ini));
	hct_ini_free(ini);
	assert_ok(hct_ini_alloc(&ini));
	assert_ok(hct_ini_read_string(ini, "[twofluid]\nhmax = 1.2\n", "t.params"));
	assert_int_equal(hct_twofluid_conf(ini, &p), HCT_ESYNTAX);
	hct_ini_free(ini);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_quadrature),
		cmocka_unit_test(test_homogeneous_optimum),
		cmocka_unit_test(test_derivatives),
		cmocka_unit_test(test_optimum_stationary),
		cmocka_unit_test(test_fahraeus),
		cmocka_unit_test(test_law_inverse),
		cmocka_unit_test(test_conf),
	};
	return cmocka_run_group_tests_name("twofluid", tests, NULL, NULL);
}
