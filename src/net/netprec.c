/* netprec.c — GMRES's block preconditioner (netprec.h).
 *
 * J = [A B; C D] in (pressures, hematocrits).  A = -L(G) is the pressure
 * Laplacian (identity rows at pressure nodes); the hematocrit rows of the
 * outflows of a node depend on the hematocrits of that node's segments
 * only, so D is block lower triangular when the nodes are taken in order
 * of decreasing pressure (blood runs downhill), with one small block per
 * node (its outflows).  The preconditioner is the inverse of
 *     P = [A 0; C D_L + shift I]
 * (D_L: the blocks and what lies below them in that order): one CHOLMOD
 * solve for the pressures, then a forward sweep over the nodes, each a
 * dense solve of at most (degree - 1) unknowns.  P misses only B, the
 * change of conductance with hematocrit: the feedback that makes the
 * fixed point slow is what GMRES has left to resolve.
 */
#include "net/netprec.h"
#include "net/netsweep.h"
#include "core/status.h"

#include <stdlib.h>
#include <string.h>

/* Contract in netprec.h. */
int hct_netprec_alloc(const struct hct_network *net, size_t n, struct hct_netprec **out)
{
	const size_t N = net->nnode, S = net->nseg, m = net->maxdeg + 1;
	struct hct_netprec *pc = calloc(1, sizeof *pc);
	*out = NULL;
	if (!pc)
		return HCT_ENOMEM;
	if (!(pc->gptr = malloc((N + 1) * sizeof *pc->gptr)) ||
	    !(pc->gseg = malloc((S ? S : 1) * sizeof *pc->gseg)) ||
	    !(pc->gmark = calloc(S ? S : 1, sizeof *pc->gmark)) ||
	    !(pc->gmat = malloc(m * m * sizeof *pc->gmat)) ||
	    !(pc->grhs = malloc(m * sizeof *pc->grhs)) ||
	    !(pc->ptmp = malloc((n ? n : 1) * sizeof *pc->ptmp))) {
		hct_netprec_free(pc);
		return HCT_ENOMEM;
	}
	*out = pc;
	return HCT_OK;
}

void hct_netprec_free(struct hct_netprec *pc)
{
	if (!pc)
		return;
	free(pc->gptr);
	free(pc->gseg);
	free(pc->gmark);
	free(pc->gmat);
	free(pc->grhs);
	free(pc->ptmp);
	free(pc);
}
/* Contract in netprec.h: factor A, order the groups. */
int hct_netprec_setup(struct hct_netprec *pc, struct hct_netsolver *s, const double *u,
		      double shift)
{
	const struct hct_network *net = s->net;
	int st;
	pc->shift = shift;
	if ((st = hct_laplace_factor(s->lap, s->G)))
		return st;
	hct_netsweep_order(s, u);
	size_t m = 0;
	for (size_t r = 0; r < s->N; r++) {
		size_t i = s->order[r].i;
		pc->gptr[r] = m;
		for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
			size_t t = net->adj[k];
			if (hct_netsolver_leaves(s, i, t))  /* node i's rule writes row t */
				pc->gseg[m++] = t;
		}
	}
	pc->gptr[s->N] = m;
	return m == s->S ? HCT_OK : hct_error(HCT_EUNSTABLE, "preconditioner: %zu of %zu "
					      "hematocrit rows placed", m, s->S);
}

/* Contract in netprec.h. */
int hct_netprec_solve(struct hct_netprec *pc, struct hct_netsolver *s, const double *val,
		      const double *r, double *z)
{
	const size_t N = s->N;
	double *x = pc->ptmp;
	int st;
	for (size_t i = 0; i < N; i++)
		s->nb[i] = -r[i];  /* A = -L: -L x = r */
	if ((st = hct_laplace_solve(s->lap, s->nb, r, x)))
		return st;
	for (size_t k = 0; k < s->S; k++)
		x[N + k] = 0;
	for (size_t g = 0; g < N; g++) {
		size_t b0 = pc->gptr[g], m = pc->gptr[g + 1] - b0;
		if (!m)
			continue;
		for (size_t j = 0; j < m; j++)
			pc->gmark[pc->gseg[b0 + j]] = j + 1;
		for (size_t j = 0; j < m; j++) {
			size_t row = N + pc->gseg[b0 + j];
			double *Mj = pc->gmat + j * m, rhs = r[row];
			for (size_t q = 0; q < m; q++)
				Mj[q] = 0;
			Mj[j] = pc->shift;
			for (sunindextype e = s->rowptr[row]; e < s->rowptr[row + 1]; e++) {
				size_t c = (size_t)s->colidx[e];
				size_t in = c >= N ? pc->gmark[c - N] : 0;
				if (in)
					Mj[in - 1] += val[e];
				else
					rhs -= val[e] * x[c];
			}
			pc->grhs[j] = rhs;
		}
		for (size_t j = 0; j < m; j++)
			pc->gmark[pc->gseg[b0 + j]] = 0;
		if (hct_netsweep_dense_solve(pc->gmat, pc->grhs, m))
			return hct_error(HCT_EUNSTABLE, "preconditioner: singular hematocrit "
					 "block at node %ld", s->net->node[s->order[g].i].id);
		for (size_t c = 0; c < m; c++)
			x[N + pc->gseg[b0 + c]] = pc->grhs[c];
	}
	memcpy(z, x, s->n * sizeof *z);
	return HCT_OK;
}

/* Contract in netprec.h. */
void hct_netprec_jtimes(const struct hct_netprec *pc, const struct hct_netsolver *s,
			const double *val, const double *v, double *z)
{
	for (size_t r = 0; r < s->n; r++) {
		double acc = r >= s->N ? pc->shift * v[r] : 0;
		for (sunindextype e = s->rowptr[r]; e < s->rowptr[r + 1]; e++)
			acc += val[e] * v[s->colidx[e]];
		z[r] = acc;
	}
}

