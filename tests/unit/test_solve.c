/* test_solve.c — the GSL and NLopt wrappers: roots, quadrature, maxima. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

#include "core/solve.h"
#include "core/status.h"
#include "../testutil.h"

static int cos_minus_x(double x, void *p, double *fx, double *dfx)
{
	(void)p;
	*fx = cos(x) - x;
	if (dfx)
		*dfx = -sin(x) - 1;
	return HCT_OK;
}

/* u (1 - u)^p: maximum at 1/(1 + p). */
static int kd_flux(double u, void *p, double *fx, double *dfx)
{
	double k = *(double *)p;
	*fx = u * pow(1 - u, k);
	if (dfx)
		*dfx = pow(1 - u, k) - k * u * pow(1 - u, k - 1);
	return HCT_OK;
}

static int failing(double x, void *p, double *fx, double *dfx)
{
	(void)p;
	(void)dfx;
	*fx = x;
	if (x > 0.7)
		return hct_error(HCT_EDOMAIN, "x = %g is too large", x);
	return HCT_OK;
}

/* sqrt(x) - 1: not a number below 0. */
static int sqrt_minus_one(double x, void *p, double *fx, double *dfx)
{
	(void)p;
	*fx = sqrt(x) - 1;
	if (dfx)
		*dfx = 0.5 / sqrt(x);
	return HCT_OK;
}

static double gauss(double x, void *p)
{
	(void)p;
	return exp(-x * x);
}

static void test_root(void **state)
{
	(void)state;
	struct hct_fn fn = {cos_minus_x, NULL};
	double x;
	int n;
	assert_ok(hct_root_brent(&fn, 0, 1, 0, 1e-14, 100, &x, &n));
	assert_rel(x, 0.73908513321516064166, 2e-14);
	assert_true(n > 2 && n < 30);
	assert_int_equal(hct_root_brent(&fn, 1, 2, 0, 1e-14, 100, &x, &n), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "no sign change"));
	assert_int_equal(hct_root_brent(&fn, 0, 1, 0, 1e-14, 2, &x, &n), HCT_ENOCONV);
	struct hct_fn bad = {failing, NULL};
	assert_int_equal(hct_root_brent(&bad, -1, 2, 0, 1e-12, 100, &x, &n), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "too large"));
	/* An end where the function is not a number is named, not printed. */
	struct hct_fn nanf = {sqrt_minus_one, NULL};
	assert_int_equal(hct_root_brent(&nanf, -2.385, 4, 0, 1e-12, 100, &x, &n), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "the function is not a number at -2.385");
	assert_int_equal(hct_root_newton(&nanf, 4, -2.385, 1, NAN, 1, 1e-12, 100, &x, &n),
			 HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "the function is not a number at -2.385");
}

/* atan: Newton diverges from far away; the bracket must hold it. */
static int atan_shift(double x, void *p, double *fx, double *dfx)
{
	(void)p;
	*fx = atan(x - 0.2385);
	if (dfx)
		*dfx = 1 / (1 + (x - 0.2385) * (x - 0.2385));
	return HCT_OK;
}

static void test_newton(void **state)
{
	(void)state;
	struct hct_fn fn = {cos_minus_x, NULL};
	double x, flo, fhi;
	int n, nb;
	cos_minus_x(0, NULL, &flo, NULL);
	cos_minus_x(1, NULL, &fhi, NULL);
	assert_ok(hct_root_newton(&fn, 0, 1, flo, fhi, 0.5, 1e-12, 50, &x, &n));
	assert_rel(x, 0.73908513321516064166, 4e-16);
	assert_ok(hct_root_brent(&fn, 0, 1, 0, 1e-12, 100, &x, &nb));
	assert_true(n < nb);
	/* reversed orientation, guess outside the bracket */
	assert_ok(hct_root_newton(&fn, 1, 0, fhi, flo, 7.0, 1e-12, 50, &x, &n));
	assert_rel(x, 0.73908513321516064166, 4e-16);
	struct hct_fn at = {atan_shift, NULL};
	atan_shift(-30, NULL, &flo, NULL);
	atan_shift(40, NULL, &fhi, NULL);
	assert_ok(hct_root_newton(&at, -30, 40, flo, fhi, 39.0, 1e-13, 200, &x, &n));
	assert_close(x, 0.2385, 1e-15);
	assert_int_equal(hct_root_newton(&at, 1, 2, 1, 2, 1.5, 1e-13, 200, &x, &n), HCT_EDOMAIN);
	assert_int_equal(hct_root_newton(&at, -30, 40, flo, fhi, 39.0, 1e-13, 2, &x, &n),
			 HCT_ENOCONV);
}

static void test_integrate(void **state)
{
	(void)state;
	double r, err;
	assert_ok(hct_integrate(gauss, NULL, -3.5, 2.25, 0, 1e-13, &r, &err));
	assert_rel(r, 0.88622692545275801365 * (erf(2.25) + erf(3.5)), 1e-13);
}

static void test_maximize(void **state)
{
	(void)state;
	double k = 2.385;
	struct hct_fn fn = {kd_flux, &k};
	struct hct_max1d m;
	double want = 1 / (1 + k);
	for (double tol = 1e-3; tol > 1e-14; tol *= 0.1) {
		assert_ok(hct_maximize_1d(&fn, 0, 1, tol, 500, &m));
		assert_int_equal(m.edge, 0);
		/* achieved error within a small multiple of the tolerance */
		assert_rel(m.x, want, 10 * fmax(tol, 1e-15) + 3e-9 * (tol >= 1e-7));
	}
	/* On a sub-interval that excludes the maximum, the maximum is an edge. */
	assert_ok(hct_maximize_1d(&fn, 0, 0.2, 1e-10, 500, &m));
	assert_int_equal(m.edge, +1);
	assert_true(m.x == 0.2);
	assert_ok(hct_maximize_1d(&fn, 0.5, 0.9, 1e-10, 500, &m));
	assert_int_equal(m.edge, -1);
	assert_true(m.x == 0.5);
	assert_int_equal(hct_maximize_1d(&fn, 1, 0, 1e-10, 500, &m), HCT_EINVAL);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_root),
		cmocka_unit_test(test_newton),
		cmocka_unit_test(test_integrate),
		cmocka_unit_test(test_maximize),
	};
	return cmocka_run_group_tests_name("solve", tests, NULL, NULL);
}
