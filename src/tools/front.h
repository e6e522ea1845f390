/* front.h — the front end every tool of hct uses, built on cli.h: the
 * GSL error handler set once, --help and --version with their write
 * check, usage errors (exit 2), failures (exit 1), warnings (one line per
 * kind on stderr, none with --quiet), a progress line for long work, and
 * the buffered table that reaches stdout whole or not at all.
 *
 *     struct hct_front fe;
 *     hct_front_init(&fe, "hct-x");         // gsl_set_error_handler_off()
 *     ... case 'h': help(); return hct_front_written(&fe);
 *         case 'V': return hct_front_version(&fe);
 *         case 'q': fe.quiet = true; ...
 *         case '?': return hct_front_bad_option(&fe, argv[optind - 1], so);
 *     if (bad) return hct_front_usage(&fe, "--x: '%s' ...", arg);
 *     hct_front_table(&fe, &t, false); ... rows ...
 *     return hct_front_commit(&fe, &t, st, 1);  // 0, or 1 with the message
 *
 * Output goes to stderr except the help, the version and the table.
 */
#ifndef HCT_FRONT_H
#define HCT_FRONT_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>

#include "core/table.h"
#include "tools/cli.h"

struct hct_front {
	const char *prog;
	const char *help;     /* whose --help the usage hint names: prog when
			       * NULL; "hct-network file" for a mode's own */
	bool quiet;           /* --quiet: no warnings, no progress */
	/* the progress line */
	bool prog_on, prog_shown;
	double prog_next;
	const char *prog_what;
	size_t prog_n;
};

/* A kind of warning that may come many times (a row left out, a boundary
 * optimum): counted, and reported as one line. */
struct hct_front_kind {
	const char *what;     /* "skipped" */
	const char *over;     /* what the values are: "diameters" */
	size_t n;             /* messages */
	double lo, hi;        /* the least and largest value it came at */
	char first[1200];     /* the first message */
	size_t nx;            /* values they came at (one added again counts once) */
	double last;          /* the value of the latest message */
};

/* Also turns GSL's abort-on-error off: once, here, for every tool. */
void hct_front_init(struct hct_front *fe, const char *prog);

/* After --help: 0 when stdout took the text, else 1 (cli.h). */
int hct_front_written(const struct hct_front *fe);
/* "PROG VERSION" on stdout, and the same check. */
int hct_front_version(const struct hct_front *fe);

/* "PROG: message" and the pointer to --help on stderr; returns 2. */
int hct_front_usage(const struct hct_front *fe, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
int hct_front_vusage(const struct hct_front *fe, const char *fmt, va_list ap);
/* What getopt_long (opterr = 0) returned '?' for (cli.h); returns 2. */
int hct_front_bad_option(const struct hct_front *fe, const char *arg, const char *shortopts);
/* "PROG: error: <hct_errmsg()>" on stderr; returns code. */
int hct_front_fail(const struct hct_front *fe, int code);

/* "PROG: error: message" on stderr; returns code. */
int hct_front_failf(const struct hct_front *fe, int code, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* "PROG: warning: message" on stderr, unless quiet. */
void hct_front_warn(const struct hct_front *fe, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* Count message msg of kind k at value x; hct_front_kind_report() then
 * warns once: the message itself when it came once, else at how many
 * values (and, when some value had several, how many messages), over
 * which range of values, and the first.  The messages of one value are
 * added one after another: a value equal to the previous one's is not
 * counted again. */
void hct_front_kind_add(struct hct_front_kind *k, double x, const char *msg);
void hct_front_kind_report(const struct hct_front *fe, const struct hct_front_kind *k);

/* A progress line on stderr, "PROG: WHAT DONE of N", rewritten in place:
 * only when stderr is a terminal, not quiet, and the work has run for a
 * second; hct_front_progress_end() erases it. */
void hct_front_progress_start(struct hct_front *fe, const char *what, size_t n);
void hct_front_progress(struct hct_front *fe, size_t done);
void hct_front_progress_end(struct hct_front *fe);
/* A line of the caller's own ("step 10/100  80 MLUPS ...") instead of
 * "WHAT DONE of N", under the same rules (after progress_start), for a
 * caller that paces its reports itself: shown at once. */
void hct_front_progressf(struct hct_front *fe, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* The table in memory (core/table.h): notes_first puts every comment
 * above the column line.  HCT_ENOMEM when there is no memory for it. */
int hct_front_table(const struct hct_front *fe, struct hct_table *t, bool notes_first);
/* st == HCT_OK: copy the table to stdout and check the write; else drop
 * it.  Returns the exit status: 0; code (1 for a failed computation, 2
 * for bad input found while computing) with the error message; 1 when
 * the write failed. */
int hct_front_commit(const struct hct_front *fe, struct hct_table *t, int st, int code);

#endif
