/* analytic.h — closed-form channel flows the solver is checked against.
 *
 * Plane channel of width W (walls at y = 0 and y = W), kinematic viscosity
 * nu, driven by a uniform body force g per unit mass (lattice units, or
 * any consistent set).
 *   steady Poiseuille   u(y) = g y (W - y) / (2 nu),
 *                        U_max = g W^2 / (8 nu),  Q_0 = g W^3 / (12 nu);
 *   impulsive start from rest at t = 0 (Fourier sine series, n odd),
 *     u(y,t) = u(y) - sum 4 g W^2 / (nu pi^3 n^3) sin(n pi y / W) e^{-n^2 pi^2 nu t / W^2},
 *     Q(t)   = Q_0  - sum 8 g W^3 / (nu pi^4 n^4) e^{-n^2 pi^2 nu t / W^2}.
 * On the lattice the flux is the midpoint sum over the W node rows at
 * y = j + 1/2; for the steady parabola it is exactly Q_0 (1 + 1/(2 W^2)),
 * and hct_lbm_startup_flux_nodes() is that sum of the start-up profile.
 * The start-up functions switch to the image-series (erfc) form of the
 * same solution at short times, whichever needs fewer terms, and sum the
 * node rows in closed form: a node costs O(1) terms and the node sum
 * O(sqrt(W)) at most, at every t.  Against the plain sine series summed
 * per node (each node to the first term below 1e-17) they agree to 1e-13
 * of U_max at a node and 1e-14 of Q_0 for the node sum, from t -> 0 to
 * the steady state, for W up to 4096 (the plain series itself loses about
 * W eps U_max to cancellation at short times).  *terms, when not NULL, is
 * increased by the number of series terms evaluated.
 * Reference: Batchelor, An Introduction to Fluid Dynamics (1967), sec. 4.3.
 */
#ifndef HCT_LBM_ANALYTIC_H
#define HCT_LBM_ANALYTIC_H

double hct_lbm_poiseuille_u(double g, double nu, double W, double y);
double hct_lbm_poiseuille_umax(double g, double nu, double W);
double hct_lbm_poiseuille_flux(double g, double nu, double W);
double hct_lbm_startup_u(double g, double nu, double W, double y, double t, long *terms);
double hct_lbm_startup_flux(double g, double nu, double W, double t);
double hct_lbm_startup_flux_nodes(double g, double nu, long W, double t, long *terms);

#endif
