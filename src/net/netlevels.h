/* netlevels.h — the levels of the flow graph (netlevels.c), along which
 * the fixed point's sweep runs on several threads (netsweep.h): a node's
 * level is one more than the highest of the nodes its inflows come from,
 * so that the nodes of a level depend on none of each other.  Part of
 * the network solver (netsolver_impl.h); internal to src/net. */
#ifndef HCT_NETLEVELS_H
#define HCT_NETLEVELS_H

#include "net/netsolver_impl.h"

/* Level l of nlev is lnode[lptr[l] .. lptr[l + 1]); lflag bit 1: more
 * than one outflow, bit 2: placed (while building); ldir: the flow
 * directions they were built for (1: from -> to), valid while valid. */
struct hct_netlevels {
	size_t *lev, *lptr, *lnode, nlev;
	unsigned char *lflag, *ldir;
	bool valid;
};

/* Room for the levels of N nodes and S segments, none valid; HCT_ENOMEM. */
int hct_netlevels_alloc(size_t N, size_t S, struct hct_netlevels **out);
void hct_netlevels_free(struct hct_netlevels *lv);
/* Build them along s->order at the flows s->Q; lv->valid false when the
 * order is not one of the flows. */
void hct_netlevels_build(struct hct_netlevels *lv, const struct hct_netsolver *s);
/* They are valid and hold for the flows s->Q: no segment has changed
 * direction since they were built. */
bool hct_netlevels_hold(const struct hct_netlevels *lv, const struct hct_netsolver *s);

#endif
