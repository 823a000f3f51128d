// walk-can-emulator: the motor nodes of a robot on its CAN buses (docs/CAN.md).
//
//   walk-can-emulator --config clients/can_tools/config/small.yaml --host-hubs
//       hosts the user-space buses in one hub (per-bus addresses @walk-can-<bus> unless --hub-prefix,
//       and the link address <prefix>link for a client of all buses over one connection) and acts
//       as every node of the configuration on them, in lockstep (time advances on each SYNC);
//   --free-run       nodes follow the wall clock instead;
//   --bus-load       prints the load of every bus for the configuration and exits (non-zero when a
//                    bus is above the limit);
//   --log FILE       candump log of every bus (hosted hubs only); its size limits are the
//                    configuration's `log:`, or --log-max-bytes N, --log-max-s S (rotate FILE ->
//                    FILE.1 -> ...), --log-keep N (rotated files kept);
//   --fault JOINT=KIND@T  inject over-current | following-error | lost | silence into JOINT's node
//                    after T seconds of wall time (repeatable); --duration-s stops after a time.
// Prints "ready <bus>=<address> ... [link=<address>]" once listening. Stops on SIGINT / SIGTERM.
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
#include "walk/can/hub_link.hpp"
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
  double log_max_bytes = -1.0, log_max_s = -1.0;
  int log_keep = -1;
  app.add_option("--log-max-bytes", log_max_bytes, "rotate the log at this size (0: no limit; default: the configuration's log.max_file_bytes)");
  app.add_option("--log-max-s", log_max_s, "rotate the log after this many seconds of frames (0: no limit)");
  app.add_option("--log-keep", log_keep, "rotated log files kept (FILE.1 .. FILE.N)");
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
    const walk::Model model = walk::loadRobot(config.robot);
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
    if (log_max_bytes >= 0.0) {
      if (log_max_bytes > 0.0 && log_max_bytes < 1024.0) throw std::invalid_argument("--log-max-bytes must be 0 (no limit) or >= 1024");
      config.log.max_file_bytes = static_cast<std::uint64_t>(log_max_bytes);
    }
    if (log_max_s >= 0.0) config.log.max_file_s = log_max_s;
    if (log_keep >= 0) config.log.keep_files = log_keep;
    if (!log_path.empty()) log = std::make_unique<walk::can::CandumpWriter>(log_path, config.log);
    std::unique_ptr<walk::can::BusHub> hub;
    std::vector<std::jthread> threads;
    std::string ready = "ready";
    std::vector<walk::can::HubBusSpec> specs;
    std::vector<std::string> names;
    for (const walk::can::BusConfig& b : config.buses) {
      specs.push_back({prefix + b.name, b.bitrate_bps, b.name});
      names.push_back(b.name);
      ready += " " + b.name + "=" + prefix + b.name;
    }
    const std::string link_address = prefix + "link";
    if (host_hubs) {  // one hub (one thread) for all buses, per-bus addresses and one link address
      hub = std::make_unique<walk::can::BusHub>(specs, link_address);
      if (log)
        for (std::size_t b = 0; b < config.buses.size(); ++b) hub->setLog(static_cast<int>(b), log.get(), config.buses[b].name);
      ready += " link=" + link_address;
    }
    walk::can::EmulatorOptions options;
    options.lockstep = !free_run;
    walk::can::NodeEmulator emulator(config, options);
    if (host_hubs) {  // the nodes of every bus over one connection
      std::vector<std::unique_ptr<walk::can::CanTransport>> t = walk::can::openHubLink(link_address, names);
      for (std::size_t b = 0; b < t.size(); ++b) emulator.attach(static_cast<int>(b), std::move(t[b]));
      threads.emplace_back([h = hub.get()](std::stop_token st) { h->run(st); });
    } else {
      for (std::size_t b = 0; b < config.buses.size(); ++b)
        emulator.attach(static_cast<int>(b), std::make_unique<walk::can::UserSpaceTransport>(prefix + config.buses[b].name, config.buses[b].name));
    }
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
