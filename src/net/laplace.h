/* laplace.h — the pressure Laplacian of a network and its Cholesky factor.
 *
 * For conductances G_t > 0 of the segments, the flow problem of the
 * network is, at every node i without a pressure condition,
 *     (L p)_i = sum_{t at i} G_t (p_i - p_j(t)) = b_i,
 * and p_i = P_i at the pressure nodes.  Moving the known pressures to the
 * right-hand side leaves L_FF p_F = b_F + sum_{t: j(t) in P} G_t P_j over
 * the free nodes F: symmetric positive definite when every part of the
 * network touches a pressure node (hct_network_check).  It is factored by
 * CHOLMOD (simplicial, with the fill-reducing ordering chosen once from
 * the pattern), so that a change of conductances costs one numeric
 * factorisation and a solve two triangular sweeps.
 */
#ifndef HCT_NET_LAPLACE_H
#define HCT_NET_LAPLACE_H

#include "net/network.h"

#include <stdbool.h>
#include <stddef.h>

struct hct_laplace;

/* Pattern and symbolic analysis for net (checked); net must outlive it. */
int hct_laplace_alloc(const struct hct_network *net, struct hct_laplace **out);
void hct_laplace_free(struct hct_laplace *L);

/* Numeric factorisation at conductances G[S] (all positive and finite). */
int hct_laplace_factor(struct hct_laplace *L, const double *G);

/* p[N] solving the system of the last factorisation: b[i] at free nodes,
 * p[i] = pbc[i] at pressure nodes (b, pbc: N entries; the entries of the
 * other kind are not read).  p may alias neither. */
int hct_laplace_solve(struct hct_laplace *L, const double *b, const double *pbc, double *p);

/* The same system at conductances G (not those of the last
 * factorisation) by conjugate gradients preconditioned with the last
 * factorisation, from its solution as the first iterate: to a relative
 * residual rtol (2-norm over the free nodes) in at most maxit
 * iterations, the count into *iters.  HCT_ENOCONV when it does not get
 * there, HCT_EUNSTABLE when the iteration breaks down (a step length
 * that is not finite): either way the caller factors G instead.  When G
 * is close to the factored
 * conductances (a fixed point near convergence) a few iterations, of one
 * solve each, replace a factorisation. */
int hct_laplace_solve_cg(struct hct_laplace *L, const double *G, const double *b,
			 const double *pbc, double *p, double rtol, int maxit, int *iters);

/* Whether the last factorisation succeeded (solves are possible). */
bool hct_laplace_factored(const struct hct_laplace *L);

/* Entries of the factor (for the benchmark's statistics). */
double hct_laplace_factor_nnz(const struct hct_laplace *L);

#endif
