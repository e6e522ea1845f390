/* twofluid.c — the two-fluid model in a tube or a slit.
 *
 * Lengths are scaled by R0 = D/2: k = e0/R0, u = H_t/H_m, and the core
 * occupies the fraction gamma = c/R0 = 1 - k (1 - u) of the radius.
 * Stokes flow d/dr(r eta dv/dr) = -G r (tube) or d/dy(eta dv/dy) = -G
 * (slit), with velocity and stress continuous at r = c, integrates to
 *
 *   tube:  H = H_t/gamma^2
 *          Q_RBC/Q_0 = H_t [2 (1 - gamma^2) + gamma^2/eta]
 *          Q_T/Q_0   = (1 - gamma^4) + gamma^4/eta
 *   slit:  H = H_t/gamma
 *          Q_RBC/Q_0 = H_t [3 (1 - gamma^2) + 2 gamma^2/eta] / 2
 *          Q_T/Q_0   = (1 - gamma^3) + gamma^3/eta
 *
 * and H_r = Q_RBC/Q_T.  These are the published forms, e.g. tube
 * Q_RBC/Q_0 = H c^2 [R0^2 + (2 eta - 1)(2 e R0 - e^2)] / (eta R0^4),
 * regrouped so that every term is positive (no cancellation) and only
 * 1/eta appears: as H -> H_m the core becomes a plug, 1/eta -> 0, and the
 * fluxes stay finite.  1 - H/H_m, which decides 1/eta, is computed in
 * factored form, exact even within 1e-15 of packing:
 *
 *   tube:  1 - H/H_m = (1 - u) ((1 - k)^2 - k^2 u) / gamma^2
 *   slit:  1 - H/H_m = (1 - k) (1 - u) / gamma
 *
 * Hence the admissible region: k < 1 (D > 2 e0 in a tube, W > 2 e0 in a
 * slit), and for a tube with k > 1/2 also H_t < H_m ((1 - k)/k)^2 (D = 6,
 * e0 = 2: H_t < 0.25).  With e0 = 0 the model is a homogeneous Krieger–Dougherty
 * fluid and the optimum is H_o = H_m / (1 + [eta] H_m).
 */
#include "rheo/twofluid.h"
#include "core/status.h"

#include <math.h>
#include <stddef.h>

struct hct_twofluid_params hct_twofluid_default(void)
{
	return (struct hct_twofluid_params){HCT_GEOM_TUBE, 2.0, 2.5, 1.0};
}

int hct_twofluid_check(const struct hct_twofluid_params *p)
{
	if (!isfinite(p->e0) || !isfinite(p->intrinsic) || !isfinite(p->hmax))
		return hct_error(HCT_EINVAL, "%s is %s", !isfinite(p->e0) ? "e0" :
				 !isfinite(p->intrinsic) ? "intrinsic viscosity" : "hmax",
				 hct_nonfinite_name(!isfinite(p->e0) ? p->e0 : !isfinite(p->intrinsic) ?
						    p->intrinsic : p->hmax));
	if (!(p->e0 >= 0))
		return hct_error(HCT_EINVAL, "e0 = %.10g µm must be >= 0", p->e0);
	if (!(p->intrinsic > 0))
		return hct_error(HCT_EINVAL, "intrinsic viscosity = %.10g must be > 0", p->intrinsic);
	if (!(p->hmax >= HCT_TWOFLUID_HMAX_MIN && p->hmax <= 1))
		return hct_error(HCT_EINVAL, "hmax = %.10g must be in [%.10g, 1]", p->hmax,
				 HCT_TWOFLUID_HMAX_MIN);
	if (p->geometry != HCT_GEOM_TUBE && p->geometry != HCT_GEOM_SLIT)
		return hct_error(HCT_EINVAL, "unknown geometry %d", (int)p->geometry);
	return HCT_OK;
}

int hct_twofluid_conf(struct hct_ini *ini, struct hct_twofluid_params *p)
{
	return hct_law_params_conf(&hct_law_twofluid, ini, p);
}

int hct_twofluid_domain(const struct hct_twofluid_params *p, double D,
			struct hct_interval *iv)
{
	int st = hct_twofluid_check(p);
	double k;
	if (st)
		return st;
	if (!isfinite(D))
		return hct_error(HCT_EINVAL, "diameter is %s", hct_nonfinite_name(D));
	if (!(D > 0))
		return hct_error(HCT_EINVAL, "diameter %.10g must be positive", D);
	k = 2 * p->e0 / D;
	if (!(k < 1)) {
		/* each geometry's own width: a tube's diameter, a slit's W */
		const bool tube = p->geometry == HCT_GEOM_TUBE;
		return hct_error(HCT_EDOMAIN, "%s = %.10g <= 2 e0 = %.10g: the core %s c = %s/2 - e "
				 "would need H > H_m at every H_t (no admissible H_t)",
				 tube ? "D" : "W", D, 2 * p->e0, tube ? "radius" : "half-width",
				 tube ? "D" : "W");
	}
	iv->lo = 0;
	iv->lo_open = false;
	iv->hi_open = true;
	iv->hi = p->hmax;
	if (p->geometry == HCT_GEOM_TUBE && k > 0.5) {
		/* (1 - k)/k = (R0 - e0)/e0, free of the rounding of k */
		double r = (D / 2 - p->e0) / p->e0;
		iv->hi = p->hmax * r * r;
	}
	return HCT_OK;
}

int hct_twofluid_eval(const struct hct_twofluid_params *p, double D, double ht,
		      struct hct_twofluid_state *s)
{
	const double hm = p->hmax, pw = p->intrinsic * p->hmax;
	const double k = 2 * p->e0 / D;
	const double one_u = (hm - ht) / hm;         /* 1 - u, exact near packing */
	const double eps = k * one_u;                /* e/R0 */
	const double g = 1 - eps, dg = k / hm;       /* gamma, d gamma/d H_t */
	const bool tube = p->geometry == HCT_GEOM_TUBE;
	double H, dH, w, logw;

	if (!isfinite(D))
		return hct_error(HCT_EINVAL, "diameter is %s", hct_nonfinite_name(D));
	if (isnan(ht))
		return hct_error(HCT_EDOMAIN, "H_t is not a number at D = %.10g", D);
	if (!(ht >= 0) || !(ht < hm) || !(k < 1))
		return hct_error(HCT_EDOMAIN, "H_t = %.10g outside [0, H_m = %.10g) or %s = %.10g "
				 "<= 2 e0", ht, hm, tube ? "D" : "W", D);
	if (tube) {
		H = ht / (g * g);
		dH = 1 / (g * g) - 2 * ht * dg / (g * g * g);
		if (k > 0.5) {
			/* (1 - k)^2 - k^2 u = k^2 (r^2 - u), r = (R0 - e0)/e0: exact at the
			 * end H_t = H_m r^2 of the domain */
			const double r = (D / 2 - p->e0) / p->e0, top = hm * r * r;
			if (!(ht < top))
				return hct_error(HCT_EDOMAIN, "H_t = %.10g >= %.10g: the core hematocrit "
						 "would reach H_m at D = %.10g", ht, top, D);
			w = one_u * k * k * ((top - ht) / hm) / (g * g);
		} else {
			w = one_u * ((1 - k) * (1 - k) - k * k * (ht / hm)) / (g * g);
		}
	} else {
		H = ht / g;
		dH = 1 / g - ht * dg / (g * g);
		w = (1 - k) * one_u / g;
	}
	if (!(w > 0))
		return hct_error(HCT_EDOMAIN, "H_t = %.10g at D = %.10g gives core hematocrit "
				 "H = %.10g >= H_m = %.10g", ht, D, H, hm);
	/* log(1 - H/H_m): log1p where H/H_m is small, the factored w near packing. */
	logw = H / hm < 0.5 ? log1p(-H / hm) : log(w);
	const double inv_eta = exp(pw * logw);             /* 1/eta = w^pw */
	const double dinv_eta = -pw * exp((pw - 1) * logw) * dH / hm;
	const double a2 = eps * (2 - eps);                 /* 1 - gamma^2 */
	const double da2 = -2 * g * dg;

	s->ht = ht;
	s->h_core = H;
	s->e = p->e0 * one_u;
	s->eta_core = exp(-pw * logw);
	if (tube) {
		const double g2 = g * g, g4 = g2 * g2;
		const double a4 = a2 * (1 + g2);           /* 1 - gamma^4 */
		const double br = 2 * a2 + inv_eta * g2;
		s->q_rbc = ht * br;
		s->dq_rbc = br + ht * (2 * da2 + dinv_eta * g2 + inv_eta * 2 * g * dg);
		s->q_t = a4 + inv_eta * g4;
		s->dq_t = -4 * g2 * g * dg + dinv_eta * g4 + inv_eta * 4 * g2 * g * dg;
	} else {
		const double g2 = g * g, g3 = g2 * g;
		const double a3 = eps * (1 + g + g2);      /* 1 - gamma^3 */
		const double br = 1.5 * a2 + inv_eta * g2;
		s->q_rbc = ht * br;
		s->dq_rbc = br + ht * (1.5 * da2 + dinv_eta * g2 + inv_eta * 2 * g * dg);
		s->q_t = a3 + inv_eta * g3;
		s->dq_t = -3 * g2 * dg + dinv_eta * g3 + inv_eta * 3 * g2 * dg;
	}
	s->h_r = s->q_rbc / s->q_t;
	s->dh_r = (s->dq_rbc * s->q_t - s->q_rbc * s->dq_t) / (s->q_t * s->q_t);
	return HCT_OK;
}

static int law_domain(const void *p, double D, struct hct_interval *iv)
{
	return hct_twofluid_domain(p, D, iv);
}

static int law_eval(const void *p, double D, double ht, struct hct_vessel *v)
{
	struct hct_twofluid_state s;
	int st = hct_twofluid_eval(p, D, ht, &s);
	if (st)
		return st;
	*v = (struct hct_vessel){s.ht, s.h_r, s.q_t, 1.0, s.dh_r, s.dq_t};
	return HCT_OK;
}

static int law_check(const void *p)
{
	return hct_twofluid_check(p);
}

/* The core hematocrit stays below H_m, and both H_t and H_d stay below
 * it (the plasma layer only dilutes): [0, H_m) whatever the diameter. */
static void law_limits(const void *p, enum hct_var which, struct hct_interval *iv)
{
	(void)which;
	*iv = (struct hct_interval){0, ((const struct hct_twofluid_params *)p)->hmax, false, true};
}

_Static_assert(sizeof(enum hct_geometry) == sizeof(int), "a choice is stored as an int");
_Static_assert(sizeof(struct hct_twofluid_params) <= HCT_LAW_PARAMS_MAX,
	       "HCT_LAW_PARAMS_MAX holds the parameters");

static const char *const geometries[] = {"tube", "slit", NULL};

/* The defaults are those of hct_twofluid_default(). */
static const struct hct_law_param params[] = {
	{.name = "geometry", .unit = "", .meta = "tube|slit", .doc = "two-fluid vessel geometry",
	 .kind = HCT_PARAM_CHOICE, .def = HCT_GEOM_TUBE, .lo = NAN, .hi = NAN,
	 .choices = geometries, .offset = offsetof(struct hct_twofluid_params, geometry)},
	{.name = "e0", .unit = "um", .meta = "UM", .doc = "two-fluid cell-free layer at H_t = 0, um",
	 .kind = HCT_PARAM_REAL, .def = 2.0, .lo = 0, .hi = NAN,
	 .offset = offsetof(struct hct_twofluid_params, e0)},
	{.name = "intrinsic", .unit = "", .meta = "K", .doc = "two-fluid intrinsic viscosity [eta]",
	 .kind = HCT_PARAM_REAL, .def = 2.5, .lo = 0, .hi = NAN, .lo_open = true,
	 .offset = offsetof(struct hct_twofluid_params, intrinsic)},
	{.name = "hmax", .unit = "", .meta = "HM", .doc = "two-fluid maximal packing, 1e-100..1",
	 .kind = HCT_PARAM_REAL, .def = 1.0, .lo = HCT_TWOFLUID_HMAX_MIN, .hi = 1,
	 .offset = offsetof(struct hct_twofluid_params, hmax)},
};

const struct hct_law_type hct_law_twofluid = {
	.name = "twofluid",
	.var = HCT_VAR_HT,
	.title = "two-fluid model, Krieger-Dougherty core in a cell-free layer",
	.section = "twofluid",
	.params_size = sizeof(struct hct_twofluid_params),
	.nparam = sizeof params / sizeof params[0],
	.param = params,
	.check = law_check,
	.limits = law_limits,
	.fit_dmin = NAN,
	.fit_dmax = NAN,
	.domain = law_domain,
	.eval = law_eval,
};
