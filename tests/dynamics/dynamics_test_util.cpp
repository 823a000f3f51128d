#include "dynamics_test_util.hpp"

#include <algorithm>
#include <cmath>

#include "walk/model/urdf_loader.hpp"

namespace walk::test {

std::vector<NamedModel> dynamicsRobots() {
  std::vector<NamedModel> out;
  out.push_back({"test_biped", makeTestBiped()});
  out.push_back({"small", loadUrdf(robotUrdfPath("small"))});
  out.push_back({"adult", loadUrdf(robotUrdfPath("adult"))});
  return out;
}

Model withRotatedInertias(Model model, std::mt19937& rng) {
  for (Body& b : model.bodies) {
    const Eigen::Matrix3d R = randomPose(rng).R;
    const Eigen::Matrix3d I = R * b.I_Com_B * R.transpose();
    b.I_Com_B = 0.5 * (I + I.transpose());
  }
  model.finalize();
  return model;
}

Eigen::VectorXd randomVector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

Pose randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose X;
  X.R = rpy(0.5 * u(rng), 0.5 * u(rng), 3.0 * u(rng));
  X.p = {u(rng), u(rng), 0.2 * u(rng)};
  return X;
}

BulletAccelerations bulletForwardDynamics(const Model& model, sim::MultiBodyModel& mb, const Eigen::VectorXd& tau,
                                          const Eigen::Vector3d& g_W) {
  btMultiBody& m = *mb.multibody;
  const int n_links = m.getNumLinks();
  // Gravity is not part of the ABA: a btMultiBodyDynamicsWorld adds m g per link; do the same.
  for (int link = 0; link < n_links; ++link) m.addLinkForce(link, sim::toBullet(m.getLinkMass(link) * g_W));
  if (!mb.fixed_base) m.addBaseForce(sim::toBullet(m.getBaseMass() * g_W));
  for (int link = 0; link < n_links; ++link) m.addJointTorque(link, tau[mb.q_index_of_link[link]]);

  // With dt = 1 the ABA adds the accelerations to the velocities: read them as the difference.
  std::vector<double> v0(6 + n_links);
  const btVector3 w0 = m.getBaseOmega(), vb0 = m.getBaseVel();
  for (int link = 0; link < n_links; ++link) v0[link] = m.getJointVel(link);
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  m.computeAccelerationsArticulatedBodyAlgorithmMultiDof(1.0, scratch_r, scratch_v, scratch_m, false, false, false);

  BulletAccelerations out;
  out.q_ddot.resize(model.nq());
  for (int link = 0; link < n_links; ++link) {
    out.q_ddot[mb.q_index_of_link[link]] = m.getJointVel(link) - v0[link];
    m.setJointVel(link, v0[link]);
  }
  if (!mb.fixed_base) {
    out.base_alpha_W = sim::fromBullet(m.getBaseOmega() - w0);
    out.base_a_WCom = sim::fromBullet(m.getBaseVel() - vb0);
    m.setBaseOmega(w0);
    m.setBaseVel(vb0);
  }
  m.clearForcesAndTorques();
  return out;
}

double maxRelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double diff = 0.0, scale = 1e-300;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    diff = std::max(diff, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  return diff / scale;
}

}  // namespace walk::test
