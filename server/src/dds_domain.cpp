#include "walk/server/dds_domain.hpp"

#include <dds/dds.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>

#include <atomic>
#include <cctype>
#include <map>
#include <mutex>
#include <stdexcept>

namespace walk::server {

// The server's internal settings (a fragment of its own, so that a user's configuration can follow it).
// Room for the reply writer's keep-last history (topics::kReplyWriterDepth) of unacknowledged
// replies to a dead reader without throttling the writer (docs/DDS.md, "Replies never wait").
// The heartbeat interval capped at 100 ms: a reader that never acknowledges (killed) would
// otherwise back the writer's heartbeats off (up to 8 s) and with them the repair of a live
// reader's lost samples.
#define WALK_DDS_INTERNAL_SETTINGS \
    "<Internal><Watermarks><WhcHigh>32MB</WhcHigh><WhcHighInit>32MB</WhcHighInit>" \
    "<WhcAdaptive>false</WhcAdaptive></Watermarks>" \
    "<HeartbeatInterval min=\"5ms\" minsched=\"20ms\" max=\"100ms\">50ms</HeartbeatInterval></Internal>"

const char* const kLoopbackDdsConfig =
    "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
    "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    WALK_DDS_INTERNAL_SETTINGS
    "</Domain></CycloneDDS>";

const char* const kInternalDdsConfig =
    "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
    WALK_DDS_INTERNAL_SETTINGS
    "</Domain></CycloneDDS>";

void ensureDomain(std::uint32_t domain_id, const std::string& config) {
  static std::mutex mutex;
  static std::map<std::uint32_t, dds_entity_t> domains;
  std::lock_guard<std::mutex> lock(mutex);
  if (domains.count(domain_id)) return;
  const dds_entity_t d = dds_create_domain(domain_id, config.empty() ? kLoopbackDdsConfig : config.c_str());
  if (d < 0)
    throw std::runtime_error("DDS domain " + std::to_string(domain_id) + " could not be created: " + dds_strretcode(d));
  domains[domain_id] = d;
}

namespace {

struct DdsLogLimiter {
  std::mutex mutex;
  std::chrono::steady_clock::time_point interval_start = std::chrono::steady_clock::now();
  int in_interval = 0;
  std::uint64_t suppressed_in_interval = 0;
  std::atomic<std::uint64_t> suppressed{0}, seen{0};
  std::shared_ptr<spdlog::logger> logger;
};

DdsLogLimiter& limiter() {
  static DdsLogLimiter l;
  return l;
}

void ddsLogSink(void*, const dds_log_data_t* data) {
  DdsLogLimiter& l = limiter();
  l.seen++;
  std::string_view text(data->message, data->size);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.remove_suffix(1);
  std::lock_guard<std::mutex> lock(l.mutex);
  const auto now = std::chrono::steady_clock::now();
  if (now - l.interval_start > std::chrono::duration<double>(kDdsLogInterval_s)) {
    if (l.suppressed_in_interval > 0)
      l.logger->warn("{} more DDS log lines suppressed in the last {:.0f} s", l.suppressed_in_interval,
                     std::chrono::duration<double>(now - l.interval_start).count());
    l.interval_start = now;
    l.in_interval = 0;
    l.suppressed_in_interval = 0;
  }
  if (l.in_interval < kDdsLogBurst) {
    ++l.in_interval;
    if (data->priority & DDS_LC_ERROR) l.logger->error("dds: {}", text);
    else l.logger->warn("dds: {}", text);
    if (l.in_interval == kDdsLogBurst)
      l.logger->warn("dds: further DDS log lines in this {:.0f} s interval are counted, not printed", kDdsLogInterval_s);
  } else {
    ++l.suppressed_in_interval;
    l.suppressed++;
  }
}

}  // namespace

void installDdsLogLimiter() {
  static std::once_flag once;
  std::call_once(once, [] {
    DdsLogLimiter& l = limiter();
    l.logger = spdlog::get("walk-dds");
    if (!l.logger) l.logger = spdlog::stderr_color_mt("walk-dds");
    dds_set_log_sink(&ddsLogSink, nullptr);
  });
}

std::uint64_t ddsLogLinesSuppressed() { return limiter().suppressed.load(); }
std::uint64_t ddsLogLinesSeen() { return limiter().seen.load(); }

std::uint32_t testDomainId() { return 1 + static_cast<std::uint32_t>(::getpid()) % 200; }

std::string uniqueRobotName(const std::string& prefix) {
  static std::atomic<int> counter{0};
  return prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

bool validRobotName(const std::string& name) {
  if (name.empty() || name.size() > 64 || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  for (unsigned char c : name)
    if (!std::isalnum(c) && c != '_') return false;
  return true;
}

}  // namespace walk::server
