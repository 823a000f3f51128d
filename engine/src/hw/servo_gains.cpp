#include "walk/hw/servo_gains.hpp"

#include <stdexcept>

#include "walk/kinematics/robot_facts.hpp"

namespace walk::hw {

void validateGainParams(const GainParams& p) {
  if (!(p.saturation_error_rad > 0.0) || !(p.damping_time_s >= 0.0) || !(p.damping_ratio > 0.0) ||
      !(p.max_step_phase > 0.0))
    throw std::invalid_argument("servo gains: saturation_error_rad, damping_ratio, max_step_phase must be > 0 and "
                                "damping_time_s >= 0");
}

JointGains servoGains(const Model& model, const GainParams& params) {
  validateGainParams(params);
  JointGains g;
  g.kp.resize(model.nq());
  g.kd.resize(model.nq());
  for (int j = 0; j < model.nq(); ++j) {
    // Placeholder effort limits do not set the gains (robot_facts.hpp).
    g.kp[j] = servoEffortNm(model, Model::bodyOfQ(j)) / params.saturation_error_rad;
    g.kd[j] = g.kp[j] * params.damping_time_s;
  }
  return g;
}

}  // namespace walk::hw
