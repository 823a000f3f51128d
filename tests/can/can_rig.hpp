#pragma once
// A user-space CAN rig for the tests: one BusHub for all buses of a configuration and the
// motor-node emulator, each running in a thread of this process (no process is left behind), plus a helper
// that connects a CanMotors backend to the same hubs.
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "walk/can/can_config.hpp"
#include "walk/can/can_motors.hpp"
#include "walk/can/hub_link.hpp"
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

// How the master and the emulator reach the hub: one link connection for all buses (hub_link.hpp,
// the default, as the server's backend) or one connection per bus.
enum class Wiring { Link, PerBus };

class Rig {
 public:
  // One BusHub (one thread) carries every bus of the configuration. With `plant`, the nodes drive
  // it (hardware in the loop, walk/can/bullet_joint_plant.hpp).
  explicit Rig(const CanConfig& config, EmulatorOptions options = {}, ExternalPlant* plant = nullptr, Wiring emulator_wiring = Wiring::Link)
      : config_(config), emulator_(config, options) {
    if (plant) emulator_.attachPlant(*plant);
    std::vector<HubBusSpec> specs;
    for (const BusConfig& b : config.buses) {
      addresses_.push_back(BusHub::uniqueAddress(b.name));
      specs.push_back({addresses_.back(), b.bitrate_bps, b.name});
    }
    link_address_ = BusHub::uniqueAddress("link");
    hub_ = std::make_unique<BusHub>(specs, link_address_);
    std::vector<std::unique_ptr<CanTransport>> t = transports(emulator_wiring);
    for (std::size_t b = 0; b < t.size(); ++b) emulator_.attach(static_cast<int>(b), std::move(t[b]));
    threads_.emplace_back([hub = hub_.get()](std::stop_token st) { hub->run(st); });
    threads_.emplace_back([this](std::stop_token st) { emulator_.run(st); });
    emulator_.powerOn();
  }
  ~Rig() {
    for (auto& t : threads_) t.request_stop();
    threads_.clear();  // joins
  }
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  std::vector<std::unique_ptr<CanTransport>> transports(Wiring wiring) const {
    std::vector<std::string> names;
    for (const BusConfig& b : config_.buses) names.push_back(b.name);
    if (wiring == Wiring::Link) return openHubLink(link_address_, names);
    std::vector<std::unique_ptr<CanTransport>> out;
    for (std::size_t b = 0; b < addresses_.size(); ++b) out.push_back(std::make_unique<UserSpaceTransport>(addresses_[b], names[b]));
    return out;
  }
  std::unique_ptr<CanMotors> motors(int n_joints, CanMotorsOptions options = {}, Wiring wiring = Wiring::Link) {
    return std::make_unique<CanMotors>(config_, n_joints, transports(wiring), options);
  }
  NodeEmulator& emulator() { return emulator_; }
  BusHub& hub() { return *hub_; }
  HubStats hubStats(int b) const { return hub_->stats(b); }
  const std::string& address(int b) const { return addresses_[static_cast<std::size_t>(b)]; }
  const std::string& linkAddress() const { return link_address_; }

 private:
  CanConfig config_;
  std::vector<std::string> addresses_;
  std::string link_address_;
  std::unique_ptr<BusHub> hub_;
  NodeEmulator emulator_;
  std::vector<std::jthread> threads_;
};

}  // namespace walk::can::test
