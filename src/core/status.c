/* status.c — status names, messages and the per-thread error message. */
#include "core/status.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static _Thread_local char errmsg[HCT_ERRMSG_SIZE];

const char *hct_strerror(int status)
{
	static const char *const msg[] = {
#define HCT_STATUS_MSG(name, m) m,
		HCT_STATUS_LIST(HCT_STATUS_MSG)
#undef HCT_STATUS_MSG
	};
	if (status < 0 || status >= HCT_STATUS_COUNT)
		return "unknown status";
	return msg[status];
}

const char *hct_status_name(int status)
{
	static const char *const name[] = {
#define HCT_STATUS_STR(n, m) #n,
		HCT_STATUS_LIST(HCT_STATUS_STR)
#undef HCT_STATUS_STR
	};
	if (status < 0 || status >= HCT_STATUS_COUNT)
		return "HCT_UNKNOWN";
	return name[status];
}

int hct_verror(int status, const char *fmt, va_list ap)
{
	vsnprintf(errmsg, sizeof errmsg, fmt, ap);
	return status;
}

int hct_error(int status, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_verror(status, fmt, ap);
	va_end(ap);
	return status;
}

int hct_error_prefix(int status, const char *fmt, ...)
{
	char old[HCT_ERRMSG_SIZE], pre[HCT_ERRMSG_SIZE];
	va_list ap;
	memcpy(old, errmsg, sizeof old);
	va_start(ap, fmt);
	vsnprintf(pre, sizeof pre, fmt, ap);
	va_end(ap);
	/* Truncation keeps the start of both parts: the prefix wins. */
	size_t lp = strlen(pre), lo = strlen(old);
	if (lp > sizeof errmsg - 1)
		lp = sizeof errmsg - 1;
	if (lo > sizeof errmsg - 1 - lp)
		lo = sizeof errmsg - 1 - lp;
	memcpy(errmsg, pre, lp);
	memcpy(errmsg + lp, old, lo);
	errmsg[lp + lo] = '\0';
	return status;
}

const char *hct_nonfinite_name(double x)
{
	if (isnan(x))
		return "not a number";
	if (isinf(x))
		return x > 0 ? "positive infinity" : "negative infinity";
	return "finite";
}

const char *hct_errmsg(void)
{
	return errmsg;
}

void hct_error_clear(void)
{
	errmsg[0] = '\0';
}

void hct_first_failure_init(struct hct_first_failure *f)
{
	f->at = SIZE_MAX;
	f->status = HCT_OK;
	f->msg[0] = '\0';
}

void hct_first_failure_note(struct hct_first_failure *f, size_t at, int status)
{
#pragma omp critical(hct_first_failure)
	if (at < f->at) {
		f->at = at;
		f->status = status;
		snprintf(f->msg, sizeof f->msg, "%s", errmsg);
	}
}

int hct_first_failure_status(const struct hct_first_failure *f)
{
	return f->status ? hct_error(f->status, "%s", f->msg) : HCT_OK;
}
