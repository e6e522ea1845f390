/* solve.c — GSL root finding and quadrature, NLopt maximisation (solve.h). */
#include "core/solve.h"
#include "core/status.h"

#include <float.h>
#include <stdbool.h>
#include <math.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include <nlopt.h>

/* GSL and NLopt call plain double-returning functions: this adapter runs
 * ours, counts calls and keeps the first failure for the caller. */
struct adapter {
	const struct hct_fn *fn;
	int status;
	int neval;
	nlopt_opt opt;   /* to stop NLopt at the first failure */
	double scale;    /* NLopt sees f scaled by this (1/|f(x0)| if above 1) */
	bool cached;     /* f and f' at x0 already evaluated */
	double x0, f0, df0;
};

static double adapt_value(double x, void *p)
{
	struct adapter *a = p;
	double fx;
	if (a->status)
		return NAN;
	a->neval++;
	if ((a->status = a->fn->f(x, a->fn->params, &fx, NULL)))
		return NAN;
	return fx;
}

/* The ends of a bracket: finite values of opposite signs.  A value that is
 * not finite is named, never printed as nan. */
static int check_ends(double lo, double hi, double flo, double fhi)
{
	if (!isfinite(flo) || !isfinite(fhi))
		return hct_error(HCT_EDOMAIN, "the function is %s at %.10g",
				 hct_nonfinite_name(isfinite(flo) ? fhi : flo), isfinite(flo) ? hi : lo);
	if ((flo > 0) == (fhi > 0))
		return hct_error(HCT_EDOMAIN, "no sign change on [%.10g, %.10g] (f = %g, %g)",
				 lo, hi, flo, fhi);
	return HCT_OK;
}

int hct_root_brent(const struct hct_fn *fn, double lo, double hi, double xtol_abs,
		   double xtol_rel, int maxiter, double *root, int *neval)
{
	struct adapter a = {fn, HCT_OK, 0, NULL, 1.0, false, 0.0, 0.0, 0.0};
	gsl_function F = {adapt_value, &a};
	double flo = adapt_value(lo, &a), fhi = adapt_value(hi, &a);
	int st = HCT_OK, it;
	if (a.status)
		return a.status;
	if (neval)
		*neval = a.neval;
	if (flo == 0.0 || fhi == 0.0) {
		*root = flo == 0.0 ? lo : hi;
		return HCT_OK;
	}
	if ((st = check_ends(lo, hi, flo, fhi)))
		return st;
	gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (!s)
		return hct_error(HCT_ENOMEM, "no memory for a root solver");
	gsl_root_fsolver_set(s, &F, lo, hi);
	for (it = 0; it < maxiter; it++) {
		int gs = gsl_root_fsolver_iterate(s);
		if (a.status) {
			st = a.status;
			break;
		}
		if (gs) {
			st = hct_error(HCT_ENOCONV, "root solver: %s", gsl_strerror(gs));
			break;
		}
		double xl = gsl_root_fsolver_x_lower(s), xu = gsl_root_fsolver_x_upper(s);
		if (gsl_root_test_interval(xl, xu, xtol_abs, xtol_rel) == GSL_SUCCESS)
			break;
	}
	if (st == HCT_OK && it == maxiter)
		st = hct_error(HCT_ENOCONV, "root not bracketed to %g within %d iterations",
			       xtol_rel, maxiter);
	*root = gsl_root_fsolver_root(s);
	gsl_root_fsolver_free(s);
	if (neval)
		*neval = a.neval;
	return st;
}

int hct_root_newton(const struct hct_fn *fn, double lo, double hi, double flo, double fhi,
		    double x0, double xtol_rel, int maxiter, double *root, int *neval)
{
	double xl, xh, x, f, df, dx, dxold;
	int st, n = 0;
	if (flo == 0.0 || fhi == 0.0) {
		*root = flo == 0.0 ? lo : hi;
		if (neval)
			*neval = 0;
		return HCT_OK;
	}
	if ((st = check_ends(lo, hi, flo, fhi)))
		return st;
	/* f(xl) < 0 < f(xh) */
	xl = flo < 0 ? lo : hi;
	xh = flo < 0 ? hi : lo;
	x = x0 > fmin(lo, hi) && x0 < fmax(lo, hi) ? x0 : 0.5 * (lo + hi);
	dx = dxold = fabs(hi - lo);
	for (;;) {
		if ((st = fn->f(x, fn->params, &f, &df)))
			return st;
		n++;
		if (f == 0.0)
			break;
		if (f < 0)
			xl = x;
		else
			xh = x;
		if (n > maxiter) {
			if (neval)
				*neval = n;
			return hct_error(HCT_ENOCONV, "Newton: no root to %g within %d iterations "
					 "(bracket [%.17g, %.17g])", xtol_rel, maxiter, fmin(xl, xh),
					 fmax(xl, xh));
		}
		double xn = x - f / df;
		if (!(df != 0.0) || !(xn > fmin(xl, xh) && xn < fmax(xl, xh)) ||
		    fabs(2 * f) > fabs(dxold * df)) {
			dxold = dx;
			dx = 0.5 * (xh - xl);
			x = xl + dx;
		} else {
			dxold = dx;
			dx = f / df;
			x = xn;
		}
		if (fabs(dx) <= xtol_rel * fabs(x) || x == xl || x == xh)
			break;
	}
	*root = x;
	if (neval)
		*neval = n;
	return HCT_OK;
}

int hct_integrate(double (*g)(double x, void *params), void *params, double a, double b,
		  double epsabs, double epsrel, double *result, double *abserr)
{
	enum { LIMIT = 1000 };
	gsl_integration_workspace *w = gsl_integration_workspace_alloc(LIMIT);
	gsl_function F = {g, params};
	int gs;
	if (!w)
		return hct_error(HCT_ENOMEM, "no memory for quadrature");
	gs = gsl_integration_qags(&F, a, b, epsabs, epsrel, LIMIT, w, result, abserr);
	gsl_integration_workspace_free(w);
	if (gs)
		return hct_error(HCT_ENOCONV, "quadrature on [%g, %g]: %s", a, b, gsl_strerror(gs));
	return HCT_OK;
}

static double nlopt_objective(unsigned n, const double *x, double *grad, void *p)
{
	struct adapter *a = p;
	double fx, dfx = 0.0;
	(void)n;
	if (a->status) {
		nlopt_force_stop(a->opt);
		return NAN;
	}
	if (a->cached && x[0] == a->x0) {
		a->cached = false;
		if (grad)
			grad[0] = a->scale * a->df0;
		return a->scale * a->f0;
	}
	a->cached = false;
	a->neval++;
	if ((a->status = a->fn->f(x[0], a->fn->params, &fx, grad ? &dfx : NULL))) {
		nlopt_force_stop(a->opt);
		return NAN;
	}
	if (grad)
		grad[0] = a->scale * dfx;
	return a->scale * fx;
}

static int derivative(double x, void *p, double *fx, double *dfx)
{
	struct adapter *a = p;
	double v;
	(void)dfx;
	a->neval++;
	return a->fn->f(x, a->fn->params, &v, fx);
}

/* NLopt's own stopping tests cannot resolve a flat maximum better than
 * this (see solve.h). */
#define NLOPT_XTOL_FLOOR 1e-7

int hct_maximize_1d(const struct hct_fn *fn, double lo, double hi, double xtol_rel,
		    int maxeval, struct hct_max1d *res)
{
	struct adapter a = {fn, HCT_OK, 0, NULL, 1.0, false, 0.0, 0.0, 0.0};
	double x, fx, dlo, dhi, v, tol = fmax(xtol_rel, NLOPT_XTOL_FLOOR);
	double scale = fmax(fabs(lo), fabs(hi));
	int st;

	if (!(lo < hi) || !(xtol_rel > 0) || maxeval < 4)
		return hct_error(HCT_EINVAL, "maximize: bad interval [%g, %g], tolerance %g "
				 "or evaluation limit %d", lo, hi, xtol_rel, maxeval);
	nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 1);
	if (!opt)
		return hct_error(HCT_ENOMEM, "no memory for NLopt");
	a.opt = opt;
	nlopt_set_lower_bounds1(opt, lo);
	nlopt_set_upper_bounds1(opt, hi);
	nlopt_set_max_objective(opt, nlopt_objective, &a);
	nlopt_set_xtol_rel(opt, tol);
	nlopt_set_xtol_abs1(opt, tol * scale * DBL_EPSILON);
	nlopt_set_maxeval(opt, maxeval);
	x = 0.5 * (lo + hi);
	/* SLSQP's quadratic model fails on objectives of size 1e10 and more
	 * (a network at the flow bound): it sees f in units of |f(x0)| when
	 * that is above 1.  Scaling small ones up would not do: on a tiny
	 * interval (H_m = 1e-100) the scaled slope and curvature overflow. */
	a.neval++;
	if ((st = fn->f(x, fn->params, &a.f0, &a.df0))) {
		nlopt_destroy(opt);
		return st;
	}
	a.x0 = x;
	a.cached = true;
	if (isfinite(a.f0) && fabs(a.f0) > 1.0)
		a.scale = 1.0 / fabs(a.f0);
	nlopt_result r = nlopt_optimize(opt, &x, &fx);
	nlopt_destroy(opt);
	if (a.status)
		return a.status;
	if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED)
		return hct_error(HCT_ENOCONV, "NLopt SLSQP failed (code %d) after %d evaluations",
				 (int)r, a.neval);
	if (r == NLOPT_MAXEVAL_REACHED)
		return hct_error(HCT_ENOCONV, "NLopt: no maximum within %d evaluations", maxeval);

	/* The derivative at the bounds decides whether the maximum is on one. */
	if ((st = derivative(lo, &a, &dlo, NULL)) || (st = derivative(hi, &a, &dhi, NULL)))
		return st;
	res->edge = 0;
	if (dhi > 0 && hi - x <= 10 * tol * scale)
		res->edge = +1, x = hi;
	else if (dlo < 0 && x - lo <= 10 * tol * scale)
		res->edge = -1, x = lo;
	else if (xtol_rel < tol) {
		/* Bracket the zero of f' around NLopt's x, widening as needed. */
		double h = 1e2 * tol * fmax(fabs(x), scale * DBL_EPSILON), xl, xu, dl, du;
		for (;;) {
			xl = fmax(lo, x - h);
			xu = fmin(hi, x + h);
			if ((st = derivative(xl, &a, &dl, NULL)) || (st = derivative(xu, &a, &du, NULL)))
				return st;
			if (dl >= 0 && du <= 0)
				break;
			if ((xu == hi && du > 0) || (xl == lo && dl < 0))
				break;  /* the maximum is on that bound after all */
			if (xl == lo && xu == hi)
				return hct_error(HCT_ENOCONV, "maximize: derivative does not change "
						 "sign on [%g, %g]", lo, hi);
			h *= 16;
		}
		struct hct_fn dfn = {derivative, &a};
		int n;
		if (xu == hi && du > 0)
			res->edge = +1, x = hi;
		else if (xl == lo && dl < 0)
			res->edge = -1, x = lo;
		else if ((st = hct_root_brent(&dfn, xl, xu, 0.0, xtol_rel, 200, &x, &n)))
			return st;
	}
	if ((st = fn->f(x, fn->params, &v, NULL)))
		return st;
	a.neval++;
	res->x = x;
	res->fx = v;
	res->neval = a.neval;
	return HCT_OK;
}
