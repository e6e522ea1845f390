/* test_membrane.c — the membrane's forces against central finite
 * differences of its energies, their invariance (zero net force and
 * torque), the rest shape (area pi R^2, the asked reduced area, equal
 * edges), closed-form energies of a circle, the forces alone the bits of
 * the forces with the energies, the turning angles' atan2 against libm's,
 * and the refused parameters.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

#include "core/status.h"
#include "lbm/membrane.h"
#include "../testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { MMAX = 64 };

/* A relaxed-ish shape with random perturbations, off the origin, so that
 * every energy term and both force components are active. */
static void perturbed(long M, double R, double nu, gsl_rng *rng, struct hct_membrane_rest *rest,
		      double *x, double *y)
{
	assert_ok(hct_membrane_shape(M, R, nu, 1e-12, rest, x, y));
	for (long i = 0; i < M; i++) {
		x[i] += 13.7 + 0.15 * (gsl_rng_uniform(rng) - 0.5);
		y[i] += 8.2 + 0.15 * (gsl_rng_uniform(rng) - 0.5);
	}
	rest->A0 *= 1.0 + 0.031;
	rest->l0 *= 1.0 - 0.017;
}

static double energy(const struct hct_membrane_params *p, const struct hct_membrane_rest *r,
		     const double *x, const double *y)
{
	struct hct_membrane_energy e;
	hct_membrane_forces(p, r, x, y, NULL, NULL, &e);
	return e.total;
}

/* Each term separately and all together: |F - F_fd| <= 1e-6 max|F|. */
static void test_forces_are_gradient(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	static const struct hct_membrane_params ps[] = {
		{.kappa = 0.3817, .ks = 0.0, .ka = 0.0},
		{.kappa = 0.0, .ks = 0.2718, .ka = 0.0},
		{.kappa = 0.0, .ks = 0.0, .ka = 0.4142},
		{.kappa = 0.0523, .ks = 1.37, .ka = 2.09},
	};
	double x[MMAX], y[MMAX], fx[MMAX], fy[MMAX];
	for (size_t k = 0; k < sizeof ps / sizeof ps[0]; k++) {
		for (long M = 12; M <= 40; M += 28) {
			struct hct_membrane_rest rest;
			perturbed(M, 5.83, 0.71, rng, &rest, x, y);
			memset(fx, 0, sizeof fx);
			memset(fy, 0, sizeof fy);
			hct_membrane_forces(&ps[k], &rest, x, y, fx, fy, NULL);
			double fbig = 0.0;
			for (long i = 0; i < M; i++)
				fbig = fmax(fbig, hypot(fx[i], fy[i]));
			assert_true(fbig > 0.0);
			const double h = 1e-5;
			for (long i = 0; i < M; i++) {
				double *c[2] = {&x[i], &y[i]}, f[2] = {fx[i], fy[i]};
				for (int d = 0; d < 2; d++) {
					double v = *c[d];
					*c[d] = v + h;
					double ep = energy(&ps[k], &rest, x, y);
					*c[d] = v - h;
					double em = energy(&ps[k], &rest, x, y);
					*c[d] = v;
					double fd = -(ep - em) / (2.0 * h);
					near_abs(f[d], fd, 1e-6 * fbig, "force vs finite difference");
				}
			}
		}
	}
	gsl_rng_free(rng);
}

/* Sum of forces and of torques about any point vanish to 1e-12 of the
 * sums of their magnitudes. */
static void test_invariance(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(rng, 7);
	struct hct_membrane_params p = {.kappa = 0.0523, .ks = 1.37, .ka = 2.09};
	double x[MMAX], y[MMAX], fx[MMAX] = {0}, fy[MMAX] = {0};
	struct hct_membrane_rest rest;
	perturbed(36, 6.0, 0.7, rng, &rest, x, y);
	hct_membrane_forces(&p, &rest, x, y, fx, fy, NULL);
	double sx = 0, sy = 0, tz = 0, ax = 0, az = 0;
	for (long i = 0; i < 36; i++) {
		sx += fx[i];
		sy += fy[i];
		ax += hypot(fx[i], fy[i]);
		double rx = x[i] - 20.3, ry = y[i] + 4.1;
		tz += rx * fy[i] - ry * fx[i];
		az += fabs(rx * fy[i]) + fabs(ry * fx[i]);
	}
	assert_true(fabs(sx) <= 1e-12 * ax);
	assert_true(fabs(sy) <= 1e-12 * ax);
	assert_true(fabs(tz) <= 1e-12 * az);
	gsl_rng_free(rng);
}

/* The rest shape: area pi R^2, the asked reduced area, M equal edges of
 * length l0, centroid at the origin, long axis along x; a circle at 1. */
static void test_shape(void **state)
{
	(void)state;
	static const double nus[] = {0.3, 0.7, 0.9137, 1.0};
	double x[MMAX], y[MMAX];
	for (size_t k = 0; k < 4; k++) {
		for (long M = 8; M <= 64; M *= 2) {
			struct hct_membrane_rest rest;
			struct hct_membrane_geom g;
			const double R = 6.123;
			if (nus[k] < 0.5 && M < 32)
				continue;
			assert_ok(hct_membrane_shape(M, R, nus[k], 1e-12, &rest, x, y));
			hct_membrane_geometry(&rest, x, y, &g);
			near_rel(g.area, M_PI * R * R, 1e-12, "area");
			near_rel(rest.A0, M_PI * R * R, 1e-15, "rest area");
			near_rel(g.nu2d, nus[k], 1e-10, "reduced area");
			near_abs(g.strain_max, 0.0, 1e-10, "equal edges");
			near_abs(g.cx, 0.0, 1e-12 * R, "centroid x");
			near_abs(g.cy, 0.0, 1e-12 * R, "centroid y");
			double xm = 0, ym = 0;
			for (long i = 0; i < M; i++) {
				xm = fmax(xm, fabs(x[i]));
				ym = fmax(ym, fabs(y[i]));
			}
			assert_true(nus[k] == 1.0 || xm > ym);
		}
	}
	/* The regular-polygon normalisation tends to 4 pi A / p^2. */
	near_rel(hct_membrane_polygon_nu(6), M_PI / (6.0 * tan(M_PI / 6.0)), 1e-15, "M-gon");
	assert_true(fabs(hct_membrane_polygon_nu(4096) - 1.0) < 1e-6);
}

/* A regular M-gon: every turning angle is 2 pi/M and every dual length
 * l0, so E_b = (kappa/2) (2 pi)^2 / (M l0) exactly, with no net force on
 * a node from stretching (l = l0) or area (A = A0). */
static void test_circle_energy(void **state)
{
	(void)state;
	const long M = 30;
	double x[MMAX], y[MMAX], fx[MMAX] = {0}, fy[MMAX] = {0};
	struct hct_membrane_rest rest;
	struct hct_membrane_energy e;
	struct hct_membrane_params p = {.kappa = 0.2371, .ks = 3.0, .ka = 3.0};
	assert_ok(hct_membrane_shape(M, 4.7, 1.0, 1e-12, &rest, x, y));
	hct_membrane_forces(&p, &rest, x, y, fx, fy, &e);
	near_rel(e.bend, 0.5 * p.kappa * 4.0 * M_PI * M_PI / (M * rest.l0), 1e-13, "E_b");
	near_abs(e.stretch, 0.0, 1e-25, "E_s");
	near_abs(e.area, 0.0, 1e-25, "E_a");
	/* E_b = kappa pi / R falls as the circle grows: bending pushes each
	 * node outwards, radially (the springs and the area resist it). */
	for (long i = 0; i < M; i++)
		assert_true(fx[i] * x[i] + fy[i] * y[i] > 0.0 &&
			    fabs(fx[i] * y[i] - fy[i] * x[i]) < 1e-10 * hypot(fx[i], fy[i]) * 4.7);
}

/* The forces alone (the array passes, for contours up to 256 nodes) are
 * the bits of the forces computed with the energies (the one-pass loop),
 * for contours of 8 to 300 nodes, with and without stretching. */
static void test_forces_alone(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	static const long Ms[] = {8, 37, 101, 256, 300};
	enum { MB = 300 };
	static double x[MB], y[MB], f1x[MB], f1y[MB], f2x[MB], f2y[MB];
	for (size_t m = 0; m < sizeof Ms / sizeof Ms[0]; m++)
		for (int k = 0; k < 2; k++) {
			const long M = Ms[m];
			struct hct_membrane_rest rest;
			struct hct_membrane_params p = {.kappa = 0.0137, .ks = k ? 0.29 : 0.0,
							.ka = 0.041};
			struct hct_membrane_energy e;
			perturbed(M, 0.21 * (double)M, 0.73, rng, &rest, x, y);
			for (long i = 0; i < M; i++) {
				f1x[i] = f2x[i] = 0.25 * (double)i;
				f1y[i] = f2y[i] = -0.5;
			}
			hct_membrane_forces(&p, &rest, x, y, f1x, f1y, NULL);
			hct_membrane_forces(&p, &rest, x, y, f2x, f2y, &e);
			assert_memory_equal(f1x, f2x, (size_t)M * sizeof(double));
			assert_memory_equal(f1y, f2y, (size_t)M * sizeof(double));
		}
	gsl_rng_free(rng);
}

/* Many contours in one call are the bits of one call each: contours of 8
 * to 300 nodes (one or many to a pass of the arrays, or beyond them), 1 to
 * 11 of them, each its own perturbed shape, onto forces already there;
 * with the guards' outputs too, which are the geometry's largest strain
 * and area. */
static void test_forces_many(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	static const long Ms[] = {8, 37, 100, 129, 256, 300};
	static const long Ks[] = {1, 3, 11};
	enum { KB = 11, MB = 300 };
	static double x[KB * MB], y[KB * MB], f1x[KB * MB], f1y[KB * MB], f2x[KB * MB],
		f2y[KB * MB];
	const struct hct_membrane_params p = {.kappa = 0.0137, .ks = 0.29, .ka = 0.041};
	for (size_t m = 0; m < sizeof Ms / sizeof Ms[0]; m++)
		for (size_t q = 0; q < sizeof Ks / sizeof Ks[0]; q++) {
			const long M = Ms[m], K = Ks[q];
			struct hct_membrane_rest rest;
			for (long k = 0; k < K; k++)
				perturbed(M, 0.21 * (double)M, 0.73, rng, &rest, x + k * M, y + k * M);
			for (long i = 0; i < K * M; i++) {
				f1x[i] = f2x[i] = 0.25 * (double)i;
				f1y[i] = f2y[i] = -0.5;
			}
			for (long k = 0; k < K; k++)
				hct_membrane_forces(&p, &rest, x + k * M, y + k * M, f1x + k * M,
						    f1y + k * M, NULL);
			hct_membrane_forces_many(&p, &rest, K, x, y, f2x, f2y, NULL, NULL);
			assert_memory_equal(f1x, f2x, (size_t)(K * M) * sizeof(double));
			assert_memory_equal(f1y, f2y, (size_t)(K * M) * sizeof(double));
			double dl[KB], ar[KB];
			for (long i = 0; i < K * M; i++) {
				f2x[i] = 0.25 * (double)i;
				f2y[i] = -0.5;
			}
			hct_membrane_forces_many(&p, &rest, K, x, y, f2x, f2y, dl, ar);
			assert_memory_equal(f1x, f2x, (size_t)(K * M) * sizeof(double));
			assert_memory_equal(f1y, f2y, (size_t)(K * M) * sizeof(double));
			for (long k = 0; k < K; k++) {
				struct hct_membrane_geom g;
				hct_membrane_geometry(&rest, x + k * M, y + k * M, &g);
				assert_true(fabs(ar[k] - g.area) <= 1e-12 * g.area);
				assert_true(fabs(dl[k] - g.strain_max * rest.l0) <= 1e-12 * rest.l0);
			}
		}
	gsl_rng_free(rng);
}

/* Distance in units in the last place between two finite doubles. */
static long long ulps(double a, double b)
{
	long long ia, ib;
	memcpy(&ia, &a, sizeof ia);
	memcpy(&ib, &b, sizeof ib);
	if (ia < 0)
		ia = LLONG_MIN - ia;
	if (ib < 0)
		ib = LLONG_MIN - ib;
	return ia > ib ? ia - ib : ib - ia;
}

/* The turning angles' atan2 against libm's: random directions and
 * magnitudes over the whole circle, tiny angles, angles next to +-pi and
 * +-pi/2, the switch points of the reduction (tan(pi/8), 1), signed
 * zeros, subnormal and huge arguments: at most 2 ulp apart. */
static void test_atan2(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	long long worst = 0;
	for (long n = 0; n < 400000; n++) {
		const double t = M_PI * (2.0 * gsl_rng_uniform(rng) - 1.0);
		const double m = pow(10.0, 40.0 * gsl_rng_uniform(rng) - 20.0);
		const double x = m * cos(t), y = m * sin(t);
		const long long d = ulps(hct_membrane_atan2(y, x), atan2(y, x));
		worst = d > worst ? d : worst;
	}
	for (long n = 0; n < 100000; n++) {
		/* Near the axes and near tan(pi/8) and 1, where the branches meet. */
		const double e = pow(10.0, -300.0 * gsl_rng_uniform(rng)) *
				 (gsl_rng_uniform(rng) < 0.5 ? -1.0 : 1.0);
		static const double ref[] = {0.0, 0.41421356237309503, 0.41421356237309509, 1.0};
		const double r = ref[n % 4] * (1.0 + 1e-15 * (gsl_rng_uniform(rng) - 0.5)) + e;
		const double b = 3.7 * (1.0 + gsl_rng_uniform(rng));
		const double xs[] = {b, -b, r * b, -r * b}, ys[] = {r * b, r * b, -b, b};
		for (int k = 0; k < 4; k++) {
			const long long d = ulps(hct_membrane_atan2(ys[k], xs[k]), atan2(ys[k], xs[k]));
			worst = d > worst ? d : worst;
		}
	}
	static const double edge[][2] = {
		{0.0, 1.0}, {-0.0, 1.0}, {0.0, -1.0}, {-0.0, -1.0}, {1.0, 0.0}, {-1.0, 0.0},
		{1.0, -0.0}, {-1.0, -0.0}, {0.0, 0.0}, {-0.0, 0.0}, {0.0, -0.0}, {-0.0, -0.0},
		{1e-17, -1.0}, {-1e-17, -1.0}, {1e-300, 2.0}, {4.9e-324, 1.0}, {4.9e-324, -1.0},
		{1.0, 4.9e-324}, {-1.0, -4.9e-324}, {2.2e-308, 3.3e-308}, {1e307, -3e307},
		{-8e307, 8e307}, {1.0, 1.0}, {-1.0, -1.0}, {0.41421356237309503, 1.0},
	};
	for (size_t k = 0; k < sizeof edge / sizeof edge[0]; k++) {
		const double y = edge[k][0], x = edge[k][1], a = hct_membrane_atan2(y, x);
		assert_true(signbit(a) == signbit(atan2(y, x)));
		const long long d = ulps(a, atan2(y, x));
		worst = d > worst ? d : worst;
	}
	assert_true(worst <= 2);
	gsl_rng_free(rng);
}

static void test_refused(void **state)
{
	(void)state;
	struct hct_membrane_params p = hct_membrane_params_default();
	struct hct_membrane_rest rest;
	double x[MMAX], y[MMAX];
	assert_ok(hct_membrane_params_check(&p));
	p.kappa = -1e-3;
	assert_int_equal(hct_membrane_params_check(&p), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "kappa = -0.001"));
	p = hct_membrane_params_default();
	p.ks = NAN;
	assert_int_equal(hct_membrane_params_check(&p), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "ks"));
	p = hct_membrane_params_default();
	p.ka = -2;
	assert_int_equal(hct_membrane_params_check(&p), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "ka"));
	assert_int_equal(hct_membrane_shape(7, 6, 0.7, 1e-12, &rest, x, y), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "nodes = 7"));
	assert_int_equal(hct_membrane_shape(36, 0.0, 0.7, 1e-12, &rest, x, y), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "R = 0"));
	assert_int_equal(hct_membrane_shape(36, 6, 1.01, 1e-12, &rest, x, y), HCT_EDOMAIN);
	assert_int_equal(hct_membrane_shape(36, 6, 0.2, 1e-12, &rest, x, y), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "nu2d = 0.2"));
	assert_int_equal(hct_membrane_shape(36, 6, 0.7, 0.0, &rest, x, y), HCT_EINVAL);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_forces_are_gradient),
		cmocka_unit_test(test_invariance),
		cmocka_unit_test(test_shape),
		cmocka_unit_test(test_circle_energy),
		cmocka_unit_test(test_forces_alone),
		cmocka_unit_test(test_forces_many),
		cmocka_unit_test(test_atan2),
		cmocka_unit_test(test_refused),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
