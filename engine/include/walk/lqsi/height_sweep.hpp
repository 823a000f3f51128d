// Tracking under COG-height change with a point-mass pendulum (the experiment of Fig. 4-25,
// section 4.5.3): straight-walking ZMP reference on flat ground, c_z = 0.2 + 0.03 sin(w t)
// (4-59, in m), w chosen so that the maximum c_z acceleration 0.03 w^2 takes the given value.
// LQSI and the preview servo plan the COG; the error is the mean |true ZMP - reference|
// (offline_planner, true_zmp).
#pragma once

#include "walk/lqsi/offline_planner.hpp"
#include "walk/lqsi/straight_walk_reference.hpp"

namespace walk::lqsi {

struct HeightSweepCase {
  double max_cog_z_accel_mps2 = 0.0;
  double mean_height_m = 0.2;
  double amplitude_m = 0.03;
  double dt_s = 0.005;
  Hold hold = Hold::zero_order;
  StraightWalk walk;
};

struct HeightSweepResult {
  double omega_rad_s = 0.0;
  double lqsi_mean_error_m = 0.0;
  double preview_mean_error_m = 0.0;
};

// The sampled reference of a case (ZMP on the ground, c_z(t) as above).
ReferenceSamples heightSweepReference(const HeightSweepCase& c);

HeightSweepResult runHeightSweepCase(const HeightSweepCase& c);

}  // namespace walk::lqsi
