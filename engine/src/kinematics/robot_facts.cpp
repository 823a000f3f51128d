#include "walk/kinematics/robot_facts.hpp"

#include <algorithm>
#include <cmath>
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
  auto has = [&](std::initializer_list<std::string_view> words) {
    return std::any_of(words.begin(), words.end(),
                       [&](std::string_view w) { return joint_name.find(w) != std::string_view::npos; });
  };
  if (has({"thumb", "index", "middle", "ring", "little", "finger"})) return JointGroup::Hands;
  if (has({"neck", "head"})) return JointGroup::Head;
  if (has({"shoulder", "elbow", "wrist"})) return JointGroup::Arms;
  if (has({"waist", "torso", "chest"})) return JointGroup::Torso;
  if (has({"hip", "knee", "ankle"})) return JointGroup::Legs;
  return JointGroup::Other;
}

RobotFacts computeRobotFacts(const Model& model) {
  RobotFacts facts;
  facts.name = model.name;
  facts.dof = model.nq();
  for (int b = 1; b < static_cast<int>(model.bodies.size()); ++b)
    ++facts.dof_per_group[static_cast<int>(jointGroup(model.bodies[b].joint_name))];
  facts.total_mass_kg = model.total_mass_kg;

  KinematicsData data(model);
  forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), data);

  // Extent of all geometry in the root frame at q = 0 (every vertex, scaled and placed).
  std::map<std::string, TriangleMesh> meshes;
  double top_z = -std::numeric_limits<double>::infinity();
  double bottom_z = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    for (const auto* list : {&model.bodies[b].visuals, &model.bodies[b].collisions}) {
      for (const Geometry& g : *list) {
        auto it = meshes.find(g.mesh_path);
        if (it == meshes.end()) it = meshes.emplace(g.mesh_path, loadTriangleMesh(g.mesh_path)).first;
        const Pose X_RG = data.X_WB[b] * g.X_BG;
        for (const Eigen::Vector3d& v : it->second.vertices) {
          const double z = (X_RG * v.cwiseProduct(g.scale)).z();
          top_z = std::max(top_z, z);
          bottom_z = std::min(bottom_z, z);
        }
      }
    }
  }
  for (const auto& [path, mesh] : meshes) facts.mesh_files.push_back(path);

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
  return facts;
}

}  // namespace walk
