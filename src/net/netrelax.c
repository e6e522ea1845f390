/* netrelax.c — the network fixed point's local relaxation of stalled
 * spots (netrelax.h).
 *
 * On meshes the fixed point spends most of its iterations with the
 * residual confined to a few segments: a daughter vessel at the cut-off of
 * phase separation, whose hematocrit, viscosity and flow chase one
 * another through a loop of the mesh, while the rest has converged.  The
 * steady state there often has the flow of that vessel reversed; Anderson
 * mixing keeps pulling the iterate back to the near-solution on the side
 * it started.
 *
 * The fixed point therefore watches its own progress (hct_netrelax_watch): when
 * the largest change of a hematocrit has not fallen tenfold in
 * RELAX_WINDOW iterations and the segments changing by more than a tenth
 * of it are few, it stops, and the network within opts.relax_radius
 * segments of them is relaxed to its own steady state with the rest held
 * fixed: pseudo-transient continuation of the full equations on that
 * region (subptc.h), i.e. implicit Euler in the relaxation
 * dH/dt = rule(H) - H with the flows in balance, which follows a flow
 * through its reversal.
 *
 * Relaxed once, such a spot is driven off again by the rest of the
 * network, again and again.  So from then on it is eliminated (nonlinear
 * elimination, subptc.h): every evaluation of the fixed point ends with
 * the region solved at the new surroundings, and the fixed point runs on
 * the rest, where the map is tame.  A fixed point of that map is a
 * solution of the whole system: the region's pressures solve the same
 * linear equations as the global ones, at the same conductances and
 * boundary.  Later stalls add their spots to the region, and a stall
 * inside it (its boundary drives it) widens the region by two segments;
 * the Anderson history starts afresh each time, since the map has
 * changed.
 *
 * The window (RELAX_WINDOW) and the largest spot (RELAX_MAXBAD) were
 * tuned on honeycombs of 1e4 and 1e5 segments, together with the
 * fixed point's handover to Newton (netmethod.c): shorter windows
 * relax too early, longer ones waste iterations circling, and spots of
 * up to 1024 segments catch the stalls that smaller caps missed.
 */
#include "net/netrelax.h"
#include "net/netrules.h"
#include "core/mem.h"
#include "core/status.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#define RELAX_WINDOW 8
#define RELAX_MAXBAD 1024
#define RELAX_MAXSTEPS 100
#define RELAX_MINSTEPS 5

static int relax_region(struct hct_netsolver *s);
static void relax_region_clear(struct hct_netsolver *s);

/* Most unknowns the eliminated region may have (a spot more is left to
 * Anderson): a tenth of the system, and at least what a few spots of the
 * default radius take on a small network. */
static size_t relax_maxunknowns(const struct hct_netsolver *s)
{
	return s->n / 10 > 4096 ? s->n / 10 : 4096;
}

/* The arrays of the relaxation, at the first stall: those missing (an
 * earlier attempt may have failed half-way), the workspace last, so that
 * rx->sub says they are all there. */
static int relax_alloc(struct hct_netsolver *s)
{
	struct hct_netrelax *rx = s->relax;
#define RELAX_GET(p, count, init)                                              \
	do {                                                                   \
		if (!(p) && !((p) = init((count), sizeof *(p))))               \
			return hct_error(HCT_ENOMEM, "out of memory for the local " \
					 "relaxation");                        \
	} while (0)
	RELAX_GET(rx->st_H, s->S, calloc);
	RELAX_GET(rx->r_seed, s->S, calloc);
	RELAX_GET(rx->rdist, s->N, calloc);
	RELAX_GET(rx->rcomp, s->N, calloc);
	RELAX_GET(rx->rnode, s->N, calloc);
	RELAX_GET(rx->rtmp, s->N, calloc);
	RELAX_GET(rx->ridx, s->n, calloc);
	RELAX_GET(rx->rshift, s->n, calloc);
	RELAX_GET(rx->rseg, s->S, calloc);
	RELAX_GET(rx->rmark, s->S, calloc);
#undef RELAX_GET
	for (size_t i = 0; i < s->N; i++)
		rx->rdist[i] = rx->rcomp[i] = -1;
	struct hct_subptc **sub = calloc((size_t)s->nws, sizeof *sub);
	if (!sub)
		return hct_error(HCT_ENOMEM, "out of memory for the local relaxation");
	for (int t = 0; t < s->nws; t++) {
		int st = hct_subptc_alloc(s->n, s->nnz, &sub[t]);
		if (st) {
			while (t--)
				hct_subptc_free(sub[t]);
			free(sub);
			return st;
		}
	}
	rx->sub = sub;
	return HCT_OK;
}

/* Contract in netrelax.h. */
int hct_netrelax_watch(struct hct_netsolver *s, const double *H, const double *g, bool *stop)
{
	struct hct_netrelax *rx = s->relax;
	double mx = 0;
	*stop = false;
	for (size_t k = 0; k < s->S; k++)
		mx = fmax(mx, fabs(g[k] - H[k]));
	if (mx < 0.1 * rx->st_ref) {
		rx->st_ref = mx;
		rx->st_since = 0;
		return HCT_OK;
	}
	if (++rx->st_since < RELAX_WINDOW)
		return HCT_OK;
	rx->st_since = 0;
	rx->st_ref = mx;
	size_t nbad = 0;
	for (size_t k = 0; k < s->S; k++)
		nbad += fabs(g[k] - H[k]) > 0.1 * mx;
	if (nbad == 0 || nbad > RELAX_MAXBAD)
		return HCT_OK;  /* nothing to relax, or not a spot: let Anderson go on */
	int st;
	if (!rx->sub && (st = relax_alloc(s)))
		return st;
	/* The spot joins the region (2 marks the new seeds), unless the
	 * region would grow too large.  A spot inside the region already is
	 * one its boundary drives: the region grows by two segments all
	 * round. */
	size_t nnew = 0;
	for (size_t k = 0; k < s->S; k++)
		if (fabs(g[k] - H[k]) > 0.1 * mx && !rx->r_seed[k]) {
			rx->r_seed[k] = 2;
			nnew++;
		}
	const long r0 = rx->r_radius;
	if (!nnew && hct_netrelax_active(rx))
		rx->r_radius = r0 + 2 <= HCT_NETRELAX_MAXRADIUS ? r0 + 2 : r0;
	if (!nnew && rx->r_radius == r0)
		return HCT_OK;
	st = relax_region(s);
	bool fits = !st && rx->nridx <= relax_maxunknowns(s);
	for (size_t k = 0; k < s->S; k++)
		if (rx->r_seed[k] == 2)
			rx->r_seed[k] = fits;
	if (!fits)
		rx->r_radius = r0;
	if (!fits && (st || (st = relax_region(s))))
		return st;
	if (!fits)
		return HCT_OK;
	memcpy(rx->st_H, H, s->S * sizeof *H);
	rx->stalled = true;
	*stop = true;
	return HCT_OK;
}

/* Room for n parts (and the sentinel part n). */
static int relax_parts(struct hct_netrelax *rx, size_t n)
{
	int st;
	if (n <= rx->ccap)
		return HCT_OK;
	if ((st = hct_mem_resize((void **)&rx->part, n + 1, sizeof *rx->part,
				 "the local relaxation")))
		return st;
	rx->ccap = n;
	return HCT_OK;
}

/* The region around the segments marked in r_seed: nodes within
 * opts.relax_radius (their pressures are unknowns), the segments incident
 * to them (hematocrits), and for the rules of those segments the nodes
 * one further and every segment incident to the lot (flows).  Its
 * connected parts (over all of these nodes) share no unknown and no row:
 * each is solved on its own, and one that is already solved costs one
 * evaluation of its residual. */
static int relax_region(struct hct_netsolver *s)
{
	struct hct_netrelax *rx = s->relax;
	const struct hct_network *net = s->net;
	const long R = rx->r_radius;
	size_t head = 0, tail = 0;
	relax_region_clear(s);
	for (size_t k = 0; k < s->S; k++) {
		if (!rx->r_seed[k])
			continue;
		size_t e[2] = {net->seg[k].from, net->seg[k].to};
		for (int j = 0; j < 2; j++)
			if (rx->rdist[e[j]] < 0) {
				rx->rdist[e[j]] = 0;
				rx->rnode[tail++] = e[j];
			}
	}
	while (head < tail) {
		size_t i = rx->rnode[head++];
		if (rx->rdist[i] > R)
			continue;
		for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++) {
			const struct hct_net_segment *sg = &net->seg[net->adj[b]];
			size_t o = sg->from == i ? sg->to : sg->from;
			if (rx->rdist[o] < 0) {
				rx->rdist[o] = rx->rdist[i] + 1;
				rx->rnode[tail++] = o;
			}
		}
	}
	rx->nrall = tail;
	int st = relax_parts(rx, tail);
	if (st)
		return st;
	/* The parts, breadth-first over the region's nodes into rtmp, each
	 * with its nodes within the radius first. */
	size_t pos = 0;
	rx->ncomp = 0;
	for (size_t r = 0; r < tail; r++) {
		if (rx->rcomp[rx->rnode[r]] >= 0)
			continue;
		const size_t c = rx->ncomp++, start = pos;
		rx->rcomp[rx->rnode[r]] = (long)c;
		rx->rtmp[pos++] = rx->rnode[r];
		for (size_t h = start; h < pos; h++) {
			size_t i = rx->rtmp[h];
			for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++) {
				const struct hct_net_segment *sg = &net->seg[net->adj[b]];
				size_t o = sg->from == i ? sg->to : sg->from;
				if (rx->rdist[o] >= 0 && rx->rcomp[o] < 0) {
					rx->rcomp[o] = (long)c;
					rx->rtmp[pos++] = o;
				}
			}
		}
		size_t in = start;
		for (size_t h = start; h < pos; h++)
			if (rx->rdist[rx->rtmp[h]] <= R) {
				size_t t = rx->rtmp[in];
				rx->rtmp[in++] = rx->rtmp[h];
				rx->rtmp[h] = t;
			}
		rx->part[c].node = start;
		rx->part[c].in = in - start;
	}
	rx->part[rx->ncomp].node = pos;
	size_t *t = rx->rnode;
	rx->rnode = rx->rtmp;
	rx->rtmp = t;
	rx->nridx = rx->nrseg = 0;
	for (size_t c = 0; c < rx->ncomp; c++) {
		rx->part[c].idx = rx->nridx;
		rx->part[c].seg = rx->nrseg;
		rx->part[c].dt = 1;
		rx->part[c].max = RELAX_MAXSTEPS;
		rx->part[c].keep = NULL;
		for (size_t r = rx->part[c].node; r < rx->part[c].node + rx->part[c].in; r++) {
			rx->ridx[rx->nridx] = rx->rnode[r];
			rx->rshift[rx->nridx++] = 0;
		}
		for (size_t r = rx->part[c].node; r < rx->part[c + 1].node; r++) {
			const bool inner = r < rx->part[c].node + rx->part[c].in;
			size_t i = rx->rnode[r];
			for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++) {
				size_t k = net->adj[b];
				if (inner && !(rx->rmark[k] & 1)) {
					rx->rmark[k] |= 1;
					rx->ridx[rx->nridx] = s->N + k;
					rx->rshift[rx->nridx++] = 1;
				}
				if (!(rx->rmark[k] & 2)) {
					rx->rmark[k] |= 2;
					rx->rseg[rx->nrseg++] = k;
				}
			}
		}
	}
	rx->part[rx->ncomp].idx = rx->nridx;
	rx->part[rx->ncomp].seg = rx->nrseg;
	return HCT_OK;
}

static void relax_region_clear(struct hct_netsolver *s)
{
	struct hct_netrelax *rx = s->relax;
	if (!hct_netrelax_active(rx))
		return;
	for (size_t r = 0; r < rx->nrall; r++)
		rx->rdist[rx->rnode[r]] = rx->rcomp[rx->rnode[r]] = -1;
	for (size_t q = 0; q < rx->nrseg; q++)
		rx->rmark[rx->rseg[q]] = 0;
	for (size_t c = 0; c < rx->ncomp; c++) {
		hct_subptc_part_free(rx->part[c].keep);
		rx->part[c].keep = NULL;
	}
	rx->nrall = rx->nridx = rx->nrseg = rx->ncomp = 0;
}

/* Contract in netrelax.h. */
void hct_netrelax_reset(struct hct_netsolver *s)
{
	struct hct_netrelax *rx = s->relax;
	relax_region_clear(s);
	rx->r_radius = s->o.relax_radius;
	if (rx->r_seed)
		memset(rx->r_seed, 0, s->S);
}

/* One part of the region, the context of the callbacks, and the thread
 * that solves it. */
struct relax_part {
	struct hct_netsolver *s;
	size_t c;
	int t;
};

static int relax_residual(void *ctx, const double *u, double *F)
{
	const struct relax_part *pt = ctx;
	struct hct_netsolver *s = pt->s;
	const struct hct_netrelax *rx = s->relax;
	const size_t c = pt->c, n0 = rx->part[c].node;
	const double *p = u, *H = u + s->N;
	int st;
	for (size_t q = rx->part[c].seg; q < rx->part[c + 1].seg; q++)
		if ((st = hct_netrules_eval_flow(s, rx->rseg[q], p, H)))
			return st;
	for (size_t r = n0; r < n0 + rx->part[c].in; r++)
		F[rx->rnode[r]] = hct_netrules_res_node(s, rx->rnode[r], p);
	for (size_t r = n0; r < rx->part[c + 1].node; r++)
		if ((st = hct_netrules_res_rules(s, pt->t, rx->rnode[r], H, F)))
			return st;
	return HCT_OK;
}

static void zero_row(const struct hct_netsolver *s, double *val, size_t row)
{
	for (sunindextype q = s->rowptr[row]; q < s->rowptr[row + 1]; q++)
		val[q] = 0;
}

static int relax_jacobian(void *ctx, const double *u, double *val)
{
	const struct relax_part *pt = ctx;
	struct hct_netsolver *s = pt->s;
	const struct hct_netrelax *rx = s->relax;
	const size_t c = pt->c, n0 = rx->part[c].node;
	const double *p = u, *H = u + s->N;
	int st;
	for (size_t q = rx->part[c].seg; q < rx->part[c + 1].seg; q++) {
		if ((st = hct_netrules_eval_flow(s, rx->rseg[q], p, H)))
			return st;
		zero_row(s, val, s->N + rx->rseg[q]);
	}
	for (size_t r = n0; r < n0 + rx->part[c].in; r++) {
		zero_row(s, val, rx->rnode[r]);
		hct_netrules_jac_node(s, rx->rnode[r], p, val);
	}
	for (size_t r = n0; r < rx->part[c + 1].node; r++)
		if ((st = hct_netrules_jac_rules(s, pt->t, rx->rnode[r], p, H, val, NULL)))
			return st;
	return HCT_OK;
}

/* Solve the region's equations at u (pressures and hematocrits), the
 * rest held fixed, part by part, each from pseudo-time step 1 or (warm)
 * where its last solve ended; u updated to the best iterates.  *all:
 * every part reached the tolerance. */
static int relax_solve(struct hct_netsolver *s, const double *fscale, double *u, bool warm,
		       bool *all)
{
	struct hct_netrelax *rx = s->relax;
	bool every = true;
	long steps = 0;
	struct hct_first_failure f;
	hct_first_failure_init(&f);
	/* The parts share no unknown, no row and no flow: on the sweep's
	 * threads, each its own workspace, the same bits as on one. */
#pragma omp parallel for schedule(dynamic, 1) num_threads(s->nws) \
	if (s->nws > 1 && rx->ncomp > 1) reduction(+ : steps) reduction(&& : every)
	for (size_t c = 0; c < rx->ncomp; c++) {
		struct relax_part pt = {s, c, omp_get_thread_num()};
		const struct hct_subptc_problem pb = {
			.n = s->n, .rowptr = s->rowptr, .colidx = s->colidx,
			.fscale = fscale,
			.residual = relax_residual, .jacobian = relax_jacobian, .ctx = &pt};
		const struct hct_subptc_opts o = {
			.dt0 = warm ? rx->part[c].dt : 1, .dt_min = 1, .tol = s->o.tol,
			.maxsteps = warm ? rx->part[c].max : RELAX_MAXSTEPS,
			.keep = &rx->part[c].keep};
		struct hct_subptc_stats rs;
		const size_t a0 = rx->part[c].idx;
		int st = hct_subptc_solve(rx->sub[pt.t], &pb, rx->ridx + a0, rx->rshift + a0,
					  rx->part[c + 1].idx - a0, u, &o, &rs);
		steps += rs.steps;
		rx->part[c].dt = rs.dt;
		every = every && rs.converged;
		/* A part that does not reach the tolerance (its surroundings
		 * admit no steady state of it near the last) gets half the
		 * steps next time, down to RELAX_MINSTEPS: it still moves
		 * towards one, but no longer costs 100 steps an evaluation.
		 * One that does, in an elimination or a relaxation, gets the
		 * full budget back. */
		if (rs.converged)
			rx->part[c].max = RELAX_MAXSTEPS;
		else if (warm)
			rx->part[c].max = rx->part[c].max / 2 > RELAX_MINSTEPS ? rx->part[c].max / 2
									     : RELAX_MINSTEPS;
		/* A step into a law's domain error or a singular block ends
		 * the part's relaxation at its best iterate, which the fixed
		 * point takes up. */
		if (st && st != HCT_EDOMAIN && st != HCT_EUNSTABLE)
			hct_first_failure_note(&f, c, st);
	}
	rx->relax_steps += steps;
	*all = every;
	return hct_first_failure_status(&f);
}

/* Contract in netrelax.h. */
int hct_netrelax_run(struct hct_netsolver *s, const double *fscale, double *u, double *h)
{
	struct hct_netrelax *rx = s->relax;
	double *H = u + s->N;
	bool all;
	int st;
	for (size_t k = 0; k < s->S; k++)
		H[k] = rx->st_H[k] < 0 ? 0 : rx->st_H[k];
	if ((st = hct_netrules_solve_pressure(s, H, u, false)) ||
	    (st = relax_solve(s, fscale, u, false, &all)))
		return st;
	rx->relax_solves++;
	rx->relax_converged += all;
	rx->r_all = all;
	for (size_t k = 0; k < s->S; k++)
		h[k] = H[k] < 0 ? 0 : H[k];
	return HCT_OK;
}

/* The region eliminated from the fixed point's map G(Hin): its equations
 * solved at the pressures of Hin (u) with the rest at the swept
 * hematocrits g, the region's hematocrits into g.  The solve starts from
 * the region's part of Hin, which Anderson made of earlier solutions of
 * the region, and at the pseudo-time step where the last one ended
 * (Newton's, if it converged): from one evaluation to the next the
 * surroundings change little, and this start takes a few times fewer
 * pseudo-transient steps than the swept values at dt = 1. */
int hct_netrelax_eliminate(struct hct_netsolver *s, const double *fscale, const double *Hin,
			   double *u, double *g)
{
	struct hct_netrelax *rx = s->relax;
	double *H = u + s->N;
	bool all;
	memcpy(H, g, s->S * sizeof *g);
	for (size_t a = 0; a < rx->nridx; a++)
		if (rx->ridx[a] >= s->N) {
			size_t k = rx->ridx[a] - s->N;
			H[k] = Hin[k] < 0 ? 0 : Hin[k];
		}
	int st = relax_solve(s, fscale, u, true, &all);
	if (st)
		return st;
	rx->r_all = all;
	for (size_t a = 0; a < rx->nridx; a++)
		if (rx->ridx[a] >= s->N) {
			size_t k = rx->ridx[a] - s->N;
			g[k] = H[k] < 0 ? 0 : H[k];
		}
	return HCT_OK;
}

/* Contract in netrelax.h. */
int hct_netrelax_alloc(struct hct_netsolver *s, struct hct_netrelax **out)
{
	struct hct_netrelax *rx = calloc(1, sizeof *rx);
	*out = rx;
	if (!rx)
		return HCT_ENOMEM;
	rx->r_radius = s->o.relax_radius;
	return HCT_OK;
}

/* Contract in netrelax.h. */
void hct_netrelax_free(struct hct_netsolver *s)
{
	struct hct_netrelax *rx = s->relax;
	if (!rx)
		return;
	relax_region_clear(s);
	free(rx->st_H);
	free(rx->r_seed);
	for (int t = 0; rx->sub && t < s->nws; t++)
		hct_subptc_free(rx->sub[t]);
	free(rx->sub);
	free(rx->rdist);
	free(rx->rcomp);
	free(rx->rnode);
	free(rx->rtmp);
	free(rx->part);
	free(rx->ridx);
	free(rx->rshift);
	free(rx->rseg);
	free(rx->rmark);
	free(rx);
	s->relax = NULL;
}
