#include "walk/control/walking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "walk/control/cog_estimator.hpp"
#include "walk/control/leg_stiffness.hpp"
#include "walk/control/planned_motion.hpp"
#include "walk/control/stabiliser.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/sample_ik_targets.hpp"
#include "walk/gait/terrain_gait_options.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/lqsi/zmp_reference.hpp"
#include "walk/lqsi/preview_control.hpp"
#include "walk/hw/servo_gains.hpp"

namespace walk::control {

namespace {

std::vector<std::string> limbFramesFor(const Model& model, const ControllerOptions& o) {
  if (!o.limb_frames_default) return o.limb_frames;
  // The robot profile's hand frames (the small robot's walk keeps its true ZMP inside only with the
  // hands following the COG, docs/IK.md; meshes/small/small.profile.yaml).
  return model.profile.hand_frames;
}

gait::WalkPlannerOptions plannerOptionsFor(const Model& model, const ControllerOptions& o) {
  gait::WalkPlannerOptions p;
  p.limb_frames = limbFramesFor(model, o);
  // Chan & Dubey's switch of the WLN weights only where the robot profile asks for it: the adult's
  // walk needs the weights without it (docs/IK.md); the small robot's plans are solved with it.
  if (!model.profile.wln_direction_rule) p.ik.wln_direction_rule = false;
  // The plan is only the feed-forward torques: a sample whose momentum row stays off its target
  // by a little (small_turn_90 at 1.765 s: 0.005 kg m^2/s) is good enough.
  p.ik.momentum_tolerance = 2e-2;  // the L_z row's tolerance in the planned motion
  p.ik.posture_gain = o.posture_gain;
  p.ik.posture_moves_momentum = o.posture_moves_momentum;
  p.angular_momentum_task = o.angular_momentum_task;
  // Fingers locked and the posture objective, as the stairs are planned offline.
  if (o.stairs_posture) {
    if (o.angular_momentum_task)
      throw std::invalid_argument("ControllerOptions: stairs_posture needs angular_momentum_task = false (it plans without the L_z row)");
    p = gait::noMomentumRowPlannerOptions(model, p);
  }
  return p;
}

Eigen::Matrix3d yawRotation(double yaw_rad) { return axisAngle(Eigen::Vector3d::UnitZ(), yaw_rad); }

// Heading of a frame: the yaw of its x axis projected on the ground (tilted soles included).
double headingOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

struct WalkingController::Impl {
  Impl(const Model& model, const ControllerOptions& o)
      : limits(gait::gaitLimitsFromModel(model)),
        planner_options(plannerOptionsFor(model, o)),
        stack(gait::makeGaitTasks(model, planner_options.limb_frames, planner_options.angular_momentum_task,
                                  planner_options.angular_momentum_weight)),
        estimator(model, o.control_period_s, o.dcm_filter_cutoff_hz),
        kin_scratch(model) {
    ik::IkOptions io = planner_options.ik;
    io.min_iterations = o.ik_iterations;
    io.max_iterations = o.ik_iterations + 4;
    io.position_tolerance_m = 1e-3;
    io.orientation_tolerance_rad = 5e-3;
    io.momentum_tolerance = 5e-2;
    ik = std::make_unique<ik::WholeBodyIk>(model, stack.tasks, io);
    targets.resize(stack.tasks.tasks.size());
    limb_offset_P.assign(stack.layout.n_limbs, Eigen::Vector3d::Zero());
    // The planned motion: the planner's IK options on the same task set (L_z with the heading's spin).
    window = std::max(2, static_cast<int>(std::lround(o.planned_motion_window_s / o.control_period_s)));
    PlannedMotionOptions pm;
    pm.window_samples = window + 2;
    planned = std::make_unique<PlannedMotion>(model, limits, stack.tasks, planner_options.ik, stack.layout.n_limbs,
                                              stack.layout.lz_task, pm);
    horizon = std::max(2, static_cast<int>(std::lround(o.horizon_s / o.control_period_s)));
    lqsi::LqsiParams lp;
    lp.dt_s = o.control_period_s;
    lqsi = std::make_unique<lqsi::LqsiController>(lp, horizon);
    tau_hold = Eigen::VectorXd::Zero(model.nq());
  }

  gait::GaitLimits limits;
  gait::WalkPlannerOptions planner_options;
  gait::GaitTasks stack;  // the planner's task stack (3-39) and where its rows are
  std::unique_ptr<ik::WholeBodyIk> ik;
  std::vector<ik::IkTaskTarget> targets;
  std::vector<Eigen::Vector3d> limb_offset_P;
  // Start blend: the posture the walk starts from (q_now) against the gait's first sample, whose
  // targets come from the planned footholds and COG (after an abort: the feet where they were
  // measured, the held command still carrying the previous walk's landing corrections and servo
  // deflection). The differences at q_now, faded out over the first blend_samples samples (9th
  // degree smooth step), so the first command is q_now and not a one-cycle jump onto the gait.
  Eigen::Vector3d start_dp_WCog = Eigen::Vector3d::Zero();    // COG
  Eigen::Vector3d start_dp_WSwing = Eigen::Vector3d::Zero();  // swing sole position
  Eigen::Vector3d start_rot_WSwing = Eigen::Vector3d::Zero(); // swing sole R_q0 R_planned^T (rotation vector)
  Eigen::Vector3d start_rot_RF = Eigen::Vector3d::Zero();     // stance sole in the pelvis, R_q0 R_planned^T
  Side start_stance = Side::Left;
  int blend_samples = 0;
  // 1 at the start, 0 from blend_samples on (and once the stance side changes).
  double startWeight(int j) const {
    if (j >= blend_samples) return 0.0;
    return 1.0 - lqsi::smoothStep9(static_cast<double>(j) / blend_samples);
  }
  CogEstimator estimator;
  std::unique_ptr<Stabiliser> stabiliser;

  gait::GaitTrajectory gait;
  std::unique_ptr<PlannedMotion> planned;
  int window = 0;           // planned motion solved this many samples beyond k + 1
  int corrected = -1;       // last sample whose reference carries the multibody correction
  double correction_gain = 0.0;
  double max_correction_m = 0.0;  // cap of the multibody ZMP correction (advancePlan)
  Eigen::VectorXd tau_hold;  // feed-forward of the last command (held after the end)
  // Solves the planned motion through `through` (at most max_new samples) and moves the new
  // samples' ZMP reference by the multibody correction. No allocation.
  void advancePlan(int through, int max_new) {
    planned->advance(through, max_new);
    for (int j = corrected + 1; j <= planned->readyThrough(); ++j) {
      // Second stage: p_ref - gain (p_multibody - p_ref).
      const gait::GaitSample& s = gait.samples[static_cast<std::size_t>(j)];
      Eigen::Vector3d d = correction_gain * (planned->multibodyZmp(j) - s.p_WZmpRef);
      // The correction makes room for the links' angular momentum, a few centimetres; a planned
      // sample whose IK jumped (a leg at its reach over a step's edge) has a multibody ZMP metres
      // off, which the pattern would follow (model ZMP spikes of +-4 m at a 4 cm step down).
      // Capped at max_correction_m (twice the foot length: at the foot length the open-loop
      // preview pattern of the height sweep no longer fell where the test pins it).
      const double dn = d.head<2>().norm();
      if (dn > max_correction_m) d.head<2>() *= max_correction_m / dn;
      rx[static_cast<std::size_t>(j)] = s.p_WZmpRef.x() - d.x();
      ry[static_cast<std::size_t>(j)] = s.p_WZmpRef.y() - d.y();
    }
    corrected = std::max(corrected, planned->readyThrough());
  }
  // Reference arrays padded with their last value beyond the walk (the horizon reads past the end).
  std::vector<double> rx, ry, cz, pz;
  int horizon = 0;
  std::unique_ptr<lqsi::LqsiController> lqsi;
  std::unique_ptr<lqsi::PreviewController> preview;
  lqsi::PreviewAxisState pv_x, pv_y;
  Eigen::Vector3d sx = Eigen::Vector3d::Zero(), sy = Eigen::Vector3d::Zero();  // LQSI [c, c_dot, p]
  Eigen::VectorXd q_ik, q_ik_prev;
  Eigen::VectorXd q_posture;                        // null-space reference (the first planned posture)
  Eigen::Vector3d p_model_k = Eigen::Vector3d::Zero();   // the pattern's ZMP at the current sample
  double max_zmp_offset_m = 0.0;                     // cap of the ZMP error fed back
  std::array<int, 2> ankle_pitch_q{}, ankle_roll_q{};
  KinematicsData kin_scratch;
  // Landing drift correction (ControllerOptions::landing_drift_correction): leg odometry of each
  // sole's horizontal offset from its planned foothold.
  bool drift_correction = false;
  std::array<Eigen::Vector2d, 2> drift_xy{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<double, 2> drift_yaw{0.0, 0.0};  // each sole's heading offset (IMU-based kinematics)
  bool yaw_correction = false;
  double max_yaw_drift_rad = 0.0;
  double max_drift_m = 0.0;         // ControllerOptions::max_sole_drift_foot_lengths x the foot length
  double step_correction_m = 0.0;   // ControllerOptions::drift_correction_per_step_foot_lengths x it
  std::vector<double> swing_progress;  // 0 at lift-off .. 1 at touch-down (SSP samples), 1 else
  std::vector<char> odometry_sample;   // 1: the DSP sample where the odometry reads the feet
  // Leg odometry in a DSP: the sole `moved` (the one that landed) relative to the toe of the sole
  // `fixed` (the point it rolls about when its heel lifts), measured (encoders + IMU, estimator
  // kinematics of this cycle) against the plan's; fixed's offset plus that error is moved's.
  void updateDrift(const Model& model, Side fixed, Side moved, const gait::GaitSample& s) {
    const KinematicsData& k = estimator.kinematics();
    const Eigen::Vector3d toe_F(limits.foot_max_S.x(), 0.0, 0.0);
    const Pose& X_WFixed = k.X_WF[model.legs[index(fixed)].sole_frame];
    const Eigen::Vector2d rel_measured =
        (k.X_WF[model.legs[index(moved)].sole_frame].p - (X_WFixed.p + X_WFixed.R * toe_F)).head<2>();
    const Pose& X_WFixedPlanned = s.sole(fixed);
    const Eigen::Vector2d rel_planned = (s.sole(moved).p - (X_WFixedPlanned.p + X_WFixedPlanned.R * toe_F)).head<2>();
    // Headings: absolute from the IMU's orientation (no odometry chain needed), both soles.
    if (yaw_correction) {
      for (const Side side : {fixed, moved}) {
        const int i = index(side);
        const double d = std::remainder(headingOf(k.X_WF[model.legs[i].sole_frame].R) - headingOf(s.sole(side).R), 2.0 * M_PI);
        drift_yaw[i] = std::clamp(d, -max_yaw_drift_rad, max_yaw_drift_rad);
      }
    }
    // fixed's toe is off its planned place by drift(fixed) plus, when that foot has turned by
    // drift_yaw(fixed) about its sole origin, (Rz(drift_yaw) - I) R toe (the heel lift turns the
    // foot about the toe and does not move it).
    Eigen::Vector2d toe_offset = drift_xy[index(fixed)];
    if (yaw_correction)
      toe_offset += ((yawRotation(drift_yaw[index(fixed)]) - Eigen::Matrix3d::Identity()) * (X_WFixedPlanned.R * toe_F)).head<2>();
    drift_xy[index(moved)] = toe_offset + (rel_measured - rel_planned);
    // A slip, not a missed step: capped at max_drift_m. The whole offset is kept (one swing
    // corrects only step_correction_m of it, stepCorrection): capping the offset itself lost the
    // rest for good, and a foot that had slipped 3-4 cm stayed there for the rest of the walk.
    const double norm = drift_xy[index(moved)].norm();
    if (norm > max_drift_m) drift_xy[index(moved)] *= max_drift_m / norm;
  }
  // The part of a sole's offset `d` that one swing corrects (at most step_correction_m).
  Eigen::Vector2d stepCorrection(const Eigen::Vector2d& d) const {
    const double norm = d.norm();
    return norm > step_correction_m ? Eigen::Vector2d(d * (step_correction_m / norm)) : d;
  }
};

WalkingController::WalkingController(const Model& model, ControllerOptions options)
    : model_(model), options_(std::move(options)) {
  if (!model.hasLegs()) throw std::invalid_argument("WalkingController: robot '" + model.name + "' has no legs");
  if (!(options_.control_period_s > 0.0))
    throw std::invalid_argument("WalkingController: control_period_s must be positive, got " +
                                std::to_string(options_.control_period_s));
  if (options_.ik_iterations < 1)
    throw std::invalid_argument("WalkingController: ik_iterations must be at least 1, got " +
                                std::to_string(options_.ik_iterations));
  if (!(options_.horizon_s > 0.0)) throw std::invalid_argument("WalkingController: horizon_s must be positive");
  if (options_.pattern != PatternGenerator::lqsi && options_.pattern != PatternGenerator::preview)
    throw std::invalid_argument(std::string("WalkingController: pattern '") + lqsi::patternGeneratorName(options_.pattern) +
                                "' is an offline baseline; the closed loop runs lqsi or preview");
  hw::GainParams gp;
  gp.saturation_error_rad = options_.saturation_error_rad;
  gp.damping_time_s = options_.damping_time_s;
  const hw::JointGains g = hw::servoGains(model, gp);
  kp_ = g.kp;
  kd_ = g.kd;
  servo_kp_ = kp_;
  impl_ = makeImpl(model, options_);
  // The L_z row chosen per walk (ControllerOptions::angular_momentum_from_terrain): a second
  // workspace without it, built here so start() only swaps (no allocation in the control loop).
  if (options_.angular_momentum_from_terrain && options_.angular_momentum_task) {
    impl_other_ = makeImpl(model, withoutMomentumRow(model, options_));
  }
}

WalkingController::Impl* WalkingController::makeImpl(const Model& model, const ControllerOptions& options) const {
  Impl* impl = new Impl(model, options);
  for (int s = 0; s < 2; ++s) {
    impl->ankle_pitch_q[s] = Model::qIndex(model.legs[s].body[static_cast<int>(LegJoint::AnklePitch)]);
    impl->ankle_roll_q[s] = Model::qIndex(model.legs[s].body[static_cast<int>(LegJoint::AnkleRoll)]);
  }
  const StabiliserParams sp = resolvedStabiliserParams(options.stabiliser_params, impl->limits);
  impl->stabiliser = std::make_unique<Stabiliser>(
      impl->limits, sp, options.control_period_s, model.total_mass_kg * 9.81, impl->limits.leg_length_m,
      servo_kp_(impl->ankle_pitch_q[0]), servo_kp_(impl->ankle_roll_q[0]));
  return impl;
}

void WalkingController::setServoStiffness(const Eigen::VectorXd& kp_Nm_per_rad) {
  if (kp_Nm_per_rad.size() != 0 && kp_Nm_per_rad.size() != model_.nq())
    throw std::invalid_argument("WalkingController::setServoStiffness: " + std::to_string(kp_Nm_per_rad.size()) + " entries, robot '" +
                                model_.name + "' has " + std::to_string(model_.nq()) + " joints");
  const Eigen::VectorXd kp = kp_Nm_per_rad.size() == 0 ? kp_ : kp_Nm_per_rad;
  for (const Leg& leg : model_.legs)
    for (int b : leg.body)
      if (!(kp(Model::qIndex(b)) > 0.0) || !std::isfinite(kp(Model::qIndex(b))))
        throw std::invalid_argument("WalkingController::setServoStiffness: leg joint '" + model_.bodies[b].joint_name + "' has stiffness " +
                                    std::to_string(kp(Model::qIndex(b))) + " N m/rad, must be positive");
  servo_kp_ = kp;
  for (Impl* impl : {impl_, impl_other_})
    if (impl) impl->stabiliser->setAnkleStiffness(servo_kp_(impl->ankle_pitch_q[0]), servo_kp_(impl->ankle_roll_q[0]));
}

void WalkingController::setPostureReference(const Eigen::VectorXd& q_rad) {
  if (q_rad.size() != 0 && q_rad.size() != model_.nq())
    throw std::invalid_argument("WalkingController::setPostureReference: " + std::to_string(q_rad.size()) + " entries, robot '" +
                                model_.name + "' has " + std::to_string(model_.nq()) + " joints");
  for (int i = 0; i < q_rad.size(); ++i) {
    const int b = Model::bodyOfQ(i);
    const JointLimits& lim = model_.bodies[b].limits;
    if (!std::isfinite(q_rad(i)) || q_rad(i) < lim.q_min_rad || q_rad(i) > lim.q_max_rad)
      throw std::invalid_argument("WalkingController::setPostureReference: joint '" + model_.bodies[b].joint_name + "' at " +
                                  std::to_string(q_rad(i)) + " rad, outside its limits [" + std::to_string(lim.q_min_rad) + ", " +
                                  std::to_string(lim.q_max_rad) + "]");
  }
  posture_ref_ = q_rad;
}

// A high riser: a step changing height by more than this x the step-height limit (the default of
// gait::hasHighRiser, which the scenario's walk uses).
constexpr double kHighRiserStepFraction = 0.6;

bool angularMomentumRowFor(const Model& model, const gait::GaitTrajectory& gait, const ControllerOptions& options) {
  if (!options.angular_momentum_task) return false;
  if (!options.angular_momentum_from_terrain || !model.hasLegs()) return true;
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(model);
  const double step_m = gait::largestStepHeightChange_m(gait.footholds);
  // A robot profile with its own rule (terrain_gait: angular_momentum_row_on_stairs: false): the
  // row off over high risers only, as the scenario's walk chooses it (gait::hasHighRiser). The
  // adult keeps the row at its 10 cm step up (adult_first_sim fell without it).
  if (!model.profile.angular_momentum_row_on_stairs) return !(step_m > kHighRiserStepFraction * limits.max_step_up_m);
  return step_m < options.angular_momentum_off_step_fraction * limits.leg_length_m;
}

gait::WalkPlannerOptions plannedMotionOptions(const Model& model, const gait::GaitTrajectory& gait,
                                              const ControllerOptions& options) {
  return plannerOptionsFor(model, angularMomentumRowFor(model, gait, options) ? options : withoutMomentumRow(model, options));
}

ControllerOptions withoutMomentumRow(const Model& model, const ControllerOptions& options) {
  ControllerOptions o = options;
  o.angular_momentum_task = false;
  // Where the robot profile has its own rule for the row, a walk without it runs with the stairs
  // posture too, as the scenario defaults choose it for that profile (scenarioControllerOptions).
  if (options.angular_momentum_task && options.angular_momentum_from_terrain && !model.profile.angular_momentum_row_on_stairs)
    o.stairs_posture = true;
  return o;
}

WalkingController::~WalkingController() {
  delete impl_;
  delete impl_other_;
}

Eigen::VectorXd WalkingController::initialPosture(const Model& model, const gait::GaitTrajectory& gait,
                                                  const ControllerOptions& options) {
  if (gait.samples.empty()) throw std::invalid_argument("WalkingController::initialPosture: the gait has no samples");
  gait::GaitTrajectory first;
  first.dt_s = gait.dt_s;
  first.samples.assign(gait.samples.begin(), gait.samples.begin() + 1);
  const gait::WalkPlan plan = gait::WalkPlanner(model, plannedMotionOptions(model, gait, options)).plan(first);
  if (!plan.success) throw std::invalid_argument("WalkingController::initialPosture: " + plan.message);
  return plan.q.front();
}

void WalkingController::start(const gait::GaitTrajectory& gait, const Eigen::VectorXd& q_now) {
  // The workspace with or without the L_z row, as this walk's terrain asks (angularMomentumRowFor).
  if (impl_other_ && impl_other_->planner_options.angular_momentum_task == angularMomentumRowFor(model_, gait, options_))
    std::swap(impl_, impl_other_);
  Impl& m = *impl_;
  if (std::abs(gait.dt_s - options_.control_period_s) > 1e-9)
    throw std::invalid_argument("WalkingController::start: the gait's dt " + std::to_string(gait.dt_s) +
                                " s differs from the control period " + std::to_string(options_.control_period_s) + " s");
  if (gait.samples.size() < 3)
    throw std::invalid_argument("WalkingController::start: the gait has " + std::to_string(gait.samples.size()) +
                                " samples, need at least 3");
  if (q_now.size() != model_.nq())
    throw std::invalid_argument("WalkingController::start: q_now has " + std::to_string(q_now.size()) +
                                " entries, robot '" + model_.name + "' has " + std::to_string(model_.nq()) + " joints");
  m.gait = gait;
  // The robot's posture, inside the joint limits (a command with ankle corrections may sit on one).
  Eigen::VectorXd q0 = q_now;
  for (int i = 0; i < model_.nq(); ++i) {
    const JointLimits& lim = model_.bodies[Model::bodyOfQ(i)].limits;
    q0(i) = std::clamp(q0(i), lim.q_min_rad, lim.q_max_rad);
  }
  if (options_.force_difference_stiffness_N_m > 0.0) m.stabiliser->setForceStiffness(options_.force_difference_stiffness_N_m);
  else if (options_.force_difference_stiffness_N_m < 0.0)
    m.stabiliser->setForceStiffness(0.5 * (legVerticalStiffness(model_, q0, servo_kp_, Side::Left) +
                                           legVerticalStiffness(model_, q0, servo_kp_, Side::Right)));
  {
    // The limbs' offsets from the COG (pelvis-heading frame) at the start posture.
    KinematicsData& kin = m.kin_scratch;
    forwardKinematicsFixedFoot(model_, q0, gait.samples[0].stance, gait.samples[0].sole(gait.samples[0].stance), kin);
    const Eigen::Matrix3d R_WP = yawRotation(gait.samples[0].yaw_WPelvis_rad);
    for (int l = 0; l < m.stack.layout.n_limbs; ++l) {
      const Task& t = m.stack.tasks.tasks[2 + l];
      const Eigen::Vector3d p = t.frame >= 0 ? kin.X_WF[t.frame].p : kin.X_WB[t.body].p;
      m.limb_offset_P[l] = R_WP.transpose() * (p - kin.p_WCog);
    }
    // The start blend: the first sample's targets as q0 meets them (same kinematics).
    const gait::GaitSample& g0 = gait.samples[0];
    const Side st = g0.stance, sw = otherSide(st);
    const Pose& X_WSwing = kin.X_WF[model_.legs[index(sw)].sole_frame];
    m.start_stance = st;
    m.start_dp_WCog = kin.p_WCog - g0.p_WCog;
    m.start_dp_WSwing = X_WSwing.p - g0.sole(sw).p;
    const Eigen::AngleAxisd a_sw(X_WSwing.R * g0.sole(sw).R.transpose());
    m.start_rot_WSwing = a_sw.angle() * a_sw.axis();
    const Eigen::Matrix3d R_RF_q0 = kin.X_WB[0].R.transpose() * g0.sole(st).R;
    const Eigen::AngleAxisd a_st(R_RF_q0 * (R_WP.transpose() * g0.sole(st).R).transpose());
    m.start_rot_RF = a_st.angle() * a_st.axis();
    // Over start_blend_s, ending early where the stance side changes (the IK's fixed foot).
    const int n_samples = static_cast<int>(gait.samples.size());
    const int max_blend = std::max(1, static_cast<int>(std::lround(options_.start_blend_s / options_.control_period_s)));
    int b = 1;
    while (b < max_blend && b < n_samples - 1 && gait.samples[static_cast<std::size_t>(b)].stance == st) ++b;
    m.blend_samples = options_.start_blend_s > 0.0 ? b : 0;
  }
  // Reference arrays, padded by the horizon (the multibody correction is added as the planned
  // motion is solved, advancePlan()).
  const int n = static_cast<int>(gait.samples.size());
  if (options_.pattern == PatternGenerator::preview) {
    lqsi::PreviewParams pp;
    pp.dt_s = gait.dt_s;
    double mean_h = 0.0;
    for (const gait::GaitSample& s : gait.samples) mean_h += s.p_WCog.z() - s.p_WZmpRef.z();
    pp.cog_height_m = mean_h / n;
    m.preview = std::make_unique<lqsi::PreviewController>(pp);
  }
  const int pad = std::max(m.horizon, m.preview ? m.preview->previewSamples() : 0) + 2;
  m.rx.resize(n + pad);
  m.ry.resize(n + pad);
  m.cz.resize(n + pad);
  m.pz.resize(n + pad);
  for (int k = 0; k < n + pad; ++k) {
    const gait::GaitSample& s = m.gait.samples[std::min(k, n - 1)];
    m.rx[k] = s.p_WZmpRef.x();
    m.ry[k] = s.p_WZmpRef.y();
    m.cz[k] = s.p_WCog.z();
    m.pz[k] = s.p_WZmpRef.z();
  }
  // Swing progress of every SSP sample, and the odometry sample of every DSP between two steps.
  m.drift_correction = options_.landing_drift_correction < 0 ? model_.profile.landing_drift_correction && options_.stabiliser
                                                           : options_.landing_drift_correction > 0;
  m.swing_progress.assign(static_cast<std::size_t>(n), 1.0);
  m.odometry_sample.assign(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < n;) {
    const gait::GaitSample& sk = m.gait.samples[static_cast<std::size_t>(k)];
    int last = k;
    while (last + 1 < n && m.gait.samples[static_cast<std::size_t>(last + 1)].phase == sk.phase &&
           m.gait.samples[static_cast<std::size_t>(last + 1)].step == sk.step)
      ++last;
    if (sk.phase == gait::SupportPhase::dsp && k > 0 && last + 1 < n) {
      const int j = k + static_cast<int>(std::lround(std::clamp(options_.odometry_dsp_fraction, 0.0, 1.0) * (last - k)));
      m.odometry_sample[static_cast<std::size_t>(j)] = 1;
    }
    if (sk.phase == gait::SupportPhase::ssp)
      for (int j = k; j <= last; ++j)
        m.swing_progress[static_cast<std::size_t>(j)] = last > k ? static_cast<double>(j - k) / (last - k) : 1.0;
    k = last + 1;
  }
  m.drift_xy = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  m.drift_yaw = {0.0, 0.0};
  m.yaw_correction = m.drift_correction && options_.landing_yaw_correction;
  m.max_yaw_drift_rad = std::max(0.0, options_.max_yaw_drift_rad);
  m.step_correction_m = std::max(0.0, options_.drift_correction_per_step_foot_lengths) * m.limits.footLength();
  m.max_drift_m = std::max(m.step_correction_m, options_.max_sole_drift_foot_lengths * m.limits.footLength());
  m.correction_gain = options_.multibody_zmp_correction_gain;
  m.max_correction_m = 2.0 * m.limits.footLength();
  m.corrected = -1;
  m.planned->begin(m.gait, q0, m.limb_offset_P, posture_ref_.size() ? &posture_ref_ : nullptr);
  m.advancePlan(1, 3);  // samples 0 and 1 (their differences need sample 2)
  m.max_zmp_offset_m = 0.25 * m.limits.footLength();
  const gait::GaitSample& s0 = gait.samples[0];
  m.sx = Eigen::Vector3d(s0.p_WCog.x(), s0.v_WCog.x(), s0.p_WZmpModel.x());
  m.sy = Eigen::Vector3d(s0.p_WCog.y(), s0.v_WCog.y(), s0.p_WZmpModel.y());
  m.p_model_k = s0.p_WZmpModel;
  m.pv_x = {};
  m.pv_y = {};
  m.pv_x.x = Eigen::Vector3d(s0.p_WCog.x(), s0.v_WCog.x(), s0.a_WCog.x());
  m.pv_y.x = Eigen::Vector3d(s0.p_WCog.y(), s0.v_WCog.y(), s0.a_WCog.y());
  m.q_posture = m.planned->firstPosture();
  m.q_ik = q0;
  m.q_ik_prev = q0;
  m.tau_hold = m.planned->torque(0);
  m.ik->resetJointWeightHistory();
  m.estimator.reset(s0.p_WCog, s0.v_WCog);
  m.stabiliser->reset();
  k_ = 0;
  started_ = true;
  finished_ = false;
  failed_ = false;
  ik_failures_ = 0;
  ik_failures_in_a_row_ = 0;
  ik_failure_text_[0] = '\0';
  error_.clear();
  error_.reserve(512);
  record_ = CycleRecord{};
}

void WalkingController::fail(const char* what) {
  failed_ = true;
  error_ = what;
}

void WalkingController::update(const hw::JointState& joints, const hw::SensorReadings& sensors,
                               hw::JointCommand& command) {
  Impl& m = *impl_;
  const int nq = model_.nq();
  if (joints.size() != nq || command.size() != nq)
    throw std::invalid_argument("WalkingController::update: joint state / command sized for another robot");
  if (!started_) throw std::invalid_argument("WalkingController::update: start() was not called");
  const int n = static_cast<int>(m.gait.samples.size());
  const double T = options_.control_period_s, g = 9.81;
  if (finished_ || failed_) {
    // Hold the last command (the final posture).
    command.q_target = m.q_ik;
    command.q_dot_target.setZero();
    if (options_.feedforward_torque) command.tau_ff = m.tau_hold;
    else command.tau_ff.setZero();
    command.kp = kp_;
    command.kd = kd_;
    return;
  }
  const gait::GaitSample& s = m.gait.samples[k_];
  const gait::GaitSample& s1 = m.gait.samples[k_ + 1];

  // 0. Planned motion: sample k + 1 must be ready (its torques), then up to the window ahead.
  m.advancePlan(k_ + 1, n);
  m.advancePlan(std::min(n - 1, k_ + 1 + m.window), options_.planned_motion_samples_per_cycle);

  // 1. State estimate (encoders + IMU, anchored at the planned stance sole).
  m.estimator.update(joints.q, sensors.R_WImu, s.stance, s.sole(s.stance));
  const Eigen::Vector3d& c_est = m.estimator.p_WCog();
  const Eigen::Vector3d& v_est = m.estimator.v_WCog();
  const bool zmp_valid = sensors.zmp.valid;
  const Eigen::Vector3d p_meas = sensors.zmp.p_W;
  if (m.drift_correction) {
    // A swing sole lands where it was aimed: on its foothold, off it by what its swing left of
    // the stance sole's offset (stepCorrection); in the DSP after it the odometry reads how far it
    // really is from it, relative to the standing foot.
    if (s.phase == gait::SupportPhase::ssp && s1.phase == gait::SupportPhase::dsp) {
      const Eigen::Vector2d& d_stance = m.drift_xy[index(s.stance)];
      m.drift_xy[index(otherSide(s.stance))] = d_stance - m.stepCorrection(d_stance);
      m.drift_yaw[index(otherSide(s.stance))] = 0.0;
    }
    else if (m.odometry_sample[static_cast<std::size_t>(k_)])
      m.updateDrift(model_, otherSide(s.stance), s.stance, s);
  }

  // 2. Pattern: correct the state at k, re-plan, take the state at k + 1.
  Eigen::Vector2d c_model_k, v_model_k;
  Eigen::Vector3d p_model1 = s1.p_WZmpRef, c_cmd = s1.p_WCog;
  // ZMP feedback (Fig. 4-5): the LQSI state p is moved against the ZMP error,
  //   p_k -= zmp_feedback_gain (p_measured - p_model),
  // so the re-planned COG accelerates (c_ddot = w^2 (c - p), 4-5) the way that brings the
  // measured ZMP back (p = c - c_ddot / w^2): a measured ZMP ahead of the model gives a COG that
  // accelerates forward. The re-plan then returns p to the reference within a few samples
  // (Q >> R), so the correction acts as an acceleration feedback of about w^2 gain (p_m - p).
  // (Moving p towards the measurement instead, as an observer would, is positive feedback on a
  // position-controlled robot: it made the small robot fall at a gain of 0.3.)
  if (options_.zmp_feedback && zmp_valid) {
    Eigen::Vector2d e = (p_meas - m.p_model_k).head<2>();
    const double norm = e.norm();
    if (norm > m.max_zmp_offset_m) e *= m.max_zmp_offset_m / norm;
    if (options_.pattern == PatternGenerator::lqsi) {
      m.sx.z() -= options_.zmp_feedback_gain * e.x();
      m.sy.z() -= options_.zmp_feedback_gain * e.y();
    } else {
      // The cart-table ZMP p = c - (z_c/g) c_ddot: the same shift through c_ddot.
      const double g_zc = g / m.preview->params().cog_height_m;
      m.pv_x.x.z() += options_.zmp_feedback_gain * e.x() * g_zc;
      m.pv_y.x.z() += options_.zmp_feedback_gain * e.y() * g_zc;
    }
  }
  const int len = (options_.pattern == PatternGenerator::lqsi ? m.horizon : m.preview->previewSamples()) + 1;
  const std::span<const double> wx(m.rx.data() + k_, len), wy(m.ry.data() + k_, len);
  if (options_.pattern == PatternGenerator::lqsi) {
    if (options_.cog_feedback_gain > 0.0) {
      m.sx.head<2>() += options_.cog_feedback_gain * (Eigen::Vector2d(c_est.x(), v_est.x()) - m.sx.head<2>());
      m.sy.head<2>() += options_.cog_feedback_gain * (Eigen::Vector2d(c_est.y(), v_est.y()) - m.sy.head<2>());
    }
    c_model_k = Eigen::Vector2d(m.sx.x(), m.sy.x());
    v_model_k = Eigen::Vector2d(m.sx.y(), m.sy.y());
    const std::size_t ulen = static_cast<std::size_t>(len);
    lqsi::ReferenceWindow w{wx, wy, std::span<const double>(m.cz.data() + k_, ulen),
                            std::span<const double>(m.pz.data() + k_, ulen)};
    if (k_ > 0) w.cog_z_before_m = m.cz[k_ - 1];
    const lqsi::LqsiController::AxisStates next = m.lqsi->replanAndAdvance(m.sx, m.sy, w);
    m.sx = next.x;
    m.sy = next.y;
    c_cmd.x() = m.sx.x();
    c_cmd.y() = m.sy.x();
    p_model1.x() = m.sx.z();
    p_model1.y() = m.sy.z();
  } else {
    if (options_.cog_feedback_gain > 0.0) {
      m.pv_x.x.head<2>() += options_.cog_feedback_gain * (Eigen::Vector2d(c_est.x(), v_est.x()) - m.pv_x.x.head<2>());
      m.pv_y.x.head<2>() += options_.cog_feedback_gain * (Eigen::Vector2d(c_est.y(), v_est.y()) - m.pv_y.x.head<2>());
    }
    c_model_k = Eigen::Vector2d(m.pv_x.x.x(), m.pv_y.x.x());
    v_model_k = Eigen::Vector2d(m.pv_x.x.y(), m.pv_y.x.y());
    m.preview->step(m.pv_x, wx);
    m.preview->step(m.pv_y, wy);
    c_cmd.x() = m.pv_x.x.x();
    c_cmd.y() = m.pv_y.x.x();
    p_model1.x() = m.preview->zmp(m.pv_x.x);
    p_model1.y() = m.preview->zmp(m.pv_y.x);
  }
  m.p_model_k = p_model1;

  // 3. Stabiliser: DCM feedback into the desired ZMP, foot damping and force difference control.
  const double h = std::max(1e-3, s1.p_WCog.z() - s1.p_WZmpRef.z());
  const double omega = std::sqrt(std::max(1e-3, (g + s1.a_WCog.z()) / h));
  Eigen::Vector3d p_des = p_model1;
  if (options_.stabiliser) {
    const Eigen::Vector2d dcm_est = c_est.head<2>() + v_est.head<2>() / omega;
    // The model's COG with the start blend's offset (the robot starts where q_now puts it).
    const double w_k = s.stance == m.start_stance ? m.startWeight(k_) : 0.0;
    const Eigen::Vector2d dcm_model = c_model_k + w_k * m.start_dp_WCog.head<2>() + v_model_k / omega;
    p_des = m.stabiliser->desiredZmp(p_model1, dcm_est, dcm_model, omega);
    m.stabiliser->update(s1, p_des, sensors);
  }

  // 4. Whole-body IK for sample k + 1 (targets as WalkPlanner, COG from the pattern).
  const Eigen::Matrix3d R_WP = yawRotation(s1.yaw_WPelvis_rad);
  const Side stance = s1.stance, swing = otherSide(stance);
  Pose X_WS = s1.sole(stance), X_WSw = s1.sole(swing);
  // Start blend (start()): the first sample's targets as the start posture meets them, faded out.
  const double w_start = stance == m.start_stance ? m.startWeight(k_ + 1) : 0.0;
  Eigen::Vector3d c_start = Eigen::Vector3d::Zero();
  if (w_start > 0.0) {
    X_WSw.p += w_start * m.start_dp_WSwing;
    const double ang = w_start * m.start_rot_WSwing.norm();
    if (ang > 0.0) X_WSw.R = axisAngle(m.start_rot_WSwing.normalized(), ang) * X_WSw.R;
    c_start = w_start * m.start_dp_WCog;
  }
  // The IK's frame: the world rotated by -drift_yaw(stance) about the planned stance sole (identity
  // without the yaw correction); the COG and hand targets are mapped into it.
  Eigen::Matrix3d R_IkW = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d pivot = s1.sole(stance).p;
  Eigen::Vector3d c_ik = c_cmd + c_start;
  if (m.drift_correction) {
    // The IK's frame puts the stance sole on its foothold; the robot's is off by drift(stance).
    // The swing sole starts where it stands (drift(swing) - drift(stance) in that frame) and is
    // aimed at its foothold in the world (- drift(stance)): its start offset is blended out with
    // the swing's own horizontal profile s (the 9th-degree blend of swing_trajectory.hpp), as a
    // swing from where the foot stands would be (a linear blend left a quarter of the offset at
    // the start of the descent, and with it the heel over a tread's edge).
    const double r = s1.phase == gait::SupportPhase::ssp ? lqsi::smoothStep9(m.swing_progress[static_cast<std::size_t>(k_ + 1)]) : 0.0;
    // It corrects at most step_correction_m of the stance sole's offset: the rest is left for the
    // next swings (the target in the world: the foothold + d_stance - stepCorrection(d_stance)).
    const Eigen::Vector2d& d_stance = m.drift_xy[index(stance)];
    X_WSw.p.head<2>() += (1.0 - r) * m.drift_xy[index(swing)] + r * (d_stance - m.stepCorrection(d_stance)) - d_stance;
    if (m.yaw_correction) {
      // The same for the heading: the stance foot turned by d_st really turns what the IK places
      // by d_st about it, so the targets are turned by -d_st; the swing sole starts at its own
      // heading offset d_sw and ends on its foothold's heading.
      const double d_st = m.drift_yaw[index(stance)], d_sw = m.drift_yaw[index(swing)];
      R_IkW = yawRotation(-d_st);
      X_WSw.p = pivot + R_IkW * (X_WSw.p - pivot);
      X_WSw.R = yawRotation((1.0 - r) * d_sw - d_st) * X_WSw.R;
      c_ik = pivot + R_IkW * (c_cmd + c_start - pivot);
    }
  }
  if (options_.stabiliser) {
    X_WS.p.z() += m.stabiliser->footHeightCorrection(stance);
    X_WSw.p.z() += m.stabiliser->footHeightCorrection(swing);
  }
  // The targets (sample_ik_targets.hpp) in the IK's frame; L_z with the turning heading's spin
  // (with zero spin the IK keeps the upper body from turning with the pelvis and the waist yaw
  // winds onto its limit over a 90-degree turn).
  gait::SamplePlacement placed;
  placed.X_WStance = X_WS;
  placed.X_WSwing = X_WSw;
  placed.p_WCog = c_ik;
  placed.R_WPelvis = R_WP;
  placed.R_IkW = R_IkW;
  gait::setSampleIkTargets(model_, m.stack.layout, s1, placed, gait::headingRate(s, s1, T), m.ik->kinematics(),
                           m.limb_offset_P, m.targets);
  if (w_start > 0.0 && m.start_rot_RF.norm() > 0.0)
    m.targets[0].R_RF = axisAngle(m.start_rot_RF.normalized(), w_start * m.start_rot_RF.norm()) * m.targets[0].R_RF;
  ik::IkRequest req;
  req.stance = stance;
  req.X_WS = X_WS;
  req.targets = m.targets;
  req.q_prev = &m.q_ik_prev;
  req.q_posture = &m.q_posture;
  req.dt_s = T;
  m.q_ik_prev = m.q_ik;
  const ik::IkResult& r = m.ik->solve(req, m.q_ik);
  double worst_m = 0.0;
  for (const ik::IkTaskResidual& res : r.residuals) worst_m = std::max(worst_m, res.position_m);
  // A miss keeps the IK's best posture (its iterates stay inside the joint limits; a start
  // posture outside them leaves q unchanged, the previous command); it is counted and reported,
  // and only a run of them stops the walk.
  const bool ik_failed = r.status == ik::IkStatus::JointLimitViolation || worst_m > 0.01;
  if (ik_failed) {
    if (ik_failures_++ == 0) {
      int task = 0;
      for (std::size_t t = 0; t < r.residuals.size(); ++t)
        if (r.residuals[t].position_m > r.residuals[static_cast<std::size_t>(task)].position_m) task = static_cast<int>(t);
      if (r.status == ik::IkStatus::JointLimitViolation)
        std::snprintf(ik_failure_text_, sizeof ik_failure_text_, "whole-body IK at t = %.3f s: %s", s1.t_s, r.message.c_str());
      else
        std::snprintf(ik_failure_text_, sizeof ik_failure_text_, "whole-body IK at t = %.3f s: task '%s' %.1f mm from its target",
                      s1.t_s, m.stack.tasks.tasks[static_cast<std::size_t>(task)].label.c_str(), worst_m * 1e3);
    }
    if (++ik_failures_in_a_row_ > options_.max_ik_failure_cycles) {
      char buf[480];
      std::snprintf(buf, sizeof buf, "whole-body IK missed a task by more than 10 mm in %d cycles in a row (t = %.3f s, %.1f mm; first: %s)",
                    ik_failures_in_a_row_, s1.t_s, worst_m * 1e3, ik_failure_text_);
      m.q_ik = m.q_ik_prev;  // hold the last commanded posture
      fail(buf);
      return;
    }
  } else {
    ik_failures_in_a_row_ = 0;
  }

  // 5. Command.
  command.q_target = m.q_ik;
  command.q_dot_target = (m.q_ik - m.q_ik_prev) / T;
  if (options_.stabiliser) {
    const KinematicsData& kin = m.ik->kinematics();
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector2d& phi = m.stabiliser->ankleCorrection(static_cast<Side>(side));
      const Pose& X = side == index(stance) ? X_WS : X_WSw;
      const int qp = m.ankle_pitch_q[side], qr = m.ankle_roll_q[side];
      const double sp = kin.z_W[Model::bodyOfQ(qp)].dot(X.R.col(1)) >= 0.0 ? 1.0 : -1.0;
      const double sr = kin.z_W[Model::bodyOfQ(qr)].dot(X.R.col(0)) >= 0.0 ? 1.0 : -1.0;
      command.q_target(qp) += sp * phi.y();
      command.q_target(qr) += sr * phi.x();
    }
  }
  if (options_.feedforward_torque) {
    command.tau_ff = m.planned->torque(k_ + 1);
    m.tau_hold = command.tau_ff;
  } else {
    command.tau_ff.setZero();
  }
  command.kp = kp_;
  command.kd = kd_;

  // Record.
  record_.t_s = s1.t_s;
  record_.phase = s1.phase;
  record_.stance = s1.stance;
  record_.step = s1.step;
  record_.p_WCogPlanned = s1.p_WCog;
  record_.p_WCogCommanded = c_cmd;
  record_.p_WCogEstimated = c_est;
  record_.p_WZmpRef = s1.p_WZmpRef;
  record_.p_WZmpModel = p_model1;
  record_.p_WZmpMeasured = p_meas;
  record_.zmp_measured_valid = zmp_valid;
  record_.ik_iterations = r.iterations;
  record_.ik_failed = ik_failed;
  record_.ik_worst_error_m = worst_m;
  record_.planned_motion_ahead = m.planned->readyThrough() - (k_ + 1);
  record_.p_WZmpDesired = p_des;
  for (int side = 0; side < 2; ++side) {
    record_.sole_drift_m[side] = m.drift_xy[side];
    record_.sole_yaw_drift_rad[side] = m.drift_yaw[side];
  }
  record_.p_WSwingTarget = X_WSw.p;
  for (int side = 0; side < 2; ++side) {
    record_.ankle_correction_rad[side] = m.stabiliser->ankleCorrection(static_cast<Side>(side));
    record_.foot_height_correction_m[side] = m.stabiliser->footHeightCorrection(static_cast<Side>(side));
  }
  ++k_;
  if (k_ >= n - 1) finished_ = true;
}

double WalkingController::forceDifferenceStiffness() const { return impl_->stabiliser->forceStiffness(); }
int WalkingController::plannedMotionFailures() const { return impl_->planned->failures(); }
const char* WalkingController::plannedMotionFailureText() const { return impl_->planned->failureText(); }

bool WalkingController::running() const { return started_ && !finished_ && !failed_; }
bool WalkingController::finished() const { return finished_; }
bool WalkingController::failed() const { return failed_; }
const std::string& WalkingController::error() const { return error_; }
const CycleRecord& WalkingController::lastRecord() const { return record_; }

}  // namespace walk::control
