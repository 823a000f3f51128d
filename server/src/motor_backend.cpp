// The server's motor backends (motor_backend.hpp): selection, fault specs and the `can` backend.
#include "walk/server/motor_backend.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "walk/can/bullet_joint_plant.hpp"
#include "walk/can/can_motors.hpp"
#include "walk/can/hub_link.hpp"
#include "walk/can/node_emulator.hpp"
#include "walk/can/user_space_bus.hpp"
#include "walk/model/data_dir.hpp"
#include "walk/server/loop_clock.hpp"
#include "walk/sim/simulated_robot.hpp"

namespace walk::server {

MotorBackendKind parseMotorBackend(const std::string& name) {
  if (name == "sim") return MotorBackendKind::sim;
  if (name == "can") return MotorBackendKind::can;
  throw std::invalid_argument("motor backend '" + name + "' is not sim or can");
}

const char* motorBackendName(MotorBackendKind kind) { return kind == MotorBackendKind::can ? "can" : "sim"; }

CanFaultSpec parseCanFault(const std::string& spec) {
  const auto eq = spec.find('='), at = spec.find('@');
  if (eq == std::string::npos || at == std::string::npos || at < eq || eq == 0)
    throw std::invalid_argument("CAN fault '" + spec + "': expected JOINT=KIND@START[:END] (seconds of simulated time)");
  CanFaultSpec f;
  f.joint = spec.substr(0, eq);
  const std::string kind = spec.substr(eq + 1, at - eq - 1);
  if (kind == "over-current") f.fault = can::NodeFault::OverCurrent;
  else if (kind == "following-error") f.fault = can::NodeFault::FollowingError;
  else if (kind == "lost") f.fault = can::NodeFault::LostNode;
  else if (kind == "silence") f.fault = can::NodeFault::Silence;
  else throw std::invalid_argument("CAN fault '" + spec + "': kind '" + kind + "' is not over-current, following-error, lost or silence");
  const std::string times = spec.substr(at + 1);
  const auto colon = times.find(':');
  try {
    std::size_t used = 0;
    const std::string start = times.substr(0, colon);
    f.start_s = std::stod(start, &used);
    if (used != start.size()) throw std::invalid_argument(start);
    if (colon != std::string::npos) {
      const std::string end = times.substr(colon + 1);
      f.end_s = std::stod(end, &used);
      if (used != end.size()) throw std::invalid_argument(end);
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("CAN fault '" + spec + "': times '" + times + "' are not START or START:END in seconds");
  }
  if (!(f.start_s >= 0.0) || (colon != std::string::npos && !(f.end_s > f.start_s)))
    throw std::invalid_argument("CAN fault '" + spec + "': needs 0 <= START < END");
  return f;
}

namespace {

std::string defaultCanConfig(const std::string& model_name) { return walk::dataDir() + "/clients/can_tools/config/" + model_name + ".yaml"; }

}  // namespace

// CAN: the joints' reflected rotor inertia is a stiff solver row (bullet_joint_plant.hpp); 10
// iterations do not converge on it. The CAN configuration says how many the emulated robot needs
// (plant_solver_iterations: small 15, adult 30; docs/CAN.md).
int physicsSolverIterations(const MotorBackendOptions& options, const std::string& model_name) {
  if (options.kind != MotorBackendKind::can) return 10;
  const std::string path = options.can_config.empty() ? defaultCanConfig(model_name) : options.can_config;
  try {
    return can::loadCanConfig(path).plant_solver_iterations;
  } catch (const std::exception& e) {
    throw std::runtime_error("CAN configuration '" + path + "': " + e.what());
  }
}

void writeTrackingCsv(const std::string& path, const TrackingStats& s) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write the tracking report '" + path + "'");
  out << "joint,mean_abs_error_deg,max_abs_error_deg,samples\n";
  const Eigen::VectorXd mean = s.mean_rad();
  char line[160];
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    std::snprintf(line, sizeof line, "%s,%.4f,%.4f,%lld\n", s.joints[j].c_str(), mean[static_cast<Eigen::Index>(j)] * 180.0 / M_PI,
                  s.max_rad[static_cast<Eigen::Index>(j)] * 180.0 / M_PI, s.samples);
    out << line;
  }
}

// ---- the `can` backend ------------------------------------------------------------------------

std::unique_ptr<hw::RobotInterface> motorBackendRobot(const MotorBackendOptions& options, const Model& model,
                                                      sim::SimulatedRobot& plant, double control_period_s,
                                                      const hw::JointCommand& hold) {
  if (options.kind == MotorBackendKind::sim) return nullptr;
  return std::make_unique<CanRobot>(model, plant, control_period_s, options, hold);
}

CanRobot::CanRobot(const Model& model, sim::SimulatedRobot& plant, double control_period_s, const MotorBackendOptions& options,
                   const hw::JointCommand& hold)
    : model_(model), plant_robot_(plant), options_(options), state_(model.nq()) {
  const Eigen::VectorXd& kp = hold.kp;
  const Eigen::VectorXd& kd = hold.kd;
  const std::string path = options_.can_config.empty() ? defaultCanConfig(model.name) : options_.can_config;
  try {
    config_ = can::loadCanConfig(path);
    can::resolveJoints(config_, model);
  } catch (const std::exception& e) {
    throw std::runtime_error("CAN configuration '" + path + "': " + e.what());
  }
  if (std::abs(config_.control_period_s - control_period_s) > 1e-12)
    throw std::runtime_error("CAN configuration '" + path + "': control_period_s " + std::to_string(config_.control_period_s) +
                             " s differs from the server's control period " + std::to_string(control_period_s) + " s");
  if (options_.can_log_max_bytes >= 0.0) {
    if (options_.can_log_max_bytes > 0.0 && options_.can_log_max_bytes < 1024.0)
      throw std::runtime_error("--can-log-max-bytes " + std::to_string(options_.can_log_max_bytes) + ": must be 0 (no limit) or >= 1024");
    config_.log.max_file_bytes = static_cast<std::uint64_t>(options_.can_log_max_bytes);
  }
  if (options_.can_log_max_s >= 0.0) config_.log.max_file_s = options_.can_log_max_s;
  if (options_.can_log_keep >= 0) config_.log.keep_files = options_.can_log_keep;
  if (options_.can_log_walking_only >= 0) config_.log.only_while_walking = options_.can_log_walking_only > 0;
  const int nq = model.nq();
  if (kp.size() != nq || kd.size() != nq) throw std::runtime_error("CanRobot: servo gains for " + std::to_string(kp.size()) + " joints, model has " + std::to_string(nq));
  // With the configuration's command_gains the controller's kp / kd replace the drives' gains (SDO
  // 0x2100 at start). An integral gain tuned for the configuration's stiffer kp can make the node's
  // loop with the reflected rotor inertia J_a unstable: J_a s^3 + kd s^2 + kp s + ki is stable only
  // if kd kp > J_a ki (Routh); such a ki is set to 0. Without it (the shipped configurations) the
  // drives keep the gains chosen from their inertia (can_config.hpp, GainTuning).
  if (config_.command_gains)
    for (can::BusConfig& b : config_.buses)
      for (can::JointCanConfig& j : b.joints) {
        const double Ja = j.motor.driveInertiaKgm2();
        const double kpj = kp[j.q_index], kdj = kd[j.q_index];
        if (!(kdj * kpj > 2.0 * Ja * j.gains.ki)) j.gains.ki = 0.0;  // factor 2: margin
        j.gains.kp = kpj;
        j.gains.kd = kdj;
      }

  tracking_.joints.resize(static_cast<std::size_t>(nq));
  for (int q = 0; q < nq; ++q) tracking_.joints[static_cast<std::size_t>(q)] = model.bodies[Model::bodyOfQ(q)].joint_name;
  tracking_.sum_rad = tracking_.max_rad = Eigen::VectorXd::Zero(nq);
  q_target_prev_ = err_rad_ = Eigen::VectorXd::Zero(nq);
  for (const CanFaultSpec& f : options_.can_faults) {
    const int body = model.jointIndex(f.joint);
    if (body < 1) throw std::runtime_error("CAN fault: no joint '" + f.joint + "' in robot " + model.name);
    fault_q_.push_back(Model::qIndex(body));
  }
  fault_state_.assign(options_.can_faults.size(), 0);

  plant_ = std::make_unique<can::BulletJointPlant>(plant.world(), config_, &plant.sensors(), &plant.fallDetector());
  emulator_ = std::make_unique<can::NodeEmulator>(config_, can::EmulatorOptions{});
  emulator_->attachPlant(*plant_);
  // One hub (one thread) for every bus; the master and the emulator each reach all buses over one
  // link connection (hub_link.hpp: one packet per direction and cycle). Per-bus addresses stay open
  // for other clients.
  std::vector<can::HubBusSpec> specs;
  std::vector<std::string> names;
  for (const can::BusConfig& b : config_.buses) {
    addresses_.push_back(can::BusHub::uniqueAddress(b.name));
    specs.push_back({addresses_.back(), b.bitrate_bps, b.name});
    names.push_back(b.name);
  }
  const std::string link_address = can::BusHub::uniqueAddress("link");
  hubs_.push_back(std::make_unique<can::BusHub>(specs, link_address));
  std::vector<std::unique_ptr<can::CanTransport>> emulator_side = can::openHubLink(link_address, names);
  for (std::size_t b = 0; b < emulator_side.size(); ++b) emulator_->attach(static_cast<int>(b), std::move(emulator_side[b]));
  std::vector<std::unique_ptr<can::CanTransport>> transports = can::openHubLink(link_address, names);
  can::CanMotorsOptions mo;
  mo.log_path = options_.can_log;
  mo.safe_stop_follows_commands = true;  // the session stops the walk, then holds (holdSafeStop)
  motors_ = std::make_unique<can::CanMotors>(config_, nq, std::move(transports), mo);  // throws above the bus-load limit
  const int fifo = options_.thread_fifo_priority;  // 0: the normal scheduler (setThreadFifoPriority)
  for (auto& h : hubs_)
    threads_.emplace_back([hub = h.get(), fifo](std::stop_token st) {
      (void)setThreadFifoPriority(fifo);
      hub->run(st);
    });
  threads_.emplace_back([em = emulator_.get(), fifo](std::stop_token st) {
    (void)setThreadFifoPriority(fifo);
    em->run(st);
  });
  emulator_->powerOn();
  start(hold);
}

CanRobot::~CanRobot() {
  for (auto& t : threads_) t.request_stop();
  threads_.clear();  // joins: the emulator stops touching the world before it goes
  if (!options_.can_report.empty()) {
    try {
      writeTrackingCsv(options_.can_report, tracking_);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "walk-server: %s\n", e.what());
    }
  }
}

void CanRobot::start(const hw::JointCommand& hold) {
  if (!motors_->start(2000)) {
    std::string missing;
    for (int b = 0; b < motors_->numBuses(); ++b)
      for (int k = 0; k < motors_->master(b).numNodes(); ++k)
        if (motors_->master(b).node(k).phase != can::NodePhase::Ready) missing += (missing.empty() ? "" : ", ") + motors_->master(b).node(k).cfg.joint;
    throw std::runtime_error("CAN backend: drives not ready after 2000 cycles: " + missing);
  }
  // Robot held: 60 cycles (0.3 s) so that the gains reach every node (SDO, one request in flight per bus).
  for (int i = 0; i < 60; ++i) {
    motors_->write(hold);
    motors_->read(state_);
  }
  (void)emulator_->plantCycles();  // under the emulator's lock: the world as the emulator left it
  plant_->setRunning(true);
  have_prev_ = false;
}

Eigen::VectorXd CanRobot::ownServoStiffness() const { return motors_->ownServoStiffness(); }

void CanRobot::read(hw::JointState& state, hw::SensorReadings& sensors) {
  if (state.size() != state_.size() || state.fault.size() != state_.fault.size())
    throw std::invalid_argument("CanRobot::read: a joint state of " + std::to_string(state.size()) + " joints, the robot has " +
                                std::to_string(state_.size()));
  state.t_s = state_.t_s;
  state.q = state_.q;
  state.q_dot = state_.q_dot;
  state.tau = state_.tau;
  state.fault = state_.fault;
  sensors = plant_robot_.sensors().readings();
}

void CanRobot::waitForPlant(std::uint64_t cycles_before) {
  // plantCycles() takes the emulator's lock, which the physics period ran under: after this the
  // control thread sees the world as the emulator left it.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (emulator_->plantCycles() <= cycles_before) {
    if (std::chrono::steady_clock::now() > end) {
      ++plant_timeouts_;
      return;
    }
    std::this_thread::yield();
  }
}

void CanRobot::applyFaultSchedule(double t_now_s) {
  if (walk_t0_s_ < 0.0) return;
  const double t_s = t_now_s - walk_t0_s_;
  for (std::size_t i = 0; i < fault_state_.size(); ++i) {
    const CanFaultSpec& f = options_.can_faults[i];
    if (fault_state_[i] == 0 && t_s >= f.start_s) {
      emulator_->injectFault(fault_q_[i], f.fault);
      fault_state_[i] = 1;
    } else if (fault_state_[i] == 1 && f.end_s >= 0.0 && t_s >= f.end_s) {
      emulator_->clearFault(fault_q_[i]);
      fault_state_[i] = 2;
    }
  }
}

void CanRobot::write(const hw::JointCommand& command) {
  applyFaultSchedule(plant_robot_.time());
  const bool was_stopped = motors_->safeStopped();
  const std::uint64_t c0 = emulator_->plantCycles();
  motors_->write(command);  // RPDO1s + SYNC on every bus
  motors_->read(state_);    // waits for the TPDO1s after the period's physics
  waitForPlant(c0);
  // Table 7-4: the encoder after the SYNC against the set-point sent with it, while the set-points move.
  const bool moving = have_prev_ && (command.q_target - q_target_prev_).cwiseAbs().maxCoeff() > 1e-9;
  if (moving && walk_t0_s_ < 0.0) walk_t0_s_ = plant_robot_.time();
  if (moving) last_moving_s_ = plant_robot_.time();
  if (can::CandumpWriter* log = motors_->log(); log && config_.log.only_while_walking)
    log->setRecording(motors_->safeStopped() || plant_robot_.time() - last_moving_s_ <= 1.0);  // walking, 1 s after, a safe stop
  if (!motors_->safeStopped() && moving) {
    err_rad_ = (state_.q - command.q_target).cwiseAbs();
    tracking_.sum_rad += err_rad_;
    tracking_.max_rad = tracking_.max_rad.cwiseMax(err_rad_);
    ++tracking_.samples;
  }
  q_target_prev_ = command.q_target;
  have_prev_ = true;
  last_change_ = !was_stopped && motors_->safeStopped() ? hw::SafeStopChange::raised : supervise();
}

hw::SafeStopChange CanRobot::supervise() {
  if (motors_->safeStopFollowing()) {
    // Released only once held: the stop under way finishes first. A faulted drive is sent the
    // fault reset meanwhile (refused while its cause is present).
    const double t = plant_robot_.time();
    if (t - last_ack_s_ >= 0.1) {
      last_ack_s_ = t;
      motors_->acknowledgeFaults();
    }
  } else if (motors_->safeStopped() && !motors_->anyAlarm()) {
    // A faulted drive needs a fault reset (refused while its cause is present): one try per 0.1 s.
    const double t = plant_robot_.time();
    if (t - last_ack_s_ >= 0.1 || motors_->allReady()) {
      last_ack_s_ = t;
      if (motors_->acknowledgeFaults()) return hw::SafeStopChange::recovered;
    }
  } else if (motors_->safeStopped()) {
    const double t = plant_robot_.time();
    if (t - last_ack_s_ >= 0.1) {
      last_ack_s_ = t;
      motors_->acknowledgeFaults();  // sends the fault reset to a drive whose EMCY has gone
    }
  }
  return hw::SafeStopChange::none;
}

bool CanRobot::safeStopped() const { return motors_->safeStopped(); }
bool CanRobot::safeStopFollowing() const { return motors_->safeStopFollowing(); }
void CanRobot::holdSafeStop(hw::SafeStopHold at) { motors_->holdSafeStop(at); }
const std::string& CanRobot::alarmText() const { return motors_->alarmText(); }

std::string CanRobot::alarmJoint() const {
  const std::string& t = motors_->alarmText();
  const auto a = t.find("(joint ");
  if (a == std::string::npos) return "";
  const auto b = t.find(')', a);
  return t.substr(a + 7, b == std::string::npos ? std::string::npos : b - a - 7);
}

}  // namespace walk::server
