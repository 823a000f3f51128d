#pragma once
// The closed-loop walking controller (issue 5, Fig. 4-5): once per control cycle it reads the
// joints (hw::MotorInterface::read) and the sensors, corrects the LQSI state from the measured
// ZMP, re-plans the horizontal COG in receding horizon over the gait's ZMP reference, stabilises
// (ZMP / COG feedback, landing control), solves the whole-body IK for the corrected targets and
// writes joint targets with feed-forward torques (hw::MotorInterface::write).
//
// Contract used by the scenario runner (walk/scenario) and the server (server/): the members
// below keep their meaning; the implementation may add options and accessors.
// No allocation, lock or I/O in update() after start().
#include <string>

#include <Eigen/Core>

#include "walk/gait/gait_generator.hpp"
#include "walk/hw/motor_interface.hpp"
#include "walk/model/model.hpp"
#include "walk/sim/sensors.hpp"

namespace walk::control {

struct ControllerOptions {
  double control_period_s = 0.005;
  bool zmp_feedback = true;  // LQSI state corrected from the measured ZMP (Fig. 4-5)
  bool stabiliser = true;    // ZMP / COG feedback and landing control on top of the pattern
};

// What happened in one control cycle (reports, plots, the server's state topic).
struct CycleRecord {
  double t_s = 0.0;
  gait::SupportPhase phase = gait::SupportPhase::dsp;
  Side stance = Side::Left;
  int step = -1;                                               // as GaitSample::step
  Eigen::Vector3d p_WCogPlanned = Eigen::Vector3d::Zero();     // the gait's COG
  Eigen::Vector3d p_WCogCommanded = Eigen::Vector3d::Zero();   // after feedback (the IK target)
  Eigen::Vector3d p_WCogEstimated = Eigen::Vector3d::Zero();   // from encoders + IMU + stance foot
  Eigen::Vector3d p_WZmpRef = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WZmpModel = Eigen::Vector3d::Zero();       // LQSI model ZMP
  Eigen::Vector3d p_WZmpMeasured = Eigen::Vector3d::Zero();    // from the foot F/T sensors
  bool zmp_measured_valid = false;
  int ik_iterations = 0;
};

class WalkingController {
 public:
  WalkingController(const Model& model, ControllerOptions options = {});

  // Starts a gait from the robot's current joint positions (the gait begins where the robot
  // stands). Allocates what update() needs.
  void start(const gait::GaitTrajectory& gait, const Eigen::VectorXd& q_now);
  // One control cycle.
  void update(const hw::JointState& joints, const sim::SensorReadings& sensors, hw::JointCommand& command);

  bool running() const;        // started and not finished / failed
  bool finished() const;       // the gait's last sample has been executed
  bool failed() const;         // the IK or a check stopped the walk; error() says why
  const std::string& error() const;
  const CycleRecord& lastRecord() const;
};

}  // namespace walk::control
