#pragma once
// One robot in its world, walked by the closed-loop controller (walk::control::WalkingController).
// The server's control thread owns it:
//   - request handlers (loadScenario ... run) run between cycles and may allocate; a request
//     that needs a plan becomes a job (plan_job.hpp). In lockstep mode the job runs at once and
//     the reply carries its verdict; in real-time mode (SessionOptions::async_planning) it runs on
//     the planner thread, the reply is sent when the plan is ready or rejected (deferred), and
//     the control loop keeps running the current walk meanwhile;
//   - beginCycle() takes finished jobs and hands a ready plan over at its take-over sample;
//   - step() is one control cycle through hw::RobotInterface (robot read: joints + sensors ->
//     controller update -> robot write: one period of physics or of the CAN nodes -> fall
//     detection, events) and does not allocate;
//   - fillState() copies the state into a sample sized for the robot.
//
// Walking (docs/SERVER.md): footsteps and routes (walk::scenario::RoutePlanner over the current
// terrain) become a gait through GaitGenerator; WalkingController::start() runs off the control
// step and update() every cycle. A new plan, a queued plan, a route or a terrain edit touching the
// remaining path while walking re-plans the remaining steps from the footholds of the step in
// progress: the new gait continues the running one from the take-over sample (gait_splice.hpp:
// the rest of the step in progress, then the new steps, the COG re-planned by the LQSI from the
// running state) and a second controller started on it takes over at that sample (the next cycle
// in lockstep; lead time replan_lead_s in real time). Status "replanned" carries the latency from
// the request's arrival to the plan being ready (gait generated, controller started).
// Pause: the step in progress finishes and the robot holds double support (the remaining steps
// are kept); resume re-plans them from there; abort: the same stop, the queue cleared. After a fall
// no plan runs until the scenario is reset or loaded.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "walk/control/walking_controller.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/model/model.hpp"
#include "walk/scenario/expectations.hpp"
#include "walk/scenario/route_planner.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/server/events.hpp"
#include "walk/server/motor_backend.hpp"
#include "walk/server/plan_job.hpp"
#include "walk/server/plan_topic.hpp"
#include "walk/server/requests.hpp"
#include "walk/server/spsc_queue.hpp"

namespace walk::server {

using EventQueue = SpscQueue<Event>;

struct SessionOptions {
  std::string model = "small";   // robot: a shipped name (meshes/<model>/<model>.urdf) or a URDF path
  std::string scenarios_dir;     // empty: <source>/scenarios
  std::string scenario;          // initial scenario name; empty: flat ground
  double control_period_s = 0.005;
  double physics_dt_s = 0.001;
  bool async_planning = false;   // plan on the planner thread (real-time clock)
  double replan_lead_s = 0.05;   // async: take-over this long after the request is dispatched
  MotorBackendOptions motor_backend;  // sim | can (motor_backend.hpp)
  double world_bound_m = 100.0;       // a terrain move keeps the object inside (ValidationLimits)
  double world_bound_z_m = 10.0;
  // The IK's null-space pull towards the standing posture of the scenario's load, the same for
  // every walk of the session (WalkingController::setPostureReference; share of the posture error
  // removed per IK iteration, ControllerOptions::posture_gain). Walks start where the last ended:
  // without it the redundant joints wandered from walk to walk until one tripped its drive's
  // following-error window (docs/CAN.md, "Repeated routes"). It applies to the request walks (routes,
  // footsteps, re-plans, stops), not to the scenario's own walk, which walks as ScenarioRun walks it
  // (PlanJob::posture_reference; with it small_second_sim over DDS fell at step 22 of 24). 0: every
  // walk free from its own start (walk-server --posture-gain 0).
  double posture_gain = 0.02;
};

// Where a deferred reply goes.
struct ReplyTo {
  FixedText<72> client_id;
  std::uint64_t seq = 0;
  std::uint8_t kind = 0;
  bool valid = false;
};

struct HandlerResult {
  std::optional<std::string> reason;  // rejected with this reason
  bool deferred = false;              // the reply follows when the plan is ready or rejected
  static HandlerResult ok() { return {}; }
  static HandlerResult rejected(std::string r) { return {std::move(r), false}; }
};

class Session {
 public:
  // Throws std::runtime_error naming the model or scenario that does not load.
  Session(const SessionOptions& options, EventQueue& events);
  ~Session();

  HandlerResult loadScenario(const LoadScenarioRequest& request);
  HandlerResult footsteps(const FootstepRequest& request, double arrival_s, const ReplyTo& reply);
  HandlerResult route(const RouteRequest& request, double arrival_s, const ReplyTo& reply);
  HandlerResult terrainEdit(const TerrainEditRequest& request, double arrival_s);
  HandlerResult pause(double arrival_s);
  HandlerResult resume(double arrival_s, const ReplyTo& reply);
  HandlerResult abort(double arrival_s);
  // Walks the loaded scenario's plan or route (what walk-scenarios runs).
  HandlerResult run(double arrival_s, const ReplyTo& reply);

  void beginCycle();
  void step();
  void fillState(StateSample& out) const;

  const Model& model() const { return model_; }
  const ScenarioInfo& scenarioInfo() const { return info_; }
  const scenario::Scenario& scenario() const { return scenario_; }
  bool scenarioChanged() { const bool c = scenario_changed_; scenario_changed_ = false; return c; }
  // The plan the robot walks (topic plan): changed when a walk takes over (handOver) or a scenario
  // is set up; the snapshot shares the immutable gait (no copy, no scan on the control thread).
  const PlanSnapshot& planSnapshot() const { return plan_snapshot_; }
  bool planChanged() { const bool c = plan_changed_; plan_changed_ = false; return c; }
  double time() const;
  std::uint64_t cycle() const { return cycle_; }
  std::uint8_t mode() const;
  int stepsCompleted() const { return steps_completed_total_; }
  double controlPeriod_s() const { return options_.control_period_s; }
  // Latencies of the last plan that became ready [s] (< 0 before the first): request arrival to
  // the gait generated, and to the controller started on it (plan ready).
  double lastGaitLatency_s() const { return last_gait_latency_s_; }
  double lastPlanLatency_s() const { return last_plan_latency_s_; }
  // The last joint velocity check's note: "" (within the limits), the re-timing, or the joint over
  // its limit where re-timing could not help (the walk then goes on as requested).
  const std::string& timingNote() const { return timing_note_; }
  int replans() const { return replans_; }
  // A plan is waiting, planned or ready, or a request waits for one (docs/SERVER.md "Plan states").
  bool planning() const { return plan_state_ != PlanState::idle || pending_.has_value(); }
  // The plan's lifecycle: idle (none) -> waiting (real time: for its dispatch cycle, a lead before
  // the take-over) -> planning (its job runs) -> ready (for its take-over sample) -> idle (walked).
  enum class PlanState { idle, waiting, planning, ready };
  PlanState planState() const { return plan_state_; }
  static const char* planStateName(PlanState state);
  const terrain::Terrain& terrain() const;
  // The joint command of the last cycle (what the motors were sent).
  const hw::JointCommand& lastCommand() const;

 private:
  struct Rig;
  struct Walk;
  struct Intent {
    PlanKind kind = PlanKind::steps;
    bool abort = false;          // stop: abort (else pause)
    bool terrain_replan = false;  // caused by a terrain edit
    std::vector<gait::FootstepPlanStep> steps;
    std::optional<scenario::Route> route;
    std::optional<scenario::HeightSweep> height_sweep;
    gait::PlanDefaults defaults;
    gait::CogHeightSpec cog_height;
    double arrival_s = 0.0;
    ReplyTo reply;
    int attempts = 0;
    bool from_scenario_start = false;
    bool queue = false;  // steps: appended to the remaining steps of the walk
    bool timing_check = false;  // the joint velocity check of the walk handed over (PlanJob::timing_check)
    std::shared_ptr<const gait::GaitTrajectory> base;  // the running gait the job spliced onto
    int dispatch_cycle = 0;     // the running controller's cycle when the job was made
    int wait_until_cycle = -1;  // async: dispatched once the running controller reaches this cycle
    std::string cancelled;      // preempted (newer request, abort) while planned: the reply's reason
  };

  void build(const scenario::Scenario& s);
  // The plan state machine (session_plan.cpp).
  HandlerResult submit(Intent intent);
  void enter(PlanState to);               // the one place plan_state_ changes (throws std::logic_error off the table)
  bool inPlanning() const { return plan_state_ == PlanState::waiting || plan_state_ == PlanState::planning; }
  void planAgain(Intent intent);          // from planning / ready: the same intent again (<= 4 tries)
  HandlerResult submitStop(bool abort, double arrival_s);  // pause (false) or abort (true) of the current walk
  bool dispatch();                        // plan_'s job made and run / queued (or plan_ waits for its cycle)
  std::optional<std::string> take(PlanResult&& result);  // a finished job; the reason of a rejection
  void handOver();                        // swaps in the ready plan at its take-over sample
  void dispatchTimingCheck();             // the joint velocity check of the walk handed over, when due
  void replyTo(const ReplyTo& to, const std::optional<std::string>& reason);
  void notePlan(bool replanned);          // plan_snapshot_ of walk_ (none without a walk)
  std::vector<gait::FootstepPlanStep> remainingSteps(int k) const;
  std::optional<scenario::Route> remainingRoute() const;
  std::array<gait::FootPlacement, 2> standingFeet() const;
  bool walking() const;
  bool touchesPath(const terrain::Terrain& before, const terrain::Terrain& after) const;
  gait::FootstepPlanStep stepFromRequest(const Footstep& f, const FootstepRequest& r) const;
  Pose solePose(Side side) const;
  void reportWalk(const control::WalkingController& controller);  // session_cycle.cpp
  void reportAlarms();
  void walkContextNow(double lookback_s, char* out, std::size_t size) const;  // session_cycle.cpp
  void emit(const Event& event);
  void emitWalking(std::uint8_t status, std::uint64_t plan_id, double latency_s, std::string_view detail);
  Intent walkIntent() const;  // the loaded scenario's walk
  // The robot's safe stop (hw::RobotInterface; the `can` backend's motor nodes) raised, held by
  // step(), released (session_safe_stop.cpp).
  enum class SafeStopEvent { raised, held, recovered };
  void onSafeStop(SafeStopEvent event);

  SessionOptions options_;
  EventQueue& events_;
  Model model_;
  std::unique_ptr<Model> planner_model_;
  gait::GaitLimits limits_;
  std::unique_ptr<gait::GaitGenerator> generator_;
  std::unique_ptr<scenario::RoutePlanner> route_planner_;
  std::array<std::unique_ptr<control::WalkingController>, 2> controllers_;
  int active_ = 0;
  bool controller_started_ = false;
  scenario::Scenario scenario_;
  gait::PlanDefaults request_defaults_;
  gait::CogHeightSpec request_cog_height_;
  ScenarioInfo info_;
  bool scenario_changed_ = true;
  PlanSnapshot plan_snapshot_;
  bool plan_changed_ = false;
  std::unique_ptr<Rig> rig_;
  std::unique_ptr<PlannerThread> planner_;

  std::unique_ptr<Walk> walk_;
  PlanState plan_state_ = PlanState::idle;
  std::optional<Intent> plan_;        // the intent of the plan while waiting / planning / ready
  std::optional<PlanResult> ready_;   // the plan while ready
  std::optional<Intent> pending_;     // real time: the next request, dispatched when the state is idle again
  std::vector<gait::FootstepPlanStep> paused_steps_;  // kept by a pause for resume
  std::optional<scenario::Route> paused_route_;
  bool paused_ = false;
  std::uint64_t next_plan_id_ = 1;
  std::uint64_t cycle_ = 0;
  double last_gait_latency_s_ = -1.0, last_plan_latency_s_ = -1.0;
  int replans_ = 0;
  int steps_completed_total_ = 0;
  bool walked_since_load_ = false;
  std::array<gait::FootPlacement, 2> start_feet_{};
  // The loaded scenario's own walk (scenario::scenarioWalk, the gait ScenarioRun walks): the robot
  // is placed in its first posture at the load, and "run" walks this gait while the robot has not
  // walked since the load. Null for a scenario without a walk; scenario_walk_error_ when it does not plan.
  std::shared_ptr<const gait::GaitTrajectory> scenario_gait_;
  std::vector<gait::FootstepPlanStep> scenario_steps_;
  std::string scenario_walk_error_;
  std::uint64_t load_cycle_ = 0;  // cycle_ when the scenario was set up (build)
  scenario::ZmpErrorStats zmp_error_;
  std::optional<std::string> sync_error_;
  // The walk handed over was planned as requested: its joint velocity check is dispatched next
  // (beginCycle, once no other plan is under way). timing_note_: the last check's note.
  bool timing_check_due_ = false;
  std::string timing_note_;
  bool stop_after_failed_replan_ = false;
  bool robot_resettable_ = true;  // the robot is the simulation alone (run() may set the scenario up again)
};

}  // namespace walk::server
