/* vesseltool.h — the front end shared by the single-vessel tools
 * (hct-twofluid, hct-pries): the options they have in common, and the
 * tables they print (by-hematocrit table, optimum, reservoir, crossing).
 * A tool constructs its law, fills the default-table hooks and calls
 * hct_vt_run(); everything else is here, once.
 */
#ifndef HCT_VESSELTOOL_H
#define HCT_VESSELTOOL_H

#include <getopt.h>
#include <stdbool.h>
#include <stdio.h>

#include "core/parse.h"
#include "core/table.h"
#include "rheo/law.h"
#include "tools/front.h"
#include "tools/lawopt.h"

/* Option codes of the shared options (long options without a short form
 * use codes above 255). */
enum {
	HCT_VT_OPT_TOL = 1000,
	HCT_VT_OPT_HD,
	HCT_VT_OPT_MAXEVAL,
	HCT_VT_OPT_HELP,
	HCT_VT_OPT_VERSION,
};

#define HCT_VT_SHORTOPTS "d:t:or:x:qhV"
#define HCT_VT_LONGOPTS                                                     \
	{"diameter", required_argument, NULL, 'd'},                         \
	{"ht", required_argument, NULL, 't'},                               \
	{"optimum", no_argument, NULL, 'o'},                                \
	{"reservoir", required_argument, NULL, 'r'},                        \
	{"crossing", required_argument, NULL, 'x'},                         \
	{"tol", required_argument, NULL, HCT_VT_OPT_TOL},                   \
	{"maxeval", required_argument, NULL, HCT_VT_OPT_MAXEVAL},           \
	{"quiet", no_argument, NULL, 'q'},                                  \
	{"help", no_argument, NULL, 'h'},                                   \
	{"version", no_argument, NULL, 'V'}

struct hct_vt;

/* A row of the default (D, H) table: out[] gets vt->ncol values. */
typedef int (*hct_vt_row_fn)(const struct hct_vt *vt, double D, const struct hct_vessel *v,
			     double *out);

struct hct_vt {
	const char *prog;
	struct hct_front fe;          /* usage, warnings, the table */
	struct hct_law law;
	const struct hct_lawopt *lo;  /* the law's options, for the header */

	/* Options, as given. */
	const char *diameter_arg, *grid_arg;
	enum hct_var grid_var;       /* --ht (H_t) or --hd (H_d) */
	bool optimum, quiet;
	double reservoir, crossing;  /* NAN when not asked for */
	double tol;
	long maxeval;

	/* Parsed. */
	struct hct_list diam, grid;

	/* The tool's default table and its parameter description. */
	size_t ncol;
	const char *const *cols;
	hct_vt_row_fn row;
	void (*describe)(const struct hct_vt *vt, struct hct_table *t);
	const void *ctx;
};

/* Also initialises vt->fe (hct_front_init: GSL's error handler off). */
void hct_vt_init(struct hct_vt *vt, const char *prog);

/* Handle one shared option: 0 handled, 1 not a shared option, 2 bad
 * value (message printed). */
int hct_vt_option(struct hct_vt *vt, int c, const char *arg);

/* Parse the lists and check the combination of options: 0 or 2. */
int hct_vt_finish(struct hct_vt *vt);

/* Compute and print; returns the exit status (0, or 1 on failure).
 * Releases the lists, as does hct_vt_finish() when it fails. */
int hct_vt_run(struct hct_vt *vt);
/* Release the lists (for a tool that stops between finish and run). */
void hct_vt_free(struct hct_vt *vt);

/* Messages in the toolkit's style. */
int hct_vt_usage_error(const struct hct_vt *vt, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
void hct_vt_warn(const struct hct_vt *vt, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
/* The shared part of --help. */
void hct_vt_help_common(FILE *f);

#endif
