/* netlevels.c — the levels of the flow graph (netlevels.h). */
#include "net/netlevels.h"
#include "core/status.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* Contract in netlevels.h. */
int hct_netlevels_alloc(size_t N, size_t S, struct hct_netlevels **out)
{
	struct hct_netlevels *lv = calloc(1, sizeof *lv);
	*out = NULL;
	if (!lv)
		return HCT_ENOMEM;
	if (!(lv->lev = malloc((N ? N : 1) * sizeof *lv->lev)) ||
	    !(lv->lptr = malloc((N + 1) * sizeof *lv->lptr)) ||
	    !(lv->lnode = malloc((N ? N : 1) * sizeof *lv->lnode)) ||
	    !(lv->lflag = malloc(N ? N : 1)) || !(lv->ldir = malloc(S ? S : 1))) {
		hct_netlevels_free(lv);
		return HCT_ENOMEM;
	}
	*out = lv;
	return HCT_OK;
}

void hct_netlevels_free(struct hct_netlevels *lv)
{
	if (!lv)
		return;
	free(lv->lev);
	free(lv->lptr);
	free(lv->lnode);
	free(lv->lflag);
	free(lv->ldir);
	free(lv);
}

/* The levels of the flow graph, built along s->order: a node's level is
 * one more than the highest of the nodes its inflows come from, so that
 * the nodes of a level depend on none of each other (a rule reads the
 * hematocrits and flows of its node's inflows and writes those of its
 * outflows only).  Within a level the nodes keep their order.  False
 * when the order is not one of the flows (an outflow into a node placed
 * before: equal pressures at the two ends of a segment without flow);
 * the sweep then runs in order on one thread.  The levels depend on the
 * flow directions only, which are recorded in lv->ldir. */
static bool build(struct hct_netlevels *lv, const struct hct_netsolver *s)
{
	const struct hct_network *net = s->net;
	const size_t N = s->N;
	size_t L = 0;
	memset(lv->lev, 0, N * sizeof *lv->lev);
	memset(lv->lflag, 0, N);
	for (size_t r = 0; r < N; r++) {
		size_t i = s->order[r].i, m = 0;
		lv->lflag[i] |= 2;
		for (size_t b = net->adj_ptr[i]; b < net->adj_ptr[i + 1]; b++) {
			size_t t = net->adj[b];
			if (!hct_netsolver_leaves(s, i, t))
				continue;
			size_t j = net->seg[t].from == i ? net->seg[t].to : net->seg[t].from;
			if (lv->lflag[j] & 2)
				return false;
			if (lv->lev[j] < lv->lev[i] + 1)
				lv->lev[j] = lv->lev[i] + 1;
			m++;
		}
		lv->lflag[i] |= m > 1;
		if (lv->lev[i] + 1 > L)
			L = lv->lev[i] + 1;
	}
	/* Counting sort by level, stable. */
	memset(lv->lptr, 0, (L + 1) * sizeof *lv->lptr);
	for (size_t i = 0; i < N; i++)
		lv->lptr[lv->lev[i] + 1]++;
	for (size_t l = 0; l < L; l++)
		lv->lptr[l + 1] += lv->lptr[l];
	for (size_t r = 0; r < N; r++) {
		size_t i = s->order[r].i;
		lv->lnode[lv->lptr[lv->lev[i]]++] = i;
	}
	for (size_t l = L; l > 0; l--)
		lv->lptr[l] = lv->lptr[l - 1];
	lv->lptr[0] = 0;
	lv->nlev = L;
	for (size_t t = 0; t < s->S; t++)
		lv->ldir[t] = hct_netsolver_leaves(s, net->seg[t].from, t);
	return true;
}

/* Contract in netlevels.h. */
void hct_netlevels_build(struct hct_netlevels *lv, const struct hct_netsolver *s)
{
	lv->valid = build(lv, s);
}

/* The levels hold for the current flows: no segment has changed
 * direction since they were built (on the 1e5-segment honeycombs
 * building them took a tenth of a sweep). */
bool hct_netlevels_hold(const struct hct_netlevels *lv, const struct hct_netsolver *s)
{
	if (!lv->valid)
		return false;
	for (size_t t = 0; t < s->S; t++)
		if (lv->ldir[t] != hct_netsolver_leaves(s, s->net->seg[t].from, t))
			return false;
	return true;
}

