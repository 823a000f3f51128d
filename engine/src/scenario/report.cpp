// JSON report of scenario runs (report.hpp).
#include "walk/scenario/report.hpp"

#include <fstream>
#include <stdexcept>

namespace walk::scenario {

nlohmann::json scenarioReport(const std::string& name, const Scenario& s, const Verdict& v,
                              const RunOutcome& o, double wall_time_s) {
  using nlohmann::json;
  json checks = json::array();
  for (const ExpectationResult& r : v.results)
    checks.push_back({{"name", r.name}, {"passed", r.passed}, {"measured", r.measured}, {"bound", r.bound},
                      {"detail", r.detail}});
  json j;
  j["scenario"] = name;
  j["source"] = s.source;
  j["description"] = s.description;
  j["robot"] = s.robot;
  j["passed"] = v.passed;
  j["summary"] = v.summary();
  j["checks"] = checks;
  j["outcome"] = {{"fell", o.fell},
                  {"fall", o.fall_description},
                  {"completed", o.completed},
                  {"controller_failed", o.controller_failed},
                  {"controller_error", o.controller_error},
                  {"timed_out", o.timed_out},
                  {"goal", {o.goal.x_m, o.goal.y_m, o.goal.yaw_rad}},
                  {"final_feet_middle", {o.final_feet_middle.x(), o.final_feet_middle.y()}},
                  {"final_heading_rad", o.final_heading_rad},
                  {"goal_distance_m", (o.final_feet_middle - Eigen::Vector2d(o.goal.x_m, o.goal.y_m)).norm()},
                  {"mean_zmp_error_m", o.zmp_error.mean_m()},
                  {"max_zmp_error_m", o.zmp_error.max_m()},
                  {"zmp_samples", o.zmp_error.count()}};
  j["timing"] = {{"sim_time_s", o.sim_time_s},
                 {"wall_time_s", wall_time_s},
                 {"real_time_factor", wall_time_s > 0 ? o.sim_time_s / wall_time_s : 0.0}};
  return j;
}

nlohmann::json runReport(const ScenarioRun& run, double wall_time_s, double setup_s) {
  const Scenario& s = run.scenario();
  const RunOutcome o = run.outcome();
  nlohmann::json j = scenarioReport(s.name, s, checkExpectations(s.expect, o), o, wall_time_s);
  const JointTracking t = run.jointTracking();
  nlohmann::json tracking = nlohmann::json::object();
  for (std::size_t i = 0; i < t.joint.size(); ++i) tracking[t.joint[i]] = t.mean_abs_error_rad[i];
  j["steps"] = run.plan().steps.size();
  j["pattern"] = lqsi::patternGeneratorName(run.controller().options().pattern);
  j["mass_error"] = {{"fraction", s.mass_error.fraction}, {"seed", s.mass_error.seed},
                     {"planner_total_mass_ratio", run.plannerMassRatio()}};
  j["timing"]["gait_duration_s"] = run.gait().duration();
  j["timing"]["joint_velocity"] = run.timingNote();  // the re-timing for the velocity limits ("" none)
  j["timing"]["setup_s"] = setup_s;
  j["max_cog_z_accel_mps2"] = run.maxCogZAccel_mps2();
  j["joint_tracking_mean_abs_error_rad"] = tracking;
  const KneeTorque kt = run.kneeTorque();
  j["knee_torque_mean_abs_Nm"] = {{"whole_gait", kt.mean_abs_Nm},
                                  {"steps", kt.mean_abs_steps_Nm},
                                  {"support", kt.mean_abs_support_Nm},
                                  {"swing", kt.mean_abs_swing_Nm},
                                  {"cycles", kt.samples}};
  return j;
}

nlohmann::json failedRunReport(const std::string& name, const std::string& source, const std::string& robot,
                               const std::string& error) {
  return {{"scenario", name}, {"source", source}, {"robot", robot}, {"passed", false},
          {"summary", error},  {"error", error}};
}

void writeSuiteReport(const std::string& path, const std::vector<nlohmann::json>& runs) {
  bool passed = true;
  for (const nlohmann::json& r : runs) passed = passed && r.value("passed", false);
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the report");
  out << nlohmann::json{{"runs", runs}, {"passed", passed}}.dump(2) << "\n";
  if (!out) throw std::runtime_error(path + ": writing the report failed");
}

}  // namespace walk::scenario
