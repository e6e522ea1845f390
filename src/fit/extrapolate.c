/* extrapolate.c — weighted least squares of y = y_inf + a/R, and runs
 * grouped by their asked H_t (extrapolate.h).
 *
 * The sums are taken about the weighted mean of x = 1/R, so that the
 * line through points of nearly equal R loses no more digits than the
 * spread of their R forces.
 */
#include "fit/extrapolate.h"
#include "core/status.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <gsl/gsl_cdf.h>

const char *const hct_extrap_obs_name[HCT_EXTRAP_NOBS] = {"Q_rbc/Q_0", "H_r", "e/R", "Q_T/Q_0"};

struct hct_extrap_opts hct_extrap_opts_default(void)
{
	return (struct hct_extrap_opts){.ht_tol = 1e-9, .rtol = 1e-9, .p_min = 0.01};
}

static bool same_r(double a, double b)
{
	return fabs(a - b) <= HCT_EXTRAP_R_RTOL * fmax(fabs(a), fabs(b));
}

/* Points p (n of them): R finite and positive, y finite, err finite and
 * positive, in the order of the contract. */
static int check_point(const struct hct_extrap_point *q)
{
	if (!isfinite(q->r))
		return hct_error(HCT_EINVAL, "R is %s", hct_nonfinite_name(q->r));
	if (!(q->r > 0))
		return hct_error(HCT_EINVAL, "R = %.10g must be positive", q->r);
	if (!isfinite(q->y))
		return hct_error(HCT_EINVAL, "R = %.10g: the value is %s", q->r,
				 hct_nonfinite_name(q->y));
	if (!isfinite(q->err))
		return hct_error(HCT_EINVAL, "R = %.10g: the error is %s: it must be finite and "
				 "positive", q->r, hct_nonfinite_name(q->err));
	if (!(q->err > 0))
		return hct_error(HCT_EINVAL, "R = %.10g: the error is %.10g: it must be finite and "
				 "positive", q->r, q->err);
	return HCT_OK;
}

/* n points, their R, y and errors as in extrapolate.h; f gets the fit
 * (its n, dof, n_r and bad_point also on failure).  HCT_EINVAL. */
int hct_extrap_fit(const struct hct_extrap_point *p, size_t n, struct hct_extrap_fit *f)
{
	double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, chi2 = 0;
	int st;
	*f = (struct hct_extrap_fit){.n = n, .bad_point = -1};
	for (size_t i = 0; i < n; i++)
		if ((st = check_point(&p[i]))) {
			f->bad_point = (long)i;
			return st;
		}
	for (size_t i = 0; i < n; i++) {
		size_t k = 0;
		while (k < i && !same_r(p[k].r, p[i].r))
			k++;
		f->n_r += k == i;
	}
	if (f->n_r < 2)
		return hct_error(HCT_EINVAL, "%zu %s at %s R: the law y_inf + a/R needs two "
				 "distinct R", n, n == 1 ? "point" : "points", n ? "one" : "no");
	for (size_t i = 0; i < n; i++) {
		const double w = 1 / (p[i].err * p[i].err);
		s += w;
		sx += w / p[i].r;
		sy += w * p[i].y;
	}
	const double xbar = sx / s, ybar = sy / s;
	for (size_t i = 0; i < n; i++) {
		const double w = 1 / (p[i].err * p[i].err), dx = 1 / p[i].r - xbar;
		sxx += w * dx * dx;
		sxy += w * dx * (p[i].y - ybar);
	}
	f->a = sxy / sxx;
	f->y_inf = ybar - f->a * xbar;
	f->a_err = sqrt(1 / sxx);
	f->y_inf_err = sqrt(1 / s + xbar * xbar / sxx);
	f->cov = -xbar / sxx;
	for (size_t i = 0; i < n; i++) {
		const double r = (p[i].y - f->y_inf - f->a / p[i].r) / p[i].err;
		chi2 += r * r;
	}
	f->dof = n - 2;
	/* with dof = 0 the line goes through both points: chi2 is rounding */
	f->chi2 = f->dof ? chi2 : 0;
	f->p_value = f->dof ? gsl_cdf_chisq_Q(f->chi2, (double)f->dof) : 1;
	return HCT_OK;
}

/* ---- runs grouped by their asked H_t ---- */

static int check_row(const struct hct_extrap_row *w)
{
	const struct {
		const char *name;
		double v;
		bool unit;   /* in [0, 1) rather than > 0 */
	} v[] = {{"R", w->r, false},    {"asked H_t", w->ht_asked, true},
		 {"H_t", w->ht, true},  {"W/R", w->w_over_r, false},
		 {"Ca", w->ca, false},  {"nu2d", w->nu2d, false}};
	for (size_t k = 0; k < sizeof v / sizeof *v; k++) {
		if (!isfinite(v[k].v))
			return hct_error(HCT_EINVAL, "%s is %s", v[k].name, hct_nonfinite_name(v[k].v));
		if (v[k].unit ? !(v[k].v >= 0 && v[k].v < 1) : !(v[k].v > 0))
			return hct_error(HCT_EINVAL, "%s = %.10g must be %s", v[k].name, v[k].v,
					 v[k].unit ? "in [0, 1)" : "positive");
	}
	for (int j = 0; j < HCT_EXTRAP_NOBS; j++) {
		const struct hct_extrap_point q = {w->r, w->y[j], w->err[j]};
		if (check_point(&q))
			return hct_error_prefix(HCT_EINVAL, "%s at ", hct_extrap_obs_name[j]);
	}
	return HCT_OK;
}

static bool same_rel(double a, double b, double rtol)
{
	return fabs(a - b) <= rtol * fmax(fabs(a), fabs(b));
}

/* The rows of one channel (see extrapolate.h); res->w_over_r, r_finest. */
static int check_channel(const struct hct_extrap_row *rows, size_t n,
			 const struct hct_extrap_opts *o, struct hct_extrap_result *res)
{
	size_t ilo = 0, ihi = 0, ifin = 0;
	double lo = -INFINITY, hi = INFINITY;
	for (size_t i = 0; i < n; i++) {
		const struct hct_extrap_row *w = &rows[i];
		const char *what = !same_rel(w->ca, rows[0].ca, o->rtol)	 ? "Ca"
				   : !same_rel(w->nu2d, rows[0].nu2d, o->rtol) ? "nu2d"
										  : NULL;
		if (what) {
			res->bad_row = (long)i;
			res->bad_row2 = 0;
			return hct_error(HCT_EINVAL, "%s = %.10g differs from %s = %.10g: runs of "
					 "one channel are extrapolated together", what,
					 what[0] == 'C' ? w->ca : w->nu2d, what,
					 what[0] == 'C' ? rows[0].ca : rows[0].nu2d);
		}
		const double a = w->w_over_r - 0.5 / w->r, b = w->w_over_r + 0.5 / w->r;
		if (a > lo) {
			lo = a;
			ilo = i;
		}
		if (b < hi) {
			hi = b;
			ihi = i;
		}
		if (w->r > rows[ifin].r)
			ifin = i;
	}
	if (lo > hi + o->rtol * hi) {
		res->bad_row = (long)ilo;
		res->bad_row2 = (long)ihi;
		return hct_error(HCT_EINVAL, "W/R = %.10g at R = %.10g and W/R = %.10g at R = "
				 "%.10g differ by more than the rounding of W to whole lattice "
				 "units (0.5/R each): runs of one channel are extrapolated "
				 "together", rows[ilo].w_over_r, rows[ilo].r, rows[ihi].w_over_r,
				 rows[ihi].r);
	}
	/* one W at each R (the rounding of W depends on R alone), so that two
	 * runs at one R and asked H_t are twins (hct_extrap_twins) */
	for (size_t i = 0; i < n; i++) {
		size_t k = 0;
		while (!same_r(rows[k].r, rows[i].r))
			k++;
		if (same_rel(rows[i].w_over_r, rows[k].w_over_r, o->rtol))
			continue;
		res->bad_row = (long)i;
		res->bad_row2 = (long)k;
		if (same_r(rows[k].r, rows[ifin].r))
			return hct_error(HCT_EINVAL, "W/R = %.10g and W/R = %.10g at the largest R = "
					 "%.10g: the extrapolated width is that of one channel at "
					 "the finest resolution", rows[i].w_over_r, rows[k].w_over_r,
					 rows[k].r);
		return hct_error(HCT_EINVAL, "W/R = %.10g and W/R = %.10g at R = %.10g: the runs "
				 "at one resolution are of one channel, one W", rows[i].w_over_r,
				 rows[k].w_over_r, rows[k].r);
	}
	res->w_over_r = rows[ifin].w_over_r;
	res->r_finest = rows[ifin].r;
	return HCT_OK;
}

/* A row's asked H_t and index, sorted by H_t, ties by index (so that the
 * order and the messages do not depend on qsort). */
struct key {
	double ht;
	size_t i;
};

static int by_ht(const void *a, const void *b)
{
	const struct key *x = a, *y = b;
	return x->ht < y->ht ? -1 : x->ht > y->ht ? 1 : x->i < y->i ? -1 : x->i > y->i;
}

static int by_r(const void *a, const void *b)
{
	const struct hct_extrap_point *x = a, *y = b;
	return x->r < y->r ? -1 : x->r > y->r;
}

/* Ca or nu2d of two rows alike: within rtol, or neither given (NAN). */
static bool same_param(double a, double b, double rtol)
{
	return (isnan(a) && isnan(b)) || same_rel(a, b, rtol);
}

/* rows (n), o, first and second as in extrapolate.h. */
int hct_extrap_twins(const struct hct_extrap_row *rows, size_t n,
		     const struct hct_extrap_opts *o, long *first, long *second)
{
	*first = *second = -1;
	if (n < 2)
		return HCT_OK;
	struct key *idx = malloc(n * sizeof *idx);
	if (!idx)
		return hct_error(HCT_ENOMEM, "no memory for %zu runs", n);
	for (size_t i = 0; i < n; i++)
		idx[i] = (struct key){rows[i].ht_asked, i};
	qsort(idx, n, sizeof *idx, by_ht);
	int st = HCT_OK;
	for (size_t b = 0, e; b < n && !st; b = e) {
		for (e = b + 1; e < n && idx[e].ht - idx[b].ht <= o->ht_tol;)
			e++;
		for (size_t k = b + 1; k < e && !st; k++)
			for (size_t l = b; l < k && !st; l++) {
				const struct hct_extrap_row *x = &rows[idx[l].i], *y = &rows[idx[k].i];
				if (!same_r(x->r, y->r) || !same_rel(x->w_over_r, y->w_over_r, o->rtol) ||
				    !same_param(x->ca, y->ca, o->rtol) ||
				    !same_param(x->nu2d, y->nu2d, o->rtol))
					continue;
				*first = (long)idx[l].i;
				*second = (long)idx[k].i;
				st = hct_error(HCT_EINVAL, "two runs at R = %.10g and asked H_t = %.10g: "
					       "one run per resolution (to average runs, join them "
					       "into one first)", y->r, rows[idx[b].i].ht_asked);
			}
	}
	free(idx);
	return st;
}

/* Where the fit f of the m points pt (distinct R) fails: the points
 * sorted by R (pt reordered), then fitted from the k-th smallest R on
 * for k = 1, 2, ... while three R or more remain, until one holds
 * (g->from_r and g->tail of observable j; see extrapolate.h). */
static void holds_from(struct hct_extrap_group *g, int j, struct hct_extrap_point *pt, size_t m,
		       double p_min)
{
	g->from_r[j] = 0;
	g->tail[j] = (struct hct_extrap_fit){.bad_point = -1};
	if (m < 4 || !(g->fit[j].p_value < p_min))
		return;
	qsort(pt, m, sizeof *pt, by_r);
	g->from_r[j] = NAN;
	for (size_t k = 1; m - k >= 3; k++) {
		struct hct_extrap_fit f;
		if (hct_extrap_fit(pt + k, m - k, &f))
			return;   /* the points were checked: not reached */
		if (f.p_value >= p_min) {
			g->from_r[j] = pt[k].r;
			g->tail[j] = f;
			return;
		}
	}
}

/* The group of the rows idx[0..m): its fits, or dropped with one R. */
static int one_group(const struct hct_extrap_row *rows, const struct key *idx, size_t m,
		     struct hct_extrap_point *pt, double p_min, struct hct_extrap_result *res)
{
	struct hct_extrap_group g = {.ht = rows[idx[0].i].ht_asked};
	double ht_lo = INFINITY, ht_hi = -INFINITY;
	g.r_min = INFINITY;
	g.r_max = -INFINITY;
	for (size_t k = 0; k < m; k++) {
		const struct hct_extrap_row *w = &rows[idx[k].i];
		ht_lo = fmin(ht_lo, w->ht);
		ht_hi = fmax(ht_hi, w->ht);
		g.r_min = fmin(g.r_min, w->r);
		g.r_max = fmax(g.r_max, w->r);
		g.flags |= w->flags;
	}
	if (m < 2) {   /* two rows are two R */
		res->dropped[res->ndropped++] = g.ht;
		return HCT_OK;
	}
	g.nrows = m;
	g.ht_spread = ht_hi - ht_lo;
	for (int j = 0; j < HCT_EXTRAP_NOBS; j++) {
		for (size_t k = 0; k < m; k++)
			pt[k] = (struct hct_extrap_point){rows[idx[k].i].r, rows[idx[k].i].y[j],
							  rows[idx[k].i].err[j]};
		int st = hct_extrap_fit(pt, m, &g.fit[j]);
		if (st) {   /* the rows were checked: not reached */
			res->bad_row = g.fit[j].bad_point >= 0 ? (long)idx[g.fit[j].bad_point].i : -1;
			return hct_error_prefix(st, "%s at asked H_t = %.10g: ",
						hct_extrap_obs_name[j], g.ht);
		}
		holds_from(&g, j, pt, m, p_min);
	}
	res->group[res->ngroup++] = g;
	return HCT_OK;
}

/* rows (n), o, res as in extrapolate.h. */
int hct_extrap_groups(const struct hct_extrap_row *rows, size_t n,
		      const struct hct_extrap_opts *o, struct hct_extrap_result *res)
{
	int st;
	res->ngroup = res->ndropped = 0;
	res->bad_row = res->bad_row2 = -1;
	res->w_over_r = res->r_finest = res->ca = res->nu2d = 0;
	if (n == 0)
		return hct_error(HCT_EINVAL, "no runs to extrapolate");
	if (!(o->ht_tol >= 0 && o->ht_tol < 1) || !(o->rtol >= 0 && o->rtol < 1) ||
	    !(o->p_min >= 0 && o->p_min < 1))
		return hct_error(HCT_EINVAL, "extrapolation options: ht_tol = %.10g, rtol = "
				 "%.10g and p_min = %.10g must be in [0, 1)",
				 isfinite(o->ht_tol) ? o->ht_tol : -1,
				 isfinite(o->rtol) ? o->rtol : -1, isfinite(o->p_min) ? o->p_min : -1);
	for (size_t i = 0; i < n; i++)
		if ((st = check_row(&rows[i]))) {
			res->bad_row = (long)i;
			return st;
		}
	if ((st = check_channel(rows, n, o, res)) ||
	    (st = hct_extrap_twins(rows, n, o, &res->bad_row, &res->bad_row2)))
		return st;
	res->ca = rows[0].ca;
	res->nu2d = rows[0].nu2d;

	struct key *idx = malloc(n * sizeof *idx);
	struct hct_extrap_point *pt = malloc(n * sizeof *pt);
	if (!idx || !pt) {
		free(idx);
		free(pt);
		return hct_error(HCT_ENOMEM, "no memory for %zu runs", n);
	}
	for (size_t i = 0; i < n; i++)
		idx[i] = (struct key){rows[i].ht_asked, i};
	qsort(idx, n, sizeof *idx, by_ht);
	st = HCT_OK;
	for (size_t b = 0, e; b < n && !st; b = e) {
		for (e = b + 1; e < n && idx[e].ht - idx[b].ht <= o->ht_tol;)
			e++;
		st = one_group(rows, idx + b, e - b, pt, o->p_min, res);
	}
	free(idx);
	free(pt);
	if (!st && res->ngroup == 0)
		st = hct_error(HCT_EINVAL, "no asked H_t has runs at two distinct R (%zu H_t, "
			       "each at one R): nothing to extrapolate", res->ndropped);
	return st;
}
