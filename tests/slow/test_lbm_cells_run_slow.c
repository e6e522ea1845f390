/* test_lbm_cells_run_slow.c — physics of the cells through scenes and
 * the run loop (make check-slow): a deformable cell placed off-centre in
 * Poiseuille flow migrates towards the centreline, a nearly round one
 * faster at larger Ca; in the dilute limit
 * (H_t = 0.01, one cell) the sampled red-cell flux is A v_c / L with v_c
 * the cell's own velocity from its displacement, and Q_RBC / Q_0 lies
 * between H_t (a cell at the mean flow speed) and 1.5 H_t (at the
 * centre-line speed).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "core/ini.h"
#include "core/status.h"
#include "lbm/cells.h"
#include "lbm/scene.h"
#include "lbm/sim.h"
#include "../testutil.h"
#include "../lbmtest.h"

static void make_sim(const char *text, struct hct_lbm_scene *sc, struct hct_lbm_sim **sim)
{
	struct hct_ini *ini;
	assert_ok(hct_ini_alloc(&ini));
	assert_ok(hct_ini_read_string(ini, text, "t.scene"));
	assert_ok(hct_lbm_scene_from_ini(ini, "t.scene", sc));
	hct_ini_free(ini);
	assert_ok(hct_lbm_sim_alloc(sim, sc, tmpdir));
}

/* The cell's distance from the centreline after a run of the given
 * strain 2 U_max t / W = 24 (at U_max = 0.01, 48000 steps). */
static double migrate(double ca, double *y0)
{
	char text[512];
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	struct hct_membrane_geom g;
	snprintf(text, sizeof text,
		 "[lattice]\nW = 40\nL = 60\ntau = 1.5\n[drive]\numax = 0.01\n[run]\n"
		 "steps = 48000\n[cells]\nx = 30\ny = 13\nR = 5\n[membrane]\nCa = %g\n", ca);
	make_sim(text, &sc, &sim);
	struct hct_cells *c = hct_lbm_sim_cells(sim);
	hct_cells_geometry(c, 0, &g);
	*y0 = fabs(g.cy - 20.0);
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	hct_cells_geometry(c, 0, &g);
	double d = fabs(g.cy - 20.0);
	assert_true(r.step == sc.run.steps);
	hct_lbm_sim_free(sim);
	return d;
}

static void test_migration(void **state)
{
	(void)state;
	double y0;
	const double d = migrate(2.0, &y0);
	assert_close(y0, 7.0, 1e-9);
	/* It came at least 2.5 lattice units nearer the centre (measured: from
	 * 7 to 3.2 at this strain). */
	if (!(d < y0 - 2.5))
		fail_msg("the cell is %g from the centreline, started at %g", d, y0);
}

/* The distance from the centreline of a cell of reduced area nu2d
 * started 7 below it (W = 40, R = 5) after the strain 2 U_max t / W = 12
 * at U_max = 0.001 (240000 steps; Re = 0.12, and no capillary number of
 * the study is beyond the bending limit at this drive, so every run has
 * the same drive, and only kappa differs). */
static double migrate_slow(double ca, double nu2d)
{
	char text[512];
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	struct hct_membrane_geom g;
	snprintf(text, sizeof text,
		 "[lattice]\nW = 40\nL = 60\ntau = 1.5\n[drive]\numax = 0.001\n[run]\n"
		 "steps = 240000\n[cells]\nx = 30\ny = 13\nR = 5\nnu2d = %g\n[membrane]\n"
		 "Ca = %g\n", nu2d, ca);
	make_sim(text, &sc, &sim);
	assert_false(sc.cells.lowered);
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	assert_int_equal(r.step, 240000);
	hct_cells_geometry(hct_lbm_sim_cells(sim), 0, &g);
	hct_lbm_sim_free(sim);
	return fabs(g.cy - 20.0);
}

/* Faster migration at larger Ca.  A nearly round cell (nu2d = 0.95)
 * deforms as much as Ca lets it, and its lift grows with the deformation:
 * over the same strain (12) it comes nearer the centreline the larger Ca,
 * from 0.09 (almost rigid) to 9.  Measured (the distance covered, from 7):
 * 1.257, 1.438, 1.549 for Ca = 0.09, 0.9, 9; over a strain of 23, 2.02,
 * 2.30, 2.50 and 2.51 at Ca = 90: the effect saturates once the cell
 * takes its flow shape.  Asserted: the order, and at least 15 %
 * more at Ca = 9 than at 0.09.  A healthy cell (nu2d = 0.7) shows no such
 * trend at this resolution: over a strain of 23 it covers 3.61, 3.70,
 * 3.59, 3.19 at Ca = 0.09, 0.9, 9, 90; its deflated rest shape, not Ca,
 * sets its lift, and the most deformable one is slower. */
static void test_migration_ca(void **state)
{
	(void)state;
	const double ca[] = {0.09, 0.9, 9.0};
	double dist[3];
	for (int k = 0; k < 3; k++) {
		dist[k] = 7.0 - migrate_slow(ca[k], 0.95);
		print_message("Ca = %g: %.4f nearer the centreline\n", ca[k], dist[k]);
	}
	assert_true(dist[0] > 0.5);
	if (!(dist[1] > dist[0] && dist[2] > dist[1] && dist[2] > 1.15 * dist[0]))
		fail_msg("migration over strain 12: %g, %g, %g at Ca = 0.09, 0.9, 9", dist[0],
			 dist[1], dist[2]);
}

/* One cell, H_t = 0.01: the mean of the sampled Q_rbc (every step) is
 * A v_c / L with v_c the displacement of the nodes' centroid over the
 * run divided by its duration (the node velocities of the samples are the
 * steps' displacements: they add up to it). */
static void test_dilute(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	make_sim("[lattice]\nW = 40\nL = 196\ntau = 1.5\n[drive]\numax = 0.008\n[run]\n"
		 "steps = 20000\nwarmup = 1\nsample = 1\n[cells]\nht = 0.01\nR = 5\nseed = 3\n"
		 "[membrane]\nCa = 1\n[output]\nprofile = no\n", &sc, &sim);
	struct hct_cells *c = hct_lbm_sim_cells(sim);
	assert_int_equal(hct_cells_count(c), 1);
	const long M = hct_cells_rest(c)->nodes;
	double x0 = 0, x1 = 0;
	for (long i = 0; i < M; i++)
		x0 += hct_cells_x(c)[i] / (double)M;
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	for (long i = 0; i < M; i++)
		x1 += hct_cells_x(c)[i] / (double)M;
	double dx = x1 - x0;
	if (dx < 0)
		dx += 196.0;   /* node 0 crossed the seam: the cell was shifted by L */
	const double vc = dx / 20000.0, A = hct_cells_rest(c)->A0;

	char path[256], line[1024];
	snprintf(path, sizeof path, "%s/series.tsv", tmpdir);
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	double sum = 0, v[11];
	long n = 0;
	while (fgets(line, sizeof line, f))
		if (line[0] != '#') {
			assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf",
						&v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
						&v[7], &v[8], &v[9], &v[10]), 11);
			sum += v[6];
			n++;
		}
	fclose(f);
	assert_int_equal(n, 20000);
	const double qrbc = sum / (double)n;
	/* The area of the cell moves with it within the area guard; it is
	 * kept to 1e-3 by the penalty. */
	assert_rel(qrbc, A * vc / 196.0, 2e-3);
	const double ht = A / (196.0 * 40.0), q0 = r.flux0;
	/* The flow started from rest (its diffusion time W^2/nu is 4800
	 * steps): the mean is a little below the developed one, still more
	 * than H_t times the mean speed of the developed flow at the end. */
	const double ratio = qrbc / (ht * q0);
	if (!(ratio > 0.9 && ratio < 1.5))
		fail_msg("Q_rbc / (H_t Q_0) = %g", ratio);
	hct_lbm_sim_free(sim);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_migration),
		cmocka_unit_test(test_migration_ca),
		cmocka_unit_test(test_dilute),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
