// walk-viewer: the browser view of a walk-server (docs/VIEWER.md). A DDS client of the robot's
// server like walk-cli, and an HTTP + WebSocket gateway (Boost.Beast) for the page in web/:
//   walk-viewer --robot walker --model small [--listen 127.0.0.1:8080] [--record walk.jsonl]
//   walk-viewer --replay walk.jsonl [--listen ...]          # a recorded walk, scrubbed in the page
//   walk-viewer --replay report.json [--run NAME]           # a walk-sim report's run (its trajectory)
// Prints the page's address with the command token; a page opened without it only watches.
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include <unistd.h>

#include "walk/model/data_dir.hpp"
#include "walk/viewer/bridge.hpp"
#include "walk/viewer/gateway.hpp"
#include "walk/viewer/report_replay.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

bool splitListen(const std::string& listen, std::string& address, unsigned short& port) {
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos) return false;
  address = listen.substr(0, colon);
  try {
    const int p = std::stoi(listen.substr(colon + 1));
    if (p < 0 || p > 65535) return false;
    port = static_cast<unsigned short>(p);
  } catch (const std::exception&) {
    return false;
  }
  return !address.empty();
}
// The files a recording may name for the page: robot descriptions, meshes, their images.
bool isRobotFile(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* ok : {".urdf", ".xml", ".stl", ".dae", ".obj", ".png", ".jpg", ".jpeg"})
    if (ext == ok) return true;
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"walk-viewer: the browser view of a walk-server (HTTP + WebSocket gateway, a DDS client)"};
  std::string robot = "walker", model, listen = "127.0.0.1:8080", web_dir, record, replay, dds_config, token, scenarios_dir,
              url_file, run_name;
  std::uint32_t domain = 0;
  double state_hz = 60.0, connect_timeout_s = 10.0;
  app.add_option("--robot", robot, "the server's robot name (DDS namespace)")->capture_default_str();
  app.add_option("--model", model, "the robot model the server holds: a shipped robot's name or a URDF path");
  app.add_option("--listen", listen, "address:port of the page (port 0: any free port)")->capture_default_str();
  app.add_option("--web", web_dir, "folder of the bundled page (index.html, dist/); default <data>/web");
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--dds-config", dds_config, "Cyclone DDS XML (default: the embedded loopback configuration)");
  app.add_option("--state-hz", state_hz, "state messages per second to the page")->capture_default_str();
  app.add_option("--record", record, "write every message the pages get to this file (JSON lines)");
  app.add_option("--replay", replay,
                 "serve a recording (from --record) or a walk-sim report.json (a run's trajectory) instead of a live server");
  app.add_option("--run", run_name, "--replay of a report: the run (scenario name; default: the first with a trajectory)");
  app.add_option("--token", token, "the command token (default: random, printed)");
  app.add_option("--scenarios-dir", scenarios_dir, "the scenarios the page offers (default <data>/scenarios)");
  app.add_option("--connect-timeout", connect_timeout_s, "seconds to wait for the server")->capture_default_str();
  app.add_option("--url-file", url_file, "also write the page's address (with the token) to this file");
  CLI11_PARSE(app, argc, argv);

  walk::viewer::GatewayOptions go;
  if (!splitListen(listen, go.address, go.port)) {
    std::fprintf(stderr, "walk-viewer: --listen '%s' is not address:port (e.g. 127.0.0.1:8080)\n", listen.c_str());
    return 1;
  }
  go.web_dir = web_dir.empty() ? walk::dataDir() + "/web" : web_dir;
  if (!fs::is_regular_file(fs::path(go.web_dir) / "index.html") || !fs::is_regular_file(fs::path(go.web_dir) / "dist/viewer.js")) {
    std::fprintf(stderr,
                 "walk-viewer: no bundled page in %s (index.html and dist/viewer.js): run `npm ci && npm run build` in web/ "
                 "(bash setup.sh does)\n",
                 go.web_dir.c_str());
    return 1;
  }
  go.token = token;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  try {
    std::string report_recording;  // a report's run written as a recording (removed at exit)
    if (!replay.empty()) {
      {
        std::ifstream text_in(replay);
        const std::string text((std::istreambuf_iterator<char>(text_in)), std::istreambuf_iterator<char>());
        if (walk::viewer::isScenarioReport(text)) {
          const auto lines = walk::viewer::reportRecording(json::parse(text), replay, run_name, model);
          report_recording = (fs::temp_directory_path() / ("walk-viewer-report-" + std::to_string(::getpid()) + ".jsonl")).string();
          std::ofstream out(report_recording);
          for (const auto& l : lines) out << l << '\n';
          if (!out) throw std::runtime_error("walk-viewer: cannot write " + report_recording);
          std::printf("walk-viewer: report %s, run '%s': %zu state frames\n", replay.c_str(),
                      json::parse(lines.front())["report"]["run"].get<std::string>().c_str(), lines.size() - 5);
        }
      }
      const std::string source = replay;
      if (!report_recording.empty()) replay = report_recording;
      std::ifstream in(replay);
      std::string first;
      if (!in || !std::getline(in, first)) {
        std::fprintf(stderr, "walk-viewer: cannot read the recording %s\n", replay.c_str());
        return 1;
      }
      json header;
      try {
        header = json::parse(first);
      } catch (const json::exception& e) {
        std::fprintf(stderr, "walk-viewer: %s: the first line is not JSON: %s\n", replay.c_str(), e.what());
        return 1;
      }
      if (header.value("type", "") != "recording" || !header.contains("urdf_path")) {
        std::fprintf(stderr, "walk-viewer: %s: the first line is not a walk-viewer recording header\n", replay.c_str());
        return 1;
      }
      const json files = header.value("files", json::object());
      for (const auto& [url, file] : files.items())
        if (file.is_string() && isRobotFile(file.get<std::string>())) go.files[url] = file.get<std::string>();
      go.files["/recording.jsonl"] = fs::absolute(replay).string();
      walk::viewer::Gateway gateway(go);
      json hello = header;
      hello["type"] = "hello";
      hello["mode"] = "replay";
      hello["recording"] = "/recording.jsonl";
      hello["commander"] = false;
      const std::string hello_text = hello.dump();
      gateway.onOpen([&](std::uint64_t s, bool) { gateway.sendTo(s, hello_text); });
      gateway.onMessage([&](const walk::viewer::ClientMessage& m) {
        gateway.sendTo(m.session, json{{"type", "reply"}, {"id", 0}, {"op", ""}, {"accepted", false},
                                       {"reason", "a replay: there is no robot to command"}, {"by", "gateway"}}.dump());
      });
      gateway.start();
      std::printf("walk-viewer: replay of %s at %s\n", source.c_str(), gateway.url().c_str());
      std::fflush(stdout);
      if (!url_file.empty()) std::ofstream(url_file) << gateway.url() << '\n';
      while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!report_recording.empty()) fs::remove(report_recording);
      return 0;
    }

    if (model.empty()) {
      std::fprintf(stderr, "walk-viewer: --model is needed (the robot the server holds: small, adult or a URDF path)\n");
      return 1;
    }
    walk::viewer::RobotView view = walk::viewer::robotView(model);
    go.files = view.files;
    walk::viewer::Gateway gateway(go);
    walk::viewer::BridgeOptions bo;
    bo.robot = robot;
    bo.domain_id = domain;
    bo.dds_config = dds_config;
    bo.state_hz = state_hz;
    bo.record_path = record;
    bo.scenarios_dir = scenarios_dir;
    bo.connect_timeout_s = connect_timeout_s;
    walk::viewer::Bridge bridge(bo, view, gateway);
    gateway.onOpen([&](std::uint64_t s, bool commander) { bridge.opened(s, commander); });
    gateway.onMessage([&](const walk::viewer::ClientMessage& m) { bridge.handle(m); });
    gateway.start();
    std::printf("walk-viewer: robot '%s' (%s): open %s\n", robot.c_str(), view.model_name.c_str(), gateway.url().c_str());
    std::printf("walk-viewer: without ?token=... the page only watches\n");
    std::fflush(stdout);
    if (!url_file.empty()) std::ofstream(url_file) << gateway.url() << '\n';
    if (!bridge.run(g_stop)) {
      std::fprintf(stderr, "walk-viewer: no server of robot '%s' answered within %.0f s (domain %u)\n", robot.c_str(),
                   connect_timeout_s, domain);
      return 3;
    }
    const auto c = gateway.counters();
    std::printf("walk-viewer: %llu states forwarded; frames sent %llu, dropped for slow pages %llu; pages opened %llu\n",
                static_cast<unsigned long long>(bridge.statesForwarded()), static_cast<unsigned long long>(c.frames_sent),
                static_cast<unsigned long long>(c.frames_dropped), static_cast<unsigned long long>(c.ws_opened));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
