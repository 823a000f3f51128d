// Whole-trajectory planning of the horizontal COG from a sampled reference (what
// `walk-plan lqsi` runs): one of LQSI, the cart-table preview servo, or the conventional /
// modified optimal tracking controllers, over all samples at once.
//
// LQSI, tracking and modified start at rest on the first reference, x_0 = [r_0, 0, r_0]; the
// preview servo starts at [r_0, 0, 0] (c, c_dot, c_ddot) with z_c = mean(c_z - p_z) and reads
// the last reference sample beyond the end.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/lqsi/pattern_generator.hpp"
#include "walk/lqsi/zmp_reference.hpp"

namespace walk::lqsi {

// Reference samples at t_k = k dt_s, k = 0..N (N >= 2).
struct ReferenceSamples {
  double dt_s = 0.005;
  std::vector<double> t_s, zmp_x_m, zmp_y_m, zmp_z_m, cog_z_m;
  std::size_t size() const { return t_s.size(); }
};

struct PlanOptions {
  PatternGenerator controller = PatternGenerator::lqsi;
  // Weights for lqsi, tracking and modified (Q is also Q_N; hold applies to all three).
  // dt_s is taken from the reference.
  LqsiParams lqsi;
  // Qx for the modified controller; unset: its own default diag(0, 0.001, 0) (4-53).
  std::optional<Eigen::Matrix3d> modified_qx;
};

struct PlanResult {
  std::vector<double> t_s, cog_x_m, cog_y_m, cog_z_m, cogd_x_mps, cogd_y_mps;
  std::vector<double> zmp_x_m, zmp_y_m;            // the model's ZMP state
  std::vector<double> zmp_true_x_m, zmp_true_y_m;  // true pendulum ZMP of the COG path (true_zmp)
};

PlanResult planOffline(const ReferenceSamples& ref, const PlanOptions& options);

// mean over samples of |(p_true - r)| (Euclidean norm of the horizontal error vector).
double meanTrueZmpError(const PlanResult& plan, const ReferenceSamples& ref);

// Sampled reference from a ZMP reference and a COG-height function c_z(t).
template <class CogZ>
ReferenceSamples sampleReference(const ZmpReference& zmp, CogZ&& cog_z_of_t, double dt_s,
                                 double duration_s) {
  ReferenceSamples r;
  r.dt_s = dt_s;
  const auto n = static_cast<std::size_t>(duration_s / dt_s + 0.5) + 1;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt_s;
    const Eigen::Vector3d p = zmp.position(t);
    r.t_s.push_back(t);
    r.zmp_x_m.push_back(p.x());
    r.zmp_y_m.push_back(p.y());
    r.zmp_z_m.push_back(p.z());
    r.cog_z_m.push_back(cog_z_of_t(t));
  }
  return r;
}

}  // namespace walk::lqsi
