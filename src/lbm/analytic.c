/* analytic.c — steady and impulsively started plane Poiseuille flow
 * (see analytic.h for the formulas and the accuracy).
 *
 * The start-up profile has two exact representations, and each call uses
 * the one that needs fewer terms.  With s = nu t / W^2:
 *   Fourier (long times): the sine series of analytic.h, whose terms fall
 *     as exp(-pi^2 s n^2): about 2/sqrt(s) odd terms;
 *   images (short times): the fluid accelerates as g t except for the
 *     layers that diffuse in from the walls,
 *       u(y,t) = g t - sum_{k>=0} (-1)^k [F(k W + y) + F((k+1) W - y)],
 *       F(z)   = 4 g t i2erfc(z / (2 sqrt(nu t))),
 *       i2erfc(x) = ((1 + 2 x^2) erfc(x) - 2 x exp(-x^2)/sqrt(pi)) / 4,
 *     the solution of u_t = nu u_yy + g with u = 0 at the walls (Carslaw &
 *     Jaeger, Conduction of Heat in Solids, 2nd ed. (1959), sec. 2.9 and
 *     appendix II), whose terms vanish to round-off beyond
 *     z = 12 sqrt(nu t): about 12 sqrt(nu t)/W + 1 terms a wall.
 * For the sum over the W node rows y = j + 1/2 both collapse: the sine
 * sum is sum_j sin(n pi (j + 1/2)/W) = 1/sin(n pi/(2 W)) for odd n, and
 * the image arguments k W + y_j, (k+1) W - y_j run over the half-integers
 * m + 1/2, each twice, with sign (-1)^floor(m/W).  The node sum therefore
 * costs O(min(1/sqrt(s), sqrt(nu t))) terms, not O(W) series.
 * At t <= 0 the fluid is at rest by definition.
 */
#include "lbm/analytic.h"

#include <math.h>

#define PI 3.14159265358979323846
/* 2/sqrt(pi) */
#define TWO_SQRTPI 1.12837916709551257390
/* Image terms stop where z / (2 sqrt(nu t)) > XCUT: 4 i2erfc(6) = 6e-19. */
#define XCUT 6.0
/* Fourier terms stop where the bound on the rest is below this fraction
 * of the series' scale (the steady value). */
#define FTOL 1e-18

double hct_lbm_poiseuille_u(double g, double nu, double W, double y)
{
	return g * y * (W - y) / (2.0 * nu);
}

double hct_lbm_poiseuille_umax(double g, double nu, double W)
{
	return g * W * W / (8.0 * nu);
}

double hct_lbm_poiseuille_flux(double g, double nu, double W)
{
	return g * W * W * W / (12.0 * nu);
}

/* 4 i2erfc(x), x >= 0: 1 at x = 0, decreasing. */
static double four_i2erfc(double x)
{
	return (1.0 + 2.0 * x * x) * erfc(x) - TWO_SQRTPI * x * exp(-x * x);
}

/* Odd Fourier terms a node needs: exp(-a n^2) < FTOL once a n^2 > 41.5. */
static double fourier_cost(double a)
{
	return 0.5 * sqrt(41.5 / a) + 1.0;
}

static void count(long *terms, long n)
{
	if (terms)
		*terms += n;
}

/* Contract: y in [0, W], t in steps; returns u_x(y, t); *terms (if not
 * NULL) is increased by the number of series terms evaluated. */
double hct_lbm_startup_u(double g, double nu, double W, double y, double t, long *terms)
{
	if (t <= 0.0)
		return 0.0;
	const double a = PI * PI * nu * t / (W * W);
	const double d = 2.0 * sqrt(nu * t), zc = XCUT * d;
	/* Image terms within reach of this node, from both walls. */
	double ni = (zc > y ? floor((zc - y) / W) + 1.0 : 0.0) +
		    (zc > W - y ? floor((zc - (W - y)) / W) + 1.0 : 0.0);
	if (ni <= fourier_cost(a)) {
		double s = 0.0;
		long n = 0;
		for (long k = 0;; k++) {
			double z1 = (double)k * W + y, z2 = (double)(k + 1) * W - y;
			if (z1 >= zc && z2 >= zc)
				break;
			double f = (z1 < zc ? four_i2erfc(z1 / d) : 0.0) +
				   (z2 < zc ? four_i2erfc(z2 / d) : 0.0);
			s += k % 2 ? -f : f;
			n++;
		}
		count(terms, n);
		return g * t * (1.0 - s);
	}
	const double c = 4.0 * g * W * W / (nu * PI * PI * PI);
	double s = 0.0;
	long nt = 0;
	for (long n = 1;; n += 2) {
		double e = exp(-a * (double)n * (double)n) / ((double)n * n * n);
		s += e * sin((double)n * PI * y / W);
		nt++;
		/* The rest is below e exp(-4 a (n+1)) / (1 - exp(-4 a (n+1))),
		 * a fraction of e: this branch is taken only for a > 0.2. */
		if (e < FTOL)
			break;
	}
	count(terms, nt);
	return hct_lbm_poiseuille_u(g, nu, W, y) - c * s;
}

double hct_lbm_startup_flux(double g, double nu, double W, double t)
{
	if (t <= 0.0)
		return 0.0;
	const double a = PI * PI * nu * t / (W * W);
	double s = 0.0;
	for (long n = 1; n < 10000001; n += 2) {
		double e = exp(-a * (double)n * (double)n) / ((double)n * n * n * n);
		s += e;
		if (e < 1e-18)
			break;
	}
	return hct_lbm_poiseuille_flux(g, nu, W) - 8.0 * g * W * W * W / (nu * PI * PI * PI * PI) * s;
}

/* Contract: W >= 1 node rows, t in steps; returns sum_{j<W} u(j + 1/2, t)
 * (the midpoint sum across the channel); *terms (if not NULL) is
 * increased by the number of series terms evaluated. */
double hct_lbm_startup_flux_nodes(double g, double nu, long W, double t, long *terms)
{
	if (t <= 0.0)
		return 0.0;
	const double w = (double)W, a = PI * PI * nu * t / (w * w);
	const double d = 2.0 * sqrt(nu * t), zc = XCUT * d;
	if (zc < 2.0 * fourier_cost(a)) {
		/* sum_j (g t - phi_j), phi_j = 2 sum_m (-1)^floor(m/W) F(m + 1/2). */
		double s = 0.0;
		long n = 0;
		for (long m = 0; (double)m + 0.5 < zc; m++, n++) {
			double f = four_i2erfc(((double)m + 0.5) / d);
			s += (m / W) % 2 ? -f : f;
		}
		count(terms, n);
		return g * t * (w - 2.0 * s);
	}
	/* sum_j u_steady(y_j) = (g/nu)(W^3/12 + W/24); the sine sums are
	 * 1/sin(n pi/(2W)) <= W.  The rest after term n is below
	 * W exp(-a n^2) / (4 n^2 max(1, a n^2)) by the integral test. */
	const double c = 4.0 * g * w * w / (nu * PI * PI * PI);
	const double steady = g / nu * (w * w * w / 12.0 + w / 24.0);
	const double scale = w * w * w / 12.0 * (PI * PI * PI / (4.0 * w * w));
	double s = 0.0;
	long nt = 0;
	for (long n = 1;; n += 2) {
		const double x = (double)n, ex = exp(-a * x * x);
		s += ex / (x * x * x) / sin(x * PI / (2.0 * w));
		nt++;
		if (w * ex / (4.0 * x * x * fmax(1.0, a * x * x)) < FTOL * scale)
			break;
	}
	count(terms, nt);
	return steady - c * s;
}
