#include "walk/kinematics/robot_facts.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <limits>
#include <map>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/mesh.hpp"

namespace walk {

const char* jointGroupName(JointGroup g) {
  static constexpr const char* kNames[kJointGroupCount] = {"head", "arms", "hands", "torso", "legs", "other"};
  return kNames[static_cast<int>(g)];
}

JointGroup jointGroup(std::string_view joint_name) {
  std::string lower(joint_name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  auto has = [&](std::initializer_list<std::string_view> words) {
    return std::any_of(words.begin(), words.end(),
                       [&](std::string_view w) { return lower.find(w) != std::string::npos; });
  };
  if (has({"thumb", "index", "middle", "ring", "little", "finger"})) return JointGroup::Hands;
  if (has({"neck", "head"})) return JointGroup::Head;
  if (has({"shoulder", "elbow", "wrist"})) return JointGroup::Arms;
  if (has({"waist", "torso", "chest"})) return JointGroup::Torso;
  if (has({"hip", "knee", "ankle"})) return JointGroup::Legs;
  return JointGroup::Other;
}

DerivedWalkDefaults derivedWalkDefaults(double leg_length_m, double zero_posture_cog_height_m) {
  DerivedWalkDefaults d;
  const double pendulum = std::sqrt(leg_length_m / 0.2);   // sqrt(L / g) relative to L = 0.2 m
  d.step_time_s = 0.5 * pendulum;
  d.dsp_time_s = 0.1 * pendulum;
  d.step_length_m = 0.25 * leg_length_m;
  d.swing_height_m = 0.07 * leg_length_m;
  d.cog_height_m = 0.89 * zero_posture_cog_height_m;
  return d;
}

bool effortLimitsAreUniform(const Model& model) {
  if (model.nq() < 12) return false;
  for (std::size_t b = 2; b < model.bodies.size(); ++b)
    if (model.bodies[b].limits.effort_max_Nm != model.bodies[1].limits.effort_max_Nm) return false;
  return true;
}

double servoEffortNm(const Model& model, int body) {
  if (!effortLimitsAreUniform(model)) return model.servoEffortNm(body);
  return model.total_mass_kg * 9.81 * 0.5 * (model.leg_length_m > 0.0 ? model.leg_length_m : 0.2);
}

std::vector<std::string> placeholderLimits(const Model& model) {
  std::vector<std::string> out;
  char buf[200];
  if (effortLimitsAreUniform(model)) {
    std::snprintf(buf, sizeof buf,
                  "every joint has the effort limit %g N m, which looks like a placeholder (servo gains and the "
                  "simulated motors' torque limit use the robot's weight on half a leg length, %.0f N m, instead)",
                  model.bodies[1].limits.effort_max_Nm, servoEffortNm(model, 1));
    out.push_back(buf);
  }
  for (std::size_t b = 1; b < model.bodies.size(); ++b) {
    const JointLimits& l = model.bodies[b].limits;
    if (effortLooksLikePlaceholder(l.effort_max_Nm)) {
      std::snprintf(buf, sizeof buf, "joint '%s': effort limit %g N m looks like a placeholder (>= 1000 N m)",
                    model.bodies[b].joint_name.c_str(), l.effort_max_Nm);
      out.push_back(buf);
    }
    if (velocityLooksLikePlaceholder(l.velocity_max_rad_s)) {
      std::snprintf(buf, sizeof buf, "joint '%s': velocity limit %g rad/s looks like a placeholder (>= 100 rad/s)",
                    model.bodies[b].joint_name.c_str(), l.velocity_max_rad_s);
      out.push_back(buf);
    }
  }
  return out;
}

std::vector<std::string> walkProblems(const Model& model) {
  std::vector<std::string> out;
  if (!model.hasLegs()) {
    out.push_back("no legs found: " + (model.legs_note.empty() ? std::string("the tree has no two leg chains")
                                                               : model.legs_note));
    return out;
  }
  KinematicsData data(model);
  forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), data);
  char buf[240];
  for (Side s : {Side::Left, Side::Right}) {
    const Leg& leg = model.legs[index(s)];
    const Body& foot = model.bodies[static_cast<std::size_t>(leg.foot_body)];
    const double sole_z = framePose(model, data, leg.sole_frame).p.z();
    double low = std::numeric_limits<double>::infinity();
    for (const Geometry& g : foot.collisions.empty() ? foot.visuals : foot.collisions) {
      const TriangleMesh mesh = loadTriangleMesh(g.mesh_path);
      for (const Eigen::Vector3d& v : mesh.vertices)
        low = std::min(low, (data.X_WB[static_cast<std::size_t>(leg.foot_body)] * (g.X_BG * v.cwiseProduct(g.scale))).z());
    }
    if (std::isfinite(low) && sole_z > low + 0.005) {
      std::snprintf(buf, sizeof buf,
                    "frame '%s': the sole is %.1f mm above the lowest point of foot '%s' (the sole must be on the "
                    "foot's lowest face)",
                    model.frames[static_cast<std::size_t>(leg.sole_frame)].name.c_str(), 1e3 * (sole_z - low),
                    foot.name.c_str());
      out.push_back(buf);
    }
    for (int b : leg.body)
      if (effortLooksLikePlaceholder(model.bodies[static_cast<std::size_t>(b)].limits.effort_max_Nm)) {
        std::snprintf(buf, sizeof buf,
                      "joint '%s': effort limit %g N m looks like a placeholder (servo gains use the robot's weight instead)",
                      model.bodies[static_cast<std::size_t>(b)].joint_name.c_str(),
                      model.bodies[static_cast<std::size_t>(b)].limits.effort_max_Nm);
        out.push_back(buf);
      }
  }
  return out;
}

RobotFacts computeRobotFacts(const Model& model) {
  RobotFacts facts;
  facts.name = model.name;
  facts.dof = model.nq();
  std::vector<bool> leg_body(model.bodies.size(), false);
  if (model.hasLegs())
    for (const Leg& leg : model.legs)
      for (int b : leg.body) leg_body[static_cast<size_t>(b)] = true;
  for (int b = 1; b < static_cast<int>(model.bodies.size()); ++b)
    ++facts.dof_per_group[static_cast<int>(leg_body[static_cast<size_t>(b)] ? JointGroup::Legs
                                                                            : jointGroup(model.bodies[b].joint_name))];
  facts.total_mass_kg = model.total_mass_kg;

  KinematicsData data(model);
  forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), data);

  // Extent of all geometry in the root frame at q = 0 (every vertex, scaled and placed).
  std::map<std::string, TriangleMesh> meshes;
  double top_z = -std::numeric_limits<double>::infinity();
  double bottom_z = std::numeric_limits<double>::infinity();
  // Across (y) extent of the collision geometry only.
  double collision_y_min = std::numeric_limits<double>::infinity();
  double collision_y_max = -std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    for (const auto* list : {&model.bodies[b].visuals, &model.bodies[b].collisions}) {
      const bool collision = list == &model.bodies[b].collisions;
      for (const Geometry& g : *list) {
        auto it = meshes.find(g.mesh_path);
        if (it == meshes.end()) it = meshes.emplace(g.mesh_path, loadTriangleMesh(g.mesh_path)).first;
        const Pose X_RG = data.X_WB[b] * g.X_BG;
        for (const Eigen::Vector3d& v : it->second.vertices) {
          const Eigen::Vector3d p_R = X_RG * v.cwiseProduct(g.scale);
          top_z = std::max(top_z, p_R.z());
          bottom_z = std::min(bottom_z, p_R.z());
          if (collision) {
            collision_y_min = std::min(collision_y_min, p_R.y());
            collision_y_max = std::max(collision_y_max, p_R.y());
          }
        }
      }
    }
  }
  for (const auto& [path, mesh] : meshes)
    if (!isPrimitiveMeshSource(path)) facts.mesh_files.push_back(path);

  // Floor frame: on the lowest sole, midway between the soles.
  Eigen::Vector3d p_RF = Eigen::Vector3d::Zero();
  if (model.hasLegs()) {
    const Eigen::Vector3d p_l = framePose(model, data, model.legs[index(Side::Left)].sole_frame).p;
    const Eigen::Vector3d p_r = framePose(model, data, model.legs[index(Side::Right)].sole_frame).p;
    p_RF = 0.5 * (p_l + p_r);
    p_RF.z() = std::min(p_l.z(), p_r.z());
    bottom_z = p_RF.z();
  }
  facts.standing_height_m = meshes.empty() ? std::numeric_limits<double>::quiet_NaN() : top_z - bottom_z;
  facts.p_FCog = data.p_WCog - p_RF;
  facts.collision_half_width_m = collision_y_max >= collision_y_min
                                     ? std::max(collision_y_max - p_RF.y(), p_RF.y() - collision_y_min)
                                     : std::numeric_limits<double>::quiet_NaN();
  return facts;
}

}  // namespace walk
