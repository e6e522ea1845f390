/* runs.h — the rows of hct-lbm summaries as calibration points.
 *
 * A summary row of a run with cells (hct-lbm's summary.tsv, or a table
 * of such rows) holds lengths in lattice units: the cell radius R, the
 * channel width W, the cell-free layer e at each wall, and the fluxes
 * Q_0 (no cells) and Q_RBC at one drive.  The fit (calibrate.h) and the
 * extrapolation (extrapolate.h) take them in the model's units,
 *
 *     Q_RBC/Q_0 +- Q_rbc_err/Q_0,  H_r +- H_r_err,  e/R +- e_err/R,  W/R,
 *
 * and the extrapolation the total flux too, Q_T/Q_0 = 1/eta_app with
 * the error eta_app_err/eta_app^2 (a viscosity that converges as 1/R
 * would have to go negative: eta_app 6.98, 4.71, 3.36 at R = 6, 8, 12
 * at H_t 0.6; the flux does not).
 *
 * Each value is first checked against what a run can have measured:
 * R, W, Q_0 and Ca positive, Q_RBC not negative, H_r in [0, 1], e in
 * [0, W/2], nu2d in (0, 1], every error bar positive, flags a sum of
 * hct-lbm's flags 1, 2, 4 and 8 (an integer in 0..15) without 1 (too few
 * samples) or 8 (no mean flux above its error), whose summaries hold no
 * statistic; eta_app finite and positive.  H_t is the fit's to check
 * (in [0, 1)).  A refusal is HCT_EINVAL with a message naming the column
 * and its value ("H_r = 1.5 is outside [0, 1] (a hematocrit)"); the
 * caller adds where the row is.
 *
 * The runs of one fit are checked as one channel (one W/R, Ca and nu2d)
 * and for twins (one run given twice) on their identity rows, the
 * struct hct_extrap_row that hct_runs_to_point() fills beside the point,
 * with hct_extrap_twins(); their optima are taken at each distinct width
 * (hct_runs_group_widths()).
 */
#ifndef HCT_RUNS_H
#define HCT_RUNS_H

#include <stddef.h>

#include "fit/calibrate.h"
#include "fit/extrapolate.h"

/* The numbers of one summary row, lattice units; NAN for an optional
 * column the table does not have. */
struct hct_runs_row {
	double ht;                  /* Ht: the run's tube hematocrit */
	double r, w;                /* R: cell radius, W: channel width */
	double q0;                  /* Q_0: the flux without cells */
	double q_rbc, q_rbc_err;    /* Q_rbc: the red cells' flux */
	double h_r, h_r_err;        /* H_r: discharge hematocrit */
	double e, e_err;            /* e: the cell-free layer at each wall */
	double ca, nu2d;            /* capillary number, reduced area; NAN: no column */
	double flags;               /* hct-lbm's flags; NAN: no column (as 0) */
	/* read by hct_runs_to_extrap() alone */
	double eta_app, eta_app_err;   /* apparent viscosity over the plasma's */
	double ht_asked;            /* cells_ht; NAN: none, from Ht, L and N_cells */
	double l, n_cells;          /* L: channel length, N_cells: cells */
};

/* The row as a point of the fit, in units of R, and (x not NULL) as the
 * run's identity for the checks of one fit: R, H_t (as asked H_t too),
 * W/R, Ca, nu2d (NAN when not given), flags, the point's observables
 * with Q_T/Q_0 NAN.  HCT_EINVAL for a value no run can have. */
int hct_runs_to_point(const struct hct_runs_row *row, struct hct_calib_point *p,
		      struct hct_extrap_row *x);

/* The row as a run to extrapolate: the checks of hct_runs_to_point()
 * and of eta_app_err (with the others), eta_app and the asked H_t
 * (hct_runs_asked_ht() when row->ht_asked is NAN); Ca and nu2d as
 * given.  HCT_EINVAL. */
int hct_runs_to_extrap(const struct hct_runs_row *row, struct hct_extrap_row *x);

/* The asked H_t (the scene's cells.ht) of a run without it: H_t rounded
 * to 0.01, *asked, when that gives the run's n_cells cells as hct-lbm
 * counts them, N = round(H_t L W/(pi R^2)) (hct_cells_count_for_ht);
 * L (>= 1) and W whole numbers up to 1e9.  HCT_EINVAL otherwise. */
int hct_runs_asked_ht(double ht, double l, double w, double r, double n_cells,
		      double *asked);

/* The points' widths, each distinct one once: group[i] (n entries) is
 * the group of point i, groups numbered 0, 1, ... in the order of their
 * first points; a group holds the points not in an earlier one whose
 * W/R is within w_rtol times its first point's.  Returns the number of
 * groups. */
size_t hct_runs_group_widths(const struct hct_calib_point *p, size_t n, double w_rtol,
			     size_t *group);

/* What makes the channel of a fit, in the order they are checked. */
enum { HCT_RUNS_W_OVER_R, HCT_RUNS_CA, HCT_RUNS_NU2D, HCT_RUNS_NCHANNEL };

/* Their names in messages: "W/R", "Ca", "nu2d". */
extern const char *const hct_runs_channel_name[HCT_RUNS_NCHANNEL];

struct hct_runs_mixed {
	long row;       /* the first row that differs from row 0, or -1 */
	int which;      /* HCT_RUNS_*: in what */
	double v, v0;   /* its value and row 0's */
};

/* One channel: the rows' W/R, then their Ca, then their nu2d equal to
 * row 0's within rtol times it (NAN, not given, equal to any).  HCT_OK
 * with m->row = -1; else HCT_EINVAL, m the first row that differs in
 * the first of them that does. */
int hct_runs_check_same(const struct hct_extrap_row *rows, size_t n, double rtol,
			struct hct_runs_mixed *m);

#endif
