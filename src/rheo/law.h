/* law.h — the one interface every rheological law of hct implements.
 *
 * A law describes a straight vessel of diameter D (µm; tube diameter or
 * slit width) filled with blood at a given hematocrit, at fixed pressure
 * gradient.  It answers with the vessel's state, everything relative to
 * the same vessel filled with plasma:
 *
 *     Q_T/Q_0   = 1/eta_app           (eta_app: apparent viscosity)
 *     Q_RBC/Q_0 = H_d Q_T/Q_0 = H_d/eta_app
 *
 * and the tube (H_t) and discharge (H_d = H_r) hematocrits, which differ by
 * the Fåhræus effect.  Each law is parameterised by whichever hematocrit
 * makes it explicit (the two-fluid model by H_t, the Pries laws by H_d);
 * hct_law_at() evaluates it at either, inverting the relation when needed.
 * Derivatives are with respect to the law's own variable, so that optima
 * and inversions can use them whatever the law.
 *
 * A law is a small type object {name, var, domain, eval} and a pointer to
 * its parameter struct: no casting hierarchy, any tool can hold any law.
 */
#ifndef HCT_LAW_H
#define HCT_LAW_H

#include <stdbool.h>
#include <stddef.h>

enum hct_var { HCT_VAR_HT, HCT_VAR_HD };

/* An interval of hematocrit; an open end is not admissible itself. */
struct hct_interval {
	double lo, hi;
	bool lo_open, hi_open;
};

/* The state of a vessel.  d* are derivatives with respect to the law's
 * variable (H_t or H_d, see hct_law_type.var). */
struct hct_vessel {
	double ht, hd;   /* tube and discharge hematocrit */
	double qt;       /* Q_T/Q_0 = 1/eta_app */
	double dht, dhd, dqt;
};

static inline double hct_vessel_qrbc(const struct hct_vessel *v)
{
	return v->hd * v->qt;
}

static inline double hct_vessel_eta(const struct hct_vessel *v)
{
	return 1.0 / v->qt;
}

struct hct_law_type {
	const char *name;
	enum hct_var var;
	/* Diameters the law was fitted on (µm); NAN when it has no such range.
	 * Outside it a law still answers, and tools warn. */
	double fit_dmin, fit_dmax;
	/* The admissible interval of var at diameter D; HCT_EDOMAIN, with the
	 * inequality that fails in the message, when it is empty. */
	int (*domain)(const void *params, double D, struct hct_interval *iv);
	/* The state at var = x, x inside the domain. */
	int (*eval)(const void *params, double D, double x, struct hct_vessel *v);
	/* Optional: the value of var at which the other hematocrit is y (y in
	 * its admissible interval), when the law has it in closed form; NULL
	 * to have hct_law_at() solve for it. */
	int (*invert)(const void *params, double D, double y, double *x);
	/* Optional, for callers that evaluate one vessel many times (the
	 * network solver): prepare() puts what eval needs of D alone into aux
	 * (HCT_LAW_AUX doubles; the domain's errors come from here), and
	 * eval_aux(params, aux, x, v) is then eval(params, D, x, v), bit for
	 * bit.  NULL when the law has no such split. */
	int (*prepare)(const void *params, double D, double *aux);
	int (*eval_aux)(const void *params, const double *aux, double x, struct hct_vessel *v);
};

#define HCT_LAW_AUX 8

struct hct_law {
	const struct hct_law_type *type;
	const void *params;
};

/* The admissible interval of var, and of H_t, at D. */
int hct_law_domain(const struct hct_law *law, double D, struct hct_interval *var_iv,
		   struct hct_interval *ht_iv);

/* The admissible interval of H_t (which == HCT_VAR_HT) or H_d at D. */
int hct_law_interval(const struct hct_law *law, double D, enum hct_var which,
		     struct hct_interval *iv);

/* The largest value of var the solvers use: hi itself, or just below an
 * open upper end. */
double hct_interval_top(const struct hct_interval *iv);
double hct_interval_bottom(const struct hct_interval *iv);

/* The state at H_t = x (which == HCT_VAR_HT) or H_d = x (HCT_VAR_HD).
 * HCT_EDOMAIN when x is not admissible at D (message: the interval).
 * Inversions are solved to relative tolerance tol. */
int hct_law_at(const struct hct_law *law, double D, enum hct_var which, double x,
	       double tol, struct hct_vessel *v);

/* The optimal hematocrit at D: the maximum of Q_RBC/Q_0 over the
 * admissible H_t, located to relative tolerance tol. */
struct hct_optimum {
	double ho;             /* H_t of the maximum */
	double q_opt;          /* Q_RBC/Q_0 there */
	double hr_opt;         /* H_d there */
	double ht_min, ht_max; /* the admissible H_t interval searched */
	bool ht_max_open;
	int edge;              /* -1 / +1: the maximum is on the lower / upper end */
	int neval;             /* law evaluations */
};

int hct_law_optimum(const struct hct_law *law, double D, double tol, int maxeval,
		    struct hct_optimum *o);

/* The diameters in [d[0], d[n-1]] where the tube hematocrit of reservoir
 * hematocrit hr equals the optimal hematocrit: sign changes of
 * H_t(hr; D) - H_o(D) on the grid d[] (increasing), each refined to
 * relative tolerance tol.  Up to max roots go to dstar; *count gets how
 * many there are (it may exceed max).  Grid points where the law is not
 * admissible are skipped and counted in *skipped. */
int hct_law_crossings(const struct hct_law *law, const double *d, size_t n, double hr,
		      double tol, int maxeval, double *dstar, size_t max, size_t *count,
		      size_t *skipped);

#endif
