/* ibm.c — discrete delta kernels, node weights, interpolation and
 * spreading of the immersed boundary (see ibm.h for the formulas, the
 * wall treatment and the references).
 *
 * The weights of a node are the n x-weights and n y-weights of its
 * tensor-product stencil (n the stencil width: 3, 4, 4 for the 2-, 3- and
 * 4-point kernels, see ibm.h).  A stencil that neither
 * crosses the periodic seam nor reaches behind a wall (nearly all of
 * them) is stored as the lattice index of its first point: its points are
 * then base + b nx + a, read and written without an index table.  The
 * others keep their columns, wrapped once, here, and their rows; rows
 * behind a wall get a zero weight and a valid row index (that of the
 * nearest row inside), so they contribute exactly nothing.  Both paths do
 * the same operations in the same order: which one a node takes changes
 * no bit.  Spreading on several threads gives each thread a band of rows:
 * every thread goes through all the nodes in the spreading order and adds
 * only into its own rows, so each fluid node receives its terms in that
 * order, whatever the number of threads.
 */
#include "lbm/ibm.h"
#include "core/status.h"

#include <math.h>
#include <omp.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define KMAX 4
#define ALWAYS_INLINE static inline __attribute__((always_inline))

/* As in the lattice: spreading and interpolation compiled also for AVX2
 * and AVX-512, chosen at load time; without FMA contraction (off in ISO C
 * mode) every version rounds identically. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define HCT_IBM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define HCT_IBM_CLONES
#endif


/* GCC's vector extensions (any target: without AVX a vector is two SSE2
 * halves) for the 4 x 4 stencils, element by element the operations of
 * the scalar loops (the same bits); other compilers take the scalar
 * loops. */
#if defined(__GNUC__) && !defined(__clang__)
#define HCT_IBM_V4 1
typedef double v4d __attribute__((vector_size(32)));

/* memcpy rather than a cast: unaligned and without aliasing questions;
 * macros, as a vector passed or returned by value makes GCC note that
 * its ABI changed in GCC 4.6 (-Wpsabi) on every build. */
#define LOAD4(r, p) memcpy(&(r), (p), sizeof(v4d))
#define STORE4(p, r)                                   \
	do {                                           \
		const v4d store4_ = (r);               \
		memcpy((p), &store4_, sizeof store4_); \
	} while (0)
#else
#define HCT_IBM_V4 0
#endif

struct hct_ibm {
	long nx, ny;
	int n;                    /* kernel width */
	enum hct_ibm_kernel k;
	size_t cap, nodes;
	size_t contour;           /* nodes per contour, 0: none (spreading order) */
	long *base;               /* nodes: index of the first point, -1: tables */
	long *row0;               /* nodes: first row of the stencil */
	long *col;                /* nodes * KMAX wrapped columns */
	long *row;                /* nodes * KMAX rows (clamped) */
	double *wx, *wy;          /* nodes * KMAX weights */
	unsigned char *touched;   /* ny flags: a stencil reaches the row (mark_rows) */
	double *rowbuf;           /* 2 nx: one row's velocity */
};

/* Roma's 3-point kernel, of which the coupling's 3-point kernel is the
 * pair average (ibm.h). */
static double roma3(double r)
{
	const double a = fabs(r);
	if (a <= 0.5)
		return (1.0 + sqrt(1.0 - 3.0 * a * a)) / 3.0;
	if (a < 1.5)
		return (5.0 - 3.0 * a - sqrt(fmax(0.0, 1.0 - 3.0 * (1.0 - a) * (1.0 - a)))) / 6.0;
	return 0.0;
}

double hct_ibm_phi(enum hct_ibm_kernel k, double r)
{
	const double a = fabs(r);
	switch (k) {
	case HCT_IBM_K2:
		/* (hat(r - 1/2) + hat(r + 1/2)) / 2, the hat 1 - |r|. */
		if (a <= 0.5)
			return 0.5;
		return a < 1.5 ? 0.5 * (1.5 - a) : 0.0;
	case HCT_IBM_K3:
		return 0.5 * (roma3(r - 0.5) + roma3(r + 0.5));
	case HCT_IBM_K4:
		if (a <= 1.0)
			return (3.0 - 2.0 * a + sqrt(1.0 + 4.0 * a - 4.0 * a * a)) / 8.0;
		if (a < 2.0)
			return (5.0 - 2.0 * a - sqrt(fmax(0.0, -7.0 + 12.0 * a - 4.0 * a * a))) / 8.0;
		return 0.0;
	}
	return 0.0;
}

int hct_ibm_kernel_check(int k)
{
	if (k != 2 && k != 3 && k != 4)
		return hct_error(HCT_EINVAL, "kernel %d: the delta kernels have 2, 3 or 4 points", k);
	return HCT_OK;
}

/* Contract: nx, ny >= 1, kernel 2, 3 or 4; HCT_EINVAL or HCT_ENOMEM. */
int hct_ibm_alloc(struct hct_ibm **out, long nx, long ny, enum hct_ibm_kernel k, size_t nodes_max)
{
	struct hct_ibm *ib;
	int st;
	*out = NULL;
	if ((st = hct_ibm_kernel_check((int)k)))
		return st;
	if (nx < 1 || ny < 1)
		return hct_error(HCT_EINVAL, "IBM on a %ld x %ld lattice", nx, ny);
	if (!(ib = calloc(1, sizeof *ib)))
		return hct_error(HCT_ENOMEM, "no memory for the IBM weights");
	ib->nx = nx;
	ib->ny = ny;
	ib->k = k;
	ib->n = k == HCT_IBM_K4 ? 4 : (int)k + 1;  /* the pair kernels are one point wider */
	ib->cap = nodes_max;
	size_t m = (nodes_max ? nodes_max : 1) * KMAX;
	ib->base = malloc((nodes_max ? nodes_max : 1) * sizeof *ib->base);
	ib->row0 = malloc((nodes_max ? nodes_max : 1) * sizeof *ib->row0);
	ib->col = malloc(m * sizeof *ib->col);
	ib->row = malloc(m * sizeof *ib->row);
	ib->wx = malloc(m * sizeof *ib->wx);
	ib->wy = malloc(m * sizeof *ib->wy);
	ib->touched = calloc((size_t)ny, 1);
	ib->rowbuf = malloc(2 * (size_t)nx * sizeof(double));
	if (!ib->base || !ib->row0 || !ib->col || !ib->row || !ib->wx || !ib->wy || !ib->touched || !ib->rowbuf) {
		hct_ibm_free(ib);
		return hct_error(HCT_ENOMEM, "no memory for the IBM weights of %zu nodes", nodes_max);
	}
	*out = ib;
	return HCT_OK;
}

void hct_ibm_free(struct hct_ibm *ib)
{
	if (!ib)
		return;
	free(ib->base);
	free(ib->row0);
	free(ib->col);
	free(ib->row);
	free(ib->wx);
	free(ib->wy);
	free(ib->touched);
	free(ib->rowbuf);
	free(ib);
}

/* Contract: see ibm.h (M >= 0). */
void hct_ibm_set_contours(struct hct_ibm *ib, long M)
{
	ib->contour = M > 0 ? (size_t)M : 0;
}

int hct_ibm_width(const struct hct_ibm *ib)
{
	return ib->n;
}

size_t hct_ibm_nodes(const struct hct_ibm *ib)
{
	return ib->nodes;
}

/* The n weights of one axis, at the points i0 + a + 1/2 (a = 0..n-1)
 * around X, i0 = floor(X + 1/2 - n/2), from the offset t of X and the
 * square root q (weights_range_w; for n = 2, 3 those of the hat h and of
 * Roma's g of ibm.h, which pair_tq averages).  Each kernel's weights
 * share that one square root: with t the offset of X from the point the
 * formulas of ibm.h centre on, the arguments under the roots of all the
 * branches are the same polynomial in t:
 *   h        t = X - (i0 + 1/2) in [0, 1)
 *   g        t = X - (i0 + 3/2) in [-1/2, 1/2), q = sqrt(1 - 3 t^2)
 *   4-point  t = X - (i0 + 3/2) in [0, 1),      q = sqrt(1 + 4 t - 4 t^2). */
ALWAYS_INLINE void stencil_tq(const int w, double t, double q, double *wt)
{
	switch (w) {
	case 2:
		wt[0] = 1.0 - t;
		wt[1] = t;
		break;
	case 3:
		wt[0] = (2.0 - 3.0 * t - q) / 6.0;  /* phi(1 + t) */
		wt[1] = (1.0 + q) / 3.0;            /* phi(t) */
		wt[2] = (2.0 + 3.0 * t - q) / 6.0;  /* phi(1 - t) */
		break;
	default:
		wt[0] = (3.0 - 2.0 * t - q) / 8.0;  /* phi(1 + t) */
		wt[1] = (3.0 - 2.0 * t + q) / 8.0;  /* phi(t) */
		wt[2] = (1.0 + 2.0 * t + q) / 8.0;  /* phi(1 - t) */
		wt[3] = (1.0 + 2.0 * t - q) / 8.0;  /* phi(2 - t) */
		break;
	}
}

/* Node i's tables when its stencil (first column i0, first row j0)
 * crosses the seam or reaches behind a wall: the columns wrapped, the
 * rows clamped, the weights of the rows behind a wall zero and those
 * inside sharing their sum. */
static void edge_tables(struct hct_ibm *ib, size_t i, long i0, long j0, const int w)
{
	const long nx = ib->nx, ny = ib->ny;
	double *wy = ib->wy + i * KMAX;
	ib->base[i] = -1;
	long *col = ib->col + i * KMAX, *row = ib->row + i * KMAX;
	bool clipped = false;
	for (int a = 0; a < w; a++) {
		long c = i0 + a;
		while (c < 0)
			c += nx;
		while (c >= nx)
			c -= nx;
		col[a] = c;
		long r = j0 + a;
		if (r < 0 || r >= ny) {
			wy[a] = 0.0;
			row[a] = r < 0 ? 0 : ny - 1;
			clipped = true;
		} else {
			row[a] = r;
		}
	}
	/* Behind a wall: the rows inside share the weight.  Their sum is > 0
	 * for every Y in [0, W]: the row nearest to Y is within 1/2 and has a
	 * positive weight in every kernel. */
	if (clipped) {
		double sy = 0.0;
		for (int a = 0; a < w; a++)
			sy += wy[a];
		for (int a = 0; a < w; a++)
			wy[a] /= sy;
	}
}

#if HCT_IBM_V4
/* The 4-point weights of stencil_tq for four nodes (offsets t[0..3],
 * roots q[0..3]) into w[0..15], node after node: computed as vectors over
 * the nodes, one per weight, then transposed. */
ALWAYS_INLINE void weights4(const double *t, const double *q, double *w)
{
	typedef long long v4i __attribute__((vector_size(32)));
	v4d T, Q;
	LOAD4(T, t);
	LOAD4(Q, q);
	const v4d A = 3.0 - 2.0 * T, B = 1.0 + 2.0 * T;
	const v4d W0 = (A - Q) / 8.0, W1 = (A + Q) / 8.0, W2 = (B + Q) / 8.0, W3 = (B - Q) / 8.0;
	const v4i lo = {0, 4, 2, 6}, hi = {1, 5, 3, 7}, l2 = {0, 1, 4, 5}, h2 = {2, 3, 6, 7};
	const v4d S0 = __builtin_shuffle(W0, W1, lo), S1 = __builtin_shuffle(W0, W1, hi);
	const v4d S2 = __builtin_shuffle(W2, W3, lo), S3 = __builtin_shuffle(W2, W3, hi);
	STORE4(w, __builtin_shuffle(S0, S2, l2));
	STORE4(w + 4, __builtin_shuffle(S1, S3, l2));
	STORE4(w + 8, __builtin_shuffle(S0, S2, h2));
	STORE4(w + 12, __builtin_shuffle(S1, S3, h2));
}
#endif

/* Nodes per chunk of the vectorised first pass of the weights. */
#define WCHUNK 64

/* The weights of nodes [i0, i1) in chunks of WCHUNK: first, over the
 * chunk's nodes in vectors, the floor of each axis's stencil origin, the
 * offset t and the square root q of stencil_tq() (floor and square roots
 * in vector instructions: the Makefile compiles this file without errno);
 * then node by node the n weights of each axis from t and q, the lattice
 * index of the first point and, for the few stencils that cross the seam
 * or reach behind a wall, edge_tables().  The
 * first node outside the channel or not finite (the weights of it and of
 * those after it unusable), or -1. */
ALWAYS_INLINE long weights_range_w(struct hct_ibm *ib, long i0, long i1, const double *x,
				   const double *y, const int w)
{
	const long nx = ib->nx, ny = ib->ny;
	const double L = (double)nx, W = (double)ny;
	const double c = w == 2 ? 0.5 : w == 3 ? 1.0 : 1.5;  /* i0 = floor(X - c) */
	const double o = w == 3 ? 1.5 : w == 2 ? 0.5 : 1.5;  /* t = X - (i0 + o) */
	double fi[WCHUNK], fj[WCHUNK], ti[WCHUNK], tj[WCHUNK], qi[WCHUNK], qj[WCHUNK];
	double in[WCHUNK], bs[WCHUNK];
	const double lim_x = (double)(nx - w), lim_y = (double)(ny - w);
	for (long k0 = i0; k0 < i1; k0 += WCHUNK) {
		const long m = i1 - k0 < WCHUNK ? i1 - k0 : WCHUNK;
		const double *xs = x + k0, *ys = y + k0;
#pragma omp simd
		for (long k = 0; k < m; k++) {
			const double X = xs[k], Y = ys[k];
			const double xw = X - L * floor(X / L);
			const double xr = X >= 0.0 && X < L ? X : xw;
			const double a = floor(xr - c), b = floor(Y - c);
			const double ta = xr - (a + o), tb = Y - (b + o);
			double qa, qb;
			if (w == 3) {
				qa = 1.0 - 3.0 * ta * ta;
				qb = 1.0 - 3.0 * tb * tb;
			} else {
				qa = 1.0 + 4.0 * ta - 4.0 * ta * ta;
				qb = 1.0 + 4.0 * tb - 4.0 * tb * tb;
			}
			fi[k] = a;
			fj[k] = b;
			/* The common case, decided here in vectors: a valid node
			 * whose stencil is inside (then a, b are small integers and
			 * b nx + a is exact). */
			const bool ok = X - X == 0.0 && Y >= 0.0 && Y <= W && a >= 0.0 && a <= lim_x &&
					b >= 0.0 && b <= lim_y;
			in[k] = ok ? 1.0 : 0.0;
			bs[k] = b * L + a;
			ti[k] = ta;
			tj[k] = tb;
			qi[k] = w == 2 ? 0.0 : sqrt(qa > 0.0 ? qa : 0.0);
			qj[k] = w == 2 ? 0.0 : sqrt(qb > 0.0 ? qb : 0.0);
		}
#if HCT_IBM_V4
		/* 4-point: the weights of four nodes at a time as vectors over
		 * the nodes, transposed into the nodes' four-weight rows (the
		 * expressions of stencil_tq, element by element). */
		long kv = 0;
		if (w == 4)
			for (; kv + 4 <= m; kv += 4) {
				weights4(ti + kv, qi + kv, ib->wx + (size_t)(k0 + kv) * KMAX);
				weights4(tj + kv, qj + kv, ib->wy + (size_t)(k0 + kv) * KMAX);
			}
#else
		const long kv = 0;
#endif
		for (long k = 0; k < m; k++) {
			const size_t i = (size_t)(k0 + k);
			double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
			if (k >= kv) {
				stencil_tq(w, ti[k], qi[k], wx);
				stencil_tq(w, tj[k], qj[k], wy);
			}
			if (in[k] != 0.0) {
				const long j0 = (long)fj[k];
				ib->row0[i] = j0;
				ib->base[i] = (long)bs[k];
				continue;
			}
			if (!isfinite(xs[k]) || !(ys[k] >= 0.0 && ys[k] <= W))
				return (long)i;
			const long a0 = (long)fi[k], j0 = (long)fj[k];
			ib->row0[i] = j0;
			if (a0 >= 0 && a0 + w <= nx && j0 >= 0 && j0 + w <= ny) {
				ib->base[i] = j0 * nx + a0;
				continue;
			}
			edge_tables(ib, i, a0, j0, w);
		}
	}
	return -1;
}

/* The w = k + 1 weights of one axis of the paired k-point kernel (k = 2
 * or 3) at X, whose stencil starts at the point i0 + 1/2, from
 * t = X - (i0 + 1) (k = 2) or X - (i0 + 2) (k = 3): the k-point
 * kernel's weights at X - 1/2 (whose stencil starts at the same point,
 * with the offset t of stencil_tq) and at X + 1/2 (the same weights one
 * point on), averaged point by point. */
static void pair_tq(const int k, double t, double *wt)
{
	double v[3];
	const double q = k == 3 ? sqrt(fmax(0.0, 1.0 - 3.0 * t * t)) : 0.0;
	stencil_tq(k, t, q, v);
	wt[0] = 0.5 * v[0];
	for (int a = 1; a < k; a++)
		wt[a] = 0.5 * (v[a - 1] + v[a]);
	wt[k] = 0.5 * v[k - 1];
}

/* weights_range_w for the paired 2- and 3-point kernels (ibm.h), node by
 * node: the same stencil origin i0 = floor(X + 1/2 - w/2), wrap, tables
 * and refusals, with the weights of pair_tq. */
static long weights_range_pair(struct hct_ibm *ib, long i0, long i1, const double *x,
			       const double *y, const int k)
{
	const int w = k + 1;
	const long nx = ib->nx, ny = ib->ny;
	const double L = (double)nx, W = (double)ny;
	const double c = 0.5 * k, o = k == 2 ? 1.0 : 2.0;
	for (long i = i0; i < i1; i++) {
		const double X = x[i], Y = y[i];
		if (!isfinite(X) || !(Y >= 0.0 && Y <= W))
			return i;
		const double xr = X >= 0.0 && X < L ? X : X - L * floor(X / L);
		const double a = floor(xr - c), b = floor(Y - c);
		pair_tq(k, xr - (a + o), ib->wx + (size_t)i * KMAX);
		pair_tq(k, Y - (b + o), ib->wy + (size_t)i * KMAX);
		const long a0 = (long)a, j0 = (long)b;
		ib->row0[i] = j0;
		if (a0 >= 0 && a0 + w <= nx && j0 >= 0 && j0 + w <= ny)
			ib->base[i] = j0 * nx + a0;
		else
			edge_tables(ib, i, a0, j0, w);
	}
	return -1;
}

/* The clones round floor() in one instruction. */
HCT_IBM_CLONES static long weights_range(struct hct_ibm *ib, long i0, long i1,
					 const double *x, const double *y)
{
	if (ib->k != HCT_IBM_K4)
		return weights_range_pair(ib, i0, i1, x, y, (int)ib->k);
	return weights_range_w(ib, i0, i1, x, y, 4);
}

/* Contract: see ibm.h. */
int hct_ibm_weights(struct hct_ibm *ib, size_t n, const double *x, const double *y)
{
	return hct_ibm_weights_threads(ib, n, x, y, 1);
}

/* Contract: see ibm.h (n <= nodes_max, else HCT_EINVAL). */
int hct_ibm_weights_begin(struct hct_ibm *ib, size_t n)
{
	if (n > ib->cap)
		return hct_error(HCT_EINVAL, "%zu IBM nodes: at most %zu", n, ib->cap);
	ib->nodes = 0;
	return HCT_OK;
}

/* Contract: see ibm.h (after hct_ibm_weights_begin, 0 <= i0 <= i1 <= n,
 * the ranges of one call disjoint; any thread). */
long hct_ibm_weights_range(struct hct_ibm *ib, long i0, long i1, const double *x,
			   const double *y)
{
	return weights_range(ib, i0, i1, x, y);
}

/* Contract: see ibm.h. */
int hct_ibm_weights_end(struct hct_ibm *ib, size_t n, long bad, const double *x, const double *y)
{
	if (bad >= 0)
		return hct_error(HCT_EDOMAIN,
				 "membrane node %ld at (%.10g, %.10g) is outside the channel "
				 "0 <= y <= %g",
				 bad, x[bad], y[bad], (double)ib->ny);
	ib->nodes = n;
	return HCT_OK;
}

/* Contract: as hct_ibm_weights, threads >= 1 (each node alone). */
int hct_ibm_weights_threads(struct hct_ibm *ib, size_t n, const double *x, const double *y,
			    int threads)
{
	enum { TMAX = 64 };
	const long nn = (long)n;
	int st;
	if ((st = hct_ibm_weights_begin(ib, n)))
		return st;
	long bad = -1;
	if (threads <= 1) {
		bad = weights_range(ib, 0, nn, x, y);
	} else {
		long first[TMAX];
		int got = 1;
#pragma omp parallel num_threads(threads < TMAX ? threads : TMAX)
		{
			const long t = omp_get_thread_num(), nt = omp_get_num_threads();
			if (t == 0)
				got = (int)nt;
			first[t] = weights_range(ib, nn * t / nt, nn * (t + 1) / nt, x, y);
		}
		/* The bands are in node order: the first band with a bad node
		 * has the first one. */
		for (int t = 0; t < got && bad < 0; t++)
			bad = first[t];
	}
	return hct_ibm_weights_end(ib, n, bad, x, y);
}

/* Node i's terms into the rows [j0, j1) of fx, fy (the stencil in the
 * same order, rows outer, columns inner, on both paths). */
ALWAYS_INLINE void spread_node(const struct hct_ibm *ib, size_t i, double Fx, double Fy,
			       double *restrict fx, double *restrict fy, bool band, long j0, long j1,
			       const int w)
{
	const long nx = ib->nx;
	const double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
	const long base = ib->base[i];
	if (base >= 0) {
		const long r0 = ib->row0[i];
		if (band && (r0 >= j1 || r0 + w <= j0))
			return;
#if HCT_IBM_V4
		if (w == 4) {
			v4d WX, PX, PY;
			LOAD4(WX, wx);
			for (int b = 0; b < 4; b++) {
				if (band && (r0 + b < j0 || r0 + b >= j1))
					continue;
				double *px = fx + base + b * nx, *py = fy + base + b * nx;
				LOAD4(PX, px);
				LOAD4(PY, py);
				STORE4(px, PX + WX * (wy[b] * Fx));
				STORE4(py, PY + WX * (wy[b] * Fy));
			}
			return;
		}
#endif
		for (int b = 0; b < w; b++) {
			if (band && (r0 + b < j0 || r0 + b >= j1))
				continue;
			const double gx = wy[b] * Fx, gy = wy[b] * Fy;
			double *px = fx + base + b * nx, *py = fy + base + b * nx;
			for (int a = 0; a < w; a++) {
				px[a] += wx[a] * gx;
				py[a] += wx[a] * gy;
			}
		}
		return;
	}
	const long *col = ib->col + i * KMAX, *row = ib->row + i * KMAX;
	if (band && (ib->row0[i] >= j1 || ib->row0[i] + w <= j0))
		return;
	for (int b = 0; b < w; b++) {
		if (band && (row[b] < j0 || row[b] >= j1))
			continue;
		const double gx = wy[b] * Fx, gy = wy[b] * Fy;
		const size_t r = (size_t)row[b] * (size_t)nx;
		for (int a = 0; a < w; a++) {
			fx[r + (size_t)col[a]] += wx[a] * gx;
			fy[r + (size_t)col[a]] += wx[a] * gy;
		}
	}
}

/* The 4 x 4 stencils' terms into the rows [j0, j1) in the spreading
 * order of ibm.h: contours two at a time, their nodes in turn, then the
 * rest in node order.  Consecutive nodes of one contour have overlapping
 * stencils, so that each read-modify-write waits for the store before it
 * (a partial overlap is not forwarded from the store buffer); two
 * contours in turn give each write an independent one to overlap with. */
ALWAYS_INLINE void spread_nodes(const struct hct_ibm *ib, const double *Fx, const double *Fy,
				double *restrict fx, double *restrict fy, bool band, long j0,
				long j1, const int w)
{
	const size_t n = ib->nodes, M = ib->contour;
	size_t i = 0;
	if (M > 0)
		for (; i + 2 * M <= n; i += 2 * M)
			for (size_t a = i, b = i + M; a < i + M; a++, b++) {
				spread_node(ib, a, Fx[a], Fy[a], fx, fy, band, j0, j1, w);
				spread_node(ib, b, Fx[b], Fy[b], fx, fy, band, j0, j1, w);
			}
	for (; i < n; i++)
		spread_node(ib, i, Fx[i], Fy[i], fx, fy, band, j0, j1, w);
}

/* The nodes' terms into the rows [j0, j1), the kernel width a constant
 * of each branch so that the stencil loops unroll.  The 3 x 3 stencils
 * (the paired 2-point kernel) take the nodes in node order (their scalar
 * loop gained nothing from the contours' order); the 4 x 4 ones (the
 * 3- and 4-point kernels) the contours' order. */
HCT_IBM_CLONES static void spread_rows(const struct hct_ibm *ib, const double *Fx,
				       const double *Fy, double *fx, double *fy, bool band, long j0,
				       long j1)
{
	const size_t n = ib->nodes;
	switch (ib->n) {
	case 3:
		for (size_t i = 0; i < n; i++)
			spread_node(ib, i, Fx[i], Fy[i], fx, fy, band, j0, j1, 3);
		break;
	default:
		/* The one-thread call without the band's tests. */
		if (!band)
			spread_nodes(ib, Fx, Fy, fx, fy, false, j0, j1, 4);
		else
			spread_nodes(ib, Fx, Fy, fx, fy, true, j0, j1, 4);
		break;
	}
}

void hct_ibm_spread(const struct hct_ibm *ib, const double *Fx, const double *Fy, double *fx,
		    double *fy)
{
	spread_rows(ib, Fx, Fy, fx, fy, false, 0, ib->ny);
}

/* Rows [j0, j1) of f: zeroed first when set. */
static void spread_band(const struct hct_ibm *ib, const double *Fx, const double *Fy,
			double *fx, double *fy, bool band, long j0, long j1, bool set)
{
	if (set) {
		const size_t r0 = (size_t)j0 * (size_t)ib->nx, m = (size_t)(j1 - j0) * (size_t)ib->nx;
		memset(fx + r0, 0, m * sizeof(double));
		memset(fy + r0, 0, m * sizeof(double));
	}
	spread_rows(ib, Fx, Fy, fx, fy, band, j0, j1);
}

static void spread_threads(const struct hct_ibm *ib, const double *Fx, const double *Fy,
			   double *fx, double *fy, int threads, bool set)
{
	const long ny = ib->ny;
	if (threads <= 1) {
		spread_band(ib, Fx, Fy, fx, fy, false, 0, ny, set);
		return;
	}
#pragma omp parallel num_threads(threads)
	{
		const long t = omp_get_thread_num(), nt = omp_get_num_threads();
		spread_band(ib, Fx, Fy, fx, fy, true, ny * t / nt, ny * (t + 1) / nt, set);
	}
}

/* Contract: as hct_ibm_spread, threads >= 1 (bands of rows). */
void hct_ibm_spread_threads(const struct hct_ibm *ib, const double *Fx, const double *Fy,
			    double *fx, double *fy, int threads)
{
	spread_threads(ib, Fx, Fy, fx, fy, threads, false);
}

/* Contract: f = 0, then as hct_ibm_spread_threads (each thread clears its
 * own band: no pass of one thread over the whole field). */
void hct_ibm_spread_set(const struct hct_ibm *ib, const double *Fx, const double *Fy, double *fx,
			double *fy, int threads)
{
	spread_threads(ib, Fx, Fy, fx, fy, threads, true);
}

/* Contract: see ibm.h. */
void hct_ibm_spread_band(const struct hct_ibm *ib, const double *Fx, const double *Fy,
			 double *fx, double *fy, long j0, long j1)
{
	spread_band(ib, Fx, Fy, fx, fy, j0 > 0 || j1 < ib->ny, j0, j1, true);
}


/* Node i's velocity from the fields u, v at stride s (1: separate arrays,
 * 2: pairs): along each column a of the stencil the sum over its rows
 * S_a = sum_b wy_b u(a, b), then U = sum_a wx_a S_a, each sum in index
 * order from its first term.  The 4 x 4 stencils take the columns as the
 * lanes of a vector: the same operations, the same bits. */
ALWAYS_INLINE void interp_node(const struct hct_ibm *ib, size_t i, const double *restrict u,
			       const double *restrict v, long s, double *Ux, double *Uy, const int w)
{
	const long nx = ib->nx;
	const double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
	const long base = ib->base[i];
	double U = 0.0, V = 0.0;
	long off[KMAX], col[KMAX];
	if (base >= 0) {
		for (int b = 0; b < w; b++) {
			off[b] = base + b * nx;
			col[b] = b;
		}
	} else {
		for (int b = 0; b < w; b++) {
			off[b] = ib->row[i * KMAX + b] * nx;
			col[b] = ib->col[i * KMAX + b];
		}
	}
	for (int a = 0; a < w; a++) {
		double su = wy[0] * u[s * (off[0] + col[a])], sv = wy[0] * v[s * (off[0] + col[a])];
		for (int b = 1; b < w; b++) {
			su += wy[b] * u[s * (off[b] + col[a])];
			sv += wy[b] * v[s * (off[b] + col[a])];
		}
		U = a == 0 ? wx[0] * su : U + wx[a] * su;
		V = a == 0 ? wx[0] * sv : V + wx[a] * sv;
	}
	Ux[i] = U;
	Uy[i] = V;
}

#if HCT_IBM_V4
/* interp_node for a 4 x 4 stencil inside, from the separate fields: the
 * columns as the lanes of a vector. */
ALWAYS_INLINE void interp4(const double *restrict wx, const double *restrict wy,
			   const double *restrict pu, const double *restrict pv, long nx,
			   double *restrict U, double *restrict V)
{
	v4d U0, U1, U2, U3, V0, V1, V2, V3, WX;
	LOAD4(U0, pu);
	LOAD4(U1, pu + nx);
	LOAD4(U2, pu + 2 * nx);
	LOAD4(U3, pu + 3 * nx);
	LOAD4(V0, pv);
	LOAD4(V1, pv + nx);
	LOAD4(V2, pv + 2 * nx);
	LOAD4(V3, pv + 3 * nx);
	LOAD4(WX, wx);
	const v4d SU = ((wy[0] * U0 + wy[1] * U1) + wy[2] * U2) + wy[3] * U3;
	const v4d SV = ((wy[0] * V0 + wy[1] * V1) + wy[2] * V2) + wy[3] * V3;
	const v4d PU = WX * SU, PV = WX * SV;
	*U = ((PU[0] + PU[1]) + PU[2]) + PU[3];
	*V = ((PV[0] + PV[1]) + PV[2]) + PV[3];
}
#endif

/* Nodes [i0, i1) at stride s, the width a constant of each branch.  The
 * 4 x 4 stencils inside go first in a loop of their own (in one loop with
 * the others they left the compiler short of registers, 10 % slower),
 * then the others. */
HCT_IBM_CLONES static void interp_nodes(const struct hct_ibm *ib, long i0, long i1,
					const double *u, const double *v, long s, double *Ux,
					double *Uy)
{
	switch (ib->n) {
	case 3:
		for (long i = i0; i < i1; i++)
			interp_node(ib, (size_t)i, u, v, s, Ux, Uy, 3);
		break;
	default:
#if HCT_IBM_V4
		if (s == 1) {
			const long nx = ib->nx, *base = ib->base;
			const double *wx = ib->wx, *wy = ib->wy;
			for (long i = i0; i < i1; i++)
				if (base[i] >= 0)
					interp4(wx + i * KMAX, wy + i * KMAX, u + base[i], v + base[i], nx,
						Ux + i, Uy + i);
			for (long i = i0; i < i1; i++)
				if (base[i] < 0)
					interp_node(ib, (size_t)i, u, v, s, Ux, Uy, 4);
			break;
		}
#endif
		for (long i = i0; i < i1; i++)
			interp_node(ib, (size_t)i, u, v, s, Ux, Uy, 4);
		break;
	}
}

void hct_ibm_interpolate(const struct hct_ibm *ib, const double *uv, double *Ux, double *Uy)
{
	interp_nodes(ib, 0, (long)ib->nodes, uv, uv + 1, 2, Ux, Uy);
}

/* Contract: see ibm.h. */
void hct_ibm_interpolate_range(const struct hct_ibm *ib, long i0, long i1, const double *u,
			       const double *v, double *Ux, double *Uy)
{
	interp_nodes(ib, i0, i1, u, v, 1, Ux, Uy);
}

/* Contract: as hct_ibm_interpolate from the separate nx*ny fields u, v;
 * threads >= 1 (each node alone: the same bits on any number). */
void hct_ibm_interpolate_split(const struct hct_ibm *ib, const double *u, const double *v,
			       double *Ux, double *Uy, int threads)
{
	const long n = (long)ib->nodes;
	if (threads <= 1) {
		interp_nodes(ib, 0, n, u, v, 1, Ux, Uy);
		return;
	}
#pragma omp parallel num_threads(threads)
	{
		const long t = omp_get_thread_num(), nt = omp_get_num_threads();
		interp_nodes(ib, n * t / nt, n * (t + 1) / nt, u, v, 1, Ux, Uy);
	}
}

/* The rows some stencil of the weights reaches, into touched: only the
 * fluid velocity calls need them, so the weights (every step) do not
 * mark them. */
static void mark_rows(struct hct_ibm *ib)
{
	const long ny = ib->ny;
	const int w = ib->n;
	memset(ib->touched, 0, (size_t)ny);
	for (size_t i = 0; i < ib->nodes; i++)
		for (int a = 0; a < w; a++) {
			const long j = ib->row0[i] + a;
			if (j >= 0 && j < ny)
				ib->touched[j] = 1;
		}
}

void hct_ibm_fluid_velocity(struct hct_ibm *ib, const struct hct_lbm *lb, double *uv)
{
	mark_rows(ib);
	const long nx = ib->nx;
	double *bx = ib->rowbuf, *by = ib->rowbuf + nx;
	for (long j = 0; j < ib->ny; j++) {
		if (!ib->touched[j])
			continue;
		double *r = uv + 2 * (size_t)j * (size_t)nx;
		hct_lbm_velocity_row(lb, j, bx, by);
		for (long x = 0; x < nx; x++) {
			r[2 * x] = bx[x];
			r[2 * x + 1] = by[x];
		}
	}
}

/* Contract: as hct_ibm_fluid_velocity into the separate fields u, v. */
void hct_ibm_fluid_velocity_split(struct hct_ibm *ib, const struct hct_lbm *lb, double *u,
				  double *v, int threads)
{
	mark_rows(ib);
	const long nx = ib->nx, ny = ib->ny;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
	for (long j = 0; j < ny; j++)
		if (ib->touched[j])
			hct_lbm_velocity_row(lb, j, u + j * nx, v + j * nx);
}
