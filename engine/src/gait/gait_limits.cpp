// Gait limits from the model's geometry at the zero posture.
#include "walk/gait/gait_limits.hpp"

#include <algorithm>
#include <cmath>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/robot_facts.hpp"
#include "walk/model/mesh.hpp"
#include "walk/model/robot_envelope.hpp"

namespace walk::gait {

Eigen::Vector2d GaitLimits::footMin(Side side) const {
  return side == Side::Left ? foot_min_S : Eigen::Vector2d(foot_min_S.x(), -foot_max_S.y());
}
Eigen::Vector2d GaitLimits::footMax(Side side) const {
  return side == Side::Left ? foot_max_S : Eigen::Vector2d(foot_max_S.x(), -foot_min_S.y());
}
Eigen::Vector2d GaitLimits::footCenter(Side side) const {
  return 0.5 * (footMin(side) + footMax(side));
}

GaitLimits gaitLimitsFromModel(const Model& model, const GaitLimitFactors& f) {
  if (!model.hasLegs()) throw ModelError("gait limits: model '" + model.name + "' has no legs");
  KinematicsData data(model);
  forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), data);
  GaitLimits g;
  g.robot = model.name;
  const Leg& left = model.legs[index(Side::Left)];
  const Leg& right = model.legs[index(Side::Right)];
  const Pose X_WLs = framePose(model, data, left.sole_frame);
  const Pose X_WRs = framePose(model, data, right.sole_frame);
  const Eigen::Vector3d p_WLhip = data.X_WB[left.body[static_cast<int>(LegJoint::HipPitch)]].p;
  const Eigen::Vector3d p_WRhip = data.X_WB[right.body[static_cast<int>(LegJoint::HipPitch)]].p;
  g.leg_length_m = (p_WLhip - X_WLs.p).norm();
  g.hip_width_m = std::abs(p_WLhip.y() - p_WRhip.y());
  g.p_PelvisLeftSole_xy = X_WLs.p.head<2>();
  g.p_PelvisRightSole_xy = X_WRs.p.head<2>();
  const double sole_z = std::min(X_WLs.p.z(), X_WRs.p.z());
  g.zero_posture_cog_height_m = data.p_WCog.z() - sole_z;
  g.p_CogLeftHip = p_WLhip - data.p_WCog;
  g.p_CogRightHip = p_WRhip - data.p_WCog;

  // Foot rectangle: collision meshes of the left foot in the left sole frame.
  const Body& foot = model.bodies[static_cast<std::size_t>(left.foot_body)];
  const Pose X_SB = model.frames[static_cast<std::size_t>(left.sole_frame)].X_BF.inverse();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const Geometry& geom : foot.collisions) {
    const TriangleMesh mesh = loadTriangleMesh(geom.mesh_path);
    for (const Eigen::Vector3d& v : mesh.vertices) {
      const Eigen::Vector3d p_S = X_SB * (geom.X_BG * v.cwiseProduct(geom.scale));
      lo = lo.cwiseMin(p_S.head<2>());
      hi = hi.cwiseMax(p_S.head<2>());
    }
  }
  if (foot.collisions.empty() || !(hi.x() > lo.x()) || !(hi.y() > lo.y())) {
    lo = Eigen::Vector2d(-0.5 * f.fallback_foot_length_m, -0.5 * f.fallback_foot_width_m);
    hi = -lo;
  }
  g.foot_min_S = lo;
  g.foot_max_S = hi;

  // The shank: ankle and knee axes at the zero posture, the shank body's collision geometry in
  // front of the line between them (the knee body carries the shank).
  {
    const Eigen::Vector3d p_WAnkle = data.X_WB[left.body[static_cast<int>(LegJoint::AnklePitch)]].p;
    const int knee_body = left.body[static_cast<int>(LegJoint::KneePitch)];
    const Eigen::Vector3d p_WKnee = data.X_WB[knee_body].p;
    const Eigen::Vector3d fwd_W = X_WLs.R.col(0);
    g.ankle_height_m = p_WAnkle.z() - X_WLs.p.z();
    g.ankle_ahead_of_sole_m = fwd_W.dot(p_WAnkle - X_WLs.p);
    g.shank_length_m = (p_WKnee - p_WAnkle).norm();
    double front = 0.0;
    const Body& shank = model.bodies[static_cast<std::size_t>(knee_body)];
    for (const Geometry& geom : shank.collisions) {
      const TriangleMesh mesh = loadTriangleMesh(geom.mesh_path);
      for (const Eigen::Vector3d& v : mesh.vertices) {
        const Eigen::Vector3d p_W = data.X_WB[knee_body] * (geom.X_BG * v.cwiseProduct(geom.scale));
        front = std::max(front, fwd_W.dot(p_W - p_WAnkle));
      }
    }
    g.shank_front_m = front;
  }

  // Head room: standing height (meshes) minus the COG height; without meshes, twice the COG.
  bool has_meshes = false;
  for (const Body& b : model.bodies) has_meshes = has_meshes || !b.visuals.empty() || !b.collisions.empty();
  if (has_meshes) {
    const RobotFacts facts = computeRobotFacts(model);
    g.top_above_cog_m = facts.standing_height_m - facts.p_FCog.z();
    g.body_half_width_m = facts.collision_half_width_m;
  } else {
    g.top_above_cog_m = g.zero_posture_cog_height_m;
  }
  if (!(g.body_half_width_m > 0.0)) g.body_half_width_m = g.hip_width_m;

  const double L = g.leg_length_m;
  const double h = f.min_hip_height_fraction * L;
  g.max_step_reach_m = std::hypot(2.0 * std::sqrt(std::max(0.0, L * L - h * h)), g.hip_width_m);
  g.max_step_up_m = f.max_step_up_fraction * L;
  g.max_swing_height_m = f.max_swing_height_fraction * L;
  g.min_lateral_separation_m = f.min_lateral_separation_fraction * g.hip_width_m;
  g.max_relative_yaw_rad = f.max_relative_yaw_rad;
  g.min_cog_height_m = f.min_cog_height_fraction * g.zero_posture_cog_height_m;
  g.max_cog_height_m = g.zero_posture_cog_height_m;
  g.max_hip_to_sole_m = f.max_leg_extension_fraction * L;
  g.reject_hip_to_sole_m = f.reject_leg_extension_fraction * L;
  // The robot profile's toe overhang, else the factors'.
  const RobotProfile& prof = model.profile;
  const double toe_lengths = std::isfinite(prof.toe_overhang_max_foot_lengths) ? prof.toe_overhang_max_foot_lengths
                                                                               : f.max_toe_overhang_foot_lengths;
  const double toe_drop = std::isfinite(prof.toe_overhang_min_drop_fraction) ? prof.toe_overhang_min_drop_fraction
                                                                            : f.toe_overhang_min_drop_fraction;
  g.max_toe_overhang_m = std::max(0.0, toe_lengths) * g.footLength();
  g.toe_overhang_min_drop_m = toe_drop * g.max_step_up_m;
  if (std::isfinite(prof.step_down_margin_min_drop_leg_fraction))
    g.wide_step_down_margin_min_drop_m = prof.step_down_margin_min_drop_leg_fraction * L;

  // Capability envelope: derived, then the profile's measured values.
  CapabilityEnvelope& e = g.envelope;
  double ankle_pitch_rad = 0.2618 * 2.0;  // 15 degrees x 2 when the model gives no limit
  for (const Leg& leg : model.legs) {
    const Body& b = model.bodies[static_cast<std::size_t>(leg.body[static_cast<std::size_t>(LegJoint::AnklePitch)])];
    const double lo = std::abs(b.limits.q_min_rad), hi = std::abs(b.limits.q_max_rad);
    if (std::isfinite(lo) && std::isfinite(hi) && std::min(lo, hi) > 0.0)
      ankle_pitch_rad = std::min(ankle_pitch_rad, std::min(lo, hi));
  }
  e.max_step_up_m = g.max_step_up_m;
  e.max_step_down_m = g.max_step_up_m;
  e.max_ramp_rad = std::min(0.2618, 0.5 * ankle_pitch_rad);
  e.min_tread_m = 1.1 * g.footLength();
  e.min_overhead_clearance_m = g.min_cog_height_m + g.top_above_cog_m + 0.01;
  e.max_mean_zmp_error_m = g.footWidth() / 3.0;
  e.source = "derived from the model";
  const RobotEnvelopeProfile p = loadRobotEnvelope(model.profile.path);
  bool any = false;
  auto take = [&any](double profile_value, double& out, double scale = 1.0) {
    if (std::isfinite(profile_value)) {
      out = profile_value * scale;
      any = true;
    }
  };
  take(p.max_step_up_m, e.max_step_up_m);
  take(p.max_step_down_m, e.max_step_down_m);
  take(p.max_ramp_deg, e.max_ramp_rad, M_PI / 180.0);
  take(p.min_tread_m, e.min_tread_m);
  take(p.min_overhead_clearance_m, e.min_overhead_clearance_m);
  take(p.max_mean_zmp_error_m, e.max_mean_zmp_error_m);
  if (any) e.source = "robot profile " + model.profile.path;
  return g;
}

}  // namespace walk::gait
