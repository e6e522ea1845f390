/* ibm.c — discrete delta kernels, node weights, interpolation and
 * spreading of the immersed boundary (see ibm.h for the formulas, the
 * wall treatment and the references).
 *
 * The weights of a node are the n x-weights and n y-weights of its
 * tensor-product stencil (n the kernel width).  A stencil that neither
 * crosses the periodic seam nor reaches behind a wall (nearly all of
 * them) is stored as the lattice index of its first point: its points are
 * then base + b nx + a, read and written without an index table.  The
 * others keep their columns, wrapped once, here, and their rows; rows
 * behind a wall get a zero weight and a valid row index (that of the
 * nearest row inside), so they contribute exactly nothing.  Both paths do
 * the same operations in the same order: which one a node takes changes
 * no bit.  Spreading on several threads gives each thread a band of rows:
 * every thread goes through all the nodes in their order and adds only
 * into its own rows, so each fluid node receives its terms in node order,
 * whatever the number of threads.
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

struct hct_ibm {
	long nx, ny;
	int n;                    /* kernel width */
	enum hct_ibm_kernel k;
	size_t cap, nodes;
	long *base;               /* nodes: index of the first point, -1: tables */
	long *row0;               /* nodes: first row of the stencil */
	long *col;                /* nodes * KMAX wrapped columns */
	long *row;                /* nodes * KMAX rows (clamped) */
	double *wx, *wy;          /* nodes * KMAX weights */
	unsigned char *touched;   /* ny flags: a stencil reaches the row */
	double *rowbuf;           /* 2 nx: one row's velocity */
};

double hct_ibm_phi(enum hct_ibm_kernel k, double r)
{
	const double a = fabs(r);
	switch (k) {
	case HCT_IBM_K2:
		return a < 1.0 ? 1.0 - a : 0.0;
	case HCT_IBM_K3:
		if (a <= 0.5)
			return (1.0 + sqrt(1.0 - 3.0 * a * a)) / 3.0;
		if (a < 1.5)
			return (5.0 - 3.0 * a - sqrt(fmax(0.0, 1.0 - 3.0 * (1.0 - a) * (1.0 - a)))) / 6.0;
		return 0.0;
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
	ib->n = (int)k;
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

int hct_ibm_width(const struct hct_ibm *ib)
{
	return ib->n;
}

size_t hct_ibm_nodes(const struct hct_ibm *ib)
{
	return ib->nodes;
}

/* The n weights of the points i0 + a + 1/2 (a = 0..n-1) around X, with
 * i0 = floor(X + 1/2 - n/2) returned.  Each kernel's weights share one
 * square root: with t the offset of X from the point the formulas of
 * ibm.h centre on, the arguments under the roots of all the branches are
 * the same polynomial in t. */
ALWAYS_INLINE long stencil(enum hct_ibm_kernel k, double X, double *w)
{
	double i0, t, q;
	switch (k) {
	case HCT_IBM_K2:
		i0 = floor(X - 0.5);
		t = X - (i0 + 0.5);               /* in [0, 1) */
		w[0] = 1.0 - t;
		w[1] = t;
		break;
	case HCT_IBM_K3:
		i0 = floor(X - 1.0);
		t = X - (i0 + 1.5);               /* in [-1/2, 1/2) */
		q = 1.0 - 3.0 * t * t;
		q = sqrt(q > 0.0 ? q : 0.0);
		w[0] = (2.0 - 3.0 * t - q) / 6.0;  /* phi(1 + t) */
		w[1] = (1.0 + q) / 3.0;            /* phi(t) */
		w[2] = (2.0 + 3.0 * t - q) / 6.0;  /* phi(1 - t) */
		break;
	default:
		i0 = floor(X - 1.5);
		t = X - (i0 + 1.5);               /* in [0, 1) */
		q = 1.0 + 4.0 * t - 4.0 * t * t;
		q = sqrt(q > 0.0 ? q : 0.0);
		w[0] = (3.0 - 2.0 * t - q) / 8.0;  /* phi(1 + t) */
		w[1] = (3.0 - 2.0 * t + q) / 8.0;  /* phi(t) */
		w[2] = (1.0 + 2.0 * t + q) / 8.0;  /* phi(1 - t) */
		w[3] = (1.0 + 2.0 * t - q) / 8.0;  /* phi(2 - t) */
		break;
	}
	return (long)i0;
}

/* The weights of node i at (X, Y), Y in [0, W] (w the kernel width);
 * its rows inside are marked touched by the caller. */
ALWAYS_INLINE void node_weights(struct hct_ibm *ib, size_t i, double X, double Y, const int w)
{
	const long nx = ib->nx, ny = ib->ny;
	const double L = (double)nx;
	double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
	/* X itself when in [0, L): then X / L < 1 and the formula gives X. */
	const double xr = X >= 0.0 && X < L ? X : X - L * floor(X / L);
	const enum hct_ibm_kernel k = (enum hct_ibm_kernel)w; /* the width names the kernel */
	const long i0 = stencil(k, xr, wx), j0 = stencil(k, Y, wy);
	ib->row0[i] = j0;
	if (i0 >= 0 && i0 + w <= nx && j0 >= 0 && j0 + w <= ny) {
		ib->base[i] = j0 * nx + i0;
		return;
	}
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

/* Nodes [i0, i1), and with mark their rows into touched; the first node
 * outside the channel or not finite (its weights not computed), or -1.
 * The kernel width a constant (the stencil loops unroll; a stencil inside
 * marks its rows unchecked). */
ALWAYS_INLINE long weights_range_w(struct hct_ibm *ib, long i0, long i1, const double *x,
				   const double *y, bool mark, const int w)
{
	const long ny = ib->ny;
	const double W = (double)ny;
	unsigned char *touched = ib->touched;
	for (long i = i0; i < i1; i++) {
		if (!isfinite(x[i]) || !(y[i] >= 0.0 && y[i] <= W))
			return i;
		node_weights(ib, (size_t)i, x[i], y[i], w);
		if (mark) {
			const long j0 = ib->row0[i];
			if (j0 >= 0 && j0 + w <= ny) {
				for (int a = 0; a < w; a++)
					touched[j0 + a] = 1;
			} else {
				for (int a = 0; a < w; a++)
					if (j0 + a >= 0 && j0 + a < ny)
						touched[j0 + a] = 1;
			}
		}
	}
	return -1;
}

/* The clones round floor() in one instruction. */
HCT_IBM_CLONES static long weights_range(struct hct_ibm *ib, long i0, long i1, const double *x,
					 const double *y, bool mark)
{
	switch (ib->n) {
	case 2:
		return weights_range_w(ib, i0, i1, x, y, mark, 2);
	case 3:
		return weights_range_w(ib, i0, i1, x, y, mark, 3);
	default:
		return weights_range_w(ib, i0, i1, x, y, mark, 4);
	}
}

/* Contract: see ibm.h. */
int hct_ibm_weights(struct hct_ibm *ib, size_t n, const double *x, const double *y)
{
	return hct_ibm_weights_threads(ib, n, x, y, 1);
}

/* Contract: as hct_ibm_weights, threads >= 1 (each node alone). */
int hct_ibm_weights_threads(struct hct_ibm *ib, size_t n, const double *x, const double *y,
			    int threads)
{
	enum { TMAX = 64 };
	const long ny = ib->ny, nn = (long)n;
	const int w = ib->n;
	if (n > ib->cap)
		return hct_error(HCT_EINVAL, "%zu IBM nodes: at most %zu", n, ib->cap);
	ib->nodes = 0;
	memset(ib->touched, 0, (size_t)ny);
	long bad = -1;
	if (threads <= 1) {
		bad = weights_range(ib, 0, nn, x, y, true);
	} else {
		long first[TMAX];
		int got = 1;
#pragma omp parallel num_threads(threads < TMAX ? threads : TMAX)
		{
			const long t = omp_get_thread_num(), nt = omp_get_num_threads();
			if (t == 0)
				got = (int)nt;
			first[t] = weights_range(ib, nn * t / nt, nn * (t + 1) / nt, x, y, false);
		}
		/* The bands are in node order: the first band with a bad node
		 * has the first one. */
		for (int t = 0; t < got && bad < 0; t++)
			bad = first[t];
		if (bad < 0)
			for (size_t i = 0; i < n; i++) {
				const long j0 = ib->row0[i];
				for (int a = 0; a < w; a++)
					if (j0 + a >= 0 && j0 + a < ny)
						ib->touched[j0 + a] = 1;
			}
	}
	if (bad >= 0)
		return hct_error(HCT_EDOMAIN,
				 "membrane node %ld at (%.10g, %.10g) is outside the channel "
				 "0 <= y <= %g",
				 bad, x[bad], y[bad], (double)ny);
	ib->nodes = n;
	return HCT_OK;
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

/* The nodes' terms into the rows [j0, j1), the kernel width a constant
 * of each branch so that the stencil loops unroll. */
HCT_IBM_CLONES static void spread_rows(const struct hct_ibm *ib, const double *Fx,
				       const double *Fy, double *fx, double *fy, bool band, long j0,
				       long j1)
{
	const size_t n = ib->nodes;
	switch (ib->n) {
	case 2:
		for (size_t i = 0; i < n; i++)
			spread_node(ib, i, Fx[i], Fy[i], fx, fy, band, j0, j1, 2);
		break;
	case 3:
		for (size_t i = 0; i < n; i++)
			spread_node(ib, i, Fx[i], Fy[i], fx, fy, band, j0, j1, 3);
		break;
	default:
		for (size_t i = 0; i < n; i++)
			spread_node(ib, i, Fx[i], Fy[i], fx, fy, band, j0, j1, 4);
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

/* GCC's vector extensions (any target: without AVX a vector is two SSE2
 * halves); other compilers take the scalar loop, which gives the same
 * bits. */
#if defined(__GNUC__) && !defined(__clang__)
#define HCT_IBM_V4 1
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));

ALWAYS_INLINE void load4(v4d *r, const double *p)
{
	memcpy(r, p, sizeof *r);
}

/* sum_b wy_b sum_a wx_a f[b nx + a] for f = u and v, 4 x 4 points, in the
 * order of the scalar loops (a inner, b outer, each sum from 0): the four
 * row products are formed as vectors, transposed, and the column vectors
 * added in order, which sums every row in its own lane exactly as the
 * scalar loop does. */
ALWAYS_INLINE void interp4(const double *wx, const double *wy, const double *u, const double *v,
			   long nx, double *U, double *V)
{
	const v4d Z = {0.0, 0.0, 0.0, 0.0};
	v4d WX, WY, R0, R1, R2, R3;
	load4(&WX, wx);
	load4(&WY, wy);
	const v4i lo = {0, 4, 2, 6}, hi = {1, 5, 3, 7}, l2 = {0, 1, 4, 5}, h2 = {2, 3, 6, 7};
	const double *f[2] = {u, v};
	double out[2];
	for (int c = 0; c < 2; c++) {
		const double *g = f[c];
		load4(&R0, g);
		load4(&R1, g + nx);
		load4(&R2, g + 2 * nx);
		load4(&R3, g + 3 * nx);
		const v4d P0 = WX * R0, P1 = WX * R1, P2 = WX * R2, P3 = WX * R3;
		const v4d T0 = __builtin_shuffle(P0, P1, lo), T1 = __builtin_shuffle(P0, P1, hi);
		const v4d T2 = __builtin_shuffle(P2, P3, lo), T3 = __builtin_shuffle(P2, P3, hi);
		const v4d C0 = __builtin_shuffle(T0, T2, l2), C2 = __builtin_shuffle(T0, T2, h2);
		const v4d C1 = __builtin_shuffle(T1, T3, l2), C3 = __builtin_shuffle(T1, T3, h2);
		const v4d S = (((Z + C0) + C1) + C2) + C3;
		const v4d Q = WY * S;
		out[c] = (((0.0 + Q[0]) + Q[1]) + Q[2]) + Q[3];
	}
	*U = out[0];
	*V = out[1];
}
#else
#define HCT_IBM_V4 0
#endif

/* Node i's velocity from the fields u, v at stride s (1: separate arrays,
 * 2: pairs). */
ALWAYS_INLINE void interp_node(const struct hct_ibm *ib, size_t i, const double *restrict u,
			       const double *restrict v, long s, double *Ux, double *Uy, const int w)
{
	const long nx = ib->nx;
	const double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
	const long base = ib->base[i];
	double U = 0.0, V = 0.0;
#if HCT_IBM_V4
	if (base >= 0 && w == 4 && s == 1) {
		interp4(wx, wy, u + base, v + base, nx, &Ux[i], &Uy[i]);
		return;
	}
#endif
	if (base >= 0) {
		for (int b = 0; b < w; b++) {
			const double *ru = u + s * (base + b * nx), *rv = v + s * (base + b * nx);
			double su = 0.0, sv = 0.0;
			for (int a = 0; a < w; a++) {
				su += wx[a] * ru[s * a];
				sv += wx[a] * rv[s * a];
			}
			U += wy[b] * su;
			V += wy[b] * sv;
		}
	} else {
		const long *col = ib->col + i * KMAX, *row = ib->row + i * KMAX;
		for (int b = 0; b < w; b++) {
			const double *ru = u + s * row[b] * nx, *rv = v + s * row[b] * nx;
			double su = 0.0, sv = 0.0;
			for (int a = 0; a < w; a++) {
				su += wx[a] * ru[s * col[a]];
				sv += wx[a] * rv[s * col[a]];
			}
			U += wy[b] * su;
			V += wy[b] * sv;
		}
	}
	Ux[i] = U;
	Uy[i] = V;
}

/* Nodes [i0, i1) at stride s, the width a constant of each branch. */
HCT_IBM_CLONES static void interp_nodes(const struct hct_ibm *ib, long i0, long i1,
					const double *u, const double *v, long s, double *Ux,
					double *Uy)
{
	switch (ib->n) {
	case 2:
		for (long i = i0; i < i1; i++)
			interp_node(ib, (size_t)i, u, v, s, Ux, Uy, 2);
		break;
	case 3:
		for (long i = i0; i < i1; i++)
			interp_node(ib, (size_t)i, u, v, s, Ux, Uy, 3);
		break;
	default:
		for (long i = i0; i < i1; i++)
			interp_node(ib, (size_t)i, u, v, s, Ux, Uy, 4);
		break;
	}
}

void hct_ibm_interpolate(const struct hct_ibm *ib, const double *uv, double *Ux, double *Uy)
{
	interp_nodes(ib, 0, (long)ib->nodes, uv, uv + 1, 2, Ux, Uy);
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

void hct_ibm_fluid_velocity(const struct hct_ibm *ib, const struct hct_lbm *lb, double *uv)
{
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
void hct_ibm_fluid_velocity_split(const struct hct_ibm *ib, const struct hct_lbm *lb, double *u,
				  double *v, int threads)
{
	const long nx = ib->nx, ny = ib->ny;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
	for (long j = 0; j < ny; j++)
		if (ib->touched[j])
			hct_lbm_velocity_row(lb, j, u + j * nx, v + j * nx);
}
