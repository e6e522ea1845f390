/* cli.c — usage errors and getopt_long's rejections (cli.h). */
#include "tools/cli.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

int hct_cli_vusage_for(const char *prog, const char *help, const char *fmt, va_list ap)
{
	fprintf(stderr, "%s: ", prog);
	vfprintf(stderr, fmt, ap);
	fprintf(stderr, "\nTry '%s --help' for more information.\n", help);
	return 2;
}

int hct_cli_vusage(const char *prog, const char *fmt, va_list ap)
{
	return hct_cli_vusage_for(prog, prog, fmt, ap);
}

static int usage_for(const char *prog, const char *help, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static int usage_for(const char *prog, const char *help, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_cli_vusage_for(prog, help, fmt, ap);
	va_end(ap);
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
int hct_cli_bad_option_for(const char *prog, const char *help, const char *arg,
			   const char *shortopts)
{
	if (arg[0] == '-' && arg[1] == '-' && optopt && strchr(arg, '='))
		return usage_for(prog, help, "option '%s' takes no value", arg);
	if (arg[0] == '-' && arg[1] == '-')
		return usage_for(prog, help, optopt ? "option '%s' needs a value"
					     : "unknown option '%s'", arg);
	if (optopt > 0 && optopt < 256 && optopt != ':' && strchr(shortopts, optopt))
		return usage_for(prog, help, "option '-%c' needs a value", optopt);
	if (optopt > 0 && optopt < 256)
		return usage_for(prog, help, "unknown option '-%c'", optopt);
	return usage_for(prog, help, "unknown option in '%s'", arg);
}

int hct_cli_bad_option(const char *prog, const char *arg, const char *shortopts)
{
	return hct_cli_bad_option_for(prog, prog, arg, shortopts);
}
