/* sim.c — the channel simulation: lattice, optional stages and the run
 * loop (sim.h).  Between two blocks of kernel steps the loop runs, in
 * this order and only when due, the guards (NaN, runaway velocity, mass
 * drift), the sample (series row and steady-state test), the VTK snapshot,
 * the checkpoint and the stop request.  A stage whose section is absent
 * has a NULL pointer here and costs nothing: the kernel then runs in
 * blocks as long as the guard interval.
 */
#include "lbm/sim.h"
#include "lbm/analytic.h"
#include "lbm/checkpoint.h"
#include "lbm/vtk.h"
#include "core/clock.h"
#include "core/status.h"
#include "core/table.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#ifndef HCT_VERSION
#define HCT_VERSION "unknown"
#endif

struct output_stage {
	struct hct_lbm_output_opts o;
	FILE *series;
	struct hct_table st;
	double *profile;        /* ny */
};

struct ckpt_stage {
	struct hct_lbm_ckpt_opts o;
	char path[1100];
	bool written;           /* a good checkpoint exists at path */
};

struct hct_lbm_sim {
	struct hct_lbm_scene sc;
	char dir[1024];
	struct hct_lbm *lat;
	struct output_stage *out;   /* [output] */
	struct hct_lbm_vtk *vtk;    /* [output] vtk > 0 */
	struct ckpt_stage *ckpt;    /* [checkpoint] */
	struct hct_lbm_ckpt_meta meta;
	struct hct_lbm_sim_stats stats;
	double nodes;
};

static int guard(struct hct_lbm_sim *s, const struct hct_lbm_obs *o);

static int join(char *buf, size_t size, const char *dir, const char *name)
{
	int n = name[0] == '/' ? snprintf(buf, size, "%s", name)
			       : snprintf(buf, size, "%s/%s", dir, name);
	if (n < 0 || (size_t)n >= size)
		return hct_error(HCT_EINVAL, "%.48s.../%.48s...: path longer than %zu bytes "
				 "(output directory and file name)", dir, name, size - 1);
	return HCT_OK;
}

static int make_dir(const char *dir)
{
	struct stat sb;
	if (stat(dir, &sb) == 0) {
		if (!S_ISDIR(sb.st_mode))
			return hct_error(HCT_EIO, "%s: exists and is not a directory", dir);
		return HCT_OK;
	}
	if (mkdir(dir, 0777) != 0 && errno != EEXIST)
		return hct_error(HCT_EIO, "%s: cannot create the output directory: %s", dir,
				 strerror(errno));
	return HCT_OK;
}

int hct_lbm_sim_alloc(struct hct_lbm_sim **out, const struct hct_lbm_scene *sc, const char *dir)
{
	struct hct_lbm_sim *s;
	int st;
	*out = NULL;
	if (strlen(dir) >= sizeof s->dir)
		return hct_error(HCT_EINVAL, "-o %.60s...: output directory name longer than %zu bytes",
				 dir, sizeof s->dir - 1);
	if (!(s = calloc(1, sizeof *s)))
		return hct_error(HCT_ENOMEM, "no memory for the simulation");
	s->sc = *sc;
	strcpy(s->dir, dir);
	s->nodes = (double)sc->lattice.nx * (double)sc->lattice.ny;
	if ((st = hct_lbm_alloc(&s->lat, &sc->lattice)))
		goto fail;
	if (sc->has_output || sc->has_checkpoint) {
		if ((st = make_dir(dir)))
			goto fail;
	}
	if (sc->has_output) {
		if (!(s->out = calloc(1, sizeof *s->out)) ||
		    !(s->out->profile = malloc((size_t)sc->lattice.ny * sizeof(double)))) {
			st = hct_error(HCT_ENOMEM, "no memory for the output stage");
			goto fail;
		}
		s->out->o = sc->output;
		if (sc->output.vtk > 0 && (st = hct_lbm_vtk_alloc(&s->vtk, s->lat)))
			goto fail;
	}
	if (sc->has_checkpoint) {
		if (!(s->ckpt = calloc(1, sizeof *s->ckpt))) {
			st = hct_error(HCT_ENOMEM, "no memory for the checkpoint stage");
			goto fail;
		}
		s->ckpt->o = sc->checkpoint;
		if ((st = join(s->ckpt->path, sizeof s->ckpt->path, dir, sc->checkpoint.file)))
			goto fail;
	}
	struct hct_lbm_obs o;
	hct_lbm_observe(s->lat, &o);
	s->meta.dmass0 = o.dmass;
	s->meta.flux_prev = 0.0;
	s->meta.sample_prev = -1;
	*out = s;
	return HCT_OK;
fail:
	hct_lbm_sim_free(s);
	return st;
}

void hct_lbm_sim_free(struct hct_lbm_sim *s)
{
	if (!s)
		return;
	if (s->out) {
		if (s->out->series)
			fclose(s->out->series);
		free(s->out->profile);
		free(s->out);
	}
	hct_lbm_vtk_free(s->vtk);
	free(s->ckpt);
	hct_lbm_free(s->lat);
	free(s);
}

int hct_lbm_sim_restart(struct hct_lbm_sim *s, const char *path)
{
	int st = hct_lbm_ckpt_read(path, s->lat, &s->meta);
	if (st)
		return st;
	if (hct_lbm_time(s->lat) > s->sc.run.steps)
		return hct_error(HCT_EINVAL, "%s: at step %ld, beyond the scene's [run] steps = %ld",
				 path, hct_lbm_time(s->lat), s->sc.run.steps);
	/* The restored state must pass the guards the run applies, now, not
	 * at the first guard step or when the tables are written. */
	struct hct_lbm_obs o;
	hct_lbm_observe(s->lat, &o);
	s->stats.observations++;
	if ((st = guard(s, &o)))
		return hct_error_prefix(HCT_EINVAL, "%s: the restored state fails the run's guards: ",
					path);
	return HCT_OK;
}

struct hct_lbm *hct_lbm_sim_lattice(struct hct_lbm_sim *s)
{
	return s->lat;
}

const struct hct_lbm_sim_stats *hct_lbm_sim_stats(const struct hct_lbm_sim *s)
{
	return &s->stats;
}

bool hct_lbm_sim_has_output(const struct hct_lbm_sim *s)
{
	return s->out != NULL;
}

bool hct_lbm_sim_has_vtk(const struct hct_lbm_sim *s)
{
	return s->vtk != NULL;
}

bool hct_lbm_sim_has_checkpoint(const struct hct_lbm_sim *s)
{
	return s->ckpt != NULL;
}

static const char *coll_name(enum hct_lbm_collision c)
{
	return c == HCT_LBM_BGK ? "bgk" : "trt";
}

/* The parameter comment lines every table of a run starts with. */
static void comments(struct hct_table *t, const struct hct_lbm_sim *s, const char *tool,
		     const char *what)
{
	const struct hct_lbm_scene *sc = &s->sc;
	static const char *const drive[] = {"g", "umax", "reynolds"};
	hct_table_comment(t, "%s %s: %s", tool, HCT_VERSION, what);
	hct_table_comment(t, "lattice units: dx = dt = 1, c_s^2 = 1/3, nu = (tau - 1/2)/3");
	hct_table_comment(t, "lattice: W = %ld L = %ld tau = %.10g collision = %s magic = %.10g",
			  sc->lattice.ny, sc->lattice.nx, sc->lattice.tau,
			  coll_name(sc->lattice.collision), sc->lattice.magic);
	hct_table_comment(t, "drive: %s = %.10g -> g = %.10g nu = %.10g U_max = %.10g "
			  "Mach = %.10g Re = %.10g", drive[sc->drive.kind], sc->drive.value,
			  sc->lattice.gx, sc->nu, sc->umax, sc->mach, sc->reynolds);
	hct_table_comment(t, "run: steps = %ld warmup = %ld sample = %ld tol = %.10g check = %ld "
			  "umax_stop = %.10g mass_tol = %.10g unsafe = %s threads = %d",
			  sc->run.steps, sc->run.warmup, sc->run.sample, sc->run.tol,
			  sc->run.check, sc->run.umax_stop, sc->run.mass_tol,
			  sc->run.unsafe ? "yes" : "no", sc->run.threads);
}

int hct_lbm_sim_summary(const struct hct_lbm_sim *s, const struct hct_lbm_result *r,
			FILE *out, const char *tool)
{
	static const char *const cols[] = {
		"W", "L", "tau", "collision", "magic", "g", "nu", "Re", "Mach", "steps",
		"Q_T", "Q_0", "Q_exact", "U_max", "U_max_exact", "mass_drift", "MLUPS",
		"wall_s", "converged"};
	const struct hct_lbm_scene *sc = &s->sc;
	struct hct_table t;
	double v[] = {
		(double)sc->lattice.ny, (double)sc->lattice.nx, sc->lattice.tau,
		(double)sc->lattice.collision, sc->lattice.magic, sc->lattice.gx, sc->nu,
		sc->reynolds, sc->mach, (double)r->step, r->obs.flux, r->flux0, r->flux_exact,
		r->obs.umax, sc->umax, r->mass_drift, r->mlups, r->wall, r->converged ? 1.0 : 0.0};
	hct_table_init(&t, out);
	comments(&t, s, tool, "summary of a channel run");
	hct_table_comment(&t, "collision: 0 = trt, 1 = bgk; Q_T = (1/L) sum u_x (measured flux), "
			  "Q_0 = g W^3/(12 nu), Q_exact = the same node sum of the analytic start-up profile");
	hct_table_comment(&t, "U_max = max |u|, mass_drift = (M - M_0)/M_0, "
			  "MLUPS = node updates per microsecond of this run");
	hct_table_columns(&t, sizeof cols / sizeof *cols, cols);
	hct_table_row(&t, v);
	return hct_table_finish(&t);
}

static int series_open(struct hct_lbm_sim *s)
{
	static const char *const cols[] = {"step", "Q", "Q_exact", "mass", "mass_drift", "umax"};
	char path[1100];
	int st;
	if ((st = join(path, sizeof path, s->dir, "series.tsv")))
		return st;
	if (!(s->out->series = fopen(path, "w")))
		return hct_error(HCT_EIO, "%s: cannot create: %s", path, strerror(errno));
	hct_table_init(&s->out->st, s->out->series);
	comments(&s->out->st, s, "hct-lbm", "time series");
	hct_table_comment(&s->out->st, "Q = (1/L) sum u_x, Q_exact = node sum of the analytic start-up profile, "
			  "mass = sum rho, mass_drift = (M - M_0)/M_0, umax = max |u|");
	return hct_table_columns(&s->out->st, sizeof cols / sizeof *cols, cols);
}

static int series_close(struct hct_lbm_sim *s)
{
	int st = HCT_OK;
	if (s->out && s->out->series) {
		st = hct_table_finish(&s->out->st);
		if (fclose(s->out->series) != 0 && !st)
			st = hct_error(HCT_EIO, "series.tsv: write error");
		s->out->series = NULL;
	}
	return st;
}

static double drift(const struct hct_lbm_sim *s, const struct hct_lbm_obs *o)
{
	return (o->dmass - s->meta.dmass0) / (s->nodes + s->meta.dmass0);
}

static int guard(struct hct_lbm_sim *s, const struct hct_lbm_obs *o)
{
	char kept[1200] = "";
	int st = HCT_OK;
	double d = drift(s, o);
	if (s->ckpt && s->ckpt->written)
		snprintf(kept, sizeof kept, "; the last good checkpoint %s is kept", s->ckpt->path);
	if (!o->finite)
		st = hct_error(HCT_EUNSTABLE, "step %ld: populations are no longer finite (NaN): "
			       "the run is unstable (tau = %.6g, Mach = %.4g)%s", o->step,
			       s->sc.lattice.tau, s->sc.mach, kept);
	else if (!(o->umax <= s->sc.run.umax_stop))
		st = hct_error(HCT_EUNSTABLE, "step %ld: runaway velocity max|u| = %.6g > "
			       "umax_stop = %.6g (expected U_max = %.6g)%s", o->step, o->umax,
			       s->sc.run.umax_stop, s->sc.umax, kept);
	else if (!(fabs(d) <= s->sc.run.mass_tol))
		st = hct_error(HCT_EUNSTABLE, "step %ld: mass drift %.6g exceeds mass_tol = %.6g%s",
			       o->step, d, s->sc.run.mass_tol, kept);
	return st;
}

static int write_ckpt(struct hct_lbm_sim *s)
{
	int st = hct_lbm_ckpt_write(s->ckpt->path, s->lat, &s->meta);
	if (st)
		return st;
	s->ckpt->written = true;
	s->stats.checkpoints++;
	return HCT_OK;
}

static bool stop_requested(const struct hct_lbm_hooks *hooks)
{
	return hooks && hooks->stop && *hooks->stop;
}

/* The stop request honoured at step t of end: the checkpoint (unless
 * one of this step exists), the message, HCT_EINTR. */
static int interrupt(struct hct_lbm_sim *s, const struct hct_lbm_hooks *hooks, long t, long end,
		     bool saved, const char *during, struct hct_lbm_result *r)
{
	int st;
	r->signal = (int)*hooks->stop;
	if (s->ckpt && !saved && (st = write_ckpt(s)))
		return st;
	if (s->ckpt)
		return hct_error(HCT_EINTR, "interrupted at step %ld of %ld%s; checkpoint written "
				 "to %s (continue with --restart %s)", t, end, during, s->ckpt->path,
				 s->ckpt->path);
	return hct_error(HCT_EINTR, "interrupted at step %ld of %ld%s; the scene has no "
			 "[checkpoint] section: state not saved", t, end, during);
}

/* The wall time of a block of steps between two looks at the clock and
 * the stop flag. */
#define BLOCK_SECONDS 0.1

/* Rows between two looks at the stop flag while writing the profile. */
#define PROFILE_BLOCK 65536

static int write_profile(struct hct_lbm_sim *s, long step, const struct hct_lbm_hooks *hooks,
			 bool *stopped)
{
	static const char *const cols[] = {"y", "u_x", "u_exact", "error"};
	const double W = (double)s->sc.lattice.ny, g = s->sc.lattice.gx, nu = s->sc.nu;
	char path[1100];
	struct hct_table t;
	FILE *f;
	int st;
	if ((st = join(path, sizeof path, s->dir, "profile.tsv")))
		return st;
	if (!(f = fopen(path, "w")))
		return hct_error(HCT_EIO, "%s: cannot create: %s", path, strerror(errno));
	hct_lbm_profile(s->lat, s->out->profile);
	hct_table_init(&t, f);
	comments(&t, s, "hct-lbm", "velocity profile across the channel");
	hct_table_comment(&t, "step = %ld; y = j + 1/2 (walls at 0 and W), u_x averaged over x, "
			  "u_exact = start-up solution from rest at this step", step);
	hct_table_columns(&t, 4, cols);
	for (long j = 0; j < s->sc.lattice.ny && !st; j++) {
		if (j % PROFILE_BLOCK == PROFILE_BLOCK - 1 && stop_requested(hooks)) {
			*stopped = true;
			break;
		}
		double y = (double)j + 0.5;
		double ue = hct_lbm_startup_u(g, nu, W, y, (double)step,
						      &s->stats.analytic_terms);
		double v[4] = {y, s->out->profile[j], ue, s->out->profile[j] - ue};
		st = hct_table_row(&t, v);
	}
	int fst = hct_table_finish(&t);
	if (fclose(f) != 0 && !fst)
		fst = hct_error(HCT_EIO, "%s: write error", path);
	if (*stopped)
		unlink(path);   /* no half profile that looks like a whole one */
	return st ? st : fst;
}

static int write_summary(struct hct_lbm_sim *s, const struct hct_lbm_result *r)
{
	char path[1100];
	FILE *f;
	int st;
	if ((st = join(path, sizeof path, s->dir, "summary.tsv")))
		return st;
	if (!(f = fopen(path, "w")))
		return hct_error(HCT_EIO, "%s: cannot create: %s", path, strerror(errno));
	st = hct_lbm_sim_summary(s, r, f, "hct-lbm");
	if (fclose(f) != 0 && !st)
		st = hct_error(HCT_EIO, "%s: write error", path);
	return st;
}

static long next_mult(long t, long k)
{
	return (t / k + 1) * k;
}

/* The first sampling step after t: a multiple of sample at or after warmup. */
static long next_sample(const struct hct_lbm_run_opts *r, long t)
{
	long m = next_mult(t, r->sample);
	if (m < r->warmup)
		m = (r->warmup + r->sample - 1) / r->sample * r->sample;
	return m;
}

/* A sample: series row, then the steady-state test. */
static int sample(struct hct_lbm_sim *s, const struct hct_lbm_obs *o, bool *converged)
{
	const double g = s->sc.lattice.gx;
	int st = HCT_OK;
	if (s->out && s->out->series) {
		double v[6] = {(double)o->step, o->flux,
			       hct_lbm_startup_flux_nodes(g, s->sc.nu, s->sc.lattice.ny, (double)o->step,
							  &s->stats.analytic_terms),
			       o->mass,
			       drift(s, o), o->umax};
		st = hct_table_row(&s->out->st, v);
		s->stats.series_rows++;
	}
	if (s->sc.run.tol > 0.0 && s->meta.sample_prev >= 0 && s->meta.sample_prev < o->step) {
		double dq = fabs(o->flux - s->meta.flux_prev), q = fabs(o->flux);
		*converged = dq <= s->sc.run.tol * q;
	}
	s->meta.flux_prev = o->flux;
	s->meta.sample_prev = o->step;
	return st;
}

static void fill_result(struct hct_lbm_sim *s, struct hct_lbm_result *r,
			const struct hct_lbm_obs *o, long t0, double wall)
{
	const double W = (double)s->sc.lattice.ny, g = s->sc.lattice.gx;
	r->step = hct_lbm_time(s->lat);
	r->steps_run = r->step - t0;
	r->wall = wall;
	r->mlups = wall > 0 ? s->nodes * (double)r->steps_run / wall / 1e6 : 0.0;
	r->obs = *o;
	r->mass_drift = drift(s, o);
	r->flux0 = hct_lbm_poiseuille_flux(g, s->sc.nu, W);
	r->flux_exact = hct_lbm_startup_flux_nodes(g, s->sc.nu, s->sc.lattice.ny, (double)r->step,
						    &s->stats.analytic_terms);
	if (s->ckpt && s->ckpt->written)
		snprintf(r->checkpoint, sizeof r->checkpoint, "%s", s->ckpt->path);
}

int hct_lbm_sim_run(struct hct_lbm_sim *s, const struct hct_lbm_hooks *hooks,
		    struct hct_lbm_result *r)
{
	const struct hct_lbm_run_opts *ro = &s->sc.run;
	const long end = ro->steps, t0 = hct_lbm_time(s->lat);
	const long vtk_every = s->vtk ? s->out->o.vtk : 0;
	const long ck_every = s->ckpt ? s->ckpt->o.every : 0;
	const double ck_seconds = s->ckpt ? s->ckpt->o.seconds : 0.0;
	const bool watch = (hooks && (hooks->stop || hooks->progress)) || ck_seconds > 0;
	/* Blocks of about BLOCK_SECONDS when something must be looked at on
	 * the clock, sized from the speed of the last block (a fixed number
	 * of updates lasts seconds on a loaded machine), starting from 2^20
	 * updates and at most doubling, at least one step.  How the steps
	 * are split does not change the results. */
	long block = LONG_MAX;
	if (watch)
		block = (long)fmax(1.0, 1048576.0 / s->nodes);
	double w0 = hct_clock_now(), last_prog = w0, last_ck = w0;
	bool converged = false;
	struct hct_lbm_obs o;
	long t = t0;
	int st = HCT_OK;
	char vtkpath[1100];

	memset(r, 0, sizeof *r);
	if (s->out && s->out->o.series && (st = series_open(s)))
		goto done;
	hct_lbm_observe(s->lat, &o);
	s->stats.observations++;
	if ((st = guard(s, &o)))
		goto done;
	if (ro->sample > 0 && t % ro->sample == 0 && t >= ro->warmup && s->meta.sample_prev != t &&
	    (st = sample(s, &o, &converged)))
		goto done;
	if (t == 0 && s->vtk) {
		if ((st = join(vtkpath, sizeof vtkpath, s->dir, "field_00000000.vtk")) ||
		    (st = hct_lbm_vtk_write(s->vtk, s->lat, vtkpath)))
			goto done;
		s->stats.vtk_files++;
	}
	while (t < end && !converged) {
		long n = end - t;
		long m = next_mult(t, ro->check) - t;
		if (m < n)
			n = m;
		if (ro->sample > 0 && (m = next_sample(ro, t) - t) < n)
			n = m;
		if (vtk_every > 0 && (m = next_mult(t, vtk_every) - t) < n)
			n = m;
		if (ck_every > 0 && (m = next_mult(t, ck_every) - t) < n)
			n = m;
		if (block < n)
			n = block;
		double wb = watch ? hct_clock_now() : 0.0;
		hct_lbm_step(s->lat, n);
		s->stats.kernel_calls++;
		s->stats.kernel_steps += n;
		t += n;

		double w = hct_clock_now();
		if (watch) {
			double fit = w > wb ? (double)n * BLOCK_SECONDS / (w - wb) : 2.0 * (double)block;
			block = (long)fmax(1.0, fmin(fit, 2.0 * (double)block));
		}
		bool stop = stop_requested(hooks);
		bool is_sample = ro->sample > 0 && t % ro->sample == 0 && t >= ro->warmup;
		bool is_vtk = vtk_every > 0 && t % vtk_every == 0;
		bool is_ck = (ck_every > 0 && t % ck_every == 0) ||
			     (ck_seconds > 0 && w - last_ck >= ck_seconds);
		bool is_check = t % ro->check == 0 || t == end;
		if (is_check || is_sample || is_vtk || is_ck || stop) {
			hct_lbm_observe(s->lat, &o);
			s->stats.observations++;
			if ((st = guard(s, &o)))
				goto done;
		}
		if (is_sample && (st = sample(s, &o, &converged)))
			goto done;
		if (is_vtk) {
			snprintf(vtkpath, sizeof vtkpath, "field_%08ld.vtk", t);
			char full[1100];
			if ((st = join(full, sizeof full, s->dir, vtkpath)) ||
			    (st = hct_lbm_vtk_write(s->vtk, s->lat, full)))
				goto done;
			s->stats.vtk_files++;
		}
		if (is_ck && s->ckpt) {
			if ((st = write_ckpt(s)))
				goto done;
			last_ck = w;
		}
		if (stop) {
			st = interrupt(s, hooks, t, end, is_ck, "", r);
			goto done;
		}
		if (hooks && hooks->progress && w - last_prog >= hooks->progress_every) {
			struct hct_lbm_progress p = {t, end, 0.0, 0.0};
			p.mlups = s->nodes * (double)(t - t0) / (w - w0) / 1e6;
			p.eta = (double)(end - t) * (w - w0) / (double)(t - t0);
			hooks->progress(hooks->ctx, &p);
			last_prog = w;
		}
	}
	if (o.step != t) {
		hct_lbm_observe(s->lat, &o);
		s->stats.observations++;
		if ((st = guard(s, &o)))
			goto done;
	}
	if (s->ckpt && s->ckpt->o.final && (st = write_ckpt(s)))
		goto done;
	if ((st = series_close(s)))
		goto done;
	fill_result(s, r, &o, t0, hct_clock_now() - w0);
	r->converged = converged;
	bool stopped = false;
	if (s->out && s->out->o.profile && (st = write_profile(s, t, hooks, &stopped)))
		goto done;
	if (stopped) {
		st = interrupt(s, hooks, t, end, s->ckpt && s->ckpt->o.final,
			       " while writing profile.tsv", r);
		goto done;
	}
	if (s->out && (st = write_summary(s, r)))
		goto done;
	return HCT_OK;
done:
	{
		int st2 = series_close(s);
		(void)st2;
	}
	fill_result(s, r, &o, t0, hct_clock_now() - w0);
	r->converged = converged;
	return st;
}
