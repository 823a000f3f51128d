#include "walk/server/events.hpp"

namespace walk::server {

const char* walking_status::name(std::uint8_t v) {
  switch (v) {
    case kStarted: return "started";
    case kCompleted: return "completed";
    case kPaused: return "paused";
    case kResumed: return "resumed";
    case kAborted: return "aborted";
    case kFell: return "fell";
    case kReplanned: return "replanned";
    case kFailed: return "failed";
    default: return "unknown";
  }
}

const char* alarm_kind::name(std::uint8_t v) {
  switch (v) {
    case kFall: return "fall";
    case kJointLimit: return "joint-limit";
    case kMotorFault: return "motor-fault";
    default: return "unknown";
  }
}

const char* robot_mode::name(std::uint8_t v) {
  switch (v) {
    case kStanding: return "standing";
    case kWalking: return "walking";
    case kPaused: return "paused";
    case kFallen: return "fallen";
    default: return "unknown";
  }
}

const char* plan_kind::name(std::uint8_t v) {
  switch (v) {
    case kFootsteps: return "footsteps";
    case kRoute: return "route";
    case kStop: return "stop";
    case kNone: return "none";
    default: return "unknown";
  }
}

}  // namespace walk::server
