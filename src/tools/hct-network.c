/* hct-network — red-cell delivery and optimal hematocrit of vascular
 * networks.  This file: the symmetric bifurcating tree.
 *
 * Level i of the tree has 2^(i-1) vessels of radius R(i) = 2^(-a(i-1)) R(1)
 * and length L(i) = 2^(-b(i-1)) L(1), all at the inflow discharge
 * hematocrit H_r; relative to the plasma-filled tree at the same pressure
 * drop,
 *
 *     Q_RBC/Q_0 = H_r sum_i w_i / sum_i w_i eta_app(H_r, D(i)),
 *     w_i = 2^((4a - b - 1)(i-1)),
 *
 * with eta_app from any law of the rheo layer (library: src/net/tree.c).
 * Farutin et al., Phys. Rev. Fluids 3, 103603 (2018), supplement.
 *
 * The whole table is written to memory and reaches stdout only when every
 * row has been computed: a failure leaves stdout empty.
 */
#include "core/parse.h"
#include "core/status.h"
#include "core/table.h"
#include "net/tree.h"
#include "tools/front.h"
#include "tools/lawopt.h"
#include "tools/network_file.h"

#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "hct-network"
#define DEFAULT_HR "0.01:0.95:95"
#define DEFAULT_TOL 1e-10
#define DEFAULT_MAXEVAL 500
/* Parent vessels larger than 10 cm, or more rows than this, are typos. */
#define MAX_D1 1e5
#define MAX_ROWS 1000000.0

struct opts {
	const char *d1_arg, *dmin_arg, *levels_arg, *a_arg, *b_arg, *hr_arg;
	bool optimum, levels_table, quiet;
	double tol;
	long maxeval;
	struct hct_lawopt lo;
	/* Parsed. */
	struct hct_tree_params tree;  /* a and b: the first of their lists */
	struct hct_list a, b, hr;
};

/* The tree mode's front end (usage, warnings, progress, the table). */
static struct hct_front fe;

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_front_vusage(&fe, fmt, ap);
	va_end(ap);
	return 2;
}

#define warn(o, ...) ((void)(o), hct_front_warn(&fe, __VA_ARGS__))

static void help(const struct hct_lawopt *lo)
{
	fputs("Usage: " PROG " [tree] [OPTION]...\n"
	      "Red-cell delivery of a symmetric bifurcating vascular tree, and the inflow\n"
	      "hematocrit that maximises it.  Level i has 2^(i-1) vessels of radius\n"
	      "2^(-a(i-1)) R(1) and length 2^(-b(i-1)) L(1); relative to the plasma-filled\n"
	      "tree, Q_RBC/Q_0 = H_r sum w_i / sum w_i eta_app(H_r, D(i)),\n"
	      "w_i = 2^((4a-b-1)(i-1)).\n\n"
	      "Tree:\n"
	      "      --d1 UM                diameter of the level-1 vessel, um (default 1000)\n"
	      "      --dmin UM              levels down to the last diameter >= UM (default 5)\n"
	      "  -n, --levels N             exactly N levels instead (1..10000)\n"
	      "  -a, --a LIST|RANGE         radius exponent, 0..2 (default 1/3, Murray)\n"
	      "  -b, --b LIST|RANGE         length exponent, 0..3 (default 0.5)\n\n"
	      "Law:\n", stdout);
	hct_lawopt_help(lo, true, stdout);
	fputs("\nTables:\n"
	      "  -r, --hr LIST|RANGE        inflow discharge hematocrits, in [0, 1)\n"
	      "                             (default " DEFAULT_HR ")\n"
	      "  -o, --optimum              the optimal H_r, one row per combination of\n"
	      "                             the lists of --a, --b and --law\n"
	      "  -L, --levels-table         one row per level at --hr H or at the optimum\n"
	      "      --tol TOL              relative tolerance of the optimum and of the\n"
	      "                             law inversions (default 1e-10, 1e-15..0.1)\n"
	      "      --maxeval N            evaluation limit of one optimisation (500)\n"
	      "  -q, --quiet                no warnings on stderr (comments stay)\n"
	      "  -h, --help                 this help\n"
	      "  -V, --version              version\n"
	      "LIST is 1,2,3; RANGE is START:STOP:N or START:STOP:N:log.\n\n"
	      "Default columns: Hr Q_rbc Q_T\n"
	      "--optimum: a b law N Ho Q_opt Q_T Hr_min Hr_max\n"
	      "--levels-table: level D L weight eta_app share Ht\n"
	      "Exit status: 0 success, 1 computation failed, 2 bad usage or input.\n\n"
	      "General networks read from a file or generated have their own options:\n"
	      "hct-network file NET [OPTION]..., hct-network generate tree|mesh\n"
	      "[OPTION]...; see hct-network file --help.\n"
	      "See hct-network(1) and hct(7).\n", stdout);
}

/* Parse and check everything: 0, or 2 with the message printed. */
static int finish(struct opts *o)
{
	static const struct hct_bounds d1_b = {"--d1", 0, MAX_D1, true, false};
	static const struct hct_bounds dmin_b = {"--dmin", 0, MAX_D1, true, false};
	static const struct hct_bounds a_b = {"--a", 0, 2, false, false};
	static const struct hct_bounds b_b = {"--b", 0, 3, false, false};
	static const struct hct_bounds hr_b = {"--hr", 0, 1, false, true};
	o->tree = hct_tree_default();
	if (o->d1_arg && hct_parse_bounded(o->d1_arg, &d1_b, &o->tree.d1))
		return usage_error("%s", hct_errmsg());
	if (o->dmin_arg && hct_parse_bounded(o->dmin_arg, &dmin_b, &o->tree.dmin))
		return usage_error("%s", hct_errmsg());
	if (o->levels_arg) {
		long n;
		if (o->dmin_arg)
			return usage_error("--levels and --dmin both give the depth of the tree: "
					   "use one");
		if (hct_parse_long(o->levels_arg, &n) || n < 1 || n > HCT_TREE_MAX_LEVELS)
			return usage_error("--levels: '%s' must be an integer in 1..%d", o->levels_arg,
					   HCT_TREE_MAX_LEVELS);
		o->tree.levels = n;
	}
	if (o->a_arg && hct_list_parse(o->a_arg, &a_b, &o->a))
		return usage_error("%s", hct_errmsg());
	if (o->b_arg && hct_list_parse(o->b_arg, &b_b, &o->b))
		return usage_error("%s", hct_errmsg());
	if (!o->a_arg && !(o->a.v = malloc(sizeof *o->a.v)))
		return usage_error("no memory");
	if (!o->a_arg)
		o->a.v[0] = o->tree.a, o->a.n = 1;
	if (!o->b_arg && !(o->b.v = malloc(sizeof *o->b.v)))
		return usage_error("no memory");
	if (!o->b_arg)
		o->b.v[0] = o->tree.b, o->b.n = 1;
	if (hct_lawopt_finish(&o->lo, o->optimum && !o->levels_table))
		return usage_error("%s", hct_errmsg());

	if (o->optimum && o->hr_arg)
		return usage_error("--optimum finds H_r itself: it takes no --hr");
	if (o->levels_table && !o->optimum && !o->hr_arg)
		return usage_error("--levels-table needs one inflow hematocrit: --hr H, or "
				   "--optimum");
	if ((o->a.n > 1 || o->b.n > 1) && (!o->optimum || o->levels_table))
		return usage_error("lists of --a or --b give one optimum per combination: they "
				   "need --optimum (without --levels-table)");
	if (!o->optimum && hct_list_parse(o->hr_arg ? o->hr_arg : DEFAULT_HR, &hr_b, &o->hr))
		return usage_error("%s", hct_errmsg());
	if (o->levels_table && !o->optimum && o->hr.n != 1)
		return usage_error("--levels-table: --hr '%s' gives %zu values, not one", o->hr_arg,
				   o->hr.n);
	if ((double)o->a.n * (double)o->b.n * (double)o->lo.n * (o->optimum ? 1.0 : (double)o->hr.n)
	    > MAX_ROWS)
		return usage_error("more than %.0f rows asked for", MAX_ROWS);
	/* Every geometry must make a tree: that is input, not computation. */
	for (size_t i = 0; i < o->a.n; i++)
		for (size_t j = 0; j < o->b.n; j++) {
			struct hct_tree_params p = o->tree;
			size_t n;
			p.a = o->a.v[i];
			p.b = o->b.v[j];
			if (hct_tree_count(&p, &n))
				return usage_error("a = %.10g, b = %.10g: %s", p.a, p.b, hct_errmsg());
		}
	o->tree.a = o->a.v[0];
	o->tree.b = o->b.v[0];
	return 0;
}

static void header(const struct opts *o, struct hct_table *t)
{
	const struct hct_tree_params *p = &o->tree;
	hct_table_comment(t, PROG " %s (hct, the optimal-hematocrit toolkit)", HCT_VERSION);
	hct_table_comment(t, "symmetric bifurcating tree: level i has 2^(i-1) vessels, "
			  "R(i) = 2^(-a(i-1)) R(1), L(i) = 2^(-b(i-1)) L(1)");
	hct_table_comment(t, "Q_RBC/Q_0 = H_r sum_i w_i / sum_i w_i eta_app(H_r, D(i)), "
			  "w_i = 2^((4a-b-1)(i-1)), relative to the plasma-filled tree at the same "
			  "pressure drop");
	hct_lawopt_describe(&o->lo, t);
	if (p->levels)
		hct_table_comment(t, "d1 = %.10g um, levels = %ld", p->d1, p->levels);
	else
		hct_table_comment(t, "d1 = %.10g um, dmin = %.10g um (levels down to the last "
				  "D(i) >= dmin)", p->d1, p->dmin);
	if (o->a.n > 1 || o->b.n > 1) {
		hct_table_comment(t, "a = %s (%zu values)", o->a_arg ? o->a_arg : "1/3", o->a.n);
		hct_table_comment(t, "b = %s (%zu values)", o->b_arg ? o->b_arg : "0.5", o->b.n);
	} else {
		size_t n = 0;
		hct_tree_count(p, &n);
		hct_table_comment(t, "a = %.10g, b = %.10g, 4a-b-1 = %.10g, levels N = %zu, "
				  "D(N) = %.10g um", p->a, p->b, 4 * p->a - p->b - 1, n,
				  hct_tree_diameter(p, n));
	}
	if (!o->optimum)
		hct_table_comment(t, "hr = %s (%zu values)", o->hr_arg ? o->hr_arg : DEFAULT_HR,
				  o->hr.n);
	hct_table_comment(t, "tol = %g, maxeval = %ld", o->tol, o->maxeval);
}

/* Levels outside the diameters a law was fitted on: one comment and one
 * warning per tree. */
static void fit_check(const struct opts *o, struct hct_table *t, const struct hct_law *law,
		      const struct hct_tree_params *p, size_t n)
{
	const struct hct_law_type *ty = law->type;
	size_t k = 0, first = 0, last = 0;
	if (isnan(ty->fit_dmin))
		return;
	for (size_t i = 1; i <= n; i++) {
		if (hct_law_fitted(ty, hct_tree_diameter(p, i)))
			continue;
		if (k++ == 0)
			first = i;
		last = i;
	}
	if (!k)
		return;
	hct_table_comment(t, "warning: a = %.10g: %zu levels (%zu..%zu, D = %.10g..%.10g um) are "
			  "outside the range %.10g-%.10g um the %s law was fitted on: extrapolated",
			  p->a, k, first, last, hct_tree_diameter(p, first), hct_tree_diameter(p, last),
			  ty->fit_dmin, ty->fit_dmax, ty->name);
	warn(o, "a = %.10g: %zu levels (%zu..%zu, D = %.10g..%.10g um) are outside the range "
	     "%.10g-%.10g um the %s law was fitted on: extrapolated", p->a, k, first, last,
	     hct_tree_diameter(p, first), hct_tree_diameter(p, last), ty->fit_dmin, ty->fit_dmax,
	     ty->name);
}

static void boundary_note(const struct opts *o, struct hct_table *t,
			  const struct hct_tree_optimum *m, const struct hct_tree_params *p,
			  const char *law)
{
	if (!m->edge)
		return;
	const char *end = m->edge > 0 ? "upper" : "lower";
	const char *rel = m->edge > 0 && m->hr_max_open ? "->" : "=";
	double at = m->edge > 0 ? m->hr_max : m->hr_min;
	hct_table_comment(t, "boundary optimum: a = %.10g, b = %.10g, %s: the flux is largest at "
			  "the %s end of the admissible interval, H_r %s %.10g; not an interior "
			  "optimum", p->a, p->b, law, end, rel, at);
	warn(o, "a = %.10g, b = %.10g, %s: boundary optimum at the %s end of the admissible "
	     "interval (H_r %s %.10g), not an interior one", p->a, p->b, law, end, rel, at);
}

/* The tree of p under law; a law that does not admit one of its
 * diameters is bad input (*bad set: exit 2), as in the file mode. */
static int tree_alloc(const struct hct_tree_params *p, const struct hct_law *law,
		      struct hct_tree **tree, bool *bad)
{
	int st = hct_tree_alloc(p, law, tree);
	if (st && st != HCT_ENOMEM)
		*bad = true;
	return st;
}

static int run_hr(const struct opts *o, struct hct_table *t, size_t *nrows, bool *bad)
{
	static const char *const cols[] = {"Hr", "Q_rbc", "Q_T"};
	const struct hct_law *law = &o->lo.law[0];
	struct hct_tree *tree;
	struct hct_interval iv;
	size_t nskip = 0;
	double slo = 0, shi = 0;
	int st = tree_alloc(&o->tree, law, &tree, bad);
	if (st)
		return st;
	fit_check(o, t, law, &o->tree, hct_tree_size(tree));
	hct_tree_hr_domain(tree, &iv);
	hct_table_columns(t, 3, cols);
	hct_front_progress_start(&fe, "rows", o->hr.n);
	for (size_t i = 0; i < o->hr.n && !st; i++) {
		struct hct_tree_state s;
		double h = o->hr.v[i];
		hct_front_progress(&fe, i);
		st = hct_tree_eval(tree, h, o->tol, &s);
		if (st == HCT_EDOMAIN && (h < iv.lo || h > iv.hi || h == iv.lo || h == iv.hi)) {
			slo = nskip ? fmin(slo, h) : h;
			shi = nskip ? fmax(shi, h) : h;
			nskip++;
			st = HCT_OK;
			continue;
		}
		if (st)
			break;
		double row[3] = {h, s.q_rbc, s.q_t};
		if (!(st = hct_table_row(t, row)))
			(*nrows)++;
	}
	hct_front_progress_end(&fe);
	if (!st && nskip) {
		char msg[512];
		snprintf(msg, sizeof msg, "%zu rows with H_r in [%.10g, %.10g] are outside the "
			 "interval %c%.10g, %.10g%c that every level admits", nskip, slo, shi,
			 iv.lo_open ? '(' : '[', iv.lo, iv.hi, iv.hi_open ? ')' : ']');
		hct_table_comment(t, "skipped: %s", msg);
		warn(o, "skipped: %s", msg);
		if (*nrows == 0)
			st = hct_error(HCT_EDOMAIN, "no admissible row: %s", msg);
	}
	hct_tree_free(tree);
	return st;
}

static int run_optimum(const struct opts *o, struct hct_table *t, size_t *nrows, bool *bad)
{
	static const char *const cols[] = {"a", "b", "law", "N", "Ho", "Q_opt", "Q_T",
					   "Hr_min", "Hr_max"};
	int st = HCT_OK;
	hct_table_columns(t, sizeof cols / sizeof cols[0], cols);
	hct_front_progress_start(&fe, "rows", o->lo.n * o->a.n * o->b.n);
	for (size_t k = 0; k < o->lo.n && !st; k++)
		for (size_t i = 0; i < o->a.n && !st; i++)
			for (size_t j = 0; j < o->b.n && !st; j++) {
				const struct hct_law *law = &o->lo.law[k];
				struct hct_tree_params p = o->tree;
				struct hct_tree *tree;
				struct hct_tree_optimum m;
				p.a = o->a.v[i];
				p.b = o->b.v[j];
				hct_front_progress(&fe, (k * o->a.n + i) * o->b.n + j);
				if ((st = tree_alloc(&p, law, &tree, bad)))
					break;
				st = hct_tree_optimum(tree, o->tol, (int)o->maxeval, &m);
				size_t n = hct_tree_size(tree);
				hct_tree_free(tree);
				if (st) {
					hct_error_prefix(st, "a = %.10g, b = %.10g, law %s: ", p.a, p.b,
							 law->type->name);
					break;
				}
				if (j == 0)
					fit_check(o, t, law, &p, n);
				boundary_note(o, t, &m, &p, law->type->name);
				double row[] = {p.a, p.b, (double)(k + 1), (double)n, m.ho, m.q_opt,
						m.q_t, m.hr_min, m.hr_max};
				if (!(st = hct_table_row(t, row)))
					(*nrows)++;
			}
	hct_front_progress_end(&fe);
	return st;
}

static int run_levels(const struct opts *o, struct hct_table *t, size_t *nrows, bool *bad)
{
	static const char *const cols[] = {"level", "D", "L", "weight", "eta_app", "share",
					   "Ht"};
	const struct hct_law *law = &o->lo.law[0];
	struct hct_tree *tree;
	struct hct_tree_level *lv = NULL;
	struct hct_tree_state s;
	double hr;
	int st = tree_alloc(&o->tree, law, &tree, bad);
	if (st)
		return st;
	const size_t n = hct_tree_size(tree);
	fit_check(o, t, law, &o->tree, n);
	if (o->optimum) {
		struct hct_tree_optimum m;
		if ((st = hct_tree_optimum(tree, o->tol, (int)o->maxeval, &m)))
			goto out;
		boundary_note(o, t, &m, &o->tree, law->type->name);
		hr = m.ho;
		hct_table_comment(t, "optimum: Ho = %.10g, Q_opt = %.10g, Q_T = %.10g (H_r "
				  "admissible in [%.10g, %.10g])", m.ho, m.q_opt, m.q_t, m.hr_min,
				  m.hr_max);
	} else {
		hr = o->hr.v[0];
		if ((st = hct_tree_eval(tree, hr, o->tol, &s)))
			goto out;
		hct_table_comment(t, "at H_r = %.10g: Q_rbc = %.10g, Q_T = %.10g", hr, s.q_rbc,
				  s.q_t);
	}
	hct_table_comment(t, "L relative to L(1); weight = 2^((4a-b-1)(i-1)); share = the "
			  "level's fraction of the tree's resistance; Ht its tube hematocrit");
	if (!(lv = malloc(n * sizeof *lv))) {
		st = hct_error(HCT_ENOMEM, "no memory for %zu levels", n);
		goto out;
	}
	if ((st = hct_tree_levels(tree, hr, o->tol, lv)))
		goto out;
	hct_table_columns(t, sizeof cols / sizeof cols[0], cols);
	for (size_t i = 0; i < n && !st; i++) {
		double row[] = {(double)lv[i].level, lv[i].d, lv[i].l, lv[i].weight, lv[i].eta,
				lv[i].share, lv[i].ht};
		if (!(st = hct_table_row(t, row)))
			(*nrows)++;
	}
out:
	free(lv);
	hct_tree_free(tree);
	return st;
}

static int run(struct opts *o)
{
	size_t nrows = 0;
	struct hct_table t;
	bool bad = false;
	int st = hct_front_table(&fe, &t, false);
	if (st)
		return hct_front_fail(&fe, 1);
	header(o, &t);
	if (o->levels_table)
		st = run_levels(o, &t, &nrows, &bad);
	else if (o->optimum)
		st = run_optimum(o, &t, &nrows, &bad);
	else
		st = run_hr(o, &t, &nrows, &bad);
	return hct_front_commit(&fe, &t, st, bad ? 2 : 1);
}


enum { OPT_D1 = 1000, OPT_DMIN, OPT_TOL, OPT_MAXEVAL };
#define TREE_SHORTOPTS "n:a:b:r:oLqhV"

static const struct option tree_longopts[] = {
	{"d1", required_argument, NULL, OPT_D1},
	{"dmin", required_argument, NULL, OPT_DMIN},
	{"levels", required_argument, NULL, 'n'},
	{"a", required_argument, NULL, 'a'},
	{"b", required_argument, NULL, 'b'},
	{"hr", required_argument, NULL, 'r'},
	{"optimum", no_argument, NULL, 'o'},
	{"levels-table", no_argument, NULL, 'L'},
	{"tol", required_argument, NULL, OPT_TOL},
	{"maxeval", required_argument, NULL, OPT_MAXEVAL},
	{"quiet", no_argument, NULL, 'q'},
	{"help", no_argument, NULL, 'h'},
	{"version", no_argument, NULL, 'V'},
	{NULL, 0, NULL, 0},
};

/* The symmetric tree: options in, tree built, table out. */
static int tree_main(int argc, char **argv)
{
	static const struct hct_bounds tol_b = {"--tol", 1e-15, 0.1, false, false};
	struct opts o = {.tol = DEFAULT_TOL, .maxeval = DEFAULT_MAXEVAL};
	int c, r;

	hct_lawopt_init(&o.lo, NULL, "vitro");
	const char *shortopts = hct_lawopt_shortopts(&o.lo, TREE_SHORTOPTS);
	const struct option *longopts = hct_lawopt_longopts(&o.lo, tree_longopts);
	opterr = 0;
	while ((c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
		if (c != '?' && hct_lawopt_option(&o.lo, c, optarg) == 0)
			continue;
		switch (c) {
		case 'h':
			help(&o.lo);
			return hct_front_written(&fe);
		case 'V':
			return hct_front_version(&fe);
		case OPT_D1: o.d1_arg = optarg; break;
		case OPT_DMIN: o.dmin_arg = optarg; break;
		case 'n': o.levels_arg = optarg; break;
		case 'a': o.a_arg = optarg; break;
		case 'b': o.b_arg = optarg; break;
		case 'r': o.hr_arg = optarg; break;
		case 'o': o.optimum = true; break;
		case 'L': o.levels_table = true; break;
		case 'q': o.quiet = fe.quiet = true; break;
		case OPT_TOL:
			if (hct_parse_bounded(optarg, &tol_b, &o.tol))
				return usage_error("%s", hct_errmsg());
			break;
		case OPT_MAXEVAL: {
			long n;
			if (hct_parse_long(optarg, &n) || n < 10 || n > 100000)
				return usage_error("--maxeval: '%s' must be an integer in 10..100000",
						   optarg);
			o.maxeval = n;
			break;
		}
		default:
			return hct_front_bad_option(&fe, argv[optind - 1], shortopts);
		}
	}
	if (optind < argc)
		return usage_error("unexpected argument '%s'", argv[optind]);
	r = finish(&o);
	if (!r)
		r = run(&o);
	hct_list_free(&o.a);
	hct_list_free(&o.b);
	hct_list_free(&o.hr);
	return r;
}

/* The modes: hct-network [tree] OPTION..., hct-network file NET
 * OPTION..., hct-network generate tree|mesh OPTION...; without a
 * subcommand, --file NET or --generate KIND among the options (the old
 * spellings) select the general-network mode, else the tree. */
int main(int argc, char **argv)
{
	hct_front_init(&fe, PROG);
	if (argc > 1 && strcmp(argv[1], "tree") == 0)
		return tree_main(argc - 1, argv + 1);
	if (argc > 1 && strcmp(argv[1], "file") == 0)
		return hct_network_file_main(argc - 1, argv + 1, HCT_NETMODE_FILE);
	if (argc > 1 && strcmp(argv[1], "generate") == 0)
		return hct_network_file_main(argc - 1, argv + 1, HCT_NETMODE_GENERATE);
	if (hct_network_file_asked(argc, argv, TREE_SHORTOPTS, tree_longopts))
		return hct_network_file_main(argc, argv, HCT_NETMODE_OPTION);
	return tree_main(argc, argv);
}
