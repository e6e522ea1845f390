/* test_runs.c — summary rows of hct-lbm runs as the fit's points and the
 * extrapolation's runs: the conversion to units of R and Q_0 against
 * values worked by hand, Q_T/Q_0 = 1/eta_app with its error, both ends
 * of every column's range (closed ends taken, open ones and the values
 * just outside refused with their messages), the flags, the asked H_t
 * told from the cell count, the widths of the optima, one channel per
 * fit, and twins among the fit's runs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

#include "core/status.h"
#include "fit/runs.h"
#include "../testutil.h"

/* A run at R = 5.4 in a channel W = 40 (W/R = 7.407407...), e = 3.33882
 * (e/R = 0.6183), the fluxes 0.3 and 1.5 (Q_rbc/Q_0 = 0.2). */
static struct hct_runs_row good(void)
{
	return (struct hct_runs_row){.ht = 0.2385, .r = 5.4, .w = 40, .q0 = 1.5, .q_rbc = 0.3,
				     .q_rbc_err = 0.0123, .h_r = 0.2711, .h_r_err = 0.0021,
				     .e = 3.33882, .e_err = 0.108, .ca = 0.9, .nu2d = 0.7,
				     .flags = 0, .eta_app = 2.5, .eta_app_err = 0.05,
				     .ht_asked = 0.24, .l = 80, .n_cells = 6};
}

/* The point in units of R and Q_0, and the run of the checks beside it. */
static void test_point(void **state)
{
	struct hct_runs_row row = good();
	struct hct_calib_point p;
	struct hct_extrap_row x;
	(void)state;
	assert_ok(hct_runs_to_point(&row, &p, &x));
	assert_true(p.ht == 0.2385);
	near_rel(p.q_rbc, 0.2, 1e-15, "Q_rbc/Q_0 = 0.3/1.5");
	near_rel(p.q_rbc_err, 0.0082, 1e-15, "Q_rbc_err/Q_0 = 0.0123/1.5");
	assert_true(p.h_r == 0.2711 && p.h_r_err == 0.0021);
	near_rel(p.e, 0.6183, 1e-15, "e/R = 3.33882/5.4");
	near_rel(p.e_err, 0.02, 1e-15, "e_err/R = 0.108/5.4");
	near_rel(p.w_over_r, 7.407407407407407, 1e-15, "W/R = 40/5.4");
	/* the run: the point's H_t as the asked one, Q_T not given */
	assert_true(x.r == 5.4 && x.ht == 0.2385 && x.ht_asked == 0.2385);
	assert_true(x.w_over_r == p.w_over_r && x.ca == 0.9 && x.nu2d == 0.7 && x.flags == 0);
	assert_true(x.y[HCT_EXTRAP_Q] == p.q_rbc && x.err[HCT_EXTRAP_Q] == p.q_rbc_err);
	assert_true(x.y[HCT_EXTRAP_HR] == p.h_r && x.err[HCT_EXTRAP_HR] == p.h_r_err);
	assert_true(x.y[HCT_EXTRAP_E] == p.e && x.err[HCT_EXTRAP_E] == p.e_err);
	assert_true(isnan(x.y[HCT_EXTRAP_QT]) && isnan(x.err[HCT_EXTRAP_QT]));
	/* the columns of extrapolation are not read; Ca, nu2d, flags not given */
	row.eta_app = row.eta_app_err = -1;
	row.ht_asked = row.l = row.n_cells = NAN;
	row.ca = row.nu2d = row.flags = NAN;
	assert_ok(hct_runs_to_point(&row, &p, NULL));
	assert_ok(hct_runs_to_point(&row, &p, &x));
	assert_true(isnan(x.ca) && isnan(x.nu2d) && x.flags == 0);
	/* flags 2 + 4: taken, and kept */
	row.flags = 6;
	assert_ok(hct_runs_to_point(&row, &p, &x));
	assert_int_equal(x.flags, 6);
}

/* row refused as a run to extrapolate, with the message msg. */
static void refused(const struct hct_runs_row *row, const char *msg)
{
	struct hct_extrap_row x;
	assert_int_equal(hct_runs_to_extrap(row, &x), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), msg);
}

/* The run to extrapolate: Q_T/Q_0 = 1/eta_app = 0.4, its error
 * eta_app_err/eta_app^2 = 0.05/6.25 = 0.008. */
static void test_extrap(void **state)
{
	struct hct_runs_row row = good();
	struct hct_extrap_row x;
	(void)state;
	assert_ok(hct_runs_to_extrap(&row, &x));
	assert_true(x.r == 5.4 && x.ht_asked == 0.24 && x.ht == 0.2385);
	near_rel(x.w_over_r, 7.407407407407407, 1e-15, "W/R");
	assert_true(x.ca == 0.9 && x.nu2d == 0.7 && x.flags == 0);
	near_rel(x.y[HCT_EXTRAP_Q], 0.2, 1e-15, "Q_rbc/Q_0");
	near_rel(x.err[HCT_EXTRAP_Q], 0.0082, 1e-15, "its error");
	assert_true(x.y[HCT_EXTRAP_HR] == 0.2711 && x.err[HCT_EXTRAP_HR] == 0.0021);
	near_rel(x.y[HCT_EXTRAP_E], 0.6183, 1e-15, "e/R");
	near_rel(x.err[HCT_EXTRAP_E], 0.02, 1e-15, "e_err/R");
	near_rel(x.y[HCT_EXTRAP_QT], 0.4, 1e-15, "Q_T/Q_0 = 1/eta_app");
	near_rel(x.err[HCT_EXTRAP_QT], 0.008, 1e-15, "eta_app_err/eta_app^2");
	/* without cells_ht, the asked H_t from H_t and the cell count: 0.2385
	 * rounds to 0.24, round(0.24 80 40/(pi 5.4^2)) = round(8.38) = 8 */
	row.ht_asked = NAN;
	row.n_cells = 8;
	assert_ok(hct_runs_to_extrap(&row, &x));
	assert_true(x.ht_asked == 0.24 && x.ht == 0.2385);
	row.n_cells = 9;
	refused(&row, "no column cells_ht, and Ht = 0.2385 rounded to 0.24 gives N = "
		"round(H_t L W/(pi R^2)) = 8 cells, not N_cells = 9: give the asked H_t in a "
		"column cells_ht (as hct-lbm --collect writes for a sweep over cells.ht)");
	row.l = 80.5;
	refused(&row, "L = 80.5 is not a whole number of lattice units");
	/* a viscosity is finite and positive; the other checks come first */
	row = good();
	row.eta_app = 0;
	refused(&row, "eta_app = 0: a viscosity is finite and positive");
	row.eta_app = -2.5;
	refused(&row, "eta_app = -2.5: a viscosity is finite and positive");
	row.eta_app = INFINITY;
	refused(&row, "eta_app is positive infinity: a viscosity is finite and positive");
	row.eta_app = NAN;
	refused(&row, "eta_app is not a number: a viscosity is finite and positive");
	row.flags = 8;
	refused(&row, "flags = 8: no mean flux above its error (flag 8); run longer, or leave "
		"this run out");
	row.eta_app_err = 0;
	refused(&row, "eta_app_err = 0 must be positive (an error bar)");
	row.eta_app = 2.5;
	row.eta_app_err = 1e-300;
	row.flags = 0;
	assert_ok(hct_runs_to_extrap(&row, &x));
}

/* One value of a column: accepted (msg NULL) or refused with msg. */
struct edge {
	size_t off;   /* the column in struct hct_runs_row */
	double v;
	const char *msg;
};

#define COL(f) offsetof(struct hct_runs_row, f)

/* Each column at both ends of its range and just outside (good(): W = 40,
 * so e in [0, 20]). */
static const struct edge EDGES[] = {
	{COL(r), 1e-300, NULL},
	{COL(r), 0, "R = 0 must be positive"},
	{COL(r), -5.4, "R = -5.4 must be positive"},
	{COL(w), 0, "W = 0 must be positive"},
	{COL(q0), 1e-300, NULL},
	{COL(q0), 0, "Q_0 = 0 must be positive"},
	{COL(q0), -12.5, "Q_0 = -12.5 must be positive"},
	{COL(q_rbc), 0, NULL},
	{COL(q_rbc), -1e-300, "Q_rbc = -1e-300 must not be negative (a flux down the channel)"},
	{COL(q_rbc_err), 1e-300, NULL},
	{COL(q_rbc_err), 0, "Q_rbc_err = 0 must be positive (an error bar)"},
	{COL(h_r), 0, NULL},
	{COL(h_r), 1, NULL},
	{COL(h_r), 1.5, "H_r = 1.5 is outside [0, 1] (a hematocrit)"},
	{COL(h_r), 1.000001, "H_r = 1.000001 is outside [0, 1] (a hematocrit)"},
	{COL(h_r), -1e-300, "H_r = -1e-300 is outside [0, 1] (a hematocrit)"},
	{COL(h_r_err), 1e-300, NULL},
	{COL(h_r_err), 0, "H_r_err = 0 must be positive (an error bar)"},
	{COL(h_r_err), -0.001, "H_r_err = -0.001 must be positive (an error bar)"},
	{COL(e), 0, NULL},
	{COL(e), 20, NULL},
	{COL(e), 20.000001, "e = 20.000001 is outside [0, 20] (a layer at each wall, 0 to W/2)"},
	{COL(e), -1e-300, "e = -1e-300 is outside [0, 20] (a layer at each wall, 0 to W/2)"},
	{COL(e_err), 1e-300, NULL},
	{COL(e_err), 0, "e_err = 0 must be positive (an error bar)"},
	{COL(ca), 1e-300, NULL},
	{COL(ca), NAN, NULL},
	{COL(ca), 0, "Ca = 0 must be positive"},
	{COL(ca), -0.5, "Ca = -0.5 must be positive"},
	{COL(nu2d), 1, NULL},
	{COL(nu2d), 1e-300, NULL},
	{COL(nu2d), NAN, NULL},
	{COL(nu2d), 0, "nu2d = 0 is outside (0, 1] (a reduced area)"},
	{COL(nu2d), 1.000001, "nu2d = 1.000001 is outside (0, 1] (a reduced area)"},
	/* what no table holds, from a caller of the library */
	{COL(r), NAN, "R is not a number"},
	{COL(h_r), INFINITY, "H_r is positive infinity (a hematocrit)"},
	{COL(q_rbc_err), INFINITY, "Q_rbc_err is positive infinity (an error bar)"},
	/* flags: a sum of 1, 2, 4, 8 without 1 and 8; NAN is no column */
	{COL(flags), 0, NULL},
	{COL(flags), 2, NULL},
	{COL(flags), 4, NULL},
	{COL(flags), 6, NULL},
	{COL(flags), NAN, NULL},
	{COL(flags), 1, "flags = 1: too few samples for a statistic (flag 1); run longer, or "
			"leave this run out"},
	{COL(flags), 15, "flags = 15: too few samples for a statistic (flag 1); run longer, or "
			 "leave this run out"},
	{COL(flags), 8, "flags = 8: no mean flux above its error (flag 8); run longer, or leave "
			"this run out"},
	{COL(flags), 12, "flags = 12: no mean flux above its error (flag 8); run longer, or "
			 "leave this run out"},
	{COL(flags), -1, "flags = -1 is not a sum of hct-lbm's flags 1, 2, 4 and 8 (an integer "
			 "in 0..15)"},
	{COL(flags), 2.5, "flags = 2.5 is not a sum of hct-lbm's flags 1, 2, 4 and 8 (an "
			  "integer in 0..15)"},
	{COL(flags), 16, "flags = 16 is not a sum of hct-lbm's flags 1, 2, 4 and 8 (an integer "
			 "in 0..15)"},
	{COL(flags), INFINITY, "flags is positive infinity, not a sum of hct-lbm's flags 1, 2, "
			       "4 and 8"},
};

/* Every edge, for the fit's point and for the run to extrapolate, which
 * have the same checks; a refused row leaves the outputs alone. */
static void test_ranges(void **state)
{
	(void)state;
	for (size_t k = 0; k < sizeof EDGES / sizeof *EDGES; k++) {
		const struct edge *d = &EDGES[k];
		struct hct_runs_row row = good();
		memcpy((char *)&row + d->off, &d->v, sizeof d->v);
		for (int extrap = 0; extrap < 2; extrap++) {
			struct hct_calib_point p = {.ht = -7};
			struct hct_extrap_row x = {.r = -7};
			hct_error_clear();
			const int st = extrap ? hct_runs_to_extrap(&row, &x)
					      : hct_runs_to_point(&row, &p, &x);
			const int want = d->msg ? HCT_EINVAL : HCT_OK;
			if (st != want || (d->msg && strcmp(hct_errmsg(), d->msg) != 0)) {
				print_error("edge %zu (%s, v = %.17g): status %d, '%s'; want %d, "
					    "'%s'\n", k, extrap ? "extrap" : "point", d->v, st,
					    hct_errmsg(), want, d->msg ? d->msg : "");
				fail();
			}
			if (d->msg)
				assert_true(p.ht == -7 && x.r == -7);
		}
	}
}

/* The asked H_t of a run without cells_ht, from the study's runs at
 * H_t 0.6 (data/study/resolution/ht0.6): 24 cells of R = 6 in 103 x 44
 * have H_t = 24 pi 36/4532 = 0.5989267548, whose rounding 0.6 gives
 * round(0.6 4532/(36 pi)) = round(24.04) = 24 back. */
static void test_asked_ht(void **state)
{
	double a;
	(void)state;
	assert_ok(hct_runs_asked_ht(0.5989267548, 103, 44, 6, 24, &a));
	assert_true(a == 0.6);
	/* at R = 8 in 137 x 59: round(0.6 8083/(64 pi)) = round(24.12) */
	assert_ok(hct_runs_asked_ht(0.5969919975, 137, 59, 8, 24, &a));
	assert_true(a == 0.6);
	/* the rounding to 0.01: 0.6051 -> 0.61, and 24.44 cells still 24 */
	assert_ok(hct_runs_asked_ht(0.6051, 103, 44, 6, 24, &a));
	assert_true(a == 0.61);
	/* 0.5 -> round(20.04) = 20, not the run's 24 */
	assert_int_equal(hct_runs_asked_ht(0.5, 103, 44, 6, 24, &a), HCT_EINVAL);
	assert_true(a == 0.5);
	assert_int_equal(hct_runs_asked_ht(0.5989267548, 103, 44, 6, 25, &a), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "no column cells_ht, and Ht = 0.5989267548 rounded "
			    "to 0.60 gives N = round(H_t L W/(pi R^2)) = 24 cells, not N_cells "
			    "= 25: give the asked H_t in a column cells_ht (as hct-lbm --collect "
			    "writes for a sweep over cells.ht)");
	/* L and W whole numbers of lattice units, L >= 1, both up to 1e9 */
	const double bad[][2] = {{103.5, 44}, {0, 44}, {2e9, 44}, {103, 44.5}, {103, 2e9},
				 {NAN, 44}, {103, NAN}};
	const char *msg[] = {"L = 103.5 is", "L = 0 is", "L = 2000000000 is", "W = 44.5 is",
			     "W = 2000000000 is", "L is not a number:", "W is not a number:"};
	for (int k = 0; k < 7; k++) {
		char want[120];
		snprintf(want, sizeof want, "%s not a whole number of lattice units", msg[k]);
		assert_int_equal(hct_runs_asked_ht(0.5989267548, bad[k][0], bad[k][1], 6, 24, &a),
				 HCT_EINVAL);
		assert_string_equal(hct_errmsg(), want);
	}
	/* L = 1 and W = 1e9 are whole numbers: the count is what fails */
	assert_int_equal(hct_runs_asked_ht(0.5, 1, 1e9, 6e3, 24, &a), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "= 4 cells, not N_cells = 24"));
	assert_int_equal(hct_runs_asked_ht(NAN, 103, 44, 6, 24, &a), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "Ht is not a number");
	assert_int_equal(hct_runs_asked_ht(0.6, 103, 44, 0, 24, &a), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "R = 0 must be positive");
}

static struct hct_calib_point at_width(double w)
{
	return (struct hct_calib_point){.ht = 0.3, .w_over_r = w};
}

/* Each width once, within w_rtol of the group's first point. */
static void test_widths(void **state)
{
	const double t = 1e-9, a = 7.407407407, b = 14.81481481;
	/* a(1 + 0.8t) joins a's group; a(1 + 1.6t) is within t of it but not
	 * of a, the first: a group of its own */
	const double w[] = {a, a * (1 + 0.8 * t), b, a * (1 + 1.6 * t), b * (1 - 0.9 * t),
			    a * (1 - t / 2), 3.7, a * (1 + 2.4 * t), b * (1 + 1.1 * t)};
	const size_t want[] = {0, 0, 1, 2, 1, 0, 3, 2, 4};
	enum { N = sizeof w / sizeof *w };
	struct hct_calib_point p[N];
	size_t g[N];
	(void)state;
	for (size_t i = 0; i < N; i++)
		p[i] = at_width(w[i]);
	assert_int_equal(hct_runs_group_widths(p, N, t, g), 5);
	for (size_t i = 0; i < N; i++)
		if (g[i] != want[i]) {
			print_error("point %zu at W/R = %.17g: group %zu, want %zu\n", i, w[i],
				    g[i], want[i]);
			fail();
		}
	/* a tolerance of 0: equal widths only */
	assert_int_equal(hct_runs_group_widths(p, N, 0, g), 9);
	p[3] = p[0];
	assert_int_equal(hct_runs_group_widths(p, N, 0, g), 8);
	assert_true(g[3] == 0 && g[4] == 3);
	assert_int_equal(hct_runs_group_widths(p, 1, t, g), 1);
	assert_int_equal(g[0], 0);
	assert_int_equal(hct_runs_group_widths(p, 0, t, g), 0);
}

static struct hct_extrap_row run(double w_over_r, double ca, double nu2d)
{
	return (struct hct_extrap_row){.r = 5.4, .ht = 0.3, .ht_asked = 0.3,
				       .w_over_r = w_over_r, .ca = ca, .nu2d = nu2d};
}

/* One W/R, Ca and nu2d, checked in that order, each over every row. */
static void test_same(void **state)
{
	const double t = 1e-9, a = 7.407407407;
	struct hct_extrap_row x[6];
	struct hct_runs_mixed m;
	(void)state;
	for (int i = 0; i < 6; i++)
		x[i] = run(a * (1 + 0.9 * t * (i % 2)), 0.9, 0.7);
	x[2].ca = 0.9 * (1 - 0.9 * t);
	x[3].nu2d = 0.7 * (1 + 0.9 * t);
	assert_ok(hct_runs_check_same(x, 6, t, &m));
	assert_int_equal(m.row, -1);
	assert_ok(hct_runs_check_same(x, 0, t, &m));
	assert_ok(hct_runs_check_same(x, 1, t, &m));
	/* nu2d apart at row 1, Ca at row 2, W/R at row 5: W/R named first */
	x[1].nu2d = 0.6;
	x[2].ca = 9;
	x[5].w_over_r = a * (1 + 1.1 * t);
	assert_int_equal(hct_runs_check_same(x, 6, t, &m), HCT_EINVAL);
	assert_int_equal(m.row, 5);
	assert_int_equal(m.which, HCT_RUNS_W_OVER_R);
	assert_true(m.v == x[5].w_over_r && m.v0 == a);
	assert_string_equal(hct_errmsg(), "W/R = 7.407407415 of row 5 differs from W/R = "
			    "7.407407407 of row 0: one fit is of one W/R, Ca and nu2d");
	assert_int_equal(hct_runs_check_same(x, 5, t, &m), HCT_EINVAL);
	assert_true(m.row == 2 && m.which == HCT_RUNS_CA && m.v == 9 && m.v0 == 0.9);
	assert_string_equal(hct_errmsg(), "Ca = 9 of row 2 differs from Ca = 0.9 of row 0: one "
			    "fit is of one W/R, Ca and nu2d");
	assert_int_equal(hct_runs_check_same(x, 2, t, &m), HCT_EINVAL);
	assert_true(m.row == 1 && m.which == HCT_RUNS_NU2D && m.v == 0.6 && m.v0 == 0.7);
	assert_string_equal(hct_runs_channel_name[m.which], "nu2d");
	/* not given (NAN) is like any: in a row, or in row 0 (nothing compared) */
	x[2].ca = NAN;
	x[1].nu2d = NAN;
	assert_ok(hct_runs_check_same(x, 5, t, &m));
	x[1].nu2d = 0.6;
	x[0].nu2d = NAN;
	assert_ok(hct_runs_check_same(x, 5, t, &m));
}

/* The runs of one fit as hct_extrap_twins() finds twins: the same row
 * twice, whatever its observables; not at another R, H_t or channel. */
static void test_twins(void **state)
{
	const struct hct_extrap_opts o = hct_extrap_opts_default();
	struct hct_runs_row row[4] = {good(), good(), good(), good()};
	struct hct_calib_point p[4];
	struct hct_extrap_row x[4];
	long a, b;
	(void)state;
	row[1].ht = 0.3;
	/* the same channel at R = 8.1: W = 60, e = 1.5 times */
	row[2].r = 8.1;
	row[2].w = 60;
	row[2].e = 1.5 * 3.33882;
	row[3].ca = 9;
	for (int i = 0; i < 4; i++)
		assert_ok(hct_runs_to_point(&row[i], &p[i], &x[i]));
	near_rel(x[2].w_over_r, x[0].w_over_r, 1e-15, "one W/R at R = 5.4 and 8.1");
	assert_ok(hct_extrap_twins(x, 4, &o, &a, &b));
	assert_true(a == -1 && b == -1);
	/* row 0 again, another Q_rbc: twins, row 0 and the new one */
	struct hct_runs_row again = good();
	again.q_rbc = 0.31;
	struct hct_extrap_row y[5];
	memcpy(y, x, sizeof x);
	assert_ok(hct_runs_to_point(&again, &p[0], &y[4]));
	assert_int_equal(hct_extrap_twins(y, 5, &o, &a, &b), HCT_EINVAL);
	assert_true(a == 0 && b == 4);
	/* Ca not given in both: alike; given in one: not */
	row[0].ca = NAN;
	again.ca = NAN;
	assert_ok(hct_runs_to_point(&row[0], &p[0], &y[0]));
	assert_ok(hct_runs_to_point(&again, &p[0], &y[4]));
	assert_int_equal(hct_extrap_twins(y, 5, &o, &a, &b), HCT_EINVAL);
	assert_true(a == 0 && b == 4);
	y[4].ca = 0.9;
	assert_ok(hct_extrap_twins(y, 5, &o, &a, &b));
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_point),
		cmocka_unit_test(test_extrap),
		cmocka_unit_test(test_ranges),
		cmocka_unit_test(test_asked_ht),
		cmocka_unit_test(test_widths),
		cmocka_unit_test(test_same),
		cmocka_unit_test(test_twins),
	};
	return cmocka_run_group_tests_name("runs", tests, NULL, NULL);
}
