#include "walk/sim/sim_runner.hpp"

#include <cmath>
#include <stdexcept>

namespace walk::sim {

SimRunner::SimRunner(World& world, SimulatedMotors& motors, Sensors& sensors, FallDetector* fall,
                     double control_period_s)
    : world_(world), motors_(motors), sensors_(sensors), fall_(fall) {
  const double ratio = control_period_s / world.dt();
  steps_per_cycle_ = static_cast<int>(std::lround(ratio));
  if (!(control_period_s > 0.0) || steps_per_cycle_ < 1 || std::abs(ratio - steps_per_cycle_) > 1e-9 * ratio)
    throw std::invalid_argument("SimRunner: control_period_s = " + std::to_string(control_period_s) +
                                " is not a whole number of physics steps of " + std::to_string(world.dt()) + " s");
}

void SimRunner::runCycle() {
  for (int k = 0; k < steps_per_cycle_; ++k) {
    motors_.applyTorques();
    world_.step();
    sensors_.sample();
    if (fall_ != nullptr) fall_->check();
  }
}

}  // namespace walk::sim
