// Fig. 3-4 / 3-7: how many IK iterations the F-Jacobian (3-9)/(3-39) and the conventional
// block-diagonal Jacobian (3-1) need on the same walk, with the "acceptable error" rule of
// section 3.3 (a knot already within tolerance is not iterated: min_iterations = 0).
//
// Both forms get the same task targets at every gait sample: the stance-foot orientation (pelvis
// upright, heading GaitSample::yaw_WPelvis_rad), the swing-foot pose and the COG from the gait
// (pattern generator), and the hands where the planned walk (WalkPlanner, (3-39)) put them;
// no momentum row (3-1 has none). They differ only in the Jacobian. Each form is warm-started
// from the walk plan's first sample and then from its own previous solution; a sample that does
// not converge in 200 iterations is counted (200) and the walk goes on from where it stopped.
#pragma once

#include <string>
#include <vector>

#include "walk/gait/gait_generator.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/ik/ik_types.hpp"
#include "walk/model/model.hpp"

namespace walk::gait {

struct IkIterationCount {
  int total = 0;                 // iterations over samples 1..N
  int samples = 0;               // samples solved (N)
  int max_per_sample = 0;
  int max_after_two_steps = 0;   // max per sample from plan step 2 on (Fig. 3-4: after the initial steps)
  std::vector<int> per_sample;   // index k - 1 for sample k
  // Fig. 3-4: iterations per plan step; index 0 is the initial DSP (step -1), index i + 1 is step
  // i (its SSP and the DSP after it), the last entry the final DSP.
  std::vector<int> per_step;
  int failed_samples = 0;        // samples not within tolerance after max_iterations (200; counted at 200)
  bool success = true;           // failed_samples == 0
  std::string message;           // first sample that did not converge (sample, form, IK message)
};

// The hands (frames l_hand, r_hand when the model has them) are tasks when `hands` is true; their
// targets are read from plan.q by forward kinematics. Needs plan.size() == gait.samples.size().
// Throws std::invalid_argument otherwise.
IkIterationCount countIkIterations(const Model& model, const GaitTrajectory& gait, const WalkPlan& plan,
                                   ik::JacobianForm form, double tolerance_m, double leg_length_m, bool hands = true);

}  // namespace walk::gait
