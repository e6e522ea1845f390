/* lattice.h — the D2Q9 lattice-Boltzmann channel: state, fused
 * stream-and-collide step, forcing entry, moments.
 *
 * Lattice units throughout: node spacing dx = 1, time step dt = 1, sound
 * speed c_s^2 = 1/3, kinematic viscosity nu = (tau - 1/2)/3.  The channel
 * has ny = W fluid rows at y = j + 1/2 (j = 0..W-1) between half-way
 * bounce-back walls at y = 0 and y = W, and nx = L columns, periodic in x.
 * Collision: two-relaxation-time (TRT) with magic parameter
 * Lambda = (1/w+ - 1/2)(1/w- - 1/2), or BGK (w- = w+).  Body force: Guo,
 * Zheng & Shi, Phys. Rev. E 65, 046308 (2002), split into its symmetric and
 * antisymmetric parts for TRT (Ginzburg, Verhaeghe & d'Humieres, Commun.
 * Comput. Phys. 3, 427 (2008)).  The force density at a node is the
 * uniform g plus, when enabled, a per-node field: the entry through which
 * the immersed-boundary cells will act on the fluid.
 *
 * Moving walls (simple shear): the wall at y = 0 moves along x at
 * wall_u[0], the one at y = W at wall_u[1].  Bounce-back then carries the
 * wall's momentum (Ladd, J. Fluid Mech. 271, 285 (1994)): the population
 * reflected into the fluid is f_q = f*_qbar + 6 w_q rho_w c_q.u_w, with
 * the wall density rho_w = 1 (the rest density of the lattice); the terms
 * of a node's three reflected populations cancel in its mass, so mass is
 * conserved exactly.  Walls at rest take the fluid-only code path: the
 * same bits as a lattice without the option.
 *
 * The state is one array of the populations less their rest value w_q
 * (structure of arrays, h[q*N + j*nx + x], f_q - w_q), updated in place
 * in the AA pattern: at even t each node holds its own pre-collision
 * populations, at odd t they sit where the last step pushed them.  A step
 * never allocates.
 */
#ifndef HCT_LBM_LATTICE_H
#define HCT_LBM_LATTICE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define HCT_LBM_Q 9
/* The Mach-number reference: the lattice sound speed 1/sqrt(3). */
#define HCT_LBM_CS 0.57735026918962576451

enum hct_lbm_collision { HCT_LBM_TRT = 0, HCT_LBM_BGK = 1 };

struct hct_lbm_params {
	long nx, ny;        /* L (along the flow) and W (across), nodes */
	double tau;         /* relaxation time of the even moments, > 1/2 */
	enum hct_lbm_collision collision;
	double magic;       /* TRT Lambda; 3/16 puts walls exactly mid-link */
	double gx, gy;      /* uniform body force density (lattice units) */
	double wall_u[2];   /* x-velocity of the walls y = 0 and y = W, |u| < 0.3 */
	int threads;        /* OpenMP threads for the step, 0 = default */
};

struct hct_lbm_params hct_lbm_params_default(void);
int hct_lbm_params_check(const struct hct_lbm_params *p);
/* nu = (tau - 1/2)/3. */
double hct_lbm_viscosity(double tau);

struct hct_lbm;

int hct_lbm_alloc(struct hct_lbm **lb, const struct hct_lbm_params *p);
void hct_lbm_free(struct hct_lbm *lb);
const struct hct_lbm_params *hct_lbm_get_params(const struct hct_lbm *lb);
void hct_lbm_set_threads(struct hct_lbm *lb, int threads);

/* Start from uniform density rho and velocity (ux, uy) at time 0. */
int hct_lbm_init(struct hct_lbm *lb, double rho, double ux, double uy);

/* The per-node force field (fx, fy), nx*ny each, row-major, zero when
 * first enabled.  Later steps use g + field.  The pointers stay valid
 * until hct_lbm_free(). */
int hct_lbm_force_field(struct hct_lbm *lb, double **fx, double **fy);
bool hct_lbm_has_force_field(const struct hct_lbm *lb);

/* Advance n steps (stream, bounce back, collide).  No allocation. */
void hct_lbm_step(struct hct_lbm *lb, long n);
long hct_lbm_time(const struct hct_lbm *lb);

/* One step, as hct_lbm_step(lb, 1), that also stores in ux, uy (nx*ny
 * each, row-major) the velocity of the state it started from, with the
 * half-force correction of the field it applied: hct_lbm_velocity_row's
 * numbers before the step, within one rounding (u = (m + F/2) (1/rho),
 * not (m + F/2)/rho).  No allocation. */
void hct_lbm_step_velocity(struct hct_lbm *lb, double *ux, double *uy);

/* hct_lbm_step_velocity inside the caller's OpenMP parallel region, for a
 * step whose other stages share that region (no region, fork or join of
 * its own; the lattice's thread count does not enter: the team is the
 * caller's).  Every thread of the team calls it with the same arguments.
 * Thread r of a team of m updates the rows [ny r / m, ny (r + 1) / m) of
 * the state and of ux, uy, reading the force field of those rows only:
 * a thread that wrote the field of its own rows just before needs no
 * barrier in between.  Everything else the step reads (the state, the
 * rest of the field, lb) must have been written before a barrier, and
 * no thread may still read ux, uy of an earlier step.  It ends with a
 * barrier, after which the state and ux, uy are complete on every
 * thread.  Then the team's master thread advances the time by one: the
 * other threads see the new time after the caller's next barrier, which
 * must come before any other call on lb (this one included).  Outside a
 * parallel region it is hct_lbm_step_velocity on one thread.  The bits
 * are those of hct_lbm_step_velocity for any team.  No allocation. */
void hct_lbm_step_velocity_in_region(struct hct_lbm *lb, double *ux, double *uy);

/* The raw state (AA layout at the current step), HCT_LBM_Q * nx * ny
 * doubles, for checkpoints: with the step number it is all there is. */
double *hct_lbm_state(struct hct_lbm *lb);
size_t hct_lbm_state_size(const struct hct_lbm *lb);
void hct_lbm_set_time(struct hct_lbm *lb, long t);

/* Density and velocity of row j at the current step (nx values each; any
 * may be NULL).  The velocity includes the half-force correction
 * u = (sum f c + F/2)/rho with the force now in the field, the one the
 * next step applies: set the field of step t before reading the moments of
 * step t (the immersed-boundary order: forces from the positions, then the
 * velocity that moves them). */
void hct_lbm_moments_row(const struct hct_lbm *lb, long j, double *rho,
			 double *ux, double *uy);

/* The velocity of row j alone, the same numbers as hct_lbm_moments_row
 * (bit for bit) but vectorised: the immersed boundary reads it every
 * step. */
void hct_lbm_velocity_row(const struct hct_lbm *lb, long j, double *ux, double *uy);

/* Whole-lattice observables, summed row by row in a fixed order so that
 * they do not depend on the number of threads. */
struct hct_lbm_obs {
	long step;
	double mass;        /* sum of rho over all nodes */
	double dmass;       /* mass - nodes, summed from the deviations */
	double momx, momy;  /* sum of rho u */
	double flux;        /* Q = (1/nx) sum u_x: flow rate per unit depth */
	double umax;        /* max |u| */
	bool finite;        /* every population finite */
};
void hct_lbm_observe(const struct hct_lbm *lb, struct hct_lbm_obs *o);

/* u_x averaged over x, for each of the ny rows. */
void hct_lbm_profile(const struct hct_lbm *lb, double *ux);

/* The memory-bandwidth references, for benchmarks.  The in-place copy is
 * the kernel's access pattern without the collision (9 streams read and 9
 * written in place, a permutation of the populations: the state stays a
 * valid, streamed one, and time advances).  The two-array copy moves the
 * nine populations of each node to a second array and back (allocated on
 * first use, HCT_ENOMEM if it does not fit), and leaves the state
 * meaningless. */
void hct_lbm_copy_inplace_step(struct hct_lbm *lb, long n);
int hct_lbm_copy_step(struct hct_lbm *lb, long n);

#endif
