// Checking a run against a scenario's expectations (expectations.hpp).
#include "walk/scenario/expectations.hpp"

#include <cstdio>

namespace walk::scenario {

namespace {

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

std::string Verdict::summary() const {
  std::string s;
  for (const ExpectationResult& r : results) {
    if (r.passed) continue;
    if (!s.empty()) s += "; ";
    s += r.name + ": " + r.detail;
  }
  return s.empty() ? "all expectations met" : s;
}

Verdict checkExpectations(const Expectations& e, const RunOutcome& o) {
  Verdict v;
  auto add = [&](ExpectationResult r) {
    v.passed = v.passed && r.passed;
    v.results.push_back(std::move(r));
  };
  if (e.no_fall) {
    ExpectationResult r{"no_fall", !o.fell, o.fell ? 1.0 : 0.0, 0.0, ""};
    r.detail = o.fell ? "fell: " + o.fall_description : "did not fall";
    add(r);
  }
  if (e.complete) {
    const bool ok = o.completed && !o.controller_failed;
    ExpectationResult r{"complete", ok, ok ? 1.0 : 0.0, 1.0, ""};
    if (ok) r.detail = "executed the whole gait";
    else if (o.controller_failed) r.detail = "the controller stopped: " + o.controller_error;
    else if (o.timed_out) r.detail = "timed out before the gait's end";
    else r.detail = fmt("stopped at t = %.3f s before the gait's end", o.sim_time_s);
    add(r);
  }
  {
    const double d = (o.final_feet_middle - Eigen::Vector2d(o.goal.x_m, o.goal.y_m)).norm();
    ExpectationResult r{"goal", d <= e.goal_tolerance_m, d, e.goal_tolerance_m, ""};
    r.detail = fmt("feet middle (%.3f, %.3f) m is ", o.final_feet_middle.x(), o.final_feet_middle.y()) +
               fmt("%.3f m from the goal (%.3f, ", d, o.goal.x_m) + fmt("%.3f) m, tolerance ", o.goal.y_m) +
               fmt("%.3f m", e.goal_tolerance_m);
    add(r);
  }
  if (e.max_mean_zmp_error_m) {
    const bool have = o.zmp_error.count() > 0;
    const double m = o.zmp_error.mean_m();
    ExpectationResult r{"mean_zmp_error", have && m <= *e.max_mean_zmp_error_m, m, *e.max_mean_zmp_error_m, ""};
    r.detail = have ? fmt("mean |measured - reference ZMP| %.4f m (bound %.4f m, %.0f samples)", m,
                          *e.max_mean_zmp_error_m, o.zmp_error.count())
                    : std::string("no valid measured-ZMP sample");
    add(r);
  }
  if (e.max_zmp_error_m) {
    const bool have = o.zmp_error.count() > 0;
    const double m = o.zmp_error.max_m();
    ExpectationResult r{"max_zmp_error", have && m <= *e.max_zmp_error_m, m, *e.max_zmp_error_m, ""};
    r.detail = have ? fmt("max |measured - reference ZMP| %.4f m (bound %.4f m)", m, *e.max_zmp_error_m)
                    : std::string("no valid measured-ZMP sample");
    add(r);
  }
  return v;
}

}  // namespace walk::scenario
