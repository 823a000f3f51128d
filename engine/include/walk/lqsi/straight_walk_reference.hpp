// A straight-walking ZMP reference on flat ground (the test input of section 4.5.3): stand
// between the feet, then alternate single-support holds under each foot (right first) joined by
// double-support moves (9th-degree polynomials), end standing between the last two feet.
#pragma once

#include "walk/lqsi/zmp_reference.hpp"

namespace walk::lqsi {

struct StraightWalk {
  int steps = 10;                // single-support phases
  double step_length_m = 0.05;   // forward advance of each step
  double step_width_m = 0.08;    // lateral distance between the feet centres
  double ssp_s = 0.6;            // ZMP held under the stance foot
  double dsp_s = 0.2;            // ZMP moving between feet
  double initial_s = 1.0;        // standing before the first step
  double final_s = 2.5;          // standing after the last step (covers the preview horizon)
  double ground_z_m = 0.0;
};

ZmpReference straightWalkZmp(const StraightWalk& walk);

}  // namespace walk::lqsi
