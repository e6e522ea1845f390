/* test_calibrate.c — the fit of the slit two-fluid model against data
 * drawn from the model itself: recovery within the error bars, the
 * coverage of the 1-sigma intervals over many noisy data sets (the
 * independent check of the covariance), held parameters, the closed-form
 * optimum of the homogeneous fluid and its propagated error, the
 * quadratic optimum of the data, and every refusal. */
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
#include "../testutil.h"

#define NPT 12
static const double TRUTH[3] = {0.6183, 2.147, 0.8716};
static const double WR = 7.407;   /* W = 20 um at R = 2.7 um */

/* The model at H_t = 0.05 .. 0.6 with errors of about 1 % (Q, H_r) and
 * 2 % (e) plus a floor, noise of exactly those errors from seed (no noise
 * for seed 0). */
static void synth(struct hct_calib_point *p, const double *th, double w, unsigned long seed)
{
	const struct hct_twofluid_params tp = {HCT_GEOM_SLIT, th[0], th[1], th[2]};
	gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
	assert_non_null(g);
	gsl_rng_set(g, seed);
	for (int i = 0; i < NPT; i++) {
		struct hct_twofluid_state s;
		const double ht = 0.05 * (i + 1);
		assert_ok(hct_twofluid_eval(&tp, w, ht, &s));
		const double qe = 0.01 * s.q_rbc + 0.001, he = 0.01 * s.h_r + 0.001,
			     ee = 0.02 * s.e + 0.005;
		const double k = seed ? 1 : 0;
		p[i] = (struct hct_calib_point){ht, s.q_rbc + k * qe * gsl_ran_gaussian(g, 1), qe,
						s.h_r + k * he * gsl_ran_gaussian(g, 1), he,
						s.e + k * ee * gsl_ran_gaussian(g, 1), ee, w};
	}
	gsl_rng_free(g);
}

static double true_ho(double w)
{
	struct hct_calib_fit f = {.theta = {TRUTH[0], TRUTH[1], TRUTH[2]}, .fixed = {1, 1, 1}};
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_optimum m;
	assert_ok(hct_calib_model_optimum(&f, &o, w, &m));
	return m.ho;
}

static void test_noise_free(void **state)
{
	struct hct_calib_point p[NPT];
	struct hct_calib_resid r[NPT];
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_fit f;
	(void)state;
	synth(p, TRUTH, WR, 0);
	assert_ok(hct_calib_fit(p, NPT, &o, &f, r));
	for (int j = 0; j < 3; j++) {
		near_rel(f.theta[j], TRUTH[j], 1e-7, "noise-free estimate");
		assert_true(f.err[j] > 0 && !f.at_bound[j]);
	}
	assert_int_equal(f.nres, 3 * NPT);
	assert_int_equal(f.dof, 3 * NPT - 3);
	assert_true(f.chi2 < 1e-10);
	for (int i = 0; i < NPT; i++) {
		assert_int_equal(r[i].used, HCT_CALIB_USE_Q | HCT_CALIB_USE_HR | HCT_CALIB_USE_E);
		near_rel(r[i].q_rbc, p[i].q_rbc, 1e-7, "model Q at the estimate");
	}
	/* a symmetric, positive definite covariance, correlations in [-1, 1] */
	for (int a = 0; a < 3; a++)
		for (int b = 0; b < 3; b++) {
			assert_true(fabs(f.corr[a][b]) <= 1);
			near_rel(f.cov[a][b], f.cov[b][a], 1e-12, "symmetric covariance");
		}
}

/* One noisy data set: within 3 sigma, and chi2/dof plausible for 33 dof. */
static void test_recover(void **state)
{
	struct hct_calib_point p[NPT];
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_fit f;
	(void)state;
	synth(p, TRUTH, WR, 7);
	assert_ok(hct_calib_fit(p, NPT, &o, &f, NULL));
	for (int j = 0; j < 3; j++)
		near_abs(f.theta[j], TRUTH[j], 3 * f.err[j], "estimate within 3 sigma");
	assert_true(f.chi2_dof > 0.4 && f.chi2_dof < 1.8);
	assert_true(f.p_value > 0.01 && f.p_value < 1);
	assert_true(f.info >= 1 && f.info <= 3);
	/* from a far start too */
	o.start[HCT_CALIB_E0] = 0.1;
	o.start[HCT_CALIB_INTRINSIC] = 6;
	o.start[HCT_CALIB_HMAX] = 0.99;
	struct hct_calib_fit g;
	assert_ok(hct_calib_fit(p, NPT, &o, &g, NULL));
	for (int j = 0; j < 3; j++)
		near_rel(g.theta[j], f.theta[j], 1e-6, "the same minimum from a far start");
}

/* Coverage over 200 noisy data sets: an unscaled covariance right to a
 * few percent covers the truth with the 1-sigma interval 68.3 % of the
 * time (binomial sd 3.3 %).  The band [0.60, 0.77] fails a variance off
 * by a factor 2 either way (coverage 52 % or 84 %).  The same for the
 * propagated error of H_o; chi2/dof averages 1 (sd of the mean 0.017). */
static void test_coverage(void **state)
{
	enum { NSETS = 200 };
	struct hct_calib_point p[NPT];
	struct hct_calib_opts o = hct_calib_opts_default();
	int cover[3] = {0}, cover_ho = 0;
	double chi = 0;
	const double ho0 = true_ho(WR);
	(void)state;
	for (unsigned long seed = 1; seed <= NSETS; seed++) {
		struct hct_calib_fit f;
		struct hct_calib_optimum m;
		synth(p, TRUTH, WR, seed);
		assert_ok(hct_calib_fit(p, NPT, &o, &f, NULL));
		assert_ok(hct_calib_model_optimum(&f, &o, WR, &m));
		for (int j = 0; j < 3; j++)
			cover[j] += fabs(f.theta[j] - TRUTH[j]) <= f.err[j];
		cover_ho += fabs(m.ho - ho0) <= m.ho_err;
		chi += f.chi2_dof;
	}
	for (int j = 0; j < 3; j++) {
		const double c = cover[j] / (double)NSETS;
		print_message("coverage of parameter %d: %.3f\n", j, c);
		assert_true(c >= 0.60 && c <= 0.77);
	}
	print_message("coverage of H_o: %.3f\n", cover_ho / (double)NSETS);
	assert_true(cover_ho / (double)NSETS >= 0.60 && cover_ho / (double)NSETS <= 0.77);
	near_abs(chi / NSETS, 1.0, 0.06, "mean chi2/dof");
}

/* The factor s of the scaled errors, sqrt(max(1, chi2/dof)), to 1e-15
 * relative. */
static void check_scale(const struct hct_calib_fit *f)
{
	const double s = f->chi2_dof > 1 ? sqrt(f->chi2 / (double)f->dof) : 1;
	near_rel(f->err_scale, s, 1e-15, "the scale sqrt(max(1, chi2/dof))");
}

/* Errors too small by k = 6.37: the same estimates, chi2 times k^2, the
 * unscaled errors over k, and scaled errors that do not depend on k:
 * those of the correct errors times sqrt(their chi2/dof).  Errors too
 * large by 3.1 (chi2/dof about 0.1): scaled = unscaled.  A model defect
 * (noise-free data, every other flux 10 % high and the rest 10 % low: a
 * wiggle that no smooth model follows): chi2/dof >> 1 and the same
 * identities. */
static void test_scaled(void **state)
{
	const double k = 6.37;
	struct hct_calib_point p[NPT], q[NPT];
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_fit f, g;
	(void)state;
	synth(p, TRUTH, WR, 7);
	assert_ok(hct_calib_fit(p, NPT, &o, &f, NULL));
	memcpy(q, p, sizeof q);
	for (int i = 0; i < NPT; i++) {
		q[i].q_rbc_err /= k;
		q[i].h_r_err /= k;
		q[i].e_err /= k;
	}
	assert_ok(hct_calib_fit(q, NPT, &o, &g, NULL));
	assert_true(g.chi2_dof > 10);
	check_scale(&g);
	near_rel(g.chi2, k * k * f.chi2, 1e-6, "chi2 with errors over k");
	for (int j = 0; j < 3; j++) {
		near_rel(g.theta[j], f.theta[j], 1e-6, "the same estimate");
		near_rel(g.err[j], f.err[j] / k, 1e-5, "unscaled error over k");
		near_rel(g.err_scale * g.err[j], f.err[j] * sqrt(f.chi2_dof), 1e-5,
			 "scaled error independent of k");
	}

	/* errors too large: chi2/dof < 1 leaves them as they are */
	for (int i = 0; i < NPT; i++) {
		q[i].q_rbc_err = 3.1 * p[i].q_rbc_err;
		q[i].h_r_err = 3.1 * p[i].h_r_err;
		q[i].e_err = 3.1 * p[i].e_err;
	}
	assert_ok(hct_calib_fit(q, NPT, &o, &g, NULL));
	assert_true(g.chi2_dof < 0.5);
	assert_true(g.err_scale == 1);
	for (int j = 0; j < 3; j++)
		assert_true(g.err[j] > 0);
	check_scale(&g);

	/* the model's defect, H_m held (a held parameter has no scaled error) */
	synth(q, TRUTH, WR, 0);
	for (int i = 0; i < NPT; i++)
		q[i].q_rbc *= i % 2 ? 1.1 : 0.9;
	o.fixed[HCT_CALIB_HMAX] = true;
	o.start[HCT_CALIB_HMAX] = TRUTH[2];
	assert_ok(hct_calib_fit(q, NPT, &o, &g, NULL));
	print_message("chi2/dof of the defect: %.4g\n", g.chi2_dof);
	assert_true(g.chi2_dof > 5);
	check_scale(&g);

	/* all held: no error to scale */
	for (int j = 0; j < 3; j++)
		o.fixed[j] = true, o.start[j] = TRUTH[j];
	assert_ok(hct_calib_fit(q, NPT, &o, &g, NULL));
	assert_true(g.err_scale > 1);
	for (int j = 0; j < 3; j++)
		assert_true(g.err[j] == 0);

	/* the factor itself: no degree of freedom (which the fit refuses,
	 * see test_errors) or no chi2 leave the errors as they are */
	assert_true(hct_calib_err_scale(0, 0) == 1);
	assert_true(hct_calib_err_scale(3.7, 0) == 1);
	assert_true(hct_calib_err_scale(NAN, 4) == 1);
	assert_true(hct_calib_err_scale(3.7, 4) == 1);
	assert_true(hct_calib_err_scale(4, 4) == 1);
	near_rel(hct_calib_err_scale(100.0, 4), 5, 1e-15, "sqrt(100/4)");
}

static void test_fixed(void **state)
{
	struct hct_calib_point p[NPT];
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_fit f;
	(void)state;
	synth(p, TRUTH, WR, 3);
	o.fixed[HCT_CALIB_HMAX] = true;
	o.start[HCT_CALIB_HMAX] = 0.9137;
	assert_ok(hct_calib_fit(p, NPT, &o, &f, NULL));
	assert_true(f.theta[HCT_CALIB_HMAX] == 0.9137);
	assert_true(f.err[HCT_CALIB_HMAX] == 0 && f.corr[0][2] == 0 && f.corr[1][2] == 0);
	assert_true(f.corr[2][2] == 1 && f.cov[2][2] == 0);
	assert_int_equal(f.nfree, 2);
	assert_int_equal(f.dof, 3 * NPT - 2);
	/* the others still fit, and H_m held at 1 is admissible */
	o.start[HCT_CALIB_HMAX] = 1;
	assert_ok(hct_calib_fit(p, NPT, &o, &f, NULL));
	assert_true(f.theta[HCT_CALIB_HMAX] == 1);
	/* all held: chi2 of the given parameters */
	struct hct_calib_resid r[NPT];
	for (int j = 0; j < 3; j++) {
		o.fixed[j] = true;
		o.start[j] = TRUTH[j];
	}
	assert_ok(hct_calib_fit(p, NPT, &o, &f, r));
	assert_int_equal(f.nfree, 0);
	assert_int_equal(f.dof, 3 * NPT);
	double chi2 = 0;
	for (int i = 0; i < NPT; i++)
		chi2 += r[i].r_q * r[i].r_q + r[i].r_hr * r[i].r_hr + r[i].r_e * r[i].r_e;
	near_rel(f.chi2, chi2, 1e-12, "chi2 of the residuals");
	for (int j = 0; j < 3; j++)
		assert_true(f.theta[j] == TRUTH[j] && f.err[j] == 0);
}

/* Missing observables are left out: here e at every other point, H_r
 * everywhere but one; a point with none at all is skipped. */
static void test_missing(void **state)
{
	struct hct_calib_point p[NPT + 1];
	struct hct_calib_resid r[NPT + 1];
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_fit f;
	(void)state;
	synth(p, TRUTH, WR, 0);
	for (int i = 0; i < NPT; i += 2)
		p[i].e_err = NAN;
	for (int i = 1; i < NPT; i++)
		p[i].h_r = NAN;
	p[NPT] = (struct hct_calib_point){0.99, NAN, NAN, NAN, 0.1, 0.5, NAN, WR};
	assert_ok(hct_calib_fit(p, NPT + 1, &o, &f, r));
	assert_int_equal(f.nres, NPT + 1 + NPT / 2);
	assert_int_equal(f.npoints, NPT);
	assert_true(f.ht_max == p[NPT - 1].ht);
	assert_int_equal(r[0].used, HCT_CALIB_USE_Q | HCT_CALIB_USE_HR);
	assert_int_equal(r[1].used, HCT_CALIB_USE_Q | HCT_CALIB_USE_E);
	assert_int_equal(r[2].used, HCT_CALIB_USE_Q);
	assert_int_equal(r[NPT].used, 0);
	assert_true(r[2].r_e == 0 && r[2].r_hr == 0);
	for (int j = 0; j < 3; j++)
		near_rel(f.theta[j], TRUTH[j], 1e-6, "estimate from fewer observables");
}

/* Mixed widths, when allowed: one e0/R for both, each point at its own
 * width. */
static void test_mixed(void **state)
{
	struct hct_calib_point p[2 * NPT];
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_fit f;
	(void)state;
	synth(p, TRUTH, WR, 0);
	synth(p + NPT, TRUTH, 2 * WR, 0);
	assert_int_equal(hct_calib_fit(p, 2 * NPT, &o, &f, NULL), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "differs from W/R = 7.407"));
	assert_int_equal(f.bad_point, NPT);
	o.allow_mixed = true;
	assert_ok(hct_calib_fit(p, 2 * NPT, &o, &f, NULL));
	for (int j = 0; j < 3; j++)
		near_rel(f.theta[j], TRUTH[j], 1e-7, "estimate from two widths");
	struct hct_calib_optimum a, b;
	assert_ok(hct_calib_model_optimum(&f, &o, WR, &a));
	assert_ok(hct_calib_model_optimum(&f, &o, 2 * WR, &b));
	assert_true(a.ho > b.ho);   /* the narrower channel's optimum is higher */
}

/* e0 = 0 and H_m held: a homogeneous Krieger-Dougherty fluid, whose
 * optimum H_o = H_m/(1 + [eta] H_m) has the error |dH_o/d[eta]| sigma. */
static void test_optimum_closed_form(void **state)
{
	const double th[3] = {0, 2.385, 0.83};
	struct hct_calib_point p[NPT];
	struct hct_calib_opts o = hct_calib_opts_default();
	struct hct_calib_fit f;
	struct hct_calib_optimum m;
	(void)state;
	synth(p, th, WR, 11);
	for (int i = 0; i < NPT; i++)
		p[i].e = p[i].e_err = NAN;
	o.fixed[HCT_CALIB_E0] = o.fixed[HCT_CALIB_HMAX] = true;
	o.start[HCT_CALIB_E0] = 0;
	o.start[HCT_CALIB_HMAX] = 0.83;
	assert_ok(hct_calib_fit(p, NPT, &o, &f, NULL));
	assert_ok(hct_calib_model_optimum(&f, &o, WR, &m));
	const double k = f.theta[HCT_CALIB_INTRINSIC], hm = 0.83;
	near_rel(m.ho, hm / (1 + k * hm), 1e-10, "H_o of the homogeneous fluid");
	const double d = hm * hm / ((1 + k * hm) * (1 + k * hm));
	near_rel(m.grad[HCT_CALIB_INTRINSIC], -d, 1e-6, "dH_o/d[eta]");
	near_rel(m.ho_err, d * f.err[HCT_CALIB_INTRINSIC], 1e-6, "propagated error of H_o");
	assert_int_equal(m.edge, 0);
	/* the parameter set in um, and a bad step of the gradient */
	const struct hct_twofluid_params tp = hct_calib_params(&f, 2.7);
	assert_true(tp.geometry == HCT_GEOM_SLIT && tp.e0 == 0 && tp.hmax == 0.83);
	assert_true(tp.intrinsic == f.theta[HCT_CALIB_INTRINSIC]);
	o.ho_step = 0;
	assert_int_equal(hct_calib_model_optimum(&f, &o, WR, &m), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "the step of the gradient of H_o"));
	/* a width the layer does not fit in */
	struct hct_calib_fit g = f;
	g.theta[HCT_CALIB_E0] = 1;
	o = hct_calib_opts_default();
	assert_int_equal(hct_calib_model_optimum(&g, &o, 1.5, &m), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "the optimum of the fitted model at W/R = 1.5: "));
}

/* The data's optimum: three points of an exact parabola, symmetric about
 * its vertex h0 at spacing d with equal errors s, give h0 back with the
 * error s / (2 sqrt(2) d C) (C the parabola's curvature coefficient). */
static void test_data_optimum(void **state)
{
	const double h0 = 0.3417, d = 0.05, C = 2.3, s = 0.004;
	struct hct_calib_point p[7];
	struct hct_calib_data_optimum q;
	(void)state;
	for (int i = 0; i < 7; i++) {
		const double h = h0 + (i - 3) * d;
		p[i] = (struct hct_calib_point){h, 0.2 - C * (h - h0) * (h - h0), s, NAN, NAN, NAN,
						NAN, WR};
	}
	assert_ok(hct_calib_data_optimum(p + 2, 3, 2, &q));
	near_abs(q.ho, h0, 1e-12, "vertex of three points");
	near_rel(q.ho_err, s / (2 * sqrt(2.0) * d * C), 1e-9, "vertex error of three points");
	near_rel(q.q_max, 0.2, 1e-12, "value at the vertex");
	assert_int_equal(q.npts, 3);
	/* seven points, a window of two on each side: five used, still exact */
	assert_ok(hct_calib_data_optimum(p, 7, 2, &q));
	assert_int_equal(q.npts, 5);
	near_abs(q.ho, h0, 1e-12, "vertex of five points");
	near_abs(q.ht_lo, h0 - 2 * d, 1e-15, "window");
	/* a repeated H_t is one more point of the same group */
	struct hct_calib_point r[4] = {p[2], p[3], p[3], p[4]};
	assert_ok(hct_calib_data_optimum(r, 4, 1, &q));
	assert_int_equal(q.npts, 4);
	near_abs(q.ho, h0, 1e-12, "vertex with a point given twice (the same parabola)");
	near_rel(q.q_max, 0.2, 1e-12, "value at the vertex, a point given twice");
	/* the model's own curve: near its optimum, with a dense grid */
	struct hct_calib_point m[NPT];
	synth(m, TRUTH, WR, 0);
	assert_ok(hct_calib_data_optimum(m, NPT, 2, &q));
	near_abs(q.ho, true_ho(WR), 0.01, "quadratic optimum of the model's curve");

	/* refusals */
	assert_int_equal(hct_calib_data_optimum(p, 2, 2, &q), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "2 distinct H_t"));
	assert_int_equal(hct_calib_data_optimum(p, 3, 2, &q), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "at the largest H_t"));
	assert_int_equal(hct_calib_data_optimum(p + 4, 3, 2, &q), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "at the smallest H_t"));
	assert_int_equal(hct_calib_data_optimum(p, 7, 0, &q), HCT_EINVAL);
	/* an interior maximum whose quadratic peaks outside the window */
	struct hct_calib_point t[3] = {{0.1, 0.5, 1e-3, NAN, NAN, NAN, NAN, WR},
				       {0.2, 0.51, 1e-3, NAN, NAN, NAN, NAN, WR},
				       {0.3, 0.5, 1e-3, NAN, NAN, NAN, NAN, WR}};
	assert_ok(hct_calib_data_optimum(t, 3, 1, &q));
	/* the largest value at 0.2 but with a large error: the quadratic
	 * follows the precise points and peaks at 0.077, left of the window */
	struct hct_calib_point u[4] = {{0.1, 0.95, 1e-5, NAN, NAN, NAN, NAN, WR},
				       {0.2, 1.0, 1, NAN, NAN, NAN, NAN, WR},
				       {0.3, 0.5, 1e-5, NAN, NAN, NAN, NAN, WR},
				       {0.4, 0.0, 1e-5, NAN, NAN, NAN, NAN, WR}};
	assert_int_equal(hct_calib_data_optimum(u, 4, 2, &q), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "H_t = 0.077"));
	assert_non_null(strstr(hct_errmsg(), "outside its window [0.1, 0.4]"));
	/* and one that opens upwards */
	struct hct_calib_point v[4] = {{0.1, 0.95, 1e-5, NAN, NAN, NAN, NAN, WR},
				       {0.2, 1.0, 1, NAN, NAN, NAN, NAN, WR},
				       {0.3, 0.2, 1e-5, NAN, NAN, NAN, NAN, WR},
				       {0.4, 0.0, 1e-5, NAN, NAN, NAN, NAN, WR}};
	assert_int_equal(hct_calib_data_optimum(v, 4, 2, &q), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "has no maximum (curvature"));
}

/* Each refusal: status, message and the point named. */
static void expect(const struct hct_calib_point *p, size_t n, const struct hct_calib_opts *o,
		   int want, const char *msg, long bad)
{
	struct hct_calib_fit f;
	int st = hct_calib_fit(p, n, o, &f, NULL);
	if (st != want || !strstr(hct_errmsg(), msg) || f.bad_point != bad) {
		print_error("want %d '%s' at point %ld; got %d '%s' at point %ld\n", want, msg, bad,
			    st, hct_errmsg(), f.bad_point);
		fail();
	}
}

static void test_errors(void **state)
{
	struct hct_calib_point p[NPT], q[NPT];
	struct hct_calib_opts o = hct_calib_opts_default(), x;
	(void)state;
	synth(p, TRUTH, WR, 5);

	expect(p, 0, &o, HCT_EINVAL, "no points", -1);
	memcpy(q, p, sizeof q);
	q[4].ht = NAN;
	expect(q, NPT, &o, HCT_EINVAL, "H_t is not a number", 4);
	q[4].ht = 1;
	expect(q, NPT, &o, HCT_EINVAL, "H_t = 1 is outside [0, 1)", 4);
	memcpy(q, p, sizeof q);
	q[3].w_over_r = 0;
	expect(q, NPT, &o, HCT_EINVAL, "W/R = 0 must be", 3);
	memcpy(q, p, sizeof q);
	q[2].h_r_err = 0;
	expect(q, NPT, &o, HCT_EINVAL, "H_t = 0.15: the error of H_r is 0: it must be finite "
	       "and positive", 2);
	q[2].h_r_err = INFINITY;
	expect(q, NPT, &o, HCT_EINVAL, "the error of H_r is not finite", 2);
	memcpy(q, p, sizeof q);
	q[5].q_rbc = -INFINITY;
	expect(q, NPT, &o, HCT_EINVAL, "Q_RBC/Q_0 is negative infinity", 5);
	memcpy(q, p, sizeof q);
	for (int i = 0; i < NPT; i++)
		q[i].q_rbc = q[i].h_r = q[i].e = NAN;
	expect(q, NPT, &o, HCT_EINVAL, "no point has an observable", -1);

	/* too few points, one H_t, no degree of freedom */
	expect(p, 2, &o, HCT_EINVAL, "2 points for 3 free parameters", -1);
	memcpy(q, p, sizeof q);
	for (int i = 0; i < 5; i++)
		q[i].ht = 0.3;
	expect(q, 5, &o, HCT_EINVAL, "all 5 points are at H_t = 0.3", -1);
	memcpy(q, p, sizeof q);
	q[0].h_r = q[0].e = q[1].h_r = q[1].e = NAN;
	x = o;
	x.fixed[HCT_CALIB_HMAX] = true;
	x.start[HCT_CALIB_HMAX] = 1;
	expect(q, 2, &x, HCT_EINVAL, "2 observables for 2 free parameters", -1);

	/* starts and held values outside the region */
	x = o;
	x.fixed[HCT_CALIB_HMAX] = true;
	x.start[HCT_CALIB_HMAX] = 0.55;
	expect(p, NPT, &x, HCT_EDOMAIN, "held hmax = 0.55 <= H_t = 0.6", NPT - 1);
	x.start[HCT_CALIB_HMAX] = 1.2;
	expect(p, NPT, &x, HCT_EINVAL, "held hmax = 1.2 must be <= 1", -1);
	x.start[HCT_CALIB_HMAX] = NAN;
	expect(p, NPT, &x, HCT_EINVAL, "held hmax needs a finite value", -1);
	x = o;
	x.start[HCT_CALIB_HMAX] = 1;
	expect(p, NPT, &x, HCT_EINVAL, "start hmax = 1 must be < 1 (hold it to use 1)", -1);
	x = o;
	x.start[HCT_CALIB_E0] = WR / 2;
	expect(p, NPT, &x, HCT_EDOMAIN, "start e0/R = 3.7035 >= W/(2R) = 3.7035", -1);
	x.start[HCT_CALIB_E0] = 0;
	expect(p, NPT, &x, HCT_EINVAL, "start e0/R = 0 must be > 0", -1);
	x = o;
	x.start[HCT_CALIB_INTRINSIC] = -1;
	expect(p, NPT, &x, HCT_EINVAL, "start intrinsic = -1 must be > 0", -1);
	x.start[HCT_CALIB_INTRINSIC] = INFINITY;
	expect(p, NPT, &x, HCT_EINVAL, "the start of intrinsic is positive infinity", -1);

	/* a fit that does not converge */
	x = o;
	x.maxiter = 1;
	x.start[HCT_CALIB_INTRINSIC] = 8;
	expect(p, NPT, &x, HCT_ENOCONV, "did not converge within 1 iterations", -1);
	x.maxiter = 0;
	expect(p, NPT, &x, HCT_EINVAL, "fit options", -1);
	x = o;
	x.xtol = 0;
	expect(p, NPT, &x, HCT_EINVAL, "fit options", -1);

	/* a parameter the data do not see: only e, which has no [eta] */
	memcpy(q, p, sizeof q);
	for (int i = 0; i < NPT; i++)
		q[i].q_rbc = q[i].h_r = NAN;
	expect(q, NPT, &o, HCT_EINVAL, "the data do not determine intrinsic: the residuals do "
	       "not depend on it at intrinsic = 2.5", -1);
	/* e0 and H_m from e alone are determined, [eta] held */
	x = o;
	x.fixed[HCT_CALIB_INTRINSIC] = true;
	x.start[HCT_CALIB_INTRINSIC] = 2.5;
	struct hct_calib_fit f;
	assert_ok(hct_calib_fit(q, NPT, &x, &f, NULL));
	/* two parameters that enter only together: H_t = 0 points see no
	 * H_m in e and no [eta] in anything */
	memcpy(q, p, sizeof q);
	for (int i = 0; i < NPT; i++) {
		q[i].ht = 0;
		q[i].q_rbc = q[i].h_r = NAN;
	}
	q[1].ht = 1e-300;
	x = o;
	x.fixed[HCT_CALIB_INTRINSIC] = true;
	x.start[HCT_CALIB_INTRINSIC] = 2.5;
	expect(q, NPT, &x, HCT_EINVAL, "the data do not determine", -1);

	/* a plug core: a thick layer and a large [eta] make the core's
	 * viscosity 1e9 and more, so that [eta] barely enters (the R = 8-16
	 * limit of the Ca 90 study, e0/R 3.17, [eta] 22.9, H_m 0.938) */
	const double plug[3] = {3.17, 22.9, 0.938};
	synth(q, plug, 7.44, 0);
	x = o;
	memcpy(x.start, plug, sizeof plug);
	expect(q, NPT, &x, HCT_EINVAL, "the data do not determine intrinsic: its standard error",
	       -1);
	/* with [eta] held, e0 and H_m are recovered */
	x.fixed[HCT_CALIB_INTRINSIC] = true;
	assert_ok(hct_calib_fit(q, NPT, &x, &f, NULL));
	near_rel(f.theta[HCT_CALIB_E0], plug[0], 1e-6, "plug core: e0");
	near_rel(f.theta[HCT_CALIB_HMAX], plug[2], 1e-6, "plug core: H_m");
	assert_true(f.err[HCT_CALIB_E0] < HCT_CALIB_UNDETERMINED * plug[0]);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_noise_free),
		cmocka_unit_test(test_recover),
		cmocka_unit_test(test_coverage),
		cmocka_unit_test(test_scaled),
		cmocka_unit_test(test_fixed),
		cmocka_unit_test(test_missing),
		cmocka_unit_test(test_mixed),
		cmocka_unit_test(test_optimum_closed_form),
		cmocka_unit_test(test_data_optimum),
		cmocka_unit_test(test_errors),
	};
	return cmocka_run_group_tests_name("calibrate", tests, NULL, NULL);
}
