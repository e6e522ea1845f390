/* test_lbm_lattice.c — verification of the D2Q9 channel kernel against
 * closed forms: steady Poiseuille (TRT exact to round-off, BGK second
 * order in W), the impulsively started channel (Fourier series), the flux
 * g W^3/(12 nu), mass conservation, the force-field entry, the velocity
 * the step leaves for the immersed boundary, and the independence of the result from the number of threads,
 * also for the step run inside the caller's parallel region.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "core/status.h"
#include "lbm/analytic.h"
#include "lbm/lattice.h"
#include "../testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static struct hct_lbm *channel(long nx, long ny, double tau, enum hct_lbm_collision c,
			       double magic, double g)
{
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb;
	p.nx = nx;
	p.ny = ny;
	p.tau = tau;
	p.collision = c;
	p.magic = magic;
	p.gx = g;
	assert_ok(hct_lbm_alloc(&lb, &p));
	return lb;
}

/* Steps for the slowest start-up mode, exp(-pi^2 nu t / W^2), to decay by
 * e^-k. */
static long decay_steps(double W, double nu, double k)
{
	return (long)ceil(k * W * W / (M_PI * M_PI * nu));
}

/* max_j |u_j - u(y_j)| / U_max against the steady parabola. */
static double steady_error(struct hct_lbm *lb, double *l2)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	const double nu = hct_lbm_viscosity(p->tau), W = (double)p->ny;
	double *u = malloc((size_t)p->ny * sizeof *u), emax = 0, s2 = 0, n2 = 0;
	assert_non_null(u);
	hct_lbm_profile(lb, u);
	for (long j = 0; j < p->ny; j++) {
		double ue = hct_lbm_poiseuille_u(p->gx, nu, W, (double)j + 0.5);
		emax = fmax(emax, fabs(u[j] - ue));
		s2 += (u[j] - ue) * (u[j] - ue);
		n2 += ue * ue;
	}
	free(u);
	if (l2)
		*l2 = sqrt(s2 / n2);
	return emax / hct_lbm_poiseuille_umax(p->gx, nu, W);
}

/* TRT with Lambda = 3/16 puts the wall exactly half-way: after the
 * transient has decayed below round-off the profile is the parabola to
 * 1e-12 of U_max, for two quite different tau.  The same run with
 * Lambda = 1/4 is not exact (the test can fail). */
static void test_trt_poiseuille_exact(void **state)
{
	(void)state;
	static const double taus[] = {0.7385, 1.9};
	for (int k = 0; k < 2; k++) {
		double nu = hct_lbm_viscosity(taus[k]);
		struct hct_lbm *lb = channel(3, 17, taus[k], HCT_LBM_TRT, 3.0 / 16.0, 2.385e-6);
		hct_lbm_step(lb, decay_steps(17, nu, 38));
		/* At both parities of the in-place layout (odd steps gather the
		 * moments from the neighbours). */
		for (int parity = 0; parity < 2; parity++) {
			double e = steady_error(lb, NULL);
			if (!(e <= 1e-12))
				fail_msg("tau = %g, step %ld: max error %.3g U_max > 1e-12", taus[k],
					 hct_lbm_time(lb), e);
			hct_lbm_step(lb, 1);
		}
		hct_lbm_free(lb);

		lb = channel(3, 17, taus[k], HCT_LBM_TRT, 0.25, 2.385e-6);
		hct_lbm_step(lb, decay_steps(17, nu, 38));
		double e = steady_error(lb, NULL);
		if (!(e > 1e-5))
			fail_msg("tau = %g, Lambda = 1/4: error %.3g should be visible", taus[k], e);
		hct_lbm_free(lb);
	}
}

/* The flux per unit depth: the midpoint sum over the W rows of the exact
 * parabola is g W^3/(12 nu) (1 + 1/(2 W^2)), to round-off; the lattice
 * flux tends to g W^3/(12 nu) at second order. */
static void test_flux(void **state)
{
	(void)state;
	const double tau = 0.8765, nu = hct_lbm_viscosity(tau), g = 3.1e-7;
	for (long W = 9; W <= 27; W += 9) {
		struct hct_lbm *lb = channel(2, W, tau, HCT_LBM_TRT, 3.0 / 16.0, g);
		struct hct_lbm_obs o;
		hct_lbm_step(lb, decay_steps((double)W, nu, 38));
		hct_lbm_observe(lb, &o);
		double q0 = hct_lbm_poiseuille_flux(g, nu, (double)W);
		assert_rel(o.flux, q0 * (1.0 + 0.5 / (double)(W * W)), 1e-12);
		assert_rel(o.flux, hct_lbm_startup_flux_nodes(g, nu, W, 1e12, NULL), 1e-12);
		assert_rel(o.flux, q0, 0.51 / (double)(W * W));
		hct_lbm_free(lb);
	}
}

/* BGK (Lambda = (tau - 1/2)^2 != 3/16 at tau = 0.9) misplaces the wall by
 * a constant fraction of dx: the relative error falls as W^-2.  Three
 * resolutions; both measured orders within [1.9, 2.1]. */
static void test_bgk_second_order(void **state)
{
	(void)state;
	const double tau = 0.9, nu = hct_lbm_viscosity(tau);
	double e[3];
	for (int k = 0; k < 3; k++) {
		long W = 8L << k;
		struct hct_lbm *lb = channel(2, W, tau, HCT_LBM_BGK, 0, 1e-6 * 64.0 / (W * W));
		hct_lbm_step(lb, decay_steps((double)W, nu, 25));
		steady_error(lb, &e[k]);
		hct_lbm_free(lb);
	}
	for (int k = 0; k < 2; k++) {
		double order = log2(e[k] / e[k + 1]);
		if (!(order >= 1.9 && order <= 2.1))
			fail_msg("BGK order between W = %ld and %ld: %.4f (errors %.4g %.4g)",
				 8L << k, 16L << k, order, e[k], e[k + 1]);
	}
	assert_true(e[2] < 2e-3);
}

/* The channel started from rest against the Fourier series at three
 * diffusive times T = nu t / W^2, at three resolutions with the same
 * Mach number: the error at every time shrinks with W (at second order
 * or better), and is below 0.2 % of U_max on the finest lattice. */
static void test_startup(void **state)
{
	(void)state;
	static const double T[] = {0.02, 0.08, 0.3};
	const double tau = 0.8, nu = hct_lbm_viscosity(tau), umax = 0.01;
	double err[3][3];
	for (int k = 0; k < 3; k++) {
		long W = 16L << k;
		double g = 8.0 * nu * umax / (double)(W * W);
		struct hct_lbm *lb = channel(2, W, tau, HCT_LBM_TRT, 3.0 / 16.0, g);
		double *u = malloc((size_t)W * sizeof *u);
		assert_non_null(u);
		for (int i = 0; i < 3; i++) {
			long t = (long)llround(T[i] * (double)(W * W) / nu);
			hct_lbm_step(lb, t - hct_lbm_time(lb));
			hct_lbm_profile(lb, u);
			double e = 0;
			for (long j = 0; j < W; j++)
				e = fmax(e, fabs(u[j] - hct_lbm_startup_u(g, nu, (double)W,
									(double)j + 0.5, (double)t, NULL)));
			err[k][i] = e / umax;
		}
		free(u);
		hct_lbm_free(lb);
	}
	for (int i = 0; i < 3; i++) {
		for (int k = 0; k < 2; k++)
			if (!(err[k + 1][i] < 0.3 * err[k][i]))
				fail_msg("T = %g: error %.3g at W = %ld does not fall from %.3g at W = %ld",
					 T[i], err[k + 1][i], 32L << k, err[k][i], 16L << k);
		if (!(err[2][i] < 2e-3))
			fail_msg("T = %g: error %.3g U_max at W = 64", T[i], err[2][i]);
	}
}

/* A two-dimensional flow (uniform g plus a non-uniform force field) for
 * 10^4 steps: the mass stays constant to 1e-13 relative. */
static void test_mass_conservation(void **state)
{
	(void)state;
	const long nx = 40, ny = 24;
	struct hct_lbm *lb = channel(nx, ny, 0.7385, HCT_LBM_TRT, 3.0 / 16.0, 2.385e-6);
	double *fx, *fy;
	struct hct_lbm_obs o0, o1;
	assert_ok(hct_lbm_force_field(lb, &fx, &fy));
	for (long j = 0; j < ny; j++)
		for (long x = 0; x < nx; x++) {
			fx[j * nx + x] = 1.3e-6 * sin(2 * M_PI * x / nx) * cos(M_PI * j / ny);
			fy[j * nx + x] = -0.7e-6 * cos(2 * M_PI * x / nx) * sin(M_PI * (j + 0.5) / ny);
		}
	hct_lbm_observe(lb, &o0);
	hct_lbm_step(lb, 10000);
	hct_lbm_observe(lb, &o1);
	assert_true(o1.finite);
	assert_true(o1.umax > 1e-4);
	double uy[40], vmax = 0;
	for (long j = 0; j < ny; j++) {
		hct_lbm_moments_row(lb, j, NULL, NULL, uy);
		for (long x = 0; x < nx; x++)
			vmax = fmax(vmax, fabs(uy[x]));
	}
	assert_true(vmax > 1e-5);  /* the field does drive a 2D flow */
	double drift = fabs(o1.dmass - o0.dmass) / o0.mass;
	if (!(drift <= 1e-13))
		fail_msg("relative mass drift %.3g over 1e4 steps", drift);
	assert_int_equal(hct_lbm_time(lb), 10000);
	hct_lbm_free(lb);
}

/* The force field is the same forcing term: g = c with no field and
 * g = 0 with a field equal to c give the same bits. */
static void test_force_field_entry(void **state)
{
	(void)state;
	const double c = 4.321e-6;
	struct hct_lbm *a = channel(12, 10, 0.95, HCT_LBM_TRT, 3.0 / 16.0, c);
	struct hct_lbm *b = channel(12, 10, 0.95, HCT_LBM_TRT, 3.0 / 16.0, 0.0);
	double *fx, *fy;
	assert_false(hct_lbm_has_force_field(b));
	assert_ok(hct_lbm_force_field(b, &fx, &fy));
	assert_true(hct_lbm_has_force_field(b));
	for (long i = 0; i < 120; i++)
		fx[i] = c;
	/* The initial state is the equilibrium under the force in effect. */
	assert_ok(hct_lbm_init(b, 1.0, 0.0, 0.0));
	hct_lbm_step(a, 700);
	hct_lbm_step(b, 700);
	assert_memory_equal(hct_lbm_state(a), hct_lbm_state(b),
			    hct_lbm_state_size(a) * sizeof(double));
	hct_lbm_free(a);
	hct_lbm_free(b);
}

/* One and two threads, a 2D flow with the force field, odd sizes: the
 * state is bitwise the same, and so are the observables. */
static void test_threads(void **state)
{
	(void)state;
	struct hct_lbm *lb[2];
	struct hct_lbm_obs o[2];
	for (int k = 0; k < 2; k++) {
		double *fx, *fy;
		lb[k] = channel(67, 45, 0.83, HCT_LBM_TRT, 3.0 / 16.0, 1e-6);
		hct_lbm_set_threads(lb[k], k + 1);
		assert_ok(hct_lbm_force_field(lb[k], &fx, &fy));
		for (long i = 0; i < 67 * 45; i++)
			fy[i] = 1e-6 * sin(0.37 * (double)i);
		hct_lbm_step(lb[k], 300);
		hct_lbm_observe(lb[k], &o[k]);
	}
	assert_memory_equal(hct_lbm_state(lb[0]), hct_lbm_state(lb[1]),
			    hct_lbm_state_size(lb[0]) * sizeof(double));
	assert_true(o[0].dmass == o[1].dmass && o[0].flux == o[1].flux &&
		    o[0].umax == o[1].umax);
	hct_lbm_free(lb[0]);
	hct_lbm_free(lb[1]);
}

/* hct_lbm_step_velocity: the same state as hct_lbm_step, and the
 * velocity of the state before the step, hct_lbm_velocity_row's to one
 * rounding, on even and odd steps, at the moving walls and the periodic
 * ends, with and without the force field; the same bits on 1 and 3
 * threads. */
static void test_step_velocity(void **state)
{
	(void)state;
	enum { NX = 23, NY = 17, N = NX * NY };
	static double ur[N], vr[N], u[3][N], v[3][N];
	for (int field = 0; field < 2; field++) {
		struct hct_lbm *lb[3];
		for (int k = 0; k < 3; k++) {
			struct hct_lbm_params p = hct_lbm_params_default();
			p.nx = NX;
			p.ny = NY;
			p.tau = 0.73;
			p.gx = 2.3e-6;
			p.gy = -0.7e-6;
			p.wall_u[0] = 0.0131;
			p.wall_u[1] = -0.0057;
			p.threads = k == 2 ? 3 : 1;
			assert_ok(hct_lbm_alloc(&lb[k], &p));
			if (field) {
				double *fx, *fy;
				assert_ok(hct_lbm_force_field(lb[k], &fx, &fy));
				for (long i = 0; i < N; i++) {
					fx[i] = 3e-5 * sin(0.31 * (double)i);
					fy[i] = 2e-5 * cos(0.17 * (double)i);
				}
			}
			assert_ok(hct_lbm_init(lb[k], 1.0, 0.002, -0.001));
		}
		for (int s = 0; s < 40; s++) {
			for (long j = 0; j < NY; j++)
				hct_lbm_velocity_row(lb[0], j, ur + j * NX, vr + j * NX);
			hct_lbm_step(lb[0], 1);
			hct_lbm_step_velocity(lb[1], u[1], v[1]);
			hct_lbm_step_velocity(lb[2], u[2], v[2]);
			assert_memory_equal(hct_lbm_state(lb[0]), hct_lbm_state(lb[1]),
					    hct_lbm_state_size(lb[0]) * sizeof(double));
			assert_memory_equal(u[1], u[2], sizeof u[1]);
			assert_memory_equal(v[1], v[2], sizeof v[1]);
			assert_int_equal(hct_lbm_time(lb[1]), s + 1);
			for (long i = 0; i < N; i++) {
				assert_true(fabs(u[1][i] - ur[i]) <= 2.3e-16 * fabs(ur[i]));
				assert_true(fabs(v[1][i] - vr[i]) <= 2.3e-16 * fabs(vr[i]));
			}
		}
		for (int k = 0; k < 3; k++)
			hct_lbm_free(lb[k]);
	}
}

enum { RX = 23, RY = 17, RN = RX * RY, RSTEPS = 40 };

/* The force of node i at step s of test_step_velocity_in_region. */
static double field_at(int s, long i, int axis)
{
	return (axis ? 2e-5 : 3e-5) * sin(0.31 * (double)i + 0.7 * (double)s + (double)axis);
}

/* The steps of test_step_velocity_in_region on one thread of a team (or
 * alone): its rows' field, no barrier, the step; then one thread
 * compares the state and the velocity with the reference's (A1, u1, v1):
 * the first step that differs into *bad. */
static void team_steps(struct hct_lbm *lb, double *fx, double *fy, double *u, double *v,
		       const double (*A1)[9 * RN], const double (*u1)[RN],
		       const double (*v1)[RN], int *bad)
{
	const long r = omp_get_thread_num(), m = omp_get_num_threads();
	const long j0 = RY * r / m, j1 = RY * (r + 1) / m;
	for (int s = 0; s < RSTEPS; s++) {
		for (long i = j0 * RX; i < j1 * RX; i++) {
			fx[i] = field_at(s, i, 0);
			fy[i] = field_at(s, i, 1);
		}
		hct_lbm_step_velocity_in_region(lb, u, v);
#pragma omp single
		if (*bad < 0 && (memcmp(hct_lbm_state(lb), A1[s], sizeof A1[s]) ||
				 memcmp(u, u1[s], sizeof u1[s]) || memcmp(v, v1[s], sizeof v1[s])))
			*bad = s;
	}
}

/* hct_lbm_step_velocity_in_region: 40 steps in one parallel region of
 * 2 and of 3 threads, and called outside a region, each thread writing
 * the force field of its own rows just before each step with no barrier
 * in between, give the state, the velocity and the time of
 * hct_lbm_step_velocity on one thread with the same fields, bit for bit,
 * step after step, with moving walls and odd sizes (17 rows do not split
 * evenly). */
static void test_step_velocity_in_region(void **state)
{
	(void)state;
	static double u[RN], v[RN], A1[RSTEPS][9 * RN], u1[RSTEPS][RN], v1[RSTEPS][RN];
	struct hct_lbm *lb[4];
	double *fx[4], *fy[4];
	for (int k = 0; k < 4; k++) {
		struct hct_lbm_params p = hct_lbm_params_default();
		p.nx = RX;
		p.ny = RY;
		p.tau = 0.73;
		p.gx = 2.3e-6;
		p.gy = -0.7e-6;
		p.wall_u[0] = 0.0131;
		p.wall_u[1] = -0.0057;
		p.threads = 1;
		assert_ok(hct_lbm_alloc(&lb[k], &p));
		assert_ok(hct_lbm_force_field(lb[k], &fx[k], &fy[k]));
		assert_ok(hct_lbm_init(lb[k], 1.0, 0.002, -0.001));
	}
	for (int s = 0; s < RSTEPS; s++) {
		for (long i = 0; i < RN; i++) {
			fx[0][i] = field_at(s, i, 0);
			fy[0][i] = field_at(s, i, 1);
		}
		hct_lbm_step_velocity(lb[0], u1[s], v1[s]);
		memcpy(A1[s], hct_lbm_state(lb[0]), sizeof A1[s]);
	}
	/* k = 1: outside a region; k = 2, 3: teams of 2 and 3. */
	for (int k = 1; k < 4; k++) {
		int bad = -1, team = 1;
		if (k == 1) {
			team_steps(lb[k], fx[k], fy[k], u, v, A1, u1, v1, &bad);
		} else {
#pragma omp parallel num_threads(k)
			{
				if (omp_get_thread_num() == 0)
					team = omp_get_num_threads();
				team_steps(lb[k], fx[k], fy[k], u, v, A1, u1, v1, &bad);
			}
		}
		assert_int_equal(team, k);
		assert_int_equal(bad, -1);
		assert_int_equal(hct_lbm_time(lb[k]), RSTEPS);
	}
	for (int k = 0; k < 4; k++)
		hct_lbm_free(lb[k]);
}

/* The in-place copy (the kernel's access pattern without collision) is a
 * permutation of the populations: two steps stream every population one
 * link on, bouncing those that meet a wall, and the mass is unchanged.  A
 * population put on one link of an otherwise empty lattice travels as the
 * streaming rule says, across the periodic ends and back from a wall. */
static void test_copy_references(void **state)
{
	(void)state;
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb;
	struct hct_lbm_obs o0, o1;
	p.nx = 5;
	p.ny = 4;
	assert_ok(hct_lbm_alloc(&lb, &p));
	double *A = hct_lbm_state(lb);
	size_t N = 20;
	memset(A, 0, 9 * N * sizeof *A);
	/* f_5 (c = (1, 1)) at (4, 2) of a 5 x 4 lattice: at t = 1 it has
	 * arrived at (0, 3) across the periodic end; at t = 2 its next link
	 * would cross the top wall, so it is back at (0, 3) as f_7
	 * (c = (-1, -1)); then (4, 2) and (3, 1). */
	A[5 * N + 2 * 5 + 4] = 1e-3;
	double rho[5], ux[5], uy[5];
	for (int s = 1; s <= 4; s++) {
		hct_lbm_copy_inplace_step(lb, 1);
		/* Where is the population now?  Its node is the only one with
		 * a density deviation. */
		int found = 0;
		for (long j = 0; j < 4; j++) {
			hct_lbm_moments_row(lb, j, rho, ux, uy);
			for (long x = 0; x < 5; x++)
				if (rho[x] != 1.0) {
					static const long want[5][2] = {{0, 0}, {0, 3}, {0, 3}, {4, 2}, {3, 1}};
					if (x != want[s][0] || j != want[s][1])
						fail_msg("step %d: population at (%ld, %ld), want (%ld, %ld)",
							 s, x, j, want[s][0], want[s][1]);
					found++;
				}
		}
		assert_int_equal(found, 1);
	}
	hct_lbm_free(lb);

	/* A real state: the mass stays, the two-array copy runs. */
	p.nx = 17;
	p.ny = 9;
	p.gx = 2e-5;
	assert_ok(hct_lbm_alloc(&lb, &p));
	hct_lbm_step(lb, 31);
	hct_lbm_observe(lb, &o0);
	hct_lbm_copy_inplace_step(lb, 6);
	hct_lbm_observe(lb, &o1);
	assert_close(o1.dmass, o0.dmass, 1e-15);
	assert_int_equal(hct_lbm_time(lb), 37);
	assert_ok(hct_lbm_copy_step(lb, 3));
	hct_lbm_free(lb);
}

/* Initial state: the Guo velocity of a uniform start is exactly the one
 * asked for, and the in-place copy keeps the mass (it only streams). */
static void test_init_and_copy(void **state)
{
	(void)state;
	struct hct_lbm *lb = channel(8, 6, 0.7, HCT_LBM_TRT, 3.0 / 16.0, 2e-5);
	double rho[8], ux[8], uy[8];
	struct hct_lbm_obs o0, o1;
	assert_ok(hct_lbm_init(lb, 1.01, 0.02, -0.01));
	hct_lbm_moments_row(lb, 3, rho, ux, uy);
	for (int x = 0; x < 8; x++) {
		assert_close(rho[x], 1.01, 1e-15);
		assert_close(ux[x], 0.02, 1e-15);
		assert_close(uy[x], -0.01, 1e-15);
	}
	hct_lbm_observe(lb, &o0);
	hct_lbm_copy_inplace_step(lb, 3);
	hct_lbm_observe(lb, &o1);
	assert_close(o1.dmass, o0.dmass, 1e-13);
	assert_int_equal(hct_lbm_init(lb, -1.0, 0, 0), HCT_EINVAL);
	assert_int_equal(hct_lbm_init(lb, 1.0, NAN, 0), HCT_EINVAL);
	hct_lbm_free(lb);
}

static void test_params_refused(void **state)
{
	(void)state;
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb;
	p.tau = 0.5;
	assert_int_equal(hct_lbm_alloc(&lb, &p), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "tau"));
	assert_null(lb);
	p = hct_lbm_params_default();
	p.nx = 0;
	assert_int_equal(hct_lbm_alloc(&lb, &p), HCT_EINVAL);
	p = hct_lbm_params_default();
	p.magic = 0;
	assert_int_equal(hct_lbm_alloc(&lb, &p), HCT_EDOMAIN);
	p = hct_lbm_params_default();
	p.gx = INFINITY;
	assert_int_equal(hct_lbm_alloc(&lb, &p), HCT_EINVAL);
	p = hct_lbm_params_default();
	p.collision = (enum hct_lbm_collision)7;
	assert_int_equal(hct_lbm_alloc(&lb, &p), HCT_EINVAL);
}

/* The analytic helpers against each other: the flux series is the
 * integral of the velocity series; t <= 0 is rest; late times steady. */
static void test_analytic(void **state)
{
	(void)state;
	const double g = 2.5e-6, nu = 0.1, W = 20;
	double t = 150, s = 0, n = 4000;
	for (int i = 0; i < n; i++)
		s += hct_lbm_startup_u(g, nu, W, (i + 0.5) * W / n, t, NULL) * W / n;
	assert_rel(s, hct_lbm_startup_flux(g, nu, W, t), 1e-6);
	assert_true(hct_lbm_startup_u(g, nu, W, 5, 0, NULL) == 0.0);
	assert_true(hct_lbm_startup_flux(g, nu, W, -1) == 0.0);
	assert_rel(hct_lbm_startup_u(g, nu, W, 7, 1e7, NULL), hct_lbm_poiseuille_u(g, nu, W, 7), 1e-14);
	assert_rel(hct_lbm_poiseuille_umax(g, nu, W), hct_lbm_poiseuille_u(g, nu, W, W / 2), 1e-15);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_trt_poiseuille_exact),
		cmocka_unit_test(test_flux),
		cmocka_unit_test(test_bgk_second_order),
		cmocka_unit_test(test_startup),
		cmocka_unit_test(test_mass_conservation),
		cmocka_unit_test(test_force_field_entry),
		cmocka_unit_test(test_threads),
		cmocka_unit_test(test_step_velocity_in_region),
		cmocka_unit_test(test_step_velocity),
		cmocka_unit_test(test_copy_references),
		cmocka_unit_test(test_init_and_copy),
		cmocka_unit_test(test_params_refused),
		cmocka_unit_test(test_analytic),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
