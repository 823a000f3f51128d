#pragma once
// Collision shapes of the robot's links for the Bullet world, from the model's collision meshes.
//
//  - Feet (the two ankle-roll bodies that carry l_sole / r_sole): one box, the bounding box of the
//    foot's collision meshes in the sole frame, so the bottom face is the sole plane and a flat
//    foot touches flat ground with Bullet's box-box contact (up to 4 points, robust).
//  - Every other link with collision meshes: the convex hull of all its mesh vertices (Bullet's
//    btConvexHullShape, reduced to the hull's own vertices).
//  - Links without collision meshes get no shape (no collider).
// Every shape is a btConvexHullShape (with polyhedral features for face-clipping contacts) whose
// points are given in the Bullet link frame (COM, principal axes, MultiBodyModel::X_BL), so it
// goes on a btMultiBodyLinkCollider directly (no btCompoundShape: see robot_shapes.cpp).
#include <array>
#include <memory>
#include <vector>

#include <BulletCollision/CollisionShapes/btCollisionShape.h>

#include "walk/model/model.hpp"
#include "walk/sim/multibody_builder.hpp"

namespace walk::sim {

struct RobotShapeParams {
  double margin_m = 0.001;  // Bullet collision margin of every robot shape
};

struct RobotShapes {
  // Indexed by Bullet slot (0 = base, k = link k - 1); nullptr for a link without geometry.
  std::vector<btCollisionShape*> shape_of_slot;
  std::vector<bool> is_foot_slot;
  // Owners of the shapes.
  std::vector<std::unique_ptr<btCollisionShape>> storage;
  // Half extents of each foot box [m] and its centre in the sole frame, indexed by index(Side).
  std::array<Eigen::Vector3d, 2> foot_half_extents_m{};
  std::array<Eigen::Vector3d, 2> foot_center_S{};
};

// Loads every collision mesh of the model (walk::loadTriangleMesh) and builds the shapes above.
// Throws walk::ModelError naming the mesh when a file does not load, std::invalid_argument when
// the model has no legs.
RobotShapes buildRobotShapes(const Model& model, const MultiBodyModel& mb, const RobotShapeParams& params);

}  // namespace walk::sim
