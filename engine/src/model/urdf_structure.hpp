#pragma once
// Private to the model area: the checked structure of a URDF document, read straight from the XML
// (TinyXML, the parser urdfdom itself uses) before urdfdom sees it. It gives every error the name
// of its element and line, and the file order of the joints (urdfdom keeps joints in a name-sorted
// map, so the order the author wrote is only in the XML).
#include <map>
#include <string>
#include <vector>

namespace walk::detail {

struct UrdfLinkInfo {
  std::string name;
  int line = 0;
  bool has_inertial = false;
  double mass_kg = 0.0;        // 0 when the link has no <inertial>
};

struct UrdfJointInfo {
  std::string name;
  std::string type;            // "revolute" or "fixed"
  std::string parent, child;   // link names
  std::string mimic_leader;    // the <mimic joint=...> leader, empty for a free joint
  int line = 0;
};

struct UrdfStructure {
  std::string robot_name;
  std::string root_link;
  std::vector<UrdfLinkInfo> links;                         // file order
  std::vector<UrdfJointInfo> joints;                       // file order
  std::map<std::string, std::vector<int>> child_joints;    // link -> its child joints, file order
  int merged_root_joint = -1;   // a massless root's one fixed child joint (the child becomes the root body)
};

// Checks the document (XML well-formed, <robot>, names, joint types, <limit>, links referenced,
// masses, <mesh> geometry, one tree without loops) and returns its structure.
// Throws ModelError naming the element.
UrdfStructure scanUrdf(const std::string& urdf_xml);

}  // namespace walk::detail
