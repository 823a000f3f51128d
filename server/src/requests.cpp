#include "walk/server/requests.hpp"

#include <chrono>

namespace walk::server {

const char* requestKindName(RequestKind kind) {
  switch (kind) {
    case RequestKind::scenario: return "scenario";
    case RequestKind::route: return "route";
    case RequestKind::footsteps: return "footsteps";
    case RequestKind::terrain: return "terrain";
    case RequestKind::command: return "command";
  }
  return "unknown";
}

const char* command::name(std::uint8_t value) {
  switch (value) {
    case kPause: return "pause";
    case kResume: return "resume";
    case kAbort: return "abort";
    case kTakeControl: return "take_control";
    case kReleaseControl: return "release_control";
    case kPing: return "ping";
    case kRun: return "run";
    default: return "unknown";
  }
}

RequestKind kindOf(const Request& request) { return static_cast<RequestKind>(request.index()); }

const RequestHeader& headerOf(const Request& request) {
  return std::visit([](const auto& r) -> const RequestHeader& { return r.header; }, request);
}

double monotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace walk::server
