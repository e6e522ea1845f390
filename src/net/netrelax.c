/* netrelax.c — the network fixed point's local relaxation of stalled
 * spots (netsolver_impl.h).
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
 * fixed point's handover to Newton (network_solve.c): shorter windows
 * relax too early, longer ones waste iterations circling, and spots of
 * up to 1024 segments catch the stalls that smaller caps missed.
 */
#include "net/netsolver_impl.h"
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
 * s->sub says they are all there. */
static int relax_alloc(struct hct_netsolver *s)
{
#define RELAX_GET(p, count, init)                                              \
	do {                                                                   \
		if (!(p) && !((p) = init((count), sizeof *(p))))               \
			return hct_error(HCT_ENOMEM, "out of memory for the local " \
					 "relaxation");                        \
	} while (0)
	RELAX_GET(s->st_H, s->S, calloc);
	RELAX_GET(s->r_seed, s->S, calloc);
	RELAX_GET(s->rdist, s->N, calloc);
	RELAX_GET(s->rcomp, s->N, calloc);
	RELAX_GET(s->rnode, s->N, calloc);
	RELAX_GET(s->rtmp, s->N, calloc);
	RELAX_GET(s->ridx, s->n, calloc);
	RELAX_GET(s->rshift, s->n, calloc);
	RELAX_GET(s->rseg, s->S, calloc);
	RELAX_GET(s->rmark, s->S, calloc);
#undef RELAX_GET
	for (size_t i = 0; i < s->N; i++)
		s->rdist[i] = s->rcomp[i] = -1;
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
	s->sub = sub;
	return HCT_OK;
}

/* Contract in netsolver_impl.h. */
bool hct_netrelax_watch(struct hct_netsolver *s, const double *H, const double *g)
{
	double mx = 0;
	for (size_t k = 0; k < s->S; k++)
		mx = fmax(mx, fabs(g[k] - H[k]));
	if (mx < 0.1 * s->st_ref) {
		s->st_ref = mx;
		s->st_since = 0;
		return false;
	}
	if (++s->st_since < RELAX_WINDOW)
		return false;
	s->st_since = 0;
	s->st_ref = mx;
	size_t nbad = 0;
	for (size_t k = 0; k < s->S; k++)
		nbad += fabs(g[k] - H[k]) > 0.1 * mx;
	if (nbad == 0 || nbad > RELAX_MAXBAD)
		return false;  /* nothing to relax, or not a spot: let Anderson go on */
	int st;
	if (!s->sub && (st = relax_alloc(s))) {
		hct_netsolver_cb_status(s, st);
		return true;
	}
	/* The spot joins the region (2 marks the new seeds), unless the
	 * region would grow too large.  A spot inside the region already is
	 * one its boundary drives: the region grows by two segments all
	 * round. */
	size_t nnew = 0;
	for (size_t k = 0; k < s->S; k++)
		if (fabs(g[k] - H[k]) > 0.1 * mx && !s->r_seed[k]) {
			s->r_seed[k] = 2;
			nnew++;
		}
	const long r0 = s->r_radius;
	if (!nnew && hct_netrelax_active(s))
		s->r_radius = r0 + 2 <= HCT_NETRELAX_MAXRADIUS ? r0 + 2 : r0;
	if (!nnew && s->r_radius == r0)
		return false;
	st = relax_region(s);
	bool fits = !st && s->nridx <= relax_maxunknowns(s);
	for (size_t k = 0; k < s->S; k++)
		if (s->r_seed[k] == 2)
			s->r_seed[k] = fits;
	if (!fits)
		s->r_radius = r0;
	if (!fits && (st || (st = relax_region(s)))) {
		hct_netsolver_cb_status(s, st);
		return true;
	}
	if (!fits)
		return false;
	memcpy(s->st_H, H, s->S * sizeof *H);
	s->stalled = true;
	return true;
}

/* Room for n parts (and the sentinel part n). */
static int relax_parts(struct hct_netsolver *s, size_t n)
{
	int st;
	if (n <= s->ccap)
		return HCT_OK;
	if ((st = hct_mem_resize((void **)&s->part, n + 1, sizeof *s->part,
				 "the local relaxation")))
		return st;
	s->ccap = n;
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
	const struct hct_network *net = s->net;
	const long R = s->r_radius;
	size_t head = 0, tail = 0;
	relax_region_clear(s);
	for (size_t k = 0; k < s->S; k++) {
		if (!s->r_seed[k])
			continue;
		size_t e[2] = {net->seg[k].from, net->seg[k].to};
		for (int j = 0; j < 2; j++)
			if (s->rdist[e[j]] < 0) {
				s->rdist[e[j]] = 0;
				s->rnode[tail++] = e[j];
			}
	}
	while (head < tail) {
		size_t i = s->rnode[head++];
		if (s->rdist[i] > R)
			continue;
		for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++) {
			const struct hct_net_segment *sg = &net->seg[net->adj[b]];
			size_t o = sg->from == i ? sg->to : sg->from;
			if (s->rdist[o] < 0) {
				s->rdist[o] = s->rdist[i] + 1;
				s->rnode[tail++] = o;
			}
		}
	}
	s->nrall = tail;
	int st = relax_parts(s, tail);
	if (st)
		return st;
	/* The parts, breadth-first over the region's nodes into rtmp, each
	 * with its nodes within the radius first. */
	size_t pos = 0;
	s->ncomp = 0;
	for (size_t r = 0; r < tail; r++) {
		if (s->rcomp[s->rnode[r]] >= 0)
			continue;
		const size_t c = s->ncomp++, start = pos;
		s->rcomp[s->rnode[r]] = (long)c;
		s->rtmp[pos++] = s->rnode[r];
		for (size_t h = start; h < pos; h++) {
			size_t i = s->rtmp[h];
			for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++) {
				const struct hct_net_segment *sg = &net->seg[net->adj[b]];
				size_t o = sg->from == i ? sg->to : sg->from;
				if (s->rdist[o] >= 0 && s->rcomp[o] < 0) {
					s->rcomp[o] = (long)c;
					s->rtmp[pos++] = o;
				}
			}
		}
		size_t in = start;
		for (size_t h = start; h < pos; h++)
			if (s->rdist[s->rtmp[h]] <= R) {
				size_t t = s->rtmp[in];
				s->rtmp[in++] = s->rtmp[h];
				s->rtmp[h] = t;
			}
		s->part[c].node = start;
		s->part[c].in = in - start;
	}
	s->part[s->ncomp].node = pos;
	size_t *t = s->rnode;
	s->rnode = s->rtmp;
	s->rtmp = t;
	s->nridx = s->nrseg = 0;
	for (size_t c = 0; c < s->ncomp; c++) {
		s->part[c].idx = s->nridx;
		s->part[c].seg = s->nrseg;
		s->part[c].dt = 1;
		s->part[c].max = RELAX_MAXSTEPS;
		s->part[c].keep = NULL;
		for (size_t r = s->part[c].node; r < s->part[c].node + s->part[c].in; r++) {
			s->ridx[s->nridx] = s->rnode[r];
			s->rshift[s->nridx++] = 0;
		}
		for (size_t r = s->part[c].node; r < s->part[c + 1].node; r++) {
			const bool inner = r < s->part[c].node + s->part[c].in;
			size_t i = s->rnode[r];
			for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++) {
				size_t k = net->adj[b];
				if (inner && !(s->rmark[k] & 1)) {
					s->rmark[k] |= 1;
					s->ridx[s->nridx] = s->N + k;
					s->rshift[s->nridx++] = 1;
				}
				if (!(s->rmark[k] & 2)) {
					s->rmark[k] |= 2;
					s->rseg[s->nrseg++] = k;
				}
			}
		}
	}
	s->part[s->ncomp].idx = s->nridx;
	s->part[s->ncomp].seg = s->nrseg;
	return HCT_OK;
}

static void relax_region_clear(struct hct_netsolver *s)
{
	if (!hct_netrelax_active(s))
		return;
	for (size_t r = 0; r < s->nrall; r++)
		s->rdist[s->rnode[r]] = s->rcomp[s->rnode[r]] = -1;
	for (size_t q = 0; q < s->nrseg; q++)
		s->rmark[s->rseg[q]] = 0;
	for (size_t c = 0; c < s->ncomp; c++) {
		hct_subptc_part_free(s->part[c].keep);
		s->part[c].keep = NULL;
	}
	s->nrall = s->nridx = s->nrseg = s->ncomp = 0;
}

/* Contract in netsolver_impl.h. */
void hct_netrelax_reset(struct hct_netsolver *s)
{
	relax_region_clear(s);
	s->r_radius = s->o.relax_radius;
	if (s->r_seed)
		memset(s->r_seed, 0, s->S);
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
	const size_t c = pt->c, n0 = s->part[c].node;
	const double *p = u, *H = u + s->N;
	int st;
	for (size_t q = s->part[c].seg; q < s->part[c + 1].seg; q++)
		if ((st = hct_netsolver_eval_flow(s, s->rseg[q], p, H)))
			return st;
	for (size_t r = n0; r < n0 + s->part[c].in; r++)
		F[s->rnode[r]] = hct_netsolver_res_node(s, s->rnode[r], p);
	for (size_t r = n0; r < s->part[c + 1].node; r++)
		if ((st = hct_netsolver_res_rules(s, pt->t, s->rnode[r], H, F)))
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
	const size_t c = pt->c, n0 = s->part[c].node;
	const double *p = u, *H = u + s->N;
	int st;
	for (size_t q = s->part[c].seg; q < s->part[c + 1].seg; q++) {
		if ((st = hct_netsolver_eval_flow(s, s->rseg[q], p, H)))
			return st;
		zero_row(s, val, s->N + s->rseg[q]);
	}
	for (size_t r = n0; r < n0 + s->part[c].in; r++) {
		zero_row(s, val, s->rnode[r]);
		hct_netsolver_jac_node(s, s->rnode[r], p, val);
	}
	for (size_t r = n0; r < s->part[c + 1].node; r++)
		if ((st = hct_netsolver_jac_rules(s, pt->t, s->rnode[r], p, H, val, NULL)))
			return st;
	return HCT_OK;
}

/* Solve the region's equations at u (pressures and hematocrits), the
 * rest held fixed, part by part, each from pseudo-time step 1 or (warm)
 * where its last solve ended; u updated to the best iterates.  *all:
 * every part reached the tolerance. */
static int relax_solve(struct hct_netsolver *s, double *u, bool warm, bool *all)
{
	bool every = true;
	long steps = 0;
	struct hct_first_failure f;
	hct_first_failure_init(&f);
	/* The parts share no unknown, no row and no flow: on the sweep's
	 * threads, each its own workspace, the same bits as on one. */
#pragma omp parallel for schedule(dynamic, 1) num_threads(s->nws) \
	if (s->nws > 1 && s->ncomp > 1) reduction(+ : steps) reduction(&& : every)
	for (size_t c = 0; c < s->ncomp; c++) {
		struct relax_part pt = {s, c, omp_get_thread_num()};
		const struct hct_subptc_problem pb = {
			.n = s->n, .rowptr = s->rowptr, .colidx = s->colidx,
			.fscale = N_VGetArrayPointer(s->fscale),
			.residual = relax_residual, .jacobian = relax_jacobian, .ctx = &pt};
		const struct hct_subptc_opts o = {
			.dt0 = warm ? s->part[c].dt : 1, .dt_min = 1, .tol = s->o.tol,
			.maxsteps = warm ? s->part[c].max : RELAX_MAXSTEPS,
			.keep = &s->part[c].keep};
		struct hct_subptc_stats rs;
		const size_t a0 = s->part[c].idx;
		int st = hct_subptc_solve(s->sub[pt.t], &pb, s->ridx + a0, s->rshift + a0,
					  s->part[c + 1].idx - a0, u, &o, &rs);
		steps += rs.steps;
		s->part[c].dt = rs.dt;
		every = every && rs.converged;
		/* A part that does not reach the tolerance (its surroundings
		 * admit no steady state of it near the last) gets half the
		 * steps next time, down to RELAX_MINSTEPS: it still moves
		 * towards one, but no longer costs 100 steps an evaluation.
		 * One that does, in an elimination or a relaxation, gets the
		 * full budget back. */
		if (rs.converged)
			s->part[c].max = RELAX_MAXSTEPS;
		else if (warm)
			s->part[c].max = s->part[c].max / 2 > RELAX_MINSTEPS ? s->part[c].max / 2
									     : RELAX_MINSTEPS;
		/* A step into a law's domain error or a singular block ends
		 * the part's relaxation at its best iterate, which the fixed
		 * point takes up. */
		if (st && st != HCT_EDOMAIN && st != HCT_EUNSTABLE)
			hct_first_failure_note(&f, c, st);
	}
	s->relax_steps += steps;
	*all = every;
	return hct_first_failure_status(&f);
}

/* Contract in netsolver_impl.h. */
int hct_netrelax_run(struct hct_netsolver *s)
{
	double *u = N_VGetArrayPointer(s->u), *H = u + s->N;
	bool all;
	int st;
	for (size_t k = 0; k < s->S; k++)
		H[k] = s->st_H[k] < 0 ? 0 : s->st_H[k];
	if ((st = hct_netsolver_solve_pressure(s, H, u)) || (st = relax_solve(s, u, false, &all)))
		return st;
	s->relax_solves++;
	s->relax_converged += all;
	s->r_all = all;
	double *h = N_VGetArrayPointer(s->h);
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
int hct_netrelax_eliminate(struct hct_netsolver *s, const double *Hin, double *u, double *g)
{
	double *H = u + s->N;
	bool all;
	memcpy(H, g, s->S * sizeof *g);
	for (size_t a = 0; a < s->nridx; a++)
		if (s->ridx[a] >= s->N) {
			size_t k = s->ridx[a] - s->N;
			H[k] = Hin[k] < 0 ? 0 : Hin[k];
		}
	int st = relax_solve(s, u, true, &all);
	if (st)
		return st;
	s->r_all = all;
	for (size_t a = 0; a < s->nridx; a++)
		if (s->ridx[a] >= s->N) {
			size_t k = s->ridx[a] - s->N;
			g[k] = H[k] < 0 ? 0 : H[k];
		}
	return HCT_OK;
}

/* Contract in netsolver_impl.h. */
void hct_netrelax_free(struct hct_netsolver *s)
{
	relax_region_clear(s);
	free(s->st_H);
	free(s->r_seed);
	for (int t = 0; s->sub && t < s->nws; t++)
		hct_subptc_free(s->sub[t]);
	free(s->sub);
	free(s->rdist);
	free(s->rcomp);
	free(s->rnode);
	free(s->rtmp);
	free(s->part);
	free(s->ridx);
	free(s->rshift);
	free(s->rseg);
	free(s->rmark);
}
