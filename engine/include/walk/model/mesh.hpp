#pragma once
// Triangle meshes of link geometry (visual / collision), loaded with assimp. The plain
// vertex + index form is what a collision library (Bullet) takes.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace walk {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;      // in the mesh file's frame [m]
  std::vector<int> indices;                   // three vertex indices per triangle
  Eigen::AlignedBox3d bounds;                 // axis-aligned bounding box of the vertices

  int triangleCount() const { return static_cast<int>(indices.size() / 3); }
};

// Loads every triangle of a mesh file (STL, OBJ, ... whatever assimp reads), with the file's node
// transforms applied and identical vertices joined, or tessellates a primitive mesh source (below).
// Throws ModelError naming the path when the file is missing, unreadable, or holds no triangles.
TriangleMesh loadTriangleMesh(const std::string& path);

// URDF primitives (<box size>, <cylinder radius length>, <sphere radius>) are geometry whose
// mesh_path is a primitive mesh source, "primitive:box X Y Z", "primitive:cylinder R L" or
// "primitive:sphere R" [m], in the URDF's geometry frame, so that every user of link geometry (the
// sole detection, the foot rectangle, the robot facts, the Bullet collision shapes) takes them as
// it takes a mesh. Tessellation: the box's 8 corners (12 triangles, exact); the cylinder about z
// with kCylinderSides sides and flat caps (exact at z = +-L/2); the sphere kSphereRings x
// kSphereSegments with its poles on +-z (the lowest point exact).
inline constexpr int kCylinderSides = 32;
inline constexpr int kSphereRings = 16, kSphereSegments = 32;
std::string primitiveMeshSource(const std::string& kind, const std::vector<double>& size_m);
bool isPrimitiveMeshSource(const std::string& path);
TriangleMesh primitiveTriangleMesh(const std::string& source);

}  // namespace walk
