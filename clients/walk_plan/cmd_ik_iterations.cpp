// walk-plan ik-iterations: Fig. 3-4 and Fig. 3-7 of the dissertation - IK iterations of the
// F-Jacobian (3-9)/(3-39) against the conventional block-diagonal Jacobian (3-1) on one walk.
//
//   walk-plan ik-iterations --plan scenarios/plans/small_flat_10.yaml --out DIR [--tolerance-mm 0.2]
//
// The plan is generated and planned once (WalkPlanner with the hand tasks, F-Jacobian); then
// both forms solve every sample again with the same targets and the "acceptable error" rule
// (walk/gait/ik_iteration_study.hpp), for the Fig. 3-4 tolerance and for each Fig. 3-7 one.
// DIR receives:
//   fig3_4_iterations_per_step.csv  step (-1 initial DSP, n final DSP), f_jacobian, conventional
//   fig3_4_iterations_per_sample.csv  t, step, f_jacobian, conventional
//   fig3_7_iterations_vs_tolerance.csv  tolerance_mm, f_jacobian, conventional, f_over_conventional,
//                                       f_jacobian_not_converged, conventional_not_converged (samples)
//   fig3_4.png, fig3_7.png
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "command_registry.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/ik_iteration_study.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/plot/png_plot.hpp"

namespace {

using namespace walk;
using namespace walk::gait;

struct IterOptions {
  std::string plan, out_dir;
  double tolerance_mm = 0.2;
};

std::ofstream openCsv(const std::filesystem::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error(p.string() + ": cannot open for writing");
  return f;
}

// A sample that does not converge is counted at the 200-iteration cap and reported (the
// conventional iteration does not reach the tightest tolerances everywhere, docs/IK.md).
IkIterationCount count(const Model& model, const GaitTrajectory& gait, const WalkPlan& plan, ik::JacobianForm form,
                       double tol_m, double leg_m) {
  IkIterationCount c = countIkIterations(model, gait, plan, form, tol_m, leg_m);
  if (!c.success)
    std::printf("  note: %d samples not converged (counted at 200), first: %s\n", c.failed_samples, c.message.c_str());
  return c;
}

void run(const IterOptions& o) {
  if (!(o.tolerance_mm > 0.0) || !std::isfinite(o.tolerance_mm))
    throw std::invalid_argument("--tolerance-mm must be finite and > 0, got " + std::to_string(o.tolerance_mm));
  const FootstepPlan fp = loadFootstepPlan(o.plan);
  const Model model = loadRobot(fp.robot);
  const GaitLimits limits = gaitLimitsFromModel(model);
  try {
    validatePlan(fp, limits);
  } catch (const PlanError& e) {
    throw std::runtime_error(o.plan + ": rejected: " + e.what());
  }
  const GaitTrajectory gait = GaitGenerator(limits).generate(fp);
  WalkPlannerOptions options;
  for (const char* f : {"l_hand", "r_hand"})
    if (model.frameIndex(f) >= 0) options.limb_frames.push_back(f);
  const WalkPlan plan = WalkPlanner(model, options).plan(gait);
  if (!plan.success) throw std::runtime_error(o.plan + ": IK failed at " + plan.message);
  const double leg_m = limits.leg_length_m;
  const std::filesystem::path dir(o.out_dir);
  std::filesystem::create_directories(dir);

  // Fig. 3-4: per step and per sample at one acceptable error.
  const double tol_m = o.tolerance_mm * 1e-3;
  const IkIterationCount f = count(model, gait, plan, ik::JacobianForm::FixedFoot, tol_m, leg_m);
  const IkIterationCount c = count(model, gait, plan, ik::JacobianForm::Conventional, tol_m, leg_m);
  {
    std::ofstream csv = openCsv(dir / "fig3_4_iterations_per_step.csv");
    csv << "step,f_jacobian,conventional\n";
    for (std::size_t i = 0; i < f.per_step.size(); ++i)
      csv << static_cast<int>(i) - 1 << ',' << f.per_step[i] << ',' << c.per_step[i] << '\n';
    std::ofstream per = openCsv(dir / "fig3_4_iterations_per_sample.csv");
    per << "t,step,f_jacobian,conventional\n";
    for (std::size_t k = 0; k < f.per_sample.size(); ++k)
      per << gait.samples[k + 1].t_s << ',' << gait.samples[k + 1].step << ',' << f.per_sample[k] << ',' << c.per_sample[k] << '\n';
  }
  std::printf("%s (%s), %d samples of %.3f s, acceptable error %.4g mm (orientation %.4g mrad):\n", o.plan.c_str(),
              model.name.c_str(), f.samples, gait.dt_s, o.tolerance_mm, tol_m / leg_m * 1e3);
  std::printf("  step  F-Jacobian  conventional   (Fig. 3-4; -1: initial DSP, %zu: final DSP)\n", f.per_step.size() - 2);
  plot::Series sf{"F-Jacobian", {}, {}}, sc{"conventional (3-1)", {}, {}};
  sf.style = sc.style = plot::Style::line_points;
  for (std::size_t i = 0; i < f.per_step.size(); ++i) {
    std::printf("  %4d  %10d  %12d\n", static_cast<int>(i) - 1, f.per_step[i], c.per_step[i]);
    sf.x.push_back(static_cast<double>(i) - 1.0), sf.y.push_back(f.per_step[i]);
    sc.x.push_back(static_cast<double>(i) - 1.0), sc.y.push_back(c.per_step[i]);
  }
  const double ratio = static_cast<double>(f.total) / c.total;
  std::printf("  total %d vs %d: F / conventional = %.2f %% (%.2f %% saved); max per sample after two steps: %d vs %d\n",
              f.total, c.total, 100.0 * ratio, 100.0 * (1.0 - ratio), f.max_after_two_steps, c.max_after_two_steps);
  plot::Chart fig34;
  fig34.title = "Fig. 3-4: IK iterations per step (acceptable error " + std::to_string(o.tolerance_mm) + " mm)";
  fig34.x_label = "plan step (-1: initial DSP)";
  fig34.y_label = "iterations";
  fig34.series = {sf, sc};
  plot::writePng((dir / "fig3_4.png").string(), fig34);

  // Fig. 3-7: total iterations vs acceptable error (same gait and plan).
  std::ofstream csv = openCsv(dir / "fig3_7_iterations_vs_tolerance.csv");
  csv << "tolerance_mm,f_jacobian,conventional,f_over_conventional,f_jacobian_not_converged,conventional_not_converged\n";
  std::printf("  acceptable error [mm]  F-Jacobian  conventional  F/conv   (Fig. 3-7)\n");
  plot::Series tf{"F-Jacobian", {}, {}}, tc{"conventional (3-1)", {}, {}};
  tf.style = tc.style = plot::Style::line_points;
  for (const double tol_mm : {2.0, 0.2, 0.02, 0.002, 0.0002}) {
    const IkIterationCount ff = count(model, gait, plan, ik::JacobianForm::FixedFoot, tol_mm * 1e-3, leg_m);
    const IkIterationCount cc = count(model, gait, plan, ik::JacobianForm::Conventional, tol_mm * 1e-3, leg_m);
    const double r = static_cast<double>(ff.total) / cc.total;
    csv << tol_mm << ',' << ff.total << ',' << cc.total << ',' << r << ',' << ff.failed_samples << ',' << cc.failed_samples << '\n';
    std::printf("  %21.4f  %10d  %12d  %5.1f %%  (not converged: %d / %d samples)\n", tol_mm, ff.total, cc.total, 100.0 * r,
                ff.failed_samples, cc.failed_samples);
    tf.x.push_back(std::log10(tol_mm)), tf.y.push_back(ff.total);
    tc.x.push_back(std::log10(tol_mm)), tc.y.push_back(cc.total);
  }
  if (!csv) throw std::runtime_error((dir / "fig3_7_iterations_vs_tolerance.csv").string() + ": write failed");
  plot::Chart fig37;
  fig37.title = "Fig. 3-7: total IK iterations vs acceptable error";
  fig37.x_label = "log10(acceptable error / mm)";
  fig37.y_label = "total iterations";
  fig37.series = {tf, tc};
  plot::writePng((dir / "fig3_7.png").string(), fig37);
  std::printf("-> %s\n", dir.string().c_str());
}

void setup(CLI::App& app) {
  auto opts = std::make_shared<IterOptions>();
  CLI::App* sub = app.add_subcommand("ik-iterations", "Fig. 3-4 / 3-7: IK iterations, F-Jacobian vs conventional Jacobian (3-1)");
  sub->add_option("--plan", opts->plan, "footstep plan (YAML)")->required();
  sub->add_option("--out", opts->out_dir, "output directory")->required();
  sub->add_option("--tolerance-mm", opts->tolerance_mm, "acceptable error of the Fig. 3-4 count [mm]");
  sub->callback([opts] { run(*opts); });
}

const walk::plan::CommandRegistration reg("ik-iterations", setup);

}  // namespace
