#pragma once
// Building the optimised-COG-height database (cz_database.hpp): for every grid point the
// canonical walk of Table 5-1's layout - standing (initial DSP of one step time), a step with the
// right foot then one with the left, each `step_length_m` ahead of the other foot, swing height
// `step_height_m`, DSP = dsp_fraction x step time, settling (half a step time) - on flat ground,
// the constant-c_z scan of Fig. 5-4 (1% then 0.1% of the straight-leg COG height), and the
// optimisation (cz_optimizer.hpp) from the best constant.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "walk/cog_opt/cz_database.hpp"
#include "walk/cog_opt/cz_pipeline.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"

namespace walk::cog_opt {

// The canonical walk at one grid point.
gait::FootstepPlan canonicalWalk(const gait::GaitLimits& limits, const CzQuery& query, double dsp_fraction);

struct CzConstantScan {
  double best_cz_m = 0.0, best_cost = 0.0;
  int evaluations = 0;
};
// The best constant c_z of a pipeline: scan from lo_fraction to 1 x the straight-leg COG
// height in coarse steps, then fine steps around the best. Throws std::runtime_error when no
// constant height is feasible.
CzConstantScan bestConstantCz(CzPipeline& pipe, double straight_leg_cog_m, double lo_fraction = 0.8, double coarse = 0.01,
                              double fine = 0.001);

// Knot layout of a walk: (interval, fraction) of each of profileKnotTimes(schedule).
std::vector<CzKnot> normalisedKnots(const gait::SupportSchedule& schedule);

// Builds one robot's table. progress(i, count, message) is called after each grid point.
// Throws std::runtime_error naming the grid point that fails.
CzDatabase::Robot buildCzDatabaseRobot(const Model& model, const std::string& robot_name,
                                       const std::array<std::vector<double>, kCzAxes>& axes, double dsp_fraction = 0.2,
                                       const std::function<void(int, int, const std::string&)>& progress = {});

}  // namespace walk::cog_opt
