// walk-server: holds one robot and its world in Bullet and serves it over DDS (docs/DDS.md).
//   walk-server --robot walker --model small --scenario plans/small_flat_10 --clock realtime
// All DDS traffic stays on loopback unless --dds-config or CYCLONEDDS_URI names another configuration.
//   walk-server --security DIR/server   DDS Security with an identity made by walk-security (docs/SECURITY.md)
//   walk-server --clock lockstep --motors can [--can-config clients/can_tools/config/small.yaml]
//               [--can-fault l_knee_pitch=silence@2.0:2.5] [--can-log /tmp/bus.log] [--can-report /tmp/tracking.csv]
// --motors can: the controller drives CanMotors over the user-space CAN bus to the in-process
// motor-node emulator, whose nodes drive the Bullet robot (docs/CAN.md).
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include "walk/model/data_dir.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/dds_security.hpp"
#include "walk/server/server.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  walk::server::ServerOptions o;
  std::string clock = "realtime", dds_config_file, security_dir;
  double duration_s = 0.0;
  std::string motors = "sim";
  std::vector<std::string> can_faults;
  CLI::App app{"walk-server: one simulated robot behind the DDS interface (rt/<robot>/...)"};
  app.add_option("--robot", o.robot, "robot namespace of the DDS topics")->capture_default_str();
  app.add_option("--domain", o.domain_id, "DDS domain id")->capture_default_str();
  app.add_option("--dds-config", dds_config_file,
                 "Cyclone DDS XML configuration file (default: $CYCLONEDDS_URI when set, else the embedded loopback one)")
      ->check(CLI::ExistingFile);
  app.add_option("--security", security_dir,
                 "DDS Security: an identity folder of role server made by walk-security (docs/SECURITY.md)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--model", o.session.model, "robot: a shipped name (meshes/<model>/<model>.urdf) or a path to a URDF")->capture_default_str();
  app.add_option("--scenario", o.session.scenario, "initial scenario name (scenarios/<name>.yaml); default flat ground");
  app.add_option("--scenarios-dir", o.session.scenarios_dir, "directory of scenario files");
  app.add_option("--clock", clock, "realtime (wall clock) or lockstep (as fast as possible)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  app.add_option("--period", o.session.control_period_s, "control period [s]")->capture_default_str();
  app.add_option("--physics-dt", o.session.physics_dt_s, "physics step [s]")->capture_default_str();
  app.add_option("--state-rate", o.state_rate_hz, "state publication rate [Hz]")->capture_default_str();
  app.add_option("--motors", motors, "motor backend: sim (servo in Bullet) or can (CANopen over the user-space bus to the node emulator)")
      ->check(CLI::IsMember({"sim", "can"}))
      ->capture_default_str();
  app.add_option("--can-config", o.session.motor_backend.can_config, "CAN configuration YAML (default clients/can_tools/config/<model>.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--can-log", o.session.motor_backend.can_log, "candump -l log of the CAN traffic");
  app.add_option("--can-log-max-bytes", o.session.motor_backend.can_log_max_bytes, "rotate the CAN log at this size in bytes (0: no limit; default: the CAN configuration's log.max_file_bytes)");
  app.add_option("--can-log-max-s", o.session.motor_backend.can_log_max_s, "rotate the CAN log after this many seconds of frames (0: no limit; default: log.max_file_s)");
  app.add_option("--can-log-keep", o.session.motor_backend.can_log_keep, "rotated CAN log files kept (LOG.1 .. LOG.N; default: log.keep_files)");
  app.add_flag("--can-log-walking-only{1}", o.session.motor_backend.can_log_walking_only, "log the CAN traffic only while walking (1 s after, and in a safe stop)");
  app.add_option("--can-report", o.session.motor_backend.can_report, "per-joint tracking error CSV written at exit (--motors can)");
  app.add_option("--can-fault", can_faults, "JOINT=KIND@START[:END]: fault of the emulated node (over-current, following-error, lost, silence), seconds after the first walk began (simulated time)");
  app.add_option("--posture-gain", o.session.posture_gain,
                 "IK null-space pull towards the standing posture for every request walk (share per IK iteration; 0: off; "
                 "keeps chained routes' upper body near standing, docs/CAN.md \"Repeated routes\"; the scenario's own walk keeps its own)")
      ->capture_default_str();
  app.add_option("--duration", duration_s, "stop after this many seconds of wall time (0: until SIGINT/SIGTERM)");
  CLI11_PARSE(app, argc, argv);
  o.clock = clock == "lockstep" ? walk::server::ClockMode::lockstep : walk::server::ClockMode::realtime;
  if (!dds_config_file.empty()) o.dds_config = "file://" + dds_config_file;
  else o.dds_config = walk::server::ddsConfigFromEnvironment();
  o.security_dir = security_dir;
  try {
    o.session.motor_backend.kind = walk::server::parseMotorBackend(motors);
    for (const std::string& f : can_faults) o.session.motor_backend.can_faults.push_back(walk::server::parseCanFault(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-server: %s\n", e.what());
    return 2;
  }

  try {
    walk::server::Server server(o);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    server.start();
    const std::string dds_text = (o.dds_config.empty() ? std::string("loopback") : o.dds_config) +
                                 (security_dir.empty() ? ", no DDS Security" : ", DDS Security identity " + security_dir);
    std::printf("walk-server: robot '%s' (model %s) on DDS domain %u (%s), %s clock, period %.4f s, motors %s, data %s\n",
                o.robot.c_str(), o.session.model.c_str(), o.domain_id, dds_text.c_str(),
                clock.c_str(), o.session.control_period_s, motors.c_str(), walk::dataDir().c_str());
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    while (!g_stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (duration_s > 0 && std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(duration_s)) break;
    }
    server.stop();
    const auto& c = server.counters();
    std::printf("walk-server: %s\n", server.loopStats().summary().c_str());
    std::printf(
        "walk-server: sim time %.3f s, requests %llu (invalid %llu, rate limited %llu, busy %llu, refused %llu, accepted %llu), "
        "states %llu, DDS log lines %llu (%llu suppressed)\n",
        server.simTime_s(), (unsigned long long)c.requests.load(), (unsigned long long)c.rejected_invalid.load(),
        (unsigned long long)c.rejected_rate.load(), (unsigned long long)c.rejected_busy.load(),
        (unsigned long long)c.rejected_state.load(), (unsigned long long)c.accepted.load(),
        (unsigned long long)c.states_published.load(), (unsigned long long)walk::server::ddsLogLinesSeen(),
        (unsigned long long)walk::server::ddsLogLinesSuppressed());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-server: %s\n", e.what());
    return 1;
  }
  return 0;
}
