/* test_sweep.c — the scene writer and hash, and the sweeps (lbm/sweep.h):
 * a written scene reads back into the same scene and writes the same text
 * (cell-free drives, cells by ht, count and position, kappa given, a
 * lowered drive, output and checkpoint); the hash ignores layout,
 * defaults, threads and output and sees physics; the product of the keys
 * in order, the names and their fallback, every refused key and value,
 * the refused points, a rewrite that keeps the runs, another sweep
 * refused; the state of a summary; --collect's join and its errors.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gsl/gsl_errno.h>

#include "core/ini.h"
#include "core/status.h"
#include "lbm/scene.h"
#include "lbm/sweep.h"
#include "../testutil.h"
#include "../lbmtest.h"

#define CELLS "[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.004\n[run]\nsteps = 20\n"

static char *render(const struct hct_lbm_scene *sc, unsigned flags)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	assert_non_null(f);
	assert_ok(hct_lbm_scene_write(sc, flags, f));
	assert_int_equal(fclose(f), 0);
	return buf;
}

static void hash(const char *text, char hex[65])
{
	struct hct_lbm_scene sc;
	assert_ok(scene(text, &sc));
	hct_lbm_scene_sha256(&sc, hex);
}

static void write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fputs(text, f);
	assert_int_equal(fclose(f), 0);
}

static void read_file(const char *path, char *buf, size_t size)
{
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	size_t n = fread(buf, 1, size - 1, f);
	buf[n] = '\0';
	assert_int_equal(fclose(f), 0);
}

/* The file at path holds text exactly: HCT_OK, else HCT_EINVAL. */
static int same(const char *path, const char *text)
{
	char buf[8192];
	read_file(path, buf, sizeof buf);
	return strcmp(buf, text) == 0 ? HCT_OK : HCT_EINVAL;
}

static void test_round_trip(void **state)
{
	(void)state;
	static const char *const texts[] = {
		"[lattice]\nW = 17\nL = 9\ntau = 0.77\ncollision = bgk\n[drive]\ng = -2.385e-7\n"
		"[run]\nsteps = 100\nsample = 7\ntol = 1e-9\nthreads = 2\n[output]\nvtk = 5\n"
		"series = no\n[checkpoint]\nevery = 50\nseconds = 1.5\nfile = a.ckpt\n",
		"[lattice]\nW = 30\nL = 40\ntau = 1.3\n[drive]\nshear = 1e-4\n[run]\nsteps = 3\n",
		"[lattice]\nW = 30\nL = 40\ntau = 1.3\n[drive]\nreynolds = 0.3\n[run]\nsteps = 3\n",
		CELLS "[cells]\nht = 0.3\nR = 4.5\nseed = 7\n[membrane]\nCa = 0.3\narea = 0.5\n"
		"[interaction]\nrange = 1.5\nstrength = 0.1\n",
		CELLS "[cells]\ncount = 2\nnodes = 40\n[membrane]\nkappa = 0.002\nstretching = 0.1\n"
		"kernel = 3\n",
		CELLS "[cells]\nx = 10,-15.5\ny = 8,22\nangle = 30,97.3\n",
		/* a lowered drive: steps, warmup and sample written as asked */
		"[lattice]\nW = 89\nL = 178\ntau = 1.7\n[drive]\numax = 0.004\n[run]\nsteps = 100\n"
		"warmup = 30\nsample = 7\n[cells]\nht = 0.3\nR = 6\n[membrane]\nCa = 0.09\n",
	};
	for (size_t k = 0; k < sizeof texts / sizeof *texts; k++) {
		struct hct_lbm_scene a, b;
		assert_ok(scene(texts[k], &a));
		char *t1 = render(&a, 0);
		assert_ok(scene(t1, &b));
		char *t2 = render(&b, 0);
		if (strcmp(t1, t2) != 0) {
			print_error("scene %zu:\n%s\nrewritten:\n%s\n", k, t1, t2);
			fail();
		}
		/* the same scene, derived quantities included */
		assert_true(a.lattice.gx == b.lattice.gx);
		assert_true(a.umax == b.umax);
		assert_int_equal(a.run.steps, b.run.steps);
		assert_int_equal(a.run.warmup, b.run.warmup);
		assert_int_equal(a.run.sample, b.run.sample);
		assert_int_equal(a.has_output, b.has_output);
		assert_int_equal(a.has_checkpoint, b.has_checkpoint);
		assert_int_equal(a.has_cells, b.has_cells);
		if (a.has_cells) {
			assert_int_equal(a.cells.count, b.cells.count);
			assert_true(a.cells.p.membrane.kappa == b.cells.p.membrane.kappa);
			assert_int_equal(a.cells.lowered, b.cells.lowered);
			for (long i = 0; i < a.cells.nplaced; i++) {
				assert_true(a.cells.x[i] == b.cells.x[i]);
				assert_true(a.cells.angle[i] == b.cells.angle[i]);
			}
		}
		char h1[65], h2[65];
		hct_lbm_scene_sha256(&a, h1);
		hct_lbm_scene_sha256(&b, h2);
		assert_string_equal(h1, h2);
		free(t1);
		free(t2);
	}
	/* the lowered one says so and keeps what was asked */
	struct hct_lbm_scene sc;
	assert_ok(scene(texts[6], &sc));
	assert_true(sc.cells.lowered);
	assert_true(sc.run.steps > 100);
	char *t = render(&sc, 0);
	assert_non_null(strstr(t, "steps = 100\nwarmup = 30\nsample = 7\n"));
	assert_non_null(strstr(t, "Ca = 0.09\n"));
	free(t);
	assert_ok(scene(texts[5], &sc));
	t = render(&sc, 0);
	assert_non_null(strstr(t, "x = 10,24.5\ny = 8,22\nangle = 30,97.3\n"));
	free(t);
}

static void test_hash(void **state)
{
	(void)state;
	char h0[65], h[65];
	hash(CELLS "[cells]\nht = 0.3\n[membrane]\nCa = 0.9\n", h0);
	assert_int_equal(strlen(h0), 64);
	/* the same physics: other layout, defaults given, threads, output,
	 * checkpoint, guards */
	hash("[run]\nsteps = 20\nthreads = 3\ncheck = 10\nunsafe = yes\n[cells]\nht = 0.30\nR = 6\n"
	     "seed = 1\n[drive]\numax = 4e-3\n[lattice]\nL = 40\nW = 30\ntau = 1.0\nmagic = 0.1875\n"
	     "[membrane]\nCa = 0.90\nkernel = 4\n[output]\n[checkpoint]\nevery = 5\n", h);
	assert_string_equal(h, h0);
	/* other physics */
	static const char *const other[] = {
		CELLS "[cells]\nht = 0.31\n[membrane]\nCa = 0.9\n",
		CELLS "[cells]\nht = 0.3\nseed = 2\n[membrane]\nCa = 0.9\n",
		CELLS "[cells]\nht = 0.3\n[membrane]\nCa = 0.9\n[interaction]\nrange = 1.1\n",
		CELLS "sample = 2\n[cells]\nht = 0.3\n[membrane]\nCa = 0.9\n",
		"[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.004\n[run]\nsteps = 21\n"
		"[cells]\nht = 0.3\n[membrane]\nCa = 0.9\n",
	};
	for (size_t k = 0; k < sizeof other / sizeof *other; k++) {
		hash(other[k], h);
		assert_string_not_equal(h, h0);
	}
}

static const char *path(const char *name)
{
	static char buf[4][256];
	static int k;
	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/%s", tmpdir, name);
	return buf[k];
}

/* --extend: a sweep over the runs of another that differs from it only
 * in [run] steps (more), rel_err, min_strain and tol. */
static void test_sweep_extend(void **state)
{
	(void)state;
	char base[256], id[65];
	struct hct_lbm_sweep *sw;
	struct stat sb;
	size_t kept, extended;
	snprintf(base, sizeof base, "%s", path("ext.scene"));
	write_file(base, CELLS "sample = 1\n[cells]\nht = 0.2\n[membrane]\nCa = 0.9\n");
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1,0.2,0.3"));
	assert_ok(hct_lbm_sweep_add(sw, "membrane.Ca=0.9,9"));
	assert_ok(hct_lbm_sweep_expand(sw));
	assert_ok(hct_lbm_sweep_write(sw, path("ext"), false, &kept, &extended));
	hct_lbm_sweep_free(sw);
	/* --extend: more steps and another rel_err over the same runs; a
	 * summary goes (--resume then continues the run), the checkpoint
	 * stays, sweep.tsv becomes the new sweep's */
	write_file(path("ext/ht=0.2_Ca=9/summary.tsv"), "# done\n");
	write_file(path("ext/ht=0.2_Ca=9/checkpoint.lbm"), "x");
	static const char *const longer[] = {"run.steps=40", "run.rel_err=0.05"};
	for (int k = 0; k < 2; k++) {
		assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
		assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1,0.2,0.3"));
		assert_ok(hct_lbm_sweep_add(sw, "membrane.Ca=0.9,9"));
		assert_ok(hct_lbm_sweep_add(sw, "run.steps=40"));
		if (k)
			assert_ok(hct_lbm_sweep_add(sw, longer[1]));
		assert_ok(hct_lbm_sweep_expand(sw));
		assert_ok(hct_lbm_sweep_write(sw, path("ext"), true, &kept, &extended));
		assert_int_equal(extended, 6);
		assert_int_equal(kept, 0);
		assert_int_not_equal(stat(path("ext/ht=0.2_Ca=9/summary.tsv"), &sb), 0);
		assert_int_equal(stat(path("ext/ht=0.2_Ca=9/checkpoint.lbm"), &sb), 0);
		assert_ok(same(path("ext/ht=0.2_Ca=9/scene"), hct_lbm_sweep_scene(sw, 3)));
		strcpy(id, hct_lbm_sweep_id(sw));
		/* the same again: kept, extending or not */
		assert_ok(hct_lbm_sweep_write(sw, path("ext"), true, &kept, &extended));
		assert_int_equal(extended, 0);
		assert_int_equal(kept, 6);
		hct_lbm_sweep_free(sw);
	}
	char tsv[4096];
	read_file(path("ext/sweep.tsv"), tsv, sizeof tsv);
	assert_non_null(strstr(tsv, id));
	/* refused, with nothing changed: fewer steps, another key, other runs,
	 * no sweep there */
	static const struct {
		const char *steps, *set, *msg;
	} bad[] = {
		{"run.steps=30", "run.tol=0", "scene:17: steps = 40, this sweep's 30: an extension runs longer"},
		{"run.steps=40", "run.sample=2", "ht=0.1_Ca=0.9/scene:19: 'sample = 1' against this sweep's 'sample = 2'"},
		{"run.steps=40", "cells.seed=3", "an extension changes only [run] steps (not fewer), rel_err, min_strain and tol"},
		{"run.steps=40", "lattice.tau=1.2", "'tau = 1' against this sweep's 'tau = 1.2'"},
	};
	for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
		assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
		assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1,0.2,0.3"));
		assert_ok(hct_lbm_sweep_add(sw, "membrane.Ca=0.9,9"));
		assert_ok(hct_lbm_sweep_add(sw, bad[k].steps));
		assert_ok(hct_lbm_sweep_add(sw, longer[1]));
		assert_ok(hct_lbm_sweep_add(sw, bad[k].set));
		assert_ok(hct_lbm_sweep_expand(sw));
		if (hct_lbm_sweep_write(sw, path("ext"), true, &kept, &extended) != HCT_EINVAL ||
		    !strstr(hct_errmsg(), bad[k].msg)) {
			print_error("%s: want '%s', got '%s'\n", bad[k].set, bad[k].msg,
				    hct_errmsg());
			fail();
		}
		hct_lbm_sweep_free(sw);
	}
	read_file(path("ext/sweep.tsv"), tsv, sizeof tsv);
	assert_non_null(strstr(tsv, id));
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1,0.25"));
	assert_ok(hct_lbm_sweep_expand(sw));
	assert_int_equal(hct_lbm_sweep_write(sw, path("ext"), true, &kept, &extended), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "no run ht=0.1 ("));
	assert_int_equal(hct_lbm_sweep_write(sw, path("none"), true, &kept, &extended), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "none: no sweep to extend"));
	hct_lbm_sweep_free(sw);
}

static void test_sweep_points(void **state)
{
	(void)state;
	char base[256];
	snprintf(base, sizeof base, "%s", path("base.scene"));
	write_file(base, CELLS "[cells]\nht = 0.2\n[membrane]\nCa = 0.9\n");
	struct hct_lbm_sweep *sw;
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1:0.3:3"));
	assert_ok(hct_lbm_sweep_add(sw, "membrane.Ca=0.9,9"));
	assert_ok(hct_lbm_sweep_add(sw, "run.steps=20"));
	assert_ok(hct_lbm_sweep_expand(sw));
	assert_int_equal(hct_lbm_sweep_count(sw), 6);
	static const char *const names[] = {"ht=0.1_Ca=0.9", "ht=0.1_Ca=9", "ht=0.2_Ca=0.9",
					    "ht=0.2_Ca=9", "ht=0.3_Ca=0.9", "ht=0.3_Ca=9"};
	for (size_t i = 0; i < 6; i++)
		assert_string_equal(hct_lbm_sweep_name(sw, i), names[i]);
	/* each scene: the base with the values, read back */
	struct hct_lbm_scene sc;
	assert_ok(scene(hct_lbm_sweep_scene(sw, 3), &sc));
	assert_true(sc.cells.ht_asked == 0.2);
	assert_true(sc.cells.ca == 9.0);
	assert_true(sc.has_checkpoint && sc.checkpoint.final && sc.checkpoint.seconds == 600.0);
	assert_non_null(strstr(hct_lbm_sweep_scene(sw, 3), "# values: cells.ht=0.2, "
				"membrane.Ca=9, run.steps=20\n"));
	/* written; the same again keeps them; another is refused */
	size_t kept, extended;
	assert_ok(hct_lbm_sweep_write(sw, path("runs"), false, &kept, &extended));
	assert_int_equal(kept, 0);
	struct stat sb;
	assert_int_equal(stat(path("runs/ht=0.3_Ca=9/scene"), &sb), 0);
	assert_int_equal(stat(path("runs/sweep.tsv"), &sb), 0);
	char id[65];
	strcpy(id, hct_lbm_sweep_id(sw));
	hct_lbm_sweep_free(sw);
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1,0.2,0.3"));
	assert_ok(hct_lbm_sweep_add(sw, "membrane.Ca=0.9,9"));
	assert_ok(hct_lbm_sweep_add(sw, "run.steps=20"));
	assert_ok(hct_lbm_sweep_expand(sw));
	assert_string_equal(hct_lbm_sweep_id(sw), id);
	remove(path("runs/ht=0.1_Ca=9/scene"));
	assert_ok(hct_lbm_sweep_write(sw, path("runs"), false, &kept, &extended));
	assert_int_equal(kept, 5);
	assert_int_equal(stat(path("runs/ht=0.1_Ca=9/scene"), &sb), 0);
	/* a scene damaged or edited: named; its comments may differ */
	write_file(path("runs/ht=0.2_Ca=9/scene"), "# other comments\n");
	assert_int_equal(hct_lbm_sweep_write(sw, path("runs"), false, &kept, &extended), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "ht=0.2_Ca=9/scene: not the scene this sweep has"));
	char text[8192];
	snprintf(text, sizeof text, "# moved\n%s", strstr(hct_lbm_sweep_scene(sw, 3), "[lattice]"));
	write_file(path("runs/ht=0.2_Ca=9/scene"), text);
	assert_ok(hct_lbm_sweep_write(sw, path("runs"), false, &kept, &extended));
	assert_int_equal(kept, 6);
	hct_lbm_sweep_free(sw);
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1,0.2"));
	assert_ok(hct_lbm_sweep_expand(sw));
	assert_int_equal(hct_lbm_sweep_write(sw, path("runs"), false, &kept, &extended), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "holds another sweep"));
	hct_lbm_sweep_free(sw);
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1,0.2"));
	assert_ok(hct_lbm_sweep_expand(sw));
	mkdir(path("full"), 0777);
	write_file(path("full/x"), "x");
	assert_int_equal(hct_lbm_sweep_write(sw, path("full"), false, &kept, &extended), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "not empty"));
	hct_lbm_sweep_free(sw);

	/* names that would collide: the indices */
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "checkpoint.file=a@b,a_b"));
	assert_int_equal(hct_lbm_sweep_expand(sw), HCT_OK);   /* -s makes the section */
	hct_lbm_sweep_free(sw);
	write_file(base, CELLS "[cells]\nht = 0.2\n[checkpoint]\n");
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "checkpoint.file=a@b,a_b"));
	assert_ok(hct_lbm_sweep_expand(sw));
	assert_string_equal(hct_lbm_sweep_name(sw, 0), "run0000");
	assert_string_equal(hct_lbm_sweep_name(sw, 1), "run0001");
	hct_lbm_sweep_free(sw);
	/* no key with two values: "run" */
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.25"));
	assert_ok(hct_lbm_sweep_expand(sw));
	assert_string_equal(hct_lbm_sweep_name(sw, 0), "run");
	hct_lbm_sweep_free(sw);
}

static void test_sweep_refused(void **state)
{
	(void)state;
	char base[256];
	snprintf(base, sizeof base, "%s", path("base2.scene"));
	write_file(base, CELLS "[cells]\nht = 0.2\n");
	static const struct {
		const char *spec, *msg;
	} bad[] = {
		{"cells", "expected SECTION.KEY=VALUES"},
		{"cells.ht", "expected SECTION.KEY=VALUES"},
		{".ht=1", "expected SECTION.KEY=VALUES"},
		{"cells.=1", "expected SECTION.KEY=VALUES"},
		{"ce?ls.ht=1", "expected SECTION.KEY=VALUES"},
		{"cells.ht=", "no value"},
		{"cells.ht=0.1,", "empty value (item 2)"},
		{"cells.ht=0.1:0.2", "a range is START:STOP:N"},
		{"cells.ht=0.1:0.2:0", ""},
		{"cells.ht=0.1,0.1", "given twice"},
		{"checkpoint.file=a#b", "holds no blank"},
		{"cells.seed=1:100000:100001", "more than a sweep's 100000"},
	};
	for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
		struct hct_lbm_sweep *sw;
		assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
		int st = hct_lbm_sweep_add(sw, bad[k].spec);
		if (st != HCT_EINVAL || !strstr(hct_errmsg(), bad[k].msg)) {
			print_error("%s: status %d, message '%s'\n", bad[k].spec, st, hct_errmsg());
			fail();
		}
		hct_lbm_sweep_free(sw);
	}
	struct hct_lbm_sweep *sw;
	assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
	assert_ok(hct_lbm_sweep_add(sw, "cells.ht=0.1"));
	assert_int_equal(hct_lbm_sweep_add(sw, "cells.ht=0.2"), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "swept twice"));
	hct_lbm_sweep_free(sw);
	/* points that are not scenes: the first one, with its values */
	static const struct {
		const char *spec, *msg;
	} pts[] = {
		{"cells.ht=0.1,0.95", "cells.ht=0.95: -s cells.ht: "},
		{"lattice.W=30:40:4", "lattice.W=33.33333333: -s lattice.W: '33.33333333'"},
		{"cells.hx=1", "cells.hx=1: -s cells.hx: unknown key"},
		{"run.tol=0,0.1", "run.tol=0.1: -s run.tol: the steady-state test needs"},
		{"checkpoint.file=/x.ckpt", "need checkpoints of their own"},
	};
	for (size_t k = 0; k < sizeof pts / sizeof *pts; k++) {
		assert_ok(hct_lbm_sweep_alloc(&sw, base, "test"));
		assert_ok(hct_lbm_sweep_add(sw, pts[k].spec));
		int st = hct_lbm_sweep_expand(sw);
		if (st == HCT_OK || !strstr(hct_errmsg(), pts[k].msg)) {
			print_error("%s: status %d, message '%s'\n", pts[k].spec, st, hct_errmsg());
			fail();
		}
		assert_int_equal(hct_lbm_sweep_count(sw), 0);
		hct_lbm_sweep_free(sw);
	}
	assert_ok(hct_lbm_sweep_alloc(&sw, path("none.scene"), "test"));
	assert_int_equal(hct_lbm_sweep_expand(sw), HCT_EIO);
	hct_lbm_sweep_free(sw);
}

#define SUMMARY "# t 1: a summary\n# scene: sha256 = %s (x)\n# W L Q\n%s"
#define SHA "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef"

static void summary(const char *name, const char *sha, const char *rows)
{
	char buf[1024];
	snprintf(buf, sizeof buf, SUMMARY, sha, rows);
	write_file(path(name), buf);
}

static void test_summary_state(void **state)
{
	(void)state;
	enum hct_lbm_run_state s;
	char sha[65];
	assert_ok(hct_lbm_summary_state(path("nothere.tsv"), &s, sha));
	assert_int_equal(s, HCT_LBM_RUN_NONE);
	summary("s1.tsv", SHA, "20 40 0.5\n");
	assert_ok(hct_lbm_summary_state(path("s1.tsv"), &s, sha));
	assert_int_equal(s, HCT_LBM_RUN_DONE);
	assert_string_equal(sha, SHA);
	static const char *const partial[][2] = {
		{SHA, "20 40 0.5"},          /* no newline at the end */
		{SHA, ""},                   /* no row */
		{SHA, "20 40\n"},            /* a short row */
		{"0123", "20 40 0.5\n"},     /* no hash */
	};
	for (size_t k = 0; k < 4; k++) {
		summary("s2.tsv", partial[k][0], partial[k][1]);
		assert_ok(hct_lbm_summary_state(path("s2.tsv"), &s, sha));
		assert_int_equal(s, HCT_LBM_RUN_PARTIAL);
	}
}

static char *collect(const char *const *args, size_t n, int want, size_t nmissing)
{
	char *buf = NULL;
	size_t len = 0;
	struct hct_lbm_collect_notes notes;
	FILE *f = open_memstream(&buf, &len);
	assert_non_null(f);
	int st = hct_lbm_collect(args, n, f, "test", &notes);
	fclose(f);
	if (st != want) {
		print_error("collect: status %d, want %d: %s\n", st, want, hct_errmsg());
		fail();
	}
	assert_int_equal(notes.nmissing, nmissing);
	hct_lbm_collect_notes_free(&notes);
	return buf;
}

static void test_collect(void **state)
{
	(void)state;
	mkdir(path("c"), 0777);
	mkdir(path("c/a=1"), 0777);
	mkdir(path("c/a=2"), 0777);
	mkdir(path("c/a=3"), 0777);
	write_file(path("c/sweep.tsv"), "# t: a sweep\n# sweep: -s x.a=1,2,3 -s x.w=p\n"
		   "# run\tx.a\tx.w\na=1\t1\tp\na=2\t2\tp\na=3\t3\tp\n");
	summary("c/a=1/summary.tsv", SHA, "20 40 0.5\n");
	summary("c/a=2/summary.tsv", SHA, "20 40 0.25\n");
	const char *args[] = {path("c")};
	char *t = collect(args, 1, HCT_OK, 1);
	assert_non_null(strstr(t, "\n# t 1: a summary\n"));
	assert_non_null(strstr(t, "\n# sweep: -s x.a=1,2,3 -s x.w=p\n"));
	assert_non_null(strstr(t, "a=2/summary.tsv scene sha256 = " SHA "\n"));
	assert_non_null(strstr(t, "\n# x_w: the index of the value, 0 = p\n"));
	assert_non_null(strstr(t, "\n# W L Q x_a x_w\n20 40 0.5 1 0\n20 40 0.25 2 0\n"));
	free(t);
	/* columns that differ */
	write_file(path("c/a=3/summary.tsv"), "# t 1: a summary\n# scene: sha256 = " SHA
		   "\n# W L R\n20 40 0.5\n");
	t = collect(args, 1, HCT_ESYNTAX, 0);
	assert_non_null(strstr(hct_errmsg(), "a=3/summary.tsv: its columns differ from those of "));
	free(t);
	/* swept keys that differ: a summary outside the sweep */
	summary("lone.tsv", SHA, "1 2 3\n");
	const char *args2[] = {path("c/a=1"), path("lone.tsv")};
	t = collect(args2, 2, HCT_ESYNTAX, 2);
	assert_non_null(strstr(hct_errmsg(), "lone.tsv: its swept keys (no sweep.tsv) differ"));
	free(t);
	/* more than one row */
	summary("two.tsv", SHA, "1 2 3\n4 5 6\n");
	const char *args3[] = {path("two.tsv")};
	t = collect(args3, 1, HCT_ESYNTAX, 0);
	assert_non_null(strstr(hct_errmsg(), "2 rows: a run's summary has one"));
	free(t);
	const char *args4[] = {path("nothere/summary.tsv")};
	t = collect(args4, 1, HCT_EINVAL, 1);
	assert_non_null(strstr(hct_errmsg(), "no finished run among the 1 given"));
	free(t);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_round_trip),
		cmocka_unit_test(test_hash),
		cmocka_unit_test(test_sweep_points),
		cmocka_unit_test(test_sweep_extend),
		cmocka_unit_test(test_sweep_refused),
		cmocka_unit_test(test_summary_state),
		cmocka_unit_test(test_collect),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
