// Where in a walk something happened, in the user's terms (walk_context.hpp).
#include "walk/scenario/walk_context.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace walk::scenario {
namespace {

struct StepFacts {
  int step = -1;                 // plan step concerned (-1: standing before the first)
  int n_steps = 0;
  Side side = Side::Left;        // the foot that moves at that step
  bool swinging = false;         // single support, the foot in the air
  Pose from, to;                 // the foot's sole before and after the step
  double stance_z_m = 0.0;       // the other foot's sole height
};

StepFacts stepFacts(const gait::GaitTrajectory& gait, const gait::FootstepPlan& plan, double t_s) {
  StepFacts f;
  const double t = std::clamp(t_s, 0.0, gait.duration());
  const gait::SupportState st = gait.schedule.at(t);
  f.n_steps = static_cast<int>(gait.footholds.size()) - 1;
  f.step = std::min(st.step, f.n_steps - 1);
  f.swinging = st.phase == gait::SupportPhase::ssp;
  if (f.step < 0) return f;
  const auto& before = gait.footholds[static_cast<std::size_t>(f.step)];
  const auto& after = gait.footholds[static_cast<std::size_t>(f.step + 1)];
  if (f.step < static_cast<int>(plan.steps.size())) {
    f.side = plan.steps[static_cast<std::size_t>(f.step)].side;
  } else {  // steps not given (a spliced gait): the foot whose foothold moves at this step
    const double moved_l = (after[0].p - before[0].p).norm(), moved_r = (after[1].p - before[1].p).norm();
    f.side = moved_l > moved_r ? Side::Left : moved_r > moved_l ? Side::Right : otherSide(st.stance);
  }
  f.from = before[static_cast<std::size_t>(index(f.side))];
  f.to = after[static_cast<std::size_t>(index(f.side))];
  f.stance_z_m = after[static_cast<std::size_t>(index(otherSide(f.side)))].p.z();
  return f;
}

std::string objectName(const terrain::Terrain& terrain, int object) {
  return object < 0 ? std::string("the ground") : "'" + terrain.objects()[static_cast<std::size_t>(object)].id + "'";
}

// Distance along the sole's heading from the sole point p (sole frame x offset x_S) backwards
// (direction -1) or forwards (+1) to where the support under it changes; < 0 when none within 5 cm.
double edgeDistance(const terrain::Terrain& terrain, const Pose& X, double x_S, double direction) {
  const Eigen::Vector3d p = X.p + X.R * Eigen::Vector3d(x_S, 0.0, 0.0);
  const Eigen::Vector3d d = direction * X.R.col(0);
  const int here = terrain.supportUnder(p.x(), p.y(), p.z() + 0.005).object;
  for (int mm = 1; mm <= 50; ++mm) {
    const Eigen::Vector3d q = p + 1e-3 * mm * d;
    const terrain::Terrain::Support s = terrain.supportUnder(q.x(), q.y(), p.z() + 0.05);
    if (s.object != here || std::abs(s.z_m - p.z()) > 0.003) return 1e-3 * mm;
  }
  return -1.0;
}

}  // namespace

std::string walkContext(const gait::GaitTrajectory& gait, const gait::FootstepPlan& plan, const terrain::Terrain& terrain,
                        const gait::GaitLimits& limits, double t_s) {
  if (gait.samples.empty() || gait.footholds.size() < 2) return "before the walk";
  const StepFacts f = stepFacts(gait, plan, t_s);
  char buf[400];
  if (f.step < 0) return "in the initial double support, before the first step";
  const double dz = f.to.p.z() - f.from.p.z();
  const int from_obj = terrain.supportUnder(f.from.p.x(), f.from.p.y(), f.from.p.z() + 0.005).object;
  const int to_obj = terrain.supportUnder(f.to.p.x(), f.to.p.y(), f.to.p.z() + 0.005).object;
  std::string what;
  if (std::abs(dz) >= 0.005) {
    std::snprintf(buf, sizeof buf, "a step %s of %.1f cm from %s onto %s", dz > 0.0 ? "up" : "down", std::abs(dz) * 100.0,
                  objectName(terrain, from_obj).c_str(), objectName(terrain, to_obj).c_str());
    what = buf;
    // How close the landing sole is to the edge it crossed: its heel (step down: the riser
    // behind it) or its toe (step up: the riser ahead of the next step).
    const double heel = edgeDistance(terrain, f.to, limits.foot_min_S.x(), -1.0);
    const double toe = edgeDistance(terrain, f.to, limits.foot_max_S.x(), 1.0);
    if (heel >= 0.0 && (toe < 0.0 || heel <= toe)) {
      std::snprintf(buf, sizeof buf, ", its heel %.0f mm from an edge behind it", heel * 1e3);
      what += buf;
    } else if (toe >= 0.0) {
      std::snprintf(buf, sizeof buf, ", its toe %.0f mm from an edge ahead of it", toe * 1e3);
      what += buf;
    }
  } else {
    const double len = (f.to.p - f.from.p).head<2>().norm();
    std::snprintf(buf, sizeof buf, "a step of %.1f cm on %s", len * 100.0, objectName(terrain, to_obj).c_str());
    what = buf;
  }
  std::snprintf(buf, sizeof buf, "step %d of %d (the %s foot, %s): ", f.step + 1, f.n_steps, sideName(f.side),
                f.swinging ? "in the air" : "just landed");
  return buf + what;
}

std::string walkAdvice(const gait::GaitTrajectory& gait, const gait::FootstepPlan& plan, const gait::GaitLimits& limits,
                       double t_s) {
  if (gait.samples.empty() || gait.footholds.size() < 2) return "";
  const StepFacts f = stepFacts(gait, plan, t_s);
  if (f.step < 0) return "check the start pose and the first step";
  const double dz = f.to.p.z() - f.from.p.z();
  char buf[400];
  if (std::abs(dz) >= 0.005) {
    std::snprintf(buf, sizeof buf,
                  "the step %s is %.1f cm of the robot's %.1f cm limit: try a lower step, slower steps (step_time_s) "
                  "or the footholds farther from the edge (route edge_margin_m)",
                  dz > 0.0 ? "up" : "down", std::abs(dz) * 100.0, limits.max_step_up_m * 100.0);
    return buf;
  }
  return "try shorter (step_length_m) or slower (step_time_s) steps";
}

StepContexts stepContexts(const gait::GaitTrajectory& gait, const gait::FootstepPlan& plan,
                          const terrain::Terrain& terrain, const gait::GaitLimits& limits) {
  StepContexts c;
  c.before_first = walkContext(gait, plan, terrain, limits, 0.0);
  c.before_first_advice = walkAdvice(gait, plan, limits, 0.0);
  const std::size_t n = gait.footholds.size() >= 2 ? gait.footholds.size() - 1 : 0;
  c.in_air.resize(n);
  c.landed.resize(n);
  c.advice.resize(n);
  for (const gait::SupportInterval& iv : gait.schedule.intervals()) {  // two per step: its SSP, the DSP after it
    const int step = std::min(iv.step, static_cast<int>(n) - 1);
    if (step < 0) continue;
    const auto i = static_cast<std::size_t>(step);
    std::string& slot = iv.phase == gait::SupportPhase::ssp ? c.in_air[i] : c.landed[i];
    if (!slot.empty()) continue;
    const double t_mid_s = 0.5 * (iv.t0_s + iv.t1_s);
    slot = walkContext(gait, plan, terrain, limits, t_mid_s);
    if (c.advice[i].empty()) c.advice[i] = walkAdvice(gait, plan, limits, t_mid_s);
  }
  return c;
}

void StepContexts::describe(const gait::GaitTrajectory& gait, double t_s, char* out, std::size_t size) const {
  if (size == 0) return;
  out[0] = '\0';
  if (gait.samples.empty()) return;
  const gait::SupportState st = gait.schedule.at(std::clamp(t_s, 0.0, gait.duration()));
  const int step = std::min(st.step, static_cast<int>(in_air.size()) - 1);
  const std::string* context = &before_first;
  const std::string* what_to_change = &before_first_advice;
  if (step >= 0) {
    const auto i = static_cast<std::size_t>(step);
    context = st.phase == gait::SupportPhase::ssp ? &in_air[i] : &landed[i];
    if (context->empty()) context = st.phase == gait::SupportPhase::ssp ? &landed[i] : &in_air[i];
    what_to_change = &advice[i];
  }
  std::snprintf(out, size, "%s%s%s", context->c_str(), what_to_change->empty() ? "" : "; ", what_to_change->c_str());
}

}  // namespace walk::scenario
