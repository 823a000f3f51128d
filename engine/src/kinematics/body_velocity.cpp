#include "walk/kinematics/body_velocity.hpp"

#include "column_rules.hpp"

namespace walk {

BodyVelocityData::BodyVelocityData(const Model& model)
    : w_WB(model.bodies.size(), Eigen::Vector3d::Zero()), v_WB(model.bodies.size(), Eigen::Vector3d::Zero()) {}

void bodyVelocities(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                    const Eigen::Ref<const Eigen::VectorXd>& v, BodyVelocityData& data) {
  const int nv = root.nv(model);
  if (v.size() != nv)
    throw std::invalid_argument("bodyVelocities: v has " + std::to_string(v.size()) + " entries, expected " +
                                std::to_string(nv));
  if (data.w_WB.size() != model.bodies.size())
    throw std::invalid_argument("bodyVelocities: BodyVelocityData was not built for robot '" + model.name + "'");
  const int held = detail::heldFootBody(model, root, "bodyVelocities");
  const int off = detail::jointColumnOffset(root);
  const Eigen::Vector3d& p_R = kin.X_WB[0].p;
  if (held < 0) {
    data.v_WB[0] = v.head<3>();
    data.w_WB[0] = v.segment<3>(3);
  } else {
    const Eigen::Vector3d& p_S = kin.X_WF[model.legs[index(root.stance)].sole_frame].p;
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), v_S_joints = Eigen::Vector3d::Zero();
    for (int i = held; i != 0; i = model.bodies[i].parent) {
      const double qd = v[off + i - 1];
      w -= qd * kin.z_W[i];
      v_S_joints += qd * kin.z_W[i].cross(p_S - kin.X_WB[i].p);
    }
    data.w_WB[0] = w;
    data.v_WB[0] = -w.cross(p_S - p_R) - v_S_joints;
  }
  const int n = static_cast<int>(model.bodies.size());
  for (int b = 1; b < n; ++b) {
    const int p = model.bodies[b].parent;
    data.v_WB[b] = data.v_WB[p] + data.w_WB[p].cross(kin.X_WB[b].p - kin.X_WB[p].p);
    data.w_WB[b] = data.w_WB[p] + v[off + b - 1] * kin.z_W[b];
  }
}

}  // namespace walk
