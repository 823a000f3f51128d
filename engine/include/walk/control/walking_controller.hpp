#pragma once
// The closed-loop walking controller (issue 5, Fig. 4-5): once per control cycle it takes the
// joints and the sensors (what hw::RobotInterface::read gave), corrects the LQSI state from the measured
// ZMP, re-plans the horizontal COG in receding horizon over the gait's ZMP reference, stabilises
// (ZMP / COG feedback, landing control), solves the whole-body IK for the corrected targets and
// writes joint targets with feed-forward torques (for hw::RobotInterface::write). It depends on
// hw/ (joint state, sensor readings, joint command, servo gains), the model and the planners, never
// on the simulator (a configure-time check and the ctest control_links_no_bullet hold this).
//
// Contract used by the scenario runner (walk/scenario) and the server (server/): the members
// below keep their meaning; the implementation may add options and accessors.
// No allocation, lock or I/O in update() after start().
//
// One cycle k (gait sample k, period T = control_period_s = the gait's dt); docs/CONTROL.md:
//  1. state estimate (cog_estimator.hpp): forward kinematics of the measured joints with the
//     pelvis orientation of the IMU, translated so the stance sole sits on its planned foothold
//     -> p_WCogEstimated; COG velocity by a filtered difference;
//  2. pattern (PatternGenerator::lqsi): the LQSI state [c, c_dot, p] per axis, advanced by the
//     previous re-plan, is corrected from the measured ZMP (Fig. 4-5),
//        p -= zmp_feedback_gain (p_measured - p_model)     (capped at 25 % of the foot length),
//     and optionally [c, c_dot] += cog_feedback_gain ([c, c_dot]_estimated - [c, c_dot]); then the
//     LQSI re-plans over the next horizon_s of the gait's ZMP reference and c_z
//     (lqsi_controller.hpp) and its state at k+1 is the COG target. PatternGenerator::preview runs
//     Kajita's constant-height cart-table preview servo (z_c = mean c_z - p_z of the gait) with the
//     same corrections (the ZMP one through its acceleration state);
//  3. stabiliser (stabiliser.hpp, after Kajita et al. 2010): desired ZMP = model ZMP + DCM
//     feedback, clamped into the support; foot damping control turns the ankles so the measured
//     COP follows it; foot force difference control shares the load in DSP and raises a swing
//     foot that lands early (landing control);
//  4. whole-body IK (WholeBodyIk, task stack (3-39), warm-started from the previous command,
//     ik_iterations Newton steps per cycle) for the COG target, the planned (corrected) feet and
//     the hands;
//  5. command: q_target = IK posture + ankle corrections, q_dot_target = its difference over T,
//     tau_ff = Newton-Euler of the planned motion at k + 1 (planned_motion.hpp: the walk
//     planner's IK of the gait's samples, solved a window ahead inside update(), a bounded
//     number of samples per cycle; its multibody ZMP moves the reference of step 2),
//     gains kp = effort_max / saturation_error_rad, kd = kp damping_time_s (hw::servoGains).
// A cycle whose IK misses a task by more than 10 mm keeps the IK's best posture (inside the
// joint limits), is counted (ikFailures(), CycleRecord::ik_failed) and described
// (ikFailureText()); only max_ik_failure_cycles such cycles in a row stop the walk (failed()).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/control/stabiliser.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/hw/motor_interface.hpp"
#include "walk/lqsi/pattern_generator.hpp"
#include "walk/model/model.hpp"
#include "walk/hw/sensor_readings.hpp"

namespace walk::ik {
class WholeBodyIk;
struct IkTaskTarget;
}  // namespace walk::ik
namespace walk::lqsi {
class LqsiController;
class PreviewController;
struct PreviewAxisState;
}  // namespace walk::lqsi

namespace walk::control {

// lqsi or preview (the offline baselines tracking and modified are refused by WalkingController).
using lqsi::PatternGenerator;

struct ControllerOptions {
  double control_period_s = 0.005;
  bool zmp_feedback = true;  // LQSI state corrected from the measured ZMP (Fig. 4-5)
  bool stabiliser = true;    // ZMP / COG feedback and landing control on top of the pattern

  // --- pattern generator ---------------------------------------------------------------------
  PatternGenerator pattern = PatternGenerator::lqsi;
  double horizon_s = 1.9;            // LQSI receding horizon (1.6 s preview + 0.3 s settling)
  double zmp_feedback_gain = 0.3;    // p -= gain (measured - model ZMP) per cycle (capped at 25 % foot length)
  double cog_feedback_gain = 0.0;    // fraction of (estimated - model) COG added to [c, c_dot] per cycle
  // Two-stage pattern (Kajita's second preview stage, feed-forward): the ZMP reference the pattern
  // tracks is moved by -gain (p_multibody - p_ref), p_multibody the ZMP of the planned multibody
  // motion (planned_torques.hpp), so the point-mass pattern makes room for the links' angular
  // momentum. 0: off.
  double multibody_zmp_correction_gain = 1.0;

  // --- stabiliser ----------------------------------------------------------------------------
  // DCM feedback (desired ZMP = model + (1 + dcm_gain / w) (DCM_est - DCM_model), capped at
  // max_zmp_offset_m), the desired COP support_margin_m inside the foot, foot damping (ankle rate =
  // (tau_d - tau_m) / (kp_ankle T_d), leak T_r, cap), foot force difference control (dz' =
  // df_err / (K T_f), leak T_rf, cap max_foot_height_correction_m, forces filtered at
  // force_filter_cutoff_hz); stabiliser.hpp. Caps below 0: by robot (resolvedStabiliserParams).
  StabiliserParams stabiliser_params = closedLoopStabiliserParams();
  // Plant gain K of the force difference control, d(f_L - f_R)/dz [N/m]; < 0: the legs' vertical
  // servo stiffness at the gait's first posture (leg_stiffness.hpp), 0: weight / (0.05 leg length).
  double force_difference_stiffness_N_m = -1.0;
  double dcm_filter_cutoff_hz = 15.0;  // first-order filter of the estimated COG velocity

  // --- IK and servo --------------------------------------------------------------------------
  int ik_iterations = 1;             // Newton steps per cycle (min and max; warm-started)
  std::vector<std::string> limb_frames;   // hand tasks (small robot: l_hand, r_hand); default by robot
  bool limb_frames_default = true;   // true: {"l_hand","r_hand"} for the small robot, none else
  bool angular_momentum_task = true;  // the L_z row of (3-39) in the IK (and the feed-forward plan)
  // With angular_momentum_task: the row chosen per walk from its footholds (start()): off for a
  // walk with a step that changes the sole height by at least angular_momentum_off_step_fraction
  // of the leg length (stairs, blocks, ledges: with the row the swing heel lags its target at a
  // tread edge and catches it; docs/CONTROL.md), on elsewhere (flat ground, ramps, turns). A robot
  // profile with angular_momentum_row_on_stairs: false has its own rule: off only over a high riser
  // (0.6 x the step-height limit, gait::hasHighRiser), then with the stairs posture
  // (withoutMomentumRow).
  bool angular_momentum_from_terrain = true;
  double angular_momentum_off_step_fraction = 0.1;
  // Without the L_z row: fingers locked and the posture objective of the offline stairs plans
  // (gait::noMomentumRowPlannerOptions) in the IK and the planned motion. Needs
  // angular_momentum_task = false (WalkingController throws otherwise).
  bool stairs_posture = false;
  double posture_gain = 0.0;         // IK null-space pull towards the first posture (IkOptions::posture_gain)
  bool posture_moves_momentum = false;  // that pull keeps its own L_z (IkOptions::posture_moves_momentum)
  bool feedforward_torque = true;    // Newton-Euler of the planned motion
  // Planned motion (planned_motion.hpp): how far ahead of the cycle it is solved (the multibody
  // ZMP correction covers this much of the LQSI horizon) and how many of its samples update()
  // solves at most per cycle (start() solves the first 3).
  double planned_motion_window_s = 1.0;
  // Start blend: the walk's first commands are the start posture (start()'s q_now), its
  // differences from the gait's first sample (COG, swing sole pose, stance sole in the pelvis -
  // e.g. the held command after an abort against the measured feet) faded out over this long (or
  // until the stance side changes). 0: the first cycle goes straight onto the gait.
  double start_blend_s = 0.3;
  int planned_motion_samples_per_cycle = 8;
  // Landing drift correction: leg odometry (encoders + IMU) of each sole's horizontal offset from
  // its planned foothold, read in every DSP (at odometry_dsp_fraction of it, when the landed foot
  // has settled; the standing foot measured at its toe); the next swing is aimed at its foothold
  // in the world rather than relative to the stance sole, so the millimetres a landed foot ends
  // off its foothold do not add up over the steps (small_stairs: 6.5 mm after six steps up, then
  // the heel caught the top tread's edge at the first step down). The offset is kept up to
  // max_sole_drift_foot_lengths of the foot length (a slip, not a missed step); one swing corrects
  // at most drift_correction_per_step_foot_lengths of it and leaves the rest to the next swings
  // (a foot that slipped 3-4 cm at a step down comes back 1 cm per step: docs/CONTROL.md).
  // -1: by robot (small: on, with the stabiliser; the open-loop pattern comparisons of the height
  // sweep run without any feedback), 0: off, 1: on.
  int landing_drift_correction = -1;
  double odometry_dsp_fraction = 0.6;
  double max_sole_drift_foot_lengths = 0.5;
  double drift_correction_per_step_foot_lengths = 0.1;
  // With the landing drift correction: the soles' yaw offsets from their footholds too (measured
  // with the IMU's orientation at the same DSP sample, capped at max_yaw_drift_rad). The IK's
  // frame puts the stance sole on its foothold with the planned heading; a stance foot that has
  // turned by d really turns everything the IK places by d about it, so a swing aimed relative
  // to it lands d x step length sideways (small_second_sim: the feet turned 0.02-0.04 rad and
  // every step landed a few mm to the side, 20 mm after 20 steps). The IK's targets (swing sole,
  // COG, hands, the stance foot's heading relative to the pelvis) are rotated by -d about the
  // stance sole, so the swing lands on its foothold in the world and the pelvis keeps the planned
  // heading.
  bool landing_yaw_correction = true;
  double max_yaw_drift_rad = 0.1;
  int max_ik_failure_cycles = 40;    // consecutive cycles with a task > 10 mm off that stop the walk
  double saturation_error_rad = 0.1; // kp = effort_max / this (hw::servoGains)
  double damping_time_s = 0.05;      // kd = kp * this
};

// What happened in one control cycle (reports, plots, the server's state topic).
struct CycleRecord {
  double t_s = 0.0;
  gait::SupportPhase phase = gait::SupportPhase::dsp;
  Side stance = Side::Left;
  int step = -1;                                               // as GaitSample::step
  Eigen::Vector3d p_WCogPlanned = Eigen::Vector3d::Zero();     // the gait's COG
  Eigen::Vector3d p_WCogCommanded = Eigen::Vector3d::Zero();   // after feedback (the IK target)
  Eigen::Vector3d p_WCogEstimated = Eigen::Vector3d::Zero();   // from encoders + IMU + stance foot
  Eigen::Vector3d p_WZmpRef = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WZmpModel = Eigen::Vector3d::Zero();       // LQSI model ZMP
  Eigen::Vector3d p_WZmpMeasured = Eigen::Vector3d::Zero();    // from the foot F/T sensors
  bool zmp_measured_valid = false;
  int ik_iterations = 0;
  // Added by the implementation:
  Eigen::Vector3d p_WZmpDesired = Eigen::Vector3d::Zero();     // the stabiliser's ZMP target
  Eigen::Vector2d ankle_correction_rad[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  // (roll, pitch) per foot
  double foot_height_correction_m[2] = {0.0, 0.0};
  bool ik_failed = false;            // the IK missed a task by > 10 mm (the best posture was held)
  double ik_worst_error_m = 0.0;     // largest task position residual of this cycle's IK
  int planned_motion_ahead = 0;      // samples of the planned motion ready beyond k + 1
  // Landing drift correction (ControllerOptions::landing_drift_correction): each sole's odometry
  // offset from its foothold, horizontal [m] and yaw [rad], per side, as used in this cycle.
  Eigen::Vector2d sole_drift_m[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double sole_yaw_drift_rad[2] = {0.0, 0.0};
  Eigen::Vector3d p_WSwingTarget = Eigen::Vector3d::Zero();    // the swing (non-stance) sole's IK target
};

class WalkingController {
 public:
  // Keeps a reference to `model` (the controller's own model: its masses may differ from the
  // simulated robot's). Throws std::invalid_argument for a model without legs or bad options.
  WalkingController(const Model& model, ControllerOptions options = {});
  ~WalkingController();
  WalkingController(const WalkingController&) = delete;
  WalkingController& operator=(const WalkingController&) = delete;

  // Starts a gait from the robot's current joint positions (the gait begins where the robot
  // stands, or continues a running walk at a re-plan). Sizes the per-gait arrays and solves the
  // planned motion's first 3 samples from q_now (clamped into the joint limits); no whole-walk IK.
  // Throws std::invalid_argument when the gait's dt is not the control period, it has fewer than
  // 3 samples or q_now has the wrong size.
  void start(const gait::GaitTrajectory& gait, const Eigen::VectorXd& q_now);
  // One control cycle.
  void update(const hw::JointState& joints, const hw::SensorReadings& sensors, hw::JointCommand& command);

  bool running() const;        // started and not finished / failed
  bool finished() const;       // the gait's last sample has been executed
  bool failed() const;         // the IK or a check stopped the walk; error() says why
  const std::string& error() const;
  const CycleRecord& lastRecord() const;

  // --- added accessors -------------------------------------------------------------------------
  const ControllerOptions& options() const { return options_; }
  const Model& model() const { return model_; }
  int cycle() const { return k_; }
  // The posture of the gait's first sample (the whole-body IK from a crouch, as WalkPlanner):
  // where the robot should stand before start(). Valid after start(), or call initialPosture().
  static Eigen::VectorXd initialPosture(const Model& model, const gait::GaitTrajectory& gait,
                                        const ControllerOptions& options = {});
  // Joint gains written with every command.
  const Eigen::VectorXd& kp() const { return kp_; }
  const Eigen::VectorXd& kd() const { return kd_; }
  // The position-servo stiffness the joints really have [N m/rad], when the motors hold gains of
  // their own instead of the command's kp (drives tuned from their inertia: hw::MotorInterface::
  // ownServoStiffness). The stabiliser's plant gains come from it: the foot damping's ankle
  // stiffness and the force difference control's leg vertical stiffness (leg_stiffness.hpp); with
  // the command's soft kp assumed for drives 3-20x stiffer, the force difference loop's gain per
  // cycle passed 2 and the feet loaded in turn every 5 ms while standing (docs/CAN.md). An empty
  // vector returns to the command's kp. Call before start(); allocates. Throws
  // std::invalid_argument for a wrong size or a leg joint's stiffness <= 0.
  void setServoStiffness(const Eigen::VectorXd& kp_Nm_per_rad);
  const Eigen::VectorXd& servoStiffness() const { return servo_kp_; }
  // The reference of the IK's null-space objective (ControllerOptions::posture_gain) for every
  // later walk, in the controller's IK and in the planned motion: a posture that stays the same
  // from walk to walk (the server's standing posture). Without it each walk takes its own first
  // posture, which is where the last walk ended: walks chained one after the other then leave the
  // redundant joints (waist, neck, the arms' swivel) where the L_z row and the COG rows pushed them,
  // and they wander further with every walk (docs/CAN.md, "Repeated routes"). An empty vector
  // returns to the first posture. Call before start(); allocates. Throws std::invalid_argument for a
  // wrong size or a joint outside its limits.
  void setPostureReference(const Eigen::VectorXd& q_rad);
  const Eigen::VectorXd& postureReference() const { return posture_ref_; }
  // Plant gain of the foot force difference control in use [N/m] (set in start()).
  double forceDifferenceStiffness() const;
  // Cycles of this gait whose IK missed a task by > 10 mm, and the first of them ("" if none).
  int ikFailures() const { return ik_failures_; }
  const char* ikFailureText() const { return ik_failure_text_; }
  // Samples of the planned motion whose IK missed a tolerance (feed-forward only), the first.
  int plannedMotionFailures() const;
  const char* plannedMotionFailureText() const;

 private:
  struct Impl;
  void fail(const char* what);

  const Model& model_;
  ControllerOptions options_;
  Eigen::VectorXd kp_, kd_;
  Eigen::VectorXd servo_kp_;    // the stiffness the stabiliser's plant gains assume (kp_ unless set)
  Eigen::VectorXd posture_ref_;  // the null-space reference of every walk (empty: each walk's first posture)
  Impl* impl_ = nullptr;        // the workspace of the running walk
  Impl* impl_other_ = nullptr;  // with angular_momentum_from_terrain: the one without the L_z row
  Impl* makeImpl(const Model& model, const ControllerOptions& options) const;
  int k_ = 0;
  bool started_ = false, finished_ = false, failed_ = false;
  int ik_failures_ = 0, ik_failures_in_a_row_ = 0;
  char ik_failure_text_[200] = {};
  std::string error_;
  CycleRecord record_;
};

// Whether a walk of `gait` runs with the L_z row (ControllerOptions::angular_momentum_task and
// angular_momentum_from_terrain): what start() and initialPosture() choose.
bool angularMomentumRowFor(const Model& model, const gait::GaitTrajectory& gait, const ControllerOptions& options);

// The whole-body IK options of the planned motion of a walk of `gait` (the L_z row as
// angularMomentumRowFor chooses it, the stairs posture, the profile's hand frames and WLN rule):
// the IK the controller's feed-forward plan solves, for measuring the walk's joint speeds before
// it is walked (scenario::velocityTimedGait).
gait::WalkPlannerOptions plannedMotionOptions(const Model& model, const gait::GaitTrajectory& gait,
                                              const ControllerOptions& options);

// The options of a walk the controller runs without the L_z row: the row off and, where the row is
// chosen per walk (angular_momentum_from_terrain) and the robot profile has its own rule for it
// (terrain_gait: angular_momentum_row_on_stairs: false), the stairs posture on (fingers locked, the
// posture objective), as the scenario defaults give that robot's walks without the row.
ControllerOptions withoutMomentumRow(const Model& model, const ControllerOptions& options);

}  // namespace walk::control
