/* test_ibm.c — the immersed-boundary kernels and coupling: each kernel's
 * moment and even-odd conditions (the 2- and 3-point kernels the hat and
 * Roma's kernel averaged half a point either side), the force spread into
 * the fluid summing to the node forces (1e-12) anywhere in the channel
 * including on the walls and across the periodic seam, interpolation
 * exact for uniform (everywhere) and linear (away from walls) fields,
 * spreading the adjoint of interpolation (power balance), the lattice's
 * staggered modes neither read nor written, the velocity read from the
 * lattice, the threaded and split calls bit for bit the serial ones, the
 * 4-point weights from one square root, the spreading order of contours,
 * and the refusals.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

#include "core/status.h"
#include "lbm/ibm.h"
#include "lbm/lattice.h"
#include "../testutil.h"

static const enum hct_ibm_kernel kernels[] = {HCT_IBM_K2, HCT_IBM_K3, HCT_IBM_K4};

/* The hat and Roma's 3-point kernel, which the 2- and 3-point kernels
 * average at r - 1/2 and r + 1/2: their textbook formulas. */
static double hat(double r)
{
	return fabs(r) < 1.0 ? 1.0 - fabs(r) : 0.0;
}

static double roma(double r)
{
	const double a = fabs(r);
	if (a <= 0.5)
		return (1.0 + sqrt(1.0 - 3.0 * a * a)) / 3.0;
	if (a <= 1.5)
		return (5.0 - 3.0 * a - sqrt(fmax(0.0, 1.0 - 3.0 * (1.0 - a) * (1.0 - a)))) / 6.0;
	return 0.0;
}

/* Widths of the stencils: the 2- and 3-point kernels one point wider. */
static const int width[] = {3, 4, 4};

/* sum phi(r + k) = 1, sum (r + k) phi(r + k) = 0 and the even-odd
 * condition sum_{k even} phi(r + k) = 1/2 for any offset; the 4-point
 * kernel's sum of squares 3/8, the 2-point one's 3/8 + t^2/2 (t the
 * offset from the nearest point); the 2- and 3-point kernels the averages
 * of the hat and of Roma's kernel half a point either side; continuous at
 * the branch points; zero outside the support, half the stencil width. */
static void test_kernels(void **state)
{
	(void)state;
	for (int k = 0; k < 3; k++) {
		enum hct_ibm_kernel K = kernels[k];
		for (double d = 0.0; d < 1.0; d += 0.0371) {
			double s0 = 0, s1 = 0, s2 = 0, se = 0;
			for (int m = -4; m <= 4; m++) {
				double p = hct_ibm_phi(K, m + d);
				assert_true(p >= 0.0);
				s0 += p;
				s1 += (m + d) * p;
				s2 += p * p;
				se += m % 2 == 0 ? p : 0.0;
			}
			near_abs(s0, 1.0, 1e-15, "zeroth moment");
			near_abs(s1, 0.0, 1e-15, "first moment");
			near_abs(se, 0.5, 1e-15, "even-odd");
			const double t = d <= 0.5 ? d : 1.0 - d;
			if (K == HCT_IBM_K4)
				near_abs(s2, 0.375, 1e-15, "sum of squares");
			if (K == HCT_IBM_K2)
				near_abs(s2, 0.375 + 0.5 * t * t, 1e-15, "sum of squares");
			if (K == HCT_IBM_K3)
				assert_true(s2 > 0.36 && s2 < 0.375 + 1e-15);
		}
		for (double r = -2.3; r < 2.3; r += 0.0173) {
			if (K == HCT_IBM_K2)
				near_abs(hct_ibm_phi(K, r), 0.5 * (hat(r - 0.5) + hat(r + 0.5)), 1e-16,
					 "2-point: the averaged hat");
			if (K == HCT_IBM_K3)
				near_abs(hct_ibm_phi(K, r), 0.5 * (roma(r - 0.5) + roma(r + 0.5)), 1e-16,
					 "3-point: the averaged Roma kernel");
		}
		double half = 0.5 * width[k];
		assert_true(hct_ibm_phi(K, half) == 0.0 && hct_ibm_phi(K, -half - 1e-9) == 0.0);
		assert_true(hct_ibm_phi(K, half - 1e-9) < 1e-4);
		assert_true(hct_ibm_phi(K, half - 0.01) > 0.0);
		for (double b = 0.5; b < half; b += 0.5) {
			double lo = hct_ibm_phi(K, b - 1e-12), hi = hct_ibm_phi(K, b + 1e-12);
			near_abs(lo, hi, 1e-6, "continuity");
		}
	}
	assert_int_equal(hct_ibm_kernel_check(5), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "kernel 5"));
	assert_ok(hct_ibm_kernel_check(3));
}

enum { NX = 23, NY = 17, NODES = 64 };

/* Random nodes everywhere in the channel, on both walls and beyond the
 * periodic ends (x < 0 and x > L): the spread field sums to the forces. */
static void test_spread_sums(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	double x[NODES], y[NODES], Fx[NODES], Fy[NODES];
	static double fx[NX * NY], fy[NX * NY];
	for (int k = 0; k < 3; k++) {
		struct hct_ibm *ib;
		assert_ok(hct_ibm_alloc(&ib, NX, NY, kernels[k], NODES));
		assert_int_equal(hct_ibm_width(ib), width[k]);
		double sx = 0, sy = 0, ax = 0, ay = 0, mx = 0, my = 0;
		for (int i = 0; i < NODES; i++) {
			x[i] = -30.0 + 90.0 * gsl_rng_uniform(rng);
			y[i] = NY * gsl_rng_uniform(rng);
			Fx[i] = gsl_rng_uniform(rng) - 0.3;
			Fy[i] = 2.385 * (gsl_rng_uniform(rng) - 0.6);
		}
		y[0] = 0.0;
		y[1] = NY;
		y[2] = 0.3;
		y[3] = NY - 1e-3;
		x[4] = 0.0;
		x[5] = NX;
		for (int i = 0; i < NODES; i++) {
			sx += Fx[i];
			sy += Fy[i];
			ax += fabs(Fx[i]);
			ay += fabs(Fy[i]);
		}
		assert_ok(hct_ibm_weights(ib, NODES, x, y));
		assert_int_equal(hct_ibm_nodes(ib), NODES);
		memset(fx, 0, sizeof fx);
		memset(fy, 0, sizeof fy);
		hct_ibm_spread(ib, Fx, Fy, fx, fy);
		for (int i = 0; i < NX * NY; i++) {
			mx += fx[i];
			my += fy[i];
		}
		near_abs(mx, sx, 1e-12 * ax, "spread x force");
		near_abs(my, sy, 1e-12 * ay, "spread y force");
		/* Node by node too: one node at a time. */
		for (int i = 0; i < 6; i++) {
			memset(fx, 0, sizeof fx);
			memset(fy, 0, sizeof fy);
			assert_ok(hct_ibm_weights(ib, 1, &x[i], &y[i]));
			hct_ibm_spread(ib, &Fx[i], &Fy[i], fx, fy);
			double s = 0;
			for (int m = 0; m < NX * NY; m++)
				s += fx[m];
			near_abs(s, Fx[i], 1e-15, "one node");
		}
		hct_ibm_free(ib);
	}
	gsl_rng_free(rng);
}

static void pairs(const double *ux, const double *uy, double *uv)
{
	for (int m = 0; m < NX * NY; m++) {
		uv[2 * m] = ux[m];
		uv[2 * m + 1] = uy[m];
	}
}

/* Interpolation: a uniform field exactly everywhere; a linear field
 * u = a + b x + c y exactly wherever the stencil is inside the channel
 * and away from the seam; spreading is its adjoint: sum f.u over the
 * fluid = sum F.U over the nodes. */
static void test_interpolate(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	static double ux[NX * NY], uy[NX * NY], fx[NX * NY], fy[NX * NY], uv[2 * NX * NY];
	double x[NODES], y[NODES], U[NODES], V[NODES], Fx[NODES], Fy[NODES];
	for (int k = 0; k < 3; k++) {
		struct hct_ibm *ib;
		const double h = 0.5 * width[k];
		assert_ok(hct_ibm_alloc(&ib, NX, NY, kernels[k], NODES));
		for (int i = 0; i < NODES; i++) {
			x[i] = h + (NX - 2 * h) * gsl_rng_uniform(rng);
			y[i] = h + (NY - 2 * h) * gsl_rng_uniform(rng);
		}
		assert_ok(hct_ibm_weights(ib, NODES, x, y));
		for (int j = 0; j < NY; j++)
			for (int i = 0; i < NX; i++) {
				ux[j * NX + i] = 0.0137 - 0.002 * (i + 0.5) + 0.0031 * (j + 0.5);
				uy[j * NX + i] = -0.021;
			}
		pairs(ux, uy, uv);
		hct_ibm_interpolate(ib, uv, U, V);
		for (int i = 0; i < NODES; i++) {
			near_abs(U[i], 0.0137 - 0.002 * x[i] + 0.0031 * y[i], 1e-15, "linear u");
			near_abs(V[i], -0.021, 1e-16, "uniform v");
		}
		/* Uniform up to and on the walls. */
		for (int i = 0; i < NODES; i++) {
			x[i] = -5.0 + 40.0 * gsl_rng_uniform(rng);
			y[i] = i % 3 == 0 ? (i % 2 ? 0.0 : NY) : NY * gsl_rng_uniform(rng);
		}
		assert_ok(hct_ibm_weights(ib, NODES, x, y));
		pairs(uy, uy, uv);
		hct_ibm_interpolate(ib, uv, U, V);
		for (int i = 0; i < NODES; i++)
			near_abs(U[i], -0.021, 1e-16, "uniform near walls");
		/* Adjointness with random fields and forces. */
		double pf = 0, pn = 0, ab = 0;
		for (int m = 0; m < NX * NY; m++) {
			ux[m] = gsl_rng_uniform(rng) - 0.5;
			uy[m] = gsl_rng_uniform(rng) - 0.5;
		}
		for (int i = 0; i < NODES; i++) {
			Fx[i] = gsl_rng_uniform(rng) - 0.5;
			Fy[i] = gsl_rng_uniform(rng) - 0.5;
		}
		memset(fx, 0, sizeof fx);
		memset(fy, 0, sizeof fy);
		hct_ibm_spread(ib, Fx, Fy, fx, fy);
		pairs(ux, uy, uv);
		hct_ibm_interpolate(ib, uv, U, V);
		for (int m = 0; m < NX * NY; m++) {
			pf += fx[m] * ux[m] + fy[m] * uy[m];
			ab += fabs(fx[m] * ux[m]) + fabs(fy[m] * uy[m]);
		}
		for (int i = 0; i < NODES; i++)
			pn += Fx[i] * U[i] + Fy[i] * V[i];
		near_abs(pf, pn, 1e-13 * ab, "power balance");
		hct_ibm_free(ib);
	}
	gsl_rng_free(rng);
}

/* One unit force spread from a node away from walls and seam: the field
 * is phi(x_i - X) phi(y_j - Y), the kernels' formulas point by point. */
static void test_weights_are_kernel(void **state)
{
	(void)state;
	static double fx[NX * NY], fy[NX * NY];
	static const double X[] = {7.0, 7.5, 8.2385, 11.9999, 12.5 + 1e-9};
	static const double Y[] = {6.0, 6.5, 9.73, 10.0001, 8.5 - 1e-9};
	for (int k = 0; k < 3; k++) {
		struct hct_ibm *ib;
		assert_ok(hct_ibm_alloc(&ib, NX, NY, kernels[k], 1));
		for (int m = 0; m < 5; m++) {
			double F = 1.0, G = 0.0;
			memset(fx, 0, sizeof fx);
			memset(fy, 0, sizeof fy);
			assert_ok(hct_ibm_weights(ib, 1, &X[m], &Y[m]));
			hct_ibm_spread(ib, &F, &G, fx, fy);
			for (int j = 0; j < NY; j++)
				for (int i = 0; i < NX; i++) {
					double want = hct_ibm_phi(kernels[k], i + 0.5 - X[m]) *
						      hct_ibm_phi(kernels[k], j + 0.5 - Y[m]);
					near_abs(fx[j * NX + i], want, 2e-16, "weight");
				}
		}
		hct_ibm_free(ib);
	}
}

/* The coupling neither reads nor writes the lattice's staggered modes:
 * on a lattice of even length, nodes anywhere along x (across the seam)
 * and with their stencils inside in y interpolate zero from u_x =
 * a_j (-1)^i and from u_y = b_i (-1)^j (any a_j, b_i), and the forces they
 * spread have no such component, sum_i (-1)^i f_x(i, j) = 0 in every row
 * and sum_j (-1)^j f_y(i, j) = 0 in every column, to round-off, with all
 * three kernels.  (The hat and Roma's kernel alone read u_x = (-1)^i as
 * up to 1 and 1/3.) */
static void test_staggered(void **state)
{
	(void)state;
	enum { LX = 24, LY = 18 };
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	static double ux[LX * LY], uy[LX * LY], fx[LX * LY], fy[LX * LY];
	double x[NODES], y[NODES], U[NODES], V[NODES], Fx[NODES], Fy[NODES], a[LY], b[LX];
	for (int j = 0; j < LY; j++)
		a[j] = 0.3 + gsl_rng_uniform(rng);
	for (int i = 0; i < LX; i++)
		b[i] = gsl_rng_uniform(rng) - 0.7;
	for (int j = 0; j < LY; j++)
		for (int i = 0; i < LX; i++) {
			ux[j * LX + i] = (i % 2 ? -1.0 : 1.0) * a[j];
			uy[j * LX + i] = (j % 2 ? -1.0 : 1.0) * b[i];
		}
	for (int k = 0; k < 3; k++) {
		struct hct_ibm *ib;
		const double h = 0.5 * width[k];
		assert_ok(hct_ibm_alloc(&ib, LX, LY, kernels[k], NODES));
		for (int i = 0; i < NODES; i++) {
			x[i] = -3.0 * LX + 7.0 * LX * gsl_rng_uniform(rng);
			y[i] = h + (LY - 2 * h) * gsl_rng_uniform(rng);
			Fx[i] = gsl_rng_uniform(rng) - 0.4;
			Fy[i] = gsl_rng_uniform(rng) - 0.55;
		}
		x[0] = 0.0;
		x[1] = LX - 1e-9;
		x[2] = 0.5;
		assert_ok(hct_ibm_weights(ib, NODES, x, y));
		hct_ibm_interpolate_split(ib, ux, uy, U, V, 1);
		for (int i = 0; i < NODES; i++) {
			near_abs(U[i], 0.0, 1e-15, "staggered u_x read");
			near_abs(V[i], 0.0, 1e-15, "staggered u_y read");
		}
		hct_ibm_spread_set(ib, Fx, Fy, fx, fy, 1);
		double ax = 0;
		for (int i = 0; i < NODES; i++)
			ax += fabs(Fx[i]) + fabs(Fy[i]);
		for (int j = 0; j < LY; j++) {
			double sx = 0;
			for (int i = 0; i < LX; i++)
				sx += (i % 2 ? -1.0 : 1.0) * fx[j * LX + i];
			near_abs(sx, 0.0, 1e-15 * ax, "staggered f_x written");
		}
		for (int i = 0; i < LX; i++) {
			double sy = 0;
			for (int j = 0; j < LY; j++)
				sy += (j % 2 ? -1.0 : 1.0) * fy[j * LX + i];
			near_abs(sy, 0.0, 1e-15 * ax, "staggered f_y written");
		}
		hct_ibm_free(ib);
	}
	gsl_rng_free(rng);
}

/* The velocity rows the stencils touch equal hct_lbm_moments_row. */
static void test_fluid_velocity(void **state)
{
	(void)state;
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb;
	struct hct_ibm *ib;
	static double uv[2 * NX * NY], rx[NX], ry[NX];
	p.nx = NX;
	p.ny = NY;
	p.gx = 1e-5;
	assert_ok(hct_lbm_alloc(&lb, &p));
	hct_lbm_step(lb, 31);
	assert_ok(hct_ibm_alloc(&ib, NX, NY, HCT_IBM_K3, 4));
	double x[2] = {3.3, 11.0}, y[2] = {0.2, 9.6};
	assert_ok(hct_ibm_weights(ib, 2, x, y));
	for (int m = 0; m < 2 * NX * NY; m++)
		uv[m] = -1.0;
	hct_ibm_fluid_velocity(ib, lb, uv);
	for (int j = 0; j < NY; j++) {
		int used = j <= 1 || (j >= 8 && j <= 11);  /* four rows from floor(Y - 3/2) */
		hct_lbm_moments_row(lb, j, NULL, rx, ry);
		for (int i = 0; i < NX; i++) {
			if (used) {
				assert_true(uv[2 * (j * NX + i)] == rx[i] &&
					    uv[2 * (j * NX + i) + 1] == ry[i]);
			} else {
				assert_true(uv[2 * (j * NX + i)] == -1.0);
			}
		}
	}
	hct_ibm_free(ib);
	hct_lbm_free(lb);
}

/* The split and threaded calls against the one-thread ones, bit for bit:
 * nodes anywhere (walls, seam, beyond the periodic ends), weights on 1, 2
 * and 3 threads, spreading into a cleared field in bands of rows (the
 * terms of every fluid node added in node order), interpolation from the
 * two fields, the velocity of the rows the stencils touch; a node outside
 * is named the first in order whatever the thread count. */
static void test_threads(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb;
	double x[NODES], y[NODES], Fx[NODES], Fy[NODES], U[NODES], V[NODES], U2[NODES], V2[NODES];
	static double fx[NX * NY], fy[NX * NY], gx[NX * NY], gy[NX * NY], uv[2 * NX * NY];
	static double u[NX * NY], v[NX * NY];
	p.nx = NX;
	p.ny = NY;
	p.gx = 3.7e-6;
	assert_ok(hct_lbm_alloc(&lb, &p));
	double *Lx, *Ly;
	assert_ok(hct_lbm_force_field(lb, &Lx, &Ly));
	for (int k = 0; k < 3; k++) {
		struct hct_ibm *ib;
		assert_ok(hct_ibm_alloc(&ib, NX, NY, kernels[k], NODES));
		for (int i = 0; i < NODES; i++) {
			x[i] = -30.0 + 90.0 * gsl_rng_uniform(rng);
			y[i] = i % 9 == 0 ? 0.0 : i % 9 == 1 ? NY : NY * gsl_rng_uniform(rng);
			Fx[i] = gsl_rng_uniform(rng) - 0.5;
			Fy[i] = gsl_rng_uniform(rng) - 0.5;
		}
		assert_ok(hct_ibm_weights(ib, NODES, x, y));
		for (int m = 0; m < NX * NY; m++)
			fx[m] = fy[m] = 0.0;
		hct_ibm_spread(ib, Fx, Fy, fx, fy);
		memcpy(Lx, fx, sizeof fx);
		memcpy(Ly, fy, sizeof fy);
		hct_lbm_step(lb, 3 + k);
		hct_ibm_fluid_velocity(ib, lb, uv);
		hct_ibm_interpolate(ib, uv, U, V);
		for (int t = 1; t <= 3; t++) {
			for (int m = 0; m < NX * NY; m++)
				gx[m] = gy[m] = 1e300;
			assert_ok(hct_ibm_weights_threads(ib, NODES, x, y, t));
			hct_ibm_spread_set(ib, Fx, Fy, gx, gy, t);
			assert_memory_equal(gx, fx, sizeof fx);
			assert_memory_equal(gy, fy, sizeof fy);
			for (int m = 0; m < NX * NY; m++)
				gx[m] = gy[m] = 0.0;
			hct_ibm_spread_threads(ib, Fx, Fy, gx, gy, t);
			assert_memory_equal(gx, fx, sizeof fx);
			hct_ibm_fluid_velocity_split(ib, lb, u, v, t);
			hct_ibm_interpolate_split(ib, u, v, U2, V2, t);
			assert_memory_equal(U2, U, sizeof U);
			assert_memory_equal(V2, V, sizeof V);
		}
		/* The pieces for a caller's own threads: three unequal ranges. */
		{
			const long cut[4] = {0, 7, NODES / 2 + 3, NODES};
			long bad = -1;
			assert_ok(hct_ibm_weights_begin(ib, NODES));
			for (int q = 2; q >= 0; q--) {
				const long b = hct_ibm_weights_range(ib, cut[q], cut[q + 1], x, y);
				assert_true(b == -1);
				bad = bad < 0 ? b : bad;
			}
			assert_ok(hct_ibm_weights_end(ib, NODES, bad, x, y));
			for (int m = 0; m < NX * NY; m++)
				gx[m] = gy[m] = 1e300;
			hct_ibm_spread_set(ib, Fx, Fy, gx, gy, 2);
			assert_memory_equal(gx, fx, sizeof fx);
			assert_memory_equal(gy, fy, sizeof fy);
			hct_ibm_fluid_velocity_split(ib, lb, u, v, 1);
			for (int q = 0; q < 3; q++)
				hct_ibm_interpolate_range(ib, cut[q], cut[q + 1], u, v, U2, V2);
			assert_memory_equal(U2, U, sizeof U);
			assert_memory_equal(V2, V, sizeof V);
			assert_int_equal(hct_ibm_weights_begin(ib, NODES + 1), HCT_EINVAL);
		}
		double yb[NODES];
		memcpy(yb, y, sizeof y);
		yb[NODES - 3] = -0.5;
		yb[NODES / 2 + 1] = NY + 1e-9;
		for (int t = 1; t <= 3; t++) {
			assert_int_equal(hct_ibm_weights_threads(ib, NODES, x, yb, t), HCT_EDOMAIN);
			char want[32];
			snprintf(want, sizeof want, "node %d ", NODES / 2 + 1);
			assert_non_null(strstr(hct_errmsg(), want));
		}
		assert_ok(hct_ibm_weights_begin(ib, NODES));
		assert_int_equal(hct_ibm_weights_range(ib, NODES / 2 + 2, NODES, x, yb), NODES - 3);
		assert_int_equal(hct_ibm_weights_range(ib, 0, NODES / 2 + 2, x, yb), NODES / 2 + 1);
		assert_int_equal(hct_ibm_weights_end(ib, NODES, NODES / 2 + 1, x, yb), HCT_EDOMAIN);
		assert_non_null(strstr(hct_errmsg(), "outside the channel"));
		hct_ibm_free(ib);
	}
	hct_lbm_free(lb);
	gsl_rng_free(rng);
}

/* The 4-point weights from one square root: for the offset d in [0, 1),
 * q = sqrt(1 + 4d - 4d^2), phi(1 + d) = (3 - 2d - q)/8, phi(d) =
 * (3 - 2d + q)/8, phi(1 - d) = (1 + 2d + q)/8, phi(2 - d) = (1 + 2d - q)/8,
 * against the kernel's two branches (1e-15), and the weights the module
 * stores (a unit force spread from a node at that offset) against the
 * same (2e-16 each, the product of two). */
static void test_k4_one_root(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	struct hct_ibm *ib;
	static double fx[NX * NY], fy[NX * NY];
	assert_ok(hct_ibm_alloc(&ib, NX, NY, HCT_IBM_K4, 1));
	for (int m = 0; m < 400; m++) {
		const double d = m == 0 ? 0.0 : m == 1 ? 1.0 - 0x1p-52 : m == 2 ? 0.5 : gsl_rng_uniform(rng);
		const double q = sqrt(1.0 + 4.0 * d - 4.0 * d * d);
		const double w[4] = {(3.0 - 2.0 * d - q) / 8.0, (3.0 - 2.0 * d + q) / 8.0,
				     (1.0 + 2.0 * d + q) / 8.0, (1.0 + 2.0 * d - q) / 8.0};
		near_abs(w[0], hct_ibm_phi(HCT_IBM_K4, 1.0 + d), 1e-15, "phi(1 + d)");
		near_abs(w[1], hct_ibm_phi(HCT_IBM_K4, d), 1e-15, "phi(d)");
		near_abs(w[2], hct_ibm_phi(HCT_IBM_K4, 1.0 - d), 1e-15, "phi(1 - d)");
		near_abs(w[3], hct_ibm_phi(HCT_IBM_K4, 2.0 - d), 1e-15, "phi(2 - d)");
		/* A node at d beyond the point (7 + 1/2, 9 + 1/2) along both
		 * axes: the points 6..9 and 8..11 carry w[0..3]. */
		const double X = 7.5 + d, Y = 9.5 + d, F = 1.0, G = 0.0;
		memset(fx, 0, sizeof fx);
		assert_ok(hct_ibm_weights(ib, 1, &X, &Y));
		hct_ibm_spread(ib, &F, &G, fx, fy);
		for (int b = 0; b < 4; b++)
			for (int a = 0; a < 4; a++)
				near_abs(fx[(8 + b) * NX + 6 + a], w[a] * w[b], 2e-16, "stored weight");
	}
	hct_ibm_free(ib);
	gsl_rng_free(rng);
}

/* The spreading order of hct_ibm_set_contours, bit for bit: 5 contours of
 * 7 nodes and 3 nodes more, crowded so that each fluid node takes terms
 * from many contours, some on a wall and across the seam; the field is
 * that of one node at a time spread in the documented order (contours 0
 * and 1 in turn, 2 and 3 in turn, then contour 4 and the 3 nodes), on 1
 * to 3 threads, and not that of node order (the test sees the order);
 * 0 restores node order; the 2-point kernel (3 x 3 stencils) keeps node
 * order. */
static void test_contour_order(void **state)
{
	(void)state;
	enum { MC = 7, NC = 5, NN = NC * MC + 3 };
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	double x[NN], y[NN], Fx[NN], Fy[NN];
	static double fx[NX * NY], fy[NX * NY], gx[NX * NY], gy[NX * NY];
	long ord[NN];
	int o = 0;
	for (int p = 0; p + 2 <= NC; p += 2)
		for (int m = 0; m < MC; m++) {
			ord[o++] = p * MC + m;
			ord[o++] = (p + 1) * MC + m;
		}
	for (int i = (NC / 2) * 2 * MC; i < NN; i++)
		ord[o++] = i;
	assert_int_equal(o, NN);
	for (int i = 0; i < NN; i++) {
		x[i] = i % 11 == 3 ? NX - 0.7 : 5.0 + 4.0 * gsl_rng_uniform(rng);
		y[i] = i % 13 == 5 ? 0.0 : 3.0 + 4.0 * gsl_rng_uniform(rng);
		Fx[i] = 2.385 * (gsl_rng_uniform(rng) - 0.5);
		Fy[i] = gsl_rng_uniform(rng) - 0.3;
	}
	for (int k = 0; k < 3; k++) {
		struct hct_ibm *ib, *one;
		assert_ok(hct_ibm_alloc(&ib, NX, NY, kernels[k], NN));
		assert_ok(hct_ibm_alloc(&one, NX, NY, kernels[k], 1));
		/* the 4 x 4 stencils (3- and 4-point kernels) in the contours'
		 * order, the 3 x 3 ones (2-point) in node order */
		const bool four = hct_ibm_width(ib) == 4;
		hct_ibm_set_contours(ib, MC);
		assert_ok(hct_ibm_weights(ib, NN, x, y));
		for (int pass = 0; pass < 2; pass++) {
			/* pass 0: the documented order; 1: node order. */
			memset(fx, 0, sizeof fx);
			memset(fy, 0, sizeof fy);
			for (int q = 0; q < NN; q++) {
				const long i = pass == 0 && four ? ord[q] : q;
				assert_ok(hct_ibm_weights(one, 1, &x[i], &y[i]));
				hct_ibm_spread(one, &Fx[i], &Fy[i], fx, fy);
			}
			for (int t = 1; t <= 3; t++) {
				for (int m = 0; m < NX * NY; m++)
					gx[m] = gy[m] = 1e300;
				hct_ibm_spread_set(ib, Fx, Fy, gx, gy, t);
				const int same = !memcmp(gx, fx, sizeof fx) && !memcmp(gy, fy, sizeof fy);
				assert_true(pass == 0 || !four ? same : !same);
			}
		}
		hct_ibm_set_contours(ib, 0);
		for (int m = 0; m < NX * NY; m++)
			gx[m] = gy[m] = 1e300;
		hct_ibm_spread_set(ib, Fx, Fy, gx, gy, 2);
		assert_memory_equal(gx, fx, sizeof fx);
		assert_memory_equal(gy, fy, sizeof fy);
		hct_ibm_free(one);
		hct_ibm_free(ib);
	}
	gsl_rng_free(rng);
}

static void test_refused(void **state)
{
	(void)state;
	struct hct_ibm *ib;
	double x[3] = {1, 2, 3}, y[3] = {1, -1e-9, 2};
	assert_int_equal(hct_ibm_alloc(&ib, 10, 10, (enum hct_ibm_kernel)1, 3), HCT_EINVAL);
	assert_null(ib);
	assert_int_equal(hct_ibm_alloc(&ib, 0, 10, HCT_IBM_K2, 3), HCT_EINVAL);
	assert_ok(hct_ibm_alloc(&ib, 10, 10, HCT_IBM_K4, 2));
	assert_int_equal(hct_ibm_weights(ib, 3, x, y), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "at most 2"));
	assert_int_equal(hct_ibm_weights(ib, 2, x, y), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "node 1"));
	y[1] = 10.5;
	assert_int_equal(hct_ibm_weights(ib, 2, x, y), HCT_EDOMAIN);
	y[1] = 5;
	x[0] = NAN;
	assert_int_equal(hct_ibm_weights(ib, 2, x, y), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "node 0"));
	hct_ibm_free(ib);
	hct_ibm_free(NULL);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_kernels),
		cmocka_unit_test(test_spread_sums),
		cmocka_unit_test(test_weights_are_kernel),
		cmocka_unit_test(test_interpolate),
		cmocka_unit_test(test_staggered),
		cmocka_unit_test(test_fluid_velocity),
		cmocka_unit_test(test_threads),
		cmocka_unit_test(test_k4_one_root),
		cmocka_unit_test(test_contour_order),
		cmocka_unit_test(test_refused),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
