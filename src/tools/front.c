/* front.c — the tools' shared front end (front.h). */
#include "tools/front.h"
#include "core/status.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void hct_front_init(struct hct_front *fe, const char *prog)
{
	memset(fe, 0, sizeof *fe);
	fe->prog = prog;
	gsl_set_error_handler_off();
}

int hct_front_written(const struct hct_front *fe)
{
	return hct_cli_written(fe->prog);
}

int hct_front_version(const struct hct_front *fe)
{
	printf("%s %s\n", fe->prog, HCT_VERSION);
	return hct_cli_written(fe->prog);
}

int hct_front_vusage(const struct hct_front *fe, const char *fmt, va_list ap)
{
	return hct_cli_vusage_for(fe->prog, fe->help ? fe->help : fe->prog, fmt, ap);
}

int hct_front_usage(const struct hct_front *fe, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_front_vusage(fe, fmt, ap);
	va_end(ap);
	return 2;
}

int hct_front_bad_option(const struct hct_front *fe, const char *arg, const char *shortopts)
{
	return hct_cli_bad_option_for(fe->prog, fe->help ? fe->help : fe->prog, arg, shortopts);
}

int hct_front_fail(const struct hct_front *fe, int code)
{
	fprintf(stderr, "%s: error: %s\n", fe->prog, hct_errmsg());
	return code;
}

int hct_front_failf(const struct hct_front *fe, int code, const char *fmt, ...)
{
	va_list ap;
	fprintf(stderr, "%s: error: ", fe->prog);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	return code;
}

void hct_front_warn(const struct hct_front *fe, const char *fmt, ...)
{
	va_list ap;
	if (fe->quiet)
		return;
	fprintf(stderr, "%s: warning: ", fe->prog);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
}

void hct_front_kind_add(struct hct_front_kind *k, double x, const char *msg)
{
	if (k->n == 0 || x != k->last)
		k->nx++;
	if (k->n++ == 0) {
		snprintf(k->first, sizeof k->first, "%s", msg);
		k->lo = k->hi = x;
	}
	k->lo = fmin(k->lo, x);
	k->hi = fmax(k->hi, x);
	k->last = x;
}

void hct_front_kind_report(const struct hct_front *fe, const struct hct_front_kind *k)
{
	if (k->n == 1)
		hct_front_warn(fe, "%s: %s", k->what, k->first);
	else if (k->n > 1 && k->nx < k->n)
		hct_front_warn(fe, "%s at %zu %s in [%.10g, %.10g] (%zu notes), each named in a "
			       "comment of the table; the first: %s", k->what, k->nx, k->over,
			       k->lo, k->hi, k->n, k->first);
	else if (k->n > 1)
		hct_front_warn(fe, "%s at %zu %s in [%.10g, %.10g], each named in a comment of "
			       "the table; the first: %s", k->what, k->n, k->over, k->lo, k->hi,
			       k->first);
}

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void hct_front_progress_start(struct hct_front *fe, const char *what, size_t n)
{
	fe->prog_on = !fe->quiet && n > 1 && isatty(STDERR_FILENO);
	fe->prog_shown = false;
	fe->prog_what = what;
	fe->prog_n = n;
	fe->prog_next = fe->prog_on ? now() + 1.0 : 0;
}

void hct_front_progress(struct hct_front *fe, size_t done)
{
	if (!fe->prog_on || now() < fe->prog_next)
		return;
	fprintf(stderr, "\r%s: %s %zu of %zu", fe->prog, fe->prog_what, done, fe->prog_n);
	fe->prog_shown = true;
	fe->prog_next = now() + 0.5;
}

void hct_front_progressf(struct hct_front *fe, const char *fmt, ...)
{
	va_list ap;
	if (!fe->prog_on)
		return;
	fprintf(stderr, "\r%s: ", fe->prog);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fe->prog_shown = true;
}

void hct_front_progress_end(struct hct_front *fe)
{
	if (fe->prog_shown)
		fputs("\r\033[K", stderr);
	fe->prog_on = fe->prog_shown = false;
}

int hct_front_table(const struct hct_front *fe, struct hct_table *t, bool notes_first)
{
	(void)fe;
	return notes_first ? hct_table_buffered_notes_first(t) : hct_table_buffered(t);
}

int hct_front_commit(const struct hct_front *fe, struct hct_table *t, int st, int code)
{
	if (st) {
		hct_table_discard(t);
		return hct_front_fail(fe, code);
	}
	if ((st = hct_table_commit(t, stdout)))
		return hct_front_fail(fe, 1);
	return 0;
}
