/* test_series.c — the error of the mean of a correlated series against
 * AR(1) processes, whose variance of the mean is known in closed form;
 * warm-up detection, ratios against independent replicas, the stopping
 * rule (stationary series stop, drifting ones do not, a settled
 * deterministic one stops on its spread, none stops on fewer than 1024
 * samples) and every refusal. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/series.h"
#include "core/status.h"
#include "../testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double MU = 2.385;

/* n samples of the stationary AR(1) process x_t = MU + phi (x_{t-1} - MU)
 * + e_t, e_t ~ N(0, 1), started from its stationary law. */
static void ar1(struct hct_series *s, gsl_rng *rng, double phi, size_t n)
{
	double y = gsl_ran_gaussian_ziggurat(rng, 1.0 / sqrt(1.0 - phi * phi));
	for (size_t i = 0; i < n; i++) {
		assert_ok(hct_series_push(s, MU + y));
		y = phi * y + gsl_ran_gaussian_ziggurat(rng, 1.0);
	}
}

/* The exact standard deviation of the mean of n samples of ar1(). */
static double ar1_err(double phi, size_t n)
{
	double var = 1.0 / (1.0 - phi * phi), nn = (double)n;
	double g = (1.0 + phi) / (1.0 - phi) -
		   2.0 * phi * (1.0 - pow(phi, nn)) / (nn * (1.0 - phi) * (1.0 - phi));
	return sqrt(var * g / nn);
}

static struct hct_series *new_series(size_t cap)
{
	struct hct_series *s;
	assert_ok(hct_series_alloc(&s, cap));
	return s;
}

/* A long series of each phi: the error agrees with the exact one within
 * 2.5 of its own stated uncertainties, for both plateau rules, and the
 * autocorrelation time with (1 + phi) / (2 (1 - phi)). */
static void test_ar1_exact(void **state)
{
	(void)state;
	static const double phis[] = {0.0, 0.5, 0.9, 0.99};
	const size_t n = 1u << 17;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	struct hct_series *s = new_series(n);
	for (int rule = 0; rule < 2; rule++)
		for (size_t p = 0; p < sizeof phis / sizeof *phis; p++) {
			const double phi = phis[p];
			gsl_rng_set(rng, 1234 + p);
			hct_series_clear(s);
			ar1(s, rng, phi, n);
			struct hct_series_opts o = hct_series_opts_default();
			o.detect_warmup = false; /* stationary from the start */
			o.plateau = rule ? HCT_SERIES_FP : HCT_SERIES_JONSSON;
			struct hct_series_result r;
			assert_ok(hct_series_analyse(s, &o, &r));
			char what[80];
			snprintf(what, sizeof what, "phi = %g, rule %d: err", phi, rule);
			assert_int_equal(r.flags, 0);
			assert_true(r.blocks >= o.min_blocks);
			assert_int_equal(r.used, n);
			near_abs(r.err, ar1_err(phi, n), 2.5 * r.err_err, what);
			near_abs(r.mean, MU, 3.0 * r.err, what);
			snprintf(what, sizeof what, "phi = %g, rule %d: tau_int", phi, rule);
			near_rel(r.tau_int, 0.5 * (1.0 + phi) / (1.0 - phi), 5.0 * r.err_err / r.err, what);
		}
	hct_series_free(s);
	gsl_rng_free(rng);
}

/* Over 200 seeds, mean +- err covers MU about 68 % of the time: within
 * [0.585, 0.785], three binomial standard deviations, for both plateau
 * rules (the results not flagged); the average of err / exact is 1
 * within 6 %.  The naive error
 * (level 0, as if the samples were independent) must fail that band for
 * phi = 0.5 and 0.9, so the band does tell a wrong estimator; and the
 * plateau level without the 1/b extrapolation is low by more than 10 %
 * at phi = 0.99, the bias the extrapolation is there to remove. */
static void test_ar1_coverage(void **state)
{
	(void)state;
	static const double phis[] = {0.0, 0.5, 0.9, 0.99};
	static const size_t lens[] = {1u << 12, 1u << 13, 1u << 14, 1u << 15};
	static const char *const names[] = {"Jonsson", "FP", "Jonsson, plain"};
	enum { NEST = 3 };
	const int seeds = 200, lo = 117, hi = 157;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	struct hct_series *s = new_series(1u << 15);
	struct hct_series_opts o[NEST];
	for (int e = 0; e < NEST; e++)
		o[e] = hct_series_opts_default();
	o[1].plateau = HCT_SERIES_FP;
	o[2].extrapolate = false;
	for (size_t p = 0; p < sizeof phis / sizeof *phis; p++) {
		int cover[NEST] = {0}, failed[NEST] = {0}, naive = 0, nnaive = 0;
		double ratio[NEST] = {0};
		for (int k = 0; k < seeds; k++) {
			gsl_rng_set(rng, 1000 * (p + 1) + (unsigned long)k);
			hct_series_clear(s);
			ar1(s, rng, phis[p], lens[p]);
			for (int e = 0; e < NEST; e++) {
				struct hct_series_result r;
				int st = hct_series_analyse(s, &o[e], &r);
				assert_true(st == HCT_OK || st == HCT_ENOCONV);
				assert_true(isfinite(r.mean) && isfinite(r.err));
				if (st != HCT_OK || r.flags) {
					failed[e]++;
					continue;
				}
				cover[e] += fabs(r.mean - MU) <= r.err;
				ratio[e] += r.err / ar1_err(phis[p], r.used);
				if (e == 0) {
					struct hct_series_level lv[HCT_SERIES_MAXLEVEL];
					size_t nlv;
					assert_ok(hct_series_levels(s, r.warmup, lv, &nlv));
					naive += fabs(r.mean - MU) <= lv[0].err;
					nnaive++;
				}
			}
		}
		for (int e = 0; e < NEST; e++) {
			const int ok = seeds - failed[e];
			ratio[e] /= ok;
			print_message("phi = %g, %s: %d/%d covered, %d flagged, mean err/exact %.3f\n",
				      phis[p], names[e], cover[e], ok, failed[e], ratio[e]);
			/* FP's agreement comes late on slow series, leaving the
			 * extrapolation too few blocks: flagged, not wrong */
			assert_true(failed[e] <= (e == 1 ? seeds / 4 : seeds / 20));
			if (e < 2) {
				assert_true(cover[e] >= lo * ok / seeds && cover[e] <= hi * ok / seeds);
				near_abs(ratio[e], 1.0, 0.06, "mean of err / exact err");
			}
		}
		print_message("phi = %g, naive: %d/%d covered\n", phis[p], naive, nnaive);
		if (phis[p] >= 0.5)
			assert_true(naive < lo * nnaive / seeds);
		if (phis[p] >= 0.99)
			assert_true(ratio[2] < 0.9);
	}
	hct_series_free(s);
	gsl_rng_free(rng);
}

/* An exponential transient of 20 standard deviations over AR(1) noise:
 * the warm-up found removes it (the mean is MU within 3 errors, over 20
 * seeds, and their average error-scaled bias within 3 of its scatter)
 * and is neither too short (what is left of the transient in the mean
 * is below the error) nor absurd (at most 10 transient times, 1/10 of
 * the series). */
static void test_transient(void **state)
{
	(void)state;
	const size_t n = 1u << 15;
	const double T = 300.0, phi = 0.9, A = 20.0 / sqrt(1.0 - phi * phi);
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	struct hct_series *s = new_series(0);
	struct hct_series_opts o = hct_series_opts_default();
	size_t wmin = n, wmax = 0;
	double zsum = 0.0;
	for (int k = 0; k < 20; k++) {
		gsl_rng_set(rng, 77 + (unsigned long)k);
		hct_series_clear(s);
		double y = 0.0;
		for (size_t i = 0; i < n; i++) {
			assert_ok(hct_series_push(s, MU + A * exp(-(double)i / T) + y));
			y = phi * y + gsl_ran_gaussian_ziggurat(rng, 1.0);
		}
		struct hct_series_result r;
		assert_ok(hct_series_analyse(s, &o, &r));
		assert_int_equal(r.flags, 0);
		assert_int_equal(r.warmup % o.batch, 0);
		near_abs(r.mean, MU, 3.0 * r.err, "mean after the warm-up");
		/* what is left of the transient, averaged over the samples kept */
		double left = A * T * exp(-(double)r.warmup / T) / (double)r.used;
		assert_true(left <= r.err);
		zsum += (r.mean - MU) / r.err;
		assert_true(r.warmup <= 10.0 * T);
		wmin = r.warmup < wmin ? r.warmup : wmin;
		wmax = r.warmup > wmax ? r.warmup : wmax;
	}
	print_message("warm-up %zu..%zu samples (transient time %g), mean (mean - MU) / err %.3f\n",
		      wmin, wmax, T, zsum / 20);
	/* unbiased: 20 means within errors scatter by 1/sqrt(20) about 0 */
	assert_true(fabs(zsum / 20) <= 3.0 / sqrt(20.0));
	hct_series_free(s);
	gsl_rng_free(rng);
}

/* A series that never settles (a drift) is not yet stationary: status,
 * flag, message, the second half as fallback with a conservative error;
 * the stopping rule says no (at rel_tol = 0.5: its samples span 4.6, less
 * than 1.0 times its mean of 5.4, which the spread test would accept). */
static void test_drift(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(rng, 5);
	struct hct_series *s = new_series(0);
	for (size_t i = 0; i < 4000; i++)
		assert_ok(hct_series_push(s, MU + 1e-3 * (double)i + gsl_ran_gaussian(rng, 0.1)));
	struct hct_series_opts o = hct_series_opts_default();
	struct hct_series_result r;
	size_t w = 1;
	assert_int_equal(hct_series_warmup(s, &o, &w), HCT_ENOCONV);
	assert_int_equal(w, 2000);
	hct_error_clear();
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_ENOCONV);
	assert_non_null(strstr(hct_errmsg(), "not yet stationary"));
	assert_true(r.flags & HCT_SERIES_TRANSIENT);
	assert_int_equal(r.warmup, 2000);
	assert_int_equal(r.used, 2000);
	assert_true(isfinite(r.mean) && isfinite(r.err) && r.err > 0);
	struct hct_series_level lv[HCT_SERIES_MAXLEVEL];
	size_t nlv;
	assert_ok(hct_series_levels(s, 2000, lv, &nlv));
	for (size_t k = 0; k < nlv; k++)
		if (lv[k].blocks >= 4)
			assert_true(r.err >= lv[k].err + lv[k].err_err);
	bool stop = true;
	assert_ok(hct_series_stop(s, &o, 0.5, 2, &stop, &r));
	assert_false(stop);
	hct_series_free(s);
	gsl_rng_free(rng);
}

/* Constant series: no warm-up, exact mean, zero error, no NaN (also for
 * a mean of 0); a step from one constant to another: the warm-up is the
 * step's batch. */
static void test_constant(void **state)
{
	(void)state;
	struct hct_series *s = new_series(3);
	struct hct_series_opts o = hct_series_opts_default();
	struct hct_series_result r;
	bool stop = false;
	const double values[] = {MU, 0.0, -1e-300};
	for (size_t v = 0; v < 3; v++) {
		hct_series_clear(s);
		for (int i = 0; i < HCT_SERIES_STOP_MIN; i++)
			assert_ok(hct_series_push(s, values[v]));
		for (int rule = 0; rule < 2; rule++) {
			o.plateau = rule ? HCT_SERIES_FP : HCT_SERIES_JONSSON;
			assert_ok(hct_series_analyse(s, &o, &r));
			assert_true(r.mean == values[v]);
			assert_true(r.err == 0.0 && r.err_err == 0.0);
			assert_int_equal(r.warmup, 0);
			assert_int_equal(r.flags, 0);
			assert_true(r.blocks >= o.min_blocks);
			assert_true(r.tau_int == 0.5);
			assert_ok(hct_series_stop(s, &o, 1e-6, 16, &stop, NULL));
			assert_true(stop);
		}
	}
	hct_series_clear(s);
	for (int i = 0; i < 1000; i++)
		assert_ok(hct_series_push(s, i < 333 ? 7.25 : MU));
	o = hct_series_opts_default();
	assert_ok(hct_series_analyse(s, &o, &r));
	assert_int_equal(r.warmup, 335);
	assert_true(r.mean == MU && r.err == 0.0);
	hct_series_free(s);
}

/* Too short: HCT_ENOCONV naming the lengths, a flagged finite fallback,
 * and the stopping rule says no without an error. */
static void test_short(void **state)
{
	(void)state;
	struct hct_series *s = new_series(0);
	struct hct_series_opts o = hct_series_opts_default();
	struct hct_series_result r;
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_ENOCONV);
	assert_true(r.flags & HCT_SERIES_SHORT);
	assert_true(r.mean == 0.0 && r.err == 0.0 && r.n == 0);
	assert_ok(hct_series_push(s, MU));
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_ENOCONV);
	assert_true(r.mean == MU && r.err == MU && r.blocks == 1);
	static const double x[] = {1.0, 3.0, 2.0, 5.0, 4.0, 4.5, 3.5, 2.5, 1.5, 3.0};
	assert_ok(hct_series_append(s, x, 10));
	assert_int_equal(hct_series_len(s), 11);
	hct_error_clear();
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_ENOCONV);
	assert_string_equal(hct_errmsg(), "the series is too short: 11 samples, at least 32 needed");
	assert_true(r.flags & HCT_SERIES_SHORT);
	assert_int_equal(r.used, 11);
	assert_true(isfinite(r.err) && r.err > 0);
	struct hct_series_level lv[HCT_SERIES_MAXLEVEL];
	size_t nlv;
	assert_ok(hct_series_levels(s, 0, lv, &nlv));
	assert_true(r.err >= lv[0].err + lv[0].err_err);
	bool stop = true;
	assert_ok(hct_series_stop(s, &o, 10.0, 2, &stop, &r));
	assert_false(stop);
	size_t w = 9;
	assert_int_equal(hct_series_warmup(s, &o, &w), HCT_ENOCONV);
	assert_int_equal(w, 0);
	hct_series_free(s);
}

/* Growth from no room keeps every sample; clear keeps the memory. */
static void test_growth(void **state)
{
	(void)state;
	struct hct_series *s = new_series(0);
	for (int i = 0; i < 100000; i++)
		assert_ok(hct_series_push(s, 0.5 * i));
	assert_int_equal(hct_series_len(s), 100000);
	const double *d = hct_series_data(s);
	for (int i = 0; i < 100000; i++)
		assert_true(d[i] == 0.5 * i);
	hct_series_clear(s);
	assert_int_equal(hct_series_len(s), 0);
	assert_ok(hct_series_push(s, 2.5));
	assert_true(hct_series_data(s) == d && d[0] == 2.5);
	hct_series_free(s);
	hct_series_free(NULL);
}

/* The levels of 1, 2, 3, 4 by hand, and their refusals. */
static void test_levels(void **state)
{
	(void)state;
	struct hct_series *s = new_series(1);
	static const double x[] = {1.0, 2.0, 3.0, 4.0, 9.0};
	assert_ok(hct_series_append(s, x, 5));
	struct hct_series_level lv[HCT_SERIES_MAXLEVEL];
	size_t nlv = 7;
	assert_ok(hct_series_levels(s, 0, lv, &nlv));
	assert_int_equal(nlv, 2);
	assert_ok(hct_series_levels(s, 1, lv, &nlv));
	assert_int_equal(nlv, 2);
	/* 2, 3, 4, 9: mean 4.5, variance 7.25, lag-1 (3.75 + 0.75 - 2.25) / 4 */
	assert_close(lv[0].err, sqrt(7.25 / 3.0), 1e-15);
	assert_close(lv[0].err_err, sqrt(7.25 / 3.0) / sqrt(6.0), 1e-15);
	assert_close(lv[0].rho1, 2.25 / 4.0 / 7.25, 1e-15);
	/* 2.5, 6.5 */
	assert_int_equal(lv[1].block_size, 2);
	assert_int_equal(lv[1].blocks, 2);
	assert_close(lv[1].err, 2.0, 1e-15);
	assert_close(lv[1].rho1, -0.5, 1e-15);
	assert_int_equal(hct_series_levels(s, 4, lv, &nlv), HCT_EINVAL);
	assert_int_equal(nlv, 0);
	assert_string_equal(hct_errmsg(), "blocking needs at least 2 samples, the series has 1 "
			    "after the first 4");
	assert_int_equal(hct_series_levels(s, 6, lv, &nlv), HCT_EINVAL);
	hct_series_free(s);
}

/* NaN and infinities are refused with a message, the series unchanged;
 * samples whose spread or sum overflows give HCT_EDOMAIN, not a NaN. */
static void test_refused(void **state)
{
	(void)state;
	struct hct_series *s = new_series(2);
	assert_ok(hct_series_push(s, 1.0));
	assert_int_equal(hct_series_push(s, NAN), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "series: sample 1 is not a number: only finite values "
			    "are kept");
	assert_int_equal(hct_series_push(s, -INFINITY), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "negative infinity"));
	assert_int_equal(hct_series_len(s), 1);
	const double x[] = {2.0, 3.0, INFINITY, 4.0};
	assert_int_equal(hct_series_append(s, x, 4), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "series: sample 3 is positive infinity: only finite "
			    "values are kept");
	assert_int_equal(hct_series_len(s), 1);
	assert_ok(hct_series_append(s, x, 2));
	assert_int_equal(hct_series_len(s), 3);
	assert_true(hct_series_data(s)[2] == 3.0);
	/* lengths no memory holds fail before x is read */
	assert_int_equal(hct_series_append(s, x, SIZE_MAX), HCT_ENOMEM);
	assert_non_null(strstr(hct_errmsg(), "out of memory for a series"));
	assert_int_equal(hct_series_append(s, x, SIZE_MAX / 4), HCT_ENOMEM);
	assert_int_equal(hct_series_len(s), 3);
	assert_ok(hct_series_append(s, NULL, 0));
	assert_int_equal(hct_series_len(s), 3);

	struct hct_series_opts o = hct_series_opts_default();
	o.detect_warmup = false;
	struct hct_series_result r;
	hct_series_clear(s);
	for (int i = 0; i < 64; i++)
		assert_ok(hct_series_push(s, i % 2 ? 1.5e308 : -1.5e308));
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "overflows a double"));
	assert_string_equal(hct_errmsg(), "the sum of the samples overflows a double");
	hct_series_clear(s);
	for (int i = 0; i < 64; i++)
		assert_ok(hct_series_push(s, 1.5e308 + 1e292 * (i % 2)));
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "the spread of the samples overflows a double "
			    "(blocks of 1)");
	/* large but harmless: summed about the first sample, halved apart */
	hct_series_clear(s);
	for (int i = 0; i < 64; i++)
		assert_ok(hct_series_push(s, 1.5e308));
	assert_ok(hct_series_analyse(s, &o, &r));
	assert_true(r.mean == 1.5e308 && r.err == 0.0);
	hct_series_free(s);
}

/* Bad options, tolerances and block counts are refused naming them. */
static void test_options(void **state)
{
	(void)state;
	struct hct_series *s = new_series(0);
	for (int i = 0; i < 100; i++)
		assert_ok(hct_series_push(s, (double)(i % 3)));
	struct hct_series_result r;
	struct hct_series_opts o = hct_series_opts_default();
	assert_ok(hct_series_opts_check(&o));
	o.batch = 0;
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "batch = 0"));
	o = hct_series_opts_default();
	o.min_blocks = 1;
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "min_blocks = 1"));
	o = hct_series_opts_default();
	o.plateau = (enum hct_series_plateau)7;
	assert_int_equal(hct_series_analyse(s, &o, &r), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "plateau rule 7"));
	static const double alphas[] = {0.0, 0.6, NAN, -1.0};
	for (int i = 0; i < 4; i++) {
		o = hct_series_opts_default();
		o.alpha = alphas[i];
		assert_int_equal(hct_series_analyse(s, &o, &r), HCT_EINVAL);
		assert_non_null(strstr(hct_errmsg(), "alpha"));
		assert_null(strstr(hct_errmsg(), "nan"));
		size_t w;
		assert_int_equal(hct_series_warmup(s, &o, &w), HCT_EINVAL);
		assert_int_equal(hct_series_ratio(s, s, &o, &r), HCT_EINVAL);
	}
	o = hct_series_opts_default();
	bool stop = true;
	static const double tols[] = {0.0, -0.1, NAN, INFINITY};
	for (int i = 0; i < 4; i++) {
		assert_int_equal(hct_series_stop(s, &o, tols[i], 8, &stop, &r), HCT_EINVAL);
		assert_false(stop);
		assert_non_null(strstr(hct_errmsg(), "relative tolerance"));
		assert_null(strstr(hct_errmsg(), "nan"));
	}
	assert_int_equal(hct_series_stop(s, &o, 0.1, 1, &stop, &r), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "min_blocks = 1"));
	hct_series_free(s);
}

/* A series too short to decorrelate (phi = 0.99, 512 samples, no
 * warm-up): flagged, its error at least every level's estimate plus its
 * uncertainty, its spread that of its samples, and the stopping rule
 * refuses it whatever the tolerance (fewer than HCT_SERIES_STOP_MIN
 * samples). */
static void test_fewblocks(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(rng, 99);
	struct hct_series *s = new_series(0);
	ar1(s, rng, 0.99, 512);
	struct hct_series_opts o = hct_series_opts_default();
	o.detect_warmup = false;
	struct hct_series_level lv[HCT_SERIES_MAXLEVEL];
	size_t nlv;
	assert_ok(hct_series_levels(s, 0, lv, &nlv));
	for (int rule = 0; rule < 2; rule++) {
		o.plateau = rule ? HCT_SERIES_FP : HCT_SERIES_JONSSON;
		struct hct_series_result r;
		assert_ok(hct_series_analyse(s, &o, &r));
		assert_true(r.flags & HCT_SERIES_FEWBLOCKS);
		for (size_t k = 0; k < nlv; k++)
			if (lv[k].blocks >= 4)
				assert_true(r.err >= lv[k].err + lv[k].err_err);
		double lo = INFINITY, hi = -INFINITY;
		for (size_t i = 0; i < 512; i++) {
			lo = fmin(lo, hct_series_data(s)[i]);
			hi = fmax(hi, hct_series_data(s)[i]);
		}
		assert_true(r.spread == hi - lo);
		assert_false(hct_series_precise(&r, 1e3, 2));
		bool stop = true;
		assert_ok(hct_series_stop(s, &o, 1e3, 2, &stop, NULL));
		assert_false(stop);
	}
	hct_series_free(s);
	gsl_rng_free(rng);
}

/* The ratio of two correlated AR(1) series, x = 2.385 + a and
 * y = 5.1 + 0.6 a + b: the error by the linearised series against the
 * spread of the ratio over 300 independent replicas (within 12 %, the
 * replicas' own scatter being 4 %).  Treating x and y as independent
 * (their relative errors added in quadrature) must miss, so the check
 * tells a wrong estimator. */
static void test_ratio(void **state)
{
	(void)state;
	const size_t n = 4096;
	const int reps = 300;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(rng, 2024);
	struct hct_series *x = new_series(n), *y = new_series(n);
	struct hct_series_opts o = hct_series_opts_default();
	double sum = 0.0, sum2 = 0.0, err2 = 0.0, wrong2 = 0.0;
	int counted = 0;
	for (int k = 0; k < reps; k++) {
		hct_series_clear(x);
		hct_series_clear(y);
		double a = gsl_ran_gaussian(rng, 1.0 / 0.6), b = gsl_ran_gaussian(rng, 1.0 / 0.866);
		for (size_t i = 0; i < n; i++) {
			assert_ok(hct_series_push(x, MU + a));
			assert_ok(hct_series_push(y, 5.1 + 0.6 * a + b));
			a = 0.8 * a + gsl_ran_gaussian_ziggurat(rng, 1.0);
			b = 0.5 * b + gsl_ran_gaussian_ziggurat(rng, 1.0);
		}
		struct hct_series_result r, rx, ry;
		int st = hct_series_ratio(x, y, &o, &r);
		assert_true(st == HCT_OK || st == HCT_ENOCONV);
		if (st != HCT_OK || r.flags)
			continue;
		counted++;
		sum += r.mean;
		sum2 += r.mean * r.mean;
		err2 += r.err * r.err;
		assert_ok(hct_series_analyse(x, &o, &rx));
		assert_ok(hct_series_analyse(y, &o, &ry));
		double w2 = r.mean * r.mean * (rx.err * rx.err / (rx.mean * rx.mean) +
					       ry.err * ry.err / (ry.mean * ry.mean));
		wrong2 += w2;
	}
	assert_true(counted >= reps * 19 / 20);
	double m = sum / counted, sd = sqrt((sum2 / counted - m * m) * counted / (counted - 1));
	double est = sqrt(err2 / counted), wrong = sqrt(wrong2 / counted);
	print_message("ratio %.6f: replicas' sd %.4g, estimated %.4g, ignoring the correlation "
		      "%.4g (%d replicas)\n", m, sd, est, wrong, counted);
	near_rel(est, sd, 0.12, "ratio error against the replicas");
	assert_true(fabs(wrong - sd) > 0.25 * sd);
	hct_series_free(x);
	hct_series_free(y);
	gsl_rng_free(rng);
}

/* Refusals of the ratio: lengths that differ, a denominator of mean 0;
 * a ratio of a series with itself is exactly 1 with zero error. */
static void test_ratio_refused(void **state)
{
	(void)state;
	struct hct_series *x = new_series(0), *y = new_series(0);
	struct hct_series_opts o = hct_series_opts_default();
	struct hct_series_result r;
	for (int i = 0; i < 100; i++) {
		assert_ok(hct_series_push(x, 1.0 + 0.01 * (i % 7)));
		assert_ok(hct_series_push(y, 0.0));
	}
	assert_ok(hct_series_push(y, 0.0));
	assert_int_equal(hct_series_ratio(x, y, &o, &r), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "a ratio needs series sampled together: the numerator "
			    "has 100 samples, the denominator 101");
	assert_ok(hct_series_push(x, 1.0));
	assert_int_equal(hct_series_ratio(x, y, &o, &r), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "the denominator's mean is 0: its ratio is not defined");
	assert_ok(hct_series_ratio(x, x, &o, &r));
	assert_true(r.mean == 1.0 && r.err == 0.0);
	/* a denominator that drifts: not yet stationary, said of it */
	hct_series_clear(x);
	hct_series_clear(y);
	for (int i = 0; i < 1000; i++) {
		assert_ok(hct_series_push(x, 1.0 + 0.01 * (i % 7)));
		assert_ok(hct_series_push(y, 1.0 + 0.001 * i + 0.01 * (i % 3)));
	}
	assert_int_equal(hct_series_ratio(x, y, &o, &r), HCT_ENOCONV);
	assert_non_null(strstr(hct_errmsg(), "the denominator: the series is not yet stationary"));
	assert_true(r.flags & HCT_SERIES_TRANSIENT);
	assert_int_equal(r.warmup, 500);
	assert_true(isfinite(r.mean) && isfinite(r.err) && r.err > 0);
	/* too short: the numerator's status and a fallback */
	hct_series_clear(x);
	hct_series_clear(y);
	assert_ok(hct_series_push(x, 2.0));
	assert_ok(hct_series_push(y, 4.0));
	assert_int_equal(hct_series_ratio(x, y, &o, &r), HCT_ENOCONV);
	assert_non_null(strstr(hct_errmsg(), "the numerator: the series is too short"));
	assert_true(r.mean == 0.5 && (r.flags & HCT_SERIES_SHORT));
	hct_series_free(x);
	hct_series_free(y);
}

/* The stopping rule on a growing AR(1) series: it stops once the error
 * is below 1 % of the mean on at least 16 blocks, and the series is then
 * long enough for that to be true of the exact error too. */
static void test_stop(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(rng, 31);
	struct hct_series *s = new_series(0);
	struct hct_series_opts o = hct_series_opts_default();
	const double phi = 0.9, tol = 0.01;
	double y = 0.0;
	bool stop = false;
	struct hct_series_result r;
	size_t checks = 0;
	while (!stop && hct_series_len(s) < (1u << 20)) {
		for (int i = 0; i < 1000; i++) {
			assert_ok(hct_series_push(s, MU + y));
			y = phi * y + gsl_ran_gaussian_ziggurat(rng, 1.0);
		}
		assert_ok(hct_series_stop(s, &o, tol, 16, &stop, &r));
		checks++;
	}
	assert_true(stop);
	assert_true(r.err <= tol * fabs(r.mean) && r.blocks >= 16 && r.flags == 0);
	/* exact error at the stop: within 30 % of the tolerance */
	double exact = ar1_err(phi, r.used);
	print_message("stopped after %zu samples (%zu checks): err %.4g, exact %.4g, limit %.4g\n",
		      hct_series_len(s), checks, r.err, exact, tol * MU);
	assert_true(exact <= 1.3 * tol * MU);
	assert_true(hct_series_precise(&r, tol, 16));
	assert_false(hct_series_precise(&r, tol, r.blocks + 1));
	assert_false(hct_series_precise(&r, 0.5 * r.err / fabs(r.mean), 16));
	hct_series_free(s);
	gsl_rng_free(rng);
}

/* The stopping rule on the two kinds of series a run can give, tested
 * every 1024 samples (HCT_SERIES_STOP_MIN, the fewest it stops on).
 * - A slowly settling deterministic observable, like the flux of one
 *   cell on the centreline with the 4-point kernel: an exponential
 *   approach of relative size 2e-4 (time constant 300 samples) and an
 *   oscillation of 1e-5 with a period of 31 samples (the cell crossing
 *   the lattice).  MSER sees the drift and blocking finds no
 *   uncorrelated level, so the statistical test never passes; its
 *   samples all lie within 2.2e-4 of each other, and at rel_tol = 1e-2
 *   it stops at the first test, 1024 samples (flagged, but the mean is known to far
 *   better than the tolerance); at rel_tol = 1e-4, below its spread, it
 *   never stops.
 * - A drifting noisy series, x = MU (1 + 2e-5 i) + AR(1) noise
 *   (phi = 0.5, 0.2 % of MU): by 1024 samples the trend has moved 2 % of
 *   the mean, twice rel_tol = 1e-2, while the noise alone would give an
 *   error of 1e-4: it must never stop, up to 32768 samples (64 %). */
static void test_stop_drift_or_settled(void **state)
{
	(void)state;
	struct hct_series *s = new_series(0);
	struct hct_series_opts o = hct_series_opts_default();
	struct hct_series_result r;
	bool stop = true;
	for (int pass = 0; pass < 2; pass++) {
		const double tol = pass ? 1e-4 : 1e-2;
		hct_series_clear(s);
		size_t stopped = 0;
		for (size_t i = 0; i < 32768 && !stopped; i++) {
			const double t = (double)i;
			assert_ok(hct_series_push(s, MU * (1.0 + 2e-4 * exp(-t / 300.0) +
							   1e-5 * sin(2.0 * M_PI * t / 31.0))));
			if ((i + 1) % HCT_SERIES_STOP_MIN == 0) {
				assert_ok(hct_series_stop(s, &o, tol, 16, &stop, &r));
				if (stop)
					stopped = i + 1;
			}
		}
		if (pass == 0) {
			assert_int_equal(stopped, HCT_SERIES_STOP_MIN);
			assert_true(r.flags != 0);
			assert_true(r.spread <= 2.2e-4 * MU);
			assert_true(fabs(r.mean - MU) <= 1e-2 * MU);
		} else {
			/* Not while it settles; once the exponential has gone
			 * (e^-10 of it by 3000 samples) the statistical test
			 * may pass, on a stationary series. */
			assert_true(stopped == 0 || stopped > 3000);
			if (stopped)
				assert_true(r.flags == 0 && r.blocks >= 16 && r.err <= tol * MU);
		}
	}
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(rng, 77);
	hct_series_clear(s);
	double y = 0.0;
	for (size_t i = 0; i < 32768; i++) {
		assert_ok(hct_series_push(s, MU * (1.0 + 2e-5 * (double)i) + y));
		y = 0.5 * y + gsl_ran_gaussian(rng, 0.002 * MU * sqrt(0.75));
		if ((i + 1) % HCT_SERIES_STOP_MIN == 0) {
			assert_ok(hct_series_stop(s, &o, 1e-2, 16, &stop, &r));
			assert_false(stop);
		}
	}
	assert_true(r.flags & HCT_SERIES_TRANSIENT);
	hct_series_free(s);
	gsl_rng_free(rng);
}

/* No stop on a series not many times longer than its correlation time.
 * 50 AR(1) series with tau_int = 112 samples and a relative spread of
 * 3.8 % (like the red-cell flux of models/healthy.scene), tested as a run
 * tests them, at rel_tol = 0.02.  Without a minimum length, 16 of 50
 * stopped before 500 samples on blocking errors 13 times too small; now
 * none stops before 1024 samples, and at most 3 (measured: 1 %) stop more
 * than 2 rel_tol from the true mean, which a correct error would do in
 * 5 % of the cases. */
static void test_stop_correlated(void **state)
{
	(void)state;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	gsl_rng_set(rng, 112);
	struct hct_series *s = new_series(0);
	struct hct_series_opts o = hct_series_opts_default();
	const double tau = 112.0, phi = (2.0 * tau - 1.0) / (2.0 * tau + 1.0), sd = 0.038 * MU;
	const double tol = 0.02;
	int early = 0, wrong = 0, stops = 0;
	for (int rep = 0; rep < 50; rep++) {
		hct_series_clear(s);
		double y = gsl_ran_gaussian(rng, sd);
		bool stop = false;
		struct hct_series_result r;
		for (size_t n = 1; n <= 8192 && !stop; n++) {
			assert_ok(hct_series_push(s, MU + y));
			y = phi * y + gsl_ran_gaussian(rng, sd * sqrt(1.0 - phi * phi));
			size_t p = 1;
			while (2 * p <= n / 16)
				p *= 2;
			if (n % p == 0) {
				assert_ok(hct_series_stop(s, &o, tol, 16, &stop, &r));
				if (stop) {
					stops++;
					early += n < HCT_SERIES_STOP_MIN;
					wrong += fabs(r.mean - MU) > 2.0 * tol * MU;
				}
			}
		}
	}
	print_message("tau_int 112: %d of 50 stopped by 8192 samples, %d before %d, %d off by "
		      "more than 2 rel_tol\n", stops, early, HCT_SERIES_STOP_MIN, wrong);
	assert_int_equal(early, 0);
	assert_true(wrong <= 3);
	assert_true(stops >= 40);
	hct_series_free(s);
	gsl_rng_free(rng);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_ar1_exact),
		cmocka_unit_test(test_ar1_coverage),
		cmocka_unit_test(test_transient),
		cmocka_unit_test(test_drift),
		cmocka_unit_test(test_constant),
		cmocka_unit_test(test_short),
		cmocka_unit_test(test_growth),
		cmocka_unit_test(test_levels),
		cmocka_unit_test(test_refused),
		cmocka_unit_test(test_options),
		cmocka_unit_test(test_fewblocks),
		cmocka_unit_test(test_ratio),
		cmocka_unit_test(test_ratio_refused),
		cmocka_unit_test(test_stop),
		cmocka_unit_test(test_stop_drift_or_settled),
		cmocka_unit_test(test_stop_correlated),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
