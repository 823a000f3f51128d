// walk-plan optimize-cz: the COG-height optimisation of chapter 5 for a footstep plan.
//
//   walk-plan optimize-cz --plan PLAN.yaml --out CZ.csv [--start-cz 0.75]
//
// CZ.csv: "t_s,cz_m" per sample of the optimised c_z(t), then a blank line and
// "iteration,cost,torque_cost,limit_cost" per optimiser iteration. The knots of the optimised
// profile (cog_height mode `profile`) are printed.
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "command_registry.hpp"
#include "walk/cog_opt/cz_optimizer.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand("optimize-cz", "optimise the COG height c_z(t) of a footstep plan (chapter 5)");
  static std::string plan_path, out_path;
  static double start_cz = 0.0;
  sub->add_option("--plan", plan_path, "footstep plan (YAML)")->required();
  sub->add_option("--out", out_path, "output CSV: c_z(t) and cost per iteration")->required();
  sub->add_option("--start-cz", start_cz, "starting constant c_z [m] (default: the plan's first sample)");
  sub->callback([] {
    const walk::gait::FootstepPlan plan = walk::gait::loadFootstepPlan(plan_path);
    const walk::Model model = walk::loadUrdf(walk::robotUrdfPath(plan.robot));
    walk::cog_opt::CzPipeline pipe(model, plan);
    const double c0 = start_cz > 0.0 ? start_cz : pipe.nominalCz().front();
    const walk::cog_opt::CzOptimizationResult r = walk::cog_opt::optimizeCz(pipe, c0);
    std::ofstream f(out_path);
    if (!f) throw std::runtime_error("cannot write '" + out_path + "'");
    f << "t_s,cz_m\n";
    for (std::size_t k = 0; k < r.cz_m.size(); ++k) f << k * pipe.dt() << ',' << r.cz_m[k] << '\n';
    f << "\niteration,cost,torque_cost,limit_cost\n";
    for (std::size_t i = 0; i < r.cost_per_iteration.size(); ++i)
      f << i << ',' << r.cost_per_iteration[i] << ',' << r.torque_cost_per_iteration[i] << ',' << r.limit_cost_per_iteration[i] << '\n';
    std::printf("cost %.6g -> %.6g in %zu iterations (%d evaluations)%s\nprofile knots (t_s, cz_m):", r.cost_per_iteration.front(),
                r.cost_per_iteration.back(), r.cost_per_iteration.size() - 1, r.evaluations, r.converged ? ", converged" : "");
    for (std::size_t j = 0; j < r.knot_t_s.size(); ++j) std::printf(" [%.3f, %.4f]", r.knot_t_s[j], r.knot_cz_m[j]);
    std::printf("\n");
  });
}

walk::plan::CommandRegistration reg("optimize-cz", setup);

}  // namespace
