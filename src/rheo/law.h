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
 * The type describes its parameters as data (struct hct_law_param: name,
 * unit, default, bounds or choices, where in the struct), so that the
 * command-line options, the sections of parameter files, the comment
 * lines of a table and a fitter all iterate over the same table, and a new
 * law is one type object with its table (hct_law_find() knows it by name).
 */
#ifndef HCT_LAW_H
#define HCT_LAW_H

#include <stdbool.h>
#include <stddef.h>

struct hct_ini;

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

/* A parameter of a law, stored in the law's parameter struct at offset:
 * a double (HCT_PARAM_REAL), or an enum (an int: HCT_PARAM_CHOICE) whose
 * value is the index of its word in choices.  Values are exchanged as
 * doubles either way (a choice: 0, 1, ...). */
enum hct_param_kind { HCT_PARAM_REAL, HCT_PARAM_CHOICE };

struct hct_law_param {
	const char *name;      /* option --NAME, key NAME of the law's section */
	const char *unit;      /* "um", or "" when dimensionless */
	const char *meta;      /* --help's placeholder of a value: "UM" */
	const char *doc;       /* --help's description, a few words */
	enum hct_param_kind kind;
	double def;            /* the default; a choice's index */
	double lo, hi;         /* bounds of a real (NAN: none) */
	bool lo_open, hi_open;
	const char *const *choices;     /* a choice's words, NULL-terminated */
	const char *const *choice_doc;  /* optional: what each word stands for */
	size_t offset;         /* offsetof(params struct, member) */
};

struct hct_law_type {
	const char *name;
	enum hct_var var;
	/* One line: the law and its reference. */
	const char *title;
	/* Its parameters: the section of a parameter file they are read
	 * from, the size of the struct and the table (nparam may be 0). */
	const char *section;
	size_t params_size;
	size_t nparam;
	const struct hct_law_param *param;
	/* Optional: the checks the bounds of the table cannot express (NULL
	 * when the bounds are all). */
	int (*check)(const void *params);
	/* Diameters the law was fitted on (µm); NAN when it has no such range.
	 * Outside it a law still answers, and tools warn. */
	double fit_dmin, fit_dmax;
	/* The admissible interval of var at diameter D; HCT_EDOMAIN, with the
	 * inequality that fails in the message, when it is empty. */
	int (*domain)(const void *params, double D, struct hct_interval *iv);
	/* The state at var = x, x inside the domain. */
	int (*eval)(const void *params, double D, double x, struct hct_vessel *v);
	/* Optional: the interval of H_t (which == HCT_VAR_HT) or H_d that
	 * contains every diameter's admissible interval, from the parameters
	 * alone (the two-fluid model: [0, H_m)); NULL: [0, 1]. */
	void (*limits)(const void *params, enum hct_var which, struct hct_interval *iv);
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

/* The largest parameter struct of any law (bytes): callers that hold the
 * parameters of a law they know only by name reserve this much, aligned
 * as union hct_law_params. */
#define HCT_LAW_PARAMS_MAX 64
union hct_law_params {
	double d[HCT_LAW_PARAMS_MAX / sizeof(double)];
	long long ll;
	void *p;
};

struct hct_law {
	const struct hct_law_type *type;
	const void *params;
};

/* ---- the laws and their parameters ------------------------------------ */

/* The laws of hct by name ("vitro", "vivo1994", "vivo2005", "twofluid");
 * NULL when there is none of that name. */
const struct hct_law_type *hct_law_find(const char *name);
/* The i-th of them (from 0); NULL past the last. */
const struct hct_law_type *hct_law_nth(size_t i);

/* The index of parameter name in t's table, or -1. */
int hct_law_param_index(const struct hct_law_type *t, const char *name);

/* Every parameter of t at its default (params: t->params_size bytes). */
void hct_law_params_default(const struct hct_law_type *t, void *params);

/* Get and set parameter i (an index of t->param) as a double.  set checks
 * the value against the table's bounds (a choice: an index of choices)
 * and leaves params unchanged when it fails: HCT_EINVAL, the message
 * naming the parameter; HCT_EINVAL too for an index past the table. */
int hct_law_param_get(const struct hct_law_type *t, const void *params, size_t i, double *v);
int hct_law_param_set(const struct hct_law_type *t, void *params, size_t i, double v);
/* The same by name: HCT_EINVAL when t has no such parameter. */
int hct_law_param_get_name(const struct hct_law_type *t, const void *params,
			   const char *name, double *v);
int hct_law_param_set_name(const struct hct_law_type *t, void *params, const char *name,
			   double v);

/* Set parameter i from text: a number parsed strictly, or a word of the
 * choices.  what names the value in the message ("--e0", "e0"):
 * "--geometry: 'cone' is not tube or slit". */
int hct_law_param_parse(const struct hct_law_type *t, void *params, size_t i, const char *text,
			const char *what);

/* Read t's parameters from the section t->section of a parameter file
 * (keys absent from the file keep their values) and check them; errors
 * name the file, line and key. */
int hct_law_params_conf(const struct hct_law_type *t, struct hct_ini *ini, void *params);

/* Every parameter within its bounds, and t->check. */
int hct_law_params_check(const struct hct_law_type *t, const void *params);

/* "geometry = tube, e0 = 2 um, ..." (a choice with its choice_doc in
 * parentheses): the parameters in force, for a table's comment.  Returns
 * what snprintf returns; "" for a law without parameters. */
int hct_law_params_describe(const struct hct_law_type *t, const void *params, char *buf,
			    size_t n);

/* ---- the diameters a law was fitted on ----------------------------------
 * Outside them a law still answers (extrapolated); tools warn once per
 * table, naming how many diameters and their range. */
bool hct_law_fitted(const struct hct_law_type *t, double D);

struct hct_fitrange {
	size_t n;          /* diameters outside the fitted range */
	double dmin, dmax; /* their least and largest */
};

/* Count D into fr when it is outside t's fitted range. */
void hct_fitrange_add(struct hct_fitrange *fr, const struct hct_law_type *t, double D);
/* "N diameters in [a, b] are outside the range 3.3-1978 um the vitro law
 * was fitted on: extrapolated" ("what" replaces "diameters": "segments");
 * false, and buf empty, when fr counted none. */
bool hct_fitrange_message(const struct hct_fitrange *fr, const struct hct_law_type *t,
			  const char *what, char *buf, size_t n);

/* The admissible interval of var, and of H_t, at D. */
int hct_law_domain(const struct hct_law *law, double D, struct hct_interval *var_iv,
		   struct hct_interval *ht_iv);

/* The admissible interval of H_t (which == HCT_VAR_HT) or H_d at D. */
int hct_law_interval(const struct hct_law *law, double D, enum hct_var which,
		     struct hct_interval *iv);

/* The hematocrits (which: H_t or H_d) the law may admit at some diameter:
 * a value outside is never admissible (type->limits, or [0, 1]). */
void hct_law_limits(const struct hct_law *law, enum hct_var which, struct hct_interval *iv);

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
