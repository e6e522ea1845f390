/* hct-twofluid — optimal hematocrit of the two-fluid model: a
 * Krieger–Dougherty core inside a cell-free plasma layer, in a tube or a
 * slit.  Options in, law constructed, the shared vessel tables out.
 */
#include "core/status.h"
#include "rheo/twofluid.h"
#include "tools/cli.h"
#include "tools/lawopt.h"
#include "tools/vesseltool.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const cols[] = {"D", "Ht", "H_core", "e", "eta_core", "Q_rbc", "H_r"};

static int row(const struct hct_vt *vt, double D, const struct hct_vessel *v, double *out)
{
	struct hct_twofluid_state s;
	int st = hct_twofluid_eval(vt->law.params, D, v->ht, &s);
	if (st)
		return st;
	double r[] = {D, s.ht, s.h_core, s.e, s.eta_core, s.q_rbc, s.h_r};
	memcpy(out, r, sizeof r);
	return HCT_OK;
}

static void help(const struct hct_lawopt *lo)
{
	fputs("Usage: hct-twofluid --diameter LIST|RANGE [OPTION]...\n"
	      "Optimal hematocrit of the two-fluid model (cell-free layer around a\n"
	      "Krieger-Dougherty core) in a tube or a slit, at fixed pressure drop.\n\n"
	      "Model:\n", stdout);
	hct_lawopt_help(lo, false, stdout);
	fputs("\nTables:\n", stdout);
	hct_vt_help_common(stdout);
	fputs("\nDefault columns: D Ht H_core e eta_core Q_rbc H_r\n"
	      "--optimum: D Ho Q_opt Hr_opt Ht_min Ht_max [Ht_HR Q_HR Q_HR_rel]\n"
	      "--crossing: D_star Ho Q_opt\n"
	      "Exit status: 0 success, 1 computation failed, 2 bad usage or input.\n"
	      "See hct-twofluid(1) and hct(7).\n", stdout);
}

int main(int argc, char **argv)
{
	static const struct option vt_longopts[] = {
		HCT_VT_LONGOPTS,
		{NULL, 0, NULL, 0},
	};
	struct hct_lawopt lo;
	struct hct_vt vt;
	int c, r;

	hct_vt_init(&vt, "hct-twofluid");
	hct_lawopt_init(&lo, "twofluid", "twofluid");
	const char *shortopts = hct_lawopt_shortopts(&lo, HCT_VT_SHORTOPTS);
	const struct option *longopts = hct_lawopt_longopts(&lo, vt_longopts);
	opterr = 0;
	while ((c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
		if (c != '?' && hct_lawopt_option(&lo, c, optarg) == 0)
			continue;
		switch (c) {
		case 'h':
			help(&lo);
			return hct_front_written(&vt.fe);
		case 'V':
			return hct_front_version(&vt.fe);
		case '?':
			return hct_front_bad_option(&vt.fe, argv[optind - 1], shortopts);
		default:
			if ((r = hct_vt_option(&vt, c, optarg)) != 0)
				return r == 1 ? hct_vt_usage_error(&vt, "unhandled option") : r;
		}
	}
	if (optind < argc)
		return hct_vt_usage_error(&vt, "unexpected argument '%s'", argv[optind]);
	/* The parameter file first, then the options on top of it. */
	if (hct_lawopt_finish(&lo, false))
		return hct_vt_usage_error(&vt, "%s", hct_errmsg());
	if ((r = hct_vt_finish(&vt)))
		return r;
	vt.law = lo.law[0];
	vt.lo = &lo;
	vt.ncol = sizeof cols / sizeof cols[0];
	vt.cols = cols;
	vt.row = row;
	return hct_vt_run(&vt);
}
