// Multibody ZMP correction of a planned walk, offline (Kajita et al. 2003, "two-stage preview
// control"; Nishiwaki's dynamics filter). The LQSI plans the horizontal COG of a point mass, so
// the links' own motion (swing leg, heel lift, arms, waist) moves the true ZMP of the whole body
// away from the reference. Per pass i:
//   1. gait_i -> WalkPlanner (IK at every sample) -> walkDynamics: true ZMP p_true,i(k) and its
//      margin in the support polygon; error e_i(k) = p_true,i(k) - p_target(k) (x, y), where the
//      target is the reference ZMP p_ref(k), or, where p_ref is less than target_inset_m inside
//      the support polygon of that sample (a heel-lifted trailing foot supports on its toe line
//      only, and the reference of section 7.3 does not know it), the nearest point of the polygon
//      shrunk by target_inset_m;
//   2. shift_{i+1} = shift_i - gain e_i (each component clamped to +-max_shift_m), and the LQSI
//      re-run on p_ref + shift_{i+1} with the same c_z profile (GaitGenerator::replanHorizontalCog),
//      so the model ZMP p = c - c_z / g c_ddot (4-5) moves by -e and cancels the multibody term;
//      feet, c_z, heel lift and the support schedule are kept.
// Pass 0 is the walk as generated. It stops when the minimum margin is above stop_margin_m, when a
// pass does not improve the minimum margin by min_improvement_m, when the IK fails, or after
// max_passes corrective passes; the best pass (largest minimum margin with the IK solved) is
// returned with every pass's statistics.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/walk_plan_dynamics.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/model/model.hpp"

namespace walk::gait {

struct ZmpDynamicsFilterOptions {
  int max_passes = 4;               // corrective passes after pass 0
  double gain = 1.0;                // fraction of the error e removed per pass
  double stop_margin_m = 0.002;     // done once every sample's true ZMP is this far inside
  double min_improvement_m = 5e-4;  // a pass improving the minimum margin less than this ends it
  double max_shift_m = 0.3;         // |shift| per axis and sample (a glitch of metres is not fed back)
  double target_inset_m = 0.005;    // the target ZMP at least this far inside the support polygon
};

// The nearest point to p_W of the convex polygon `hull` (counter-clockwise, >= 3 vertices) shrunk
// by inset_m (Dykstra's projection onto its edges' half-planes); p_W itself when it is inside.
Eigen::Vector2d nearestPointInsetInPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p_W,
                                           double inset_m);

// Statistics of one pass (pass 0: the walk as generated).
struct ZmpFilterPass {
  int pass = 0;
  bool ik_success = true;
  std::string ik_message;              // the planner's failure when !ik_success
  double min_margin_m = 0.0;           // smallest true-ZMP margin in the support polygon
  std::size_t worst_sample = 0;
  double worst_t_s = 0.0;
  int samples_outside = 0;             // samples with margin < 0
  double max_error_m = 0.0;            // max_k |p_true - p_target| (x, y)
  double rms_error_m = 0.0;
  double max_shift_m = 0.0;            // largest |shift| (x, y) of the reference this pass ran on
};

struct ZmpDynamicsFilterResult {
  GaitTrajectory gait;                 // of the best pass
  WalkPlan plan;
  WalkDynamics dynamics;               // empty when pass 0's IK failed
  std::vector<Eigen::Vector2d> zmp_shift_m;  // the best pass's reference shift per sample
  std::vector<Eigen::Vector2d> p_WZmpTarget;  // the filter's target per sample (x, y)
  std::vector<ZmpFilterPass> passes;
  int best_pass = 0;
  double reference_min_margin_m = 0.0;  // smallest margin of p_ref itself in the support polygon
  int reference_samples_moved = 0;      // samples where the target is not p_ref (p_ref < inset inside)
  const ZmpFilterPass& best() const { return passes[static_cast<std::size_t>(best_pass)]; }
};

class ZmpDynamicsFilter {
 public:
  // Keeps references to all four (they must outlive the filter). The generator must be the one
  // that generated the gaits given to run() (its LQSI parameters re-plan the COG).
  ZmpDynamicsFilter(const Model& model, const GaitLimits& limits, const GaitGenerator& generator,
                    const WalkPlanner& planner, ZmpDynamicsFilterOptions options = {});

  // Plans `gait` (pass 0) and filters it.
  ZmpDynamicsFilterResult run(GaitTrajectory gait) const;
  // Same with pass 0's plan already computed (plan of `gait` by the same planner).
  ZmpDynamicsFilterResult run(GaitTrajectory gait, WalkPlan plan) const;

  const ZmpDynamicsFilterOptions& options() const { return options_; }

 private:
  const Model* model_;
  const GaitLimits* limits_;
  const GaitGenerator* generator_;
  const WalkPlanner* planner_;
  ZmpDynamicsFilterOptions options_;
};

}  // namespace walk::gait
