/* cells.h — a suspension of N deformable 2D red cells in the channel:
 * placement, short-range repulsion, the immersed-boundary step, the
 * capillary number and the stability limit of the explicit coupling.
 *
 * Lattice units (dx = dt = 1, fluid density 1, dynamic viscosity
 * eta = (tau - 1/2)/3).  Every cell has the same rest state (radius
 * R = sqrt(A/pi), reduced area nu2d, M nodes; see membrane.h).  Node
 * positions are kept unwrapped along the periodic x axis (a cell is one
 * piece across the seam); a cell whose node 0 leaves [0, L) is shifted by
 * L as a whole.
 *
 * One coupled step (explicit immersed boundary, Krüger et al., The
 * Lattice Boltzmann Method (Springer 2017), ch. 11):
 *   1. node forces F from the positions X(t): membrane energies plus the
 *      repulsion below;
 *   2. kernel weights of every node; the force field of the lattice is
 *      set to the spread F;
 *   3. the fluid velocity with the half-force correction of that field,
 *      interpolated with the same weights: U(X(t));
 *   4. X(t+1) = X(t) + U;  5. one lattice step.
 * The velocity of 3 is the one the collision of 5 computes (the lattice
 * stores it during the step), so 5 runs before 3 and 4, which it does
 * not depend on: the same sequence of states.
 *
 * Repulsion.  Two nodes of different cells (or of one cell, more than two
 * nodes apart along its contour) closer than the range d0 repel with the
 * force eps (1 - d/d0)^2 along their separation; a node closer than d0 to
 * a wall is pushed away from it by the same law with d its distance to
 * the wall.  The pairs closer than (3/2) d0 are listed from a cell list
 * (bins of side >= (3/2) d0), and the list serves until a node has moved
 * d0/4 since it was built; each step adds the terms of the pairs closer
 * than d0 in the order of their nodes (i < j, by i then j), so the forces
 * depend neither on when the list was built nor on the thread count.
 *
 * Threads.  The cells' part of the step runs on the lattice's threads
 * (its threads parameter; 0: one thread below 2^14 nodes, all above, as
 * the fluid step): membrane forces in bands of cells, the repulsion on
 * one thread, weights and interpolation node by node, spreading in bands
 * of rows with every thread taking the nodes in one fixed order (the
 * cells two at a time, their nodes in turn).  On more than one thread
 * the steps of one hct_cells_step call run in one parallel region with
 * three barriers a step (after the forces and weights, after the
 * repulsion, after the fluid step); the fluid rows a thread steps are
 * those it has just spread into.  Each sum is formed in the order of one
 * thread, so the results are the same bits on any thread count.
 *
 * Capillary number Ca = eta gammadot R^3 / kappa, with the shear rate
 * gammadot = 2 U_max / W of the channel (or the wall shear rate of simple
 * shear).
 *
 * Stability of the explicit coupling.  A membrane mode restored by a
 * stiffness k relaxes through the fluid at a rate ~ k / eta (bending modes
 * at kappa q^3 / (4 eta)); the forward step is stable while that rate
 * times dt stays below a constant, and the finest mode the kernel lets the
 * fluid resolve has q ~ pi/dx.  Measured (a cell with random node
 * displacements of 5e-4 at rest in the bulk, and one pressed to 0.05 from
 * a wall, for tau = 0.6, 1, 2, node spacings ds = 0.94 to 1.9: the largest
 * modulus that 2000 to 4000 steps survive, bisected; see cells.c) the
 * limits are
 *   bending     kappa <= C_b eta dx^3                      (dx = 1)
 *   stretching  ks    <= C_s sqrt(min(eta, 1/6)) min(1, (ds / 1.25)^2)
 *   area        ka    <= C_a sqrt(eta)
 *   repulsion   eps   <= C_r sqrt(min(eta, 1/6)) d0
 * with, for the 2-, 3-, 4-point kernels, C_b = 0.095, 0.12, 0.14,
 * C_s = 7, 10, 12, C_r = 2.4, 2.4, 3.0, and C_a = 8.  Bending
 * follows eta (viscous relaxation); the tangential modes and contact grow
 * more slowly with eta, and not at all beyond tau = 1: at one step they
 * are damped by the fluid's inertia as much as by its viscosity.  A node
 * near a wall, whose stencil loses rows, is less stable than in the bulk:
 * the constants hold for both.  The springs of coarse contours stand
 * less than the (ds / 1.25)^2 law says: at ds = 1.9, tau = 2, at a wall,
 * C_s = 3.6, 6.0, 5.4 (2-, 3-, 4-point), where that law would give the
 * 4-point kernel's automatic springs 6: so the factor is not raised
 * above 1 (the automatic springs at ds = 1.9 are then 2.6 in those
 * units, 1.5 and 2.2 for the 2- and 3-point kernels); the 2- and 3-point constants
 * are set so that their automatic springs (half the limit) stay below
 * that too, below the smallest limits at ds = 0.94 to 1.25 (10.3 and
 * 12.9) as well, while the 4-point one's is that smallest limit.  The
 * 2- and 3-point constants C_s and C_r are those of the paired kernels
 * (ibm.h), measured with the other moduli at half their limits; before
 * the pairing the kernels' even-odd coupling to the lattice's staggered
 * modes held them to 0.27 and 0.004 (2-point) and 1.4 (3-point).  Their
 * C_b are the unpaired kernels', which the paired ones stand (every
 * modulus at its limit, in the bulk and at a wall, tau = 0.6 to 2).  The
 * 4-point kernel allows the stiffest springs, which is why it is the
 * default (an inextensible membrane is one with the stiffest stable
 * springs).  Outside tau in [0.6, 2] the bounds are extrapolations,
 * and do not hold: at tau = 2.5, cells of R = 4 at H_t = 0.55 diverge
 * within 300 steps at any drive, so scenes with cells are refused there
 * (hct_lbm_scene_check).
 *
 * The action taken: the stretching modulus, the area penalty and the
 * repulsion strength, when not given (0), are set to the safety fraction
 * of their limit ("inextensible" means as stiff as the explicit step
 * allows); the bending modulus comes from Ca and the shear rate, so its
 * limit bounds the shear rate at a given Ca,
 *   gammadot <= safety C_b Ca dx^3 / R^3          (eta cancels),
 * and hct_cells_umax_for_ca() gives the channel velocity that respects it
 * (a smaller U_max at the same Ca, and so more steps for the same strain:
 * Ca = 0.09 at R = 6 runs at U_max ~ 1e-3 in a channel of 89).  Moduli set
 * by hand beyond their limit are refused by hct_cells_check() with the
 * numbers and the remedy.
 */
#ifndef HCT_LBM_CELLS_H
#define HCT_LBM_CELLS_H

#include <stdbool.h>
#include <stddef.h>

#include "lbm/ibm.h"
#include "lbm/lattice.h"
#include "lbm/membrane.h"

struct hct_cells_params {
	double R;            /* cell radius sqrt(A/pi), lattice units, >= 2 */
	double nu2d;         /* reduced area, [0.3, 1] */
	long nodes;          /* M per cell; 0: the perimeter over 1.25 */
	struct hct_membrane_params membrane;  /* ks, ka = 0: automatic */
	enum hct_ibm_kernel kernel;
	double range;        /* repulsion range d0, lattice units, > 0 */
	double strength;     /* repulsion force at contact eps; 0: automatic */
	double safety;       /* fraction of the predicted stable limit, (0, 1] */
	double strain_max;   /* guard: largest edge strain |l - l0|/l0 */
	double area_max;     /* guard: largest relative area change */
};

/* R = 6, nu2d = 0.7, M automatic, kappa = 0.005, ks = ka = 0 (automatic),
 * 4-point kernel, d0 = 1, eps automatic, safety 0.5, guards 0.5 and 0.2. */
struct hct_cells_params hct_cells_params_default(void);
/* HCT_OK, or HCT_EDOMAIN / HCT_EINVAL naming the first bad field. */
int hct_cells_params_check(const struct hct_cells_params *p);

/* The node count a cell of these parameters gets (p->nodes or the
 * automatic one) and its node spacing p / M. */
long hct_cells_nodes(const struct hct_cells_params *p);

/* The measured constants of the explicit-coupling limits (above). */
double hct_cells_c_bend(enum hct_ibm_kernel k);
double hct_cells_c_spring(enum hct_ibm_kernel k);
double hct_cells_c_repulsion(enum hct_ibm_kernel k);
#define HCT_CELLS_C_AREA 8.0

struct hct_cells_limits {
	double ds;                    /* node spacing p / M */
	double kappa_max, ks_max, ka_max, strength_max;   /* stable moduli */
	double margin;                /* smallest limit / modulus: stable if >= 1 */
	const char *worst;            /* "bending", "stretching", "area", "repulsion" */
};

/* The limits at viscosity eta > 0, and the margin of the moduli in p
 * (automatic ones resolved). */
int hct_cells_limits(const struct hct_cells_params *p, double eta, struct hct_cells_limits *lim);

/* p with the automatic moduli set: ks, ka and eps to safety times their
 * limit at viscosity eta. */
int hct_cells_resolve(const struct hct_cells_params *p, double eta, struct hct_cells_params *out);

/* HCT_OK if the margin of the resolved moduli is >= 1/safety, else
 * HCT_EUNSTABLE with the modulus, its limit and the remedy. */
int hct_cells_check(const struct hct_cells_params *p, double eta);

/* Ca = eta gammadot R^3 / kappa and its inverse; gammadot = 2 U_max / W. */
double hct_cells_ca(double eta, double gammadot, double R, double kappa);
double hct_cells_kappa(double eta, double gammadot, double R, double ca);
double hct_cells_shear_rate(double umax, double W);

/* The relaxation times the stability limits were measured at. */
#define HCT_CELLS_TAU_MIN 0.6
#define HCT_CELLS_TAU_MAX 2.0

/* The largest channel velocity U_max <= umax at which a cell of p
 * (kappa ignored) at capillary number ca is stable in a channel of width
 * W: umax itself or the bending limit's value. */
double hct_cells_umax_for_ca(const struct hct_cells_params *p, double ca, double W, double umax);

/* N = round(ht L W / (pi R^2)): the cells for a tube hematocrit. */
long hct_cells_count_for_ht(double ht, double R, long L, long W);

struct hct_cells;

/* Room for count cells of p (moduli resolved at the lattice's viscosity,
 * the check above passed) on lattice lp; no cell placed yet. */
int hct_cells_alloc(struct hct_cells **c, const struct hct_cells_params *p, long count,
		    const struct hct_lbm_params *lp);
void hct_cells_free(struct hct_cells *c);
const struct hct_cells_params *hct_cells_get_params(const struct hct_cells *c);
long hct_cells_count(const struct hct_cells *c);
const struct hct_membrane_rest *hct_cells_rest(const struct hct_cells *c);

/* Cell k at its rest shape, centroid (x, y), long axis at angle theta
 * (radians from the x axis).  HCT_EDOMAIN if it comes closer than the
 * range d0 to a wall or to a cell already placed (its number named). */
int hct_cells_place_one(struct hct_cells *c, long k, double x, double y, double theta);

/* All count cells, none closer than d0 to another or to a wall, at
 * positions and orientations drawn from a GSL generator seeded with seed
 * (mt19937): slots of a (staggered) lattice of rows fitted to the channel,
 * a random choice of slots, then a random shift and turn of each cell
 * within the free room.  HCT_EDOMAIN when they cannot fit, with the
 * largest hematocrit that fits. */
int hct_cells_place_random(struct hct_cells *c, unsigned long seed);

/* The coupled step, n times (see the top of this file).  HCT_EDOMAIN if a
 * node leaves the channel, HCT_EUNSTABLE if a guard trips (non-finite
 * position, strain or area change beyond the guard), naming the step and
 * the cell; the state is then that of the failed step. */
int hct_cells_step(struct hct_cells *c, struct hct_lbm *lb, long n);

/* Node forces of the current positions into the internal arrays (step 1
 * alone, on the threads of the last step: one before the first), and the
 * arrays: cell k's nodes start at k * M. */
void hct_cells_forces(struct hct_cells *c);
const double *hct_cells_x(const struct hct_cells *c);
const double *hct_cells_y(const struct hct_cells *c);
double *hct_cells_xmut(struct hct_cells *c);
double *hct_cells_ymut(struct hct_cells *c);
const double *hct_cells_fx(const struct hct_cells *c);
const double *hct_cells_fy(const struct hct_cells *c);
/* Node velocities of the last step. */
const double *hct_cells_ux(const struct hct_cells *c);
const double *hct_cells_uy(const struct hct_cells *c);

void hct_cells_geometry(const struct hct_cells *c, long k, struct hct_membrane_geom *g);

#endif
