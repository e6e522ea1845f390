/* segment.h — quantities derived per segment of a solved network
 * (network.h, network_solve.h), in the units the tables print.
 *
 *   v     = Q / (pi D^2/4)         mean velocity, mm/s
 *   tau_w = dP D / (4 L)           wall shear stress of Poiseuille flow,
 *                                  dyn/cm^2 (1 Pa = 10 dyn/cm^2)
 *   D_law = D (92 fL / mcv)^(1/3)  the diameter a law of human blood sees
 *                                  in a vessel of another species: the
 *                                  laws scale with the cell size, which
 *                                  goes as the cube root of its volume
 *
 * Q and dP are in the network's own units (flow_unit m^3/s and
 * pressure_unit Pa per unit), D and L in µm.  Plain functions, no
 * checks: finite input gives finite output for D, L > 0.
 */
#ifndef HCT_SEGMENT_H
#define HCT_SEGMENT_H

#include "net/network.h"

/* The mean cell volume the laws were fitted with (human), fL. */
#define HCT_MCV_HUMAN 92.0

/* (92 / mcv)^(1/3): the law's diameter over the vessel's. */
double hct_segment_mcv_factor(double mcv);

/* Mean velocity of flow q (network units) in segment k, mm/s. */
double hct_segment_velocity(const struct hct_network *net, size_t k, double q);

/* Wall shear stress of pressure drop dp (network units) over segment k,
 * dyn/cm^2. */
double hct_segment_wall_shear(const struct hct_network *net, size_t k, double dp);

#endif
