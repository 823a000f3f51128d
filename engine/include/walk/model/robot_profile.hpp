#pragma once
// A robot profile: what a URDF does not say about how the robot walks, as data (docs/ROBOTS.md).
// It is the optional YAML file `<urdf stem>.profile.yaml` beside the URDF; everything it leaves out
// is derived from the model (walk-model reports the derived values). No code compares robot names.
#include <limits>
#include <string>
#include <vector>

namespace walk {

// Defaults of footstep and route requests (the server's walk requests); NaN = derive from the leg.
struct RobotRequestDefaults {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double step_time_s = kUnset;
  double dsp_time_s = kUnset;
  double swing_height_m = kUnset;
  double initial_dsp_s = kUnset;
  double final_dsp_s = kUnset;
  double cog_height_m = kUnset;   // constant COG height above the soles
};

struct RobotProfile {
  std::string path;                        // the file read; empty when the robot has none
  // Frames (hands) that follow the COG in the whole-body IK when the controller is not told
  // otherwise (ControllerOptions::limb_frames_default).
  std::vector<std::string> hand_frames;
  // Chan & Dubey's direction switch of the weighted least-norm joint-limit weights (docs/IK.md).
  bool wln_direction_rule = false;
  // Landing drift correction of the walking controller when it is left to the default (-1) and
  // the stabiliser is on.
  bool landing_drift_correction = false;
  // Heel lift of the terrain gaits: the trailing heel lifts once the COG is this fraction of the
  // step behind it (NaN: the gait's default).
  double heel_lift_min_behind_fraction = std::numeric_limits<double>::quiet_NaN();
  // The closed loop's terrain gait (terrain_gait in the YAML; gait::closedLoopTerrainGaitOptions,
  // docs/ROBOTS.md). toe_roll: where the ground steps (stairs, blocks) and the trailing foot lifts
  // off far behind, the reference ZMP first crosses the trailing toe line and the heel lifts after
  // it (gait::toeRollStairsGaitOptions); elsewhere the gait is unchanged.
  bool toe_roll = false;
  // angular_momentum_row_on_stairs false: a walk with a high riser (gait::hasHighRiser: a step
  // changing height by more than 0.6 x the step-height limit) runs the controller's IK without the
  // L_z row of (3-39), the finger joints locked and the null-space posture objective
  // (gait::noMomentumRowPlannerOptions); every other walk keeps the row.
  bool angular_momentum_row_on_stairs = true;
  // How far a foot's toe may reach beyond an edge over a high drop (gait::GaitLimitFactors
  // max_toe_overhang_foot_lengths / toe_overhang_min_drop_fraction, toe_overhang in the YAML);
  // NaN: the factors' (no overhang). Whether a foot bears the robot with its toe in the air is the
  // foot's and the ankle's: the small robot's foot is half its leg long and walks its 4 cm steps down
  // only so; the adult's toe-roll stairs gait falls with it (docs/SCENARIOS.md "Toe over the edge").
  double toe_overhang_max_foot_lengths = std::numeric_limits<double>::quiet_NaN();
  double toe_overhang_min_drop_fraction = std::numeric_limits<double>::quiet_NaN();
  // A step down deeper than this x the leg length lands with the route planner's wider step-down
  // edge margin (RoutePlannerOptions::step_down_edge_margin_foot_lengths; step_down_edge_margin:
  // {min_drop_leg_fraction} in the YAML, gait::GaitLimits::wide_step_down_margin_min_drop_m); NaN:
  // only a high riser's drop does. How far the landing foot falls short of its target is the
  // position-servoed leg's: the adult's lands 7 mm short and its heel caught a block's edge with
  // the 5 mm margin; the small robot's 3 cm steps and stairs walk only with 5 mm
  // (docs/SCENARIOS.md "Step-down edge margin per robot").
  double step_down_margin_min_drop_leg_fraction = std::numeric_limits<double>::quiet_NaN();
  RobotRequestDefaults request;
  // Grid of the optimised-COG-height database (walk-plan cz-database): step length [m], step
  // (swing) height [m], step time [s]; empty: derived from the leg.
  std::vector<double> cz_grid_step_length_m, cz_grid_step_height_m, cz_grid_step_time_s;
};

// <folder of the URDF>/<stem of the URDF>.profile.yaml
std::string robotProfilePath(const std::string& urdf_path);

// Reads the profile beside `urdf_path`; a default profile (path empty) when there is none.
// Throws ModelError naming the file and the key when the file is not a valid profile.
RobotProfile loadRobotProfile(const std::string& urdf_path);

}  // namespace walk
