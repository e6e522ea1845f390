/* test_lbm_walls.c — moving-wall bounce-back of the D2Q9 channel: walls
 * at rest give the same bits as the lattice before the option existed
 * (hashes of the state recorded with that code), plane Couette flow is
 * the exact linear profile u = U (2y/W - 1) at the nodes y = j + 1/2
 * (half-way bounce-back is exact for linear profiles), mass is conserved
 * to round-off, both walls at +U drag the fluid to a uniform U, the result
 * does not depend on the thread count, the vectorised velocity row is
 * the moments' velocity bit for bit, and bad wall velocities are refused.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/status.h"
#include "lbm/lattice.h"
#include "../testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static uint64_t fnv1a(const void *p, size_t n)
{
	const unsigned char *c = p;
	uint64_t h = 1469598103934665603ULL;
	for (size_t i = 0; i < n; i++) {
		h ^= c[i];
		h *= 1099511628211ULL;
	}
	return h;
}

/* A 13 x 11 channel with a body force, with or without a force field,
 * hashed after 37 (odd) and 38 (even) steps.  The hashes are those of the
 * code before moving walls were added. */
static void test_rest_walls_same_bits(void **state)
{
	(void)state;
	static const uint64_t want[2][2] = {
		{0xee4d18784959d409ULL, 0x9bae7952015c0d59ULL},
		{0x3d851465fae6f69cULL, 0xe6e59dcfb4334ee5ULL},
	};
	for (int fld = 0; fld < 2; fld++) {
		struct hct_lbm_params p = hct_lbm_params_default();
		struct hct_lbm *lb;
		p.nx = 13;
		p.ny = 11;
		p.tau = 0.8123;
		p.gx = 2.385e-5;
		p.gy = -1.1e-6;
		p.wall_u[0] = p.wall_u[1] = 0.0;
		assert_ok(hct_lbm_alloc(&lb, &p));
		if (fld) {
			double *fx, *fy;
			assert_ok(hct_lbm_force_field(lb, &fx, &fy));
			for (int i = 0; i < 13 * 11; i++) {
				fx[i] = 1e-6 * (i % 7) - 3e-6;
				fy[i] = 2e-6 * ((i * 5) % 11) - 1e-5;
			}
		}
		hct_lbm_step(lb, 37);
		assert_true(fnv1a(hct_lbm_state(lb), hct_lbm_state_size(lb) * sizeof(double)) ==
			    want[fld][0]);
		hct_lbm_step(lb, 1);
		assert_true(fnv1a(hct_lbm_state(lb), hct_lbm_state_size(lb) * sizeof(double)) ==
			    want[fld][1]);
		hct_lbm_free(lb);
	}
}

static struct hct_lbm *couette(long nx, long ny, double tau, double ub, double ut, int threads)
{
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb;
	p.nx = nx;
	p.ny = ny;
	p.tau = tau;
	p.wall_u[0] = ub;
	p.wall_u[1] = ut;
	p.threads = threads;
	assert_ok(hct_lbm_alloc(&lb, &p));
	return lb;
}

/* Walls at -U and +U: u_x(y) = U (2y/W - 1), u_y = 0, to 1e-12 U at both
 * parities of the in-place layout, for two tau; mass exact. */
static void test_couette_exact(void **state)
{
	(void)state;
	static const double taus[] = {0.8123, 1.7};
	const long W = 13, nx = 3;
	const double U = 0.0317;
	double ux[3], uy[3], rho[3];
	for (int k = 0; k < 2; k++) {
		struct hct_lbm *lb = couette(nx, W, taus[k], -U, U, 1);
		double nu = hct_lbm_viscosity(taus[k]);
		long n = (long)ceil(40.0 * W * W / (M_PI * M_PI * nu));
		for (int par = 0; par < 2; par++) {
			hct_lbm_step(lb, n + par);
			for (long j = 0; j < W; j++) {
				hct_lbm_moments_row(lb, j, rho, ux, uy);
				double y = (double)j + 0.5;
				for (long x = 0; x < nx; x++) {
					near_abs(ux[x], U * (2.0 * y / W - 1.0), 1e-12 * U, "Couette u");
					near_abs(uy[x], 0.0, 1e-14 * U, "Couette v");
				}
			}
			struct hct_lbm_obs o;
			hct_lbm_observe(lb, &o);
			near_abs(o.dmass, 0.0, 1e-12, "mass");
			assert_true(o.finite);
		}
		hct_lbm_free(lb);
	}
}

/* Both walls at +U: the fluid ends up moving with them. */
static void test_dragged_along(void **state)
{
	(void)state;
	struct hct_lbm *lb = couette(4, 9, 1.1, 0.0213, 0.0213, 1);
	hct_lbm_step(lb, 4000);
	struct hct_lbm_obs o;
	hct_lbm_observe(lb, &o);
	near_rel(o.flux, 0.0213 * 9, 1e-10, "flux");
	near_rel(o.momx, 0.0213 * 36, 1e-10, "momentum");
	hct_lbm_free(lb);
}

/* One thread and two threads give the same bits with moving walls and a
 * body force. */
static void test_threads(void **state)
{
	(void)state;
	struct hct_lbm *a = couette(37, 23, 0.93, -0.013, 0.021, 1);
	struct hct_lbm *b = couette(37, 23, 0.93, -0.013, 0.021, 2);
	hct_lbm_step(a, 301);
	hct_lbm_step(b, 301);
	assert_memory_equal(hct_lbm_state(a), hct_lbm_state(b),
			    hct_lbm_state_size(a) * sizeof(double));
	hct_lbm_free(a);
	hct_lbm_free(b);
}

/* hct_lbm_velocity_row is hct_lbm_moments_row's velocity bit for bit: at
 * both parities, with and without a force field and moving walls, on
 * lattices one and two columns wide too. */
static void test_velocity_row(void **state)
{
	(void)state;
	static const long widths[] = {1, 2, 19};
	double ux[19], uy[19], vx[19], vy[19];
	for (int w = 0; w < 3; w++)
		for (int mv = 0; mv < 2; mv++)
			for (int fld = 0; fld < 2; fld++) {
				struct hct_lbm *lb = couette(widths[w], 11, 0.83, mv ? -0.01 : 0.0,
							     mv ? 0.017 : 0.0, 1);
				if (fld) {
					double *fx, *fy;
					assert_ok(hct_lbm_force_field(lb, &fx, &fy));
					for (long i = 0; i < widths[w] * 11; i++) {
						fx[i] = 1e-5 * sin(0.37 * i);
						fy[i] = 1e-5 * cos(0.71 * i);
					}
				}
				for (int par = 0; par < 2; par++) {
					hct_lbm_step(lb, 40 + par);
					for (long j = 0; j < 11; j++) {
						hct_lbm_moments_row(lb, j, NULL, ux, uy);
						hct_lbm_velocity_row(lb, j, vx, vy);
						assert_memory_equal(ux, vx, (size_t)widths[w] * sizeof(double));
						assert_memory_equal(uy, vy, (size_t)widths[w] * sizeof(double));
					}
				}
				hct_lbm_free(lb);
			}
}

static void test_refused(void **state)
{
	(void)state;
	struct hct_lbm_params p = hct_lbm_params_default();
	p.wall_u[1] = 0.3;
	assert_int_equal(hct_lbm_params_check(&p), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "wall velocity 0.3 at y = W"));
	p.wall_u[1] = 0.0;
	p.wall_u[0] = NAN;
	assert_int_equal(hct_lbm_params_check(&p), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "at y = 0"));
	p.wall_u[0] = -0.299;
	assert_ok(hct_lbm_params_check(&p));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rest_walls_same_bits),
		cmocka_unit_test(test_couette_exact),
		cmocka_unit_test(test_dragged_along),
		cmocka_unit_test(test_threads),
		cmocka_unit_test(test_velocity_row),
		cmocka_unit_test(test_refused),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
