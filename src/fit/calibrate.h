/* calibrate.h — the slit two-fluid model fitted to measured channel flows.
 *
 * The model (rheo/twofluid.h, geometry slit): a core of hematocrit
 * H = H_t h/c and Krieger–Dougherty viscosity (1 - H/H_m)^(-[eta] H_m)
 * in a channel of half-width h = W/2, inside a plasma layer of thickness
 * e = e0 (1 - H_t/H_m) at each wall (c = h - e).  Its three parameters
 *
 *     theta = (e0/R, [eta], H_m)
 *
 * are fitted to points (H_t, Q_RBC/Q_0, H_r, e/R) measured at one width
 * W/R, lengths in units of the cell radius R: the model depends on e0 and
 * W only through 2 e0/W, so the lattice's units drop out.  Any of the
 * three can be held fixed.
 *
 * Method: weighted nonlinear least squares, chi^2 = sum of the squared
 * residuals (model - data)/err over every observable of every point that
 * has one; a point may lack an observable (value or error NAN: that
 * residual is left out, and counted nowhere).  GSL's trust-region solver
 * (gsl_multifit_nlinear, Levenberg–Marquardt steps, Levenberg scaling)
 * works on unbounded variables z that map into the admissible region,
 *
 *     e0/R  = b_e s(z_e),          b_e = min(W/R)/2   (the core exists)
 *     [eta] = exp(z_k)
 *     H_m   = h_t + (1 - h_t) s(z_h),  h_t = max H_t  (H < H_m at every point)
 *
 * with s the logistic function and |z| <= HCT_CALIB_ZMAX, so that every
 * trial step of the solver is a valid model.  Its Jacobian is by central
 * differences in z.  The covariance of the estimates is (J^T J)^{-1}
 * with J the Jacobian of the weighted residuals in theta itself (central
 * differences, one-sided near a bound), from its singular values:
 * the errors of the data are taken as given (an absolute weighting), so
 * the covariance is not rescaled by chi^2/dof, which is reported beside
 * it as the test of those errors and of the model (about 1 when both
 * hold; p_value the chance of a chi^2 at least as large).
 *
 * Beside it, the scaled covariance takes the scatter of the data about
 * the fitted model as the measure of their errors when it exceeds them
 * (the Birge ratio):
 *
 *     s = sqrt(max(1, chi^2/dof))    (s = 1 when dof = 0),
 *     scaled covariance s^2 cov,   scaled errors s err
 *
 * With chi^2/dof <= 1 the scaled errors are the unscaled ones (the data's
 * errors are not shrunk by a lucky scatter); with dof = 0, which the fit
 * refuses, there is no scatter to measure them by and they are too.  The
 * unscaled errors are right when the model holds and the data's errors
 * are right; the scaled ones when the model is right but the errors are
 * all too small by one factor, and they are the more honest ones when
 * chi^2/dof >> 1 for a model defect: how well the data fix the
 * parameters of the best, still wrong, model, as if its misfit were
 * noise.
 *
 * The optimum H_o of the fitted model (the maximum of Q_RBC/Q_0 over H_t)
 * gets its error by the delta method: the gradient of H_o in theta, by
 * central differences, against the covariance, and its scaled error
 * against the scaled covariance is s ho_err.  Only s is stored: the
 * scaled errors are its products with the unscaled ones.  The
 * optimum of the data alone comes from a weighted quadratic fit of
 * Q_RBC/Q_0(H_t) around the largest measured value, with its error from
 * the points' error bars (not scaled).
 *
 * Errors: HCT_EINVAL for input that cannot be fitted (a bad value, too
 * few points, all points at one H_t, mixed widths, data that do not
 * determine a free parameter: a zero column of the Jacobian, columns
 * that are nearly dependent, or a standard error more than
 * HCT_CALIB_UNDETERMINED times its size: its value, or near 0 a
 * thousandth of its region's width), HCT_EDOMAIN for a start or held value
 * outside the model's region at the data (H_m <= H_t, 2 e0 >= W),
 * HCT_ENOCONV when the solver does not converge, makes no progress from
 * the start, or the model fails at a point during the iterations.
 * fit->bad_point then names the offending point when there is one.
 */
#ifndef HCT_CALIBRATE_H
#define HCT_CALIBRATE_H

#include <stdbool.h>
#include <stddef.h>

#include "rheo/twofluid.h"

enum { HCT_CALIB_E0, HCT_CALIB_INTRINSIC, HCT_CALIB_HMAX, HCT_CALIB_NPAR };

/* The largest |z| of the internal variables: s(30) = 1 - 9.4e-14, close
 * enough to the bound for any fit and far enough that H_m - max H_t and
 * W/2 - e0 stay resolved in double precision. */
#define HCT_CALIB_ZMAX 30.0

/* A free parameter whose standard error exceeds this many times its size
 * is not determined by the data: its interval says nothing, not even its
 * order of magnitude.  The study's fits that determine their parameters
 * have relative errors of 0.06 and below; a plug-flow core, whose
 * viscosity barely enters the residuals, gives [eta] errors of 100 (the
 * model's own data at e0/R = 3.17, [eta] = 22.9, H_m = 0.938) to 1e9 (the
 * extrapolated Ca 90 runs) times its value. */
#define HCT_CALIB_UNDETERMINED 10.0

/* One measured channel flow.  Q_RBC/Q_0 is the red-cell flux over the
 * cell-free flux at the same pressure gradient; e (per wall) and W in
 * units of the cell radius R.  An observable whose value or error is NAN
 * is missing; present errors are finite and positive. */
struct hct_calib_point {
	double ht;                  /* tube hematocrit, [0, 1) */
	double q_rbc, q_rbc_err;    /* Q_RBC/Q_0 */
	double h_r, h_r_err;        /* discharge hematocrit */
	double e, e_err;            /* cell-free layer e/R */
	double w_over_r;            /* channel width W/R */
};

/* Which observables of a point entered the fit. */
enum { HCT_CALIB_USE_Q = 1, HCT_CALIB_USE_HR = 2, HCT_CALIB_USE_E = 4 };

struct hct_calib_opts {
	bool fixed[HCT_CALIB_NPAR];   /* held at start[] */
	double start[HCT_CALIB_NPAR]; /* NAN: chosen from the data (see calibrate.c) */
	bool allow_mixed;   /* points at different W/R in one fit */
	double w_rtol;      /* W/R counts as one width within this relative difference */
	double xtol, gtol, ftol;   /* gsl_multifit_nlinear_driver's tests */
	int maxiter;
	double rank_tol;    /* smallest singular value of the column-scaled J, relative */
	double jac_step;    /* relative step of the covariance's Jacobian */
	double ho_step;     /* relative step of the gradient of H_o */
	double ho_tol;      /* relative tolerance of H_o */
	int ho_maxeval;
	int data_halfwidth; /* distinct H_t on each side of the data's maximum */
};

struct hct_calib_opts hct_calib_opts_default(void);

/* The fitted model at one point: its values and the residuals
 * (model - data)/err, 0 for an observable not used. */
struct hct_calib_resid {
	unsigned used;             /* HCT_CALIB_USE_* */
	double q_rbc, h_r, e;      /* the model at the point */
	double r_q, r_hr, r_e;
};

struct hct_calib_fit {
	double theta[HCT_CALIB_NPAR];   /* estimates (held ones: their value) */
	double err[HCT_CALIB_NPAR];     /* standard errors, 0 when held */
	double cov[HCT_CALIB_NPAR][HCT_CALIB_NPAR];
	double err_scale;   /* s = sqrt(max(1, chi2/dof)), 1 when dof = 0: the
			       scaled errors are s err, the scaled covariance s^2 cov */
	double corr[HCT_CALIB_NPAR][HCT_CALIB_NPAR]; /* 1 on the diagonal, 0 for held ones */
	bool fixed[HCT_CALIB_NPAR];
	bool at_bound[HCT_CALIB_NPAR];  /* the estimate sits on its bound */
	double lo[HCT_CALIB_NPAR], hi[HCT_CALIB_NPAR]; /* the admissible region */
	size_t npoints;     /* points with at least one observable */
	size_t nres;        /* residuals */
	size_t nfree, dof;  /* dof = nres - nfree */
	double chi2, chi2_dof, p_value;
	double w_over_r;    /* the (first point's) width */
	double ht_max;
	int iterations;
	int info;           /* GSL's reason: 1 small step, 2 small gradient, 3 small change */
	long bad_point;     /* the point an error is about, or -1 */
};

/* The factor s of the scaled errors: sqrt(max(1, chi2/dof)), and 1 for
 * dof = 0 or a chi2 that is not a number. */
double hct_calib_err_scale(double chi2, size_t dof);

/* Fit the n points pts; res (n entries, may be NULL) gets each point's
 * model values and residuals.  See the top of the file for the errors. */
int hct_calib_fit(const struct hct_calib_point *pts, size_t n, const struct hct_calib_opts *o,
		  struct hct_calib_fit *fit, struct hct_calib_resid *res);

/* The fitted model as two-fluid parameters, slit geometry, with e0 in
 * units of R times r (r = 1: units of R; r = R in µm: µm). */
struct hct_twofluid_params hct_calib_params(const struct hct_calib_fit *fit, double r);

struct hct_calib_optimum {
	double ho, ho_err;      /* H_t of the maximum of Q_RBC/Q_0, its standard error */
	double q_opt;           /* Q_RBC/Q_0 there */
	int edge;               /* -1 / +1: on the lower / upper end of the H_t interval */
	double grad[HCT_CALIB_NPAR]; /* dH_o/dtheta (0 for held parameters) */
};

/* The optimum of the fitted model at width w_over_r. */
int hct_calib_model_optimum(const struct hct_calib_fit *fit, const struct hct_calib_opts *o,
			    double w_over_r, struct hct_calib_optimum *opt);

struct hct_calib_data_optimum {
	double ho, ho_err;      /* vertex of the quadratic, its standard error */
	double q_max;           /* the quadratic's value there */
	double ht_lo, ht_hi;    /* the H_t window of the quadratic */
	size_t npts;            /* points in it */
};

/* The optimum read off the points (those with Q_RBC/Q_0): a weighted
 * least-squares quadratic in H_t through the points at the halfwidth
 * distinct H_t on either side of the largest measured Q_RBC/Q_0 (the
 * mean at each H_t), and its vertex, whose error follows from the
 * quadratic's covariance (delta method).  HCT_EINVAL with fewer than
 * three distinct H_t; HCT_EDOMAIN when the data have no interior
 * maximum (largest value at the smallest or largest H_t), when the
 * quadratic does not open downwards, or when its vertex leaves the
 * window. */
int hct_calib_data_optimum(const struct hct_calib_point *pts, size_t n, int halfwidth,
			   struct hct_calib_data_optimum *d);

#endif
