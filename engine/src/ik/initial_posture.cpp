#include "walk/ik/initial_posture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::ik {

Eigen::VectorXd crouchGuess(const Model& model, double knee_bend_rad) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
    const double range = lim.q_max_rad - lim.q_min_rad;
    // 0 on or outside a limit: move 10 % of the range inside.
    if (q(i) <= lim.q_min_rad) q(i) = lim.q_min_rad + 0.1 * range;
    if (q(i) >= lim.q_max_rad) q(i) = lim.q_max_rad - 0.1 * range;
  }
  if (model.hasLegs()) {
    for (const Leg& leg : model.legs) {
      // Written for +y pitch axes; axis_sign turns it into each joint's own sense.
      q(leg.q(LegJoint::HipPitch)) = -0.5 * knee_bend_rad * leg.sign(LegJoint::HipPitch);
      q(leg.q(LegJoint::KneePitch)) = knee_bend_rad * leg.sign(LegJoint::KneePitch);
      q(leg.q(LegJoint::AnklePitch)) = -0.5 * knee_bend_rad * leg.sign(LegJoint::AnklePitch);
    }
  }
  return q;
}

InitialPosture solveCrouchedPosture(const Model& model, double cog_drop_m, IkOptions options) {
  if (!model.hasLegs()) throw std::invalid_argument("solveCrouchedPosture: robot '" + model.name + "' has no legs");
  InitialPosture out;
  KinematicsData kin(model);
  // COG height above the soles at the zero posture (pelvis at the origin).
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.nq());
  forwardKinematics(model, q0, Pose::Identity(), kin);
  const Pose X_RL0 = kin.X_WF[model.legs[0].sole_frame], X_RR0 = kin.X_WF[model.legs[1].sole_frame];
  out.zero_posture_cog_height_m = kin.p_WCog.z() - 0.5 * (X_RL0.p.z() + X_RR0.p.z());
  // Soles flat on z = 0 at their zero-posture lateral positions.
  for (int s = 0; s < 2; ++s) {
    const Pose& X0 = s == 0 ? X_RL0 : X_RR0;
    out.X_WSole[s].R = Eigen::Matrix3d::Identity();
    out.X_WSole[s].p = Eigen::Vector3d(X0.p.x(), X0.p.y(), 0.0);
  }
  // Stance orientation, swing pose, COG (3-39 without limbs and momentum).
  TaskSet tasks = makeBipedTaskSet(model, {});
  tasks.tasks.pop_back();  // angular momentum about z: no previous sample
  WholeBodyIk ik(model, tasks, options);
  std::vector<IkTaskTarget> targets(tasks.tasks.size());
  targets[0].R_RF = out.X_WSole[0].R;  // pelvis upright: R_WR,target = I
  targets[1].p_W = out.X_WSole[1].p;
  targets[1].R_W = out.X_WSole[1].R;
  out.p_WCog = Eigen::Vector3d(0.5 * (out.X_WSole[0].p.x() + out.X_WSole[1].p.x()),
                               0.5 * (out.X_WSole[0].p.y() + out.X_WSole[1].p.y()),
                               out.zero_posture_cog_height_m - cog_drop_m);
  targets[2].p_W = out.p_WCog;
  // A deeper guess for a deeper crouch: knee bend from the leg length (hip to sole at q = 0).
  const double leg_m = (kin.X_WB[model.legs[0].body[static_cast<int>(LegJoint::HipPitch)]].p - X_RL0.p).norm();
  const double ratio = std::clamp(1.0 - cog_drop_m / leg_m, 0.3, 0.999);
  out.q = crouchGuess(model, 2.0 * std::acos(ratio));
  IkRequest req;
  req.stance = Side::Left;
  req.X_WS = out.X_WSole[0];
  req.targets = targets;
  options.max_iterations = std::max(options.max_iterations, 100);
  ik.setOptions(options);
  out.result = ik.solve(req, out.q);
  if (!out.result.success())
    throw std::runtime_error("solveCrouchedPosture(" + model.name + "): " + out.result.message);
  out.X_WPelvis = ik.kinematics().X_WB[0];
  return out;
}

}  // namespace walk::ik
