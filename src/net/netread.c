/* netread.c — the native and NetFlowV2 network file formats (netread.h).
 *
 * The file is read into memory as lines first, so that the format can be
 * told from its first lines and every message can name its line.
 * Numbers are parsed strictly (core/parse.h): "12x" is an error, not 12.
 * Values are held to the bounds of network.h here, where the line is
 * known; a count read from a file (NetFlowV2) is checked against the
 * lines that follow it before anything is allocated for it.
 */
#include "net/netread.h"
#include "core/mem.h"
#include "core/parse.h"
#include "core/status.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAXTOK 16

struct lines {
	char **v;
	size_t n;
	const char *name;
};

static void lines_free(struct lines *l)
{
	for (size_t i = 0; i < l->n; i++)
		free(l->v[i]);
	free(l->v);
}

static int lines_read(FILE *f, const char *name, struct lines *l)
{
	size_t cap = 0;
	char *buf = NULL;
	size_t bn = 0;
	ssize_t len;
	l->v = NULL;
	l->n = 0;
	l->name = name;
	while ((len = getline(&buf, &bn, f)) >= 0) {
		if (l->n == cap) {
			size_t nc = cap ? 2 * cap : 1024;
			char **q = realloc(l->v, nc * sizeof *q);
			if (!q) {
				free(buf);
				lines_free(l);
				return hct_error(HCT_ENOMEM, "%s: out of memory", name);
			}
			l->v = q;
			cap = nc;
		}
		while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r'))
			buf[--len] = 0;
		if (strlen(buf) != (size_t)len) {
			free(buf);
			lines_free(l);
			return hct_error(HCT_ESYNTAX, "%s:%zu: NUL byte in a text file", name,
					 l->n + 1);
		}
		l->v[l->n++] = buf;
		buf = NULL;
		bn = 0;
	}
	free(buf);
	if (ferror(f)) {
		lines_free(l);
		return hct_error(HCT_EIO, "%s: read error: %s", name, strerror(errno));
	}
	return HCT_OK;
}

/* Split a copy of line into whitespace tokens (at most MAXTOK). */
static size_t tokens(const char *line, char *copy, size_t ncopy, char **tok, bool hash_comment)
{
	size_t n = 0;
	char *save = NULL, *t;
	snprintf(copy, ncopy, "%s", line);
	if (hash_comment) {
		char *h = strchr(copy, '#');
		if (h)
			*h = 0;
	}
	for (t = strtok_r(copy, " \t", &save); t && n < MAXTOK; t = strtok_r(NULL, " \t", &save))
		tok[n++] = t;
	return n;
}

int hct_netformat_parse(const char *name)
{
	if (!strcmp(name, "auto"))
		return HCT_NETFORMAT_AUTO;
	if (!strcmp(name, "native"))
		return HCT_NETFORMAT_NATIVE;
	if (!strcmp(name, "netflow"))
		return HCT_NETFORMAT_NETFLOW;
	return -1;
}

const char *hct_netformat_name(enum hct_netformat f)
{
	return f == HCT_NETFORMAT_NATIVE ? "native" : f == HCT_NETFORMAT_NETFLOW ? "netflow" : "auto";
}

#define SYNTAX(l, i, ...) syntax_error((l), (i), __VA_ARGS__)

__attribute__((format(printf, 3, 4)))
static int syntax_error(const struct lines *l, size_t i, const char *fmt, ...)
{
	char msg[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	return hct_error(HCT_ESYNTAX, "%s:%zu: %s", l->name, i + 1, msg);
}

static int num(const struct lines *l, size_t i, const char *tok, const char *what, double *v)
{
	if (hct_parse_double(tok, v))
		return SYNTAX(l, i, "%s: '%s' is not a number", what, tok);
	return HCT_OK;
}

static int integer(const struct lines *l, size_t i, const char *tok, const char *what, long *v)
{
	if (hct_parse_long(tok, v))
		return SYNTAX(l, i, "%s: '%s' is not an integer", what, tok);
	return HCT_OK;
}

/* ---- native ----------------------------------------------------------------- */

struct unit {
	const char *name;
	double si;
};

static const struct unit punits[] = {
	{"mmHg", HCT_MMHG_PA}, {"Pa", 1}, {"kPa", 1e3}, {"cmH2O", 98.0665}, {NULL, 0}};
static const struct unit qunits[] = {
	{"nl/min", HCT_NL_MIN_M3_S}, {"ul/min", 1e-9 / 60}, {"um3/s", 1e-18}, {"nl/s", 1e-12},
	{NULL, 0}};

static const struct unit *find_unit(const struct unit *u, const char *name)
{
	for (; u->name; u++)
		if (!strcmp(u->name, name))
			return u;
	return NULL;
}

/* A hash map from node id to index, open addressing. */
struct idmap {
	long *key;
	size_t *val;
	size_t cap, n;
};

static size_t idhash(long id, size_t cap)
{
	unsigned long long x = (unsigned long long)id * 0x9E3779B97F4A7C15ull;
	return (size_t)(x ^ (x >> 29)) & (cap - 1);
}

static int idmap_grow(struct idmap *m)
{
	size_t nc = m->cap ? 2 * m->cap : 1024;
	long *k = malloc(nc * sizeof *k);
	size_t *v = malloc(nc * sizeof *v);
	if (!k || !v) {
		free(k);
		free(v);
		return hct_error(HCT_ENOMEM, "out of memory for the node table");
	}
	for (size_t i = 0; i < nc; i++)
		v[i] = SIZE_MAX;
	for (size_t i = 0; i < m->cap; i++)
		if (m->val[i] != SIZE_MAX) {
			size_t h = idhash(m->key[i], nc);
			while (v[h] != SIZE_MAX)
				h = (h + 1) & (nc - 1);
			k[h] = m->key[i];
			v[h] = m->val[i];
		}
	free(m->key);
	free(m->val);
	m->key = k;
	m->val = v;
	m->cap = nc;
	return HCT_OK;
}

/* The index of id, or SIZE_MAX. */
static size_t idmap_get(const struct idmap *m, long id)
{
	if (!m->cap)
		return SIZE_MAX;
	size_t h = idhash(id, m->cap);
	while (m->val[h] != SIZE_MAX) {
		if (m->key[h] == id)
			return m->val[h];
		h = (h + 1) & (m->cap - 1);
	}
	return SIZE_MAX;
}

static int idmap_put(struct idmap *m, long id, size_t idx)
{
	int st;
	if (2 * (m->n + 1) > m->cap && (st = idmap_grow(m)))
		return st;
	size_t h = idhash(id, m->cap);
	while (m->val[h] != SIZE_MAX)
		h = (h + 1) & (m->cap - 1);
	m->key[h] = id;
	m->val[h] = idx;
	m->n++;
	return HCT_OK;
}

static void idmap_free(struct idmap *m)
{
	free(m->key);
	free(m->val);
}

static int node_get(struct hct_network *net, struct idmap *m, long id, size_t *idx)
{
	size_t i = idmap_get(m, id);
	int st;
	if (i != SIZE_MAX) {
		*idx = i;
		return HCT_OK;
	}
	if ((st = hct_network_add_node(net, id, idx)) || (st = idmap_put(m, id, *idx)))
		return st;
	return HCT_OK;
}

static double dist(const struct hct_net_node *a, const struct hct_net_node *b)
{
	double dx = a->x - b->x, dy = a->y - b->y, dz = a->z - b->z;
	return sqrt(dx * dx + dy * dy + dz * dz);
}

static int read_native(const struct lines *l, struct hct_network *net,
		       struct hct_netread_info *info)
{
	struct idmap m = {0}, segs = {0};
	size_t first = SIZE_MAX;
	char msg[256];
	bool units = false;
	int st = HCT_OK;
	char *tok[MAXTOK];
	for (size_t i = 0; i < l->n && !st; i++) {
		size_t len = strlen(l->v[i]) + 1;
		char *copy = malloc(len);
		if (!copy) {
			st = hct_error(HCT_ENOMEM, "out of memory");
			break;
		}
		size_t nt = tokens(l->v[i], copy, len, tok, true);
		if (nt == 0) {
			free(copy);
			continue;
		}
		if (first == SIZE_MAX) {
			first = i;
			if (strcmp(tok[0], "hct-network") || nt != 2 || strcmp(tok[1], "1"))
				st = SYNTAX(l, i, "a native network file starts with the line "
					    "'hct-network 1'");
			free(copy);
			continue;
		}
		const char *kw = tok[0];
		if (!strcmp(kw, "units")) {
			const struct unit *pu, *qu;
			if (nt != 3)
				st = SYNTAX(l, i, "units: expected 'units PRESSURE FLOW'");
			else if (units)
				st = SYNTAX(l, i, "units given twice");
			else if (net->nseg || net->nnode)
				st = SYNTAX(l, i, "units must come before nodes and segments");
			else if (!(pu = find_unit(punits, tok[1])))
				st = SYNTAX(l, i, "unknown pressure unit '%s' (mmHg, Pa, kPa, cmH2O)",
					    tok[1]);
			else if (!(qu = find_unit(qunits, tok[2])))
				st = SYNTAX(l, i, "unknown flow unit '%s' (nl/min, ul/min, nl/s, um3/s)",
					    tok[2]);
			else {
				net->pressure_unit = pu->si;
				net->pressure_name = pu->name;
				net->flow_unit = qu->si;
				net->flow_name = qu->name;
				units = true;
			}
		} else if (!strcmp(kw, "node")) {
			long id;
			double x, y, z;
			size_t k;
			if (nt != 5)
				st = SYNTAX(l, i, "node: expected 'node ID X Y Z'");
			else if (!(st = integer(l, i, tok[1], "node id", &id)) &&
				 !(st = num(l, i, tok[2], "x", &x)) && !(st = num(l, i, tok[3], "y", &y)) &&
				 !(st = num(l, i, tok[4], "z", &z)) &&
				 !(st = node_get(net, &m, id, &k))) {
				if (!isnan(net->node[k].x))
					st = SYNTAX(l, i, "node %ld: coordinates given twice", id);
				else if (hct_network_node_out_of_bounds(net, x, y, z, HCT_BC_NONE, 0,
									msg, sizeof msg))
					st = SYNTAX(l, i, "node %ld: %s", id, msg);
				net->node[k].x = x;
				net->node[k].y = y;
				net->node[k].z = z;
				if (net->node[k].bc == HCT_BC_NONE)
					net->node[k].line = i + 1;
			}
		} else if (!strcmp(kw, "seg")) {
			long id, a, b;
			double d, len_um = NAN;
			size_t ia, ib, dup;
			if (nt != 6)
				st = SYNTAX(l, i, "seg: expected 'seg ID FROM TO D L'");
			else if (!(st = integer(l, i, tok[1], "segment id", &id)) &&
				 !(st = integer(l, i, tok[2], "from node", &a)) &&
				 !(st = integer(l, i, tok[3], "to node", &b)) &&
				 !(st = num(l, i, tok[4], "diameter", &d)) &&
				 !(strcmp(tok[5], "-") && (st = num(l, i, tok[5], "length", &len_um)))) {
				if (!(d > 0))
					st = SYNTAX(l, i, "segment %ld: diameter %g must be positive", id, d);
				else if (!isnan(len_um) && !(len_um > 0))
					st = SYNTAX(l, i, "segment %ld: length %g must be positive", id,
						    len_um);
				else if (hct_network_segment_out_of_bounds(d, len_um, msg, sizeof msg))
					st = SYNTAX(l, i, "segment %ld: %s", id, msg);
				else if (a == b)
					st = SYNTAX(l, i, "segment %ld starts and ends at node %ld", id, a);
				else if ((dup = idmap_get(&segs, id)) != SIZE_MAX)
					st = SYNTAX(l, i, "segment %ld is defined twice (first on line %zu)",
						    id, dup + 1);
				else if (!(st = node_get(net, &m, a, &ia)) &&
					 !(st = node_get(net, &m, b, &ib)) &&
					 !(st = idmap_put(&segs, id, i)) &&
					 !(st = hct_network_add_segment(net, id, ia, ib, d, len_um, NULL)))
					net->seg[net->nseg - 1].line = i + 1;
			}
		} else if (!strcmp(kw, "pressure") || !strcmp(kw, "flow")) {
			long id;
			double v, hd = NAN;
			if (nt != 3 && nt != 4)
				st = SYNTAX(l, i, "%s: expected '%s NODE VALUE [HD]'", kw, kw);
			else if (!(st = integer(l, i, tok[1], "node", &id)) &&
				 !(st = num(l, i, tok[2], kw, &v)) &&
				 !(nt == 4 && (st = num(l, i, tok[3], "inflow hematocrit", &hd)))) {
				size_t k = idmap_get(&m, id);
				if (k == SIZE_MAX)
					st = SYNTAX(l, i, "%s: node %ld is not defined (yet): put boundary "
						    "lines after the segments", kw, id);
				else if (net->node[k].bc != HCT_BC_NONE)
					st = SYNTAX(l, i, "node %ld has two boundary conditions", id);
				else if (!isnan(hd) && !(hd >= 0 && hd < 1))
					st = SYNTAX(l, i, "node %ld: inflow hematocrit %g is not in [0, 1)",
						    id, hd);
				else if (hct_network_node_out_of_bounds(
						 net, NAN, NAN, NAN,
						 kw[0] == 'p' ? HCT_BC_PRESSURE : HCT_BC_FLOW, v, msg,
						 sizeof msg))
					st = SYNTAX(l, i, "node %ld: %s", id, msg);
				else {
					net->node[k].bc = kw[0] == 'p' ? HCT_BC_PRESSURE : HCT_BC_FLOW;
					net->node[k].value = v;
					net->node[k].hd = hd;
					net->node[k].line = i + 1;
				}
			}
		} else
			st = SYNTAX(l, i, "unknown keyword '%s' (units, node, seg, pressure, flow)", kw);
		free(copy);
	}
	if (!st && first == SIZE_MAX)
		st = hct_error(HCT_ESYNTAX, "%s: empty network file", l->name);
	if (!st && net->nseg == 0)
		st = hct_error(HCT_ESYNTAX, "%s: no segments", l->name);
	for (size_t k = 0; k < net->nseg && !st; k++) {
		struct hct_net_segment *g = &net->seg[k];
		if (!isnan(g->l))
			continue;
		const struct hct_net_node *a = &net->node[g->from], *b = &net->node[g->to];
		if (isnan(a->x) || isnan(b->x))
			st = SYNTAX(l, g->line - 1, "segment %ld has no length and node %ld has no "
				    "coordinates", g->id, isnan(a->x) ? a->id : b->id);
		else if (!((g->l = dist(a, b)) > 0))
			st = SYNTAX(l, g->line - 1, "segment %ld: nodes %ld and %ld coincide (length 0)",
				    g->id, a->id, b->id);
		else if (hct_network_segment_out_of_bounds(g->d, g->l, msg, sizeof msg))
			st = SYNTAX(l, g->line - 1, "segment %ld: %s (from the coordinates of nodes "
				    "%ld and %ld)", g->id, msg, a->id, b->id);
	}
	idmap_free(&segs);
	idmap_free(&m);
	info->format = HCT_NETFORMAT_NATIVE;
	return st;
}

/* ---- NetFlowV2 ----------------------------------------------------------- */

/* The next line at or after *i, which must exist. */
static int need_line(const struct lines *l, size_t i, const char *what)
{
	if (i >= l->n)
		return hct_error(HCT_ESYNTAX, "%s:%zu: end of file, expected %s", l->name, l->n,
				 what);
	return HCT_OK;
}

static int count_line(const struct lines *l, size_t i, const char *what, long *n)
{
	char *tok[MAXTOK];
	int st;
	if ((st = need_line(l, i, what)))
		return st;
	size_t len = strlen(l->v[i]) + 1;
	char *copy = malloc(len);
	if (!copy)
		return hct_error(HCT_ENOMEM, "out of memory");
	size_t nt = tokens(l->v[i], copy, len, tok, false);
	if (nt == 0)
		st = SYNTAX(l, i, "expected %s", what);
	else if (!(st = integer(l, i, tok[0], what, n)) && *n < 0)
		st = SYNTAX(l, i, "%s: %ld is negative", what, *n);
	free(copy);
	return st;
}

/* A count n read on line i, of lines that start at line first: no more
 * than the file has from there (so that nothing is allocated for lines
 * that are not there). */
static int count_fits(const struct lines *l, size_t i, size_t first, long n, const char *what)
{
	size_t avail = l->n > first ? l->n - first : 0;
	if ((unsigned long)n > avail)
		return SYNTAX(l, i, "%ld %s, but the file has only %zu lines after line %zu", n,
			      what, avail, first);
	return HCT_OK;
}

struct nf_seg {
	long id, from, to, type;
	double d, q, hd;
};

static int read_netflow(const struct lines *l, struct hct_network *net,
			struct hct_netread_info *info)
{
	long nseg = 0, nnod = 0, nbc = 0;  /* 0 when an earlier line failed */
	size_t i;
	int st;
	char *tok[MAXTOK];
	struct nf_seg *sg = NULL;
	struct idmap m = {0}, segs = {0};
	char msg[256];
	info->format = HCT_NETFORMAT_NETFLOW;
	if (l->n)
		snprintf(info->title, sizeof info->title, "%s", l->v[0]);
	if ((st = count_line(l, 6, "the number of segments (line 7)", &nseg)))
		return st;
	i = 8;  /* after the column titles */
	if (nseg == 0)
		return SYNTAX(l, 6, "no segments");
	if ((st = count_fits(l, 6, i, nseg, "segments")) ||
	    (st = hct_mem_alloc_array((void **)&sg, (size_t)nseg, sizeof *sg, "the segments")))
		return st;
	for (long k = 0; k < nseg && !st; k++, i++) {
		if ((st = need_line(l, i, "a segment line")))
			break;
		size_t len = strlen(l->v[i]) + 1;
		char *copy = malloc(len);
		size_t dup;
		if (!copy) {
			st = hct_error(HCT_ENOMEM, "out of memory");
			break;
		}
		size_t nt = tokens(l->v[i], copy, len, tok, false);
		if (nt < 7)
			st = SYNTAX(l, i, "segment line: expected 'name type from to diameter flow hd', "
				    "found %zu fields", nt);
		else if (!(st = integer(l, i, tok[0], "segment name", &sg[k].id)) &&
			 !(st = integer(l, i, tok[1], "segment type", &sg[k].type)) &&
			 !(st = integer(l, i, tok[2], "start node", &sg[k].from)) &&
			 !(st = integer(l, i, tok[3], "end node", &sg[k].to)) &&
			 !(st = num(l, i, tok[4], "diameter", &sg[k].d)) &&
			 !(st = num(l, i, tok[5], "flow", &sg[k].q)) &&
			 !(st = num(l, i, tok[6], "hematocrit", &sg[k].hd))) {
			const bool flowing = sg[k].type == 4 || sg[k].type == 5;
			if (nt > 7 && strcmp(tok[7], "*"))
				st = SYNTAX(l, i, "segment %ld: unexpected field '%s'", sg[k].id, tok[7]);
			else if (flowing && !(sg[k].d > 0))
				st = SYNTAX(l, i, "segment %ld: diameter %g must be positive", sg[k].id,
					    sg[k].d);
			else if (flowing && hct_network_segment_out_of_bounds(sg[k].d, NAN, msg,
									      sizeof msg))
				st = SYNTAX(l, i, "segment %ld: %s", sg[k].id, msg);
			else if (sg[k].from == sg[k].to)
				st = SYNTAX(l, i, "segment %ld starts and ends at node %ld", sg[k].id,
					    sg[k].from);
			else if ((dup = idmap_get(&segs, sg[k].id)) != SIZE_MAX)
				st = SYNTAX(l, i, "segment %ld is defined twice (first on line %zu)",
					    sg[k].id, dup + 1);
			else
				st = idmap_put(&segs, sg[k].id, i);
		}
		free(copy);
	}
	if (!st && !(st = count_line(l, i, "the number of nodes", &nnod)))
		st = count_fits(l, i, i + 2, nnod, "nodes");
	i += 2;
	for (long k = 0; k < nnod && !st; k++, i++) {
		long id;
		double x, y, z;
		size_t idx;
		if ((st = need_line(l, i, "a node line")))
			break;
		size_t len = strlen(l->v[i]) + 1;
		char *copy = malloc(len);
		if (!copy) {
			st = hct_error(HCT_ENOMEM, "out of memory");
			break;
		}
		size_t nt = tokens(l->v[i], copy, len, tok, false);
		if (nt < 4)
			st = SYNTAX(l, i, "node line: expected 'name x y z', found %zu fields", nt);
		else if (!(st = integer(l, i, tok[0], "node name", &id)) &&
			 !(st = num(l, i, tok[1], "x", &x)) && !(st = num(l, i, tok[2], "y", &y)) &&
			 !(st = num(l, i, tok[3], "z", &z))) {
			if (idmap_get(&m, id) != SIZE_MAX)
				st = SYNTAX(l, i, "node %ld is defined twice", id);
			else if (hct_network_node_out_of_bounds(net, x, y, z, HCT_BC_NONE, 0, msg,
								sizeof msg))
				st = SYNTAX(l, i, "node %ld: %s", id, msg);
			else if (!(st = hct_network_add_node(net, id, &idx)) &&
				 !(st = idmap_put(&m, id, idx))) {
				net->node[idx].x = x;
				net->node[idx].y = y;
				net->node[idx].z = z;
				net->node[idx].line = i + 1;
			}
		}
		free(copy);
	}
	if (!st && !(st = count_line(l, i, "the number of boundary nodes", &nbc)))
		st = count_fits(l, i, i + 2, nbc, "boundary nodes");
	i += 2;
	for (long k = 0; k < nbc && !st; k++, i++) {
		long id, type;
		double v, hd;
		if ((st = need_line(l, i, "a boundary-node line")))
			break;
		size_t len = strlen(l->v[i]) + 1;
		char *copy = malloc(len);
		if (!copy) {
			st = hct_error(HCT_ENOMEM, "out of memory");
			break;
		}
		size_t nt = tokens(l->v[i], copy, len, tok, false);
		if (nt < 4)
			st = SYNTAX(l, i, "boundary line: expected 'name bctype value hd ...', found "
				    "%zu fields", nt);
		else if (!(st = integer(l, i, tok[0], "boundary node", &id)) &&
			 !(st = integer(l, i, tok[1], "boundary type", &type)) &&
			 !(st = num(l, i, tok[2], "boundary value", &v)) &&
			 !(st = num(l, i, tok[3], "inflow hematocrit", &hd))) {
			size_t idx = idmap_get(&m, id);
			if (type != 0 && type != 2)
				st = SYNTAX(l, i, "node %ld: boundary type %ld is not supported (0 "
					    "pressure, 2 flow)", id, type);
			else if (idx == SIZE_MAX)
				st = SYNTAX(l, i, "boundary node %ld is not in the node list", id);
			else if (net->node[idx].bc != HCT_BC_NONE)
				st = SYNTAX(l, i, "node %ld has two boundary conditions", id);
			else if (!(hd >= 0 && hd < 1))
				st = SYNTAX(l, i, "node %ld: inflow hematocrit %g is not in [0, 1)", id,
					    hd);
			else if (hct_network_node_out_of_bounds(
					 net, NAN, NAN, NAN, type == 0 ? HCT_BC_PRESSURE : HCT_BC_FLOW,
					 v, msg, sizeof msg))
				st = SYNTAX(l, i, "node %ld: %s", id, msg);
			else {
				net->node[idx].bc = type == 0 ? HCT_BC_PRESSURE : HCT_BC_FLOW;
				net->node[idx].value = v;
				net->node[idx].hd = hd;
				net->node[idx].line = i + 1;
			}
		}
		free(copy);
	}
	/* The flowing segments, with lengths from the coordinates. */
	for (long k = 0; k < nseg && !st; k++) {
		size_t a, b, idx;
		size_t line = 8 + (size_t)k;
		if (sg[k].type != 4 && sg[k].type != 5) {
			info->skipped_segments++;
			continue;
		}
		if ((a = idmap_get(&m, sg[k].from)) == SIZE_MAX ||
		    (b = idmap_get(&m, sg[k].to)) == SIZE_MAX) {
			st = SYNTAX(l, line, "segment %ld: node %ld is not in the node list", sg[k].id,
				    idmap_get(&m, sg[k].from) == SIZE_MAX ? sg[k].from : sg[k].to);
			break;
		}
		double len = dist(&net->node[a], &net->node[b]);
		if (!(len > 0)) {
			st = SYNTAX(l, line, "segment %ld: nodes %ld and %ld coincide (length 0)",
				    sg[k].id, sg[k].from, sg[k].to);
			break;
		}
		if (hct_network_segment_out_of_bounds(sg[k].d, len, msg, sizeof msg)) {
			st = SYNTAX(l, line, "segment %ld: %s (from the coordinates of nodes %ld and "
				    "%ld)", sg[k].id, msg, sg[k].from, sg[k].to);
			break;
		}
		if ((st = hct_network_add_segment(net, sg[k].id, a, b, sg[k].d, len, &idx)))
			break;
		net->seg[idx].line = line + 1;
		net->seg[idx].q_ref = sg[k].q;
		net->seg[idx].hd_ref = sg[k].hd;
	}
	/* Drop nodes no flowing segment touches (with their boundary conditions). */
	if (!st) {
		size_t *newidx = malloc((net->nnode ? net->nnode : 1) * sizeof *newidx), j = 0;
		unsigned char *used = calloc(net->nnode ? net->nnode : 1, 1);
		if (!newidx || !used)
			st = hct_error(HCT_ENOMEM, "out of memory");
		for (size_t k = 0; !st && k < net->nseg; k++)
			used[net->seg[k].from] = used[net->seg[k].to] = 1;
		for (size_t k = 0; !st && k < net->nnode; k++) {
			if (!used[k]) {
				info->dropped_nodes++;
				if (net->node[k].bc != HCT_BC_NONE)
					info->dropped_bc++;
				newidx[k] = SIZE_MAX;
				continue;
			}
			newidx[k] = j;
			net->node[j++] = net->node[k];
		}
		if (!st) {
			net->nnode = j;
			for (size_t k = 0; k < net->nseg; k++) {
				net->seg[k].from = newidx[net->seg[k].from];
				net->seg[k].to = newidx[net->seg[k].to];
			}
		}
		free(newidx);
		free(used);
	}
	free(sg);
	idmap_free(&segs);
	idmap_free(&m);
	return st;
}

/* ---- entry points --------------------------------------------------------- */

static enum hct_netformat detect(const struct lines *l)
{
	char *tok[MAXTOK];
	for (size_t i = 0; i < l->n; i++) {
		size_t len = strlen(l->v[i]) + 1;
		char *copy = malloc(len);
		if (!copy)
			return HCT_NETFORMAT_AUTO;
		size_t nt = tokens(l->v[i], copy, len, tok, true);
		bool native = nt > 0 && !strcmp(tok[0], "hct-network");
		free(copy);
		if (nt == 0)
			continue;
		if (native)
			return HCT_NETFORMAT_NATIVE;
		break;
	}
	if (l->n >= 8) {
		size_t len = strlen(l->v[6]) + 1;
		char *copy = malloc(len);
		long n;
		if (!copy)
			return HCT_NETFORMAT_AUTO;
		size_t nt = tokens(l->v[6], copy, len, tok, false);
		bool ok = nt > 0 && hct_parse_long(tok[0], &n) == HCT_OK && n > 0;
		free(copy);
		if (ok)
			return HCT_NETFORMAT_NETFLOW;
	}
	return HCT_NETFORMAT_AUTO;
}

int hct_netread_stream(FILE *f, const char *name, enum hct_netformat fmt,
		       struct hct_network *net, struct hct_netread_info *info)
{
	struct lines l;
	int st;
	hct_network_init(net);
	memset(info, 0, sizeof *info);
	if ((st = lines_read(f, name, &l)))
		return st;
	if (fmt == HCT_NETFORMAT_AUTO && (fmt = detect(&l)) == HCT_NETFORMAT_AUTO) {
		lines_free(&l);
		return hct_error(HCT_ESYNTAX, "%s: cannot tell the format (a native file starts "
				 "with 'hct-network 1'; a NetFlowV2 file has the number of segments "
				 "on line 7): give --format", name);
	}
	st = fmt == HCT_NETFORMAT_NATIVE ? read_native(&l, net, info) : read_netflow(&l, net, info);
	lines_free(&l);
	if (st)
		hct_network_free(net);
	return st;
}

int hct_netread_file(const char *path, enum hct_netformat fmt, struct hct_network *net,
		     struct hct_netread_info *info)
{
	FILE *f = fopen(path, "r");
	int st;
	if (!f) {
		hct_network_init(net);
		return hct_error(HCT_EIO, "%s: %s", path, strerror(errno));
	}
	st = hct_netread_stream(f, path, fmt, net, info);
	fclose(f);
	return st;
}

int hct_netread_write(FILE *f, const struct hct_network *net, const char *comment)
{
	fputs("hct-network 1\n", f);
	if (comment) {
		const char *p = comment;
		while (*p) {
			const char *e = strchr(p, '\n');
			size_t n = e ? (size_t)(e - p) : strlen(p);
			fprintf(f, "# %.*s\n", (int)n, p);
			p += n + (e ? 1 : 0);
		}
	}
	fprintf(f, "units %s %s\n", net->pressure_name, net->flow_name);
	for (size_t i = 0; i < net->nnode; i++) {
		const struct hct_net_node *v = &net->node[i];
		if (!isnan(v->x))
			fprintf(f, "node %ld %.10g %.10g %.10g\n", v->id, v->x, v->y, v->z);
	}
	for (size_t k = 0; k < net->nseg; k++) {
		const struct hct_net_segment *g = &net->seg[k];
		fprintf(f, "seg %ld %ld %ld %.17g %.17g\n", g->id, net->node[g->from].id,
			net->node[g->to].id, g->d, g->l);
	}
	for (size_t i = 0; i < net->nnode; i++) {
		const struct hct_net_node *v = &net->node[i];
		if (v->bc == HCT_BC_NONE)
			continue;
		fprintf(f, "%s %ld %.17g", v->bc == HCT_BC_PRESSURE ? "pressure" : "flow", v->id,
			v->value);
		if (!isnan(v->hd))
			fprintf(f, " %.17g", v->hd);
		fputc('\n', f);
	}
	if (fflush(f) || ferror(f))
		return hct_error(HCT_EIO, "write error on the network file");
	return HCT_OK;
}
