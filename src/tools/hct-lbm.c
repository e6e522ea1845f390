/* hct-lbm — the 2D lattice-Boltzmann channel solver driven by a scene
 * file: D2Q9 TRT/BGK with Guo body forcing between bounce-back walls,
 * periodic along the channel (lattice units, see hct-lbm(1) and
 * hct-scene(5)).  Scene in, simulation assembled, run, one summary row
 * on stdout; files in the output directory when the scene asks for them.
 * With --bench, the kernel's speed beside the memory-bandwidth limit.
 * With --sweep, the scenes of a sweep written and one command per run
 * printed; --resume makes such a command skip a finished run and restart
 * an interrupted one; --collect joins the runs' summaries (lbm/sweep.h).
 */
#include "core/ini.h"
#include "core/parse.h"
#include "core/status.h"
#include "core/table.h"
#include "lbm/bench.h"
#include "lbm/scene.h"
#include "lbm/sim.h"
#include "lbm/sweep.h"
#include "tools/front.h"

#include <errno.h>
#include <getopt.h>
#include <omp.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *prog = "hct-lbm";
static struct hct_front fe;
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig)
{
	stop_signal = sig;
	/* A second signal ends the process at once. */
	signal(sig, SIG_DFL);
}

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_front_vusage(&fe, fmt, ap);
	va_end(ap);
	return 2;
}

#define fail(code, ...) hct_front_failf(&fe, code, __VA_ARGS__)

static void help(void)
{
	fputs("Usage: hct-lbm SCENE [-s SECTION.KEY=VALUE]... [-o DIR] [--restart FILE]\n"
	      "               [--resume] [--force] [--quiet]\n"
	      "       hct-lbm --sweep BASE -s SECTION.KEY=VALUES... -o RUNS [--extend] [--force]\n"
	      "       hct-lbm --collect RUN_OR_SUMMARY...\n"
	      "       hct-lbm --canonical SCENE [-s SECTION.KEY=VALUE]...\n"
	      "       hct-lbm --bench NXxNY [--threads N] [--steps N] [--repeat N]\n"

	      "Flow in a 2D channel by the lattice-Boltzmann method (D2Q9, TRT or BGK,\n"
	      "Guo body force, bounce-back walls at y = 0 and y = W, periodic in x),\n"
	      "as the scene file SCENE describes (see hct-scene(5)).  Prints one\n"
	      "summary row; the [output] and [checkpoint] sections write files.\n\n"
	      "  -s, --set SECTION.KEY=VALUE  override or add a scene key (repeatable)\n"
	      "  -o, --output DIR             directory of the output files and\n"
	      "                               checkpoints (default .)\n"
	      "  -r, --restart FILE           continue from a checkpoint of this scene\n"
	      "      --resume                 skip a run whose DIR/summary.tsv is complete,\n"
	      "                               restart one from its checkpoint, else run;\n"
	      "                               DIR/summary.tsv is then written whole\n"
	      "  -f, --force                  run despite Mach > 0.1 or Re > 1\n"
	      "                               (same as -s run.unsafe=yes)\n"
	      "  -j, --threads N              OpenMP threads (same as -s run.threads=N)\n"
	      "  -q, --quiet                  no progress line, no warning on stderr\n"
	      "      --sweep BASE             write a scene per point of the product of the\n"
	      "                               -s keys' values (lists a,b,c or ranges\n"
	      "                               START:STOP:N[:log]) as RUNS/NAME/scene, and\n"
	      "                               print one command per run (for parallel)\n"
	      "      --extend                 over a sweep in RUNS that differs only in\n"
	      "                               [run] steps (more), rel_err, min_strain or\n"
	      "                               tol: give the runs their new scenes,\n"
	      "                               --resume goes on\n"
	      "      --collect                join the runs' summaries into one table\n"
	      "      --canonical              print the scene's canonical rendering (its\n"
	      "                               sha256 is the summary's scene hash)\n"
	      "      --bench NXxNY            time the kernel against 9-read/9-write\n"
	      "                               copies (144 B per node update)\n"
	      "      --steps N                steps per timed block, 1..2^36 (default:\n"
	      "                               about 2^26 node updates)\n"
	      "      --repeat N               timed blocks of each kind, 1..1000 (default\n"
	      "                               5); steps x NX x NY x repeat <= 2^36\n"

	      "  -h, --help                   this help\n"
	      "  -V, --version                version\n\n"
	      "SIGINT or SIGTERM writes a checkpoint (when the scene has [checkpoint])\n"
	      "and exits 1.  Exit status: 0 success, 1 computation failed or\n"
	      "interrupted, 2 bad usage, scene or checkpoint.\n"
	      "See hct-lbm(1), hct-scene(5) and hct(7).\n", stdout);
}

/* The run paces its reports (hooks.interval); the front end shows them. */
static void progress(void *ctx, const struct hct_lbm_progress *p)
{
	(void)ctx;
	hct_front_progressf(&fe, "step %ld/%ld  %.1f MLUPS  %.0f s left   ", p->step, p->steps,
			    p->mlups, p->eta);
}

static int parse_size(const char *s, long *nx, long *ny)
{
	const char *x = strchr(s, 'x');
	char a[64];
	if (!x || (size_t)(x - s) >= sizeof a)
		return -1;
	memcpy(a, s, (size_t)(x - s));
	a[x - s] = '\0';
	if (hct_parse_long(a, nx) || hct_parse_long(x + 1, ny) || *nx < 3 || *ny < 1 ||
	    *nx > (1L << 20) || *ny > (1L << 20))
		return -1;
	return 0;
}

/* The benchmark's largest job: steps x NX x NY x repeat node updates of
 * each kind (kernel, two copies), about 6 minutes of each at 200 MLUPS. */
#define BENCH_MAX_UPDATES (1L << 36)

static int bench(const char *size, long threads, long steps, long repeat)
{
	static const char *const cols[] = {"nx", "ny", "threads", "steps", "repeat",
					   "kernel_MLUPS", "copy_inplace_MLUPS", "copy_2array_MLUPS",
					   "GBps_inplace", "ratio_inplace", "ratio_2array",
					   "kernel_best"};
	struct hct_lbm_bench b = {0};
	struct hct_table t;
	if (parse_size(size, &b.nx, &b.ny))
		return usage_error("--bench '%s': expected NXxNY with NX >= 3, NY >= 1", size);
	b.threads = (int)threads;
	/* steps <= 2^36 here, so rounding up to even cannot overflow. */
	b.steps = steps > 0 ? steps : (long)(67108864.0 / ((double)b.nx * (double)b.ny)) + 1;
	b.steps += b.steps % 2;
	b.repeat = (int)repeat;
	double work = (double)b.steps * (double)b.nx * (double)b.ny * (double)b.repeat;
	if (work > (double)BENCH_MAX_UPDATES)
		return usage_error("--bench %s: %ld steps x %ld blocks are %.4g node updates of "
				   "each kind, more than the benchmark's bound 2^36 = %.4g; "
				   "lower --steps or --repeat", size, b.steps, (long)b.repeat,
				   work, (double)BENCH_MAX_UPDATES);
	if (hct_lbm_bench_run(&b))
		return fail(1, "%s", hct_errmsg());
	double v[] = {(double)b.nx, (double)b.ny, (double)threads, (double)b.steps,
		      (double)b.repeat, b.kernel, b.copy_inplace, b.copy_2array,
		      b.copy_inplace * 144e-3, b.ratio_inplace, b.ratio_2array, b.kernel_best};
	if (hct_front_table(&fe, &t, false))
		return fail(1, "%s", hct_errmsg());
	hct_table_comment(&t, "%s %s: kernel speed against the memory-bandwidth limit", prog,
			  HCT_VERSION);
	hct_table_comment(&t, "kernel: D2Q9 TRT + Guo force, fused stream-collide, SoA, in place "
			  "(AA pattern); copies: the same 9 read + 9 write streams (144 B per "
			  "update), in place (the kernel's pattern) and between two arrays");
	hct_table_comment(&t, "MLUPS = 1e6 node updates/s, medians over repeat blocks; "
			  "GBps_inplace = copy_inplace_MLUPS * 144 B; ratios = medians of "
			  "kernel/copy per block; threads 0 = OpenMP default");
	hct_table_columns(&t, sizeof cols / sizeof *cols, cols);
	return hct_front_commit(&fe, &t, hct_table_row(&t, v), 1);
}

/* s for a shell command line: as it is when it holds only characters
 * no shell treats specially, else in single quotes. */
static void put_quoted(FILE *f, const char *s)
{
	if (*s && strspn(s, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
			    "_./=+:,@%-") == strlen(s)) {
		fputs(s, f);
		return;
	}
	putc('\'', f);
	for (; *s; s++)
		if (*s == '\'')
			fputs("'\\''", f);
		else
			putc(*s, f);
	putc('\'', f);
}

/* --sweep: the scenes written, one command per run on stdout. */
static int sweep(const char *prog0, const char *base, const char **sets, int nsets,
		 const char *dir, bool force, bool extending, long threads)
{
	struct hct_lbm_sweep *sw;
	int st;
	if (!dir)
		return usage_error("--sweep needs -o RUNS, the directory of the runs");
	if ((st = hct_lbm_sweep_alloc(&sw, base, prog)))
		return fail(1, "%s", hct_errmsg());
	for (int k = 0; k < nsets && !st; k++)
		if ((st = hct_lbm_sweep_add(sw, sets[k])))
			hct_error_prefix(st, "-s ");
	char buf[64];
	if (!st && force)
		st = hct_lbm_sweep_add(sw, "run.unsafe=yes");
	if (!st && threads >= 0) {
		snprintf(buf, sizeof buf, "run.threads=%ld", threads);
		st = hct_lbm_sweep_add(sw, buf);
	}
	if (!st)
		st = hct_lbm_sweep_expand(sw);
	if (st) {
		hct_lbm_sweep_free(sw);
		return fail(st == HCT_ENOMEM ? 1 : 2, "--sweep %s: %s", base, hct_errmsg());
	}
	/* The commands in memory first: nothing on stdout if the files fail. */
	char *text = NULL;
	size_t len = 0, kept = 0, extended = 0;
	FILE *f = open_memstream(&text, &len);
	if (!f) {
		hct_lbm_sweep_free(sw);
		return fail(1, "no memory");
	}
	const char *d = dir;
	size_t dl = strlen(d);
	while (dl > 1 && d[dl - 1] == '/')
		dl--;
	for (size_t i = 0; i < hct_lbm_sweep_count(sw); i++) {
		char run[1100];
		snprintf(run, sizeof run, "%.*s/%s", (int)dl, d, hct_lbm_sweep_name(sw, i));
		put_quoted(f, prog0);
		fputs(" --resume -o ", f);
		put_quoted(f, run);
		putc(' ', f);
		snprintf(run + strlen(run), sizeof run - strlen(run), "/scene");
		put_quoted(f, run);
		putc('\n', f);
	}
	if (fclose(f) != 0) {
		free(text);
		hct_lbm_sweep_free(sw);
		return fail(1, "no memory");
	}
	char runs[1100];
	snprintf(runs, sizeof runs, "%.*s", (int)dl, d);
	st = hct_lbm_sweep_write(sw, runs, extending, &kept, &extended);
	const size_t n = hct_lbm_sweep_count(sw);
	hct_lbm_sweep_free(sw);
	if (st) {
		free(text);
		return fail(st == HCT_EIO || st == HCT_ENOMEM ? 1 : 2, "--sweep: %s", hct_errmsg());
	}
	if (extended)
		hct_front_warn(&fe, "%s: extended: %zu of the %zu runs have their new scene and "
			       "continue from their checkpoints, %zu are kept", runs, extended, n,
			       kept);
	else if (kept)
		hct_front_warn(&fe, "%s: the same sweep: %zu of the %zu scenes were there and are "
			       "kept", runs, kept, n);
	fwrite(text, 1, len, stdout);
	free(text);
	if (fflush(stdout) != 0 || ferror(stdout))
		return fail(1, "write error on stdout");
	return 0;
}

/* --collect: the summaries joined, the missing runs named on stderr. */
static int collect(char **args, int n)
{
	struct hct_lbm_collect_notes notes;
	struct hct_table t;
	int st;
	if (n == 0)
		return usage_error("--collect needs summary files, run directories or a sweep's "
				   "directory");
	if ((st = hct_front_table(&fe, &t, false)))
		return fail(1, "%s", hct_errmsg());
	st = hct_lbm_collect((const char *const *)args, (size_t)n, t.out, prog, &notes);
	const size_t shown = notes.nmissing < 20 ? notes.nmissing : 20;
	if (notes.nmissing)
		hct_front_warn(&fe, "%zu run%s missing or unfinished, not in the table%s",
			       notes.nmissing, notes.nmissing == 1 ? "" : "s",
			       shown < notes.nmissing ? " (the first 20 below)" : ":");
	for (size_t i = 0; i < shown; i++)
		hct_front_warn(&fe, "  %s", notes.missing[i]);
	hct_lbm_collect_notes_free(&notes);
	return hct_front_commit(&fe, &t, st, st == HCT_ENOMEM ? 1 : 2);
}

/* --canonical: the rendering the scene hash is of. */
static int canonical(const struct hct_lbm_scene *sc)
{
	char *text = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&text, &len);
	if (!f)
		return fail(1, "no memory");
	int st = hct_lbm_scene_write(sc, HCT_LBM_SCENE_PHYSICS, f);
	if (fclose(f) != 0 && !st)
		st = HCT_ENOMEM;
	if (!st)
		fwrite(text, 1, len, stdout);
	free(text);
	if (st)
		return fail(1, "no memory");
	if (fflush(stdout) != 0 || ferror(stdout))
		return fail(1, "write error on stdout");
	return 0;
}

/* --resume before the run: 0 to run (*restart set when a checkpoint of
 * the run is there), 1 when the run is finished (its summary copied to
 * stdout), -1 with *rc the exit status on failure. */
static int resume(const struct hct_lbm_scene *sc, const char *dir, const char **restart,
		  char *ckpt, size_t size, int *rc)
{
	char path[1100], sha[65], mine[65];
	enum hct_lbm_run_state state;
	struct stat sb;
	if (snprintf(path, sizeof path, "%s/summary.tsv", dir) >= (int)sizeof path) {
		*rc = fail(2, "-o %.60s...: path too long", dir);
		return -1;
	}
	if (hct_lbm_summary_state(path, &state, sha)) {
		*rc = fail(2, "--resume: %s", hct_errmsg());
		return -1;
	}
	hct_lbm_scene_sha256(sc, mine);
	if (state == HCT_LBM_RUN_DONE && strcmp(sha, mine) != 0) {
		*rc = fail(2, "--resume: %s is the summary of another scene (sha256 %s, this "
			   "scene's %s): remove it, or give another -o", path, sha, mine);
		return -1;
	}
	if (state == HCT_LBM_RUN_DONE) {
		FILE *f = fopen(path, "r");
		char buf[4096];
		size_t n;
		if (!f) {
			*rc = fail(2, "--resume: %s: %s", path, strerror(errno));
			return -1;
		}
		while ((n = fread(buf, 1, sizeof buf, f)) > 0)
			fwrite(buf, 1, n, stdout);
		fclose(f);
		if (!fe.quiet)
			fprintf(stderr, "%s: %s: finished (its summary.tsv), skipped\n", prog, dir);
		*rc = fflush(stdout) != 0 || ferror(stdout) ? fail(1, "write error on stdout") : 0;
		return 1;
	}
	if (state == HCT_LBM_RUN_PARTIAL)
		hct_front_warn(&fe, "%s: incomplete: the run is made again", path);
	if (sc->has_checkpoint) {
		const char *file = sc->checkpoint.file;
		int n = file[0] == '/' ? snprintf(ckpt, size, "%s", file)
				       : snprintf(ckpt, size, "%s/%s", dir, file);
		if (n > 0 && (size_t)n < size && stat(ckpt, &sb) == 0) {
			*restart = ckpt;
			if (!fe.quiet)
				fprintf(stderr, "%s: %s: restarting from %s\n", prog, dir, ckpt);
		}
	}
	return 0;
}

static int run(int argc, char **argv, const char **sets)
{
	enum { OPT_BENCH = 256, OPT_STEPS, OPT_REPEAT, OPT_SWEEP, OPT_COLLECT, OPT_RESUME,
	       OPT_CANON, OPT_EXTEND };
	static const struct option longopts[] = {
		{"set", required_argument, NULL, 's'},
		{"output", required_argument, NULL, 'o'},
		{"restart", required_argument, NULL, 'r'},
		{"force", no_argument, NULL, 'f'},
		{"threads", required_argument, NULL, 'j'},
		{"quiet", no_argument, NULL, 'q'},
		{"bench", required_argument, NULL, OPT_BENCH},
		{"steps", required_argument, NULL, OPT_STEPS},
		{"repeat", required_argument, NULL, OPT_REPEAT},
		{"sweep", required_argument, NULL, OPT_SWEEP},
		{"collect", no_argument, NULL, OPT_COLLECT},
		{"resume", no_argument, NULL, OPT_RESUME},
		{"canonical", no_argument, NULL, OPT_CANON},
		{"extend", no_argument, NULL, OPT_EXTEND},
		{"help", no_argument, NULL, 'h'},
		{"version", no_argument, NULL, 'V'},
		{NULL, 0, NULL, 0},
	};
	const char *dir = NULL, *restart = NULL, *bench_size = NULL, *base = NULL;
	bool force = false, do_collect = false, do_resume = false, do_canon = false;
	bool extending = false;
	long threads = -1, steps = 0, repeat = 5;
	bool bench_opts = false;   /* --steps or --repeat given */
	int c, nsets = 0;

	opterr = 0;
	while ((c = getopt_long(argc, argv, ":s:o:r:fj:qhV", longopts, NULL)) != -1) {
		switch (c) {
		case 's': sets[nsets++] = optarg; break;
		case 'o': dir = optarg; break;
		case 'r': restart = optarg; break;
		case 'f': force = true; break;
		case 'q': fe.quiet = true; break;
		case 'j':
			if (hct_parse_long(optarg, &threads) || threads < 0 || threads > 4096)
				return usage_error("--threads '%s': expected an integer in 0..4096",
						   optarg);
			break;
		case OPT_BENCH: bench_size = optarg; break;
		case OPT_SWEEP: base = optarg; break;
		case OPT_COLLECT: do_collect = true; break;
		case OPT_RESUME: do_resume = true; break;
		case OPT_CANON: do_canon = true; break;
		case OPT_EXTEND: extending = true; break;
		case OPT_STEPS:
			bench_opts = true;
			if (hct_parse_long(optarg, &steps) || steps < 1 || steps > BENCH_MAX_UPDATES)
				return usage_error("--steps '%s': expected an integer in 1..%ld",
						   optarg, BENCH_MAX_UPDATES);
			break;
		case OPT_REPEAT:
			bench_opts = true;
			if (hct_parse_long(optarg, &repeat) || repeat < 1 || repeat > 1000)
				return usage_error("--repeat '%s': expected an integer in 1..1000",
						   optarg);
			break;
		case 'h':
			help();
			return hct_front_written(&fe);
		case 'V':
			return hct_front_version(&fe);
		default:
			return hct_front_bad_option(&fe, argv[optind - 1], ":s:o:r:fj:qhV");
		}
	}
	const int nmodes = !!bench_size + !!base + do_collect + do_canon;
	if (nmodes > 1)
		return usage_error("--bench, --sweep, --collect and --canonical: give one");
	if (do_resume && (nmodes || restart))
		return usage_error("--resume is for a run (it finds the checkpoint itself): not with "
				   "%s", restart ? "--restart" : base ? "--sweep" : do_collect ?
				   "--collect" : do_canon ? "--canonical" : "--bench");
	if (extending && !base)
		return usage_error("--extend is for --sweep");
	if (bench_opts && !bench_size)
		return usage_error("--steps and --repeat are for --bench (a run's length is its "
				   "[run] steps: -s run.steps=N)");
	if (base) {
		if (optind < argc)
			return usage_error("--sweep takes one base scene ('%s' too)", argv[optind]);
		return sweep(argv[0], base, sets, nsets, dir, force, extending, threads);
	}
	if (do_collect) {
		if (nsets || dir || restart || force || threads >= 0)
			return usage_error("--collect takes no %s", nsets ? "-s" : dir ? "-o" :
					   restart ? "--restart" : force ? "--force" : "--threads");
		return collect(argv + optind, argc - optind);
	}
	const bool dir_given = dir != NULL;
	if (!dir)
		dir = ".";
	if (bench_size) {
		if (optind < argc)
			return usage_error("--bench takes no scene ('%s')", argv[optind]);
		if (nsets || restart || force || dir_given)
			return usage_error("--bench takes no %s (it times the kernel alone)",
					   nsets ? "-s" : restart ? "--restart" : force ? "--force" :
					   "-o");
		return bench(bench_size, threads < 0 ? 0 : threads, steps, repeat);
	}
	if (optind >= argc)
		return usage_error("no scene file given");
	if (optind + 1 < argc)
		return usage_error("unexpected argument '%s'", argv[optind + 1]);
	const char *scene = argv[optind];

	/* The scene file, then -s, --force and --threads on top of it. */
	struct hct_ini *ini;
	struct hct_lbm_scene sc;
	int st = hct_ini_alloc(&ini);
	if (!st)
		st = hct_ini_read_file(ini, scene);
	for (int k = 0; k < nsets && !st; k++)
		st = hct_ini_override(ini, sets[k]);
	if (!st && force)
		st = hct_ini_override(ini, "run.unsafe=yes");
	if (!st && threads >= 0) {
		char buf[64];
		snprintf(buf, sizeof buf, "run.threads=%ld", threads);
		st = hct_ini_override(ini, buf);
	}
	if (!st)
		st = hct_lbm_scene_from_ini(ini, scene, &sc);
	if (st) {
		hct_ini_free(ini);
		return fail(st == HCT_ENOMEM ? 1 : 2, "%s", hct_errmsg());
	}
	if ((st = hct_lbm_scene_check_ini(ini, &sc))) {
		hct_ini_free(ini);
		return fail(2, "%s", hct_errmsg());
	}
	hct_ini_free(ini);
	if (do_canon)
		return canonical(&sc);
	char ckpt[1100];
	if (do_resume) {
		int rc, done;
		if (mkdir(dir, 0777) != 0 && errno != EEXIST)
			return fail(1, "-o %s: cannot create the directory: %s", dir, strerror(errno));
		if ((done = resume(&sc, dir, &restart, ckpt, sizeof ckpt, &rc)))
			return rc;
	}
	/* A warning (none with --quiet): the summary's comment lines say the
	 * same (the factor, U_max and steps asked, and those run). */
	if (sc.has_cells && sc.cells.lowered)
		hct_front_warn(&fe, "Ca = %.6g asks for kappa = eta gammadot R^3/Ca beyond the "
			       "bending limit of the explicit coupling at U_max = %.6g: the drive is "
			       "lowered %.4g times to U_max = %.6g (kappa = %.6g), and steps, warmup "
			       "and sample raised as many times (steps %ld -> %ld) for the same "
			       "strain", sc.cells.ca, sc.cells.umax_asked, sc.cells.factor, sc.umax,
			       sc.cells.p.membrane.kappa, sc.cells.steps_asked, sc.run.steps);
	if (sc.run.sample > 0 && sc.run.warmup > 0 && sc.run.warmup >= sc.run.steps)
		hct_front_warn(&fe, "[run] warmup = %ld is not below steps = %ld: no sample will be "
			       "taken (series.tsv stays empty%s)", sc.run.warmup, sc.run.steps,
			       sc.has_cells ? ", the cells' summary has flag 1" :
			       sc.run.tol > 0.0 ? ", the steady-state test never runs" : "");
	const double strain = sc.cells.gammadot * (double)sc.run.steps;
	if (sc.run.rel_err > 0.0 && sc.run.min_strain > strain)
		hct_front_warn(&fe, "[run] min_strain = %.6g is beyond the strain of the run, "
			       "gammadot steps = %.6g: the rel_err stop will not end it",
			       sc.run.min_strain, strain);

	/* Without an explicit thread count, let the OpenMP runtime use fewer
	 * threads when the machine is busy: a step synchronises every thread
	 * once, and a thread that has lost its core stalls the others (on
	 * a busy machine, by tens of times).  The results do not depend on
	 * the number of threads. */
	if (sc.run.threads == 0)
		omp_set_dynamic(1);

	struct hct_lbm_sim *sim;
	if ((st = hct_lbm_sim_alloc(&sim, &sc, dir)))
		return fail(st == HCT_EINVAL ? 2 : 1, "%s", hct_errmsg());
	if (restart && (st = hct_lbm_sim_restart(sim, restart))) {
		hct_lbm_sim_free(sim);
		return fail(st == HCT_ENOMEM ? 1 : 2, "--restart: %s", hct_errmsg());
	}
	if (restart && hct_lbm_sim_stats(sim)->restart_unchecked)
		hct_front_warn(&fe, "%s was written by an earlier hct-lbm, without its scene: only "
			       "its lattice, tau, force and number of cells were checked against "
			       "this scene", restart);

	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);

	struct hct_lbm_hooks hooks = {&stop_signal, NULL, NULL, 0.5};
	hct_front_progress_start(&fe, "steps", (size_t)sc.run.steps);
	if (fe.prog_on)
		hooks.progress = progress;
	struct hct_lbm_result r;
	st = hct_lbm_sim_run(sim, &hooks, &r);
	hct_front_progress_end(&fe);
	if (st) {
		hct_lbm_sim_free(sim);
		if (st == HCT_EINTR)
			return fail(1, "%s: %s", r.signal == SIGINT ? "SIGINT" : "SIGTERM",
				    hct_errmsg());
		return fail(1, "%s", hct_errmsg());
	}
	/* The summary reaches stdout whole or not at all. */
	struct hct_table t;
	if ((st = hct_front_table(&fe, &t, false))) {
		hct_lbm_sim_free(sim);
		return fail(1, "%s", hct_errmsg());
	}
	st = hct_lbm_sim_summary(sim, &r, t.out, prog);
	/* The mark of a finished run for the next --resume: whole or absent. */
	if (!st && do_resume && (st = hct_lbm_summary_write(sim, &r, dir, prog))) {
		hct_lbm_sim_free(sim);
		hct_table_discard(&t);
		return fail(1, "%s", hct_errmsg());
	}
	hct_lbm_sim_free(sim);
	return hct_front_commit(&fe, &t, st, 1);
}

int main(int argc, char **argv)
{
	/* The -s assignments, at most one per argument. */
	const char **sets = calloc((size_t)argc + 1, sizeof *sets);
	hct_front_init(&fe, prog);
	if (!sets)
		return fail(1, "no memory");
	int rc = run(argc, argv, sets);
	free(sets);
	return rc;
}
