/* runs.c — summary rows of hct-lbm runs checked and turned into the
 * fit's points and the extrapolation's runs (runs.h).
 *
 * The asked H_t of a run is told from its cell count the way hct-lbm
 * made the count (lbm/cells.h): the only thing of the lattice model
 * this module knows.
 */
#include "fit/runs.h"
#include "core/status.h"
#include "lbm/cells.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

const char *const hct_runs_channel_name[HCT_RUNS_NCHANNEL] = {"W/R", "Ca", "nu2d"};

/* The values a run can have: lo .. hi, each end closed or open. */
struct range {
	double lo, hi;
	bool lo_open, hi_open;
	const char *what;   /* why, in the message */
};

static const struct range POSITIVE = {0, INFINITY, true, true, NULL};
static const struct range ERROR_BAR = {0, INFINITY, true, true, "an error bar"};
static const struct range FLUX = {0, INFINITY, false, true, "a flux down the channel"};
static const struct range FRACTION = {0, 1, false, false, "a hematocrit"};
static const struct range REDUCED_AREA = {0, 1, true, false, "a reduced area"};

/* HCT_OK when the value v of column key lies in r, else HCT_EINVAL with
 * "KEY = V must be positive" or "KEY = V is outside [LO, HI]" (or "KEY
 * is not a number"). */
static int check_range(const char *key, double v, const struct range *r)
{
	if ((r->lo_open ? v > r->lo : v >= r->lo) && (r->hi_open ? v < r->hi : v <= r->hi))
		return HCT_OK;
	char why[80] = "";
	if (r->what)
		snprintf(why, sizeof why, " (%s)", r->what);
	if (!isfinite(v))
		return hct_error(HCT_EINVAL, "%s is %s%s", key, hct_nonfinite_name(v), why);
	if (isinf(r->hi))
		return hct_error(HCT_EINVAL, "%s = %.10g must %s%s", key, v,
				 r->lo_open ? "be positive" : "not be negative", why);
	return hct_error(HCT_EINVAL, "%s = %.10g is outside %c%.10g, %.10g%c%s", key, v,
			 r->lo_open ? '(' : '[', r->lo, r->hi, r->hi_open ? ')' : ']', why);
}

/* Every value of the row a run can have measured, in the order of the
 * columns of a summary; eta_app_err too when extrap.  A NAN of an
 * optional column is not checked. */
static int check_values(const struct hct_runs_row *row, bool extrap)
{
	/* the layer is at each wall */
	const struct range layer = {0, row->w / 2, false, false, "a layer at each wall, 0 to W/2"};
	const struct {
		const char *key;
		double v;
		const struct range *ok;
		bool optional;
	} chk[] = {
		{"R", row->r, &POSITIVE, false},
		{"W", row->w, &POSITIVE, false},
		{"Q_0", row->q0, &POSITIVE, false},
		{"Q_rbc", row->q_rbc, &FLUX, false},
		{"Q_rbc_err", row->q_rbc_err, &ERROR_BAR, false},
		{"H_r", row->h_r, &FRACTION, false},
		{"H_r_err", row->h_r_err, &ERROR_BAR, false},
		{"e", row->e, &layer, false},
		{"e_err", row->e_err, &ERROR_BAR, false},
		{"Ca", row->ca, &POSITIVE, true},
		{"nu2d", row->nu2d, &REDUCED_AREA, true},
		{"eta_app_err", extrap ? row->eta_app_err : NAN, &ERROR_BAR, !extrap},
	};
	int st;
	for (size_t k = 0; k < sizeof chk / sizeof *chk; k++)
		if (!(chk[k].optional && isnan(chk[k].v)) &&
		    (st = check_range(chk[k].key, chk[k].v, chk[k].ok)))
			return st;
	return HCT_OK;
}

/* The row's flags (NAN: none, 0) as *out: a sum of hct-lbm's flags 1, 2,
 * 4 and 8, but neither 1 nor 8, whose summaries hold no statistic to
 * fit (all 0). */
static int check_flags(double flags, unsigned *out)
{
	const double fl = isnan(flags) ? 0.0 : flags;
	if (!isfinite(fl))
		return hct_error(HCT_EINVAL, "flags is %s, not a sum of hct-lbm's flags 1, 2, 4 "
				 "and 8", hct_nonfinite_name(fl));
	if (!(fl >= 0 && fl <= 15 && fl == floor(fl)))
		return hct_error(HCT_EINVAL, "flags = %.10g is not a sum of hct-lbm's flags 1, 2, "
				 "4 and 8 (an integer in 0..15)", fl);
	*out = (unsigned)fl;
	if (*out & 9u)
		return hct_error(HCT_EINVAL, "flags = %u: %s; run longer, or leave this run out",
				 *out, *out & 1u ? "too few samples for a statistic (flag 1)"
						 : "no mean flux above its error (flag 8)");
	return HCT_OK;
}

/* The checked row's values in units of R and Q_0. */
static struct hct_calib_point point_of(const struct hct_runs_row *row)
{
	const double r = row->r, q0 = row->q0;
	return (struct hct_calib_point){row->ht, row->q_rbc / q0, row->q_rbc_err / q0, row->h_r,
					row->h_r_err, row->e / r, row->e_err / r, row->w / r};
}

/* The run of point p at R = r, asked H_t ht_asked, with Q_T/Q_0 = qt
 * +- qt_err. */
static struct hct_extrap_row run_of(const struct hct_calib_point *p, double r, double ht_asked,
				    double ca, double nu2d, unsigned flags, double qt,
				    double qt_err)
{
	return (struct hct_extrap_row){r, ht_asked, p->ht, p->w_over_r, ca, nu2d, flags,
				       {p->q_rbc, p->h_r, p->e, qt},
				       {p->q_rbc_err, p->h_r_err, p->e_err, qt_err}};
}

/* row as runs.h says; p and x (may be NULL) written on success. */
int hct_runs_to_point(const struct hct_runs_row *row, struct hct_calib_point *p,
		      struct hct_extrap_row *x)
{
	unsigned fl;
	int st;
	if ((st = check_values(row, false)) || (st = check_flags(row->flags, &fl)))
		return st;
	*p = point_of(row);
	if (x)
		*x = run_of(p, row->r, p->ht, row->ca, row->nu2d, fl, NAN, NAN);
	return HCT_OK;
}

/* row as runs.h says; x written on success. */
int hct_runs_to_extrap(const struct hct_runs_row *row, struct hct_extrap_row *x)
{
	unsigned fl;
	double asked = row->ht_asked;
	int st;
	if ((st = check_values(row, true)) || (st = check_flags(row->flags, &fl)))
		return st;
	if (isnan(asked) &&
	    (st = hct_runs_asked_ht(row->ht, row->l, row->w, row->r, row->n_cells, &asked)))
		return st;
	const double eta = row->eta_app, etae = row->eta_app_err;
	if (!isfinite(eta))
		return hct_error(HCT_EINVAL, "eta_app is %s: a viscosity is finite and positive",
				 hct_nonfinite_name(eta));
	if (!(eta > 0))
		return hct_error(HCT_EINVAL, "eta_app = %.10g: a viscosity is finite and positive",
				 eta);
	const struct hct_calib_point p = point_of(row);
	*x = run_of(&p, row->r, asked, row->ca, row->nu2d, fl, 1 / eta, etae / (eta * eta));
	return HCT_OK;
}

/* A length of the lattice: a whole number in [1, 1e9]. */
static int check_whole(const char *key, double v)
{
	if (v >= 1 && v <= 1e9 && v == floor(v))
		return HCT_OK;
	if (!isfinite(v))
		return hct_error(HCT_EINVAL, "%s is %s: not a whole number of lattice units", key,
				 hct_nonfinite_name(v));
	return hct_error(HCT_EINVAL, "%s = %.10g is not a whole number of lattice units", key, v);
}

/* ht, l, w, r (lattice units) and n_cells of one run; *asked is set
 * (to the rounded H_t) also on failure.  HCT_EINVAL. */
int hct_runs_asked_ht(double ht, double l, double w, double r, double n_cells, double *asked)
{
	int st;
	*asked = round(100 * ht) / 100;
	if (!isfinite(ht))
		return hct_error(HCT_EINVAL, "Ht is %s", hct_nonfinite_name(ht));
	if ((st = check_range("R", r, &POSITIVE)) || (st = check_whole("L", l)) ||
	    (st = check_whole("W", w)))
		return st;
	const long nn = hct_cells_count_for_ht(*asked, r, (long)l, (long)w);
	if ((double)nn != n_cells)
		return hct_error(HCT_EINVAL, "no column cells_ht, and Ht = %.10g rounded to %.2f "
				 "gives N = round(H_t L W/(pi R^2)) = %ld cells, not N_cells = "
				 "%.10g: give the asked H_t in a column cells_ht (as hct-lbm "
				 "--collect writes for a sweep over cells.ht)", ht, *asked, nn,
				 n_cells);
	return HCT_OK;
}

/* p (n points), w_rtol and group (n entries) as in runs.h. */
size_t hct_runs_group_widths(const struct hct_calib_point *p, size_t n, double w_rtol,
			     size_t *group)
{
	size_t ng = 0;
	for (size_t i = 0; i < n; i++)
		group[i] = SIZE_MAX;
	for (size_t i = 0; i < n; i++) {
		if (group[i] != SIZE_MAX)
			continue;
		const double w = p[i].w_over_r;
		for (size_t k = i; k < n; k++)
			if (group[k] == SIZE_MAX && fabs(p[k].w_over_r - w) <= w_rtol * w)
				group[k] = ng;
		ng++;
	}
	return ng;
}

static double channel_value(const struct hct_extrap_row *x, int which)
{
	return which == HCT_RUNS_W_OVER_R ? x->w_over_r : which == HCT_RUNS_CA ? x->ca : x->nu2d;
}

/* rows (n), rtol and m as in runs.h. */
int hct_runs_check_same(const struct hct_extrap_row *rows, size_t n, double rtol,
			struct hct_runs_mixed *m)
{
	*m = (struct hct_runs_mixed){.row = -1};
	for (int j = 0; j < HCT_RUNS_NCHANNEL; j++) {
		const double v0 = n ? channel_value(&rows[0], j) : NAN;
		for (size_t i = 1; i < n && !isnan(v0); i++) {
			const double v = channel_value(&rows[i], j);
			if (isnan(v) || !(fabs(v - v0) > rtol * fabs(v0)))
				continue;
			*m = (struct hct_runs_mixed){(long)i, j, v, v0};
			const char *name = hct_runs_channel_name[j];
			return hct_error(HCT_EINVAL, "%s = %.10g of row %zu differs from %s = "
					 "%.10g of row 0: one fit is of one W/R, Ca and nu2d", name,
					 v, i, name, v0);
		}
	}
	return HCT_OK;
}
