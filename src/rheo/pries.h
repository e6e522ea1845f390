/* pries.h — the empirical laws of Pries and co-workers for blood in
 * glass tubes and in microvessels, and the Fåhræus relation between tube
 * and discharge hematocrit, as three laws behind the law interface.
 *
 * D is the vessel (tube) diameter in µm, H_d the discharge hematocrit,
 * viscosities are relative to plasma.  The in vitro law (Pries, Neuhaus &
 * Gaehtgens, Am J Physiol 263:H1770, 1992):
 *
 *   eta_0.45(D) = 220 e^(-1.3 D) + 3.2 - 2.44 e^(-0.06 D^0.645)
 *   C(D)        = (0.8 + e^(-0.075 D)) (-1 + s) + s,  s = 1/(1 + 1e-11 D^12)
 *   F(D, H_d)   = [(1 - H_d)^C - 1] / [(1 - 0.45)^C - 1]
 *   eta_vitro   = 1 + (eta_0.45 - 1) F
 *
 * the in vivo law (Pries et al., Circ Res 75:904, 1994), W = 1.1 µm:
 *
 *   eta*_0.45   = 6 e^(-0.085 D) + 3.2 - 2.44 e^(-0.06 D^0.645)
 *   eta_vivo    = [1 + (eta*_0.45 - 1) F (D/(D - W))^2] (D/(D - W))^2
 *
 * the in vivo law with an endothelial surface layer (Pries & Secomb,
 * Am J Physiol 289:H2657, 2005): the in vitro law at the physical
 * diameter D_ph = D - 2 W_ph, scaled by (D/D_eff)^4, D_eff = D - 2 W_eff
 * (widths in pries.c), and the Fåhræus relation (Pries et al. 1992;
 * constants 0.415 and 0.011 instead of 0.35 and 0.01 in Pries & Secomb
 * 2005):
 *
 *   H_t/H_d = H_d + (1 - H_d) x,  x = 1 + 1.7 e^(-0.35 D) - 0.6 e^(-0.01 D)
 *
 * Admissible region: every law takes H_d in [0, 1) (open at packing;
 * where x > 2, below D = 0.175 µm, in [0, 1/(x - 1)): there H_t reaches 1).
 * As H_d -> 1, eta -> infinity like (1 - H_d)^C where C < 0 (D above
 * about 8 µm), so Q_RBC/Q_0 -> 0; where C > 0 eta stays finite and the
 * red-cell flux is largest at the upper end.  The in vivo 1994 law needs
 * D > W.  The laws were fitted on tubes of 3.3-1978 µm: outside, they
 * answer (extrapolated) and the tools warn.
 */
#ifndef HCT_PRIES_H
#define HCT_PRIES_H

#include "rheo/law.h"

enum hct_fahraeus { HCT_FAHRAEUS_1992, HCT_FAHRAEUS_2005 };

struct hct_pries_params {
	enum hct_fahraeus fahraeus; /* constants of the Fåhræus relation */
	double w;                   /* µm, in vivo 1994 layer width, default 1.1 */
};

struct hct_pries_params hct_pries_default(void);
int hct_pries_check(const struct hct_pries_params *p);

/* The law objects: struct hct_law l = {&hct_law_vitro, &params}.  Their
 * variable is H_d; derivatives are with respect to H_d. */
extern const struct hct_law_type hct_law_vitro, hct_law_vivo1994, hct_law_vivo2005;

/* A Pries law by name ("vitro", "vivo1994", "vivo2005"); NULL if none. */
const struct hct_law_type *hct_pries_law(const char *name);

/* ---- the formulas, one function each ------------------------------------
 * D > 0 in µm, H_d in [0, 1).  They return NAN outside that and never
 * fail otherwise; a derivative pointer may be NULL. */

/* Fåhræus: x - 1 = 1.7 e^(-a D) - 0.6 e^(-b D), computed without the 1. */
double hct_fahraeus_excess(enum hct_fahraeus f, double D);
/* H_t(H_d), and dH_t/dH_d in *dht; here and in the inverse H = 1, the
 * supremum, is accepted too. */
double hct_fahraeus_ht(enum hct_fahraeus f, double D, double hd, double *dht);
/* The same from the excess y = x - 1 of the vessel (no checks). */
double hct_fahraeus_ht_excess(double y, double hd, double *dht);
/* H_d(H_t), H_t in [0, 1]: the inverse, in a form stable for every D. */
double hct_fahraeus_hd(enum hct_fahraeus f, double D, double ht);
/* The supremum of admissible H_d: 1, or 1/(x - 1) where x > 2. */
double hct_fahraeus_hdmax(enum hct_fahraeus f, double D);

double hct_pries_eta45_vitro(double D);     /* eta_0.45(D), 1992 */
double hct_pries_eta45_vivo(double D);      /* eta*_0.45(D), 1994 */
double hct_pries_c(double D);               /* the exponent C(D) */
/* F(D, H_d) = [(1 - H_d)^C - 1]/[(1 - 0.45)^C - 1] (and dF/dH_d). */
double hct_pries_shape(double D, double hd, double *dF);

/* Apparent viscosities relative to plasma, and d eta/dH_d. */
double hct_pries_eta_vitro(double D, double hd, double *deta);
double hct_pries_eta_vivo1994(double D, double hd, double w, double *deta);
double hct_pries_eta_vivo2005(double D, double hd, double *deta);

/* Endothelial surface layer widths of the 2005 law, µm. */
double hct_pries_w_as(double D);
double hct_pries_w_peak(double D);
double hct_pries_w_ph(double D);
double hct_pries_w_eff(double D, double hd);

#endif
