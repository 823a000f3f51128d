// The JSON report of scenario runs, one writer for every runner: the headless runner (walk-sim,
// runReport) and the runs over DDS on a walk-server (walk-scenarios, scenarioReport plus its own
// fields). Per run: the scenario, robot, verdict with every expectation, the measured outcome and
// timing; the headless runner adds the plan, the pattern generator, the mass error, the joint
// tracking (Table 7-4) and the knee torques. A suite report is {"runs": [...], "passed": all}.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "walk/scenario/expectations.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/scenario_run.hpp"

namespace walk::scenario {

// The fields every run has: scenario (`name`, as the run was asked for), source, description,
// robot, passed, summary, checks, outcome {fell, fall, completed, controller_failed,
// controller_error, timed_out, goal [x, y, yaw], final_feet_middle, final_heading_rad,
// goal_distance_m, mean_zmp_error_m, max_zmp_error_m, zmp_samples} and timing {sim_time_s,
// wall_time_s, real_time_factor}. wall_time_s: the run's wall-clock time (measured by the caller).
nlohmann::json scenarioReport(const std::string& name, const Scenario& s, const Verdict& v,
                              const RunOutcome& o, double wall_time_s);

// A headless run: scenarioReport plus steps, pattern, mass_error, timing {gait_duration_s,
// setup_s}, max_cog_z_accel_mps2, joint_tracking_mean_abs_error_rad, knee_torque_mean_abs_Nm.
// setup_s: the run's construction time.
nlohmann::json runReport(const ScenarioRun& run, double wall_time_s, double setup_s);

// A run that did not get going (a scenario that does not load, a runner error): passed false and
// the reason in summary and error.
nlohmann::json failedRunReport(const std::string& name, const std::string& source, const std::string& robot,
                               const std::string& error);

// {"runs": runs, "passed": every run's passed} written to `path` (2-space indented); throws
// std::runtime_error naming the path when it cannot be written.
void writeSuiteReport(const std::string& path, const std::vector<nlohmann::json>& runs);

}  // namespace walk::scenario
