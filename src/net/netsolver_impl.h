/* netsolver_impl.h — the network solver's core state (network_solve.h):
 * what every part of the solver reads, the network's per-segment data,
 * the current flows and the Jacobian's pattern, and the sub-objects the
 * core owns (levels, preconditioner, relaxation, KINSOL state), each
 * with its own alloc and free.  Every part has its own file and header:
 *
 *     netrules.h   the equations node by node, their workspaces
 *     netlevels.h  the levels of the flow graph (the sweep on threads)
 *     netsweep.h   the fixed point's sweep of the node rules
 *     netprec.h    GMRES's block preconditioner
 *     netrelax.h   the fixed point's local relaxation of stalled spots
 *     netkin.h     the KINSOL state: Newton, the fixed point, the linear
 *                  solvers
 *     netmethod.h  the methods (Newton, fixed point, pseudo-transient and
 *                  phase-separation continuation)
 *
 * Their headers include this one (and none of each other); each .c file
 * includes and calls only the headers above its own in this list, and
 * network_solve.c all of them: the calls form a chain without cycles.
 * Internal to src/net: tools and tests use network_solve.h.
 */
#ifndef HCT_NETSOLVER_IMPL_H
#define HCT_NETSOLVER_IMPL_H

#include "net/laplace.h"
#include "net/network_solve.h"

#include <sundials/sundials_types.h>

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

/* Above this many unknowns the automatic method starts with the fixed
 * point, with Anderson depth 2 instead of 5, and the automatic linear
 * solver is GMRES with the block preconditioner instead of KLU. */
#define HCT_NETSOLVER_LARGE 100000

struct rule_ws;
struct hct_netlevels;
struct hct_netprec;
struct hct_netrelax;
struct hct_netkin;

/* A node and its pressure: the sweep's order (netsweep.h). */
struct pkey {
	double p;
	size_t i;
};

struct hct_netsolver {
	const struct hct_network *net;
	struct hct_netsolve_opts o;
	size_t N, S, n;              /* nodes, segments, unknowns N + S */
	double *c, *dlaw, *hcap;     /* per segment: plasma conductance, the
	                                law's diameter, the hematocrit cap */
	double *aux;                 /* per segment: the law's prepare(), or NULL */
	double *G, *dG, *Q, *Ht;     /* per segment, at the last evaluation */
	double hr;                   /* common inflow hematocrit or NAN */
	double lambda;               /* continuation in the phase separation, 1 */
	int status;                  /* first failure inside a callback */
	/* opts.progress: the method running, its iterations reported in this
	 * solve, and KINSOL's iteration count of the call under way */
	const char *prog_method;
	long prog_iter, prog_nni;
	sunindextype *rowptr, *colidx;  /* the Jacobian's pattern, CSR */
	size_t nnz;
	/* The node rules' workspaces (netrules.h): ws[0] for every caller,
	 * ws[1 .. nws) for the other threads of the sweep. */
	size_t maxK;
	struct rule_ws *ws;
	int nws;
	struct pkey *order;          /* N: the nodes by decreasing pressure */
	/* The linear flow problem (netrules.h): the pressure Laplacian, its
	 * right-hand side and pressures per node, and its solves. */
	struct hct_laplace *lap;
	double *nb, *npbc;
	bool cg_refactor;            /* the last CG failed: factor next time */
	long factorisations, cg_iters;
	/* The fixed point (netsweep.h, netkin.h). */
	bool plain_split;            /* sweep: the split at fixed flows (fallback) */
	long sweeps, par_sweeps, fp_evals;
	double qscale, pscale;       /* largest flow, pressure range (the scales) */
	double *sens;                /* n: scratch */
	/* Results. */
	double *p_out, *q_out, *hd_out, *ht_out, *eta_out;
	bool have_solution;
	/* Sub-objects. */
	struct hct_netlevels *lev;   /* on more than one thread, else NULL */
	struct hct_netprec *prec;    /* with GMRES, else NULL */
	struct hct_netrelax *relax;  /* with phase separation and a relaxation
	                                radius, else NULL */
	struct hct_netkin *kin;
};

/* Segment t leaves node i at the current flows: the rule of i writes
 * its row.  A segment with Q = 0 leaves its from-node. */
static inline bool hct_netsolver_leaves(const struct hct_netsolver *s, size_t i, size_t t)
{
	bool from = s->net->seg[t].from == i;
	double f = from ? s->Q[t] : -s->Q[t];
	return f > 0 || (f == 0 && from);
}

/* The inflow hematocrit of boundary node i: its own, or the common one. */
static inline double hct_netsolver_hbc(const struct hct_netsolver *s, size_t i)
{
	return isnan(s->hr) ? s->net->node[i].hd : s->hr;
}

/* A failure inside a KINSOL callback: kept in s->status (the first),
 * -1 for KINSOL. */
static inline int hct_netsolver_cb_status(struct hct_netsolver *s, int st)
{
	if (st && !s->status)
		s->status = st;
	return st ? -1 : 0;
}

#endif
