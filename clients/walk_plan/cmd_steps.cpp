// walk-plan steps: a footstep plan -> gait (ZMP reference, LQSI COG, swing feet) -> whole-body IK
// at every sample (WalkPlanner, F-Jacobian (3-39)) -> the joint trajectory as CSV.
//
//   walk-plan steps --plan PLAN.yaml --out TRAJ.csv [--png PLOT.png] [--limbs l_hand,r_hand]
//                   [--no-momentum] [--continuous-wln] [--gait flat|terrain|stairs|toe-roll-stairs]
//                   [--zmp-filter] [--damped-filter] [--lock-fingers] [--hold-posture]
//                   [--keep-timing] [--velocity-guard]
//
// Joint velocity limits: a plan whose joint trajectory moves a joint faster than its URDF limit is
// re-timed (the steps in which a joint is too fast slowed by the factor that brings it under its
// limit, gait::planWithinJointVelocityLimits) and planned again; the line "re-timed ..." says so.
// --keep-timing refuses such a plan instead, naming the joint and the sample. --velocity-guard
// also holds each joint at its limit inside the IK.
//
// --gait picks the gait preset (terrain_gait_options.hpp: heel lift and slope swing; stairs adds
// the COG over the higher foot at a step down; toe-roll-stairs adds the toe-line crossing of the
// ZMP reference before the trailing heel lifts, gait::toeRollStairsGaitOptions). --zmp-filter runs
// the multibody ZMP filter (zmp_dynamics_filter.hpp) and prints each pass's true-ZMP margin; the
// CSV is its best pass; --damped-filter runs it with gait::dampedZmpFilterOptions (gain 0.6, up to
// 8 passes, 10 mm inset; implies --zmp-filter). --lock-fingers keeps the hands' finger joints out
// of the IK (IkOptions::locked_joints). --hold-posture: the planner without the L_z row, fingers
// locked, with the null-space posture objective (gait::noMomentumRowPlannerOptions; implies
// --no-momentum and --lock-fingers). The adult's stairs, as planned by EveryWalk:
//   walk-plan steps --plan scenarios/plans/adult_stairs.yaml --out as.csv --continuous-wln
//       --gait toe-roll-stairs --hold-posture --damped-filter     (pass 5: true ZMP 9.64 mm inside)
//
// The plan (docs/FOOTSTEP_PLAN.md) names its robot (meshes/<robot>/<robot>.urdf). It is checked
// against the robot and its terrain before anything is solved; a bad plan exits non-zero with
// the step index and the reason ("step 3: field 'yaw' is NaN").
//
// TRAJ.csv, one row per sample (SI: m, rad, s):
//   t, phase (SSP/DSP), stance (left/right: the F-Jacobian's held foot), step (plan step in
//   progress, -1 initial DSP, n final DSP), zmp_ref_{x,y,z}, cog_{x,y,z} (the gait's targets),
//   {l,r}_sole_{x,y,z,roll,pitch,yaw}: the SOLVED sole poses, by forward kinematics of the
//   joint solution with the stance sole held (roll-pitch-yaw: R = Rz Ry Rx), then one column
//   per joint (the header names it), in the model's q order.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "command_registry.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/terrain_gait_options.hpp"
#include "walk/gait/walk_plan_dynamics.hpp"
#include "walk/gait/zmp_dynamics_filter.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/gait/velocity_time_scaling.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/plot/png_plot.hpp"

namespace {

using namespace walk;
using namespace walk::gait;

struct StepsOptions {
  std::string plan, out, png;
  std::vector<std::string> limbs;
  bool no_momentum = false;
  bool continuous_wln = false;
  std::string gait = "flat";
  bool zmp_filter = false;
  bool lock_fingers = false;
  bool hold_posture = false;
  bool velocity_guard = false;
  bool keep_timing = false;
  bool damped_filter = false;
};

GaitOptions gaitPreset(const std::string& name, const std::string& robot) {
  if (name == "flat") return GaitOptions{};
  if (name == "terrain") return terrainGaitOptions(robot);
  if (name == "stairs") return stairsGaitOptions(robot);
  if (name == "toe-roll-stairs") return toeRollStairsGaitOptions(robot);
  throw std::runtime_error("--gait " + name + ": expected flat, terrain, stairs or toe-roll-stairs");
}

// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void writeTrajectoryCsv(const std::string& path, const Model& model, const GaitTrajectory& gait, const WalkPlan& plan) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << "t,phase,stance,step,zmp_ref_x,zmp_ref_y,zmp_ref_z,cog_x,cog_y,cog_z";
  for (const char* side : {"l", "r"})
    for (const char* c : {"x", "y", "z", "roll", "pitch", "yaw"}) f << ',' << side << "_sole_" << c;
  for (int i = 0; i < model.nq(); ++i) f << ',' << model.bodies[Model::bodyOfQ(i)].joint_name;
  f << '\n';
  KinematicsData kin(model);
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    f << buf;
  };
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const GaitSample& s = gait.samples[k];
    std::snprintf(buf, sizeof buf, "%.6f", s.t_s);
    f << buf << ',' << supportPhaseName(s.phase) << ',' << (plan.stance[k] == Side::Left ? "left" : "right") << ','
      << s.step;
    for (int i = 0; i < 3; ++i) put(s.p_WZmpRef(i));
    for (int i = 0; i < 3; ++i) put(s.p_WCog(i));
    forwardKinematicsFixedFoot(model, plan.q[k], plan.stance[k], plan.X_WStance[k], kin);
    for (const Side side : {Side::Left, Side::Right}) {
      const Pose& X = kin.X_WF[model.legs[index(side)].sole_frame];
      for (int i = 0; i < 3; ++i) put(X.p(i));
      const Eigen::Vector3d rpy = rollPitchYaw(X.R);
      for (int i = 0; i < 3; ++i) put(rpy(i));
    }
    for (int i = 0; i < model.nq(); ++i) put(plan.q[k](i));
    f << '\n';
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

void writePlot(const std::string& path, const GaitTrajectory& gait, const WalkPlan& plan) {
  std::vector<plot::Chart> panels(2);
  const char* axis[2] = {"x", "y"};
  for (int a = 0; a < 2; ++a) {
    plot::Series zmp{"ZMP reference", {}, {}}, cog{"COG (LQSI)", {}, {}};
    for (std::size_t k = 0; k < plan.size(); ++k) {
      zmp.x.push_back(gait.samples[k].t_s), zmp.y.push_back(gait.samples[k].p_WZmpRef(a));
      cog.x.push_back(gait.samples[k].t_s), cog.y.push_back(gait.samples[k].p_WCog(a));
    }
    panels[a].title = std::string("COG and ZMP reference, ") + axis[a];
    panels[a].x_label = "t [s]";
    panels[a].y_label = std::string(axis[a]) + " [m]";
    panels[a].series = {zmp, cog};
  }
  plot::writePng(path, panels);
}

void run(const StepsOptions& o) {
  const FootstepPlan plan = loadFootstepPlan(o.plan);
  if (plan.robot.empty()) throw std::runtime_error(o.plan + ": the plan names no robot");
  const Model model = loadRobot(plan.robot);
  const GaitLimits limits = gaitLimitsFromModel(model);
  try {
    validatePlan(plan, limits);
  } catch (const PlanError& e) {
    throw std::runtime_error(o.plan + ": rejected: " + e.what());
  }
  WalkPlannerOptions options;
  options.limb_frames = o.limbs;
  options.angular_momentum_task = !o.no_momentum;
  options.ik.wln_direction_rule = !o.continuous_wln;
  if (o.lock_fingers) options.ik.locked_joints = fingerJoints(model);
  if (o.hold_posture) options = noMomentumRowPlannerOptions(model, options);
  // --velocity-guard: the IK's velocity guard holds every joint within its URDF velocity limit at
  // each sample. Off by default: with it the shipped small robot's flat plans miss their IK
  // tolerance (neck_yaw held at its 7 rad/s limit); the re-timing below keeps the limits instead.
  if (o.velocity_guard) options.ik.velocity_limit_fraction = 1.0;
  const GaitOptions gait_options = gaitPreset(o.gait, plan.robot);
  const WalkPlanner planner(model, options);  // checks the limb names before the gait is built

  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpuSeconds();
  const GaitGenerator generator(limits, gait_options);
  std::vector<ZmpFilterPass> passes;
  int best_pass = -1;
  const MakeWalk make_walk = [&](const FootstepPlan& timed) {
    GaitTrajectory g = generator.generate(timed);
    if (!(o.zmp_filter || o.damped_filter)) {
      WalkPlan w = planner.plan(g);
      return std::make_pair(std::move(g), std::move(w));
    }
    const ZmpDynamicsFilterOptions filter_options = o.damped_filter ? dampedZmpFilterOptions() : ZmpDynamicsFilterOptions{};
    ZmpDynamicsFilterResult r = ZmpDynamicsFilter(model, limits, generator, planner, filter_options).run(std::move(g));
    passes = std::move(r.passes);
    best_pass = r.best_pass;
    return std::make_pair(std::move(r.gait), std::move(r.plan));
  };
  // Joint velocity limits: by default a plan that moves a joint faster than its URDF limit is
  // re-timed (every duration scaled, gait::planWithinJointVelocityLimits) and planned again;
  // --keep-timing plans once and refuses it instead. Either way a plan over a limit is never written.
  VelocityTimeScalingOptions scaling;
  if (o.keep_timing) scaling.max_passes = 1;
  VelocityTimedWalk timed;
  try {
    timed = planWithinJointVelocityLimits(model, plan, make_walk, scaling);
  } catch (const PlanError& e) {
    throw std::runtime_error(o.plan + ": rejected: " + e.what());
  }
  const double cpu_s = cpuSeconds() - cpu0;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  for (const ZmpFilterPass& p : passes) {
    if (!p.ik_success) {
      std::printf("ZMP filter pass %d: IK failed: %s\n", p.pass, p.ik_message.c_str());
      continue;
    }
    std::printf("ZMP filter pass %d: true ZMP min margin %.2f mm (t = %.3f s), %d samples outside, max |e| %.2f mm%s\n",
                p.pass, p.min_margin_m * 1e3, p.worst_t_s, p.samples_outside, p.max_error_m * 1e3,
                p.pass == best_pass ? "  <- written" : "");
  }
  const GaitTrajectory& gait = timed.gait;
  const WalkPlan& walk = timed.walk;
  if (!walk.success) throw std::runtime_error(o.plan + ": " + timed.message);
  if (!timed.within_limits)
    throw std::runtime_error(o.plan + ": refused: joint velocity limit exceeded: " + timed.message +
                             (o.keep_timing ? " (--keep-timing: not re-timed)" : ""));
  if (timed.steps_re_timed > 0) {
    std::string slowed;
    for (std::size_t p = 0; p < timed.phase_scale.size(); ++p) {
      if (!(timed.phase_scale[p] > 1.0)) continue;
      char one[64];
      if (p == 0) std::snprintf(one, sizeof one, "%sinitial DSP x%.2f", slowed.empty() ? "" : ", ", timed.phase_scale[p]);
      else if (p + 1 == timed.phase_scale.size())
        std::snprintf(one, sizeof one, "%sfinal DSP x%.2f", slowed.empty() ? "" : ", ", timed.phase_scale[p]);
      else std::snprintf(one, sizeof one, "%sstep %zu x%.2f", slowed.empty() ? "" : ", ", p - 1, timed.phase_scale[p]);
      slowed += one;
    }
    std::printf("re-timed for the joint velocity limits (%d plans): %s; the walk takes x%.3f as long; fastest joint "
                "now %s\n",
                timed.passes, slowed.c_str(), timed.time_scale, timed.peak.describe(model).c_str());
  }

  writeTrajectoryCsv(o.out, model, gait, walk);
  if (!o.png.empty()) writePlot(o.png, gait, walk);

  int total = 0, max_it = 0;
  double max_p = 0.0, max_o = 0.0;
  for (std::size_t k = 0; k < walk.size(); ++k) {
    total += walk.iterations[k];
    if (k > 0) max_it = std::max(max_it, walk.iterations[k]);
    max_p = std::max(max_p, walk.max_position_error_m[k]);
    max_o = std::max(max_o, walk.max_orientation_error_rad[k]);
  }
  std::printf("%s (%s, %zu steps): %zu samples over %.3f s (dt %.3f s), %d joints -> %s\n", o.plan.c_str(),
              model.name.c_str(), plan.steps.size(), walk.size(), gait.duration(), gait.dt_s, model.nq(), o.out.c_str());
  std::printf("IK iterations: %d in total (first sample %d, max %d per sample after it); max task error %.4f mm, %.4f mrad\n",
              total, walk.iterations[0], max_it, max_p * 1e3, max_o * 1e3);
  std::printf("planning (gait + IK): %.1f ms CPU, %.1f ms wall: %.0fx real time (CPU), %.0fx (wall)\n", cpu_s * 1e3,
              wall_s * 1e3, gait.duration() / std::max(cpu_s, 1e-9), gait.duration() / std::max(wall_s, 1e-9));
  if (!o.png.empty()) std::printf("plot -> %s\n", o.png.c_str());
}

void setup(CLI::App& app) {
  auto opts = std::make_shared<StepsOptions>();
  CLI::App* sub = app.add_subcommand("steps", "footstep plan -> gait -> whole-body IK at every sample -> joint trajectory CSV");
  sub->add_option("--plan", opts->plan, "footstep plan (YAML, docs/FOOTSTEP_PLAN.md)")->required();
  sub->add_option("--out", opts->out, "trajectory CSV")->required();
  sub->add_option("--png", opts->png, "optional plot of the COG and ZMP reference (x, y)");
  sub->add_option("--limbs", opts->limbs, "position tasks that follow the COG, e.g. l_hand,r_hand")->delimiter(',');
  sub->add_flag("--no-momentum", opts->no_momentum, "leave out the angular-momentum (z) task");
  sub->add_flag("--continuous-wln", opts->continuous_wln,
                "WLN weights 1 + |dH/dq| without Chan & Dubey's direction switch (the adult robot needs it)");
  sub->add_option("--gait", opts->gait,
                  "gait preset: flat (default), terrain (heel lift, slope swing), stairs, toe-roll-stairs (ZMP over the "
                  "trailing toe before its heel lifts)");
  sub->add_flag("--zmp-filter", opts->zmp_filter, "multibody ZMP filter: LQSI again on the true-ZMP error (docs/IK.md)");
  sub->add_flag("--lock-fingers", opts->lock_fingers, "keep the finger joints out of the IK");
  sub->add_flag("--velocity-guard", opts->velocity_guard,
                "hold every joint within its URDF velocity limit in the IK; refuse a plan that still exceeds one");
  sub->add_flag("--keep-timing", opts->keep_timing,
                "plan at the requested timing only: refuse (naming the joint and sample) a plan that moves a joint "
                "faster than its velocity limit instead of re-timing it");
  sub->add_flag("--hold-posture", opts->hold_posture,
                "no L_z row, fingers locked, IK null-space posture objective (the stairs' planner settings)");
  sub->add_flag("--damped-filter", opts->damped_filter,
                "multibody ZMP filter with the damped update (gain 0.6, 8 passes, 10 mm inset; implies --zmp-filter)");
  sub->callback([opts] { run(*opts); });
}

const walk::plan::CommandRegistration reg("steps", setup);

}  // namespace
