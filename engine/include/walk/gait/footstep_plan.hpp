// A footstep plan: where each foot lands, with timing and the COG-height mode (format in
// docs/FOOTSTEP_PLAN.md). Parsed from YAML; geometric validation against the robot is in
// plan_validation.hpp.
//
// A step's (x, y, z, yaw) is the pose of the sole frame (l_sole / r_sole: the point on the
// bottom of the foot straight under the ankle) in the world; the foot's tilt follows the
// terrain surface there.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "walk/model/model.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::gait {

// A rejected plan: what() names the step (when there is one), the field and the reason, e.g.
// "step 3: field 'yaw' is NaN". step is -1 for plan-level problems.
struct PlanError : std::runtime_error {
  PlanError(int step_index, const std::string& message);
  int step = -1;
};

struct StepTiming {
  double step_time_s = 0.5;      // SSP + the DSP that follows it
  double dsp_time_s = 0.1;       // double support after the step lands
  double swing_height_m = 0.02;  // swing-foot rise above the higher of start/end (and terrain)
};

struct PlanDefaults : StepTiming {
  double initial_dsp_s = 1.0;  // standing, then shifting the weight onto the first stance foot
  double final_dsp_s = 1.0;    // settling between the feet after the last step
};

// optimised: a request for the optimised COG height of chapter 5 from a database of optimised
// profiles (docs/COG_HEIGHT_OPT.md). The gait cannot resolve it (it does not depend on cog_opt):
// whoever builds the gait turns it into a `profile` with walk::cog_opt::resolveOptimisedHeight
// first; the GaitGenerator rejects a plan that still asks for it.
enum class CogHeightMode { constant, terrain, profile, optimised };
const char* cogHeightModeName(CogHeightMode mode);

struct CogHeightSpec {
  CogHeightMode mode = CogHeightMode::constant;
  // constant: c_z - (initial ground height), fixed for the whole walk;
  // terrain: nominal c_z above the support ground height.
  double height_m = 0.0;
  // terrain: duration of each 9th-degree height change (at least the DSP it starts in).
  double smoothing_s = 0.4;
  // profile: (t_s, c_z_m) knots, t strictly increasing, joined by 9th-degree blends.
  std::vector<std::pair<double, double>> profile;
  // optimised: path of the COG-height database (cz_database.json); "" = the shipped
  // scenarios/cz_database/cz_database.json. A relative path in a file is made relative to it.
  std::string database;
};

struct FootPlacement {
  double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
};

struct FootstepPlanStep {
  Side side = Side::Left;  // the foot that moves
  FootPlacement placement;
  std::optional<double> step_time_s, dsp_time_s, swing_height_m;
  std::optional<double> cog_height_m;  // terrain mode: nominal height for this step's support
};

struct FootstepPlan {
  std::string robot;  // "small", "adult", ...
  PlanDefaults defaults;
  CogHeightSpec cog_height;
  // Initial feet; unset: beside each other at the zero-posture sole positions (GaitLimits).
  std::optional<FootPlacement> initial_left, initial_right;
  std::vector<FootstepPlanStep> steps;
  terrain::Terrain terrain;  // `terrain:` list or `terrain_file:` of the plan; flat by default

  // Timing of step i with the defaults filled in.
  StepTiming timing(std::size_t step_index) const;
};

// Parses a plan. Throws PlanError naming the step index and field ("step 3: field 'yaw' is NaN",
// "step 0: missing field 'side'", "cog_height: unknown mode 'foo'"). Structural checks only
// (fields present, finite, positive times, dsp < step time); the robot's limits are checked by
// validatePlan. base_dir resolves a relative terrain_file.
FootstepPlan parseFootstepPlan(const std::string& yaml_text, const std::string& base_dir = ".");
// From a file; errors are prefixed with the path.
FootstepPlan loadFootstepPlan(const std::string& path);

}  // namespace walk::gait
