#include "walk/sim/contact_forces.hpp"

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include "walk/sim/multibody_builder.hpp"
#include "walk/sim/terrain_bodies.hpp"

namespace walk::sim {

namespace {

BodyContact* contactOf(const btCollisionObject* object, std::vector<BodyContact>& robot_slots,
                       std::vector<BodyContact>& free_bodies) {
  const int tag = object->getUserIndex2();
  const int i = object->getUserIndex();
  if (tag == kTagRobot && i >= 0 && i < static_cast<int>(robot_slots.size())) return &robot_slots[i];
  if (tag == kTagFreeBody && i >= 0 && i < static_cast<int>(free_bodies.size())) return &free_bodies[i];
  return nullptr;
}

void add(BodyContact& c, const Eigen::Vector3d& p_W, const Eigen::Vector3d& f_W, const Eigen::Vector3d& fn_W,
         bool touching, const btCollisionObject* other) {
  c.force_W += f_W;
  c.moment_O_W += p_W.cross(f_W);
  c.normal_force_W += fn_W;
  if (touching) {
    ++c.points;
    if (other->getUserIndex2() == kTagTerrain) {
      c.touches_terrain = true;
      c.terrain_object = other;
    }
  }
}

}  // namespace

void collectContacts(btDispatcher& dispatcher, double dt_s, double touch_distance_m,
                     std::vector<BodyContact>& robot_slots, std::vector<BodyContact>& free_bodies) {
  for (BodyContact& c : robot_slots) c.clear();
  for (BodyContact& c : free_bodies) c.clear();
  const double inv_dt = 1.0 / dt_s;
  const int n = dispatcher.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    BodyContact* ca = contactOf(a, robot_slots, free_bodies);
    BodyContact* cb = contactOf(b, robot_slots, free_bodies);
    if (ca == nullptr && cb == nullptr) continue;
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& pt = manifold->getContactPoint(k);
      // Impulses act on body A along +normal (m_normalWorldOnB points from B to A) and along the
      // friction directions; body B gets the opposite.
      const Eigen::Vector3d fn_A = fromBullet(pt.m_normalWorldOnB) * (pt.m_appliedImpulse * inv_dt);
      const Eigen::Vector3d f_A = fn_A + fromBullet(pt.m_lateralFrictionDir1) * (pt.m_appliedImpulseLateral1 * inv_dt) +
                                  fromBullet(pt.m_lateralFrictionDir2) * (pt.m_appliedImpulseLateral2 * inv_dt);
      const bool touching = pt.getDistance() <= touch_distance_m;
      if (ca != nullptr) add(*ca, fromBullet(pt.getPositionWorldOnA()), f_A, fn_A, touching, b);
      if (cb != nullptr) add(*cb, fromBullet(pt.getPositionWorldOnB()), -f_A, -fn_A, touching, a);
    }
  }
}

}  // namespace walk::sim
