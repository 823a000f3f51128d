// Whole-trajectory COG planning with LQSI or one of its baselines (walk-plan lqsi).
#include "walk/lqsi/offline_planner.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "walk/lqsi/optimal_tracking.hpp"
#include "walk/lqsi/preview_control.hpp"
#include "walk/lqsi/true_zmp.hpp"

namespace walk::lqsi {

const char* patternGeneratorName(PatternGenerator p) {
  switch (p) {
    case PatternGenerator::lqsi: return "lqsi";
    case PatternGenerator::preview: return "preview";
    case PatternGenerator::tracking: return "tracking";
    case PatternGenerator::modified: return "modified";
  }
  return "?";
}

PatternGenerator parsePatternGenerator(const std::string& name) {
  for (PatternGenerator p : {PatternGenerator::lqsi, PatternGenerator::preview, PatternGenerator::tracking,
                             PatternGenerator::modified})
    if (name == patternGeneratorName(p)) return p;
  throw std::invalid_argument("unknown pattern generator '" + name +
                              "' (expected lqsi, preview, tracking or modified)");
}

namespace {

void planLqsi(const ReferenceSamples& ref, const PlanOptions& o, PlanResult& out) {
  const std::size_t len = ref.size();
  LqsiParams params = o.lqsi;
  params.dt_s = ref.dt_s;
  LqsiController lqsi(params, static_cast<int>(len) - 1);
  const std::vector<double> ground(ref.zmp_z_m);
  ReferenceWindow w{ref.zmp_x_m, ref.zmp_y_m, ref.cog_z_m, ground};
  const Eigen::Vector3d x0(ref.zmp_x_m[0], 0.0, ref.zmp_x_m[0]);
  const Eigen::Vector3d y0(ref.zmp_y_m[0], 0.0, ref.zmp_y_m[0]);
  lqsi.plan(x0, y0, w);
  for (std::size_t k = 0; k < len; ++k) {
    const Eigen::Vector3d& x = lqsi.stateX(static_cast<int>(k));
    const Eigen::Vector3d& y = lqsi.stateY(static_cast<int>(k));
    out.cog_x_m[k] = x(0);
    out.cogd_x_mps[k] = x(1);
    out.zmp_x_m[k] = x(2);
    out.cog_y_m[k] = y(0);
    out.cogd_y_mps[k] = y(1);
    out.zmp_y_m[k] = y(2);
  }
}

void planTracking(const ReferenceSamples& ref, const PlanOptions& o, bool modified,
                  PlanResult& out) {
  OptimalTrackingParams p =
      modified ? OptimalTrackingParams::modified() : OptimalTrackingParams::conventional();
  p.dt_s = ref.dt_s;
  p.Q = o.lqsi.Q;
  p.Q_N = o.lqsi.Q;
  p.R = o.lqsi.R;
  p.hold = o.lqsi.hold;
  p.gravity_mps2 = o.lqsi.gravity_mps2;
  if (modified && o.modified_qx) p.Qx = *o.modified_qx;
  const Eigen::Vector3d x0(ref.zmp_x_m[0], 0.0, ref.zmp_x_m[0]);
  const Eigen::Vector3d y0(ref.zmp_y_m[0], 0.0, ref.zmp_y_m[0]);
  const TrackingSolution s =
      solveOptimalTracking(p, x0, y0, ref.zmp_x_m, ref.zmp_y_m, ref.cog_z_m, ref.zmp_z_m);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    out.cog_x_m[k] = s.x[k](0);
    out.cogd_x_mps[k] = s.x[k](1);
    out.zmp_x_m[k] = s.x[k](2);
    out.cog_y_m[k] = s.y[k](0);
    out.cogd_y_mps[k] = s.y[k](1);
    out.zmp_y_m[k] = s.y[k](2);
  }
}

void planPreview(const ReferenceSamples& ref, const PlanOptions& o, PlanResult& out) {
  const std::size_t len = ref.size();
  double height_sum = 0.0;
  for (std::size_t k = 0; k < len; ++k) height_sum += ref.cog_z_m[k] - ref.zmp_z_m[k];
  PreviewParams p;
  p.dt_s = ref.dt_s;
  p.cog_height_m = height_sum / static_cast<double>(len);
  p.gravity_mps2 = o.lqsi.gravity_mps2;
  const PreviewController preview(p);
  const std::size_t NL = static_cast<std::size_t>(preview.previewSamples());
  // references padded with their last sample for the preview beyond the end
  std::vector<double> rx(ref.zmp_x_m), ry(ref.zmp_y_m);
  rx.resize(len + NL + 1, ref.zmp_x_m.back());
  ry.resize(len + NL + 1, ref.zmp_y_m.back());
  PreviewAxisState sx, sy;
  sx.x << ref.zmp_x_m[0], 0.0, 0.0;
  sy.x << ref.zmp_y_m[0], 0.0, 0.0;
  for (std::size_t k = 0; k < len; ++k) {
    out.cog_x_m[k] = sx.x(0);
    out.cogd_x_mps[k] = sx.x(1);
    out.zmp_x_m[k] = preview.zmp(sx.x);
    out.cog_y_m[k] = sy.x(0);
    out.cogd_y_mps[k] = sy.x(1);
    out.zmp_y_m[k] = preview.zmp(sy.x);
    preview.step(sx, std::span<const double>(rx).subspan(k, NL + 1));
    preview.step(sy, std::span<const double>(ry).subspan(k, NL + 1));
  }
}

}  // namespace

PlanResult planOffline(const ReferenceSamples& ref, const PlanOptions& o) {
  const std::size_t len = ref.size();
  if (len < 3 || ref.zmp_x_m.size() != len || ref.zmp_y_m.size() != len ||
      ref.zmp_z_m.size() != len || ref.cog_z_m.size() != len) {
    throw std::invalid_argument("planOffline: need >= 3 reference samples with all columns");
  }
  PlanResult out;
  out.t_s = ref.t_s;
  out.cog_z_m = ref.cog_z_m;
  for (auto* v : {&out.cog_x_m, &out.cog_y_m, &out.cogd_x_mps, &out.cogd_y_mps, &out.zmp_x_m,
                  &out.zmp_y_m}) {
    v->resize(len);
  }
  switch (o.controller) {
    case PatternGenerator::lqsi: planLqsi(ref, o, out); break;
    case PatternGenerator::preview: planPreview(ref, o, out); break;
    case PatternGenerator::tracking: planTracking(ref, o, false, out); break;
    case PatternGenerator::modified: planTracking(ref, o, true, out); break;
  }
  out.zmp_true_x_m = trueZmp(out.cog_x_m, ref.cog_z_m, ref.zmp_z_m, ref.dt_s, o.lqsi.gravity_mps2);
  out.zmp_true_y_m = trueZmp(out.cog_y_m, ref.cog_z_m, ref.zmp_z_m, ref.dt_s, o.lqsi.gravity_mps2);
  return out;
}

double meanTrueZmpError(const PlanResult& plan, const ReferenceSamples& ref) {
  double sum = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    sum += std::hypot(plan.zmp_true_x_m[k] - ref.zmp_x_m[k], plan.zmp_true_y_m[k] - ref.zmp_y_m[k]);
  }
  return sum / static_cast<double>(ref.size());
}

}  // namespace walk::lqsi
