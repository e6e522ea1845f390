/* network.h — a vascular network as a graph: nodes, segments between
 * them, and boundary conditions, as plain structs the solver takes.
 *
 * Segments have a diameter D and a length L in µm.  Boundary nodes carry
 * either a pressure or a flow (positive into the network), in the
 * network's units (pressure_unit Pa per unit, flow_unit m^3/s per unit;
 * mmHg and nl/min by default), and the discharge hematocrit of the blood
 * that enters there.  Every other node conserves blood and red cells.
 *
 * hct_network_check() validates the graph before a solve and builds the
 * node -> segment adjacency; every failure names the element (by the id
 * it has in the input): a self-loop or unknown node, a non-positive D or
 * L, no pressure boundary, parts not connected to a pressure boundary, a
 * dead end (an inner node of one segment: its segment carries no flow),
 * an inflow hematocrit outside [0, 1), a value outside the bounds below;
 * hct_network_check_line() also gives the input line of that element.
 * Nodes of more than three segments are allowed: the solver treats them
 * as successive bifurcations.
 *
 * The bounds (HCT_NET_*) are wider than any blood vessel or blood
 * pressure and narrow enough that the conductances pi D^4/(128 mu L),
 * the squares of pressures and flows and their products stay finite: a
 * value beyond them is a mistake in the input, refused before a solver
 * spends minutes discovering it.
 */
#ifndef HCT_NETWORK_H
#define HCT_NETWORK_H

#include <stdbool.h>
#include <stddef.h>

#define HCT_MMHG_PA 133.322387415             /* Pa per mmHg */
#define HCT_NL_MIN_M3_S (1e-12 / 60.0)        /* m^3/s per nl/min */

#define HCT_NET_D_MIN 0.1     /* µm: diameters in [D_MIN, D_MAX] */
#define HCT_NET_D_MAX 1e5     /* µm (10 cm) */
#define HCT_NET_L_MIN 1e-3    /* µm: lengths in [L_MIN, L_MAX] */
#define HCT_NET_L_MAX 1e7     /* µm (10 m) */
#define HCT_NET_X_MAX 1e6     /* µm (1 m): |x|, |y|, |z| at most X_MAX */
#define HCT_NET_P_MAX 1e7     /* Pa (75006 mmHg): |boundary pressure| at most */
#define HCT_NET_Q_MAX 1e-3    /* m^3/s (6e10 nl/min): |boundary flow| at most */

enum hct_bc { HCT_BC_NONE, HCT_BC_PRESSURE, HCT_BC_FLOW };

struct hct_net_node {
	long id;          /* the name in the input */
	double x, y, z;   /* µm; NAN when the input gives none */
	enum hct_bc bc;
	double value;     /* pressure or inflow, network units */
	double hd;        /* inflow discharge hematocrit; NAN if not given */
	size_t line;      /* its line in the input file (from 1): the boundary
			   * line, else the coordinates line; 0 if none */
};

struct hct_net_segment {
	long id;
	size_t from, to;  /* node indices */
	double d, l;      /* µm */
	double q_ref, hd_ref; /* a stored solution (NetFlowV2 files); NAN if none */
	size_t line;      /* its line in the input file (from 1); 0 if none */
};

struct hct_network {
	size_t nnode, nseg;
	struct hct_net_node *node;
	struct hct_net_segment *seg;
	double pressure_unit, flow_unit;          /* Pa, m^3/s per unit */
	const char *pressure_name, *flow_name;    /* "mmHg", "nl/min" */
	/* Built by hct_network_check(): the segments at node i are
	 * adj[adj_ptr[i] .. adj_ptr[i+1]-1]. */
	size_t *adj_ptr, *adj;
	size_t maxdeg;
	size_t cap_node, cap_seg;
};

/* An empty network in mmHg and nl/min. */
void hct_network_init(struct hct_network *net);
void hct_network_free(struct hct_network *net);

/* Append a node (bc HCT_BC_NONE, no coordinates) or a segment; index of
 * the new element in *index (may be NULL).  HCT_ENOMEM on failure. */
int hct_network_add_node(struct hct_network *net, long id, size_t *index);
int hct_network_add_segment(struct hct_network *net, long id, size_t from, size_t to,
			    double d, double l, size_t *index);

/* The index of the node named id, by binary search over a sorted copy
 * built on demand: callers building a network look nodes up with
 * hct_network_find_node after hct_network_index(). */
struct hct_node_index {
	size_t n;
	long *id;
	size_t *idx;
};
int hct_network_index(const struct hct_network *net, struct hct_node_index *ix);
/* SIZE_MAX when absent. */
size_t hct_network_find_node(const struct hct_node_index *ix, long id);
void hct_node_index_free(struct hct_node_index *ix);

/* Validate (see above) and build the adjacency.  require_hd: every
 * pressure boundary and every flow boundary with inflow (value > 0) must
 * have an inflow hematocrit. */
int hct_network_check(struct hct_network *net, bool require_hd);
/* The same; on failure *line is the input line (from 1) of the element at
 * fault, for the reader's file:line: the node's line (its boundary), or
 * the segment's (a dead end, a part not connected to a pressure
 * boundary: one of its segments); 0 when the failure has no line (no
 * pressure boundary) or the element none (a network built in memory). */
int hct_network_check_line(struct hct_network *net, bool require_hd, size_t *line);

/* True when a segment's D, L (µm; L NAN: not known yet) or a node's
 * coordinates (µm; NAN: none) or boundary value (network units) break a
 * bound (HCT_NET_*), with the message in buf ("diameter 2e+05 um is
 * outside [0.1, 1e+05] um"); the readers prefix file and line. */
bool hct_network_segment_out_of_bounds(double d, double l, char *buf, size_t n);
bool hct_network_node_out_of_bounds(const struct hct_network *net, double x, double y,
				    double z, enum hct_bc bc, double value, char *buf, size_t n);

/* True when nothing drives a flow: every flow boundary is zero and every
 * pressure boundary has the same value (in *p).  Zero flow is then the
 * exact solution and no red cell is delivered. */
bool hct_network_no_drive(const struct hct_network *net, double *p);

/* Number of nodes with more than three segments (after check). */
size_t hct_network_count_multi(const struct hct_network *net);

#endif
