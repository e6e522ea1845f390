/* lawopt.h — the command-line options that choose and configure a law of
 * the rheo layer, for every tool.  Front-end code: it parses options,
 * reads the --params file and constructs struct hct_law values; it prints
 * nothing.  Its options come from the laws' parameter tables (law.h):
 *
 *   --law NAME[,NAME...]   the law (only when the tool offers several)
 *   --PARAM VALUE          every parameter of the laws the tool offers,
 *                          e.g. --e0, --geometry (two-fluid), --fahraeus
 *                          (Pries laws), --w (in vivo 1994)
 *   --params FILE          the laws' sections of a parameter file
 *                          ([twofluid], [pries]); options on the command
 *                          line win over the file
 *
 * Use:
 *     struct hct_lawopt lo;
 *     hct_lawopt_init(&lo, NULL, "twofluid");      // NULL: every law
 *     const char *so = hct_lawopt_shortopts(&lo, "d:qhV");
 *     const struct option *lopts = hct_lawopt_longopts(&lo, tool_longopts);
 *     while ((c = getopt_long(argc, argv, so, lopts, NULL)) != -1)
 *         if (hct_lawopt_option(&lo, c, optarg) == 0) continue; ...
 *     if (hct_lawopt_finish(&lo, true))   // message in hct_errmsg(): exit 2
 *     ... lo.law[0 .. lo.n-1] ...
 *
 * Short letters: -l --law, -p --params, and -g -e -i -m -f -w for the
 * parameters of those names, each only when the tool's own short options
 * leave the letter free (else the long form alone).  The laws point at
 * parameter structs inside struct hct_lawopt: keep it in place (do not
 * copy it) while the laws are used.
 */
#ifndef HCT_LAWOPT_H
#define HCT_LAWOPT_H

#include <getopt.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "core/table.h"
#include "rheo/law.h"

/* Option codes of --law and --params; the parameters' are letters or
 * HCT_LAWOPT_CODE + k (a tool's own long codes stay clear of these). */
enum {
	HCT_LAWOPT_LAW = 'l',
	HCT_LAWOPT_PARAMS = 'p',
	HCT_LAWOPT_CODE = 2000,
};

/* The longest --law list: every law at most once; the most parameter
 * options and tool options. */
#define HCT_LAWOPT_MAX 8
#define HCT_LAWOPT_NOPT 24
#define HCT_LAWOPT_NLONG 96

struct hct_lawopt_param {
	const char *name;                 /* the parameter, --name */
	int code;                         /* its getopt code */
	const char *arg;                  /* as given, NULL when not */
	const struct hct_law_param *p;    /* its row in the first law having it */
};

struct hct_lawopt {
	const char *default_law;
	/* The laws the tool offers; --law only when more than one. */
	size_t nallowed;
	const struct hct_law_type *allowed[HCT_LAWOPT_MAX];
	size_t nopt;
	struct hct_lawopt_param opt[HCT_LAWOPT_NOPT];
	const char *law_arg, *params_arg;
	char shortopts[128];
	struct option longopts[HCT_LAWOPT_NLONG];

	/* Set by hct_lawopt_finish(): the laws, in the order of --law, and
	 * their parameters in force. */
	size_t n;
	struct hct_law law[HCT_LAWOPT_MAX];
	union hct_law_params params[HCT_LAWOPT_MAX];
};

/* laws: the names of the laws the tool offers, "vitro,vivo1994" (NULL:
 * every law of hct_law_nth()); default_law: the law when --law is not
 * given.  HCT_EINVAL for an unknown name (a programming error). */
int hct_lawopt_init(struct hct_lawopt *lo, const char *laws, const char *default_law);

/* The tool's short options followed by the law options' (kept in lo). */
const char *hct_lawopt_shortopts(struct hct_lawopt *lo, const char *tool);
/* The tool's long options (terminated by a zero entry) followed by the
 * law options', terminated (kept in lo). */
const struct option *hct_lawopt_longopts(struct hct_lawopt *lo, const struct option *tool);

/* Take option c (a getopt_long code) with its argument: 0 when it is one
 * of the law options (only stored: the checks are in finish), 1 when it
 * is not. */
int hct_lawopt_option(struct hct_lawopt *lo, int c, const char *arg);

/* Read the parameter file, apply the options over it, check every value
 * and build the laws.  list_ok: whether --law may name several laws.
 * HCT_OK, or HCT_EINVAL / HCT_EIO / HCT_ESYNTAX with a message naming
 * the option (a tool reports it as bad usage, exit 2).  Options of a law
 * that is not in the list are an error: they would be silently ignored. */
int hct_lawopt_finish(struct hct_lawopt *lo, bool list_ok);

/* "NAME (title): parameters in force[, params = FILE]" of law j. */
void hct_lawopt_line(const struct hct_lawopt *lo, size_t j, char *buf, size_t n);

/* One comment line per law: "law K = NAME (title): parameters in force"
 * (K from 1, the number a table's law column holds). */
void hct_lawopt_describe(const struct hct_lawopt *lo, struct hct_table *t);

/* The --help lines of the law options; list: --law takes a list. */
void hct_lawopt_help(const struct hct_lawopt *lo, bool list, FILE *f);

#endif
