/* lawopt.c — choose and configure a law of the rheo layer from the
 * command line (see lawopt.h).  Everything comes from the laws'
 * parameter tables: a new law needs no change here.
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

/* The short letters of the parameters that have one. */
static const struct {
	const char *name;
	char letter;
} letters[] = {
	{"geometry", 'g'}, {"e0", 'e'}, {"intrinsic", 'i'}, {"hmax", 'm'},
	{"fahraeus", 'f'}, {"w", 'w'},
};

static char letter_of(const char *name)
{
	for (size_t i = 0; i < sizeof letters / sizeof letters[0]; i++)
		if (strcmp(letters[i].name, name) == 0)
			return letters[i].letter;
	return 0;
}

static int add_allowed(struct hct_lawopt *lo, const struct hct_law_type *t)
{
	if (lo->nallowed == HCT_LAWOPT_MAX)
		return hct_error(HCT_EINVAL, "more than %d laws", HCT_LAWOPT_MAX);
	lo->allowed[lo->nallowed++] = t;
	for (size_t i = 0; i < t->nparam; i++) {
		size_t k;
		for (k = 0; k < lo->nopt; k++)
			if (strcmp(lo->opt[k].name, t->param[i].name) == 0)
				break;
		if (k < lo->nopt)
			continue;
		if (lo->nopt == HCT_LAWOPT_NOPT)
			return hct_error(HCT_EINVAL, "more than %d law parameters", HCT_LAWOPT_NOPT);
		lo->opt[lo->nopt] = (struct hct_lawopt_param){t->param[i].name,
			HCT_LAWOPT_CODE + (int)lo->nopt, NULL, &t->param[i]};
		lo->nopt++;
	}
	return HCT_OK;
}

int hct_lawopt_init(struct hct_lawopt *lo, const char *laws, const char *default_law)
{
	int st = HCT_OK;
	memset(lo, 0, sizeof *lo);
	lo->default_law = default_law;
	if (!laws) {
		for (size_t i = 0; hct_law_nth(i) && !st; i++)
			st = add_allowed(lo, hct_law_nth(i));
		return st;
	}
	for (const char *p = laws; !st;) {
		char name[64];
		size_t len = strcspn(p, ",");
		const struct hct_law_type *t;
		snprintf(name, sizeof name, "%.*s", (int)len, p);
		if (!(t = hct_law_find(name)))
			return hct_error(HCT_EINVAL, "no law '%s'", name);
		st = add_allowed(lo, t);
		if (p[len] == '\0')
			break;
		p += len + 1;
	}
	return st;
}

const char *hct_lawopt_shortopts(struct hct_lawopt *lo, const char *tool)
{
	size_t k = (size_t)snprintf(lo->shortopts, sizeof lo->shortopts, "%s", tool);
	char own[3] = "l:";
	for (size_t i = 0; i < lo->nopt + 2 && k + 3 < sizeof lo->shortopts; i++) {
		char c = i == lo->nopt ? 'l' : i == lo->nopt + 1 ? 'p' : letter_of(lo->opt[i].name);
		if (!c || strchr(tool, c) || (c == 'l' && lo->nallowed < 2))
			continue;
		if (i < lo->nopt)
			lo->opt[i].code = c;
		own[0] = c;
		memcpy(lo->shortopts + k, own, 3);
		k += 2;
	}
	return lo->shortopts;
}

const struct option *hct_lawopt_longopts(struct hct_lawopt *lo, const struct option *tool)
{
	size_t k = 0;
	for (; tool && tool[k].name && k + lo->nopt + 3 < HCT_LAWOPT_NLONG; k++)
		lo->longopts[k] = tool[k];
	if (lo->nallowed > 1)
		lo->longopts[k++] = (struct option){"law", required_argument, NULL, HCT_LAWOPT_LAW};
	lo->longopts[k++] = (struct option){"params", required_argument, NULL, HCT_LAWOPT_PARAMS};
	for (size_t i = 0; i < lo->nopt; i++)
		lo->longopts[k++] = (struct option){lo->opt[i].name, required_argument, NULL,
						    lo->opt[i].code};
	lo->longopts[k] = (struct option){NULL, 0, NULL, 0};
	return lo->longopts;
}

int hct_lawopt_option(struct hct_lawopt *lo, int c, const char *arg)
{
	if (c == HCT_LAWOPT_LAW && lo->nallowed > 1) {
		lo->law_arg = arg;
		return 0;
	}
	if (c == HCT_LAWOPT_PARAMS) {
		lo->params_arg = arg;
		return 0;
	}
	for (size_t i = 0; i < lo->nopt; i++)
		if (lo->opt[i].code == c) {
			lo->opt[i].arg = arg;
			return 0;
		}
	return 1;
}

/* "a, b or c" (conj "or") of the laws in list[0..n-1]. */
static const char *names_conj(const struct hct_law_type *const *list, size_t n,
			      const char *conj, char *buf, size_t size)
{
	size_t k = 0;
	buf[0] = '\0';
	for (size_t i = 0; i < n && k < size; i++)
		k += (size_t)snprintf(buf + k, size - k, "%s%s%s%s", i == 0 ? "" : i + 1 == n ? " " : ", ",
				      i && i + 1 == n ? conj : "", i && i + 1 == n ? " " : "",
				      list[i]->name);
	return buf;
}

static const char *names_of(const struct hct_law_type *const *list, size_t n, char *buf,
			    size_t size)
{
	return names_conj(list, n, "or", buf, size);
}

/* Split "vitro,twofluid" into offered laws. */
static int parse_laws(const struct hct_lawopt *lo, const char *arg, bool list_ok,
		      const struct hct_law_type **law, size_t *n)
{
	char names[256];
	const char *p = arg;
	*n = 0;
	if (*arg == '\0')
		return hct_error(HCT_EINVAL, "--law: empty (one of %s)",
				 names_of(lo->allowed, lo->nallowed, names, sizeof names));
	for (;;) {
		size_t len = strcspn(p, ",");
		size_t k;
		for (k = 0; k < lo->nallowed; k++)
			if (strlen(lo->allowed[k]->name) == len &&
			    strncmp(lo->allowed[k]->name, p, len) == 0)
				break;
		if (k == lo->nallowed)
			return hct_error(HCT_EINVAL, "--law: '%.*s' is not %s", (int)len, p,
					 names_of(lo->allowed, lo->nallowed, names, sizeof names));
		for (size_t j = 0; j < *n; j++)
			if (law[j] == lo->allowed[k])
				return hct_error(HCT_EINVAL, "--law: '%s' is listed twice",
						 lo->allowed[k]->name);
		law[(*n)++] = lo->allowed[k];
		if (p[len] == '\0')
			break;
		p += len + 1;
	}
	if (*n > 1 && !list_ok)
		return hct_error(HCT_EINVAL, "--law: '%s': this mode takes one law, not a list", arg);
	return HCT_OK;
}

/* The parameter option given for none of the laws in force. */
static int unused_option(const struct hct_lawopt *lo, const struct hct_lawopt_param *o,
			 const char *laws)
{
	const struct hct_law_type *have[HCT_LAWOPT_MAX] = {NULL};
	char names[256];
	size_t n = 0;
	for (size_t k = 0; k < lo->nallowed; k++)
		if (hct_law_param_index(lo->allowed[k], o->name) >= 0)
			have[n++] = lo->allowed[k];
	names_conj(have, n, "and", names, sizeof names);
	if (n == 1)
		return hct_error(HCT_EINVAL, "--%s applies to the %s law, which --law %s does not "
				 "name", o->name, names, laws);
	return hct_error(HCT_EINVAL, "--%s applies to the laws %s, which --law %s does not name",
			 o->name, names, laws);
}

static bool listed_section(const struct hct_lawopt *lo, const char *section)
{
	for (size_t j = 0; j < lo->n; j++)
		if (lo->law[j].type->section && strcmp(lo->law[j].type->section, section) == 0)
			return true;
	return false;
}

static int read_params(struct hct_lawopt *lo, const char *laws)
{
	const char *sections[HCT_LAWOPT_MAX + 1];
	size_t ns = 0;
	struct hct_ini *ini;
	int st = hct_ini_alloc(&ini);
	if (!st)
		st = hct_ini_read_file(ini, lo->params_arg);
	/* A section of the laws not in force: its values would be ignored. */
	for (size_t i = 0; !st && i < lo->nallowed; i++) {
		const struct hct_law_type *t = lo->allowed[i], *of[HCT_LAWOPT_MAX] = {NULL};
		char names[256];
		size_t n = 0;
		if (!t->section || listed_section(lo, t->section) || !hct_ini_has_section(ini, t->section))
			continue;
		for (size_t k = 0; k < lo->nallowed; k++)
			if (lo->allowed[k]->section && !strcmp(lo->allowed[k]->section, t->section))
				of[n++] = lo->allowed[k];
		st = hct_error(HCT_EINVAL, "%s: section [%s] holds parameters of %s, which --law "
			       "%s does not name", lo->params_arg, t->section,
			       names_conj(of, n, "and", names, sizeof names), laws);
	}
	for (size_t j = 0; j < lo->n; j++) {
		const char *s = lo->law[j].type->section;
		bool dup = false;
		for (size_t k = 0; k < ns && s; k++)
			dup |= strcmp(sections[k], s) == 0;
		if (s && !dup)
			sections[ns++] = s;
	}
	sections[ns] = NULL;
	if (!st)
		st = hct_ini_check_sections(ini, sections);
	for (size_t j = 0; j < lo->n && !st; j++)
		st = hct_law_params_conf(lo->law[j].type, ini, &lo->params[j]);
	if (!st)
		st = hct_ini_check_unused(ini);
	hct_ini_free(ini);
	return st ? hct_error_prefix(st, "--params: ") : HCT_OK;
}

int hct_lawopt_finish(struct hct_lawopt *lo, bool list_ok)
{
	const struct hct_law_type *law[HCT_LAWOPT_MAX];
	const char *laws = lo->law_arg ? lo->law_arg : lo->default_law;
	size_t n;
	int st;

	if ((st = parse_laws(lo, laws, list_ok, law, &n)))
		return st;
	for (size_t k = 0; k < lo->nopt; k++) {
		bool used = false;
		if (!lo->opt[k].arg)
			continue;
		for (size_t j = 0; j < n; j++)
			used |= hct_law_param_index(law[j], lo->opt[k].name) >= 0;
		if (!used)
			return unused_option(lo, &lo->opt[k], laws);
	}
	lo->n = n;
	for (size_t j = 0; j < n; j++) {
		if (law[j]->params_size > sizeof lo->params[j])
			return hct_error(HCT_EINVAL, "the parameters of the %s law take %zu bytes, "
					 "more than HCT_LAW_PARAMS_MAX", law[j]->name,
					 law[j]->params_size);
		hct_law_params_default(law[j], &lo->params[j]);
		lo->law[j] = (struct hct_law){law[j], &lo->params[j]};
	}
	if (lo->params_arg && (st = read_params(lo, laws)))
		return st;
	for (size_t j = 0; j < n; j++) {
		for (size_t k = 0; k < lo->nopt; k++) {
			char what[80];
			int i = hct_law_param_index(law[j], lo->opt[k].name);
			if (i < 0 || !lo->opt[k].arg)
				continue;
			snprintf(what, sizeof what, "--%s", lo->opt[k].name);
			if ((st = hct_law_param_parse(law[j], &lo->params[j], (size_t)i, lo->opt[k].arg,
						      what)))
				return st;
		}
		if ((st = hct_law_params_check(law[j], &lo->params[j])))
			return st;
	}
	return HCT_OK;
}

void hct_lawopt_line(const struct hct_lawopt *lo, size_t j, char *buf, size_t n)
{
	const struct hct_law *l = &lo->law[j];
	char ps[512];
	hct_law_params_describe(l->type, l->params, ps, sizeof ps);
	snprintf(buf, n, "%s (%s)%s%s%s%s", l->type->name, l->type->title ? l->type->title : "",
		 ps[0] ? ": " : "", ps,
		 lo->params_arg && l->type->nparam ? ps[0] ? ", params = " : ": params = " : "",
		 lo->params_arg && l->type->nparam ? lo->params_arg : "");
}

void hct_lawopt_describe(const struct hct_lawopt *lo, struct hct_table *t)
{
	for (size_t j = 0; j < lo->n; j++) {
		char line[1024];
		hct_lawopt_line(lo, j, line, sizeof line);
		hct_table_comment(t, "law %zu = %s", j + 1, line);
	}
}

/* "  -e, --e0 UM" padded to the description's column, or on a line of
 * its own when longer. */
static void help_head(FILE *f, char letter, const char *name, const char *meta)
{
	char head[128];
	int w;
	if (letter)
		w = snprintf(head, sizeof head, "  -%c, --%s %s", letter, name, meta);
	else
		w = snprintf(head, sizeof head, "      --%s %s", name, meta);
	if (w < 29)
		fprintf(f, "%-29s", head);
	else
		fprintf(f, "%s\n%29s", head, "");
}

void hct_lawopt_help(const struct hct_lawopt *lo, bool list, FILE *f)
{
	char names[256];
	if (lo->nallowed > 1) {
		const char *l = strchr(lo->shortopts, 'l') ? "l" : "";
		size_t k = 0;
		for (size_t i = 0; i < lo->nallowed && k < sizeof names; i++)
			k += (size_t)snprintf(names + k, sizeof names - k, "%s%s",
					      i ? list ? ", " : "|" : "", lo->allowed[i]->name);
		if (list) {
			help_head(f, *l, "law", "NAME[,NAME...]");
			fprintf(f, "viscosity law of every vessel (default %s):\n%29s%s\n",
				lo->default_law, "", names);
		} else {
			help_head(f, *l, "law", names);
			fprintf(f, "viscosity law (default %s)\n", lo->default_law);
		}
	}
	for (size_t k = 0; k < lo->nopt; k++) {
		const struct hct_law_param *p = lo->opt[k].p;
		int c = lo->opt[k].code;
		help_head(f, c < 256 ? (char)c : 0, p->name, p->meta);
		char def[64];
		if (p->kind == HCT_PARAM_CHOICE)
			snprintf(def, sizeof def, "%s", p->choices[(int)p->def]);
		else
			snprintf(def, sizeof def, "%g", p->def);
		/* "(default X)" where the line has room, "(X)" where not */
		if (29 + strlen(p->doc) + strlen(def) + 11 <= 79)
			fprintf(f, "%s (default %s)\n", p->doc, def);
		else
			fprintf(f, "%s (%s)\n", p->doc, def);
	}
	help_head(f, strchr(lo->shortopts, 'p') ? 'p' : 0, "params", "FILE");
	fputs("read the laws' parameters from FILE:\n", f);
	for (size_t i = 0; i < lo->nallowed; i++) {
		const struct hct_law_type *t = lo->allowed[i];
		bool seen = false;
		for (size_t j = 0; j < i; j++)
			seen |= lo->allowed[j]->section && t->section &&
				strcmp(lo->allowed[j]->section, t->section) == 0;
		if (seen || !t->section)
			continue;
		fprintf(f, "%29s[%s]", "", t->section);
		/* Every key of the section: the union over its laws. */
		for (size_t k = 0; k < lo->nopt; k++) {
			bool in = false;
			for (size_t j = i; j < lo->nallowed && !in; j++)
				in = lo->allowed[j]->section &&
				     strcmp(lo->allowed[j]->section, t->section) == 0 &&
				     hct_law_param_index(lo->allowed[j], lo->opt[k].name) >= 0;
			if (in)
				fprintf(f, " %s", lo->opt[k].name);
		}
		fputc('\n', f);
	}
	fprintf(f, "%29s(options on the command line win)\n", "");
}
