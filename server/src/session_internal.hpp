#pragma once
// The session's parts shared by its files (session.hpp; private to server/src): the robot of
// the scenario (Rig) and the walk the active controller executes (Walk).
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "walk/hw/robot_interface.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/scenario_run.hpp"
#include "walk/server/session.hpp"
#include "walk/sim/simulated_robot.hpp"

namespace walk::server {

// The robot of one scenario: the simulated robot (world, simulated motors, sensors, fall detector,
// runner: the rig ScenarioRun walks) and, for the `can` backend, the CAN robot whose emulated
// nodes drive its world. The control loop sees one hw::RobotInterface, robot().
struct Session::Rig {
  Rig(const Model& model, const scenario::Scenario& s, int solver_iterations, const Eigen::VectorXd& q0, const Pose& X_WPelvis)
      : sim(model, s.terrain, scenario::simulatedRobotParams(s, solver_iterations), q0, X_WPelvis),
        command(model.nq()),
        state(model.nq()),
        prev_fault(static_cast<std::size_t>(model.nq()), 0u),
        last_alarm_t(static_cast<std::size_t>(model.nq()), -1e9) {}
  hw::RobotInterface& robot() { return hardware ? *hardware : static_cast<hw::RobotInterface&>(sim); }
  const hw::RobotInterface& robot() const { return hardware ? *hardware : static_cast<const hw::RobotInterface&>(sim); }
  sim::SimulatedRobot sim;
  std::unique_ptr<hw::RobotInterface> hardware;  // motorBackendRobot(): the robot over sim's world, else null
  hw::JointCommand command;
  hw::JointState state;
  hw::SensorReadings sensors;
  std::vector<std::uint32_t> prev_fault;
  std::vector<double> last_alarm_t;
  bool fall_reported = false;
};

// A plan (real time) not ready this long after its request is refused, not walked: with the
// validation's work bounds a route or footstep plan is ready in milliseconds (docs/SERVER.md).
constexpr double kPlanBudget_s = 2.0;

// The walk the active controller executes.
struct Session::Walk {
  std::uint64_t id = 0;
  PlanKind kind = PlanKind::steps;
  bool abort = false;
  std::shared_ptr<const gait::GaitTrajectory> gait;
  std::shared_ptr<const scenario::StepContexts> contexts;  // fall / stop reasons (PlanResult::contexts)
  std::vector<gait::FootstepPlanStep> steps;
  std::optional<scenario::Route> route;
  gait::PlanDefaults defaults;
  gait::CogHeightSpec cog_height;
  int last_started = -1, last_completed = -1;
  bool end_reported = false, failure_reported = false;
  // A stop (pause / abort) of a walk: that walk's plan id, its steps done before the stop's first
  // step and its step count (the paused status reports the walk's progress, resume its id).
  std::uint64_t origin_id = 0;
  int origin_done = 0, origin_total = 0;
  int stepCount() const { return static_cast<int>(steps.size()); }
};

}  // namespace walk::server
