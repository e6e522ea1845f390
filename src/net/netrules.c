/* netrules.c — the network's equations, node by node (netrules.h).
 *
 * The conductance of a segment, G = c Q_T/Q_0(D f_mcv, H_d), from the
 * viscosity law (continued linearly below H_d = 0, capped above
 * opts.hd_cap); the hematocrit rule of a node: the inflows mixed, the
 * red cells split over the outflows by the phase-separation law, as
 * successive bifurcations beyond two, evaluated in forward mode over the
 * node's local variables (|Q| and H of each incident segment, the
 * boundary inflow hematocrit); and the residual and Jacobian rows the
 * solvers assemble from them, with the Jacobian's fixed pattern; the
 * linear flow problem at given hematocrits.  The rules take a workspace
 * (struct rule_ws), one per thread of the fixed point's sweep.
 */
#include "net/netrules.h"
#include "core/status.h"

#include <math.h>
#include <omp.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- forward-mode arithmetic over K local variables ------------------- */

static void d_const(struct dual *a, double v, size_t K)
{
	a->v = v;
	for (size_t k = 0; k < K; k++)
		a->d[k] = 0;
}

static void d_copy(struct dual *a, const struct dual *b, size_t K)
{
	a->v = b->v;
	if (a->d != b->d)
		memcpy(a->d, b->d, K * sizeof *a->d);
}

/* a += c b */
static void d_axpy(struct dual *a, double c, const struct dual *b, size_t K)
{
	a->v += c * b->v;
	for (size_t k = 0; k < K; k++)
		a->d[k] += c * b->d[k];
}

/* out = a b / c (out may alias any of them) */
static void d_muldiv(struct dual *out, const struct dual *a, const struct dual *b,
		     const struct dual *c, size_t K)
{
	double av = a->v, bv = b->v, cv = c->v, r = av * bv / cv;
	for (size_t k = 0; k < K; k++)
		out->d[k] = (av * b->d[k] + bv * a->d[k] - r * c->d[k]) / cv;
	out->v = r;
}

/* out = a / c */
static void d_div(struct dual *out, const struct dual *a, const struct dual *c, size_t K)
{
	double av = a->v, cv = c->v, r = av / cv;
	for (size_t k = 0; k < K; k++)
		out->d[k] = (a->d[k] - r * c->d[k]) / cv;
	out->v = r;
}

/* ---- the law ------------------------------------------------------------ */

/* Q_T/Q_0 of segment k at H_d = h and its derivative in H_d; the tube
 * hematocrit in *ht.  Above the cap the law sees the cap (derivative 0).
 * Below 0, where only Newton and Anderson iterates go (a solution has
 * H >= 0), the law is continued linearly from H = 0: plasma-skimmed
 * segments sit at H = 0 exactly, and a clamp there would put a kink in
 * the residual at every one of them. */
int hct_netrules_seg_law(const struct hct_netsolver *s, size_t k, double h, double *qt,
			  double *dqt, double *ht)
{
	const struct hct_law *law = &s->o.law;
	double hc = h < 0 ? 0 : h > s->hcap[k] ? s->hcap[k] : h;
	struct hct_vessel v;
	int st;
	if (s->aux)
		st = law->type->eval_aux(law->params, s->aux + k * HCT_LAW_AUX, hc, &v);
	else if (law->type->var == HCT_VAR_HD)
		st = law->type->eval(law->params, s->dlaw[k], hc, &v);
	else
		st = hct_law_at(law, s->dlaw[k], HCT_VAR_HD, hc, 1e-14, &v);
	if (st)
		return hct_error_prefix(st, "segment %ld (D = %g um, H_d = %g): ",
					s->net->seg[k].id, s->net->seg[k].d, hc);
	double d = law->type->var == HCT_VAR_HD ? v.dqt : v.dqt / v.dhd;
	double dht = law->type->var == HCT_VAR_HD ? v.dht : 1 / v.dhd;
	if (h < 0) {
		*qt = v.qt + h * d;
		*dqt = d;
		if (ht)
			*ht = v.ht + h * dht;
		return HCT_OK;
	}
	*qt = v.qt;
	*dqt = hc != h ? 0 : d;
	if (ht)
		*ht = v.ht;
	return HCT_OK;
}

/* G, dG, Q and H_t of segment k at (p, H). */
int hct_netrules_eval_flow(struct hct_netsolver *s, size_t k, const double *p, const double *H)
{
	const struct hct_net_segment *sg = &s->net->seg[k];
	double qt, dqt;
	int st = hct_netrules_seg_law(s, k, H[k], &qt, &dqt, &s->Ht[k]);
	if (st)
		return st;
	s->G[k] = s->c[k] * qt;
	s->dG[k] = s->c[k] * dqt;
	s->Q[k] = s->G[k] * (p[sg->from] - p[sg->to]);
	return HCT_OK;
}

int hct_netrules_eval_flows(struct hct_netsolver *s, const double *p, const double *H)
{
	int st = HCT_OK;
	for (size_t k = 0; k < s->S && !st; k++)
		st = hct_netrules_eval_flow(s, k, p, H);
	return st;
}

/* ---- the node rule -------------------------------------------------------- */

/* The hematocrit rule of node i: w->out[k] for every incident segment k
 * with w->isout[k] set, with gradients over the 2 deg + 1 local variables
 * (|Q| of segment k at 2k, its H at 2k+1, the boundary hematocrit at
 * 2 deg) when grad.  Flows (s->Q) must be current.  The count of
 * outflows goes to *nout, the boundary inflow to *bin. */
int hct_netrules_node_rule(const struct hct_netsolver *s, struct rule_ws *w, size_t i,
			    const double *H, bool grad, size_t *nout, double *bin)
{
	const struct hct_network *net = s->net;
	const struct hct_net_node *nd = &net->node[i];
	const size_t b0 = net->adj_ptr[i], deg = net->adj_ptr[i + 1] - b0;
	const size_t K = grad ? 2 * deg + 1 : 0;
	struct dual *Bbc = &w->tmp[0], *Bin = &w->tmp[1], *Rin = &w->tmp[2], *Hcur = &w->tmp[3],
		    *Qrest = &w->tmp[4], *P = &w->tmp[5], *FQB = &w->tmp[6], *FQBc = &w->tmp[7],
		    *FQE = &w->tmp[8], *FQEc = &w->tmp[9], *Qa = &w->tmp[10];
	size_t m = 0, nin = 0;
	double dF = 0, dmax = 0;

	for (size_t k = 0; k < deg; k++) {
		size_t t = net->adj[b0 + k];
		w->isout[k] = hct_netsolver_leaves(s, i, t);
		if (w->isout[k])
			w->olist[m++] = k;
		else {
			nin++;
			dF = fmax(dF, net->seg[t].d);
		}
		dmax = fmax(dmax, net->seg[t].d);
	}
	*nout = m;
	/* Boundary inflow. */
	d_const(Bbc, 0, K);
	if (nd->bc == HCT_BC_FLOW && nd->value > 0)
		Bbc->v = nd->value;
	else if (nd->bc == HCT_BC_PRESSURE) {
		for (size_t k = 0; k < deg; k++) {
			double q = fabs(s->Q[net->adj[b0 + k]]), sg = w->isout[k] ? 1 : -1;
			Bbc->v += sg * q;
			if (K)
				Bbc->d[2 * k] = sg;
		}
		if (!(Bbc->v > 0))
			d_const(Bbc, 0, K);
	}
	*bin = Bbc->v;
	if (m == 0)
		return HCT_OK;
	double hbc = Bbc->v > 0 ? hct_netsolver_hbc(s, i) : 0;
	d_copy(Bin, Bbc, K);
	d_const(Rin, Bbc->v * hbc, K);
	for (size_t k = 0; K && k < K; k++)
		Rin->d[k] = Bbc->d[k] * hbc;
	if (K)
		Rin->d[2 * deg] = Bbc->v;
	for (size_t k = 0; k < deg; k++) {
		if (w->isout[k])
			continue;
		size_t t = net->adj[b0 + k];
		double q = fabs(s->Q[t]);
		Bin->v += q;
		Rin->v += q * H[t];
		if (K) {
			Bin->d[2 * k] += 1;
			Rin->d[2 * k] += H[t];
			Rin->d[2 * k + 1] += q;
		}
	}
	if (Bin->v > 0)
		d_div(Hcur, Rin, Bin, K);
	else
		d_const(Hcur, 0, K);
	/* Only a diverging iterate (a step of Newton's, or of a local
	 * relaxation) gets here with flows that overflow: an instability,
	 * which those solvers answer by a shorter step or their best
	 * iterate, not an error of the rule's input. */
	if (!isfinite(Hcur->v))
		return hct_error(HCT_EUNSTABLE, "node %ld: inflow hematocrit %g (inflow %g): the "
				 "iterate diverged", nd->id, Hcur->v, Bin->v);
	if (m == 1 || s->o.phasesep == HCT_PHASESEP_NONE) {
		for (size_t j = 0; j < m; j++)
			d_copy(&w->out[w->olist[j]], Hcur, K);
		return HCT_OK;
	}
	double dpar = nin ? dF : dmax;
	for (size_t j = 0; j + 1 < m; j++) {
		size_t ka = w->olist[j], ta = net->adj[b0 + ka];
		double db2 = 0;
		d_const(Qrest, 0, K);
		for (size_t jj = j + 1; jj < m; jj++) {
			size_t kb = w->olist[jj], tb = net->adj[b0 + kb];
			db2 += net->seg[tb].d * net->seg[tb].d;
			Qrest->v += fabs(s->Q[tb]);
			if (K)
				Qrest->d[2 * kb] = 1;
		}
		double db = sqrt(db2);
		d_const(Qa, fabs(s->Q[ta]), K);
		if (K)
			Qa->d[2 * ka] = 1;
		d_copy(P, Qrest, K);
		d_axpy(P, 1, Qa, K);
		struct dual *Ha = &w->out[ka];
		if (!(P->v > 0)) {
			d_copy(Ha, Hcur, K);
			dpar = db;
			continue;
		}
		d_div(FQB, Qa, P, K);
		d_div(FQBc, Qrest, P, K);
		double hf = Hcur->v < 0 ? 0 : Hcur->v > s->o.hd_cap ? s->o.hd_cap : Hcur->v;
		double gh = hf == Hcur->v ? 1 : 0;
		struct hct_phasesep_split ps;
		int st = hct_phasesep_eval(s->o.phasesep, net->seg[ta].d, db, dpar, hf,
					   fmin(FQB->v, 1), &ps);
		if (st)
			return hct_error_prefix(st, "node %ld: ", nd->id);
		if (s->lambda < 1) {
			/* continuation: (1 - lambda) FQB + lambda FQE */
			double l = s->lambda;
			ps.fqe = (1 - l) * FQB->v + l * ps.fqe;
			ps.fqe_c = (1 - l) * FQBc->v + l * ps.fqe_c;
			ps.dfqb = (1 - l) + l * ps.dfqb;
			ps.dhf *= l;
		}
		FQE->v = ps.fqe;
		FQEc->v = ps.fqe_c;
		for (size_t k = 0; k < K; k++) {
			FQE->d[k] = ps.dfqb * FQB->d[k] + gh * ps.dhf * Hcur->d[k];
			FQEc->d[k] = -FQE->d[k];
		}
		if (ps.fqe == 0)
			d_const(Ha, 0, K);
		else
			d_muldiv(Ha, Hcur, FQE, FQB, K);
		if (ps.fqe_c == 0)
			d_const(Hcur, 0, K);
		else
			d_muldiv(Hcur, Hcur, FQEc, FQBc, K);
		dpar = db;
	}
	d_copy(&w->out[w->olist[m - 1]], Hcur, K);
	return HCT_OK;
}

/* ---- residual and Jacobian ---------------------------------------------- */

/* The residual row of node i (flows current). */
double hct_netrules_res_node(const struct hct_netsolver *s, size_t i, const double *p)
{
	const struct hct_network *net = s->net;
	const struct hct_net_node *nd = &net->node[i];
	if (nd->bc == HCT_BC_PRESSURE)
		return p[i] - nd->value;
	double sum = nd->bc == HCT_BC_FLOW ? nd->value : 0;
	for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
		size_t t = net->adj[k];
		sum += net->seg[t].to == i ? s->Q[t] : -s->Q[t];
	}
	return sum;
}

/* The rows of the outflows of node i: H_t - rule_i(t) (flows current). */
int hct_netrules_res_rules(struct hct_netsolver *s, int wt, size_t i, const double *H, double *F)
{
	const struct hct_network *net = s->net;
	struct rule_ws *w = &s->ws[wt];
	size_t m;
	double bin;
	int st = hct_netrules_node_rule(s, w, i, H, false, &m, &bin);
	if (st)
		return st;
	for (size_t j = 0; j < m; j++) {
		size_t k = w->olist[j], t = net->adj[net->adj_ptr[i] + k];
		F[s->N + t] = H[t] - w->out[k].v;
	}
	return HCT_OK;
}

double *hct_netrules_jpos(struct hct_netsolver *s, double *val, size_t row, size_t col)
{
	sunindextype lo = s->rowptr[row], hi = s->rowptr[row + 1];
	while (lo < hi) {
		sunindextype m = lo + (hi - lo) / 2;
		if (s->colidx[m] < (sunindextype)col)
			lo = m + 1;
		else
			hi = m;
	}
	return &val[lo];  /* the pattern holds every column written */
}

/* d/du of sgn(Q_t)... added with weight g into row. */
static void add_absq(struct hct_netsolver *s, double *val, size_t row, size_t t, const double *p,
		     double g)
{
	const struct hct_net_segment *sg = &s->net->seg[t];
	double sigma = s->Q[t] < 0 ? -1 : 1, w = g * sigma;
	*hct_netrules_jpos(s, val, row, sg->from) += w * s->G[t];
	*hct_netrules_jpos(s, val, row, sg->to) -= w * s->G[t];
	*hct_netrules_jpos(s, val, row, s->N + t) += w * s->dG[t] * (p[sg->from] - p[sg->to]);
}

/* The Jacobian at u into val (CSR values of the fixed pattern); flows
 * are re-evaluated at u.  dhr (may be NULL) gets dF/dhr. */
/* Row i of the Jacobian, added into val (flows current). */
void hct_netrules_jac_node(struct hct_netsolver *s, size_t i, const double *p, double *val)
{
	const struct hct_network *net = s->net;
	if (net->node[i].bc == HCT_BC_PRESSURE) {
		*hct_netrules_jpos(s, val, i, i) = 1;
		return;
	}
	for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
		size_t t = net->adj[k];
		const struct hct_net_segment *sg = &net->seg[t];
		double w = sg->to == i ? 1 : -1;
		*hct_netrules_jpos(s, val, i, sg->from) += w * s->G[t];
		*hct_netrules_jpos(s, val, i, sg->to) -= w * s->G[t];
		*hct_netrules_jpos(s, val, i, s->N + t) += w * s->dG[t] * (p[sg->from] - p[sg->to]);
	}
}

/* The rows of the outflows of node i, added into val; their dF/dhr into
 * dhr (may be NULL). */
int hct_netrules_jac_rules(struct hct_netsolver *s, int wt, size_t i, const double *p,
			    const double *H, double *val, double *dhr)
{
	const struct hct_network *net = s->net;
	size_t m, b0 = net->adj_ptr[i], deg = net->adj_ptr[i + 1] - b0;
	struct rule_ws *w = &s->ws[wt];
	double bin;
	int st = hct_netrules_node_rule(s, w, i, H, true, &m, &bin);
	if (st)
		return st;
	for (size_t j = 0; j < m; j++) {
		size_t k = w->olist[j], t = net->adj[b0 + k], row = s->N + t;
		const double *d = w->out[k].d;
		*hct_netrules_jpos(s, val, row, row) += 1;
		for (size_t kk = 0; kk < deg; kk++) {
			size_t tt = net->adj[b0 + kk];
			if (d[2 * kk] != 0)
				add_absq(s, val, row, tt, p, -d[2 * kk]);
			if (d[2 * kk + 1] != 0)
				*hct_netrules_jpos(s, val, row, s->N + tt) -= d[2 * kk + 1];
		}
		if (dhr && !isnan(s->hr))
			dhr[row] = -d[2 * deg];
	}
	return HCT_OK;
}

/* The conductances of H and their derivatives into s->G, s->dG, on the
 * sweep's threads.  A law that fails reports its first segment, as one
 * thread would. */
int hct_netrules_eval_conductances(struct hct_netsolver *s, const double *H)
{
	struct hct_first_failure f;
	hct_first_failure_init(&f);
#pragma omp parallel for schedule(static) num_threads(s->nws) if (s->nws > 1)
	for (size_t k = 0; k < s->S; k++) {
		double qt, dqt;
		int st = hct_netrules_seg_law(s, k, H[k], &qt, &dqt, NULL);
		if (st) {
			hct_first_failure_note(&f, k, st);
			continue;
		}
		s->G[k] = s->c[k] * qt;
		s->dG[k] = s->c[k] * dqt;  /* for the sweep's local split */
	}
	return hct_first_failure_status(&f);
}

/* Contract in netrules.h. */
int hct_netrules_residual(struct hct_netsolver *s, const double *u, double *F)
{
	const double *p = u, *H = u + s->N;
	int st;
	if ((st = hct_netrules_eval_flows(s, p, H)))
		return st;
	for (size_t i = 0; i < s->N; i++)
		F[i] = hct_netrules_res_node(s, i, p);
	for (size_t i = 0; i < s->N; i++)
		if ((st = hct_netrules_res_rules(s, 0, i, H, F)))
			return st;
	return HCT_OK;
}


/* Contract in netrules.h. */
int hct_netrules_jacobian(struct hct_netsolver *s, const double *u, double *val, double *dhr)
{
	const double *p = u, *H = u + s->N;
	int st;
	if ((st = hct_netrules_eval_flows(s, p, H)))
		return st;
	memset(val, 0, s->nnz * sizeof *val);
	if (dhr)
		memset(dhr, 0, s->n * sizeof *dhr);
	for (size_t i = 0; i < s->N; i++)
		hct_netrules_jac_node(s, i, p, val);
	for (size_t i = 0; i < s->N; i++)
		if ((st = hct_netrules_jac_rules(s, 0, i, p, H, val, dhr)))
			return st;
	return HCT_OK;
}

/* ---- sparsity patterns ----------------------------------------------------- */

struct colbuf {
	sunindextype *v;
	size_t n, cap;
};

static int cb_push(struct colbuf *b, sunindextype c)
{
	if (b->n == b->cap) {
		size_t nc = b->cap ? 2 * b->cap : 1024;
		sunindextype *q = realloc(b->v, nc * sizeof *q);
		if (!q)
			return hct_error(HCT_ENOMEM, "out of memory for the Jacobian pattern");
		b->v = q;
		b->cap = nc;
	}
	b->v[b->n++] = c;
	return HCT_OK;
}

static int cmp_idx(const void *a, const void *b)
{
	sunindextype x = *(const sunindextype *)a, y = *(const sunindextype *)b;
	return (x > y) - (x < y);
}

/* Add column c to the row under construction, once (mark holds the row
 * stamp of each column). */
static int add_col(struct colbuf *b, size_t *mark, size_t stamp, size_t c)
{
	if (mark[c] == stamp)
		return HCT_OK;
	mark[c] = stamp;
	return cb_push(b, (sunindextype)c);
}

/* Contract in netrules.h.  The pattern is fixed for the whole solve, so
 * that KLU's symbolic analysis is done once and flow reversal never
 * changes it. */
int hct_netrules_pattern(struct hct_netsolver *s)
{
	const struct hct_network *net = s->net;
	struct colbuf b = {0};
	size_t *mark = malloc(s->n * sizeof *mark);
	int st = HCT_OK;
	s->rowptr = malloc((s->n + 1) * sizeof *s->rowptr);
	if (!mark || !s->rowptr) {
		free(mark);
		return hct_error(HCT_ENOMEM, "out of memory for the Jacobian pattern");
	}
	for (size_t i = 0; i < s->n; i++)
		mark[i] = SIZE_MAX;
	for (size_t r = 0; r < s->n && !st; r++) {
		size_t start = b.n;
		s->rowptr[r] = (sunindextype)start;
		if (r < s->N) {
			st = add_col(&b, mark, r, r);
			if (net->node[r].bc != HCT_BC_PRESSURE)
				for (size_t k = net->adj_ptr[r]; k < net->adj_ptr[r + 1] && !st; k++) {
					size_t t = net->adj[k];
					if ((st = add_col(&b, mark, r, net->seg[t].from)) ||
					    (st = add_col(&b, mark, r, net->seg[t].to)))
						break;
					st = add_col(&b, mark, r, s->N + t);
				}
		} else {
			size_t t = r - s->N, ends[2] = {net->seg[t].from, net->seg[t].to};
			st = add_col(&b, mark, r, r);
			for (int e = 0; e < 2 && !st; e++)
				for (size_t k = net->adj_ptr[ends[e]]; k < net->adj_ptr[ends[e] + 1];
				     k++) {
					size_t tt = net->adj[k];
					if ((st = add_col(&b, mark, r, s->N + tt)) ||
					    (st = add_col(&b, mark, r, net->seg[tt].from)) ||
					    (st = add_col(&b, mark, r, net->seg[tt].to)))
						break;
				}
		}
		if (!st)
			qsort(b.v + start, b.n - start, sizeof *b.v, cmp_idx);
	}
	free(mark);
	if (st) {
		free(b.v);
		return st;
	}
	s->rowptr[s->n] = (sunindextype)b.n;
	s->colidx = b.v;
	s->nnz = b.n;
	return HCT_OK;
}

/* ---- the linear flow problem ------------------------------------------- */

/* The fixed point's pressure solves: conjugate gradients preconditioned
 * with the last factorisation of the Laplacian, to this relative
 * residual in at most this many iterations, else a factorisation (and
 * the next solve factors at once).  Near convergence the conductances
 * move on a few segments only, a perturbation of low rank that a few
 * iterations resolve, so most factorisations are saved. */
#define CG_RTOL 1e-13
#define CG_MAXIT 6


/* Contract in netrules.h: CHOLMOD on the pressure Laplacian, with lagged
 * by conjugate gradients (hct_laplace_solve_cg). */
int hct_netrules_solve_pressure(struct hct_netsolver *s, const double *H, double *p, bool lagged)
{
	const struct hct_network *net = s->net;
	int st;
	if ((st = hct_netrules_eval_conductances(s, H)))
		return st;
	for (size_t i = 0; i < s->N; i++) {
		const struct hct_net_node *nd = &net->node[i];
		s->nb[i] = nd->bc == HCT_BC_FLOW ? nd->value : 0;
		s->npbc[i] = nd->value;
	}
	if (lagged && hct_laplace_factored(s->lap) && !s->cg_refactor) {
		int it;
		st = hct_laplace_solve_cg(s->lap, s->G, s->nb, s->npbc, p, CG_RTOL, CG_MAXIT, &it);
		s->cg_iters += it;
		/* a breakdown of the iteration (HCT_EUNSTABLE) is the lagged
		 * preconditioner's failure, not the problem's: the
		 * factorisation decides, as when it did not converge */
		if (st == HCT_EUNSTABLE)
			st = HCT_ENOCONV;
		if (st != HCT_ENOCONV && st != HCT_OK)
			return hct_error_prefix(st, "the linear flow problem: ");
		s->cg_refactor = st == HCT_ENOCONV;
	} else {
		s->cg_refactor = false;
		st = HCT_ENOCONV;
	}
	if (st == HCT_ENOCONV) {
		if ((st = hct_laplace_factor(s->lap, s->G)) ||
		    (st = hct_laplace_solve(s->lap, s->nb, s->npbc, p)))
			return hct_error_prefix(st, "the linear flow problem: ");
		s->factorisations++;
	}
	for (size_t i = 0; i < s->N; i++)
		if (!isfinite(p[i]))
			return hct_error(HCT_EUNSTABLE, "the linear flow problem is singular: "
					 "pressure at node %ld is not finite", net->node[i].id);
	return HCT_OK;
}

/* ---- workspaces ----------------------------------------------------------- */

/* The sweep runs on more threads (opts.threads) from this many nodes:
 * below, a second thread gains nothing measurable. */
#define SWEEP_PAR_NODES 4096
/* Most threads opts.threads = 0 takes: each has a workspace of the
 * relaxation of the size of the system (peak RSS at 1e5 segments, seed
 * 2: 185 MB on one thread, 192 on two), and a level of 124 nodes keeps
 * no more than a few busy. */
#define SWEEP_AUTO_THREADS 8

/* Contract in netrules.h. */
int hct_netrules_threads(int threads, size_t N)
{
	int nt = threads > 0 ? threads : omp_get_max_threads();
	if (threads == 0 && nt > SWEEP_AUTO_THREADS)
		nt = SWEEP_AUTO_THREADS;
	if (nt < 1 || N < SWEEP_PAR_NODES)
		nt = 1;
	return nt;
}

/* Contract in netrules.h. */
int hct_netrules_ws_alloc(struct hct_netsolver *s, int threads)
{
	const struct hct_network *net = s->net;
	const size_t ndual = 11 + net->maxdeg, m = net->maxdeg + 1;
	const int nt = hct_netrules_threads(threads, s->N);
	if (!(s->ws = calloc((size_t)nt, sizeof *s->ws)))
		return HCT_ENOMEM;
	s->nws = nt;
	for (int t = 0; t < nt; t++) {
		struct rule_ws *w = &s->ws[t];
		w->tmp = malloc(ndual * sizeof *w->tmp);
		w->pool = malloc(ndual * s->maxK * sizeof *w->pool);
		w->isout = malloc(m);
		w->olist = malloc(m * sizeof *w->olist);
		w->mat = malloc(m * m * sizeof *w->mat);
		w->rhs = malloc(m * sizeof *w->rhs);
		if (!w->tmp || !w->pool || !w->isout || !w->olist || !w->mat || !w->rhs)
			return HCT_ENOMEM;
		for (size_t k = 0; k < ndual; k++)
			w->tmp[k].d = w->pool + k * s->maxK;
		w->out = w->tmp + 11;  /* one per incident segment */
	}
	return HCT_OK;
}

/* Contract in netrules.h. */
void hct_netrules_ws_free(struct hct_netsolver *s)
{
	for (int t = 0; s->ws && t < s->nws; t++) {
		free(s->ws[t].tmp);
		free(s->ws[t].pool);
		free(s->ws[t].isout);
		free(s->ws[t].olist);
		free(s->ws[t].mat);
		free(s->ws[t].rhs);
	}
	free(s->ws);
	s->ws = NULL;
}
