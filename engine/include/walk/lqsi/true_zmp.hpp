// The ZMP that the true varying-height pendulum produces for a sampled COG path (4-1, with the
// c_z acceleration in the denominator as NOTES.md):
//     p_true,k = c_k - c_ddot_k (c_z,k - p_z,k) / (g + c_z_ddot_k)
// Both accelerations are second central differences of the samples,
//     c_ddot_k = (c_{k+1} - 2 c_k + c_{k-1}) / T^2,
// the first and last sample copying their neighbour (as a_0 = a_1 in the LQSI model). This uses
// only the sampled COG path, so it is the same measurement for every controller (LQSI's ZOH
// path, the preview servo's cart-table path), and it can be recomputed from walk-plan's output.
#pragma once

#include <span>
#include <vector>

#include "walk/lqsi/pendulum_discretisation.hpp"

namespace walk::lqsi {

std::vector<double> trueZmp(std::span<const double> cog_m, std::span<const double> cog_z_m,
                            std::span<const double> ground_z_m, double dt_s,
                            double gravity_mps2 = kGravity_mps2);

}  // namespace walk::lqsi
