#include "walk/kinematics/forward_kinematics.hpp"

namespace walk {

KinematicsData::KinematicsData(const Model& model)
    : X_WB(model.bodies.size()), z_W(model.bodies.size(), Eigen::Vector3d::Zero()),
      p_WBcom(model.bodies.size(), Eigen::Vector3d::Zero()) {}

void forwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const Pose& X_WR,
                       KinematicsData& data) {
  const int n = static_cast<int>(model.bodies.size());
  data.X_WB[0] = X_WR;
  Eigen::Vector3d first_moment = model.bodies[0].mass_kg * (X_WR * model.bodies[0].p_BCom);
  data.p_WBcom[0] = X_WR * model.bodies[0].p_BCom;
  for (int b = 1; b < n; ++b) {
    const Body& body = model.bodies[b];
    const Pose& X_WP = data.X_WB[body.parent];
    Pose& X_WB = data.X_WB[b];
    const Eigen::Matrix3d R_WJ = X_WP.R * body.X_PJ.R;
    X_WB.p = X_WP.R * body.X_PJ.p + X_WP.p;
    X_WB.R = R_WJ * axisAngle(body.axis_B, q[b - 1]);
    data.z_W[b] = R_WJ * body.axis_B;  // the axis is invariant under its own rotation
    data.p_WBcom[b] = X_WB * body.p_BCom;
    first_moment += body.mass_kg * data.p_WBcom[b];
  }
  data.p_WCog = first_moment / model.total_mass_kg;
}

void forwardKinematicsFixedFoot(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, Side stance,
                                const Pose& X_WS, KinematicsData& data) {
  forwardKinematics(model, q, Pose::Identity(), data);
  // With the root at identity, X_RS is the sole pose; the root must be X_WS * X_RS^-1.
  const Pose X_RS = framePose(model, data, model.legs[index(stance)].sole_frame);
  const Pose X_WR = X_WS * X_RS.inverse();
  const int n = static_cast<int>(model.bodies.size());
  for (int b = 0; b < n; ++b) {
    data.X_WB[b] = X_WR * data.X_WB[b];
    data.z_W[b] = X_WR.R * data.z_W[b];
    data.p_WBcom[b] = X_WR * data.p_WBcom[b];
  }
  data.p_WCog = X_WR * data.p_WCog;
}

}  // namespace walk
