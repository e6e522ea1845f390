/* scene.c — defaults, derived drive quantities and the stability guards
 * of a channel scene (scene.h).  Poiseuille relations: U_max = g W^2/(8 nu)
 * in a channel of width W, nu = (tau - 1/2)/3 in lattice units; simple
 * shear: walls at -U and +U, U = gammadot W / 2; cells: Ca = eta gammadot
 * R^3 / kappa with eta = nu (density 1). */
#include "lbm/scene.h"
#include "core/status.h"

#include <math.h>
#include <string.h>

struct hct_lbm_run_opts hct_lbm_run_opts_default(void)
{
	struct hct_lbm_run_opts o = {
		.steps = 0, .warmup = 0, .sample = 0, .tol = 0.0, .rel_err = 0.0,
		.min_strain = 0.0, .check = 1000,
		.umax_stop = 0.3, .mass_tol = 1e-8, .unsafe = false, .threads = 0,
	};
	return o;
}

struct hct_lbm_output_opts hct_lbm_output_opts_default(void)
{
	struct hct_lbm_output_opts o = {.vtk = 0, .series = true, .profile = true};
	return o;
}

struct hct_lbm_cells_opts hct_lbm_cells_opts_default(void)
{
	struct hct_lbm_cells_opts o;
	memset(&o, 0, sizeof o);
	o.p = hct_cells_params_default();
	o.count = 0;
	o.seed = 1;
	o.ca_given = true;
	o.ca = 0.9;
	o.factor = 1.0;
	return o;
}

struct hct_lbm_ckpt_opts hct_lbm_ckpt_opts_default(void)
{
	struct hct_lbm_ckpt_opts o = {.every = 0, .seconds = 0.0, .final = true};
	strcpy(o.file, "checkpoint.lbm");
	return o;
}

/* Multiplies a step count by f >= 1, rounded up; HCT_EINVAL beyond 2^50. */
static int scale_steps(long *n, double f)
{
	double v = ceil((double)*n * f);
	if (v > 1125899906842624.0)
		return hct_error(HCT_EINVAL, "%ld steps at the lowered drive would be %.4g, more "
				 "than 2^50", *n, v);
	*n = (long)v;
	return HCT_OK;
}

/* The cells' share of the derivation (scene.h): Ca or kappa, and the
 * drive lowered (g, U_max and the step counts scaled) when Ca asks for a
 * kappa beyond the explicit coupling's bending limit.  Called once per
 * scene.  HCT_EDOMAIN for Ca without a shear rate; HCT_EUNSTABLE (from
 * hct_cells_check) for moduli given beyond their limits. */
static int derive_cells(struct hct_lbm_scene *sc, double nu, double *g, double *umax)
{
	struct hct_lbm_cells_opts *c = &sc->cells;
	const double W = (double)sc->lattice.ny, R = c->p.R;
	const double u = fabs(*umax);
	int st;
	c->umax_asked = u;
	c->factor = 1.0;
	c->lowered = false;
	c->steps_asked = sc->run.steps;
	c->warmup_asked = sc->run.warmup;
	c->sample_asked = sc->run.sample;
	double gd = hct_cells_shear_rate(u, W);
	if (c->ca_given) {
		if (!(gd > 0.0))
			return hct_error(HCT_EDOMAIN, "a capillary number needs a drive with a "
					 "nonzero shear rate (give [membrane] kappa instead)");
		if ((st = hct_cells_params_check(&c->p)))
			return st;
		double um = hct_cells_umax_for_ca(&c->p, c->ca, W, u);
		if (um < u) {
			double f = u / um;
			if ((st = scale_steps(&sc->run.steps, f)) ||
			    (st = scale_steps(&sc->run.warmup, f)) ||
			    (st = scale_steps(&sc->run.sample, f)))
				return st;
			*g /= f;
			*umax /= f;
			gd = hct_cells_shear_rate(um, W);
			c->lowered = true;
			c->factor = f;
		}
		c->p.membrane.kappa = hct_cells_kappa(nu, gd, R, c->ca);
	} else {
		c->ca = gd > 0.0 ? hct_cells_ca(nu, gd, R, c->p.membrane.kappa) : 0.0;
	}
	c->gammadot = gd;
	return hct_cells_check(&c->p, nu);
}

/* Contract: lattice parameters valid (hct_lbm_params_check); sets nu,
 * lattice.gx, umax, mach, reynolds.  HCT_EINVAL for a bad drive value. */
int hct_lbm_scene_derive(struct hct_lbm_scene *sc)
{
	int st = hct_lbm_params_check(&sc->lattice);
	if (st)
		return st;
	const double W = (double)sc->lattice.ny;
	const double nu = hct_lbm_viscosity(sc->lattice.tau);
	double g;
	switch (sc->drive.kind) {
	case HCT_LBM_DRIVE_G:
		g = sc->drive.value;
		break;
	case HCT_LBM_DRIVE_UMAX:
		g = 8.0 * nu * sc->drive.value / (W * W);
		break;
	case HCT_LBM_DRIVE_RE:
		g = 8.0 * nu * (sc->drive.value * nu / W) / (W * W);
		break;
	case HCT_LBM_DRIVE_SHEAR:
		g = 0.0;
		break;
	default:
		return hct_error(HCT_EINVAL, "unknown drive kind %d", (int)sc->drive.kind);
	}
	if (!isfinite(g))
		return hct_error(HCT_EINVAL, "gives a body force g = 8 nu U_max / W^2 beyond the "
				 "range of a double");
	const bool shear = sc->drive.kind == HCT_LBM_DRIVE_SHEAR;
	double umax = shear ? 0.5 * sc->drive.value * W : g * W * W / (8.0 * nu);
	if (!isfinite(umax) || !isfinite(fabs(umax) * W / nu))
		return hct_error(HCT_EINVAL, "gives a %s U_max beyond the range of a double",
				 shear ? "wall velocity" : "centre-line velocity");
	sc->nu = nu;
	sc->lattice.gy = 0.0;
	if (sc->has_cells) {
		int st2 = derive_cells(sc, nu, &g, &umax);
		if (st2)
			return st2;
	}
	sc->lattice.gx = g;
	sc->lattice.wall_u[0] = shear ? -umax : 0.0;
	sc->lattice.wall_u[1] = shear ? umax : 0.0;
	sc->umax = umax;
	sc->mach = fabs(sc->umax) / HCT_LBM_CS;
	sc->reynolds = fabs(sc->umax) * W / nu;
	if (shear && fabs(umax) >= 0.3)
		return hct_error(HCT_EDOMAIN, "gives walls moving at U = gammadot W / 2 = %.6g: "
				 "must be below 0.3 (lattice units)", fabs(umax));
	return HCT_OK;
}

int hct_lbm_scene_check(const struct hct_lbm_scene *sc)
{
	bool tau;
	return hct_lbm_scene_check_tau(sc, &tau);
}

int hct_lbm_scene_check_tau(const struct hct_lbm_scene *sc, bool *tau_at_fault)
{
	*tau_at_fault = false;
	if (sc->run.unsafe)
		return HCT_OK;
	if (sc->mach > 0.1)
		return hct_error(HCT_EDOMAIN,
				 "Mach number U_max/c_s = %.4g > 0.1 (U_max = %.4g, g = %.4g, "
				 "tau = %.4g, W = %ld): compressibility errors; lower the drive, "
				 "or force the run ([run] unsafe = yes, --force)",
				 sc->mach, sc->umax, sc->lattice.gx, sc->lattice.tau, sc->lattice.ny);
	if (sc->has_cells) {
		/* The stability limits of the cells (cells.h) were measured for
		 * tau in [0.6, 2]; beyond, crowded cells diverge within a few
		 * hundred steps even at a slow drive. */
		const double tau = sc->lattice.tau;
		*tau_at_fault = tau < HCT_CELLS_TAU_MIN || tau > HCT_CELLS_TAU_MAX;
		if (*tau_at_fault)
			return hct_error(HCT_EDOMAIN,
					 "tau = %.4g with cells: the stability limits of the "
					 "membrane and the repulsion hold for tau in [%.4g, %.4g], "
					 "where they were measured; choose tau there, or force the "
					 "run ([run] unsafe = yes, --force)",
					 tau, HCT_CELLS_TAU_MIN, HCT_CELLS_TAU_MAX);
		/* Inertia acts on a cell through its own Reynolds number, which
		 * stays small in wide channels where U_max W/nu does not. */
		const double R = sc->cells.p.R;
		const double rep = hct_cells_shear_rate(sc->umax, sc->lattice.ny) * R * R / sc->nu;
		if (rep > 0.1)
			return hct_error(HCT_EDOMAIN,
					 "cell Reynolds number gammadot R^2/nu = %.4g > 0.1 "
					 "(gammadot = 2 U_max/W = %.4g, R = %.4g, nu = %.4g): inertia "
					 "would move the cells; lower the drive, or force the run "
					 "([run] unsafe = yes, --force)",
					 rep, hct_cells_shear_rate(sc->umax, sc->lattice.ny), R, sc->nu);
		return HCT_OK;
	}
	if (sc->reynolds > 1.0)
		return hct_error(HCT_EDOMAIN,
				 "Reynolds number U_max W/nu = %.4g > 1 (U_max = %.4g, W = %ld, "
				 "nu = %.4g): outside the Stokes regime of the model; lower the "
				 "drive, or force the run ([run] unsafe = yes, --force)",
				 sc->reynolds, sc->umax, sc->lattice.ny, sc->nu);
	return HCT_OK;
}
