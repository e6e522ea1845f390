/* test_lbm_analytic.c — the start-up reference of the channel solver
 * (image series at short times, closed-form node sums) against the plain
 * sine series summed node by node, the way it was computed before: the
 * stated tolerance over a range of widths W and times from t -> 0 to the
 * steady state, and the work a wide channel now costs, counted in series
 * terms.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "lbm/analytic.h"
#include "../testutil.h"

#define PI 3.14159265358979323846

/* The plain series, each node summed until a term falls below 1e-17. */
static double plain_u(double g, double nu, double W, double y, double t)
{
	if (t <= 0.0)
		return 0.0;
	const double a = PI * PI * nu * t / (W * W);
	const double c = 4.0 * g * W * W / (nu * PI * PI * PI);
	double s = 0.0;
	for (long n = 1; n < 10000001; n += 2) {
		double e = exp(-a * (double)n * (double)n) / ((double)n * n * n);
		s += e * sin((double)n * PI * y / W);
		if (e < 1e-17)
			break;
	}
	return hct_lbm_poiseuille_u(g, nu, W, y) - c * s;
}

/* Widths and diffusive times s = nu t / W^2 from 1e-9 to 1e3; the plain
 * series costs about 2.3e5 terms a node at the short times, so those are
 * tried on the narrower channels only. */
static void test_against_plain_series(void **state)
{
	(void)state;
	static const long Ws[] = {1, 2, 3, 5, 16, 64, 333, 1000, 4096};
	static const double ss[] = {1e-9, 1e-6, 1e-4, 1e-3, 0.0071, 0.013, 0.021, 0.034,
				    0.055, 0.1, 0.31, 1.0, 3.3, 10.0, 1e3};
	const double g = 2.385e-6, nu = 0.1234;
	for (size_t i = 0; i < sizeof Ws / sizeof *Ws; i++)
		for (size_t k = 0; k < sizeof ss / sizeof *ss; k++) {
			const long W = Ws[i];
			const double w = (double)W, t = ss[k] * w * w / nu;
			if (ss[k] < 1e-5 && W > 333)
				continue;
			const double um = hct_lbm_poiseuille_umax(g, nu, w);
			const double q0 = hct_lbm_poiseuille_flux(g, nu, w);
			double sum = 0.0;
			char what[96];
			snprintf(what, sizeof what, "W = %ld, nu t/W^2 = %g", W, ss[k]);
			for (long j = 0; j < W; j++) {
				const double y = (double)j + 0.5, u = plain_u(g, nu, w, y, t);
				sum += u;
				near_abs(hct_lbm_startup_u(g, nu, w, y, t, NULL), u, 1e-13 * um, what);
			}
			near_abs(hct_lbm_startup_flux_nodes(g, nu, W, t, NULL), sum, 1e-14 * q0, what);
		}
}

/* The limits: rest at t <= 0, g t W at the first instants (the walls'
 * layers have not yet reached a node), the steady node sum
 * Q_0 (1 + 1/(2 W^2)) at late times. */
static void test_limits(void **state)
{
	(void)state;
	const double g = 3.7e-6, nu = 0.0833;
	long terms = 0;
	assert_true(hct_lbm_startup_flux_nodes(g, nu, 50, 0.0, &terms) == 0.0);
	assert_true(hct_lbm_startup_flux_nodes(g, nu, 50, -3.0, &terms) == 0.0);
	assert_true(hct_lbm_startup_u(g, nu, 50.0, 20.5, 0.0, &terms) == 0.0);
	assert_int_equal(terms, 0);
	assert_rel(hct_lbm_startup_flux_nodes(g, nu, 50, 1e-6, NULL), g * 1e-6 * 50, 1e-15);
	assert_rel(hct_lbm_startup_u(g, nu, 50.0, 20.5, 1e-6, NULL), g * 1e-6, 1e-15);
	for (long W = 1; W <= 100000; W *= 7) {
		const double w = (double)W, q0 = hct_lbm_poiseuille_flux(g, nu, w);
		assert_rel(hct_lbm_startup_flux_nodes(g, nu, W, 1e4 * w * w / nu, NULL),
			   q0 * (1.0 + 0.5 / (w * w)), 1e-14);
		assert_rel(hct_lbm_startup_u(g, nu, w, 0.3 * w, 1e4 * w * w / nu, NULL),
			   hct_lbm_poiseuille_u(g, nu, w, 0.3 * w), 1e-14);
	}
}

/* The wide channels that took minutes to hours (W = 1e5 for 10 steps,
 * W = 2^24 for one step, W = 65536 over a start-up run) now cost a few
 * terms per sample and per node, counted rather than timed. */
static void test_wide_channel_work(void **state)
{
	(void)state;
	const double nu = (0.8 - 0.5) / 3.0, g = 1e-12;
	long terms = 0;
	for (int t = 1; t <= 10; t++)
		hct_lbm_startup_flux_nodes(g, nu, 100000, t, &terms);
	assert_true(terms > 0 && terms <= 10 * 20);
	terms = 0;
	hct_lbm_startup_flux_nodes(g, nu, 1L << 24, 1.0, &terms);
	assert_true(terms > 0 && terms <= 20);
	/* Every sample of a W = 65536 run to nu t / W^2 = 0.1, every 64 steps. */
	const long W = 65536;
	long samples = 0;
	terms = 0;
	for (double t = 64; t <= 0.1 * W * (double)W / nu; t += 64 * 4099, samples++)
		hct_lbm_startup_flux_nodes(g, nu, W, t, &terms);
	assert_true(terms <= 1000 * samples);
	/* The profile of the widest channel after one step: only the nodes
	 * next to the walls need a term. */
	terms = 0;
	for (long j = 0; j < (1L << 24); j += 1 + j / 8)
		hct_lbm_startup_u(g, nu, (double)(1L << 24), (double)j + 0.5, 1.0, &terms);
	assert_true(terms <= 10);
	/* And late in the run a node needs a handful. */
	terms = 0;
	hct_lbm_startup_u(g, nu, (double)W, 1234.5, 0.2 * W * (double)W / nu, &terms);
	assert_true(terms > 0 && terms <= 5);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_against_plain_series),
		cmocka_unit_test(test_limits),
		cmocka_unit_test(test_wide_channel_work),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
