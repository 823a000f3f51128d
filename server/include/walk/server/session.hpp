#pragma once
// One robot in its world: the scenario (terrain, start), the Bullet world with simulated motors,
// sensors and fall detection, and the walk being executed. The server's control thread owns it:
//   - request handlers (loadScenario ... abort) run between cycles and may allocate (planning);
//     they return the reason of a rejection that needs the session's state (unknown scenario or
//     object id, a plan beyond the robot's reach, the robot has fallen);
//   - beginCycle() does the between-cycle work (starting a queued plan);
//   - step() is one control cycle and does not allocate;
//   - fillState() copies the state into a sample sized for the robot (no allocation).
// Events (footstep / walking status, alarms) go to the event queue given at construction.
//
// Walking: a footstep plan (or the footsteps of a route, route_footsteps.hpp) becomes a gait
// (walk::gait::GaitGenerator: SSP/DSP schedule, ZMP reference, LQSI COG) and a joint trajectory
// (walk::gait::WalkPlanner, whole-body IK per sample) that step() plays through the motors' servos
// (the open-loop pattern; walk::control::WalkingController replaces the playback once it exists).
// A plan given while walking (override) is planned at once from the footholds of the step in
// progress and takes over at its landing (walking status "replanned" with the latency from the
// request's arrival to the plan being ready); a queued plan starts when the current one ends.
// Pause stops at the next double support; abort finishes the step in progress, stops in double
// support and clears the queue; after a fall no plan runs until the scenario is reset or loaded.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/model/model.hpp"
#include "walk/server/events.hpp"
#include "walk/server/requests.hpp"
#include "walk/server/spsc_queue.hpp"
#include "walk/sim/fall_detector.hpp"
#include "walk/sim/joint_gains.hpp"
#include "walk/sim/sensors.hpp"
#include "walk/sim/sim_runner.hpp"
#include "walk/sim/simulated_motors.hpp"
#include "walk/sim/world.hpp"

namespace walk::server {

using EventQueue = SpscQueue<Event>;

struct SessionOptions {
  std::string model = "small";       // robot description: meshes/<model>/<model>.urdf
  std::string scenarios_dir;         // empty: <source>/scenarios
  std::string scenario;              // initial scenario name; empty: flat ground
  double control_period_s = 0.005;
  double physics_dt_s = 0.001;
};

// A scenario as the session uses it (scenario_loader.hpp).
struct SessionScenario {
  std::string name;
  std::string yaml;
  terrain::Terrain terrain;
  Eigen::Vector2d start_xy_m = Eigen::Vector2d::Zero();  // midpoint between the feet
};

class Session {
 public:
  // Throws std::runtime_error naming the model or scenario that does not load.
  Session(const SessionOptions& options, EventQueue& events);
  ~Session();

  std::optional<std::string> loadScenario(const LoadScenarioRequest& request);
  std::optional<std::string> footsteps(const FootstepRequest& request, double arrival_s);
  std::optional<std::string> route(const RouteRequest& request, double arrival_s);
  std::optional<std::string> terrainEdit(const TerrainEditRequest& request);
  std::optional<std::string> pause();
  std::optional<std::string> resume();
  std::optional<std::string> abort();

  void beginCycle();
  void step();
  void fillState(StateSample& out) const;

  const Model& model() const { return model_; }
  const ScenarioInfo& scenarioInfo() const { return info_; }
  bool scenarioChanged() { const bool c = scenario_changed_; scenario_changed_ = false; return c; }
  double time() const;
  std::uint64_t cycle() const { return cycle_; }
  std::uint8_t mode() const;
  int stepsCompleted() const;
  double controlPeriod_s() const { return options_.control_period_s; }
  // Latency of the last plan (request arrival to plan ready) [s]; < 0 before the first plan.
  double lastPlanLatency_s() const { return last_plan_latency_s_; }
  const terrain::Terrain& terrain() const;

 private:
  struct Rig;
  struct ActivePlan;

  void build(const SessionScenario& scenario);
  std::optional<std::string> startOrQueue(gait::FootstepPlan plan, std::uint8_t execution_mode, double arrival_s);
  std::unique_ptr<ActivePlan> makePlan(const gait::FootstepPlan& plan, std::string& error) const;
  gait::FootstepPlan planFromRequest(const FootstepRequest& request) const;
  std::array<gait::FootPlacement, 2> plannedStartFeet() const;
  Pose solePose(Side side) const;
  void emit(const Event& event);
  void emitWalking(std::uint8_t status, std::uint64_t plan_id, double latency_s, std::string_view detail);
  void switchTo(std::unique_ptr<ActivePlan> plan);

  SessionOptions options_;
  EventQueue& events_;
  Model model_;
  gait::GaitLimits limits_;
  gait::GaitGenerator generator_;
  gait::WalkPlanner planner_;
  sim::JointGains gains_;
  SessionScenario scenario_;
  ScenarioInfo info_;
  bool scenario_changed_ = true;
  std::unique_ptr<Rig> rig_;

  std::unique_ptr<ActivePlan> active_, pending_override_;
  std::unique_ptr<ActivePlan> retired_;  // finished in step(), freed in beginCycle()
  std::optional<gait::FootstepPlan> queued_plan_;  // planned when the active plan ends
  double queued_arrival_s_ = 0.0;
  std::uint64_t next_plan_id_ = 1;
  bool pause_requested_ = false, paused_ = false, abort_requested_ = false;
  std::uint64_t cycle_ = 0;
  double last_plan_latency_s_ = -1.0;
  int steps_completed_total_ = 0;
};

}  // namespace walk::server
