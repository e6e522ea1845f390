/* subptc.c — pseudo-transient continuation on a subset of the unknowns
 * (equations in subptc.h).
 *
 * The block J_RR is gathered from the caller's CSR rows into a local CSR
 * matrix, which KLU takes as the CSC matrix of J_RR^T: klu_tsolve then
 * solves with J_RR itself, with no transpose built.  The symbolic
 * analysis is done once per subset, at its first step (its pattern is
 * the caller's, fixed; a subset already solved needs none); the numeric
 * factorisation of later steps reuses the pivot order while its
 * reciprocal condition stays above 1e-8, since the values change, and
 * change sign where a flow reverses.
 */
#include "net/subptc.h"
#include "core/mem.h"
#include "core/status.h"

#include <suitesparse/klu.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct hct_subptc {
	size_t n;
	double *F, *val;  /* n, nnz: the callbacks' rows */
	long *lidx;       /* n: local index of a global unknown, or -1 */
	/* per subset, capacity cap (unknowns) and ecap (entries) */
	size_t cap, ecap;
	int *Ap, *Ai, *diag;
	size_t *src;      /* global pattern position of each local entry */
	double *Ax, *rhs, *best;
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

static void free_subset(struct hct_subptc *w)
{
	free(w->Ap);
	free(w->Ai);
	free(w->diag);
	free(w->src);
	free(w->Ax);
	free(w->rhs);
	free(w->best);
	w->Ap = w->Ai = w->diag = NULL;
	w->src = NULL;
	w->Ax = w->rhs = w->best = NULL;
	w->cap = w->ecap = 0;
}

void hct_subptc_free(struct hct_subptc *w)
{
	if (!w)
		return;
	free_subset(w);
	free(w->F);
	free(w->val);
	free(w->lidx);
	free(w);
}

/* Buffers for m unknowns and e entries. */
static int reserve(struct hct_subptc *w, size_t m, size_t e)
{
	static const char what[] = "the local relaxation";
	int st = HCT_OK;
	if (m > w->cap) {
		if ((st = hct_mem_resize((void **)&w->Ap, m + 1, sizeof *w->Ap, what)) ||
		    (st = hct_mem_resize((void **)&w->diag, m, sizeof *w->diag, what)) ||
		    (st = hct_mem_resize((void **)&w->rhs, m, sizeof *w->rhs, what)) ||
		    (st = hct_mem_resize((void **)&w->best, m, sizeof *w->best, what)))
			return st;
		w->cap = m;
	}
	if (e > w->ecap) {
		if ((st = hct_mem_resize((void **)&w->Ai, e, sizeof *w->Ai, what)) ||
		    (st = hct_mem_resize((void **)&w->src, e, sizeof *w->src, what)) ||
		    (st = hct_mem_resize((void **)&w->Ax, e, sizeof *w->Ax, what)))
			return st;
		w->ecap = e;
	}
	return HCT_OK;
}

/* The local pattern of J_RR: rows in subset order, columns sorted. */
static int gather_pattern(struct hct_subptc *w, const struct hct_subptc_problem *pb,
			  const size_t *idx, size_t m)
{
	size_t e = 0;
	int st;
	for (size_t a = 0; a < m; a++)
		for (sunindextype q = pb->rowptr[idx[a]]; q < pb->rowptr[idx[a] + 1]; q++)
			e += w->lidx[pb->colidx[q]] >= 0;
	if ((st = reserve(w, m, e)))
		return st;
	e = 0;
	for (size_t a = 0; a < m; a++) {
		w->Ap[a] = (int)e;
		w->diag[a] = -1;
		for (sunindextype q = pb->rowptr[idx[a]]; q < pb->rowptr[idx[a] + 1]; q++) {
			long c = w->lidx[pb->colidx[q]];
			if (c < 0)
				continue;
			/* insertion into the sorted row */
			size_t z = e++;
			while (z > (size_t)w->Ap[a] && w->Ai[z - 1] > c) {
				w->Ai[z] = w->Ai[z - 1];
				w->src[z] = w->src[z - 1];
				z--;
			}
			w->Ai[z] = (int)c;
			w->src[z] = (size_t)q;
		}
		for (size_t z = (size_t)w->Ap[a]; z < e; z++)
			if (w->Ai[z] == (int)a)
				w->diag[a] = (int)z;
	}
	w->Ap[m] = (int)e;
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
	klu_symbolic *sym = NULL;
	klu_numeric *num = NULL;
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
	for (size_t a = 0; a < m; a++)
		w->lidx[idx[a]] = (long)a;
	if ((st = reserve(w, m, 0)))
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
		if (!sym) {
			if ((st = gather_pattern(w, pb, idx, m)))
				break;
			if (!(sym = klu_analyze((int)m, w->Ap, w->Ai, &common))) {
				st = hct_error(HCT_ENOMEM, "local relaxation: KLU analysis failed "
					       "(status %d)", common.status);
				break;
			}
		}
		if ((st = pb->jacobian(pb->ctx, u, w->val)))
			break;
		for (size_t a = 0; a < m; a++) {
			for (int z = w->Ap[a]; z < w->Ap[a + 1]; z++)
				w->Ax[z] = w->val[w->src[z]];
			if (shifted[a] && w->diag[a] >= 0)
				w->Ax[w->diag[a]] += 1 / dt;
			w->rhs[a] = -w->F[idx[a]];
		}
		/* A new step keeps the last pivot order (klu_refactor) while
		 * the pivots stay sound: reciprocal condition above 1e-8 by
		 * klu_rcond; else, or if it fails, a fresh factorisation. */
		bool ok = num && klu_refactor(w->Ap, w->Ai, w->Ax, sym, num, &common) &&
			  common.status == KLU_OK && klu_rcond(sym, num, &common) &&
			  common.rcond > 1e-8;
		if (!ok) {
			if (num)
				klu_free_numeric(&num, &common);
			if (!(num = klu_factor(w->Ap, w->Ai, w->Ax, sym, &common)) ||
			    common.status != KLU_OK)
				break;  /* singular: the best iterate stands */
		}
		if (!klu_tsolve(sym, num, (int)m, 1, w->rhs, &common))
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
	if (num)
		klu_free_numeric(&num, &common);
	if (sym)
		klu_free_symbolic(&sym, &common);
	for (size_t a = 0; a < m; a++)
		w->lidx[idx[a]] = -1;
	return st;
}
