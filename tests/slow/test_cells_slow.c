/* test_cells_slow.c — the longer cell checks (make check-slow): a healthy
 * cell at rest keeps its area and perimeter within 1e-3 over 1e5 steps
 * and keeps the reduced area asked for; a stiff circle in simple shear
 * turns at gammadot/2 within 2 % in a wider channel, averaged longer,
 * with each kernel (measured 1.3 %, 1.5 %, 1.9 % slow with the 4-, 3-
 * and 2-point kernels); a
 * healthy cell in simple shear (no viscosity contrast) tank-treads at a
 * steady inclination between 0 and 45 degrees; the lattice's staggered
 * modes stay at round-off over 60000 steps with the 2- and 3-point
 * kernels.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "core/status.h"
#include "lbm/cells.h"
#include "lbm/lattice.h"
#include "../testutil.h"
#include "../celltest.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Angle of the long axis (radians, in (-pi/2, pi/2]) from the second
 * moments of the nodes about the centroid. */
static double inclination(const struct hct_cells *c, long k)
{
	const long M = hct_cells_rest(c)->nodes;
	const double *x = hct_cells_x(c) + k * M, *y = hct_cells_y(c) + k * M;
	struct hct_membrane_geom g;
	hct_cells_geometry(c, k, &g);
	double sxx = 0, syy = 0, sxy = 0;
	for (long i = 0; i < M; i++) {
		double dx = x[i] - g.cx, dy = y[i] - g.cy;
		sxx += dx * dx;
		syy += dy * dy;
		sxy += dx * dy;
	}
	return 0.5 * atan2(2.0 * sxy, sxx - syy);
}

static void test_rest_1e5(void **state)
{
	(void)state;
	struct hct_lbm_params lp = lattice(40, 40, 1.0);
	struct hct_lbm *lb;
	struct hct_cells *c;
	struct hct_cells_params p = hct_cells_params_default();
	struct hct_cells_limits lim;
	struct hct_membrane_geom g;
	assert_ok(hct_cells_limits(&p, hct_lbm_viscosity(lp.tau), &lim));
	p.membrane.kappa = 0.4 * lim.kappa_max;
	assert_ok(hct_lbm_alloc(&lb, &lp));
	assert_ok(hct_cells_alloc(&c, &p, 1, &lp));
	assert_ok(hct_cells_place_one(c, 0, 20.3, 19.6, -0.2));
	const struct hct_membrane_rest *rest = hct_cells_rest(c);
	for (int k = 0; k < 20; k++) {
		assert_ok(hct_cells_step(c, lb, 5000));
		hct_cells_geometry(c, 0, &g);
		near_rel(g.area, rest->A0, 1e-3, "area");
		near_rel(g.perimeter, rest->l0 * rest->nodes, 1e-3, "perimeter");
		near_abs(g.nu2d, 0.7, 1e-3, "reduced area");
	}
	hct_cells_free(c);
	hct_lbm_free(lb);
}

static void test_disc_shear_wide(void **state)
{
	(void)state;
	static const enum hct_ibm_kernel ks[] = {HCT_IBM_K4, HCT_IBM_K3, HCT_IBM_K2};
	const long W = 120;
	const double U = 0.0125;
	for (int k = 0; k < 3; k++) {
		const double turn = disc_turn(96, W, U, ks[k], 2000, 40, 50, 0);
		print_message("%d-point kernel: omega = %.5f gammadot/2\n", (int)ks[k], turn);
		near_rel(turn, 1.0, 0.02, "rotation rate");
	}
}

/* Ca = 1 (kappa from Ca), R = 6, W = 16 R: after 6 strain units the
 * inclination varies by less than 2 degrees over the next 2, and lies in
 * (0, 45) degrees (long axis towards the extensional direction). */
static void test_tank_treading(void **state)
{
	(void)state;
	const long W = 96;
	const double U = 0.01, gd = 2.0 * U / W;
	struct hct_lbm_params lp = lattice(96, W, 1.0);
	lp.wall_u[0] = -U;
	lp.wall_u[1] = U;
	struct hct_lbm *lb;
	struct hct_cells *c;
	struct hct_cells_params p = hct_cells_params_default();
	const double eta = hct_lbm_viscosity(lp.tau);
	p.membrane.kappa = hct_cells_kappa(eta, gd, p.R, 1.0);
	assert_ok(hct_cells_check(&p, eta));
	assert_ok(hct_lbm_alloc(&lb, &lp));
	init_profile(lb, linear, (const double[2]){gd, 0.5 * W});
	assert_ok(hct_cells_alloc(&c, &p, 1, &lp));
	assert_ok(hct_cells_place_one(c, 0, 48.0, 48.0, 0.0));
	assert_ok(hct_cells_step(c, lb, (long)(6.0 / gd)));
	double lo = INFINITY, hi = -INFINITY;
	for (int k = 0; k < 20; k++) {
		assert_ok(hct_cells_step(c, lb, (long)(0.1 / gd)));
		double th = inclination(c, 0) * 180.0 / M_PI;
		lo = fmin(lo, th);
		hi = fmax(hi, th);
	}
	assert_true(hi - lo < 2.0);
	assert_true(lo > 0.0 && hi < 45.0);
	hct_cells_free(c);
	hct_lbm_free(lb);
}

/* The staggered modes over 60000 steps (test_no_checkerboard of
 * test_cells.c, longer and at tau = 0.6, 1 and 1.7): with the 2- and
 * 3-point kernels the alternation stays below 1e-10 U_max at every 10000
 * steps (measured 2e-12 and 1e-13 at most, at tau = 1.7).  Unpaired,
 * these kernels grew it by e every 1700 to 2900 steps (2-point) and 2600
 * to 4000 (3-point), and the 2-point run at tau = 1 diverged at step
 * 34978. */
static void test_no_checkerboard_long(void **state)
{
	(void)state;
	static const enum hct_ibm_kernel ks[] = {HCT_IBM_K2, HCT_IBM_K3};
	static const double taus[] = {0.6, 1.0, 1.7};
	const double umax = 0.005;
	for (int k = 0; k < 2; k++)
		for (int m = 0; m < 3; m++) {
			const double worst = checkerboard_worst(ks[k], taus[m], umax, 6, 10000);
			print_message("%d-point kernel, tau %g: checkerboard <= %.3g U_max over "
				      "60000 steps\n", (int)ks[k], taus[m], worst);
			assert_true(worst <= 1e-10);
		}
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rest_1e5),
		cmocka_unit_test(test_disc_shear_wide),
		cmocka_unit_test(test_tank_treading),
		cmocka_unit_test(test_no_checkerboard_long),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
