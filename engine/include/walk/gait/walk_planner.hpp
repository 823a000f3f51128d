// The walk planner: the whole-body IK (walk/ik) run at every sample of a gait trajectory
// (gait_generator.hpp), warm-started from the previous sample, giving the joint trajectory.
//
// Tasks per sample (3-39): stance-foot orientation (the pelvis upright, heading
// GaitSample::yaw_WPelvis_rad), swing-foot pose (the other sole's target; in DSP its fixed
// foothold), the hands (their offset from the COG at the initial posture, turned with the pelvis
// heading), the COG (LQSI x, y and the gait's c_z) and, optionally, the angular momentum about
// z about the stance sole: the orbital term m ((c - p_S) x c_dot)_z of the gait's COG velocity
// (continuous when the stance foot changes) plus the turning heading's spin I_zz psi_dot, the
// controller's target (sample_ik_targets.hpp, which builds the targets for all three users).
// The first sample is solved from crouchGuess() (the zero posture is singular and on the knee
// limit) with the momentum task off. Its posture is the reference of the IK's null-space
// objective (IkOptions::posture_gain, off by default) for every later sample.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/gait/gait_generator.hpp"
#include "walk/ik/ik_types.hpp"
#include "walk/model/model.hpp"

namespace walk::gait {

struct WalkPlannerOptions {
  WalkPlannerOptions() { ik.min_iterations = 1; }
  ik::IkOptions ik;                                   // per sample (RWLN, F-Jacobian, one step at least)
  bool angular_momentum_task = true;                  // the d_AM,Z row of (3-39)
  double angular_momentum_weight = 1.0;
  // Position tasks that follow the COG, e.g. {"l_hand", "r_hand"}. Empty by default: the arms
  // and the waist are what the angular-momentum task moves (Fig. 3-19), and a head point is on
  // the neck axes of the small robot (a torso task that competes with the COG).
  std::vector<std::string> limb_frames;
  int initial_max_iterations = 200;                   // the first sample starts far (crouchGuess)
};

struct WalkPlan {
  double dt_s = 0.005;
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> q;             // joint positions per sample
  std::vector<Side> stance;
  std::vector<Pose> X_WStance;                // the held stance sole per sample
  std::vector<int> iterations;                // IK iterations per sample
  std::vector<double> max_position_error_m;   // worst task position residual per sample
  std::vector<double> max_orientation_error_rad;
  std::vector<double> momentum_error;         // |L_z - target| [kg m^2/s] (0 when the task is off)
  bool success = true;
  std::string message;                        // first failure: sample, time and the IK's message
  std::size_t size() const { return t_s.size(); }
};

// The q indices of the hands' finger joints (names with _thumb_, _index_, _middle_, _ring_,
// _little_), for IkOptions::locked_joints: no walking task needs them.
std::vector<int> fingerJoints(const Model& model);

class WalkPlanner {
 public:
  // Keeps a reference to the model. Throws std::invalid_argument for a model without legs or an
  // unknown limb frame.
  WalkPlanner(const Model& model, WalkPlannerOptions options = {});

  // Runs the IK at every sample. A sample that fails stops the plan: success = false and the
  // message names the sample; the samples before it are kept.
  WalkPlan plan(const GaitTrajectory& gait) const;

  const WalkPlannerOptions& options() const { return options_; }

 private:
  const Model* model_;
  WalkPlannerOptions options_;
};

}  // namespace walk::gait
