/* netsweep.h — the fixed point's sweep of the node rules (netsweep.c),
 * the order of the nodes by pressure it goes in, and the small dense
 * solves that it and the block preconditioner (netprec.h) share.  Part
 * of the network solver (netsolver_impl.h); internal to src/net. */
#ifndef HCT_NETSWEEP_H
#define HCT_NETSWEEP_H

#include "net/netsolver_impl.h"

/* One sweep of the node rules at the flows in s->Q and pressures p, H
 * updated in place; on s->nws threads along s->lev when it has levels. */
int hct_netsweep_sweep(struct hct_netsolver *s, const double *p, double *H);
/* s->order: the nodes by decreasing pressure p. */
void hct_netsweep_order(struct hct_netsolver *s, const double *p);
/* y = M^-1 y for a dense m x m M (row-major, overwritten); nonzero when
 * M is singular. */
int hct_netsweep_dense_solve(double *M, double *y, size_t m);

#endif
