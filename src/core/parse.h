/* parse.h — strict parsing of numbers, lists and ranges.
 *
 * Numbers: the whole string must be a finite decimal number (no trailing
 * garbage, no "nan"/"inf", no empty string), of magnitude at most
 * DBL_MAX = 1.797693135e308; subnormal numbers (down to 4.9e-324) are
 * taken as strtod rounds them, but a nonzero number that would round to
 * 0 (1e-400) is refused.
 * Lists and ranges, the toolkit's way of asking for many values:
 *     0.1,0.2,0.3            a list
 *     START:STOP:N           N points evenly spaced, both ends included
 *     START:STOP:N:log       N points evenly spaced in log, START, STOP > 0
 * A single number is a list of one.
 */
#ifndef HCT_PARSE_H
#define HCT_PARSE_H

#include <stdbool.h>
#include <stddef.h>

/* The largest number of points any list or range may ask for. */
#define HCT_LIST_MAX 10000000

int hct_parse_double(const char *s, double *out);
int hct_parse_long(const char *s, long *out);

/* Admissible values: lo and hi with open or closed ends (a NAN bound is
 * no bound).  The message names the quantity. */
struct hct_bounds {
	const char *name;   /* e.g. "--diameter" */
	double lo, hi;
	bool lo_open, hi_open;
};

int hct_check_value(double x, const struct hct_bounds *b);
int hct_parse_bounded(const char *s, const struct hct_bounds *b, double *out);

struct hct_list {
	size_t n;
	double *v;
	bool is_range;        /* given as START:STOP:N[:log] */
	bool log;
	double start, stop;   /* for ranges */
};

/* Parse a list or range; every value is checked against b (may be NULL).
 * On success l->v is malloc'ed; release with hct_list_free(). */
int hct_list_parse(const char *s, const struct hct_bounds *b, struct hct_list *l);
void hct_list_free(struct hct_list *l);

#endif
