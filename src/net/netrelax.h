/* netrelax.h — the fixed point's local relaxation of stalled spots
 * (netrelax.c, where the method is): a watch of the fixed point's
 * progress, the region around a stalled spot relaxed to its own steady
 * state by pseudo-transient continuation (subptc.h), and from then on
 * eliminated from the fixed point's map.  Part of the network solver
 * (netsolver_impl.h), which owns one in s->relax when it has phase
 * separation and opts.relax_radius > 0; internal to src/net. */
#ifndef HCT_NETRELAX_H
#define HCT_NETRELAX_H

#include "net/netsolver_impl.h"
#include "net/subptc.h"

/* Largest radius of a local relaxation (opts.relax_radius), in segments:
 * a region of 50 segments' radius is some 1e4 unknowns on a honeycomb. */
#define HCT_NETRELAX_MAXRADIUS 50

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

/* The watch, and the region, whose arrays come at the first stall. */
struct hct_netrelax {
	bool stalled;                /* the watch stopped KINSOL */
	double st_ref;               /* largest change when progress was last seen */
	long st_since;               /* evaluations since */
	double *st_H;                /* S: the iterate where it stalled */
	unsigned char *r_seed;       /* S: the segments of every stall so far */
	long r_radius;               /* its radius (opts.relax_radius and up) */
	struct hct_subptc **sub;     /* nws workspaces, one per thread */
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
};

/* s->relax for the solver s (its arrays at the first stall); HCT_ENOMEM.
 * hct_netrelax_free frees s->relax and sets it NULL. */
int hct_netrelax_alloc(struct hct_netsolver *s, struct hct_netrelax **out);
void hct_netrelax_free(struct hct_netsolver *s);
/* The watch starts afresh (a run of the fixed point). */
static inline void hct_netrelax_watch_start(struct hct_netrelax *rx)
{
	rx->stalled = false;
	rx->st_ref = INFINITY;
	rx->st_since = 0;
}
/* After each evaluation H -> g of the fixed point: *stop true to stop
 * it, stalled (rx->stalled, the iterate in rx->st_H); HCT_ENOMEM. */
int hct_netrelax_watch(struct hct_netsolver *s, const double *H, const double *g, bool *stop);
/* Relax the region, grown by the stall at rx->st_H, at the scales
 * fscale (n): u (n) is the iterate, and the result's hematocrits go into
 * h (S). */
int hct_netrelax_run(struct hct_netsolver *s, const double *fscale, double *u, double *h);
/* The region eliminated from the fixed point's map G(Hin): solved at the
 * pressures in u, the region's hematocrits into g. */
int hct_netrelax_eliminate(struct hct_netsolver *s, const double *fscale, const double *Hin,
			   double *u, double *g);
/* No region: the next solve starts without one. */
void hct_netrelax_reset(struct hct_netsolver *s);
/* A region is built, and eliminated in every evaluation (false for
 * NULL). */
static inline bool hct_netrelax_active(const struct hct_netrelax *rx)
{
	return rx && rx->nrall > 0;
}
/* A region is eliminated and a part of it missed the tolerance in the
 * last evaluation: a fixed point of the map is then not a solution. */
static inline bool hct_netrelax_unsettled(const struct hct_netrelax *rx)
{
	return hct_netrelax_active(rx) && !rx->r_all;
}

#endif
