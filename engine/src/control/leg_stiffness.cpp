#include "walk/control/leg_stiffness.hpp"

#include <Eigen/LU>
#include <stdexcept>
#include <string>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/frame_jacobian.hpp"

namespace walk::control {

double legVerticalStiffness(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& kp, Side side) {
  if (!model.hasLegs()) throw std::invalid_argument("legVerticalStiffness: robot '" + model.name + "' has no legs");
  if (q.size() != model.nq() || kp.size() != model.nq())
    throw std::invalid_argument("legVerticalStiffness: q has " + std::to_string(q.size()) + " and kp " +
                                std::to_string(kp.size()) + " entries, robot '" + model.name + "' has " +
                                std::to_string(model.nq()) + " joints");
  KinematicsData kin(model);
  forwardKinematics(model, q, Pose::Identity(), kin);
  const Leg& leg = model.legs[index(side)];
  Eigen::MatrixXd J_full(6, 6 + model.nq());
  frameJacobian(model, kin, leg.sole_frame, JacobianRoot::floatingBase(), J_full);
  Eigen::Matrix<double, 6, 6> J, Kq = Eigen::Matrix<double, 6, 6>::Zero();
  for (int j = 0; j < 6; ++j) {
    const int qi = Model::qIndex(leg.body[j]);
    J.col(j) = J_full.col(6 + qi);
    if (!(kp(qi) > 0.0))
      throw std::invalid_argument("legVerticalStiffness: joint '" + model.bodies[leg.body[j]].joint_name +
                                  "' has gain kp = " + std::to_string(kp(qi)) + ", must be positive");
    Kq(j, j) = kp(qi);
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(J);
  if (!lu.isInvertible() || std::abs(lu.determinant()) < 1e-12)
    throw std::invalid_argument("legVerticalStiffness: the " + std::string(side == Side::Left ? "left" : "right") +
                                " leg's Jacobian is singular at this posture");
  const Eigen::Matrix<double, 6, 6> Jinv = lu.inverse();
  const Eigen::Matrix<double, 6, 6> K = Jinv.transpose() * Kq * Jinv;  // sole stiffness [f; tau] per [dp; dtheta]
  return K(2, 2);
}

}  // namespace walk::control
