#pragma once
// The capability envelope a robot profile states (`envelope:` in `<urdf stem>.profile.yaml`,
// docs/ROBOTS.md), measured by a campaign (docs/SCENARIOS.md "Capability envelope"). NaN: not
// stated (gait::gaitLimitsFromModel derives it from the model).
#include <limits>
#include <string>

namespace walk {

struct RobotEnvelopeProfile {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double max_step_up_m = kUnset;             // largest height gained in one step
  double max_step_down_m = kUnset;           // largest height lost in one step
  double max_ramp_deg = kUnset;              // steepest ramp (sole tilt), up or down
  double min_tread_m = kUnset;               // shortest level support along the walking direction
  double min_overhead_clearance_m = kUnset;  // lowest underside above the support walked under
  double max_mean_zmp_error_m = kUnset;      // a walk's bound on the mean |measured - reference ZMP|
};

// The `envelope:` of a profile file (RobotProfile::path); all unset for "" or a profile without
// one. Throws ModelError naming the file and the key (loadRobotProfile checks it at load time).
RobotEnvelopeProfile loadRobotEnvelope(const std::string& profile_path);

}  // namespace walk
