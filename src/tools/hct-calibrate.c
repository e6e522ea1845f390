/* hct-calibrate — the slit two-fluid model's cell-free layer e0,
 * intrinsic viscosity [eta] and maximal packing H_m fitted to hct-lbm
 * runs with cells (their summary.tsv files, or a table of such rows),
 * weighted by the runs' error bars; a parameter file for hct-twofluid
 * and hct-network out.  Rows in, points made (lengths over the cell
 * radius R), fit (fit/calibrate.h), tables and the file out.
 * --extrapolate: the same rows at several R extrapolated to R -> infinity
 * (fit/extrapolate.h), out as a table of the same columns at R = 1 that
 * the fit reads back.
 */
#include "core/parse.h"
#include "core/sha256.h"
#include "core/status.h"
#include "core/table.h"
#include "core/tabread.h"
#include "fit/calibrate.h"
#include "fit/extrapolate.h"
#include "lbm/cells.h"
#include "tools/front.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The front end (front.h): set up first thing in main. */
static struct hct_front fe;

static const char *const PNAME[HCT_CALIB_NPAR] = {"e0", "intrinsic", "hmax"};

/* Where each point came from, and its R (lattice units): which run it is. */
struct origin {
	const char *file;
	long line;
	double r;
};

struct input {
	const char *path;
	char sha[65];
	size_t rows;
	unsigned flagged;   /* rows whose flags column is not 0 */
	bool ht_rounded;    /* --extrapolate: no cells_ht, the asked H_t from Ht */
};

static void help(void)
{
	fputs("Usage: hct-calibrate [OPTION]... FILE...\n"
	      "  or:  hct-calibrate --extrapolate [--scale-errors] [-q] FILE...\n"
	      "Fit the slit two-fluid model's cell-free layer e0, intrinsic viscosity\n"
	      "[eta] and maximal packing H_m to hct-lbm runs with cells: each FILE a\n"
	      "summary.tsv, or a table of such rows (one per run), with the columns\n"
	      "Ht R W Q_0 Q_rbc Q_rbc_err H_r H_r_err e e_err (Ca, nu2d, flags read\n"
	      "when present).  Weighted least squares over Q_rbc/Q_0, H_r and e/R.\n\n"
	      "      --fix NAME[=VALUE]     hold e0, intrinsic or hmax fixed at VALUE, at\n"
	      "                             its --start value, or at the two-fluid default\n"
	      "                             (e0 = 2 um, intrinsic 2.5, hmax 1); repeatable\n"
	      "      --start NAME=VALUE[,NAME=VALUE]...\n"
	      "                             starting values (default: from the data);\n"
	      "                             e0 in units of R here and in --fix\n"
	      "  -R, --radius-um R          the cells' radius in um, for e0 in um (2.7)\n"
	      "      --allow-mixed          fit runs of different W/R, Ca or nu2d together\n"
	      "  -o, --output PARAMS        write the fitted [twofluid] parameter file\n"
	      "      --window N             distinct H_t on each side of the data's\n"
	      "                             largest Q_rbc/Q_0 in its quadratic (2)\n"
	      "      --tol X                step and gradient tolerance of the fit (1e-10)\n"
	      "      --maxiter N            iterations of the fit (500)\n"
	      "      --extrapolate          extrapolate the runs of each asked H_t\n"
	      "                             (cells_ht) at several R to R -> infinity by\n"
	      "                             y = y_inf + a/R; out a table the fit reads\n"
	      "                             (takes none of the fit's options)\n"
	      "      --scale-errors         with --extrapolate: each limit's error times\n"
	      "                             sqrt(max(1, chi2/dof)) of its own line\n"
	      "  -q, --quiet                no warnings on stderr\n"
	      "  -h, --help                 this help\n"
	      "  -V, --version              the version\n\n"
	      "Output: the estimates, their errors (unscaled, and scaled by\n"
	      "sqrt(chi2/dof) when above 1), correlations, chi2/dof and the optimum H_o\n"
	      "(fitted model and data) as comments, then one row per run:\n"
	      "Ht W_R Q_rbc Q_rbc_err Q_model r_Q H_r H_r_err H_r_model r_Hr e e_err\n"
	      "e_model r_e used\n"
	      "Exit status: 0 success, 1 the fit failed, 2 bad usage or input.\n"
	      "See hct-calibrate(1).\n", stdout);
}

static int param_index(const char *name, size_t len)
{
	for (int j = 0; j < HCT_CALIB_NPAR; j++)
		if (strlen(PNAME[j]) == len && strncmp(name, PNAME[j], len) == 0)
			return j;
	return -1;
}

/* NAME=VALUE (value required) or NAME[=VALUE] for --fix. */
static int name_value(const char *opt, const char *s, size_t len, bool need, int *j,
		      double *v)
{
	const char *eq = memchr(s, '=', len);
	size_t nl = eq ? (size_t)(eq - s) : len;
	char buf[64];
	if ((*j = param_index(s, nl)) < 0)
		return hct_front_usage(&fe, "%s: '%.*s' is not e0, intrinsic or hmax", opt,
				       (int)nl, s);
	if (!eq) {
		if (need)
			return hct_front_usage(&fe, "%s: '%.*s' needs a value (NAME=VALUE)",
					       opt, (int)len, s);
		*v = NAN;
		return 0;
	}
	size_t vl = len - nl - 1;
	if (vl >= sizeof buf)
		return hct_front_usage(&fe, "%s: %s: the value is too long", opt, PNAME[*j]);
	memcpy(buf, eq + 1, vl);
	buf[vl] = '\0';
	if (hct_parse_double(buf, v))
		return hct_front_usage(&fe, "%s: %s: %s", opt, PNAME[*j], hct_errmsg());
	return 0;
}

/* --extrapolate: the columns it needs beyond the fit's, and where the
 * asked H_t comes from. */
struct xcols {
	long ca, nu, eta, etae, asked, l, ncell;
};

static int extrap_columns(struct input *in, const struct hct_tabread *t, struct xcols *x)
{
	static const char *const need[] = {"Ca", "nu2d", "eta_app", "eta_app_err"};
	long *at[] = {&x->ca, &x->nu, &x->eta, &x->etae};
	/* its own output has every column of runs, at R = 1: read as runs,
	 * its limits would be one more resolution */
	const char *own = hct_tabread_col(t, "n_R") >= 0 ? "n_R"
			  : hct_tabread_col(t, "R_min") >= 0 ? "R_min" : NULL;
	if (own)
		return hct_front_failf(&fe, 2, "%s: already an extrapolated table (R -> infinity: "
				       "it has a column %s), not runs: --extrapolate takes the "
				       "tables of runs at each R (the fit reads this one)",
				       in->path, own);
	for (size_t k = 0; k < sizeof need / sizeof *need; k++)
		if ((*at[k] = hct_tabread_col(t, need[k])) < 0)
			return hct_front_failf(&fe, 2, "%s: no column %s: --extrapolate needs the "
					       "summaries of hct-lbm runs with cells", in->path,
					       need[k]);
	x->asked = hct_tabread_col(t, "cells_ht");
	in->ht_rounded = x->asked < 0;
	if (in->ht_rounded && ((x->l = hct_tabread_col(t, "L")) < 0 ||
			       (x->ncell = hct_tabread_col(t, "N_cells")) < 0))
		return hct_front_failf(&fe, 2, "%s: no column cells_ht (the asked H_t), nor L and "
				       "N_cells to tell it from Ht", in->path);
	return 0;
}

/* The asked H_t of a row without cells_ht: Ht rounded to a hundredth,
 * when that gives the run's number of cells as hct-lbm counts them from
 * an asked H_t (lbm/cells.h). */
static int asked_ht(const struct input *in, long line, double ht, double l, double w, double r,
		    double ncell, double *asked)
{
	*asked = round(100 * ht) / 100;
	const char *bad = !(l >= 1 && l <= 1e9 && l == floor(l)) ? "L"
			  : !(w <= 1e9 && w == floor(w))	   ? "W"
								   : NULL;
	if (bad)
		return hct_front_failf(&fe, 2, "%s:%ld: %s = %.10g is not a whole number of lattice "
				       "units", in->path, line, bad, bad[0] == 'L' ? l : w);
	const long nn = hct_cells_count_for_ht(*asked, r, (long)l, (long)w);
	if ((double)nn != ncell)
		return hct_front_failf(&fe, 2, "%s:%ld: no column cells_ht, and Ht = %.10g rounded "
				       "to %.2f gives N = round(H_t L W/(pi R^2)) = %ld cells, not "
				       "N_cells = %.10g: give the asked H_t in a column cells_ht (as "
				       "hct-lbm --collect writes for a sweep over cells.ht)", in->path,
				       line, ht, *asked, nn, ncell);
	return 0;
}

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

/* 0 when the value v of column key in the row at line lies in r, else
 * 2 with "FILE:LINE: KEY = V must be positive" or "... is outside [LO, HI]". */
static int check_range(const struct input *in, long line, const char *key, double v,
		       const struct range *r)
{
	if ((r->lo_open ? v > r->lo : v >= r->lo) && (r->hi_open ? v < r->hi : v <= r->hi))
		return 0;
	char why[80] = "";
	if (r->what)
		snprintf(why, sizeof why, " (%s)", r->what);
	if (isinf(r->hi))
		return hct_front_failf(&fe, 2, "%s:%ld: %s = %.10g must %s%s", in->path, line,
				       key, v, r->lo_open ? "be positive" : "not be negative", why);
	return hct_front_failf(&fe, 2, "%s:%ld: %s = %.10g is outside %c%.10g, %.10g%c%s",
			       in->path, line, key, v, r->lo_open ? '(' : '[', r->lo, r->hi,
			       r->hi_open ? ')' : ']', why);
}

/* The rows of one file as points (and, with xr, as runs to extrapolate:
 * the columns extrap_columns() names are then required). */
static int read_input(struct input *in, struct hct_calib_point **pts, struct origin **org,
		      double **ca, double **nu, size_t *n, struct hct_extrap_row **xr)
{
	static const char *const need[] = {"Ht", "R", "W", "Q_0", "Q_rbc", "Q_rbc_err",
					   "H_r", "H_r_err", "e", "e_err"};
	enum { HT, R, W, Q0, Q, QE, HR, HRE, E, EE, NNEED };
	struct hct_tabread t;
	long col[NNEED], cca, cnu, cfl;
	int st;

	if ((st = hct_sha256_file(in->path, in->sha)) || (st = hct_tabread_file(in->path, &t)))
		return hct_front_fail(&fe, 2);
	for (int k = 0; k < NNEED; k++)
		if ((col[k] = hct_tabread_col(&t, need[k])) < 0) {
			hct_tabread_free(&t);
			return hct_front_failf(&fe, 2, "%s: no column %s: not a summary of an "
					       "hct-lbm run with cells", in->path, need[k]);
		}
	cca = hct_tabread_col(&t, "Ca");
	cnu = hct_tabread_col(&t, "nu2d");
	cfl = hct_tabread_col(&t, "flags");
	struct xcols xc;
	if (xr && (st = extrap_columns(in, &t, &xc))) {
		hct_tabread_free(&t);
		return st;
	}
	size_t m = *n + t.nrow;
	struct hct_calib_point *p = realloc(*pts, m * sizeof *p);
	if (p)
		*pts = p;
	struct origin *o = p ? realloc(*org, m * sizeof *o) : NULL;
	if (o)
		*org = o;
	double *a = o ? realloc(*ca, m * sizeof *a) : NULL;
	if (a)
		*ca = a;
	double *b = a ? realloc(*nu, m * sizeof *b) : NULL;
	if (b)
		*nu = b;
	struct hct_extrap_row *x = b && xr ? realloc(*xr, m * sizeof *x) : NULL;
	if (x)
		*xr = x;
	if (!b || (xr && !x)) {
		hct_tabread_free(&t);
		return hct_front_failf(&fe, 1, "no memory for the rows of %s", in->path);
	}
	for (size_t i = 0; i < t.nrow; i++) {
		const double r = hct_tabread_at(&t, i, (size_t)col[R]);
		const double w = hct_tabread_at(&t, i, (size_t)col[W]);
		const double q0 = hct_tabread_at(&t, i, (size_t)col[Q0]);
		/* every column read, what a run can have measured (Ht: the fit's
		 * own check, in [0, 1)); the layer is at each wall */
		const struct range layer = {0, w / 2, false, false, "a layer at each wall, 0 to W/2"};
		const struct {
			long c;
			const struct range *ok;
		} chk[] = {{col[R], &POSITIVE}, {col[W], &POSITIVE},   {col[Q0], &POSITIVE},
			   {col[Q], &FLUX},     {col[QE], &ERROR_BAR}, {col[HR], &FRACTION},
			   {col[HRE], &ERROR_BAR}, {col[E], &layer},   {col[EE], &ERROR_BAR},
			   {cca, &POSITIVE},    {cnu, &REDUCED_AREA},
			   {xr ? xc.etae : -1, &ERROR_BAR}};
		for (size_t k = 0; k < sizeof chk / sizeof *chk; k++)
			if (chk[k].c >= 0 &&
			    check_range(in, t.line[i], t.cols[chk[k].c],
					hct_tabread_at(&t, i, (size_t)chk[k].c), chk[k].ok)) {
				hct_tabread_free(&t);
				return 2;
			}
#define AT(k) hct_tabread_at(&t, i, (size_t)col[k])
		p[*n + i] = (struct hct_calib_point){AT(HT), AT(Q) / q0, AT(QE) / q0, AT(HR), AT(HRE),
						     AT(E) / r, AT(EE) / r, w / r};
#undef AT
		o[*n + i] = (struct origin){in->path, t.line[i], r};
		a[*n + i] = cca >= 0 ? hct_tabread_at(&t, i, (size_t)cca) : NAN;
		b[*n + i] = cnu >= 0 ? hct_tabread_at(&t, i, (size_t)cnu) : NAN;
		const double fl = cfl >= 0 ? hct_tabread_at(&t, i, (size_t)cfl) : 0.0;
		if (!(fl >= 0 && fl <= 15 && fl == floor(fl))) {
			hct_front_failf(&fe, 2, "%s:%ld: flags = %.10g is not a sum of hct-lbm's "
					"flags 1, 2, 4 and 8 (an integer in 0..15)", in->path,
					t.line[i], fl);
			hct_tabread_free(&t);
			return 2;
		}
		/* flags 1 and 8: the summary holds no statistic to fit (all 0) */
		const unsigned ufl = (unsigned)fl;
		if (ufl & 9u) {
			hct_front_failf(&fe, 2, "%s:%ld: flags = %u: %s; run longer, or leave "
					"this run out", in->path, t.line[i], ufl,
					ufl & 1u ? "too few samples for a statistic (flag 1)"
						 : "no mean flux above its error (flag 8)");
			hct_tabread_free(&t);
			return 2;
		}
		if (fl != 0)
			in->flagged++;
		if (!xr)
			continue;
#define AT(k) hct_tabread_at(&t, i, (size_t)(k))
		double asked = xc.asked >= 0 ? AT(xc.asked) : NAN;
		if (xc.asked < 0 && (st = asked_ht(in, t.line[i], AT(col[HT]), AT(xc.l), w, r,
						   AT(xc.ncell), &asked))) {
			hct_tabread_free(&t);
			return st;
		}
		/* the total flux Q_T/Q_0 = 1/eta_app is what converges as 1/R
		 * like the cells' (a viscosity that does would go negative:
		 * eta_app 6.98, 4.71, 3.36 at R = 6, 8, 12) */
		const double eta = AT(xc.eta), etae = AT(xc.etae);
		if (!(eta > 0) || !isfinite(eta)) {
			hct_front_failf(&fe, 2, "%s:%ld: eta_app = %.10g: a viscosity is finite "
					"and positive", in->path, t.line[i], isfinite(eta) ? eta : -1);
			hct_tabread_free(&t);
			return 2;
		}
		const struct hct_calib_point *q = &p[*n + i];
		x[*n + i] = (struct hct_extrap_row){
			r, asked, q->ht, q->w_over_r, AT(xc.ca), AT(xc.nu), ufl,
			{q->q_rbc, q->h_r, q->e, 1 / eta},
			{q->q_rbc_err, q->h_r_err, q->e_err, etae / (eta * eta)}};
#undef AT
	}
	in->rows = t.nrow;
	*n = m;
	hct_tabread_free(&t);
	return 0;
}

/* One fit is of one Ca and one nu2d, unless mixing is allowed. */
static int check_same(const char *what, const double *v, const struct origin *org, size_t n)
{
	for (size_t i = 1; i < n; i++)
		if (!isnan(v[i]) && !isnan(v[0]) &&
		    fabs(v[i] - v[0]) > hct_calib_opts_default().w_rtol * fabs(v[0]))
			return hct_front_failf(&fe, 2, "%s:%ld: %s = %.10g differs from %s = %.10g "
					       "of %s:%ld: one fit is of one W/R, Ca and nu2d "
					       "(--allow-mixed fits them together)", org[i].file,
					       org[i].line, what, v[i], what, v[0], org[0].file,
					       org[0].line);
	return 0;
}

/* "FILE:LINE" of row i, or "" for none. */
static const char *where(const struct origin *org, long i, char *buf, size_t size)
{
	if (i < 0)
		buf[0] = '\0';
	else
		snprintf(buf, size, "%s:%ld", org[i].file, org[i].line);
	return buf;
}

/* The same run twice (a file given twice, or a run in two tables) would
 * count twice: runs at one R and H_t of one channel are found as
 * --extrapolate finds two runs at one R and asked H_t. */
static int check_twins(const struct hct_calib_point *pts, const struct origin *org,
		       const double *ca, const double *nu, size_t n)
{
	struct hct_extrap_row *w = malloc((n ? n : 1) * sizeof *w);
	const struct hct_extrap_opts o = hct_extrap_opts_default();
	long a, b;
	char x[600], y[600];
	if (!w)
		return hct_front_failf(&fe, 1, "no memory");
	for (size_t i = 0; i < n; i++)
		w[i] = (struct hct_extrap_row){.r = org[i].r, .ht_asked = pts[i].ht,
					       .ht = pts[i].ht, .w_over_r = pts[i].w_over_r,
					       .ca = ca[i], .nu2d = nu[i]};
	int st = hct_extrap_twins(w, n, &o, &a, &b), r = 0;
	if (st && a >= 0)
		r = hct_front_failf(&fe, 2, "%s and %s: two runs at R = %.10g and H_t = %.10g of "
				    "one channel, counted twice (the same run given twice? to "
				    "average repeated runs, join them into one first)",
				    where(org, a, x, sizeof x), where(org, b, y, sizeof y), w[b].r,
				    w[b].ht);
	else if (st)
		r = hct_front_fail(&fe, 1);
	free(w);
	return r;
}

struct report {
	const struct hct_calib_fit *fit;
	const struct hct_calib_opts *opts;
	double radius;
	const struct input *in;
	size_t nin;
};

/* " (+- S scaled by sqrt(chi2/dof))" after an error E (in units of u):
 * every free estimate carries both. */
static void scaled(FILE *f, const struct hct_calib_fit *fit, double err, double u)
{
	if (fit->err_scale > 1)
		fprintf(f, " (+- %.6g scaled by sqrt(chi2/dof))", err * u);
	else
		fprintf(f, " (+- %.6g scaled by 1: chi2/dof <= 1)", err * u);
}

static void estimates(FILE *f, const char *pre, const struct report *r)
{
	const struct hct_calib_fit *fit = r->fit;
	const char *pair[3][2] = {{"e0", "intrinsic"}, {"e0", "hmax"}, {"intrinsic", "hmax"}};
	const int ij[3][2] = {{0, 1}, {0, 2}, {1, 2}};
	for (int j = 0; j < HCT_CALIB_NPAR; j++) {
		fprintf(f, "%sestimate: %s%s = %.10g", pre, PNAME[j], j ? "" : "/R", fit->theta[j]);
		if (fit->fixed[j])
			fputs(" (held)", f);
		else {
			fprintf(f, " +- %.6g", fit->err[j]);
			scaled(f, fit, fit->err_scale * fit->err[j], 1);
		}
		if (j == HCT_CALIB_E0) {
			fprintf(f, ", e0 = %.10g", fit->theta[j] * r->radius);
			if (!fit->fixed[j]) {
				fprintf(f, " +- %.6g", fit->err[j] * r->radius);
				scaled(f, fit, fit->err_scale * fit->err[j], r->radius);
			}
			fputs(" um", f);
		}
		if (fit->at_bound[j])
			fputs(" (on its bound: the error is not a normal one)", f);
		fputc('\n', f);
	}
	if (fit->nfree >= 2) {
		fprintf(f, "%scorrelation:", pre);
		for (int k = 0, first = 1; k < 3; k++)
			if (!fit->fixed[ij[k][0]] && !fit->fixed[ij[k][1]]) {
				fprintf(f, "%s %s-%s = %.4f", first ? "" : ",", pair[k][0], pair[k][1],
					fit->corr[ij[k][0]][ij[k][1]]);
				first = 0;
			}
		fputc('\n', f);
	}
	fprintf(f, "%schi2 = %.6g, dof = %zu, chi2/dof = %.4g, p = %.3g (the errors above: +- "
		"from the unscaled covariance, then times sqrt(max(1, chi2/dof)) = %.6g)\n", pre,
		fit->chi2, fit->dof, fit->chi2_dof, fit->p_value, fit->err_scale);
}

/* A file name inside a comment line: control characters (a newline
 * would end the comment) as '?'. */
static void put_name(FILE *f, const char *s)
{
	for (; *s; s++)
		fputc((unsigned char)*s < 0x20 || *s == 0x7f ? '?' : *s, f);
}

static void provenance(FILE *f, const char *pre, const struct report *r)
{
	for (size_t k = 0; k < r->nin; k++) {
		fprintf(f, "%sinput: ", pre);
		put_name(f, r->in[k].path);
		fprintf(f, " sha256 %s (%zu %s%s)\n", r->in[k].sha, r->in[k].rows,
			r->in[k].rows == 1 ? "row" : "rows", r->in[k].ht_rounded ? "; no column "
			"cells_ht: the asked H_t is Ht rounded to 0.01, checked against N_cells" : "");
	}
}

/* The estimates as comment lines of the table (through a memory stream:
 * the same text goes to the parameter file). */
static int comment_block(struct hct_table *t, const struct report *r,
			 void (*fn)(FILE *, const char *, const struct report *))
{
	char *buf = NULL;
	size_t len = 0;
	FILE *m = open_memstream(&buf, &len);
	if (!m)
		return hct_error(HCT_ENOMEM, "no memory for the output");
	fn(m, "", r);
	fclose(m);
	int st = HCT_OK;
	for (char *line = strtok(buf, "\n"); line && !st; line = strtok(NULL, "\n"))
		st = hct_table_comment(t, "%s", line);
	free(buf);
	return st;
}

static int write_params(const char *path, const struct report *r, const char *optimum)
{
	const struct hct_twofluid_params p = hct_calib_params(r->fit, r->radius);
	FILE *f = fopen(path, "w");
	if (!f)
		return hct_front_failf(&fe, 1, "%s: cannot create: %s", path, strerror(errno));
	fprintf(f, "# %s %s: the slit two-fluid model fitted to hct-lbm runs\n", fe.prog,
		HCT_VERSION);
	fputs("# read by hct-twofluid --params and hct-network --law twofluid --params; the\n"
	      "# tube with the same layer in um: hct-twofluid --params FILE --geometry tube\n", f);
	provenance(f, "# ", r);
	fprintf(f, "# lengths over the cells' radius R = %.10g um; W/R = %.10g (W = %.10g um)%s\n",
		r->radius, r->fit->w_over_r, r->fit->w_over_r * r->radius,
		r->opts->allow_mixed ? " and others (mixed)" : "");
	estimates(f, "# ", r);
	if (optimum)
		fprintf(f, "# %s\n", optimum);
	fprintf(f, "[twofluid]\ngeometry = slit\n"
		"e0 = %.17g  # um: e0/R = %.17g times R\n"
		"intrinsic = %.17g\nhmax = %.17g\n", p.e0, r->fit->theta[HCT_CALIB_E0], p.intrinsic,
		p.hmax);
	if (fflush(f) != 0 || ferror(f)) {
		fclose(f);
		return hct_front_failf(&fe, 1, "%s: write error", path);
	}
	if (fclose(f) != 0)
		return hct_front_failf(&fe, 1, "%s: write error", path);
	return 0;
}

/* Each distinct width once: the model's H_o with its error beside the
 * data's.  The first line is also the parameter file's. */
static int optima(struct hct_table *t, const struct hct_calib_point *pts, size_t n,
		  const struct report *r, char *first, size_t size)
{
	struct hct_calib_point *grp = malloc(n * sizeof *grp);
	bool *done = calloc(n, sizeof *done);
	int st = HCT_OK;
	first[0] = '\0';
	if (!grp || !done) {
		free(grp);
		free(done);
		return hct_error(HCT_ENOMEM, "no memory for the optima");
	}
	for (size_t i = 0; i < n && !st; i++) {
		const double w = pts[i].w_over_r;
		struct hct_calib_optimum mo;
		struct hct_calib_data_optimum d;
		char line[600], data[300];
		size_t m = 0;
		if (done[i])
			continue;
		for (size_t k = i; k < n; k++)
			if (!done[k] && fabs(pts[k].w_over_r - w) <= r->opts->w_rtol * w) {
				grp[m++] = pts[k];
				done[k] = true;
			}
		if ((st = hct_calib_model_optimum(r->fit, r->opts, w, &mo)))
			break;
		const double ho_err_scaled = r->fit->err_scale * mo.ho_err;
		if (hct_calib_data_optimum(grp, m, r->opts->data_halfwidth, &d) == HCT_OK) {
			const double s = hypot(mo.ho_err, d.ho_err);
			const double ss = hypot(ho_err_scaled, d.ho_err);
			int k = snprintf(data, sizeof data, "data %.6g +- %.3g (Q_rbc/Q_0 = %.6g, a "
					 "quadratic through %zu points on H_t in [%.6g, %.6g])", d.ho,
					 d.ho_err, d.q_max, d.npts, d.ht_lo, d.ht_hi);
			if (s > 0 && k > 0 && (size_t)k < sizeof data)
				snprintf(data + k, sizeof data - (size_t)k, ", model - data = %.3g "
					 "sigma (%.3g with the model's scaled error)", (mo.ho - d.ho) / s,
					 (mo.ho - d.ho) / ss);
		}
		else
			snprintf(data, sizeof data, "data: none (%s)", hct_errmsg());
		snprintf(line, sizeof line, "optimum at W/R = %.6g (W = %.6g um): H_o model %.6g +- "
			 "%.3g (+- %.3g scaled%s; Q_rbc/Q_0 = %.6g%s), %s", w, w * r->radius, mo.ho,
			 mo.ho_err, ho_err_scaled, r->fit->err_scale > 1 ? " by sqrt(chi2/dof)" :
			 " by 1: chi2/dof <= 1", mo.q_opt, mo.edge ? ", on the end of the admissible "
			 "H_t" : "", data);
		if (!first[0])
			snprintf(first, size, "%s", line);
		st = hct_table_comment(t, "%s", line);
	}
	free(grp);
	free(done);
	return st;
}

/* ---- --extrapolate ---- */

/* The runs of the files at several R extrapolated per asked H_t to
 * R -> infinity, written as a table of rows at R = 1 that the fit mode
 * reads. */
static int extrapolate(char **files, size_t nin, bool scale)
{
	static const char *const cols[] = {
		"Ht", "R", "W", "Q_0", "Q_rbc", "Q_rbc_err", "H_r", "H_r_err", "e", "e_err",
		"eta_app", "eta_app_err", "Ca", "nu2d", "flags", "cells_ht", "n_R", "R_min",
		"R_max", "Ht_spread", "Q_rbc_slope", "Q_rbc_chi2", "H_r_slope", "H_r_chi2",
		"e_slope", "e_chi2", "Q_T", "Q_T_err", "Q_T_slope", "Q_T_chi2"};
	enum { NCOL = sizeof cols / sizeof *cols };
	const struct hct_extrap_opts o = hct_extrap_opts_default();
	struct hct_calib_point *pts = NULL;
	struct hct_extrap_row *xr = NULL;
	struct hct_extrap_result res = {0};
	struct origin *org = NULL;
	double *ca = NULL, *nu = NULL;
	struct input *in = calloc(nin, sizeof *in);
	size_t n = 0;
	int r = 0, st;

	if (!in)
		return hct_front_failf(&fe, 1, "no memory");
	for (size_t k = 0; k < nin; k++) {
		in[k].path = files[k];
		if ((r = read_input(&in[k], &pts, &org, &ca, &nu, &n, &xr)))
			goto out;
	}
	res.group = malloc((n ? n : 1) * sizeof *res.group);
	res.dropped = malloc((n ? n : 1) * sizeof *res.dropped);
	if (!res.group || !res.dropped) {
		r = hct_front_failf(&fe, 1, "no memory");
		goto out;
	}
	if ((st = hct_extrap_groups(xr, n, &o, &res))) {
		char a[600], b[600];
		const int code = st == HCT_EINVAL ? 2 : 1;
		if (res.bad_row >= 0 && res.bad_row2 >= 0)
			r = hct_front_failf(&fe, code, "%s and %s: %s",
					    where(org, res.bad_row, a, sizeof a),
					    where(org, res.bad_row2, b, sizeof b), hct_errmsg());
		else if (res.bad_row >= 0)
			r = hct_front_failf(&fe, code, "%s: %s", where(org, res.bad_row, a, sizeof a),
					    hct_errmsg());
		else
			r = hct_front_fail(&fe, code);
		goto out;
	}

	for (size_t g = 0; g < res.ngroup; g++)
		if (!(res.group[g].fit[HCT_EXTRAP_QT].y_inf > 0)) {
			const struct hct_extrap_fit *f = &res.group[g].fit[HCT_EXTRAP_QT];
			r = hct_front_failf(&fe, 1, "asked H_t = %.10g: the total flux Q_T/Q_0 "
					    "extrapolates to %.4g +- %.3g, not above 0: no eta_app "
					    "there (the 1/R law fails; chi2 = %.4g with %zu dof)",
					    res.group[g].ht, f->y_inf, f->y_inf_err, f->chi2, f->dof);
			goto out;
		}

	const struct report rep = {NULL, NULL, 0, in, nin};
	struct hct_table t;
	struct hct_front_kind spread = {.what = "runs of one asked H_t whose actual H_t spread "
						"by more than 0.01", .over = "asked H_t"};
	char law_what[80];
	snprintf(law_what, sizeof law_what, "the 1/R law fails (chi2 with p < %g)", o.p_min);
	struct hct_front_kind law = {.what = law_what, .over = "asked H_t"};
	if (hct_front_table(&fe, &t, true)) {
		r = hct_front_fail(&fe, 1);
		goto out;
	}
	hct_table_comment(&t, "%s %s: hct-lbm runs extrapolated to infinite resolution "
			  "(--extrapolate), %zu runs, one row per asked H_t", fe.prog, HCT_VERSION, n);
	comment_block(&t, &rep, provenance);
	hct_table_comment(&t, "law: y = y_inf + a/R for y = Q_rbc/Q_0, H_r, e/R and Q_T/Q_0, "
			  "fitted to the runs of each asked H_t at n_R resolutions R (lattice "
			  "units) by least squares weighted by their errors; y_inf's error from the "
			  "%s; chi2 with n_R - 2 dof (n_R = 2: 0 dof, the law not tested)",
			  scale ? "covariance scaled by sqrt(max(1, chi2/dof)) of its observable "
				  "and H_t (--scale-errors)"
				: "unscaled covariance");
	hct_table_comment(&t, "channel: W/R = %.10g of the finest R = %.10g (every run's W/R "
			  "within the rounding of W to whole lattice units, 0.5/R), Ca = %.10g, "
			  "nu2d = %.10g", res.w_over_r, res.r_finest, res.ca, res.nu2d);
	hct_table_comment(&t, "rows in units of R: R = 1, W = W/R, Q_0 = 1, Q_rbc = (Q_rbc/Q_0)_inf, "
			  "e = (e/R)_inf, H_r its limit, Q_T = (Q_T/Q_0)_inf, eta_app = 1/Q_T with "
			  "the error Q_T_err/Q_T^2; Ht = cells_ht = the asked "
			  "H_t; flags = or of the runs' flags; n_R resolutions from R_min to R_max; "
			  "Ht_spread = max - min of the runs' actual H_t; *_slope = a and *_chi2 = "
			  "chi2 of each observable's law");
	if (res.ndropped) {
		char list[2000];
		size_t len = 0;
		list[0] = '\0';
		for (size_t k = 0; k < res.ndropped; k++) {
			if (len + 40 >= sizeof list) {   /* room for ", ..." left */
				snprintf(list + len, sizeof list - len, ", ...");
				break;
			}
			len += (size_t)snprintf(list + len, sizeof list - len, "%s%.10g",
						k ? ", " : "", res.dropped[k]);
		}
		hct_table_comment(&t, "dropped: %zu asked H_t with runs at one R only: %s",
				  res.ndropped, list);
		hct_front_warn(&fe, "%zu asked H_t dropped, with runs at one R only: %s",
			       res.ndropped, list);
	}
	for (size_t g = 0; g < res.ngroup; g++) {
		const struct hct_extrap_group *gr = &res.group[g];
		char msg[400];
		if (gr->ht_spread > 0.01) {
			snprintf(msg, sizeof msg, "asked H_t = %.10g: the runs' H_t spread by %.4g "
				 "(the rounding of the number of cells differs with R)", gr->ht,
				 gr->ht_spread);
			hct_table_comment(&t, "note: %s", msg);
			hct_front_kind_add(&spread, gr->ht, msg);
		}
		for (int j = 0; j < HCT_EXTRAP_NOBS; j++) {
			const struct hct_extrap_fit *f = &gr->fit[j];
			if (f->dof == 0 || !(f->p_value < o.p_min))
				continue;
			int len = snprintf(msg, sizeof msg, "%s at asked H_t = %.10g: chi2 = %.4g "
					   "with %zu dof (p = %.3g)", hct_extrap_obs_name[j], gr->ht,
					   f->chi2, f->dof, f->p_value);
			const struct hct_extrap_fit *tl = &gr->tail[j];
			if (gr->from_r[j] > 0)
				snprintf(msg + len, sizeof msg - (size_t)len, "; from R = %.10g on it "
					 "holds (chi2 = %.4g with %zu dof, %zu resolutions)",
					 gr->from_r[j], tl->chi2, tl->dof, tl->n_r);
			else if (isnan(gr->from_r[j]))
				snprintf(msg + len, sizeof msg - (size_t)len, "; it fails from every "
					 "R that leaves three resolutions too");
			hct_table_comment(&t, "note: the 1/R law fails for %s", msg);
			hct_front_kind_add(&law, gr->ht, msg);
		}
	}
	hct_front_kind_report(&fe, &spread);
	hct_front_kind_report(&fe, &law);
	hct_table_columns(&t, NCOL, cols);
	st = HCT_OK;
	for (size_t g = 0; g < res.ngroup && !st; g++) {
		const struct hct_extrap_group *gr = &res.group[g];
		const struct hct_extrap_fit *f = gr->fit;
		const double qt = f[HCT_EXTRAP_QT].y_inf;
		double err[HCT_EXTRAP_NOBS];
		for (int j = 0; j < HCT_EXTRAP_NOBS; j++)
			err[j] = f[j].y_inf_err * (scale ? hct_calib_err_scale(f[j].chi2, f[j].dof) : 1);
		const double row[NCOL] = {
			gr->ht, 1, res.w_over_r, 1,
			f[HCT_EXTRAP_Q].y_inf, err[HCT_EXTRAP_Q],
			f[HCT_EXTRAP_HR].y_inf, err[HCT_EXTRAP_HR],
			f[HCT_EXTRAP_E].y_inf, err[HCT_EXTRAP_E],
			1 / qt, err[HCT_EXTRAP_QT] / (qt * qt),
			res.ca, res.nu2d, (double)gr->flags, gr->ht, (double)gr->nrows,
			gr->r_min, gr->r_max, gr->ht_spread,
			f[HCT_EXTRAP_Q].a, f[HCT_EXTRAP_Q].chi2, f[HCT_EXTRAP_HR].a,
			f[HCT_EXTRAP_HR].chi2, f[HCT_EXTRAP_E].a, f[HCT_EXTRAP_E].chi2,
			qt, err[HCT_EXTRAP_QT], f[HCT_EXTRAP_QT].a, f[HCT_EXTRAP_QT].chi2};
		st = hct_table_row(&t, row);
	}
	r = hct_front_commit(&fe, &t, st, 1);
out:
	free(pts);
	free(xr);
	free(org);
	free(ca);
	free(nu);
	free(in);
	free(res.group);
	free(res.dropped);
	return r;
}

int main(int argc, char **argv)
{
	enum { OPT_WINDOW = 1000, OPT_TOL, OPT_MAXITER, OPT_FIX, OPT_START, OPT_MIXED, OPT_EXTRAP,
	       OPT_SCALE };
	static const struct option longopts[] = {
		{"fix", required_argument, NULL, OPT_FIX},
		{"start", required_argument, NULL, OPT_START},
		{"radius-um", required_argument, NULL, 'R'},
		{"allow-mixed", no_argument, NULL, OPT_MIXED},
		{"output", required_argument, NULL, 'o'},
		{"window", required_argument, NULL, OPT_WINDOW},
		{"tol", required_argument, NULL, OPT_TOL},
		{"maxiter", required_argument, NULL, OPT_MAXITER},
		{"extrapolate", no_argument, NULL, OPT_EXTRAP},
		{"scale-errors", no_argument, NULL, OPT_SCALE},
		{"quiet", no_argument, NULL, 'q'},
		{"help", no_argument, NULL, 'h'},
		{"version", no_argument, NULL, 'V'},
		{NULL, 0, NULL, 0},
	};
	static const char shortopts[] = "R:o:qhV";
	static const struct hct_bounds radius_b = {"--radius-um", 0, NAN, true, false};
	static const struct hct_bounds tol_b = {"--tol", 0, 1e-2, true, false};
	struct hct_calib_opts o = hct_calib_opts_default();
	double radius = 2.7, fixval[HCT_CALIB_NPAR] = {NAN, NAN, NAN};
	const char *radius_arg = NULL, *output = NULL, *fit_opt = NULL;
	bool extrap = false, scale = false;
	struct hct_calib_point *pts = NULL;
	struct hct_calib_resid *res = NULL;
	struct origin *org = NULL;
	double *ca = NULL, *nu = NULL, *wr = NULL;
	struct input *in = NULL;
	size_t n = 0, nin = 0;
	long l;
	int c, r = 0;

	hct_front_init(&fe, "hct-calibrate");
	opterr = 0;
	while ((c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
		int j;
		double v;
		/* the fit's own options, which --extrapolate refuses */
		for (const struct option *lo = longopts; lo->name && !fit_opt; lo++)
			if (lo->val == c && c != 'h' && c != 'V' && c != 'q' && c != OPT_EXTRAP &&
			    c != OPT_SCALE)
				fit_opt = lo->name;
		switch (c) {
		case 'h':
			help();
			return hct_front_written(&fe);
		case 'V':
			return hct_front_version(&fe);
		case OPT_FIX:
			if ((r = name_value("--fix", optarg, strlen(optarg), false, &j, &v)))
				return r;
			o.fixed[j] = true;
			if (!isnan(v))
				fixval[j] = v;
			break;
		case OPT_START:
			for (const char *s = optarg;; ) {
				size_t len = strcspn(s, ",");
				if ((r = name_value("--start", s, len, true, &j, &v)))
					return r;
				o.start[j] = v;
				if (!s[len])
					break;
				s += len + 1;
			}
			break;
		case 'R': radius_arg = optarg; break;
		case OPT_MIXED: o.allow_mixed = true; break;
		case 'o': output = optarg; break;
		case 'q': fe.quiet = true; break;
		case OPT_EXTRAP: extrap = true; break;
		case OPT_SCALE: scale = true; break;
		case OPT_WINDOW:
			if (hct_parse_long(optarg, &l) || l < 1 || l > 1000)
				return hct_front_usage(&fe, "--window: '%s' is not an integer in 1..1000",
						       optarg);
			o.data_halfwidth = (int)l;
			break;
		case OPT_TOL:
			if (hct_parse_bounded(optarg, &tol_b, &o.xtol))
				return hct_front_usage(&fe, "%s", hct_errmsg());
			o.gtol = o.xtol;
			break;
		case OPT_MAXITER:
			if (hct_parse_long(optarg, &l) || l < 1 || l > 1000000)
				return hct_front_usage(&fe, "--maxiter: '%s' is not an integer in "
						       "1..1000000", optarg);
			o.maxiter = (int)l;
			break;
		case '?':
		default:
			return hct_front_bad_option(&fe, argv[optind - 1], shortopts);
		}
	}
	if (extrap && fit_opt)
		return hct_front_usage(&fe, "--extrapolate takes none of the fit's options "
				       "(--%s): fit its table in a second run", fit_opt);
	if (scale && !extrap)
		return hct_front_usage(&fe, "--scale-errors is an option of --extrapolate (the "
				       "fit prints its scaled errors beside the others)");
	if (optind >= argc)
		return hct_front_usage(&fe, "no input file (a summary.tsv of an hct-lbm run)");
	if (extrap)
		return extrapolate(argv + optind, (size_t)(argc - optind), scale);
	if (radius_arg && hct_parse_bounded(radius_arg, &radius_b, &radius))
		return hct_front_usage(&fe, "%s", hct_errmsg());
	/* held values: given, else the start, else the two-fluid defaults */
	for (int j = 0; j < HCT_CALIB_NPAR; j++)
		if (o.fixed[j]) {
			const double def[HCT_CALIB_NPAR] = {2.0 / radius, 2.5, 1.0};
			o.start[j] = !isnan(fixval[j]) ? fixval[j] : !isnan(o.start[j]) ? o.start[j]
											 : def[j];
		}

	nin = (size_t)(argc - optind);
	if (!(in = calloc(nin, sizeof *in)))
		return hct_front_failf(&fe, 1, "no memory");
	for (size_t k = 0; k < nin; k++) {
		in[k].path = argv[optind + (int)k];
		if ((r = read_input(&in[k], &pts, &org, &ca, &nu, &n, NULL)))
			goto out;
	}
	if (!(res = malloc(n * sizeof *res)) || !(wr = malloc(n * sizeof *wr))) {
		r = hct_front_failf(&fe, 1, "no memory");
		goto out;
	}
	for (size_t i = 0; i < n; i++)
		wr[i] = pts[i].w_over_r;
	if (!o.allow_mixed && ((r = check_same("W/R", wr, org, n)) ||
			       (r = check_same("Ca", ca, org, n)) ||
			       (r = check_same("nu2d", nu, org, n))))
		goto out;
	if ((r = check_twins(pts, org, ca, nu, n)))
		goto out;

	struct hct_calib_fit fit;
	int st = hct_calib_fit(pts, n, &o, &fit, res);
	if (st) {
		const int code = st == HCT_EINVAL || st == HCT_EDOMAIN ? 2 : 1;
		if (fit.bad_point >= 0)
			r = hct_front_failf(&fe, code, "%s:%ld: %s", org[fit.bad_point].file,
					    org[fit.bad_point].line, hct_errmsg());
		else
			r = hct_front_fail(&fe, code);
		goto out;
	}

	const struct report rep = {&fit, &o, radius, in, nin};
	static const char *const cols[] = {"Ht", "W_R", "Q_rbc", "Q_rbc_err", "Q_model", "r_Q",
					   "H_r", "H_r_err", "H_r_model", "r_Hr", "e", "e_err",
					   "e_model", "r_e", "used"};
	struct hct_table t;
	char first[600];
	unsigned flagged = 0;
	if (hct_front_table(&fe, &t, true)) {
		r = hct_front_fail(&fe, 1);
		goto out;
	}
	for (size_t k = 0; k < nin; k++)
		flagged += in[k].flagged;
	hct_table_comment(&t, "%s %s: the slit two-fluid model fitted to %zu %s", fe.prog,
			  HCT_VERSION, fit.npoints, fit.npoints == 1 ? "run" : "runs");
	comment_block(&t, &rep, provenance);
	hct_table_comment(&t, "model: slit of width W, layer e = e0 (1 - H_t/H_m) at each wall, "
			  "core viscosity (1 - H/H_m)^(-[eta] H_m); lengths over the cells' radius "
			  "R = %.10g um", radius);
	hct_table_comment(&t, "fit: weighted least squares of (model - data)/err over Q_rbc/Q_0, "
			  "H_r and e/R (GSL trust region, Levenberg-Marquardt; central-difference "
			  "Jacobian); %zu residuals, %zu free parameters, %d iterations%s", fit.nres,
			  fit.nfree, fit.iterations, fit.nfree == 0 ? " (all held)" : fit.info == 1 ?
			  ", stopped by the step test" : fit.info == 2 ? ", stopped by the gradient "
			  "test" : ", stopped by the change of chi2");
	comment_block(&t, &rep, estimates);
	if ((st = optima(&t, pts, n, &rep, first, sizeof first))) {
		r = hct_front_commit(&fe, &t, st, 1);
		goto out;
	}
	if (flagged) {
		const char *v = flagged == 1 ? "run has" : "runs have";
		hct_table_comment(&t, "note: %u %s nonzero flags: their errors are conservative "
				  "ones (run longer)", flagged, v);
		hct_front_warn(&fe, "%u %s nonzero flags: their errors are conservative ones",
			       flagged, v);
	}
	for (int j = 0; j < HCT_CALIB_NPAR; j++)
		if (fit.at_bound[j])
			hct_front_warn(&fe, "%s = %.10g%s is on its bound: its error is not a "
				       "normal one", PNAME[j], fit.theta[j] * (j ? 1 : radius),
				       j ? "" : " um");
	if (fit.p_value < 1e-3) {
		hct_table_comment(&t, "note: chi2/dof = %.4g (p = %.3g): the error bars or the model "
				  "do not describe the data; the unscaled errors assume they do, "
				  "the scaled ones measure the errors by the scatter", fit.chi2_dof,
				  fit.p_value);
		hct_front_warn(&fe, "chi2/dof = %.4g (p = %.3g): the error bars or the model do "
			       "not describe the data", fit.chi2_dof, fit.p_value);
	}
	hct_table_comment(&t, "rows: one per run; r_* = (model - data)/err; e in units of R; "
			  "used = 1 Q_rbc + 2 H_r + 4 e (the observables fitted; 0 for a missing "
			  "one's value)");
	hct_table_columns(&t, sizeof cols / sizeof *cols, cols);
	for (size_t i = 0; i < n && !st; i++) {
		const struct hct_calib_point *p = &pts[i];
		const struct hct_calib_resid *q = &res[i];
		const unsigned u = q->used;
#define OBS(bit, x) ((u & (bit)) ? (x) : 0.0)
		double row[] = {p->ht, p->w_over_r, OBS(1, p->q_rbc), OBS(1, p->q_rbc_err), q->q_rbc,
				q->r_q, OBS(2, p->h_r), OBS(2, p->h_r_err), q->h_r, q->r_hr,
				OBS(4, p->e), OBS(4, p->e_err), q->e, q->r_e, (double)u};
#undef OBS
		st = hct_table_row(&t, row);
	}
	if (st) {
		r = hct_front_commit(&fe, &t, st, 1);
		goto out;
	}
	if (output && (r = write_params(output, &rep, first[0] ? first : NULL))) {
		hct_table_discard(&t);
		goto out;
	}
	r = hct_front_commit(&fe, &t, HCT_OK, 1);
out:
	free(pts);
	free(res);
	free(org);
	free(ca);
	free(nu);
	free(wr);
	free(in);
	return r;
}
