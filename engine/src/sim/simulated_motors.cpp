#include "walk/sim/simulated_motors.hpp"

#include "walk/kinematics/robot_facts.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walk::sim {

SimulatedMotors::SimulatedMotors(World& world, const MotorParams& params)
    : world_(world), n_(world.model().nq()), params_(params), rng_(params.seed), command_(n_),
      effort_max_(n_), q_min_(n_), q_max_(n_), tau_explicit_(Eigen::VectorXd::Zero(n_)) {
  if (params.resolution_rad < 0.0 || params.position_noise_rad < 0.0 || params.velocity_noise_rad_s < 0.0)
    throw std::invalid_argument("SimulatedMotors: encoder resolution and noise must be >= 0");
  for (int j = 0; j < n_; ++j) {
    const JointLimits& l = world.model().bodies[Model::bodyOfQ(j)].limits;
    // The torque a motor can give: its URDF effort limit, or, where the model's effort limits look
    // like an author's placeholder (the same value on every joint), the derived servo effort the
    // gains use (walk::servoEffortNm): JVRC-1's uniform 100 N m held its stance knee 0.1-0.15 rad
    // below its command on a 10 cm step up (the COG 0.13 m behind the plan, a fall backwards).
    effort_max_[j] = servoEffortNm(world.model(), Model::bodyOfQ(j));
    q_min_[j] = l.q_min_rad;
    q_max_[j] = l.q_max_rad;
  }
  if (params.position_bias_rad.size() != 0 && params.position_bias_rad.size() != n_)
    throw std::invalid_argument("SimulatedMotors: position_bias_rad has " + std::to_string(params.position_bias_rad.size()) +
                                " entries, the robot has " + std::to_string(n_) + " joints");
  if (params.position_bias_rad.size() != 0 && !params.position_bias_rad.allFinite())
    throw std::invalid_argument("SimulatedMotors: position_bias_rad must be finite");
  const double dt = world.dt();
  const double ratio = params.command_delay_s / dt;
  delay_steps_ = static_cast<int>(std::lround(ratio));
  if (!(params.command_delay_s >= 0.0) || !std::isfinite(ratio) || std::abs(ratio - delay_steps_) > 1e-6)
    throw std::invalid_argument("SimulatedMotors: command_delay_s = " + std::to_string(params.command_delay_s) +
                                " s is not a whole number (>= 0) of physics steps of " + std::to_string(dt) + " s");
  if (delay_steps_ > 0) {
    pending_.resize(static_cast<std::size_t>(delay_steps_) + 2);
    for (auto& p : pending_) p.command = hw::JointCommand(n_);
  }
}

void SimulatedMotors::write(const hw::JointCommand& c) {
  const auto bad = [&](const Eigen::VectorXd& v) { return v.size() != n_; };
  if (bad(c.q_target) || bad(c.q_dot_target) || bad(c.tau_ff) || bad(c.kp) || bad(c.kd))
    throw std::invalid_argument("SimulatedMotors::write: command vectors must have " + std::to_string(n_) +
                                " entries (q_target " + std::to_string(c.q_target.size()) + ", q_dot_target " +
                                std::to_string(c.q_dot_target.size()) + ", tau_ff " + std::to_string(c.tau_ff.size()) +
                                ", kp " + std::to_string(c.kp.size()) + ", kd " + std::to_string(c.kd.size()) + ")");
  const Model& model = world_.model();
  for (int j = 0; j < n_; ++j) {
    const std::string& name = model.bodies[Model::bodyOfQ(j)].joint_name;
    if (!std::isfinite(c.q_target[j]) || !std::isfinite(c.q_dot_target[j]) || !std::isfinite(c.tau_ff[j]))
      throw std::invalid_argument("SimulatedMotors::write: joint '" + name + "': non-finite target or feed-forward");
    if (!(c.kp[j] >= 0.0) || !(c.kd[j] >= 0.0) || !std::isfinite(c.kp[j]) || !std::isfinite(c.kd[j]))
      throw std::invalid_argument("SimulatedMotors::write: joint '" + name + "': gains kp = " + std::to_string(c.kp[j]) +
                                  ", kd = " + std::to_string(c.kd[j]) + " must be finite and >= 0");
  }
  // JointCommand's vectors all have n_ entries here and in every slot: assigning them copies
  // in place (Eigen reallocates only on a size change), so write() does not allocate.
  if (delay_steps_ == 0 || !written_) command_ = c;
  written_ = true;
  if (delay_steps_ == 0) return;
  const int cap = static_cast<int>(pending_.size());
  const int newest = (head_ + pending_count_ - 1) % cap;
  if (pending_count_ > 0 && pending_[newest].step == step_) {
    pending_[newest].command = c;  // written twice before a physics step: the later one counts
    return;
  }
  if (pending_count_ == cap) {  // more writes than physics steps: the oldest is superseded
    head_ = (head_ + 1) % cap;
    --pending_count_;
  }
  Pending& slot = pending_[(head_ + pending_count_) % cap];
  slot.step = step_;
  slot.command = c;
  ++pending_count_;
}

void SimulatedMotors::applyTorques() {
  const double dt = world_.dt();
  // The commands that have aged by the delay; the newest of them is the one applied.
  while (pending_count_ > 0 && pending_[head_].step + delay_steps_ <= step_) {
    command_ = pending_[head_].command;
    head_ = (head_ + 1) % static_cast<int>(pending_.size());
    --pending_count_;
  }
  ++step_;
  for (int j = 0; j < n_; ++j) {
    const double q = world_.jointPosition(j), q_dot = world_.jointVelocity(j);
    const double kp = command_.kp[j], kd = command_.kd[j];
    const double C = kp * dt + kd;
    if (params_.mode == ServoMode::Implicit && C > 0.0) {
      // tau = C (v_ref - qd+), see servo_constraint.hpp.
      const double v_ref = (kp * (command_.q_target[j] - q) + kd * command_.q_dot_target[j] + command_.tau_ff[j]) / C;
      world_.servo(j).setTarget(v_ref, C, effort_max_[j]);
      tau_explicit_[j] = 0.0;
    } else {
      const double u = kp * (command_.q_target[j] - q) + kd * (command_.q_dot_target[j] - q_dot) + command_.tau_ff[j];
      const double tau = std::clamp(u, -effort_max_[j], effort_max_[j]);
      world_.servo(j).setTarget(0.0, 0.0, 0.0);
      tau_explicit_[j] = tau;
      world_.addJointTorque(j, tau);
    }
  }
}

double SimulatedMotors::appliedTorque(int j) { return tau_explicit_[j] + world_.servo(j).servoTorque(world_.dt()); }

void SimulatedMotors::read(hw::JointState& s) {
  if (s.size() != n_ || s.q_dot.size() != n_ || s.tau.size() != n_ || static_cast<int>(s.fault.size()) != n_)
    throw std::invalid_argument("SimulatedMotors::read: state must be sized for " + std::to_string(n_) + " joints");
  s.t_s = world_.time();
  constexpr double kLimitTolerance_rad = 1e-3;
  for (int j = 0; j < n_; ++j) {
    const double q_true = world_.jointPosition(j);
    double q = q_true;
    if (params_.position_bias_rad.size() != 0) q += params_.position_bias_rad[j];
    if (params_.position_noise_rad > 0.0) q += params_.position_noise_rad * normal_(rng_);
    if (params_.resolution_rad > 0.0) q = params_.resolution_rad * std::round(q / params_.resolution_rad);
    double q_dot = world_.jointVelocity(j);
    if (params_.velocity_noise_rad_s > 0.0) q_dot += params_.velocity_noise_rad_s * normal_(rng_);
    s.q[j] = q;
    s.q_dot[j] = q_dot;
    const double tau = appliedTorque(j);
    s.tau[j] = tau;
    std::uint32_t f = hw::kFaultNone;
    if (std::abs(tau) >= effort_max_[j] * (1.0 - 1e-9)) f |= hw::kFaultTorqueSaturated;
    if (q_true <= q_min_[j] + kLimitTolerance_rad || q_true >= q_max_[j] - kLimitTolerance_rad) f |= hw::kFaultAtPositionLimit;
    s.fault[j] = f;
  }
}

}  // namespace walk::sim
