#include "urdf_structure.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include <tinyxml.h>

#include "walk/model/model.hpp"

namespace walk::detail {

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string lineOf(const TiXmlNode& node) { return "line " + std::to_string(node.Row()); }

// A finite number, or an error naming `what`.
double parseNumber(const char* text, const std::string& what) {
  if (text == nullptr) throw ModelError(what + ": missing");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  while (end != nullptr && (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r')) ++end;
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw ModelError(what + ": '" + text + "' is not a finite number");
  return v;
}

std::vector<double> parseNumbers(const char* text, const std::string& what) {
  std::vector<double> out;
  std::istringstream in(text == nullptr ? "" : text);
  std::string token;
  while (in >> token) out.push_back(parseNumber(token.c_str(), what));
  return out;
}

std::string requiredName(const TiXmlElement& e) {
  const char* name = e.Attribute("name");
  if (name == nullptr || *name == '\0')
    throw ModelError("<" + e.ValueStr() + "> at " + lineOf(e) + ": missing attribute 'name'");
  return name;
}

double scanInertial(const TiXmlElement& link, const std::string& link_name) {
  const TiXmlElement* inertial = link.FirstChildElement("inertial");
  if (inertial == nullptr) return 0.0;
  const std::string who = "link " + quoted(link_name);
  const TiXmlElement* mass = inertial->FirstChildElement("mass");
  if (mass == nullptr) throw ModelError(who + ": <inertial> at " + lineOf(*inertial) + " lacks <mass>");
  const double m = parseNumber(mass->Attribute("value"), who + ": <mass value>");
  if (m < 0.0) throw ModelError(who + ": mass must be positive, got " + std::to_string(m) + " kg");
  const TiXmlElement* inertia = inertial->FirstChildElement("inertia");
  if (inertia == nullptr) throw ModelError(who + ": <inertial> at " + lineOf(*inertial) + " lacks <inertia>");
  for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
    parseNumber(inertia->Attribute(a), who + ": <inertia " + a + ">");
  return m;
}

void scanGeometry(const TiXmlElement& link, const std::string& link_name) {
  const std::string who = "link " + quoted(link_name);
  for (const char* tag : {"visual", "collision"}) {
    for (const TiXmlElement* g = link.FirstChildElement(tag); g != nullptr; g = g->NextSiblingElement(tag)) {
      const TiXmlElement* geometry = g->FirstChildElement("geometry");
      if (geometry == nullptr) throw ModelError(who + ": <" + tag + "> at " + lineOf(*g) + " lacks <geometry>");
      const TiXmlElement* shape = geometry->FirstChildElement();
      if (shape == nullptr) throw ModelError(who + ": <geometry> at " + lineOf(*geometry) + " is empty");
      const std::string kind = shape->ValueStr();
      const std::string at = "<" + kind + "> at " + lineOf(*shape);
      auto positive = [&](const char* attribute, std::size_t count) {
        const char* text = shape->Attribute(attribute);
        if (text == nullptr) throw ModelError(who + ": " + at + " lacks '" + attribute + "'");
        const std::vector<double> v = parseNumbers(text, who + ": " + at + " '" + attribute + "'");
        bool ok = v.size() == count;
        for (double x : v) ok = ok && x > 0.0;
        if (!ok)
          throw ModelError(who + ": " + at + " " + attribute + "='" + text + "' must be " +
                           (count == 1 ? "a positive number" : "three positive numbers") + " [m]");
      };
      if (kind == "box") {
        positive("size", 3);
        continue;
      }
      if (kind == "cylinder") {
        positive("radius", 1);
        positive("length", 1);
        continue;
      }
      if (kind == "sphere") {
        positive("radius", 1);
        continue;
      }
      if (kind != "mesh")
        throw ModelError(who + ": <" + kind + "> geometry at " + lineOf(*shape) +
                         " is not supported (<mesh>, <box>, <cylinder> or <sphere>)");
      const char* filename = shape->Attribute("filename");
      if (filename == nullptr || *filename == '\0')
        throw ModelError(who + ": <mesh> at " + lineOf(*shape) + " lacks 'filename'");
      if (const char* scale = shape->Attribute("scale")) {
        const std::vector<double> s = parseNumbers(scale, who + ": <mesh scale>");
        if (s.size() != 3 || s[0] <= 0.0 || s[1] <= 0.0 || s[2] <= 0.0)
          throw ModelError(who + ": <mesh scale='" + scale + "'> must be three positive numbers");
      }
    }
  }
}

const char* linkAttribute(const TiXmlElement& joint, const char* tag, const std::string& joint_name) {
  const TiXmlElement* e = joint.FirstChildElement(tag);
  const char* link = e == nullptr ? nullptr : e->Attribute("link");
  if (link == nullptr || *link == '\0')
    throw ModelError("joint " + quoted(joint_name) + ": lacks <" + tag + " link=\"...\">");
  return link;
}

// A revolute joint needs <limit lower upper effort velocity>; a continuous one (unbounded) needs
// <limit effort velocity> (the servo gains and the velocity check use them), its lower / upper are
// not read.
void scanRevolute(const TiXmlElement& joint, const std::string& name, bool continuous) {
  const std::string who = "joint " + quoted(name);
  const TiXmlElement* limit = joint.FirstChildElement("limit");
  if (limit == nullptr)
    throw ModelError(who + (continuous ? ": continuous, but no <limit effort=... velocity=...> (lower and upper are not "
                                         "read; effort and velocity are needed)"
                                       : ": missing <limit>"));
  for (const char* a : {"lower", "upper", "effort", "velocity"}) {
    const bool bound = std::string(a) == "lower" || std::string(a) == "upper";
    if (continuous && bound) continue;
    if (limit->Attribute(a) == nullptr) throw ModelError(who + ": <limit> lacks '" + a + "'");
    parseNumber(limit->Attribute(a), who + ": <limit " + a + ">");
  }
  if (const TiXmlElement* axis = joint.FirstChildElement("axis")) {
    const char* xyz = axis->Attribute("xyz");
    const std::vector<double> a = parseNumbers(xyz, who + ": <axis xyz>");
    if (a.size() != 3 || std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) < 1e-12)
      throw ModelError(who + ": <axis xyz='" + (xyz ? xyz : "") + "'> is not a direction");
  }
  if (const TiXmlElement* mimic = joint.FirstChildElement("mimic")) {
    const char* leader = mimic->Attribute("joint");
    if (leader == nullptr || *leader == '\0') throw ModelError(who + ": <mimic> lacks 'joint' (the leader)");
    for (const char* a : {"multiplier", "offset"})
      if (mimic->Attribute(a) != nullptr) parseNumber(mimic->Attribute(a), who + ": <mimic " + a + ">");
  }
}

// The links of the loop reached by walking up the parents from `start`.
std::string describeLoop(const std::map<std::string, int>& parent_joint, const std::vector<UrdfJointInfo>& joints,
                         const std::string& start) {
  std::vector<std::string> path;
  std::set<std::string> seen;
  std::string link = start;
  while (seen.insert(link).second) {
    path.push_back(link);
    const auto it = parent_joint.find(link);
    if (it == parent_joint.end()) return quoted(start);
    link = joints[it->second].parent;
  }
  // `link` is the first repeated one: the loop starts there.
  std::string out;
  bool in_loop = false;
  for (const std::string& l : path) {
    in_loop = in_loop || l == link;
    if (in_loop) out += quoted(l) + " <- ";
  }
  return out + quoted(link);
}

}  // namespace

UrdfStructure scanUrdf(const std::string& urdf_xml) {
  if (urdf_xml.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ModelError("not a URDF: the document is empty");
  TiXmlDocument doc;
  doc.Parse(urdf_xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error() && doc.ErrorId() == TiXmlBase::TIXML_ERROR_DOCUMENT_EMPTY)
    throw ModelError("not a URDF: no XML element found");
  if (doc.Error()) {
    const std::string where = doc.ErrorRow() > 0 ? " at line " + std::to_string(doc.ErrorRow()) + ", column " +
                                                       std::to_string(doc.ErrorCol())
                                                 : "";
    throw ModelError("not a URDF: XML error" + where + ": " + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr) throw ModelError("not a URDF: no root element");
  if (robot->ValueStr() != "robot")
    throw ModelError("not a URDF: the root element is <" + robot->ValueStr() + ">, expected <robot>");

  UrdfStructure s;
  s.robot_name = requiredName(*robot);
  std::map<std::string, int> link_index;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e != nullptr; e = e->NextSiblingElement("link")) {
    UrdfLinkInfo info;
    info.name = requiredName(*e);
    info.line = e->Row();
    if (const auto it = link_index.find(info.name); it != link_index.end())
      throw ModelError("link " + quoted(info.name) + ": defined twice (lines " +
                       std::to_string(s.links[it->second].line) + " and " + std::to_string(info.line) + ")");
    info.has_inertial = e->FirstChildElement("inertial") != nullptr;
    info.mass_kg = scanInertial(*e, info.name);
    scanGeometry(*e, info.name);
    link_index[info.name] = static_cast<int>(s.links.size());
    s.links.push_back(info);
  }
  if (s.links.empty()) throw ModelError("robot " + quoted(s.robot_name) + ": has no <link>");

  std::set<std::string> joint_names;
  std::map<std::string, int> parent_joint;   // child link -> joint index
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e != nullptr;
       e = e->NextSiblingElement("joint")) {
    UrdfJointInfo j;
    j.name = requiredName(*e);
    j.line = e->Row();
    const std::string who = "joint " + quoted(j.name);
    if (!joint_names.insert(j.name).second) throw ModelError(who + ": defined twice (line " + std::to_string(j.line) + ")");
    const char* type = e->Attribute("type");
    j.type = type == nullptr ? "" : type;
    if (j.type == "prismatic" || j.type == "floating" || j.type == "planar")
      throw ModelError(who + ": type '" + j.type + "' is not supported (only revolute, continuous and fixed)");
    if (j.type != "revolute" && j.type != "continuous" && j.type != "fixed")
      throw ModelError(who + ": unknown type '" + j.type + "' (expected revolute, continuous or fixed)");
    j.parent = linkAttribute(*e, "parent", j.name);
    j.child = linkAttribute(*e, "child", j.name);
    for (const std::string* l : {&j.parent, &j.child})
      if (link_index.count(*l) == 0)
        throw ModelError(who + ": " + (l == &j.parent ? "parent" : "child") + " link " + quoted(*l) + " is not defined");
    if (j.parent == j.child) throw ModelError(who + ": link " + quoted(j.child) + " is its own parent (a loop)");
    if (const auto it = parent_joint.find(j.child); it != parent_joint.end())
      throw ModelError("link " + quoted(j.child) + ": has two parents (joints " + quoted(s.joints[it->second].name) +
                       " and " + quoted(j.name) + ")");
    if (const TiXmlElement* mimic = e->FirstChildElement("mimic")) {
      const char* leader = mimic->Attribute("joint");
      j.mimic_leader = leader == nullptr ? "" : leader;
    }
    if (j.type == "revolute" || j.type == "continuous") {
      scanRevolute(*e, j.name, j.type == "continuous");
    }
    if ((j.type == "revolute" || j.type == "continuous") && j.mimic_leader.empty()) {
      const UrdfLinkInfo& child = s.links[link_index[j.child]];
      if (!child.has_inertial)
        throw ModelError("link " + quoted(j.child) + ": has no <inertial>, but it moves with joint " + quoted(j.name) +
                         " and so its mass must be positive");
      if (!(child.mass_kg > 0.0))
        throw ModelError("link " + quoted(j.child) + ": mass must be positive, got 0 kg (it moves with joint " +
                         quoted(j.name) + ")");
    }
    parent_joint[j.child] = static_cast<int>(s.joints.size());
    s.child_joints[j.parent].push_back(static_cast<int>(s.joints.size()));
    s.joints.push_back(j);
  }

  // One tree: exactly one link without a parent, and every link reachable from it.
  for (const UrdfLinkInfo& l : s.links) {
    if (parent_joint.count(l.name) != 0) continue;
    if (!s.root_link.empty())
      throw ModelError("link " + quoted(l.name) + ": has no parent, but " + quoted(s.root_link) +
                       " is already the root (a URDF must be one tree)");
    s.root_link = l.name;
  }
  if (s.root_link.empty())
    throw ModelError("the tree has a loop: " + describeLoop(parent_joint, s.joints, s.links.front().name));
  std::set<std::string> reached;
  std::vector<std::string> stack{s.root_link};
  while (!stack.empty()) {
    const std::string link = stack.back();
    stack.pop_back();
    if (!reached.insert(link).second) continue;
    if (const auto it = s.child_joints.find(link); it != s.child_joints.end())
      for (int j : it->second) stack.push_back(s.joints[j].child);
  }
  for (const UrdfLinkInfo& l : s.links)
    if (reached.count(l.name) == 0)
      throw ModelError("link " + quoted(l.name) + ": not reachable from the root " + quoted(s.root_link) +
                       ", the tree has a loop: " + describeLoop(parent_joint, s.joints, l.name));
  for (const UrdfJointInfo& j : s.joints)
    if (!j.mimic_leader.empty() && !joint_names.count(j.mimic_leader))
      throw ModelError("joint " + quoted(j.name) + ": <mimic joint=" + quoted(j.mimic_leader) + "> names no joint");
  if (!(s.links[link_index[s.root_link]].mass_kg > 0.0)) {
    // A massless root (ROS's base_link) is merged with its child when one fixed joint welds them.
    const auto it = s.child_joints.find(s.root_link);
    const bool mergeable = it != s.child_joints.end() && it->second.size() == 1 && s.joints[it->second[0]].type == "fixed";
    if (!mergeable)
      throw ModelError("link " + quoted(s.root_link) +
                       ": mass must be positive (the root link needs an <inertial> with a mass, or exactly one child "
                       "welded to it by a fixed joint to be merged with)");
    s.merged_root_joint = it->second[0];
  }
  return s;
}

}  // namespace walk::detail
