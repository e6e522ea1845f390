/* netrules.h — the network's equations, node by node (netrules.c): the
 * segments' conductances, the node rules of the hematocrit, the residual
 * and Jacobian rows assembled from them, the Jacobian's pattern, and the
 * linear flow problem at given hematocrits.  Part of the network solver
 * (netsolver_impl.h); internal to src/net. */
#ifndef HCT_NETRULES_H
#define HCT_NETRULES_H

#include "net/netsolver_impl.h"

/* A value and its gradient over a node's local variables. */
struct dual {
	double v;
	double *d;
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

/* s->ws, s->nws: one workspace, or one per thread of the sweep (threads:
 * opts.threads) on a network large enough; HCT_ENOMEM.  Freed by
 * hct_netrules_ws_free, which keeps s->nws. */
int hct_netrules_ws_alloc(struct hct_netsolver *s, int threads);
void hct_netrules_ws_free(struct hct_netsolver *s);
/* The threads the sweep runs on for opts.threads and N nodes. */
int hct_netrules_threads(int threads, size_t N);

/* s->rowptr, s->colidx, s->nnz: the Jacobian's pattern, the union over
 * both flow directions of every segment; HCT_ENOMEM. */
int hct_netrules_pattern(struct hct_netsolver *s);

/* Q_T/Q_0 of segment k at H_d = h, its derivative, and the tube
 * hematocrit in *ht (may be NULL). */
int hct_netrules_seg_law(const struct hct_netsolver *s, size_t k, double h, double *qt,
			 double *dqt, double *ht);
/* G, dG, Q and H_t of segment k at (p, H). */
int hct_netrules_eval_flow(struct hct_netsolver *s, size_t k, const double *p, const double *H);
/* G, dG, Q and H_t of every segment at (p, H). */
int hct_netrules_eval_flows(struct hct_netsolver *s, const double *p, const double *H);
/* G and dG of every segment at H, on the sweep's threads. */
int hct_netrules_eval_conductances(struct hct_netsolver *s, const double *H);
/* The rule of node i into w->out (w->olist: its outflows, *nout of
 * them), with gradients when grad; the boundary inflow into *bin. */
int hct_netrules_node_rule(const struct hct_netsolver *s, struct rule_ws *w, size_t i,
			   const double *H, bool grad, size_t *nout, double *bin);
/* The residual row of node i (flows current). */
double hct_netrules_res_node(const struct hct_netsolver *s, size_t i, const double *p);
/* The rows of the outflows of node i, H_t - rule_i(t) (flows current),
 * with the node-rule workspace wt (the thread's number in a parallel
 * loop, else 0). */
int hct_netrules_res_rules(struct hct_netsolver *s, int wt, size_t i, const double *H, double *F);
/* Row i of the Jacobian, added into val (flows current). */
void hct_netrules_jac_node(struct hct_netsolver *s, size_t i, const double *p, double *val);
/* The rows of the outflows of node i, added into val; dF/dhr into dhr
 * (may be NULL); workspace wt as above. */
int hct_netrules_jac_rules(struct hct_netsolver *s, int wt, size_t i, const double *p,
			   const double *H, double *val, double *dhr);
/* The entry (row, col) of the pattern in val. */
double *hct_netrules_jpos(struct hct_netsolver *s, double *val, size_t row, size_t col);
/* The whole residual F(u), and the Jacobian's values at u into val with
 * dF/dhr into dhr (may be NULL); the flows re-evaluated at u. */
int hct_netrules_residual(struct hct_netsolver *s, const double *u, double *F);
int hct_netrules_jacobian(struct hct_netsolver *s, const double *u, double *val, double *dhr);

/* The linear flow problem at the viscosities of H into p: a new
 * factorisation of the pressure Laplacian, or with lagged conjugate
 * gradients on the last one when they converge fast; the conductances
 * and their derivatives are left in s->G, s->dG. */
int hct_netrules_solve_pressure(struct hct_netsolver *s, const double *H, double *p, bool lagged);

#endif
