#pragma once
// URDF (+ meshes) -> walk::Model.
//
//  - Revolute joints become bodies, in depth-first preorder; the children of a link are visited
//    in the order their joints appear in the file.
//  - Fixed joints: a massless child link (sole, hand, IMU frame) becomes a walk::Frame on the body
//    it is welded to; a massive fixed child is lumped into that body (mass, COM, inertia by the
//    parallel-axis theorem with rotated axes; its meshes move along) and is also kept as a Frame.
//  - Mesh file names: package://walk/... is the data folder (walk::dataDir(), data_dir.hpp), file:// and
//    absolute paths are used as they are, anything else is relative to the URDF's folder. Every
//    mesh must exist and load (assimp).
//  - Only revolute and fixed joints; every revolute joint needs <limit lower upper effort velocity>;
//    every moving link needs a positive mass; geometry must be <mesh>.
// Every error is a ModelError whose message names the element (link, joint, mesh, line of XML).
#include <string>

#include "walk/model/model.hpp"

namespace walk {

// Loads and finalizes the model of a URDF file.
Model loadUrdf(const std::string& urdf_path);

// The same from URDF text; relative mesh names resolve against base_dir.
Model loadUrdfString(const std::string& urdf_xml, const std::string& base_dir);

// Absolute path of a mesh file name as written in a URDF (see above); no existence check.
std::string resolveMeshPath(const std::string& filename, const std::string& base_dir);

// walk::dataDir() + "/meshes/<name>/<name>.urdf": the robots shipped with the project ("small", "adult").
std::string robotUrdfPath(const std::string& robot_name);

}  // namespace walk
