/* twofluid.h — the two-fluid (core / cell-free layer) model of a vessel.
 *
 * A homogeneous core of hematocrit H and Krieger–Dougherty viscosity
 * eta(H) = (1 - H/H_m)^(-[eta] H_m) flows inside a plasma layer of
 * thickness e = e0 (1 - H_t/H_m), in a tube (3D) or a slit (2D) of
 * diameter / width D = 2 R0.  Cell volume is conserved between the core
 * and the tube average, which fixes H from H_t.  See twofluid.c for the
 * flux formulas.  Farutin et al., Phys. Rev. Fluids 3, 103603 (2018).
 */
#ifndef HCT_TWOFLUID_H
#define HCT_TWOFLUID_H

#include "core/ini.h"
#include "rheo/law.h"

/* The smallest maximal packing, far below any blood but with room to
 * spare: the optimiser's steps scale with H_m and the flux's derivatives
 * with 1/H_m, so that below about 1e-150 (the slit) or near DBL_MIN =
 * 2.2e-308 (the tube, and any subnormal H_m) they leave the range of a
 * double. */
#define HCT_TWOFLUID_HMAX_MIN 1e-100

enum hct_geometry { HCT_GEOM_TUBE, HCT_GEOM_SLIT };

struct hct_twofluid_params {
	enum hct_geometry geometry;
	double e0;        /* cell-free layer thickness at H_t = 0, µm (>= 0) */
	double intrinsic; /* intrinsic viscosity [eta] (> 0) */
	double hmax;      /* maximal packing H_m, in [HCT_TWOFLUID_HMAX_MIN, 1] */
};

struct hct_twofluid_params hct_twofluid_default(void);
int hct_twofluid_check(const struct hct_twofluid_params *p);

/* Read the [twofluid] section of a parameter file into p (keys absent
 * from the file keep p's values). */
int hct_twofluid_conf(struct hct_ini *ini, struct hct_twofluid_params *p);

/* Everything the model says at one (D, H_t).  Fluxes are relative to the
 * plasma-filled vessel; d* are derivatives with respect to H_t. */
struct hct_twofluid_state {
	double ht;
	double h_core;    /* core hematocrit H */
	double e;         /* cell-free layer thickness, µm */
	double eta_core;  /* eta(H) relative to plasma */
	double q_rbc;     /* Q_RBC/Q_0 */
	double q_t;       /* Q_T/Q_0 */
	double h_r;       /* discharge (reservoir) hematocrit */
	double dq_rbc, dq_t, dh_r;
};

/* The admissible H_t interval at D: c = R0 - e > 0 and H < H_m. */
int hct_twofluid_domain(const struct hct_twofluid_params *p, double D,
			struct hct_interval *iv);
int hct_twofluid_eval(const struct hct_twofluid_params *p, double D, double ht,
		      struct hct_twofluid_state *s);

/* The law object: struct hct_law l = {&hct_law_twofluid, &params}. */
extern const struct hct_law_type hct_law_twofluid;

#endif
