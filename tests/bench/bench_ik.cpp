// Whole-body IK benchmarks (issue 4).
//  - IkIteration/<robot>: one IK iteration on the (3-39) task set (stance orientation, swing
//    pose, hands, head when it has a frame, COG, L_z): forward kinematics, global F-Jacobian,
//    task errors, RWLN step with the interior guard, and the evaluation of the new posture
//    (solve() with min = max = 1 iteration from the same start each time).
//  - WalkPlan10Steps/small: the 10-step flat walk of scenarios/plans/small_flat_10.yaml, gait
//    generation (LQSI over the walk) plus the IK at every 5 ms sample; counter
//    real_time_ratio = walk duration / planning time.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/ik/initial_posture.hpp"
#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

using namespace walk;

void IkIteration(benchmark::State& state, const std::string& robot) {
  const Model model = loadUrdf(robotUrdfPath(robot));
  const ik::InitialPosture start = ik::solveCrouchedPosture(model, robot == "adult" ? 0.06 : 0.02);
  const TaskSet tasks = makeBipedTaskSet(model, {"l_hand", "r_hand", "head"});
  ik::IkOptions o;
  o.min_iterations = 1;
  o.max_iterations = 1;
  ik::WholeBodyIk solver(model, tasks, o);
  // Targets: the start posture's, with the swing foot and the COG moved as in one walking sample.
  KinematicsData kin(model);
  forwardKinematicsFixedFoot(model, start.q, Side::Left, start.X_WSole[0], kin);
  std::vector<ik::IkTaskTarget> targets(tasks.tasks.size());
  for (size_t t = 0; t < tasks.tasks.size(); ++t) {
    const Task& task = tasks.tasks[t];
    const int f = task.frame == kSwingSoleFrame ? model.legs[1].sole_frame : task.frame;
    const Pose X = f >= 0 ? kin.X_WF[f] : (task.body >= 0 ? kin.X_WB[task.body] : Pose{});
    targets[t].p_W = task.kind == TaskKind::Cog ? kin.p_WCog : X.p;
    targets[t].R_W = X.R;
  }
  targets[1].p_W += Eigen::Vector3d(0.0005, 0.0, 0.0002);
  targets[tasks.tasks.size() - 2].p_W += Eigen::Vector3d(0.0002, 0.0001, 0.0);
  ik::IkRequest req;
  req.stance = Side::Left;
  req.X_WS = start.X_WSole[0];
  req.targets = targets;
  req.q_prev = &start.q;
  Eigen::VectorXd q = start.q;
  for (auto _ : state) {
    q = start.q;
    const ik::IkResult& r = solver.solve(req, q);
    benchmark::DoNotOptimize(r.iterations);
    benchmark::DoNotOptimize(q.data());
  }
  state.counters["task_rows"] = tasks.rows();
  state.counters["nq"] = model.nq();
}

void WalkPlan10Steps(benchmark::State& state, const std::string& robot) {
  const Model model = loadUrdf(robotUrdfPath(robot));
  const gait::FootstepPlan plan =
      gait::loadFootstepPlan(std::string(WALK_SOURCE_DIR) + "/scenarios/plans/" + robot + "_flat_10.yaml");
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(model);
  const gait::GaitGenerator generator(limits);
  gait::WalkPlannerOptions options;
  options.limb_frames = {"l_hand", "r_hand"};
  const gait::WalkPlanner planner(model, options);
  double duration_s = 0.0;
  std::size_t samples = 0;
  for (auto _ : state) {
    const gait::GaitTrajectory gait = generator.generate(plan);
    const gait::WalkPlan walk = planner.plan(gait);
    if (!walk.success) state.SkipWithError(walk.message.c_str());
    duration_s = gait.duration();
    samples = walk.size();
    benchmark::DoNotOptimize(walk.q.back().data());
  }
  state.counters["walk_s"] = duration_s;
  state.counters["samples"] = static_cast<double>(samples);
  // Walk seconds per planning second.
  state.counters["real_time_ratio"] =
      benchmark::Counter(duration_s, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK_CAPTURE(IkIteration, small, std::string("small"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(IkIteration, adult, std::string("adult"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(WalkPlan10Steps, small, std::string("small"))->Unit(benchmark::kMillisecond);

}  // namespace
