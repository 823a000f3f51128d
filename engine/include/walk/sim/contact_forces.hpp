#pragma once
// Contact forces of the last physics step, from Bullet's contact manifolds: for each contact point
// the solver's normal and two friction impulses divided by the step (the force of the step), summed
// per robot link and per free body. Self-contacts of the robot are filtered out by the world.
#include <vector>

#include <Eigen/Core>

class btDispatcher;
class btCollisionObject;

namespace walk::sim {

struct BodyContact {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();         // total contact force on the body [N]
  Eigen::Vector3d moment_O_W = Eigen::Vector3d::Zero();      // its moment about the world origin [N m]
  Eigen::Vector3d normal_force_W = Eigen::Vector3d::Zero();  // the normal components alone [N]
  int points = 0;                                            // contact points within the touch distance
  bool touches_terrain = false;                              // a touching point with the ground / terrain
  const btCollisionObject* terrain_object = nullptr;         // one terrain body it touches

  void clear() { *this = BodyContact(); }
  // Moment of the contact forces about point c_W.
  Eigen::Vector3d momentAbout(const Eigen::Vector3d& c_W) const { return moment_O_W - c_W.cross(force_W); }
};

// Sums the forces of every manifold of `dispatcher` into robot_slots (indexed by the Bullet slot in
// getUserIndex() of a kTagRobot collider) and free_bodies (getUserIndex() of a kTagFreeBody body).
// A point counts as touching when its distance is <= touch_distance_m. No allocation.
void collectContacts(btDispatcher& dispatcher, double dt_s, double touch_distance_m,
                     std::vector<BodyContact>& robot_slots, std::vector<BodyContact>& free_bodies);

}  // namespace walk::sim
