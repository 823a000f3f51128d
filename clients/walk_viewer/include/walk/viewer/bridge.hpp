#pragma once
// The DDS side of walk-viewer (docs/VIEWER.md): one walk::server::Client of the robot's server
// (a DDS client like walk-cli: the server's control loop is not touched), the robot model of the
// page, the server's terrain (topic scenario) and the JSON messages of the page:
//   to the page: hello, state (at state_hz), terrain (the server's, topic scenario), plan (topic
//                plan), steps, walking, alarm, reply, scenarios
//   from the page: {"id": n, "op": "route" | "add_box" | "move" | "remove" | "pause" | "resume" |
//                   "abort" | "reset" | "load" | "run" | "take_control" | "release_control", ...}
// A page without the token is refused here (reason named) and never reaches DDS.
#include <atomic>
#include <cstdint>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/model/model.hpp"
#include "walk/server/client.hpp"
#include "walk/terrain/terrain.hpp"
#include "walk/viewer/gateway.hpp"

namespace walk::viewer {

// What the page needs of the robot: its URDF as served, the joint names in the state's q order,
// the pelvis (root body) link and the sole rectangle in the left sole frame.
struct RobotView {
  std::string model_name;
  std::string urdf_path;            // absolute
  std::string urdf_url;             // "/robot/<file>.urdf"
  std::map<std::string, std::string> package_urls;   // package name -> URL prefix
  std::map<std::string, std::string> package_dirs;   // package name -> folder
  // Every file the page may fetch, URL path -> file: the URDF, each mesh it names and the images
  // a COLLADA mesh names beside it. Nothing else of those folders is served.
  std::map<std::string, std::string> files;
  std::string root_link;
  std::vector<std::string> joints;  // q order
  Eigen::Vector2d foot_min_S = Eigen::Vector2d::Zero(), foot_max_S = Eigen::Vector2d::Zero();
  double leg_length_m = 0.0;
};
// Loads the model (walk::loadRobot: a shipped robot's name or a URDF path) and finds the packages
// its mesh URIs name. Throws walk::ModelError naming the robot.
RobotView robotView(const std::string& model);

// The support polygon (xy, counter-clockwise convex hull) of the soles in contact: both in DSP,
// the stance sole in SSP.
std::vector<Eigen::Vector2d> supportPolygon(const RobotView& robot, const server::StateMsg& s);

// The state message of the page (JSON text).
std::string stateJson(const RobotView& robot, const server::StateMsg& s);
std::string terrainJson(const terrain::Terrain& t, std::uint64_t revision, bool known, const std::string& note);
// The plan message of the page: footsteps (side, sole pose, lift-off, touch-down, transfer end)
// and the SSP/DSP phases.
std::string planJson(const server::PlanInfo& plan);

struct BridgeOptions {
  std::string robot = "walker";
  std::uint32_t domain_id = 0;
  std::string dds_config;
  std::string scenarios_dir;   // empty: walk::dataDir() + "/scenarios"
  double state_hz = 60.0;
  std::string record_path;     // empty: no recording
  double connect_timeout_s = 10.0;
};

class Bridge {
 public:
  Bridge(BridgeOptions options, RobotView robot, Gateway& gateway);
  ~Bridge();
  // The page messages (io thread): queued for the DDS thread, refused at once without the token.
  void handle(const ClientMessage& m);
  // A page opened: the current hello, terrain, steps, status (io thread).
  void opened(std::uint64_t session, bool commander);
  // The DDS loop until stop is set; false when the server did not answer within the timeout.
  bool run(const std::atomic<bool>& stop);
  std::uint64_t statesForwarded() const { return states_forwarded_; }

 private:
  struct Pending {
    std::uint64_t session = 0;
    std::int64_t id = 0;
    std::string op;
    bool reset = false;
  };
  void process(const ClientMessage& m);
  void publish(std::string text, bool droppable);
  void reply(std::uint64_t session, std::int64_t id, const std::string& op, bool accepted, const std::string& reason,
             const std::string& by);
  void updateScenario(const server::ScenarioInfo& info);
  void updatePlan(const server::PlanInfo& plan);
  std::string helloJson(bool commander) const;
  std::string stepsJson() const;

  BridgeOptions options_;
  RobotView robot_;
  Gateway& gateway_;
  std::optional<server::Client> client_;
  std::vector<std::string> scenario_names_;

  std::mutex inbox_mutex_;
  std::vector<ClientMessage> inbox_;

  // DDS thread only.
  std::map<std::uint64_t, Pending> pending_;  // by request seq
  terrain::Terrain terrain_;
  std::string scenario_name_, scenario_source_;
  std::uint64_t steps_plan_ = 0;
  std::vector<server::FootstepStatusMsg> steps_;
  std::atomic<std::uint64_t> states_forwarded_{0};
  std::ofstream record_;

  // Snapshots for a page that opens (io thread reads, DDS thread writes).
  mutable std::mutex snapshot_mutex_;
  std::string snap_terrain_, snap_steps_, snap_walking_, snap_scenario_, snap_plan_;
  std::vector<std::string> snap_alarms_;
};

}  // namespace walk::viewer
