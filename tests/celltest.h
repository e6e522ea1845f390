/* celltest.h — what the cell tests share: a lattice's parameters, a
 * state with a chosen velocity profile u_x(y), a stiff disc in simple
 * shear with the rate at which it turns, and the lattice's staggered
 * modes with a circle in the channel.  Include after testutil.h. */
#ifndef HCT_TESTS_CELLTEST_H
#define HCT_TESTS_CELLTEST_H

#include <math.h>
#include <stdlib.h>

#include "lbm/cells.h"
#include "lbm/lattice.h"

static inline struct hct_lbm_params lattice(long nx, long ny, double tau)
{
	struct hct_lbm_params p = hct_lbm_params_default();
	p.nx = nx;
	p.ny = ny;
	p.tau = tau;
	return p;
}

/* The equilibrium of u_x = u(y_j), u_y = 0 at rho = 1 as the state at t =
 * 0, the Guo shift of the uniform force included (the field is zero). */
static inline void init_profile(struct hct_lbm *lb, double (*u)(double y, const void *),
				const void *ctx)
{
	static const int cx[9] = {0, 1, 0, -1, 0, 1, -1, -1, 1};
	static const int cy[9] = {0, 0, 1, 0, -1, 1, 1, -1, -1};
	static const double w[9] = {4. / 9, 1. / 9, 1. / 9, 1. / 9, 1. / 9,
				    1. / 36, 1. / 36, 1. / 36, 1. / 36};
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	const size_t N = (size_t)(p->nx * p->ny);
	double *A = hct_lbm_state(lb);
	hct_lbm_set_time(lb, 0);
	for (long j = 0; j < p->ny; j++) {
		double vx = u(j + 0.5, ctx) - 0.5 * p->gx, vy = -0.5 * p->gy;
		for (long x = 0; x < p->nx; x++)
			for (int q = 0; q < 9; q++) {
				double cu = cx[q] * vx + cy[q] * vy;
				A[q * N + (size_t)(j * p->nx + x)] =
					w[q] * (3.0 * cu + 4.5 * cu * cu - 1.5 * (vx * vx + vy * vy));
			}
	}
}

/* u = a[0] (y - a[1]) */
/* The half-width hw and half-height hh of cell k placed at (X, Y): the
 * largest offsets of its nodes from there. */
static inline void half_extent(struct hct_cells *c, long k, double X, double Y, double *hw,
			       double *hh)
{
	const long M = hct_cells_rest(c)->nodes;
	const double *x = hct_cells_x(c) + k * M, *y = hct_cells_y(c) + k * M;
	*hw = *hh = 0.0;
	for (long i = 0; i < M; i++) {
		*hw = fmax(*hw, x[i] - X);
		*hh = fmax(*hh, y[i] - Y);
	}
}

static inline double linear(double y, const void *ctx)
{
	const double *a = ctx;
	return a[0] * (y - a[1]);
}

/* A channel of L x W between walls moving at -U and +U in Couette flow
 * (shear rate 2U/W), with one stiff circle (R = 5, nu2d = 1, bending at
 * half its stability limit, kernel k) placed at its centre. */
static inline void disc_in_shear(long L, long W, double U, enum hct_ibm_kernel k,
				 struct hct_lbm **lb, struct hct_cells **c)
{
	struct hct_lbm_params lp = lattice(L, W, 1.0);
	lp.wall_u[0] = -U;
	lp.wall_u[1] = U;
	struct hct_cells_params p = hct_cells_params_default();
	struct hct_cells_limits lim;
	p.R = 5.0;
	p.nu2d = 1.0;
	p.kernel = k;
	assert_ok(hct_cells_limits(&p, hct_lbm_viscosity(lp.tau), &lim));
	p.membrane.kappa = 0.5 * lim.kappa_max;
	assert_ok(hct_lbm_alloc(lb, &lp));
	double prof[2] = {2.0 * U / W, 0.5 * W};
	init_profile(*lb, linear, prof);
	assert_ok(hct_cells_alloc(c, &p, 1, &lp));
	assert_ok(hct_cells_place_one(*c, 0, 0.5 * L, 0.5 * W, 0.0));
}

/* The angular velocity of cell 0 about its centroid, from its nodes'
 * velocities of the last step (positive counter-clockwise). */
static inline double disc_omega(const struct hct_cells *c)
{
	const long M = hct_cells_rest(c)->nodes;
	struct hct_membrane_geom g;
	hct_cells_geometry(c, 0, &g);
	double num = 0, den = 0;
	for (long i = 0; i < M; i++) {
		double rx = hct_cells_x(c)[i] - g.cx, ry = hct_cells_y(c)[i] - g.cy;
		num += rx * hct_cells_uy(c)[i] - ry * hct_cells_ux(c)[i];
		den += rx * rx + ry * ry;
	}
	return num / den;
}

/* The stiff disc of disc_in_shear(L, W, U, k) turned for warm steps,
 * then its rate of turn averaged over n samples every `every` steps, in
 * units of gammadot/2 (1: a torque-free disc; positive clockwise, as
 * the shear turns it); its centre checked to stay within tol of W/2 at
 * every sample (tol <= 0: not checked). */
static inline double disc_turn(long L, long W, double U, enum hct_ibm_kernel k, long warm,
			       int n, long every, double tol)
{
	struct hct_lbm *lb;
	struct hct_cells *c;
	disc_in_shear(L, W, U, k, &lb, &c);
	assert_ok(hct_cells_step(c, lb, warm));
	double om = 0;
	for (int m = 0; m < n; m++) {
		assert_ok(hct_cells_step(c, lb, every));
		struct hct_membrane_geom g;
		hct_cells_geometry(c, 0, &g);
		om += disc_omega(c) / n;
		assert_true(tol <= 0 || fabs(g.cy - 0.5 * W) <= tol);
	}
	hct_cells_free(c);
	hct_lbm_free(lb);
	return -om / (U / W);
}

/* The lattice's staggered modes in the velocity now: the means over the
 * channel of (-1)^i u_x (x-momentum alternating from column to column)
 * into m[0] and of (-1)^j u_y (from row to row) into m[1]. */
static inline void staggered_now(const struct hct_lbm *lb, double m[2])
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	double *ux = malloc((size_t)p->nx * sizeof *ux), *uy = malloc((size_t)p->nx * sizeof *uy);
	assert_non_null(ux);
	assert_non_null(uy);
	m[0] = m[1] = 0.0;
	for (long j = 0; j < p->ny; j++) {
		hct_lbm_velocity_row(lb, j, ux, uy);
		for (long i = 0; i < p->nx; i++) {
			m[0] += (i % 2 ? -1.0 : 1.0) * ux[i];
			m[1] += (j % 2 ? -1.0 : 1.0) * uy[i];
		}
	}
	m[0] /= (double)(p->nx * p->ny);
	m[1] /= (double)(p->nx * p->ny);
	free(ux);
	free(uy);
}

/* The amplitudes of those modes alternating from step to step, from the
 * next CHECKERBOARD_STEPS + 2 coupled steps: the second differences
 * d(s) = (m(s) - 2 m(s+1) + m(s+2)) / 4, which take an alternation
 * a (-1)^s whole and a mean and a drift out, demodulated and averaged,
 * (1/n) sum_s (-1)^s d(s), s = 0..n-1, which takes out what changes
 * slope within a step (a node crossing a kink of its kernel). */
enum { CHECKERBOARD_STEPS = 64 };
static inline void checkerboard(struct hct_cells *c, struct hct_lbm *lb, double a[2])
{
	double m[CHECKERBOARD_STEPS + 2][2];
	for (int s = 0; s < CHECKERBOARD_STEPS + 2; s++) {
		if (s)
			assert_ok(hct_cells_step(c, lb, 1));
		staggered_now(lb, m[s]);
	}
	for (int k = 0; k < 2; k++) {
		a[k] = 0.0;
		for (int s = 0; s < CHECKERBOARD_STEPS; s++) {
			const double d = 0.25 * (m[s][k] - 2.0 * m[s + 1][k] + m[s + 2][k]);
			a[k] += (s % 2 ? -d : d) / CHECKERBOARD_STEPS;
		}
	}
}

/* The scene where the unpaired 2- and 3-point kernels pumped those modes
 * until the run diverged: a circle of R = 4 (nu2d = 1, Ca = 1) at the
 * centre of a 40 x 24 channel in Poiseuille flow of U_max = 0.005 started
 * from rest, kernel k. */
static inline void circle_in_channel(enum hct_ibm_kernel k, double tau, double umax,
				     struct hct_lbm **lb, struct hct_cells **c)
{
	const long L = 40, W = 24;
	struct hct_lbm_params lp = lattice(L, W, tau);
	const double eta = hct_lbm_viscosity(tau);
	lp.gx = 8.0 * eta * umax / (double)(W * W);
	struct hct_cells_params p = hct_cells_params_default();
	p.R = 4.0;
	p.nu2d = 1.0;
	p.kernel = k;
	p.membrane.kappa = hct_cells_kappa(eta, hct_cells_shear_rate(umax, W), p.R, 1.0);
	assert_ok(hct_lbm_alloc(lb, &lp));
	assert_ok(hct_lbm_init(*lb, 1.0, 0.0, 0.0));
	assert_ok(hct_cells_alloc(c, &p, 1, &lp));
	assert_ok(hct_cells_place_one(*c, 0, 0.5 * L, 0.5 * W, 0.0));
}

/* The circle of circle_in_channel(k, tau, umax) run n times `every`
 * steps: the largest staggered-mode amplitude (checkerboard) seen at the
 * end of each, over umax. */
static inline double checkerboard_worst(enum hct_ibm_kernel k, double tau, double umax, int n,
					long every)
{
	struct hct_lbm *lb;
	struct hct_cells *c;
	circle_in_channel(k, tau, umax, &lb, &c);
	double worst = 0.0;
	for (int m = 0; m < n; m++) {
		double a[2];
		assert_ok(hct_cells_step(c, lb, every - (CHECKERBOARD_STEPS + 1)));
		checkerboard(c, lb, a);
		worst = fmax(worst, fmax(fabs(a[0]), fabs(a[1])) / umax);
	}
	hct_cells_free(c);
	hct_lbm_free(lb);
	return worst;
}

#endif
