/* calibrate.c — weighted least squares of the slit two-fluid model
 * (calibrate.h).
 *
 * Starting values left NAN are taken from the data: H_m three quarters of
 * the way from the largest H_t to 1, [eta] = 2.5 (Einstein's value for
 * spheres; discs in 2D have 2), and e0/R from the measured layer through
 * e0 = e/(1 - H_t/H_m) averaged over the points (a quarter of the
 * half-width when no point has e), kept inside (0.02, 0.9) of its range.
 * A held parameter has no automatic value: its start[] must be given.
 */
#include "fit/calibrate.h"
#include "core/mem.h"
#include "core/status.h"
#include "rheo/law.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multifit_nlinear.h>

static const char *const NAME[HCT_CALIB_NPAR] = {"e0/R", "intrinsic", "hmax"};

struct hct_calib_opts hct_calib_opts_default(void)
{
	return (struct hct_calib_opts){
		.fixed = {false, false, false},
		.start = {NAN, NAN, NAN},
		.allow_mixed = false,
		.w_rtol = 1e-9,
		.xtol = 1e-10,
		.gtol = 1e-10,
		.ftol = 1e-15,
		.maxiter = 500,
		.rank_tol = 1e-10,
		.jac_step = 6e-6,
		.ho_step = 1e-4,
		.ho_tol = 1e-12,
		.ho_maxeval = 500,
		.data_halfwidth = 2,
	};
}

double hct_calib_err_scale(double chi2, size_t dof)
{
	if (dof == 0)
		return 1;
	const double r = chi2 / (double)dof;
	return r > 1 ? sqrt(r) : 1;
}

struct hct_twofluid_params hct_calib_params(const struct hct_calib_fit *fit, double r)
{
	return (struct hct_twofluid_params){HCT_GEOM_SLIT, fit->theta[HCT_CALIB_E0] * r,
					    fit->theta[HCT_CALIB_INTRINSIC],
					    fit->theta[HCT_CALIB_HMAX]};
}

/* ---- the residuals ---- */

struct ctx {
	const struct hct_calib_point *pts;
	size_t n;
	unsigned *used;             /* per point */
	size_t nres, nfree;
	int free_idx[HCT_CALIB_NPAR];
	double held[HCT_CALIB_NPAR];
	double lo[HCT_CALIB_NPAR], hi[HCT_CALIB_NPAR];
	double step;                /* relative step of the Jacobian in z */
	double *r0, *ra, *rb;       /* scratch residual vectors */
	int status;                 /* a model failure inside GSL's loop */
	long bad;
};

static unsigned observables(const struct hct_calib_point *p)
{
	unsigned u = 0;
	if (!isnan(p->q_rbc) && !isnan(p->q_rbc_err))
		u |= HCT_CALIB_USE_Q;
	if (!isnan(p->h_r) && !isnan(p->h_r_err))
		u |= HCT_CALIB_USE_HR;
	if (!isnan(p->e) && !isnan(p->e_err))
		u |= HCT_CALIB_USE_E;
	return u;
}

/* The weighted residuals r[] at theta (and, with res, each point's model
 * values); a model failure names the point. */
static int residuals(struct ctx *c, const double *th, double *r, struct hct_calib_resid *res)
{
	const struct hct_twofluid_params p = {HCT_GEOM_SLIT, th[0], th[1], th[2]};
	struct hct_twofluid_state s;
	size_t k = 0;
	for (size_t i = 0; i < c->n; i++) {
		const struct hct_calib_point *q = &c->pts[i];
		const unsigned u = c->used[i];
		int st;
		if (res)
			res[i] = (struct hct_calib_resid){0};
		if (!u)
			continue;
		if ((st = hct_twofluid_eval(&p, q->w_over_r, q->ht, &s))) {
			c->bad = (long)i;
			return hct_error_prefix(st, "the model at H_t = %.10g, W/R = %.10g: ", q->ht,
						q->w_over_r);
		}
		const double rq = (s.q_rbc - q->q_rbc) / q->q_rbc_err;
		const double rh = (s.h_r - q->h_r) / q->h_r_err;
		const double re = (s.e - q->e) / q->e_err;
		if (u & HCT_CALIB_USE_Q)
			r[k++] = rq;
		if (u & HCT_CALIB_USE_HR)
			r[k++] = rh;
		if (u & HCT_CALIB_USE_E)
			r[k++] = re;
		if (res)
			res[i] = (struct hct_calib_resid){u, s.q_rbc, s.h_r, s.e,
							  u & HCT_CALIB_USE_Q ? rq : 0,
							  u & HCT_CALIB_USE_HR ? rh : 0,
							  u & HCT_CALIB_USE_E ? re : 0};
	}
	return HCT_OK;
}

/* ---- the internal variables z ---- */

static double logistic(double z)
{
	return z >= 0 ? 1 / (1 + exp(-z)) : exp(z) / (1 + exp(z));
}

static double clampz(double z)
{
	return fmax(-HCT_CALIB_ZMAX, fmin(HCT_CALIB_ZMAX, z));
}

static double to_theta1(const struct ctx *c, int j, double z)
{
	z = clampz(z);
	if (j == HCT_CALIB_INTRINSIC)
		return exp(z);
	return c->lo[j] + (c->hi[j] - c->lo[j]) * logistic(z);
}

static double to_z1(const struct ctx *c, int j, double th)
{
	if (j == HCT_CALIB_INTRINSIC)
		return clampz(log(th));
	const double s = (th - c->lo[j]) / (c->hi[j] - c->lo[j]);
	return clampz(log(s / (1 - s)));
}

static void to_theta(const struct ctx *c, const gsl_vector *x, double *th)
{
	memcpy(th, c->held, sizeof c->held);
	for (size_t a = 0; a < c->nfree; a++)
		th[c->free_idx[a]] = to_theta1(c, c->free_idx[a], gsl_vector_get(x, a));
}

static int gsl_f(const gsl_vector *x, void *params, gsl_vector *f)
{
	struct ctx *c = params;
	double th[HCT_CALIB_NPAR];
	to_theta(c, x, th);
	if ((c->status = residuals(c, th, c->r0, NULL)))
		return GSL_EDOM;
	for (size_t k = 0; k < c->nres; k++)
		gsl_vector_set(f, k, c->r0[k]);
	return GSL_SUCCESS;
}

/* The Jacobian in z by central differences: every z is admissible. */
static int gsl_df(const gsl_vector *x, void *params, gsl_matrix *J)
{
	struct ctx *c = params;
	double th[HCT_CALIB_NPAR];
	to_theta(c, x, th);
	for (size_t a = 0; a < c->nfree; a++) {
		const int j = c->free_idx[a];
		const double z = gsl_vector_get(x, a), h = c->step * fmax(1, fabs(z));
		const double zp = z + h, zm = z - h;
		th[j] = to_theta1(c, j, zp);
		if ((c->status = residuals(c, th, c->ra, NULL)))
			return GSL_EDOM;
		th[j] = to_theta1(c, j, zm);
		if ((c->status = residuals(c, th, c->rb, NULL)))
			return GSL_EDOM;
		th[j] = to_theta1(c, j, z);
		for (size_t k = 0; k < c->nres; k++)
			gsl_matrix_set(J, k, a, (c->ra[k] - c->rb[k]) / (zp - zm));
	}
	return GSL_SUCCESS;
}

/* ---- derivatives in theta ---- */

/* A vector function of theta, m values. */
typedef int (*vec_fn)(void *ctx, const double *th, double *out);

static int res_fn(void *ctx, const double *th, double *out)
{
	return residuals(ctx, th, out, NULL);
}

/* d f / d theta_j into col (m values), f0 = f(theta): central
 * differences with step h0, or the one-sided three-point formula
 * (O(h^2) as well) pointing away from a bound closer than h0, the step
 * halved until the points fit inside (lo, hi). */
static int fd_column(vec_fn f, void *ctx, const double *theta, int j, double lo, double hi,
		     double h0, size_t m, const double *f0, double *a, double *b, double *col)
{
	double th[HCT_CALIB_NPAR], x = theta[j], h = h0;
	int st;
	memcpy(th, theta, sizeof th);
	for (int tries = 0; tries < 200; tries++, h /= 2) {
		if (x - h > lo && x + h < hi) {
			const double xp = x + h, xm = x - h;
			th[j] = xp;
			if ((st = f(ctx, th, a)))
				return st;
			th[j] = xm;
			if ((st = f(ctx, th, b)))
				return st;
			for (size_t k = 0; k < m; k++)
				col[k] = (a[k] - b[k]) / (xp - xm);
			return HCT_OK;
		}
		const double s = x + 2 * h < hi ? 1 : x - 2 * h > lo ? -1 : 0;
		if (s != 0) {
			const double x1 = x + s * h, x2 = x + 2 * s * h;
			th[j] = x1;
			if ((st = f(ctx, th, a)))
				return st;
			th[j] = x2;
			if ((st = f(ctx, th, b)))
				return st;
			for (size_t k = 0; k < m; k++)
				col[k] = (-3 * f0[k] + 4 * a[k] - b[k]) / (x2 - x);
			return HCT_OK;
		}
	}
	return hct_error(HCT_EDOMAIN, "%s = %.10g: no room for a difference step inside "
			 "(%.10g, %.10g)", NAME[j], x, lo, hi);
}

/* The size of theta_j: its value, or a thousandth of its region's width
 * when the value is smaller (a parameter near 0). */
static double size_of(const double *th, const double *lo, const double *hi, int j)
{
	double scale = isfinite(hi[j]) ? 1e-3 * (hi[j] - lo[j]) : 1e-3;
	return fmax(fabs(th[j]), scale);
}

/* A difference step for theta_j, relative to its size. */
static double step_of(const double *th, const double *lo, const double *hi, int j, double rel)
{
	return rel * size_of(th, lo, hi, j);
}

/* The covariance (J^T J)^{-1} of the free parameters from the Jacobian J
 * of the weighted residuals in theta (nres x nfree, overwritten), by the
 * SVD of J with unit-norm columns; the data must determine every
 * direction: smallest / largest singular value >= rank_tol. */
/* " (at the estimate hmax = 1 is on its bound)" when parameters sit on
 * their bounds: the usual reason why the others stop mattering. */
static const char *bound_note(const struct hct_calib_fit *fit, char *buf, size_t size)
{
	size_t len = 0, k = 0, nb = 0;
	buf[0] = '\0';
	for (int j = 0; j < HCT_CALIB_NPAR; j++)
		nb += fit->at_bound[j];
	for (int j = 0; j < HCT_CALIB_NPAR && len < size; j++)
		if (fit->at_bound[j]) {
			k++;
			len += (size_t)snprintf(buf + len, size - len, "%s%s = %.10g%s",
						k == 1 ? " (at the estimate " : k == nb ? " and " : ", ",
						NAME[j], fit->theta[j],
						k < nb ? "" : nb == 1 ? " is on its bound)"
								  : " are on their bounds)");
		}
	return buf;
}

static int covariance(gsl_matrix *J, const struct ctx *c, const struct hct_calib_fit *fit,
		      double rank_tol, double cov[HCT_CALIB_NPAR][HCT_CALIB_NPAR])
{
	char note[256];
	const size_t p = c->nfree;
	double d[HCT_CALIB_NPAR];
	gsl_matrix *V = gsl_matrix_alloc(p, p);
	gsl_vector *S = gsl_vector_alloc(p), *work = gsl_vector_alloc(p);
	int st = HCT_OK;
	if (!V || !S || !work) {
		st = hct_error(HCT_ENOMEM, "no memory for the covariance");
		goto out;
	}
	for (size_t a = 0; a < p; a++) {
		gsl_vector_view col = gsl_matrix_column(J, a);
		d[a] = gsl_blas_dnrm2(&col.vector);
		if (!(d[a] > 0) || !isfinite(d[a])) {
			st = hct_error(HCT_EINVAL, "the data do not determine %s: the residuals do "
				       "not depend on it at %s = %.10g%s; hold it fixed",
				       NAME[c->free_idx[a]], NAME[c->free_idx[a]],
				       fit->theta[c->free_idx[a]], bound_note(fit, note, sizeof note));
			goto out;
		}
		gsl_vector_scale(&col.vector, 1 / d[a]);
	}
	if (gsl_linalg_SV_decomp(J, V, S, work)) {
		st = hct_error(HCT_ENOCONV, "the singular value decomposition of the Jacobian "
			       "failed");
		goto out;
	}
	const double smax = gsl_vector_get(S, 0), smin = gsl_vector_get(S, p - 1);
	if (!(smin >= rank_tol * smax)) {
		/* the direction of the smallest singular value: what is undetermined */
		size_t big = 0;
		for (size_t a = 1; a < p; a++)
			if (fabs(gsl_matrix_get(V, a, p - 1)) > fabs(gsl_matrix_get(V, big, p - 1)))
				big = a;
		st = hct_error(HCT_EINVAL, "the data do not determine the free parameters apart "
			       "(condition number of the scaled Jacobian %.3g > 1/%.3g, mostly along "
			       "%s)%s: hold one fixed", smax / fmax(smin, DBL_MIN), rank_tol,
			       NAME[c->free_idx[big]], bound_note(fit, note, sizeof note));
		goto out;
	}
	for (size_t a = 0; a < p; a++)
		for (size_t b = 0; b < p; b++) {
			double s = 0;
			for (size_t k = 0; k < p; k++) {
				const double sk = gsl_vector_get(S, k);
				s += gsl_matrix_get(V, a, k) * gsl_matrix_get(V, b, k) / (sk * sk);
			}
			cov[c->free_idx[a]][c->free_idx[b]] = s / (d[a] * d[b]);
		}
	/* a residual that barely depends on a parameter (a plug core, whose
	 * viscosity no longer matters) gives a finite but meaningless error */
	for (size_t a = 0; a < p; a++) {
		const int j = c->free_idx[a];
		const double err = sqrt(cov[j][j]), size = size_of(fit->theta, c->lo, c->hi, j);
		if (!(err <= HCT_CALIB_UNDETERMINED * size)) {
			st = hct_error(HCT_EINVAL, "the data do not determine %s: its standard error "
				       "%.3g is more than %g times its size %.3g (the residuals "
				       "hardly depend on it at %s = %.10g)%s; hold it fixed", NAME[j], err,
				       HCT_CALIB_UNDETERMINED, size, NAME[j], fit->theta[j],
				       bound_note(fit, note, sizeof note));
			goto out;
		}
	}
out:
	gsl_matrix_free(V);
	gsl_vector_free(S);
	gsl_vector_free(work);
	return st;
}

/* ---- the checks of the input ---- */

static int check_observable(const char *name, double v, double err)
{
	if (isnan(v) || isnan(err))
		return HCT_OK;
	if (!isfinite(v))
		return hct_error(HCT_EINVAL, "%s is %s", name, hct_nonfinite_name(v));
	if (!(err > 0) || !isfinite(err))
		return hct_error(HCT_EINVAL, "the error of %s is %s%.10g: it must be finite and "
				 "positive (NAN marks a missing observable)", name,
				 isfinite(err) ? "" : "not finite, ", isfinite(err) ? err : 0.0);
	return HCT_OK;
}

static int check_points(struct ctx *c, const struct hct_calib_opts *o, struct hct_calib_fit *fit)
{
	const struct hct_calib_point *pts = c->pts;
	long first = -1, imax = -1, other = -1;
	double wmin = INFINITY;
	int st;
	fit->npoints = 0;
	c->nres = 0;
	for (size_t i = 0; i < c->n; i++) {
		const struct hct_calib_point *p = &pts[i];
		fit->bad_point = (long)i;
		if (!isfinite(p->ht))
			return hct_error(HCT_EINVAL, "H_t is %s", hct_nonfinite_name(p->ht));
		if (!(p->ht >= 0 && p->ht < 1))
			return hct_error(HCT_EINVAL, "H_t = %.10g is outside [0, 1)", p->ht);
		if (!isfinite(p->w_over_r) || !(p->w_over_r > 0))
			return hct_error(HCT_EINVAL, "H_t = %.10g: W/R = %.10g must be finite and "
					 "positive", p->ht, isfinite(p->w_over_r) ? p->w_over_r : 0.0);
		if ((st = check_observable("Q_RBC/Q_0", p->q_rbc, p->q_rbc_err)) ||
		    (st = check_observable("H_r", p->h_r, p->h_r_err)) ||
		    (st = check_observable("e/R", p->e, p->e_err)))
			return hct_error_prefix(st, "H_t = %.10g: ", p->ht);
		if (!(c->used[i] = observables(p)))
			continue;
		if (first < 0)
			first = (long)i;
		const double w0 = pts[first].w_over_r;
		if (!o->allow_mixed && fabs(p->w_over_r - w0) > o->w_rtol * w0)
			return hct_error(HCT_EINVAL, "H_t = %.10g: W/R = %.10g differs from W/R = "
					 "%.10g of the first point: one fit is of one width, unless "
					 "mixed widths are allowed", p->ht, p->w_over_r, w0);
		if (imax < 0 || p->ht > pts[imax].ht)
			imax = (long)i;
		if (p->ht != pts[first].ht)
			other = (long)i;
		wmin = fmin(wmin, p->w_over_r);
		fit->npoints++;
		c->nres += (c->used[i] & 1) + (c->used[i] >> 1 & 1) + (c->used[i] >> 2 & 1);
	}
	fit->bad_point = -1;
	if (fit->npoints == 0)
		return hct_error(HCT_EINVAL, "no point has an observable (every value or error "
				 "is missing)");
	if (fit->npoints < c->nfree)
		return hct_error(HCT_EINVAL, "%zu points for %zu free parameters: hold some "
				 "fixed or add points", fit->npoints, c->nfree);
	if (c->nres <= c->nfree)
		return hct_error(HCT_EINVAL, "%zu observables for %zu free parameters: no degree "
				 "of freedom left", c->nres, c->nfree);
	if (c->nfree > 0 && other < 0)
		return hct_error(HCT_EINVAL, "all %zu points are at H_t = %.10g: the fit needs "
				 "points at several H_t", fit->npoints, pts[first].ht);
	fit->w_over_r = pts[first].w_over_r;
	fit->ht_max = pts[imax].ht;
	c->lo[HCT_CALIB_E0] = 0;
	c->hi[HCT_CALIB_E0] = wmin / 2;
	c->lo[HCT_CALIB_INTRINSIC] = 0;
	c->hi[HCT_CALIB_INTRINSIC] = INFINITY;
	c->lo[HCT_CALIB_HMAX] = fmax(fit->ht_max, HCT_TWOFLUID_HMAX_MIN);
	c->hi[HCT_CALIB_HMAX] = 1;
	c->bad = imax;
	return HCT_OK;
}

/* Starting values, and the check that they (and the held ones) lie in
 * the region: free ones strictly inside it. */
static int check_start(struct ctx *c, const struct hct_calib_opts *o, double *th,
		       struct hct_calib_fit *fit)
{
	for (int j = 0; j < HCT_CALIB_NPAR; j++) {
		th[j] = o->start[j];
		if (o->fixed[j] && !isfinite(th[j]))
			return hct_error(HCT_EINVAL, "held %s needs a finite value (it is %s)",
					 NAME[j], hct_nonfinite_name(th[j]));
		if (!isnan(th[j]) && !isfinite(th[j]))
			return hct_error(HCT_EINVAL, "the start of %s is %s", NAME[j],
					 hct_nonfinite_name(th[j]));
	}
	/* hmax first: the automatic e0 needs it */
	if (isnan(th[HCT_CALIB_HMAX]))
		th[HCT_CALIB_HMAX] = c->lo[HCT_CALIB_HMAX] + 0.75 * (1 - c->lo[HCT_CALIB_HMAX]);
	if (isnan(th[HCT_CALIB_INTRINSIC]))
		th[HCT_CALIB_INTRINSIC] = 2.5;
	if (isnan(th[HCT_CALIB_E0])) {
		double s = 0, b = c->hi[HCT_CALIB_E0];
		size_t m = 0;
		for (size_t i = 0; i < c->n; i++)
			if (c->used[i] & HCT_CALIB_USE_E) {
				s += c->pts[i].e / (1 - c->pts[i].ht / th[HCT_CALIB_HMAX]);
				m++;
			}
		th[HCT_CALIB_E0] = fmin(0.9 * b, fmax(0.02 * b, m ? s / (double)m : 0.25 * b));
	}
	for (int j = 0; j < HCT_CALIB_NPAR; j++) {
		const bool fx = o->fixed[j];
		const char *what = fx ? "held" : "start";
		const double x = th[j], lo = c->lo[j], hi = c->hi[j];
		if (j == HCT_CALIB_E0 && (fx ? !(x >= 0) : !(x > 0)))
			return hct_error(HCT_EINVAL, "%s e0/R = %.10g must be %s 0", what, x,
					 fx ? ">=" : ">");
		if (j == HCT_CALIB_E0 && !(x < hi))
			return hct_error(HCT_EDOMAIN, "%s e0/R = %.10g >= W/(2R) = %.10g: no core "
					 "left in the narrowest channel", what, x, hi);
		if (j == HCT_CALIB_INTRINSIC && !(x > 0))
			return hct_error(HCT_EINVAL, "%s intrinsic = %.10g must be > 0", what, x);
		if (j == HCT_CALIB_HMAX && (fx ? !(x <= 1) : !(x < 1)))
			return hct_error(HCT_EINVAL, "%s hmax = %.10g must be %s 1%s", what, x,
					 fx ? "<=" : "<", fx ? "" : " (hold it to use 1)");
		if (j == HCT_CALIB_HMAX && !(x > lo)) {
			fit->bad_point = c->bad;
			return hct_error(HCT_EDOMAIN, "%s hmax = %.10g <= H_t = %.10g of a point: "
					 "the model needs H_t < H_m", what, x, fit->ht_max);
		}
	}
	return HCT_OK;
}

/* ---- the fit ---- */

static int solve(struct ctx *c, const struct hct_calib_opts *o, double *th,
		 struct hct_calib_fit *fit)
{
	gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
	gsl_multifit_nlinear_fdf fdf = {0};
	gsl_multifit_nlinear_workspace *w;
	gsl_vector *x = gsl_vector_alloc(c->nfree);
	int info = 0, gs, st = HCT_OK;

	par.trs = gsl_multifit_nlinear_trs_lm;
	/* Moré's scaling would divide by the norm of a column that vanishes
	 * where z meets its clamp */
	par.scale = gsl_multifit_nlinear_scale_levenberg;
	fdf.f = gsl_f;
	fdf.df = gsl_df;
	fdf.n = c->nres;
	fdf.p = c->nfree;
	fdf.params = c;
	w = x ? gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, c->nres, c->nfree)
	      : NULL;
	if (!w) {
		gsl_vector_free(x);
		return hct_error(HCT_ENOMEM, "no memory for the least-squares solver");
	}
	for (size_t a = 0; a < c->nfree; a++)
		gsl_vector_set(x, a, to_z1(c, c->free_idx[a], th[c->free_idx[a]]));
	gs = gsl_multifit_nlinear_init(x, &fdf, w);
	if (!gs)
		gs = gsl_multifit_nlinear_driver((size_t)o->maxiter, o->xtol, o->gtol, o->ftol, NULL,
						 NULL, &info, w);
	fit->iterations = (int)gsl_multifit_nlinear_niter(w);
	fit->info = info;
	if (c->status)   /* inside the bounds the model should not fail: a failed computation */
		st = hct_error_prefix(HCT_ENOCONV, "during the fit, ");
	else if (gs == GSL_EMAXITER && info == GSL_ENOPROG)
		/* GSL's driver: not one step of the first iteration lowered the cost */
		st = hct_error(HCT_ENOCONV, "no step from the start lowers chi^2 (the model is "
			       "not smooth there, or the start is a local minimum): start elsewhere");
	else if (gs == GSL_EMAXITER)
		st = hct_error(HCT_ENOCONV, "the fit did not converge within %d iterations "
			       "(xtol %.3g, gtol %.3g)", o->maxiter, o->xtol, o->gtol);
	else if (gs)
		st = hct_error(HCT_ENOCONV, "the fit stopped after %d iterations: %s",
			       fit->iterations, gsl_strerror(gs));
	to_theta(c, gsl_multifit_nlinear_position(w), th);
	for (size_t a = 0; a < c->nfree; a++) {
		const double z = gsl_vector_get(gsl_multifit_nlinear_position(w), a);
		fit->at_bound[c->free_idx[a]] = fabs(z) >= HCT_CALIB_ZMAX / 2;
	}
	gsl_multifit_nlinear_free(w);
	gsl_vector_free(x);
	return st;
}

int hct_calib_fit(const struct hct_calib_point *pts, size_t n, const struct hct_calib_opts *o,
		  struct hct_calib_fit *fit, struct hct_calib_resid *res)
{
	struct ctx c = {.pts = pts, .n = n, .step = o->jac_step, .bad = -1};
	double th[HCT_CALIB_NPAR];
	gsl_matrix *J = NULL;
	int st;

	memset(fit, 0, sizeof *fit);
	fit->bad_point = -1;
	if (n == 0 || !pts)
		return hct_error(HCT_EINVAL, "no points to fit");
	if (!(o->xtol > 0) || !(o->gtol > 0) || !(o->ftol >= 0) || o->maxiter < 1 ||
	    !(o->rank_tol > 0 && o->rank_tol < 1) || !(o->jac_step > 0 && o->jac_step < 0.1) ||
	    !(o->w_rtol >= 0))
		return hct_error(HCT_EINVAL, "fit options: tolerances must be positive, steps "
				 "below 0.1 and maxiter at least 1");
	for (int j = 0; j < HCT_CALIB_NPAR; j++) {
		fit->fixed[j] = o->fixed[j];
		if (!o->fixed[j])
			c.free_idx[c.nfree++] = j;
	}
	if ((st = hct_mem_alloc_array((void **)&c.used, n, sizeof *c.used, "the points")))
		return st;
	if ((st = check_points(&c, o, fit)) || (st = check_start(&c, o, th, fit)))
		goto out;
	memcpy(c.held, th, sizeof th);
	if ((st = hct_mem_alloc_array((void **)&c.r0, 4 * c.nres, sizeof *c.r0, "the residuals")))
		goto out;
	c.ra = c.r0 + c.nres;
	c.rb = c.ra + c.nres;
	double *col = c.rb + c.nres;
	/* a start at which the model fails is named before any iteration */
	if ((st = residuals(&c, th, c.r0, NULL))) {
		fit->bad_point = c.bad;
		goto out;
	}
	if (c.nfree > 0 && (st = solve(&c, o, th, fit))) {
		if (c.status)   /* a model failure inside the loop names its point */
			fit->bad_point = c.bad;
		goto out;
	}
	memcpy(fit->theta, th, sizeof th);
	memcpy(fit->lo, c.lo, sizeof c.lo);
	memcpy(fit->hi, c.hi, sizeof c.hi);

	if ((st = residuals(&c, th, c.r0, res)))
		goto out;
	fit->nres = c.nres;
	fit->nfree = c.nfree;
	fit->dof = c.nres - c.nfree;
	fit->chi2 = 0;
	for (size_t k = 0; k < c.nres; k++)
		fit->chi2 += c.r0[k] * c.r0[k];
	fit->chi2_dof = fit->chi2 / (double)fit->dof;
	fit->p_value = gsl_cdf_chisq_Q(fit->chi2, (double)fit->dof);
	fit->err_scale = hct_calib_err_scale(fit->chi2, fit->dof);
	for (int j = 0; j < HCT_CALIB_NPAR; j++)
		fit->corr[j][j] = 1;
	if (c.nfree == 0)
		goto out;

	/* the covariance, from the Jacobian in theta at the estimate */
	if (!(J = gsl_matrix_alloc(c.nres, c.nfree))) {
		st = hct_error(HCT_ENOMEM, "no memory for the Jacobian");
		goto out;
	}
	for (size_t a = 0; a < c.nfree; a++) {
		const int j = c.free_idx[a];
		st = fd_column(res_fn, &c, th, j, c.lo[j], c.hi[j],
			       step_of(th, c.lo, c.hi, j, o->jac_step), c.nres, c.r0, c.ra, c.rb, col);
		for (size_t k = 0; !st && k < c.nres; k++)
			gsl_matrix_set(J, k, a, col[k]);
		if (st)
			goto out;
	}
	if ((st = covariance(J, &c, fit, o->rank_tol, fit->cov)))
		goto out;
	for (int a = 0; a < HCT_CALIB_NPAR; a++) {
		fit->err[a] = o->fixed[a] ? 0 : sqrt(fit->cov[a][a]);
		for (int b = 0; b < HCT_CALIB_NPAR; b++)
			if (a != b && !o->fixed[a] && !o->fixed[b])
				fit->corr[a][b] = fit->cov[a][b] / sqrt(fit->cov[a][a] * fit->cov[b][b]);
	}
out:
	gsl_matrix_free(J);
	free(c.used);
	free(c.r0);
	return st;
}

/* ---- the optimum of the model ---- */

struct ho_ctx {
	const struct hct_calib_opts *o;
	double w;
};

static int ho_fn(void *ctx, const double *th, double *out)
{
	const struct ho_ctx *h = ctx;
	const struct hct_twofluid_params p = {HCT_GEOM_SLIT, th[0], th[1], th[2]};
	const struct hct_law law = {&hct_law_twofluid, &p};
	struct hct_optimum opt;
	int st = hct_law_optimum(&law, h->w, h->o->ho_tol, h->o->ho_maxeval, &opt);
	if (st)
		return st;
	out[0] = opt.ho;
	return HCT_OK;
}

int hct_calib_model_optimum(const struct hct_calib_fit *fit, const struct hct_calib_opts *o,
			    double w_over_r, struct hct_calib_optimum *opt)
{
	const struct hct_twofluid_params p = hct_calib_params(fit, 1.0);
	const struct hct_law law = {&hct_law_twofluid, &p};
	struct ho_ctx h = {o, w_over_r};
	struct hct_optimum m;
	double lo[HCT_CALIB_NPAR], hi[HCT_CALIB_NPAR], var = 0;
	int st;

	memset(opt, 0, sizeof *opt);
	if (!(o->ho_step > 0 && o->ho_step < 0.1))
		return hct_error(HCT_EINVAL, "the step of the gradient of H_o, %.10g, must be in "
				 "(0, 0.1)", o->ho_step);
	if ((st = hct_law_optimum(&law, w_over_r, o->ho_tol, o->ho_maxeval, &m)))
		return hct_error_prefix(st, "the optimum of the fitted model at W/R = %.10g: ",
					w_over_r);
	opt->ho = m.ho;
	opt->q_opt = m.q_opt;
	opt->edge = m.edge;
	/* the region of H_o's own domain: the core exists at this width, H_m
	 * stays a packing fraction */
	memcpy(lo, fit->lo, sizeof lo);
	memcpy(hi, fit->hi, sizeof hi);
	hi[HCT_CALIB_E0] = fmin(hi[HCT_CALIB_E0], w_over_r / 2);
	lo[HCT_CALIB_HMAX] = fmax(HCT_TWOFLUID_HMAX_MIN, fit->theta[HCT_CALIB_HMAX] / 2);
	for (int j = 0; j < HCT_CALIB_NPAR; j++) {
		double a, b;
		if (fit->fixed[j])
			continue;
		if ((st = fd_column(ho_fn, &h, fit->theta, j, lo[j], hi[j],
				    step_of(fit->theta, lo, hi, j, o->ho_step), 1, &opt->ho, &a, &b,
				    &opt->grad[j])))
			return hct_error_prefix(st, "the gradient of H_o in %s: ", NAME[j]);
	}
	for (int a = 0; a < HCT_CALIB_NPAR; a++)
		for (int b = 0; b < HCT_CALIB_NPAR; b++) {
			var += opt->grad[a] * fit->cov[a][b] * opt->grad[b];
		}
	opt->ho_err = sqrt(fmax(var, 0));
	return HCT_OK;
}

/* ---- the optimum of the data ---- */

struct qpt {
	double ht, q, w;   /* w = 1/err^2 */
};

static int by_ht(const void *a, const void *b)
{
	const double x = ((const struct qpt *)a)->ht, y = ((const struct qpt *)b)->ht;
	return (x > y) - (x < y);
}

int hct_calib_data_optimum(const struct hct_calib_point *pts, size_t n, int halfwidth,
			   struct hct_calib_data_optimum *d)
{
	struct qpt *q = NULL;
	size_t m = 0, ng = 0, *start = NULL;
	gsl_matrix *X = NULL, *C = NULL;
	gsl_vector *y = NULL, *wt = NULL, *coef = NULL;
	gsl_multifit_linear_workspace *ws = NULL;
	int st;

	memset(d, 0, sizeof *d);
	if (halfwidth < 1)
		return hct_error(HCT_EINVAL, "the window of the data's optimum needs at least one "
				 "H_t on either side (halfwidth %d)", halfwidth);
	if ((st = hct_mem_alloc_array((void **)&q, n, sizeof *q, "the data's optimum")) ||
	    (st = hct_mem_alloc_array((void **)&start, n + 1, sizeof *start, "the data's optimum")))
		goto out;
	for (size_t i = 0; i < n; i++) {
		const struct hct_calib_point *p = &pts[i];
		if (isfinite(p->ht) && isfinite(p->q_rbc) && isfinite(p->q_rbc_err) &&
		    p->q_rbc_err > 0)
			q[m++] = (struct qpt){p->ht, p->q_rbc, 1 / (p->q_rbc_err * p->q_rbc_err)};
	}
	qsort(q, m, sizeof *q, by_ht);
	/* groups of equal H_t, and the group with the largest mean */
	size_t kmax = 0;
	double best = -INFINITY;
	for (size_t i = 0; i < m; ng++) {
		double sw = 0, sq = 0;
		start[ng] = i;
		while (i < m && q[i].ht == q[start[ng]].ht)
			i++;
		for (size_t k = start[ng]; k < i; k++)
			sw += q[k].w, sq += q[k].w * q[k].q;
		if (sq / sw > best)
			best = sq / sw, kmax = ng;
	}
	start[ng] = m;
	if (ng < 3) {
		st = hct_error(HCT_EINVAL, "%zu distinct H_t with Q_RBC/Q_0: a quadratic needs 3",
			       ng);
		goto out;
	}
	if (kmax == 0 || kmax == ng - 1) {
		st = hct_error(HCT_EDOMAIN, "the largest Q_RBC/Q_0 of the data, %.10g, is at the "
			       "%s H_t, %.10g: no maximum inside the range of the data", best,
			       kmax ? "largest" : "smallest", q[start[kmax]].ht);
		goto out;
	}
	const size_t g0 = kmax > (size_t)halfwidth ? kmax - (size_t)halfwidth : 0;
	const size_t g1 = kmax + (size_t)halfwidth < ng - 1 ? kmax + (size_t)halfwidth : ng - 1;
	const size_t i0 = start[g0], i1 = start[g1 + 1], np = i1 - i0;
	const double hc = q[start[kmax]].ht;
	X = gsl_matrix_alloc(np, 3);
	C = gsl_matrix_alloc(3, 3);
	y = gsl_vector_alloc(np);
	wt = gsl_vector_alloc(np);
	coef = gsl_vector_alloc(3);
	ws = gsl_multifit_linear_alloc(np, 3);
	if (!X || !C || !y || !wt || !coef || !ws) {
		st = hct_error(HCT_ENOMEM, "no memory for the data's optimum");
		goto out;
	}
	for (size_t i = i0; i < i1; i++) {
		const double x = q[i].ht - hc;
		gsl_matrix_set(X, i - i0, 0, 1);
		gsl_matrix_set(X, i - i0, 1, x);
		gsl_matrix_set(X, i - i0, 2, x * x);
		gsl_vector_set(y, i - i0, q[i].q);
		gsl_vector_set(wt, i - i0, q[i].w);
	}
	double chisq;
	if (gsl_multifit_wlinear(X, wt, y, coef, C, &chisq, ws)) {
		st = hct_error(HCT_ENOCONV, "the quadratic fit of the data failed");
		goto out;
	}
	const double c0 = gsl_vector_get(coef, 0), c1 = gsl_vector_get(coef, 1),
		     c2 = gsl_vector_get(coef, 2);
	d->ht_lo = q[i0].ht;
	d->ht_hi = q[i1 - 1].ht;
	d->npts = np;
	if (!(c2 < 0)) {
		st = hct_error(HCT_EDOMAIN, "the quadratic through the data on H_t in [%.10g, "
			       "%.10g] has no maximum (curvature %.3g)", d->ht_lo, d->ht_hi, 2 * c2);
		goto out;
	}
	const double x = -c1 / (2 * c2), g[3] = {0, -1 / (2 * c2), c1 / (2 * c2 * c2)};
	if (!(hc + x >= d->ht_lo && hc + x <= d->ht_hi)) {
		st = hct_error(HCT_EDOMAIN, "the maximum of the quadratic through the data, "
			       "H_t = %.10g, is outside its window [%.10g, %.10g]", hc + x, d->ht_lo,
			       d->ht_hi);
		goto out;
	}
	double var = 0;
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++)
			var += g[a] * gsl_matrix_get(C, a, b) * g[b];
	d->ho = hc + x;
	d->ho_err = sqrt(fmax(var, 0));
	d->q_max = c0 + x * (c1 + x * c2);
out:
	free(q);
	free(start);
	gsl_matrix_free(X);
	gsl_matrix_free(C);
	gsl_vector_free(y);
	gsl_vector_free(wt);
	gsl_vector_free(coef);
	gsl_multifit_linear_free(ws);
	return st;
}
