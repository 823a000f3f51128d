#pragma once
// Variants of the shipped small robot, built from its URDF text (meshes/small/small.urdf) for the
// tests that show a robot is data: the legs found from the tree, any axis sense, any joint names.
//  - mirrored: the right leg's pitch axes turned to -y (limits negated and swapped), so the same
//    motion has the opposite joint angles there;
//  - renamed: every joint renamed (upper case, no role words), so the legs must come from the tree;
//  - continuous: neck_yaw and l_elbow_yaw continuous joints (unbounded revolute) with their effort
//    and velocity kept (or neck_yaw without <limit>);
//  - primitives: the feet's collision meshes replaced by <box>es of their bounds, the thighs and
//    shanks by <cylinder>s, the head by a <sphere> (URDF primitives instead of meshes).
// The third-party robots are read from <repo root>/../shared/robots (sharedRobotsDir()).
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "walk/model/data_dir.hpp"
#include "walk/model/mesh.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::test {

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string sharedRobotsDir() { return std::string(WALK_SOURCE_DIR) + "/../shared/robots"; }

// The <joint name="joint"> ... </joint> element of `urdf`, changed by `edit`.
template <class Edit>
std::string editJoint(std::string urdf, const std::string& joint, Edit edit) {
  const std::string open = "<joint name=\"" + joint + "\"";
  const std::size_t a = urdf.find(open);
  if (a == std::string::npos) throw std::runtime_error("editJoint: no joint " + joint);
  const std::size_t b = urdf.find("</joint>", a);
  std::string element = urdf.substr(a, b - a);
  element = edit(element);
  return urdf.replace(a, b - a, element);
}

// Axis "0 1 0" -> "0 -1 0", limits [lo, hi] -> [-hi, -lo].
inline std::string mirrorPitch(const std::string& element) {
  std::string e = std::regex_replace(element, std::regex("<axis xyz=\"0 1 0\"/>"), "<axis xyz=\"0 -1 0\"/>");
  std::smatch lo, hi;
  const std::regex lower("lower=\"([-0-9.eE+]+)\""), upper("upper=\"([-0-9.eE+]+)\"");
  if (!std::regex_search(e, lo, lower) || !std::regex_search(e, hi, upper)) throw std::runtime_error("mirrorPitch: no limits");
  const double l = std::stod(lo[1].str()), h = std::stod(hi[1].str());
  std::ostringstream nl, nu;
  nl.precision(17);
  nu.precision(17);
  nl << "lower=\"" << -h << "\"";
  nu << "upper=\"" << -l << "\"";
  e = std::regex_replace(e, lower, nl.str());
  e = std::regex_replace(e, upper, nu.str());
  return e;
}

inline std::string smallUrdfText() { return readText(robotUrdfPath("small")); }

inline std::string mirroredSmallUrdf() {
  std::string u = smallUrdfText();
  if (u.find("<axis xyz=\"0 1 0\"/>") == std::string::npos) throw std::runtime_error("small.urdf: axis format changed");
  for (const char* j : {"r_hip_pitch", "r_knee_pitch", "r_ankle_pitch"}) u = editJoint(u, j, mirrorPitch);
  return u;
}

// Every joint name n (revolute and fixed) becomes "J<k>_<N>" with role words removed:
// l_hip_yaw -> J0_L_A, ... (k counts the joints in file order).
inline std::string renamedSmallUrdf() {
  std::string u = smallUrdfText();
  const std::regex joint_name("<joint name=\"([a-z_]+)\"");
  std::smatch m;
  std::string out;
  int k = 0;
  std::string rest = u;
  while (std::regex_search(rest, m, joint_name)) {
    std::string side = m[1].str().substr(0, 2) == "l_" ? "L" : m[1].str().substr(0, 2) == "r_" ? "R" : "C";
    out += m.prefix().str() + "<joint name=\"J" + std::to_string(k++) + "_" + side + "\"";
    rest = m.suffix().str();
  }
  return out + rest;
}

// A joint made continuous: type="continuous", and its <limit> removed or, with keep_limit, only
// its effort and velocity kept.
inline std::string makeContinuous(const std::string& element, bool keep_limit) {
  std::string e = std::regex_replace(element, std::regex("type=\"revolute\""), "type=\"continuous\"");
  if (keep_limit) return std::regex_replace(e, std::regex(" lower=\"[^\"]*\" upper=\"[^\"]*\""), "");
  return std::regex_replace(e, std::regex("<limit[^>]*/>"), "");
}

// neck_yaw and l_elbow_yaw continuous; neck_yaw's <limit> kept (effort, velocity) or removed.
inline std::string continuousSmallUrdf(bool neck_limit_kept = true) {
  std::string u = smallUrdfText();
  u = editJoint(u, "neck_yaw", [&](const std::string& e) { return makeContinuous(e, neck_limit_kept); });
  u = editJoint(u, "l_elbow_yaw", [](const std::string& e) { return makeContinuous(e, true); });
  return u;
}

inline std::string xyzText(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g", v.x(), v.y(), v.z());
  return buf;
}

// Link `link`'s <collision> (its mesh meshes/small/<link>.stl) replaced by a primitive over the
// mesh's bounds: "box", "cylinder" (about z, radius the larger half width) or "sphere" (radius
// the largest half size), centred where the bounds are.
inline std::string primitiveCollision(std::string u, const std::string& link, const std::string& kind) {
  const TriangleMesh mesh = loadTriangleMesh(dataDir() + "/meshes/small/" + link + ".stl");
  const Eigen::Vector3d size = mesh.bounds.sizes();
  std::string g;
  if (kind == "box") g = "<box size=\"" + xyzText(size) + "\"/>";
  if (kind == "cylinder")
    g = "<cylinder radius=\"" + std::to_string(0.5 * std::max(size.x(), size.y())) + "\" length=\"" +
        std::to_string(size.z()) + "\"/>";
  if (kind == "sphere") g = "<sphere radius=\"" + std::to_string(0.5 * size.maxCoeff()) + "\"/>";
  const std::size_t l = u.find("<link name=\"" + link + "\">");
  const std::size_t a = u.find("<collision>", l);
  if (l == std::string::npos || a == std::string::npos) throw std::runtime_error("primitiveCollision: no collision in " + link);
  const std::size_t b = u.find("</collision>", a) + std::string("</collision>").size();
  return u.replace(a, b - a, "<collision><origin xyz=\"" + xyzText(mesh.bounds.center()) + "\" rpy=\"0 0 0\"/><geometry>" + g +
                                 "</geometry></collision>");
}

inline std::string primitivesSmallUrdf() {
  std::string u = smallUrdfText();
  for (const char* side : {"l", "r"}) {
    u = primitiveCollision(u, std::string(side) + "_foot", "box");
    u = primitiveCollision(u, std::string(side) + "_shank", "cylinder");
    u = primitiveCollision(u, std::string(side) + "_thigh", "cylinder");
  }
  return primitiveCollision(u, "head", "sphere");
}

// Writes `urdf` as <dir>/<stem>.urdf with the shipped small robot's profile beside it (a robot is
// its URDF plus its profile); returns the URDF path.
inline std::string writeRobot(const std::filesystem::path& dir, const std::string& stem, const std::string& urdf,
                              bool with_small_profile = true) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (stem + ".urdf");
  std::ofstream(path, std::ios::binary) << urdf;
  if (with_small_profile)
    std::ofstream(dir / (stem + ".profile.yaml"), std::ios::binary)
        << readText(robotProfilePath(robotUrdfPath("small")));
  return path.string();
}

}  // namespace walk::test
