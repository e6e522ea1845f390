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

static const char *const sections[] = {"lattice", "drive", "run", "output", "checkpoint", NULL};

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
	static const char *const keys[] = {"g", "umax", "reynolds"};
	const struct hct_bounds pos[] = {
		{"g", NAN, NAN, false, false},
		{"umax", 0.0, NAN, true, false},
		{"reynolds", 0.0, NAN, true, false},
	};
	int given = -1, st;
	if (!hct_ini_has_section(ini, "drive"))
		return hct_error(HCT_ESYNTAX, "%s: [drive]: missing required section", name);
	for (int k = 0; k < 3; k++) {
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
					     "g, umax, reynolds)", keys[given],
					     hct_ini_where(ini, "drive", keys[given], at, sizeof at));
		}
		given = k;
		d->kind = (enum hct_lbm_drive_kind)k;
		d->value = v;
	}
	if (given < 0)
		return hct_ini_error(ini, "drive", NULL, HCT_ESYNTAX,
				     "one of g, umax, reynolds is required");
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
	if ((st = hct_ini_check_unused(ini)))
		return st;
	sc->lattice.threads = sc->run.threads;
	if ((st = hct_lbm_scene_derive(sc))) {
		/* The drive is the key at fault; tau and W enter with it. */
		static const char *const keys[] = {"g", "umax", "reynolds"};
		char msg[512], at[1100];
		snprintf(msg, sizeof msg, "%s", hct_errmsg());
		return hct_ini_error(ini, "drive", keys[sc->drive.kind], st,
				     "%s (with [lattice] tau = %.6g%s%s, W = %ld)", msg,
				     sc->lattice.tau, *hct_ini_where(ini, "lattice", "tau", at,
								    sizeof at) ? " at " : "",
				     at, sc->lattice.ny);
	}
	return HCT_OK;
}
