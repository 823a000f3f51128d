#pragma once
// The backend-neutral motor interface of the control loop (section 7.2: motor nodes that take a
// position set-point every 5 ms control cycle and run their own joint servo at a higher rate).
//
// Per control cycle the controller calls read() (encoder positions, velocities, measured torques,
// fault flags) and then write() (position targets with velocity targets, feed-forward torques and
// the servo gains). The simulated backend (walk::sim::SimulatedMotors) and a CAN backend implement
// the same class. Both structs hold preallocated vectors: size them once with the joint count, so
// read() and write() never allocate.
//
// Joint order: the model's configuration order (q index j = body j + 1 of walk::Model).
// Units: rad, rad/s, N m, N m/rad, N m s/rad; t_s is the backend's clock in seconds.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace walk::hw {

// Per-joint fault bits (JointState::fault).
enum JointFault : std::uint32_t {
  kFaultNone = 0,
  kFaultTorqueSaturated = 1u << 0,  // the servo torque was clipped at the effort limit
  kFaultAtPositionLimit = 1u << 1,  // the joint is at (or beyond) a position limit
  kFaultCommunication = 1u << 2,    // no fresh reading from the motor node (hardware backends)
  kFaultOverTemperature = 1u << 3,  // reported by the motor node (hardware backends)
  kFaultEncoder = 1u << 4,          // encoder error reported by the motor node
  kFaultDrive = 1u << 5,            // the motor node is in its fault state (EMCY: over-current, following error)
};

struct JointState {
  JointState() = default;
  explicit JointState(int n_joints)
      : q(Eigen::VectorXd::Zero(n_joints)),
        q_dot(Eigen::VectorXd::Zero(n_joints)),
        tau(Eigen::VectorXd::Zero(n_joints)),
        fault(static_cast<std::size_t>(n_joints), kFaultNone) {}
  int size() const { return static_cast<int>(q.size()); }

  double t_s = 0.0;           // time of the reading [s]
  Eigen::VectorXd q;          // encoder positions [rad]
  Eigen::VectorXd q_dot;      // joint velocities [rad/s]
  Eigen::VectorXd tau;        // measured (applied) joint torques [N m]
  std::vector<std::uint32_t> fault;  // JointFault bits per joint
};

struct JointCommand {
  JointCommand() = default;
  // Targets zero, gains zero (a limp robot) until the caller fills them.
  explicit JointCommand(int n_joints)
      : q_target(Eigen::VectorXd::Zero(n_joints)),
        q_dot_target(Eigen::VectorXd::Zero(n_joints)),
        tau_ff(Eigen::VectorXd::Zero(n_joints)),
        kp(Eigen::VectorXd::Zero(n_joints)),
        kd(Eigen::VectorXd::Zero(n_joints)) {}
  int size() const { return static_cast<int>(q_target.size()); }

  Eigen::VectorXd q_target;      // position set-points [rad]
  Eigen::VectorXd q_dot_target;  // velocity set-points [rad/s] (zero: the servo damps to rest)
  Eigen::VectorXd tau_ff;        // feed-forward torques [N m]
  Eigen::VectorXd kp;            // position gains [N m/rad]
  Eigen::VectorXd kd;            // velocity gains [N m s/rad]
};

class MotorInterface {
 public:
  virtual ~MotorInterface() = default;
  virtual int numJoints() const = 0;
  // Fills `state` (sized numJoints()). Throws std::invalid_argument on a size mismatch.
  virtual void read(JointState& state) = 0;
  // Latches the command for the next control period. Throws std::invalid_argument on a size
  // mismatch or a non-finite / negative gain (naming the joint).
  virtual void write(const JointCommand& command) = 0;
  // The position stiffness per joint [N m/rad] of motors that hold gains of their own and ignore
  // the command's kp, kd (drives tuned from their inertia: the CAN configuration's command_gains:
  // false); empty when the joints get the command's kp (the default). A controller's plant gains
  // come from it (WalkingController::setServoStiffness).
  virtual Eigen::VectorXd ownServoStiffness() const { return {}; }
};

}  // namespace walk::hw
