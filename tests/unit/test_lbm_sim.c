/* test_lbm_sim.c — scenes, stages, checkpoints and guards of the channel
 * simulation: every refused scene, the absent-stage rule (a fluid-only
 * scene is the bare kernel), restart identity, damaged checkpoints, the
 * stop request, the stability guards and the steady-state stop.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/ini.h"
#include "core/status.h"
#include "lbm/checkpoint.h"
#include "lbm/lattice.h"
#include "lbm/scene.h"
#include "lbm/sim.h"
#include "../testutil.h"
#include "../lbmtest.h"

#define X16 "xxxxxxxxxxxxxxxx"
#define X256 X16 X16 X16 X16 X16 X16 X16 X16 X16 X16 X16 X16 X16 X16 X16 X16
#define LONGNAME X256 X256 X256 X256
#define BASE "[lattice]\nW = 12\nL = 10\ntau = 0.8765\n[drive]\numax = 0.00432\n"

static void test_scene_values(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	assert_ok(scene(BASE "[run]\nsteps = 100\n", &sc));
	assert_int_equal(sc.lattice.ny, 12);
	assert_int_equal(sc.lattice.nx, 10);
	assert_int_equal(sc.lattice.collision, HCT_LBM_TRT);
	assert_true(sc.lattice.magic == 3.0 / 16.0);
	assert_false(sc.has_output);
	assert_false(sc.has_checkpoint);
	assert_rel(sc.umax, 0.00432, 1e-14);
	assert_rel(sc.lattice.gx, 8 * sc.nu * 0.00432 / 144.0, 1e-14);
	assert_rel(sc.mach, 0.00432 * sqrt(3.0), 1e-14);
	assert_rel(sc.reynolds, 0.00432 * 12 / sc.nu, 1e-14);
	assert_ok(scene("[lattice]\nW = 20\nL = 3\ntau = 1.25\ncollision = bgk\n"
			"[drive]\nreynolds = 0.37\n[run]\nsteps = 5\nsample = 5\ntol = 1e-9\n"
			"warmup = 10\ncheck = 7\numax_stop = 0.2\nmass_tol = 1e-9\n"
			"unsafe = yes\nthreads = 1\n[output]\nvtk = 5\nseries = no\n"
			"profile = no\n[checkpoint]\nevery = 3\nseconds = 1.5\nfinal = no\n"
			"file = x.ckpt\n", &sc));
	assert_int_equal(sc.lattice.collision, HCT_LBM_BGK);
	assert_rel(sc.reynolds, 0.37, 1e-14);
	assert_true(sc.run.unsafe && sc.run.threads == 1 && sc.run.check == 7);
	assert_true(sc.has_output && sc.output.vtk == 5 && !sc.output.series);
	assert_true(sc.has_checkpoint && sc.checkpoint.every == 3 && !sc.checkpoint.final);
	assert_string_equal(sc.checkpoint.file, "x.ckpt");
	assert_ok(scene("[lattice]\nW = 8\nL = 3\ntau = 1\n[drive]\ng = 2.385e-6\n"
			"[run]\nsteps = 1\n", &sc));
	assert_true(sc.lattice.gx == 2.385e-6);
}

/* Every refused scene: the message names the file, and the line and key
 * when there is one. */
static void test_scene_refused(void **state)
{
	(void)state;
	static const struct {
		const char *text, *want;
	} bad[] = {
		{BASE "[run]\nsteps = 1\n[cell]\n", "t.scene:9: [cell]: unknown section"},
		{BASE "[run]\nsteps = 1\nstep = 3\n", "t.scene:9: [run] step: unknown key"},
		{BASE "[run]\nsteps = 1\nsteps = 2\n", "t.scene:9: [run] steps: duplicate key"},
		{BASE "[run]\nsteps = 1x\n", "t.scene:8: [run] steps:"},
		{"[lattice]\nW = 12\nL = 10\ntau = 0.5\n[drive]\ng = 1e-6\n[run]\nsteps = 1\n",
		 "t.scene:4: [lattice] tau:"},
		{"[lattice]\nW = 12\nL = 10\ntau = 0.4\n[drive]\ng = 1e-6\n[run]\nsteps = 1\n",
		 "t.scene:4: [lattice] tau:"},
		{"[lattice]\nW = 0\nL = 10\ntau = 1\n[drive]\ng = 1e-6\n[run]\nsteps = 1\n",
		 "t.scene:2: [lattice] W:"},
		{"[lattice]\nL = 10\ntau = 1\n[drive]\ng = 1e-6\n[run]\nsteps = 1\n",
		 "t.scene:1: [lattice] W: missing required key"},
		{BASE "[run]\nsample = 3\n", "t.scene:7: [run] steps: missing required key"},
		{BASE, "t.scene: [run]: missing required section"},
		{"[drive]\ng = 1\n[run]\nsteps = 1\n", "[lattice]: missing required section"},
		{"[lattice]\nW = 8\nL = 3\ntau = 1\n[run]\nsteps = 1\n", "[drive]: missing"},
		{"[lattice]\nW = 8\nL = 3\ntau = 1\n[drive]\n[run]\nsteps = 1\n",
		 "t.scene:5: [drive]: one of g, umax, reynolds, shear is required"},
		{BASE "g = 1e-6\n[run]\nsteps = 1\n",
		 "t.scene:6: [drive] umax: conflicts with [drive] g at t.scene:7"},
		{"[lattice]\nW = 8\nL = 3\ntau = 1\n[drive]\numax = -0.01\n[run]\nsteps = 1\n",
		 "t.scene:6: [drive] umax:"},
		{"[lattice]\nW = 8\nL = 3\ntau = 1\ncollision = mrt\n[drive]\ng = 1\n[run]\nsteps = 1\n",
		 "t.scene:5: [lattice] collision: 'mrt' is not one of trt|bgk"},
		{BASE "[run]\nsteps = 1\ntol = 1e-6\n",
		 "t.scene:9: [run] tol: the steady-state test needs [run] sample > 0"},
		/* Values each in range whose combination is not. */
		{"[lattice]\nW = 12\nL = 10\ntau = 1e308\n[drive]\numax = 0.004\n[run]\nsteps = 1\n",
		 "t.scene:6: [drive] umax: gives a body force g = 8 nu U_max / W^2 beyond the range "
		 "of a double (with [lattice] tau = 1e+308 at t.scene:4, W = 12)"},
		{"[lattice]\nW = 12\nL = 10\ntau = 1e300\n[drive]\nreynolds = 1e300\n[run]\nsteps = 1\n",
		 "t.scene:6: [drive] reynolds: gives a body force"},
		{"[lattice]\nW = 12\nL = 10\ntau = 0.9\n[drive]\ng = 1e308\n[run]\nsteps = 1\n",
		 "t.scene:6: [drive] g: gives a centre-line velocity U_max"},
		{"[lattice]\nW = 65536\nL = 65537\ntau = 1\n[drive]\ng = 1e-9\n[run]\nsteps = 1\n",
		 "t.scene:3: [lattice] L: W x L = 65536 x 65537 = 4.295e+09 nodes: more than the "
		 "largest lattice, 2^32"},
		{"[lattice]\nW = 65536\nL = 65536\ntau = 1\n[drive]\ng = 1e-9\n[run]\n"
		 "steps = 2097153\n", "t.scene:8: [run] steps: 2097153 steps of the 65536 x 65536 "
		 "lattice are 9007203549708288 node updates, more than the largest run, 2^53"},
		{BASE "[run]\nsteps = 1125899906842625\n", "t.scene:8: [run] steps: "},
		{BASE "[run]\nsteps = 1\nunsafe = maybe\n", "t.scene:9: [run] unsafe:"},
		{BASE "[run]\nsteps = 1\n[output]\nvtk = -1\n", "t.scene:10: [output] vtk:"},
		{BASE "[run]\nsteps = 1\n[checkpoint]\nseconds = nan\n", "t.scene:10: [checkpoint] seconds:"},
		{BASE "[run]\nsteps = 1\n[output]\nvtk = 2\nvtk = 3\n", "duplicate key"},
		{BASE "[run]\nsteps = 1\n[lattice]\n", "duplicate section"},
		{BASE "[run]\nsteps = 1\n[output]\nfile = x\n", "t.scene:10: [output] file: unknown key"},
		{BASE "[run]\nsteps = 1\n[checkpoint]\nfile = " LONGNAME "\n",
		 "t.scene:10: [checkpoint] file: name longer than 1023 bytes"},
	};
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		struct hct_lbm_scene sc;
		int st = scene(bad[i].text, &sc);
		if (st == HCT_OK)
			fail_msg("scene %zu accepted; want '%s'", i, bad[i].want);
		if (!strstr(hct_errmsg(), bad[i].want))
			fail_msg("scene %zu: message '%s' lacks '%s'", i, hct_errmsg(), bad[i].want);
	}
}

/* Mach > 0.1 and Re > 1 are refused before the run, with the numbers,
 * unless the scene forces them. */
static void test_scene_guards(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	assert_ok(scene("[lattice]\nW = 8\nL = 3\ntau = 2\n[drive]\numax = 0.06\n"
			"[run]\nsteps = 1\n", &sc));
	assert_int_equal(hct_lbm_scene_check(&sc), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "Mach number U_max/c_s = 0.1039"));
	sc.run.unsafe = true;
	assert_ok(hct_lbm_scene_check(&sc));
	assert_ok(scene("[lattice]\nW = 40\nL = 3\ntau = 0.6\n[drive]\numax = 0.01\n"
			"[run]\nsteps = 1\n", &sc));
	assert_int_equal(hct_lbm_scene_check(&sc), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "Reynolds number U_max W/nu = 12"));
	assert_ok(scene("[lattice]\nW = 40\nL = 3\ntau = 0.6\n[drive]\numax = 0.01\n"
			"[run]\nsteps = 1\nunsafe = yes\n", &sc));
	assert_ok(hct_lbm_scene_check(&sc));
	assert_ok(scene(BASE "[run]\nsteps = 1\n", &sc));
	assert_ok(hct_lbm_scene_check(&sc));
	/* With cells the limit is the cells' Reynolds number: a wide channel
	 * at U_max W/nu = 2.1 passes (gammadot R^2/nu = 0.0194), a fast drive
	 * on big cells does not, whatever U_max W/nu is; and tau must be
	 * where the cells' stability limits were measured. */
	const char *cells = "[run]\nsteps = 1\n[cells]\ncount = 1\nR = 6\n"
			    "[membrane]\nkappa = 0.001\n";
	char buf[512];
	snprintf(buf, sizeof buf, "[lattice]\nW = 89\nL = 60\ntau = 2\n[drive]\n"
		 "umax = 0.012\n%s", cells);
	assert_ok(scene(buf, &sc));
	assert_true(sc.reynolds > 2.0);
	assert_ok(hct_lbm_scene_check(&sc));
	const double taus[] = {0.5999, 2.0001, 2.5};
	for (int k = 0; k < 3; k++) {
		snprintf(buf, sizeof buf, "[lattice]\nW = 89\nL = 60\ntau = %.10g\n[drive]\n"
			 "umax = 0.001\n%s", taus[k], cells);
		assert_ok(scene(buf, &sc));
		assert_int_equal(hct_lbm_scene_check(&sc), HCT_EDOMAIN);
		assert_non_null(strstr(hct_errmsg(), "with cells: the stability limits of the "
					"membrane and the repulsion hold for tau in [0.6, 2]"));
		sc.run.unsafe = true;
		assert_ok(hct_lbm_scene_check(&sc));
	}
	snprintf(buf, sizeof buf, "[lattice]\nW = 20\nL = 20\ntau = 0.6\n[drive]\n"
		 "umax = 0.005\n%s", cells);
	assert_ok(scene(buf, &sc));
	assert_true(sc.reynolds < 4.0);
	assert_int_equal(hct_lbm_scene_check(&sc), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "cell Reynolds number gammadot R^2/nu = 0.54 > 0.1"));
	sc.run.unsafe = true;
	assert_ok(hct_lbm_scene_check(&sc));
}

/* The absent-stage rule: a fluid-only scene allocates no output, VTK or
 * checkpoint stage, calls the kernel once per guard interval and does no
 * other work, and its state is bitwise that of the bare lattice stepped
 * as many times.  The same scene with the stages does the extra work. */
static void test_bare_kernel(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	assert_ok(scene(BASE "[run]\nsteps = 5000\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_false(hct_lbm_sim_has_output(sim));
	assert_false(hct_lbm_sim_has_vtk(sim));
	assert_false(hct_lbm_sim_has_checkpoint(sim));
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	const struct hct_lbm_sim_stats *s = hct_lbm_sim_stats(sim);
	assert_int_equal(s->kernel_steps, 5000);
	assert_int_equal(s->kernel_calls, 5);   /* steps / check */
	assert_int_equal(s->observations, 6);   /* the guards: start + 5 */
	assert_int_equal(s->series_rows + s->vtk_files + s->checkpoints, 0);
	assert_int_equal(r.step, 5000);
	assert_string_equal(r.checkpoint, "");

	struct hct_lbm *lb;
	assert_ok(hct_lbm_alloc(&lb, &sc.lattice));
	hct_lbm_step(lb, 5000);
	assert_memory_equal(hct_lbm_state(lb), hct_lbm_state(hct_lbm_sim_lattice(sim)),
			    hct_lbm_state_size(lb) * sizeof(double));
	hct_lbm_free(lb);
	hct_lbm_sim_free(sim);

	assert_ok(scene(BASE "[run]\nsteps = 5000\nsample = 100\n[output]\nvtk = 2500\n"
			"[checkpoint]\nevery = 1000\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_true(hct_lbm_sim_has_output(sim) && hct_lbm_sim_has_vtk(sim) &&
		    hct_lbm_sim_has_checkpoint(sim));
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	s = hct_lbm_sim_stats(sim);
	assert_int_equal(s->kernel_calls, 50);
	assert_int_equal(s->series_rows, 51);
	assert_int_equal(s->vtk_files, 3);
	assert_int_equal(s->checkpoints, 6);    /* five periodic and the final */
	hct_lbm_sim_free(sim);
}

static void run_scene(const char *text, struct hct_lbm_sim **sim, struct hct_lbm_result *r,
		      const char *restart)
{
	struct hct_lbm_scene sc;
	assert_ok(scene(text, &sc));
	assert_ok(hct_lbm_sim_alloc(sim, &sc, tmpdir));
	if (restart)
		assert_ok(hct_lbm_sim_restart(*sim, restart));
	assert_ok(hct_lbm_sim_run(*sim, NULL, r));
}

#define RS "[lattice]\nW = 14\nL = 9\ntau = 0.77\n[drive]\numax = 0.01\n[output]\n" \
	   "[checkpoint]\nfile = r.ckpt\n[run]\nsample = 20\ntol = 1e-300\nsteps = "

/* A run split by a checkpoint continues bitwise like the unsplit run,
 * also in the series state of the steady-state test. */
static void test_restart_identity(void **state)
{
	(void)state;
	/* Split at an even and at an odd step: the in-place state is laid out
	 * differently at the two parities. */
	static const char *const split[] = {"250\n", "137\n"};
	static const long rest[] = {150, 263};
	struct hct_lbm_sim *a, *b;
	struct hct_lbm_result ra, rb;
	char path[128];
	snprintf(path, sizeof path, "%s/r.ckpt", tmpdir);
	for (int k = 0; k < 2; k++) {
		char text[512];
		snprintf(text, sizeof text, "%s%s", RS, split[k]);
		run_scene(text, &b, &rb, NULL);
		assert_string_equal(rb.checkpoint, path);
		hct_lbm_sim_free(b);
		run_scene(RS "400\n", &b, &rb, path);
		assert_int_equal(rb.steps_run, rest[k]);
		run_scene(RS "400\n", &a, &ra, NULL);
		assert_int_equal(ra.step, rb.step);
		assert_memory_equal(hct_lbm_state(hct_lbm_sim_lattice(a)),
				    hct_lbm_state(hct_lbm_sim_lattice(b)),
				    hct_lbm_state_size(hct_lbm_sim_lattice(a)) * sizeof(double));
		assert_true(ra.obs.flux == rb.obs.flux && ra.mass_drift == rb.mass_drift);
		hct_lbm_sim_free(a);
		hct_lbm_sim_free(b);
	}
}

static void write_bytes(const char *path, const unsigned char *b, size_t n)
{
	FILE *f = fopen(path, "wb");
	assert_non_null(f);
	assert_int_equal(fwrite(b, 1, n, f), n);
	assert_int_equal(fclose(f), 0);
}

/* Truncated, corrupted, foreign and mismatched checkpoints are refused
 * with a message, and the lattice is left as it was. */
static void test_checkpoint_refused(void **state)
{
	(void)state;
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb, *other;
	struct hct_lbm_ckpt_meta m = {0.5, 0.25, 30}, m2;
	char path[128], bad[128];
	p.nx = 7;
	p.ny = 5;
	p.tau = 0.93;
	p.gx = 1.5e-5;
	snprintf(path, sizeof path, "%s/c.ckpt", tmpdir);
	snprintf(bad, sizeof bad, "%s/bad.ckpt", tmpdir);
	assert_ok(hct_lbm_alloc(&lb, &p));
	hct_lbm_step(lb, 37);
	assert_ok(hct_lbm_ckpt_write(path, lb, &m));

	FILE *f = fopen(path, "rb");
	assert_non_null(f);
	unsigned char buf[8192];
	size_t n = fread(buf, 1, sizeof buf, f);
	fclose(f);
	assert_int_equal(n, 128 + 9 * 35 * 8);
	/* The stored checksum is the exported one of the bytes after it; a
	 * flipped bit changes it. */
	uint64_t stored;
	memcpy(&stored, buf + 32, 8);
	assert_true(stored == hct_lbm_ckpt_checksum(buf + 40, n - 40));
	buf[777] ^= 4;
	assert_true(stored != hct_lbm_ckpt_checksum(buf + 40, n - 40));
	buf[777] ^= 4;

	assert_ok(hct_lbm_alloc(&other, &p));
	size_t bytes = hct_lbm_state_size(other) * sizeof(double);
	double *before = malloc(bytes);
	assert_non_null(before);
	memcpy(before, hct_lbm_state(other), bytes);

	static const struct {
		long at;          /* byte to flip, or -1 to truncate */
		size_t len;
		const char *want;
	} cases[] = {
		{-1, 30, "shorter than its header"},
		{-1, 2000, "truncated or damaged"},
		{1500, 0, "checksum mismatch"},
		{60, 0, "checksum mismatch"},
		{0, 0, "bad magic"},
		{8, 0, "checkpoint version"},
		{12, 0, "other byte order"},
	};
	for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
		unsigned char c[8192];
		size_t len = n;
		memcpy(c, buf, n);
		if (cases[i].at < 0)
			len = cases[i].len;
		else
			c[cases[i].at] ^= 0x10;
		write_bytes(bad, c, len);
		int st = hct_lbm_ckpt_read(bad, other, &m2);
		if (st == HCT_OK)
			fail_msg("case %zu accepted", i);
		if (!strstr(hct_errmsg(), cases[i].want))
			fail_msg("case %zu: '%s' lacks '%s'", i, hct_errmsg(), cases[i].want);
		assert_memory_equal(before, hct_lbm_state(other), bytes);
		assert_int_equal(hct_lbm_time(other), 0);
	}
	snprintf(bad, sizeof bad, "%s/none.ckpt", tmpdir);
	assert_int_equal(hct_lbm_ckpt_read(bad, other, &m2), HCT_EIO);
	hct_lbm_free(other);

	/* Another lattice size, another tau. */
	p.nx = 8;
	assert_ok(hct_lbm_alloc(&other, &p));
	assert_int_equal(hct_lbm_ckpt_read(path, other, &m2), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "lattice 7 x 5"));
	hct_lbm_free(other);
	p.nx = 7;
	p.tau = 0.94;
	assert_ok(hct_lbm_alloc(&other, &p));
	assert_int_equal(hct_lbm_ckpt_read(path, other, &m2), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "another tau"));
	hct_lbm_free(other);

	/* And the good file reads back exactly. */
	p.tau = 0.93;
	assert_ok(hct_lbm_alloc(&other, &p));
	assert_ok(hct_lbm_ckpt_read(path, other, &m2));
	assert_int_equal(hct_lbm_time(other), 37);
	assert_true(m2.dmass0 == 0.5 && m2.flux_prev == 0.25 && m2.sample_prev == 30);
	assert_memory_equal(hct_lbm_state(lb), hct_lbm_state(other), bytes);
	hct_lbm_free(other);
	hct_lbm_free(lb);
	free(before);
	/* No temporary file is left behind. */
	snprintf(bad, sizeof bad, "ls %s | grep -q tmp", tmpdir);
	assert_int_not_equal(system(bad), 0);
}

/* Version 3 carries a scene text: written and read back with the state;
 * its length, padding and bytes are checked (the checksum covers them);
 * a version-2 file (an extension, no text) still reads, with none. */
static void test_checkpoint_scene(void **state)
{
	(void)state;
	struct hct_lbm_params p = hct_lbm_params_default();
	struct hct_lbm *lb, *other;
	struct hct_lbm_ckpt_meta m = {0.5, 0.25, 10}, m2;
	const double ext[3] = {1.0, 2.0, 3.0};
	const char *text = "[lattice]\nW = 5\n[cells]\nR = 4\n";  /* 29 bytes */
	char path[128], bad[128], *got;
	double *e;
	size_t ne;
	p.nx = 7;
	p.ny = 5;
	snprintf(path, sizeof path, "%s/s.ckpt", tmpdir);
	snprintf(bad, sizeof bad, "%s/sbad.ckpt", tmpdir);
	assert_ok(hct_lbm_alloc(&lb, &p));
	assert_ok(hct_lbm_alloc(&other, &p));
	hct_lbm_step(lb, 11);
	assert_ok(hct_lbm_ckpt_write_ext(path, lb, &m, ext, 3, text));
	FILE *f = fopen(path, "rb");
	assert_non_null(f);
	unsigned char buf[8192];
	size_t n = fread(buf, 1, sizeof buf, f);
	fclose(f);
	/* 128 + 8 + 29 padded to 32: a header of 168 bytes, then 9 x 35
	 * populations and the 3 doubles. */
	assert_int_equal(n, 168 + 9 * 35 * 8 + 24);
	uint32_t version;
	memcpy(&version, buf + 8, 4);
	assert_int_equal(version, 3);
	assert_ok(hct_lbm_ckpt_read_ext(path, other, &m2, &e, &ne, &got));
	assert_string_equal(got, text);
	assert_int_equal(ne, 3);
	assert_true(e[0] == 1.0 && e[2] == 3.0 && hct_lbm_time(other) == 11);
	free(got);
	free(e);
	/* Without an extension: version 3 all the same. */
	assert_ok(hct_lbm_ckpt_write_ext(path, lb, &m, NULL, 0, text));
	assert_ok(hct_lbm_ckpt_read_ext(path, other, &m2, &e, &ne, &got));
	assert_true(e == NULL && ne == 0);
	assert_string_equal(got, text);
	free(got);
	/* Damage: a text byte, the padding (the checksum mended, so that the
	 * check that names it answers), a NUL in the text, a length that
	 * does not fit the header. */
	static const struct {
		size_t at;
		unsigned char set;
		bool mend;
		const char *want;
	} cases[] = {
		{140, 'X', false, "checksum mismatch"},
		{166, 1, true, "padding is not zero"},
		{140, 0, true, "holds a NUL byte"},
		{128, 200, true, "a scene text of 200 bytes in a header of 168"},
	};
	for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
		unsigned char c[8192];
		memcpy(c, buf, n);
		c[cases[i].at] = cases[i].set;
		if (cases[i].mend) {
			uint64_t h = hct_lbm_ckpt_checksum(c + 40, n - 40);
			memcpy(c + 32, &h, 8);
		}
		write_bytes(bad, c, n);
		int st = hct_lbm_ckpt_read_ext(bad, other, &m2, &e, &ne, &got);
		if (st == HCT_OK)
			fail_msg("case %zu accepted", i);
		if (!strstr(hct_errmsg(), cases[i].want))
			fail_msg("case %zu: '%s' lacks '%s'", i, hct_errmsg(), cases[i].want);
		assert_null(got);
	}
	/* A version-2 file: no text. */
	assert_ok(hct_lbm_ckpt_write_ext(path, lb, &m, ext, 3, NULL));
	assert_ok(hct_lbm_ckpt_read_ext(path, other, &m2, &e, &ne, &got));
	assert_null(got);
	assert_int_equal(ne, 3);
	free(e);
	hct_lbm_free(other);
	hct_lbm_free(lb);
}

/* A stop request (what the tool's SIGTERM handler sets) ends the run at
 * the next block with a checkpoint that restarts. */
static void test_stop_request(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	volatile sig_atomic_t flag = SIGTERM;
	struct hct_lbm_hooks hooks = {&flag, NULL, NULL, 1.0};
	assert_ok(scene(RS "100000000\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_int_equal(hct_lbm_sim_run(sim, &hooks, &r), HCT_EINTR);
	assert_non_null(strstr(hct_errmsg(), "interrupted at step"));
	assert_non_null(strstr(hct_errmsg(), "r.ckpt"));
	assert_int_equal(r.signal, SIGTERM);
	assert_true(r.step > 0 && r.step < 100000000);
	long at = r.step;
	hct_lbm_sim_free(sim);
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_ok(hct_lbm_sim_restart(sim, r.checkpoint));
	assert_int_equal(hct_lbm_time(hct_lbm_sim_lattice(sim)), at);
	hct_lbm_sim_free(sim);

	/* Without [checkpoint] the message says nothing was saved. */
	assert_ok(scene(BASE "[run]\nsteps = 100000000\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_int_equal(hct_lbm_sim_run(sim, &hooks, &r), HCT_EINTR);
	assert_non_null(strstr(hct_errmsg(), "state not saved"));
	hct_lbm_sim_free(sim);
}

/* A forced unstable scene is stopped by a guard that names the step, and
 * the last good checkpoint is kept (not overwritten). */
static void test_unstable(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	assert_ok(scene("[lattice]\nW = 30\nL = 8\ntau = 0.51\ncollision = bgk\n"
			"[drive]\ng = 0.002\n[run]\nsteps = 200000\ncheck = 50\nunsafe = yes\n"
			"[checkpoint]\nevery = 50\nfile = u.ckpt\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_int_equal(hct_lbm_sim_run(sim, NULL, &r), HCT_EUNSTABLE);
	assert_true(strncmp(hct_errmsg(), "step ", 5) == 0);
	assert_non_null(strstr(hct_errmsg(), "is kept"));
	assert_true(r.step < 200000);
	long bad = r.step;
	hct_lbm_sim_free(sim);
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_ok(hct_lbm_sim_restart(sim, r.checkpoint));
	assert_int_equal(hct_lbm_time(hct_lbm_sim_lattice(sim)), bad - 50);
	hct_lbm_sim_free(sim);

	/* A NaN anywhere is caught at the next guard step. */
	assert_ok(scene(BASE "[run]\nsteps = 3000\ncheck = 200\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	hct_lbm_state(hct_lbm_sim_lattice(sim))[5 * 120 + 37] = NAN;
	assert_int_equal(hct_lbm_sim_run(sim, NULL, &r), HCT_EUNSTABLE);
	assert_non_null(strstr(hct_errmsg(), "populations are no longer finite"));
	hct_lbm_sim_free(sim);

	/* The runaway threshold: a stable flow faster than umax_stop. */
	assert_ok(scene(BASE "[run]\nsteps = 3000\numax_stop = 0.001\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_int_equal(hct_lbm_sim_run(sim, NULL, &r), HCT_EUNSTABLE);
	assert_non_null(strstr(hct_errmsg(), "step 1000: runaway velocity"));
	hct_lbm_sim_free(sim);
}

/* The steady-state test stops the run early; the outputs are there. */
static void test_steady_stop(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	char path[160];
	assert_ok(scene("[lattice]\nW = 10\nL = 4\ntau = 1.1\n[drive]\numax = 0.005\n"
			"[run]\nsteps = 1000000\nsample = 100\nwarmup = 500\ntol = 1e-10\n"
			"[output]\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	assert_true(r.converged);
	assert_true(r.step < 20000 && r.step % 100 == 0);
	assert_rel(r.obs.flux, r.flux0 * (1 + 0.5 / 100.0), 1e-8);
	assert_rel(r.obs.flux, r.flux_exact, 1e-8);
	static const char *const files[] = {"series.tsv", "profile.tsv", "summary.tsv"};
	for (int k = 0; k < 3; k++) {
		snprintf(path, sizeof path, "%s/%s", tmpdir, files[k]);
		assert_int_equal(access(path, R_OK), 0);
	}
	hct_lbm_sim_free(sim);
}


/* A checkpoint with a valid checksum but bookkeeping the run cannot use
 * (a NaN reference mass or flux, a sample step outside -1..step) or a
 * state that fails the run's guards is refused on restart, naming the
 * file, before any step is made. */
static void test_restart_checked(void **state)
{
	(void)state;
	static const struct hct_lbm_ckpt_meta bad[] = {
		{NAN, 0.0, -1}, {INFINITY, 0.0, -1}, {-126.0, 0.0, -1}, {0.0, NAN, -1},
		{0.0, -INFINITY, 20}, {0.0, 0.0, -2}, {0.0, 0.0, 101},
	};
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	char path[128];
	snprintf(path, sizeof path, "%s/k.ckpt", tmpdir);
	assert_ok(scene(RS "400\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	struct hct_lbm *lb = hct_lbm_sim_lattice(sim);
	hct_lbm_step(lb, 100);
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		assert_ok(hct_lbm_ckpt_write(path, lb, &bad[i]));
		struct hct_lbm_sim *r;
		assert_ok(hct_lbm_sim_alloc(&r, &sc, tmpdir));
		if (hct_lbm_sim_restart(r, path) == HCT_OK)
			fail_msg("bookkeeping %zu accepted", i);
		if (!strstr(hct_errmsg(), path) || !strstr(hct_errmsg(), "damaged run bookkeeping") ||
		    strstr(hct_errmsg(), "nan") || strstr(hct_errmsg(), "inf "))
			fail_msg("bookkeeping %zu: '%s'", i, hct_errmsg());
		assert_int_equal(hct_lbm_time(hct_lbm_sim_lattice(r)), 0);
		hct_lbm_sim_free(r);
	}
	/* A reference mass off by 1e-3: the restored state drifts beyond
	 * mass_tol; a NaN population; a velocity above umax_stop. */
	struct hct_lbm_ckpt_meta m = {1e-3, 0.0, -1};
	const char *want[] = {"mass drift", "no longer finite", "runaway velocity"};
	for (int k = 0; k < 3; k++) {
		if (k == 1)
			hct_lbm_state(lb)[3 * 126 + 17] = NAN;
		assert_ok(hct_lbm_ckpt_write(path, lb, &m));
		struct hct_lbm_scene sk = sc;
		if (k == 2)
			sk.run.umax_stop = 1e-5;
		struct hct_lbm_sim *r;
		assert_ok(hct_lbm_sim_alloc(&r, &sk, tmpdir));
		assert_int_equal(hct_lbm_sim_restart(r, path), HCT_EINVAL);
		if (!strstr(hct_errmsg(), path) || !strstr(hct_errmsg(), "fails the run's guards") ||
		    !strstr(hct_errmsg(), want[k]))
			fail_msg("state %d: '%s' lacks '%s'", k, hct_errmsg(), want[k]);
		hct_lbm_sim_free(r);
		m.dmass0 = 0.0;
		if (k == 1)
			hct_lbm_state(lb)[3 * 126 + 17] = 0.0;
	}
	hct_lbm_sim_free(sim);
}

/* A stop request while the profile of a wide channel is written ends
 * the run within a block of rows, with a checkpoint, and leaves no half
 * profile behind. */
static void test_stop_in_profile(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	volatile sig_atomic_t flag = SIGINT;
	struct hct_lbm_hooks hooks = {&flag, NULL, NULL, 1.0};
	char path[160];
	assert_ok(scene("[lattice]\nW = 200000\nL = 1\ntau = 0.8\n[drive]\ng = 1e-14\n"
			"[run]\nsteps = 0\n[output]\nseries = no\n[checkpoint]\nfile = p.ckpt\n"
			"final = no\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_int_equal(hct_lbm_sim_run(sim, &hooks, &r), HCT_EINTR);
	assert_non_null(strstr(hct_errmsg(), "while writing profile.tsv"));
	assert_non_null(strstr(hct_errmsg(), "p.ckpt"));
	assert_int_equal(r.signal, SIGINT);
	assert_int_equal(hct_lbm_sim_stats(sim)->checkpoints, 1);
	snprintf(path, sizeof path, "%s/profile.tsv", tmpdir);
	assert_int_not_equal(access(path, F_OK), 0);
	/* The reference of this wide profile was not computed row by row. */
	assert_true(hct_lbm_sim_stats(sim)->analytic_terms < 100);
	hct_lbm_sim_free(sim);
}

/* A wide channel's run with every sample and the profile: the analytic
 * reference costs a few terms per sample and per node near the walls
 * (it was 2.3e5 terms per node and sample). */
static void test_wide_channel_reference(void **state)
{
	(void)state;
	struct hct_lbm_scene sc;
	struct hct_lbm_sim *sim;
	struct hct_lbm_result r;
	assert_ok(scene("[lattice]\nW = 100000\nL = 1\ntau = 0.8\n[drive]\numax = 0.001\n"
			"[run]\nsteps = 10\nsample = 1\nunsafe = yes\n[output]\n", &sc));
	assert_ok(hct_lbm_sim_alloc(&sim, &sc, tmpdir));
	assert_ok(hct_lbm_sim_run(sim, NULL, &r));
	const struct hct_lbm_sim_stats *st = hct_lbm_sim_stats(sim);
	assert_int_equal(st->series_rows, 11);
	assert_true(st->analytic_terms > 0 && st->analytic_terms < 1000);
	assert_rel(r.flux_exact, r.obs.flux, 1e-4);
	hct_lbm_sim_free(sim);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_scene_values),
		cmocka_unit_test(test_scene_refused),
		cmocka_unit_test(test_scene_guards),
		cmocka_unit_test(test_bare_kernel),
		cmocka_unit_test(test_restart_identity),
		cmocka_unit_test(test_checkpoint_refused),
		cmocka_unit_test(test_checkpoint_scene),
		cmocka_unit_test(test_stop_request),
		cmocka_unit_test(test_unstable),
		cmocka_unit_test(test_steady_stop),
		cmocka_unit_test(test_restart_checked),
		cmocka_unit_test(test_stop_in_profile),
		cmocka_unit_test(test_wide_channel_reference),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
