/* parse.c — strict numbers, lists and ranges (see parse.h). */
#include "core/parse.h"
#include "core/status.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* strtod accepts "nan", "inf", hex floats and leading blanks; the toolkit
 * accepts only plain finite decimal numbers, whole-string. */
int hct_parse_double(const char *s, double *out)
{
	char *end;
	double x;
	if (s == NULL || *s == '\0')
		return hct_error(HCT_EINVAL, "empty number");
	if (isspace((unsigned char)*s))
		return hct_error(HCT_EINVAL, "'%s': leading blank in a number", s);
	errno = 0;
	x = strtod(s, &end);
	/* Only decimal notation: strtod also takes "nan", "inf" and hex
	 * floats, which all use letters outside this set. */
	if (end == s || end > s + strspn(s, "0123456789+-.eE"))
		return hct_error(HCT_EINVAL, "'%s' is not a number", s);
	if (*end != '\0')
		return hct_error(HCT_EINVAL, "'%s': trailing garbage '%s' after a number", s, end);
	/* ERANGE is overflow (x = +-HUGE_VAL) or underflow: a subnormal
	 * result is the nearest double and harmless, but a nonzero number
	 * rounded to 0 would silently become another value. */
	if (errno == ERANGE && isinf(x))
		return hct_error(HCT_EINVAL, "'%s' is outside the range of a double (magnitude at "
				 "most %.10g)", s, DBL_MAX);
	if (errno == ERANGE && x == 0)
		return hct_error(HCT_EINVAL, "'%s' is too small for a double (nonzero magnitudes "
				 "from %.2g)", s, DBL_TRUE_MIN);
	if (!isfinite(x))
		return hct_error(HCT_EINVAL, "'%s' is not finite", s);
	*out = x;
	return HCT_OK;
}

int hct_parse_long(const char *s, long *out)
{
	char *end;
	long x;
	if (s == NULL || *s == '\0')
		return hct_error(HCT_EINVAL, "empty integer");
	if (!isdigit((unsigned char)*s) && !(*s == '-' && isdigit((unsigned char)s[1]))
	    && !(*s == '+' && isdigit((unsigned char)s[1])))
		return hct_error(HCT_EINVAL, "'%s' is not an integer", s);
	errno = 0;
	x = strtol(s, &end, 10);
	if (*end != '\0')
		return hct_error(HCT_EINVAL, "'%s': trailing garbage '%s' after an integer", s, end);
	if (errno == ERANGE)
		return hct_error(HCT_EINVAL, "'%s' is out of range", s);
	*out = x;
	return HCT_OK;
}

int hct_check_value(double x, const struct hct_bounds *b)
{
	const char *name = b->name ? b->name : "value";
	if (!isfinite(x))
		return hct_error(HCT_EINVAL, "%s: the value is %s", name, hct_nonfinite_name(x));
	if (!isnan(b->lo) && (b->lo_open ? !(x > b->lo) : !(x >= b->lo)))
		return hct_error(HCT_EINVAL, "%s: %.10g must be %s %.10g", name, x,
				 b->lo_open ? ">" : ">=", b->lo);
	if (!isnan(b->hi) && (b->hi_open ? !(x < b->hi) : !(x <= b->hi)))
		return hct_error(HCT_EINVAL, "%s: %.10g must be %s %.10g", name, x,
				 b->hi_open ? "<" : "<=", b->hi);
	return HCT_OK;
}

int hct_parse_bounded(const char *s, const struct hct_bounds *b, double *out)
{
	double x;
	int st = hct_parse_double(s, &x);
	if (st)
		return b && b->name ? hct_error_prefix(st, "%s: ", b->name) : st;
	if (b && (st = hct_check_value(x, b)))
		return st;
	*out = x;
	return HCT_OK;
}

static int list_range(const char *s, char *buf, struct hct_list *l)
{
	char *f[4];
	int nf = 0;
	for (char *p = buf, *tok; nf < 4 && (tok = p) != NULL; nf++) {
		p = strchr(p, ':');
		if (p)
			*p++ = '\0';
		f[nf] = tok;
		if (!p) {
			nf++;
			break;
		}
		if (nf == 3)
			return hct_error(HCT_EINVAL, "'%s': a range is START:STOP:N[:log]", s);
	}
	if (nf < 3)
		return hct_error(HCT_EINVAL, "'%s': a range is START:STOP:N[:log]", s);
	if (nf == 4 && strcmp(f[3], "log") != 0)
		return hct_error(HCT_EINVAL, "'%s': the fourth field of a range must be 'log', not '%s'",
				 s, f[3]);
	double a, z;
	long n;
	int st;
	if ((st = hct_parse_double(f[0], &a)) || (st = hct_parse_double(f[1], &z)))
		return hct_error_prefix(st, "range '%s': ", s);
	if ((st = hct_parse_long(f[2], &n)))
		return hct_error_prefix(st, "range '%s': point count: ", s);
	if (n < 1 || n > HCT_LIST_MAX)
		return hct_error(HCT_EINVAL, "range '%s': point count %ld must be in 1..%d",
				 s, n, HCT_LIST_MAX);
	if (n == 1 && a != z)
		return hct_error(HCT_EINVAL, "range '%s': one point, but START != STOP", s);
	l->log = nf == 4;
	if (l->log && !(a > 0 && z > 0))
		return hct_error(HCT_EINVAL, "range '%s': a log range needs START, STOP > 0", s);
	l->is_range = true;
	l->start = a;
	l->stop = z;
	l->n = (size_t)n;
	if (!(l->v = malloc(l->n * sizeof *l->v)))
		return hct_error(HCT_ENOMEM, "range '%s': no memory for %ld points", s, n);
	/* z - a overflows for ends of opposite sign near the largest double:
	 * then the weighted form, which cannot, and which the common case
	 * keeps out of, so that its points stay what they always were. */
	bool wide = !isfinite(z - a);
	for (size_t i = 0; i < l->n; i++) {
		double t = n == 1 ? 0.0 : (double)i / (double)(n - 1);
		l->v[i] = l->log ? exp(log(a) + t * (log(z) - log(a)))
			: wide   ? (1 - t) * a + t * z
				 : a + t * (z - a);
		if (!isfinite(l->v[i])) {
			free(l->v);
			l->v = NULL;
			return hct_error(HCT_EDOMAIN, "range '%s': point %zu is beyond the "
					 "largest double", s, i + 1);
		}
	}
	/* The ends are the numbers the user typed, not their rounded images. */
	l->v[0] = a;
	l->v[l->n - 1] = z;
	return HCT_OK;
}

static int list_items(const char *s, char *buf, struct hct_list *l)
{
	size_t n = 1;
	for (const char *p = buf; *p; p++)
		n += *p == ',';
	if (n > HCT_LIST_MAX)
		return hct_error(HCT_EINVAL, "list '%.40s...': more than %d values", s, HCT_LIST_MAX);
	if (!(l->v = malloc(n * sizeof *l->v)))
		return hct_error(HCT_ENOMEM, "list: no memory for %zu values", n);
	l->n = 0;
	for (char *p = buf, *tok; (tok = p) != NULL;) {
		p = strchr(p, ',');
		if (p)
			*p++ = '\0';
		int st = hct_parse_double(tok, &l->v[l->n]);
		if (st)
			return hct_error_prefix(st, "list '%s': ", s);
		l->n++;
	}
	return HCT_OK;
}

int hct_list_parse(const char *s, const struct hct_bounds *b, struct hct_list *l)
{
	int st;
	char *buf;
	memset(l, 0, sizeof *l);
	if (s == NULL || *s == '\0')
		return hct_error(HCT_EINVAL, "%s%sempty list", b && b->name ? b->name : "",
				 b && b->name ? ": " : "");
	if (!(buf = strdup(s)))
		return hct_error(HCT_ENOMEM, "no memory");
	st = strchr(buf, ':') ? list_range(s, buf, l) : list_items(s, buf, l);
	free(buf);
	if (st && b && b->name)
		hct_error_prefix(st, "%s: ", b->name);
	for (size_t i = 0; !st && b && i < l->n; i++)
		st = hct_check_value(l->v[i], b);
	if (st)
		hct_list_free(l);
	return st;
}

void hct_list_free(struct hct_list *l)
{
	free(l->v);
	l->v = NULL;
	l->n = 0;
}
