// Hip-to-sole distance of a bent leg and the gait's reach factor for a knee margin.
#include "walk/cog_opt/knee_reach.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "walk/kinematics/forward_kinematics.hpp"

namespace walk::cog_opt {

namespace {

double hipToSole(const Model& model, const KinematicsData& kin, Side leg) {
  const Leg& L = model.legs[static_cast<std::size_t>(index(leg))];
  const Eigen::Vector3d p_WHip = kin.X_WB[static_cast<std::size_t>(L.body[static_cast<int>(LegJoint::HipPitch)])].p;
  return (p_WHip - kin.X_WF[static_cast<std::size_t>(L.sole_frame)].p).norm();
}

}  // namespace

double hipToSoleAtKnee(const Model& model, Side leg, double knee_rad) {
  if (!model.hasLegs()) throw std::invalid_argument("hipToSoleAtKnee: model '" + model.name + "' has no legs");
  const Leg& L = model.legs[static_cast<std::size_t>(index(leg))];
  const int knee = Model::qIndex(L.body[static_cast<int>(LegJoint::KneePitch)]);
  const JointLimits& lim = model.bodies[static_cast<std::size_t>(Model::bodyOfQ(knee))].limits;
  if (!(knee_rad >= lim.q_min_rad && knee_rad <= lim.q_max_rad))
    throw std::invalid_argument("hipToSoleAtKnee: knee angle " + std::to_string(knee_rad) + " rad is outside the " +
                                std::string(sideName(leg)) + " knee's limits [" + std::to_string(lim.q_min_rad) + ", " +
                                std::to_string(lim.q_max_rad) + "] rad");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  // The bend about +y, then each pitch joint in its own sense (axis_sign).
  const double bend_rad = knee_rad * L.sign(LegJoint::KneePitch);
  q(L.q(LegJoint::HipPitch)) = -0.5 * bend_rad * L.sign(LegJoint::HipPitch);
  q(knee) = knee_rad;
  q(L.q(LegJoint::AnklePitch)) = -0.5 * bend_rad * L.sign(LegJoint::AnklePitch);
  KinematicsData kin(model);
  forwardKinematics(model, q, Pose::Identity(), kin);
  return hipToSole(model, kin, leg);
}

gait::GaitLimitFactors kneeMarginLimitFactors(const Model& model, double margin, gait::GaitLimitFactors f) {
  if (!(margin >= 0.0)) throw std::invalid_argument("kneeMarginLimitFactors: knee margin " + std::to_string(margin) + " rad must be >= 0");
  KinematicsData kin(model);
  forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), kin);
  // Leg length as gaitLimitsFromModel measures it (left leg, zero posture).
  const double leg_m = hipToSole(model, kin, Side::Left);
  double reach = 0.0;
  bool first = true;
  for (Side leg : {Side::Left, Side::Right}) {
    const Leg& L = model.legs[static_cast<std::size_t>(index(leg))];
    const JointLimits& lim = model.bodies[static_cast<std::size_t>(L.body[static_cast<int>(LegJoint::KneePitch)])].limits;
    // The straight knee is on the limit the bend moves away from: q_min for a +y axis, q_max for -y.
    const bool plus = L.sign(LegJoint::KneePitch) > 0.0;
    const double d = hipToSoleAtKnee(model, leg, plus ? lim.q_min_rad + margin : lim.q_max_rad - margin);
    reach = first ? d : std::min(reach, d);
    first = false;
  }
  f.reject_leg_extension_fraction = reach / leg_m;
  return f;
}

}  // namespace walk::cog_opt
