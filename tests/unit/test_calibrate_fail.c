/* test_calibrate_fail.c — the fit's failures that good data never
 * reach: the model failing inside the solver's loop (after the start has
 * been checked) and the solver making no progress.  The model is
 * replaced, for this program only, by a wrapper of hct_twofluid_eval
 * (linked with -Wl,--wrap=hct_twofluid_eval) that fails at a chosen call
 * or makes the start an isolated minimum no step can descend from. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "core/status.h"
#include "fit/calibrate.h"
#include "../testutil.h"

int __real_hct_twofluid_eval(const struct hct_twofluid_params *p, double D, double ht,
			     struct hct_twofluid_state *s);
int __wrap_hct_twofluid_eval(const struct hct_twofluid_params *p, double D, double ht,
			     struct hct_twofluid_state *s);

static long calls, fail_at = -1;   /* fail at call number fail_at (from 0) */
static long pit = -1, seen;        /* see off_pit() */
static double ref[3];

/* With pit >= 0, the parameters of call number pit (from 0; the first
 * call of GSL's own start, after the fit's check of the start) are an
 * isolated minimum: the model's values are doubled at any other e0,
 * [eta] or H_m, so every trial step raises the cost while the difference
 * Jacobian, all of whose points are off the minimum, stays smooth. */
static bool off_pit(const struct hct_twofluid_params *p)
{
	const double v[3] = {p->e0, p->intrinsic, p->hmax};
	if (seen++ == pit)
		memcpy(ref, v, sizeof ref);
	return seen > pit && memcmp(v, ref, sizeof ref) != 0;
}

int __wrap_hct_twofluid_eval(const struct hct_twofluid_params *p, double D, double ht,
			     struct hct_twofluid_state *s)
{
	if (fail_at >= 0 && calls++ >= fail_at)
		return hct_error(HCT_EDOMAIN, "injected failure");
	int st = __real_hct_twofluid_eval(p, D, ht, s);
	if (!st && pit >= 0 && off_pit(p)) {
		s->q_rbc *= 2;
		s->h_r *= 2;
		s->e *= 2;
	}
	return st;
}

#define NPT 8
static const double WR = 7.407;

static void points(struct hct_calib_point *p)
{
	const struct hct_twofluid_params tp = {HCT_GEOM_SLIT, 0.6, 2.1, 0.87};
	for (int i = 0; i < NPT; i++) {
		struct hct_twofluid_state s;
		const double ht = 0.07 * (i + 1);
		assert_ok(__real_hct_twofluid_eval(&tp, WR, ht, &s));
		/* data 5 % off the model, so that the start is not the optimum */
		p[i] = (struct hct_calib_point){ht, 1.05 * s.q_rbc, 0.01 * s.q_rbc,
						0.95 * s.h_r, 0.01 * s.h_r, 1.05 * s.e, 0.02 * s.e, WR};
	}
}

/* The fit of p with the model failing from call fail (or never: -1) and
 * the parameters of call pit_at an isolated minimum (or none: -1). */
static int fit_with(const struct hct_calib_point *p, long fail, long pit_at,
		    struct hct_calib_fit *f)
{
	const struct hct_calib_opts o = hct_calib_opts_default();
	calls = seen = 0;
	fail_at = fail;
	pit = pit_at;
	int st = hct_calib_fit(p, NPT, &o, f, NULL);
	fail_at = pit = -1;
	return st;
}

/* The model fails at the first call after the start's residuals (NPT
 * calls) and at later ones: inside GSL's loop, in its residual and in
 * its Jacobian.  Inside the bounds that is a failed computation
 * (HCT_ENOCONV, exit status 1), with the point named in the message and
 * in bad_point. */
static void test_model_fails_inside(void **state)
{
	struct hct_calib_point p[NPT];
	struct hct_calib_fit f;
	(void)state;
	points(p);
	assert_ok(fit_with(p, -1, -1, &f));
	for (long at = NPT; at <= 5 * NPT + 3; at += NPT + 3) {
		int st = fit_with(p, at, -1, &f);
		if (st != HCT_ENOCONV || !strstr(hct_errmsg(), "injected failure") ||
		    !strstr(hct_errmsg(), "during the fit, the model at H_t = ") || f.bad_point < 0 ||
		    f.bad_point >= NPT) {
			print_error("fail at call %ld: status %d, bad_point %ld, '%s'\n", at, st,
				    f.bad_point, hct_errmsg());
			fail();
		}
		/* the point named is the one at which the model failed */
		const long i = (at - NPT) % NPT;
		char want[64];
		snprintf(want, sizeof want, "H_t = %.10g,", p[i].ht);
		if (f.bad_point != i || !strstr(hct_errmsg(), want)) {
			print_error("fail at call %ld: want point %ld ('%s'), got %ld: '%s'\n", at, i,
				    want, f.bad_point, hct_errmsg());
			fail();
		}
	}
}

/* A start that no step can improve on: GSL's driver gives up at its
 * first iteration (GSL_EMAXITER with info GSL_ENOPROG).  That is
 * HCT_ENOCONV saying so, never a result and never "did not converge
 * within maxiter iterations". */
static void test_no_progress(void **state)
{
	struct hct_calib_point p[NPT];
	struct hct_calib_fit f;
	(void)state;
	points(p);
	int st = fit_with(p, -1, NPT, &f);
	if (st != HCT_ENOCONV || !strstr(hct_errmsg(), "no step from the start")) {
		print_error("status %d, '%s' (info %d, %d iterations)\n", st, hct_errmsg(), f.info,
			    f.iterations);
		fail();
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_model_fails_inside),
		cmocka_unit_test(test_no_progress),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
