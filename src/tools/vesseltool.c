/* vesseltool.c — options and tables shared by hct-twofluid and hct-pries.
 *
 * The whole table is written to memory first and copied to stdout only
 * when every row has been computed: a failure leaves stdout empty, so a
 * pipeline never sees half a table.  Notes found while computing (rows
 * left out, boundary optima, extrapolation) go before the column line;
 * the table by hematocrit is one block per diameter.
 */
#include "tools/vesseltool.h"
#include "core/status.h"
#include "tools/cli.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_GRID "0:0.95:96"
#define DEFAULT_TOL 1e-10
#define DEFAULT_MAXEVAL 500
/* More rows than this is a typo, not a table. */
#define MAX_ROWS 10000000.0

void hct_vt_init(struct hct_vt *vt, const char *prog)
{
	memset(vt, 0, sizeof *vt);
	vt->prog = prog;
	hct_front_init(&vt->fe, prog);
	vt->grid_var = HCT_VAR_HT;
	vt->reservoir = NAN;
	vt->crossing = NAN;
	vt->tol = DEFAULT_TOL;
	vt->maxeval = DEFAULT_MAXEVAL;
}

int hct_vt_usage_error(const struct hct_vt *vt, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_cli_vusage(vt->prog, fmt, ap);
	va_end(ap);
	return 2;
}

void hct_vt_warn(const struct hct_vt *vt, const char *fmt, ...)
{
	char msg[2048];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	hct_front_warn(&vt->fe, "%s", msg);
}

static int option_value(struct hct_vt *vt, const char *name, const char *arg,
			const struct hct_bounds *b, double *out)
{
	if (hct_parse_bounded(arg, b, out))
		return hct_vt_usage_error(vt, "%s", hct_errmsg());
	(void)name;
	return 0;
}

int hct_vt_option(struct hct_vt *vt, int c, const char *arg)
{
	static const struct hct_bounds hr_b = {"--reservoir", 0, 1, true, true};
	static const struct hct_bounds cr_b = {"--crossing", 0, 1, true, true};
	static const struct hct_bounds tol_b = {"--tol", 1e-15, 0.1, false, false};
	long n;
	switch (c) {
	case 'd':
		vt->diameter_arg = arg;
		return 0;
	case 't':
	case HCT_VT_OPT_HD: {
		/* Alternatives, as the synopsis shows them: the second would
		 * silently replace the first. */
		const enum hct_var var = c == 't' ? HCT_VAR_HT : HCT_VAR_HD;
		if (vt->grid_arg && vt->grid_var != var)
			return hct_vt_usage_error(vt, "--ht and --hd are alternatives: give one of "
						  "them");
		vt->grid_arg = arg;
		vt->grid_var = var;
		return 0;
	}
	case 'o':
		vt->optimum = true;
		return 0;
	case 'q':
		vt->quiet = vt->fe.quiet = true;
		return 0;
	case 'r':
		return option_value(vt, "--reservoir", arg, &hr_b, &vt->reservoir);
	case 'x':
		return option_value(vt, "--crossing", arg, &cr_b, &vt->crossing);
	case HCT_VT_OPT_TOL:
		return option_value(vt, "--tol", arg, &tol_b, &vt->tol);
	case HCT_VT_OPT_MAXEVAL:
		if (hct_parse_long(arg, &n) || n < 10 || n > 100000)
			return hct_vt_usage_error(vt, "--maxeval: '%s' must be an integer in 10..100000",
						  arg);
		vt->maxeval = n;
		return 0;
	default:
		return 1;
	}
}

static int finish(struct hct_vt *vt)
{
	static const struct hct_bounds d_b = {"--diameter", 0, NAN, true, false};
	struct hct_bounds h_b = {vt->grid_var == HCT_VAR_HT ? "--ht" : "--hd", 0, 1, false, true};
	if (!vt->diameter_arg)
		return hct_vt_usage_error(vt, "--diameter is required");
	if (hct_list_parse(vt->diameter_arg, &d_b, &vt->diam))
		return hct_vt_usage_error(vt, "%s", hct_errmsg());
	if (hct_list_parse(vt->grid_arg ? vt->grid_arg : DEFAULT_GRID, &h_b, &vt->grid))
		return hct_vt_usage_error(vt, "%s", hct_errmsg());
	if (!isnan(vt->crossing)) {
		if (!vt->diam.is_range || vt->diam.n < 2)
			return hct_vt_usage_error(vt, "--crossing needs a diameter range "
						  "START:STOP:N[:log] with N >= 2");
		if (vt->optimum || !isnan(vt->reservoir) || vt->grid_arg)
			return hct_vt_usage_error(vt, "--crossing prints its own table: it does not "
						  "combine with --optimum, --reservoir, --ht or --hd");
		for (size_t i = 1; i < vt->diam.n; i++)
			if (!(vt->diam.v[i] > vt->diam.v[i - 1]))
				return hct_vt_usage_error(vt, "--crossing: the diameter range must "
							  "increase");
	}
	if ((vt->optimum || !isnan(vt->reservoir)) && vt->grid_arg)
		return hct_vt_usage_error(vt, "--optimum and --reservoir tabulate by diameter: "
					  "they do not take --ht or --hd");
	/* Only the table by hematocrit has a row per (D, H): --optimum and
	 * --reservoir print one per diameter, --crossing one per crossing,
	 * and a list holds at most HCT_LIST_MAX = MAX_ROWS values. */
	if (!vt->optimum && isnan(vt->reservoir) && isnan(vt->crossing) &&
	    (double)vt->diam.n * (double)vt->grid.n > MAX_ROWS)
		return hct_vt_usage_error(vt, "%zu diameters x %zu hematocrits is more than %.0f "
					  "rows", vt->diam.n, vt->grid.n, MAX_ROWS);
	return 0;
}

int hct_vt_finish(struct hct_vt *vt)
{
	int r = finish(vt);
	if (r)
		hct_vt_free(vt);
	return r;
}

void hct_vt_free(struct hct_vt *vt)
{
	hct_list_free(&vt->diam);
	hct_list_free(&vt->grid);
}

void hct_vt_help_common(FILE *f)
{
	fputs("  -d, --diameter LIST|RANGE  vessel diameter (slit width), um (required)\n"
	      "  -t, --ht LIST|RANGE        tube hematocrits to tabulate (default " DEFAULT_GRID ")\n"
	      "  -o, --optimum              one row per diameter: the optimal hematocrit\n"
	      "  -r, --reservoir HR         add the tube hematocrit whose discharge\n"
	      "                             hematocrit is HR, its flux and flux/optimum\n"
	      "  -x, --crossing HR          diameters where H_t(HR) equals the optimum\n"
	      "                             (needs a diameter range)\n"
	      "      --tol TOL              relative tolerance of optima and roots\n"
	      "                             (default 1e-10, 1e-15..0.1)\n"
	      "      --maxeval N            evaluation limit of one optimisation (500)\n"
	      "  -q, --quiet                no warnings on stderr (comments stay)\n"
	      "  -h, --help                 this help\n"
	      "  -V, --version              version\n"
	      "LIST is 1,2,3; RANGE is START:STOP:N or START:STOP:N:log.\n", f);
}

static const char *hname(enum hct_var v)
{
	return v == HCT_VAR_HT ? "H_t" : "H_d";
}

static void interval_str(char *buf, size_t n, const struct hct_interval *iv)
{
	snprintf(buf, n, "%c%.10g, %.10g%c", iv->lo_open ? '(' : '[', iv->lo, iv->hi,
		 iv->hi_open ? ')' : ']');
}

/* Diameters outside the law's fitted range: counted, reported once. */
static void fit_check(const struct hct_vt *vt, struct hct_fitrange *fr, double D)
{
	hct_fitrange_add(fr, vt->law.type, D);
}

static void fit_report(const struct hct_vt *vt, struct hct_table *t,
		       const struct hct_fitrange *fr)
{
	char msg[512];
	if (!hct_fitrange_message(fr, vt->law.type, NULL, msg, sizeof msg))
		return;
	hct_table_comment(t, "warning: %s", msg);
	hct_vt_warn(vt, "%s", msg);
}

/* Diameters left out (or partly left out), and boundary optima: one
 * comment line per diameter in the table, but on stderr one line per kind
 * (struct hct_front_kind), so that a range of a thousand diameters does
 * not bury the terminal. */
#define notes hct_front_kind

/* The last skip message, for the error when nothing was admissible. */
static char last_skip[1200];

static void note(struct notes *nt, struct hct_table *t, double D, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
static void note(struct notes *nt, struct hct_table *t, double D, const char *fmt, ...)
{
	char msg[1200];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	hct_table_comment(t, "%s: %s", nt->what, msg);
	hct_front_kind_add(nt, D, msg);
	memcpy(last_skip, msg, sizeof last_skip);
}

/* The law's message for a diameter it refuses, led by "D = X: " unless
 * it begins with that D already ("D = 3 <= 2 e0 = 4: ..."). */
static void note_law(struct notes *nt, struct hct_table *t, double D)
{
	char lead[48];
	const int k = snprintf(lead, sizeof lead, "D = %.10g ", D);
	const char *msg = hct_errmsg();
	if (k > 0 && strncmp(msg, lead, (size_t)k) == 0)
		note(nt, t, D, "%s", msg);
	else
		note(nt, t, D, "D = %.10g: %s", D, msg);
}

static void notes_report(const struct hct_vt *vt, const struct notes *nt)
{
	hct_front_kind_report(&vt->fe, nt);
}

static int run_grid(struct hct_vt *vt, struct hct_table *t, size_t *nrows)
{
	double *row = malloc(vt->ncol * sizeof *row);
	struct hct_fitrange fr = {0, 0, 0};
	struct notes skip = {.what = "skipped", .over = "diameters"};
	int st = HCT_OK;
	if (!row)
		return hct_error(HCT_ENOMEM, "no memory");
	hct_table_columns(t, vt->ncol, vt->cols);
	for (size_t i = 0; i < vt->diam.n && !st; i++) {
		double D = vt->diam.v[i], hlo = 0, hhi = 0;
		struct hct_interval iv;
		size_t nskip = 0;
		hct_table_block(t);
		if ((st = hct_law_interval(&vt->law, D, vt->grid_var, &iv)) == HCT_EDOMAIN) {
			note_law(&skip, t, D);
			st = HCT_OK;
			continue;
		}
		fit_check(vt, &fr, D);
		for (size_t j = 0; j < vt->grid.n && !st; j++) {
			struct hct_vessel v;
			double h = vt->grid.v[j];
			st = hct_law_at(&vt->law, D, vt->grid_var, h, vt->tol, &v);
			if (st == HCT_EDOMAIN) {
				hlo = nskip ? fmin(hlo, h) : h;
				hhi = nskip ? fmax(hhi, h) : h;
				nskip++;
				st = HCT_OK;
				continue;
			}
			if (st || (st = vt->row(vt, D, &v, row)) || (st = hct_table_row(t, row)))
				break;
			(*nrows)++;
		}
		if (!st && nskip) {
			char ivs[128];
			interval_str(ivs, sizeof ivs, &iv);
			note(&skip, t, D, "D = %.10g: %zu rows with %s in [%.10g, %.10g] are outside the "
				"admissible %s interval %s", D, nskip, hname(vt->grid_var), hlo, hhi,
				hname(vt->grid_var), ivs);
		}
		if (st)
			hct_error_prefix(st, "D = %.10g: ", D);
	}
	notes_report(vt, &skip);
	fit_report(vt, t, &fr);
	free(row);
	return st;
}

static int run_optimum(struct hct_vt *vt, struct hct_table *t, size_t *nrows)
{
	static const char *const cols[] = {"D", "Ho", "Q_opt", "Hr_opt", "Ht_min", "Ht_max",
					   "Ht_HR", "Q_HR", "Q_HR_rel"};
	static const char *const rcols[] = {"D", "Ht_HR", "Q_HR", "Q_HR_rel"};
	const bool res = !isnan(vt->reservoir);
	struct hct_fitrange fr = {0, 0, 0};
	struct notes skip = {.what = "skipped", .over = "diameters"};
	struct notes edge = {.what = "boundary optimum", .over = "diameters"};
	int st = HCT_OK;
	if (vt->optimum)
		hct_table_columns(t, res ? 9 : 6, cols);
	else
		hct_table_columns(t, 4, rcols);
	for (size_t i = 0; i < vt->diam.n && !st; i++) {
		double D = vt->diam.v[i], row[9];
		struct hct_optimum o;
		struct hct_vessel v;
		st = hct_law_optimum(&vt->law, D, vt->tol, (int)vt->maxeval, &o);
		if (st == HCT_EDOMAIN) {
			note_law(&skip, t, D);
			st = HCT_OK;
			continue;
		}
		if (st)
			break;
		fit_check(vt, &fr, D);
		if (res) {
			st = hct_law_at(&vt->law, D, HCT_VAR_HD, vt->reservoir, vt->tol, &v);
			if (st == HCT_EDOMAIN) {
				note(&skip, t, D, "D = %.10g: no tube hematocrit gives H_d = %.10g: %s", D,
					vt->reservoir, hct_errmsg());
				st = HCT_OK;
				continue;
			}
			if (st)
				break;
		}
		if (vt->optimum && o.edge) {
			const char *end = o.edge > 0 ? "upper" : "lower";
			double at = o.edge > 0 ? o.ht_max : o.ht_min;
			note(&edge, t, D, "D = %.10g: the flux is largest at the %s end of the "
			     "admissible interval, H_t %s %.10g; not an interior optimum", D, end,
			     o.edge > 0 && o.ht_max_open ? "->" : "=", at);
		}
		size_t k = 0;
		row[k++] = D;
		if (vt->optimum) {
			row[k++] = o.ho;
			row[k++] = o.q_opt;
			row[k++] = o.hr_opt;
			row[k++] = o.ht_min;
			row[k++] = o.ht_max;
		}
		if (res) {
			row[k++] = v.ht;
			row[k++] = hct_vessel_qrbc(&v);
			row[k++] = hct_vessel_qrbc(&v) / o.q_opt;
		}
		if ((st = hct_table_row(t, row)))
			hct_error_prefix(st, "D = %.10g: ", D);
		else
			(*nrows)++;
	}
	notes_report(vt, &skip);
	notes_report(vt, &edge);
	fit_report(vt, t, &fr);
	return st;
}

static int run_crossing(struct hct_vt *vt, struct hct_table *t, size_t *nrows)
{
	static const char *const cols[] = {"D_star", "Ho", "Q_opt"};
	enum { MAXROOTS = 64 };
	double dstar[MAXROOTS];
	size_t count, skip;
	int st = hct_law_crossings(&vt->law, vt->diam.v, vt->diam.n, vt->crossing, vt->tol,
				   (int)vt->maxeval, dstar, MAXROOTS, &count, &skip);
	if (st)
		return st;
	if (count > MAXROOTS)
		return hct_error(HCT_EINVAL, "%zu crossings: more than %d, refine the question", count,
				 MAXROOTS);
	struct notes sk = {.what = "skipped", .over = "diameters"};
	if (skip)
		note(&sk, t, vt->diam.v[0], "%zu of the %zu scan diameters are not admissible (no optimum or no "
			"tube hematocrit for H_d = %.10g there)", skip, vt->diam.n, vt->crossing);
	notes_report(vt, &sk);
	hct_table_comment(t, "crossings of H_t(H_r = %.10g; D) and H_o(D) scanned on %zu "
			  "diameters in [%.10g, %.10g]: %zu found", vt->crossing, vt->diam.n,
			  vt->diam.v[0], vt->diam.v[vt->diam.n - 1], count);
	if (count == 0)
		hct_vt_warn(vt, "no crossing of H_t(H_r = %.10g) and H_o in [%.10g, %.10g]",
			    vt->crossing, vt->diam.v[0], vt->diam.v[vt->diam.n - 1]);
	hct_table_columns(t, 3, cols);
	for (size_t i = 0; i < count && !st; i++) {
		struct hct_optimum o;
		if ((st = hct_law_optimum(&vt->law, dstar[i], vt->tol, (int)vt->maxeval, &o)))
			break;
		double row[3] = {dstar[i], o.ho, o.q_opt};
		if (!(st = hct_table_row(t, row)))
			(*nrows)++;
	}
	return st;
}

static void header(const struct hct_vt *vt, struct hct_table *t)
{
	hct_table_comment(t, "%s %s (hct, the optimal-hematocrit toolkit)", vt->prog,
			  HCT_VERSION);
	if (vt->lo) {
		char line[1024];
		hct_lawopt_line(vt->lo, 0, line, sizeof line);
		hct_table_comment(t, "law = %s", line);
	} else {
		hct_table_comment(t, "law = %s", vt->law.type->name);
	}
	if (vt->describe)
		vt->describe(vt, t);
	hct_table_comment(t, "diameter = %s um (%zu values)", vt->diameter_arg, vt->diam.n);
	if (!vt->optimum && isnan(vt->reservoir) && isnan(vt->crossing))
		hct_table_comment(t, "%s = %s (%zu values)", vt->grid_var == HCT_VAR_HT ? "ht" : "hd",
				  vt->grid_arg ? vt->grid_arg : DEFAULT_GRID, vt->grid.n);
	if (!isnan(vt->reservoir))
		hct_table_comment(t, "reservoir = %.10g", vt->reservoir);
	if (!isnan(vt->crossing))
		hct_table_comment(t, "crossing = %.10g", vt->crossing);
	hct_table_comment(t, "tol = %g, maxeval = %ld", vt->tol, vt->maxeval);
	hct_table_comment(t, "fluxes relative to the plasma-filled vessel at the same pressure "
			  "gradient; Ht_max is the supremum of an interval open at the top");
}

static bool admits(const struct hct_interval *iv, double x)
{
	return x >= iv->lo && x <= iv->hi && !(iv->lo_open && x == iv->lo) &&
	       !(iv->hi_open && x == iv->hi);
}

/* The law decides what is bad input: a hematocrit asked for (--ht, --hd,
 * --reservoir) that no diameter admits (hct_law_limits) is a usage error
 * naming it; one some diameters admit is a row skipped at the others,
 * with a note.  The default grid is cut to the limits.  0 or 2. */
static int check_grid(struct hct_vt *vt)
{
	const bool table = !vt->optimum && isnan(vt->reservoir) && isnan(vt->crossing);
	const enum hct_var var = table ? vt->grid_var : HCT_VAR_HD;
	struct hct_interval lim;
	char ivs[128];
	if (!table && isnan(vt->reservoir))
		return 0;
	hct_law_limits(&vt->law, var, &lim);
	interval_str(ivs, sizeof ivs, &lim);
	if (!table) {
		if (!admits(&lim, vt->reservoir))
			return hct_vt_usage_error(vt, "--reservoir: %.10g is outside %s: the %s law "
						  "admits H_d there at no diameter", vt->reservoir, ivs,
						  vt->law.type->name);
		return 0;
	}
	size_t keep = 0;
	for (size_t j = 0; j < vt->grid.n; j++) {
		double h = vt->grid.v[j];
		if (admits(&lim, h))
			vt->grid.v[keep++] = h;
		else if (vt->grid_arg)
			return hct_vt_usage_error(vt, "%s: %.10g is outside %s: the %s law admits %s "
						  "there at no diameter", var == HCT_VAR_HT ? "--ht" : "--hd",
						  h, ivs, vt->law.type->name, hname(var));
	}
	vt->grid.n = keep;
	return 0;
}

int hct_vt_run(struct hct_vt *vt)
{
	size_t nrows = 0;
	struct hct_table t;
	int st;
	if ((st = check_grid(vt))) {
		hct_vt_free(vt);
		return st;
	}
	st = hct_front_table(&vt->fe, &t, true);
	if (st) {
		hct_vt_free(vt);
		return hct_front_fail(&vt->fe, 1);
	}
	header(vt, &t);
	if (!isnan(vt->crossing))
		st = run_crossing(vt, &t, &nrows);
	else if (vt->optimum || !isnan(vt->reservoir))
		st = run_optimum(vt, &t, &nrows);
	else
		st = run_grid(vt, &t, &nrows);
	if (!st && nrows == 0 && isnan(vt->crossing))
		st = hct_error(HCT_EDOMAIN, "no admissible row: %s", last_skip);
	hct_vt_free(vt);
	return hct_front_commit(&vt->fe, &t, st, 1);
}
