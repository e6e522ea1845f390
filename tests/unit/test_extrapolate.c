/* test_extrapolate.c — the weighted fit of y = y_inf + a/R against exact
 * data, the closed form of the line through two points, the coverage of
 * y_inf's error over many noisy data sets (the independent check of the
 * covariance), every refusal; and the runs grouped by asked H_t: groups,
 * dropped ones, where a failing law starts to hold, the W/R rule,
 * duplicates (twins) and channel mismatches. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <string.h>

#include "core/status.h"
#include "fit/calibrate.h"
#include "fit/extrapolate.h"
#include "../testutil.h"

static const double RS[4] = {4, 6, 8, 12};

/* Exact data y = 0.3 - 0.5/R at R = 4, 6, 8, 12, unequal errors. */
static void test_exact(void **state)
{
	const double err[4] = {0.0113, 0.0271, 0.0067, 0.0342};
	struct hct_extrap_point p[4];
	struct hct_extrap_fit f;
	(void)state;
	for (int i = 0; i < 4; i++)
		p[i] = (struct hct_extrap_point){RS[i], 0.3 - 0.5 / RS[i], err[i]};
	assert_ok(hct_extrap_fit(p, 4, &f));
	near_abs(f.y_inf, 0.3, 1e-12, "y_inf");
	near_abs(f.a, -0.5, 1e-12, "a");
	assert_true(f.chi2 < 1e-20);
	assert_int_equal(f.n, 4);
	assert_int_equal(f.dof, 2);
	assert_int_equal(f.n_r, 4);
	near_abs(f.p_value, 1, 1e-12, "p of chi2 = 0");
	assert_true(f.y_inf_err > 0 && f.a_err > 0);
	/* the covariance is that of the normal equations, inverted here by
	 * the 2x2 formula in the uncentred sums */
	double s = 0, sx = 0, sxx = 0;
	for (int i = 0; i < 4; i++) {
		const double w = 1 / (err[i] * err[i]), x = 1 / RS[i];
		s += w;
		sx += w * x;
		sxx += w * x * x;
	}
	const double det = s * sxx - sx * sx;
	near_rel(f.y_inf_err * f.y_inf_err, sxx / det, 1e-12, "var y_inf");
	near_rel(f.a_err * f.a_err, s / det, 1e-12, "var a");
	near_rel(f.cov, -sx / det, 1e-12, "cov");
	/* a point off the line: the weighted residuals of the refitted line
	 * satisfy the normal equations (orthogonal to 1 and 1/R), chi2 is their
	 * sum of squares, and p = Q(chi2, 2) = exp(-chi2/2) */
	p[2].y += 3 * p[2].err;
	assert_ok(hct_extrap_fit(p, 4, &f));
	double r1 = 0, rx = 0, c2 = 0;
	for (int i = 0; i < 4; i++) {
		const double r = (p[i].y - f.y_inf - f.a / RS[i]) / err[i];
		r1 += r / err[i];
		rx += r / err[i] / RS[i];
		c2 += r * r;
	}
	near_abs(r1 * 0.0067, 0, 1e-12, "sum w r");
	near_abs(rx * 0.0067, 0, 1e-12, "sum w r/R");
	near_rel(f.chi2, c2, 1e-12, "chi2");
	assert_true(f.chi2 > 0.5);
	near_rel(f.p_value, exp(-f.chi2 / 2), 1e-12, "p with 2 dof");
}

/* Two points: the line through both, y_inf = (R2 y2 - R1 y1)/(R2 - R1),
 * var = (R2^2 e2^2 + R1^2 e1^2)/(R2 - R1)^2, no degree of freedom. */
static void test_two_points(void **state)
{
	const double r1 = 6.3, y1 = 0.2385, e1 = 0.0071, r2 = 11.7, y2 = 0.2811, e2 = 0.013;
	const struct hct_extrap_point p[2] = {{r2, y2, e2}, {r1, y1, e1}};
	struct hct_extrap_fit f;
	(void)state;
	assert_ok(hct_extrap_fit(p, 2, &f));
	const double d = r2 - r1;
	near_rel(f.y_inf, (r2 * y2 - r1 * y1) / d, 1e-12, "y_inf of two points");
	near_rel(f.y_inf_err * f.y_inf_err, (r2 * r2 * e2 * e2 + r1 * r1 * e1 * e1) / (d * d),
		 1e-12, "var y_inf of two points");
	near_rel(f.a, r1 * r2 * (y1 - y2) / d, 1e-12, "a of two points");
	near_rel(f.cov, -r1 * r2 * (r1 * e1 * e1 + r2 * e2 * e2) / (d * d), 1e-12,
		 "cov of two points");
	assert_true(f.chi2 == 0);
	assert_int_equal(f.dof, 0);
	assert_true(f.p_value == 1);
	/* three points at two R: a line, dof 1, the two at one R averaged */
	const struct hct_extrap_point q[3] = {{r1, y1, e1}, {r2, y2, e2}, {r1, y1 + e1, e1}};
	assert_ok(hct_extrap_fit(q, 3, &f));
	assert_int_equal(f.n_r, 2);
	assert_int_equal(f.dof, 1);
	near_rel(f.chi2, 0.5, 1e-12, "chi2 of a pair 1 sigma apart about their mean");
}

/* Coverage over 400 noisy data sets at R = 4, 6, 8, 12: a right error
 * covers the truth with its 1-sigma interval 68.3 % of the time
 * (binomial sd 2.3 %); the band [0.61, 0.75] fails a variance off by a
 * factor 2 either way (52 % or 84 %).  chi2 (2 dof) averages 2, sd of
 * the mean 0.1. */
static void test_coverage(void **state)
{
	enum { NSETS = 400 };
	const double yinf = 0.2718, a = -0.4142, err[4] = {0.006, 0.011, 0.004, 0.009};
	gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
	int cover = 0, cover_a = 0;
	double chi = 0;
	(void)state;
	assert_non_null(g);
	gsl_rng_set(g, 20261217);
	for (int k = 0; k < NSETS; k++) {
		struct hct_extrap_point p[4];
		struct hct_extrap_fit f;
		for (int i = 0; i < 4; i++)
			p[i] = (struct hct_extrap_point){RS[i], yinf + a / RS[i] +
							 err[i] * gsl_ran_gaussian(g, 1), err[i]};
		assert_ok(hct_extrap_fit(p, 4, &f));
		cover += fabs(f.y_inf - yinf) <= f.y_inf_err;
		cover_a += fabs(f.a - a) <= f.a_err;
		chi += f.chi2;
	}
	gsl_rng_free(g);
	print_message("coverage of y_inf %.3f, of a %.3f, mean chi2 %.3f\n", cover / (double)NSETS,
		      cover_a / (double)NSETS, chi / NSETS);
	assert_true(cover >= 0.61 * NSETS && cover <= 0.75 * NSETS);
	assert_true(cover_a >= 0.61 * NSETS && cover_a <= 0.75 * NSETS);
	near_abs(chi / NSETS, 2.0, 0.35, "mean chi2 with 2 dof");
}

/* The scale factor sqrt(max(1, chi2/dof)) that --scale-errors applies
 * (hct_calib_err_scale, shared with the fit): 1 without a test (dof 0) and
 * for points that scatter no more than their errors; from a real fit,
 * the factor that brings chi2/dof to 1. */
static void test_scale(void **state)
{
	(void)state;
	struct hct_extrap_fit f = {.chi2 = 7.5, .dof = 0};
	assert_true(hct_calib_err_scale(f.chi2, f.dof) == 1);
	f.chi2 = 4, f.dof = 1;
	assert_true(hct_calib_err_scale(f.chi2, f.dof) == 2);
	f.chi2 = 0.5;
	assert_true(hct_calib_err_scale(f.chi2, f.dof) == 1);
	f.chi2 = 9, f.dof = 3;
	assert_true(fabs(hct_calib_err_scale(f.chi2, f.dof) - sqrt(3.0)) <= 1e-15);
	/* three points off a line: s^2 is their chi2 (1 dof) */
	const struct hct_extrap_point p[] = {{4, 1.0, 0.01}, {6, 1.05, 0.01}, {12, 1.05, 0.01}};
	assert_int_equal(hct_extrap_fit(p, 3, &f), HCT_OK);
	assert_true(f.dof == 1 && f.chi2 > 1);
	const double s = hct_calib_err_scale(f.chi2, f.dof);
	assert_true(fabs(s * s - f.chi2) <= 1e-12 * f.chi2);
}

static void refuse(const struct hct_extrap_point *p, size_t n, const char *msg, long bad)
{
	struct hct_extrap_fit f;
	int st = hct_extrap_fit(p, n, &f);
	if (st != HCT_EINVAL || !strstr(hct_errmsg(), msg) || f.bad_point != bad) {
		print_error("want '%s' at point %ld; got %d '%s' at point %ld\n", msg, bad, st,
			    hct_errmsg(), f.bad_point);
		fail();
	}
}

static void test_fit_errors(void **state)
{
	struct hct_extrap_point p[3] = {{6, 0.25, 0.01}, {8, 0.27, 0.01}, {12, 0.28, 0.01}}, q[3];
	(void)state;
	refuse(p, 0, "0 points at no R: the law y_inf + a/R needs two distinct R", -1);
	refuse(p, 1, "1 point at one R", -1);
	memcpy(q, p, sizeof q);
	q[1].r = 6 * (1 + 1e-12);
	refuse(q, 2, "2 points at one R", -1);
	struct {
		int field;   /* 0 r, 1 y, 2 err */
		double v;
		const char *msg;
	} bad[] = {
		{0, 0, "R = 0 must be positive"},
		{0, -8, "R = -8 must be positive"},
		{0, NAN, "R is not a number"},
		{0, INFINITY, "R is positive infinity"},
		{1, NAN, "R = 8: the value is not a number"},
		{1, -INFINITY, "R = 8: the value is negative infinity"},
		{2, 0, "R = 8: the error is 0: it must be finite and positive"},
		{2, -0.01, "R = 8: the error is -0.01: it must be"},
		{2, NAN, "R = 8: the error is not a number: it must be finite and positive"},
		{2, INFINITY, "R = 8: the error is positive infinity"},
	};
	for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
		memcpy(q, p, sizeof q);
		double *f = bad[k].field == 0 ? &q[1].r : bad[k].field == 1 ? &q[1].y : &q[1].err;
		*f = bad[k].v;
		refuse(q, 3, bad[k].msg, 1);
	}
}

/* ---- the grouping ---- */

#define NROW 16

/* A run at R of asked H_t ht: W = round(7.41 R) lattice units, the
 * actual H_t off by dh, observables on a 1/R law with errors. */
static struct hct_extrap_row row(double r, double ht, double dh)
{
	struct hct_extrap_row w = {r, ht, ht + dh, round(7.41 * r) / r, 0.9, 0.7, 0,
				   {0.3 - 0.5 / r + ht, 0.4 - 0.2 / r, 2 - 1.2 / r, 1 + 0.6 / r},
				   {0.01, 0.003, 0.05, 0.02}};
	return w;
}

struct res {
	struct hct_extrap_group g[NROW];
	double d[NROW];
	struct hct_extrap_result r;
};

static int group(const struct hct_extrap_row *w, size_t n, struct res *s)
{
	const struct hct_extrap_opts o = hct_extrap_opts_default();
	memset(s, 0, sizeof *s);
	s->r.group = s->g;
	s->r.dropped = s->d;
	return hct_extrap_groups(w, n, &o, &s->r);
}

static void test_groups(void **state)
{
	struct hct_extrap_row w[NROW];
	struct res s;
	size_t n = 0;
	(void)state;
	/* H_t 0.45 (given first), 0.2 and 0.3 at R = 6, 8, 12; 0.6 at R = 8 only */
	for (int k = 0; k < 3; k++) {
		const double ht[3] = {0.45, 0.2, 0.3};
		for (int i = 1; i < 4; i++)
			w[n++] = row(RS[i], ht[k], 0.001 * i - 0.002 * k);
	}
	w[n++] = row(8, 0.6, 0);
	w[4].flags = 4;
	w[6].flags = 2;
	assert_ok(group(w, n, &s));
	assert_int_equal(s.r.ngroup, 3);
	assert_int_equal(s.r.ndropped, 1);
	assert_true(s.r.dropped[0] == 0.6);
	near_rel(s.r.w_over_r, 89.0 / 12, 1e-15, "W/R of the finest R");
	assert_true(s.r.r_finest == 12);
	assert_true(s.r.ca == 0.9 && s.r.nu2d == 0.7);
	const double want_ht[3] = {0.2, 0.3, 0.45};
	const unsigned want_fl[3] = {4, 2, 0};
	for (int k = 0; k < 3; k++) {
		const struct hct_extrap_group *g = &s.r.group[k];
		assert_true(g->ht == want_ht[k]);
		assert_int_equal(g->nrows, 3);
		assert_int_equal(g->flags, want_fl[k]);
		assert_true(g->r_min == 6 && g->r_max == 12);
		near_abs(g->ht_spread, 0.002, 1e-15, "spread of the actual H_t");
		/* exact 1/R data: the limits and slopes of row() */
		near_abs(g->fit[HCT_EXTRAP_Q].y_inf, 0.3 + want_ht[k], 1e-12, "Q_inf");
		near_abs(g->fit[HCT_EXTRAP_Q].a, -0.5, 1e-12, "a of Q");
		near_abs(g->fit[HCT_EXTRAP_HR].y_inf, 0.4, 1e-12, "H_r inf");
		near_abs(g->fit[HCT_EXTRAP_E].y_inf, 2, 1e-12, "e inf");
		near_abs(g->fit[HCT_EXTRAP_QT].y_inf, 1, 1e-12, "Q_T inf");
		near_abs(g->fit[HCT_EXTRAP_QT].a, 0.6, 1e-12, "a of Q_T");
		for (int j = 0; j < HCT_EXTRAP_NOBS; j++)
			assert_int_equal(g->fit[j].dof, 1);
	}
	/* each group's fit is hct_extrap_fit of its rows */
	struct hct_extrap_point p[3];
	struct hct_extrap_fit f;
	for (int i = 0; i < 3; i++)
		p[i] = (struct hct_extrap_point){w[3 + i].r, w[3 + i].y[HCT_EXTRAP_E],
						 w[3 + i].err[HCT_EXTRAP_E]};
	p[1].y += 0.07;
	w[4].y[HCT_EXTRAP_E] += 0.07;
	assert_ok(group(w, n, &s));
	assert_ok(hct_extrap_fit(p, 3, &f));
	near_rel(s.r.group[0].fit[HCT_EXTRAP_E].y_inf, f.y_inf, 1e-15, "group = fit: y_inf");
	near_rel(s.r.group[0].fit[HCT_EXTRAP_E].y_inf_err, f.y_inf_err, 1e-15, "group = fit: err");
	near_rel(s.r.group[0].fit[HCT_EXTRAP_E].chi2, f.chi2, 1e-12, "group = fit: chi2");
	assert_true(f.chi2 > 0.1);

	/* asked H_t within ht_tol are one group, apart beyond it */
	w[n] = row(4, 0.2 + 1e-12, 0);
	assert_ok(group(w, n + 1, &s));
	assert_int_equal(s.r.ngroup, 3);
	assert_int_equal(s.r.group[0].nrows, 4);
	assert_true(s.r.group[0].r_min == 4);
	w[n] = row(4, 0.2 + 1e-6, 0);
	assert_ok(group(w, n + 1, &s));
	assert_int_equal(s.r.ndropped, 2);
	assert_true(s.r.dropped[0] == 0.2 + 1e-6 && s.r.dropped[1] == 0.6);

	/* two resolutions: no degree of freedom */
	assert_ok(group(w, 2, &s));
	assert_int_equal(s.r.ngroup, 1);
	assert_int_equal(s.r.group[0].fit[HCT_EXTRAP_Q].dof, 0);
	assert_true(s.r.group[0].fit[HCT_EXTRAP_Q].chi2 == 0);
	near_rel(s.r.w_over_r, 59.0 / 8, 1e-15, "W/R of the finest R of the rows");
}

/* Where a failing law starts to hold: exact 1/R data at R = 4 ... 16
 * with Q's R = 4 run 10 sigma off (it holds from R = 6 on), H_r's R = 4
 * and 6 runs off (from 8 on, three resolutions left), e's finest run off
 * (it fails from every R), Q_T exact (it holds: no check). */
static void test_holds_from(void **state)
{
	static const double R5[5] = {4, 6, 8, 12, 16};
	struct hct_extrap_row w[5];
	struct res s;
	(void)state;
	for (int i = 0; i < 5; i++)
		w[i] = row(R5[i], 0.3, 0);
	w[0].y[HCT_EXTRAP_Q] += 10 * w[0].err[HCT_EXTRAP_Q];
	w[0].y[HCT_EXTRAP_HR] += 10 * w[0].err[HCT_EXTRAP_HR];
	w[1].y[HCT_EXTRAP_HR] -= 10 * w[1].err[HCT_EXTRAP_HR];
	w[4].y[HCT_EXTRAP_E] += 10 * w[4].err[HCT_EXTRAP_E];
	assert_ok(group(w, 5, &s));
	const struct hct_extrap_group *g = &s.r.group[0];
	for (int j = 0; j < HCT_EXTRAP_QT; j++)
		assert_true(g->fit[j].p_value < 0.01);
	assert_true(g->from_r[HCT_EXTRAP_Q] == 6);
	assert_int_equal(g->tail[HCT_EXTRAP_Q].n_r, 4);
	assert_true(g->tail[HCT_EXTRAP_Q].chi2 < 1e-20);
	near_abs(g->tail[HCT_EXTRAP_Q].y_inf, 0.6, 1e-12, "Q from R = 6 on: the exact limit");
	assert_true(g->from_r[HCT_EXTRAP_HR] == 8);
	assert_int_equal(g->tail[HCT_EXTRAP_HR].dof, 1);
	near_abs(g->tail[HCT_EXTRAP_HR].y_inf, 0.4, 1e-12, "H_r from R = 8 on");
	assert_true(isnan(g->from_r[HCT_EXTRAP_E]));
	assert_true(g->fit[HCT_EXTRAP_QT].p_value > 0.99);
	assert_true(g->from_r[HCT_EXTRAP_QT] == 0 && g->tail[HCT_EXTRAP_QT].n == 0);
	/* the given fits are those through all five, whatever the check */
	assert_int_equal(g->fit[HCT_EXTRAP_Q].n_r, 5);
	/* three resolutions: a failing law is not checked further */
	assert_ok(group(w, 3, &s));
	assert_true(s.r.group[0].fit[HCT_EXTRAP_HR].p_value < 0.01);
	assert_true(s.r.group[0].from_r[HCT_EXTRAP_HR] == 0);
	/* p_min: 0 accepts every law; it is an option in [0, 1) */
	struct hct_extrap_opts o = hct_extrap_opts_default();
	o.p_min = 0;
	assert_ok(hct_extrap_groups(w, 5, &o, &s.r));
	assert_true(s.r.group[0].from_r[HCT_EXTRAP_Q] == 0);
	o.p_min = 1;
	assert_int_equal(hct_extrap_groups(w, 5, &o, &s.r), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "p_min = 1 must be in [0, 1)"));
}

/* Each refusal of the grouping: status, message, the rows named. */
static void expect(const struct hct_extrap_row *w, size_t n, const char *msg, long bad,
		   long bad2)
{
	struct res s;
	int st = group(w, n, &s);
	if (st != HCT_EINVAL || !strstr(hct_errmsg(), msg) || s.r.bad_row != bad ||
	    s.r.bad_row2 != bad2) {
		print_error("want '%s' at rows %ld, %ld; got %d '%s' at rows %ld, %ld\n", msg, bad,
			    bad2, st, hct_errmsg(), s.r.bad_row, s.r.bad_row2);
		fail();
	}
}

static void test_group_errors(void **state)
{
	struct hct_extrap_row w[NROW], x[NROW];
	size_t n = 0;
	(void)state;
	for (int k = 0; k < 2; k++)
		for (int i = 1; i < 4; i++)
			w[n++] = row(RS[i], 0.25 + 0.1 * k, 0);
	expect(w, 0, "no runs to extrapolate", -1, -1);

	/* W/R: 44/6, 59/8 and 89/12 round one width (passed above); 91/12
	 * is 0.25 from 44/6, more than 0.5/6 + 0.5/12 */
	memcpy(x, w, sizeof x);
	x[5].w_over_r = 91.0 / 12;
	expect(x, n, "W/R = 7.583333333 at R = 12 and W/R = 7.333333333 at R = 6 differ by more "
	       "than the rounding of W to whole lattice units", 5, 0);
	/* touching intervals are one width */
	memcpy(x, w, sizeof x);
	for (size_t i = 0; i < n; i++)
		x[i].w_over_r = x[i].r == 6 ? 7.5 : x[i].r == 8 ? 7.5 + 0.5 / 6 + 0.5 / 8
							    : 7.5 + 0.5 / 6 - 0.5 / 12;
	struct res s;
	assert_ok(group(x, n, &s));
	/* ... but the rows at the finest R must agree: 89/12 and 90/12 touch
	 * each other and 7.4583 at R = 6 */
	for (size_t i = 0; i < n; i++)
		x[i].w_over_r = x[i].r == 6 ? 89.5 / 12 : x[i].r == 8 ? 89.5 / 12 : 89.0 / 12;
	x[5].w_over_r = 90.0 / 12;
	expect(x, n, "W/R = 7.5 and W/R = 7.416666667 at the largest R = 12", 5, 2);

	/* one channel: Ca and nu2d of the first row */
	memcpy(x, w, sizeof x);
	x[3].ca = 0.9 * (1 + 1e-6);
	expect(x, n, "Ca = 0.9000009 differs from Ca = 0.9: runs of one channel", 3, 0);
	x[3].ca = 0.9 * (1 + 1e-11);
	assert_ok(group(x, n, &s));
	x[4].nu2d = 0.5;
	expect(x, n, "nu2d = 0.5 differs from nu2d = 0.7", 4, 0);

	/* two runs at one R and H_t */
	memcpy(x, w, sizeof x);
	x[n] = row(8, 0.35, 0);
	expect(x, n + 1, "two runs at R = 8 and asked H_t = 0.35: one run per resolution", 4,
	       (long)n);
	/* every group at one R: nothing left */
	for (size_t i = 0; i < 3; i++)
		x[i] = row(6, 0.1 * (double)(i + 1), 0);
	expect(x, 3, "no asked H_t has runs at two distinct R (3 H_t, each at one R)", -1, -1);
	group(x, 3, &s);
	assert_int_equal(s.r.ndropped, 3);

	/* bad values of a row */
	struct {
		size_t off;
		double v;
		const char *msg;
	} bad[] = {
		{offsetof(struct hct_extrap_row, r), -6, "R = -6 must be positive"},
		{offsetof(struct hct_extrap_row, ht_asked), 1, "asked H_t = 1 must be in [0, 1)"},
		{offsetof(struct hct_extrap_row, ht), NAN, "H_t is not a number"},
		{offsetof(struct hct_extrap_row, w_over_r), 0, "W/R = 0 must be positive"},
		{offsetof(struct hct_extrap_row, ca), INFINITY, "Ca is positive infinity"},
		{offsetof(struct hct_extrap_row, nu2d), 0, "nu2d = 0 must be positive"},
		{offsetof(struct hct_extrap_row, err) + HCT_EXTRAP_HR * sizeof(double), 0,
		 "H_r at R = 12: the error is 0: it must be finite and positive"},
		{offsetof(struct hct_extrap_row, y) + HCT_EXTRAP_QT * sizeof(double), NAN,
		 "Q_T/Q_0 at R = 12: the value is not a number"},
	};
	for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
		memcpy(x, w, sizeof x);
		memcpy((char *)&x[2] + bad[k].off, &bad[k].v, sizeof(double));
		expect(x, n, bad[k].msg, 2, -1);
	}
	/* the options */
	struct hct_extrap_opts o = hct_extrap_opts_default();
	o.rtol = NAN;
	s.r.group = s.g;
	s.r.dropped = s.d;
	assert_int_equal(hct_extrap_groups(w, n, &o, &s.r), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "extrapolation options"));
}

/* Twins: two rows of one channel at one R and asked H_t, whatever their
 * observables; the fit's rows (Ca, nu2d not given: NAN) as well. */
static void test_twins(void **state)
{
	const struct hct_extrap_opts o = hct_extrap_opts_default();
	struct hct_extrap_row w[NROW];
	size_t n = 0;
	long a, b;
	(void)state;
	for (int k = 0; k < 2; k++)
		for (int i = 1; i < 4; i++)
			w[n++] = row(RS[i], 0.25 + 0.1 * k, 0);
	assert_ok(hct_extrap_twins(w, n, &o, &a, &b));
	assert_true(a == -1 && b == -1);
	assert_ok(hct_extrap_twins(w, 0, &o, &a, &b));
	assert_ok(hct_extrap_twins(w, 1, &o, &a, &b));
	/* the run at R = 8, H_t 0.25 again (asked H_t within ht_tol), other
	 * observables: named after the first one, by rising H_t */
	w[n] = row(8, 0.25 + 1e-12, 0.0123);
	w[n].y[HCT_EXTRAP_Q] += 0.1;
	assert_int_equal(hct_extrap_twins(w, n + 1, &o, &a, &b), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "two runs at R = 8 and asked H_t = 0.25: one run "
				"per resolution"));
	assert_true(a == 1 && b == (long)n);
	/* first in the rows: the pair still by rising asked H_t */
	struct hct_extrap_row x[NROW];
	x[0] = w[n];
	memcpy(x + 1, w, n * sizeof *w);
	assert_int_equal(hct_extrap_twins(x, n + 1, &o, &a, &b), HCT_EINVAL);
	assert_true(a == 2 && b == 0);
	/* of another channel: no twins */
	w[n].ca = 0.9 * (1 + 1e-6);
	assert_ok(hct_extrap_twins(w, n + 1, &o, &a, &b));
	w[n].ca = 0.9;
	w[n].nu2d = 0.6;
	assert_ok(hct_extrap_twins(w, n + 1, &o, &a, &b));
	w[n].nu2d = 0.7;
	w[n].w_over_r = 60.0 / 8;
	assert_ok(hct_extrap_twins(w, n + 1, &o, &a, &b));
	w[n].w_over_r = w[1].w_over_r;
	w[n].r = 8 * (1 + 1e-6);
	assert_ok(hct_extrap_twins(w, n + 1, &o, &a, &b));
	w[n].r = 8 * (1 + 1e-11);
	assert_int_equal(hct_extrap_twins(w, n + 1, &o, &a, &b), HCT_EINVAL);
	/* Ca and nu2d not given (NAN) are alike; NAN and a value are not */
	w[n].r = 8;
	w[1].ca = w[n].ca = NAN;
	w[1].nu2d = w[n].nu2d = NAN;
	assert_int_equal(hct_extrap_twins(w, n + 1, &o, &a, &b), HCT_EINVAL);
	assert_true(a == 1 && b == (long)n);
	w[n].ca = 0.9;
	assert_ok(hct_extrap_twins(w, n + 1, &o, &a, &b));

	/* the grouping needs one W at each R, so that two runs at one R and
	 * asked H_t are twins: 45/6 touches 44/6 (and 59/8, 89/12) within the
	 * rounding of W, but is another channel at R = 6 */
	struct res s;
	for (size_t i = 0; i < n; i++)
		w[i] = row(RS[i % 3 + 1], 0.25 + 0.1 * (double)(i / 3), 0);
	w[n] = row(6, 0.45, 0);
	w[n].w_over_r = 45.0 / 6;
	assert_ok(hct_extrap_twins(w, n + 1, &o, &a, &b));
	expect(w, n + 1, "W/R = 7.5 and W/R = 7.333333333 at R = 6: the runs at one resolution "
	       "are of one channel, one W", (long)n, 0);
	w[n].r = 16;
	w[n].w_over_r = round(7.41 * 16) / 16;
	assert_ok(group(w, n + 1, &s));
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_exact),
		cmocka_unit_test(test_two_points),
		cmocka_unit_test(test_coverage),
		cmocka_unit_test(test_fit_errors),
		cmocka_unit_test(test_scale),
		cmocka_unit_test(test_groups),
		cmocka_unit_test(test_holds_from),
		cmocka_unit_test(test_group_errors),
		cmocka_unit_test(test_twins),
	};
	return cmocka_run_group_tests_name("extrapolate", tests, NULL, NULL);
}
