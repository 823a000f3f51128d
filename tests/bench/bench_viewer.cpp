// walk-viewer's gateway (docs/VIEWER.md, docs/PERFORMANCE.md): the cost of streaming the state to
// the pages at 60 Hz. One iteration = one state frame at the 60 Hz tick: the state of the small
// robot (24 joints) encoded once (stateJson, on the calling thread) and broadcast; the iteration
// ends when every page (a Boost.Beast WebSocket client on loopback, its own thread) has read it.
// Counters: the io thread's CPU (framing and writing to every page) and the encoding's CPU per
// frame, their share of one core at 60 Hz, and the io thread's CPU per page per frame.
#ifdef WALK_HAVE_VIEWER
#include <benchmark/benchmark.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <chrono>
#include <ctime>
#include <memory>
#include <thread>
#include <vector>

#include "walk/model/data_dir.hpp"
#include "walk/viewer/bridge.hpp"
#include "walk/viewer/gateway.hpp"

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;

double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A page: reads every message of /ws and counts them.
struct Page {
  asio::io_context ioc;
  beast::websocket::stream<tcp::socket> ws{ioc};
  std::atomic<std::uint64_t> received{0};
  std::thread reader;
  Page(unsigned short port, const std::string& token) {
    tcp::resolver resolver(ioc);
    asio::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws.handshake("127.0.0.1", "/ws?token=" + token);
    reader = std::thread([this] {
      beast::flat_buffer buffer;
      beast::error_code ec;
      for (;;) {
        ws.read(buffer, ec);
        if (ec) return;
        buffer.consume(buffer.size());
        received.fetch_add(1);
      }
    });
  }
  ~Page() {
    beast::error_code ec;
    ws.next_layer().shutdown(tcp::socket::shutdown_both, ec);
    ws.next_layer().close(ec);
    reader.join();
  }
};

walk::server::StateMsg sampleState(const walk::viewer::RobotView& robot) {
  walk::server::StateMsg s;
  s.t_s = 12.345;
  s.cycle = 2469;
  s.mode = 1;
  s.support_phase = 1;
  s.step_index = 3;
  s.steps_total = 14;
  s.X_WPelvis.p = {0.1234, 0.0213, 0.2201};
  s.X_WSole[0].p = {0.11, 0.04, 0.0};
  s.X_WSole[1].p = {0.16, -0.04, 0.01};
  const std::size_t n = robot.joints.size();
  s.q.assign(n, 0.0);
  s.q_dot.assign(n, 0.0);
  s.tau.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    s.q[i] = 0.1 * std::sin(static_cast<double>(i));
    s.q_dot[i] = 0.3 * std::cos(static_cast<double>(i));
  }
  s.q_command = s.q;  // the commanded joints (state q_command) as the server sends them
  s.q_dot_command = s.q_dot;
  for (std::size_t i = 0; i < n; ++i) s.q_command[i] += 0.002 * std::cos(static_cast<double>(3 * i));
  s.p_WCogPlanned = {0.13, 0.01, 0.19};
  s.p_WCogActual = {0.131, 0.012, 0.1902};
  s.p_WZmpRef = {0.15, -0.03, 0.0};
  s.p_WZmpModel = {0.151, -0.031, 0.0};
  s.p_WZmpMeasured = {0.149, -0.029, 0.0};
  s.zmp_measured_valid = true;
  return s;
}

void BM_GatewayState60Hz(benchmark::State& state) {
  const int pages = static_cast<int>(state.range(0));
  const walk::viewer::RobotView robot = walk::viewer::robotView("small");
  walk::viewer::GatewayOptions go;
  go.port = 0;
  go.web_dir = walk::dataDir() + "/web";
  walk::viewer::Gateway gateway(go);
  gateway.start();
  std::vector<std::unique_ptr<Page>> open;
  for (int i = 0; i < pages; ++i) open.push_back(std::make_unique<Page>(gateway.port(), gateway.token()));
  while (gateway.clients() < static_cast<std::size_t>(pages)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  walk::server::StateMsg s = sampleState(robot);

  const auto period = std::chrono::microseconds(16667);
  auto next = std::chrono::steady_clock::now();
  double encode_cpu = 0.0, wall_s = 0.0, latency_sum = 0.0;
  const double io0 = gateway.ioThreadCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t frames = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    next += period;
    std::this_thread::sleep_until(next);
    const auto sent = std::chrono::steady_clock::now();
    const double c0 = threadCpuS();
    s.t_s += 1.0 / 60.0;
    std::string text = walk::viewer::stateJson(robot, s);
    bytes = text.size();
    gateway.broadcast(std::move(text), true);
    encode_cpu += threadCpuS() - c0;
    ++frames;
    for (auto& p : open)
      while (p->received.load() < frames) std::this_thread::yield();
    latency_sum += std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  }
  wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double io_cpu = gateway.ioThreadCpuSeconds() - io0;
  const auto c = gateway.counters();
  state.counters["pages"] = pages;
  state.counters["frame_bytes"] = static_cast<double>(bytes);
  state.counters["encode_cpu_us"] = 1e6 * encode_cpu / static_cast<double>(frames);
  state.counters["io_cpu_us_per_frame"] = 1e6 * io_cpu / static_cast<double>(frames);
  state.counters["io_cpu_us_per_page_frame"] = 1e6 * io_cpu / static_cast<double>(frames) / pages;
  state.counters["core_percent_at_60Hz"] = 100.0 * (io_cpu + encode_cpu) / wall_s;
  state.counters["delivery_ms"] = 1e3 * latency_sum / static_cast<double>(frames);
  state.counters["dropped"] = static_cast<double>(c.frames_dropped);
  open.clear();
  gateway.stop();
}
BENCHMARK(BM_GatewayState60Hz)->Arg(1)->Arg(5)->Iterations(120)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
#endif  // WALK_HAVE_VIEWER
