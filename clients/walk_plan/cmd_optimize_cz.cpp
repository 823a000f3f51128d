// walk-plan optimize-cz: the COG-height optimisation of chapter 5 for a footstep plan.
//
//   walk-plan optimize-cz --plan PLAN.yaml --out CZ.csv [--start-cz 0.75 | --best-constant]
//                         [--no-reach | --knee-margin RAD] [--plan-out OPT.yaml]
//
// CZ.csv: "t_s,cz_m" per sample of the optimised c_z(t), then a blank line and
// "iteration,cost,torque_cost,limit_cost" per optimiser iteration. The knots of the optimised
// profile (cog_height mode `profile`) are printed, with the mean c_z over the whole walk and
// over the steps (first lift-off to the final DSP), and the leg reach at the optimum: the largest
// hip-to-sole distance of a supporting leg by the gait's hip model (leg_reach.hpp, what the gait
// generator checks) and by forward kinematics of the optimiser's leg-IK posture, against the
// gait's reject limit, and the smallest knee angle; the cost split per leg joint (torque and
// joint-limit part, both legs) and how each part changes with a uniform 1 mm rise of c_z.
// --best-constant: scan for the best constant c_z first (Fig. 5-4) and start there.
// --no-reach: without the leg-reach constraint (CzPipelineOptions::reach_margin_m < 0).
// --knee-margin: the reach bound's knee margin (CzPipelineOptions::knee_margin_rad, knee_reach.hpp).
// --plan-out: the plan with the optimised profile (cog_height mode `profile`), as YAML.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "command_registry.hpp"
#include "walk/cog_opt/cz_database_build.hpp"
#include "walk/cog_opt/cz_optimizer.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/leg_reach.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

void writePlanYaml(const walk::gait::FootstepPlan& p, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  char buf[256];
  f << "# Written by walk-plan optimize-cz: the plan with its optimised COG height (mode profile).\n";
  f << "robot: " << p.robot << "\n";
  std::snprintf(buf, sizeof buf,
                "defaults: {step_time_s: %.6g, dsp_time_s: %.6g, swing_height_m: %.6g, initial_dsp_s: %.6g, final_dsp_s: %.6g}\n",
                p.defaults.step_time_s, p.defaults.dsp_time_s, p.defaults.swing_height_m, p.defaults.initial_dsp_s,
                p.defaults.final_dsp_s);
  f << buf << "cog_height:\n  mode: profile\n  points:\n";
  for (const auto& [t, z] : p.cog_height.profile) {
    std::snprintf(buf, sizeof buf, "    - [%.6f, %.6f]\n", t, z);
    f << buf;
  }
  auto placement = [&](const walk::gait::FootPlacement& x) {
    std::snprintf(buf, sizeof buf, "{x: %.6g, y: %.6g, z: %.6g, yaw: %.6g}", x.x_m, x.y_m, x.z_m, x.yaw_rad);
    return std::string(buf);
  };
  if (p.initial_left && p.initial_right)
    f << "initial:\n  left: " << placement(*p.initial_left) << "\n  right: " << placement(*p.initial_right) << "\n";
  f << "steps:\n";
  for (const auto& s : p.steps) {
    std::string pl = placement(s.placement);
    pl.pop_back();
    f << "  - " << pl.insert(1, std::string("side: ") + walk::sideName(s.side) + ", ") << "}\n";
  }
}

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand("optimize-cz", "optimise the COG height c_z(t) of a footstep plan (chapter 5)");
  static std::string plan_path, out_path, plan_out;
  static double start_cz = 0.0, knee_margin = walk::cog_opt::CzPipelineOptions{}.knee_margin_rad;
  static bool no_reach = false, best_constant = false;
  sub->add_option("--plan", plan_path, "footstep plan (YAML)")->required();
  sub->add_option("--out", out_path, "output CSV: c_z(t) and cost per iteration")->required();
  sub->add_option("--start-cz", start_cz, "starting constant c_z [m] (default: the plan's first sample)");
  sub->add_flag("--best-constant", best_constant, "scan for the best constant c_z (Fig. 5-4) and start there");
  sub->add_flag("--no-reach", no_reach, "without the leg-reach constraint");
  sub->add_option("--knee-margin", knee_margin, "knee margin of the leg-reach bound [rad]")->capture_default_str();
  sub->add_option("--plan-out", plan_out, "write the plan with the optimised profile (YAML)");
  sub->callback([] {
    const walk::gait::FootstepPlan plan = walk::gait::loadFootstepPlan(plan_path);
    const walk::Model model = walk::loadRobot(plan.robot);
    walk::cog_opt::CzPipelineOptions po;
    po.knee_margin_rad = knee_margin;
    if (no_reach) po.reach_margin_m = -1.0;
    walk::cog_opt::CzPipeline pipe(model, plan, po);
    const walk::gait::GaitLimits& limits = pipe.limits();
    if (!no_reach)
      std::printf("leg-reach bound: supporting knees >= %.3f rad above their limit; the gait's reach check at %.4f m "
                  "(reject_leg_extension_fraction %.6f)\n",
                  po.knee_margin_rad, limits.reject_hip_to_sole_m, limits.reject_hip_to_sole_m / limits.leg_length_m);
    double c0 = start_cz > 0.0 ? start_cz : pipe.nominalCz().front();
    if (best_constant) {
      const walk::cog_opt::CzConstantScan scan = walk::cog_opt::bestConstantCz(pipe, limits.zero_posture_cog_height_m);
      std::printf("best constant c_z %.4f m, cost %.6g (%d evaluations)\n", scan.best_cz_m, scan.best_cost, scan.evaluations);
      c0 = scan.best_cz_m;
    }
    // Mean |knee torque| of both knees of the plan (the pipeline's Newton-Euler, Table 7-5's measure).
    auto meanKneeTorque = [&] {
      double sum = 0.0;
      for (const Eigen::VectorXd& tau : pipe.tau())
        for (const walk::Leg& L : model.legs) sum += std::abs(tau(walk::Model::qIndex(L.body[static_cast<int>(walk::LegJoint::KneePitch)])));
      return sum / (2.0 * static_cast<double>(pipe.tau().size()));
    };
    std::vector<double> start(static_cast<std::size_t>(pipe.samples()), c0);
    if (!pipe.evaluate(start).ok) throw std::runtime_error("the starting constant c_z fails: " + pipe.evaluate(start).message);
    const double knee_start = meanKneeTorque();
    const walk::cog_opt::CzOptimizationResult r = walk::cog_opt::optimizeCz(pipe, c0);
    std::ofstream f(out_path);
    if (!f) throw std::runtime_error("cannot write '" + out_path + "'");
    f << "t_s,cz_m\n";
    for (std::size_t k = 0; k < r.cz_m.size(); ++k) f << k * pipe.dt() << ',' << r.cz_m[k] << '\n';
    f << "\niteration,cost,torque_cost,limit_cost\n";
    for (std::size_t i = 0; i < r.cost_per_iteration.size(); ++i)
      f << i << ',' << r.cost_per_iteration[i] << ',' << r.torque_cost_per_iteration[i] << ',' << r.limit_cost_per_iteration[i] << '\n';
    std::printf("cost %.6g -> %.6g (%.2f%%) in %zu iterations (%d evaluations)%s\nprofile knots (t_s, cz_m):",
                r.cost_per_iteration.front(), r.cost_per_iteration.back(),
                100.0 * (r.cost_per_iteration.front() - r.cost_per_iteration.back()) / r.cost_per_iteration.front(),
                r.cost_per_iteration.size() - 1, r.evaluations, r.converged ? ", converged" : "");
    for (std::size_t j = 0; j < r.knot_t_s.size(); ++j) std::printf(" [%.3f, %.4f]", r.knot_t_s[j], r.knot_cz_m[j]);
    std::printf("\n");

    // Means and the leg reach at the optimum.
    const walk::cog_opt::CzEvaluation& e = pipe.evaluate(r.cz_m);
    if (!e.ok) throw std::runtime_error("the optimum does not evaluate: " + e.message);
    const auto& iv = pipe.gait().schedule.intervals();
    const double t0 = iv.front().t1_s, t1 = iv.back().t0_s;
    double sum_all = 0.0, sum_steps = 0.0;
    int n_steps = 0;
    double gait_model_max = 0.0, fk_max = 0.0, min_knee = 1e9;
    walk::KinematicsData kin(model);
    for (std::size_t k = 0; k < r.cz_m.size(); ++k) {
      const double t = static_cast<double>(k) * pipe.dt();
      sum_all += r.cz_m[k];
      if (t >= t0 - 1e-9 && t <= t1 + 1e-9) sum_steps += r.cz_m[k], ++n_steps;
      const walk::gait::GaitSample& s = pipe.gait().samples[k];
      walk::forwardKinematicsFixedFoot(model, pipe.q()[k], s.stance, s.sole(s.stance), kin);
      for (walk::Side leg : {walk::Side::Left, walk::Side::Right}) {
        const walk::Leg& L = model.legs[static_cast<std::size_t>(walk::index(leg))];
        const double knee = pipe.q()[k](walk::Model::qIndex(L.body[static_cast<int>(walk::LegJoint::KneePitch)]));
        min_knee = std::min(min_knee, knee);
        if (s.phase == walk::gait::SupportPhase::ssp && leg != s.stance) continue;
        const Eigen::Vector3d p_cog(pipe.cogX()[k], pipe.cogY()[k], r.cz_m[k]);
        gait_model_max = std::max(gait_model_max, walk::gait::hipToSoleDistance(limits, leg, s.sole(leg).p, p_cog, s.yaw_WPelvis_rad));
        const Eigen::Vector3d hip = kin.X_WB[static_cast<std::size_t>(L.body[static_cast<int>(walk::LegJoint::HipPitch)])].p;
        fk_max = std::max(fk_max, (hip - kin.X_WF[static_cast<std::size_t>(L.sole_frame)].p).norm());
      }
    }
    std::printf("mean c_z %.4f m over the whole walk, %.4f m over %.2f-%.2f s (the steps)\n", sum_all / r.cz_m.size(),
                sum_steps / n_steps, t0, t1);
    const double knee_opt = meanKneeTorque();
    std::printf("planned mean |knee torque| (Newton-Euler, both knees): %.3f N m at the start constant %.4f m, %.3f N m at the "
                "optimum (%.2f%% less)\n",
                knee_start, c0, knee_opt, 100.0 * (knee_start - knee_opt) / knee_start);
    std::printf("largest hip-to-sole of a supporting leg: %.4f m by the gait's hip model, %.4f m by forward kinematics of the "
                "leg IK; the gait rejects above %.4f m (%.2f x leg length %.4f m); smallest knee angle %.3f rad\n",
                gait_model_max, fk_max, limits.reject_hip_to_sole_m, limits.reject_hip_to_sole_m / limits.leg_length_m,
                limits.leg_length_m, min_knee);
    // Cost split per leg joint at the optimum (both legs), and each part's change for c_z + 1 mm.
    auto split = [&](std::array<double, 6>& tq, std::array<double, 6>& lm) {
      tq.fill(0.0);
      lm.fill(0.0);
      const walk::cog_opt::CostWeights& W = po.weights;
      for (std::size_t k = 0; k < pipe.q().size(); ++k) {
        const walk::gait::GaitSample& s = pipe.gait().samples[k];
        const bool ssp = s.phase == walk::gait::SupportPhase::ssp;
        for (int side = 0; side < 2; ++side)
          for (int j = 0; j < 6; ++j) {
            const int i = walk::Model::qIndex(model.legs[static_cast<std::size_t>(side)].body[j]);
            const walk::JointLimits& lim = model.bodies[static_cast<std::size_t>(walk::Model::bodyOfQ(i))].limits;
            const auto J = static_cast<walk::LegJoint>(j);
            const double tau = pipe.tau()[k](i);
            tq[static_cast<std::size_t>(j)] += 0.5 * W.torque(J, ssp, side == walk::index(s.stance)) * tau * tau;
            lm[static_cast<std::size_t>(j)] +=
                0.5 * W.jointLimit(J) * walk::cog_opt::jointLimitCost(pipe.q()[k](i), lim.q_min_rad, lim.q_max_rad);
          }
      }
    };
    std::array<double, 6> tq0{}, lm0{}, tq1{}, lm1{};
    split(tq0, lm0);
    std::vector<double> up(r.cz_m);
    for (double& z : up) z += 0.001;
    const bool up_ok = pipe.evaluate(up).ok;
    if (up_ok) split(tq1, lm1);
    static const char* names[6] = {"hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll"};
    std::printf("cost split at the optimum (both legs; change for c_z + 1 mm%s):\n", up_ok ? "" : ": infeasible");
    for (std::size_t j = 0; j < 6; ++j)
      std::printf("  %-11s torque %10.1f (%+8.1f)  joint limit %10.1f (%+8.1f)\n", names[j], tq0[j], up_ok ? tq1[j] - tq0[j] : 0.0,
                  lm0[j], up_ok ? lm1[j] - lm0[j] : 0.0);
    pipe.evaluate(r.cz_m);
    if (!plan_out.empty()) {
      writePlanYaml(walk::cog_opt::toProfilePlan(plan, r.knot_t_s, r.knot_cz_m), plan_out);
      std::printf("wrote %s\n", plan_out.c_str());
    }
  });
}

walk::plan::CommandRegistration reg("optimize-cz", setup);

}  // namespace
