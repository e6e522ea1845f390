/* test_lbm_sim_cells.c — the cells in scenes and in the run loop: every
 * refused [cells], [membrane], [interaction] and shear scene (file, line,
 * key), Ca <-> kappa and the lowered drive, placements refused when the
 * simulation is assembled, a restart bitwise the uninterrupted run (with
 * the same summary), 1 and 2 threads bitwise, a cell at rest that keeps
 * its area and perimeter, a centred cell that stays on the centreline,
 * the membranes' VTK file, the measurements, simple shear (with the
 * walls' stress by their bounce-back links), the momentum budget of two
 * cells in shear step by step, the [run] rel_err stop and no
 * step-to-step alternation of Q_rbc (4- and 2-point kernels; long runs of
 * the 2- and 3-point ones accepted), no statistic from too few samples,
 * and the
 * absent-stage rule for the cells.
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
#include "lbm/checkpoint.h"
#include "lbm/lattice.h"
#include "lbm/scene.h"
#include "lbm/sim.h"
#include "../testutil.h"
#include "../lbmtest.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Lines 1-8: lattice, drive, run. */
#define BASE "[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.004\n[run]\nsteps = 20\n"

static void test_cells_refused(void **state)
{
	(void)state;
	static const struct {
		const char *text, *want;
	} bad[] = {
		{BASE "[cells]\n", "t.scene:9: [cells]: one of count, ht, or the positions x and y "
				   "is required"},
		{BASE "[cells]\ncount = 2\nht = 0.1\n",
		 "t.scene:11: [cells] ht: conflicts with [cells] count at t.scene:10"},
		{BASE "[cells]\ncount = 0\n", "t.scene:10: [cells] count: 0 is outside"},
		{BASE "[cells]\ncount = 10000000\n", "t.scene:10: [cells] count: 10000000 cells of "
						      "radius 6 are H_t = 9.425e+05 of the 30 x 40 "
						      "channel: more than 0.9"},
		{BASE "[cells]\nht = -0.1\n", "t.scene:10: [cells] ht:"},
		{BASE "[cells]\nht = 0.95\n", "t.scene:10: [cells] ht:"},
		{BASE "[cells]\ncount = 1\nR = 1.5\n", "t.scene:11: [cells] R:"},
		{BASE "[cells]\ncount = 1\nR = 20\n", "t.scene:11: [cells] R: cells of radius 20 do "
						     "not fit across the channel of width 30"},
		{BASE "[cells]\ncount = 1\nnu2d = 1.2\n", "t.scene:11: [cells] nu2d:"},
		{BASE "[cells]\ncount = 1\nnodes = 5\n", "t.scene:11: [cells] nodes: nodes = 5: a cell "
							"needs at least 8"},
		{BASE "[cells]\ncount = 1\nnodes = 12\n", "t.scene:11: [cells] nodes: nodes = 12 are "
							 "too few for R = 6"},
		{BASE "[cells]\nx = 10\n", "t.scene:10: [cells] x: a position needs both x and y"},
		{BASE "[cells]\nx = 10,20\ny = 15\n", "t.scene:11: [cells] y: 1 values, [cells] x "
						      "has 2"},
		{BASE "[cells]\nx = 10\ny = 15\nangle = 1,2\n",
		 "t.scene:12: [cells] angle: 2 values, [cells] x has 1"},
		{BASE "[cells]\nx = 10\ny = 31\n", "t.scene:11: [cells] y: cell 0 at y = 31: "
						   "outside the channel"},
		{BASE "[cells]\nx = 1:3:3\ny = 15\n", "t.scene:10: [cells] x: '1:3:3': expected a "
						      "list"},
		{BASE "[cells]\nx = a\ny = 15\n", "t.scene:10: [cells] x:"},
		{BASE "[cells]\ncount = 1\nangle = 3\n", "t.scene:11: [cells] angle: the angles of "
							"cells placed by position need x and y"},
		{BASE "[cells]\ncount = 1\nx = 3\ny = 15\n", "t.scene:11: [cells] x: conflicts with "
							    "[cells] count"},
		{BASE "[cells]\ncount = 1\ncolour = red\n", "t.scene:11: [cells] colour: unknown key"},
		{BASE "[membrane]\nCa = 1\n", "t.scene:9: [membrane]: needs a [cells] section"},
		{BASE "[interaction]\nrange = 1\n", "t.scene:9: [interaction]: needs a [cells] section"},
		{BASE "[cells]\ncount = 1\n[membrane]\nCa = -1\n", "t.scene:12: [membrane] Ca:"},
		{BASE "[cells]\ncount = 1\n[membrane]\nCa = 0\n", "t.scene:12: [membrane] Ca:"},
		{BASE "[cells]\ncount = 1\n[membrane]\nkappa = -0.01\n", "t.scene:12: [membrane] kappa:"},
		{BASE "[cells]\ncount = 1\n[membrane]\nCa = 1\nkappa = 0.01\n",
		 "t.scene:13: [membrane] kappa: conflicts with [membrane] Ca at t.scene:12"},
		{BASE "[cells]\ncount = 1\n[membrane]\nstretching = -2\n",
		 "t.scene:12: [membrane] stretching: '-2': expected 'inextensible' or a stretching "
		 "modulus > 0"},
		{BASE "[cells]\ncount = 1\n[membrane]\nstretching = elastic\n",
		 "t.scene:12: [membrane] stretching: 'elastic'"},
		{BASE "[cells]\ncount = 1\n[membrane]\narea = -1\n", "t.scene:12: [membrane] area:"},
		{BASE "[cells]\ncount = 1\n[membrane]\nkernel = 5\n",
		 "t.scene:12: [membrane] kernel: '5' is not one of 2|3|4"},
		{BASE "[cells]\ncount = 1\n[interaction]\nrange = 0\n", "t.scene:12: [interaction] range:"},
		{BASE "[cells]\ncount = 1\n[interaction]\nstrength = -1\n",
		 "t.scene:12: [interaction] strength:"},
		/* Moduli given beyond the explicit coupling's limits. */
		{BASE "[cells]\ncount = 1\n[membrane]\nkappa = 1\n",
		 "t.scene:12: [membrane] kappa: refused before the run: bending modulus kappa = 1 is "
		 "too stiff"},
		{BASE "[cells]\ncount = 1\n[membrane]\nstretching = 50\n",
		 "t.scene:12: [membrane] stretching: refused before the run: stretching modulus"},
		{BASE "[cells]\ncount = 1\n[membrane]\narea = 500\n",
		 "t.scene:12: [membrane] area: refused before the run: area penalty"},
		{BASE "[cells]\ncount = 1\n[interaction]\nstrength = 100\n",
		 "t.scene:12: [interaction] strength: refused before the run: repulsion strength"},
		/* Simple shear excludes the other drives; Ca needs a shear rate. */
		{"[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\ng = 1e-6\nshear = 1e-4\n[run]\n"
		 "steps = 1\n", "t.scene:7: [drive] shear: conflicts with [drive] g at t.scene:6"},
		{"[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\nshear = -1e-4\n[run]\nsteps = 1\n",
		 "t.scene:6: [drive] shear:"},
		{"[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\nshear = 0.03\n[run]\nsteps = 1\n",
		 "t.scene:6: [drive] shear: gives walls moving at U = gammadot W / 2 = 0.45"},
		{"[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\ng = 0\n[run]\nsteps = 1\n[cells]\n"
		 "count = 1\n", "t.scene: [membrane] Ca: refused before the run: a capillary number "
				"needs a drive with a nonzero shear rate"},
		/* The error test needs samples and cells. */
		{BASE "rel_err = 0.02\n[cells]\ncount = 1\n",
		 "t.scene:9: [run] rel_err: the error test needs [run] sample > 0"},
		{BASE "sample = 5\nrel_err = 0.02\n",
		 "t.scene:10: [run] rel_err: the error test is on the red-cell flux: it needs [cells]"},
		{BASE "sample = 5\nrel_err = -1\n[cells]\ncount = 1\n", "t.scene:10: [run] rel_err:"},
		/* The lowered drive's steps beyond the largest count. */
		{"[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.004\n[run]\n"
		 "steps = 1125899906842000\n[cells]\ncount = 1\n[membrane]\nCa = 0.001\n",
		 "t.scene:8: [run] steps: "},
	};
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		struct hct_lbm_scene sc;
		int st = scene(bad[i].text, &sc);
		if (st == HCT_OK)
			fail_msg("scene %zu accepted; want '%s'", i, bad[i].want);
		if (!strstr(hct_errmsg(), bad[i].want))
			fail_msg("scene %zu: message '%s' lacks '%s'", i, hct_errmsg(), bad[i].want);
		if (strstr(hct_errmsg(), "nan") || strstr(hct_errmsg(), "inf"))
			fail_msg("scene %zu: '%s'", i, hct_errmsg());
	}
	/* The 2- and 3-point kernels on long runs too (once refused beyond
	 * 6000 and 12000 steps, when they pumped the lattice's staggered
	 * modes), also at a lowered drive. */
	struct hct_lbm_scene sc;
	assert_ok(scene("[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.001\n[run]\n"
			"steps = 3000000\n[cells]\ncount = 1\n[membrane]\nkernel = 2\n", &sc));
	assert_ok(scene("[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.001\n[run]\n"
			"steps = 3000000\n[cells]\ncount = 1\n[membrane]\nkernel = 3\n", &sc));
	assert_ok(scene("[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.004\n[run]\n"
			"steps = 2000\n[cells]\ncount = 1\n[membrane]\nCa = 0.05\nkernel = 2\n", &sc));
	assert_true(sc.cells.lowered && sc.run.steps > 6000);
}

/* Placements that cannot be made are found when the simulation is
 * assembled, and named at the key that asked for them. */
static void test_placement_refused(void **state)
{
	(void)state;
	static const struct {
		const char *text, *want;
	} bad[] = {
		{BASE "[cells]\nx = 10,14\ny = 15,15\n",
		 "t.scene:10: [cells] x: cell 1 at (14, 15) overlaps cell 0"},
		{BASE "[cells]\nx = 10\ny = 2\n", "t.scene:10: [cells] x: cell 0 at (10, 2): comes "
						  "within"},
		{BASE "[cells]\nht = 0.8\n", "t.scene:10: [cells] ht: 8 cells (H_t = 0.754) do not "
					     "fit in the 40 x 30 channel"},
		{BASE "[cells]\ncount = 7\n", "t.scene:10: [cells] count: 7 cells"},
	};
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		struct hct_lbm_scene sc;
		struct hct_lbm_sim *sim;
		assert_ok(scene(bad[i].text, &sc));
		int st = hct_lbm_sim_alloc(&sim, &sc, tmpdir);
		assert_null(sim);
		assert_int_equal(st, HCT_EINVAL);
		if (!strstr(hct_errmsg(), bad[i].want))
			fail_msg("scene %zu: message '%s' lacks '%s'", i, hct_errmsg(), bad[i].want);
	}
}

/* Ca given: kappa = eta gammadot R^3 / Ca with gammadot = 2 U_max / W;
 * kappa given: Ca from it; a Ca that asks for too stiff a kappa lowers
 * the drive to the bending limit and raises the step counts. */
static void test_capillary(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	const double eta = 1.0 / 6.0, gd = 2 * 0.004 / 30.0;
	assert_ok(scene(BASE "sample = 7\n[cells]\ncount = 1\nR = 5.3\n[membrane]\nCa = 2.385\n", &sc));
	assert_true(sc.has_cells && sc.cells.ca_given && !sc.cells.lowered);
	assert_rel(sc.cells.p.membrane.kappa, eta * gd * pow(5.3, 3) / 2.385, 1e-14);
	assert_rel(sc.cells.gammadot, gd, 1e-14);
	assert_int_equal(sc.run.steps, 20);

	assert_ok(scene(BASE "[cells]\ncount = 1\n[membrane]\nkappa = 0.00385\n", &sc));
	assert_false(sc.cells.ca_given);
	assert_rel(sc.cells.ca, eta * gd * 216.0 / 0.00385, 1e-14);
	assert_rel(sc.cells.p.membrane.kappa, 0.00385, 0);

	/* Ca = 0.09: the limit kappa <= safety C_b eta gives U_max =
	 * safety C_b Ca W / (2 R^3). */
	assert_ok(scene(BASE "warmup = 3\nsample = 7\n[cells]\ncount = 1\n[membrane]\nCa = 0.09\n",
			&sc));
	const double um = 0.5 * 0.14 * 0.09 * 30.0 / (2.0 * 216.0);
	assert_true(sc.cells.lowered);
	assert_rel(sc.umax, um, 1e-14);
	assert_rel(sc.cells.factor, 0.004 / um, 1e-14);
	assert_rel(sc.lattice.gx, 8 * eta * um / 900.0, 1e-13);
	assert_rel(sc.cells.p.membrane.kappa, 0.5 * 0.14 * eta, 1e-12);
	assert_rel(sc.cells.ca, 0.09, 0);
	assert_int_equal(sc.cells.steps_asked, 20);
	assert_int_equal(sc.run.steps, (long)ceil(20 * sc.cells.factor));
	assert_int_equal(sc.run.warmup, (long)ceil(3 * sc.cells.factor));
	assert_int_equal(sc.run.sample, (long)ceil(7 * sc.cells.factor));
	assert_true(sc.run.sample >= 7 * 0.004 / um - 1e-9);
	assert_ok(hct_cells_check(&sc.cells.p, eta));

	/* Simple shear: the walls at -U and +U, U = gammadot W / 2, the
	 * shear rate of Ca is gammadot. */
	assert_ok(scene("[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\nshear = 2.5e-4\n[run]\n"
			"steps = 1\n[cells]\ncount = 1\n[membrane]\nCa = 1.5\n", &sc));
	assert_true(sc.lattice.gx == 0.0);
	assert_rel(sc.lattice.wall_u[1], 2.5e-4 * 15, 1e-14);
	assert_rel(sc.lattice.wall_u[0], -2.5e-4 * 15, 1e-14);
	assert_rel(sc.cells.gammadot, 2.5e-4, 1e-14);
	assert_rel(sc.cells.p.membrane.kappa, eta * 2.5e-4 * 216 / 1.5, 1e-14);
}

/* The absent-stage rule for the cells: no cells, no coupled step; with
 * them every step is a coupled one. */
static void test_absent_cells(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	assert_ok(scene(BASE, &sc));
	assert_false(sc.has_cells);
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_false(hct_lbm_sim_has_cells(sim));
	assert_null(hct_lbm_sim_cells(sim));
	assert_false(hct_lbm_has_force_field(hct_lbm_sim_lattice(sim)));
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	assert_int_equal(hct_lbm_sim_stats(sim)->cells_steps, 0);
	assert_int_equal(hct_lbm_sim_stats(sim)->kernel_steps, 20);
	hct_lbm_sim_free(sim);

	assert_ok(scene(BASE "[cells]\ncount = 1\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_true(hct_lbm_sim_has_cells(sim));
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	assert_int_equal(hct_lbm_sim_stats(sim)->cells_steps, 20);
	hct_lbm_sim_free(sim);
}

static void run_text(const char *text, struct hct_lbm_sim **sim, struct hct_lbm_result *r,
		     const char *restart)
{
	struct hct_lbm_scene sc;
	assert_ok(scene(text, &sc));
	assert_ok(hct_lbm_sim_alloc(sim, &sc, tmpdir));
	if (restart)
		assert_ok(hct_lbm_sim_restart(*sim, restart));
	assert_ok(hct_lbm_sim_run(*sim, NULL, r));
}

/* The summary row less the timing columns (MLUPS, wall_s). */
static void summary_row(struct hct_lbm_sim *sim, const struct hct_lbm_result *r, char *buf,
			size_t size)
{
	FILE *f = tmpfile();
	char line[4096] = "", last[4096] = "";
	assert_non_null(f);
	assert_ok(hct_lbm_sim_summary(sim, r, f, "test"));
	rewind(f);
	while (fgets(line, sizeof line, f))
		if (line[0] != '#')
			strcpy(last, line);
	fclose(f);
	buf[0] = '\0';
	int k = 0;
	for (char *tok = strtok(last, " \n"); tok; tok = strtok(NULL, " \n"), k++)
		if (k != 12 && k != 13) {
			strncat(buf, tok, size - strlen(buf) - 2);
			strcat(buf, " ");
		}
	assert_true(k == 37);
}

static void assert_same_cells(struct hct_lbm_sim *a, struct hct_lbm_sim *b)
{
	struct hct_cells *ca = hct_lbm_sim_cells(a), *cb = hct_lbm_sim_cells(b);
	size_t n = (size_t)(hct_cells_count(ca) * hct_cells_rest(ca)->nodes);
	assert_memory_equal(hct_cells_x(ca), hct_cells_x(cb), n * sizeof(double));
	assert_memory_equal(hct_cells_y(ca), hct_cells_y(cb), n * sizeof(double));
	assert_memory_equal(hct_lbm_state(hct_lbm_sim_lattice(a)),
			    hct_lbm_state(hct_lbm_sim_lattice(b)),
			    hct_lbm_state_size(hct_lbm_sim_lattice(a)) * sizeof(double));
}

#define RC "[lattice]\nW = 30\nL = 36\ntau = 0.9\n[drive]\numax = 0.01\n[cells]\nht = 0.25\n" \
	   "seed = 11\n[membrane]\nCa = 5\n[output]\n[checkpoint]\nfile = c.ckpt\n[run]\n" \
	   "sample = 10\nsteps = "

/* A run split by a checkpoint (at an odd step) continues bitwise as the
 * uninterrupted one, and reports the same summary. */
static void test_restart_identity(void **state)
{
	(void)state;
	struct hct_lbm_sim *a, *b;
	struct hct_lbm_result ra, rb;
	char path[128], sa[4096], sb[4096];
	snprintf(path, sizeof path, "%s/c.ckpt", tmpdir);
	run_text(RC "37\n", &b, &rb, NULL);
	assert_string_equal(rb.checkpoint, path);
	hct_lbm_sim_free(b);
	run_text(RC "120\n", &b, &rb, path);
	assert_int_equal(rb.steps_run, 83);
	run_text(RC "120\n", &a, &ra, NULL);
	assert_same_cells(a, b);
	summary_row(a, &ra, sa, sizeof sa);
	summary_row(b, &rb, sb, sizeof sb);
	assert_string_equal(sa, sb);
	hct_lbm_sim_free(a);
	hct_lbm_sim_free(b);

	/* A checkpoint with cells does not restart a scene without them, nor
	 * one with other cells, and the reverse. */
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *c;
	assert_ok(scene("[lattice]\nW = 30\nL = 36\ntau = 0.9\n[drive]\numax = 0.01\n[run]\n"
			"steps = 120\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&c, &sc, tmpdir));
	assert_int_equal(hct_lbm_sim_restart(c, path), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "written by a run with cells"));
	hct_lbm_sim_free(c);
	char text[1024];
	snprintf(text, sizeof text, "%s", RC "120\n");
	char *ht = strstr(text, "ht = 0.25");
	memcpy(ht, "ht = 0.15", 9);
	assert_ok(scene(text, &sc));
	assert_ok(hct_lbm_sim_alloc(&c, &sc, tmpdir));
	assert_int_equal(hct_lbm_sim_restart(c, path), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "written for other cells"));
	hct_lbm_sim_free(c);
}

/* The checkpoint holds its scene: a restart refuses any other physics
 * (here the capillary number, the kernel, the placement seed, the sample
 * interval, the repulsion's range), naming the key, and takes a longer
 * run or another stopping rule; a checkpoint of an earlier hct-lbm (no
 * scene) restarts, marked unchecked. */
static void test_restart_scene(void **state)
{
	(void)state;
	struct hct_lbm_sim *a;
	struct hct_lbm_result r;
	struct hct_lbm_scene sc;
	char path[128], text[1024];
	snprintf(path, sizeof path, "%s/c.ckpt", tmpdir);
	run_text(RC "37\n", &a, &r, NULL);
	hct_lbm_sim_free(a);
	static const struct {
		const char *from, *to, *want;
	} refused[] = {
		{"Ca = 5", "Ca = 9", "[membrane] 'Ca = 5' against 'Ca = 9'"},
		{"[membrane]\n", "[membrane]\nkernel = 2\n", "[membrane] 'kernel = 4' against 'kernel = 2'"},
		{"seed = 11", "seed = 12", "[cells] 'seed = 11' against 'seed = 12'"},
		{"sample = 10", "sample = 20", "[run] 'sample = 10' against 'sample = 20'"},
		{"[membrane]\n", "[interaction]\nrange = 1.5\n[membrane]\n", "[interaction] 'range = 1'"},
	};
	for (size_t i = 0; i < sizeof refused / sizeof *refused; i++) {
		char *at;
		snprintf(text, sizeof text, "%s", RC "120\n");
		assert_non_null(at = strstr(text, refused[i].from));
		char rest[1024];
		snprintf(rest, sizeof rest, "%s", at + strlen(refused[i].from));
		snprintf(at, sizeof text - (size_t)(at - text), "%s%s", refused[i].to, rest);
		assert_ok(scene(text, &sc));
		assert_ok(hct_lbm_sim_alloc(&a, &sc, tmpdir));
		assert_int_equal(hct_lbm_sim_restart(a, path), HCT_EINVAL);
		if (!strstr(hct_errmsg(), "written for another scene: ") ||
		    !strstr(hct_errmsg(), refused[i].want))
			fail_msg("case %zu: '%s' lacks '%s'", i, hct_errmsg(), refused[i].want);
		hct_lbm_sim_free(a);
	}
	/* Longer, with another stopping rule: the same run. */
	assert_ok(scene(RC "200\nrel_err = 0.1\ntol = 1e-9\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&a, &sc, tmpdir));
	assert_ok(hct_lbm_sim_restart(a, path));
	assert_false(hct_lbm_sim_stats(a)->restart_unchecked);
	hct_lbm_sim_free(a);
	/* A file without its scene (version 2, as hct-lbm wrote before):
	 * the state and the cells restart, marked unchecked. */
	double *ext;
	size_t n;
	char *st;
	struct hct_lbm_ckpt_meta m;
	assert_ok(scene(RC "120\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&a, &sc, tmpdir));
	assert_ok(hct_lbm_ckpt_read_ext(path, hct_lbm_sim_lattice(a), &m, &ext, &n, &st));
	assert_non_null(st);
	assert_ok(hct_lbm_ckpt_write_ext(path, hct_lbm_sim_lattice(a), &m, ext, n, NULL));
	free(ext);
	free(st);
	hct_lbm_sim_free(a);
	assert_ok(hct_lbm_sim_alloc(&a, &sc, tmpdir));
	assert_ok(hct_lbm_sim_restart(a, path));
	assert_true(hct_lbm_sim_stats(a)->restart_unchecked);
	hct_lbm_sim_free(a);
}

/* One thread and two give the same bits. */
static void test_threads(void **state)
{
	(void)state;
	struct hct_lbm_sim *a, *b;
	struct hct_lbm_result ra, rb;
	char sa[4096], sb[4096];
	run_text(RC "60\nthreads = 1\n", &a, &ra, NULL);
	run_text(RC "60\nthreads = 2\n", &b, &rb, NULL);
	assert_same_cells(a, b);
	summary_row(a, &ra, sa, sizeof sa);
	summary_row(b, &rb, sb, sizeof sb);
	/* The threads column differs; the rest must not. */
	assert_string_equal(sa, sb);
	hct_lbm_sim_free(a);
	hct_lbm_sim_free(b);
}

/* A cell at rest in fluid at rest keeps its area and perimeter and its
 * centroid. */
static void test_rest(void **state)
{
	(void)state;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	struct hct_membrane_geom g;
	run_text("[lattice]\nW = 30\nL = 30\ntau = 1\n[drive]\ng = 0\n[run]\nsteps = 3000\n"
		 "[cells]\nx = 14.6\ny = 15.3\nangle = 20\n[membrane]\nkappa = 0.005\n", &sim, &r,
		 NULL);
	struct hct_cells *c = hct_lbm_sim_cells(sim);
	const struct hct_membrane_rest *rest = hct_cells_rest(c);
	hct_cells_geometry(c, 0, &g);
	assert_rel(g.area, rest->A0, 1e-3);
	assert_rel(g.perimeter, rest->l0 * (double)rest->nodes, 1e-3);
	assert_close(g.cx, 14.6, 1e-2);
	assert_close(g.cy, 15.3, 1e-2);
	hct_lbm_sim_free(sim);
}

/* A cell placed symmetrically on the centreline of Poiseuille flow stays
 * on it (to round-off), and moves downstream at about the flow's speed
 * there; the samples' Q_rbc is A v_c / L with v_c from its centroid's
 * displacement. */
static void test_centreline(void **state)
{
	(void)state;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	struct hct_membrane_geom g0, g;
	struct hct_lbm_scene sc;
	assert_ok(scene("[lattice]\nW = 30\nL = 60\ntau = 1\n[drive]\numax = 0.01\n[run]\n"
			"steps = 1500\nsample = 500\n[cells]\nx = 20\ny = 15\n[membrane]\nCa = 2\n"
			"[output]\nvtk = 1500\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	struct hct_cells *c = hct_lbm_sim_cells(sim);
	hct_cells_geometry(c, 0, &g0);
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	hct_cells_geometry(c, 0, &g);
	assert_close(g.cy, 15.0, 1e-9);
	/* Started from rest, the flow is still developing (nu t / W^2 =
	 * 0.28): the cell moved, but more slowly than U_max. */
	double v = (g.cx - g0.cx) / 1500.0;
	assert_true(v > 0.2 * sc.umax && v < sc.umax);

	/* The membranes' VTK file: counts that agree with the cells. */
	char path[256], line[512];
	snprintf(path, sizeof path, "%s/cells_00001500.vtk", tmpdir);
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	long npts = -1, nlines = -1, size = -1, ncd = -1, rows = 0;
	const long M = hct_cells_rest(c)->nodes;
	int in_points = 0;
	while (fgets(line, sizeof line, f)) {
		if (sscanf(line, "POINTS %ld double", &npts) == 1) {
			in_points = 1;
			continue;
		}
		if (sscanf(line, "LINES %ld %ld", &nlines, &size) == 2) {
			in_points = 0;
			long k, first, idx, last = -1;
			for (long l = 0; l < nlines; l++) {
				assert_int_equal(fscanf(f, "%ld %ld", &k, &first), 2);
				assert_int_equal(k, M + 1);
				for (long i = 1; i < k; i++) {
					assert_int_equal(fscanf(f, "%ld", &idx), 1);
					last = idx;
					assert_true(idx >= 0 && idx < npts);
				}
				assert_int_equal(last, first);   /* closed */
			}
			continue;
		}
		if (sscanf(line, "CELL_DATA %ld", &ncd) == 1)
			continue;
		if (in_points) {
			double x, y, z;
			assert_int_equal(sscanf(line, "%lf %lf %lf", &x, &y, &z), 3);
			rows++;
		}
	}
	fclose(f);
	assert_int_equal(npts, M);
	assert_int_equal(rows, M);
	assert_int_equal(nlines, 1);
	assert_int_equal(size, M + 2);
	assert_int_equal(ncd, 1);
	snprintf(path, sizeof path, "%s/field_00001500.vtk", tmpdir);
	assert_int_equal(access(path, R_OK), 0);
	hct_lbm_sim_free(sim);
}

/* The cell-free layer and the row hematocrit of a known placement, by
 * the profile and series files: a circle (nu2d = 1) of R = 5 at y = 12
 * in W = 30 has e_lo = mean over the columns it covers of the lowest
 * point, and its row fractions sum to its area / L. */
static void test_measurements(void **state)
{
	(void)state;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	run_text("[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.004\n[run]\nsteps = 0\n"
		 "sample = 1\n[cells]\nx = 20\ny = 12\nR = 5\nnu2d = 1\nnodes = 40\n[membrane]\n"
		 "Ca = 1\n[output]\n", &sim, &r, NULL);
	char path[256], line[1024];
	snprintf(path, sizeof path, "%s/series.tsv", tmpdir);
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	double v[11] = {0};
	int rows = 0;
	while (fgets(line, sizeof line, f))
		if (line[0] != '#') {
			assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf",
						&v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
						&v[7], &v[8], &v[9], &v[10]), 11);
			rows++;
		}
	fclose(f);
	assert_int_equal(rows, 1);
	/* The lowest point of a regular 40-gon of area 25 pi over the
	 * columns x = 15.5 .. 24.5: y = 12 - sqrt(rho^2 - (x - 20)^2), rho
	 * its circumradius, up to the polygon's chords (< 0.05). */
	const double rho = sqrt(25 * M_PI / (20 * sin(2 * M_PI / 40)));
	double s = 0;
	int n = 0;
	for (double x = 15.5; x < 20 + rho; x += 1.0, n++)
		s += 12 - sqrt(rho * rho - (x - 20) * (x - 20));
	assert_close(v[9], s / n, 0.05);
	assert_close(v[10], 30 - (24 - s / n), 0.05);
	/* At rest the cell does not move: Q_rbc = 0. */
	assert_true(v[6] == 0.0);
	snprintf(path, sizeof path, "%s/profile.tsv", tmpdir);
	assert_non_null(f = fopen(path, "r"));
	double sum = 0, y, a, b, cc, d, e, h;
	while (fgets(line, sizeof line, f))
		if (line[0] != '#') {
			assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf", &y, &a, &b, &cc, &d,
						&h), 6);
			(void)e;
			assert_true(h >= 0 && h <= 1);
			sum += h;
		}
	fclose(f);
	/* sum over rows of the fraction = area / L, up to the midpoint rule
	 * in y, whose error at the circle's ends is about 1 % here. */
	assert_rel(sum, 25 * M_PI / 40.0, 0.02);
	hct_lbm_sim_free(sim);
}

/* The x-momentum the two walls gave the fluid in the step that ended at
 * the current time t, by the bounce-back links (lattice.h): a population
 * f*_qbar leaving towards a wall comes back as f_q = f*_qbar + 6 w_q c_q.u_w,
 * so the fluid gains c_qx (f_q + f*_qbar) per link.  From the state in the
 * AA layout (populations less w_q): at even t slot q of a wall row holds
 * the reflected f_q, at odd t it holds f*_qbar; over the two diagonal
 * links of a wall node the w_q cancel and the wall terms add to
 * -+ u_w / 3.  Directions: 5 = (1, 1), 6 = (-1, 1), 7 = (-1, -1),
 * 8 = (1, -1). */
static void wall_exchange(struct hct_lbm *lb, double *lo, double *hi)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	const double *h = hct_lbm_state(lb);
	const size_t n = (size_t)(p->nx * p->ny), top = (size_t)((p->ny - 1) * p->nx);
	const double sgn = hct_lbm_time(lb) % 2 == 0 ? -1.0 : 1.0;
	*lo = *hi = 0.0;
	for (size_t x = 0; x < (size_t)p->nx; x++) {
		*lo += 2.0 * (h[5 * n + x] - h[6 * n + x]) + sgn * p->wall_u[0] / 3.0;
		*hi += 2.0 * (h[8 * n + top + x] - h[7 * n + top + x]) + sgn * p->wall_u[1] / 3.0;
	}
}

/* Simple shear: the steady profile between the walls at -U and +U is
 * the line -U + 2 U y / W, which profile.tsv gives as u_exact; with a
 * cell, H_r and eta_app are written as 0 (no net flux). */
static void test_shear(void **state)
{
	(void)state;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	char path[256], line[1024];
	run_text("[lattice]\nW = 16\nL = 4\ntau = 1\n[drive]\nshear = 1.2e-3\n[run]\n"
		 "steps = 20000\n[output]\n", &sim, &r, NULL);
	snprintf(path, sizeof path, "%s/profile.tsv", tmpdir);
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	int rows = 0;
	while (fgets(line, sizeof line, f))
		if (line[0] != '#') {
			double y, u, ue, err;
			assert_int_equal(sscanf(line, "%lf %lf %lf %lf", &y, &u, &ue, &err), 4);
			assert_close(ue, 1.2e-3 * 8 * (2 * y / 16 - 1), 1e-15);
			assert_close(u, ue, 1e-9);
			rows++;
		}
	fclose(f);
	assert_int_equal(rows, 16);
	assert_close(r.obs.flux, 0.0, 1e-12);
	/* The walls' bounce-back links give the fluid the wall shear stress
	 * times L each step, -eta gammadot L at y = 0 (moving at -U) and
	 * +eta gammadot L at y = W: they balance in the steady state. */
	double lo, hi;
	wall_exchange(hct_lbm_sim_lattice(sim), &lo, &hi);
	assert_rel(lo, -(1.0 / 6.0) * 1.2e-3 * 4, 1e-8);
	assert_rel(hi, (1.0 / 6.0) * 1.2e-3 * 4, 1e-8);
	hct_lbm_sim_free(sim);

	run_text("[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\nshear = 2e-4\n[run]\n"
		 "steps = 200\nsample = 10\n[cells]\nx = 20\ny = 15\n[membrane]\nCa = 1\n"
		 "[output]\n", &sim, &r, NULL);
	snprintf(path, sizeof path, "%s/series.tsv", tmpdir);
	assert_non_null(f = fopen(path, "r"));
	rows = 0;
	while (fgets(line, sizeof line, f))
		if (line[0] != '#') {
			double v[11];
			assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf",
						&v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
						&v[7], &v[8], &v[9], &v[10]), 11);
			assert_true(v[7] == 0.0 && v[8] == 0.0);
			rows++;
		}
	fclose(f);
	assert_int_equal(rows, 21);
	hct_lbm_sim_free(sim);
}

/* The raw x-momentum sum_nodes sum_q c_qx f_q: the observed sum of rho u
 * less half the force now in the field (u carries F/2, lattice.h). */
static double raw_momentum(struct hct_lbm *lb, double *field_sum)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	struct hct_lbm_obs o;
	double *fx, *fy, s = 0.0;
	assert_ok(hct_lbm_force_field(lb, &fx, &fy));
	for (long i = 0; i < p->nx * p->ny; i++)
		s += fx[i];
	hct_lbm_observe(lb, &o);
	*field_sum = s;
	return o.momx - 0.5 * (s + p->gx * (double)(p->nx * p->ny));
}

/* Momentum conservation of the closed system in simple shear: two cells
 * sheared into contact (the upper one starts upstream of the lower), far
 * from the walls.  Every coupled step, (1) the node forces (membranes
 * and the repulsion between the cells: internal forces) sum to zero and
 * the force spread into the fluid sums to them; (2) the raw fluid
 * momentum changes by that force plus what the two walls gave through
 * their bounce-back links, and by nothing else.  Tolerances 1e-12 of the
 * magnitudes summed (measured: 2e-15 for the forces, 7e-14 for the
 * budget).  The links' sum is
 * checked against the wall stress in test_shear. */
static void test_momentum_shear(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	assert_ok(scene("[lattice]\nW = 30\nL = 48\ntau = 0.8\n[drive]\nshear = 2e-3\n"
			"[run]\nsteps = 1\n[cells]\nx = 11,31\ny = 17.1,12.8\nR = 5\n"
			"angle = 10,-15\n[membrane]\nCa = 0.7\n[interaction]\nrange = 4\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	struct hct_lbm *lb = hct_lbm_sim_lattice(sim);
	struct hct_cells *c = hct_lbm_sim_cells(sim);
	const long M = hct_cells_rest(c)->nodes, nn = 2 * M;
	double S, P0 = raw_momentum(lb, &S), lo_sum = 0.0, worst_f = 0.0, worst_p = 0.0;
	double dmin = INFINITY;
	for (int k = 0; k < 4000; k++) {
		assert_ok(hct_cells_step(c, lb, 1));
		const double *fx = hct_cells_fx(c);
		double fs = 0.0, fa = 0.0, lo, hi;
		for (long i = 0; i < nn; i++) {
			fs += fx[i];
			fa += fabs(fx[i]);
		}
		const double P1 = raw_momentum(lb, &S);
		wall_exchange(lb, &lo, &hi);
		lo_sum += lo;
		if (fabs(fs) > 1e-12 * fa || fabs(S - fs) > 1e-12 * fa)
			fail_msg("step %d: node forces sum to %g, the field to %g (|F| %g)", k, fs, S,
				 fa);
		const double scale = fabs(P0) + fabs(P1) + fabs(lo) + fabs(hi) + fa;
		const double res = P1 - P0 - S - lo - hi;
		if (fabs(res) > 1e-12 * scale)
			fail_msg("step %d: momentum change %g, force %g + walls %g %g: residual %g", k,
				 P1 - P0, S, lo, hi, res);
		worst_f = fmax(worst_f, fabs(fs) / fa);
		worst_p = fmax(worst_p, fabs(res) / scale);
		P0 = P1;
		/* The closest approach of the two membranes. */
		const double *x = hct_cells_x(c), *y = hct_cells_y(c);
		for (long i = 0; i < M; i += 2)
			for (long j = M; j < nn; j += 2) {
				double dx = fmod(fabs(x[i] - x[j]), 48.0);
				dx = fmin(dx, 48.0 - dx);
				dmin = fmin(dmin, hypot(dx, y[i] - y[j]));
			}
	}
	/* The cells came within the repulsion's range (4), so its pairs
	 * were part of the forces checked. */
	if (!(dmin < 4.0))
		fail_msg("the membranes came no closer than %g", dmin);
	/* The flow starts from rest: the walls drag the fluid their way, the
	 * lower one (at -U) with a negative force. */
	assert_true(lo_sum < 0.0);
	print_message("momentum budget: worst |sum F|/sum|F| %.2g, residual/scale %.2g, "
		      "closest approach %.3g\n", worst_f, worst_p, dmin);
	hct_lbm_sim_free(sim);
}

/* The summary row's values (all 37 columns). */
static void summary_values(struct hct_lbm_sim *sim, const struct hct_lbm_result *r, double *v)
{
	FILE *f = tmpfile();
	char line[4096] = "", last[4096] = "";
	assert_non_null(f);
	assert_ok(hct_lbm_sim_summary(sim, r, f, "test"));
	rewind(f);
	while (fgets(line, sizeof line, f))
		if (line[0] != '#')
			strcpy(last, line);
	fclose(f);
	int k = 0;
	for (char *tok = strtok(last, " \n"); tok && k < 37; tok = strtok(NULL, " \n"), k++)
		v[k] = strtod(tok, NULL);
	assert_int_equal(k, 37);
}

/* The [run] rel_err stop, and no step-to-step alternation.  A rigid-like
 * circle (nu2d = 1) on the centreline, sampled every 7 steps after the
 * flow's start-up (warmup 3000 steps, the diffusion time W^2/(pi^2 nu)
 * is 350).  Its Q_rbc settles by 2e-4 over 2e4 steps and oscillates by
 * 1e-4 as it crosses the lattice: MSER sees the drift and blocking finds
 * no uncorrelated level, but all its samples lie within 1e-2 of each
 * other, so with rel_err = 1e-2 the run stops at the first test on
 * 1024 samples (the fewest the rule stops on; step 3003 + 1023 x 7 =
 * 10164): converged = 1 in the result and the summary,
 * Q_rbc_err <= rel_err Q_rbc.  With rel_err = 1e-9 it runs all its
 * steps, converged = 0; and its series, sampled at odd and even steps in
 * turn, has no alternation: over the last 200 samples (steps 18600 to
 * 20000) |Q_rbc(i) - Q_rbc(i-1)| <= 2e-5 Q_rbc, and the part alternating
 * from sample to sample, (1/200) sum (-1)^i (Q(i) - 2 Q(i-1) + Q(i-2)) / 4,
 * is below 1e-6 Q_rbc (measured 2.5e-10).  The same with the 2-point
 * kernel: alternation 2e-7 (before it was paired, the lattice's
 * staggered modes pumped by the membrane made it 5 % by 20000 steps),
 * but sample-to-sample changes up to 1.2e-4, as its Q_rbc varies 11
 * times more than the 4-point kernel's (7e-4) while the cell crosses the
 * lattice: 2e-4 for it. */
static void test_rel_err_stop(void **state)
{
	(void)state;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	double v[37];
	const char *text = "[lattice]\nW = 24\nL = 40\ntau = 1\n[drive]\numax = 0.005\n[run]\n"
			   "steps = 20000\nwarmup = 3000\nsample = 7\nrel_err = %s\n[cells]\n"
			   "x = 20\ny = 12\nR = 4\nnu2d = 1\n[membrane]\nCa = 1\nkernel = %d\n"
			   "[output]\nprofile = no\n";
	char buf[512];
	snprintf(buf, sizeof buf, text, "0.01", 4);
	run_text(buf, &sim, &r, NULL);
	assert_true(r.converged);
	assert_int_equal(r.step, 3003 + 1023 * 7);
	summary_values(sim, &r, v);
	const double q = v[20], qerr = v[21], samples = v[33];
	assert_true(v[36] == 1.0);
	assert_true(q > 0.0 && qerr > 0.0 && qerr <= 0.01 * q);
	assert_true(samples == 1024.0);
	assert_true(v[7] == (double)r.step);
	print_message("rel_err 0.01: stopped at step %ld, Q_rbc %.6g +- %.3g on %g samples, "
		      "flags %g\n", r.step, q, qerr, samples, v[35]);
	hct_lbm_sim_free(sim);

	for (int kernel = 4; kernel >= 2; kernel -= 2) {
		snprintf(buf, sizeof buf, text, "1e-9", kernel);
		run_text(buf, &sim, &r, NULL);
		assert_false(r.converged);
		assert_int_equal(r.step, 20000);
		summary_values(sim, &r, v);
		assert_true(v[36] == 0.0);
		assert_true(v[21] > 1e-9 * v[20]);
		char path[256], line[1024];
		snprintf(path, sizeof path, "%s/series.tsv", tmpdir);
		FILE *f = fopen(path, "r");
		assert_non_null(f);
		static double qs[4096];
		long n = 0;
		while (fgets(line, sizeof line, f))
			if (line[0] != '#') {
				double w[7];
				assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf %lf", &w[0], &w[1],
							&w[2], &w[3], &w[4], &w[5], &w[6]), 7);
				assert_true(n < 4096);
				qs[n++] = w[6];
			}
		fclose(f);
		assert_int_equal(n, (20000 - 3003) / 7 + 1);
		double worst = 0.0, alt = 0.0;
		for (long i = n - 200; i < n; i++) {
			worst = fmax(worst, fabs(qs[i] - qs[i - 1]) / qs[i]);
			alt += (i % 2 ? 1.0 : -1.0) * (qs[i] - 2.0 * qs[i - 1] + qs[i - 2]) / 800.0;
		}
		alt = fabs(alt) / qs[n - 1];
		print_message("%d-point kernel, last 200 samples: sample-to-sample change of Q_rbc "
			      "%.3g, alternating part %.3g\n", kernel, worst, alt);
		assert_true(worst <= (kernel == 4 ? 2e-5 : 2e-4));
		assert_true(alt <= 1e-6);
		hct_lbm_sim_free(sim);
	}
}

/* No statistic from too few samples, and no ratio over a flux that is
 * not there.  healthy.scene cut to 309 steps (its sample interval is
 * 500) samples only t = 0, where the channel started from rest has
 * Q_T = 1e-20 of round-off: eta_app was Q_0/Q_T = 1e19 +- 1e19.  Now the
 * series row has H_r = eta_app = 0 there, and the summary has every mean
 * and error of the cells 0, blocks and warmup_samples 0, flags 1 (too
 * few samples); with no sample at all the same.  A run without a drive
 * (g = 0, kappa given) with 41 samples, enough for the analysis, has
 * flags 8 (no flow) and H_r = eta_app = 0.  No NaN nor infinity in any
 * column. */
static void test_too_few_samples(void **state)
{
	(void)state;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	double v[37];
	const char *base = "[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\n%s\n[run]\nsteps = %s\n"
			   "sample = %s\n[cells]\nx = 20\ny = 15\n[membrane]\n%s\n[output]\n";
	char buf[512];
	snprintf(buf, sizeof buf, base, "umax = 0.004", "309", "500", "Ca = 0.9");
	run_text(buf, &sim, &r, NULL);
	summary_values(sim, &r, v);
	for (int k = 0; k < 37; k++)
		assert_true(isfinite(v[k]));
	for (int k = 20; k <= 31; k++)      /* Q_rbc .. eta_app_err */
		assert_true(v[k] == 0.0);
	assert_true(v[32] == 0.0 && v[33] == 1.0 && v[34] == 0.0);
	assert_true(v[35] == 1.0);
	assert_true(v[8] > 0.0);            /* the flux at the end is there */
	char path[256], line[1024];
	snprintf(path, sizeof path, "%s/series.tsv", tmpdir);
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	double w[11];
	int rows = 0;
	while (fgets(line, sizeof line, f))
		if (line[0] != '#') {
			assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf",
						&w[0], &w[1], &w[2], &w[3], &w[4], &w[5], &w[6],
						&w[7], &w[8], &w[9], &w[10]), 11);
			rows++;
		}
	fclose(f);
	assert_int_equal(rows, 1);
	assert_true(w[0] == 0.0 && fabs(w[1]) < 1e-15);
	assert_true(w[7] == 0.0 && w[8] == 0.0);   /* H_r, eta_app at t = 0 */
	hct_lbm_sim_free(sim);

	snprintf(buf, sizeof buf, base, "umax = 0.004", "40", "0", "Ca = 0.9");
	run_text(buf, &sim, &r, NULL);
	summary_values(sim, &r, v);
	assert_true(v[33] == 0.0 && v[35] == 1.0 && v[20] == 0.0 && v[31] == 0.0);
	hct_lbm_sim_free(sim);

	snprintf(buf, sizeof buf, base, "g = 0", "40", "1", "kappa = 0.005");
	run_text(buf, &sim, &r, NULL);
	summary_values(sim, &r, v);
	for (int k = 0; k < 37; k++)
		assert_true(isfinite(v[k]));
	assert_true(v[33] == 41.0);
	assert_true(((unsigned)v[35] & 8u) && !((unsigned)v[35] & 1u));
	assert_true(v[22] == 0.0 && v[23] == 0.0 && v[30] == 0.0 && v[31] == 0.0);
	assert_true(v[24] > 10.0);          /* e is measured all the same */
	hct_lbm_sim_free(sim);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_cells_refused),
		cmocka_unit_test(test_placement_refused),
		cmocka_unit_test(test_capillary),
		cmocka_unit_test(test_absent_cells),
		cmocka_unit_test(test_restart_identity),
		cmocka_unit_test(test_restart_scene),
		cmocka_unit_test(test_threads),
		cmocka_unit_test(test_rest),
		cmocka_unit_test(test_centreline),
		cmocka_unit_test(test_measurements),
		cmocka_unit_test(test_shear),
		cmocka_unit_test(test_momentum_shear),
		cmocka_unit_test(test_rel_err_stop),
		cmocka_unit_test(test_too_few_samples),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
