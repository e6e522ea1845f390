/* pries.c — apparent viscosity of blood in tubes (in vitro, Pries,
 * Neuhaus & Gaehtgens 1992), in microvessels (in vivo, Pries et al. 1994)
 * and in microvessels lined by an endothelial surface layer (Pries &
 * Secomb 2005), each combined with the Fåhræus relation (fahraeus.c)
 * into a law of the law interface, parameterised by H_d.  Formulas and
 * references in pries.h; D in µm, viscosities relative to plasma.
 *
 * Numerics:
 * - 1e-11 D^12 overflows for D > 1e25 µm and 1/(1 + 1e-11 D^12) loses
 *   its meaning long before: s = 1/(1 + p) and 1 - s = p/(1 + p) are
 *   formed from p = 1e-11 D^12 below D = 10^(11/12) (p <= 1) and from
 *   1/p = 1e11 D^-12 above it, which only ever underflows, to s = 0.
 * - C(D) changes sign near D = 8.05 µm, where F = [(1 - H)^C - 1] /
 *   [0.55^C - 1] is 0/0.  With L = log(1 - H) and g(C, L) =
 *   expm1(C L)/C (= L at C = 0), F = g(C, L)/g(C, log 0.55) and
 *   dF/dH = -(1 - H)^(C - 1)/g(C, log 0.55) hold across C = 0 to
 *   rounding, and the limit ln(1 - H)/ln(0.55) comes out at C = 0.
 * - Where C > 0 (D below about 8 µm) F stays finite up to H_d = 1 and the
 *   flux H_d/eta increases to the upper end: the optimum is on the bound.
 *
 * Endothelial surface layer (2005), with D_off = 2.4, D_crit = 10.5,
 * D_50 = 100, W_max = 2.6 µm, E_amp = 1.1, E_width = 0.03, E_peak = 0.6,
 * E_HD = 1.18:
 *
 *   W_as   = 0 (D <= D_off), W_max (D - D_off)/(D + D_50 - 2 D_off)
 *   W_peak = 0 (D <= D_off), E_amp (D - D_off)/(D_crit - D_off)
 *            (D <= D_crit), E_amp e^(-E_width (D - D_crit)) (D > D_crit)
 *   W_ph = W_as + E_peak W_peak,  W_eff = W_as + W_peak (1 + E_HD H_d)
 *   eta_vivo = eta_vitro(D - 2 W_ph, H_d) (D / (D - 2 W_eff))^4
 *
 * With these constants D - 2 W_eff > 0 for every D and H_d <= 1: up to
 * D_crit both widths grow like (D - D_off) and 2 W_eff(H_d = 1) <=
 * 0.495 D (the bound at D_crit), beyond D_crit W_eff < W_max +
 * E_amp (1 + E_HD) = 5.0 µm < D/2.  The ESL law is therefore admissible
 * wherever the in vitro law is; the 1994 law needs D > W.
 *
 * The tube hematocrit of every law is the Fåhræus relation at the vessel
 * diameter D (the cell fraction of the whole lumen), with the constants
 * chosen in the parameters (1992 by default).
 */
#include "rheo/pries.h"
#include "core/status.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define ESL_DOFF 2.4
#define ESL_DCRIT 10.5
#define ESL_D50 100.0
#define ESL_WMAX 2.6
#define ESL_EAMP 1.1
#define ESL_EWIDTH 0.03
#define ESL_EPEAK 0.6
#define ESL_EHD 1.18

/* Where 1e-11 D^12 = 1. */
#define C_DSWITCH 8.2540418526

struct hct_pries_params hct_pries_default(void)
{
	return (struct hct_pries_params){HCT_FAHRAEUS_1992, 1.1};
}

int hct_pries_check(const struct hct_pries_params *p)
{
	if (p->fahraeus != HCT_FAHRAEUS_1992 && p->fahraeus != HCT_FAHRAEUS_2005)
		return hct_error(HCT_EINVAL, "unknown Fahraeus relation %d", (int)p->fahraeus);
	if (!isfinite(p->w))
		return hct_error(HCT_EINVAL, "layer width W is %s", hct_nonfinite_name(p->w));
	if (!(p->w >= 0))
		return hct_error(HCT_EINVAL, "layer width W = %.10g um must be >= 0", p->w);
	return HCT_OK;
}

static int bad(double D, double hd)
{
	return !(D > 0) || !isfinite(D) || !(hd >= 0 && hd < 1);
}

double hct_pries_eta45_vitro(double D)
{
	if (!(D > 0) || !isfinite(D))
		return NAN;
	return 220 * exp(-1.3 * D) + 3.2 - 2.44 * exp(-0.06 * pow(D, 0.645));
}

double hct_pries_eta45_vivo(double D)
{
	if (!(D > 0) || !isfinite(D))
		return NAN;
	return 6 * exp(-0.085 * D) + 3.2 - 2.44 * exp(-0.06 * pow(D, 0.645));
}

double hct_pries_c(double D)
{
	double s, oms; /* s = 1/(1 + 1e-11 D^12) and 1 - s */
	if (!(D > 0) || !isfinite(D))
		return NAN;
	if (D <= C_DSWITCH) {
		double p = 1e-11 * pow(D, 12);
		s = 1 / (1 + p);
		oms = p / (1 + p);
	} else {
		double q = 1e11 * pow(D, -12);
		s = q / (1 + q);
		oms = 1 / (1 + q);
	}
	return s - (0.8 + exp(-0.075 * D)) * oms;
}

/* (e^(C L) - 1)/C, its limit L at C = 0. */
static double g(double C, double L)
{
	return C == 0 ? L : expm1(C * L) / C;
}

/* F and dF/dH_d from C and g(C, log 0.55). */
static double shape_c(double C, double g45, double hd, double *dF)
{
	const double L = log1p(-hd);
	if (dF)
		*dF = -exp((C - 1) * L) / g45;
	return g(C, L) / g45;
}

double hct_pries_shape(double D, double hd, double *dF)
{
	if (bad(D, hd)) {
		if (dF)
			*dF = NAN;
		return NAN;
	}
	const double C = hct_pries_c(D);
	return shape_c(C, g(C, log1p(-0.45)), hd, dF);
}

enum kind { VITRO, VIVO1994, VIVO2005 };

static void d_part(enum kind k, double w, double D, double *aux);
static double eta_aux(enum kind k, const double *aux, double hd, double *deta);

static double nan_eta(double *deta)
{
	if (deta)
		*deta = NAN;
	return NAN;
}

double hct_pries_eta_vitro(double D, double hd, double *deta)
{
	double aux[HCT_LAW_AUX];
	if (bad(D, hd))
		return nan_eta(deta);
	d_part(VITRO, 0, D, aux);
	return eta_aux(VITRO, aux, hd, deta);
}

double hct_pries_eta_vivo1994(double D, double hd, double w, double *deta)
{
	double aux[HCT_LAW_AUX];
	if (!(w >= 0) || !isfinite(w) || !(D > w) || bad(D, hd))
		return nan_eta(deta);
	d_part(VIVO1994, w, D, aux);
	return eta_aux(VIVO1994, aux, hd, deta);
}

double hct_pries_w_as(double D)
{
	if (!(D > 0) || !isfinite(D))
		return NAN;
	if (D <= ESL_DOFF)
		return 0;
	/* The ratio first: W_max (D - D_off) overflows above 6.9e307 um. */
	return ESL_WMAX * ((D - ESL_DOFF) / (D + ESL_D50 - 2 * ESL_DOFF));
}

double hct_pries_w_peak(double D)
{
	if (!(D > 0) || !isfinite(D))
		return NAN;
	if (D <= ESL_DOFF)
		return 0;
	if (D <= ESL_DCRIT)
		return ESL_EAMP * (D - ESL_DOFF) / (ESL_DCRIT - ESL_DOFF);
	return ESL_EAMP * exp(-ESL_EWIDTH * (D - ESL_DCRIT));
}

double hct_pries_w_ph(double D)
{
	return hct_pries_w_as(D) + ESL_EPEAK * hct_pries_w_peak(D);
}

double hct_pries_w_eff(double D, double hd)
{
	/* H_d = 1 too: the supremum of the layer, for bounds. */
	if (!(D > 0) || !isfinite(D) || !(hd >= 0 && hd <= 1))
		return NAN;
	return hct_pries_w_as(D) + hct_pries_w_peak(D) * (1 + ESL_EHD * hd);
}

double hct_pries_eta_vivo2005(double D, double hd, double *deta)
{
	double aux[HCT_LAW_AUX];
	if (bad(D, hd))
		return nan_eta(deta);
	d_part(VIVO2005, 0, D, aux);
	return eta_aux(VIVO2005, aux, hd, deta);
}

/* What the viscosity of a law needs of D alone, in aux[0] and aux[3..7]
 * (the layout of prepare() below): D, C, g(C, log 0.55), eta_0.45 - 1
 * (the 2005 law: all three of its in vitro law at D - 2 W_ph), and
 * (D/(D - W))^2 (1994) or W_peak, W_as (2005).  No checks. */
static void d_part(enum kind k, double w, double D, double *aux)
{
	const double Dv = k == VIVO2005 ? D - 2 * hct_pries_w_ph(D) : D;
	aux[0] = D;
	aux[3] = hct_pries_c(Dv);
	aux[4] = g(aux[3], log1p(-0.45));
	aux[5] = (k == VIVO1994 ? hct_pries_eta45_vivo(Dv) : hct_pries_eta45_vitro(Dv)) - 1;
	aux[6] = aux[7] = 0;
	if (k == VIVO1994) {
		double r = D / (D - w);
		aux[6] = r * r;
	} else if (k == VIVO2005) {
		aux[6] = hct_pries_w_peak(D);
		aux[7] = hct_pries_w_as(D);
	}
}

/* eta and d eta/dH_d at hd from d_part(): the formulas of pries.h (the
 * 2005 layer W_eff = W_as + W_peak (1 + E_HD H_d); d/dH (D/D_eff)^4 =
 * (D/D_eff)^4 8 W_peak E_HD / D_eff). */
static double eta_aux(enum kind k, const double *aux, double hd, double *deta)
{
	const double kk = aux[5];
	double dF, F = shape_c(aux[3], aux[4], hd, &dF), eta, de;
	switch (k) {
	case VITRO:
		de = kk * dF;
		eta = 1 + kk * F;
		break;
	case VIVO1994: {
		const double r2 = aux[6];
		de = kk * dF * r2 * r2;
		eta = (1 + kk * F * r2) * r2;
		break;
	}
	default: {
		const double D = aux[0], wpk = aux[6];
		const double d_eff = D - 2 * (aux[7] + wpk * (1 + ESL_EHD * hd));
		const double dv = kk * dF, ev = 1 + kk * F;
		const double q = D / d_eff, q4 = (q * q) * (q * q);
		de = q4 * (dv + ev * 8 * wpk * ESL_EHD / d_eff);
		eta = ev * q4;
		break;
	}
	}
	if (deta)
		*deta = de;
	return eta;
}

/* ---- the three laws ------------------------------------------------------ */

static int domain(enum kind k, const struct hct_pries_params *p, double D,
		  struct hct_interval *iv)
{
	int st = hct_pries_check(p);
	if (st)
		return st;
	if (!isfinite(D))
		return hct_error(HCT_EINVAL, "diameter is %s", hct_nonfinite_name(D));
	if (!(D > 0))
		return hct_error(HCT_EINVAL, "diameter %.10g must be positive", D);
	if (k == VIVO1994 && !(D > p->w))
		return hct_error(HCT_EDOMAIN, "D = %.10g <= W = %.10g um: the in vivo 1994 law "
				 "scales by D/(D - W) and needs D > W", D, p->w);
	*iv = (struct hct_interval){0, hct_fahraeus_hdmax(p->fahraeus, D), false, true};
	return HCT_OK;
}

/* What a law needs of D alone (HCT_LAW_AUX doubles): d_part()'s, and
 * [1] the supremum of H_d, [2] the Fahraeus excess at D. */
static int prepare(enum kind k, const struct hct_pries_params *p, double D, double *aux)
{
	struct hct_interval iv;
	int st = domain(k, p, D, &iv);
	if (st)
		return st;
	d_part(k, p->w, D, aux);
	aux[1] = iv.hi;
	aux[2] = hct_fahraeus_excess(p->fahraeus, D);
	return HCT_OK;
}

/* The state at H_d = hd from prepare()'s aux: the formula functions'
 * code, so the results are theirs bit for bit. */
static int eval_aux(enum kind k, const double *aux, double hd, struct hct_vessel *v)
{
	if (isnan(hd))
		return hct_error(HCT_EDOMAIN, "H_d is not a number at D = %.10g", aux[0]);
	if (!(hd >= 0 && hd < aux[1]))
		return hct_error(HCT_EDOMAIN, "H_d = %.10g outside [0, %.10g) at D = %.10g", hd,
				 aux[1], aux[0]);
	double deta, dht;
	const double eta = eta_aux(k, aux, hd, &deta);
	/* eta >= 1 (F >= 0, eta_0.45 > 1, every scale factor >= 1) and finite
	 * below packing: (1 - H_d)^C is at most eps^-1.19, C(D) >= -1.183. */
	const double ht = hct_fahraeus_ht_excess(aux[2], hd, &dht);
	const double qt = 1 / eta;
	*v = (struct hct_vessel){ht, hd, qt, dht, 1.0, -(deta * qt) * qt};
	return HCT_OK;
}

static int eval(enum kind k, const struct hct_pries_params *p, double D, double hd,
		struct hct_vessel *v)
{
	double aux[HCT_LAW_AUX];
	int st = prepare(k, p, D, aux);
	return st ? st : eval_aux(k, aux, hd, v);
}

static int vitro_domain(const void *p, double D, struct hct_interval *iv)
{
	return domain(VITRO, p, D, iv);
}

static int vitro_eval(const void *p, double D, double hd, struct hct_vessel *v)
{
	return eval(VITRO, p, D, hd, v);
}

static int vitro_prepare(const void *p, double D, double *aux)
{
	return prepare(VITRO, p, D, aux);
}

static int vitro_eval_aux(const void *p, const double *aux, double hd, struct hct_vessel *v)
{
	return eval_aux(VITRO, aux, hd, v);
}

static int vivo1994_domain(const void *p, double D, struct hct_interval *iv)
{
	return domain(VIVO1994, p, D, iv);
}

static int vivo1994_eval(const void *p, double D, double hd, struct hct_vessel *v)
{
	return eval(VIVO1994, p, D, hd, v);
}

static int vivo1994_prepare(const void *p, double D, double *aux)
{
	return prepare(VIVO1994, p, D, aux);
}

static int vivo1994_eval_aux(const void *p, const double *aux, double hd, struct hct_vessel *v)
{
	return eval_aux(VIVO1994, aux, hd, v);
}

static int vivo2005_domain(const void *p, double D, struct hct_interval *iv)
{
	return domain(VIVO2005, p, D, iv);
}

static int vivo2005_eval(const void *p, double D, double hd, struct hct_vessel *v)
{
	return eval(VIVO2005, p, D, hd, v);
}

static int vivo2005_prepare(const void *p, double D, double *aux)
{
	return prepare(VIVO2005, p, D, aux);
}

static int vivo2005_eval_aux(const void *p, const double *aux, double hd, struct hct_vessel *v)
{
	return eval_aux(VIVO2005, aux, hd, v);
}

/* H_d of a tube hematocrit: the Fåhræus relation has a closed-form
 * inverse, the same for every law here. */
static int pries_invert(const void *p, double D, double ht, double *hd)
{
	const struct hct_pries_params *pp = p;
	*hd = hct_fahraeus_hd(pp->fahraeus, D, ht);
	if (!isfinite(*hd))
		return hct_error(HCT_EDOMAIN, "no H_d gives H_t = %.10g at D = %.10g", ht, D);
	return HCT_OK;
}

/* The range of tube diameters of the in vitro data base, which the in
 * vivo laws inherit. */
#define FIT_DMIN 3.3
#define FIT_DMAX 1978.0

static int law_check(const void *p)
{
	return hct_pries_check(p);
}

_Static_assert(sizeof(enum hct_fahraeus) == sizeof(int), "a choice is stored as an int");
_Static_assert(sizeof(struct hct_pries_params) <= HCT_LAW_PARAMS_MAX,
	       "HCT_LAW_PARAMS_MAX holds the parameters");

static const char *const fahraeus_words[] = {"1992", "2005", NULL};
static const char *const fahraeus_docs[] = {"Pries et al. 1992", "Pries & Secomb 2005"};

/* The defaults are those of hct_pries_default(); every Pries law has the
 * Fåhræus relation, the in vivo 1994 law its layer width too. */
#define FAHRAEUS_PARAM                                                                      \
	{.name = "fahraeus", .unit = "", .meta = "1992|2005",                               \
	 .doc = "Fahraeus relation of the Pries laws", .kind = HCT_PARAM_CHOICE, \
	 .def = HCT_FAHRAEUS_1992, .lo = NAN, .hi = NAN, .choices = fahraeus_words,          \
	 .choice_doc = fahraeus_docs, .offset = offsetof(struct hct_pries_params, fahraeus)}

static const struct hct_law_param params_common[] = {FAHRAEUS_PARAM};
static const struct hct_law_param params_vivo1994[] = {
	FAHRAEUS_PARAM,
	{.name = "w", .unit = "um", .meta = "UM", .doc = "layer width of the vivo1994 law, um",
	 .kind = HCT_PARAM_REAL, .def = 1.1, .lo = 0, .hi = NAN,
	 .offset = offsetof(struct hct_pries_params, w)},
};

#define PRIES_PARAMS(table)                                                                 \
	.section = "pries", .params_size = sizeof(struct hct_pries_params),                 \
	.nparam = sizeof table / sizeof table[0], .param = table, .check = law_check

const struct hct_law_type hct_law_vitro = {
	.name = "vitro",
	.var = HCT_VAR_HD,
	.title = "Pries, Neuhaus & Gaehtgens 1992, in vitro",
	PRIES_PARAMS(params_common),
	.fit_dmin = FIT_DMIN,
	.fit_dmax = FIT_DMAX,
	.domain = vitro_domain,
	.eval = vitro_eval,
	.invert = pries_invert,
	.prepare = vitro_prepare,
	.eval_aux = vitro_eval_aux,
};

const struct hct_law_type hct_law_vivo1994 = {
	.name = "vivo1994",
	.var = HCT_VAR_HD,
	.title = "Pries et al. 1994, in vivo",
	PRIES_PARAMS(params_vivo1994),
	.fit_dmin = FIT_DMIN,
	.fit_dmax = FIT_DMAX,
	.domain = vivo1994_domain,
	.eval = vivo1994_eval,
	.invert = pries_invert,
	.prepare = vivo1994_prepare,
	.eval_aux = vivo1994_eval_aux,
};

const struct hct_law_type hct_law_vivo2005 = {
	.name = "vivo2005",
	.var = HCT_VAR_HD,
	.title = "Pries & Secomb 2005, in vivo with endothelial surface layer",
	PRIES_PARAMS(params_common),
	.fit_dmin = FIT_DMIN,
	.fit_dmax = FIT_DMAX,
	.domain = vivo2005_domain,
	.eval = vivo2005_eval,
	.invert = pries_invert,
	.prepare = vivo2005_prepare,
	.eval_aux = vivo2005_eval_aux,
};

const struct hct_law_type *hct_pries_law(const char *name)
{
	static const struct hct_law_type *const all[] = {&hct_law_vitro, &hct_law_vivo1994,
							 &hct_law_vivo2005};
	const struct hct_law_type *t = hct_law_find(name);
	for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
		if (t == all[i])
			return t;
	return NULL;
}
