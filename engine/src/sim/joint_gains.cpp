#include "walk/sim/joint_gains.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "walk/sim/world.hpp"

namespace walk::sim {

JointGains explicitServoGains(World& world, const GainParams& params) {
  hw::validateGainParams(params);
  const Model& model = world.model();
  const MultiBodyModel& mb = world.multibody();
  btMultiBody& m = *world.multibody().multibody;
  const int n_dof = m.getNumDofs();

  // The inverse mass matrix column by column: the articulated-body pass with dt = 0 caches the
  // articulated inertias (it changes no state), then each unit joint torque gives M^-1 e_j.
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  m.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, scratch_r, scratch_v, scratch_m, false, false, false);
  std::vector<btScalar> force(6 + n_dof, 0.0), accel(6 + n_dof, 0.0);

  // M^-1 restricted to the joints, column by column.
  const int n = model.nq();
  Eigen::MatrixXd M_inv(n, n);
  for (int link = 0; link < m.getNumLinks(); ++link) {
    std::fill(force.begin(), force.end(), 0.0);
    force[6 + m.getLink(link).m_dofOffset] = 1.0;
    m.calcAccelerationDeltasMultiDof(force.data(), accel.data(), scratch_r, scratch_v);
    for (int other = 0; other < m.getNumLinks(); ++other)
      M_inv(mb.q_index_of_link[other], mb.q_index_of_link[link]) = accel[6 + m.getLink(other).m_dofOffset];
  }

  JointGains g = servoGains(model, params);
  g.effective_inertia.resize(n);
  const double omega_max = params.max_step_phase / world.dt();
  for (int j = 0; j < n; ++j) {
    // Gershgorin: the eigenvalues of M^-1 K lie below max_i sum_j |M^-1_ij| K_j, so the row sum
    // (not just the diagonal) bounds how fast joint i can be driven by its own and coupled servos.
    const double row_sum = M_inv.row(j).cwiseAbs().sum();
    if (!(M_inv(j, j) > 0.0) || !std::isfinite(row_sum))
      throw std::logic_error("explicitServoGains: joint '" + model.bodies[Model::bodyOfQ(j)].joint_name +
                             "' has no positive inverse inertia");
    const double I = 1.0 / row_sum;
    const double kp = std::min(g.kp[j], I * omega_max * omega_max);
    g.effective_inertia[j] = I;
    g.kp[j] = kp;
    g.kd[j] = 2.0 * params.damping_ratio * std::sqrt(kp * I);
  }
  return g;
}

}  // namespace walk::sim
