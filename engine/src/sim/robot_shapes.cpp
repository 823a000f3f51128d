#include "walk/sim/robot_shapes.hpp"

#include <stdexcept>

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include "walk/model/mesh.hpp"

namespace walk::sim {

namespace {

// Every collision-mesh vertex of `body`, in the body frame.
std::vector<Eigen::Vector3d> collisionVertices_B(const Body& body) {
  std::vector<Eigen::Vector3d> out;
  for (const Geometry& g : body.collisions) {
    const TriangleMesh mesh = loadTriangleMesh(g.mesh_path);
    out.reserve(out.size() + mesh.vertices.size());
    for (const Eigen::Vector3d& v : mesh.vertices) out.push_back(g.X_BG * Eigen::Vector3d(v.cwiseProduct(g.scale)));
  }
  return out;
}

}  // namespace

RobotShapes buildRobotShapes(const Model& model, const MultiBodyModel& mb, const RobotShapeParams& params) {
  if (!model.hasLegs())
    throw std::invalid_argument("buildRobotShapes: model '" + model.name + "' has no legs (no l_sole / r_sole)");
  if (!(params.margin_m > 0.0)) throw std::invalid_argument("buildRobotShapes: margin_m must be > 0");
  const int n_slots = mb.tree.size();
  RobotShapes out;
  out.shape_of_slot.assign(n_slots, nullptr);
  out.is_foot_slot.assign(n_slots, false);

  for (int slot = 0; slot < n_slots; ++slot) {
    const int b = mb.tree.body[slot];
    const Body& body = model.bodies[b];
    const std::vector<Eigen::Vector3d> vertices_B = collisionVertices_B(body);
    if (vertices_B.empty()) continue;
    const Pose X_LB = mb.X_BL[b].inverse();

    int side = -1;
    for (int s = 0; s < 2; ++s)
      if (model.legs[s].foot_body == b) side = s;

    // Shapes are hulls given directly in the Bullet link frame: no btCompoundShape, whose
    // per-child AABB test drops a resting contact as soon as the gap is positive (the contact then
    // comes back one step later without warm start, and the robot chatters on the ground).
    auto hull = std::make_unique<btConvexHullShape>();
    if (side >= 0) {
      // Box = bounding box of the foot in the sole frame S: its bottom face is the sole plane.
      // (The polyhedral contact clipping works on the hull's points without its margin.)
      const Pose& X_BS = model.frames[model.legs[side].sole_frame].X_BF;
      const Pose X_SB = X_BS.inverse();
      Eigen::AlignedBox3d box_S;
      for (const Eigen::Vector3d& v : vertices_B) box_S.extend(X_SB * v);
      const Eigen::Vector3d half = 0.5 * box_S.sizes();
      const Eigen::Vector3d center_S = box_S.center();
      const Pose X_LS = X_LB * X_BS;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d sign((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
        hull->addPoint(toBullet(X_LS * Eigen::Vector3d(center_S + sign.cwiseProduct(half))), false);
      }
      out.is_foot_slot[slot] = true;
      out.foot_half_extents_m[side] = half;
      out.foot_center_S[side] = center_S;
    } else {
      for (const Eigen::Vector3d& v : vertices_B) hull->addPoint(toBullet(X_LB * v), false);
    }
    hull->recalcLocalAabb();
    hull->optimizeConvexHull();
    hull->setMargin(params.margin_m);
    // Polyhedral features: hull-hull / hull-box contacts by face clipping (several points per face).
    hull->initializePolyhedralFeatures();
    out.shape_of_slot[slot] = hull.get();
    out.storage.push_back(std::move(hull));
  }
  return out;
}

}  // namespace walk::sim
