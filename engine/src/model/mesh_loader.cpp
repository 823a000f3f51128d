#include "walk/model/mesh.hpp"

#include <filesystem>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "walk/model/model.hpp"

namespace walk {

namespace {

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent_transform, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent_transform * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;   // points and lines carry no surface
      for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + static_cast<int>(face.mIndices[k]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], transform, out);
}

}  // namespace

TriangleMesh loadTriangleMesh(const std::string& path) {
  if (isPrimitiveMeshSource(path)) return primitiveTriangleMesh(path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ModelError("mesh '" + path + "': file not found");
  Assimp::Importer importer;
  // URDF meshes are in their link's frame, z up: keep COLLADA coordinates as written (assimp would
  // otherwise turn a Z_UP file into its own y-up convention).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw ModelError("mesh '" + path + "': cannot be loaded: " + importer.GetErrorString());
  TriangleMesh out;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), out);
  if (out.indices.empty()) throw ModelError("mesh '" + path + "': holds no triangles");
  for (const Eigen::Vector3d& v : out.vertices) {
    if (!v.allFinite()) throw ModelError("mesh '" + path + "': has a non-finite vertex");
    out.bounds.extend(v);
  }
  return out;
}

}  // namespace walk
