/* celltest.h — what the cell tests share: a lattice's parameters, a
 * state with a chosen velocity profile u_x(y), and a stiff disc in simple
 * shear with the rate at which it turns.  Include after testutil.h. */
#ifndef HCT_TESTS_CELLTEST_H
#define HCT_TESTS_CELLTEST_H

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
static inline double linear(double y, const void *ctx)
{
	const double *a = ctx;
	return a[0] * (y - a[1]);
}

/* A channel of L x W between walls moving at -U and +U in Couette flow
 * (shear rate 2U/W), with one stiff circle (R = 5, nu2d = 1, bending at
 * half its stability limit) placed at its centre. */
static inline void disc_in_shear(long L, long W, double U, struct hct_lbm **lb,
				 struct hct_cells **c)
{
	struct hct_lbm_params lp = lattice(L, W, 1.0);
	lp.wall_u[0] = -U;
	lp.wall_u[1] = U;
	struct hct_cells_params p = hct_cells_params_default();
	struct hct_cells_limits lim;
	p.R = 5.0;
	p.nu2d = 1.0;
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

#endif
