/* extrapolate.h — results of hct-lbm runs extrapolated to infinite
 * resolution.
 *
 * A run resolves a red cell of radius R lattice units; its observables
 * (Q_RBC/Q_0, H_r, e/R, and Q_T/Q_0 = 1/eta_app: the fluxes, not the
 * viscosity, whose inverse they are) approach their continuum values with an
 * error of first order in the lattice spacing over the cell, 1/R.  Runs
 * of one channel (one W/R, Ca, nu2d, asked H_t) at several R are fitted
 * by weighted least squares to the law
 *
 *     y(R) = y_inf + a/R,
 *
 * chi^2 = sum_i ((y_i - y_inf - a/R_i)/err_i)^2, whose minimum is linear
 * in (y_inf, a): with x = 1/R, weights w = 1/err^2, S = sum w, the
 * weighted mean xbar = sum w x / S and Sxx = sum w (x - xbar)^2,
 *
 *     a = sum w (x - xbar) y / Sxx,      y_inf = ybar - a xbar,
 *     var a = 1/Sxx,  var y_inf = 1/S + xbar^2/Sxx,  cov = -xbar/Sxx.
 *
 * The errors of the runs are taken as given (the covariance is not
 * rescaled by chi^2/dof; hct_calib_err_scale(chi2, dof) of
 * fit/calibrate.h gives the factor that would);
 * chi^2 with dof = n - 2 tests them and the law (p the chance of a chi^2
 * at least as large).  With two resolutions the
 * line passes through both points: chi^2 = 0 with dof = 0, p = 1, and the
 * law is not tested at all.
 *
 * hct_extrap_fit() is that fit alone; hct_extrap_groups() sorts rows of
 * runs by their asked H_t (the cells.ht of the scene, from which the
 * number of cells was rounded; the actual H_t differs with R) and
 * extrapolates each group's four observables.
 *
 * Errors: HCT_EINVAL for input that cannot be extrapolated (bad values,
 * fewer than two distinct R, runs of different channels, two runs at one
 * R and H_t), HCT_ENOMEM.
 */
#ifndef HCT_EXTRAPOLATE_H
#define HCT_EXTRAPOLATE_H

#include <stddef.h>

/* One measurement: R in lattice units, y and its standard error. */
struct hct_extrap_point {
	double r, y, err;
};

struct hct_extrap_fit {
	double y_inf, y_inf_err;   /* the limit R -> infinity and its standard error */
	double a, a_err;           /* the slope in 1/R */
	double cov;                /* covariance of y_inf and a */
	double chi2;
	size_t n, dof;             /* points, n - 2 */
	double p_value;            /* Q(chi2, dof); 1 for dof = 0 (no test) */
	size_t n_r;                /* distinct R */
	long bad_point;            /* the point an error is about, or -1 */
};

/* Two R are one resolution within this relative difference. */
#define HCT_EXTRAP_R_RTOL 1e-9

/* Fit y = y_inf + a/R to the n points p.  HCT_EINVAL for an R that is
 * not finite and positive, a y that is not finite, an error that is not
 * finite and positive (f->bad_point names the point), or fewer than two
 * distinct R (within HCT_EXTRAP_R_RTOL). */
int hct_extrap_fit(const struct hct_extrap_point *p, size_t n, struct hct_extrap_fit *f);

/* ---- runs grouped by their asked H_t ---- */

enum { HCT_EXTRAP_Q, HCT_EXTRAP_HR, HCT_EXTRAP_E, HCT_EXTRAP_QT, HCT_EXTRAP_NOBS };

/* The names of the observables in messages: "Q_rbc/Q_0", "H_r", "e/R",
 * "Q_T/Q_0". */
extern const char *const hct_extrap_obs_name[HCT_EXTRAP_NOBS];

/* One run.  Lengths over the cell radius R (R itself in lattice units);
 * y[HCT_EXTRAP_Q] = Q_RBC/Q_0, y[HCT_EXTRAP_HR] = H_r, y[HCT_EXTRAP_E] =
 * e/R, y[HCT_EXTRAP_QT] = Q_T/Q_0 = 1/eta_app, each with its standard
 * error (that of Q_T/Q_0 from eta_app's: eta_app_err/eta_app^2). */
struct hct_extrap_row {
	double r;           /* cell radius, lattice units, > 0 */
	double ht_asked;    /* the scene's cells.ht, [0, 1) */
	double ht;          /* the actual H_t = N pi R^2/(L W), [0, 1) */
	double w_over_r;    /* W/R, W the width in lattice units */
	double ca, nu2d;    /* > 0 */
	unsigned flags;     /* the run's flags (or-ed per group) */
	double y[HCT_EXTRAP_NOBS], err[HCT_EXTRAP_NOBS];
};

struct hct_extrap_opts {
	double ht_tol;      /* asked H_t are one within this absolute difference */
	double rtol;        /* R, Ca, nu2d, W/R are equal within this relative difference */
	double p_min;       /* the law fails where its chi2's p is below this (0.01) */
};

struct hct_extrap_opts hct_extrap_opts_default(void);

/* One asked H_t extrapolated. */
struct hct_extrap_group {
	double ht;          /* the asked H_t (that of the group's first row) */
	double ht_spread;   /* max - min of the rows' actual H_t */
	unsigned flags;     /* or of the rows' flags */
	size_t nrows;       /* rows = distinct R (two at one R are twins, refused) */
	double r_min, r_max;
	struct hct_extrap_fit fit[HCT_EXTRAP_NOBS];
	/* Where an observable's law fails (p < p_min) over four or more R:
	 * the coarsest runs left out one R after another while three R or
	 * more remain, the first R_min from which on it holds (p >= p_min)
	 * and that fit, tail[j]; NAN where it fails from every such R_min.
	 * 0 (tail[j] zero) where the law holds, is not tested, or has
	 * fewer than four R. */
	double from_r[HCT_EXTRAP_NOBS];
	struct hct_extrap_fit tail[HCT_EXTRAP_NOBS];
};

struct hct_extrap_result {
	struct hct_extrap_group *group;  /* caller's array of n entries, by rising H_t */
	size_t ngroup;
	double *dropped;    /* caller's array of n: the asked H_t of the groups
			       with one R only, dropped, rising */
	size_t ndropped;
	double w_over_r;    /* W/R of the rows at the largest R */
	double r_finest;    /* that R */
	double ca, nu2d;    /* those of the first row */
	long bad_row, bad_row2;   /* the rows an error is about, or -1 */
};

/* Group the n rows by asked H_t (within o->ht_tol of the smallest of the
 * group) and extrapolate each observable of each group with at least two
 * distinct R; a group with one R is dropped (listed in res->dropped).
 * Where the law fails over four R or more, the group's from_r says from
 * which R on it holds.
 * res->group and res->dropped must hold n entries each.
 *
 * The rows must be of one channel: Ca and nu2d equal to the first row's
 * within o->rtol (relative), and W/R equal up to the rounding of W to
 * whole lattice units, that is the intervals [W/R - 0.5/R, W/R + 0.5/R]
 * of all rows have a common point; the rows at one R must have one W/R
 * (within o->rtol), and that of the largest R is res->w_over_r, the
 * width of the extrapolated channel.
 *
 * HCT_EINVAL (res->bad_row, and bad_row2 for a pair, name the rows): no
 * rows; options outside [0, 1); a bad value in a row; Ca, nu2d or W/R
 * of two rows apart; twins (hct_extrap_twins: two rows at one R and one
 * asked H_t); no group with two distinct R (all dropped: res->dropped
 * lists them).  HCT_ENOMEM. */
int hct_extrap_groups(const struct hct_extrap_row *rows, size_t n,
		      const struct hct_extrap_opts *o, struct hct_extrap_result *res);

/* Twins among the n rows: two runs of one channel at one R (within
 * HCT_EXTRAP_R_RTOL) and one asked H_t (within o->ht_tol of the smallest
 * of its group, as hct_extrap_groups() groups them), with W/R, Ca and
 * nu2d equal within o->rtol (Ca, nu2d: or both NAN, not given).  Such
 * rows are one run given twice, or repeated runs to be joined into one
 * first: the extrapolation has one run per R, and a fit would count the
 * run twice.  HCT_EINVAL for the first pair found by rising asked H_t,
 * *first and *second its rows (by rising asked H_t, then index); else
 * HCT_OK with both -1.  HCT_ENOMEM.  The values are not checked. */
int hct_extrap_twins(const struct hct_extrap_row *rows, size_t n,
		     const struct hct_extrap_opts *o, long *first, long *second);

#endif
