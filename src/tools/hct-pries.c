/* hct-pries — optimal hematocrit of the empirical Pries laws: apparent
 * viscosity in vitro (1992), in vivo (1994) or in vivo with an
 * endothelial surface layer (2005), with the Fåhræus relation between
 * tube and discharge hematocrit (1992 or 2005 constants).  Options in,
 * law constructed, the shared vessel tables out.
 */
#include "core/status.h"
#include "rheo/pries.h"
#include "tools/cli.h"
#include "tools/vesseltool.h"

#include <gsl/gsl_errno.h>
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

static void describe(const struct hct_vt *vt, struct hct_table *t)
{
	const struct hct_pries_params *p = vt->law.params;
	const struct hct_law_type *l = vt->law.type;
	hct_table_comment(t, "fahraeus = %s (H_t/H_d = H_d + (1 - H_d)(1 + 1.7 e^(-%s D) - "
			  "0.6 e^(-%s D)))", p->fahraeus == HCT_FAHRAEUS_2005 ? "2005" : "1992",
			  p->fahraeus == HCT_FAHRAEUS_2005 ? "0.415" : "0.35",
			  p->fahraeus == HCT_FAHRAEUS_2005 ? "0.011" : "0.01");
	if (l == &hct_law_vitro)
		hct_table_comment(t, "viscosity: in vitro, Pries, Neuhaus & Gaehtgens 1992");
	else if (l == &hct_law_vivo1994)
		hct_table_comment(t, "viscosity: in vivo, Pries et al. 1994, w = %.10g um", p->w);
	else
		hct_table_comment(t, "viscosity: in vivo with endothelial surface layer, "
				  "Pries & Secomb 2005");
}

static void help(void)
{
	fputs("Usage: hct-pries --diameter LIST|RANGE [OPTION]...\n"
	      "Optimal hematocrit of the empirical Pries laws of blood viscosity in a\n"
	      "tube, with the Fahraeus relation between tube and discharge hematocrit.\n\n"
	      "Model:\n"
	      "  -l, --law vitro|vivo1994|vivo2005\n"
	      "                             in vitro (1992, default), in vivo (1994), in\n"
	      "                             vivo with endothelial surface layer (2005)\n"
	      "  -f, --fahraeus 1992|2005   constants of the Fahraeus relation (1992)\n"
	      "  -w, --w UM                 layer width of the in vivo 1994 law, um (1.1)\n\n"
	      "Tables:\n"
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
	enum { OPT_LAW = 'l', OPT_FAHRAEUS = 'f', OPT_W = 'w' };
	static const struct option longopts[] = {
		HCT_VT_LONGOPTS,
		{"hd", required_argument, NULL, HCT_VT_OPT_HD},
		{"law", required_argument, NULL, OPT_LAW},
		{"fahraeus", required_argument, NULL, OPT_FAHRAEUS},
		{"w", required_argument, NULL, OPT_W},
		{NULL, 0, NULL, 0},
	};
	static const struct hct_bounds w_b = {"--w", 0, NAN, false, false};
	struct hct_pries_params p = hct_pries_default();
	const struct hct_law_type *law = &hct_law_vitro;
	const char *w = NULL;
	struct hct_vt vt;
	int c, r;

	gsl_set_error_handler_off();
	hct_vt_init(&vt, "hct-pries");
	opterr = 0;
	while ((c = getopt_long(argc, argv, HCT_VT_SHORTOPTS "l:f:w:", longopts, NULL)) != -1) {
		switch (c) {
		case 'h':
			help();
			return hct_cli_written(vt.prog);
		case 'V':
			printf("hct-pries %s\n", HCT_VERSION);
			return hct_cli_written(vt.prog);
		case OPT_LAW:
			if (!(law = hct_pries_law(optarg)))
				return hct_vt_usage_error(&vt, "--law: '%s' is not vitro, vivo1994 or "
							  "vivo2005", optarg);
			break;
		case OPT_FAHRAEUS:
			if (strcmp(optarg, "1992") == 0)
				p.fahraeus = HCT_FAHRAEUS_1992;
			else if (strcmp(optarg, "2005") == 0)
				p.fahraeus = HCT_FAHRAEUS_2005;
			else
				return hct_vt_usage_error(&vt, "--fahraeus: '%s' is not 1992 or 2005",
							  optarg);
			break;
		case OPT_W:
			w = optarg;
			break;
		case '?':
			return hct_cli_bad_option(vt.prog, argv[optind - 1], HCT_VT_SHORTOPTS "l:f:w:");
		default:
			if ((r = hct_vt_option(&vt, c, optarg)) != 0)
				return r == 1 ? hct_vt_usage_error(&vt, "unhandled option") : r;
		}
	}
	if (optind < argc)
		return hct_vt_usage_error(&vt, "unexpected argument '%s'", argv[optind]);
	if (w) {
		if (law != &hct_law_vivo1994)
			return hct_vt_usage_error(&vt, "--w is the layer width of --law vivo1994 only");
		if (hct_parse_bounded(w, &w_b, &p.w))
			return hct_vt_usage_error(&vt, "%s", hct_errmsg());
	}
	if ((r = hct_vt_finish(&vt)))
		return r;

	vt.law = (struct hct_law){law, &p};
	vt.ncol = sizeof cols / sizeof cols[0];
	vt.cols = cols;
	vt.row = row;
	vt.describe = describe;
	return hct_vt_run(&vt);
}
