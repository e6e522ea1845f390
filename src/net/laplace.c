/* laplace.c — the reduced pressure Laplacian and its CHOLMOD factor
 * (laplace.h).
 *
 * Storage: the lower triangle of L_FF in compressed columns (CHOLMOD's
 * stype -1), rows sorted in each column, the diagonal first.  Every
 * segment knows where its conductance goes (its off-diagonal entry, or
 * the free end's right-hand side when the other end is a pressure node),
 * so assembly is one pass over the segments with no search.
 *
 * Indices are int (CHOLMOD's int interface): the factor's solves are
 * memory-bound, and 4-byte row indices make them faster than the long
 * interface's 8-byte ones (a quarter off a solve at 1e5 segments, with
 * the same factor and results to the bit).  The size of A is checked against
 * INT_MAX, and the analysis reports a factor that would not fit. */
#include "net/laplace.h"
#include "core/status.h"

#include <suitesparse/cholmod.h>

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct hct_laplace {
	const struct hct_network *net;
	size_t N, S, nf;
	int *fidx;               /* free index of each node, -1 at pressure nodes */
	int *opos;               /* value position of each segment's entry, or -1 */
	int *dpos;               /* value position of each free node's diagonal */
	cholmod_common c;
	cholmod_sparse *A;
	cholmod_factor *F;
	cholmod_dense *B, *X, *Y, *E;
	double *G;               /* conductances of the last factorisation (a copy:
	                            the caller's array may change before a solve) */
	double *cg;              /* conjugate gradients: 4 nf */
	bool started, factored;
};

static int cmp_int(const void *a, const void *b)
{
	int x = *(const int *)a, y = *(const int *)b;
	return (x > y) - (x < y);
}

void hct_laplace_free(struct hct_laplace *L)
{
	if (!L)
		return;
	if (L->started) {
		cholmod_free_sparse(&L->A, &L->c);
		cholmod_free_factor(&L->F, &L->c);
		cholmod_free_dense(&L->B, &L->c);
		cholmod_free_dense(&L->X, &L->c);
		cholmod_free_dense(&L->Y, &L->c);
		cholmod_free_dense(&L->E, &L->c);
		cholmod_finish(&L->c);
	}
	free(L->fidx);
	free(L->opos);
	free(L->dpos);
	free(L->G);
	free(L->cg);
	free(L);
}

/* Other end of segment t seen from node i. */
static size_t other(const struct hct_network *net, size_t t, size_t i)
{
	return net->seg[t].from == i ? net->seg[t].to : net->seg[t].from;
}

static int build(struct hct_laplace *L)
{
	const struct hct_network *net = L->net;
	int *Ap = L->A->p, *Ai = L->A->i;
	int nz = 0;
	for (size_t i = 0; i < L->N; i++) {
		int j = L->fidx[i];
		if (j < 0)
			continue;
		Ap[j] = nz;
		L->dpos[j] = nz;
		Ai[nz++] = j;
		int start = nz;
		for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
			int r = L->fidx[other(net, net->adj[k], i)];
			if (r > j)
				Ai[nz++] = r;
		}
		qsort(Ai + start, (size_t)(nz - start), sizeof *Ai, cmp_int);
		int w = start;  /* parallel segments: one entry */
		for (int q = start; q < nz; q++)
			if (q == start || Ai[q] != Ai[w - 1])
				Ai[w++] = Ai[q];
		nz = w;
	}
	Ap[L->nf] = nz;
	for (size_t t = 0; t < L->S; t++) {
		int a = L->fidx[net->seg[t].from], b = L->fidx[net->seg[t].to];
		L->opos[t] = -1;
		if (a < 0 || b < 0)
			continue;
		int col = a < b ? a : b, row = a < b ? b : a;
		for (int q = Ap[col] + 1; q < Ap[col + 1]; q++)
			if (Ai[q] == row) {
				L->opos[t] = q;
				break;
			}
	}
	return HCT_OK;
}

/* Contract in laplace.h. */
int hct_laplace_alloc(const struct hct_network *net, struct hct_laplace **out)
{
	struct hct_laplace *L;
	*out = NULL;
	if (!net->adj_ptr)
		return hct_error(HCT_EINVAL, "pressure Laplacian: the network has not been checked");
	if (!(L = calloc(1, sizeof *L)))
		return hct_error(HCT_ENOMEM, "out of memory for the pressure Laplacian");
	L->net = net;
	L->N = net->nnode;
	L->S = net->nseg;
	L->fidx = malloc(L->N * sizeof *L->fidx);
	L->opos = malloc((L->S ? L->S : 1) * sizeof *L->opos);
	L->dpos = malloc((L->N ? L->N : 1) * sizeof *L->dpos);
	L->G = malloc((L->S ? L->S : 1) * sizeof *L->G);
	L->cg = malloc((4 * L->N + 1) * sizeof *L->cg);
	if (!L->fidx || !L->opos || !L->dpos || !L->G || !L->cg) {
		hct_laplace_free(L);
		return hct_error(HCT_ENOMEM, "out of memory for the pressure Laplacian");
	}
	if (L->N > INT_MAX || L->S > INT_MAX || L->N + L->S > INT_MAX) {
		hct_laplace_free(L);
		return hct_error(HCT_ENOMEM, "pressure Laplacian: %zu nodes and %zu segments "
				 "exceed CHOLMOD's int indices", net->nnode, net->nseg);
	}
	for (size_t i = 0; i < L->N; i++)
		L->fidx[i] = net->node[i].bc == HCT_BC_PRESSURE ? -1 : (int)L->nf++;
	cholmod_start(&L->c);
	L->started = true;
	/* The library never prints: CHOLMOD reports through c.status. */
	L->c.print = 0;
	L->c.error_handler = NULL;
	size_t nf = L->nf ? L->nf : 1, nzmax = L->nf + L->S;
	L->A = cholmod_allocate_sparse(nf, nf, nzmax ? nzmax : 1, 1, 1, -1, CHOLMOD_REAL, &L->c);
	L->B = cholmod_zeros(nf, 1, CHOLMOD_REAL, &L->c);
	if (!L->A || !L->B) {
		hct_laplace_free(L);
		return hct_error(HCT_ENOMEM, "out of memory for the pressure Laplacian (%zu free "
				 "nodes)", L->nf);
	}
	if (L->nf == 0)  /* every node has its pressure: nothing to factor */
		return *out = L, HCT_OK;
	build(L);
	/* Simplicial, nested dissection (CHOLMOD's NESDIS: METIS and CAMD),
	 * AMD where CHOLMOD was built without METIS.  On large honeycombs it
	 * gives a smaller factor than AMD and factorises faster; the
	 * supernodal default, with Debian's reference BLAS, makes twice the
	 * factor and takes several times as long (bench_laplace measures
	 * the factorisation). */
	L->c.supernodal = CHOLMOD_SIMPLICIAL;
	L->c.nmethods = 1;
	L->c.method[0].ordering = CHOLMOD_NESDIS;
	L->F = cholmod_analyze(L->A, &L->c);
	if (!L->F && L->c.status == CHOLMOD_INVALID) {
		L->c.method[0].ordering = CHOLMOD_AMD;
		L->F = cholmod_analyze(L->A, &L->c);
	}
	if (!L->F) {
		int cs = L->c.status;
		int st = cs == CHOLMOD_OUT_OF_MEMORY ? HCT_ENOMEM : HCT_EUNSTABLE;
		hct_laplace_free(L);
		return hct_error(st, "CHOLMOD: the analysis of the pressure Laplacian failed "
				 "(status %d)", cs);
	}
	*out = L;
	return HCT_OK;
}

/* Contract in laplace.h. */
int hct_laplace_factor(struct hct_laplace *L, const double *G)
{
	const struct hct_network *net = L->net;
	L->factored = false;
	memcpy(L->G, G, L->S * sizeof *G);
	if (L->nf == 0)
		return L->factored = true, HCT_OK;
	double *Ax = L->A->x;
	memset(Ax, 0, (size_t)((int *)L->A->p)[L->nf] * sizeof *Ax);
	for (size_t t = 0; t < L->S; t++) {
		double g = G[t];
		if (!(g > 0) || !isfinite(g))
			return hct_error(HCT_EUNSTABLE, "pressure Laplacian: segment %ld has "
					 "conductance %g", net->seg[t].id, g);
		int a = L->fidx[net->seg[t].from], b = L->fidx[net->seg[t].to];
		if (a >= 0)
			Ax[L->dpos[a]] += g;
		if (b >= 0)
			Ax[L->dpos[b]] += g;
		if (L->opos[t] >= 0)
			Ax[L->opos[t]] -= g;
	}
	if (!cholmod_factorize(L->A, L->F, &L->c) || L->c.status != CHOLMOD_OK) {
		int st = L->c.status == CHOLMOD_OUT_OF_MEMORY ? HCT_ENOMEM : HCT_EUNSTABLE;
		return hct_error(st, "CHOLMOD: the pressure Laplacian is not positive definite "
				 "(status %d, column %ld)", L->c.status, (long)L->F->minor);
	}
	L->factored = true;
	return HCT_OK;
}

/* The reduced right-hand side at conductances G into rhs[nf]; the
 * pressure nodes' entries of p set. */
static void reduced_rhs(const struct hct_laplace *L, const double *G, const double *b,
			const double *pbc, double *rhs, double *p)
{
	const struct hct_network *net = L->net;
	for (size_t i = 0; i < L->N; i++) {
		if (L->fidx[i] >= 0)
			rhs[L->fidx[i]] = b[i];
		else
			p[i] = pbc[i];
	}
	for (size_t t = 0; t < L->S; t++) {
		int a = L->fidx[net->seg[t].from], c = L->fidx[net->seg[t].to];
		if (a >= 0 && c < 0)
			rhs[a] += G[t] * pbc[net->seg[t].to];
		else if (c >= 0 && a < 0)
			rhs[c] += G[t] * pbc[net->seg[t].from];
	}
}

/* x = F^-1 L->B (the factor's solve); the result stays in L->X. */
static int factor_solve(struct hct_laplace *L)
{
	if (!cholmod_solve2(CHOLMOD_A, L->F, L->B, NULL, &L->X, NULL, &L->Y, &L->E, &L->c))
		return hct_error(L->c.status == CHOLMOD_OUT_OF_MEMORY ? HCT_ENOMEM : HCT_EUNSTABLE,
				 "CHOLMOD: the pressure solve failed (status %d)", L->c.status);
	return HCT_OK;
}

static void scatter(const struct hct_laplace *L, const double *x, double *p)
{
	for (size_t i = 0; i < L->N; i++)
		if (L->fidx[i] >= 0)
			p[i] = x[L->fidx[i]];
}

/* Contract in laplace.h. */
int hct_laplace_solve(struct hct_laplace *L, const double *b, const double *pbc, double *p)
{
	int st;
	if (!L->factored)
		return hct_error(HCT_EINVAL, "pressure Laplacian: solve before a factorisation");
	reduced_rhs(L, L->G, b, pbc, L->B->x, p);
	if (L->nf == 0)
		return HCT_OK;
	if ((st = factor_solve(L)))
		return st;
	scatter(L, L->X->x, p);
	return HCT_OK;
}

/* y = L_FF(G) x over the free nodes. */
static void lap_times(const struct hct_laplace *L, const double *G, const double *x, double *y)
{
	const struct hct_network *net = L->net;
	memset(y, 0, L->nf * sizeof *y);
	for (size_t t = 0; t < L->S; t++) {
		int a = L->fidx[net->seg[t].from], c = L->fidx[net->seg[t].to];
		double xa = a >= 0 ? x[a] : 0, xc = c >= 0 ? x[c] : 0, f = G[t] * (xa - xc);
		if (a >= 0)
			y[a] += f;
		if (c >= 0)
			y[c] -= f;
	}
}

static double dot(const double *x, const double *y, size_t n)
{
	double s = 0;
	for (size_t i = 0; i < n; i++)
		s += x[i] * y[i];
	return s;
}

/* Contract in laplace.h. */
int hct_laplace_solve_cg(struct hct_laplace *L, const double *G, const double *b,
			 const double *pbc, double *p, double rtol, int maxit, int *iters)
{
	const size_t n = L->nf;
	int st;
	*iters = 0;
	if (!L->factored)
		return hct_error(HCT_EINVAL, "pressure Laplacian: solve before a factorisation");
	double *rhs = L->cg, *x = rhs + n, *r = x + n, *d = r + n, *B = L->B->x;
	reduced_rhs(L, G, b, pbc, rhs, p);
	if (n == 0)
		return HCT_OK;
	memcpy(B, rhs, n * sizeof *B);
	if ((st = factor_solve(L)))
		return st;
	memcpy(x, L->X->x, n * sizeof *x);
	lap_times(L, G, x, r);
	for (size_t i = 0; i < n; i++)
		r[i] = rhs[i] - r[i];
	const double stop = rtol * sqrt(dot(rhs, rhs, n));
	double rz = 0;
	while (sqrt(dot(r, r, n)) > stop) {
		if (*iters == maxit)
			return hct_error(HCT_ENOCONV, "pressure Laplacian: conjugate gradients did "
					 "not reach %g in %d iterations", rtol, maxit);
		memcpy(B, r, n * sizeof *B);
		if ((st = factor_solve(L)))
			return st;
		const double *z = L->X->x;
		double rz1 = dot(r, z, n);
		if (*iters == 0)  /* d is not set yet: not even 0 x d */
			memcpy(d, z, n * sizeof *d);
		else
			for (size_t i = 0; i < n; i++)
				d[i] = z[i] + rz1 / rz * d[i];
		rz = rz1;
		double *q = B;  /* free again: the solve has read it */
		lap_times(L, G, d, q);
		double alpha = rz / dot(d, q, n);
		if (!isfinite(alpha))
			return hct_error(HCT_EUNSTABLE, "pressure Laplacian: conjugate gradients "
					 "broke down");
		for (size_t i = 0; i < n; i++) {
			x[i] += alpha * d[i];
			r[i] -= alpha * q[i];
		}
		++*iters;
	}
	scatter(L, x, p);
	return HCT_OK;
}

bool hct_laplace_factored(const struct hct_laplace *L)
{
	return L->factored;
}

double hct_laplace_factor_nnz(const struct hct_laplace *L)
{
	if (!L->F)
		return 0;
	if (L->F->is_super)
		return (double)L->F->xsize;
	return L->F->nzmax ? (double)L->F->nzmax : 0;
}
