/* lawopt.c — choose and configure a law of the rheo layer from the
 * command line (see lawopt.h).
 *
 * Order of precedence: the law's defaults, then the --params file, then
 * the options, whatever order they were typed in.  That is why options
 * are only stored as they come and everything is parsed in finish.
 */
#include "tools/lawopt.h"
#include "core/ini.h"
#include "core/parse.h"
#include "core/status.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum family { FAM_PRIES, FAM_TWOFLUID };

static const struct known {
	const char *name;
	const struct hct_law_type *type;
	enum family family;
	const char *title;
} known[] = {
	{"vitro", &hct_law_vitro, FAM_PRIES, "Pries, Neuhaus & Gaehtgens 1992, in vitro"},
	{"vivo1994", &hct_law_vivo1994, FAM_PRIES, "Pries et al. 1994, in vivo"},
	{"vivo2005", &hct_law_vivo2005, FAM_PRIES,
	 "Pries & Secomb 2005, in vivo with endothelial surface layer"},
	{"twofluid", &hct_law_twofluid, FAM_TWOFLUID,
	 "two-fluid model, Krieger-Dougherty core in a cell-free layer"},
};
enum { NKNOWN = sizeof known / sizeof known[0] };

static const char *const family_name[] = {"the Pries laws (vitro, vivo1994, vivo2005)",
					   "the twofluid law"};

void hct_lawopt_init(struct hct_lawopt *lo, const char *default_law)
{
	memset(lo, 0, sizeof *lo);
	lo->default_law = default_law;
	lo->twofluid = hct_twofluid_default();
	lo->pries = hct_pries_default();
}

int hct_lawopt_option(struct hct_lawopt *lo, int c, const char *arg)
{
	switch (c) {
	case HCT_LAWOPT_LAW: lo->law_arg = arg; return 0;
	case HCT_LAWOPT_GEOMETRY: lo->geometry_arg = arg; return 0;
	case HCT_LAWOPT_E0: lo->e0_arg = arg; return 0;
	case HCT_LAWOPT_INTRINSIC: lo->intrinsic_arg = arg; return 0;
	case HCT_LAWOPT_HMAX: lo->hmax_arg = arg; return 0;
	case HCT_LAWOPT_PARAMS: lo->params_arg = arg; return 0;
	case HCT_LAWOPT_FAHRAEUS: lo->fahraeus_arg = arg; return 0;
	default: return 1;
	}
}

static const char *names_list(char *buf, size_t n)
{
	size_t k = 0;
	buf[0] = '\0';
	for (size_t i = 0; i < NKNOWN && k < n; i++)
		k += (size_t)snprintf(buf + k, n - k, "%s%s", i ? ", " : "", known[i].name);
	return buf;
}

/* Split "vitro,twofluid" into known laws: idx[] gets their rows in known[]. */
static int parse_laws(const char *arg, bool list_ok, size_t *idx, size_t *n)
{
	char names[256];
	const char *p = arg;
	*n = 0;
	if (*arg == '\0')
		return hct_error(HCT_EINVAL, "--law: empty (one of %s)",
				 names_list(names, sizeof names));
	for (;;) {
		size_t len = strcspn(p, ",");
		size_t k;
		for (k = 0; k < NKNOWN; k++)
			if (strlen(known[k].name) == len && strncmp(known[k].name, p, len) == 0)
				break;
		if (k == NKNOWN)
			return hct_error(HCT_EINVAL, "--law: '%.*s' is not a law (one of %s)", (int)len,
					 p, names_list(names, sizeof names));
		for (size_t j = 0; j < *n; j++)
			if (idx[j] == k)
				return hct_error(HCT_EINVAL, "--law: '%s' is listed twice", known[k].name);
		if (*n == HCT_LAWOPT_MAX)
			return hct_error(HCT_EINVAL, "--law: more than %d laws", HCT_LAWOPT_MAX);
		idx[(*n)++] = k;
		if (p[len] == '\0')
			break;
		p += len + 1;
	}
	if (*n > 1 && !list_ok)
		return hct_error(HCT_EINVAL, "--law: '%s': this mode takes one law, not a list", arg);
	return HCT_OK;
}

static int read_params(struct hct_lawopt *lo)
{
	static const char *const sections[] = {"twofluid", NULL};
	struct hct_ini *ini;
	int st = hct_ini_alloc(&ini);
	if (!st)
		st = hct_ini_read_file(ini, lo->params_arg);
	if (!st)
		st = hct_ini_check_sections(ini, sections);
	if (!st)
		st = hct_twofluid_conf(ini, &lo->twofluid);
	if (!st)
		st = hct_ini_check_unused(ini);
	hct_ini_free(ini);
	return st ? hct_error_prefix(st, "--params: ") : HCT_OK;
}

int hct_lawopt_finish(struct hct_lawopt *lo, bool list_ok)
{
	static const struct hct_bounds e0_b = {"--e0", 0, NAN, false, false};
	static const struct hct_bounds in_b = {"--intrinsic", 0, NAN, true, false};
	static const struct hct_bounds hm_b = {"--hmax", HCT_TWOFLUID_HMAX_MIN, 1, false, false};
	const struct {
		const char *opt, *arg;
		enum family family;
	} uses[] = {
		{"--geometry", lo->geometry_arg, FAM_TWOFLUID},
		{"--e0", lo->e0_arg, FAM_TWOFLUID},
		{"--intrinsic", lo->intrinsic_arg, FAM_TWOFLUID},
		{"--hmax", lo->hmax_arg, FAM_TWOFLUID},
		{"--params", lo->params_arg, FAM_TWOFLUID},
		{"--fahraeus", lo->fahraeus_arg, FAM_PRIES},
	};
	size_t idx[HCT_LAWOPT_MAX], n;
	int st;

	if ((st = parse_laws(lo->law_arg ? lo->law_arg : lo->default_law, list_ok, idx, &n)))
		return st;
	for (size_t u = 0; u < sizeof uses / sizeof uses[0]; u++) {
		bool used = false;
		if (!uses[u].arg)
			continue;
		for (size_t j = 0; j < n; j++)
			used |= known[idx[j]].family == uses[u].family;
		if (!used)
			return hct_error(HCT_EINVAL, "%s applies to %s, which --law %s does not name",
					 uses[u].opt, family_name[uses[u].family],
					 lo->law_arg ? lo->law_arg : lo->default_law);
	}

	lo->twofluid = hct_twofluid_default();
	if (lo->params_arg && (st = read_params(lo)))
		return st;
	if (lo->geometry_arg) {
		if (strcmp(lo->geometry_arg, "tube") == 0)
			lo->twofluid.geometry = HCT_GEOM_TUBE;
		else if (strcmp(lo->geometry_arg, "slit") == 0)
			lo->twofluid.geometry = HCT_GEOM_SLIT;
		else
			return hct_error(HCT_EINVAL, "--geometry: '%s' is not tube or slit",
					 lo->geometry_arg);
	}
	if ((lo->e0_arg && (st = hct_parse_bounded(lo->e0_arg, &e0_b, &lo->twofluid.e0))) ||
	    (lo->intrinsic_arg &&
	     (st = hct_parse_bounded(lo->intrinsic_arg, &in_b, &lo->twofluid.intrinsic))) ||
	    (lo->hmax_arg && (st = hct_parse_bounded(lo->hmax_arg, &hm_b, &lo->twofluid.hmax))))
		return st;
	if ((st = hct_twofluid_check(&lo->twofluid)))
		return st;
	lo->pries = hct_pries_default();
	if (lo->fahraeus_arg) {
		if (strcmp(lo->fahraeus_arg, "1992") == 0)
			lo->pries.fahraeus = HCT_FAHRAEUS_1992;
		else if (strcmp(lo->fahraeus_arg, "2005") == 0)
			lo->pries.fahraeus = HCT_FAHRAEUS_2005;
		else
			return hct_error(HCT_EINVAL, "--fahraeus: '%s' is not 1992 or 2005",
					 lo->fahraeus_arg);
	}
	if ((st = hct_pries_check(&lo->pries)))
		return st;

	lo->n = n;
	for (size_t j = 0; j < n; j++) {
		const void *params = NULL;
		switch (known[idx[j]].family) {
		case FAM_PRIES: params = &lo->pries; break;
		case FAM_TWOFLUID: params = &lo->twofluid; break;
		}
		lo->law[j] = (struct hct_law){known[idx[j]].type, params};
	}
	return HCT_OK;
}

static const struct known *lookup(const struct hct_law_type *type)
{
	for (size_t k = 0; k < NKNOWN; k++)
		if (known[k].type == type)
			return &known[k];
	return NULL;
}

void hct_lawopt_describe(const struct hct_lawopt *lo, struct hct_table *t)
{
	for (size_t j = 0; j < lo->n; j++) {
		const struct known *k = lookup(lo->law[j].type);
		if (!k)
			continue;
		switch (k->family) {
		case FAM_PRIES: {
			const struct hct_pries_params *p = lo->law[j].params;
			char w[64] = "";
			if (k->type == &hct_law_vivo1994)
				snprintf(w, sizeof w, ", W = %.10g um", p->w);
			hct_table_comment(t, "law %zu = %s (%s): Fahraeus relation of %s%s", j + 1,
					  k->name, k->title,
					  p->fahraeus == HCT_FAHRAEUS_1992 ? "Pries et al. 1992"
									   : "Pries & Secomb 2005",
					  w);
			break;
		}
		case FAM_TWOFLUID: {
			const struct hct_twofluid_params *p = lo->law[j].params;
			hct_table_comment(t, "law %zu = %s (%s): geometry = %s, e0 = %.10g um, "
					  "intrinsic = %.10g, hmax = %.10g%s%s", j + 1, k->name, k->title,
					  p->geometry == HCT_GEOM_TUBE ? "tube" : "slit", p->e0,
					  p->intrinsic, p->hmax, lo->params_arg ? ", params = " : "",
					  lo->params_arg ? lo->params_arg : "");
			break;
		}
		}
	}
}

void hct_lawopt_help(FILE *f)
{
	char names[256];
	fprintf(f, "  -l, --law NAME[,NAME...]   viscosity law of every vessel:\n"
		   "                             %s\n", names_list(names, sizeof names));
	fputs("      --fahraeus 1992|2005   Fahraeus relation of the Pries laws: constants of\n"
	      "                             Pries et al. 1992 (default) or Pries & Secomb 2005\n"
	      "  -g, --geometry tube|slit   two-fluid vessel geometry (default tube)\n"
	      "  -e, --e0 UM                two-fluid cell-free layer at H_t = 0, um (2)\n"
	      "  -i, --intrinsic K          two-fluid intrinsic viscosity [eta] (2.5)\n"
	      "  -m, --hmax HM              two-fluid maximal packing, 1e-100..1 (1)\n"
	      "  -p, --params FILE          read [twofluid] e0, intrinsic, hmax, geometry\n"
	      "                             (options on the command line win)\n", f);
}
