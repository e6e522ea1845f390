/* hct-pries — optimal hematocrit of the empirical Pries laws: apparent
 * viscosity in vitro (1992), in vivo (1994) or in vivo with an
 * endothelial surface layer (2005), with the Fåhræus relation between
 * tube and discharge hematocrit (1992 or 2005 constants).  Options in,
 * law constructed, the shared vessel tables out.
 */
#include "core/status.h"
#include "rheo/pries.h"
#include "tools/cli.h"
#include "tools/lawopt.h"
#include "tools/vesseltool.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const cols[] = {"D", "Ht", "Hd", "eta_app", "Q_rbc"};

static int row(const struct hct_vt *vt, double D, const struct hct_vessel *v, double *out)
{
	double r[] = {D, v->ht, v->hd, hct_vessel_eta(v), hct_vessel_qrbc(v)};
	(void)vt;
	memcpy(out, r, sizeof r);
	return HCT_OK;
}

/* The law's line names the constants; this one shows the relation. */
static void describe(const struct hct_vt *vt, struct hct_table *t)
{
	const struct hct_pries_params *p = vt->law.params;
	const bool f05 = p->fahraeus == HCT_FAHRAEUS_2005;
	hct_table_comment(t, "Fahraeus relation: H_t/H_d = H_d + (1 - H_d)(1 + 1.7 e^(-%s D) - "
			  "0.6 e^(-%s D))", f05 ? "0.415" : "0.35", f05 ? "0.011" : "0.01");
}

static void help(const struct hct_lawopt *lo)
{
	fputs("Usage: hct-pries --diameter LIST|RANGE [OPTION]...\n"
	      "Optimal hematocrit of the empirical Pries laws of blood viscosity in a\n"
	      "tube, with the Fahraeus relation between tube and discharge hematocrit.\n\n"
	      "Model:\n", stdout);
	hct_lawopt_help(lo, false, stdout);
	fputs("\nTables:\n"
	      "      --hd LIST|RANGE        tabulate by discharge hematocrit instead of --ht\n",
	      stdout);
	hct_vt_help_common(stdout);
	fputs("\nDefault columns: D Ht Hd eta_app Q_rbc\n"
	      "--optimum: D Ho Q_opt Hr_opt Ht_min Ht_max [Ht_HR Q_HR Q_HR_rel]\n"
	      "--crossing: D_star Ho Q_opt\n"
	      "Exit status: 0 success, 1 computation failed, 2 bad usage or input.\n"
	      "See hct-pries(1) and hct(7).\n", stdout);
}

int main(int argc, char **argv)
{
	static const struct option vt_longopts[] = {
		HCT_VT_LONGOPTS,
		{"hd", required_argument, NULL, HCT_VT_OPT_HD},
		{NULL, 0, NULL, 0},
	};
	struct hct_lawopt lo;
	struct hct_vt vt;
	int c, r;

	hct_vt_init(&vt, "hct-pries");
	hct_lawopt_init(&lo, "vitro,vivo1994,vivo2005", "vitro");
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
	if (hct_lawopt_finish(&lo, false))
		return hct_vt_usage_error(&vt, "%s", hct_errmsg());
	if ((r = hct_vt_finish(&vt)))
		return r;

	vt.law = lo.law[0];
	vt.lo = &lo;
	vt.ncol = sizeof cols / sizeof cols[0];
	vt.cols = cols;
	vt.row = row;
	vt.describe = describe;
	return hct_vt_run(&vt);
}
