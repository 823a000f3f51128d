#include "walk/sim/terrain_bodies.hpp"

#include <cmath>
#include <stdexcept>

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <BulletDynamics/Dynamics/btDiscreteDynamicsWorld.h>

#include "walk/sim/multibody_builder.hpp"

namespace walk::sim {

namespace {

constexpr double kGroundHalfSize_m = 100.0;
constexpr double kGroundHalfThickness_m = 0.5;

btTransform toTransform(const Pose& X) { return btTransform(toBulletMatrix(X.R), toBullet(X.p)); }

}  // namespace

Pose prismPose(const terrain::TerrainObject& object) {
  Pose X;
  X.R = Eigen::AngleAxisd(object.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.p = Eigen::Vector3d(object.center_xy_m.x(), object.center_xy_m.y(), 0.5 * (object.bottom_z_m + object.top_z_m));
  return X;
}

TerrainBodies::TerrainBodies(btDiscreteDynamicsWorld& world, const terrain::Terrain& terrain,
                             const TerrainSurface& surface)
    : world_(world), surface_(surface) {
  auto ground = std::make_unique<Entry>();
  ground->id = "ground";
  auto box = std::make_unique<btBoxShape>(btVector3(kGroundHalfSize_m, kGroundHalfSize_m, kGroundHalfThickness_m));
  box->setMargin(surface_.margin_m);
  box->initializePolyhedralFeatures();  // face clipping against the robot's hulls
  ground->shape = std::move(box);
  Pose X_W;
  X_W.p = Eigen::Vector3d(0.0, 0.0, terrain.groundPlaneZ() - kGroundHalfThickness_m);
  insert(std::move(ground), X_W);
  for (const terrain::TerrainObject& object : terrain.objects()) add(object);
}

TerrainBodies::~TerrainBodies() {
  for (auto& e : entries_) world_.removeRigidBody(e->body.get());
}

int TerrainBodies::indexOf(std::string_view id) const {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i]->id == id) return static_cast<int>(i);
  return -1;
}

void TerrainBodies::insert(std::unique_ptr<Entry> entry, const Pose& X_W) {
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, entry->shape.get(), btVector3(0, 0, 0));
  info.m_friction = surface_.friction;
  info.m_restitution = surface_.restitution;
  info.m_startWorldTransform = toTransform(X_W);
  entry->body = std::make_unique<btRigidBody>(info);
  entry->body->setUserPointer(entry.get());
  entry->body->setUserIndex2(kTagTerrain);
  world_.addRigidBody(entry->body.get(), kTerrainGroup, kRobotGroup | kFreeBodyGroup);
  entries_.push_back(std::move(entry));
}

std::unique_ptr<TerrainBodies::Entry> TerrainBodies::makePrism(const terrain::TerrainObject& object, Pose& X_W) const {
  auto entry = std::make_unique<Entry>();
  entry->id = object.id;
  X_W = prismPose(object);
  const double hx = object.half_size_m.x(), hy = object.half_size_m.y();
  const double zc = X_W.p.z();
  if (object.type == terrain::ObjectType::slope) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (double u : {-hx, hx})
      for (double v : {-hy, hy}) {
        hull->addPoint(btVector3(u, v, object.bottom_z_m - zc), false);
        hull->addPoint(btVector3(u, v, object.top_z_m + object.top_slope * u - zc), false);
      }
    hull->recalcLocalAabb();
    hull->setMargin(surface_.margin_m);
    hull->initializePolyhedralFeatures();
    entry->shape = std::move(hull);
  } else {
    auto box = std::make_unique<btBoxShape>(btVector3(hx, hy, 0.5 * (object.top_z_m - object.bottom_z_m)));
    box->setMargin(surface_.margin_m);
    box->initializePolyhedralFeatures();
    entry->shape = std::move(box);
  }
  return entry;
}

void TerrainBodies::add(const terrain::TerrainObject& object) {
  if (object.id.empty() || object.id == "ground" || indexOf(object.id) >= 0)
    throw std::invalid_argument("TerrainBodies: terrain object id '" + object.id + "' is empty, reserved or already used");
  Pose X_W;
  std::unique_ptr<Entry> entry = makePrism(object, X_W);
  insert(std::move(entry), X_W);
}

void TerrainBodies::update(const terrain::TerrainObject& object) {
  const int i = indexOf(object.id);
  if (i <= 0) throw std::invalid_argument("TerrainBodies: no terrain object with id '" + object.id + "'");
  // The shape of a prism is defined in its own frame: a move changes only the pose.
  btRigidBody& body = *entries_[i]->body;
  body.setWorldTransform(toTransform(prismPose(object)));
  world_.updateSingleAabb(&body);
}

void TerrainBodies::addMesh(const MeshObject& object) {
  if (object.id.empty() || object.id == "ground" || indexOf(object.id) >= 0)
    throw std::invalid_argument("TerrainBodies: mesh object id '" + object.id + "' is empty, reserved or already used");
  if (!(object.scale.array() > 0.0).all() || !object.scale.allFinite())
    throw std::invalid_argument("TerrainBodies: mesh object '" + object.id + "': scale must be positive");
  auto entry = std::make_unique<Entry>();
  entry->id = object.id;
  entry->mesh = std::make_unique<TriangleMesh>(loadTriangleMesh(object.mesh_path));
  const TriangleMesh& mesh = *entry->mesh;
  entry->vertex_buffer.resize(3 * mesh.vertices.size());
  for (std::size_t k = 0; k < mesh.vertices.size(); ++k)
    for (int c = 0; c < 3; ++c) entry->vertex_buffer[3 * k + c] = mesh.vertices[k][c] * object.scale[c];
  entry->mesh_interface = std::make_unique<btTriangleIndexVertexArray>(
      mesh.triangleCount(), const_cast<int*>(mesh.indices.data()), 3 * static_cast<int>(sizeof(int)),
      static_cast<int>(mesh.vertices.size()), entry->vertex_buffer.data(), 3 * static_cast<int>(sizeof(btScalar)));
  auto shape = std::make_unique<btBvhTriangleMeshShape>(entry->mesh_interface.get(), /*useQuantizedAabbCompression=*/true);
  shape->setMargin(surface_.margin_m);
  entry->shape = std::move(shape);
  insert(std::move(entry), object.X_WM);
}

void TerrainBodies::moveMesh(std::string_view id, const Pose& X_WM) {
  const int i = indexOf(id);
  if (i <= 0 || !entries_[i]->mesh)
    throw std::invalid_argument("TerrainBodies: no mesh object with id '" + std::string(id) + "'");
  btRigidBody& body = *entries_[i]->body;
  body.setWorldTransform(toTransform(X_WM));
  world_.updateSingleAabb(&body);
}

void TerrainBodies::remove(std::string_view id) {
  const int i = indexOf(id);
  if (i <= 0) throw std::invalid_argument("TerrainBodies: no terrain object with id '" + std::string(id) + "'");
  // Removing the body also removes its overlapping pairs and their contact manifolds.
  world_.removeRigidBody(entries_[i]->body.get());
  entries_.erase(entries_.begin() + i);
}

const std::string* TerrainBodies::idOf(const btCollisionObject* object) const {
  if (object == nullptr || !object->isStaticObject()) return nullptr;
  const void* user = object->getUserPointer();
  for (const auto& e : entries_)
    if (e.get() == user && e->body.get() == object) return &e->id;
  return nullptr;
}

}  // namespace walk::sim
