#include "walk/gait/terrain_gait_options.hpp"

namespace walk::gait {

GaitOptions terrainGaitOptions(const std::string& robot_name) {
  GaitOptions o;
  o.heel_lift.enabled = true;
  if (robot_name == "adult") o.heel_lift.min_behind_fraction = 0.5;
  o.swing.follow_slope = true;
  return o;
}

GaitOptions stairsGaitOptions(const std::string& robot_name) {
  GaitOptions o = terrainGaitOptions(robot_name);
  o.heel_lift.peak_fraction = 0.35;
  o.heel_lift.end_fraction = 0.85;
  o.cog_height.step_down_over_higher_foot = true;
  o.cog_height.landing_descent_in_ssp = true;
  o.cog_height.reach_cap_fraction = 0.96;
  return o;
}

GaitOptions closedLoopGaitOptions(const std::string& robot_name) {
  if (robot_name == "adult") return GaitOptions{};
  return stairsGaitOptions(robot_name);
}

}  // namespace walk::gait
