#include "walk/sim/simulated_robot.hpp"

namespace walk::sim {

namespace {

// The robot placed (the world is returned so that the members after it see the placement).
World& placed(World& world, const Eigen::VectorXd& q, const Pose& X_WPelvis) {
  world.setRobotState(q, Eigen::VectorXd::Zero(q.size()), X_WPelvis);
  return world;
}

double pelvisAboveSupport_m(const World& world) {
  const Pose X_WP = world.pelvisPose();
  return X_WP.p.z() - world.terrain().groundHeight(X_WP.p.x(), X_WP.p.y(), X_WP.p.z());
}

}  // namespace

SimulatedRobot::SimulatedRobot(const Model& model, const terrain::Terrain& terrain, const SimulatedRobotParams& params,
                               const Eigen::VectorXd& q, const Pose& X_WPelvis)
    : world_(model, terrain, params.world),
      motors_(placed(world_, q, X_WPelvis), params.motors),
      sensors_(world_, params.sensors),
      fall_(world_, pelvisAboveSupport_m(world_), params.fall),
      runner_(world_, motors_, sensors_, &fall_, params.control_period_s) {}

void SimulatedRobot::read(hw::JointState& joints, hw::SensorReadings& sensors) {
  motors_.read(joints);
  sensors = sensors_.readings();
}

void SimulatedRobot::write(const hw::JointCommand& command) {
  motors_.write(command);
  runner_.runCycle();
}

}  // namespace walk::sim
