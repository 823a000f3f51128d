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
// transforms applied and identical vertices joined. Throws ModelError naming the path when the
// file is missing, unreadable, or holds no triangles.
TriangleMesh loadTriangleMesh(const std::string& path);

}  // namespace walk
