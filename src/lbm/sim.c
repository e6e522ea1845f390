/* sim.c — the channel simulation: lattice, optional stages and the run
 * loop (sim.h).  Between two blocks of kernel steps the loop runs, in
 * this order and only when due, the guards (NaN, runaway velocity, mass
 * drift), the sample (series row and steady-state test), the VTK snapshot,
 * the checkpoint and the stop request.  A stage whose section is absent
 * has a NULL pointer here and costs nothing: the kernel then runs in
 * blocks as long as the guard interval.  With [cells] the block of steps
 * is the coupled immersed-boundary step of cells.h instead of the bare
 * kernel, and each sample also measures the cells (sim.h).
 */
#include "lbm/sim.h"
#include "lbm/analytic.h"
#include "lbm/cells.h"
#include "lbm/checkpoint.h"
#include "lbm/vtk.h"
#include "core/clock.h"
#include "core/series.h"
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

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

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

/* The cells' observables of a sample, in this order. */
enum { CS_QT, CS_QRBC, CS_HR, CS_ETA, CS_ELO, CS_EHI, CS_K };

struct cells_stage {
	struct hct_cells *c;
	long N, M, nx, ny;
	double ht;                  /* N pi R^2 / (L W) */
	size_t ns, cap;
	double *smp;                /* CS_K values per sample */
	long nprof;                 /* samples in the profile sums */
	double *prof_u, *prof_h;    /* ny sums of u_x and of the area fraction */
	double *row_u, *row_h;      /* ny scratch */
	double *col_lo, *col_hi;    /* nx scratch */
	struct hct_series *sq;      /* Q_rbc, for the [run] rel_err test */
};

struct hct_lbm_sim {
	struct hct_lbm_scene sc;
	char dir[1024];
	struct hct_lbm *lat;
	struct cells_stage *cells;  /* [cells] */
	struct output_stage *out;   /* [output] */
	struct hct_lbm_vtk *vtk;    /* [output] vtk > 0 */
	struct ckpt_stage *ckpt;    /* [checkpoint] */
	struct hct_lbm_ckpt_meta meta;
	struct hct_lbm_sim_stats stats;
	double nodes;
	char *text;                 /* the scene as a checkpoint continues it */
};

static int guard(struct hct_lbm_sim *s, const struct hct_lbm_obs *o);
static void cells_free(struct cells_stage *cs);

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
			return hct_error(HCT_EINVAL, "%s: exists and is not a directory", dir);
		return HCT_OK;
	}
	if (mkdir(dir, 0777) != 0 && errno != EEXIST)
		return hct_error(HCT_EIO, "%s: cannot create the output directory: %s", dir,
				 strerror(errno));
	return HCT_OK;
}

/* The cells placed as the scene says: at its positions, or at random
 * from its seed.  A placement that fails is the scene's fault:
 * HCT_EINVAL, named at the key that asked for it. */
static int place(struct hct_cells *c, const struct hct_lbm_cells_opts *o)
{
	int st = HCT_OK;
	if (o->nplaced > 0) {
		for (long k = 0; k < o->nplaced && !st; k++)
			st = hct_cells_place_one(c, k, o->x[k], o->y[k], o->angle[k]);
	} else {
		st = hct_cells_place_random(c, o->seed);
	}
	if (st)
		return st == HCT_ENOMEM ? st : hct_error_prefix(HCT_EINVAL, "%s", o->at_place);
	return HCT_OK;
}

/* The cells' stage: the suspension placed (place()). */
static int cells_alloc(struct hct_lbm_sim *s)
{
	const struct hct_lbm_cells_opts *o = &s->sc.cells;
	const long nx = s->sc.lattice.nx, ny = s->sc.lattice.ny;
	struct cells_stage *cs = calloc(1, sizeof *cs);
	int st;
	if (!cs)
		return hct_error(HCT_ENOMEM, "no memory for the cells");
	s->cells = cs;
	if ((st = hct_cells_alloc(&cs->c, &o->p, o->count, &s->sc.lattice)))
		return st == HCT_ENOMEM ? st : hct_error_prefix(HCT_EINVAL, "%s", o->at_place);
	cs->N = o->count;
	cs->M = hct_cells_rest(cs->c)->nodes;
	cs->nx = nx;
	cs->ny = ny;
	cs->ht = (double)cs->N * M_PI * o->p.R * o->p.R / ((double)nx * (double)ny);
	cs->prof_u = calloc((size_t)ny, sizeof(double));
	cs->prof_h = calloc((size_t)ny, sizeof(double));
	cs->row_u = calloc((size_t)ny, sizeof(double));
	cs->row_h = calloc((size_t)ny, sizeof(double));
	cs->col_lo = calloc((size_t)nx, sizeof(double));
	cs->col_hi = calloc((size_t)nx, sizeof(double));
	if (!cs->prof_u || !cs->prof_h || !cs->row_u || !cs->row_h || !cs->col_lo || !cs->col_hi)
		return hct_error(HCT_ENOMEM, "no memory for the cells' measurements");
	if ((st = place(cs->c, o)))
		return st;
	double *fx, *fy;
	return hct_lbm_force_field(s->lat, &fx, &fy);
}

/* Contract: see sim.h. */
int hct_lbm_sim_check_placement(const struct hct_lbm_scene *sc)
{
	const struct hct_lbm_cells_opts *o = &sc->cells;
	struct hct_cells *c;
	int st;
	if (!sc->has_cells)
		return HCT_OK;
	if ((st = hct_cells_alloc(&c, &o->p, o->count, &sc->lattice)))
		return st == HCT_ENOMEM ? st : hct_error_prefix(HCT_EINVAL, "%s", o->at_place);
	st = place(c, o);
	hct_cells_free(c);
	return st;
}

static void cells_free(struct cells_stage *cs)
{
	if (!cs)
		return;
	hct_cells_free(cs->c);
	hct_series_free(cs->sq);
	free(cs->smp);
	free(cs->prof_u);
	free(cs->prof_h);
	free(cs->row_u);
	free(cs->row_h);
	free(cs->col_lo);
	free(cs->col_hi);
	free(cs);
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
	if ((st = hct_lbm_alloc(&s->lat, &sc->lattice)) ||
	    (st = hct_lbm_scene_text(sc, HCT_LBM_SCENE_CONTINUED, &s->text)))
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
	if (sc->has_cells && (st = cells_alloc(s)))
		goto fail;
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
	cells_free(s->cells);
	free(s->ckpt);
	hct_lbm_free(s->lat);
	free(s->text);
	free(s);
}

/* The extension of a checkpoint with cells, doubles:
 *   N, M, x[NM], y[NM]               the cells' nodes
 *   fx[nx ny], fy[nx ny]             the force field of the last step
 *   ns, samples[CS_K ns]             the measurements so far
 *   nprof, prof_u[ny], prof_h[ny]    the profile sums
 * Everything the coupled step and the summary need: a restart continues
 * bitwise as the uninterrupted run, and reports the same means.  (The
 * node velocities of the last step are not kept: a sample reads them,
 * and the restart's step is never sampled again, the run's bookkeeping
 * saying it was.) */
static size_t ext_size(const struct cells_stage *cs, size_t ns)
{
	const size_t nm = (size_t)(cs->N * cs->M), nn = (size_t)(cs->nx * cs->ny);
	return 2 + 2 * nm + 2 * nn + 1 + CS_K * ns + 1 + 2 * (size_t)cs->ny;
}

static int ext_pack(struct hct_lbm_sim *s, double **out, size_t *n)
{
	struct cells_stage *cs = s->cells;
	const size_t nm = (size_t)(cs->N * cs->M), nn = (size_t)(cs->nx * cs->ny);
	const size_t ny = (size_t)cs->ny;
	double *e = malloc(ext_size(cs, cs->ns) * sizeof(double)), *fx, *fy, *q;
	if (!e)
		return hct_error(HCT_ENOMEM, "no memory for the cells' checkpoint");
	hct_lbm_force_field(s->lat, &fx, &fy);
	q = e;
	*q++ = (double)cs->N;
	*q++ = (double)cs->M;
	const double *parts[] = {hct_cells_x(cs->c), hct_cells_y(cs->c)};
	for (int k = 0; k < 2; k++, q += nm)
		memcpy(q, parts[k], nm * sizeof(double));
	memcpy(q, fx, nn * sizeof(double));
	memcpy(q += nn, fy, nn * sizeof(double));
	q += nn;
	*q++ = (double)cs->ns;
	if (cs->ns)
		memcpy(q, cs->smp, CS_K * cs->ns * sizeof(double));
	q += CS_K * cs->ns;
	*q++ = (double)cs->nprof;
	memcpy(q, cs->prof_u, ny * sizeof(double));
	memcpy(q += ny, cs->prof_h, ny * sizeof(double));
	*out = e;
	*n = ext_size(cs, cs->ns);
	return HCT_OK;
}

static int grow_samples(struct cells_stage *cs, size_t need)
{
	if (need <= cs->cap)
		return HCT_OK;
	size_t cap = cs->cap ? cs->cap : 256;
	while (cap < need)
		cap *= 2;
	double *v = realloc(cs->smp, cap * CS_K * sizeof(double));
	if (!v)
		return hct_error(HCT_ENOMEM, "no memory for %zu samples of the cells", need);
	cs->smp = v;
	cs->cap = cap;
	return HCT_OK;
}

/* The cells' state from the extension e[0..n-1] of path: HCT_EINVAL
 * when it was written for other cells or without them, HCT_EIO when it
 * does not hold together. */
static int ext_unpack(struct hct_lbm_sim *s, const char *path, const double *e, size_t n)
{
	struct cells_stage *cs = s->cells;
	const size_t nm = (size_t)(cs->N * cs->M), nn = (size_t)(cs->nx * cs->ny);
	const size_t ny = (size_t)cs->ny;
	if (!e)
		return hct_error(HCT_EINVAL, "%s: written by a run without cells; the scene has "
				 "[cells]", path);
	if (n < 2 || e[0] != (double)cs->N || e[1] != (double)cs->M)
		return hct_error(HCT_EINVAL, "%s: written for other cells (count, nodes) than the "
				 "scene's %ld cells of %ld nodes", path, cs->N, cs->M);
	const size_t at_ns = 2 + 2 * nm + 2 * nn;
	if (n < at_ns + 1 || !(e[at_ns] >= 0.0 && e[at_ns] <= 1e15) ||
	    e[at_ns] != floor(e[at_ns]) || n != ext_size(cs, (size_t)e[at_ns]))
		return hct_error(HCT_EIO, "%s: the cells' part has the wrong size", path);
	const size_t ns = (size_t)e[at_ns];
	const double nprof = e[at_ns + 1 + CS_K * ns];
	if (!(nprof >= 0.0 && nprof <= (double)ns) || nprof != floor(nprof))
		return hct_error(HCT_EIO, "%s: damaged cells' bookkeeping", path);
	for (size_t i = 2; i < n; i++)
		if (!isfinite(e[i]))
			return hct_error(HCT_EIO, "%s: the cells' part holds a value that is not "
					 "finite (at %zu)", path, i);
	int st = grow_samples(cs, ns);
	if (st)
		return st;
	double *fx, *fy;
	if ((st = hct_lbm_force_field(s->lat, &fx, &fy)))
		return st;
	const double *q = e + 2;
	memcpy(hct_cells_xmut(cs->c), q, nm * sizeof(double));
	memcpy(hct_cells_ymut(cs->c), q += nm, nm * sizeof(double));
	memcpy(fx, q += nm, nn * sizeof(double));
	memcpy(fy, q += nn, nn * sizeof(double));
	q += nn + 1;
	cs->ns = ns;
	if (ns)
		memcpy(cs->smp, q, CS_K * ns * sizeof(double));
	q += CS_K * ns;
	cs->nprof = (long)*q++;
	memcpy(cs->prof_u, q, ny * sizeof(double));
	memcpy(cs->prof_h, q + ny, ny * sizeof(double));
	return HCT_OK;
}

int hct_lbm_sim_restart(struct hct_lbm_sim *s, const char *path)
{
	double *ext;
	size_t n;
	char *text, what[600];
	int st = hct_lbm_ckpt_read_ext(path, s->lat, &s->meta, &ext, &n, &text);
	if (st)
		return st;
	if (s->cells)
		st = ext_unpack(s, path, ext, n);
	else if (ext)
		st = hct_error(HCT_EINVAL, "%s: written by a run with cells; the scene has no "
			       "[cells] section", path);
	free(ext);
	/* Then every other key of the physics, where the file has them. */
	s->stats.restart_unchecked = !text;
	if (!st && text && hct_lbm_scene_text_diff(text, s->text, what, sizeof what))
		st = hct_error(HCT_EINVAL, "%s: written for another scene: %s (the checkpoint's, "
			       "then this scene's): a restart continues the same run, in which only "
			       "[run] steps, rel_err, min_strain and tol may change", path, what);
	free(text);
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

bool hct_lbm_sim_has_cells(const struct hct_lbm_sim *s)
{
	return s->cells != NULL;
}

struct hct_cells *hct_lbm_sim_cells(struct hct_lbm_sim *s)
{
	return s->cells ? s->cells->c : NULL;
}

static const char *coll_name(enum hct_lbm_collision c)
{
	return c == HCT_LBM_BGK ? "bgk" : "trt";
}

/* The first step at which the strain gammadot t reaches [run]
 * min_strain: the rel_err stop is not tested before it (0 without a
 * minimum; LONG_MAX for one no run reaches). */
static long min_strain_step(const struct hct_lbm_sim *s)
{
	const double m = s->sc.run.min_strain, gd = s->sc.cells.gammadot;
	if (!(m > 0.0))
		return 0;
	const double t = ceil(m / gd);
	return gd > 0.0 && t < 0x1p62 ? (long)t : LONG_MAX;
}

static void cells_comments(struct hct_table *t, const struct hct_lbm_sim *s)
{
	const struct hct_lbm_cells_opts *o = &s->sc.cells;
	const struct cells_stage *cs = s->cells;
	const struct hct_cells_params *p = hct_cells_get_params(cs->c);
	hct_table_comment(t, "cells: N = %ld R = %.10g nu2d = %.10g nodes = %ld H_t = N pi R^2/(L W) "
			  "= %.10g%s", cs->N, p->R, p->nu2d, cs->M, cs->ht,
			  o->nplaced ? " (placed by position)" : "");
	if (!o->nplaced)
		hct_table_comment(t, "placement: seed = %lu%s", o->seed,
				  o->ht_asked > 0 ? " (N from the asked ht)" : "");
	hct_table_comment(t, "membrane: Ca = %.10g kappa = %.10g (%s given; Ca = eta gammadot R^3/kappa, "
			  "gammadot = %.10g) ks = %.10g ka = %.10g kernel = %d",
			  o->ca, p->membrane.kappa, o->ca_given ? "Ca" : "kappa", o->gammadot,
			  p->membrane.ks, p->membrane.ka, (int)p->kernel);
	hct_table_comment(t, "interaction: range = %.10g strength = %.10g", p->range, p->strength);
	const struct hct_lbm_run_opts *r = &s->sc.run;
	char from[128] = "";
	if (r->min_strain > 0.0)
		snprintf(from, sizeof from, ", from the strain gammadot t = min_strain = %.10g on "
			 "(step %ld)", r->min_strain, min_strain_step(s));
	if (r->rel_err > 0.0)
		hct_table_comment(t, "stop: when the relative error of Q_rbc <= rel_err = %.10g%s",
				  r->rel_err, from);
	if (o->lowered)
		hct_table_comment(t, "drive lowered %.10g times for the bending stability at this Ca: "
				  "U_max asked = %.10g, steps asked = %ld", o->factor, o->umax_asked,
				  o->steps_asked);
}

/* The parameter comment lines every table of a run starts with. */
static void comments(struct hct_table *t, const struct hct_lbm_sim *s, const char *tool,
		     const char *what)
{
	const struct hct_lbm_scene *sc = &s->sc;
	static const char *const drive[] = {"g", "umax", "reynolds", "shear"};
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
	char sha[65];
	hct_lbm_scene_sha256(sc, sha);
	hct_table_comment(t, "scene: sha256 = %s (of hct-lbm --canonical)", sha);
	if (s->cells)
		cells_comments(t, s);
}

/* ---- the cells' measurements (sim.h) ---- */

/* The cell-free layer of a sample: for each column centre x = i + 1/2
 * the lowest and the highest membrane point (the contours' edges cut at
 * that x), e_lo = mean of the lowest over the columns some cell covers,
 * e_hi = mean of W - the highest.  And the area fraction of each row: the
 * length of the line y = j + 1/2 inside the cells over L (sum over the
 * crossing edges of +x upwards and -x downwards, the contours running
 * counter-clockwise). */
static void cells_layers(struct cells_stage *cs, double *elo, double *ehi, bool rows)
{
	const long N = cs->N, M = cs->M, nx = cs->nx, ny = cs->ny;
	const double L = (double)nx, W = (double)ny;
	const double *x = hct_cells_x(cs->c), *y = hct_cells_y(cs->c);
	for (long i = 0; i < nx; i++) {
		cs->col_lo[i] = INFINITY;
		cs->col_hi[i] = -INFINITY;
	}
	if (rows)
		memset(cs->row_h, 0, (size_t)ny * sizeof(double));
	for (long k = 0; k < N; k++) {
		const double *xk = x + k * M, *yk = y + k * M;
		for (long i = 0; i < M; i++) {
			const long j = i + 1 == M ? 0 : i + 1;
			const double xa = xk[i], ya = yk[i], xb = xk[j], yb = yk[j];
			if (xa != xb) {
				const double lo = fmin(xa, xb), hi = fmax(xa, xb);
				for (double c = ceil(lo - 0.5); c + 0.5 < hi; c += 1.0) {
					if (c + 0.5 < lo)
						continue;
					double yv = ya + (c + 0.5 - xa) * (yb - ya) / (xb - xa);
					long col = (long)(c - L * floor(c / L));
					col = col < 0 ? 0 : col >= nx ? nx - 1 : col;
					cs->col_lo[col] = fmin(cs->col_lo[col], yv);
					cs->col_hi[col] = fmax(cs->col_hi[col], yv);
				}
			}
			if (rows && ya != yb) {
				const double lo = fmin(ya, yb), hi = fmax(ya, yb);
				for (double r = ceil(lo - 0.5); r + 0.5 < hi; r += 1.0) {
					if (r + 0.5 < lo || r < 0.0 || r >= W)
						continue;
					double xv = xa + (r + 0.5 - ya) * (xb - xa) / (yb - ya);
					cs->row_h[(long)r] += yb > ya ? xv : -xv;
				}
			}
		}
	}
	double slo = 0.0, shi = 0.0;
	long n = 0;
	for (long i = 0; i < nx; i++)
		if (cs->col_lo[i] <= cs->col_hi[i]) {
			slo += cs->col_lo[i];
			shi += W - cs->col_hi[i];
			n++;
		}
	*elo = n ? slo / (double)n : 0.5 * W;
	*ehi = n ? shi / (double)n : 0.5 * W;
	if (rows)
		for (long j = 0; j < ny; j++)
			cs->row_h[j] /= L;
}

/* Q_RBC = (1/L) sum_c A_c v_c, v_c the mean x-velocity of cell c's
 * nodes in the last step: the velocity of the contour's node centroid,
 * whose time mean is that of the area centroid (the two differ by a
 * bounded distance). */
static double cells_flux(const struct cells_stage *cs)
{
	const long M = cs->M;
	const double *ux = hct_cells_ux(cs->c);
	double q = 0.0;
	for (long k = 0; k < cs->N; k++) {
		struct hct_membrane_geom g;
		double v = 0.0;
		hct_cells_geometry(cs->c, k, &g);
		for (long i = 0; i < M; i++)
			v += ux[k * M + i];
		q += g.area * v / (double)M;
	}
	return q / (double)cs->nx;
}

static bool is_shear(const struct hct_lbm_sim *s)
{
	return s->sc.drive.kind == HCT_LBM_DRIVE_SHEAR;
}

/* A flux below this fraction of Q_0 is taken as no flow: far above the
 * round-off of the node sum of a fluid at rest (1e-16 of Q_0 and below)
 * and far below the flux after the first step of a channel started from
 * rest, g W = Q_0 12 nu / W^2 (6e-4 Q_0 for healthy.scene; below 1e-12
 * Q_0 only for W above 1.4e6 at tau = 1, a lattice no cell run uses). */
#define FLUX_STARTED 1e-12

/* One sample of the cells: v[CS_K], appended to the samples, and the
 * profile sums. */
static int cells_sample(struct hct_lbm_sim *s, const struct hct_lbm_obs *o, double *v)
{
	struct cells_stage *cs = s->cells;
	const double q0 = hct_lbm_poiseuille_flux(s->sc.lattice.gx, s->sc.nu,
						  (double)s->sc.lattice.ny);
	int st = grow_samples(cs, cs->ns + 1);
	if (st)
		return st;
	v[CS_QT] = o->flux;
	v[CS_QRBC] = cells_flux(cs);
	/* Simple shear carries no net flux, and a flow not yet started (the
	 * sample at t = 0 of a channel started from rest, whose Q_T is the
	 * round-off of a sum of zeros, 1e-20) has none either: H_r and
	 * eta_app are not defined there and are written as 0. */
	const bool ok = !is_shear(s) && q0 != 0.0 && fabs(o->flux) > FLUX_STARTED * fabs(q0);
	v[CS_HR] = ok ? v[CS_QRBC] / o->flux : 0.0;
	v[CS_ETA] = ok ? q0 / o->flux : 0.0;
	cells_layers(cs, &v[CS_ELO], &v[CS_EHI], true);
	for (int k = 0; k < CS_K; k++)
		if (!isfinite(v[k]))
			return hct_error(HCT_EUNSTABLE, "step %ld: a measurement of the cells is not "
					 "finite", o->step);
	memcpy(cs->smp + CS_K * cs->ns, v, CS_K * sizeof(double));
	cs->ns++;
	hct_lbm_profile(s->lat, cs->row_u);
	for (long j = 0; j < cs->ny; j++) {
		cs->prof_u[j] += cs->row_u[j];
		cs->prof_h[j] += cs->row_h[j];
	}
	cs->nprof++;
	return HCT_OK;
}

/* The means of the cells' observables and their statistical errors
 * (core/series.h): the warm-up detected from each series (MSER-5), then
 * blocking with the plateau found by Jonsson's test.  H_r = Q_rbc/Q_T as
 * a ratio of means (linearised); eta_app = Q_0/mean(Q_T), whose relative
 * error is that of Q_T; e from the series of the two walls' mean.  flags
 * gathers the series module's flags of all of them (1 too short, 2 not
 * yet stationary, 4 fewer than 16 blocks): a flagged error is a
 * conservative one.  Two cases give no number at all, written as 0:
 * - fewer samples than the analysis needs (flag 1; none taken, or fewer
 *   than 2 x 16): a mean of a handful of correlated samples, the first
 *   of them at the start from rest, is not an estimate, and its error,
 *   the fallback of series.h, is a placeholder (|mean| for one sample);
 * - no drive (Q_0 = 0), or a mean Q_T not above its own error (flag
 *   CELLS_NOFLOW): H_r and eta_app, ratios over it, are not defined (a
 *   channel sampled only at its start from rest would give
 *   eta_app = Q_0 / 1e-20). */
#define CELLS_NOFLOW 8u

struct cells_summary {
	struct hct_series_result qrbc, qt, hr, e, elo, ehi, eta;
	unsigned flags;
};

static int analyse(struct hct_series *sr, const double *x, size_t n, double (*f)(const double *),
		   struct hct_series_result *r, unsigned *flags)
{
	const struct hct_series_opts o = hct_series_opts_default();
	int st;
	hct_series_clear(sr);
	for (size_t i = 0; i < n; i++)
		if ((st = hct_series_push(sr, f(x + CS_K * i))))
			return st;
	st = hct_series_analyse(sr, &o, r);
	*flags |= r->flags;
	return st == HCT_ENOCONV ? HCT_OK : st;
}

static double get_qrbc(const double *v) { return v[CS_QRBC]; }
static double get_qt(const double *v) { return v[CS_QT]; }
static double get_elo(const double *v) { return v[CS_ELO]; }
static double get_ehi(const double *v) { return v[CS_EHI]; }
static double get_e(const double *v) { return 0.5 * (v[CS_ELO] + v[CS_EHI]); }

static int cells_stats(const struct hct_lbm_sim *s, struct cells_summary *c)
{
	const struct cells_stage *cs = s->cells;
	const struct hct_series_opts o = hct_series_opts_default();
	const size_t n = cs->ns;
	struct hct_series *a = NULL, *b = NULL;
	struct hct_series_result *const qt = &c->qt;
	int st;
	memset(c, 0, sizeof *c);
	if (n == 0) {
		c->flags = HCT_SERIES_SHORT;
		return HCT_OK;
	}
	if ((st = hct_series_alloc(&a, n)) || (st = hct_series_alloc(&b, n)))
		goto out;
	if ((st = analyse(a, cs->smp, n, get_elo, &c->elo, &c->flags)) ||
	    (st = analyse(a, cs->smp, n, get_ehi, &c->ehi, &c->flags)) ||
	    (st = analyse(a, cs->smp, n, get_e, &c->e, &c->flags)) ||
	    (st = analyse(b, cs->smp, n, get_qt, qt, &c->flags)) ||
	    (st = analyse(a, cs->smp, n, get_qrbc, &c->qrbc, &c->flags)))
		goto out;
	if (c->flags & HCT_SERIES_SHORT) {
		const unsigned f = c->flags;
		memset(c, 0, sizeof *c);
		c->flags = f;
		goto out;
	}
	const double q0 = hct_lbm_poiseuille_flux(s->sc.lattice.gx, s->sc.nu,
						  (double)s->sc.lattice.ny);
	if (!is_shear(s) && (q0 == 0.0 || !(fabs(qt->mean) > qt->err)))
		c->flags |= CELLS_NOFLOW;
	else if (!is_shear(s)) {
		st = hct_series_ratio(a, b, &o, &c->hr);
		c->flags |= c->hr.flags;
		if (st == HCT_ENOCONV)
			st = HCT_OK;
		if (st)
			goto out;
		c->eta = *qt;
		c->eta.mean = q0 / qt->mean;
		c->eta.err = fabs(c->eta.mean) * qt->err / fabs(qt->mean);
		c->eta.err_err = fabs(c->eta.mean) * qt->err_err / fabs(qt->mean);
	}
out:
	hct_series_free(a);
	hct_series_free(b);
	return st;
}

static int cells_summary(const struct hct_lbm_sim *s, const struct hct_lbm_result *r, FILE *out,
			 const char *tool)
{
	static const char *const cols[] = {
		"W", "L", "tau", "g", "nu", "Re", "Mach", "steps", "Q_T", "Q_0", "U_max",
		"mass_drift", "MLUPS", "wall_s", "Ht", "R", "nu2d", "Ca", "kappa", "N_cells",
		"Q_rbc", "Q_rbc_err", "H_r", "H_r_err", "e", "e_err", "e_lo", "e_lo_err", "e_hi",
		"e_hi_err", "eta_app", "eta_app_err", "blocks", "samples", "warmup_samples",
		"flags", "converged"};
	const struct hct_lbm_scene *sc = &s->sc;
	const struct cells_stage *cs = s->cells;
	const struct hct_cells_params *p = hct_cells_get_params(cs->c);
	struct cells_summary c;
	struct hct_table t;
	int st = cells_stats(s, &c);
	if (st)
		return st;
	double v[] = {
		(double)sc->lattice.ny, (double)sc->lattice.nx, sc->lattice.tau, sc->lattice.gx,
		sc->nu, sc->reynolds, sc->mach, (double)r->step,
		c.flags & HCT_SERIES_SHORT ? r->obs.flux : c.qt.mean, r->flux0,
		r->obs.umax, r->mass_drift, r->mlups, r->wall, cs->ht, p->R, p->nu2d,
		sc->cells.ca, p->membrane.kappa, (double)cs->N, c.qrbc.mean, c.qrbc.err,
		c.hr.mean, c.hr.err, c.e.mean, c.e.err, c.elo.mean, c.elo.err, c.ehi.mean,
		c.ehi.err, c.eta.mean, c.eta.err, (double)c.qrbc.blocks, (double)cs->ns,
		(double)c.qrbc.warmup, (double)c.flags, r->converged ? 1.0 : 0.0};
	hct_table_init(&t, out);
	comments(&t, s, tool, "summary of a channel run with cells");
	hct_table_comment(&t, "Q_T = (1/L) sum u_x, its mean as for Q_rbc (relative error that of "
			  "eta_app; with flag 1 the last step's), Q_0 = g W^3/(12 nu) (the "
			  "cell-free flux at this force), U_max = max |u| at the last step, "
			  "mass_drift = (M - M_0)/M_0");
	hct_table_comment(&t, "Ht = N pi R^2/(L W); Q_rbc = (1/L) sum_cells A_c v_c; H_r = Q_rbc/Q_T; "
			  "eta_app = Q_0/Q_T; e = cell-free layer (mean of both walls), e_lo at "
			  "y = 0, e_hi at y = W%s", is_shear(s) ? "; shear: H_r = eta_app = 0 (no "
			  "net flux)" : "");
	hct_table_comment(&t, "means over the samples after a warm-up detected from each series "
			  "(MSER-5; warmup_samples of Q_rbc's samples); _err = standard error of "
			  "the mean by blocking (Flyvbjerg-Petersen levels, plateau by Jonsson's "
			  "test), resting on blocks independent blocks for Q_rbc");
	hct_table_comment(&t, "flags: 0 = every error rests on 16 or more blocks of a stationary "
			  "series; 1 = too few samples (fewer than 32: no mean and no error, written "
			  "as 0), 2 = not yet stationary, 4 = fewer than 16 blocks (then the error is "
			  "a conservative one), 8 = no flow (mean Q_T not above its error: H_r and "
			  "eta_app written as 0): run longer; converged = 1 when [run] tol or rel_err "
			  "stopped the run");
	hct_table_columns(&t, sizeof cols / sizeof *cols, cols);
	hct_table_row(&t, v);
	return hct_table_finish(&t);
}

int hct_lbm_sim_summary(const struct hct_lbm_sim *s, const struct hct_lbm_result *r,
			FILE *out, const char *tool)
{
	if (s->cells)
		return cells_summary(s, r, out, tool);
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
	if (s->cells) {
		static const char *const ccols[] = {"step", "Q", "Q_exact", "mass", "mass_drift",
						    "umax", "Q_rbc", "H_r", "eta_app", "e_lo", "e_hi"};
		hct_table_comment(&s->out->st, "Q_rbc = (1/L) sum_cells A_c v_c, H_r = Q_rbc/Q, "
				  "eta_app = Q_0/Q, e_lo and e_hi = cell-free layers at y = 0 and "
				  "y = W (mean over the columns some cell covers)");
		return hct_table_columns(&s->out->st, sizeof ccols / sizeof *ccols, ccols);
	}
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

/* The cell farthest from its rest state (largest edge strain, then
 * area change) for a guard's message. */
static void worst_cell(const struct cells_stage *cs, char *buf, size_t size)
{
	long worst = -1;
	double ws = -1.0, wa = 0.0;
	const double A0 = hct_cells_rest(cs->c)->A0;
	for (long k = 0; k < cs->N; k++) {
		struct hct_membrane_geom g;
		hct_cells_geometry(cs->c, k, &g);
		double sk = isfinite(g.strain_max) ? g.strain_max : INFINITY;
		double ak = isfinite(g.area) ? fabs(g.area - A0) / A0 : INFINITY;
		if (sk > ws || (sk == ws && ak > wa)) {
			worst = k;
			ws = sk;
			wa = ak;
		}
	}
	if (worst < 0)
		return;
	if (isfinite(ws) && isfinite(wa))
		snprintf(buf, size, "; worst cell %ld (edge strain %.3g, area change %.3g)", worst,
			 ws, wa);
	else
		snprintf(buf, size, "; worst cell %ld (its nodes are no longer finite)", worst);
}

static int guard(struct hct_lbm_sim *s, const struct hct_lbm_obs *o)
{
	char kept[1200] = "";
	int st = HCT_OK;
	double d = drift(s, o);
	if (s->ckpt && s->ckpt->written)
		snprintf(kept, sizeof kept, "; the last good checkpoint %s is kept", s->ckpt->path);
	if (s->cells && (!o->finite || !(o->umax <= s->sc.run.umax_stop) ||
			 !(fabs(d) <= s->sc.run.mass_tol))) {
		size_t n = strlen(kept);
		worst_cell(s->cells, kept + n, sizeof kept - n);
	}
	if (!o->finite)
		st = hct_error(HCT_EUNSTABLE, "step %ld: populations are no longer finite: "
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
	int st;
	if (s->cells) {
		double *ext = NULL;
		size_t n = 0;
		if ((st = ext_pack(s, &ext, &n)))
			return st;
		st = hct_lbm_ckpt_write_ext(s->ckpt->path, s->lat, &s->meta, ext, n, s->text);
		free(ext);
	} else {
		st = hct_lbm_ckpt_write_ext(s->ckpt->path, s->lat, &s->meta, NULL, 0, s->text);
	}
	if (st)
		return st;
	s->ckpt->written = true;
	s->stats.checkpoints++;
	return HCT_OK;
}

/* A failure of the coupled step (its message names the step and the
 * cell): HCT_EUNSTABLE, the last good checkpoint kept. */
static int cells_failed(struct hct_lbm_sim *s, int st)
{
	char msg[HCT_ERRMSG_SIZE];
	if (st == HCT_ENOMEM || st == HCT_EINVAL)
		return st;
	snprintf(msg, sizeof msg, "%s", hct_errmsg());
	if (s->ckpt && s->ckpt->written)
		return hct_error(HCT_EUNSTABLE, "the cells diverged: %.700s; the last good "
				 "checkpoint %s is kept", msg, s->ckpt->path);
	return hct_error(HCT_EUNSTABLE, "the cells diverged: %s", msg);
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
	static const char *const ccols[] = {"y", "u_x", "u_exact", "error", "u_mean", "ht"};
	struct cells_stage *cs = s->cells;
	hct_lbm_profile(s->lat, s->out->profile);
	hct_table_init(&t, f);
	comments(&t, s, "hct-lbm", "velocity profile across the channel");
	if (is_shear(s))
		hct_table_comment(&t, "step = %ld; y = j + 1/2 (walls at 0 and W), u_x averaged over x, "
				  "u_exact = the steady shear flow -U + 2 U y/W", step);
	else
		hct_table_comment(&t, "step = %ld; y = j + 1/2 (walls at 0 and W), u_x averaged over x, "
				  "u_exact = start-up solution from rest at this step", step);
	if (cs) {
		/* With no sample taken, the means are those of the end state. */
		if (cs->nprof == 0) {
			double elo, ehi;
			cells_layers(cs, &elo, &ehi, true);
			for (long j = 0; j < cs->ny; j++) {
				cs->prof_u[j] = s->out->profile[j];
				cs->prof_h[j] = cs->row_h[j];
			}
			cs->nprof = 1;
		}
		hct_table_comment(&t, "u_mean, ht = u_x and the cells' area fraction of the row "
				  "(the line y inside the cells over L), means over %ld samples "
				  "(after [run] warmup)", cs->nprof);
		hct_table_columns(&t, 6, ccols);
	} else {
		hct_table_columns(&t, 4, cols);
	}
	for (long j = 0; j < s->sc.lattice.ny && !st; j++) {
		if (j % PROFILE_BLOCK == PROFILE_BLOCK - 1 && stop_requested(hooks)) {
			*stopped = true;
			break;
		}
		double y = (double)j + 0.5;
		double ue = is_shear(s) ? s->sc.umax * (2.0 * y / W - 1.0)
					: hct_lbm_startup_u(g, nu, W, y, (double)step,
							    &s->stats.analytic_terms);
		double v[6] = {y, s->out->profile[j], ue, s->out->profile[j] - ue, 0.0, 0.0};
		if (cs) {
			v[4] = cs->prof_u[j] / (double)cs->nprof;
			v[5] = cs->prof_h[j] / (double)cs->nprof;
		}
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

/* The snapshot of step t: field_T.vtk, and with cells cells_T.vtk (the
 * membranes as polylines). */
static int write_vtk(struct hct_lbm_sim *s, long t)
{
	char name[64], full[1100];
	int st;
	snprintf(name, sizeof name, "field_%08ld.vtk", t);
	if ((st = join(full, sizeof full, s->dir, name)) ||
	    (st = hct_lbm_vtk_write(s->vtk, s->lat, full)))
		return st;
	s->stats.vtk_files++;
	if (s->cells) {
		const struct cells_stage *cs = s->cells;
		snprintf(name, sizeof name, "cells_%08ld.vtk", t);
		if ((st = join(full, sizeof full, s->dir, name)) ||
		    (st = hct_lbm_vtk_write_cells(full, t, cs->N, cs->M, hct_cells_x(cs->c),
						  hct_cells_y(cs->c))))
			return st;
		s->stats.vtk_files++;
	}
	return HCT_OK;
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

/* The [run] rel_err stop (hct_series_stop): the relative error of Q_rbc
 * at most rel_err, resting on at least 16 blocks of a stationary series,
 * or all the samples of Q_rbc within rel_err of their mean of each other,
 * on at least HCT_SERIES_STOP_MIN = 1024 samples, and from the step
 * min_strain_step() on.
 * A suspension's Q_rbc is correlated over a hundred samples and settles
 * over a long transient (the cell-free layer forming), so the first
 * takes long; the second stops a single settling cell, whose drift and
 * oscillation are far below any useful tolerance but keep MSER and
 * blocking from calling its series stationary and decorrelated.  Tested
 * when the sample count is a multiple of the
 * largest power of 2 not above 1/16 of it (every 6 to 12 % of growth, so
 * O(n log n) in all), which depends on the count alone: a restart tests
 * where the uninterrupted run did. */
static int cells_precise(struct hct_lbm_sim *s, long step, bool *converged)
{
	struct cells_stage *cs = s->cells;
	const struct hct_series_opts o = hct_series_opts_default();
	const size_t n = cs->ns;
	size_t p = 1;
	bool stop = false;
	int st;
	while (2 * p <= n / 16)
		p *= 2;
	if (n % p != 0 || n < HCT_SERIES_STOP_MIN || step < min_strain_step(s))
		return HCT_OK;
	if (!cs->sq && (st = hct_series_alloc(&cs->sq, n)))
		return st;
	for (size_t i = hct_series_len(cs->sq); i < n; i++)
		if ((st = hct_series_push(cs->sq, cs->smp[CS_K * i + CS_QRBC])))
			return st;
	if ((st = hct_series_stop(cs->sq, &o, s->sc.run.rel_err, o.min_blocks, &stop, NULL)))
		return st == HCT_ENOCONV ? HCT_OK : st;
	if (stop)
		*converged = true;
	return HCT_OK;
}

/* A sample: series row, then the steady-state test. */
static int sample(struct hct_lbm_sim *s, const struct hct_lbm_obs *o, bool *converged)
{
	const double g = s->sc.lattice.gx;
	double cv[CS_K];
	int st = HCT_OK;
	if (s->cells && (st = cells_sample(s, o, cv)))
		return st;
	if (s->out && s->out->series) {
		double v[11] = {(double)o->step, o->flux,
			       hct_lbm_startup_flux_nodes(g, s->sc.nu, s->sc.lattice.ny, (double)o->step,
							  &s->stats.analytic_terms),
			       o->mass,
			       drift(s, o), o->umax};
		if (s->cells) {
			v[6] = cv[CS_QRBC];
			v[7] = cv[CS_HR];
			v[8] = cv[CS_ETA];
			v[9] = cv[CS_ELO];
			v[10] = cv[CS_EHI];
		}
		st = hct_table_row(&s->out->st, v);
		s->stats.series_rows++;
	}
	if (s->sc.run.tol > 0.0 && s->meta.sample_prev >= 0 && s->meta.sample_prev < o->step) {
		double dq = fabs(o->flux - s->meta.flux_prev), q = fabs(o->flux);
		*converged = dq <= s->sc.run.tol * q;
	}
	if (s->cells && s->sc.run.rel_err > 0.0 && !st &&
	    (st = cells_precise(s, o->step, converged)))
		return st;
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
	if (t == 0 && s->vtk && (st = write_vtk(s, 0)))
		goto done;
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
		if (s->cells) {
			if ((st = hct_cells_step(s->cells->c, s->lat, n))) {
				st = cells_failed(s, st);
				t = hct_lbm_time(s->lat);
				goto done;
			}
			s->stats.cells_steps += n;
		} else {
			hct_lbm_step(s->lat, n);
		}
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
		if (is_vtk && (st = write_vtk(s, t)))
			goto done;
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
