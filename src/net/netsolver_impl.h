/* netsolver_impl.h — the network solver's state, and the pieces of the
 * solver that its modules share: network_solve.c (the solver: KINSOL,
 * the fixed point, the linear solvers), netrules.c (the equations node
 * by node), netsweep.c (the fixed point's sweep of the node rules) and
 * netrelax.c (the fixed point's local relaxation of stalled spots).
 * Internal to src/net: tools and tests use network_solve.h. */
#ifndef HCT_NETSOLVER_IMPL_H
#define HCT_NETSOLVER_IMPL_H

#include "net/laplace.h"
#include "net/network_solve.h"
#include "net/subptc.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

/* Largest radius of a local relaxation (opts.relax_radius), in segments:
 * a region of 50 segments' radius is some 1e4 unknowns on a honeycomb. */
#define HCT_NETRELAX_MAXRADIUS 50

struct dual {
	double v;
	double *d;
};

struct pkey {
	double p;
	size_t i;
};

/* The node rules' scratch, one per thread of the sweep: 11 temporaries
 * and one output per incident segment (duals over maxK variables), the
 * outflow marks and list, and a local split's dense block. */
struct rule_ws {
	struct dual *tmp, *out;
	double *pool;
	unsigned char *isout;
	size_t *olist;
	double *mat, *rhs;
};


/* One connected part c of the relaxation's region: nodes
 * rnode[node..part[c + 1].node), the first `in` of them within the
 * radius; unknowns ridx[idx..part[c + 1].idx), flows
 * rseg[seg..part[c + 1].seg); its pseudo-time step, step budget, and what
 * its solves keep. */
struct netrelax_part {
	size_t node, in, idx, seg;
	double dt;
	int max;
	struct hct_subptc_part *keep;
};

struct hct_netsolver {
	const struct hct_network *net;
	struct hct_netsolve_opts o;
	size_t N, S, n;
	double *c, *dlaw, *hcap;     /* per segment */
	double *aux;                 /* per segment: the law's prepare(), or NULL */
	double *G, *dG, *Q, *Ht;     /* per segment, at the last evaluation */
	double hr;                   /* common inflow hematocrit or NAN */
	double lambda;               /* continuation in the phase separation, 1 */
	int status;                  /* first failure inside a callback */
	/* Jacobian pattern, CSR. */
	sunindextype *rowptr, *colidx;
	size_t nnz;
	/* Node-rule workspaces: ws[0] for every caller, ws[1 .. nws) for the
	 * other threads of the sweep. */
	size_t maxK;
	struct rule_ws *ws;
	int nws;
	struct pkey *order;
	/* The sweep's levels (network_solve.c, sweep_levels): level l of
	 * nlev is lnode[lptr[l] .. lptr[l + 1]); lflag bit 1: more than one
	 * outflow, bit 2: placed; ldir: the flow directions they were built
	 * for (1: from -> to), valid while lvalid.  Allocated when nws > 1. */
	size_t *lev, *lptr, *lnode, nlev;
	unsigned char *lflag, *ldir;
	bool lvalid;
	long sweeps, par_sweeps;
	/* SUNDIALS objects. */
	SUNContext ctx;
	void *kmem, *kfp;
	N_Vector u, uscale, fscale, constr, h, hscale, gx, gb;
	SUNMatrix J;
	SUNLinearSolver LSK, LSG, LSP;
	bool use_gmres;              /* GMRES with the block preconditioner (else KLU) */
	/* The pressure Laplacian (fixed point, preconditioner). */
	struct hct_laplace *lap;
	double *nb, *npbc;           /* per node: right-hand side, pressures */
	/* Block preconditioner: hematocrit rows by node, in flow order. */
	double shift;                /* added to the hematocrit diagonal */
	size_t *gptr, *gseg, *gmark; /* outflow groups: node order, segments */
	double *gmat, *grhs;         /* dense block of one group */
	double *ptmp;                /* n scratch */
	long lin_iters;
	double *sens;
	/* Results. */
	double *p_out, *q_out, *hd_out, *ht_out, *eta_out;
	bool have_solution;
	double qscale, pscale;
	long fp_evals;
	bool plain_split;            /* sweep: the split at fixed flows (fallback) */
	bool cg_refactor;            /* the last CG failed: factor next time */
	long factorisations, cg_iters; /* of the Laplacian, in the fixed point */
	/* The fixed point's local relaxation of stalled spots (netrelax.c):
	 * the watch, and the region, allocated at the first stall. */
	bool stalled;                /* the watch stopped KINSOL */
	double st_ref;               /* largest change when progress was last seen */
	long st_since;               /* evaluations since */
	double *st_H;                /* S: the iterate where it stalled */
	unsigned char *r_seed;       /* S: the segments of every stall so far */
	long r_radius;               /* its radius (opts.relax_radius and up) */
	struct hct_subptc **sub;      /* nws workspaces, one per thread */
	long *rdist;                 /* N: graph distance from the stall, or -1 */
	long *rcomp;                 /* N: connected part of the region, or -1 */
	size_t *rnode, *rtmp;        /* N: nodes of the region, by part */
	size_t nrall;                /* 0: no region (none is eliminated in G) */
	size_t *ridx;                /* n: the region's unknowns, by part */
	unsigned char *rshift;       /* n: hematocrit unknown (pseudo-time) */
	size_t nridx;
	size_t *rseg;                /* S: segments whose flows it needs, by part */
	size_t nrseg;
	unsigned char *rmark;        /* S: bit 1 an unknown, bit 2 in rseg */
	/* The region's connected parts, part[0..ncomp) and a sentinel
	 * part[ncomp] whose node, idx and seg end the last.  Parts share no
	 * unknown and no row. */
	size_t ncomp, ccap;
	struct netrelax_part *part;
	bool r_all;                  /* every part reached the tolerance in the
	                                last elimination */
	long relax_solves, relax_steps, relax_converged;
	char kinmsg[512];
};

/* ---- netrules.c ----------------------------------------------------------- */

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

/* Q_T/Q_0 of segment k at H_d = h, its derivative, and the tube
 * hematocrit in *ht (may be NULL). */
int hct_netsolver_seg_law(const struct hct_netsolver *s, size_t k, double h, double *qt,
			  double *dqt, double *ht);
/* G, dG, Q and H_t of every segment at (p, H). */
int hct_netsolver_eval_flows(struct hct_netsolver *s, const double *p, const double *H);
/* G and dG of every segment at H, on the sweep's threads. */
int hct_netsolver_eval_conductances(struct hct_netsolver *s, const double *H);
/* The rule of node i into w->out (w->olist: its outflows, *nout of
 * them), with gradients when grad; the boundary inflow into *bin. */
int hct_netsolver_node_rule(const struct hct_netsolver *s, struct rule_ws *w, size_t i,
			    const double *H, bool grad, size_t *nout, double *bin);
/* The entry (row, col) of the pattern in val. */
double *hct_netsolver_jpos(struct hct_netsolver *s, double *val, size_t row, size_t col);

/* ---- netsweep.c ------------------------------------------------------------ */

/* One sweep of the node rules at the flows in s->Q and pressures p, H
 * updated in place. */
int hct_netsolver_sweep(struct hct_netsolver *s, const double *p, double *H);
/* s->order: the nodes by decreasing pressure p. */
void hct_netsolver_order(struct hct_netsolver *s, const double *p);
/* y = M^-1 y for a dense m x m M (row-major, overwritten); nonzero when
 * M is singular. */
int hct_netsolver_dense_solve(double *M, double *y, size_t m);
/* The node rules' workspaces (and the sweep's levels) for opts.threads;
 * freed by hct_netsolver_free_ws. */
int hct_netsolver_alloc_ws(struct hct_netsolver *s, int threads);
void hct_netsolver_free_ws(struct hct_netsolver *s);

/* ---- network_solve.c ------------------------------------------------------ */

/* G, dG, Q and H_t of segment k at (p, H). */
int hct_netsolver_eval_flow(struct hct_netsolver *s, size_t k, const double *p, const double *H);
/* The residual row of node i (flows current). */
double hct_netsolver_res_node(const struct hct_netsolver *s, size_t i, const double *p);
/* The rows of the outflows of node i, H_t - rule_i(t) (flows current),
 * with the node-rule workspace wt (the thread's number in a parallel
 * loop, else 0). */
int hct_netsolver_res_rules(struct hct_netsolver *s, int wt, size_t i, const double *H, double *F);
/* Row i of the Jacobian, added into val (flows current). */
void hct_netsolver_jac_node(struct hct_netsolver *s, size_t i, const double *p, double *val);
/* The rows of the outflows of node i, added into val; dF/dhr into dhr
 * (may be NULL); workspace wt as above. */
int hct_netsolver_jac_rules(struct hct_netsolver *s, int wt, size_t i, const double *p,
			    const double *H, double *val, double *dhr);
/* The linear flow problem at the viscosities of H (a new factorisation). */
int hct_netsolver_solve_pressure(struct hct_netsolver *s, const double *H, double *p);
/* A failure inside a KINSOL callback: kept in s->status, -1 for KINSOL. */
int hct_netsolver_cb_status(struct hct_netsolver *s, int st);

/* ---- netrelax.c ----------------------------------------------------------- */

/* After each evaluation H -> g of the fixed point: true to stop it
 * (stalled: s->stalled, the iterate in s->st_H; or out of memory, with
 * s->status set). */
bool hct_netrelax_watch(struct hct_netsolver *s, const double *H, const double *g);
/* Relax the region, grown by the stall at s->st_H; the result into s->h. */
int hct_netrelax_run(struct hct_netsolver *s);
/* The region eliminated from the fixed point's map G(Hin): solved at the
 * pressures in u, the region's hematocrits into g. */
int hct_netrelax_eliminate(struct hct_netsolver *s, const double *Hin, double *u, double *g);
/* No region: the next solve starts without one. */
void hct_netrelax_reset(struct hct_netsolver *s);
/* A region is built, and eliminated in every evaluation. */
static inline bool hct_netrelax_active(const struct hct_netsolver *s)
{
	return s->nrall > 0;
}
/* A region is eliminated and a part of it missed the tolerance in the
 * last evaluation: a fixed point of the map is then not a solution. */
static inline bool hct_netrelax_unsettled(const struct hct_netsolver *s)
{
	return hct_netrelax_active(s) && !s->r_all;
}
/* Free what the relaxation allocated. */
void hct_netrelax_free(struct hct_netsolver *s);

#endif
