/* netsweep.c — the fixed point's sweep of the node rules (netsweep.h).
 *
 * G(H), after the pressures: the node rules applied at the current flows
 * in order of decreasing pressure, so that every inflow of a node is
 * updated before the node and one sweep carries the hematocrits from the
 * inlets to the outlets; each diverging node's split solved with its
 * outflows' own viscosities (local_split).  On several threads the sweep
 * goes level by level through the flow graph, with the same result to
 * the bit.  Also the node order and the small dense solves, which the
 * block preconditioner shares.
 */
#include "net/netsweep.h"
#include "net/netlevels.h"
#include "net/netrules.h"
#include "core/status.h"

#include <math.h>
#include <omp.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* y = M^-1 y for a dense m x m M (row-major, overwritten): Gaussian
 * elimination with partial pivoting; nonzero when M is singular. */
int hct_netsweep_dense_solve(double *M, double *y, size_t m)
{
	for (size_t c = 0; c < m; c++) {
		size_t piv = c;
		for (size_t q = c + 1; q < m; q++)
			if (fabs(M[q * m + c]) > fabs(M[piv * m + c]))
				piv = q;
		if (M[piv * m + c] == 0)
			return -1;
		if (piv != c) {
			for (size_t q = 0; q < m; q++) {
				double t = M[c * m + q];
				M[c * m + q] = M[piv * m + q];
				M[piv * m + q] = t;
			}
			double t = y[c];
			y[c] = y[piv];
			y[piv] = t;
		}
		for (size_t q = c + 1; q < m; q++) {
			double f = M[q * m + c] / M[c * m + c];
			for (size_t w = c; w < m; w++)
				M[q * m + w] -= f * M[c * m + w];
			y[q] -= f * y[c];
		}
	}
	for (size_t c = m; c-- > 0;) {
		double v = y[c];
		for (size_t w = c + 1; w < m; w++)
			v -= M[c * m + w] * y[w];
		y[c] = v / M[c * m + c];
	}
	return 0;
}

static int cmp_pkey(const void *a, const void *b)
{
	const struct pkey *x = a, *y = b;
	if (x->p != y->p)
		return x->p < y->p ? 1 : -1;  /* decreasing pressure */
	return (x->i > y->i) - (x->i < y->i);
}

/* Moves an insertion sort may make, per node, before hct_netsweep_order
 * hands over to qsort. */
#define ORDER_MOVES 4

/* s->order: the nodes by decreasing pressure p (ties by index).  The last
 * order, at new pressures, is usually sorted or nearly so (the pressures
 * move little from one evaluation to the next): an insertion sort
 * repairs it in linear time, and qsort takes over if it is far out.  The
 * order is total, so the result is the same either way. */
void hct_netsweep_order(struct hct_netsolver *s, const double *p)
{
	struct pkey *a = s->order;
	size_t budget = ORDER_MOVES * s->N;
	for (size_t r = 0; r < s->N; r++)
		a[r].p = p[a[r].i];
	for (size_t r = 1; r < s->N; r++) {
		struct pkey x = a[r];
		size_t q = r;
		for (; q > 0 && cmp_pkey(&a[q - 1], &x) > 0; q--) {
			if (!budget--) {
				a[q] = x;
				qsort(a, s->N, sizeof *a, cmp_pkey);
				return;
			}
			a[q] = a[q - 1];
		}
		a[q] = x;
	}
}

/* Apply the node rules at the current flows (s->Q) in the order of
 * decreasing pressure: blood runs downhill, so every inflow of a node has
 * been updated before the node, and one sweep carries the hematocrits
 * from the inlets to the outlets (a Gauss-Seidel sweep that is exact for
 * fixed flows).  H is updated in place. */
/* Newton iterations of a node's local split (sweep). */
#define LOCAL_MAXITER 8

/* The outflow hematocrits of a diverging node i at its pressures p, with
 * the outflows' conductances following their own hematocrits: solve
 *     H_o = rule_o(|Q|),  Q_o = G_o(H_o) (p_a - p_b)
 * for the outflows o by Newton (the block of D at node i).  Near a
 * cut-off of phase separation the split is steep, and with the flows
 * held fixed the fixed point overshoots there and circles (a child's
 * hematocrit, its viscosity and its flow fraction chase one another):
 * solved locally, the sweep lands on the split consistent with the
 * child's viscosity.  At a solution of the network the flows are
 * consistent already, so the fixed points are the same.  On honeycombs
 * it cuts the fixed point's iterations several-fold, and converges on
 * meshes where the split at fixed flows does not. */
static int local_split(struct hct_netsolver *s, struct rule_ws *w, size_t i, const double *p,
		       double *H)
{
	const struct hct_network *net = s->net;
	const size_t b0 = net->adj_ptr[i];
	double *M = w->mat, *y = w->rhs;
	size_t m;
	double bin;
	int st;
	bool fresh = false;  /* w->out holds the rule at the current H */
	for (int it = 0; it < LOCAL_MAXITER; it++) {
		if ((st = hct_netrules_node_rule(s, w, i, H, true, &m, &bin)))
			return st;
		fresh = true;
		double rmax = 0;
		for (size_t j = 0; j < m; j++) {
			/* G and dG: the fixed point's pressure solve set them at
			 * H, later iterations below */
			size_t kj = w->olist[j], tj = net->adj[b0 + kj];
			y[j] = -(H[tj] - w->out[kj].v);
			rmax = fmax(rmax, fabs(y[j]));
		}
		if (rmax <= 1e-15)
			break;
		for (size_t j = 0; j < m; j++) {
			size_t kj = w->olist[j];
			for (size_t q = 0; q < m; q++) {
				size_t kq = w->olist[q], tq = net->adj[b0 + kq];
				double dq = s->dG[tq] * fabs(p[net->seg[tq].from] - p[net->seg[tq].to]);
				M[j * m + q] = (j == q) - w->out[kj].d[2 * kq] * dq -
					       w->out[kj].d[2 * kq + 1];
			}
		}
		if (hct_netsweep_dense_solve(M, y, m))
			break;  /* singular: keep the plain assignment below */
		fresh = false;
		for (size_t j = 0; j < m; j++) {
			size_t tj = net->adj[b0 + w->olist[j]];
			double qt, dqt;
			H[tj] += y[j];
			if ((st = hct_netrules_seg_law(s, tj, H[tj], &qt, &dqt, NULL)))
				return st;
			s->G[tj] = s->c[tj] * qt;
			s->dG[tj] = s->c[tj] * dqt;
			s->Q[tj] = s->G[tj] * (p[net->seg[tj].from] - p[net->seg[tj].to]);
		}
	}
	/* The values of the rule with gradients are those without: evaluate
	 * again only if H moved since (a third of the sweep's rule
	 * evaluations at 1e5 segments). */
	if (!fresh && (st = hct_netrules_node_rule(s, w, i, H, false, &m, &bin)))
		return st;
	for (size_t j = 0; j < m; j++)
		H[net->adj[b0 + w->olist[j]]] = w->out[w->olist[j]].v;
	return HCT_OK;
}

/* The number of outflows of node i at the current flows, as node_rule
 * counts them. */
static size_t nout_of(const struct hct_netsolver *s, size_t i)
{
	const struct hct_network *net = s->net;
	size_t m = 0;
	for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++)
		m += hct_netsolver_leaves(s, i, net->adj[b]);
	return m;
}

/* One node of the sweep: its split solved locally, or its rule applied
 * at the flows as they are. */
static int sweep_node(struct hct_netsolver *s, struct rule_ws *w, size_t i, bool split,
		      const double *p, double *H)
{
	const struct hct_network *net = s->net;
	size_t m;
	double bin;
	int st;
	if (split)
		return local_split(s, w, i, p, H);
	if ((st = hct_netrules_node_rule(s, w, i, H, false, &m, &bin)))
		return st;
	for (size_t j = 0; j < m; j++) {
		size_t k = w->olist[j], t = net->adj[net->adj_ptr[i] + k];
		H[t] = w->out[k].v;
	}
	return HCT_OK;
}

/* The sweep runs level by level on several threads (netlevels.h) with at
 * least this many nodes a level on average: each level ends at a
 * barrier, 1.3 us on two threads here, and a node costs 0.3-1 us.  The 1e5-segment honeycombs have some 540 levels of 124 nodes. */
#define SWEEP_PAR_WIDTH 32

/* The sweep level by level on s->nws threads.  The nodes of the lowest
 * level where a rule fails are all evaluated, and the failure reported
 * is the first of them in the level's order: the same on every run, but
 * not always the node that one thread, going in pressure order, stops
 * at. */
static int sweep_threads(struct hct_netsolver *s, size_t L, bool split, const double *p,
			 double *H)
{
	size_t flev = SIZE_MAX;  /* lowest level with a failure */
	struct hct_first_failure f;
	hct_first_failure_init(&f);
#pragma omp parallel num_threads(s->nws)
	{
		struct rule_ws *w = &s->ws[omp_get_thread_num()];
		bool failed = false;
		for (size_t l = 0; l < L; l++) {
			size_t fl;
#pragma omp atomic read
			fl = flev;
			/* the loop's barrier ends the level; contiguous halves
			 * of it (interleaved nodes, schedule(static, 1), share
			 * cache lines of H, G and Q, which is slower) */
#pragma omp for schedule(static)
			for (size_t q = s->lev->lptr[l]; q < s->lev->lptr[l + 1]; q++) {
				size_t i = s->lev->lnode[q];
				if (l > fl || failed)
					continue;
				int st = sweep_node(s, w, i, split && (s->lev->lflag[i] & 1), p, H);
				if (st) {
					/* the thread's later nodes of the level
					 * come after q; the later levels are
					 * skipped, so l is the only value set */
					failed = true;
					hct_first_failure_note(&f, q, st);
#pragma omp atomic write
					flev = l;
				}
			}
		}
	}
	return hct_first_failure_status(&f);
}

int hct_netsweep_sweep(struct hct_netsolver *s, const double *p, double *H)
{
	const bool split = s->o.phasesep != HCT_PHASESEP_NONE && !s->plain_split;
	int st;
	bool ordered = false;
	s->sweeps++;
	if (s->lev) {
		if (!hct_netlevels_hold(s->lev, s)) {
			hct_netsweep_order(s, p);
			ordered = true;
			hct_netlevels_build(s->lev, s);
		}
		if (s->lev->valid && s->N >= SWEEP_PAR_WIDTH * s->lev->nlev) {
			s->par_sweeps++;
			return sweep_threads(s, s->lev->nlev, split, p, H);
		}
	}
	if (!ordered)
		hct_netsweep_order(s, p);
	for (size_t r = 0; r < s->N; r++) {
		size_t i = s->order[r].i;
		if ((st = sweep_node(s, s->ws, i, split && nout_of(s, i) > 1, p, H)))
			return st;
	}
	return HCT_OK;
}
