/* fahraeus.c — the Fåhræus relation between tube hematocrit H_t (cell
 * volume fraction inside the vessel) and discharge hematocrit H_d
 * (fraction in the outflow) in a tube of diameter D (µm):
 *
 *   H_t/H_d = H_d + (1 - H_d) x(D),  x = 1 + 1.7 e^(-a D) - 0.6 e^(-b D)
 *
 * with a = 0.35, b = 0.01 (Pries, Neuhaus & Gaehtgens, Am J Physiol
 * 263:H1770, 1992) or a = 0.415, b = 0.011 (Pries & Secomb, Am J Physiol
 * 289:H2657, 2005).
 *
 * Written with y = x - 1, computed as the two exponentials alone:
 *
 *   H_t = H_d (1 + y (1 - H_d)),   dH_t/dH_d = 1 + y (1 - 2 H_d).
 *
 * In large vessels y -> 0 (y = -2.2e-44 at D = 1e4 µm) and the textbook
 * inverse H_d = -x/(2 - 2x) + sqrt((x/(2 - 2x))^2 + H_t/(1 - x)) subtracts
 * two numbers of size 1/|y|: nothing is left of H_d.  The same root of
 * -y H_d^2 + x H_d - H_t = 0 in conjugate form,
 *
 *   H_d = 2 H_t / (x + sqrt(x^2 - 4 y H_t)),
 *
 * adds positive terms only when y < 0 (D > 3.06 µm with the 1992
 * constants, 2.58 µm with the 2005 ones), and at y > 0 the discriminant
 * is at least (x - 2)^2 for H_t <= 1: a few rounding errors for every D,
 * and exactly H_t/x at y = 0.
 *
 * H_t(H_d) increases on [0, 1] and reaches 1 at H_d = 1 as long as
 * x <= 2 (y <= 1); below D = 0.175 µm (0.148 µm) x > 2 and H_t
 * reaches 1 already at the other root H_d = 1/y, which bounds the
 * admissible H_d there.
 */
#include "rheo/pries.h"

#include <math.h>

static void constants(enum hct_fahraeus f, double *a, double *b)
{
	if (f == HCT_FAHRAEUS_2005) {
		*a = 0.415;
		*b = 0.011;
	} else {
		*a = 0.35;
		*b = 0.01;
	}
}

static int bad_d(double D)
{
	return !(D > 0) || !isfinite(D);
}

/* x - 1 at D > 0 µm. */
double hct_fahraeus_excess(enum hct_fahraeus f, double D)
{
	double a, b;
	if (bad_d(D))
		return NAN;
	constants(f, &a, &b);
	return 1.7 * exp(-a * D) - 0.6 * exp(-b * D);
}

/* Supremum of the admissible H_d at D (open). */
double hct_fahraeus_hdmax(enum hct_fahraeus f, double D)
{
	double y = hct_fahraeus_excess(f, D);
	if (isnan(y))
		return NAN;
	return y > 1 ? 1 / y : 1.0;
}

/* H_t at H_d in [0, 1] (admissible below hdmax(D)); dH_t/dH_d in
 * *dht (may be NULL). */
double hct_fahraeus_ht(enum hct_fahraeus f, double D, double hd, double *dht)
{
	double y = hct_fahraeus_excess(f, D);
	if (isnan(y) || !(hd >= 0 && hd <= 1)) {
		if (dht)
			*dht = NAN;
		return NAN;
	}
	return hct_fahraeus_ht_excess(y, hd, dht);
}

double hct_fahraeus_ht_excess(double y, double hd, double *dht)
{
	if (dht)
		*dht = 1 + y * (1 - 2 * hd);
	return hd * (1 + y * (1 - hd));
}

/* H_d at H_t in [0, 1]: H_t = 1, the supremum, gives hdmax(D), which
 * is where H_t of the largest admissible H_d rounds to. */
double hct_fahraeus_hd(enum hct_fahraeus f, double D, double ht)
{
	double y = hct_fahraeus_excess(f, D), x = 1 + y;
	if (isnan(y) || !(ht >= 0 && ht <= 1))
		return NAN;
	/* x^2 - 4 y H_t = x^2 + 4 |y| H_t for y < 0, no cancellation. */
	double disc = x * x - 4 * y * ht;
	double hd = 2 * ht / (x + sqrt(fmax(disc, 0.0)));
	/* Near x = 2 and H_t = 1 the inverse is ill-conditioned (dH_t/dH_d =
	 * x - 2 at the top) and rounding can step past the supremum, where
	 * the exact root never is. */
	return fmin(hd, y > 1 ? 1 / y : 1.0);
}
