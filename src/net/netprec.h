/* netprec.h — the block preconditioner of GMRES (netprec.c), the inverse
 * of the block-triangular part of the Jacobian: CHOLMOD on the pressure
 * Laplacian, then a downstream sweep of small dense solves for the
 * hematocrits.  Part of the network solver (netsolver_impl.h); internal
 * to src/net. */
#ifndef HCT_NETPREC_H
#define HCT_NETPREC_H

#include "net/netsolver_impl.h"

struct hct_netprec {
	double shift;                /* added to the hematocrit diagonal */
	size_t *gptr, *gseg, *gmark; /* outflow groups: node order, segments */
	double *gmat, *grhs;         /* dense block of one group */
	double *ptmp;                /* n scratch */
};

/* A preconditioner for the network and n unknowns; HCT_ENOMEM. */
int hct_netprec_alloc(const struct hct_network *net, size_t n, struct hct_netprec **out);
void hct_netprec_free(struct hct_netprec *pc);
/* After the Jacobian at u (hct_netrules_jacobian, which left the
 * conductances in s->G): factor the pressure Laplacian s->lap, group the
 * hematocrit rows by node in flow order; shift on the hematocrit
 * diagonal.  HCT_EUNSTABLE when the groups miss a row. */
int hct_netprec_setup(struct hct_netprec *pc, struct hct_netsolver *s, const double *u,
		      double shift);
/* z = P^-1 r (may alias), with val the Jacobian's values in s's pattern;
 * HCT_EUNSTABLE for a singular block. */
int hct_netprec_solve(struct hct_netprec *pc, struct hct_netsolver *s, const double *val,
		      const double *r, double *z);
/* z = (J + shift on the hematocrit rows) v, J's values in val. */
void hct_netprec_jtimes(const struct hct_netprec *pc, const struct hct_netsolver *s,
			const double *val, const double *v, double *z);

#endif
