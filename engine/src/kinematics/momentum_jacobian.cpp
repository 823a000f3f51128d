#include "walk/kinematics/momentum_jacobian.hpp"

#include "column_rules.hpp"
#include "walk/model/pose.hpp"

namespace walk {

MomentumData::MomentumData(const Model& model) : accumulated_inertia_G(model.bodies.size(), Eigen::Matrix3d::Zero()) {}

void accumulateInertia(const Model& model, const KinematicsData& kin, MomentumData& data) {
  if (data.accumulated_inertia_G.size() != model.bodies.size())
    throw std::invalid_argument("accumulateInertia: MomentumData was not built for robot '" + model.name + "'");
  const int n = static_cast<int>(model.bodies.size());
  for (int b = 0; b < n; ++b) {
    const Body& body = model.bodies[b];
    const Eigen::Matrix3d& R = kin.X_WB[b].R;
    Eigen::Matrix3d& I = data.accumulated_inertia_G[b];
    I.noalias() = R * body.I_Com_B * R.transpose();  // (2-32)
    // (3-24): parallel-axis shift from the link COM to the robot COG.
    const Eigen::Vector3d d = kin.p_WBcom[b] - kin.p_WCog;
    I.noalias() -= body.mass_kg * (d * d.transpose());
    I.diagonal().array() += body.mass_kg * d.squaredNorm();
  }
  // (3-30): accumulate leaves to root (all about the same point, so a plain sum).
  for (int b = n - 1; b >= 1; --b) data.accumulated_inertia_G[model.bodies[b].parent] += data.accumulated_inertia_G[b];
}

void momentumJacobians(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                       MomentumData& data, Eigen::Ref<Eigen::MatrixXd> J_P, Eigen::Ref<Eigen::MatrixXd> J_LG) {
  const int nv = root.nv(model);
  detail::checkJacobianSize("momentumJacobians (J_P)", J_P.rows(), J_P.cols(), 3, nv);
  detail::checkJacobianSize("momentumJacobians (J_LG)", J_LG.rows(), J_LG.cols(), 3, nv);
  const int held = detail::heldFootBody(model, root, "momentumJacobians");
  accumulateInertia(model, kin, data);
  const int off = detail::jointColumnOffset(root);
  const double M = model.total_mass_kg;
  const Eigen::Vector3d& c = kin.p_WCog;
  const Eigen::Matrix3d& I_total = data.accumulated_inertia_G[0];
  if (!root.isFixedFoot()) {
    J_P.leftCols<3>() = M * Eigen::Matrix3d::Identity();
    J_P.middleCols<3>(3) = -M * skew(c - kin.X_WB[0].p);
    J_LG.leftCols<3>().setZero();  // a translation carries no angular momentum about the COG
    J_LG.middleCols<3>(3) = I_total;
  }
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector3d& z = kin.z_W[i];
    const Eigen::Vector3d e = kin.X_WB[i].p - c;  // joint position relative to the COG
    const double m_sub = kin.accumulated_mass_kg[i];
    const Eigen::Vector3d f_sub = kin.accumulated_first_moment_W[i] - m_sub * c;  // m_a (r_a - c)
    const Eigen::Vector3d z_x_e = z.cross(e);
    if (detail::onStanceChain(model, held, i)) {
      // Everything above joint i (3-23, 3-36): mass M - m_a, first moment about c is -f_sub
      // (the whole robot's is zero), inertia I_total - I_a; it rotates about -z_i.
      const double m_above = M - m_sub;
      const Eigen::Matrix3d I_above = I_total - data.accumulated_inertia_G[i];
      J_P.block<3, 1>(0, off + i - 1) = z.cross(f_sub + m_above * e);
      J_LG.block<3, 1>(0, off + i - 1) = -(I_above * z) - f_sub.cross(z_x_e);
    } else {
      J_P.block<3, 1>(0, off + i - 1) = z.cross(f_sub - m_sub * e);                           // (3-22)
      J_LG.block<3, 1>(0, off + i - 1) = data.accumulated_inertia_G[i] * z - f_sub.cross(z_x_e);  // (3-35)
    }
  }
}

}  // namespace walk
