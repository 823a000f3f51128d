#pragma once
// What the control loop hands to the DDS thread: replies, footstep / walking status, alarms
// (Event: plain data with fixed-size text, so emitting one inside a control cycle does not
// allocate), the state sample (sized once for the robot) and the current scenario.
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "walk/model/pose.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::server {

namespace walking_status {
constexpr std::uint8_t kStarted = 0, kCompleted = 1, kPaused = 2, kResumed = 3, kAborted = 4, kFell = 5,
                       kReplanned = 6, kFailed = 7;
const char* name(std::uint8_t value);
}
namespace footstep_status {
constexpr std::uint8_t kStarted = 0, kCompleted = 1;
}
namespace alarm_kind {
constexpr std::uint8_t kFall = 0, kJointLimit = 1, kMotorFault = 2;
const char* name(std::uint8_t value);
}
namespace robot_mode {
constexpr std::uint8_t kStanding = 0, kWalking = 1, kPaused = 2, kFallen = 3;
const char* name(std::uint8_t value);
}

template <std::size_t N>
struct FixedText {
  std::array<char, N> chars{};
  void set(std::string_view s) {
    const std::size_t n = s.size() < N - 1 ? s.size() : N - 1;
    for (std::size_t i = 0; i < n; ++i) chars[i] = s[i];
    chars[n] = '\0';
  }
  const char* c_str() const { return chars.data(); }
};

struct Event {
  // control: the identity holding control changed (text: the new one, "" when free).
  enum class Type : std::uint8_t { reply, footstep, walking, alarm, control };
  Type type = Type::reply;
  double t_s = 0.0;
  // reply
  FixedText<72> client_id;
  std::uint64_t seq = 0;
  std::uint8_t request_kind = 0;
  bool accepted = false;
  FixedText<512> text;  // reply reason, walking detail, alarm message
  // footstep / walking
  std::uint64_t plan_id = 0;
  int step_index = -1;
  std::uint8_t status = 0;
  std::uint8_t side = 0;
  Pose desired, actual;
  int steps_completed = 0, steps_total = 0;
  double replan_latency_s = 0.0;
  // walking: the walk's |measured ZMP - reference| statistics so far (xy) [m]
  double zmp_error_mean_m = 0.0, zmp_error_max_m = 0.0;
  int zmp_error_samples = 0;
  // alarm
  std::uint8_t alarm_kind = 0;
  FixedText<72> source;
};

struct StateSample {
  StateSample() = default;
  explicit StateSample(int nq)
      : q(Eigen::VectorXd::Zero(nq)),
        q_dot(Eigen::VectorXd::Zero(nq)),
        tau(Eigen::VectorXd::Zero(nq)),
        q_command(Eigen::VectorXd::Zero(nq)),
        q_dot_command(Eigen::VectorXd::Zero(nq)) {}
  double t_s = 0.0;
  std::uint64_t cycle = 0;
  std::uint8_t mode = robot_mode::kStanding;
  std::uint8_t support_phase = 0;  // 0 DSP, 1 SSP
  std::uint8_t stance_side = 0;
  int step_index = -1, steps_total = 0;
  Pose X_WPelvis;
  std::array<Pose, 2> X_WSole;  // measured sole frames (left, right)
  Eigen::VectorXd q, q_dot, tau;
  Eigen::VectorXd q_command, q_dot_command;  // the joint targets sent this cycle (hw::JointCommand)
  Eigen::Vector3d p_WCogPlanned = Eigen::Vector3d::Zero(), p_WCogActual = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WZmpRef = Eigen::Vector3d::Zero(), p_WZmpModel = Eigen::Vector3d::Zero(),
                  p_WZmpMeasured = Eigen::Vector3d::Zero();
  bool zmp_measured_valid = false;
  std::array<Eigen::Matrix<double, 6, 1>, 2> foot_wrench{};  // force, torque (ankle sensor axes)
};

// The current scenario and its terrain as the session holds it (after every edit).
struct ScenarioInfo {
  std::string name, model, yaml;
  std::uint64_t revision = 0;
  terrain::Terrain terrain;
};

namespace plan_kind {
constexpr std::uint8_t kFootsteps = 0, kRoute = 1, kStop = 2, kNone = 3;
const char* name(std::uint8_t value);
}

// The footstep plan the robot walks (topic plan, docs/SERVER.md "The plan topic"). Made between
// cycles when a walk takes over (Session::handOver) or a scenario is set up; published by the
// writer thread. Times on the server clock (Session::time()).
struct PlannedFootstep {
  std::uint8_t side = 0;  // 0 left, 1 right
  Pose X_WSole;           // at the landing
  double lift_off_s = 0.0, touch_down_s = 0.0, transfer_end_s = 0.0;
};
struct PlannedPhase {
  std::uint8_t phase = 0;  // 0 DSP, 1 SSP
  std::uint8_t stance = 0;
  int step = -1;
  double t0_s = 0.0, t1_s = 0.0;
};
struct PlanInfo {
  double t_s = 0.0;
  std::uint64_t plan_id = 0, revision = 0;
  std::uint8_t kind = plan_kind::kNone;
  bool replanned = false;
  double start_s = 0.0, end_s = 0.0;
  std::array<Pose, 2> X_WSoleInitial;
  std::vector<PlannedFootstep> footsteps;
  std::vector<PlannedPhase> phases;
};

}  // namespace walk::server
