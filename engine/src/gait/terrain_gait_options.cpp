#include "walk/gait/terrain_gait_options.hpp"

#include <array>
#include <cmath>
#include <utility>

#include <Eigen/Core>

#include "walk/model/robot_profile.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::gait {
namespace {

// Sets the posture weight of the joint named `joint`, if the model has it.
void setPostureWeight(const Model& model, const std::string& joint, double weight, Eigen::VectorXd& weights) {
  for (int i = 0; i < model.nq(); ++i)
    if (model.bodies[Model::bodyOfQ(i)].joint_name == joint) weights(i) = weight;
}

// The heel-lift fraction of the robot's profile; NaN when the robot has none or is unknown here.
double robotHeelLiftBehindFraction(const std::string& robot) {
  try {
    return loadRobotProfile(resolveRobotUrdf(robot)).heel_lift_min_behind_fraction;
  } catch (const ModelError&) {
    return std::nan("");
  }
}

// The robot's profile; the default profile when the robot is unknown here.
RobotProfile robotProfileOf(const std::string& robot) {
  try {
    return loadRobotProfile(resolveRobotUrdf(robot));
  } catch (const ModelError&) {
    return RobotProfile{};
  }
}

}  // namespace

GaitOptions terrainGaitOptions(const std::string& robot_name) {
  GaitOptions o;
  o.heel_lift.enabled = true;
  // The robot profile's heel lift (meshes/adult/adult.profile.yaml: 0.5), else the gait's default.
  const double behind = robotHeelLiftBehindFraction(robot_name);
  if (std::isfinite(behind)) o.heel_lift.min_behind_fraction = behind;
  o.swing.follow_slope = true;
  return o;
}

GaitOptions stairsGaitOptions(const std::string& robot_name) {
  GaitOptions o = terrainGaitOptions(robot_name);
  o.heel_lift.peak_fraction = 0.35;
  o.heel_lift.end_fraction = 0.85;
  o.cog_height.step_down_over_higher_foot = true;
  o.cog_height.landing_descent_in_ssp = true;
  o.cog_height.reach_cap_fraction = 0.96;
  return o;
}

GaitOptions toeRollStairsGaitOptions(const std::string& robot_name) {
  GaitOptions o = stairsGaitOptions(robot_name);
  o.swing.rise_fraction = 0.45;
  o.heel_lift.dsp_fraction = 1.0;  // where the lift is not tied to the crossing (the initial DSP)
  o.zmp_shift.toe_cross_fraction = 0.1;
  o.zmp_shift.toe_cross_margin_m = 0.01;
  o.zmp_shift.toe_cross_min_behind_fraction = 0.5;
  o.zmp_shift.toe_cross_min_drop_m = 0.0;
  o.zmp_shift.toe_cross_min_height_change_m = 0.005;  // stairs and blocks only, not level ground
  o.heel_lift.after_zmp_passes_toe = true;
  o.heel_lift.toe_line_margin_m = 0.005;
  o.heel_lift.min_dsp_lift_s = 0.1;
  o.heel_lift.lift_off_pitch_rad = 0.4;
  o.heel_lift.peak_pitch_rad = 0.5;
  o.heel_lift.step_up_rise_fraction = 0.5;
  return o;
}

WalkPlannerOptions noMomentumRowPlannerOptions(const Model& model, WalkPlannerOptions base) {
  WalkPlannerOptions o = std::move(base);
  o.angular_momentum_task = false;
  o.ik.locked_joints = fingerJoints(model);
  o.ik.posture_gain = 0.08;
  o.ik.posture_weights = Eigen::VectorXd::Constant(model.nq(), 0.05);
  setPostureWeight(model, "waist_pitch", 0.5, o.ik.posture_weights);
  // The ankle pitch joints by their leg role (any joint names).
  if (model.hasLegs())
    for (const Leg& leg : model.legs) o.ik.posture_weights(leg.q(LegJoint::AnklePitch)) = 0.4;
  return o;
}

ZmpDynamicsFilterOptions dampedZmpFilterOptions() {
  ZmpDynamicsFilterOptions o;
  o.gain = 0.6;
  o.max_passes = 8;
  o.target_inset_m = 0.01;
  o.stop_margin_m = 0.02;
  return o;
}

GaitOptions closedLoopGaitOptions(const std::string& robot_name) {
  GaitOptions o = stairsGaitOptions(robot_name);
  o.heel_lift.flat_lift_off_on_level_ground = true;
  // Position servos: the swing foot runs ~40 ms behind its target (small_stairs: the heel 2-6 mm
  // behind where the target heel had passed the tread's edge), so a step down descends only once
  // the lagged foot is past the edge (SwingOptions::edge_lag_s).
  o.swing.edge_lag_s = 0.04;
  o.swing.min_descent_fraction = 0.25;
  // A step down whose descent the lag would shorten moves the foot horizontally over at most 75 %
  // of the SSP instead (SwingOptions::min_horizontal_end_fraction): the 1.3 cm ledge and the 3 cm
  // stairs of the campaign landed with the foot still falling fast and fell; with it they walk.
  o.swing.min_horizontal_end_fraction = 0.75;
  return o;
}

GaitOptions closedLoopToeRollStairsGaitOptions(const std::string& robot_name) {
  GaitOptions o = toeRollStairsGaitOptions(robot_name);
  const GaitOptions base = closedLoopGaitOptions(robot_name);
  // The swing rises over the stairs preset's 35 % of the SSP: with the toe-roll preset's 45 % the
  // adult stairs' mean measured-ZMP error in Bullet was 40.1 mm (bound 40 mm), with 35 % 35.0 mm.
  o.swing.rise_fraction = base.swing.rise_fraction;
  o.heel_lift.flat_lift_off_on_level_ground = base.heel_lift.flat_lift_off_on_level_ground;
  o.swing.edge_lag_s = base.swing.edge_lag_s;
  o.swing.min_descent_fraction = base.swing.min_descent_fraction;
  o.swing.min_horizontal_end_fraction = base.swing.min_horizontal_end_fraction;
  return o;
}

bool hasHighRiser(const FootstepPlan& plan, const GaitLimits& limits, double high_riser_fraction) {
  if (!plan.initial_left || !plan.initial_right) return false;
  const double high_m = high_riser_fraction * limits.max_step_up_m;
  std::array<double, 2> z{plan.initial_left->z_m, plan.initial_right->z_m};
  for (const FootstepPlanStep& st : plan.steps) {
    const std::size_t s = static_cast<std::size_t>(index(st.side)), o = 1 - s;
    if (std::abs(st.placement.z_m - z[o]) > high_m || std::abs(st.placement.z_m - z[s]) > high_m) return true;
    z[s] = st.placement.z_m;
  }
  return false;
}

GaitOptions closedLoopTerrainGaitOptions(const std::string& robot_name) {
  return robotProfileOf(robot_name).toe_roll ? closedLoopToeRollStairsGaitOptions(robot_name)
                                             : closedLoopGaitOptions(robot_name);
}

}  // namespace walk::gait
