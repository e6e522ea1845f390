/* law.c — what every law gets for free: evaluation at either hematocrit,
 * the optimal hematocrit, and the crossing diameters (see law.h).
 *
 * The optimum maximises Q_RBC/Q_0 = H_d Q_T/Q_0 over the law's own
 * variable; since H_t is a strictly increasing function of it, that is
 * the maximum over H_t too, without inverting anything.
 *
 * And the parameter tables: a law's parameters read, checked, set and
 * described through its table of struct hct_law_param.
 */
#include "rheo/law.h"
#include "core/ini.h"
#include "core/parse.h"
#include "core/solve.h"
#include "core/status.h"
#include "rheo/pries.h"
#include "rheo/twofluid.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The tightest relative tolerance the nested solves are asked for. */
#define TOL_FLOOR (8 * DBL_EPSILON)
#define ROOT_MAXITER 300

double hct_interval_top(const struct hct_interval *iv)
{
	return iv->hi_open ? iv->hi - 4 * DBL_EPSILON * fmax(fabs(iv->hi), DBL_MIN) : iv->hi;
}

double hct_interval_bottom(const struct hct_interval *iv)
{
	return iv->lo_open ? iv->lo + 4 * DBL_EPSILON * fmax(fabs(iv->lo), DBL_MIN) : iv->lo;
}

void hct_law_limits(const struct hct_law *law, enum hct_var which, struct hct_interval *iv)
{
	if (law->type->limits)
		law->type->limits(law->params, which, iv);
	else
		*iv = (struct hct_interval){0, 1, false, false};
}

static double of_var(const struct hct_vessel *v, enum hct_var which)
{
	return which == HCT_VAR_HT ? v->ht : v->hd;
}

static const char *var_name(enum hct_var which)
{
	return which == HCT_VAR_HT ? "H_t" : "H_d";
}

static int var_domain(const struct hct_law *law, double D, struct hct_interval *iv)
{
	if (!isfinite(D))
		return hct_error(HCT_EINVAL, "diameter is %s", hct_nonfinite_name(D));
	if (!(D > 0))
		return hct_error(HCT_EINVAL, "diameter %.10g must be positive", D);
	return law->type->domain(law->params, D, iv);
}

/* Map the law's own interval to the other hematocrit: both are increasing
 * functions of each other, so the ends map to the ends. */
static int map_interval(const struct hct_law *law, double D, enum hct_var which,
			const struct hct_interval *iv, struct hct_interval *out)
{
	struct hct_vessel a, b;
	int st;
	if (which == law->type->var) {
		*out = *iv;
		return HCT_OK;
	}
	if ((st = law->type->eval(law->params, D, hct_interval_bottom(iv), &a)) ||
	    (st = law->type->eval(law->params, D, hct_interval_top(iv), &b)))
		return st;
	*out = (struct hct_interval){of_var(&a, which), of_var(&b, which), iv->lo_open,
				     iv->hi_open};
	return HCT_OK;
}

int hct_law_interval(const struct hct_law *law, double D, enum hct_var which,
		     struct hct_interval *iv)
{
	struct hct_interval own;
	int st = var_domain(law, D, &own);
	return st ? st : map_interval(law, D, which, &own, iv);
}

int hct_law_domain(const struct hct_law *law, double D, struct hct_interval *var_iv,
		   struct hct_interval *ht_iv)
{
	struct hct_interval iv;
	int st = var_domain(law, D, &iv);
	if (st)
		return st;
	if (var_iv)
		*var_iv = iv;
	return ht_iv ? map_interval(law, D, HCT_VAR_HT, &iv, ht_iv) : HCT_OK;
}

struct invert {
	const struct hct_law *law;
	double D, target;
	enum hct_var which;
};

static int invert_fn(double x, void *p, double *fx, double *dfx)
{
	struct invert *in = p;
	struct hct_vessel v;
	int st = in->law->type->eval(in->law->params, in->D, x, &v);
	if (st)
		return st;
	*fx = of_var(&v, in->which) - in->target;
	if (dfx)
		*dfx = in->which == HCT_VAR_HT ? v.dht : v.dhd;
	return HCT_OK;
}

static int outside(double x, enum hct_var which, double D, double lo, double hi,
		   bool lo_open, bool hi_open)
{
	return hct_error(HCT_EDOMAIN, "%s = %.10g is outside the admissible interval %c%.10g, "
			 "%.10g%c at D = %.10g", var_name(which), x, lo_open ? '(' : '[', lo,
			 hi, hi_open ? ')' : ']', D);
}

int hct_law_at(const struct hct_law *law, double D, enum hct_var which, double x,
	       double tol, struct hct_vessel *v)
{
	const struct hct_law_type *t = law->type;
	struct hct_interval iv;
	struct hct_vessel a, b;
	int st;
	if (!isfinite(x))
		return hct_error(HCT_EINVAL, "%s is %s", var_name(which), hct_nonfinite_name(x));
	if ((st = hct_law_domain(law, D, &iv, NULL)))
		return st;
	double lo = hct_interval_bottom(&iv), hi = hct_interval_top(&iv);
	if (which == t->var) {
		if (x < iv.lo || x > iv.hi || (iv.lo_open && x == iv.lo) ||
		    (iv.hi_open && x == iv.hi))
			return outside(x, which, D, iv.lo, iv.hi, iv.lo_open, iv.hi_open);
		return t->eval(law->params, D, fmin(fmax(x, lo), hi), v);
	}
	if ((st = t->eval(law->params, D, lo, &a)) || (st = t->eval(law->params, D, hi, &b)))
		return st;
	double ya = of_var(&a, which), yb = of_var(&b, which);
	if (!isfinite(ya) || !isfinite(yb))
		return hct_error(HCT_EDOMAIN, "the law gives %s = %s at the %s end of its interval "
				 "at D = %.10g", var_name(which),
				 hct_nonfinite_name(isfinite(ya) ? yb : ya),
				 isfinite(ya) ? "upper" : "lower", D);
	if (x == ya) {
		*v = a;
		return HCT_OK;
	}
	if (x == yb) {
		*v = b;
		return HCT_OK;
	}
	if (x < ya || x > yb)
		return outside(x, which, D, ya, yb, iv.lo_open, iv.hi_open);
	struct invert in = {law, D, x, which};
	struct hct_fn fn = {invert_fn, &in};
	double s;
	if (t->invert) {
		st = t->invert(law->params, D, x, &s);
	} else {
		/* Newton on the law's own derivative, from the linear interpolant
		 * between the ends, bracketed by them. */
		double s0 = lo + (x - ya) * (hi - lo) / (yb - ya);
		st = hct_root_newton(&fn, lo, hi, ya - x, yb - x, s0, fmax(tol, TOL_FLOOR),
				     ROOT_MAXITER, &s, NULL);
	}
	if (st)
		return hct_error_prefix(st, "solving %s = %.10g at D = %.10g: ", var_name(which),
					x, D);
	return t->eval(law->params, D, fmin(fmax(s, lo), hi), v);
}

struct flux {
	const struct hct_law *law;
	double D;
};

/* Q_RBC/Q_0 and its derivative with respect to the law's variable. */
static int flux_fn(double x, void *p, double *fx, double *dfx)
{
	struct flux *fl = p;
	struct hct_vessel v;
	int st = fl->law->type->eval(fl->law->params, fl->D, x, &v);
	if (st)
		return st;
	*fx = v.hd * v.qt;
	if (dfx)
		*dfx = v.dhd * v.qt + v.hd * v.dqt;
	return HCT_OK;
}

int hct_law_optimum(const struct hct_law *law, double D, double tol, int maxeval,
		    struct hct_optimum *o)
{
	struct hct_interval iv, hv;
	struct hct_vessel v;
	struct hct_max1d m;
	int st;
	if ((st = hct_law_domain(law, D, &iv, &hv)))
		return st;
	struct flux fl = {law, D};
	struct hct_fn fn = {flux_fn, &fl};
	if ((st = hct_maximize_1d(&fn, hct_interval_bottom(&iv), hct_interval_top(&iv),
				  fmax(tol, TOL_FLOOR), maxeval, &m)))
		return hct_error_prefix(st, "optimum at D = %.10g: ", D);
	if ((st = law->type->eval(law->params, D, m.x, &v)))
		return st;
	o->ho = v.ht;
	o->q_opt = v.hd * v.qt;
	o->hr_opt = v.hd;
	o->ht_min = hv.lo;
	o->ht_max = hv.hi;
	o->ht_max_open = hv.hi_open;
	o->edge = m.edge;
	o->neval = m.neval + 1;
	return HCT_OK;
}

struct crossing {
	const struct hct_law *law;
	double hr, tol;
	int maxeval;
};

/* H_t(hr; D) - H_o(D). */
static int crossing_fn(double D, void *p, double *fx, double *dfx)
{
	struct crossing *c = p;
	struct hct_vessel v;
	struct hct_optimum o;
	int st;
	(void)dfx;
	if ((st = hct_law_at(c->law, D, HCT_VAR_HD, c->hr, c->tol, &v)) ||
	    (st = hct_law_optimum(c->law, D, c->tol, c->maxeval, &o)))
		return st;
	*fx = v.ht - o.ho;
	return HCT_OK;
}

int hct_law_crossings(const struct hct_law *law, const double *d, size_t n, double hr,
		      double tol, int maxeval, double *dstar, size_t max, size_t *count,
		      size_t *skipped)
{
	/* The difference of two solved quantities is only as good as they
	 * are: solve them two digits tighter than the crossing. */
	struct crossing c = {law, hr, fmax(tol * 1e-2, TOL_FLOOR), maxeval};
	struct hct_fn fn = {crossing_fn, &c};
	double gprev = NAN, dprev = NAN;
	int st;
	*count = 0;
	*skipped = 0;
	for (size_t i = 0; i < n; i++) {
		double g;
		st = crossing_fn(d[i], &c, &g, NULL);
		if (st == HCT_EDOMAIN) {
			(*skipped)++;
			gprev = NAN;
			continue;
		}
		if (st)
			return st;
		if (g == 0.0 || (!isnan(gprev) && (gprev < 0) != (g < 0) && gprev != 0.0)) {
			double root = d[i];
			if (g != 0.0 && (st = hct_root_brent(&fn, dprev, d[i], 0.0, fmax(tol, TOL_FLOOR),
							     ROOT_MAXITER, &root, NULL)))
				return hct_error_prefix(st, "crossing between D = %.10g and %.10g: ",
							dprev, d[i]);
			if (*count < max)
				dstar[*count] = root;
			(*count)++;
		}
		gprev = g;
		dprev = d[i];
	}
	return HCT_OK;
}

/* ---- the laws and their parameters ------------------------------------ */

static const struct hct_law_type *const all_laws[] = {
	&hct_law_vitro, &hct_law_vivo1994, &hct_law_vivo2005, &hct_law_twofluid,
};
enum { NLAWS = sizeof all_laws / sizeof all_laws[0] };

const struct hct_law_type *hct_law_nth(size_t i)
{
	return i < NLAWS ? all_laws[i] : NULL;
}

const struct hct_law_type *hct_law_find(const char *name)
{
	for (size_t i = 0; i < NLAWS; i++)
		if (strcmp(all_laws[i]->name, name) == 0)
			return all_laws[i];
	return NULL;
}

int hct_law_param_index(const struct hct_law_type *t, const char *name)
{
	for (size_t i = 0; i < t->nparam; i++)
		if (strcmp(t->param[i].name, name) == 0)
			return (int)i;
	return -1;
}

static size_t nchoices(const struct hct_law_param *p)
{
	size_t n = 0;
	while (p->choices[n])
		n++;
	return n;
}

/* "tube or slit", "a, b or c". */
static void choices_str(const struct hct_law_param *p, char *buf, size_t n)
{
	size_t k = 0, m = nchoices(p);
	buf[0] = '\0';
	for (size_t i = 0; i < m && k < n; i++)
		k += (size_t)snprintf(buf + k, n - k, "%s%s", i == 0 ? "" : i + 1 == m ? " or " : ", ",
				      p->choices[i]);
}

static double *real_at(void *params, const struct hct_law_param *p)
{
	return (double *)((char *)params + p->offset);
}

static int *choice_at(void *params, const struct hct_law_param *p)
{
	return (int *)((char *)params + p->offset);
}

static int param_get(const struct hct_law_param *p, const void *params, double *v)
{
	*v = p->kind == HCT_PARAM_REAL ? *real_at((void *)params, p)
				       : (double)*choice_at((void *)params, p);
	return HCT_OK;
}

/* The value v for p, checked; what names it in the message. */
static int param_check(const struct hct_law_param *p, double v, const char *what)
{
	if (p->kind == HCT_PARAM_CHOICE) {
		if (!(v >= 0 && v < (double)nchoices(p) && v == floor(v)))
			return hct_error(HCT_EINVAL, "%s: %.10g is not the index of a choice "
					 "(0..%zu)", what, v, nchoices(p) - 1);
		return HCT_OK;
	}
	struct hct_bounds b = {what, p->lo, p->hi, p->lo_open, p->hi_open};
	return hct_check_value(v, &b);
}

int hct_law_param_get(const struct hct_law_type *t, const void *params, size_t i, double *v)
{
	if (i >= t->nparam)
		return hct_error(HCT_EINVAL, "the %s law has no parameter %zu (it has %zu)", t->name,
				 i, t->nparam);
	return param_get(&t->param[i], params, v);
}

int hct_law_param_set(const struct hct_law_type *t, void *params, size_t i, double v)
{
	int st;
	if (i >= t->nparam)
		return hct_error(HCT_EINVAL, "the %s law has no parameter %zu (it has %zu)", t->name,
				 i, t->nparam);
	const struct hct_law_param *p = &t->param[i];
	if ((st = param_check(p, v, p->name)))
		return st;
	if (p->kind == HCT_PARAM_REAL)
		*real_at(params, p) = v;
	else
		*choice_at(params, p) = (int)v;
	return HCT_OK;
}

static int find_param(const struct hct_law_type *t, const char *name, size_t *i)
{
	int k = hct_law_param_index(t, name);
	if (k < 0)
		return hct_error(HCT_EINVAL, "the %s law has no parameter '%s'", t->name, name);
	*i = (size_t)k;
	return HCT_OK;
}

int hct_law_param_get_name(const struct hct_law_type *t, const void *params,
			   const char *name, double *v)
{
	size_t i = 0;
	int st = find_param(t, name, &i);
	return st ? st : hct_law_param_get(t, params, i, v);
}

int hct_law_param_set_name(const struct hct_law_type *t, void *params, const char *name,
			   double v)
{
	size_t i = 0;
	int st = find_param(t, name, &i);
	return st ? st : hct_law_param_set(t, params, i, v);
}

void hct_law_params_default(const struct hct_law_type *t, void *params)
{
	/* Members no parameter of t names (the layer width of the Pries
	 * struct for the laws without it) are zero, not garbage. */
	if (t->params_size)
		memset(params, 0, t->params_size);
	for (size_t i = 0; i < t->nparam; i++) {
		const struct hct_law_param *p = &t->param[i];
		if (p->kind == HCT_PARAM_REAL)
			*real_at(params, p) = p->def;
		else
			*choice_at(params, p) = (int)p->def;
	}
}

int hct_law_param_parse(const struct hct_law_type *t, void *params, size_t i, const char *text,
			const char *what)
{
	if (i >= t->nparam)
		return hct_error(HCT_EINVAL, "the %s law has no parameter %zu (it has %zu)", t->name,
				 i, t->nparam);
	const struct hct_law_param *p = &t->param[i];
	if (p->kind == HCT_PARAM_CHOICE) {
		char list[256];
		for (size_t k = 0; p->choices[k]; k++)
			if (strcmp(p->choices[k], text) == 0) {
				*choice_at(params, p) = (int)k;
				return HCT_OK;
			}
		choices_str(p, list, sizeof list);
		return hct_error(HCT_EINVAL, "%s: '%s' is not %s", what, text, list);
	}
	struct hct_bounds b = {what, p->lo, p->hi, p->lo_open, p->hi_open};
	return hct_parse_bounded(text, &b, real_at(params, p));
}

int hct_law_params_check(const struct hct_law_type *t, const void *params)
{
	int st;
	for (size_t i = 0; i < t->nparam; i++) {
		double v;
		param_get(&t->param[i], params, &v);
		if ((st = param_check(&t->param[i], v, t->param[i].name)))
			return st;
	}
	return t->check ? t->check(params) : HCT_OK;
}

int hct_law_params_conf(const struct hct_law_type *t, struct hct_ini *ini, void *params)
{
	bool found;
	int st;
	for (size_t i = 0; i < t->nparam; i++) {
		const struct hct_law_param *p = &t->param[i];
		if (p->kind == HCT_PARAM_CHOICE) {
			int k = *choice_at(params, p);
			if ((st = hct_ini_get_choice(ini, t->section, p->name, p->choices, &k, &found)))
				return st;
			*choice_at(params, p) = k;
		} else {
			struct hct_bounds b = {NULL, p->lo, p->hi, p->lo_open, p->hi_open};
			if ((st = hct_ini_get_double(ini, t->section, p->name, &b, real_at(params, p),
						     &found)))
				return st;
		}
	}
	return hct_law_params_check(t, params);
}

int hct_law_params_describe(const struct hct_law_type *t, const void *params, char *buf,
			    size_t n)
{
	int k = 0;
	if (n)
		buf[0] = '\0';
	for (size_t i = 0; i < t->nparam; i++) {
		const struct hct_law_param *p = &t->param[i];
		const char *sep = i ? ", " : "";
		size_t off = (size_t)k < n ? (size_t)k : n, left = n - off;
		int w;
		if (p->kind == HCT_PARAM_CHOICE) {
			int c = *choice_at((void *)params, p);
			if (p->choice_doc)
				w = snprintf(buf + off, left, "%s%s = %s (%s)", sep, p->name,
					     p->choices[c], p->choice_doc[c]);
			else
				w = snprintf(buf + off, left, "%s%s = %s", sep, p->name, p->choices[c]);
		} else {
			w = snprintf(buf + off, left, "%s%s = %.10g%s%s", sep, p->name,
				     *real_at((void *)params, p), p->unit[0] ? " " : "", p->unit);
		}
		if (w < 0)
			return w;
		k += w;
	}
	return k;
}

/* ---- the diameters a law was fitted on ---------------------------------- */

bool hct_law_fitted(const struct hct_law_type *t, double D)
{
	return isnan(t->fit_dmin) || (D >= t->fit_dmin && D <= t->fit_dmax);
}

void hct_fitrange_add(struct hct_fitrange *fr, const struct hct_law_type *t, double D)
{
	if (hct_law_fitted(t, D))
		return;
	if (fr->n++ == 0)
		fr->dmin = fr->dmax = D;
	fr->dmin = fmin(fr->dmin, D);
	fr->dmax = fmax(fr->dmax, D);
}

bool hct_fitrange_message(const struct hct_fitrange *fr, const struct hct_law_type *t,
			  const char *what, char *buf, size_t n)
{
	if (n)
		buf[0] = '\0';
	if (fr->n == 0)
		return false;
	snprintf(buf, n, "%zu %s in [%.10g, %.10g] are outside the range %.10g-%.10g um the %s "
		 "law was fitted on: extrapolated", fr->n, what ? what : "diameters", fr->dmin,
		 fr->dmax, t->fit_dmin, t->fit_dmax, t->name);
	return true;
}
