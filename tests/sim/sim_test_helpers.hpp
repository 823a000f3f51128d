#pragma once
// A robot standing in a simulated world, for the tests of tests/sim/.
#include <memory>
#include <string>

#include "robots.hpp"
#include "walk/sim/joint_gains.hpp"
#include "walk/sim/sim_runner.hpp"
#include "walk/sim/standing_pose.hpp"

namespace walk::sim::test {

// The shipped robots, loaded once per test executable.
inline const Model& robot(const std::string& name) {
  return name == "small" ? walk::test::smallRobot() : walk::test::adultRobot();
}

// Robot placed in a crouched standing posture on `terrain` (soles at support_z_m), PD servos
// holding that posture with the default gains, sensors and fall detector wired into a runner.
struct StandingRig {
  StandingRig(const Model& model, const terrain::Terrain& terrain = terrain::Terrain(),
              const WorldParams& world_params = {}, const SensorParams& sensor_params = {},
              double support_z_m = 0.0, const Eigen::Vector2d& feet_xy = Eigen::Vector2d::Zero(),
              const MotorParams& motor_params = {})
      : q0(crouchedPosture(model)),
        placement(standingPlacement(model, q0, feet_xy, support_z_m)),
        world(model, terrain, world_params),
        motors(world, motor_params),
        command(model.nq()),
        state(model.nq()) {
    world.setRobotState(q0, Eigen::VectorXd::Zero(model.nq()), placement.X_WPelvis);
    gains = servoGains(model);
    command.q_target = q0;
    command.kp = gains.kp;
    command.kd = gains.kd;
    motors.write(command);
    sensors = std::make_unique<Sensors>(world, sensor_params);
    fall = std::make_unique<FallDetector>(world, placement.pelvis_height_m);
    runner = std::make_unique<SimRunner>(world, motors, *sensors, fall.get());
  }
  // Runs whole control cycles for duration_s of simulated time.
  void run(double duration_s) {
    const int cycles = static_cast<int>(std::lround(duration_s / runner->controlPeriod_s()));
    for (int i = 0; i < cycles; ++i) runner->runCycle();
  }

  Eigen::VectorXd q0;
  StandingPlacement placement;
  World world;
  SimulatedMotors motors;
  hw::JointCommand command;
  hw::JointState state;
  JointGains gains;
  std::unique_ptr<Sensors> sensors;
  std::unique_ptr<FallDetector> fall;
  std::unique_ptr<SimRunner> runner;
};

}  // namespace walk::sim::test
