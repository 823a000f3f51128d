#include "walk/kinematics/cog_jacobian.hpp"

#include "column_rules.hpp"
#include "walk/model/pose.hpp"

namespace walk {

// Column of joint i (3-16..3-18): (M_a,i / M) z_i x (r_a,i - p_i) = z_i x (m_a r_a - m_a p_i) / M,
// where the affected part is the subtree of i (3-17), or, for a joint of the stance chain in the
// F-form, everything above the joint (the complement of the subtree) rotating about -z_i (3-18).
// The complement's mass and first moment are total minus subtree, so one pass over the
// accumulated quantities of KinematicsData serves both forms.
void cogJacobian(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                 Eigen::Ref<Eigen::MatrixXd> J_WCog) {
  detail::checkJacobianSize("cogJacobian", J_WCog.rows(), J_WCog.cols(), 3, root.nv(model));
  const int held = detail::heldFootBody(model, root, "cogJacobian");
  const int off = detail::jointColumnOffset(root);
  const double inv_M = 1.0 / model.total_mass_kg;
  const Eigen::Vector3d& first_moment_total = kin.accumulated_first_moment_W[0];
  if (!root.isFixedFoot()) {
    J_WCog.leftCols<3>().setIdentity();
    J_WCog.middleCols<3>(3) = -skew(kin.p_WCog - kin.X_WB[0].p);
  }
  const int n = static_cast<int>(model.bodies.size());
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector3d& z = kin.z_W[i];
    const Eigen::Vector3d& p_i = kin.X_WB[i].p;
    const double m_a = kin.accumulated_mass_kg[i];
    const Eigen::Vector3d& h_a = kin.accumulated_first_moment_W[i];
    if (detail::onStanceChain(model, held, i)) {
      const Eigen::Vector3d h_above = first_moment_total - h_a;  // first moment of everything above joint i
      const double m_above = model.total_mass_kg - m_a;
      J_WCog.block<3, 1>(0, off + i - 1) = -inv_M * z.cross(h_above - m_above * p_i);
    } else {
      J_WCog.block<3, 1>(0, off + i - 1) = inv_M * z.cross(h_a - m_a * p_i);
    }
  }
}

}  // namespace walk
