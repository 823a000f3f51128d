#pragma once
// URDF (+ meshes) -> walk::Model.
//
//  - Revolute joints become bodies, in depth-first preorder; the children of a link are visited
//    in the order their joints appear in the file.
//  - Fixed joints: a massless child link (sole, hand, IMU frame) becomes a walk::Frame on the body
//    it is welded to; a massive fixed child is lumped into that body (mass, COM, inertia by the
//    parallel-axis theorem with rotated axes; its meshes move along) and is also kept as a Frame.
//  - Mesh file names: package://walk/... is the data folder (walk::dataDir(), data_dir.hpp); package://NAME/...
//    is the folder NAME holding a package.xml, found as ROS does: in ROS_PACKAGE_PATH (each entry
//    or below it), else among the folders above the URDF (one of them, or a child of one); file://
//    and absolute paths are used as they are, anything else is relative to the URDF's folder.
//    Every mesh must exist and load (assimp: STL, OBJ, DAE, ...).
//  - Only revolute and fixed joints; every revolute joint needs <limit lower upper effort velocity>;
//    every moving link needs a positive mass; geometry must be <mesh>.
//  - <mimic> joints are held at their offset (the leader's zero posture) and welded like fixed
//    joints: they are not degrees of freedom (Model::held_mimic_joints lists them).
//  - A root link without mass (ROS's base_link) is merged with its one child welded by a fixed
//    joint: the child becomes the root body and the root link a Frame on it.
// Every error is a ModelError whose message names the element (link, joint, mesh, line of XML).
#include <string>

#include "walk/model/model.hpp"

namespace walk {

// Loads and finalizes the model of a URDF file.
Model loadUrdf(const std::string& urdf_path);

// The same from URDF text; relative mesh names resolve against base_dir.
Model loadUrdfString(const std::string& urdf_xml, const std::string& base_dir);

// Folder of ROS package `package` as seen from a URDF in base_dir (see above); empty when absent.
std::string findRosPackage(const std::string& package, const std::string& base_dir);

// Absolute path of a mesh file name as written in a URDF (see above); no existence check.
std::string resolveMeshPath(const std::string& filename, const std::string& base_dir);

// A robot given as a shipped robot's name ("small") or as a path to a URDF (contains '/' or ends in
// ".urdf"; a relative path is relative to relative_to_dir, else to the working directory): the
// URDF's absolute path. Throws ModelError naming the robot when the file does not exist.
bool isUrdfPath(const std::string& robot);
std::string absoluteRobotPath(const std::string& robot, const std::string& relative_to_dir);
std::string resolveRobotUrdf(const std::string& robot, const std::string& relative_to_dir = "");
// loadUrdf(resolveRobotUrdf(robot, relative_to_dir)), with its profile.
Model loadRobot(const std::string& robot, const std::string& relative_to_dir = "");

// walk::dataDir() + "/meshes/<name>/<name>.urdf": the robots shipped with the project ("small", "adult").
std::string robotUrdfPath(const std::string& robot_name);

}  // namespace walk
