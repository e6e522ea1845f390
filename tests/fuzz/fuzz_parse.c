/* fuzz_parse.c — libFuzzer harness for the strict number, list and range
 * parser (core/parse.c).  The input, as a string, goes to every entry
 * point; what is accepted must be finite, within the bounds asked for,
 * and a list must hold what its range says (n values, ends included). */
#include "fuzz_common.h"

#include <math.h>

#include "core/parse.h"

static void check_list(const struct hct_list *l, const struct hct_bounds *b)
{
	if (l->n == 0 || l->n > HCT_LIST_MAX || !l->v)
		FUZZ_FAIL("list of %zu values", l->n);
	for (size_t k = 0; k < l->n; k++) {
		if (!isfinite(l->v[k]))
			FUZZ_FAIL("value %zu of the list is not finite", k);
		if (b && hct_check_value(l->v[k], b) != HCT_OK)
			FUZZ_FAIL("value %zu = %.17g of the list outside the bounds", k, l->v[k]);
	}
	if (l->is_range && (l->v[0] != l->start || l->v[l->n - 1] != l->stop))
		FUZZ_FAIL("range %.17g:%.17g gives ends %.17g and %.17g", l->start, l->stop,
			  l->v[0], l->v[l->n - 1]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	/* Bounds of each kind the tools use: open, closed, one-sided. */
	static const struct hct_bounds bounds[] = {
		{"--diameter", 0, 1e4, true, false},
		{"--hr", 0, 1, false, true},
		{"--tol", 1e-15, 0.1, false, false},
		{"--x", NAN, 0, false, true},
	};
	char *s = fuzz_strdup(data, size);
	double x;
	long n;
	int st;

	hct_error_clear();
	st = hct_parse_double(s, &x);
	fuzz_check_status(st, data, size);
	if (st == HCT_OK && !isfinite(x))
		FUZZ_FAIL("hct_parse_double accepted a non-finite value");

	hct_error_clear();
	fuzz_check_status(hct_parse_long(s, &n), data, size);

	for (size_t k = 0; k < sizeof bounds / sizeof *bounds; k++) {
		hct_error_clear();
		st = hct_parse_bounded(s, &bounds[k], &x);
		fuzz_check_status(st, data, size);
		if (st == HCT_OK && (!isfinite(x) || hct_check_value(x, &bounds[k]) != HCT_OK))
			FUZZ_FAIL("hct_parse_bounded accepted %.17g outside %s's bounds", x,
				  bounds[k].name);
	}

	/* Lists without bounds and with closed-open ones only: a range may
	 * ask for HCT_LIST_MAX points, and five such lists an input made
	 * this the slowest harness. */
	for (size_t k = 0; k < 2; k++) {
		const struct hct_bounds *b = k ? &bounds[1] : NULL;
		struct hct_list l;
		memset(&l, 0, sizeof l);
		hct_error_clear();
		st = hct_list_parse(s, b, &l);
		fuzz_check_status(st, data, size);
		if (st == HCT_OK)
			check_list(&l, b);
		hct_list_free(&l);
	}
	free(s);
	return 0;
}
