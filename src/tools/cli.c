/* cli.c — usage errors and getopt_long's rejections (cli.h). */
#include "tools/cli.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

int hct_cli_vusage(const char *prog, const char *fmt, va_list ap)
{
	fprintf(stderr, "%s: ", prog);
	vfprintf(stderr, fmt, ap);
	fprintf(stderr, "\nTry '%s --help' for more information.\n", prog);
	return 2;
}

int hct_cli_usage(const char *prog, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_cli_vusage(prog, fmt, ap);
	va_end(ap);
	return 2;
}

int hct_cli_written(const char *prog)
{
	if (fflush(stdout) == 0 && !ferror(stdout))
		return 0;
	fprintf(stderr, "%s: error: write error on the standard output\n", prog);
	return 1;
}

/* optopt is the short letter, or the long option's code when its value is
 * missing, or 0 for an unknown long option; codes above 255 have no
 * letter, so the message quotes the argument as typed. */
int hct_cli_bad_option(const char *prog, const char *arg, const char *shortopts)
{
	if (arg[0] == '-' && arg[1] == '-' && optopt && strchr(arg, '='))
		return hct_cli_usage(prog, "option '%s' takes no value", arg);
	if (arg[0] == '-' && arg[1] == '-')
		return hct_cli_usage(prog, optopt ? "option '%s' needs a value"
					     : "unknown option '%s'", arg);
	if (optopt > 0 && optopt < 256 && optopt != ':' && strchr(shortopts, optopt))
		return hct_cli_usage(prog, "option '-%c' needs a value", optopt);
	if (optopt > 0 && optopt < 256)
		return hct_cli_usage(prog, "unknown option '-%c'", optopt);
	return hct_cli_usage(prog, "unknown option in '%s'", arg);
}
