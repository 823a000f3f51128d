// walk-can-emulator: the motor nodes of a robot on its CAN buses (docs/CAN.md).
//
//   walk-can-emulator --config clients/can_tools/config/small.yaml --host-hubs
//       hosts one user-space bus hub per bus (@walk-can-<bus> unless --hub-prefix) and acts as
//       every node of the configuration on it, in lockstep (time advances on each SYNC);
//   --free-run       nodes follow the wall clock instead;
//   --bus-load       prints the load of every bus for the configuration and exits (non-zero when a
//                    bus is above the limit);
//   --log FILE       candump log of every bus (hosted hubs only);
//   --fault JOINT=KIND@T  inject over-current | following-error | lost | silence into JOINT's node
//                    after T seconds of wall time (repeatable); --duration-s stops after a time.
// Prints "ready <bus>=<address> ..." once listening. Stops on SIGINT / SIGTERM.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "walk/can/bus_load.hpp"
#include "walk/can/can_config.hpp"
#include "walk/can/candump_log.hpp"
#include "walk/can/node_emulator.hpp"
#include "walk/can/user_space_bus.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

struct FaultPlan {
  std::string joint;
  walk::can::NodeFault fault = walk::can::NodeFault::None;
  double at_s = 0.0;
  bool done = false;
};

FaultPlan parseFault(const std::string& spec) {
  const auto eq = spec.find('='), at = spec.find('@');
  if (eq == std::string::npos || at == std::string::npos || at < eq) throw std::invalid_argument("--fault '" + spec + "': expected JOINT=KIND@SECONDS");
  FaultPlan f;
  f.joint = spec.substr(0, eq);
  const std::string kind = spec.substr(eq + 1, at - eq - 1);
  if (kind == "over-current") f.fault = walk::can::NodeFault::OverCurrent;
  else if (kind == "following-error") f.fault = walk::can::NodeFault::FollowingError;
  else if (kind == "lost") f.fault = walk::can::NodeFault::LostNode;
  else if (kind == "silence") f.fault = walk::can::NodeFault::Silence;
  else throw std::invalid_argument("--fault '" + spec + "': kind '" + kind + "' is not over-current, following-error, lost or silence");
  f.at_s = std::stod(spec.substr(at + 1));
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"walk-can-emulator: the CAN motor nodes of a robot (CiA 402, Fig. 7-4 state machines)"};
  std::string config_path, prefix = "@walk-can-", log_path;
  bool host_hubs = false, free_run = false, bus_load = false;
  double duration_s = 0.0;
  std::vector<std::string> faults;
  app.add_option("--config", config_path, "robot CAN configuration (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--hub-prefix", prefix, "hub address prefix; the bus name is appended ('@' = abstract socket)");
  app.add_flag("--host-hubs", host_hubs, "host the bus hubs in this process");
  app.add_flag("--free-run", free_run, "advance node time with the wall clock instead of on SYNC");
  app.add_flag("--bus-load", bus_load, "print the bus loads and exit");
  app.add_option("--log", log_path, "candump log file of all buses (with --host-hubs)");
  app.add_option("--fault", faults, "JOINT=KIND@SECONDS: inject a fault (over-current, following-error, lost, silence)");
  app.add_option("--duration-s", duration_s, "stop after this many seconds (0: run until a signal)");
  CLI11_PARSE(app, argc, argv);

  try {
    walk::can::CanConfig config = walk::can::loadCanConfig(config_path);
    if (bus_load) {
      bool ok = true;
      for (const walk::can::BusLoad& l : walk::can::computeBusLoads(config)) {
        std::printf("%s%s\n", l.describe().c_str(), l.load > config.max_bus_load ? "  REFUSED (above the limit)" : "");
        ok = ok && l.load <= config.max_bus_load;
      }
      return ok ? 0 : 1;
    }
    walk::can::checkBusLoads(config);
    const walk::Model model = walk::loadUrdf(walk::robotUrdfPath(config.robot));
    walk::can::resolveJoints(config, model);
    std::vector<FaultPlan> plans;
    for (const std::string& f : faults) plans.push_back(parseFault(f));
    std::vector<int> fault_joint;
    for (const FaultPlan& p : plans) {
      const int body = model.jointIndex(p.joint);
      if (body < 1) throw std::invalid_argument("--fault: no joint '" + p.joint + "' in robot " + config.robot);
      fault_joint.push_back(walk::Model::qIndex(body));
    }

    std::unique_ptr<walk::can::CandumpWriter> log;
    if (!log_path.empty()) log = std::make_unique<walk::can::CandumpWriter>(log_path);
    std::vector<std::unique_ptr<walk::can::BusHub>> hubs;
    std::vector<std::jthread> threads;
    std::string ready = "ready";
    for (const walk::can::BusConfig& b : config.buses) {
      const std::string address = prefix + b.name;
      if (host_hubs) {
        hubs.push_back(std::make_unique<walk::can::BusHub>(address, b.bitrate_bps));
        if (log) hubs.back()->setLog(log.get(), b.name);
      }
      ready += " " + b.name + "=" + address;
    }
    walk::can::EmulatorOptions options;
    options.lockstep = !free_run;
    walk::can::NodeEmulator emulator(config, options);
    for (std::size_t b = 0; b < config.buses.size(); ++b)
      emulator.attach(static_cast<int>(b), std::make_unique<walk::can::UserSpaceTransport>(prefix + config.buses[b].name, config.buses[b].name));
    for (auto& h : hubs) threads.emplace_back([hub = h.get()](std::stop_token st) { hub->run(st); });
    emulator.powerOn();
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::printf("%s\n", ready.c_str());
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    while (!g_stop) {
      emulator.pollOnce(0.005);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (std::size_t i = 0; i < plans.size(); ++i) {
        if (!plans[i].done && t >= plans[i].at_s) {
          emulator.injectFault(fault_joint[i], plans[i].fault);
          plans[i].done = true;
          std::printf("fault %s injected into %s at %.3f s\n", faults[i].c_str(), plans[i].joint.c_str(), t);
          std::fflush(stdout);
        }
      }
      if (duration_s > 0 && t >= duration_s) break;
    }
    threads.clear();
    if (log) log->flush();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-can-emulator: %s\n", e.what());
    return 2;
  }
}
