/* membrane.h — the 2D red-cell membrane: a closed contour of M nodes, its
 * rest state, its energies and their exact discrete derivatives (forces).
 *
 * Lattice units (dx = dt = 1, fluid density 1).  The contour runs
 * counter-clockwise through nodes r_i = (x_i, y_i), i = 0..M-1; edge
 * e_i = r_{i+1} - r_i (indices mod M) has length l_i; node i joins edges
 * i-1 and i and carries the turning angle theta_i (signed angle from
 * e_{i-1} to e_i) and the dual length s_i = (l_{i-1} + l_i)/2, so that its
 * discrete curvature is c_i = theta_i / s_i.  Energies (per unit depth):
 *
 *   bending     E_b = (kappa/2) sum_i c_i^2 s_i = (kappa/2) sum_i theta_i^2 / s_i
 *               (zero spontaneous curvature; kappa an energy times a length)
 *   stretching  E_s = (ks/2) sum_i (l_i - l0)^2 / l0      (ks a force)
 *   area        E_a = (ka/2) (A - A0)^2 / A0               (ka an energy per area)
 *
 * with A = (1/2) sum_i (x_i y_{i+1} - x_{i+1} y_i) the enclosed area.  The
 * force on node i is F_i = -dE/dr_i, differentiated exactly (no
 * approximation of the curvature's derivative), so that the forces are the
 * gradient of the energy to round-off and, the energy being invariant
 * under translations and rotations, sum to zero force and torque.
 *
 * Rest state: M equal edges l0 = p/M and area A0 = pi R^2 (R the cell
 * radius).  The reduced area is measured on the polygon relative to the
 * regular M-gon, nu2d = (4 pi A / p^2) / (pi / (M tan(pi/M))), so that a
 * circle is nu2d = 1 at any M and nu2d tends to 4 pi A / p^2 as M grows.
 * The initial shape is the equilateral polygon inscribed in an ellipse
 * (long axis along x) whose aspect ratio is solved so that the polygon has
 * exactly the requested area and reduced area; bending then relaxes it at
 * fixed area and perimeter (a biconcave-like shape at nu2d = 0.7).
 * Reference: the discrete-curvature bending energy of closed curves is the
 * 2D analogue of the membrane models reviewed by Krüger et al., The
 * Lattice Boltzmann Method (Springer 2017), ch. 11.
 */
#ifndef HCT_LBM_MEMBRANE_H
#define HCT_LBM_MEMBRANE_H

#include <stddef.h>

struct hct_membrane_params {
	double kappa;   /* bending modulus, >= 0 */
	double ks;      /* stretching modulus (force), >= 0 */
	double ka;      /* area penalty (energy per area), >= 0 */
};

/* kappa = 0.01, ks = 0.05, ka = 0.05: a moderately stiff membrane. */
struct hct_membrane_params hct_membrane_params_default(void);
/* HCT_OK, or HCT_EDOMAIN naming the first negative or non-finite modulus. */
int hct_membrane_params_check(const struct hct_membrane_params *p);

/* Smallest and largest admissible nodes and reduced area of a cell. */
#define HCT_MEMBRANE_NODES_MIN 8
#define HCT_MEMBRANE_NU2D_MIN 0.3

struct hct_membrane_rest {
	long nodes;     /* M */
	double l0;      /* rest edge length p/M */
	double A0;      /* rest area pi R^2 */
};

/* The rest state and the initial shape of a cell of radius R and reduced
 * area nu2d: x, y (M values each) centred at the origin, long axis along
 * x.  tol is the relative accuracy of the reduced area (1e-12 is fine). */
int hct_membrane_shape(long nodes, double R, double nu2d, double tol,
		       struct hct_membrane_rest *rest, double *x, double *y);

struct hct_membrane_energy {
	double bend, stretch, area, total;
};

/* Energies of the contour (x, y) and, when fx/fy are not NULL, the forces
 * -dE/dr added to fx, fy.  No allocation; nodes >= 3. */
void hct_membrane_forces(const struct hct_membrane_params *p, const struct hct_membrane_rest *rest,
			 const double *x, const double *y, double *fx, double *fy,
			 struct hct_membrane_energy *e);

/* The forces alone (-dE/dr added to fx, fy) of count contours of the same
 * rest state stored one after the other (contour k's nodes at k M): the
 * bits of count calls of hct_membrane_forces, faster for short contours,
 * whose passes then run over many contours at once.  When not NULL,
 * dlmax[k] gets contour k's largest |l_i - l0| (non-finite lengths left
 * out) and area[k] its enclosed area (non-finite if a position is): what
 * a guard on strain and area needs, from the same pass.  No allocation. */
void hct_membrane_forces_many(const struct hct_membrane_params *p,
			      const struct hct_membrane_rest *rest, long count, const double *x,
			      const double *y, double *fx, double *fy, double *dlmax, double *area);

struct hct_membrane_geom {
	double area, perimeter;
	double cx, cy;       /* centroid of the enclosed area */
	double nu2d;         /* reduced area relative to the regular M-gon */
	double strain_max;   /* max_i |l_i - l0| / l0 (0 if l0 <= 0) */
};
void hct_membrane_geometry(const struct hct_membrane_rest *rest, const double *x, const double *y,
			   struct hct_membrane_geom *g);

/* atan2(y, x) as the forces compute the turning angles: within a few ulp
 * of libm's atan2 for finite x, y with |x| + |y| finite, its values at
 * signed zeros. */
double hct_membrane_atan2(double y, double x);

/* The regular M-gon's 4 pi A / p^2 = pi / (M tan(pi/M)). */
double hct_membrane_polygon_nu(long nodes);

#endif
