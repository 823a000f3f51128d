// walk-sim height-sweep: the experiment of Fig. 4-25 (section 4.5.3) in Bullet. The flat walk of
// a height-sweep scenario with c_z = h0 + A sin(w t) (4-59) is walked with the LQSI and with the
// constant-height preview pattern, the maximum c_z acceleration A w^2 raised in steps until the
// robot falls (then bisected), for one or more feedback variants:
//   full  - ZMP feedback into the pattern + the stabiliser (the scenario runner's default),
//   zmp   - ZMP feedback into the pattern only (Fig. 4-5),
//   open  - the pattern alone, joint targets played back (the ADAMS experiment of 4.5.3).
// Each point also logs what dominates a fall: the pattern's own point-mass ZMP error (the true
// ZMP of the commanded COG path, c - c_ddot (c_z - p_z) / (g + c_z_ddot), against the pattern's
// model ZMP), the stance-foot tilt, the stabiliser's clamps, joint position / torque limits, the
// vertical ground force and how much of the commanded c_z acceleration Bullet's COG realises.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "walk/scenario/scenario.hpp"

namespace walk::sim_tool {

struct FeedbackVariant {
  std::string name;  // "full", "zmp", "open"
  bool zmp_feedback = true;
  bool stabiliser = true;
};
// Parses "full", "zmp", "open"; throws std::invalid_argument naming the value otherwise.
FeedbackVariant feedbackVariant(const std::string& name);

// Statistics of one walk, over the control cycles (SSP: single support cycles only).
struct SweepPointResult {
  double max_accel_mps2 = 0.0;       // requested A w^2
  double gait_max_accel_mps2 = 0.0;  // the gait's largest |c_z''|
  bool ok = false, fell = false;
  // The gait's max |c_z''| reaches g: at the top of a swing the commanded vertical ground force
  // m (g + c_z'') is <= 0, the pendulum model (and the ZMP) breaks down and the robot hops.
  bool hops = false;
  double end_time_s = 0.0;           // time of the fall / failure / end of the run
  std::string why;                   // fall or controller failure, or the set-up error
  double mean_zmp_error_m = 0.0;     // mean |measured - reference ZMP| (the runner's statistic)
  double mean_zmp_error_ssp_m = 0.0;
  double pattern_zmp_error_m = 0.0;      // mean |true point-mass ZMP of the commanded COG - model ZMP|
  double pattern_zmp_error_ssp_m = 0.0;
  double pattern_zmp_error_max_m = 0.0;
  double cz_accel_realised = 0.0;    // least-squares gain of Bullet's c_z'' on the commanded c_z''
  double min_vertical_force_ratio = 0.0;  // min ground force z / weight
  double max_stance_tilt_rad = 0.0;  // stance sole's tilt from the vertical (Bullet)
  double zmp_offset_clamped = 0.0;   // fraction of cycles: stabiliser's desired-ZMP offset at its cap
  double ankle_clamped = 0.0;        // fraction: an ankle correction at its clamp
  double foot_height_clamped = 0.0;  // fraction: a foot height correction at its clamp
  double joint_limit_fraction = 0.0; // fraction: a leg joint within 1 mrad of its position limit
  std::string joint_limit_joint;     // the leg joint most often there
  double torque_saturated_fraction = 0.0;  // fraction: a leg servo at its effort limit
  std::string torque_saturated_joint;
  // The last 0.3 s before the end (the fall): the same, for what dominated.
  double final_zmp_error_m = 0.0, final_pattern_zmp_error_m = 0.0, final_tilt_rad = 0.0;
  double final_ankle_clamped = 0.0, final_zmp_offset_clamped = 0.0, final_torque_saturated = 0.0,
         final_joint_limit = 0.0;

  nlohmann::json toJson() const;
};

// One walk of `base` (a scenario with height_sweep) at max c_z acceleration `accel`.
SweepPointResult runSweepPoint(const scenario::Scenario& base, scenario::PatternGenerator pattern,
                               const FeedbackVariant& variant, double accel_mps2);

struct SweepSettings {
  double from_mps2 = 1.0, to_mps2 = 14.0, step_mps2 = 1.0;
  int refine = 3;  // bisections between the last walked and the first failed acceleration
  std::vector<FeedbackVariant> variants;
};

// The whole experiment: prints each point, writes DIR/<robot>_height_sweep.json and .png.
// Returns the JSON written.
nlohmann::json runHeightSweep(const scenario::Scenario& base, const std::string& base_file,
                              const SweepSettings& settings, const std::string& out_dir);

}  // namespace walk::sim_tool
