/* scene.c — defaults, derived drive quantities and the stability guards
 * of a channel scene (scene.h).  Poiseuille relations: U_max = g W^2/(8 nu)
 * in a channel of width W, nu = (tau - 1/2)/3 in lattice units. */
#include "lbm/scene.h"
#include "core/status.h"

#include <math.h>
#include <string.h>

struct hct_lbm_run_opts hct_lbm_run_opts_default(void)
{
	struct hct_lbm_run_opts o = {
		.steps = 0, .warmup = 0, .sample = 0, .tol = 0.0, .check = 1000,
		.umax_stop = 0.3, .mass_tol = 1e-8, .unsafe = false, .threads = 0,
	};
	return o;
}

struct hct_lbm_output_opts hct_lbm_output_opts_default(void)
{
	struct hct_lbm_output_opts o = {.vtk = 0, .series = true, .profile = true};
	return o;
}

struct hct_lbm_ckpt_opts hct_lbm_ckpt_opts_default(void)
{
	struct hct_lbm_ckpt_opts o = {.every = 0, .seconds = 0.0, .final = true};
	strcpy(o.file, "checkpoint.lbm");
	return o;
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
	default:
		return hct_error(HCT_EINVAL, "unknown drive kind %d", (int)sc->drive.kind);
	}
	if (!isfinite(g))
		return hct_error(HCT_EINVAL, "gives a body force g = 8 nu U_max / W^2 beyond the "
				 "range of a double");
	const double umax = g * W * W / (8.0 * nu);
	if (!isfinite(umax) || !isfinite(fabs(umax) * W / nu))
		return hct_error(HCT_EINVAL, "gives a centre-line velocity U_max = g W^2/(8 nu) or "
				 "a Reynolds number U_max W/nu beyond the range of a double");
	sc->nu = nu;
	sc->lattice.gx = g;
	sc->lattice.gy = 0.0;
	sc->umax = umax;
	sc->mach = fabs(sc->umax) / HCT_LBM_CS;
	sc->reynolds = fabs(sc->umax) * W / nu;
	return HCT_OK;
}

int hct_lbm_scene_check(const struct hct_lbm_scene *sc)
{
	if (sc->run.unsafe)
		return HCT_OK;
	if (sc->mach > 0.1)
		return hct_error(HCT_EDOMAIN,
				 "Mach number U_max/c_s = %.4g > 0.1 (U_max = %.4g, g = %.4g, "
				 "tau = %.4g, W = %ld): compressibility errors; lower the drive, "
				 "or force the run ([run] unsafe = yes, --force)",
				 sc->mach, sc->umax, sc->lattice.gx, sc->lattice.tau, sc->lattice.ny);
	if (sc->reynolds > 1.0)
		return hct_error(HCT_EDOMAIN,
				 "Reynolds number U_max W/nu = %.4g > 1 (U_max = %.4g, W = %ld, "
				 "nu = %.4g): outside the Stokes regime of the model; lower the "
				 "drive, or force the run ([run] unsafe = yes, --force)",
				 sc->reynolds, sc->umax, sc->lattice.ny, sc->nu);
	return HCT_OK;
}
