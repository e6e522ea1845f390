/* subptc.c — pseudo-transient continuation on a subset of the unknowns
 * (equations in subptc.h).
 *
 * The block J_RR is gathered from the caller's CSR rows into a local CSR
 * matrix, which KLU takes as the CSC matrix of J_RR^T: klu_tsolve then
 * solves with J_RR itself, with no transpose built.  The symbolic
 * analysis is done once per subset, at its first step (its pattern is
 * the caller's, fixed; a subset already solved needs none), and kept with
 * the subset's last factorisation when the caller keeps the part
 * (opts.keep): the nonlinear elimination solves the same subsets at every
 * evaluation of its fixed point.  The numeric factorisation of later
 * steps reuses the pivot order while its reciprocal condition stays
 * above 1e-8, since the values change, and change sign where a flow
 * reverses.
 */
#include "net/subptc.h"
#include "core/mem.h"
#include "core/status.h"

#include <suitesparse/klu.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct hct_subptc_part {
	size_t m, e;              /* unknowns and entries of J_RR; m = 0: no pattern */
	int *Ap, *Ai, *diag;      /* its CSR pattern, the diagonal's position or -1 */
	size_t *src;              /* global pattern position of each local entry */
	klu_symbolic *sym;
	klu_numeric *num;
};

struct hct_subptc {
	size_t n;
	double *F, *val;  /* n, nnz: the callbacks' rows */
	long *lidx;       /* n: local index of a global unknown, or -1 */
	/* per subset, capacity cap (unknowns) and ecap (entries) */
	size_t cap, ecap;
	double *Ax, *rhs, *best;
	struct hct_subptc_part tmp;  /* the part of a solve that keeps none */
};

int hct_subptc_alloc(size_t n, size_t nnz, struct hct_subptc **out)
{
	struct hct_subptc *w = calloc(1, sizeof *w);
	*out = NULL;
	if (!w || !(w->F = malloc(n * sizeof *w->F)) ||
	    !(w->val = malloc((nnz ? nnz : 1) * sizeof *w->val)) ||
	    !(w->lidx = malloc(n * sizeof *w->lidx))) {
		hct_subptc_free(w);
		return hct_error(HCT_ENOMEM, "out of memory for the local relaxation");
	}
	w->n = n;
	for (size_t r = 0; r < n; r++)
		w->lidx[r] = -1;
	*out = w;
	return HCT_OK;
}

/* KLU's objects of a part (its pattern stays). */
static void part_release(struct hct_subptc_part *p)
{
	klu_common c;
	klu_defaults(&c);
	if (p->num)
		klu_free_numeric(&p->num, &c);
	if (p->sym)
		klu_free_symbolic(&p->sym, &c);
}

static void part_clear(struct hct_subptc_part *p)
{
	part_release(p);
	free(p->Ap);
	free(p->Ai);
	free(p->diag);
	free(p->src);
	*p = (struct hct_subptc_part){0};
}

void hct_subptc_part_free(struct hct_subptc_part *p)
{
	if (!p)
		return;
	part_clear(p);
	free(p);
}

void hct_subptc_free(struct hct_subptc *w)
{
	if (!w)
		return;
	part_clear(&w->tmp);
	free(w->Ax);
	free(w->rhs);
	free(w->best);
	free(w->F);
	free(w->val);
	free(w->lidx);
	free(w);
}

/* Value buffers for m unknowns and e entries. */
static int reserve(struct hct_subptc *w, size_t m, size_t e)
{
	static const char what[] = "the local relaxation";
	int st = HCT_OK;
	if (m > w->cap) {
		if ((st = hct_mem_resize((void **)&w->rhs, m, sizeof *w->rhs, what)) ||
		    (st = hct_mem_resize((void **)&w->best, m, sizeof *w->best, what)))
			return st;
		w->cap = m;
	}
	if (e > w->ecap) {
		if ((st = hct_mem_resize((void **)&w->Ax, e, sizeof *w->Ax, what)))
			return st;
		w->ecap = e;
	}
	return HCT_OK;
}

/* The local pattern of J_RR into part p: rows in subset order, columns
 * sorted. */
static int gather_pattern(struct hct_subptc *w, const struct hct_subptc_problem *pb,
			  const size_t *idx, size_t m, struct hct_subptc_part *p)
{
	static const char what[] = "the local relaxation";
	size_t e = 0;
	int st;
	for (size_t a = 0; a < m; a++)
		for (sunindextype q = pb->rowptr[idx[a]]; q < pb->rowptr[idx[a] + 1]; q++)
			e += w->lidx[pb->colidx[q]] >= 0;
	if (e > (size_t)INT32_MAX)
		return hct_error(HCT_EINVAL, "local relaxation: %zu entries exceed KLU's int "
				 "indices", e);
	if ((st = reserve(w, m, e)) ||
	    (st = hct_mem_resize((void **)&p->Ap, m + 1, sizeof *p->Ap, what)) ||
	    (st = hct_mem_resize((void **)&p->diag, m, sizeof *p->diag, what)) ||
	    (st = hct_mem_resize((void **)&p->Ai, e ? e : 1, sizeof *p->Ai, what)) ||
	    (st = hct_mem_resize((void **)&p->src, e ? e : 1, sizeof *p->src, what)))
		return st;
	e = 0;
	for (size_t a = 0; a < m; a++) {
		p->Ap[a] = (int)e;
		p->diag[a] = -1;
		for (sunindextype q = pb->rowptr[idx[a]]; q < pb->rowptr[idx[a] + 1]; q++) {
			long c = w->lidx[pb->colidx[q]];
			if (c < 0)
				continue;
			/* insertion into the sorted row */
			size_t z = e++;
			while (z > (size_t)p->Ap[a] && p->Ai[z - 1] > c) {
				p->Ai[z] = p->Ai[z - 1];
				p->src[z] = p->src[z - 1];
				z--;
			}
			p->Ai[z] = (int)c;
			p->src[z] = (size_t)q;
		}
		for (size_t z = (size_t)p->Ap[a]; z < e; z++)
			if (p->Ai[z] == (int)a)
				p->diag[a] = (int)z;
	}
	p->Ap[m] = (int)e;
	p->m = m;
	p->e = e;
	return HCT_OK;
}

/* Max-norm and RMS of the scaled residual over the subset. */
static void norms(const struct hct_subptc *w, const struct hct_subptc_problem *pb,
		  const size_t *idx, size_t m, double *fmax_, double *frms)
{
	double mx = 0, s2 = 0;
	for (size_t a = 0; a < m; a++) {
		double v = w->F[idx[a]] * pb->fscale[idx[a]];
		if (!(fabs(v) <= mx))
			mx = fabs(v);  /* NaN propagates */
		s2 += v * v;
	}
	*fmax_ = mx;
	*frms = sqrt(s2 / (double)m);
}

/* Contract in subptc.h. */
int hct_subptc_solve(struct hct_subptc *w, const struct hct_subptc_problem *pb,
		     const size_t *idx, const unsigned char *shifted, size_t m, double *u,
		     const struct hct_subptc_opts *o, struct hct_subptc_stats *stats)
{
	klu_common common;
	struct hct_subptc_part *p = &w->tmp;
	int st = HCT_OK;
	double dt = o->dt0, fprev = -1, best = INFINITY;

	memset(stats, 0, sizeof *stats);
	stats->f0 = NAN;
	stats->dt = dt;
	if (m == 0)
		return HCT_OK;
	if (pb->n != w->n || m > (size_t)INT32_MAX)
		return hct_error(HCT_EINVAL, "local relaxation: %zu unknowns of %zu", m, pb->n);
	if (!(o->dt0 > 0) || !(o->dt_min > 0) || o->maxsteps < 0)
		return hct_error(HCT_EINVAL, "local relaxation: steps dt0 = %g, dt_min = %g must be "
				 "positive", o->dt0, o->dt_min);
	if (o->keep && *o->keep && (*o->keep)->m && (*o->keep)->m != m)
		return hct_error(HCT_EINVAL, "local relaxation: a kept part of %zu unknowns "
				 "given %zu", (*o->keep)->m, m);
	if (o->keep && !*o->keep && !(*o->keep = calloc(1, sizeof **o->keep)))
		return hct_error(HCT_ENOMEM, "out of memory for the local relaxation");
	if (o->keep)
		p = *o->keep;
	else
		p->m = 0;  /* the last subset's pattern is not this one's */
	for (size_t a = 0; a < m; a++)
		w->lidx[idx[a]] = (long)a;
	if ((st = reserve(w, m, p->e)))
		goto done;
	klu_defaults(&common);
	for (size_t a = 0; a < m; a++)
		w->best[a] = u[idx[a]];
	for (int it = 0;; it++) {
		double fm, f2;
		if ((st = pb->residual(pb->ctx, u, w->F)))
			break;
		norms(w, pb, idx, m, &fm, &f2);
		if (it == 0)
			stats->f0 = fm;
		if (!isfinite(fm))
			break;
		if (fm < best) {
			best = fm;
			for (size_t a = 0; a < m; a++)
				w->best[a] = u[idx[a]];
		}
		if (fm <= o->tol) {
			stats->converged = true;
			break;
		}
		if (it == o->maxsteps)
			break;
		if (fprev > 0)
			dt = fmax(o->dt_min, fmin(1e12, dt * fmin(4, fprev / f2)));
		fprev = f2;
		/* The pattern and its analysis only once a step is needed: a
		 * subset already at its solution costs one residual. */
		if (!p->sym) {
			if (!p->m && (st = gather_pattern(w, pb, idx, m, p)))
				break;
			if (!(p->sym = klu_analyze((int)m, p->Ap, p->Ai, &common))) {
				st = hct_error(HCT_ENOMEM, "local relaxation: KLU analysis failed "
					       "(status %d)", common.status);
				break;
			}
			stats->analyses++;
		}
		if ((st = pb->jacobian(pb->ctx, u, w->val)))
			break;
		for (size_t a = 0; a < m; a++) {
			for (int z = p->Ap[a]; z < p->Ap[a + 1]; z++)
				w->Ax[z] = w->val[p->src[z]];
			if (shifted[a] && p->diag[a] >= 0)
				w->Ax[p->diag[a]] += 1 / dt;
			w->rhs[a] = -w->F[idx[a]];
		}
		/* A new step keeps the last pivot order (klu_refactor) while
		 * the pivots stay sound: reciprocal condition above 1e-8 by
		 * klu_rcond; else, or if it fails, a fresh factorisation. */
		bool ok = p->num && klu_refactor(p->Ap, p->Ai, w->Ax, p->sym, p->num, &common) &&
			  common.status == KLU_OK && klu_rcond(p->sym, p->num, &common) &&
			  common.rcond > 1e-8;
		if (!ok) {
			if (p->num)
				klu_free_numeric(&p->num, &common);
			stats->factorisations++;
			p->num = klu_factor(p->Ap, p->Ai, w->Ax, p->sym, &common);
			if (!p->num || common.status != KLU_OK) {
				if (p->num)
					klu_free_numeric(&p->num, &common);
				break;  /* singular: the best iterate stands */
			}
		}
		if (!klu_tsolve(p->sym, p->num, (int)m, 1, w->rhs, &common))
			break;
		/* A nearly singular block (a pivot KLU does not see as zero)
		 * can give a step that overflows: it is not taken, and the best
		 * iterate stands, as for a singular one.  Measured: a 1e5-segment
		 * honeycomb's relaxation passed -nan hematocrits to the rules. */
		bool finite = true;
		for (size_t a = 0; a < m && finite; a++)
			finite = isfinite(w->rhs[a]);
		if (!finite)
			break;
		for (size_t a = 0; a < m; a++)
			u[idx[a]] += w->rhs[a];
		stats->steps++;
	}
	for (size_t a = 0; a < m; a++)
		u[idx[a]] = w->best[a];
	stats->f = best;
	stats->dt = dt;
done:
	if (!o->keep)
		part_release(p);
	for (size_t a = 0; a < m; a++)
		w->lidx[idx[a]] = -1;
	return st;
}
