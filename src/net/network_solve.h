/* network_solve.h — blood flow and red-cell distribution in a general
 * vascular network (network.h): the steady state of Poiseuille flow with
 * a law's apparent viscosity in every segment and the red cells mixed and
 * split, by a phase-separation law (phasesep.h), at every node.  The
 * model and the solver's method are documented once, in hct-network(1),
 * DESCRIPTION, "Model" and "Solver".
 *
 * Computes: node pressures, segment flows, discharge and tube hematocrits
 * and apparent viscosities; the blood and red-cell balances; the plasma
 * inflow Q_0 of the same network; the red-cell delivery against a common
 * inflow hematocrit, its derivative and its maximum.
 *
 * Units: pressures and flows in the network's own units (network.h),
 * diameters and lengths in µm, the plasma viscosity in cP, the mean cell
 * volume in fL, hematocrits and viscosities (relative to plasma)
 * dimensionless.
 *
 * Ownership: a solver borrows the network and the options it was made
 * with; both must outlive it.  struct hct_netsol's arrays belong to the
 * solver and stay valid until the next call on it or hct_netsolver_free.
 * A solver is not for use from two threads at once; it runs its own
 * OpenMP threads (opts.threads), and its results do not depend on them.
 *
 * Failure modes (enum hct_status, message in hct_errmsg()): HCT_EINVAL
 * for bad options or a diameter the law or the phase-separation law does
 * not admit (the message names the segment); HCT_ENOCONV when no method
 * converges (the message names the largest residual and its node or
 * segment); HCT_EDOMAIN or HCT_EUNSTABLE when the solution leaves the
 * law's domain or a linear system is singular; HCT_ENOMEM.  Nothing is
 * printed.
 */
#ifndef HCT_NETWORK_SOLVE_H
#define HCT_NETWORK_SOLVE_H

#include "net/network.h"
#include "net/phasesep.h"
#include "rheo/law.h"

/* A method of the solver (netmethod.c), a type object in GSL's style:
 * its name, whether it applies to a solver, and its run.  opts.method
 * lists the methods to try in turn, each from the state the last left,
 * until one converges; an empty list is the automatic choice "auto":
 * Newton (a first attempt of at most 20 iterations), then the fixed
 * point, then pseudo-transient continuation, then continuation in the
 * phase separation, each only if the last failed (the fixed point first
 * above 1e5 unknowns, without Newton). */
struct hct_netmethod;
extern const struct hct_netmethod *const hct_netmethod_newton;        /* KINSOL's Newton */
extern const struct hct_netmethod *const hct_netmethod_fixedpoint;    /* Anderson, then Newton */
extern const struct hct_netmethod *const hct_netmethod_ptc;           /* pseudo-transient */
extern const struct hct_netmethod *const hct_netmethod_continuation;  /* in the phase separation,
                                                                         none without one */
/* Most methods a list holds: each at most once. */
#define HCT_NETSOLVE_MAXMETHODS 4

/* "newton", "fixedpoint", "ptc", "continuation". */
const char *hct_netmethod_name(const struct hct_netmethod *m);
/* The method of that name, or NULL. */
const struct hct_netmethod *hct_netmethod_find(const char *name);

enum hct_netsolve_linsol {
	HCT_NETSOLVE_LSAUTO,     /* KLU up to 1e5 unknowns, GMRES above */
	HCT_NETSOLVE_KLU,        /* sparse LU of the exact Jacobian, every step */
	HCT_NETSOLVE_GMRES       /* GMRES, block preconditioner (CHOLMOD for the
	                            pressures, a sweep for the hematocrits) */
};

/* One iteration of a method, for a progress line: the method's name
 * (hct_netmethod_name), its iterations so far in this solve, and the
 * iteration's change: KINSOL's scaled residual norm for Newton and the
 * fixed point (and the Newton steps inside the fixed point and the
 * continuation, reported under their names), the max-norm of the scaled
 * residual for pseudo-transient continuation. */
struct hct_netprogress {
	const char *method;
	long iter;
	double change;
};

/* Most threads opts.threads may ask for. */
#define HCT_NETSOLVE_MAXTHREADS 256

struct hct_netsolve_opts {
	struct hct_law law;        /* apparent viscosity eta_app(D, H_d) */
	double plasma_visc;        /* cP (default 1.2) */
	double mcv;                /* mean cell volume, fL (default 92: human) */
	enum hct_phasesep phasesep;
	double tol;                /* max-norm of the scaled residual (1e-10) */
	long maxiter;              /* Newton iterations (100) */
	long fp_maxiter;           /* fixed-point iterations (2000) */
	long maa;                  /* Anderson depth (-1: automatic, 5 below 1e5
	                              unknowns, 2 above) */
	/* the methods in turn, method[0 .. first NULL); none: automatic */
	const struct hct_netmethod *method[HCT_NETSOLVE_MAXMETHODS];
	enum hct_netsolve_linsol linsol;
	double hd_cap;             /* the law sees min(H_d, hd_cap) (0.999) */
	long relax_radius;         /* the fixed point's local relaxation of a
	                              stalled spot: the region's radius in
	                              segments (4); 0: none.  Up to 50. */
	int threads;               /* threads of the fixed point's sweep of the
	                              node rules, conductances and relaxed parts
	                              (0: OpenMP's default, at most 8); the
	                              results do not depend on it */
	/* Called once per iteration of each method (NULL: not; the default);
	 * it sees, never changes, the state: the results are the same. */
	void (*progress)(void *ctx, const struct hct_netprogress *p);
	void *progress_ctx;
};

struct hct_netsolve_opts hct_netsolve_default(void);
int hct_netsolve_check(const struct hct_netsolve_opts *o);

/* o->method from "auto" or a comma list of method names, each at most
 * once ("newton,ptc"); HCT_EINVAL naming a bad name.  o is unchanged on
 * failure. */
int hct_netsolve_methods_parse(struct hct_netsolve_opts *o, const char *list);
/* The methods of o as the parser takes them ("auto", "newton,ptc") into
 * buf of size n (truncated if short); buf. */
char *hct_netsolve_methods_str(const struct hct_netsolve_opts *o, char *buf, size_t n);

/* The solution and what it cost. Arrays belong to the solver. */
struct hct_netsol {
	const double *p;          /* node pressures, network units */
	const double *q;          /* segment flows from -> to, network units */
	const double *hd, *ht;    /* discharge and tube hematocrit */
	const double *eta;        /* apparent viscosity relative to plasma */
	double q_in, q_out;       /* blood in / out through the boundary */
	double rbc_in, rbc_out;   /* red cells in / out (flow x H_d) */
	double err_blood, err_rbc;/* max over nodes: |imbalance| / throughput */
	size_t worst_blood, worst_rbc;  /* nodes where they are largest */
	double fnorm;             /* final scaled residual (max norm) */
	long newton_iters, fp_iters, fevals, jevals, lin_iters, backtracks;
	bool used_continuation;   /* the continuation in the phase separation ran */
	long continuation_steps;
	bool used_fp;             /* the fixed point was needed */
	long fp_factorisations;   /* its factorisations of the pressure Laplacian */
	long fp_cg_iters;         /* its conjugate-gradient iterations on them */
	long relax_solves;        /* its local relaxations of stalled spots */
	long relax_steps;         /* their pseudo-transient steps */
	long relax_converged;     /* those that reached the tolerance */
	long sweeps, par_sweeps;  /* its sweeps of the node rules, and those run
	                             level by level on several threads */
	int threads;              /* the threads of those */
	bool fp_first;            /* tried first (large network, automatic method,
	                             no previous solution) */
	bool used_ptc;            /* pseudo-transient continuation was needed */
	long ptc_iters;
	size_t nzero;             /* segments with zero flow */
	size_t first_zero;        /* the first of them */
	size_t nreversed;         /* segments whose flow runs to -> from (not zero) */
};

struct hct_netsolver;

/* Segment k's diameter inside the viscosity law's domain (at the law's
 * diameter, after the mcv scaling) and above the phase-separation law's
 * smallest: HCT_OK with *hcap (if not NULL) the segment's discharge
 * hematocrit cap, else HCT_EINVAL / the law's status naming the segment.
 * hct_netsolver_alloc checks every segment so. */
int hct_netsolve_check_segment(const struct hct_network *net, const struct hct_netsolve_opts *o,
			       size_t k, double *hcap);

/* A solver for net (checked with hct_network_check) and options o; both
 * must outlive it.  HCT_EINVAL naming the segment when a diameter is not
 * admissible for the law or the phase-separation law. */
int hct_netsolver_alloc(const struct hct_network *net, const struct hct_netsolve_opts *o,
			struct hct_netsolver **out);
void hct_netsolver_free(struct hct_netsolver *s);

/* Solve.  hr: NAN to use each boundary's own inflow hematocrit, else the
 * common inflow hematocrit of every boundary.  The previous solution (if
 * any) is the initial guess.  HCT_ENOCONV when no method converges: the
 * message names the largest residual and its node or segment. */
int hct_netsolver_solve(struct hct_netsolver *s, double hr, struct hct_netsol *sol);

/* "klu" or "gmres": the linear solver in use (the automatic choice
 * depends on the size). */
const char *hct_netsolver_linear_solver(const struct hct_netsolver *s);

/* Start the next solve from hematocrits hd[] (one per segment) and the
 * pressures of the linear flow problem they give (hr as in solve). */
int hct_netsolver_guess(struct hct_netsolver *s, const double *hd, double hr);

/* The max-norm of the scaled residual at the current iterate, and the
 * node or segment (its input id) where it is largest. */
int hct_netsolver_residual(struct hct_netsolver *s, double *norm, long *id, bool *is_node);

/* Q_0: the blood inflow of net filled with plasma (eta_app = 1), at the
 * same boundary conditions: the reference of relative deliveries. */
int hct_netsolver_plasma_inflow(const struct hct_network *net,
				const struct hct_netsolve_opts *o, double *q0);

/* Red-cell delivery D(hr) = red-cell inflow of the network at common
 * inflow hematocrit hr, and dD/dhr from the sensitivity system
 * J du/dhr = -dF/dhr at the solution (exact Jacobian; KLU, or GMRES to
 * a relative residual of 1e-10). */
int hct_netsolver_delivery(struct hct_netsolver *s, double hr, double *delivery,
			   double *ddelivery, struct hct_netsol *sol);

/* The common inflow hematocrit in [lo, hi] that maximises the delivery,
 * to relative tolerance xtol (NLopt SLSQP and derivative-zero refinement,
 * hct_maximize_1d).
 *
 * Near packing a network may have no solution the solver reaches: the
 * phase-separation law can give a daughter of a narrow parent
 * H_F FQE/FQB >= 1 (no admissible solution), and a near-stagnant segment's
 * hematocrit jumps between 0 and the parent's as its flow fraction
 * crosses the law's cut-off X0, which shrinks with 1 - H_F.  When a
 * network solve fails (HCT_ENOCONV, HCT_EDOMAIN, HCT_EUNSTABLE) at some
 * H_r, the search range is shrunk: the upper end is bisected, each solve
 * starting from the solution at the largest H_r solved so far, down to
 * the largest solvable H_r h with a failing one within htol above it
 * (htol > 0, absolute), and the optimum is sought on [lo, h].  res->hi is
 * then h, res->hi_fail the failing H_r and res->fail_msg its message.  If
 * the delivery still rises at h, the optimum lies in the region the
 * solver cannot reach: HCT_ENOCONV saying so, as when the failing H_r
 * lies within htol above lo.  A failure at lo itself is returned as it
 * is.  Other failures (HCT_ENOMEM, HCT_EINVAL) are returned at once.
 * A range the solve covers is searched exactly as it always was. */
struct hct_netopt {
	double ho, delivery;
	int edge;        /* -1 / +1: on lo / hi (the shrunk hi if it was) */
	int nsolve;      /* network solves, the bisection's included */
	double hi;       /* the upper end searched: hi, or the shrunk one */
	double hi_fail;  /* the failing H_r within htol above it; NAN if none */
	char fail_msg[512];  /* the solve's message there; "" if none */
};
int hct_netsolver_optimum(struct hct_netsolver *s, double lo, double hi, double xtol,
			  double htol, int maxeval, struct hct_netopt *res, struct hct_netsol *sol);

#endif
