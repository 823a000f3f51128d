#include "walk/sim/standing_pose.hpp"

#include <algorithm>
#include <stdexcept>

#include "walk/kinematics/forward_kinematics.hpp"

namespace walk::sim {

StandingPlacement standingPlacement(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Vector2d& feet_center_xy_m, double support_z_m) {
  if (!model.hasLegs())
    throw std::invalid_argument("standingPlacement: model '" + model.name + "' has no legs (no l_sole / r_sole)");
  if (q.size() != model.nq())
    throw std::invalid_argument("standingPlacement: q has " + std::to_string(q.size()) + " entries, model '" +
                                model.name + "' has " + std::to_string(model.nq()) + " joints");
  KinematicsData kin(model);
  forwardKinematicsFixedFoot(model, q, Side::Left, Pose::Identity(), kin);
  const Pose X_L = framePose(model, kin, model.legs[0].sole_frame);
  const Pose X_R = framePose(model, kin, model.legs[1].sole_frame);
  Pose shift;
  shift.p.head<2>() = feet_center_xy_m - 0.5 * (X_L.p + X_R.p).head<2>();
  shift.p.z() = support_z_m - std::min(X_L.p.z(), X_R.p.z());
  StandingPlacement out;
  out.X_WPelvis = shift * kin.X_WB[0];
  out.X_WSole[0] = shift * X_L;
  out.X_WSole[1] = shift * X_R;
  out.pelvis_height_m = out.X_WPelvis.p.z() - support_z_m;
  return out;
}

Eigen::VectorXd crouchedPosture(const Model& model, double crouch_rad) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  if (model.hasLegs()) {
    for (const Leg& leg : model.legs) {
      // Written for +y pitch axes; axis_sign turns it into each joint's own sense.
      q[leg.q(LegJoint::HipPitch)] = -crouch_rad * leg.sign(LegJoint::HipPitch);
      q[leg.q(LegJoint::KneePitch)] = 2.0 * crouch_rad * leg.sign(LegJoint::KneePitch);
      q[leg.q(LegJoint::AnklePitch)] = -crouch_rad * leg.sign(LegJoint::AnklePitch);
    }
  }
  constexpr double kMargin_rad = 0.05;
  for (int j = 0; j < model.nq(); ++j) {
    const JointLimits& l = model.bodies[Model::bodyOfQ(j)].limits;
    q[j] = std::clamp(q[j], l.q_min_rad + kMargin_rad, l.q_max_rad - kMargin_rad);
  }
  return q;
}

}  // namespace walk::sim
