#pragma once
// One (re-)planning job and the thread that runs them (live re-planning, docs/SERVER.md).
//
// A job is a snapshot taken by the control thread between cycles: the running gait (shared,
// immutable) and the sample where the new gait takes over, or the standing feet; the steps, or
// the route to plan over a copy of the current terrain (walk::scenario::RoutePlanner), or a stop;
// the timing and COG height; the posture expected at the take-over. runPlanJob() plans the
// footsteps (route), generates the gait (GaitGenerator: SSP/DSP schedule, ZMP reference, COG
// height, LQSI), splices it onto the running gait (gait_splice.hpp) and starts the spare
// WalkingController on it (start() sizes the per-gait arrays and solves the first samples of the
// planned motion from the posture expected at the take-over; the rest is solved a window ahead in
// the controller's update()). In real-time mode PlannerThread runs jobs off the control thread: jobs in and results
// out through SPSC queues, a semaphore wakes the worker; the control loop never waits for it.
#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <semaphore>
#include <string>
#include <thread>
#include <vector>

#include "walk/control/walking_controller.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/scenario/route_planner.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/walk_context.hpp"
#include "walk/server/spsc_queue.hpp"

namespace walk::server {

enum class PlanKind : std::uint8_t { steps, route, stop };

struct PlanJob {
  std::uint64_t id = 0;
  PlanKind kind = PlanKind::steps;
  double arrival_s = 0.0;  // monotonicSeconds() when the request arrived
  std::shared_ptr<const gait::GaitTrajectory> running;  // null: the robot stands
  int k_splice = 0;                                      // running's sample where the new gait begins
  std::array<gait::FootPlacement, 2> standing_feet{};    // when standing (index(Side))
  gait::FootstepPlan plan;  // defaults, cog_height, terrain (a copy); steps for PlanKind::steps
  std::optional<scenario::Route> route;
  std::optional<scenario::HeightSweep> height_sweep;
  // A gait generated already for the standing robot (the scenario's own walk, scenario::scenarioWalk)
  // with its steps in plan.steps: no footsteps are planned and no gait generated.
  std::shared_ptr<const gait::GaitTrajectory> prepared;
  // The joint velocity check of a walk already handed over (steps: its remaining steps): the
  // steps are planned through scenario::velocityTimedGait; within the limits (or not re-timeable)
  // the result is `unchanged` and carries the note, else the re-timed walk is spliced on.
  bool timing_check = false;
  // The walk pulls its redundant joints towards the session's standing posture
  // (WalkingController::setPostureReference): every walk but the scenario's own, which walks as
  // ScenarioRun walks it.
  bool posture_reference = true;
  double stop_ramp_s = 0.3, stop_hold_s = 1.0;
  Eigen::VectorXd q_now;  // joint targets expected at the take-over (the controller's warm start)
  // Shared with the control thread only through this job (the spare controller is not in use).
  control::WalkingController* controller = nullptr;
  const gait::GaitGenerator* generator = nullptr;
  const scenario::RoutePlanner* route_planner = nullptr;
};

struct PlanResult {
  std::uint64_t id = 0;
  bool ok = false;
  std::string error;
  PlanKind kind = PlanKind::steps;
  std::shared_ptr<const gait::GaitTrajectory> gait;
  // Each step of gait in the user's terms (which foot, the height change, the edge), for the fall
  // and stop reasons the control thread reports without allocating (walk_context.hpp).
  std::shared_ptr<const scenario::StepContexts> contexts;
  std::vector<gait::FootstepPlanStep> steps;  // the new gait's steps (the carried step first)
  int carried_step = -1;                      // running's step carried over as step 0
  int k_splice = 0;
  bool spliced = false;
  double arrival_s = 0.0, gait_ready_s = 0.0, ready_s = 0.0;  // monotonic
  // The joint velocity limits (docs/SERVER.md, "Joint velocity limits"). A walk is planned as
  // requested, so that a re-plan is ready within its latency budget; timing_check_due: its joint
  // speeds are checked by a follow-up job (PlanJob::timing_check) once it is walked. The follow-up's
  // result: unchanged (the walk stays as it is) or the re-timed walk; time_scale, the walk's
  // duration over the requested one, and timing_note, "" or the re-timing / the joint over its limit.
  bool posture_reference = true;  // the job's (PlanJob::posture_reference)
  bool timing_check_due = false;
  bool unchanged = false;
  double time_scale = 1.0;
  std::string timing_note;
};

PlanResult runPlanJob(const PlanJob& job);

// The worker runs at SCHED_FIFO one below the real-time loop (realtimeFifoPriority() - 1,
// loop_clock.hpp) when the system allows it, so a re-plan is not delayed by other processes on a
// loaded machine while the control loop still preempts it; else at normal priority.
class PlannerThread {
 public:
  PlannerThread();  // throws std::invalid_argument for a bad WALK_RT_PRIORITY
  int fifoPriority() const { return fifo_priority_.load(); }  // obtained (0: normal scheduler)
  ~PlannerThread();
  PlannerThread(const PlannerThread&) = delete;
  PlannerThread& operator=(const PlannerThread&) = delete;
  bool submit(PlanJob&& job);      // control thread; false when the queue is full
  bool poll(PlanResult& out);      // control thread
 private:
  void run();
  SpscQueue<PlanJob> jobs_{4};
  SpscQueue<PlanResult> results_{4};
  std::counting_semaphore<64> wake_{0};
  std::atomic<bool> stop_{false};
  int fifo_priority_requested_ = 0;
  std::atomic<int> fifo_priority_{0};
  std::thread thread_;
};

}  // namespace walk::server
