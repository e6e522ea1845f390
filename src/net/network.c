/* network.c — building and validating a network graph (network.h).
 *
 * Validation is structural and runs before any solve: a network that
 * passes has a unique pressure field for any positive resistances.  The
 * flow through a node of degree 1 without a boundary condition is zero,
 * and so is the flow into any part that hangs off the rest by such
 * dead-end chains: they are pruned here (repeatedly removing inner nodes of
 * degree 1) and reported, because their hematocrit is undefined.
 */
#include "net/network.h"
#include "core/mem.h"
#include "core/status.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void hct_network_init(struct hct_network *net)
{
	memset(net, 0, sizeof *net);
	net->pressure_unit = HCT_MMHG_PA;
	net->flow_unit = HCT_NL_MIN_M3_S;
	net->pressure_name = "mmHg";
	net->flow_name = "nl/min";
}

void hct_network_free(struct hct_network *net)
{
	free(net->node);
	free(net->seg);
	free(net->adj_ptr);
	free(net->adj);
	hct_network_init(net);
}

static int grow(void **p, size_t *cap, size_t need, size_t size)
{
	if (need <= *cap)
		return HCT_OK;
	size_t c = *cap ? *cap : 64;
	while (c < need && c <= SIZE_MAX / 2)
		c *= 2;
	int st = hct_mem_resize(p, c, size, "the network elements");
	if (!st)
		*cap = c;
	return st;
}

int hct_network_add_node(struct hct_network *net, long id, size_t *index)
{
	int st = grow((void **)&net->node, &net->cap_node, net->nnode + 1, sizeof *net->node);
	if (st)
		return st;
	net->node[net->nnode] = (struct hct_net_node){id, NAN, NAN, NAN, HCT_BC_NONE, NAN, NAN, 0};
	if (index)
		*index = net->nnode;
	net->nnode++;
	return HCT_OK;
}

int hct_network_add_segment(struct hct_network *net, long id, size_t from, size_t to,
			    double d, double l, size_t *index)
{
	int st = grow((void **)&net->seg, &net->cap_seg, net->nseg + 1, sizeof *net->seg);
	if (st)
		return st;
	net->seg[net->nseg] = (struct hct_net_segment){id, from, to, d, l, NAN, NAN, 0};
	if (index)
		*index = net->nseg;
	net->nseg++;
	return HCT_OK;
}

/* Contract in network.h. */
bool hct_network_segment_out_of_bounds(double d, double l, char *buf, size_t n)
{
	if (!(d >= HCT_NET_D_MIN && d <= HCT_NET_D_MAX))
		snprintf(buf, n, "diameter %g um is outside [%g, %g] um", d, HCT_NET_D_MIN,
			 HCT_NET_D_MAX);
	else if (!isnan(l) && !(l >= HCT_NET_L_MIN && l <= HCT_NET_L_MAX))
		snprintf(buf, n, "length %g um is outside [%g, %g] um", l, HCT_NET_L_MIN,
			 HCT_NET_L_MAX);
	else
		return false;
	return true;
}

/* Contract in network.h. */
bool hct_network_node_out_of_bounds(const struct hct_network *net, double x, double y,
				    double z, enum hct_bc bc, double value, char *buf, size_t n)
{
	const double c[3] = {x, y, z};
	for (int k = 0; k < 3; k++)
		if (!isnan(c[k]) && !(fabs(c[k]) <= HCT_NET_X_MAX)) {
			snprintf(buf, n, "coordinate %c = %g um is beyond +-%g um", "xyz"[k], c[k],
				 HCT_NET_X_MAX);
			return true;
		}
	if (bc == HCT_BC_PRESSURE && !(fabs(value) * net->pressure_unit <= HCT_NET_P_MAX))
		snprintf(buf, n, "pressure %g %s is beyond +-%.6g %s (%g Pa)", value,
			 net->pressure_name, HCT_NET_P_MAX / net->pressure_unit, net->pressure_name,
			 HCT_NET_P_MAX);
	else if (bc == HCT_BC_FLOW && !(fabs(value) * net->flow_unit <= HCT_NET_Q_MAX))
		snprintf(buf, n, "flow %g %s is beyond +-%.6g %s (%g m^3/s)", value, net->flow_name,
			 HCT_NET_Q_MAX / net->flow_unit, net->flow_name, HCT_NET_Q_MAX);
	else
		return false;
	return true;
}

/* Contract in network.h. */
bool hct_network_no_drive(const struct hct_network *net, double *p)
{
	bool have_p = false;
	double p0 = NAN;
	for (size_t i = 0; i < net->nnode; i++) {
		const struct hct_net_node *v = &net->node[i];
		if (v->bc == HCT_BC_FLOW && v->value != 0)
			return false;
		if (v->bc == HCT_BC_PRESSURE) {
			if (have_p && v->value != p0)
				return false;
			p0 = v->value;
			have_p = true;
		}
	}
	*p = p0;
	return true;
}

struct idpair {
	long id;
	size_t idx;
};

static int cmp_idpair(const void *a, const void *b)
{
	const struct idpair *x = a, *y = b;
	return (x->id > y->id) - (x->id < y->id);
}

/* Sort (id, index) pairs; the first duplicate id goes to *dup (or -1). */
static int sorted_ids(size_t n, const long *ids, size_t stride_unused, struct idpair **out)
{
	(void)stride_unused;
	struct idpair *p = malloc((n ? n : 1) * sizeof *p);
	if (!p)
		return hct_error(HCT_ENOMEM, "out of memory sorting %zu ids", n);
	for (size_t i = 0; i < n; i++)
		p[i] = (struct idpair){ids[i], i};
	qsort(p, n, sizeof *p, cmp_idpair);
	*out = p;
	return HCT_OK;
}

int hct_network_index(const struct hct_network *net, struct hct_node_index *ix)
{
	long *ids = malloc((net->nnode ? net->nnode : 1) * sizeof *ids);
	struct idpair *p;
	int st;
	memset(ix, 0, sizeof *ix);
	if (!ids)
		return hct_error(HCT_ENOMEM, "out of memory indexing %zu nodes", net->nnode);
	for (size_t i = 0; i < net->nnode; i++)
		ids[i] = net->node[i].id;
	st = sorted_ids(net->nnode, ids, 0, &p);
	free(ids);
	if (st)
		return st;
	ix->id = malloc((net->nnode ? net->nnode : 1) * sizeof *ix->id);
	ix->idx = malloc((net->nnode ? net->nnode : 1) * sizeof *ix->idx);
	if (!ix->id || !ix->idx) {
		free(p);
		hct_node_index_free(ix);
		return hct_error(HCT_ENOMEM, "out of memory indexing %zu nodes", net->nnode);
	}
	for (size_t i = 0; i < net->nnode; i++) {
		if (i && p[i].id == p[i - 1].id) {
			long id = p[i].id;
			free(p);
			hct_node_index_free(ix);
			return hct_error(HCT_EINVAL, "node %ld is defined twice", id);
		}
		ix->id[i] = p[i].id;
		ix->idx[i] = p[i].idx;
	}
	ix->n = net->nnode;
	free(p);
	return HCT_OK;
}

size_t hct_network_find_node(const struct hct_node_index *ix, long id)
{
	size_t lo = 0, hi = ix->n;
	while (lo < hi) {
		size_t m = lo + (hi - lo) / 2;
		if (ix->id[m] < id)
			lo = m + 1;
		else
			hi = m;
	}
	return lo < ix->n && ix->id[lo] == id ? ix->idx[lo] : SIZE_MAX;
}

void hct_node_index_free(struct hct_node_index *ix)
{
	free(ix->id);
	free(ix->idx);
	memset(ix, 0, sizeof *ix);
}

static int check_segment_ids(const struct hct_network *net)
{
	long *ids = malloc((net->nseg ? net->nseg : 1) * sizeof *ids);
	struct idpair *p;
	int st = HCT_OK;
	if (!ids)
		return hct_error(HCT_ENOMEM, "out of memory checking %zu segments", net->nseg);
	for (size_t i = 0; i < net->nseg; i++)
		ids[i] = net->seg[i].id;
	st = sorted_ids(net->nseg, ids, 0, &p);
	free(ids);
	if (st)
		return st;
	for (size_t i = 1; i < net->nseg && !st; i++)
		if (p[i].id == p[i - 1].id)
			st = hct_error(HCT_EINVAL, "segment %ld is defined twice", p[i].id);
	free(p);
	return st;
}

static int build_adjacency(struct hct_network *net)
{
	size_t n = net->nnode;
	free(net->adj_ptr);
	free(net->adj);
	net->adj_ptr = calloc(n + 1, sizeof *net->adj_ptr);
	net->adj = malloc((net->nseg ? 2 * net->nseg : 1) * sizeof *net->adj);
	if (!net->adj_ptr || !net->adj)
		return hct_error(HCT_ENOMEM, "out of memory for the adjacency of %zu nodes", n);
	for (size_t s = 0; s < net->nseg; s++) {
		net->adj_ptr[net->seg[s].from + 1]++;
		net->adj_ptr[net->seg[s].to + 1]++;
	}
	net->maxdeg = 0;
	for (size_t i = 0; i < n; i++) {
		if (net->adj_ptr[i + 1] > net->maxdeg)
			net->maxdeg = net->adj_ptr[i + 1];
		net->adj_ptr[i + 1] += net->adj_ptr[i];
	}
	size_t *fill = malloc((n ? n : 1) * sizeof *fill);
	if (!fill)
		return hct_error(HCT_ENOMEM, "out of memory for the adjacency of %zu nodes", n);
	memcpy(fill, net->adj_ptr, n * sizeof *fill);
	for (size_t s = 0; s < net->nseg; s++) {
		net->adj[fill[net->seg[s].from]++] = s;
		net->adj[fill[net->seg[s].to]++] = s;
	}
	free(fill);
	return HCT_OK;
}

static size_t other_end(const struct hct_network *net, size_t s, size_t i)
{
	return net->seg[s].from == i ? net->seg[s].to : net->seg[s].from;
}

/* Contract in network.h. */
int hct_network_check(struct hct_network *net, bool require_hd)
{
	size_t line;
	return hct_network_check_line(net, require_hd, &line);
}

/* Contract in network.h. */
int hct_network_check_line(struct hct_network *net, bool require_hd, size_t *line)
{
	size_t n = net->nnode, npress = 0;
	char msg[256];
	int st;
	*line = 0;
	if (n == 0 || net->nseg == 0)
		return hct_error(HCT_EINVAL, "the network has no %s", n ? "segments" : "nodes");
	for (size_t s = 0; s < net->nseg; s++) {
		const struct hct_net_segment *g = &net->seg[s];
		*line = g->line;
		if (g->from >= n || g->to >= n)
			return hct_error(HCT_EINVAL, "segment %ld: node index out of range", g->id);
		if (g->from == g->to)
			return hct_error(HCT_EINVAL, "segment %ld starts and ends at node %ld", g->id,
					 net->node[g->from].id);
		if (!(g->d > 0) || !isfinite(g->d))
			return hct_error(HCT_EINVAL, "segment %ld: diameter %g um must be positive",
					 g->id, g->d);
		if (!(g->l > 0) || !isfinite(g->l))
			return hct_error(HCT_EINVAL, "segment %ld: length %g um must be positive "
					 "(nodes %ld and %ld coincide?)", g->id, g->l,
					 net->node[g->from].id, net->node[g->to].id);
		if (hct_network_segment_out_of_bounds(g->d, g->l, msg, sizeof msg))
			return hct_error(HCT_EINVAL, "segment %ld: %s", g->id, msg);
	}
	*line = 0;
	struct hct_node_index ix;
	if ((st = hct_network_index(net, &ix)))
		return st;
	hct_node_index_free(&ix);
	if ((st = check_segment_ids(net)) || (st = build_adjacency(net)))
		return st;
	for (size_t i = 0; i < n; i++) {
		const struct hct_net_node *v = &net->node[i];
		size_t deg = net->adj_ptr[i + 1] - net->adj_ptr[i];
		*line = v->line;
		if (v->bc != HCT_BC_NONE && !isfinite(v->value))
			return hct_error(HCT_EINVAL, "node %ld: boundary value %g is not finite",
					 v->id, v->value);
		if (hct_network_node_out_of_bounds(net, v->x, v->y, v->z, v->bc, v->value, msg,
						   sizeof msg))
			return hct_error(HCT_EINVAL, "node %ld: %s", v->id, msg);
		if (!isnan(v->hd) && !(v->hd >= 0 && v->hd < 1))
			return hct_error(HCT_EINVAL, "node %ld: inflow hematocrit %g is not in [0, 1)",
					 v->id, v->hd);
		if (require_hd && isnan(v->hd) &&
		    (v->bc == HCT_BC_PRESSURE || (v->bc == HCT_BC_FLOW && v->value > 0)))
			return hct_error(HCT_EINVAL, "node %ld: a %s boundary%s needs an inflow "
					 "hematocrit", v->id,
					 v->bc == HCT_BC_PRESSURE ? "pressure" : "flow",
					 v->bc == HCT_BC_FLOW ? " with inflow" : "");
		if (deg == 0)
			return hct_error(HCT_EINVAL, "node %ld belongs to no segment", v->id);
		if (v->bc == HCT_BC_PRESSURE)
			npress++;
	}
	*line = 0;
	if (npress == 0)
		return hct_error(HCT_EINVAL, "no pressure boundary: the pressure is defined only up "
				 "to a constant (give at least one node a pressure)");
	/* Connectivity: breadth-first from every pressure node. */
	size_t *queue = malloc(n * sizeof *queue), head = 0, tail = 0;
	unsigned char *seen = calloc(n, 1);
	size_t *deg = malloc(n * sizeof *deg);
	if (!queue || !seen || !deg) {
		free(queue);
		free(seen);
		free(deg);
		return hct_error(HCT_ENOMEM, "out of memory checking %zu nodes", n);
	}
	for (size_t i = 0; i < n; i++)
		if (net->node[i].bc == HCT_BC_PRESSURE) {
			seen[i] = 1;
			queue[tail++] = i;
		}
	while (head < tail) {
		size_t i = queue[head++];
		for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
			size_t j = other_end(net, net->adj[k], i);
			if (!seen[j]) {
				seen[j] = 1;
				queue[tail++] = j;
			}
		}
	}
	st = HCT_OK;
	if (tail < n) {
		size_t first = SIZE_MAX;
		for (size_t i = 0; i < n && first == SIZE_MAX; i++)
			if (!seen[i])
				first = i;
		*line = net->seg[net->adj[net->adj_ptr[first]]].line;
		st = hct_error(HCT_EINVAL, "%zu node%s not connected to any pressure boundary, "
			       "node %ld among them (a disconnected part of the network)", n - tail,
			       n - tail == 1 ? " is" : "s are", net->node[first].id);
	}
	/* Dead ends: prune inner nodes of degree 1, repeatedly. */
	for (size_t i = 0; i < n && !st; i++)
		deg[i] = net->adj_ptr[i + 1] - net->adj_ptr[i];
	head = tail = 0;
	for (size_t i = 0; i < n && !st; i++)
		if (deg[i] == 1 && net->node[i].bc == HCT_BC_NONE)
			queue[tail++] = i;
	if (!st && tail > 0) {
		size_t tip = queue[0], cut = 0;
		memset(seen, 0, n);
		while (head < tail) {
			size_t i = queue[head++];
			seen[i] = 1;
			for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
				size_t j = other_end(net, net->adj[k], i);
				if (seen[j])
					continue;
				cut++;
				if (--deg[j] == 1 && net->node[j].bc == HCT_BC_NONE)
					queue[tail++] = j;
			}
		}
		size_t s = net->adj[net->adj_ptr[tip]];
		*line = net->seg[s].line;
		st = hct_error(HCT_EINVAL, "node %ld is a dead end (one segment, no boundary "
			       "condition): segment %ld%s carries no flow and has no hematocrit",
			       net->node[tip].id, net->seg[s].id,
			       cut > 1 ? " and others behind it" : "");
	}
	free(queue);
	free(seen);
	free(deg);
	return st;
}

size_t hct_network_count_multi(const struct hct_network *net)
{
	size_t c = 0;
	if (!net->adj_ptr)
		return 0;
	for (size_t i = 0; i < net->nnode; i++)
		if (net->adj_ptr[i + 1] - net->adj_ptr[i] > 3)
			c++;
	return c;
}
