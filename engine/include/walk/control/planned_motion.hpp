#pragma once
// The planned motion of a gait, solved ahead of the controller in a sliding window instead of for
// the whole walk in WalkingController::start() (docs/CONTROL.md, "Planned motion window").
//
// The planned motion is the walk planner's whole-body IK (task stack (3-39): stance-foot
// orientation with the pelvis heading, swing-foot pose, hands, COG, L_z) at the gait's samples,
// each warm-started from the previous one; the first from the posture the robot has when the gait
// begins (the controller's q_now), so a gait that continues a running walk (a re-plan) needs no
// solve from a crouch. Per sample it gives (planned_torques.hpp):
//   - the feed-forward torques, Newton-Euler of the planned postures with central differences;
//   - the ZMP of the planned multibody motion, for the second-stage correction of the ZMP
//     reference (ControllerOptions::multibody_zmp_correction_gain).
// The L_z target is the COG's orbital momentum about the stance sole plus the spin of the turning
// pelvis heading, m (d x v_cog)_z + I_zz psi_dot (as the controller's own IK).
//
// advance() solves at most a given number of samples per call (bounded work per control cycle)
// and allocates nothing; begin() sizes the per-gait arrays and solves sample 0. A sample whose IK
// does not reach its tolerances keeps the IK's best posture (inside the joint limits by
// construction), is counted, and the first such sample is described in failureText(): the
// planned motion only shapes the feed-forward, it never stops the walk.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "walk/control/planned_torques.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/sample_ik_targets.hpp"
#include "walk/ik/ik_types.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/model/model.hpp"

namespace walk::ik {
class WholeBodyIk;
}

namespace walk::control {

struct PlannedMotionOptions {
  int window_samples = 200;        // torques and multibody ZMP kept this many samples ahead (>= 4)
  int first_max_iterations = 50;   // IK iterations of sample 0 (from the robot's posture)
  int max_iterations = 8;          // per later sample (warm-started)
};

class PlannedMotion {
 public:
  // tasks: the biped task set (makeBipedTaskSet: stance orientation, swing pose, n_limbs limbs,
  // COG, and the L_z row when lz_task >= 0). Keeps references to model and limits.
  PlannedMotion(const Model& model, const gait::GaitLimits& limits, const TaskSet& tasks, const ik::IkOptions& ik,
                int n_limbs, int lz_task, PlannedMotionOptions options = {});
  ~PlannedMotion();
  PlannedMotion(const PlannedMotion&) = delete;
  PlannedMotion& operator=(const PlannedMotion&) = delete;

  // Begins `gait` (kept by reference: it must outlive the use) from posture q_start (clamped into
  // the joint limits); limb_offset_P: each limb's offset from the COG in the pelvis-heading frame.
  // Sizes the per-gait arrays (allocates) and solves sample 0. q_posture: the reference of the IK's
  // null-space objective (IkOptions::posture_gain) for the later samples; nullptr: the solved
  // sample 0.
  void begin(const gait::GaitTrajectory& gait, const Eigen::VectorXd& q_start,
             const std::vector<Eigen::Vector3d>& limb_offset_P, const Eigen::VectorXd* q_posture = nullptr);
  // The null-space posture objective of the later walks (begin()): IkOptions::posture_gain and
  // posture_moves_momentum of its IK. Call between walks.
  void setPosturePull(double posture_gain, bool moves_momentum);
  // Solves further samples (at most max_new IK solves) until the torques of sample `through` are
  // ready. The ring holds window_samples samples: the caller keeps `through` less than
  // window_samples ahead of the oldest sample it still reads. Returns the number of IK solves.
  // No allocation.
  int advance(int through, int max_new);

  int readyThrough() const { return ready_; }  // last sample with torques and ZMP (-1: none)
  int samples() const { return n_; }
  // Valid for k in (readyThrough() - window_samples, readyThrough()].
  Eigen::Ref<const Eigen::VectorXd> torque(int k) const;
  const Eigen::Vector3d& multibodyZmp(int k) const { return p_mb_[static_cast<std::size_t>(k)]; }
  // The null-space reference of this gait (begin()'s q_posture, else the solved sample 0).
  const Eigen::VectorXd& firstPosture() const { return q_first_; }
  int failures() const { return failures_; }      // samples whose IK missed a tolerance
  const char* failureText() const { return failure_text_; }  // the first of them ("" if none)
  double worstPositionError_m() const { return worst_m_; }

 private:
  void solveSample(int j);
  void computeTorque(int j);
  int column(int j) const { return j % ring_; }

  const Model& model_;
  const gait::GaitLimits& limits_;
  PlannedMotionOptions options_;
  int n_limbs_;
  gait::GaitTaskLayout layout_;  // rows of the task stack (sample_ik_targets.hpp)
  ik::IkOptions ik_options_, first_options_;
  std::unique_ptr<ik::WholeBodyIk> ik_;
  std::vector<ik::IkTaskTarget> targets_;
  std::vector<Eigen::Vector3d> limb_offset_P_;
  PlannedTorqueWorkspace ws_;
  const gait::GaitTrajectory* gait_ = nullptr;
  int n_ = 0, ring_ = 0, solved_ = -1, ready_ = -1;
  Eigen::MatrixXd q_ring_, tau_ring_;  // nq x ring_, sample j in column j % ring_
  Eigen::VectorXd q_, q_prev_, q_first_, qd_, qdd_;
  std::vector<Eigen::Vector3d> p_mb_;  // per gait sample
  int failures_ = 0;
  double worst_m_ = 0.0;
  char failure_text_[256] = {};
};

}  // namespace walk::control
