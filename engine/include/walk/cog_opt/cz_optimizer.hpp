#pragma once
// The COG-height optimiser (5-4) on a smooth basis: c_z(t) is the FootstepPlan's `profile` curve,
// knots (t_j, c_j) joined by 9th-degree blends (zero slope at every knot, C^4), so the optimised
// c_z is exactly a profile-mode plan and stays smooth by construction. The knots sit at every
// support-phase boundary plus interior points (SSP quarters, DSP middles, standing halves).
// dP/dc_j = sum_k dP/dc_z,k dc_z,k/dc_j from CzPipeline::gradient. Instead of the fixed learning
// rate of (5-4), BFGS with an Armijo backtracking line search (a trial whose IK fails or leaves a
// joint limit has cost +inf and is backtracked).
#include <span>
#include <utility>
#include <vector>

#include "walk/cog_opt/cz_pipeline.hpp"

namespace walk::cog_opt {

// Knot times for a schedule.
std::vector<double> profileKnotTimes(const gait::SupportSchedule& schedule, int ssp_parts = 4, int dsp_parts = 2,
                                     int standing_parts = 2);

// c_z at the samples t_k = k dt from knots (t_j, c_j) (the gait's profile curve).
void evaluateProfile(std::span<const double> knot_t, std::span<const double> knot_c, double dt, std::span<double> cz);

struct CzOptimizerOptions {
  int max_iterations = 40;
  double relative_tolerance = 1e-6;  // stop when the cost drops by less than this fraction
  double first_step_m = 0.005;       // largest knot change of the first step
};

struct CzOptimizationResult {
  std::vector<double> knot_t_s, knot_cz_m;    // the optimised profile
  std::vector<double> cz_m;                   // per sample
  std::vector<double> cost_per_iteration;     // cost[0] = start
  std::vector<double> torque_cost_per_iteration, limit_cost_per_iteration;
  int evaluations = 0;
  bool converged = false;
  std::string message;
};

// Optimises from the constant start_cz_m (all knots equal).
CzOptimizationResult optimizeCz(CzPipeline& pipeline, double start_cz_m, const CzOptimizerOptions& options = {});

// The plan with cog_height mode `profile` holding the optimised knots.
gait::FootstepPlan toProfilePlan(gait::FootstepPlan plan, std::span<const double> knot_t, std::span<const double> knot_cz);

}  // namespace walk::cog_opt
