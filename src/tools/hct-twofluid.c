/* hct-twofluid — optimal hematocrit of the two-fluid model: a
 * Krieger–Dougherty core inside a cell-free plasma layer, in a tube or a
 * slit.  Options in, law constructed, the shared vessel tables out.
 */
#include "core/ini.h"
#include "core/status.h"
#include "rheo/twofluid.h"
#include "tools/cli.h"
#include "tools/vesseltool.h"

#include <gsl/gsl_errno.h>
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

static void describe(const struct hct_vt *vt, struct hct_table *t)
{
	const struct hct_twofluid_params *p = vt->law.params;
	const char *file = vt->ctx;
	hct_table_comment(t, "geometry = %s, e0 = %.10g um, intrinsic = %.10g, hmax = %.10g%s%s",
			  p->geometry == HCT_GEOM_TUBE ? "tube" : "slit", p->e0, p->intrinsic,
			  p->hmax, file ? ", params = " : "", file ? file : "");
}

/* H_t >= H_m is never admissible: an asked-for value there is bad input;
 * the default grid is simply cut at H_m. */
static int check_grid(struct hct_vt *vt, const struct hct_twofluid_params *p)
{
	if (vt->grid_arg) {
		for (size_t i = 0; i < vt->grid.n; i++)
			if (!(vt->grid.v[i] < p->hmax))
				return hct_vt_usage_error(vt, "--ht: %.10g >= hmax = %.10g: the model "
							  "needs H_t < H_m", vt->grid.v[i], p->hmax);
	} else {
		size_t n = 0;
		for (size_t i = 0; i < vt->grid.n; i++)
			if (vt->grid.v[i] < p->hmax)
				vt->grid.v[n++] = vt->grid.v[i];
		vt->grid.n = n;
	}
	if (!isnan(vt->reservoir) && !(vt->reservoir < p->hmax))
		return hct_vt_usage_error(vt, "--reservoir: %.10g >= hmax = %.10g", vt->reservoir,
					  p->hmax);
	return 0;
}

static void help(void)
{
	fputs("Usage: hct-twofluid --diameter LIST|RANGE [OPTION]...\n"
	      "Optimal hematocrit of the two-fluid model (cell-free layer around a\n"
	      "Krieger-Dougherty core) in a tube or a slit, at fixed pressure drop.\n\n"
	      "Model:\n"
	      "  -g, --geometry tube|slit   vessel geometry (default tube)\n"
	      "  -e, --e0 UM                cell-free layer at H_t = 0, um (default 2)\n"
	      "  -i, --intrinsic K          intrinsic viscosity [eta] (default 2.5)\n"
	      "  -m, --hmax HM              maximal packing, 1e-100..1 (default 1)\n"
	      "  -p, --params FILE          read [twofluid] e0, intrinsic, hmax, geometry\n"
	      "                             (options given on the command line win)\n\n"
	      "Tables:\n", stdout);
	hct_vt_help_common(stdout);
	fputs("\nDefault columns: D Ht H_core e eta_core Q_rbc H_r\n"
	      "--optimum: D Ho Q_opt Hr_opt Ht_min Ht_max [Ht_HR Q_HR Q_HR_rel]\n"
	      "--crossing: D_star Ho Q_opt\n"
	      "Exit status: 0 success, 1 computation failed, 2 bad usage or input.\n"
	      "See hct-twofluid(1) and hct(7).\n", stdout);
}

int main(int argc, char **argv)
{
	enum { OPT_GEOMETRY = 'g', OPT_E0 = 'e', OPT_INTRINSIC = 'i', OPT_HMAX = 'm',
	       OPT_PARAMS = 'p' };
	static const struct option longopts[] = {
		HCT_VT_LONGOPTS,
		{"geometry", required_argument, NULL, OPT_GEOMETRY},
		{"e0", required_argument, NULL, OPT_E0},
		{"intrinsic", required_argument, NULL, OPT_INTRINSIC},
		{"hmax", required_argument, NULL, OPT_HMAX},
		{"params", required_argument, NULL, OPT_PARAMS},
		{NULL, 0, NULL, 0},
	};
	static const struct hct_bounds e0_b = {"--e0", 0, NAN, false, false};
	static const struct hct_bounds in_b = {"--intrinsic", 0, NAN, true, false};
	static const struct hct_bounds hm_b = {"--hmax", HCT_TWOFLUID_HMAX_MIN, 1, false, false};
	struct hct_twofluid_params p = hct_twofluid_default();
	const char *geometry = NULL, *e0 = NULL, *intrinsic = NULL, *hmax = NULL, *params = NULL;
	struct hct_vt vt;
	int c, r;

	gsl_set_error_handler_off();
	hct_vt_init(&vt, "hct-twofluid");
	opterr = 0;
	while ((c = getopt_long(argc, argv, HCT_VT_SHORTOPTS "g:e:i:m:p:", longopts, NULL)) != -1) {
		switch (c) {
		case 'h':
			help();
			return hct_cli_written(vt.prog);
		case 'V':
			printf("hct-twofluid %s\n", HCT_VERSION);
			return hct_cli_written(vt.prog);
		case OPT_GEOMETRY: geometry = optarg; break;
		case OPT_E0: e0 = optarg; break;
		case OPT_INTRINSIC: intrinsic = optarg; break;
		case OPT_HMAX: hmax = optarg; break;
		case OPT_PARAMS: params = optarg; break;
		case '?':
			return hct_cli_bad_option(vt.prog, argv[optind - 1], HCT_VT_SHORTOPTS "g:e:i:m:p:");
		default:
			if ((r = hct_vt_option(&vt, c, optarg)) != 0)
				return r == 1 ? hct_vt_usage_error(&vt, "unhandled option") : r;
		}
	}
	if (optind < argc)
		return hct_vt_usage_error(&vt, "unexpected argument '%s'", argv[optind]);

	/* The parameter file first, then the options on top of it. */
	if (params) {
		struct hct_ini *ini;
		int st = hct_ini_alloc(&ini);
		static const char *const sections[] = {"twofluid", NULL};
		if (!st)
			st = hct_ini_read_file(ini, params);
		if (!st)
			st = hct_ini_check_sections(ini, sections);
		if (!st)
			st = hct_twofluid_conf(ini, &p);
		if (!st)
			st = hct_ini_check_unused(ini);
		hct_ini_free(ini);
		if (st)
			return hct_vt_usage_error(&vt, "--params: %s", hct_errmsg());
	}
	if (geometry) {
		if (strcmp(geometry, "tube") == 0)
			p.geometry = HCT_GEOM_TUBE;
		else if (strcmp(geometry, "slit") == 0)
			p.geometry = HCT_GEOM_SLIT;
		else
			return hct_vt_usage_error(&vt, "--geometry: '%s' is not tube or slit", geometry);
	}
	if ((e0 && hct_parse_bounded(e0, &e0_b, &p.e0)) ||
	    (intrinsic && hct_parse_bounded(intrinsic, &in_b, &p.intrinsic)) ||
	    (hmax && hct_parse_bounded(hmax, &hm_b, &p.hmax)))
		return hct_vt_usage_error(&vt, "%s", hct_errmsg());
	if ((r = hct_vt_finish(&vt)))
		return r;
	if ((r = check_grid(&vt, &p))) {
		hct_vt_free(&vt);
		return r;
	}
	vt.law = (struct hct_law){&hct_law_twofluid, &p};
	vt.ncol = sizeof cols / sizeof cols[0];
	vt.cols = cols;
	vt.row = row;
	vt.describe = describe;
	vt.ctx = params;
	return hct_vt_run(&vt);
}
