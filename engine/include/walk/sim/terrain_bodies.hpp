#pragma once
// The static terrain of the Bullet world: the ground plane (a large box, more robust for feet than a
// btStaticPlaneShape), the Bullet counterpart of every walk::terrain::TerrainObject, and triangle-mesh
// objects loaded from mesh files. Objects carry the ids of the terrain; add / move / remove keep the
// Bullet bodies in sync while the simulation runs.
//
//   box, overhead -> btBoxShape (centre at (x, y, (bottom + top) / 2), turned by yaw)
//   slope         -> btConvexHullShape of the prism's 8 corners (planar top z_top(u) of terrain.hpp)
//   mesh          -> btBvhTriangleMeshShape of a mesh file (walk::loadTriangleMesh), pose + scale
//
// Each body is a static btRigidBody (mass 0) with the collision group kTerrainGroup.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <BulletDynamics/Dynamics/btRigidBody.h>

#include "walk/model/mesh.hpp"
#include "walk/model/pose.hpp"
#include "walk/terrain/terrain.hpp"

class btDiscreteDynamicsWorld;
class btTriangleIndexVertexArray;

namespace walk::sim {

// Collision filter groups of the world.
inline constexpr int kTerrainGroup = 1 << 1;  // static terrain (btBroadphaseProxy::StaticFilter)
inline constexpr int kFreeBodyGroup = 1 << 0; // dynamic objects that are not the robot
inline constexpr int kRobotGroup = 1 << 6;    // the robot's link colliders
// btCollisionObject::getUserIndex2() tags of the world's objects (getUserIndex() = slot / index).
inline constexpr int kTagRobot = 1;
inline constexpr int kTagFreeBody = 2;
inline constexpr int kTagTerrain = 3;

struct TerrainSurface {
  double friction = 0.8;      // Bullet multiplies it with the robot's friction (1.0)
  double restitution = 0.0;
  double margin_m = 1e-4;     // collision margin of terrain shapes (a slope hull and a ray test
                              // see the hull inflated by it; boxes keep their outer size)
};

// A triangle mesh placed in the world: vertex v of the file is at X_WM * (scale .* v).
struct MeshObject {
  std::string id;
  std::string mesh_path;
  Pose X_WM;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

class TerrainBodies {
 public:
  // Adds the ground plane and every object of `terrain` to `world`.
  TerrainBodies(btDiscreteDynamicsWorld& world, const terrain::Terrain& terrain, const TerrainSurface& surface);
  ~TerrainBodies();
  TerrainBodies(const TerrainBodies&) = delete;
  TerrainBodies& operator=(const TerrainBodies&) = delete;

  // Prism objects of walk::terrain (the caller keeps the Terrain itself up to date).
  void add(const terrain::TerrainObject& object);
  void update(const terrain::TerrainObject& object);  // new pose of an existing id (same shape)
  // Mesh objects. addMesh throws walk::ModelError naming the file when it does not load and
  // std::invalid_argument for an empty / duplicate id or a non-positive scale.
  void addMesh(const MeshObject& object);
  void moveMesh(std::string_view id, const Pose& X_WM);
  // Removes a prism or mesh object; throws std::invalid_argument naming an unknown id.
  void remove(std::string_view id);
  bool has(std::string_view id) const { return indexOf(id) >= 0; }

  // True for the ground and every terrain body (used to classify contacts).
  static bool isTerrain(const btCollisionObject* object) { return object->getUserIndex2() == kTagTerrain; }
  // Id of a terrain body ("ground" for the ground plane), nullptr when `object` is not terrain.
  const std::string* idOf(const btCollisionObject* object) const;
  int size() const { return static_cast<int>(entries_.size()); }

 private:
  struct Entry {
    std::string id;
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btRigidBody> body;
    // Mesh storage (only for mesh objects).
    std::unique_ptr<TriangleMesh> mesh;
    std::vector<btScalar> vertex_buffer;
    std::unique_ptr<btTriangleIndexVertexArray> mesh_interface;
  };
  int indexOf(std::string_view id) const;
  void insert(std::unique_ptr<Entry> entry, const Pose& X_W);
  std::unique_ptr<Entry> makePrism(const terrain::TerrainObject& object, Pose& X_W) const;

  btDiscreteDynamicsWorld& world_;
  TerrainSurface surface_;
  std::vector<std::unique_ptr<Entry>> entries_;  // entries_[0] is the ground plane
};

// Pose of a prism object's Bullet body: centre (x, y, (bottom + top) / 2), yaw about z.
Pose prismPose(const terrain::TerrainObject& object);

}  // namespace walk::sim
