#include "walk/kinematics/forward_kinematics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace walk {

namespace {

// How a joint rotates: about a principal axis of its joint frame (sign folded into the angle)
// or about a general unit axis (Rodrigues).
enum AxisKind : std::uint8_t { kAxisX = 0, kAxisY = 1, kAxisZ = 2, kAxisNegX = 3, kAxisNegY = 4, kAxisNegZ = 5, kAxisGeneral = 6 };

std::uint8_t classifyAxis(const Eigen::Vector3d& a) {
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    if (a[i] == 0.0 && a[j] == 0.0) return static_cast<std::uint8_t>(a[k] > 0.0 ? k : k + 3);
  }
  return kAxisGeneral;
}

// out = R_J * Rot(axis, q): the rotation of a body whose joint frame has rotation R_J.
inline void rotateAboutJoint(const Eigen::Matrix3d& R_J, std::uint8_t kind, const Eigen::Vector3d& axis, double q,
                             Eigen::Matrix3d& out) {
  if (kind == kAxisGeneral) {
    const double c = std::cos(q), s = std::sin(q);
    Eigen::Matrix3d rot = (1.0 - c) * axis * axis.transpose();
    rot.diagonal().array() += c;
    rot(0, 1) -= s * axis.z();
    rot(1, 0) += s * axis.z();
    rot(0, 2) += s * axis.y();
    rot(2, 0) -= s * axis.y();
    rot(1, 2) -= s * axis.x();
    rot(2, 1) += s * axis.x();
    out.noalias() = R_J * rot;
    return;
  }
  const int k = kind % 3;
  const double angle = kind >= 3 ? -q : q;
  const double c = std::cos(angle), s = std::sin(angle);
  // Rotation about principal axis k mixes the two other columns of R_J.
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const Eigen::Vector3d ci = R_J.col(i), cj = R_J.col(j);
  out.col(k) = R_J.col(k);
  out.col(i) = c * ci + s * cj;
  out.col(j) = c * cj - s * ci;
}

void checkSizes(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const KinematicsData& data) {
  if (q.size() != model.nq())
    throw std::invalid_argument("forwardKinematics: q has " + std::to_string(q.size()) + " entries, robot '" +
                                model.name + "' has " + std::to_string(model.nq()) + " joints");
  if (data.X_WB.size() != model.bodies.size() || data.X_WF.size() != model.frames.size())
    throw std::invalid_argument("forwardKinematics: KinematicsData was not built for robot '" + model.name + "'");
}

}  // namespace

KinematicsData::KinematicsData(const Model& model)
    : X_WB(model.bodies.size()),
      X_WF(model.frames.size()),
      z_W(model.bodies.size(), Eigen::Vector3d::Zero()),
      p_WBcom(model.bodies.size(), Eigen::Vector3d::Zero()),
      accumulated_first_moment_W(model.bodies.size(), Eigen::Vector3d::Zero()),
      accumulated_mass_kg(model.bodies.size(), 0.0),
      joint_axis_kind(model.bodies.size(), kAxisGeneral),
      joint_origin_unrotated(model.bodies.size(), 0) {
  const int n = static_cast<int>(model.bodies.size());
  for (int b = 0; b < n; ++b) accumulated_mass_kg[b] = model.bodies[b].mass_kg;
  // (3-21): m_a,i = m_a,i+1 + m_i, summed child into parent (parents precede children).
  for (int b = n - 1; b >= 1; --b) accumulated_mass_kg[model.bodies[b].parent] += accumulated_mass_kg[b];
  for (int b = 1; b < n; ++b) {
    joint_axis_kind[b] = classifyAxis(model.bodies[b].axis_B);
    joint_origin_unrotated[b] = model.bodies[b].X_PJ.R == Eigen::Matrix3d::Identity() ? 1 : 0;
  }
}

void forwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const Pose& X_WR,
                       KinematicsData& data) {
  checkSizes(model, q, data);
  const int n = static_cast<int>(model.bodies.size());
  data.X_WB[0] = X_WR;
  data.p_WBcom[0] = X_WR * model.bodies[0].p_BCom;
  data.accumulated_first_moment_W[0] = model.bodies[0].mass_kg * data.p_WBcom[0];
  for (int b = 1; b < n; ++b) {
    const Body& body = model.bodies[b];
    const Pose& X_WP = data.X_WB[body.parent];
    Pose& X_WB = data.X_WB[b];
    X_WB.p.noalias() = X_WP.R * body.X_PJ.p;
    X_WB.p += X_WP.p;
    const std::uint8_t kind = data.joint_axis_kind[b];
    if (data.joint_origin_unrotated[b]) {
      rotateAboutJoint(X_WP.R, kind, body.axis_B, q[b - 1], X_WB.R);
      data.z_W[b].noalias() = X_WP.R * body.axis_B;
    } else {
      const Eigen::Matrix3d R_WJ = X_WP.R * body.X_PJ.R;
      rotateAboutJoint(R_WJ, kind, body.axis_B, q[b - 1], X_WB.R);
      data.z_W[b].noalias() = R_WJ * body.axis_B;  // the axis is invariant under its own rotation
    }
    data.p_WBcom[b].noalias() = X_WB.R * body.p_BCom;
    data.p_WBcom[b] += X_WB.p;
    data.accumulated_first_moment_W[b] = body.mass_kg * data.p_WBcom[b];
  }
  // (3-27) without the division: accumulate the first moments of every subtree, leaves first.
  for (int b = n - 1; b >= 1; --b)
    data.accumulated_first_moment_W[model.bodies[b].parent] += data.accumulated_first_moment_W[b];
  data.p_WCog = data.accumulated_first_moment_W[0] / model.total_mass_kg;  // (3-12)
  const int nf = static_cast<int>(model.frames.size());
  for (int f = 0; f < nf; ++f) {
    const Frame& frame = model.frames[f];
    const Pose& X_WB = data.X_WB[frame.body];
    data.X_WF[f].R.noalias() = X_WB.R * frame.X_BF.R;
    data.X_WF[f].p.noalias() = X_WB.R * frame.X_BF.p;
    data.X_WF[f].p += X_WB.p;
  }
}

void forwardKinematicsFixedFoot(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, Side stance,
                                const Pose& X_WS, KinematicsData& data) {
  checkSizes(model, q, data);
  if (!model.hasLegs())
    throw std::invalid_argument("forwardKinematicsFixedFoot: robot '" + model.name + "' has no legs");
  // X_RS, the sole in the root frame, along the stance chain only (foot up to the root).
  const Leg& leg = model.legs[index(stance)];
  Pose X_RS = model.frames[leg.sole_frame].X_BF;
  for (int a = leg.foot_body; a != 0; a = model.bodies[a].parent) {
    const Body& body = model.bodies[a];
    Pose X_PA;
    rotateAboutJoint(body.X_PJ.R, data.joint_axis_kind[a], body.axis_B, q[a - 1], X_PA.R);
    X_PA.p = body.X_PJ.p;
    X_RS = X_PA * X_RS;
  }
  forwardKinematics(model, q, X_WS * X_RS.inverse(), data);
}

}  // namespace walk
