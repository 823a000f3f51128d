#pragma once
// A user-space CAN rig for the tests: one BusHub per bus of a configuration and the motor-node
// emulator, each running in a thread of this process (no process is left behind), plus a helper
// that connects a CanMotors backend to the same hubs.
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "walk/can/can_config.hpp"
#include "walk/can/can_motors.hpp"
#include "walk/can/node_emulator.hpp"
#include "walk/can/user_space_bus.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::can::test {

inline std::string configPath(const std::string& robot) { return std::string(WALK_SOURCE_DIR) + "/clients/can_tools/config/" + robot + ".yaml"; }

inline const Model& smallModel() {
  static const Model m = loadUrdf(robotUrdfPath("small"));
  return m;
}

inline CanConfig smallConfig() {
  CanConfig c = loadCanConfig(configPath("small"));
  resolveJoints(c, smallModel());
  return c;
}

class Rig {
 public:
  // With `plant`, the nodes drive it (hardware in the loop, walk/can/bullet_joint_plant.hpp).
  explicit Rig(const CanConfig& config, EmulatorOptions options = {}, ExternalPlant* plant = nullptr) : config_(config), emulator_(config, options) {
    if (plant) emulator_.attachPlant(*plant);
    for (const BusConfig& b : config.buses) {
      addresses_.push_back(BusHub::uniqueAddress(b.name));
      hubs_.push_back(std::make_unique<BusHub>(addresses_.back(), b.bitrate_bps));
    }
    for (std::size_t b = 0; b < hubs_.size(); ++b) emulator_.attach(static_cast<int>(b), std::make_unique<UserSpaceTransport>(addresses_[b], config.buses[b].name));
    for (auto& h : hubs_) threads_.emplace_back([hub = h.get()](std::stop_token st) { hub->run(st); });
    threads_.emplace_back([this](std::stop_token st) { emulator_.run(st); });
    emulator_.powerOn();
  }
  ~Rig() {
    for (auto& t : threads_) t.request_stop();
    threads_.clear();  // joins
  }
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  std::unique_ptr<CanMotors> motors(int n_joints, CanMotorsOptions options = {}) {
    std::vector<std::unique_ptr<CanTransport>> transports;
    for (std::size_t b = 0; b < addresses_.size(); ++b) transports.push_back(std::make_unique<UserSpaceTransport>(addresses_[b], config_.buses[b].name));
    return std::make_unique<CanMotors>(config_, n_joints, std::move(transports), options);
  }
  NodeEmulator& emulator() { return emulator_; }
  BusHub& hub(int b) { return *hubs_[static_cast<std::size_t>(b)]; }
  const std::string& address(int b) const { return addresses_[static_cast<std::size_t>(b)]; }

 private:
  CanConfig config_;
  std::vector<std::string> addresses_;
  std::vector<std::unique_ptr<BusHub>> hubs_;
  NodeEmulator emulator_;
  std::vector<std::jthread> threads_;
};

}  // namespace walk::can::test
