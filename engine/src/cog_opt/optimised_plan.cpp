// Plan with optimised COG height from the database (see optimised_plan.hpp).
#include "walk/cog_opt/optimised_plan.hpp"

#include "walk/model/data_dir.hpp"

#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "walk/cog_opt/cz_optimizer.hpp"
#include "walk/gait/support_schedule.hpp"

namespace walk::cog_opt {

std::vector<CzQuery> stepQueries(const gait::FootstepPlan& plan, const gait::GaitLimits& limits) {
  gait::FootPlacement feet[2];
  feet[0] = plan.initial_left.value_or(gait::FootPlacement{limits.p_PelvisLeftSole_xy.x(), limits.p_PelvisLeftSole_xy.y(), 0.0, 0.0});
  feet[1] = plan.initial_right.value_or(gait::FootPlacement{limits.p_PelvisRightSole_xy.x(), limits.p_PelvisRightSole_xy.y(), 0.0, 0.0});
  std::vector<CzQuery> out;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const gait::FootstepPlanStep& s = plan.steps[i];
    const gait::FootPlacement& other = feet[s.side == Side::Left ? 1 : 0];
    const double dx = s.placement.x_m - other.x_m, dy = s.placement.y_m - other.y_m;
    const gait::StepTiming t = plan.timing(i);
    out.push_back({std::abs(dx * std::cos(other.yaw_rad) + dy * std::sin(other.yaw_rad)), t.swing_height_m, t.step_time_s});
    feet[s.side == Side::Left ? 0 : 1] = s.placement;
  }
  return out;
}

gait::FootstepPlan optimisedHeightPlan(const gait::FootstepPlan& plan, const gait::GaitLimits& limits, const CzLookup& lookup) {
  const std::size_t m = plan.steps.size();
  if (m == 0) throw std::invalid_argument("optimisedHeightPlan: the plan has no steps");
  const CzDatabase::Robot& db = lookup.robot();
  const std::vector<CzQuery> queries = stepQueries(plan, limits);
  const auto nk = static_cast<std::size_t>(lookup.knots());
  std::vector<std::vector<double>> per_step(m, std::vector<double>(nk));
  for (std::size_t i = 0; i < m; ++i) {
    try {
      lookup.lookup(queries[i], per_step[i]);
    } catch (const std::out_of_range& e) {
      throw std::out_of_range("step " + std::to_string(i) + ": " + e.what());
    }
  }
  const gait::SupportSchedule schedule(plan);
  const auto& iv = schedule.intervals();
  if (iv.size() != 2 * m + 2) throw std::logic_error("optimisedHeightPlan: unexpected support schedule");
  const double ground = 0.5 * ((plan.initial_left ? plan.initial_left->z_m : 0.0) + (plan.initial_right ? plan.initial_right->z_m : 0.0));
  // Canonical intervals: 0 initial DSP, 1/2 SSP/DSP of its first step, 3/4 of its second, 5 final.
  std::vector<double> kt, kc;
  auto add = [&](std::size_t plan_interval, const CzKnot& knot, double cz) {
    const gait::SupportInterval& in = iv[plan_interval];
    const double t = knot.interval == 0 && knot.fraction == 0.0 ? 0.0 : in.t0_s + knot.fraction * in.duration();
    if (!kt.empty() && !(t > kt.back())) return;
    kt.push_back(t);
    kc.push_back(ground + cz);
  };
  for (std::size_t k = 0; k < nk; ++k)
    if (db.knots[k].interval == 0) add(0, db.knots[k], per_step[0][k]);
  for (std::size_t i = 0; i < m; ++i) {
    for (int phase = 0; phase < 2; ++phase) {  // 0: SSP, 1: DSP after the step
      const int first = 1 + phase, second = 3 + phase;
      for (std::size_t k = 0; k < nk; ++k) {
        const CzKnot& knot = db.knots[k];
        if (knot.interval != first) continue;
        // The same knot of the canonical second step (same fraction, same position in its list).
        std::size_t k2 = k;
        while (k2 < nk && !(db.knots[k2].interval == second && std::abs(db.knots[k2].fraction - knot.fraction) < 1e-9)) ++k2;
        if (k2 == nk) throw std::logic_error("optimisedHeightPlan: canonical steps have different knot layouts");
        double cz;
        if (m == 1) cz = phase == 0 ? per_step[i][k] : per_step[i][k2];
        else if (i == 0) cz = per_step[i][k];
        else if (i + 1 == m) cz = per_step[i][k2];
        else cz = 0.5 * (per_step[i][k] + per_step[i][k2]);
        add(1 + 2 * i + static_cast<std::size_t>(phase), knot, cz);
      }
    }
  }
  for (std::size_t k = 0; k < nk; ++k)
    if (db.knots[k].interval >= 5) add(iv.size() - 1, db.knots[k], per_step[m - 1][k]);
  return toProfilePlan(plan, kt, kc);
}

std::shared_ptr<const CzDatabase> sharedCzDatabase(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const CzDatabase>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = loaded.find(path); it != loaded.end()) return it->second;
  if (!std::filesystem::exists(path))
    throw std::runtime_error("the COG-height database '" + path +
                             "' does not exist (build it with: walk-plan cz-database --out <folder>)");
  auto db = std::make_shared<const CzDatabase>(loadCzDatabase(path));
  loaded.emplace(path, db);
  return db;
}

std::string defaultCzDatabasePath() { return dataDir() + "/scenarios/cz_database/cz_database.json"; }

gait::FootstepPlan resolveOptimisedHeight(const gait::FootstepPlan& plan, const gait::GaitLimits& limits) {
  if (plan.cog_height.mode != gait::CogHeightMode::optimised) return plan;
  const std::string prefix = "cog_height mode 'optimised': ";
  const std::string path = plan.cog_height.database.empty() ? defaultCzDatabasePath() : plan.cog_height.database;
  std::shared_ptr<const CzDatabase> db;
  try {
    db = sharedCzDatabase(path);
  } catch (const std::exception& e) {
    throw gait::PlanError(-1, prefix + e.what());
  }
  const CzDatabase::Robot* robot = nullptr;
  try {
    robot = &db->robot(plan.robot);
  } catch (const std::exception& e) {
    throw gait::PlanError(-1, prefix + "database '" + path + "': " + e.what());
  }
  const CzLookup lookup(*robot);
  try {
    return optimisedHeightPlan(plan, limits, lookup);
  } catch (const std::out_of_range& e) {
    // "step i: cz database 'adult': step_time_s = 3 is outside the grid [1.5, 2.5]"
    const std::string what = e.what();
    int step = -1;
    if (what.rfind("step ", 0) == 0) step = std::atoi(what.c_str() + 5);
    throw gait::PlanError(step, prefix + what + " (database '" + path + "')");
  } catch (const std::invalid_argument& e) {
    throw gait::PlanError(-1, prefix + e.what());
  }
}

}  // namespace walk::cog_opt
