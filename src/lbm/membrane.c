/* membrane.c — energies and exact forces of the 2D membrane contour, and
 * its rest shape (see membrane.h for the model and the units).
 *
 * Forces.  Every energy is a function of the edge vectors e_i (bending,
 * stretching) or of the node positions through the shoelace area.  With
 * g_i = dE/de_i, node i+1 receives -g_i and node i receives +g_i, so the
 * edge terms cancel in the sum of the forces exactly.  For the polar angle
 * phi(e) of an edge, dphi/de = perp(e)/|e|^2 with perp(e) = (-e_y, e_x);
 * theta_i = phi(e_i) - phi(e_{i-1}) (taken in (-pi, pi]), so
 *   d theta_i / d e_i = perp(e_i)/l_i^2,  d theta_{i+1} / d e_i = -perp(e_i)/l_i^2,
 *   d s_i / d e_i = d s_{i+1} / d e_i = e_i / (2 l_i),  d l_i / d e_i = e_i / l_i,
 * and with E_b = (kappa/2) sum theta^2/s:
 *   g_i = kappa (theta_i/s_i - theta_{i+1}/s_{i+1}) perp(e_i)/l_i^2
 *       - (kappa/4) (theta_i^2/s_i^2 + theta_{i+1}^2/s_{i+1}^2) e_i/l_i
 *       + ks (l_i - l0)/l0 e_i/l_i.
 * The area term: dA/dx_i = (y_{i+1} - y_{i-1})/2, dA/dy_i = (x_{i-1} - x_{i+1})/2,
 * times ka (A - A0)/A0.
 *
 * Shape.  For an ellipse (cos t, r sin t) the equilateral inscribed M-gon
 * is found by marching chords of length c from t = 0 and bisecting on c
 * until the M-th chord closes the contour at t = 2 pi; then r is bisected
 * until the polygon's reduced area is the one asked, and the polygon is
 * scaled to the area pi R^2.  The reduced area grows with r (r = 1 is the
 * regular polygon), which makes both bisections safe.
 */
#include "lbm/membrane.h"
#include "core/status.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

struct hct_membrane_params hct_membrane_params_default(void)
{
	struct hct_membrane_params p = {.kappa = 0.01, .ks = 0.05, .ka = 0.05};
	return p;
}

/* Contract: HCT_OK, or HCT_EDOMAIN naming the modulus and its value. */
int hct_membrane_params_check(const struct hct_membrane_params *p)
{
	if (!(p->kappa >= 0.0) || !isfinite(p->kappa))
		return hct_error(HCT_EDOMAIN, "bending modulus kappa = %.10g: must be >= 0 and finite",
				 p->kappa);
	if (!(p->ks >= 0.0) || !isfinite(p->ks))
		return hct_error(HCT_EDOMAIN, "stretching modulus ks = %.10g: must be >= 0 and finite",
				 p->ks);
	if (!(p->ka >= 0.0) || !isfinite(p->ka))
		return hct_error(HCT_EDOMAIN, "area penalty ka = %.10g: must be >= 0 and finite",
				 p->ka);
	return HCT_OK;
}

double hct_membrane_polygon_nu(long nodes)
{
	return M_PI / ((double)nodes * tan(M_PI / (double)nodes));
}

/* The parameter t' > t at which the chord from (cos t, r sin t) first
 * reaches length c: Newton's method from the arc-length guess, and, if it
 * leaves the bracket, a scan in steps of h then bisection.  Returns a
 * value > t + 2 pi if none is found within one turn. */
static double next_chord(double r, double t, double c, double h)
{
	const double x0 = cos(t), y0 = r * sin(t), c2 = c * c;
	double u = t + c / hypot(sin(t), r * cos(t));
	for (int k = 0; k < 30; k++) {
		double dx = cos(u) - x0, dy = r * sin(u) - y0;
		double f = dx * dx + dy * dy - c2, df = 2.0 * (-dx * sin(u) + dy * r * cos(u));
		if (!(df > 0.0))
			break;
		double du = f / df;
		u -= du;
		if (!(u > t && u < t + 0.5 * M_PI))
			break;
		if (fabs(du) <= 1e-15 * fabs(u))
			return u;
	}
	double lo = t, hi = t;
	for (;;) {
		hi += h;
		if (hi > t + 2.0 * M_PI)
			return t + 4.0 * M_PI;
		double dx = cos(hi) - x0, dy = r * sin(hi) - y0;
		if (dx * dx + dy * dy >= c2)
			break;
		lo = hi;
	}
	for (;;) {
		double mid = 0.5 * (lo + hi);
		if (mid <= lo || mid >= hi)
			break;
		double dx = cos(mid) - x0, dy = r * sin(mid) - y0;
		if (dx * dx + dy * dy >= c2)
			hi = mid;
		else
			lo = mid;
	}
	return 0.5 * (lo + hi);
}

/* t after M chords of length c (> 2 pi once c is too long). */
static double march(double r, double c, long M, double *t_out)
{
	double t = 0.0, h = 2.0 * M_PI / (16.0 * (double)M);
	for (long i = 0; i < M; i++) {
		if (t_out)
			t_out[i] = t;
		t = next_chord(r, t, c, h);
		if (t > 4.0 * M_PI)
			return t;
	}
	return t;
}

/* The root of f(v) = 0 in [lo, hi] (f(lo) < 0 < f(hi)) by the Illinois
 * variant of regula falsi, to |hi - lo| <= tol |hi| or a zero residual. */
static double illinois(double (*f)(double, const void *), const void *ctx, double lo, double flo,
		       double hi, double fhi, double tol)
{
	int side = 0;
	for (int k = 0; k < 200; k++) {
		double v = (lo * fhi - hi * flo) / (fhi - flo);
		if (!(v > lo && v < hi))
			v = 0.5 * (lo + hi);
		double fv = f(v, ctx);
		if (fv == 0.0)
			return v;
		if (fv < 0.0) {
			lo = v;
			flo = fv;
			if (side == -1)
				fhi *= 0.5;
			side = -1;
		} else {
			hi = v;
			fhi = fv;
			if (side == 1)
				flo *= 0.5;
			side = 1;
		}
		if (hi - lo <= tol * fabs(hi))
			break;
	}
	return 0.5 * (lo + hi);
}

struct chord_ctx {
	double r;
	long M;
};

static double closure(double c, const void *ctx)
{
	const struct chord_ctx *q = ctx;
	return fmin(march(q->r, c, q->M, NULL), 4.0 * M_PI) - 2.0 * M_PI;
}

/* The equilateral M-gon inscribed in (cos t, r sin t), into x, y. */
static void inscribed(double r, long M, double *x, double *y)
{
	struct chord_ctx q = {r, M};
	double lo = 0.5 * 2.0 * M_PI * r / (double)M, hi = 2.0 * 2.0 * M_PI / (double)M;
	double flo = closure(lo, &q), fhi = closure(hi, &q);
	while (flo >= 0.0) {
		lo *= 0.5;
		flo = closure(lo, &q);
	}
	while (fhi < 0.0) {
		hi *= 2.0;
		fhi = closure(hi, &q);
	}
	double c = illinois(closure, &q, lo, flo, hi, fhi, 1e-15);
	/* x, y hold the parameters first, then the points. */
	march(r, c, M, x);
	for (long i = 0; i < M; i++) {
		double t = x[i];
		x[i] = cos(t);
		y[i] = r * sin(t);
	}
}

static double poly_area(long M, const double *x, const double *y)
{
	double a = 0.0;
	for (long i = 0; i < M; i++) {
		long k = i + 1 == M ? 0 : i + 1;
		a += x[i] * y[k] - x[k] * y[i];
	}
	return 0.5 * a;
}

static double poly_perimeter(long M, const double *x, const double *y)
{
	double p = 0.0;
	for (long i = 0; i < M; i++) {
		long k = i + 1 == M ? 0 : i + 1;
		p += hypot(x[k] - x[i], y[k] - y[i]);
	}
	return p;
}

static double poly_nu(long M, const double *x, const double *y)
{
	double p = poly_perimeter(M, x, y);
	return 4.0 * M_PI * poly_area(M, x, y) / (p * p) / hct_membrane_polygon_nu(M);
}

struct nu_ctx {
	long M;
	double nu;
	double *x, *y;
};

static double nu_excess(double r, const void *ctx)
{
	const struct nu_ctx *q = ctx;
	if (r >= 1.0)
		return 1.0 - q->nu;
	inscribed(r, q->M, q->x, q->y);
	return poly_nu(q->M, q->x, q->y) - q->nu;
}

/* Contract: nodes >= HCT_MEMBRANE_NODES_MIN, R > 0, nu2d in
 * [HCT_MEMBRANE_NU2D_MIN, 1], 0 < tol < 1; HCT_EDOMAIN otherwise.  Fills
 * rest and the M-node shape (centroid at the origin to round-off). */
int hct_membrane_shape(long nodes, double R, double nu2d, double tol,
		       struct hct_membrane_rest *rest, double *x, double *y)
{
	const long M = nodes;
	if (M < HCT_MEMBRANE_NODES_MIN)
		return hct_error(HCT_EDOMAIN, "nodes = %ld: a cell needs at least %d nodes", M,
				 HCT_MEMBRANE_NODES_MIN);
	if (!(R > 0.0) || !isfinite(R))
		return hct_error(HCT_EDOMAIN, "cell radius R = %.10g: must be > 0", R);
	if (!(nu2d >= HCT_MEMBRANE_NU2D_MIN && nu2d <= 1.0))
		return hct_error(HCT_EDOMAIN, "reduced area nu2d = %.10g: must be in [%g, 1]", nu2d,
				 HCT_MEMBRANE_NU2D_MIN);
	if (!(tol > 0.0 && tol < 1.0))
		return hct_error(HCT_EINVAL, "shape tolerance %.10g: must be in (0, 1)", tol);
	double r = 1.0;
	if (nu2d < 1.0) {
		struct nu_ctx q = {M, nu2d, x, y};
		double lo = 0.01, hi = 1.0, flo = nu_excess(lo, &q);
		if (flo > 0.0)
			return hct_error(HCT_EDOMAIN,
					 "reduced area nu2d = %.10g is too small for %ld nodes", nu2d, M);
		r = illinois(nu_excess, &q, lo, flo, hi, 1.0 - nu2d, 0.25 * tol);
	}
	if (r == 1.0) {
		for (long i = 0; i < M; i++) {
			double t = 2.0 * M_PI * (double)i / (double)M;
			x[i] = cos(t);
			y[i] = sin(t);
		}
	} else {
		inscribed(r, M, x, y);
	}
	double s = R * sqrt(M_PI / poly_area(M, x, y));
	double cx = 0.0, cy = 0.0;
	for (long i = 0; i < M; i++) {
		x[i] *= s;
		y[i] *= s;
	}
	struct hct_membrane_rest tmp = {.nodes = M, .l0 = 1.0, .A0 = 1.0};
	struct hct_membrane_geom g;
	hct_membrane_geometry(&tmp, x, y, &g);
	cx = g.cx;
	cy = g.cy;
	for (long i = 0; i < M; i++) {
		x[i] -= cx;
		y[i] -= cy;
	}
	rest->nodes = M;
	rest->l0 = g.perimeter / (double)M;
	rest->A0 = M_PI * R * R;
	return HCT_OK;
}

void hct_membrane_geometry(const struct hct_membrane_rest *rest, const double *x, const double *y,
			   struct hct_membrane_geom *g)
{
	const long M = rest->nodes;
	double a = 0.0, p = 0.0, mx = 0.0, my = 0.0, smax = 0.0;
	/* Centroid relative to node 0 so that cells far from the origin keep
	 * their digits. */
	const double x0 = x[0], y0 = y[0];
	for (long i = 0; i < M; i++) {
		long k = i + 1 == M ? 0 : i + 1;
		double xi = x[i] - x0, yi = y[i] - y0, xk = x[k] - x0, yk = y[k] - y0;
		double cr = xi * yk - xk * yi;
		double l = sqrt((xk - xi) * (xk - xi) + (yk - yi) * (yk - yi));
		a += cr;
		mx += (xi + xk) * cr;
		my += (yi + yk) * cr;
		p += l;
		if (rest->l0 > 0.0 && fabs(l - rest->l0) / rest->l0 > smax)
			smax = fabs(l - rest->l0) / rest->l0;
	}
	g->area = 0.5 * a;
	g->perimeter = p;
	g->cx = a != 0.0 ? x0 + mx / (3.0 * a) : x0;
	g->cy = a != 0.0 ? y0 + my / (3.0 * a) : y0;
	g->nu2d = p > 0.0 ? 4.0 * M_PI * g->area / (p * p) / hct_membrane_polygon_nu(M) : 0.0;
	g->strain_max = smax;
}

/* atan2(y, x) without libm, so that the turning angles go in vectors: the
 * quadrant by the signs of x and y, then a = min(|x|,|y|), b = max(|x|,|y|),
 * and atan(a/b) in [0, pi/4] as atan(z) with |z| <= tan(pi/8): z = a/b
 * when a <= tan(pi/8) b, else z = (a - b)/(a + b) and pi/4 is added (one
 * division either way).  atan(z) = z + z w P(w), w = z^2, with P the
 * degree-10 Chebyshev interpolant of (atan(sqrt w) - sqrt w)/w^(3/2) on
 * [0, tan^2(pi/8)] (relative truncation error 5e-18).  Within 2 ulp of
 * atan2 for finite arguments with |x| + |y| finite (89 % of random
 * angles exact); atan2's values at signed zeros (b = 0 gives +-0 or +-pi).
 * turn_atan2_4 does the same operations on four lanes (GCC's vector
 * extensions: the selects of the scalar function as masks, which GCC
 * does not if-convert in a loop without -fno-trapping-math), so both give
 * the same bits. */
#define HCT_TURN_P(q, w, K) \
	do { \
		q = (K(-0.01917688711906226)); \
		q = q * w + (K(0.039231658295587189)); \
		q = q * w - (K(0.050854497379402598)); \
		q = q * w + (K(0.0585814891280221)); \
		q = q * w - (K(0.066645114473819475)); \
		q = q * w + (K(0.076921831908260865)); \
		q = q * w - (K(0.090909045781239026)); \
		q = q * w + (K(0.11111111015256361)); \
		q = q * w - (K(0.14285714284666542)); \
		q = q * w + (K(0.19999999999995521)); \
		q = q * w - (K(0.33333333333333331)); \
	} while (0)
#define HCT_TURN_K1(c) (c)
#define HCT_TURN_PI 3.14159265358979323846
#define HCT_TURN_PI_2 1.57079632679489661923
#define HCT_TURN_PI_4 0.785398163397448309616
#define HCT_TURN_T8 0.414213562373095048802

static inline double turn_atan2(double y, double x)
{
	const double ax = fabs(x), ay = fabs(y);
	const int sw = ay > ax;
	const double a = sw ? ax : ay, b = sw ? ay : ax;
	const int red = a > HCT_TURN_T8 * b;
	const double n = red ? a - b : a, d = red ? a + b : (b > 0.0 ? b : 1.0);
	const double z = n / d, w = z * z;
	double q;
	HCT_TURN_P(q, w, HCT_TURN_K1);
	double r = (red ? HCT_TURN_PI_4 : 0.0) + (z + z * (w * q));
	r = sw ? HCT_TURN_PI_2 - r : r;
	r = signbit(x) ? HCT_TURN_PI - r : r;
	return copysign(r, y);
}

#if defined(__GNUC__) && !defined(__clang__)
#define HCT_TURN_V4 1
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));
typedef long long v8i __attribute__((vector_size(64)));

/* th[0..n-1] = turn_atan2(y[0..n-1], x[0..n-1]) on the vectors VD of n
 * doubles (VI their integer masks): the selects of the scalar function
 * as masks; a scalar operand of a vector operation is splat to all
 * lanes. */
#define HCT_TURN_VDEF(name, VD, VI) \
	static inline void name(const double *y, const double *x, double *th) \
	{ \
		const VI S = (VI){0} + INT64_MIN, Z = (VI){0}; \
		VD X, Y; \
		memcpy(&X, x, sizeof X); \
		memcpy(&Y, y, sizeof Y); \
		const VD AX = (VD)((VI)X & ~S), AY = (VD)((VI)Y & ~S); \
		const VI sw = AY > AX; \
		const VD A = SEL(VI, sw, AX, AY), B = SEL(VI, sw, AY, AX); \
		const VI red = A > HCT_TURN_T8 * B; \
		const VD N = SEL(VI, red, A - B, A); \
		const VD D = SEL(VI, red, A + B, SEL(VI, B > 0.0, B, SPLAT(VD, 1.0))); \
		const VD Zq = N / D, W = Zq * Zq; \
		VD Q; \
		HCT_TURN_P(Q, W, (VD){0} +); \
		VD R = SEL(VI, red, SPLAT(VD, HCT_TURN_PI_4), SPLAT(VD, 0.0)) + (Zq + Zq * (W * Q)); \
		R = SEL(VI, sw, HCT_TURN_PI_2 - R, R); \
		R = SEL(VI, (VI)X < Z, HCT_TURN_PI - R, R); \
		R = (VD)(((VI)R & ~S) | ((VI)Y & S)); \
		memcpy(th, &R, sizeof R); \
	}
#define SEL(VI, m, a, b) ((__typeof__(a))(((m) & (VI)(a)) | (~(m) & (VI)(b))))
#define SPLAT(VD, c) ((VD){0} + (c))
/* Four lanes (one AVX2 vector) and eight (one AVX-512 vector, two AVX2
 * ones). */
HCT_TURN_VDEF(turn_atan2_4, v4d, v4i)
HCT_TURN_VDEF(turn_atan2_8, v8d, v8i)
#undef SEL
#undef SPLAT
#undef HCT_TURN_VDEF
#else
#define HCT_TURN_V4 0
#endif

double hct_membrane_atan2(double y, double x)
{
	return turn_atan2(y, x);
}

/* Twice the enclosed area, the shoelace sum in four partial sums (nodes
 * i = 0, 1, 2, 3 mod 4, added as (s0 + s1) + (s2 + s3)): a fourth of the
 * latency of one running sum, and the same bits on every path and CPU. */
static double shoelace(long M, const double *x, const double *y)
{
	double s[4] = {0.0, 0.0, 0.0, 0.0};
	long i = 0;
	for (; i + 4 <= M - 1; i += 4)
		for (int r = 0; r < 4; r++)
			s[r] += x[i + r] * y[i + r + 1] - x[i + r + 1] * y[i + r];
	for (; i < M; i++) {
		const long k = i + 1 == M ? 0 : i + 1;
		s[i & 3] += x[i] * y[k] - x[k] * y[i];
	}
	return (s[0] + s[1]) + (s[2] + s[3]);
}

/* The coefficient of the area force: -(ka/2) (A - A0)/A0, 0 without one. */
static double area_coef(const struct hct_membrane_params *p, const struct hct_membrane_rest *rest,
			double area2)
{
	const double A0 = rest->A0;
	if (!(p->ka > 0.0 && A0 > 0.0))
		return 0.0;
	return -0.5 * p->ka * ((0.5 * area2 - A0) / A0);
}

/* Contours of up to MBUF nodes take the array passes below. */
#define MBUF 256

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define HCT_MEMBRANE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define HCT_MEMBRANE_CLONES
#endif

/* The forces of hct_membrane_forces (energies not asked for) of G
 * contours of M nodes stored one after the other (G M <= MBUF; contour
 * g's area coefficient cg[g]), as passes over arrays of all their nodes,
 * each quantity by the expression of the one-pass loop there, so the same
 * bits: edges, lengths and their reciprocals, turning angles (turn_atan2,
 * in vectors), theta/s and its square, the edge gradients g_i, and last
 * each node's force g_i - g_{i-1} plus its area term.  The passes run over
 * the G M nodes at once (short contours make short loops) and then put
 * right the values at each contour's ends, which close it on itself
 * rather than on the next one.  One division per length and per dual
 * length (the reciprocals serve every quotient), all in vectors with the
 * square roots (the Makefile compiles this file without errno). */
HCT_MEMBRANE_CLONES static void
forces_arrays(const struct hct_membrane_params *p, const struct hct_membrane_rest *rest, long G,
	      const double *x, const double *y, double *fx, double *fy, const double *cg,
	      double *dlmax)
{
	const long M = rest->nodes, n = G * M;
	const double kappa = p->kappa, l0 = rest->l0, kl = l0 > 0.0 ? p->ks / l0 : 0.0;
	const double qk = -0.25 * kappa;
	if (G < 1)
		return;
	double ex[MBUF], ey[MBUF], l[MBUF], il[MBUF], th[MBUF], ts[MBUF], ts2[MBUF];
	double gx[MBUF], gy[MBUF];
	/* Edge i from node i to node i+1; the last of a contour back to its
	 * first node. */
#pragma omp simd
	for (long i = 0; i < n - 1; i++) {
		ex[i] = x[i + 1] - x[i];
		ey[i] = y[i + 1] - y[i];
	}
	for (long g = 0; g < G; g++) {
		const long f = g * M, e = f + M - 1;
		ex[e] = x[f] - x[e];
		ey[e] = y[f] - y[e];
	}
#pragma omp simd
	for (long i = 0; i < n; i++) {
		l[i] = sqrt(ex[i] * ex[i] + ey[i] * ey[i]);
		il[i] = 1.0 / l[i];
	}
	if (dlmax)
		for (long g = 0; g < G; g++) {
			double m = 0.0;
#pragma omp simd reduction(max : m)
			for (long i = g * M; i < (g + 1) * M; i++) {
				const double d = fabs(l[i] - l0);
				m = d > m ? d : m;
			}
			dlmax[g] = m;
		}
	/* Node i between edges i-1 and i (the last edge for a first node);
	 * cross and dot products in gx, gy. */
	{
		double *cy = gx, *cx = gy;
#pragma omp simd
		for (long i = 1; i < n; i++) {
			cy[i] = ex[i - 1] * ey[i] - ey[i - 1] * ex[i];
			cx[i] = ex[i - 1] * ex[i] + ey[i - 1] * ey[i];
		}
		for (long g = 0; g < G; g++) {
			const long f = g * M, e = f + M - 1;
			cy[f] = ex[e] * ey[f] - ey[e] * ex[f];
			cx[f] = ex[e] * ex[f] + ey[e] * ey[f];
		}
		long i = 0;
#if HCT_TURN_V4
		for (; i + 8 <= n; i += 8)
			turn_atan2_8(cy + i, cx + i, th + i);
		for (; i + 4 <= n; i += 4)
			turn_atan2_4(cy + i, cx + i, th + i);
#endif
		for (; i < n; i++)
			th[i] = turn_atan2(cy[i], cx[i]);
	}
#pragma omp simd
	for (long i = 1; i < n; i++)
		ts[i] = th[i] * (1.0 / (0.5 * (l[i - 1] + l[i])));
	for (long g = 0; g < G; g++) {
		const long f = g * M, e = f + M - 1;
		ts[f] = th[f] * (1.0 / (0.5 * (l[e] + l[f])));
	}
#pragma omp simd
	for (long i = 0; i < n; i++)
		ts2[i] = ts[i] * ts[i];
	/* Edge i's gradient from its two nodes i and i+1 (the first node for
	 * a contour's last edge). */
#pragma omp simd
	for (long i = 0; i < n - 1; i++) {
		const double a = kappa * (ts[i] - ts[i + 1]) * (il[i] * il[i]);
		const double b = (qk * (ts2[i] + ts2[i + 1]) + kl * (l[i] - l0)) * il[i];
		gx[i] = -a * ey[i] + b * ex[i];
		gy[i] = a * ex[i] + b * ey[i];
	}
	for (long g = 0; g < G; g++) {
		const long f = g * M, e = f + M - 1;
		const double a = kappa * (ts[e] - ts[f]) * (il[e] * il[e]);
		const double b = (qk * (ts2[e] + ts2[f]) + kl * (l[e] - l0)) * il[e];
		gx[e] = -a * ey[e] + b * ex[e];
		gy[e] = a * ex[e] + b * ey[e];
	}
	/* Node i: +g_i from edge i, -g_{i-1} from edge i-1, and the area term. */
	for (long g = 0; g < G; g++) {
		const long f = g * M, e = f + M - 1;
		const double c = cg[g];
		fx[f] += (gx[f] - gx[e]) + c * (y[f + 1] - y[e]);
		fy[f] += (gy[f] - gy[e]) + c * (x[e] - x[f + 1]);
#pragma omp simd
		for (long i = f + 1; i < e; i++) {
			fx[i] += (gx[i] - gx[i - 1]) + c * (y[i + 1] - y[i - 1]);
			fy[i] += (gy[i] - gy[i - 1]) + c * (x[i - 1] - x[i + 1]);
		}
		fx[e] += (gx[e] - gx[e - 1]) + c * (y[f] - y[e - 1]);
		fy[e] += (gy[e] - gy[e - 1]) + c * (x[e - 1] - x[f]);
	}
}

/* shoelace() of G contours of M nodes stored one after the other (G M <=
 * MBUF) into a2[0..G-1]: the terms of all their nodes in one vector pass,
 * then each contour's four partial sums (term i into sum i mod 4, in
 * increasing i, as shoelace() adds them) as the lanes of one running sum:
 * the same bits, without a scalar loop per contour. */
HCT_MEMBRANE_CLONES static void shoelace_many(long G, long M, const double *x, const double *y,
					      double *a2)
{
	const long n = G * M;
	double t[MBUF];
#pragma omp simd
	for (long i = 0; i < n - 1; i++)
		t[i] = x[i] * y[i + 1] - x[i + 1] * y[i];
	for (long g = 0; g < G; g++) {
		const long f = g * M, e = f + M - 1;
		t[e] = x[e] * y[f] - x[f] * y[e];
	}
	for (long g = 0; g < G; g++) {
		const double *tg = t + g * M;
		double s[4] = {0.0, 0.0, 0.0, 0.0};
		long i = 0;
		for (; i + 4 <= M; i += 4)
			for (int r = 0; r < 4; r++)
				s[r] += tg[i + r];
		for (; i < M; i++)
			s[i & 3] += tg[i];
		a2[g] = (s[0] + s[1]) + (s[2] + s[3]);
	}
}

/* Contract: see membrane.h (nodes >= 3, count >= 0). */
void hct_membrane_forces_many(const struct hct_membrane_params *p,
			      const struct hct_membrane_rest *rest, long count, const double *x,
			      const double *y, double *fx, double *fy, double *dlmax, double *area)
{
	const long M = rest->nodes;
	if (M > MBUF) {
		for (long k = 0; k < count; k++) {
			const double *xk = x + k * M, *yk = y + k * M;
			hct_membrane_forces(p, rest, xk, yk, fx + k * M, fy + k * M, NULL);
			double m = 0.0;
			for (long i = 0; i < M; i++) {
				const long j = i + 1 == M ? 0 : i + 1;
				const double dx = xk[j] - xk[i], dy = yk[j] - yk[i];
				const double d = fabs(sqrt(dx * dx + dy * dy) - rest->l0);
				m = d > m ? d : m;
			}
			if (dlmax)
				dlmax[k] = m;
			if (area)
				area[k] = 0.5 * shoelace(M, xk, yk);
		}
		return;
	}
	const long per = MBUF / M;
	double cg[MBUF], a2[MBUF];
	for (long k0 = 0; k0 < count; k0 += per) {
		const long G = count - k0 < per ? count - k0 : per;
		const size_t o = (size_t)(k0 * M);
		shoelace_many(G, M, x + o, y + o, a2);
		for (long g = 0; g < G; g++) {
			cg[g] = area_coef(p, rest, a2[g]);
			if (area)
				area[k0 + g] = 0.5 * a2[g];
		}
		forces_arrays(p, rest, G, x + o, y + o, fx + o, fy + o, cg, dlmax ? dlmax + k0 : NULL);
	}
}

/* Contract: see membrane.h (nodes >= 3). */
void hct_membrane_forces(const struct hct_membrane_params *p, const struct hct_membrane_rest *rest,
			 const double *x, const double *y, double *fx, double *fy,
			 struct hct_membrane_energy *e)
{
	const long M = rest->nodes;
	const double kappa = p->kappa, ks = p->ks, l0 = rest->l0;
	const double area2 = shoelace(M, x, y), A0 = rest->A0;
	const double c = area_coef(p, rest, area2);
	if (fx && !e && M <= MBUF) {
		forces_arrays(p, rest, 1, x, y, fx, fy, &c, NULL);
		return;
	}
	/* Node i's turning angle and dual length need edges i-1 and i; edge i's
	 * gradient needs nodes i and i+1, and node i's force edges i-1 and i.
	 * One pass over the edges keeps the previous values; node 0's are
	 * computed first, again (the same bits) when the pass wraps around, and
	 * its force added at the end, all by the expressions of forces_arrays. */
	const double kl = l0 > 0.0 ? ks / l0 : 0.0, qk = -0.25 * kappa;
	double eb = 0.0, es = 0.0;
	double exm = x[0] - x[M - 1], eym = y[0] - y[M - 1];
	const double lm = sqrt(exm * exm + eym * eym);
	double ex = x[1] - x[0], ey = y[1] - y[0];
	double l = sqrt(ex * ex + ey * ey), il = 1.0 / l;
	double th = turn_atan2(exm * ey - eym * ex, exm * ex + eym * ey);
	double s = 0.5 * (lm + l);
	double ts = th * (1.0 / s), ts2 = ts * ts;
	double gx0 = 0.0, gy0 = 0.0, gxp = 0.0, gyp = 0.0;
	for (long i = 0; i < M; i++) {
		const long k = i + 1 == M ? 0 : i + 1, k2 = k + 1 == M ? 0 : k + 1;
		/* Edge k (the next one) and node k's angle and dual length. */
		const double exn = x[k2] - x[k], eyn = y[k2] - y[k];
		const double ln = sqrt(exn * exn + eyn * eyn), iln = 1.0 / ln;
		const double thn = turn_atan2(ex * eyn - ey * exn, ex * exn + ey * eyn);
		const double sn = 0.5 * (l + ln), tsn = thn * (1.0 / sn), tsn2 = tsn * tsn;
		if (e) {
			eb += th * th / s;
			es += (l - l0) * (l - l0);
		}
		if (fx) {
			const double a = kappa * (ts - tsn) * (il * il);
			const double b = (qk * (ts2 + tsn2) + kl * (l - l0)) * il;
			const double gx = -a * ey + b * ex, gy = a * ex + b * ey;
			if (i == 0) {
				gx0 = gx;
				gy0 = gy;
			} else {
				const long m = i - 1;
				fx[i] += (gx - gxp) + c * (y[k] - y[m]);
				fy[i] += (gy - gyp) + c * (x[m] - x[k]);
			}
			gxp = gx;
			gyp = gy;
		}
		ex = exn;
		ey = eyn;
		l = ln;
		il = iln;
		th = thn;
		s = sn;
		ts = tsn;
		ts2 = tsn2;
	}
	if (fx) {
		fx[0] += (gx0 - gxp) + c * (y[1] - y[M - 1]);
		fy[0] += (gy0 - gyp) + c * (x[M - 1] - x[1]);
	}
	if (e) {
		const double da = A0 > 0.0 ? (0.5 * area2 - A0) / A0 : 0.0;
		e->bend = 0.5 * kappa * eb;
		e->stretch = l0 > 0.0 ? 0.5 * ks * es / l0 : 0.0;
		e->area = 0.5 * p->ka * da * da * A0;
		e->total = e->bend + e->stretch + e->area;
	}
}
