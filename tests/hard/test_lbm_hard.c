/* test_lbm_hard.c — edge cases of the channel kernel: one-node-wide and
 * one-node-long lattices, extreme relaxation times, a fluid at rest,
 * the reversed drive, a drive across the channel, and the analytic
 * reference at the extremes of width, viscosity and time.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/status.h"
#include "lbm/analytic.h"
#include "lbm/lattice.h"
#include "../testutil.h"

static struct hct_lbm *make(long nx, long ny, double tau, double gx, double gy)
{
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb;
	p.nx = nx;
	p.ny = ny;
	p.tau = tau;
	p.gx = gx;
	p.gy = gy;
	assert_ok(hct_lbm_alloc(&lb, &p));
	return lb;
}

/* W = 1 and W = 2, L = 1 and L = 2: the parabola at the one or two rows is
 * still exact with TRT (the edge-column code paths do all the work). */
static void test_tiny_lattices(void **state)
{
	(void)state;
	for (long W = 1; W <= 2; W++)
		for (long L = 1; L <= 3; L++) {
			const double tau = 0.9, nu = hct_lbm_viscosity(tau), g = 1.7e-5;
			struct hct_lbm *lb = make(L, W, tau, g, 0);
			double u[2];
			hct_lbm_step(lb, 3000);
			hct_lbm_profile(lb, u);
			for (long j = 0; j < W; j++)
				assert_rel(u[j], hct_lbm_poiseuille_u(g, nu, (double)W, j + 0.5), 1e-12);
			hct_lbm_free(lb);
		}
}

/* tau close to 1/2 (0.51, nu = 3.3e-3, w- = 1/19.25 with Lambda = 3/16)
 * and large (50, nu = 16.5): TRT still gives the steady parabola to
 * round-off once the transient has decayed. */
static void test_extreme_tau(void **state)
{
	(void)state;
	static const double taus[] = {0.51, 50.0};
	const double W = 6;
	for (int k = 0; k < 2; k++) {
		double u[6], nu = hct_lbm_viscosity(taus[k]), g = 1e-3 * nu / (W * W);
		struct hct_lbm *lb = make(2, 6, taus[k], g, 0);
		/* The slowest kinetic mode at tau = 50 decays by ~0.8 % a step. */
		hct_lbm_step(lb, (long)ceil(40 * W * W / (9.8696 * nu)) + 6000);
		hct_lbm_profile(lb, u);
		for (long j = 0; j < 6; j++)
			assert_rel(u[j], hct_lbm_poiseuille_u(g, nu, W, j + 0.5), 1e-11);
		hct_lbm_free(lb);
	}
}

/* No force: the state at rest does not move by a single bit. */
static void test_rest(void **state)
{
	(void)state;
	struct hct_lbm *lb = make(33, 17, 0.77, 0, 0);
	size_t bytes = hct_lbm_state_size(lb) * sizeof(double);
	double *s0 = malloc(bytes);
	assert_non_null(s0);
	memcpy(s0, hct_lbm_state(lb), bytes);
	hct_lbm_step(lb, 501);
	assert_memory_equal(s0, hct_lbm_state(lb), bytes);
	free(s0);
	hct_lbm_free(lb);
}

/* Reversing g reverses u to round-off (the sums run in another order, so
 * not bitwise), and a
 * force across the channel, against the walls, gives no flow at all in the
 * steady state, only a hydrostatic density gradient. */
static void test_symmetries(void **state)
{
	(void)state;
	struct hct_lbm *a = make(5, 12, 0.83, 2.1e-6, 0);
	struct hct_lbm *b = make(5, 12, 0.83, -2.1e-6, 0);
	double ua[12], ub[12];
	hct_lbm_step(a, 2000);
	hct_lbm_step(b, 2000);
	hct_lbm_profile(a, ua);
	hct_lbm_profile(b, ub);
	for (int j = 0; j < 12; j++)
		assert_close(ua[j], -ub[j], 1e-13 * fabs(ua[j]));
	hct_lbm_free(a);
	hct_lbm_free(b);

	const double gy = 3e-6;
	struct hct_lbm *c = make(4, 20, 0.9, 0, gy);
	struct hct_lbm_obs o;
	double rho[4], ux[4], uy[4], rlo, rhi;
	hct_lbm_step(c, 20000);
	hct_lbm_observe(c, &o);
	assert_true(o.umax < 1e-12);
	hct_lbm_moments_row(c, 0, rho, ux, uy);
	rlo = rho[0];
	hct_lbm_moments_row(c, 19, rho, ux, uy);
	rhi = rho[0];
	/* dp/dy = rho g with p = rho/3: rho(top) - rho(bottom) = 3 g (W - 1). */
	assert_rel(rhi - rlo, 3.0 * gy * 19.0, 1e-6);
	hct_lbm_free(c);
}

/* The start-up reference at the edges of what a scene admits: W from 1
 * to 2^24, nu from 1e-6 (tau just above 1/2) to 3e5, t from 1 to 2^50
 * steps.  The node sum is finite, never negative, never above its steady
 * value, does not decrease in time, costs a bounded number of terms, and
 * meets its limits: the steady flux at long times, the plug g t W at the
 * start (1e-13). */
static void test_reference_extremes(void **state)
{
	(void)state;
	static const long Ws[] = {1, 2, 7, 1000, 1L << 24};
	static const double nus[] = {1e-6, 0.1, 3e5};
	const double g = 1.3e-9;
	for (size_t i = 0; i < sizeof Ws / sizeof *Ws; i++)
		for (size_t k = 0; k < sizeof nus / sizeof *nus; k++) {
			const double w = (double)Ws[i], nu = nus[k];
			const double steady = g / nu * (w * w * w / 12.0 + w / 24.0);
			double prev = 0.0;
			for (double t = 1.0; t <= 1125899906842624.0; t *= 8.0) {
				long terms = 0;
				double q = hct_lbm_startup_flux_nodes(g, nu, Ws[i], t, &terms);
				if (!isfinite(q) || q < prev * (1.0 - 1e-14) || q > steady * (1.0 + 1e-14) ||
				    terms > 20000)
					fail_msg("W = %ld, nu = %g, t = %g: Q = %g (previous %g, "
						 "steady %g), %ld terms", Ws[i], nu, t, q, prev, steady,
						 terms);
				double u = hct_lbm_startup_u(g, nu, w, 0.5, t, &terms);
				if (!isfinite(u) || u < 0.0)
					fail_msg("W = %ld, nu = %g, t = %g: u(1/2) = %g", Ws[i], nu, t, u);
				prev = q;
			}
			/* The two limits, which a wrong series would miss: at the
			 * largest t, W^2/nu <= 1e9 << t at nu = 3e5, so the flux is
			 * the steady one; at t = 1 and nu = 1e-6 the diffusion
			 * length 1e-3 is far below the half spacing from the wall to
			 * the first node, so every node moves as the plug g t. */
			long terms = 0;
			if (nu == 3e5) {
				const double q = hct_lbm_startup_flux_nodes(g, nu, Ws[i], 1125899906842624.0,
									    &terms);
				if (!(fabs(q - steady) <= 1e-13 * steady))
					fail_msg("W = %ld: Q(2^50) = %.17g, steady %.17g", Ws[i], q, steady);
			}
			if (nu == 1e-6) {
				const double q = hct_lbm_startup_flux_nodes(g, nu, Ws[i], 1.0, &terms);
				if (!(fabs(q - g * w) <= 1e-13 * g * w))
					fail_msg("W = %ld: Q(1) = %.17g, the plug's g t W = %.17g", Ws[i], q,
						 g * w);
			}
		}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_tiny_lattices),
		cmocka_unit_test(test_extreme_tau),
		cmocka_unit_test(test_rest),
		cmocka_unit_test(test_symmetries),
		cmocka_unit_test(test_reference_extremes),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
