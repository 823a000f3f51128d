#pragma once
// One control cycle of the simulated robot: the controller reads the motors and sensors, writes
// its command, then runCycle() advances the physics by control_period_s (5 ms: 5 steps at 1 kHz),
// each step: servo torques (SimulatedMotors::applyTorques), World::step, Sensors::sample and, when
// given, FallDetector::check.
#include "walk/sim/fall_detector.hpp"
#include "walk/sim/sensors.hpp"
#include "walk/sim/simulated_motors.hpp"

namespace walk::sim {

class SimRunner {
 public:
  // Throws std::invalid_argument when control_period_s is not a whole number of physics steps.
  SimRunner(World& world, SimulatedMotors& motors, Sensors& sensors, FallDetector* fall = nullptr,
            double control_period_s = 0.005);
  void runCycle();
  int stepsPerCycle() const { return steps_per_cycle_; }
  double controlPeriod_s() const { return steps_per_cycle_ * world_.dt(); }

 private:
  World& world_;
  SimulatedMotors& motors_;
  Sensors& sensors_;
  FallDetector* fall_;
  int steps_per_cycle_;
};

}  // namespace walk::sim
