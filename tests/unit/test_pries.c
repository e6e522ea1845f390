/* test_pries.c — the Pries laws and the Fåhræus relation (rheo/pries.h).
 *
 * Reference numbers come from the formula text of Pries, Neuhaus &
 * Gaehtgens (1992), Pries et al. (1994) and Pries & Secomb (2005),
 * evaluated independently of the C code in 40-digit arithmetic with
 * python3/mpmath, written straight from the published equations:
 *
 *   eta45(D) = 220*exp(-1.3*D) + 3.2 - 2.44*exp(-0.06*D**0.645)
 *   s = 1/(1 + 1e-11*D**12); C = (0.8 + exp(-0.075*D))*(-1 + s) + s
 *   vitro(D, H) = 1 + (eta45 - 1)*((1-H)**C - 1)/((1-0.45)**C - 1)
 *   vivo94 = (1 + (eta45v - 1)*F*(D/(D-1.1))**2)*(D/(D-1.1))**2
 *   vivo05 = vitro(D - 2 W_ph, H)*(D/(D - 2 W_eff))**4
 *   H_t = H*(H + (1-H)*(1 + 1.7*exp(-a*D) - 0.6*exp(-b*D)))
 *
 * with derivatives by mpmath.diff and optima by mpmath.findroot on
 * eta - H deta/dH = 0 (the zero of d(H/eta)/dH).  The inputs are
 * "high-entropy" (7.3, 23.85, 151.2, 0.2385 ...).  The laws' prepared
 * form (prepare + eval_aux) must give the formulas' results bit for bit.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "core/status.h"
#include "rheo/pries.h"
#include "../testutil.h"

/* {D, eta45_vitro, eta45_vivo, C} (mpmath, 40 digits). */
static const double ref_d[][4] = {
	{7.3, 1.2511677657473528, 4.4605880586710912, 0.55680076708230003},
	{23.85, 1.6660026149027189, 2.4561857602929752, -0.96716319299721054},
	{151.2, 2.6702949374043574, 2.6703106626909419, -0.8000118877749609},
	{1e4, 3.1999999996976288, 3.1999999996976288, -0.8},
};

/* {D, H_d, vitro, d vitro/dH_d, vivo1994, d/dH_d, vivo2005, d/dH_d}. */
static const double ref_eta[][8] = {
	{7.3, 0.2385, 1.1248662663473563, 0.55732019790173282, 4.6927195246896724,
	 14.757590922892302, 3.9477180165761647, 6.6369801342767343},
	{23.85, 0.2385, 1.2565035246253535, 1.4063030753198765, 1.7764675703055256,
	 3.7140496191914245, 2.0560388981679762, 2.8804521524150264},
	{151.2, 0.2385, 1.6633236743506822, 3.5580987542829975, 1.6977000309417175,
	 3.6635867705012988, 1.8062311127430788, 3.8502376635518191},
	{23.85, 0.6173, 2.3032588145159966, 5.4436451014200185, 4.5409506707358214,
	 14.376679089138393, 4.2127790048570233, 11.276292635530639},
	{4.137, 0.7391, 2.832268889462653, 2.4803449569424907, 26.295574532268007,
	 33.08444449569808, 11.256826170009137, 19.197377210764141},
	{1e4, 0.45, 3.1999999996976288, 8.4178419138584077, 3.2011883022613957,
	 8.4215467830835031, 3.2066001447934239, 8.4352040944900833},
};

/* {D, H_d, H_t 1992, H_t 2005, W_as, W_peak, W_ph, W_eff}. */
static const double ref_ht[][8] = {
	{7.3, 0.2385, 0.16118828355847007, 0.15286250728141368, 0.12429268292682927,
	 0.6654320987654321, 0.52355194218608853, 0.97699733724781692},
	{23.85, 0.2385, 0.15272514532834831, 0.15469075370655878, 0.46845863082738345,
	 0.73698346676753038, 0.91064871088790168, 1.4128513546472999},
	{151.2, 0.2385, 0.21447539340473344, 0.21784662839528319, 1.5701298701298701,
	 0.016152348527996965, 1.5798212792466683, 1.5908279741041013},
	{23.85, 0.6173, 0.50572768634795987, 0.50828446683252368, 0.46845863082738345,
	 0.73698346676753038, 0.91064871088790168, 1.7422711725569177},
	{4.137, 0.7391, 0.70514307735607451, 0.68743350269270798, 0.0454634224911161,
	 0.23588888888888889, 0.18699675582444943, 0.48707997515778277},
	{1e4, 0.45, 0.45, 0.45, 2.5748633013709486, 7.759806218374037e-131,
	 2.5748633013709486, 2.5748633013709486},
	{2.1, 0.3117, 0.36053599791394002, 0.33848597560573253, 0, 0, 0, 0},
	{1.5, 0.4829, 0.58642301246783196, 0.56331605898476909, 0, 0, 0, 0},
};

#define N(a) (sizeof(a) / sizeof((a)[0]))

/* Where C(D) switches between its two forms (pries.c) and its sign is
 * near: both branches of the prepared law. */
#define C_SWITCH_D 8.2540418526

static void test_diameter_functions(void **state)
{
	(void)state;
	for (size_t i = 0; i < N(ref_d); i++) {
		near_rel(hct_pries_eta45_vitro(ref_d[i][0]), ref_d[i][1], 1e-14, "eta45 vitro");
		near_rel(hct_pries_eta45_vivo(ref_d[i][0]), ref_d[i][2], 1e-14, "eta45 vivo");
		near_rel(hct_pries_c(ref_d[i][0]), ref_d[i][3], 1e-14, "C(D)");
	}
}

static void test_viscosity_values(void **state)
{
	(void)state;
	for (size_t i = 0; i < N(ref_eta); i++) {
		const double *r = ref_eta[i];
		double d;
		near_rel(hct_pries_eta_vitro(r[0], r[1], &d), r[2], 1e-13, "eta vitro");
		near_rel(d, r[3], 1e-12, "d eta vitro");
		near_rel(hct_pries_eta_vivo1994(r[0], r[1], 1.1, &d), r[4], 1e-13, "eta vivo1994");
		near_rel(d, r[5], 1e-12, "d eta vivo1994");
		near_rel(hct_pries_eta_vivo2005(r[0], r[1], &d), r[6], 1e-13, "eta vivo2005");
		near_rel(d, r[7], 1e-12, "d eta vivo2005");
	}
}

static void test_fahraeus_and_widths(void **state)
{
	(void)state;
	for (size_t i = 0; i < N(ref_ht); i++) {
		const double *r = ref_ht[i];
		near_rel(hct_fahraeus_ht(HCT_FAHRAEUS_1992, r[0], r[1], NULL), r[2], 1e-14, "H_t 1992");
		near_rel(hct_fahraeus_ht(HCT_FAHRAEUS_2005, r[0], r[1], NULL), r[3], 1e-14, "H_t 2005");
		near_abs(hct_pries_w_as(r[0]), r[4], 1e-14 * fmax(r[4], 1e-300), "W_as");
		near_abs(hct_pries_w_peak(r[0]), r[5], 1e-14 * fmax(r[5], 1e-300), "W_peak");
		near_abs(hct_pries_w_ph(r[0]), r[6], 1e-14 * fmax(r[6], 1e-300), "W_ph");
		near_abs(hct_pries_w_eff(r[0], r[1]), r[7], 1e-14 * fmax(r[7], 1e-300), "W_eff");
	}
}

/* Derivatives of the law objects against central differences. */
static void test_law_derivatives(void **state)
{
	const struct hct_law_type *laws[] = {&hct_law_vitro, &hct_law_vivo1994, &hct_law_vivo2005};
	static const double Ds[] = {3.71, 7.3, 8.0519, 10.5, 23.85, 151.2, 1978.0};
	static const double hs[] = {0.0137, 0.2385, 0.6173, 0.9917};
	struct hct_pries_params p = hct_pries_default();
	(void)state;
	for (size_t f = 0; f < 2; f++) {
		p.fahraeus = f ? HCT_FAHRAEUS_2005 : HCT_FAHRAEUS_1992;
		for (size_t l = 0; l < N(laws); l++)
			for (size_t i = 0; i < N(Ds); i++)
				for (size_t j = 0; j < N(hs); j++) {
					struct hct_vessel v, a, b;
					double h = 1e-6 * (1 - hs[j]);
					assert_int_equal(laws[l]->eval(&p, Ds[i], hs[j], &v), HCT_OK);
					assert_int_equal(laws[l]->eval(&p, Ds[i], hs[j] - h, &a), HCT_OK);
					assert_int_equal(laws[l]->eval(&p, Ds[i], hs[j] + h, &b), HCT_OK);
					near_rel(v.dht, (b.ht - a.ht) / (2 * h), 1e-7, "dH_t/dH_d");
					near_rel(v.dqt, (b.qt - a.qt) / (2 * h), 1e-6, "dQ_T/dH_d");
					assert_true(v.dhd == 1.0 && v.hd == hs[j]);
				}
	}
}

/* Q_RBC/Q_0 = H_d/eta_app along two routes: the law evaluated at a tube
 * hematocrit (Brent inversion inside hct_law_at) and the plain formulas
 * with the closed-form inverse. */
static void test_flux_identity(void **state)
{
	struct hct_pries_params p = hct_pries_default();
	struct hct_law law = {&hct_law_vitro, &p};
	static const double Ds[] = {4.137, 23.85, 151.2, 1e4};
	static const double hts[] = {0.0731, 0.2385, 0.5119, 0.9413};
	(void)state;
	for (size_t i = 0; i < N(Ds); i++)
		for (size_t j = 0; j < N(hts); j++) {
			struct hct_vessel v;
			assert_int_equal(hct_law_at(&law, Ds[i], HCT_VAR_HT, hts[j], 1e-14, &v), HCT_OK);
			double hd = hct_fahraeus_hd(p.fahraeus, Ds[i], hts[j]);
			near_rel(v.hd, hd, 1e-13, "H_d by Brent vs closed form");
			near_rel(hct_vessel_qrbc(&v), hd / hct_pries_eta_vitro(Ds[i], hd, NULL), 1e-12,
				 "Q_rbc = H_d / eta_app");
			near_rel(v.ht, hts[j], 1e-13, "H_t");
		}
}

/* The optimum: interior at 20 and 151.2 µm, within 4.2e-9 of packing at
 * 6 µm, on the bound (C > 0, flux increasing to H_d = 1) at 3 µm. */
static void test_optimum(void **state)
{
	struct hct_pries_params p = hct_pries_default();
	struct hct_law vitro = {&hct_law_vitro, &p}, v94 = {&hct_law_vivo1994, &p},
		       v05 = {&hct_law_vivo2005, &p};
	struct hct_optimum o;
	(void)state;
	/* {law, D, hd*, Ho, Q} from mpmath. */
	const struct {
		const struct hct_law *law;
		double D, hd, ho, q;
	} ref[] = {
		{&vitro, 20, 0.53917812394665206, 0.4175076957551986, 0.29263979660790633},
		{&vitro, 151.2, 0.42619946392562518, 0.39384964586253299, 0.16886685565575656},
		{&v94, 20, 0.39568696550507696, 0.2785933026801583, 0.14095252533368592},
		{&v94, 151.2, 0.42435498603866849, 0.39204163114660425, 0.1649547343548292},
		{&v05, 20, 0.48692083176298291, 0.36458253698214118, 0.14116998983157181},
		{&v05, 151.2, 0.42689856755320715, 0.39453516425481644, 0.15568832960492697},
		{&vitro, 6, 0.99999999581352321, 0.99999999431944168, 0.61267911794511949},
	};
	for (size_t i = 0; i < N(ref); i++) {
		assert_int_equal(hct_law_optimum(ref[i].law, ref[i].D, 1e-13, 500, &o), HCT_OK);
		assert_int_equal(o.edge, 0);
		near_rel(o.hr_opt, ref[i].hd, 1e-11, "H_d of the optimum");
		near_rel(o.ho, ref[i].ho, 1e-11, "H_o");
		near_rel(o.q_opt, ref[i].q, 1e-14, "Q_opt");
	}
	assert_int_equal(hct_law_optimum(&vitro, 3.0, 1e-10, 500, &o), HCT_OK);
	assert_int_equal(o.edge, +1);
	assert_true(o.ht_max > 1 - 1e-14 && o.ht_max <= 1 && o.ht_max_open);
	assert_true(o.ho > 1 - 1e-14);
}

/* A broken law whose H_t is NaN at the top of its interval: hct_law_at
 * names that, never printing the NaN. */
static int nan_domain(const void *p, double D, struct hct_interval *iv)
{
	(void)p;
	(void)D;
	*iv = (struct hct_interval){0, 1, false, true};
	return HCT_OK;
}

static int nan_eval(const void *p, double D, double x, struct hct_vessel *v)
{
	(void)p;
	(void)D;
	*v = (struct hct_vessel){x < 0.5 ? x : NAN, x, 1, 1, 1, 0};
	return HCT_OK;
}

static void test_nonfinite_law(void **state)
{
	static const struct hct_law_type broken = {
		.name = "broken", .var = HCT_VAR_HD, .fit_dmin = NAN, .fit_dmax = NAN,
		.domain = nan_domain, .eval = nan_eval,
	};
	struct hct_law law = {&broken, NULL};
	struct hct_vessel v;
	(void)state;
	assert_int_equal(hct_law_at(&law, 23.85, HCT_VAR_HT, 0.3, 1e-12, &v), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "the law gives H_t = not a number at the upper end of "
			    "its interval at D = 23.85");
}

/* Where the formulas break, the domain says so with the inequality. */
static void test_domains(void **state)
{
	struct hct_pries_params p = hct_pries_default();
	struct hct_law v94 = {&hct_law_vivo1994, &p}, vitro = {&hct_law_vitro, &p};
	struct hct_interval iv, hv;
	struct hct_vessel v;
	(void)state;
	assert_int_equal(hct_law_domain(&v94, 1.1, &iv, NULL), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "D = 1.1 <= W = 1.1 um"));
	assert_int_equal(hct_law_domain(&v94, 0.7, &iv, NULL), HCT_EDOMAIN);
	assert_int_equal(hct_law_domain(&v94, 1.1000001, &iv, NULL), HCT_OK);
	assert_true(isnan(hct_pries_eta_vivo1994(1.1, 0.3, 1.1, NULL)));
	p.w = 0; /* no layer: the factor is 1 */
	assert_int_equal(hct_law_at(&v94, 0.7, HCT_VAR_HD, 0.2385, 1e-12, &v), HCT_OK);
	p = hct_pries_default();

	/* Below D = 0.175 um, x > 2: H_t reaches 1 at H_d = 1/(x - 1). */
	double y = hct_fahraeus_excess(HCT_FAHRAEUS_1992, 0.1);
	assert_true(y > 1);
	assert_int_equal(hct_law_domain(&vitro, 0.1, &iv, &hv), HCT_OK);
	near_rel(iv.hi, 1 / y, 1e-15, "H_d supremum");
	assert_true(iv.hi_open && hv.hi_open);
	near_abs(hv.hi, 1, 1e-14, "H_t supremum");
	assert_int_equal(hct_law_at(&vitro, 0.1, HCT_VAR_HT, 0.9413, 1e-13, &v), HCT_OK);
	near_rel(v.hd, hct_fahraeus_hd(HCT_FAHRAEUS_1992, 0.1, 0.9413), 1e-12, "H_d at D = 0.1");
	assert_int_equal(hct_law_at(&vitro, 0.1, HCT_VAR_HD, 0.97, 1e-13, &v), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "outside the admissible interval"));

	/* Bad diameters and parameters. */
	assert_int_equal(hct_law_domain(&vitro, 0, &iv, NULL), HCT_EINVAL);
	assert_int_equal(hct_law_domain(&vitro, -2.385, &iv, NULL), HCT_EINVAL);
	assert_int_equal(hct_law_domain(&vitro, INFINITY, &iv, NULL), HCT_EINVAL);
	assert_int_equal(hct_law_domain(&vitro, NAN, &iv, NULL), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "diameter is not a number");
	/* What an optimiser gone astray would pass: named, not printed. */
	assert_int_equal(vitro.type->eval(vitro.params, 23.85, NAN, &v), HCT_EDOMAIN);
	assert_string_equal(hct_errmsg(), "H_d is not a number at D = 23.85");
	p.w = -1;
	assert_int_equal(hct_pries_check(&p), HCT_EINVAL);
	assert_int_equal(hct_law_domain(&v94, 23.85, &iv, NULL), HCT_EINVAL);
	p.w = NAN;
	assert_int_equal(hct_pries_check(&p), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "layer width W is not a number");
	p = hct_pries_default();
	p.fahraeus = (enum hct_fahraeus)7;
	assert_int_equal(hct_pries_check(&p), HCT_EINVAL);
	assert_int_equal(hct_law_domain(&vitro, 23.85, &iv, NULL), HCT_EINVAL);
	p = hct_pries_default();
	assert_int_equal(hct_law_at(&vitro, 23.85, HCT_VAR_HD, -0.1, 1e-12, &v), HCT_EDOMAIN);
	assert_int_equal(hct_law_at(&vitro, 23.85, HCT_VAR_HD, NAN, 1e-12, &v), HCT_EINVAL);
	assert_string_equal(hct_errmsg(), "H_d is not a number");
	assert_int_equal(hct_law_at(&vitro, 23.85, HCT_VAR_HT, 1.0, 1e-12, &v), HCT_EDOMAIN);
}

/* prepare() once per vessel, then eval_aux(): the formula functions'
 * results bit for bit (so the network solver's iterates do not depend on
 * the split), and eval's errors. */
static void test_prepared(void **state)
{
	const struct hct_law_type *types[] = {&hct_law_vitro, &hct_law_vivo1994,
					      &hct_law_vivo2005};
	const double ds[] = {1.5, 4.137, 7.3, 8.05, C_SWITCH_D, 8.26, 23.85, 151.2, 1e4};
	const double hs[] = {0, 0.2385, 0.6173, 0.7391};
	double aux[HCT_LAW_AUX];
	(void)state;
	for (int f = 0; f < 2; f++) {
		struct hct_pries_params p = hct_pries_default();
		p.fahraeus = f ? HCT_FAHRAEUS_2005 : HCT_FAHRAEUS_1992;
		for (size_t l = 0; l < N(types); l++)
			for (size_t i = 0; i < N(ds); i++) {
				const double D = ds[i];
				assert_ok(types[l]->prepare(&p, D, aux));
				double top = hct_fahraeus_hdmax(p.fahraeus, D);
				for (size_t j = 0; j <= N(hs); j++) {
					double h = j < N(hs) ? hs[j] : nextafter(top, 0), eta, deta, dht;
					struct hct_vessel v, w;
					if (!(h < top))
						continue;
					assert_ok(types[l]->eval_aux(&p, aux, h, &v));
					assert_ok(types[l]->eval(&p, D, h, &w));
					assert_memory_equal(&v, &w, sizeof v);
					eta = l == 0 ? hct_pries_eta_vitro(D, h, &deta)
					      : l == 1 ? hct_pries_eta_vivo1994(D, h, p.w, &deta)
						       : hct_pries_eta_vivo2005(D, h, &deta);
					double ht = hct_fahraeus_ht(p.fahraeus, D, h, &dht);
					assert_true(v.qt == 1 / eta);
					assert_true(v.dqt == -(deta * v.qt) * v.qt);
					assert_true(v.ht == ht && v.dht == dht && v.hd == h);
				}
				struct hct_vessel v;
				assert_int_equal(types[l]->eval_aux(&p, aux, top, &v), HCT_EDOMAIN);
				assert_non_null(strstr(hct_errmsg(), "outside [0, "));
				assert_int_equal(types[l]->eval_aux(&p, aux, -0.1, &v), HCT_EDOMAIN);
				assert_int_equal(types[l]->eval_aux(&p, aux, NAN, &v), HCT_EDOMAIN);
			}
	}
	struct hct_pries_params p = hct_pries_default();
	assert_int_equal(hct_law_vivo1994.prepare(&p, 1.1, aux), HCT_EDOMAIN);
	assert_non_null(strstr(hct_errmsg(), "D = 1.1 <= W = 1.1 um"));
	assert_int_equal(hct_law_vitro.prepare(&p, 0, aux), HCT_EINVAL);
	p.w = -1;
	assert_int_equal(hct_law_vivo1994.prepare(&p, 23.85, aux), HCT_EINVAL);
}

/* The plain formulas answer NAN outside their domain and never fail. */
static void test_formula_domains(void **state)
{
	double d = 0;
	(void)state;
	assert_true(isnan(hct_pries_eta_vitro(-1, 0.3, &d)) && isnan(d));
	assert_true(isnan(hct_pries_eta_vitro(23.85, 1.0, NULL)));
	assert_true(isnan(hct_pries_eta_vitro(23.85, -0.1, NULL)));
	assert_true(isnan(hct_pries_eta_vivo2005(23.85, NAN, NULL)));
	assert_true(isnan(hct_pries_c(0)) && isnan(hct_pries_eta45_vivo(NAN)));
	assert_true(isnan(hct_fahraeus_ht(HCT_FAHRAEUS_1992, 23.85, 1.5, &d)) && isnan(d));
	assert_true(hct_fahraeus_ht(HCT_FAHRAEUS_1992, 23.85, 1.0, &d) == 1.0);
	assert_true(isnan(hct_fahraeus_hd(HCT_FAHRAEUS_1992, 23.85, 1.01)));
	assert_true(hct_fahraeus_hd(HCT_FAHRAEUS_1992, 23.85, 1.0) == 1.0);
	assert_true(isnan(hct_fahraeus_hd(HCT_FAHRAEUS_1992, -3, 0.2)));
	assert_true(isnan(hct_pries_w_eff(23.85, 1.5)));
	assert_true(hct_pries_law("vivo2005") == &hct_law_vivo2005);
	assert_true(hct_pries_law("vitro") == &hct_law_vitro);
	assert_true(hct_pries_law("vivo1994") == &hct_law_vivo1994);
	assert_null(hct_pries_law("vivo"));
}

/* The crossing of H_t(H_r = 0.45; D) with H_o(D), in vitro (mpmath:
 * D* = 90.344569927803295 um, H_o = 0.38983208366712643). */
static void test_crossing(void **state)
{
	struct hct_pries_params p = hct_pries_default();
	struct hct_law law = {&hct_law_vitro, &p};
	double grid[40], dstar[4];
	size_t count, skipped;
	(void)state;
	for (int i = 0; i < 40; i++)
		grid[i] = 4 * pow(1000 / 4.0, i / 39.0);
	assert_int_equal(hct_law_crossings(&law, grid, 40, 0.45, 1e-12, 500, dstar, 4, &count,
					   &skipped), HCT_OK);
	assert_int_equal(count, 1);
	assert_int_equal(skipped, 0);
	near_rel(dstar[0], 90.344569927803295, 1e-10, "D*");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_diameter_functions),
		cmocka_unit_test(test_viscosity_values),
		cmocka_unit_test(test_fahraeus_and_widths),
		cmocka_unit_test(test_law_derivatives),
		cmocka_unit_test(test_flux_identity),
		cmocka_unit_test(test_optimum),
		cmocka_unit_test(test_domains),
		cmocka_unit_test(test_nonfinite_law),
		cmocka_unit_test(test_formula_domains),
		cmocka_unit_test(test_crossing),
		cmocka_unit_test(test_prepared),
	};
	gsl_set_error_handler_off();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
