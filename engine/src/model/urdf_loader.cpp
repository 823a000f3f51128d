#include "walk/model/urdf_loader.hpp"

#include "walk/model/data_dir.hpp"

#include <filesystem>
#include <limits>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "urdf_structure.hpp"
#include "walk/model/mesh.hpp"

namespace walk {

namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// urdfdom reports why parsing failed only through console_bridge: collect its messages while it
// parses instead of letting them reach the console.
class CapturedConsole : public console_bridge::OutputHandler {
 public:
  CapturedConsole() { console_bridge::useOutputHandler(this); }
  ~CapturedConsole() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedConsole(const CapturedConsole&) = delete;
  CapturedConsole& operator=(const CapturedConsole&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& xml) {
  static std::mutex console_mutex;   // the console_bridge handler is process-wide
  const std::lock_guard<std::mutex> lock(console_mutex);
  CapturedConsole console;
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw ModelError(std::string("urdfdom rejected the URDF: ") + e.what());
  }
  if (!model)
    throw ModelError("urdfdom rejected the URDF: " + (console.messages.empty() ? "no reason given" : console.messages));
  return model;
}

// `what` names the element the pose belongs to, for the error when it is not finite.
Pose toPose(const urdf::Pose& p, const std::string& what) {
  Pose X;
  X.R = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  X.p = {p.position.x, p.position.y, p.position.z};
  if (!X.R.allFinite() || !X.p.allFinite()) throw ModelError(what + ": <origin> is not finite");
  return X;
}

// Mass, first moment and second moment about the body origin of the links lumped into one body.
struct InertiaSum {
  double mass_kg = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();   // sum m p [kg m]
  Eigen::Matrix3d I_O = Eigen::Matrix3d::Zero();            // about the body origin, body axes

  // Parallel-axis theorem: I_O = I_com + m (|c|^2 1 - c c^T).
  static Eigen::Matrix3d shift(double m, const Eigen::Vector3d& c) {
    return m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  void add(double m, const Eigen::Vector3d& p_BCom, const Eigen::Matrix3d& I_Com_B) {
    mass_kg += m;
    first_moment += m * p_BCom;
    I_O += I_Com_B + shift(m, p_BCom);
  }
  void writeTo(Body& b) const {
    b.mass_kg = mass_kg;
    if (!(mass_kg > 0.0)) return;
    b.p_BCom = first_moment / mass_kg;
    const Eigen::Matrix3d I = I_O - shift(mass_kg, b.p_BCom);
    b.I_Com_B = 0.5 * (I + I.transpose());
  }
};

void checkLinkInertia(const std::string& link, const Eigen::Matrix3d& I) {
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  std::ostringstream moments;
  moments << ev(0) << ", " << ev(1) << ", " << ev(2);
  if (!(ev(0) > 0.0))
    throw ModelError("link " + quoted(link) + ": inertia is not positive definite (principal moments " +
                     moments.str() + " kg m^2)");
  if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-9))
    throw ModelError("link " + quoted(link) + ": principal moments " + moments.str() +
                     " kg m^2 violate the triangle inequality");
}

class Builder {
 public:
  Builder(const detail::UrdfStructure& structure, const urdf::ModelInterface& urdf, std::string base_dir)
      : structure_(structure), urdf_(urdf), base_dir_(std::move(base_dir)) {}

  Model build() {
    model_.name = structure_.robot_name;
    const urdf::LinkConstSharedPtr root = link(structure_.root_link);
    Body body;
    body.name = root->name;
    Pose X_BRoot = Pose::Identity();
    if (structure_.merged_root_joint >= 0) {
      // The massless root is merged with its welded child: the child's frame is the root body's.
      const detail::UrdfJointInfo& info = structure_.joints[structure_.merged_root_joint];
      const urdf::JointConstSharedPtr joint = urdf_.getJoint(info.name);
      if (!joint) throw ModelError("joint " + quoted(info.name) + ": missing after parsing");
      body.name = info.child;
      X_BRoot = toPose(joint->parent_to_joint_origin_transform, "joint " + quoted(info.name)).inverse();
      model_.frames.push_back({root->name, 0, X_BRoot});
    }
    model_.bodies.push_back(body);
    sums_.emplace_back();
    addLink(*root, 0, X_BRoot);
    for (size_t b = 0; b < model_.bodies.size(); ++b) sums_[b].writeTo(model_.bodies[b]);
    model_.finalize();
    return std::move(model_);
  }

 private:
  urdf::LinkConstSharedPtr link(const std::string& name) const {
    urdf::LinkConstSharedPtr l = urdf_.getLink(name);
    if (!l) throw ModelError("link " + quoted(name) + ": missing after parsing");
    return l;
  }

  // Adds the contents of URDF link `l`, whose frame is X_BL in body `b`, then its children.
  void addLink(const urdf::Link& l, int b, const Pose& X_BL) {
    if (l.inertial && l.inertial->mass > 0.0) {
      const urdf::Inertial& in = *l.inertial;
      Eigen::Matrix3d I_I;   // inertia in the <inertial> frame
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      checkLinkInertia(l.name, I_I);
      const Pose X_BI = X_BL * toPose(in.origin, "link " + quoted(l.name) + ": <inertial>");
      sums_[b].add(in.mass, X_BI.p, X_BI.R * I_I * X_BI.R.transpose());
    }
    for (const urdf::VisualSharedPtr& v : l.visual_array)
      if (v) model_.bodies[b].visuals.push_back(geometry(l.name, v->geometry, X_BL * toPose(v->origin, "link " + quoted(l.name) + ": <visual>")));
    for (const urdf::CollisionSharedPtr& c : l.collision_array)
      if (c) model_.bodies[b].collisions.push_back(geometry(l.name, c->geometry, X_BL * toPose(c->origin, "link " + quoted(l.name) + ": <collision>")));

    const auto children = structure_.child_joints.find(l.name);
    if (children == structure_.child_joints.end()) return;
    for (int j : children->second) {
      const detail::UrdfJointInfo& info = structure_.joints[j];
      const urdf::JointConstSharedPtr joint = urdf_.getJoint(info.name);
      if (!joint) throw ModelError("joint " + quoted(info.name) + ": missing after parsing");
      const urdf::LinkConstSharedPtr child = link(info.child);
      const Pose X_BJ = X_BL * toPose(joint->parent_to_joint_origin_transform, "joint " + quoted(joint->name));
      if (j == structure_.merged_root_joint) {
        addLink(*child, b, Pose::Identity());
        continue;
      }
      if (joint->mimic) {
        // Held at the mimic's offset (the leader's zero posture): welded like a fixed joint.
        const Eigen::Vector3d axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
        Pose X_BC = X_BJ;
        X_BC.R = X_BJ.R * Eigen::AngleAxisd(joint->mimic->offset, axis).toRotationMatrix();
        model_.held_mimic_joints.push_back(joint->name + " (mimics " + joint->mimic->joint_name + ")");
        model_.frames.push_back({child->name, b, X_BC});
        addLink(*child, b, X_BC);
        continue;
      }
      if (joint->type == urdf::Joint::FIXED) {
        model_.frames.push_back({child->name, b, X_BJ});
        addLink(*child, b, X_BJ);
        continue;
      }
      Body body;
      body.name = child->name;
      body.parent = b;
      body.joint_name = joint->name;
      body.X_PJ = X_BJ;
      body.axis_B = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
      if (joint->type == urdf::Joint::CONTINUOUS) {
        // Unbounded revolute: no position limits; effort and velocity from <limit> (required,
        // urdf_structure.cpp).
        const double inf = std::numeric_limits<double>::infinity();
        if (!joint->limits) throw ModelError("joint " + quoted(joint->name) + ": continuous, but no <limit effort velocity>");
        body.limits = {-inf, inf, joint->limits->effort, joint->limits->velocity};
      } else {
        if (!joint->limits) throw ModelError("joint " + quoted(joint->name) + ": missing <limit>");
        body.limits = {joint->limits->lower, joint->limits->upper, joint->limits->effort, joint->limits->velocity};
      }
      const int child_body = static_cast<int>(model_.bodies.size());
      model_.bodies.push_back(std::move(body));
      sums_.emplace_back();
      addLink(*child, child_body, Pose::Identity());
    }
  }

  Geometry geometry(const std::string& link_name, const urdf::GeometrySharedPtr& g, const Pose& X_BG) {
    // URDF primitives: a primitive mesh source in the geometry frame (walk/model/mesh.hpp).
    std::string primitive;
    if (const auto* box = dynamic_cast<const urdf::Box*>(g.get()))
      primitive = primitiveMeshSource("box", {box->dim.x, box->dim.y, box->dim.z});
    else if (const auto* cylinder = dynamic_cast<const urdf::Cylinder*>(g.get()))
      primitive = primitiveMeshSource("cylinder", {cylinder->radius, cylinder->length});
    else if (const auto* sphere = dynamic_cast<const urdf::Sphere*>(g.get()))
      primitive = primitiveMeshSource("sphere", {sphere->radius});
    if (!primitive.empty()) {
      Geometry out;
      out.mesh_path = primitive;
      out.X_BG = X_BG;
      return out;
    }
    const auto* mesh = dynamic_cast<const urdf::Mesh*>(g.get());
    if (mesh == nullptr)
      throw ModelError("link " + quoted(link_name) + ": geometry is not a <mesh>, <box>, <cylinder> or <sphere>");
    const std::string who = "link " + quoted(link_name) + ": mesh " + quoted(mesh->filename);
    std::string path;
    try {
      path = resolveMeshPath(mesh->filename, base_dir_);
    } catch (const ModelError& e) {
      throw ModelError("link " + quoted(link_name) + ": " + e.what());
    }
    if (checked_meshes_.count(path) == 0) {
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) throw ModelError(who + " not found (resolved to " + path + ")");
      try {
        loadTriangleMesh(path);
      } catch (const ModelError& e) {
        throw ModelError(who + " (resolved to " + path + ") cannot be used: " + e.what());
      }
      checked_meshes_.insert(path);
    }
    Geometry out;
    out.mesh_path = path;
    out.X_BG = X_BG;
    out.scale = {mesh->scale.x, mesh->scale.y, mesh->scale.z};
    return out;
  }

  const detail::UrdfStructure& structure_;
  const urdf::ModelInterface& urdf_;
  std::string base_dir_;
  Model model_;
  std::vector<InertiaSum> sums_;
  std::set<std::string> checked_meshes_;
};

bool isPackageFolder(const fs::path& dir, const std::string& package) {
  std::error_code ec;
  return dir.filename() == package && fs::is_regular_file(dir / "package.xml", ec);
}

}  // namespace

std::string findRosPackage(const std::string& package, const std::string& base_dir) {
  std::error_code ec;
  // ROS_PACKAGE_PATH: each entry is a package or holds packages below it (searched 3 levels deep).
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::string list = env;
    size_t begin = 0;
    while (begin <= list.size()) {
      const size_t end = std::min(list.find(':', begin), list.size());
      const fs::path entry = list.substr(begin, end - begin);
      begin = end + 1;
      if (entry.empty() || !fs::is_directory(entry, ec)) continue;
      if (isPackageFolder(entry, package)) return fs::absolute(entry).lexically_normal().string();
      fs::recursive_directory_iterator it(entry, fs::directory_options::skip_permission_denied, ec), last;
      for (; !ec && it != last; it.increment(ec)) {
        if (it.depth() >= 3) {
          it.disable_recursion_pending();
          continue;
        }
        if (it->is_directory(ec) && isPackageFolder(it->path(), package))
          return fs::absolute(it->path()).lexically_normal().string();
      }
    }
  }
  // The folders above the URDF: one of them is the package, or holds it.
  for (fs::path dir = fs::absolute(base_dir).lexically_normal(); !dir.empty(); dir = dir.parent_path()) {
    if (isPackageFolder(dir, package)) return dir.string();
    if (isPackageFolder(dir / package, package)) return (dir / package).string();
    if (dir == dir.parent_path()) break;
  }
  return {};
}

std::string resolveMeshPath(const std::string& filename, const std::string& base_dir) {
  static const std::string kPackage = "package://";
  static const std::string kFile = "file://";
  fs::path path;
  if (filename.rfind(kPackage, 0) == 0) {
    const std::string rest = filename.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    if (slash == std::string::npos || package.empty())
      throw ModelError("mesh " + quoted(filename) + ": package URL needs package://NAME/path");
    if (package == "walk") {
      path = fs::path(dataDir()) / rest.substr(slash + 1);
    } else {
      const std::string folder = findRosPackage(package, base_dir);
      if (folder.empty())
        throw ModelError("mesh " + quoted(filename) + ": unknown package " + quoted(package) +
                         " (no folder '" + package + "' with a package.xml in ROS_PACKAGE_PATH or above " + base_dir +
                         "; package://walk/ is this repository)");
      path = fs::path(folder) / rest.substr(slash + 1);
    }
  } else if (filename.rfind(kFile, 0) == 0) {
    path = filename.substr(kFile.size());
  } else {
    path = fs::path(filename);
    if (path.is_relative()) path = fs::path(base_dir) / path;
  }
  return fs::absolute(path).lexically_normal().string();
}

Model loadUrdfString(const std::string& urdf_xml, const std::string& base_dir) {
  const detail::UrdfStructure structure = detail::scanUrdf(urdf_xml);
  const urdf::ModelInterfaceSharedPtr urdf = parseWithUrdfdom(urdf_xml);
  return Builder(structure, *urdf, base_dir).build();
}

Model loadUrdf(const std::string& urdf_path) {
  std::error_code ec;
  if (!fs::is_regular_file(urdf_path, ec)) throw ModelError("file " + quoted(urdf_path) + ": not found");
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw ModelError("file " + quoted(urdf_path) + ": cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  Model model = loadUrdfString(text.str(), fs::absolute(urdf_path).parent_path().string());
  model.profile = loadRobotProfile(urdf_path);
  return model;
}

bool isUrdfPath(const std::string& robot) {
  return robot.find('/') != std::string::npos || (robot.size() > 5 && robot.compare(robot.size() - 5, 5, ".urdf") == 0);
}

std::string absoluteRobotPath(const std::string& robot, const std::string& relative_to_dir) {
  fs::path p(robot);
  if (p.is_relative() && !relative_to_dir.empty()) p = fs::path(relative_to_dir) / p;
  return fs::absolute(p).lexically_normal().string();
}

std::string resolveRobotUrdf(const std::string& robot, const std::string& relative_to_dir) {
  if (robot.empty()) throw ModelError("robot: empty name (give a shipped robot's name or a path to a URDF)");
  std::string path;
  if (isUrdfPath(robot)) {
    path = absoluteRobotPath(robot, relative_to_dir);
  } else {
    path = robotUrdfPath(robot);
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw ModelError("robot " + quoted(robot) + ": no URDF at " + path +
                     (isUrdfPath(robot) ? "" : " (a shipped robot's name, or a path to a .urdf file)"));
  return path;
}

Model loadRobot(const std::string& robot, const std::string& relative_to_dir) {
  return loadUrdf(resolveRobotUrdf(robot, relative_to_dir));
}

std::string robotUrdfPath(const std::string& robot_name) {
  return dataDir() + "/meshes/" + robot_name + "/" + robot_name + ".urdf";
}

}  // namespace walk
