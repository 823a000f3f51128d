// Multibody ZMP filter of a planned walk (two-stage correction of the LQSI reference).
#include "walk/gait/zmp_dynamics_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace walk::gait {

namespace {

ZmpFilterPass passStats(int pass, const GaitTrajectory& gait, const WalkPlan& plan, const WalkDynamics& d,
                        const std::vector<Eigen::Vector2d>& shift, const std::vector<Eigen::Vector2d>& target) {
  ZmpFilterPass s;
  s.pass = pass;
  for (const Eigen::Vector2d& v : shift) s.max_shift_m = std::max(s.max_shift_m, v.norm());
  s.ik_success = plan.success;
  s.ik_message = plan.message;
  if (!plan.success) return s;
  s.min_margin_m = d.support_margin_m.front();
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < d.p_WZmp.size(); ++k) {
    const double m = d.support_margin_m[k];
    if (m < s.min_margin_m) s.min_margin_m = m, s.worst_sample = k;
    if (m < 0.0) ++s.samples_outside;
    const double e = (d.p_WZmp[k].head<2>() - target[k]).norm();
    s.max_error_m = std::max(s.max_error_m, e);
    sum_sq += e * e;
  }
  s.rms_error_m = std::sqrt(sum_sq / static_cast<double>(d.p_WZmp.size()));
  s.worst_t_s = gait.samples[s.worst_sample].t_s;
  return s;
}

}  // namespace

Eigen::Vector2d nearestPointInsetInPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p_W,
                                           double inset_m) {
  const std::size_t m = hull.size();
  if (m < 3) throw std::invalid_argument("nearestPointInsetInPolygon: the polygon has " + std::to_string(m) + " vertices (need >= 3)");
  // Half-planes n_i . x >= c_i (n_i the inward normal of edge i, counter-clockwise hull).
  Eigen::Vector2d n[16];
  double c[16];
  if (m > 16) throw std::invalid_argument("nearestPointInsetInPolygon: " + std::to_string(m) + " vertices (at most 16)");
  bool inside = true;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % m] - hull[i];
    n[i] = Eigen::Vector2d(-e.y(), e.x()).normalized();
    c[i] = n[i].dot(hull[i]) + inset_m;
    if (n[i].dot(p_W) < c[i]) inside = false;
  }
  if (inside) return p_W;
  // Dykstra: cyclic projections with correction terms converge to the nearest point.
  Eigen::Vector2d x = p_W, corr[16];
  for (std::size_t i = 0; i < m; ++i) corr[i].setZero();
  for (int it = 0; it < 200; ++it) {
    double moved = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector2d y = x + corr[i];
      const double v = n[i].dot(y) - c[i];
      const Eigen::Vector2d x_new = v < 0.0 ? Eigen::Vector2d(y - v * n[i]) : y;
      corr[i] = y - x_new;
      moved = std::max(moved, (x_new - x).norm());
      x = x_new;
    }
    if (moved < 1e-9) break;
  }
  return x;
}

ZmpDynamicsFilter::ZmpDynamicsFilter(const Model& model, const GaitLimits& limits, const GaitGenerator& generator,
                                     const WalkPlanner& planner, ZmpDynamicsFilterOptions options)
    : model_(&model), limits_(&limits), generator_(&generator), planner_(&planner), options_(options) {
  auto bad = [](const std::string& what, double v) {
    throw std::invalid_argument("ZmpDynamicsFilterOptions: " + what + " = " + std::to_string(v));
  };
  if (options_.max_passes < 0) bad("max_passes (must be >= 0)", options_.max_passes);
  if (!(options_.gain > 0.0 && options_.gain <= 2.0)) bad("gain (must be in (0, 2])", options_.gain);
  if (!std::isfinite(options_.stop_margin_m)) bad("stop_margin_m (must be finite)", options_.stop_margin_m);
  if (!(options_.min_improvement_m >= 0.0)) bad("min_improvement_m (must be >= 0)", options_.min_improvement_m);
  if (!(options_.max_shift_m > 0.0)) bad("max_shift_m (must be > 0)", options_.max_shift_m);
  if (!(options_.target_inset_m >= 0.0)) bad("target_inset_m (must be >= 0)", options_.target_inset_m);
}

ZmpDynamicsFilterResult ZmpDynamicsFilter::run(GaitTrajectory gait) const {
  WalkPlan plan = planner_->plan(gait);
  return run(std::move(gait), std::move(plan));
}

ZmpDynamicsFilterResult ZmpDynamicsFilter::run(GaitTrajectory gait, WalkPlan plan) const {
  const std::size_t n = gait.samples.size();
  if (plan.size() > n)
    throw std::invalid_argument("ZmpDynamicsFilter::run: the plan has " + std::to_string(plan.size()) +
                                " samples, the gait " + std::to_string(n));
  ZmpDynamicsFilterResult out;
  out.zmp_shift_m.assign(n, Eigen::Vector2d::Zero());
  out.p_WZmpTarget.resize(n);
  out.reference_min_margin_m = n > 0 ? 1e9 : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const GaitSample& s = gait.samples[k];
    const Eigen::Vector2d p_ref = s.p_WZmpRef.head<2>();
    out.reference_min_margin_m = std::min(out.reference_min_margin_m, supportPolygonMargin(*limits_, s, p_ref));
    out.p_WZmpTarget[k] = nearestPointInsetInPolygon(supportPolygon(*limits_, s), p_ref, options_.target_inset_m);
    if (out.p_WZmpTarget[k] != p_ref) ++out.reference_samples_moved;
  }
  WalkDynamics dyn;
  if (plan.success) dyn = walkDynamics(*model_, *limits_, gait, plan);
  out.passes.push_back(passStats(0, gait, plan, dyn, out.zmp_shift_m, out.p_WZmpTarget));
  out.gait = std::move(gait);
  out.plan = std::move(plan);
  out.dynamics = std::move(dyn);
  if (!out.plan.success) return out;

  // Every pass after the first improves on the best (else the loop ends), so the next shift is
  // built from the best pass's error.
  std::vector<Eigen::Vector2d> shift = out.zmp_shift_m;
  for (int pass = 1; pass <= options_.max_passes; ++pass) {
    const double best_margin = out.best().min_margin_m;
    if (best_margin > options_.stop_margin_m) break;
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d e = out.dynamics.p_WZmp[k].head<2>() - out.p_WZmpTarget[k];
      shift[k] = (shift[k] - options_.gain * e).cwiseMax(-options_.max_shift_m).cwiseMin(options_.max_shift_m);
    }
    GaitTrajectory g = out.gait;  // feet, c_z, heel lift and schedule of the generated walk
    generator_->replanHorizontalCog(g, shift);
    WalkPlan p = planner_->plan(g);
    WalkDynamics d;
    if (p.success) d = walkDynamics(*model_, *limits_, g, p);
    out.passes.push_back(passStats(pass, g, p, d, shift, out.p_WZmpTarget));
    const ZmpFilterPass& s = out.passes.back();
    if (!s.ik_success) break;
    const bool improved = s.min_margin_m > best_margin + options_.min_improvement_m;
    if (s.min_margin_m > best_margin) {
      out.best_pass = pass;
      out.gait = std::move(g);
      out.plan = std::move(p);
      out.dynamics = std::move(d);
      out.zmp_shift_m = shift;
    }
    if (!improved) break;
  }
  return out;
}

}  // namespace walk::gait
