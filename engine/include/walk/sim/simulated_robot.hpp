#pragma once
// The simulated robot: one rig of the Bullet world (terrain + robot), the simulated motors, the
// sensors, the fall detector and the cycle runner, behind hw::RobotInterface. Built the same way
// for walk::scenario::ScenarioRun and the server's session, so that a scenario walked over DDS is
// the same simulation as in walk-sim.
//
// Construction places the robot at q with its pelvis at X_WPelvis (at rest), then arms the fall
// detector with the pelvis height above the support of that placement.
// read() gives the simulated encoders (SimulatedMotors::read) and the sensor readings of the last
// physics step; write() latches the command and runs one control period of physics
// (SimRunner::runCycle: servo torques, World::step, Sensors::sample, FallDetector::check per
// physics step). No allocation in read() or write().
//
// A robot whose motors are not the simulated ones (the server's CAN robot: emulated motor nodes
// drive this world) uses world(), sensors() and fallDetector() and steps the world itself.
#include <memory>

#include "walk/hw/robot_interface.hpp"
#include "walk/sim/fall_detector.hpp"
#include "walk/sim/sensors.hpp"
#include "walk/sim/sim_runner.hpp"
#include "walk/sim/simulated_motors.hpp"
#include "walk/sim/world.hpp"

namespace walk::sim {

struct SimulatedRobotParams {
  WorldParams world;            // physics step, solver iterations, gravity, contact
  MotorParams motors;
  SensorParams sensors;
  FallParams fall;
  double control_period_s = 0.005;  // a whole number of physics steps
};

class SimulatedRobot final : public hw::RobotInterface {
 public:
  // Throws std::invalid_argument (bad parameters, a control period that is not a whole number of
  // physics steps, a model without legs).
  SimulatedRobot(const Model& model, const terrain::Terrain& terrain, const SimulatedRobotParams& params,
                 const Eigen::VectorXd& q, const Pose& X_WPelvis);

  int numJoints() const override { return motors_.numJoints(); }
  void read(hw::JointState& joints, hw::SensorReadings& sensors) override;
  void write(const hw::JointCommand& command) override;

  World& world() { return world_; }
  const World& world() const { return world_; }
  Sensors& sensors() { return sensors_; }
  const Sensors& sensors() const { return sensors_; }
  FallDetector& fallDetector() { return fall_; }
  const FallDetector& fallDetector() const { return fall_; }
  SimulatedMotors& motors() { return motors_; }
  bool fallen() const { return fall_.fallen(); }
  double time() const { return world_.time(); }
  double controlPeriod_s() const { return runner_.controlPeriod_s(); }

 private:
  World world_;
  SimulatedMotors motors_;
  Sensors sensors_;
  FallDetector fall_;
  SimRunner runner_;
};

}  // namespace walk::sim
