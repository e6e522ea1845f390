/* lbm_conf.c — the conf layer: a scene file (INI) turned into the plain
 * option structs of scene.h.  The physics modules never see the file.
 * Every key is read here with its bounds; what is left unread, and every
 * unknown section, is an error naming file, line and key. */
#include "lbm/scene.h"
#include "core/ini.h"
#include "core/status.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const sections[] = {"lattice", "drive", "run", "output", "checkpoint",
				       "cells", "membrane", "interaction", NULL};
static const char *const drive_keys[] = {"g", "umax", "reynolds", "shear"};

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int read_lattice(struct hct_ini *ini, const char *name, struct hct_lbm_params *p)
{
	static const char *const colls[] = {"trt", "bgk", NULL};
	const struct hct_bounds tau_b = {"tau", 0.5, NAN, true, false};
	const struct hct_bounds magic_b = {"magic", 0.0, NAN, true, false};
	int c = HCT_LBM_TRT, st;
	bool found;
	if (!hct_ini_has_section(ini, "lattice"))
		return hct_error(HCT_ESYNTAX, "%s: [lattice]: missing required section", name);
	if ((st = hct_ini_get_long(ini, "lattice", "W", 1, 1L << 24, &p->ny, NULL)) ||
	    (st = hct_ini_get_long(ini, "lattice", "L", 1, 1L << 26, &p->nx, NULL)) ||
	    (st = hct_ini_get_double(ini, "lattice", "tau", &tau_b, &p->tau, NULL)) ||
	    (st = hct_ini_get_choice(ini, "lattice", "collision", colls, &c, &found)) ||
	    (st = hct_ini_get_double(ini, "lattice", "magic", &magic_b, &p->magic, &found)))
		return st;
	if ((double)p->nx * (double)p->ny > HCT_LBM_MAX_NODES)
		return hct_ini_error(ini, "lattice", "L", HCT_EINVAL,
				     "W x L = %ld x %ld = %.4g nodes: more than the largest lattice, "
				     "2^32 = %.0f nodes", p->ny, p->nx,
				     (double)p->nx * (double)p->ny, HCT_LBM_MAX_NODES);
	p->collision = c == 1 ? HCT_LBM_BGK : HCT_LBM_TRT;
	return HCT_OK;
}

static int read_drive(struct hct_ini *ini, const char *name, struct hct_lbm_drive_opts *d)
{
	const char *const *keys = drive_keys;
	const struct hct_bounds pos[] = {
		{"g", NAN, NAN, false, false},
		{"umax", 0.0, NAN, true, false},
		{"reynolds", 0.0, NAN, true, false},
		{"shear", 0.0, NAN, true, false},
	};
	int given = -1, st;
	if (!hct_ini_has_section(ini, "drive"))
		return hct_error(HCT_ESYNTAX, "%s: [drive]: missing required section", name);
	for (int k = 0; k < 4; k++) {
		bool found;
		double v;
		if ((st = hct_ini_get_double(ini, "drive", keys[k], &pos[k], &v, &found)))
			return st;
		if (!found)
			continue;
		if (given >= 0) {
			char at[1100];
			return hct_ini_error(ini, "drive", keys[k], HCT_ESYNTAX,
					     "conflicts with [drive] %s at %s (give exactly one of "
					     "g, umax, reynolds, shear)", keys[given],
					     hct_ini_where(ini, "drive", keys[given], at, sizeof at));
		}
		given = k;
		d->kind = (enum hct_lbm_drive_kind)k;
		d->value = v;
	}
	if (given < 0)
		return hct_ini_error(ini, "drive", NULL, HCT_ESYNTAX,
				     "one of g, umax, reynolds, shear is required");
	return HCT_OK;
}

static int read_run(struct hct_ini *ini, const char *name, const struct hct_lbm_params *p,
		    struct hct_lbm_run_opts *r)
{
	const struct hct_bounds tol_b = {"tol", 0.0, NAN, false, false};
	const struct hct_bounds pos_b = {"value", 0.0, NAN, true, false};
	long threads = r->threads;
	bool found;
	int st;
	if (!hct_ini_has_section(ini, "run"))
		return hct_error(HCT_ESYNTAX, "%s: [run]: missing required section", name);
	if ((st = hct_ini_get_long(ini, "run", "steps", 0, 1L << 50, &r->steps, NULL)) ||
	    (st = hct_ini_get_long(ini, "run", "warmup", 0, 1L << 50, &r->warmup, &found)) ||
	    (st = hct_ini_get_long(ini, "run", "sample", 0, 1L << 50, &r->sample, &found)) ||
	    (st = hct_ini_get_double(ini, "run", "tol", &tol_b, &r->tol, &found)) ||
	    (st = hct_ini_get_double(ini, "run", "rel_err", &tol_b, &r->rel_err, &found)) ||
	    (st = hct_ini_get_double(ini, "run", "min_strain", &tol_b, &r->min_strain, &found)) ||
	    (st = hct_ini_get_long(ini, "run", "check", 1, 1L << 50, &r->check, &found)) ||
	    (st = hct_ini_get_double(ini, "run", "umax_stop", &pos_b, &r->umax_stop, &found)) ||
	    (st = hct_ini_get_double(ini, "run", "mass_tol", &pos_b, &r->mass_tol, &found)) ||
	    (st = hct_ini_get_bool(ini, "run", "unsafe", &r->unsafe, &found)) ||
	    (st = hct_ini_get_long(ini, "run", "threads", 0, 4096, &threads, &found)))
		return st;
	r->threads = (int)threads;
	if (r->tol > 0.0 && r->sample == 0)
		return hct_ini_error(ini, "run", "tol", HCT_ESYNTAX,
				     "the steady-state test needs [run] sample > 0");
	if (r->rel_err > 0.0 && r->sample == 0)
		return hct_ini_error(ini, "run", "rel_err", HCT_ESYNTAX,
				     "the error test needs [run] sample > 0");
	if (r->rel_err > 0.0 && !hct_ini_has_section(ini, "cells"))
		return hct_ini_error(ini, "run", "rel_err", HCT_ESYNTAX,
				     "the error test is on the red-cell flux: it needs [cells]");
	const double work = (double)r->steps * (double)p->nx * (double)p->ny;
	if (work > HCT_LBM_MAX_UPDATES)
		return hct_ini_error(ini, "run", "steps", HCT_EINVAL,
				     "%ld steps of the %ld x %ld lattice are %.0f node updates, "
				     "more than the largest run, 2^53 = %.0f", r->steps, p->ny,
				     p->nx, work, HCT_LBM_MAX_UPDATES);
	return HCT_OK;
}

static int read_output(struct hct_ini *ini, struct hct_lbm_output_opts *o)
{
	bool found;
	int st;
	if ((st = hct_ini_get_long(ini, "output", "vtk", 0, 1L << 50, &o->vtk, &found)) ||
	    (st = hct_ini_get_bool(ini, "output", "series", &o->series, &found)) ||
	    (st = hct_ini_get_bool(ini, "output", "profile", &o->profile, &found)))
		return st;
	return HCT_OK;
}

static int read_checkpoint(struct hct_ini *ini, struct hct_lbm_ckpt_opts *c)
{
	const struct hct_bounds sec_b = {"seconds", 0.0, NAN, false, false};
	const char *file;
	bool found;
	int st;
	if ((st = hct_ini_get_long(ini, "checkpoint", "every", 0, 1L << 50, &c->every, &found)) ||
	    (st = hct_ini_get_double(ini, "checkpoint", "seconds", &sec_b, &c->seconds, &found)) ||
	    (st = hct_ini_get_bool(ini, "checkpoint", "final", &c->final, &found)) ||
	    (st = hct_ini_get_string(ini, "checkpoint", "file", &file, &found)))
		return st;
	if (found) {
		if (strlen(file) >= sizeof c->file)
			return hct_ini_error(ini, "checkpoint", "file", HCT_ESYNTAX,
					     "name longer than %zu bytes", sizeof c->file - 1);
		strcpy(c->file, file);
	}
	return HCT_OK;
}

/* The message prefix of a key ("FILE:LINE: [section] key: "), kept for
 * errors found after the file is closed. */
static void where(struct hct_ini *ini, const char *section, const char *key, char *buf,
		  size_t size)
{
	hct_ini_error(ini, section, key, HCT_EINVAL, "%s", "");
	snprintf(buf, size, "%s", hct_errmsg());
	hct_error_clear();
}

/* A comma-separated list of at most HCT_LBM_CELLS_PLACED_MAX numbers. */
static int get_list(struct hct_ini *ini, const char *key, const struct hct_bounds *b,
		    double *v, long *n, bool *found)
{
	const char *text;
	struct hct_list l;
	int st;
	if ((st = hct_ini_get_string(ini, "cells", key, &text, found)) || !*found)
		return st;
	if (strchr(text, ':'))
		return hct_ini_error(ini, "cells", key, HCT_EINVAL,
				     "'%s': expected a list of numbers a,b,c (not a range)", text);
	if ((st = hct_list_parse(text, b, &l))) {
		char msg[512];
		snprintf(msg, sizeof msg, "%s", hct_errmsg());
		return hct_ini_error(ini, "cells", key, st, "%s", msg);
	}
	if (l.n > HCT_LBM_CELLS_PLACED_MAX) {
		const size_t given = l.n;   /* hct_list_free() clears it */
		hct_list_free(&l);
		return hct_ini_error(ini, "cells", key, HCT_EINVAL,
				     "%zu values: at most %d cells are placed by position", given,
				     HCT_LBM_CELLS_PLACED_MAX);
	}
	for (size_t i = 0; i < l.n; i++)
		v[i] = l.v[i];
	*n = (long)l.n;
	hct_list_free(&l);
	return HCT_OK;
}

static int read_cells(struct hct_ini *ini, const struct hct_lbm_params *lat,
		      struct hct_lbm_cells_opts *c)
{
	const struct hct_bounds R_b = {"R", 2.0, NAN, false, false};
	const struct hct_bounds nu_b = {"nu2d", HCT_MEMBRANE_NU2D_MIN, 1.0, false, false};
	const struct hct_bounds ht_b = {"ht", 0.0, 0.9, true, false};
	const struct hct_bounds any_b = {"value", NAN, NAN, false, false};
	struct hct_cells_params *p = &c->p;
	bool has_count, has_ht, has_x, has_y, has_a, found;
	long seed = (long)c->seed, nx = 0, ny = 0, na = 0;
	double ht = 0.0;
	int st;
	if ((st = hct_ini_get_double(ini, "cells", "R", &R_b, &p->R, &found)) ||
	    (st = hct_ini_get_double(ini, "cells", "nu2d", &nu_b, &p->nu2d, &found)) ||
	    (st = hct_ini_get_long(ini, "cells", "nodes", 0, 100000, &p->nodes, &found)) ||
	    (st = hct_ini_get_long(ini, "cells", "seed", 0, 4294967295L, &seed, &found)) ||
	    (st = hct_ini_get_long(ini, "cells", "count", 1, 10000000, &c->count, &has_count)) ||
	    (st = hct_ini_get_double(ini, "cells", "ht", &ht_b, &ht, &has_ht)) ||
	    (st = get_list(ini, "x", &any_b, c->x, &nx, &has_x)) ||
	    (st = get_list(ini, "y", &any_b, c->y, &ny, &has_y)) ||
	    (st = get_list(ini, "angle", &any_b, c->angle, &na, &has_a)))
		return st;
	c->seed = (unsigned long)seed;
	if ((st = hct_cells_params_check(p))) {
		char msg[512];
		snprintf(msg, sizeof msg, "%s", hct_errmsg());
		return hct_ini_error(ini, "cells", p->nodes > 0 ? "nodes" : "R", st, "%s", msg);
	}
	char rat[1100];
	if (2.0 * p->R + 2.0 * p->range > (double)lat->ny && 2.0 * p->R < (double)lat->ny &&
	    *hct_ini_where(ini, "interaction", "range", rat, sizeof rat))
		return hct_ini_error(ini, "interaction", "range", HCT_EDOMAIN,
				     "range %.6g: cells of radius R = %.6g do not fit across the "
				     "channel of width %ld with this range (2 R + 2 range = %.6g)",
				     p->range, p->R, lat->ny, 2.0 * p->R + 2.0 * p->range);
	if (2.0 * p->R + 2.0 * p->range > (double)lat->ny)
		return hct_ini_error(ini, "cells", "R", HCT_EDOMAIN,
				     "cells of radius %.6g do not fit across the channel of width "
				     "%ld (2 R + 2 range = %.6g)", p->R, lat->ny,
				     2.0 * p->R + 2.0 * p->range);
	const char *given[3] = {has_count ? "count" : NULL, has_ht ? "ht" : NULL,
				has_x ? "x" : has_y ? "y" : NULL};
	int ngiven = 0, first = -1;
	for (int k = 0; k < 3; k++)
		if (given[k]) {
			if (ngiven++ == 1) {
				char at[1100];
				return hct_ini_error(ini, "cells", given[k], HCT_ESYNTAX,
						     "conflicts with [cells] %s at %s (give one of "
						     "count, ht, or the positions x and y)", given[first],
						     hct_ini_where(ini, "cells", given[first], at,
								   sizeof at));
			}
			first = k;
		}
	if (ngiven == 0)
		return hct_ini_error(ini, "cells", NULL, HCT_ESYNTAX,
				     "one of count, ht, or the positions x and y is required");
	if (has_a && !has_x && !has_y)
		return hct_ini_error(ini, "cells", "angle", HCT_ESYNTAX,
				     "the angles of cells placed by position need x and y");
	if (has_x || has_y) {
		if (!has_x || !has_y)
			return hct_ini_error(ini, "cells", has_x ? "x" : "y", HCT_ESYNTAX,
					     "a position needs both x and y");
		if (nx != ny)
			return hct_ini_error(ini, "cells", "y", HCT_ESYNTAX,
					     "%ld values, [cells] x has %ld", ny, nx);
		if (has_a && na != nx)
			return hct_ini_error(ini, "cells", "angle", HCT_ESYNTAX,
					     "%ld values, [cells] x has %ld", na, nx);
		for (long i = 0; i < ny; i++)
			if (!(c->y[i] > 0.0 && c->y[i] < (double)lat->ny))
				return hct_ini_error(ini, "cells", "y", HCT_EDOMAIN,
						     "cell %ld at y = %.10g: outside the channel "
						     "0 < y < %ld", i, c->y[i], lat->ny);
		for (long i = 0; i < nx; i++) {
			c->angle_deg[i] = has_a ? c->angle[i] : 0.0;
			c->angle[i] = has_a ? c->angle[i] * M_PI / 180.0 : 0.0;
			c->x[i] -= (double)lat->nx * floor(c->x[i] / (double)lat->nx);
		}
		c->nplaced = nx;
		c->count = nx;
		where(ini, "cells", "x", c->at_place, sizeof c->at_place);
	} else if (has_ht) {
		c->ht_asked = ht;
		c->count = hct_cells_count_for_ht(ht, p->R, lat->nx, lat->ny);
		if (c->count < 1)
			return hct_ini_error(ini, "cells", "ht", HCT_EDOMAIN,
					     "H_t = %.6g gives no cell of radius %.6g in the %ld x "
					     "%ld channel (N = H_t L W / (pi R^2) rounds to 0)", ht,
					     p->R, lat->ny, lat->nx);
		where(ini, "cells", "ht", c->at_place, sizeof c->at_place);
	} else {
		/* Refused before anything is allocated for them. */
		const double ht_n = (double)c->count * M_PI * p->R * p->R /
				    ((double)lat->nx * (double)lat->ny);
		if (ht_n > 0.9)
			return hct_ini_error(ini, "cells", "count", HCT_EDOMAIN,
					     "%ld cells of radius %.6g are H_t = %.4g of the %ld x %ld "
					     "channel: more than 0.9", c->count, p->R, ht_n, lat->ny,
					     lat->nx);
		where(ini, "cells", "count", c->at_place, sizeof c->at_place);
	}
	return HCT_OK;
}

static int read_membrane(struct hct_ini *ini, struct hct_lbm_cells_opts *c)
{
	static const char *const kernels[] = {"2", "3", "4", NULL};
	const struct hct_bounds pos_b = {"value", 0.0, NAN, true, false};
	const struct hct_bounds nonneg_b = {"value", 0.0, NAN, false, false};
	struct hct_membrane_params *m = &c->p.membrane;
	bool has_ca, has_kappa, found;
	const char *str;
	int kernel = (int)c->p.kernel - 2, st;
	if ((st = hct_ini_get_double(ini, "membrane", "Ca", &pos_b, &c->ca, &has_ca)) ||
	    (st = hct_ini_get_double(ini, "membrane", "kappa", &pos_b, &m->kappa, &has_kappa)) ||
	    (st = hct_ini_get_double(ini, "membrane", "area", &nonneg_b, &m->ka, &found)) ||
	    (st = hct_ini_get_choice(ini, "membrane", "kernel", kernels, &kernel, &found)) ||
	    (st = hct_ini_get_string(ini, "membrane", "stretching", &str, &found)))
		return st;
	if (has_ca && has_kappa) {
		char at[1100];
		return hct_ini_error(ini, "membrane", "kappa", HCT_ESYNTAX,
				     "conflicts with [membrane] Ca at %s (give one of Ca, kappa)",
				     hct_ini_where(ini, "membrane", "Ca", at, sizeof at));
	}
	if (has_kappa)
		c->ca_given = false;
	c->p.kernel = (enum hct_ibm_kernel)(kernel + 2);
	if (found) {
		double ks;
		if (strcmp(str, "inextensible") == 0)
			m->ks = 0.0;
		else if (hct_parse_double(str, &ks) || !(ks > 0.0))
			return hct_ini_error(ini, "membrane", "stretching", HCT_EINVAL,
					     "'%s': expected 'inextensible' or a stretching modulus "
					     "> 0", str);
		else
			m->ks = ks;
	}
	return HCT_OK;
}

static int read_interaction(struct hct_ini *ini, struct hct_cells_params *p)
{
	const struct hct_bounds pos_b = {"value", 0.0, NAN, true, false};
	const struct hct_bounds nonneg_b = {"value", 0.0, NAN, false, false};
	bool found;
	int st;
	if ((st = hct_ini_get_double(ini, "interaction", "range", &pos_b, &p->range, &found)) ||
	    (st = hct_ini_get_double(ini, "interaction", "strength", &nonneg_b, &p->strength,
				     &found)))
		return st;
	return HCT_OK;
}

/* The key a failure of the cells' derivation or stability check goes
 * back to. */
static const char *cells_key(const struct hct_lbm_cells_opts *c, const char **section)
{
	const char *msg = hct_errmsg();
	*section = "membrane";
	if (strstr(msg, "stretching modulus"))
		return "stretching";
	if (strstr(msg, "area penalty"))
		return "area";
	if (strstr(msg, "repulsion")) {
		*section = "interaction";
		return "strength";
	}
	return c->ca_given ? "Ca" : "kappa";
}

/* Contract: name is the scene's file name for messages.  HCT_ESYNTAX for
 * a malformed, incomplete or unknown entry, HCT_EINVAL/HCT_EDOMAIN for a
 * value out of range (the message names file, line and key). */
int hct_lbm_scene_from_ini(struct hct_ini *ini, const char *name, struct hct_lbm_scene *sc)
{
	int st;
	memset(sc, 0, sizeof *sc);
	sc->lattice = hct_lbm_params_default();
	sc->run = hct_lbm_run_opts_default();
	sc->output = hct_lbm_output_opts_default();
	sc->checkpoint = hct_lbm_ckpt_opts_default();
	sc->cells = hct_lbm_cells_opts_default();
	if ((st = hct_ini_check_sections(ini, sections)) ||
	    (st = read_lattice(ini, name, &sc->lattice)) ||
	    (st = read_drive(ini, name, &sc->drive)) ||
	    (st = read_run(ini, name, &sc->lattice, &sc->run)))
		return st;
	sc->has_output = hct_ini_has_section(ini, "output");
	if (sc->has_output && (st = read_output(ini, &sc->output)))
		return st;
	sc->has_checkpoint = hct_ini_has_section(ini, "checkpoint");
	if (sc->has_checkpoint && (st = read_checkpoint(ini, &sc->checkpoint)))
		return st;
	sc->has_cells = hct_ini_has_section(ini, "cells");
	static const char *const needs_cells[] = {"membrane", "interaction"};
	for (int k = 0; k < 2; k++)
		if (!sc->has_cells && hct_ini_has_section(ini, needs_cells[k]))
			return hct_ini_error(ini, needs_cells[k], NULL, HCT_ESYNTAX,
					     "needs a [cells] section");
	if (sc->has_cells && ((st = read_interaction(ini, &sc->cells.p)) ||
			      (st = read_membrane(ini, &sc->cells)) ||
			      (st = read_cells(ini, &sc->lattice, &sc->cells))))
		return st;
	if ((st = hct_ini_check_unused(ini)))
		return st;
	sc->lattice.threads = sc->run.threads;
	if ((st = hct_lbm_scene_derive(sc))) {
		char msg[512], at[1100];
		snprintf(msg, sizeof msg, "%s", hct_errmsg());
		if (sc->has_cells && (st == HCT_EUNSTABLE || strstr(msg, "capillary number"))) {
			const char *sec, *key = cells_key(&sc->cells, &sec);
			return hct_ini_error(ini, sec, key, st, "refused before the run: %s", msg);
		}
		if (sc->has_cells && strstr(msg, "at the lowered drive"))
			return hct_ini_error(ini, "run", "steps", st, "%s", msg);
		/* The drive is the key at fault; tau and W enter with it. */
		const char *const *keys = drive_keys;
		return hct_ini_error(ini, "drive", keys[sc->drive.kind], st,
				     "%s (with [lattice] tau = %.6g%s%s, W = %ld)", msg,
				     sc->lattice.tau, *hct_ini_where(ini, "lattice", "tau", at,
								    sizeof at) ? " at " : "",
				     at, sc->lattice.ny);
	}
	if (sc->run.min_strain > 0.0 && sc->run.rel_err > 0.0 && !(sc->cells.gammadot > 0.0))
		return hct_ini_error(ini, "run", "min_strain", HCT_EDOMAIN,
				     "a strain gammadot t needs a drive with a nonzero shear rate");
	const double work = (double)sc->run.steps * (double)sc->lattice.nx * (double)sc->lattice.ny;
	if (sc->has_cells && sc->cells.lowered && work > HCT_LBM_MAX_UPDATES)
		return hct_ini_error(ini, "run", "steps", HCT_EINVAL,
				     "%ld steps at the drive lowered %.4g times for the cells' "
				     "stability are %.0f node updates, more than the largest run, "
				     "2^53", sc->run.steps, sc->cells.factor, work);
	return HCT_OK;
}

/* Contract: see scene.h. */
int hct_lbm_scene_check_ini(struct hct_ini *ini, const struct hct_lbm_scene *sc)
{
	bool tau;
	int st = hct_lbm_scene_check_tau(sc, &tau);
	if (!st)
		return HCT_OK;
	char msg[HCT_ERRMSG_SIZE];
	snprintf(msg, sizeof msg, "%s", hct_errmsg());
	return hct_ini_error(ini, tau ? "lattice" : "drive", tau ? "tau" : drive_keys[sc->drive.kind],
			     st, "refused before the run: %s", msg);
}
