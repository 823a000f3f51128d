#include "walk/hw/sensor_readings.hpp"

namespace walk::hw {

FootCop footCop(const Pose& X_WA, const Pose& X_WS, const Eigen::Vector3d& f_A, const Eigen::Vector3d& tau_A) {
  const Pose X_SA = X_WS.inverse() * X_WA;
  const Eigen::Vector3d f_S = X_SA.R * f_A;
  const Eigen::Vector3d tau_S = X_SA.R * tau_A + X_SA.p.cross(f_S);  // moment about the sole origin
  FootCop out;
  out.normal_force_N = f_S.z();
  if (f_S.z() > 0.0) out.cop_W = X_WS * Eigen::Vector3d(-tau_S.y() / f_S.z(), tau_S.x() / f_S.z(), 0.0);
  else out.cop_W = X_WS.p;
  return out;
}

MeasuredZmp measuredZmp(const FootCop cops[2], const bool in_contact[2]) {
  MeasuredZmp out;
  double fz = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int s = 0; s < 2; ++s) {
    if (!in_contact[s] || cops[s].normal_force_N <= 0.0) continue;
    sum += cops[s].normal_force_N * cops[s].cop_W;
    fz += cops[s].normal_force_N;
  }
  if (fz > 0.0) {
    out.p_W = sum / fz;
    out.valid = true;
  }
  return out;
}

}  // namespace walk::hw
