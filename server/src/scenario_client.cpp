#include "walk/server/scenario_client.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "walk/server/events.hpp"

#if __has_include("walk/plot/png_plot.hpp")
#include "walk/plot/png_plot.hpp"
#define WALK_SERVER_HAS_PLOT 1
#endif

namespace walk::server {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// ZmpErrorStats only accumulates: rebuild one with the walk's count, mean and max (one sample at
// the max, the others at the value that gives the mean).
scenario::ZmpErrorStats statsFrom(int count, double mean_m, double max_m) {
  scenario::ZmpErrorStats z;
  if (count <= 0) return z;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  z.add(o, Eigen::Vector3d(max_m, 0, 0));
  const double rest = count > 1 ? (mean_m * count - max_m) / (count - 1) : 0.0;
  for (int i = 1; i < count; ++i) z.add(o, Eigen::Vector3d(std::max(0.0, rest), 0, 0));
  return z;
}

}  // namespace

scenario::Waypoint scenarioGoal(const scenario::Scenario& s) {
  if (s.expect.goal) return *s.expect.goal;
  if (s.route) return s.route->waypoints.back();
  scenario::Waypoint w;
  if (!s.plan) return {s.start.x_m, s.start.y_m, s.start.yaw_rad};
  std::optional<gait::FootPlacement> l = s.plan->initial_left, r = s.plan->initial_right;
  for (const auto& st : s.plan->steps) (st.side == Side::Left ? l : r) = st.placement;
  if (l && r) {
    w.x_m = 0.5 * (l->x_m + r->x_m);
    w.y_m = 0.5 * (l->y_m + r->y_m);
    w.yaw_rad = l->yaw_rad;
  }
  return w;
}

ScenarioOverDds runScenarioOverDds(Client& client, const scenario::Scenario& s, const std::string& name, double timeout_s) {
  ScenarioOverDds out;
  out.name = name;
  const double t0 = now_s();
  client.takeWalkingStatus();
  client.takeFootstepStatus();
  LoadScenarioRequest load;
  load.name = name;
  auto reply = client.request(load, 30.0);
  if (!reply || !reply->accepted) {
    out.rejected = true;
    out.error = reply ? "load rejected: " + reply->reason : "no reply to the load within 30 s";
    return out;
  }
  CommandRequest run;
  run.command = command::kRun;
  reply = client.request(run, 60.0);
  if (!reply || !reply->accepted) {
    out.rejected = true;
    out.error = reply ? "run rejected: " + reply->reason : "no reply to the run within 60 s";
    return out;
  }
  scenario::RunOutcome& o = out.outcome;
  o.goal = scenarioGoal(s);
  bool ended = false;
  double t_end_sim = 0.0;
  WalkingStatusMsg last{};
  while (!ended && now_s() - t0 < timeout_s) {
    for (const auto& w : client.takeWalkingStatus()) {
      if (w.status == walking_status::kReplanned) out.replan_latencies_s.push_back(w.replan_latency_s);
      if (w.status == walking_status::kCompleted || w.status == walking_status::kFell || w.status == walking_status::kFailed ||
          w.status == walking_status::kAborted) {
        ended = true;
        last = w;
        t_end_sim = w.t_s;
        o.completed = w.status == walking_status::kCompleted;
        o.fell = w.status == walking_status::kFell;
        o.controller_failed = w.status == walking_status::kFailed;
        if (o.fell) o.fall_description = w.detail;
        if (o.controller_failed) o.controller_error = w.detail;
      }
    }
    for (const auto& f : client.takeFootstepStatus()) out.steps_completed += f.status == footstep_status::kCompleted;
    if (auto st = client.latestState(0.05)) {
      out.t_s.push_back(st->t_s);
      out.cog_planned.push_back(st->p_WCogPlanned);
      out.cog_actual.push_back(st->p_WCogActual);
      out.zmp_ref.push_back(st->p_WZmpRef);
      out.zmp_measured.push_back(st->zmp_measured_valid ? st->p_WZmpMeasured : Eigen::Vector3d::Constant(NAN));
    }
  }
  if (!ended) {
    o.timed_out = true;
    out.error = "no end of the walk within " + std::to_string(timeout_s) + " s of wall time";
  }
  o.zmp_error = statsFrom(last.zmp_error_samples, last.zmp_error_mean_m, last.zmp_error_max_m);
  // Settle, then measure the feet.
  std::optional<StateMsg> st;
  while (now_s() - t0 < timeout_s + 30.0) {
    st = client.latestState(1.0);
    if (!st || st->t_s >= t_end_sim + s.sim.settle_s) break;
    if (st->mode == robot_mode::kFallen) o.fell = true;
  }
  if (st) {
    o.final_feet_middle = 0.5 * (st->X_WSole[0].p + st->X_WSole[1].p).head<2>();
    const Eigen::Vector3d xl = st->X_WSole[0].R.col(0), xr = st->X_WSole[1].R.col(0);
    o.final_heading_rad = std::atan2(xl.y() + xr.y(), xl.x() + xr.x());
    o.sim_time_s = st->t_s;
    if (st->mode == robot_mode::kFallen) o.fell = true;
  }
  if (o.fell && o.fall_description.empty()) o.fall_description = "the server reports the robot fallen";
  out.verdict = scenario::checkExpectations(s.expect, o);
  out.wall_time_s = now_s() - t0;
  return out;
}

void writeScenarioPlot(const ScenarioOverDds& run, const std::string& path) {
#ifdef WALK_SERVER_HAS_PLOT
  std::vector<plot::Chart> panels;
  for (int axis = 0; axis < 2; ++axis) {
    plot::Chart c;
    c.title = run.name + (axis == 0 ? ": x" : ": y");
    c.x_label = "t [s]";
    c.y_label = axis == 0 ? "x [m]" : "y [m]";
    auto series = [&](const std::string& label, const std::vector<Eigen::Vector3d>& v) {
      plot::Series s{label, run.t_s, {}};
      for (const auto& p : v) s.y.push_back(p[axis]);
      return s;
    };
    c.series = {series("COG planned", run.cog_planned), series("COG actual (Bullet)", run.cog_actual),
                series("ZMP reference", run.zmp_ref), series("ZMP measured", run.zmp_measured)};
    if (run.t_s.size() >= 2) panels.push_back(std::move(c));
  }
  if (!panels.empty()) plot::writePng(path, panels);
#else
  (void)run;
  (void)path;
#endif
}

}  // namespace walk::server
