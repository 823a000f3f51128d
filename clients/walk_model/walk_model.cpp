// walk-model ROBOT [--json]     (ROBOT: a shipped robot's name, or a path to a URDF)
// Loads a robot description and prints its name, DOF per group (Table 7-2), total mass and
// standing height (Table 7-1), the COG at the zero posture, the joints with their limits, the
// frames and the mesh files it resolved; then whether it can walk and why not (legs and their
// joint roles, soles, placeholder limits, held <mimic> joints, the robot profile) and the walk
// defaults derived from the leg (derivedWalkDefaults). A bad URDF: "walk-model: <path>: <error>",
// exit code 1.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "walk/kinematics/robot_facts.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

using walk::JointGroup;

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

std::string axisText(const Eigen::Vector3d& a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.3g %+.3g %+.3g", a.x() + 0.0, a.y() + 0.0, a.z() + 0.0);
  return buf;
}

std::string groupsText(const walk::RobotFacts& f) {
  std::string out;
  for (int g = 0; g < walk::kJointGroupCount; ++g) {
    if (g == static_cast<int>(JointGroup::Other) && f.dof_per_group[g] == 0) continue;
    if (!out.empty()) out += ", ";
    out += std::string(walk::jointGroupName(static_cast<JointGroup>(g))) + " " + std::to_string(f.dof_per_group[g]);
  }
  return out;
}

void printText(const std::string& path, const walk::Model& m, const walk::RobotFacts& f) {
  std::printf("robot            %s  (%s)\n", f.name.c_str(), path.c_str());
  std::printf("DOF              %d  (%s)\n", f.dof, groupsText(f).c_str());
  std::printf("total mass       %.3f kg\n", f.total_mass_kg);
  if (std::isfinite(f.standing_height_m))
    std::printf("standing height  %.4f m  (top of the geometry above the soles, zero posture)\n", f.standing_height_m);
  else
    std::printf("standing height  n/a  (the model has no geometry)\n");
  std::printf("COG, zero pose   x %+.4f  y %+.4f  z %+.4f m  (floor frame: between the soles, x forward, z up)\n",
              f.p_FCog.x(), f.p_FCog.y(), f.p_FCog.z());
  std::printf("\njoints (%d)\n", f.dof);
  std::printf("  %3s  %-20s %-6s %-21s %-14s %8s %8s %8s %8s %9s %8s\n", "q", "joint", "group", "child link",
              "axis", "min rad", "max rad", "min deg", "max deg", "effort Nm", "vel rad/s");
  for (int b = 1; b < static_cast<int>(m.bodies.size()); ++b) {
    const walk::Body& body = m.bodies[b];
    const walk::JointLimits& l = body.limits;
    std::printf("  %3d  %-20s %-6s %-21s %-14s %8.3f %8.3f %8.1f %8.1f %9.2f %8.2f\n", walk::Model::qIndex(b),
                body.joint_name.c_str(), walk::jointGroupName(walk::jointGroup(body.joint_name)), body.name.c_str(),
                axisText(body.axis_B).c_str(), l.q_min_rad, l.q_max_rad, deg(l.q_min_rad), deg(l.q_max_rad),
                l.effort_max_Nm, l.velocity_max_rad_s);
  }
  std::printf("\nframes (%zu)\n", m.frames.size());
  for (const walk::Frame& fr : m.frames)
    std::printf("  %-20s on %-20s at %+.4f %+.4f %+.4f m\n", fr.name.c_str(), m.bodies[fr.body].name.c_str(),
                fr.X_BF.p.x(), fr.X_BF.p.y(), fr.X_BF.p.z());
  std::printf("\nmeshes (%zu resolved)\n", f.mesh_files.size());
  for (const std::string& file : f.mesh_files) std::printf("  %s\n", file.c_str());
}

nlohmann::ordered_json toJson(const std::string& path, const walk::Model& m, const walk::RobotFacts& f) {
  nlohmann::ordered_json groups = nlohmann::ordered_json::object();
  for (int g = 0; g < walk::kJointGroupCount; ++g) groups[walk::jointGroupName(static_cast<JointGroup>(g))] = f.dof_per_group[g];
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (int b = 1; b < static_cast<int>(m.bodies.size()); ++b) {
    const walk::Body& body = m.bodies[b];
    const walk::JointLimits& l = body.limits;
    joints.push_back({{"q_index", walk::Model::qIndex(b)},
                      {"name", body.joint_name},
                      {"group", walk::jointGroupName(walk::jointGroup(body.joint_name))},
                      {"parent_link", m.bodies[body.parent].name},
                      {"child_link", body.name},
                      {"axis", {body.axis_B.x(), body.axis_B.y(), body.axis_B.z()}},
                      {"lower_rad", l.q_min_rad},
                      {"upper_rad", l.q_max_rad},
                      {"lower_deg", deg(l.q_min_rad)},
                      {"upper_deg", deg(l.q_max_rad)},
                      {"effort_Nm", l.effort_max_Nm},
                      {"velocity_rad_s", l.velocity_max_rad_s}});
  }
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const walk::Frame& fr : m.frames)
    frames.push_back({{"name", fr.name},
                      {"link", m.bodies[fr.body].name},
                      {"position_m", {fr.X_BF.p.x(), fr.X_BF.p.y(), fr.X_BF.p.z()}}});
  nlohmann::ordered_json out;
  out["urdf"] = path;
  out["name"] = f.name;
  out["dof"] = f.dof;
  out["dof_groups"] = groups;
  out["total_mass_kg"] = f.total_mass_kg;
  out["standing_height_m"] = std::isfinite(f.standing_height_m) ? nlohmann::ordered_json(f.standing_height_m) : nlohmann::ordered_json();
  out["cog_zero_posture_m"] = {f.p_FCog.x(), f.p_FCog.y(), f.p_FCog.z()};
  out["joints"] = joints;
  out["frames"] = frames;
  out["meshes"] = f.mesh_files;
  return out;
}

const char* kRoleName[6] = {"hip yaw", "hip roll", "hip pitch", "knee", "ankle pitch", "ankle roll"};

struct WalkReport {
  std::vector<std::string> problems;
  std::vector<std::string> placeholders;
  walk::DerivedWalkDefaults defaults;
};

WalkReport walkReport(const walk::Model& m, const walk::RobotFacts& f) {
  WalkReport r;
  r.problems = walk::walkProblems(m);
  r.placeholders = walk::placeholderLimits(m);
  if (m.hasLegs()) r.defaults = walk::derivedWalkDefaults(m.leg_length_m, f.p_FCog.z());
  return r;
}

void printWalk(const walk::Model& m, const WalkReport& r) {
  std::printf("\nwalking\n");
  std::printf("  can walk         %s\n", r.problems.empty() ? "yes" : "no");
  for (const std::string& p : r.problems) std::printf("    - %s\n", p.c_str());
  if (m.hasLegs()) {
    for (walk::Side s : {walk::Side::Left, walk::Side::Right}) {
      const walk::Leg& leg = m.legs[walk::index(s)];
      std::printf("  %-5s leg        foot '%s', sole '%s'%s\n", walk::sideName(s), m.bodies[leg.foot_body].name.c_str(),
                  m.frames[leg.sole_frame].name.c_str(),
                  leg.sole_derived ? " (placed on the foot's lowest face)" : "");
      for (int j = 0; j < 6; ++j)
        std::printf("    %-12s %-20s axis sign %+.0f\n", kRoleName[j], m.bodies[leg.body[j]].joint_name.c_str(),
                    leg.axis_sign[j]);
    }
    std::printf("  leg length       %.4f m  (hip-pitch axis to sole, zero posture)\n", m.leg_length_m);
    std::printf("  derived defaults COG height %.4f m, step time %.3f s, DSP %.3f s, step length %.4f m, swing height %.4f m\n",
                r.defaults.cog_height_m, r.defaults.step_time_s, r.defaults.dsp_time_s, r.defaults.step_length_m,
                r.defaults.swing_height_m);
  }
  std::printf("  profile          %s\n", m.profile.path.empty() ? "none (everything derived from the model)" : m.profile.path.c_str());
  for (const std::string& p : r.placeholders) std::printf("  limits           %s\n", p.c_str());
  for (const std::string& j : m.held_mimic_joints) std::printf("  held (mimic)     %s\n", j.c_str());
}

nlohmann::ordered_json walkJson(const walk::Model& m, const WalkReport& r) {
  nlohmann::ordered_json out;
  out["can_walk"] = r.problems.empty();
  out["problems"] = r.problems;
  nlohmann::ordered_json legs = nlohmann::ordered_json::object();
  if (m.hasLegs()) {
    for (walk::Side s : {walk::Side::Left, walk::Side::Right}) {
      const walk::Leg& leg = m.legs[walk::index(s)];
      nlohmann::ordered_json roles = nlohmann::ordered_json::object();
      for (int j = 0; j < 6; ++j)
        roles[kRoleName[j]] = {{"joint", m.bodies[leg.body[j]].joint_name}, {"axis_sign", leg.axis_sign[j]}};
      legs[walk::sideName(s)] = {{"foot_link", m.bodies[leg.foot_body].name},
                                 {"sole_frame", m.frames[leg.sole_frame].name},
                                 {"sole_derived", leg.sole_derived},
                                 {"joints", roles}};
    }
    out["leg_length_m"] = m.leg_length_m;
    out["derived_defaults"] = {{"cog_height_m", r.defaults.cog_height_m},
                               {"step_time_s", r.defaults.step_time_s},
                               {"dsp_time_s", r.defaults.dsp_time_s},
                               {"step_length_m", r.defaults.step_length_m},
                               {"swing_height_m", r.defaults.swing_height_m}};
  }
  out["legs"] = legs;
  out["profile"] = m.profile.path.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(m.profile.path);
  out["placeholder_limits"] = r.placeholders;
  out["held_mimic_joints"] = m.held_mimic_joints;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Load a URDF robot description and print its model: DOF, mass, height, COG, joints, meshes."};
  std::string path;
  bool json = false;
  app.add_option("robot", path, "a shipped robot's name (small, adult) or a URDF file (e.g. meshes/small/small.urdf)")->required();
  app.add_flag("--json", json, "print JSON instead of text");
  CLI11_PARSE(app, argc, argv);
  try {
    const walk::Model model = walk::loadRobot(path);
    const walk::RobotFacts facts = walk::computeRobotFacts(model);
    const WalkReport report = walkReport(model, facts);
    if (json) {
      nlohmann::ordered_json out = toJson(path, model, facts);
      out["walking"] = walkJson(model, report);
      std::cout << out.dump(2) << "\n";
    } else {
      printText(path, model, facts);
      printWalk(model, report);
    }
  } catch (const std::exception& e) {
    std::cerr << "walk-model: " << path << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
