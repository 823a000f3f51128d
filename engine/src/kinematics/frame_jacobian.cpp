#include "walk/kinematics/frame_jacobian.hpp"

#include "column_rules.hpp"
#include "walk/model/pose.hpp"

namespace walk {

namespace {

void checkIndex(const char* who, const char* what, int i, size_t count, const Model& model) {
  if (i < 0 || i >= static_cast<int>(count))
    throw std::invalid_argument(std::string(who) + ": " + what + " index " + std::to_string(i) +
                                " is out of range (robot '" + model.name + "' has " + std::to_string(count) + ")");
}

// Writes the nonzero linear rows (at lin_row) and/or angular rows (at ang_row) of the Jacobian
// of the point p_W fixed to body b; J is zero on entry.
template <bool kLinear, bool kAngular>
void pointRows(const Model& model, const KinematicsData& kin, int b, const Eigen::Vector3d& p_W,
               const JacobianRoot& root, Eigen::Ref<Eigen::MatrixXd>& J, int lin_row, int ang_row) {
  const int held = detail::heldFootBody(model, root, "pointJacobian");
  const int off = detail::jointColumnOffset(root);
  if (!root.isFixedFoot()) {
    // Root twist columns: v = v_R + w_R x (p - p_R).
    if constexpr (kLinear) {
      J.block<3, 3>(lin_row, 0).setIdentity();
      J.block<3, 3>(lin_row, 3) = -skew(p_W - kin.X_WB[0].p);
    }
    if constexpr (kAngular) J.block<3, 3>(ang_row, 3).setIdentity();
  }
  // Ancestors of the body: the cross-product columns (3-5), unless on the stance chain, where the
  // joint carries both the point and the held sole and so moves neither.
  for (int i = b; i != 0; i = model.bodies[i].parent) {
    if (detail::onStanceChain(model, held, i)) continue;
    const Eigen::Vector3d& z = kin.z_W[i];
    if constexpr (kLinear) J.template block<3, 1>(lin_row, off + i - 1) = z.cross(p_W - kin.X_WB[i].p);
    if constexpr (kAngular) J.template block<3, 1>(ang_row, off + i - 1) = z;
  }
  // F-form: stance-chain joints that do not carry the point move it about -z_i (3-7, 3-8).
  if (held >= 0) {
    for (int i = held; i != 0; i = model.bodies[i].parent) {
      if (model.inSubtree(i, b)) continue;
      const Eigen::Vector3d& z = kin.z_W[i];
      if constexpr (kLinear) J.template block<3, 1>(lin_row, off + i - 1) = -z.cross(p_W - kin.X_WB[i].p);
      if constexpr (kAngular) J.template block<3, 1>(ang_row, off + i - 1) = -z;
    }
  }
}

int rowCount(JacobianRows rows) { return rows == JacobianRows::Pose ? 6 : 3; }

}  // namespace

void detail::pointJacobianNonzeros(const Model& model, const KinematicsData& kin, int body, const Eigen::Vector3d& p_W,
                                   const JacobianRoot& root, Eigen::Ref<Eigen::MatrixXd> J, int lin_row, int ang_row) {
  if (lin_row >= 0 && ang_row >= 0)
    pointRows<true, true>(model, kin, body, p_W, root, J, lin_row, ang_row);
  else if (lin_row >= 0)
    pointRows<true, false>(model, kin, body, p_W, root, J, lin_row, 0);
  else
    pointRows<false, true>(model, kin, body, p_W, root, J, 0, ang_row);
}

void detail::chainOrientationNonzeros(const Model& model, const KinematicsData& kin, int body, const JacobianRoot& root,
                                      Eigen::Ref<Eigen::MatrixXd> J) {
  const int off = detail::jointColumnOffset(root);
  for (int i = body; i != 0; i = model.bodies[i].parent) J.block<3, 1>(0, off + i - 1) = kin.z_W[i];
}

void pointJacobian(const Model& model, const KinematicsData& kin, int body, const Eigen::Vector3d& p_W,
                   const JacobianRoot& root, JacobianRows rows, Eigen::Ref<Eigen::MatrixXd> J) {
  detail::checkJacobianSize("pointJacobian", J.rows(), J.cols(), rowCount(rows), root.nv(model));
  checkIndex("pointJacobian", "body", body, model.bodies.size(), model);
  J.setZero();
  detail::pointJacobianNonzeros(model, kin, body, p_W, root, J, rows == JacobianRows::Orientation ? -1 : 0,
                                rows == JacobianRows::Position ? -1 : (rows == JacobianRows::Pose ? 3 : 0));
}

void frameJacobian(const Model& model, const KinematicsData& kin, int frame, const JacobianRoot& root,
                   Eigen::Ref<Eigen::MatrixXd> J_WF) {
  detail::checkJacobianSize("frameJacobian", J_WF.rows(), J_WF.cols(), 6, root.nv(model));
  checkIndex("frameJacobian", "frame", frame, model.frames.size(), model);
  J_WF.setZero();
  detail::pointJacobianNonzeros(model, kin, model.frames[frame].body, kin.X_WF[frame].p, root, J_WF, 0, 3);
}

void framePositionJacobian(const Model& model, const KinematicsData& kin, int frame, const JacobianRoot& root,
                           Eigen::Ref<Eigen::MatrixXd> Jv_WF) {
  detail::checkJacobianSize("framePositionJacobian", Jv_WF.rows(), Jv_WF.cols(), 3, root.nv(model));
  checkIndex("framePositionJacobian", "frame", frame, model.frames.size(), model);
  Jv_WF.setZero();
  detail::pointJacobianNonzeros(model, kin, model.frames[frame].body, kin.X_WF[frame].p, root, Jv_WF, 0, -1);
}

void frameOrientationJacobian(const Model& model, const KinematicsData& kin, int frame, const JacobianRoot& root,
                              Eigen::Ref<Eigen::MatrixXd> Jw_WF) {
  detail::checkJacobianSize("frameOrientationJacobian", Jw_WF.rows(), Jw_WF.cols(), 3, root.nv(model));
  checkIndex("frameOrientationJacobian", "frame", frame, model.frames.size(), model);
  Jw_WF.setZero();
  detail::pointJacobianNonzeros(model, kin, model.frames[frame].body, kin.X_WF[frame].p, root, Jw_WF, -1, 0);
}

void chainOrientationJacobian(const Model& model, const KinematicsData& kin, int body, const JacobianRoot& root,
                              Eigen::Ref<Eigen::MatrixXd> J_RB) {
  detail::checkJacobianSize("chainOrientationJacobian", J_RB.rows(), J_RB.cols(), 3, root.nv(model));
  checkIndex("chainOrientationJacobian", "body", body, model.bodies.size(), model);
  J_RB.setZero();
  detail::chainOrientationNonzeros(model, kin, body, root, J_RB);
}

}  // namespace walk
