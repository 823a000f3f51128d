// JSON report of a scenario run (report.hpp).
#include "walk/scenario/report.hpp"

namespace walk::scenario {

nlohmann::json runReport(const ScenarioRun& run, double wall_time_s, double setup_s) {
  using nlohmann::json;
  const Scenario& s = run.scenario();
  const RunOutcome o = run.outcome();
  const Verdict v = checkExpectations(s.expect, o);
  json checks = json::array();
  for (const ExpectationResult& r : v.results) {
    checks.push_back({{"name", r.name}, {"passed", r.passed}, {"measured", r.measured}, {"bound", r.bound},
                      {"detail", r.detail}});
  }
  const JointTracking t = run.jointTracking();
  json tracking = json::object();
  for (std::size_t i = 0; i < t.joint.size(); ++i) tracking[t.joint[i]] = t.mean_abs_error_rad[i];
  json j;
  j["scenario"] = s.name;
  j["source"] = s.source;
  j["description"] = s.description;
  j["robot"] = s.robot;
  j["passed"] = v.passed;
  j["summary"] = v.summary();
  j["checks"] = checks;
  j["steps"] = run.plan().steps.size();
  j["pattern"] = run.controller().options().pattern == control::PatternGenerator::Lqsi ? "lqsi" : "preview";
  j["mass_error"] = {{"fraction", s.mass_error.fraction}, {"seed", s.mass_error.seed},
                     {"planner_total_mass_ratio", run.plannerMassRatio()}};
  j["outcome"] = {{"fell", o.fell},
                  {"fall", o.fall_description},
                  {"completed", o.completed},
                  {"controller_failed", o.controller_failed},
                  {"controller_error", o.controller_error},
                  {"timed_out", o.timed_out},
                  {"goal", {o.goal.x_m, o.goal.y_m}},
                  {"final_feet_middle", {o.final_feet_middle.x(), o.final_feet_middle.y()}},
                  {"final_heading_rad", o.final_heading_rad},
                  {"goal_distance_m", (o.final_feet_middle - Eigen::Vector2d(o.goal.x_m, o.goal.y_m)).norm()},
                  {"mean_zmp_error_m", o.zmp_error.mean_m()},
                  {"max_zmp_error_m", o.zmp_error.max_m()},
                  {"zmp_samples", o.zmp_error.count()}};
  j["timing"] = {{"sim_time_s", o.sim_time_s},
                 {"gait_duration_s", run.gait().duration()},
                 {"wall_time_s", wall_time_s},
                 {"setup_s", setup_s},
                 {"real_time_factor", wall_time_s > 0 ? o.sim_time_s / wall_time_s : 0.0}};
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

}  // namespace walk::scenario
