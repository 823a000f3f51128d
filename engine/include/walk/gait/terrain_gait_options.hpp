#pragma once
// Gait presets for walks over terrain (docs/IK.md "Per walk", docs/FOOTSTEP_PLAN.md "Small stairs:
// geometry"). Each option only acts where its terrain is: on flat ground both presets give the
// same gait as GaitOptions{} (no far-trailing lift-off, no ramp, no step down).
#include <string>

#include "walk/gait/gait_generator.hpp"

namespace walk::gait {

// Slopes: the trailing foot's heel lift (toe-off) and, on ramps, the slope-following swing. The
// adult's slope steps (0.2-0.25 m, under 0.9 foot lengths) lift the heel from half a foot length
// behind.
GaitOptions terrainGaitOptions(const std::string& robot_name);

// Stairs and blocks (and what the closed loop walks everywhere): terrainGaitOptions with the
// toe-off held longer into the swing (peak at 35 %, flat again at 85 %), the COG height over the
// HIGHER foot at a step down, descending within the leading step's SSP, capped at 0.96 x leg length.
GaitOptions stairsGaitOptions(const std::string& robot_name);

// What the closed loop (ScenarioRun, the server's session) walks with: stairsGaitOptions for the
// small robot; the defaults for the adult, whose heel lift (from half a foot length behind)
// triggers on its flat 0.2 m steps and raises the measured-ZMP error of adult_flat_10 in Bullet.
GaitOptions closedLoopGaitOptions(const std::string& robot_name);

}  // namespace walk::gait
