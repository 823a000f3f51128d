// Building the optimised-COG-height database over a grid (see cz_database_build.hpp).
#include "walk/cog_opt/cz_database_build.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "walk/cog_opt/cz_optimizer.hpp"

namespace walk::cog_opt {

gait::FootstepPlan canonicalWalk(const gait::GaitLimits& limits, const CzQuery& q, double dsp_fraction) {
  gait::FootstepPlan plan;
  plan.robot = limits.robot;
  plan.defaults.step_time_s = q.step_time_s;
  plan.defaults.dsp_time_s = dsp_fraction * q.step_time_s;
  plan.defaults.swing_height_m = q.step_height_m;
  plan.defaults.initial_dsp_s = q.step_time_s;
  plan.defaults.final_dsp_s = 0.5 * q.step_time_s;
  plan.cog_height.mode = gait::CogHeightMode::constant;
  plan.cog_height.height_m = 0.9 * limits.zero_posture_cog_height_m;  // only the IK's starting posture
  const double yl = limits.p_PelvisLeftSole_xy.y(), yr = limits.p_PelvisRightSole_xy.y();
  plan.initial_left = gait::FootPlacement{0.0, yl, 0.0, 0.0};
  plan.initial_right = gait::FootPlacement{0.0, yr, 0.0, 0.0};
  gait::FootstepPlanStep right, left;
  right.side = Side::Right;
  right.placement = {q.step_length_m, yr, 0.0, 0.0};
  left.side = Side::Left;
  left.placement = {2.0 * q.step_length_m, yl, 0.0, 0.0};
  plan.steps = {right, left};
  return plan;
}

CzConstantScan bestConstantCz(CzPipeline& pipe, double h, double lo_fraction, double coarse, double fine) {
  CzConstantScan s;
  s.best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> cz(static_cast<std::size_t>(pipe.samples()));
  auto scan = [&](double lo, double hi, double step) {
    for (double f = lo; f <= hi + 1e-12; f += step) {
      std::fill(cz.begin(), cz.end(), f * h);
      ++s.evaluations;
      const CzEvaluation& e = pipe.evaluate(cz);
      if (e.ok && e.cost < s.best_cost) s.best_cost = e.cost, s.best_cz_m = f * h;
    }
  };
  scan(lo_fraction, 1.0, coarse);
  if (!std::isfinite(s.best_cost))
    throw std::runtime_error("no constant c_z between " + std::to_string(lo_fraction * h) + " and " + std::to_string(h) +
                             " m is feasible for this walk");
  const double c = s.best_cz_m / h;
  scan(c - coarse + fine, std::min(1.0, c + coarse - fine), fine);
  return s;
}

std::vector<CzKnot> normalisedKnots(const gait::SupportSchedule& schedule) {
  const std::vector<double> kt = profileKnotTimes(schedule);
  const auto& iv = schedule.intervals();
  std::vector<CzKnot> out;
  out.push_back({0, 0.0});
  std::size_t j = 0;
  for (std::size_t i = 1; i < kt.size(); ++i) {
    while (j + 1 < iv.size() && kt[i] > iv[j].t1_s + 1e-9) ++j;
    out.push_back({static_cast<int>(j), (kt[i] - iv[j].t0_s) / iv[j].duration()});
  }
  return out;
}

CzDatabase::Robot buildCzDatabaseRobot(const Model& model, const std::string& name, const std::array<std::vector<double>, kCzAxes>& axes,
                                       double dsp_fraction, const std::function<void(int, int, const std::string&)>& progress) {
  CzDatabase::Robot r;
  r.name = name;
  r.dsp_fraction = dsp_fraction;
  r.axes = axes;
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(model);
  const int count = static_cast<int>(axes[0].size() * axes[1].size() * axes[2].size());
  r.entries.resize(static_cast<std::size_t>(count));
  int done = 0;
  for (std::size_t i = 0; i < axes[0].size(); ++i)
    for (std::size_t j = 0; j < axes[1].size(); ++j)
      for (std::size_t k = 0; k < axes[2].size(); ++k) {
        const CzQuery q{axes[0][i], axes[1][j], axes[2][k]};
        char where[160];
        std::snprintf(where, sizeof where, "robot '%s', step_length_m %.3f, step_height_m %.3f, step_time_s %.2f", name.c_str(),
                      q.step_length_m, q.step_height_m, q.step_time_s);
        try {
          const gait::FootstepPlan plan = canonicalWalk(limits, q, dsp_fraction);
          CzPipeline pipe(model, plan);
          const std::vector<CzKnot> knots = normalisedKnots(pipe.gait().schedule);
          if (r.knots.empty()) r.knots = knots;
          if (knots.size() != r.knots.size()) throw std::runtime_error("knot layout differs from the first grid point");
          const CzConstantScan best = bestConstantCz(pipe, limits.zero_posture_cog_height_m);
          const CzOptimizationResult opt = optimizeCz(pipe, best.best_cz_m);
          CzDatabaseEntry& e = r.entries[r.entryIndex(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k))];
          e.cz_m = opt.knot_cz_m;  // flat ground at z = 0: already above the initial ground
          e.best_constant_cz_m = best.best_cz_m;
          e.best_constant_cost = best.best_cost;
          e.optimised_cost = opt.cost_per_iteration.back();
          e.iterations = static_cast<int>(opt.cost_per_iteration.size()) - 1;
          ++done;
          if (progress) {
            char msg[320];
            std::snprintf(msg, sizeof msg, "%s: best constant %.4f m cost %.6g, optimised cost %.6g (%.2f%% less) in %d iterations",
                          where, e.best_constant_cz_m, e.best_constant_cost, e.optimised_cost,
                          100.0 * (e.best_constant_cost - e.optimised_cost) / e.best_constant_cost, e.iterations);
            progress(done, count, msg);
          }
        } catch (const std::exception& ex) {
          throw std::runtime_error(std::string("cz database: ") + where + ": " + ex.what());
        }
      }
  return r;
}

}  // namespace walk::cog_opt
