#pragma once
// The robot as the control loop sees it, in ros2_control's shape (a hardware interface with
// read() and write() once per control cycle): the one seam between control and hardware.
//
// Per control cycle the caller (walk::scenario::ScenarioRun, the server's session) does
//     robot.read(joints, sensors);            // encoders + ankle F/T + IMU of the last period
//     controller.update(joints, sensors, command);
//     robot.write(command);                   // the command for the next period; the period runs
// The controller (walk::control) sees only these types: it depends on hw/ and the model, never on
// the simulator. Two robots implement the class:
//   walk::sim::SimulatedRobot      the Bullet world with its simulated motors, sensors and fall
//                                  detector (sim/simulated_robot.hpp): write() steps the physics
//                                  by one control period;
//   walk::server::CanRobot         the joints behind CANopen motor nodes (RPDO + SYNC out, TPDO
//                                  in; motor_backend.hpp), write() sends and waits for the answers.
//
// A robot whose motor nodes can fault has a safe stop (section 6.3: a node lost, an EMCY, a drive
// fault): it latches in write() and is reported by lastChange(); while it follows (the caller's
// commands still go out to the healthy joints) the caller finishes its stop, then calls
// holdSafeStop(); the robot releases it by itself once every node is ready again (recovered).
// The simulated robot never stops (the defaults below).
//
// Joint order: the model's configuration order (q index j = body j + 1 of walk::Model).
// read() and write() do not allocate.
#include <string>

#include "walk/hw/motor_interface.hpp"
#include "walk/hw/sensor_readings.hpp"

namespace walk::hw {

// What holdSafeStop() holds: the positions read when the alarm came (feed-forward torque 0), or
// the last command written (its targets and feed-forward torques).
enum class SafeStopHold { measured, last_command };

// The change of the safe stop in the last write().
enum class SafeStopChange { none, raised, recovered };

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  virtual int numJoints() const = 0;
  // The joints (sized numJoints()) and the sensors as at the end of the last control period.
  // Throws std::invalid_argument on a size mismatch.
  virtual void read(JointState& joints, SensorReadings& sensors) = 0;
  // Latches the command and runs one control period with it. Throws std::invalid_argument on a
  // size mismatch or a non-finite / negative gain (naming the joint).
  virtual void write(const JointCommand& command) = 0;
  // As MotorInterface::ownServoStiffness: the joints' stiffness when the motors keep their own
  // gains, else empty.
  virtual Eigen::VectorXd ownServoStiffness() const { return {}; }

  // --- the safe stop (robots with motor nodes that can fault) ----------------------------------
  virtual SafeStopChange lastChange() const { return SafeStopChange::none; }
  virtual bool safeStopped() const { return false; }
  // Latched, and the caller's commands still go out (its stop is under way).
  virtual bool safeStopFollowing() const { return false; }
  // Ends the following: from the next write() every joint holds `at`.
  virtual void holdSafeStop(SafeStopHold at) { (void)at; }
  // What raised the safe stop (bus, node, joint, cause), "" when none.
  virtual const std::string& alarmText() const;
  // The joint named first in alarmText() ("" when none).
  virtual std::string alarmJoint() const { return {}; }
};

inline const std::string& RobotInterface::alarmText() const {
  static const std::string none;
  return none;
}

}  // namespace walk::hw
