/* hct-calibrate — the slit two-fluid model's cell-free layer e0,
 * intrinsic viscosity [eta] and maximal packing H_m fitted to hct-lbm
 * runs with cells (their summary.tsv files, or a table of such rows),
 * weighted by the runs' error bars; a parameter file for hct-twofluid
 * and hct-network out.  Rows in, points made (lengths over the cell
 * radius R, fit/runs.h), fit (fit/calibrate.h), tables and the file out.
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
#include "fit/runs.h"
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

/* Where each run came from. */
struct origin {
	const char *file;
	long line;
};

struct input {
	const char *path;
	char sha[65];
	size_t rows;
	unsigned flagged;   /* rows whose flags column is not 0 */
	bool ht_rounded;    /* --extrapolate: no cells_ht, the asked H_t from Ht */
};

/* parse_args(): go on with the run (any other value is the exit status). */
#define GO_ON (-1)

/* What the options ask. */
struct args {
	struct hct_calib_opts o;
	double radius;          /* -R, um */
	const char *output;     /* -o, or NULL */
	bool extrap, scale;
	char **files;
	size_t nfiles;
	/* as given, for finish_args() */
	double fixval[HCT_CALIB_NPAR];   /* --fix NAME=VALUE, NAN without one */
	const char *radius_arg;
	const char *fit_opt;    /* the first of the fit's options, which --extrapolate refuses */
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

/* ---- the runs read ---- */

/* The columns of a summary: those every row must have, then the ones
 * read when present (Ca, nu2d, flags) and those of --extrapolate. */
enum { C_HT, C_R, C_W, C_Q0, C_Q, C_QE, C_HR, C_HRE, C_E, C_EE, NNEED,
       C_CA = NNEED, C_NU, C_FL, C_ETA, C_ETAE, C_ASKED, C_L, C_NCELL, NCOL };

static const char *const COLUMN[NCOL] = {
	"Ht", "R", "W", "Q_0", "Q_rbc", "Q_rbc_err", "H_r", "H_r_err", "e", "e_err",
	"Ca", "nu2d", "flags", "eta_app", "eta_app_err", "cells_ht", "L", "N_cells"};

/* The rows of every file: the fit's points (none with --extrapolate),
 * the runs (for a fit their identity, which the checks compare; with
 * --extrapolate what is extrapolated) and where each came from. */
struct runs {
	bool extrap;
	struct hct_calib_point *pts;
	struct hct_extrap_row *xr;
	struct origin *org;
	size_t n;
	struct input *in;
	size_t nin;
};

/* --extrapolate: the columns it needs beyond the fit's (col, as
 * find_columns() found them), and where the asked H_t comes from. */
static int extrap_columns(struct input *in, const struct hct_tabread *t, const long *col)
{
	static const int need[] = {C_CA, C_NU, C_ETA, C_ETAE};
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
		if (col[need[k]] < 0)
			return hct_front_failf(&fe, 2, "%s: no column %s: --extrapolate needs the "
					       "summaries of hct-lbm runs with cells", in->path,
					       COLUMN[need[k]]);
	in->ht_rounded = col[C_ASKED] < 0;
	if (in->ht_rounded && (col[C_L] < 0 || col[C_NCELL] < 0))
		return hct_front_failf(&fe, 2, "%s: no column cells_ht (the asked H_t), nor L and "
				       "N_cells to tell it from Ht", in->path);
	return 0;
}

/* col[k]: the index of column COLUMN[k] in t, or -1. */
static int find_columns(struct input *in, const struct hct_tabread *t, bool extrap, long *col)
{
	for (int k = 0; k < NCOL; k++)
		col[k] = hct_tabread_col(t, COLUMN[k]);
	for (int k = 0; k < NNEED; k++)
		if (col[k] < 0)
			return hct_front_failf(&fe, 2, "%s: no column %s: not a summary of an "
					       "hct-lbm run with cells", in->path, COLUMN[k]);
	return extrap ? extrap_columns(in, t, col) : 0;
}

/* Row i's numbers, NAN for a column the table does not have. */
static struct hct_runs_row row_at(const struct hct_tabread *t, size_t i, const long *col)
{
	double v[NCOL];
	for (int k = 0; k < NCOL; k++)
		v[k] = col[k] >= 0 ? hct_tabread_at(t, i, (size_t)col[k]) : NAN;
	return (struct hct_runs_row){
		.ht = v[C_HT], .r = v[C_R], .w = v[C_W], .q0 = v[C_Q0], .q_rbc = v[C_Q],
		.q_rbc_err = v[C_QE], .h_r = v[C_HR], .h_r_err = v[C_HRE], .e = v[C_E],
		.e_err = v[C_EE], .ca = v[C_CA], .nu2d = v[C_NU], .flags = v[C_FL],
		.eta_app = v[C_ETA], .eta_app_err = v[C_ETAE], .ht_asked = v[C_ASKED],
		.l = v[C_L], .n_cells = v[C_NCELL]};
}

/* rs grown to hold add more runs. */
static int grow(struct runs *rs, size_t add, const char *path)
{
	const size_t m = rs->n + add;
	struct hct_calib_point *p = rs->extrap ? NULL : realloc(rs->pts, m * sizeof *p);
	if (p)
		rs->pts = p;
	struct hct_extrap_row *x = p || rs->extrap ? realloc(rs->xr, m * sizeof *x) : NULL;
	if (x)
		rs->xr = x;
	struct origin *o = x ? realloc(rs->org, m * sizeof *o) : NULL;
	if (o)
		rs->org = o;
	if (!o)
		return hct_front_failf(&fe, 1, "no memory for the rows of %s", path);
	return 0;
}

/* Row i of t as run rs->n + i (fit/runs.h), or 2 with the reason after
 * the row's file and line. */
static int add_row(struct input *in, const struct hct_tabread *t, size_t i, const long *col,
		   struct runs *rs)
{
	const struct hct_runs_row row = row_at(t, i, col);
	const size_t k = rs->n + i;
	const int st = rs->extrap ? hct_runs_to_extrap(&row, &rs->xr[k])
				  : hct_runs_to_point(&row, &rs->pts[k], &rs->xr[k]);
	if (st)
		return hct_front_failf(&fe, 2, "%s:%ld: %s", in->path, t->line[i], hct_errmsg());
	rs->org[k] = (struct origin){in->path, t->line[i]};
	if (rs->xr[k].flags)
		in->flagged++;
	return 0;
}

/* The rows of one file appended to rs. */
static int read_input(struct input *in, struct runs *rs)
{
	struct hct_tabread t;
	long col[NCOL];
	if (hct_sha256_file(in->path, in->sha) || hct_tabread_file(in->path, &t))
		return hct_front_fail(&fe, 2);
	int r = find_columns(in, &t, rs->extrap, col);
	if (!r)
		r = grow(rs, t.nrow, in->path);
	for (size_t i = 0; i < t.nrow && !r; i++)
		r = add_row(in, &t, i, col, rs);
	if (!r) {
		in->rows = t.nrow;
		rs->n += t.nrow;
	}
	hct_tabread_free(&t);
	return r;
}

/* The runs of the nin files (rs released by runs_free() in any case). */
static int read_runs(char **files, size_t nin, bool extrap, struct runs *rs)
{
	int r;
	*rs = (struct runs){.extrap = extrap, .nin = nin};
	if (!(rs->in = calloc(nin, sizeof *rs->in)))
		return hct_front_failf(&fe, 1, "no memory");
	for (size_t k = 0; k < nin; k++) {
		rs->in[k].path = files[k];
		if ((r = read_input(&rs->in[k], rs)))
			return r;
	}
	return 0;
}

static void runs_free(struct runs *rs)
{
	free(rs->pts);
	free(rs->xr);
	free(rs->org);
	free(rs->in);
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

/* One fit is of one W/R, Ca and nu2d, unless mixing is allowed. */
static int check_channel(const struct runs *rs, double rtol)
{
	struct hct_runs_mixed m;
	if (!hct_runs_check_same(rs->xr, rs->n, rtol, &m))
		return 0;
	const char *what = hct_runs_channel_name[m.which];
	const struct origin *a = &rs->org[m.row], *b = &rs->org[0];
	return hct_front_failf(&fe, 2, "%s:%ld: %s = %.10g differs from %s = %.10g of %s:%ld: "
			       "one fit is of one W/R, Ca and nu2d (--allow-mixed fits them "
			       "together)", a->file, a->line, what, m.v, what, m.v0, b->file,
			       b->line);
}

/* The same run twice (a file given twice, or a run in two tables) would
 * count twice: runs at one R and H_t of one channel are found as
 * --extrapolate finds two runs at one R and asked H_t. */
static int check_twins(const struct runs *rs)
{
	const struct hct_extrap_opts o = hct_extrap_opts_default();
	long a, b;
	char x[600], y[600];
	const int st = hct_extrap_twins(rs->xr, rs->n, &o, &a, &b);
	if (st && a >= 0)
		return hct_front_failf(&fe, 2, "%s and %s: two runs at R = %.10g and H_t = %.10g "
				       "of one channel, counted twice (the same run given twice? "
				       "to average repeated runs, join them into one first)",
				       where(rs->org, a, x, sizeof x),
				       where(rs->org, b, y, sizeof y), rs->xr[b].r, rs->xr[b].ht);
	return st ? hct_front_fail(&fe, 1) : 0;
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

/* The optimum line of the m points grp of one width (that of the first):
 * the model's H_o with its error beside the data's. */
static int optimum_line(const struct hct_calib_point *grp, size_t m, const struct report *r,
			char *line, size_t size)
{
	const double w = grp[0].w_over_r;
	struct hct_calib_optimum mo;
	struct hct_calib_data_optimum d;
	char data[300];
	int st;
	if ((st = hct_calib_model_optimum(r->fit, r->opts, w, &mo)))
		return st;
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
	snprintf(line, size, "optimum at W/R = %.6g (W = %.6g um): H_o model %.6g +- "
		 "%.3g (+- %.3g scaled%s; Q_rbc/Q_0 = %.6g%s), %s", w, w * r->radius, mo.ho,
		 mo.ho_err, ho_err_scaled, r->fit->err_scale > 1 ? " by sqrt(chi2/dof)" :
		 " by 1: chi2/dof <= 1", mo.q_opt, mo.edge ? ", on the end of the admissible "
		 "H_t" : "", data);
	return HCT_OK;
}

/* Each distinct width once (fit/runs.h), one line each.  The first line
 * is also the parameter file's. */
static int optima(struct hct_table *t, const struct hct_calib_point *pts, size_t n,
		  const struct report *r, char *first, size_t size)
{
	struct hct_calib_point *grp = malloc(n * sizeof *grp);
	size_t *group = malloc(n * sizeof *group);
	int st = HCT_OK;
	first[0] = '\0';
	if (!grp || !group) {
		free(grp);
		free(group);
		return hct_error(HCT_ENOMEM, "no memory for the optima");
	}
	const size_t ng = hct_runs_group_widths(pts, n, r->opts->w_rtol, group);
	for (size_t g = 0; g < ng && !st; g++) {
		char line[600];
		size_t m = 0;
		for (size_t i = 0; i < n; i++)
			if (group[i] == g)
				grp[m++] = pts[i];
		if ((st = optimum_line(grp, m, r, line, sizeof line)))
			break;
		if (!first[0])
			snprintf(first, size, "%s", line);
		st = hct_table_comment(t, "%s", line);
	}
	free(grp);
	free(group);
	return st;
}


/* ---- the fit ---- */

/* The fit of the runs' points; a failure named by the run it is about:
 * 2 for bad input (HCT_EINVAL, HCT_EDOMAIN), else 1. */
static int fit_runs(const struct runs *rs, const struct hct_calib_opts *o,
		    struct hct_calib_fit *fit, struct hct_calib_resid *res)
{
	const int st = hct_calib_fit(rs->pts, rs->n, o, fit, res);
	if (!st)
		return 0;
	const int code = st == HCT_EINVAL || st == HCT_EDOMAIN ? 2 : 1;
	if (fit->bad_point < 0)
		return hct_front_fail(&fe, code);
	const struct origin *at = &rs->org[fit->bad_point];
	return hct_front_failf(&fe, code, "%s:%ld: %s", at->file, at->line, hct_errmsg());
}

/* The comments above the optima: what ran on what, the model, the
 * method and the estimates. */
static void fit_header(struct hct_table *t, const struct report *rep)
{
	const struct hct_calib_fit *fit = rep->fit;
	hct_table_comment(t, "%s %s: the slit two-fluid model fitted to %zu %s", fe.prog,
			  HCT_VERSION, fit->npoints, fit->npoints == 1 ? "run" : "runs");
	comment_block(t, rep, provenance);
	hct_table_comment(t, "model: slit of width W, layer e = e0 (1 - H_t/H_m) at each wall, "
			  "core viscosity (1 - H/H_m)^(-[eta] H_m); lengths over the cells' radius "
			  "R = %.10g um", rep->radius);
	const char *stop = fit->nfree == 0 ? " (all held)"
			   : fit->info == 1 ? ", stopped by the step test"
			   : fit->info == 2 ? ", stopped by the gradient test"
					    : ", stopped by the change of chi2";
	hct_table_comment(t, "fit: weighted least squares of (model - data)/err over Q_rbc/Q_0, "
			  "H_r and e/R (GSL trust region, Levenberg-Marquardt; central-difference "
			  "Jacobian); %zu residuals, %zu free parameters, %d iterations%s",
			  fit->nres, fit->nfree, fit->iterations, stop);
	comment_block(t, rep, estimates);
}

/* The notes after the optima, and their warnings: runs with flags,
 * estimates on their bounds, a chi2 that the errors do not explain. */
static void fit_notes(struct hct_table *t, const struct report *rep)
{
	const struct hct_calib_fit *fit = rep->fit;
	unsigned flagged = 0;
	for (size_t k = 0; k < rep->nin; k++)
		flagged += rep->in[k].flagged;
	if (flagged) {
		const char *v = flagged == 1 ? "run has" : "runs have";
		hct_table_comment(t, "note: %u %s nonzero flags: their errors are conservative "
				  "ones (run longer)", flagged, v);
		hct_front_warn(&fe, "%u %s nonzero flags: their errors are conservative ones",
			       flagged, v);
	}
	for (int j = 0; j < HCT_CALIB_NPAR; j++)
		if (fit->at_bound[j])
			hct_front_warn(&fe, "%s = %.10g%s is on its bound: its error is not a "
				       "normal one", PNAME[j],
				       fit->theta[j] * (j ? 1 : rep->radius), j ? "" : " um");
	if (fit->p_value < 1e-3) {
		hct_table_comment(t, "note: chi2/dof = %.4g (p = %.3g): the error bars or the "
				  "model do not describe the data; the unscaled errors assume they "
				  "do, the scaled ones measure the errors by the scatter",
				  fit->chi2_dof, fit->p_value);
		hct_front_warn(&fe, "chi2/dof = %.4g (p = %.3g): the error bars or the model do "
			       "not describe the data", fit->chi2_dof, fit->p_value);
	}
}

/* One row per run: its data, the model there, the residuals. */
static int fit_rows(struct hct_table *t, const struct runs *rs, const struct hct_calib_resid *res)
{
	static const char *const cols[] = {"Ht", "W_R", "Q_rbc", "Q_rbc_err", "Q_model", "r_Q",
					   "H_r", "H_r_err", "H_r_model", "r_Hr", "e", "e_err",
					   "e_model", "r_e", "used"};
	int st = HCT_OK;
	hct_table_comment(t, "rows: one per run; r_* = (model - data)/err; e in units of R; "
			  "used = 1 Q_rbc + 2 H_r + 4 e (the observables fitted; 0 for a missing "
			  "one's value)");
	hct_table_columns(t, sizeof cols / sizeof *cols, cols);
	for (size_t i = 0; i < rs->n && !st; i++) {
		const struct hct_calib_point *p = &rs->pts[i];
		const struct hct_calib_resid *q = &res[i];
		const unsigned u = q->used;
#define OBS(bit, x) ((u & (bit)) ? (x) : 0.0)
		double row[] = {p->ht, p->w_over_r, OBS(1, p->q_rbc), OBS(1, p->q_rbc_err),
				q->q_rbc, q->r_q, OBS(2, p->h_r), OBS(2, p->h_r_err), q->h_r,
				q->r_hr, OBS(4, p->e), OBS(4, p->e_err), q->e, q->r_e, (double)u};
#undef OBS
		st = hct_table_row(t, row);
	}
	return st;
}

/* The fit's table on stdout, and its parameter file when output is
 * given: both or neither. */
static int write_fit(const struct args *a, const struct runs *rs,
		     const struct hct_calib_fit *fit, const struct hct_calib_resid *res)
{
	const struct report rep = {fit, &a->o, a->radius, rs->in, rs->nin};
	struct hct_table t;
	char first[600];
	int st, r;
	if (hct_front_table(&fe, &t, true))
		return hct_front_fail(&fe, 1);
	fit_header(&t, &rep);
	if ((st = optima(&t, rs->pts, rs->n, &rep, first, sizeof first)))
		return hct_front_commit(&fe, &t, st, 1);
	fit_notes(&t, &rep);
	if ((st = fit_rows(&t, rs, res)))
		return hct_front_commit(&fe, &t, st, 1);
	if (a->output && (r = write_params(a->output, &rep, first[0] ? first : NULL))) {
		hct_table_discard(&t);
		return r;
	}
	return hct_front_commit(&fe, &t, HCT_OK, 1);
}

/* The runs of the files fitted: one channel (unless mixing is allowed),
 * no run twice. */
static int calibrate(const struct args *a)
{
	struct runs rs;
	struct hct_calib_resid *res = NULL;
	struct hct_calib_fit fit;
	int r = read_runs(a->files, a->nfiles, false, &rs);
	if (!r && !(res = malloc(rs.n * sizeof *res)))
		r = hct_front_failf(&fe, 1, "no memory");
	if (!r && !a->o.allow_mixed)
		r = check_channel(&rs, a->o.w_rtol);
	if (!r)
		r = check_twins(&rs);
	if (!r)
		r = fit_runs(&rs, &a->o, &fit, res);
	if (!r)
		r = write_fit(a, &rs, &fit, res);
	free(res);
	runs_free(&rs);
	return r;
}

/* ---- --extrapolate ---- */

/* The table's columns: those of runs (at R = 1), which the fit reads,
 * then the extrapolation's own. */
static const char *const XCOLS[] = {
	"Ht", "R", "W", "Q_0", "Q_rbc", "Q_rbc_err", "H_r", "H_r_err", "e", "e_err",
	"eta_app", "eta_app_err", "Ca", "nu2d", "flags", "cells_ht", "n_R", "R_min",
	"R_max", "Ht_spread", "Q_rbc_slope", "Q_rbc_chi2", "H_r_slope", "H_r_chi2",
	"e_slope", "e_chi2", "Q_T", "Q_T_err", "Q_T_slope", "Q_T_chi2"};
enum { NXCOL = sizeof XCOLS / sizeof *XCOLS };

/* hct_extrap_groups()'s failure st, named by the runs it is about: 2
 * for bad input (HCT_EINVAL), else 1. */
static int groups_failed(const struct runs *rs, const struct hct_extrap_result *res, int st)
{
	char a[600], b[600];
	const int code = st == HCT_EINVAL ? 2 : 1;
	if (res->bad_row >= 0 && res->bad_row2 >= 0)
		return hct_front_failf(&fe, code, "%s and %s: %s",
				       where(rs->org, res->bad_row, a, sizeof a),
				       where(rs->org, res->bad_row2, b, sizeof b), hct_errmsg());
	if (res->bad_row >= 0)
		return hct_front_failf(&fe, code, "%s: %s",
				       where(rs->org, res->bad_row, a, sizeof a), hct_errmsg());
	return hct_front_fail(&fe, code);
}

/* A total flux Q_T/Q_0 extrapolated to 0 or below has no eta_app: a
 * failed computation. */
static int check_total_flux(const struct hct_extrap_result *res)
{
	for (size_t g = 0; g < res->ngroup; g++) {
		const struct hct_extrap_fit *f = &res->group[g].fit[HCT_EXTRAP_QT];
		if (!(f->y_inf > 0))
			return hct_front_failf(&fe, 1, "asked H_t = %.10g: the total flux "
					       "Q_T/Q_0 extrapolates to %.4g +- %.3g, not above 0: "
					       "no eta_app there (the 1/R law fails; chi2 = %.4g "
					       "with %zu dof)", res->group[g].ht, f->y_inf,
					       f->y_inf_err, f->chi2, f->dof);
	}
	return 0;
}

/* The comments above the extrapolated rows: what ran on what, the law,
 * the channel, the columns' meaning. */
static void extrap_header(struct hct_table *t, const struct runs *rs,
			  const struct hct_extrap_result *res, bool scale)
{
	const struct report rep = {NULL, NULL, 0, rs->in, rs->nin};
	hct_table_comment(t, "%s %s: hct-lbm runs extrapolated to infinite resolution "
			  "(--extrapolate), %zu runs, one row per asked H_t", fe.prog, HCT_VERSION,
			  rs->n);
	comment_block(t, &rep, provenance);
	hct_table_comment(t, "law: y = y_inf + a/R for y = Q_rbc/Q_0, H_r, e/R and Q_T/Q_0, "
			  "fitted to the runs of each asked H_t at n_R resolutions R (lattice "
			  "units) by least squares weighted by their errors; y_inf's error from the "
			  "%s; chi2 with n_R - 2 dof (n_R = 2: 0 dof, the law not tested)",
			  scale ? "covariance scaled by sqrt(max(1, chi2/dof)) of its observable "
				  "and H_t (--scale-errors)"
				: "unscaled covariance");
	hct_table_comment(t, "channel: W/R = %.10g of the finest R = %.10g (every run's W/R "
			  "within the rounding of W to whole lattice units, 0.5/R), Ca = %.10g, "
			  "nu2d = %.10g", res->w_over_r, res->r_finest, res->ca, res->nu2d);
	hct_table_comment(t, "rows in units of R: R = 1, W = W/R, Q_0 = 1, Q_rbc = (Q_rbc/Q_0)_inf, "
			  "e = (e/R)_inf, H_r its limit, Q_T = (Q_T/Q_0)_inf, eta_app = 1/Q_T with "
			  "the error Q_T_err/Q_T^2; Ht = cells_ht = the asked "
			  "H_t; flags = or of the runs' flags; n_R resolutions from R_min to R_max; "
			  "Ht_spread = max - min of the runs' actual H_t; *_slope = a and *_chi2 = "
			  "chi2 of each observable's law");
}

/* The asked H_t with runs at one R only, dropped: a comment and a
 * warning. */
static void extrap_dropped(struct hct_table *t, const struct hct_extrap_result *res)
{
	char list[2000];
	size_t len = 0;
	if (!res->ndropped)
		return;
	list[0] = '\0';
	for (size_t k = 0; k < res->ndropped; k++) {
		if (len + 40 >= sizeof list) {   /* room for ", ..." left */
			snprintf(list + len, sizeof list - len, ", ...");
			break;
		}
		len += (size_t)snprintf(list + len, sizeof list - len, "%s%.10g", k ? ", " : "",
					res->dropped[k]);
	}
	hct_table_comment(t, "dropped: %zu asked H_t with runs at one R only: %s", res->ndropped,
			  list);
	hct_front_warn(&fe, "%zu asked H_t dropped, with runs at one R only: %s", res->ndropped,
		       list);
}

/* "OBS at asked H_t = ...: chi2 = ..." for observable j of gr, whose law
 * fails, and from which R on it holds. */
static void law_note(char *msg, size_t size, const struct hct_extrap_group *gr, int j)
{
	const struct hct_extrap_fit *f = &gr->fit[j], *tl = &gr->tail[j];
	int len = snprintf(msg, size, "%s at asked H_t = %.10g: chi2 = %.4g with %zu dof (p = "
			   "%.3g)", hct_extrap_obs_name[j], gr->ht, f->chi2, f->dof, f->p_value);
	if (gr->from_r[j] > 0)
		snprintf(msg + len, size - (size_t)len, "; from R = %.10g on it holds (chi2 = %.4g "
			 "with %zu dof, %zu resolutions)", gr->from_r[j], tl->chi2, tl->dof,
			 tl->n_r);
	else if (isnan(gr->from_r[j]))
		snprintf(msg + len, size - (size_t)len, "; it fails from every R that leaves three "
			 "resolutions too");
}

/* The notes of each asked H_t, as comments: its runs' H_t spread by
 * more than 0.01, a law that fails (p < p_min); each kind warned once. */
static void extrap_notes(struct hct_table *t, const struct hct_extrap_result *res, double p_min)
{
	struct hct_front_kind spread = {.what = "runs of one asked H_t whose actual H_t spread "
						"by more than 0.01", .over = "asked H_t"};
	char law_what[80];
	snprintf(law_what, sizeof law_what, "the 1/R law fails (chi2 with p < %g)", p_min);
	struct hct_front_kind law = {.what = law_what, .over = "asked H_t"};
	for (size_t g = 0; g < res->ngroup; g++) {
		const struct hct_extrap_group *gr = &res->group[g];
		char msg[400];
		if (gr->ht_spread > 0.01) {
			snprintf(msg, sizeof msg, "asked H_t = %.10g: the runs' H_t spread by %.4g "
				 "(the rounding of the number of cells differs with R)", gr->ht,
				 gr->ht_spread);
			hct_table_comment(t, "note: %s", msg);
			hct_front_kind_add(&spread, gr->ht, msg);
		}
		for (int j = 0; j < HCT_EXTRAP_NOBS; j++) {
			if (gr->fit[j].dof == 0 || !(gr->fit[j].p_value < p_min))
				continue;
			law_note(msg, sizeof msg, gr, j);
			hct_table_comment(t, "note: the 1/R law fails for %s", msg);
			hct_front_kind_add(&law, gr->ht, msg);
		}
	}
	hct_front_kind_report(&fe, &spread);
	hct_front_kind_report(&fe, &law);
}

/* The row of one asked H_t: the limits in units of R (each error scaled
 * by its line's sqrt(max(1, chi2/dof)) with scale), eta_app = 1/Q_T. */
static int extrap_row(struct hct_table *t, const struct hct_extrap_result *res,
		      const struct hct_extrap_group *gr, bool scale)
{
	const struct hct_extrap_fit *f = gr->fit;
	const double qt = f[HCT_EXTRAP_QT].y_inf;
	double err[HCT_EXTRAP_NOBS];
	for (int j = 0; j < HCT_EXTRAP_NOBS; j++)
		err[j] = f[j].y_inf_err * (scale ? hct_calib_err_scale(f[j].chi2, f[j].dof) : 1);
	const double row[NXCOL] = {
		gr->ht, 1, res->w_over_r, 1,
		f[HCT_EXTRAP_Q].y_inf, err[HCT_EXTRAP_Q],
		f[HCT_EXTRAP_HR].y_inf, err[HCT_EXTRAP_HR],
		f[HCT_EXTRAP_E].y_inf, err[HCT_EXTRAP_E],
		1 / qt, err[HCT_EXTRAP_QT] / (qt * qt),
		res->ca, res->nu2d, (double)gr->flags, gr->ht, (double)gr->nrows,
		gr->r_min, gr->r_max, gr->ht_spread,
		f[HCT_EXTRAP_Q].a, f[HCT_EXTRAP_Q].chi2, f[HCT_EXTRAP_HR].a,
		f[HCT_EXTRAP_HR].chi2, f[HCT_EXTRAP_E].a, f[HCT_EXTRAP_E].chi2,
		qt, err[HCT_EXTRAP_QT], f[HCT_EXTRAP_QT].a, f[HCT_EXTRAP_QT].chi2};
	return hct_table_row(t, row);
}

/* The extrapolated table on stdout. */
static int write_extrap(const struct runs *rs, const struct hct_extrap_result *res,
			const struct hct_extrap_opts *o, bool scale)
{
	struct hct_table t;
	int st = HCT_OK;
	if (hct_front_table(&fe, &t, true))
		return hct_front_fail(&fe, 1);
	extrap_header(&t, rs, res, scale);
	extrap_dropped(&t, res);
	extrap_notes(&t, res, o->p_min);
	hct_table_columns(&t, NXCOL, XCOLS);
	for (size_t g = 0; g < res->ngroup && !st; g++)
		st = extrap_row(&t, res, &res->group[g], scale);
	return hct_front_commit(&fe, &t, st, 1);
}

/* The runs of the files at several R extrapolated per asked H_t to
 * R -> infinity, written as a table of rows at R = 1 that the fit mode
 * reads. */
static int extrapolate(const struct args *a)
{
	const struct hct_extrap_opts o = hct_extrap_opts_default();
	struct hct_extrap_result res = {0};
	struct runs rs;
	int st, r = read_runs(a->files, a->nfiles, true, &rs);
	if (!r) {
		res.group = malloc(rs.n * sizeof *res.group);
		res.dropped = malloc(rs.n * sizeof *res.dropped);
		if (!res.group || !res.dropped)
			r = hct_front_failf(&fe, 1, "no memory");
	}
	if (!r && (st = hct_extrap_groups(rs.xr, rs.n, &o, &res)))
		r = groups_failed(&rs, &res, st);
	if (!r)
		r = check_total_flux(&res);
	if (!r)
		r = write_extrap(&rs, &res, &o, a->scale);
	runs_free(&rs);
	free(res.group);
	free(res.dropped);
	return r;
}

/* ---- the options ---- */

enum { OPT_WINDOW = 1000, OPT_TOL, OPT_MAXITER, OPT_FIX, OPT_START, OPT_MIXED, OPT_EXTRAP,
       OPT_SCALE };

static const struct option LONGOPTS[] = {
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
static const char SHORTOPTS[] = "R:o:qhV";

/* --start NAME=VALUE[,NAME=VALUE]... */
static int start_values(const char *arg, struct hct_calib_opts *o)
{
	int j, r;
	double v;
	for (const char *s = arg;; ) {
		size_t len = strcspn(s, ",");
		if ((r = name_value("--start", s, len, true, &j, &v)))
			return r;
		o->start[j] = v;
		if (!s[len])
			return GO_ON;
		s += len + 1;
	}
}

/* Option c of getopt_long with its argument arg into a: GO_ON, or the
 * exit status (--help, --version, a bad value). */
static int one_option(int c, const char *arg, struct args *a)
{
	static const struct hct_bounds tol_b = {"--tol", 0, 1e-2, true, false};
	int j, r;
	double v;
	long l;
	switch (c) {
	case 'h':
		help();
		return hct_front_written(&fe);
	case 'V':
		return hct_front_version(&fe);
	case OPT_FIX:
		if ((r = name_value("--fix", arg, strlen(arg), false, &j, &v)))
			return r;
		a->o.fixed[j] = true;
		if (!isnan(v))
			a->fixval[j] = v;
		break;
	case OPT_START: return start_values(arg, &a->o);
	case 'R': a->radius_arg = arg; break;
	case OPT_MIXED: a->o.allow_mixed = true; break;
	case 'o': a->output = arg; break;
	case 'q': fe.quiet = true; break;
	case OPT_EXTRAP: a->extrap = true; break;
	case OPT_SCALE: a->scale = true; break;
	case OPT_WINDOW:
		if (hct_parse_long(arg, &l) || l < 1 || l > 1000)
			return hct_front_usage(&fe, "--window: '%s' is not an integer in 1..1000",
					       arg);
		a->o.data_halfwidth = (int)l;
		break;
	case OPT_TOL:
		if (hct_parse_bounded(arg, &tol_b, &a->o.xtol))
			return hct_front_usage(&fe, "%s", hct_errmsg());
		a->o.gtol = a->o.xtol;
		break;
	case OPT_MAXITER:
		if (hct_parse_long(arg, &l) || l < 1 || l > 1000000)
			return hct_front_usage(&fe, "--maxiter: '%s' is not an integer in "
					       "1..1000000", arg);
		a->o.maxiter = (int)l;
		break;
	}
	return GO_ON;
}

/* The options that need the others: the modes' exclusions, the files,
 * the radius, the held values. */
static int finish_args(int argc, char **argv, struct args *a)
{
	static const struct hct_bounds radius_b = {"--radius-um", 0, NAN, true, false};
	if (a->extrap && a->fit_opt)
		return hct_front_usage(&fe, "--extrapolate takes none of the fit's options "
				       "(--%s): fit its table in a second run", a->fit_opt);
	if (a->scale && !a->extrap)
		return hct_front_usage(&fe, "--scale-errors is an option of --extrapolate (the "
				       "fit prints its scaled errors beside the others)");
	if (optind >= argc)
		return hct_front_usage(&fe, "no input file (a summary.tsv of an hct-lbm run)");
	a->files = argv + optind;
	a->nfiles = (size_t)(argc - optind);
	if (a->radius_arg && hct_parse_bounded(a->radius_arg, &radius_b, &a->radius))
		return hct_front_usage(&fe, "%s", hct_errmsg());
	/* held values: given, else the start, else the two-fluid defaults */
	for (int j = 0; j < HCT_CALIB_NPAR; j++)
		if (a->o.fixed[j]) {
			const double def[HCT_CALIB_NPAR] = {2.0 / a->radius, 2.5, 1.0};
			const double v = a->fixval[j], s = a->o.start[j];
			a->o.start[j] = !isnan(v) ? v : !isnan(s) ? s : def[j];
		}
	return GO_ON;
}

/* The command line into a: GO_ON, or the exit status. */
static int parse_args(int argc, char **argv, struct args *a)
{
	int c, r;
	*a = (struct args){.o = hct_calib_opts_default(), .radius = 2.7,
			   .fixval = {NAN, NAN, NAN}};
	opterr = 0;
	while ((c = getopt_long(argc, argv, SHORTOPTS, LONGOPTS, NULL)) != -1) {
		for (const struct option *lo = LONGOPTS; lo->name && !a->fit_opt; lo++)
			if (lo->val == c && c != 'h' && c != 'V' && c != 'q' && c != OPT_EXTRAP &&
			    c != OPT_SCALE)
				a->fit_opt = lo->name;
		if (c == '?')
			return hct_front_bad_option(&fe, argv[optind - 1], SHORTOPTS);
		if ((r = one_option(c, optarg, a)) != GO_ON)
			return r;
	}
	return finish_args(argc, argv, a);
}

int main(int argc, char **argv)
{
	struct args a;
	hct_front_init(&fe, "hct-calibrate");
	const int r = parse_args(argc, argv, &a);
	if (r != GO_ON)
		return r;
	return a.extrap ? extrapolate(&a) : calibrate(&a);
}
