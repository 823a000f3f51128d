#pragma once
// The C++ client library of walk-server (humanoid_walk::client, docs/CLIENT.md): a program that
// commands a server connects to one robot namespace over DDS (loopback by default), sends requests
// and waits for their replies, waits for a walk to end, and reads the robot's state, alarms and
// walk events (as values, or through callbacks).
//
//   walk::client::Client robot({.robot = "walker"});            // waits for the server
//   robot.route({{0.3, 0.0, 0.0}, {0.3, 0.2, 1.57}});            // throws RequestRejected(reason)
//   walk::client::WalkResult r = robot.waitForWalk(60.0);         // completed, fell, ... or timed out
//
// Every request waits for the server's reply: an accepted request returns, a refused one throws
// RequestRejected carrying the server's reason, no reply within Options::reply_timeout_s throws
// Timeout. Callbacks run in the calling thread, inside poll(), spinFor(), waitForWalk() and
// state(); a Client is used from one thread. The header needs only Eigen (no DDS types).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace walk::client {

// ---- Errors ------------------------------------------------------------------------------------

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The server answered and refused the request; reason() is the server's text.
class RequestRejected : public Error {
 public:
  RequestRejected(std::string request, std::string reason);
  const std::string& request() const { return request_; }  // "route", "footsteps", "command run", ...
  const std::string& reason() const { return reason_; }

 private:
  std::string request_, reason_;
};

// No server matched, no reply, or no state within the time allowed.
class Timeout : public Error {
 public:
  using Error::Error;
};

// ---- Values ------------------------------------------------------------------------------------

struct Options {
  std::string robot = "walker";     // the server's robot namespace (walk-server --robot)
  std::uint32_t domain_id = 0;      // DDS domain (walk-server --domain)
  std::string dds_config;           // empty: loopback only; else Cyclone XML text or file://path
  std::string security_dir;         // DDS Security identity folder (walk-security; docs/SECURITY.md); empty: none
  std::string client_id;            // empty: client-<pid>-<n>
  double connect_timeout_s = 10.0;  // the constructor waits this long for the server
  double reply_timeout_s = 30.0;    // per request (a route's reply follows its plan)
};

enum class Side : std::uint8_t { left = 0, right = 1 };

struct Waypoint {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

struct RouteOptions {
  bool queue = false;          // false: replace the current walk; true: walk it after the current one
  double step_length_m = 0.0;  // 0: the robot's default
};

struct Footstep {
  Side side = Side::left;
  Eigen::Vector3d p_WSole = Eigen::Vector3d::Zero();  // sole frame origin in the world [m]
  double yaw_rad = 0.0;
  double swing_height_m = 0.0;   // 0: the default
  double swing_time_s = 0.0;     // SSP; 0: the default
  double transfer_time_s = 0.0;  // DSP after landing; 0: the default
  std::optional<double> cog_height_m;
};

struct FootstepOptions {
  bool queue = false;
  double default_swing_time_s = 0.0, default_transfer_time_s = 0.0, final_transfer_time_s = 0.0;  // 0: defaults
};

// A terrain box (or an overhead obstacle: a box the robot must pass under).
struct Box {
  std::string id;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  bool overhead = false;
};

enum class Mode : std::uint8_t { standing = 0, walking = 1, paused = 2, fallen = 3 };
const char* name(Mode mode);

// One sample of the server's state topic.
struct State {
  double t_s = 0.0;  // simulated time
  std::uint64_t cycle = 0;
  Mode mode = Mode::standing;
  bool single_support = false;  // SSP (else DSP)
  Side stance_side = Side::left;
  int step_index = -1, steps_total = 0;
  Eigen::Vector3d p_WPelvis = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WPelvis = Eigen::Matrix3d::Identity();
  std::array<Eigen::Vector3d, 2> p_WSole{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // measured (left, right)
  std::array<Eigen::Matrix3d, 2> R_WSole{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()};
  // Joints in the model's order [rad, rad/s, N m]. std::vector, not Eigen::VectorXd: a heap block
  // allocated inside the library and freed by a program built with other instruction sets must not
  // depend on Eigen's alignment (which follows -march).
  std::vector<double> q, q_dot, tau;
  std::vector<double> q_command, q_dot_command;  // the joint targets sent to the motors that cycle [rad, rad/s]
  Eigen::Vector3d p_WCogPlanned = Eigen::Vector3d::Zero(), p_WCogActual = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WZmpRef = Eigen::Vector3d::Zero(), p_WZmpModel = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WZmpMeasured = Eigen::Vector3d::Zero();
  bool zmp_measured_valid = false;
};

enum class AlarmKind : std::uint8_t { fall = 0, joint_limit = 1, motor_fault = 2, unknown = 255 };
const char* name(AlarmKind kind);

struct Alarm {
  double t_s = 0.0;
  AlarmKind kind = AlarmKind::unknown;
  std::string source, message;
};

enum class WalkStatus : std::uint8_t {
  started = 0, completed = 1, paused = 2, resumed = 3, aborted = 4, fell = 5, replanned = 6, failed = 7, unknown = 255
};
const char* name(WalkStatus status);

// An event of the walking-status topic.
struct WalkEvent {
  double t_s = 0.0;
  std::uint64_t plan_id = 0;
  WalkStatus status = WalkStatus::unknown;
  int steps_completed = 0, steps_total = 0;
  double replan_latency_s = 0.0;  // request arrival -> plan ready (started, replanned)
  std::string detail;
  double zmp_error_mean_m = 0.0, zmp_error_max_m = 0.0;  // |measured ZMP - reference| over the walk so far
};

// An event of the footstep-status topic.
struct StepEvent {
  double t_s = 0.0;
  std::uint64_t plan_id = 0;
  int step_index = -1;
  bool completed = false;  // false: the step started (lift-off); true: it landed
  Side side = Side::left;
  Eigen::Vector3d p_WSoleDesired = Eigen::Vector3d::Zero(), p_WSoleActual = Eigen::Vector3d::Zero();
};

enum class WalkEnd : std::uint8_t { completed, aborted, fell, failed, timed_out };
const char* name(WalkEnd end);

struct WalkResult {
  WalkEnd end = WalkEnd::timed_out;
  WalkEvent event;  // the walking status that ended the walk (empty when timed out)
  bool completed() const { return end == WalkEnd::completed; }
};

struct ScenarioInfo {
  std::string name, model, yaml;
  std::uint64_t revision = 0;
};

// The footstep plan the robot walks (topic plan, docs/SERVER.md "The plan topic").
enum class PlanKind : std::uint8_t { footsteps = 0, route = 1, stop = 2, none = 3, unknown = 255 };
const char* name(PlanKind kind);

struct PlannedStep {
  Side side = Side::left;  // the foot that moves
  Eigen::Vector3d p_WSole = Eigen::Vector3d::Zero();  // where its sole lands
  Eigen::Matrix3d R_WSole = Eigen::Matrix3d::Identity();
  double lift_off_s = 0.0, touch_down_s = 0.0, transfer_end_s = 0.0;  // server clock (State::t_s)
};

struct Plan {
  double t_s = 0.0;  // when it took over
  std::uint64_t plan_id = 0, revision = 0;  // plan_id: WalkEvent / StepEvent::plan_id; revision +1 per plan
  PlanKind kind = PlanKind::unknown;
  bool replanned = false;
  double start_s = 0.0, end_s = 0.0;
  std::vector<PlannedStep> steps;  // StepEvent::step_index i is steps[i]
};

// ---- The client --------------------------------------------------------------------------------

class Client {
 public:
  // Connects: throws Timeout when no server with this robot namespace answers within
  // options.connect_timeout_s, Error when the options are invalid (robot name, DDS configuration).
  explicit Client(const Options& options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  Client(Client&&) noexcept;
  Client& operator=(Client&&) noexcept;

  const Options& options() const;

  // Scenarios (scenarios/<name>.yaml on the server, an inline YAML text, or the current one again).
  void loadScenario(const std::string& name);
  void loadScenarioYaml(const std::string& yaml);
  void resetScenario();
  // The scenario the server has loaded (throws Timeout when none is published within timeout_s).
  ScenarioInfo scenario(double timeout_s = 2.0);
  // Walk the loaded scenario's own plan or route.
  void run();
  // The newest footstep plan (published at each walk's start, re-plan, stop and at a load or
  // reset; throws Timeout when none came within timeout_s).
  Plan plan(double timeout_s = 2.0);

  // Walks (the server plans the footsteps of a route over its terrain).
  void route(const std::vector<Waypoint>& waypoints, const RouteOptions& options = {});
  void footsteps(const std::vector<Footstep>& steps, const FootstepOptions& options = {});

  // Terrain edits (a walk whose path they touch is re-planned).
  void addBox(const Box& box);
  void moveObject(const std::string& id, const Eigen::Vector3d& delta_m, double delta_yaw_rad = 0.0);
  void removeObject(const std::string& id);

  // Pause at the next double support, resume, abort (finish the step, stop, clear the queue).
  void pause();
  void resume();
  void abort();
  // Control authority (docs/DDS.md): one commanding client at a time; a client takes it with its
  // first commanding request while nobody holds it, or explicitly, and holds it until it releases
  // it or disconnects.
  void takeControl();
  void releaseControl();

  // Waits until the walk requested last (run, route, footsteps) ends: completed, aborted, fell or
  // failed; WalkEnd::timed_out after timeout_s of wall time. Callbacks are dispatched meanwhile.
  WalkResult waitForWalk(double timeout_s);

  // The newest state sample (waits up to timeout_s for one; throws Timeout).
  State state(double timeout_s = 2.0);

  // Callbacks (one of each kind; an empty function removes it).
  void onState(std::function<void(const State&)> callback);
  void onAlarm(std::function<void(const Alarm&)> callback);
  void onWalkEvent(std::function<void(const WalkEvent&)> callback);
  void onStepEvent(std::function<void(const StepEvent&)> callback);
  // Takes what arrived and calls the callbacks; returns the number of events and states taken.
  int poll();
  // poll() for `seconds` of wall time.
  void spinFor(double seconds);

  // Alarms received so far (also those that arrived before a callback was set).
  const std::vector<Alarm>& alarms() const;
  // DDS Security: the identity (certificate subject) holding control as of the last reply ("" when
  // free or without security).
  const std::string& controlHolder() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace walk::client
