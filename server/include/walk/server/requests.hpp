#pragma once
// The server's requests as plain C++ values (the DDS samples of server/idl/walk_msgs.idl converted
// by dds_convert.hpp). Enumerated fields keep their raw octet so that validation.hpp can reject an
// unknown value by number; the named constants below are the values the IDL documents.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace walk::server {

enum class RequestKind : std::uint8_t { scenario = 0, route = 1, footsteps = 2, terrain = 3, command = 4 };
const char* requestKindName(RequestKind kind);

namespace execution_mode {
constexpr std::uint8_t kOverride = 0, kQueue = 1;
}
namespace robot_side {
constexpr std::uint8_t kLeft = 0, kRight = 1;
}
namespace terrain_action {
constexpr std::uint8_t kAdd = 0, kMove = 1, kRemove = 2;
}
namespace terrain_type {
constexpr std::uint8_t kBox = 0, kSlope = 1, kOverhead = 2;
}
namespace command {
constexpr std::uint8_t kPause = 0, kResume = 1, kAbort = 2, kTakeControl = 3, kReleaseControl = 4, kPing = 5,
                       kRun = 6;  // walk the loaded scenario's plan or route
const char* name(std::uint8_t value);  // "pause", ..., "unknown"
}

struct RequestHeader {
  std::string client_id;
  std::uint64_t seq = 0;
};

struct LoadScenarioRequest {
  RequestHeader header;
  std::string name;  // scenarios/<name>.yaml
  std::string yaml;  // inline scenario (when name is empty)
  bool reset = false;
};

struct Waypoint {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

struct RouteRequest {
  RequestHeader header;
  std::vector<Waypoint> waypoints;
  std::uint8_t execution_mode = execution_mode::kOverride;
  double step_length_m = 0.0;  // 0: the robot's default
};

struct Footstep {
  std::uint8_t side = robot_side::kLeft;
  Eigen::Vector3d p_WSole = Eigen::Vector3d::Zero();
  Eigen::Vector4d quat_WSole_xyzw = Eigen::Vector4d(0, 0, 0, 1);
  double swing_height_m = 0.0;   // 0: default
  double swing_time_s = 0.0;     // SSP; 0: default
  double transfer_time_s = 0.0;  // DSP after landing; 0: default
  bool has_cog_height = false;
  double cog_height_m = 0.0;
};

struct FootstepRequest {
  RequestHeader header;
  std::vector<Footstep> steps;
  std::uint8_t execution_mode = execution_mode::kOverride;
  double default_swing_time_s = 0.0;
  double default_transfer_time_s = 0.0;
  double final_transfer_time_s = 0.0;
};

struct TerrainEditRequest {
  RequestHeader header;
  std::uint8_t action = terrain_action::kAdd;
  std::string object_id;
  std::uint8_t object_type = terrain_type::kBox;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double height_start_m = 0.0, height_end_m = 0.0;
  Eigen::Vector3d delta_m = Eigen::Vector3d::Zero();
  double delta_yaw_rad = 0.0;
};

struct CommandRequest {
  RequestHeader header;
  std::uint8_t command = command::kPing;
};

using Request = std::variant<LoadScenarioRequest, RouteRequest, FootstepRequest, TerrainEditRequest, CommandRequest>;

RequestKind kindOf(const Request& request);
const RequestHeader& headerOf(const Request& request);

// A request as the control loop receives it.
struct ReceivedRequest {
  Request request;
  std::uint64_t publication_handle = 0;  // DDS instance handle of the writer that sent it
  std::uint64_t participant_handle = 0;  // ... and of that writer's participant (0: not known)
  std::string identity;                  // DDS Security: its authenticated identity ("" without security)
  double arrival_s = 0.0;                // steady clock (monotonicSeconds()) when taken from DDS
};

// Seconds on the monotonic clock (std::chrono::steady_clock).
double monotonicSeconds();

}  // namespace walk::server
