#include "walk/kinematics/momentum.hpp"

#include <stdexcept>
#include <string>

namespace walk {

Momentum linkMomentum(const Model& model, const KinematicsData& kin, const BodyVelocityData& vel) {
  if (vel.w_WB.size() != model.bodies.size())
    throw std::invalid_argument("linkMomentum: BodyVelocityData was not built for robot '" + model.name + "'");
  Momentum h;
  const int n = static_cast<int>(model.bodies.size());
  for (int b = 0; b < n; ++b) {
    const Body& body = model.bodies[b];
    const Eigen::Matrix3d& R = kin.X_WB[b].R;
    const Eigen::Vector3d& w = vel.w_WB[b];
    const Eigen::Vector3d v_c = vel.v_WB[b] + w.cross(kin.p_WBcom[b] - kin.X_WB[b].p);  // COM velocity (2-24)
    const Eigen::Vector3d P_b = body.mass_kg * v_c;                                   // (2-29)
    h.P_W += P_b;                                                                     // (2-30)
    h.L_WG += R * (body.I_Com_B * (R.transpose() * w));                              // spin (2-32, 2-33)
    h.L_WG += (kin.p_WBcom[b] - kin.p_WCog).cross(P_b);                               // orbit (2-34)
  }
  return h;
}

Momentum linkMomentum(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                      const Eigen::Ref<const Eigen::VectorXd>& v, BodyVelocityData& vel) {
  bodyVelocities(model, kin, root, v, vel);
  return linkMomentum(model, kin, vel);
}

}  // namespace walk
