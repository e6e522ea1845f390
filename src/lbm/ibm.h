/* ibm.h — immersed-boundary coupling of membrane nodes with the D2Q9
 * channel: discrete delta kernels, the weights of each node (computed
 * once a step), velocity interpolation and force spreading.
 *
 * Lattice units.  Fluid node (i, j) sits at (i + 1/2, j + 1/2), i = 0..L-1
 * periodic in x, j = 0..W-1 between the half-way walls y = 0 and y = W.
 * A membrane node at X = (X, Y) couples to the fluid nodes within the
 * kernel's support through the weights w_ij = phi(x_i - X) psi_j(Y), with
 *   interpolation  U(X) = sum_ij w_ij u(x_i, y_j),
 *   spreading      f(x_i, y_j) += w_ij F(X)   (force density, dx = 1),
 * the same weights both ways, so that the power F.U given by the nodes is
 * the power received by the fluid.  Kernels (Peskin, Acta Numerica 11,
 * 479 (2002)), r in lattice spacings; each sums to 1 and has zero first
 * moment over any unit-spaced set of points (so a uniform field and the
 * centre of force are carried exactly), and each gives the even and the
 * odd points the same weight, sum_{j even} phi(r - j) = sum_{j odd}
 * phi(r - j) = 1/2 for every r (Peskin's even-odd condition):
 *   4-point  phi(r) = (3 - 2|r| + sqrt(1 + 4|r| - 4 r^2)) / 8      |r| <= 1
 *                     (5 - 2|r| - sqrt(-7 + 12|r| - 4 r^2)) / 8    1 <= |r| <= 2
 *   2-point  phi(r) = (h(r - 1/2) + h(r + 1/2)) / 2, with the hat h(r) = 1 - |r|,
 *                   = 1/2                                          |r| <= 1/2
 *                     (3/2 - |r|) / 2                              1/2 <= |r| <= 3/2
 *   3-point  phi(r) = (g(r - 1/2) + g(r + 1/2)) / 2, with Roma's kernel
 *            g(r) = (1 + sqrt(1 - 3 r^2)) / 3                      |r| <= 1/2
 *                   (5 - 3|r| - sqrt(1 - 3 (1 - |r|)^2)) / 6       1/2 <= |r| <= 3/2
 * The 2- and 3-point kernels are named after the kernel they average:
 * their stencils are 3 and 4 points wide.  Alone, h and g weigh the even
 * and the odd points differently (h by 1 - 2t at an offset t from a
 * point, g by up to 1/3), and that difference is what couples the nodes
 * to the lattice's undamped staggered modes: x-momentum alternating from
 * column to column and from step to step, uniform along y, and
 * y-momentum alternating from row to row, uniform along x (streaming
 * turns either over every step, no collision touches momentum, and the
 * half-way walls reflect both onto themselves).  Interpolation reads such
 * a mode as a node velocity alternating from step to step, the nodes
 * jitter, their restoring forces alternate in phase with the mode, and
 * spreading feeds them back into it: with h, a circle of R = 4 in a
 * 24-wide channel at tau = 1 had both modes grow by e every 1900 to 2300
 * steps until the run diverged at step 34978 (with g: 2600 to 2900).
 * Averaging a kernel at r - 1/2 and r + 1/2 cancels its even-odd
 * difference exactly (a shift by one point swaps the even and the odd
 * points), keeps the sum and the first moment, and is the same in both
 * directions of the coupling: the modes stay at round-off, as with the
 * 4-point kernel.  The 2-point kernel is then the only three-point one
 * with unit sum, zero first moment and the even-odd condition; the sum of
 * squares, constant (3/8) for the 4-point kernel, varies with the offset
 * for the others: 3/8 to 1/2 (2-point) and 0.361 to 3/8 (3-point).
 * Walls: the rows of a stencil that fall behind a wall (j < 0 or j >= W)
 * are dropped and the remaining y-weights divided by their sum, so that
 * psi_j sums to 1 over the rows inside for every Y in [0, W].  Hence the
 * force spread into the fluid sums to the node force exactly (to
 * round-off) and a uniform velocity is interpolated exactly, up to the
 * wall; a node on the wall (Y = 0 or W) takes its velocity from the rows
 * nearest to it, which is where the wall repulsion of the cells keeps it
 * from going.  A node outside [0, W] is refused (HCT_EDOMAIN).  A stencil
 * cut by a wall keeps the even-odd condition along x but not along y,
 * with every kernel: a cell whose nodes come within half the stencil of
 * a wall excites the row-to-row mode once (measured: the circle above
 * 1.1 from the wall, 5e-7 U_max with the 3- and 4-point kernels, 4 x 4
 * stencils cut, round-off with the 2-point one, whose 3 x 3 ones are
 * not), which then keeps its amplitude, undamped but not pumped (the
 * same over 10000 to 40000 steps).
 * Spreading adds the nodes' terms to each fluid node in the spreading
 * order (node order, or for the 4 x 4 stencils contours two at a time:
 * hct_ibm_set_contours), on any number of threads: the field does not
 * depend on the thread count.  Reference for the IB-LBM
 * algorithm: Krüger et al., The Lattice Boltzmann Method (Springer 2017),
 * ch. 11.
 */
#ifndef HCT_LBM_IBM_H
#define HCT_LBM_IBM_H

#include <stddef.h>

#include "lbm/lattice.h"

enum hct_ibm_kernel { HCT_IBM_K2 = 2, HCT_IBM_K3 = 3, HCT_IBM_K4 = 4 };

/* The kernel of n points at distance r (lattice spacings, the formulas
 * above); 0 outside. */
double hct_ibm_phi(enum hct_ibm_kernel k, double r);
/* HCT_OK or HCT_EINVAL for a kernel other than 2, 3, 4. */
int hct_ibm_kernel_check(int k);

struct hct_ibm;

/* Weights for up to nodes_max nodes on an nx by ny channel. */
int hct_ibm_alloc(struct hct_ibm **ib, long nx, long ny, enum hct_ibm_kernel k, size_t nodes_max);
void hct_ibm_free(struct hct_ibm *ib);

/* The weights of nodes 0..n-1 at (x[i], y[i]) (x any real: wrapped).
 * HCT_EINVAL if n > nodes_max; HCT_EDOMAIN naming the first node outside
 * the channel (0 <= y <= W) or not finite; the weights are then unusable. */
int hct_ibm_weights(struct hct_ibm *ib, size_t n, const double *x, const double *y);

/* f += w F for the n nodes of the last hct_ibm_weights() call, in the
 * spreading order, into the nx*ny row-major fields fx, fy. */
void hct_ibm_spread(const struct hct_ibm *ib, const double *Fx, const double *Fy, double *fx,
		    double *fy);

/* U = sum w u from the velocity field uv: nx*ny (u_x, u_y) pairs,
 * row-major (node (i, j) at uv[2 (j nx + i)]). */
void hct_ibm_interpolate(const struct hct_ibm *ib, const double *uv, double *Ux, double *Uy);

/* The fluid velocity (with the half-force correction of the force field
 * now set, see hct_lbm_moments_row) of every row some stencil of the last
 * hct_ibm_weights() call touches, into the pairs uv (2 nx ny values, as
 * for hct_ibm_interpolate); the other rows are left alone. */
void hct_ibm_fluid_velocity(struct hct_ibm *ib, const struct hct_lbm *lb, double *uv);

/* hct_ibm_weights on threads >= 1 threads (the same weights). */
int hct_ibm_weights_threads(struct hct_ibm *ib, size_t n, const double *x, const double *y,
			    int threads);

/* The same three with separate u_x and u_y fields (nx*ny each, row-major)
 * and on threads >= 1 threads: interpolation node by node, spreading in
 * bands of rows each taking the nodes in their order, so that the results
 * are the bits of the one-thread calls above for any thread count. */
void hct_ibm_spread_threads(const struct hct_ibm *ib, const double *Fx, const double *Fy,
			    double *fx, double *fy, int threads);
/* f = 0 then the spread of hct_ibm_spread_threads. */
void hct_ibm_spread_set(const struct hct_ibm *ib, const double *Fx, const double *Fy, double *fx,
			double *fy, int threads);
void hct_ibm_interpolate_split(const struct hct_ibm *ib, const double *u, const double *v,
			       double *Ux, double *Uy, int threads);
void hct_ibm_fluid_velocity_split(struct hct_ibm *ib, const struct hct_lbm *lb, double *u,
				  double *v, int threads);

/* The pieces of hct_ibm_weights_threads and hct_ibm_interpolate_split for
 * a caller that runs its own threads (one parallel region for more work):
 * begin (one thread; HCT_EINVAL if n > nodes_max), then the ranges of
 * nodes [i0, i1) on any threads, disjoint, covering 0..n-1 (each returns
 * its first node outside the channel or not finite, or -1), then end
 * (one thread) with the first of those in node order, or -1: HCT_OK or
 * the HCT_EDOMAIN of hct_ibm_weights.  The weights are those of
 * hct_ibm_weights, and the interpolation of a range of nodes those of
 * hct_ibm_interpolate_split, whatever the split. */
int hct_ibm_weights_begin(struct hct_ibm *ib, size_t n);
long hct_ibm_weights_range(struct hct_ibm *ib, long i0, long i1, const double *x,
			   const double *y);
int hct_ibm_weights_end(struct hct_ibm *ib, size_t n, long bad, const double *x, const double *y);
void hct_ibm_interpolate_range(const struct hct_ibm *ib, long i0, long i1, const double *u,
			       const double *v, double *Ux, double *Uy);
/* f = 0 on the rows [j0, j1) and the terms of the nodes of the last
 * weights into them, in the spreading order: bands of rows covering
 * 0..ny-1, on any threads, give the field of hct_ibm_spread_set. */
void hct_ibm_spread_band(const struct hct_ibm *ib, const double *Fx, const double *Fy,
			 double *fx, double *fy, long j0, long j1);

/* The spreading order: M = 0 (the default) node order; M > 0 the nodes
 * are contours of M nodes stored one after the other, and the 4 x 4
 * stencils (the 3- and 4-point kernels) take them two contours at a time,
 * their nodes in turn (node m of contour 2p, node m of contour 2p + 1,
 * then node m + 1 of each), then any last contour and the nodes beyond
 * the last whole contour in node order (the 2-point kernel's 3 x 3
 * stencils keep node order).  An order of the
 * indices alone: the same for every step, restart and thread count. */
void hct_ibm_set_contours(struct hct_ibm *ib, long M);

/* The width of the stencil (3, 4, 4 points for the 2-, 3- and 4-point
 * kernels) and the number of nodes of the last weights call. */
int hct_ibm_width(const struct hct_ibm *ib);
size_t hct_ibm_nodes(const struct hct_ibm *ib);

#endif
