#include "walk/control/planned_torques.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "walk/kinematics/frame_jacobian.hpp"

namespace walk::control {

double leftLoadFraction(const gait::GaitLimits& limits, const gait::GaitSample& s) {
  if (s.phase == gait::SupportPhase::ssp) return s.stance == Side::Left ? 1.0 : 0.0;
  const Eigen::Vector2d cl = limits.footCenter(Side::Left), cr = limits.footCenter(Side::Right);
  const Eigen::Vector3d p_L = s.X_WLeftSole * Eigen::Vector3d(cl.x(), cl.y(), 0.0);
  const Eigen::Vector3d p_R = s.X_WRightSole * Eigen::Vector3d(cr.x(), cr.y(), 0.0);
  const Eigen::Vector2d d = (p_L - p_R).head<2>();
  const double len2 = d.squaredNorm();
  if (len2 < 1e-12) return 0.5;
  return std::clamp((s.p_WZmpRef - p_R).head<2>().dot(d) / len2, 0.0, 1.0);
}

PlannedTorqueWorkspace::PlannedTorqueWorkspace(const Model& model)
    : kin(model), ne(model), Jc(3, model.nq()), zero(Eigen::VectorXd::Zero(model.nq())) {}

void plannedTorqueAt(const Model& model, const gait::GaitLimits& limits, const gait::GaitSample& s,
                     const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                     const Eigen::Ref<const Eigen::VectorXd>& q_ddot, PlannedTorqueWorkspace& ws,
                     Eigen::Ref<Eigen::VectorXd> tau, Eigen::Vector3d* p_WZmpMultibody) {
  const Side base = s.stance, other = otherSide(base);
  forwardKinematicsFixedFoot(model, q, base, s.sole(base), ws.kin);
  newtonEulerFixedFoot(model, ws.kin, q_dot, q_ddot, base, ws.ne);
  const double weight_N = model.total_mass_kg * 9.81;
  const Eigen::Vector3d f_pendulum_W = model.total_mass_kg * (s.a_WCog + Eigen::Vector3d(0.0, 0.0, 9.81));
  const bool jumped = (ws.ne.ground.f_W - f_pendulum_W).norm() > kMaxGroundForceMismatch * weight_N;
  if (jumped) newtonEulerFixedFoot(model, ws.kin, ws.zero, ws.zero, base, ws.ne);  // static torques
  tau = ws.ne.tau;
  if (p_WZmpMultibody != nullptr && jumped) {
    *p_WZmpMultibody = s.p_WZmpRef;
  } else if (p_WZmpMultibody != nullptr) {
    // Ground wrench in the stance sole's axes, moment about the sole origin.
    const Pose& X_WS = s.sole(base);
    const Eigen::Vector3d f_S = X_WS.R.transpose() * ws.ne.ground.f_W;
    const Eigen::Vector3d n_S =
        X_WS.R.transpose() * (ws.ne.ground.n_W + (ws.ne.ground.p_W - X_WS.p).cross(ws.ne.ground.f_W));
    *p_WZmpMultibody =
        f_S.z() > 1e-9 ? X_WS * Eigen::Vector3d(-n_S.y() / f_S.z(), n_S.x() / f_S.z(), 0.0) : Eigen::Vector3d(s.p_WZmpRef);
  }
  if (s.phase == gait::SupportPhase::dsp) {
    // The other foot carries its share of the vertical load at its centre (no moment there):
    // tau = tau_NE - J_c^T f_other, J_c the F-Jacobian (base foot held) of that point.
    const double alpha = leftLoadFraction(limits, s);
    const double share = other == Side::Left ? alpha : 1.0 - alpha;
    const Eigen::Vector2d c = limits.footCenter(other);
    const Eigen::Vector3d p_c = s.sole(other) * Eigen::Vector3d(c.x(), c.y(), 0.0);
    pointJacobian(model, ws.kin, model.legs[index(other)].foot_body, p_c, JacobianRoot::fixedFoot(base),
                  JacobianRows::Position, ws.Jc);
    tau.noalias() -= ws.Jc.transpose() * (share * ws.ne.ground.f_W);
  }
}

std::vector<Eigen::VectorXd> plannedTorques(const Model& model, const gait::GaitLimits& limits,
                                            const gait::GaitTrajectory& gait, const std::vector<Eigen::VectorXd>& q,
                                            std::vector<Eigen::Vector3d>* p_WZmpMultibody) {
  const std::size_t n = gait.samples.size();
  if (q.size() != n || n < 3)
    throw std::invalid_argument("plannedTorques: " + std::to_string(q.size()) + " postures for " + std::to_string(n) +
                                " gait samples (need equal counts, at least 3)");
  const double dt = gait.dt_s;
  PlannedTorqueWorkspace ws(model);
  std::vector<Eigen::VectorXd> tau(n, Eigen::VectorXd::Zero(model.nq()));
  Eigen::VectorXd qd(model.nq()), qdd(model.nq());
  if (p_WZmpMultibody != nullptr) p_WZmpMultibody->assign(n, Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = std::clamp<std::size_t>(k, 1, n - 2);  // end samples copy their neighbours
    qd = (q[a + 1] - q[a - 1]) / (2.0 * dt);
    qdd = (q[a + 1] - 2.0 * q[a] + q[a - 1]) / (dt * dt);
    plannedTorqueAt(model, limits, gait.samples[k], q[k], qd, qdd, ws, tau[k],
                    p_WZmpMultibody != nullptr ? &(*p_WZmpMultibody)[k] : nullptr);
  }
  return tau;
}

}  // namespace walk::control
