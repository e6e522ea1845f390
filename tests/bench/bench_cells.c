/* bench_cells.c — what the red cells cost beside the fluid: the coupled
 * immersed-boundary step (membrane forces, repulsion from the pair list,
 * wall repulsion and guards, kernel weights, spreading with the clearing
 * of the field, the fluid velocity, interpolation and advection) against
 * the bare fluid step with a force field on the same lattice, and where
 * the time goes.  membrane_us is the membranes' forces alone (with the
 * lengths and areas the guards use), repulsion_us the rest of the forces
 * (pair list, walls, guard flags); the fluid velocity is stored by the
 * lattice step itself: velocity_us is what that step costs over the bare
 * one; other_us is the coupled step less the fluid and the parts timed
 * (advection, the position checks, and what the parts cost more inside
 * the step than alone; on more threads each part alone opens a parallel
 * region of its own, which the step, one region for all its steps, does
 * not: there it can be negative).
 *
 * Default case (issue: H_t = 0.45, R = 6, W = 14.8 R): 32 cells of R = 6
 * (37 nodes) placed at random in an 89 x 89 channel, tau = 1, one thread.
 * Each part is timed alone with the calls the step makes, on the same
 * threads.  On one thread the times are process CPU seconds, on more
 * threads wall seconds; each is the median over blocks that alternate
 * between the fluid step, the coupled step and the parts (the machines
 * are shared and noisy).  With THREADS > 1 the coupled step is also timed
 * on one thread in the same blocks (wall time, so that the two compare):
 * speedup is the one-thread median over the THREADS median.
 *
 * Usage: bench_cells [CELLS [KERNEL [STEPS [REPEAT [THREADS [LENGTH]]]]]]
 * CELLS 0 means the count for H_t = 0.45 on the lattice.
 */
#include <gsl/gsl_errno.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "core/clock.h"
#include "core/status.h"
#include "lbm/cells.h"
#include "lbm/ibm.h"
#include "lbm/lattice.h"
#include "lbm/membrane.h"

static double now(clockid_t id)
{
	struct timespec t;
	clock_gettime(id, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

enum { RMAX = 64, NPART = 10 };

int main(int argc, char **argv)
{
	long N = argc > 1 ? atol(argv[1]) : 0;
	const int K = argc > 2 ? atoi(argv[2]) : 4;
	const long steps = argc > 3 ? atol(argv[3]) : 500;
	int rep = argc > 4 ? atoi(argv[4]) : 7;
	const int T = argc > 5 ? atoi(argv[5]) : 1;
	const long L = argc > 6 ? atol(argv[6]) : 89, W = 89;
	gsl_set_error_handler_off();
	if (N < 0 || steps < 1 || rep < 1 || T < 1 || L < 16 || hct_ibm_kernel_check(K)) {
		fprintf(stderr,
			"usage: bench_cells [CELLS [KERNEL [STEPS [REPEAT [THREADS [LENGTH]]]]]]\n");
		return 2;
	}
	if (rep > RMAX)
		rep = RMAX;
	struct hct_cells_params p = hct_cells_params_default();
	p.kernel = (enum hct_ibm_kernel)K;
	if (N == 0)
		N = hct_cells_count_for_ht(0.45, p.R, L, W);
	const clockid_t clk = T > 1 ? CLOCK_MONOTONIC : CLOCK_PROCESS_CPUTIME_ID;
	struct hct_lbm_params lp = hct_lbm_params_default();
	lp.nx = L;
	lp.ny = W;
	lp.tau = 1.0;
	lp.threads = T;
	lp.gx = 8.0 * hct_lbm_viscosity(lp.tau) * 0.01 / (double)(W * W);
	struct hct_lbm *fluid, *lb;
	struct hct_cells *c;
	double *fx, *fy;
	if (hct_lbm_alloc(&fluid, &lp) || hct_lbm_alloc(&lb, &lp) ||
	    hct_lbm_force_field(fluid, &fx, &fy) || hct_cells_alloc(&c, &p, N, &lp) ||
	    hct_cells_place_random(c, 7)) {
		fprintf(stderr, "bench_cells: %s\n", hct_errmsg());
		return 1;
	}
	const struct hct_membrane_rest *rest = hct_cells_rest(c);
	const struct hct_cells_params *cp = hct_cells_get_params(c);
	const long M = rest->nodes, n = N * M;
	struct hct_ibm *ib;
	double *u = malloc((size_t)(L * W) * sizeof(double));
	double *v = malloc((size_t)(L * W) * sizeof(double));
	double *U = malloc((size_t)n * sizeof(double)), *V = malloc((size_t)n * sizeof(double));
	double *mfx = malloc((size_t)n * sizeof(double)), *mfy = malloc((size_t)n * sizeof(double));
	double *gdl = malloc((size_t)(N + 1) * sizeof(double)), *gar = malloc((size_t)(N + 1) * sizeof(double));
	if (!u || !v || !U || !V || !mfx || !mfy || !gdl || !gar ||
	    hct_ibm_alloc(&ib, L, W, (enum hct_ibm_kernel)K, (size_t)n)) {
		fprintf(stderr, "bench_cells: no memory\n");
		return 1;
	}
	hct_ibm_set_contours(ib, M);  /* the cells' order */
	double *Fx, *Fy;
	hct_lbm_force_field(lb, &Fx, &Fy);
	/* fluid, coupled, coupled on 1 thread, forces, membrane, weights,
	 * spread, fluid step storing the velocity, interpolation. */
	double tm[NPART][RMAX];
	for (int r = 0; r < rep; r++) {
		double t0 = now(clk);
		hct_lbm_step(fluid, steps);
		tm[0][r] = (now(clk) - t0) / (double)steps;
		tm[2][r] = 0.0;
		if (T > 1) {
			hct_lbm_set_threads(lb, 1);
			t0 = now(clk);
			if (hct_cells_step(c, lb, steps)) {
				fprintf(stderr, "bench_cells: %s\n", hct_errmsg());
				return 1;
			}
			tm[2][r] = (now(clk) - t0) / (double)steps;
			hct_lbm_set_threads(lb, T);
		}
		t0 = now(clk);
		if (hct_cells_step(c, lb, steps)) {
			fprintf(stderr, "bench_cells: %s\n", hct_errmsg());
			return 1;
		}
		tm[1][r] = (now(clk) - t0) / (double)steps;
		/* hct_cells_forces runs on the threads of the last step. */
		t0 = now(clk);
		for (long s = 0; s < steps; s++)
			hct_cells_forces(c);
		tm[3][r] = (now(clk) - t0) / (double)steps;
		t0 = now(clk);
		for (long s = 0; s < steps; s++) {
#pragma omp parallel num_threads(T) if (T > 1)
			{
				/* The step's split: a band of cells per thread. */
				const long t = omp_get_thread_num(), nt = omp_get_num_threads();
				const long k0 = N * t / nt, k1 = N * (t + 1) / nt;
				for (long i = k0 * M; i < k1 * M; i++)
					mfx[i] = mfy[i] = 0.0;
				hct_membrane_forces_many(&cp->membrane, rest, k1 - k0,
							 hct_cells_x(c) + k0 * M, hct_cells_y(c) + k0 * M,
							 mfx + k0 * M, mfy + k0 * M, gdl + k0, gar + k0);
			}
		}
		tm[4][r] = (now(clk) - t0) / (double)steps;
		t0 = now(clk);
		for (long s = 0; s < steps; s++)
			hct_ibm_weights_threads(ib, (size_t)n, hct_cells_x(c), hct_cells_y(c), T);
		tm[5][r] = (now(clk) - t0) / (double)steps;
		t0 = now(clk);
		for (long s = 0; s < steps; s++)
			hct_ibm_spread_set(ib, hct_cells_fx(c), hct_cells_fy(c), Fx, Fy, T);
		tm[6][r] = (now(clk) - t0) / (double)steps;
		t0 = now(clk);
		for (long s = 0; s < steps; s++)
			hct_lbm_step_velocity(fluid, u, v);
		tm[7][r] = (now(clk) - t0) / (double)steps;
		t0 = now(clk);
		for (long s = 0; s < steps; s++)
			hct_ibm_interpolate_split(ib, u, v, U, V, T);
		tm[8][r] = (now(clk) - t0) / (double)steps;
	}
	double med[NPART];
	for (int k = 0; k < 9; k++)
		med[k] = 1e6 * hct_median(tm[k], (size_t)rep);
	const double f = med[0], cc = med[1], cells = cc - f;
	const double memb = med[4], repul = med[3] - med[4];
	const double vel = med[7] - med[0];
	const double other = cells - med[3] - med[5] - med[6] - vel - med[8];
	const double lups = (double)(L * W);
	printf("# bench_cells: %ld cells of R = %g (%ld nodes, H_t = %.3g), %d-point kernel, "
	       "%ld x %ld, %d thread%s, %ld steps x %d blocks, %s time, medians (us per step)\n",
	       N, p.R, M, (double)N * 3.14159265358979 * p.R * p.R / lups, K, L, W, T,
	       T > 1 ? "s" : "", steps, rep, T > 1 ? "wall" : "CPU");
	printf("# cells kernel nodes L threads fluid_us coupled_us fluid_MLUPS coupled_MLUPS "
	       "mlups_ratio cells_share membrane_us repulsion_us weights_us spread_us "
	       "velocity_us interp_us other_us speedup\n");
	printf("%ld %d %ld %ld %d %.4g %.4g %.4g %.4g %.3g %.3g %.4g %.4g %.4g %.4g %.4g %.4g %.4g ",
	       N, K, n, L, T, f, cc, lups / f, lups / cc, f / cc, cells / cc, memb, repul, med[5],
	       med[6], vel, med[8], other);
	if (T > 1)
		printf("%.3g\n", med[2] / cc);
	else
		printf("-\n");
	hct_ibm_free(ib);
	hct_cells_free(c);
	hct_lbm_free(lb);
	hct_lbm_free(fluid);
	free(u);
	free(v);
	free(U);
	free(V);
	free(mfx);
	free(mfy);
	free(gdl);
	free(gar);
	return 0;
}
