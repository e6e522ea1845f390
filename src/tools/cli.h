/* cli.h — the messages every tool prints the same way: usage errors
 * (exit 2, with the pointer to --help) and getopt_long's rejections. */
#ifndef HCT_CLI_H
#define HCT_CLI_H

#include <stdarg.h>

/* "PROG: message" and "Try 'PROG --help' ..." on stderr; returns 2. */
int hct_cli_usage(const char *prog, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
int hct_cli_vusage(const char *prog, const char *fmt, va_list ap);

/* The usage error for what getopt_long (with opterr = 0) returned '?'
 * for: arg is argv[optind - 1], shortopts the tool's short options.
 * Names the option as it was typed and says whether it is unknown, needs
 * a value or takes none.  Returns 2. */
int hct_cli_bad_option(const char *prog, const char *arg, const char *shortopts);

/* The same with the hint naming HELP's --help ("hct-network file"): for
 * a mode of a tool with a help of its own. */
int hct_cli_vusage_for(const char *prog, const char *help, const char *fmt, va_list ap);
int hct_cli_bad_option_for(const char *prog, const char *help, const char *arg,
			   const char *shortopts);

/* The exit status after --help or --version: 0 when stdout took the
 * text, else 1 with "PROG: error: write error ..." on stderr (a full disk
 * is a failure for help as for a table). */
int hct_cli_written(const char *prog);

#endif
