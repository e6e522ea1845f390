/* bench_cells.c — what the red cells cost beside the fluid: the coupled
 * immersed-boundary step (membrane forces and repulsion, kernel weights,
 * spreading, the fluid velocity, interpolation, advection and guards)
 * against the bare fluid step with a force field, on one thread, and
 * where the time goes.  Default case: 20 cells of R = 6 (37 nodes) placed
 * at random in an 89 x 89 channel (W = 14.8 R, H_t = 0.29), tau = 1.
 * Times are process CPU seconds, the median over alternating blocks of
 * fluid and coupled steps (the machines are shared and noisy).
 *
 * Usage: bench_cells [CELLS [KERNEL [STEPS [REPEAT]]]]
 */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "core/clock.h"
#include "core/status.h"
#include "lbm/cells.h"
#include "lbm/ibm.h"
#include "lbm/lattice.h"

static double cpu(void)
{
	struct timespec t;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

enum { RMAX = 64 };

int main(int argc, char **argv)
{
	const long N = argc > 1 ? atol(argv[1]) : 20;
	const int K = argc > 2 ? atoi(argv[2]) : 4;
	const long steps = argc > 3 ? atol(argv[3]) : 500;
	int rep = argc > 4 ? atoi(argv[4]) : 7;
	const long L = 89, W = 89;
	gsl_set_error_handler_off();
	if (N < 1 || steps < 1 || rep < 1 || hct_ibm_kernel_check(K)) {
		fprintf(stderr, "usage: bench_cells [CELLS [KERNEL [STEPS [REPEAT]]]]\n");
		return 2;
	}
	if (rep > RMAX)
		rep = RMAX;
	struct hct_lbm_params lp = hct_lbm_params_default();
	lp.nx = L;
	lp.ny = W;
	lp.tau = 1.0;
	lp.threads = 1;
	lp.gx = 8.0 * hct_lbm_viscosity(lp.tau) * 0.01 / (double)(W * W);
	struct hct_lbm *fluid, *lb;
	struct hct_cells *c;
	struct hct_cells_params p = hct_cells_params_default();
	p.kernel = (enum hct_ibm_kernel)K;
	double *fx, *fy;
	if (hct_lbm_alloc(&fluid, &lp) || hct_lbm_alloc(&lb, &lp) ||
	    hct_lbm_force_field(fluid, &fx, &fy) || hct_cells_alloc(&c, &p, N, &lp) ||
	    hct_cells_place_random(c, 7)) {
		fprintf(stderr, "bench_cells: %s\n", hct_errmsg());
		return 1;
	}
	const long M = hct_cells_rest(c)->nodes, n = N * M;
	double tf[RMAX], tc[RMAX], tm[RMAX], tw[RMAX], ts[RMAX], tv[RMAX], ti[RMAX];
	struct hct_ibm *ib;
	double *uv = malloc(2 * (size_t)(L * W) * sizeof(double));
	double *u = malloc((size_t)n * sizeof(double)), *v = malloc((size_t)n * sizeof(double));
	if (!uv || !u || !v || hct_ibm_alloc(&ib, L, W, (enum hct_ibm_kernel)K, (size_t)n)) {
		fprintf(stderr, "bench_cells: no memory\n");
		return 1;
	}
	double *Fx, *Fy;
	hct_lbm_force_field(lb, &Fx, &Fy);
	for (int r = 0; r < rep; r++) {
		double t0 = cpu();
		hct_lbm_step(fluid, steps);
		tf[r] = (cpu() - t0) / (double)steps;
		t0 = cpu();
		if (hct_cells_step(c, lb, steps)) {
			fprintf(stderr, "bench_cells: %s\n", hct_errmsg());
			return 1;
		}
		tc[r] = (cpu() - t0) / (double)steps;
		t0 = cpu();
		for (long s = 0; s < steps; s++)
			hct_cells_forces(c);
		tm[r] = (cpu() - t0) / (double)steps;
		t0 = cpu();
		for (long s = 0; s < steps; s++)
			hct_ibm_weights(ib, (size_t)n, hct_cells_x(c), hct_cells_y(c));
		tw[r] = (cpu() - t0) / (double)steps;
		t0 = cpu();
		for (long s = 0; s < steps; s++)
			hct_ibm_spread(ib, hct_cells_fx(c), hct_cells_fy(c), Fx, Fy);
		ts[r] = (cpu() - t0) / (double)steps;
		t0 = cpu();
		for (long s = 0; s < steps; s++)
			hct_ibm_fluid_velocity(ib, lb, uv);
		tv[r] = (cpu() - t0) / (double)steps;
		t0 = cpu();
		for (long s = 0; s < steps; s++)
			hct_ibm_interpolate(ib, uv, u, v);
		ti[r] = (cpu() - t0) / (double)steps;
	}
	const double f = hct_median(tf, (size_t)rep), cc = hct_median(tc, (size_t)rep);
	const double m = hct_median(tm, (size_t)rep), w = hct_median(tw, (size_t)rep);
	const double s = hct_median(ts, (size_t)rep), vv = hct_median(tv, (size_t)rep);
	const double in = hct_median(ti, (size_t)rep);
	printf("# bench_cells: %ld cells of R = %g (%ld nodes), %ld-point kernel, %ld x %ld, "
	       "1 thread, %ld steps x %d blocks, CPU time, medians (us per step)\n",
	       N, p.R, M, (long)K, L, W, steps, rep);
	printf("# cells kernel nodes fluid_us coupled_us cells_us cells_over_fluid cells_share "
	       "forces_us weights_us spread_us velocity_us interp_us other_us\n");
	printf("%ld %d %ld %.4g %.4g %.4g %.3g %.3g %.4g %.4g %.4g %.4g %.4g %.4g\n", N, K, n,
	       1e6 * f, 1e6 * cc, 1e6 * (cc - f), (cc - f) / f, (cc - f) / cc, 1e6 * m, 1e6 * w,
	       1e6 * s, 1e6 * vv, 1e6 * in, 1e6 * (cc - f - m - w - s - vv - in));
	hct_ibm_free(ib);
	hct_cells_free(c);
	hct_lbm_free(lb);
	hct_lbm_free(fluid);
	free(uv);
	free(u);
	free(v);
	return 0;
}
