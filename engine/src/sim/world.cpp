#include "walk/sim/world.hpp"

#include <cmath>
#include <stdexcept>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "walk/sim/shared_response_solver.hpp"

namespace walk::sim {

struct World::FreeBody {
  std::string id;
  std::unique_ptr<btBoxShape> shape;
  std::unique_ptr<btRigidBody> body;
};

namespace {

btTransform toTransform(const Pose& X) { return btTransform(toBulletMatrix(X.R), toBullet(X.p)); }
Pose fromTransform(const btTransform& T) {
  Pose X;
  X.R = fromBulletMatrix(T.getBasis());
  X.p = fromBullet(T.getOrigin());
  return X;
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("sim::World: " + what);
}

void validate(const WorldParams& p) {
  check(std::isfinite(p.physics_dt_s) && p.physics_dt_s > 0.0 && p.physics_dt_s <= 0.01,
        "physics_dt_s = " + std::to_string(p.physics_dt_s) + " must be in (0, 0.01]");
  check(p.gravity_W.allFinite(), "gravity_W is not finite");
  check(p.solver_iterations >= 1, "solver_iterations = " + std::to_string(p.solver_iterations) + " must be >= 1");
  check(p.terrain.friction >= 0.0 && p.robot_friction >= 0.0, "friction must be >= 0");
  check(p.terrain.restitution >= 0.0 && p.terrain.restitution <= 1.0 && p.robot_restitution >= 0.0 &&
            p.robot_restitution <= 1.0,
        "restitution must be in [0, 1]");
  check(p.contact_erp >= 0.0 && p.contact_erp <= 1.0, "contact_erp = " + std::to_string(p.contact_erp) + " must be in [0, 1]");
  check(p.joint_erp >= 0.0 && p.joint_erp <= 1.0, "joint_erp = " + std::to_string(p.joint_erp) + " must be in [0, 1]");
  check(p.cfm >= 0.0, "cfm must be >= 0");
  check(p.robot_shapes.margin_m > 0.0 && p.terrain.margin_m > 0.0, "collision margins must be > 0");
}

}  // namespace

World::World(const Model& model, const terrain::Terrain& terrain, const WorldParams& params)
    : model_(model), params_(params), terrain_(terrain) {
  validate(params_);
  // Bullet's default pools hold 4096 manifolds and 4096 collision algorithms, zeroed at
  // construction (about 3 % of a 10-step walk's CPU, all of it set-up); a robot on terrain needs
  // a few dozen. A full pool falls back to the heap (Bullet's default), so nothing else changes.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 256;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  config_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  if (params_.shared_mass_matrix_rows) {
    auto shared = std::make_unique<SharedResponseSolver>();
    shared_solver_ = shared.get();
    solver_ = std::move(shared);
  } else {
    solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  }
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get());
  world_->setGravity(toBullet(params_.gravity_W));
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = params_.solver_iterations;
  info.m_erp = params_.joint_erp;
  info.m_erp2 = params_.contact_erp;
  info.m_globalCfm = params_.cfm;
  info.m_timeStep = params_.physics_dt_s;
  // Two friction directions per contact point: a foot standing still needs both.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  // Bullet's multibody solver does not implement split impulse: with it on, position errors
  // between -m_splitImpulsePenetrationThreshold and 0 would never be corrected.
  info.m_splitImpulse = false;

  mb_ = params_.fixed_base ? buildFixedRootMultiBody(model) : buildFloatingBaseMultiBody(model);
  btMultiBody& m = *mb_.multibody;
  world_->addMultiBody(&m);
  shapes_ = buildRobotShapes(model, mb_, params_.robot_shapes);
  if (shared_solver_ != nullptr) {
    response_ = std::make_unique<MultiBodyResponse>(&m, params_.mass_matrix_method);
    shared_solver_->setResponse(response_.get());
  }

  const int n_slots = mb_.tree.size();
  for (int slot = 0; slot < n_slots; ++slot) {
    btCollisionShape* shape = shapes_.shape_of_slot[slot];
    if (shape == nullptr) continue;
    const int link = slot - 1;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(&m, link);
    collider->setCollisionShape(shape);
    collider->setFriction(params_.robot_friction);
    collider->setRestitution(params_.robot_restitution);
    collider->setActivationState(DISABLE_DEACTIVATION);
    collider->setUserIndex(slot);
    collider->setUserIndex2(kTagRobot);
    if (params_.fixed_base && link < 0) collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    world_->addCollisionObject(collider.get(), kRobotGroup, kTerrainGroup | kFreeBodyGroup);
    if (link < 0)
      m.setBaseCollider(collider.get());
    else
      m.getLink(link).m_collider = collider.get();
    colliders_.push_back(std::move(collider));
  }
  servos_.resize(model.nq());
  for (int link = 0; link < m.getNumLinks(); ++link) {
    auto servo = std::make_unique<ServoConstraint>(&m, link);
    servo->setSharedResponse(response_.get());
    world_->addMultiBodyConstraint(servo.get());
    servos_[mb_.q_index_of_link[link]] = std::move(servo);
  }
  // Limits after every servo: the solver's last sweep ends with them (joint_limit_constraint.hpp).
  if (params_.joint_limits) {
    limits_.resize(model.nq());
    for (int link = 0; link < m.getNumLinks(); ++link) {
      const btMultibodyLink& l = m.getLink(link);
      if (!std::isfinite(l.m_jointLowerLimit) || !std::isfinite(l.m_jointUpperLimit)) continue;  // continuous joint
      auto c = std::make_unique<JointLimitConstraint>(&m, link, l.m_jointLowerLimit, l.m_jointUpperLimit,
                                                      servos_[mb_.q_index_of_link[link]].get());
      c->setSharedResponse(response_.get());
      world_->addMultiBodyConstraint(c.get());
      limits_[mb_.q_index_of_link[link]] = std::move(c);
    }
  }
  terrain_bodies_ = std::make_unique<TerrainBodies>(*world_, terrain_, params_.terrain);
  slot_contacts_.resize(n_slots);
  updateColliders();
}

World::~World() {
  for (auto& c : limits_)
    if (c) world_->removeMultiBodyConstraint(c.get());
  for (auto& c : servos_) world_->removeMultiBodyConstraint(c.get());
  for (auto& fb : free_bodies_) world_->removeRigidBody(fb->body.get());
  terrain_bodies_.reset();
  for (auto& c : colliders_) world_->removeCollisionObject(c.get());
  world_->removeMultiBody(mb_.multibody.get());
}

void World::updateColliders() {
  btMultiBody& m = *mb_.multibody;
  m.forwardKinematics(scratch_q_, scratch_v_);
  m.updateCollisionObjectWorldTransforms(scratch_q_, scratch_v_);
  for (auto& c : colliders_) world_->updateSingleAabb(c.get());
}

void World::setRobotState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                          const Pose& X_WPelvis, const Eigen::Vector3d& v_WP, const Eigen::Vector3d& w_W) {
  setJointState(mb_, q, q_dot);
  btMultiBody& m = *mb_.multibody;
  setBasePose(mb_, X_WPelvis);
  if (!params_.fixed_base) {
    const Eigen::Vector3d p_WCom = X_WPelvis * model_.bodies[0].p_BCom;
    m.setBaseVel(toBullet(v_WP + w_W.cross(p_WCom - X_WPelvis.p)));
    m.setBaseOmega(toBullet(w_W));
  }
  m.clearForcesAndTorques();
  updateColliders();
}

double World::jointPosition(int q_index) const {
  return mb_.multibody->getJointPos(mb_.link_of_body.at(q_index + 1));
}
double World::jointVelocity(int q_index) const {
  return mb_.multibody->getJointVel(mb_.link_of_body.at(q_index + 1));
}
void World::jointState(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> q_dot) const {
  const btMultiBody& m = *mb_.multibody;
  for (int link = 0; link < m.getNumLinks(); ++link) {
    const int j = mb_.q_index_of_link[link];
    q[j] = m.getJointPos(link);
    q_dot[j] = m.getJointVel(link);
  }
}

Pose World::bodyPose(int body) const { return sim::bodyPose(mb_, body); }

Eigen::Vector3d World::pelvisAngularVelocity_W() const { return fromBullet(mb_.multibody->getBaseOmega()); }

Eigen::Vector3d World::pelvisPointVelocity_W(const Eigen::Vector3d& p_W) const {
  const btMultiBody& m = *mb_.multibody;
  const Eigen::Vector3d w = fromBullet(m.getBaseOmega());
  return fromBullet(m.getBaseVel()) + w.cross(p_W - fromBullet(m.getBasePos()));
}

Eigen::Vector3d World::cog_W() const {
  const btMultiBody& m = *mb_.multibody;
  Eigen::Vector3d sum = fromBullet(m.getBasePos()) * m.getBaseMass();
  double mass = m.getBaseMass();
  for (int link = 0; link < m.getNumLinks(); ++link) {
    sum += fromBullet(m.localPosToWorld(link, btVector3(0, 0, 0))) * m.getLinkMass(link);
    mass += m.getLinkMass(link);
  }
  return sum / mass;
}

void World::addJointTorque(int q_index, double tau_Nm) {
  mb_.multibody->addJointTorque(mb_.link_of_body.at(q_index + 1), tau_Nm);
}

void World::step() {
  if (response_) response_->invalidate();  // the configuration changed since the last step
  world_->stepSimulation(params_.physics_dt_s, 0, params_.physics_dt_s);
  // Bullet keeps joint torques until they are cleared: they act for one step only.
  mb_.multibody->clearForcesAndTorques();
  t_s_ += params_.physics_dt_s;
  collectContacts(*dispatcher_, params_.physics_dt_s, params_.touch_distance_m, slot_contacts_, free_contacts_);
}

const BodyContact& World::bodyContact(int body) const {
  return slot_contacts_.at(mb_.tree.slot_of_body.at(body));
}

Eigen::Vector3d World::totalRobotContactForce_W() const {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const BodyContact& c : slot_contacts_) f += c.force_W;
  return f;
}

void World::addTerrainObject(const terrain::TerrainObject& object) {
  terrain_.add(object);  // validates, throws TerrainError naming the object
  try {
    terrain_bodies_->add(object);
  } catch (...) {
    terrain_.remove(object.id);
    throw;
  }
}

void World::moveTerrainObject(std::string_view id, const Eigen::Vector3d& delta_W, double delta_yaw_rad) {
  terrain_.move(id, delta_W, delta_yaw_rad);
  terrain_bodies_->update(*terrain_.find(id));
}

void World::removeTerrainObject(std::string_view id) {
  if (terrain_.find(id) != nullptr) terrain_.remove(id);
  terrain_bodies_->remove(id);
}

void World::addMeshObject(const MeshObject& object) {
  if (terrain_.find(object.id) != nullptr)
    throw std::invalid_argument("sim::World: mesh object id '" + object.id + "' is already a terrain object");
  terrain_bodies_->addMesh(object);
}

void World::moveMeshObject(std::string_view id, const Pose& X_WM) { terrain_bodies_->moveMesh(id, X_WM); }

std::optional<double> World::rayCastHeight(double x_m, double y_m, double z_from_m, double z_to_m) const {
  const btVector3 from(x_m, y_m, z_from_m), to(x_m, y_m, z_to_m);
  btCollisionWorld::ClosestRayResultCallback hit(from, to);
  hit.m_collisionFilterGroup = kFreeBodyGroup;  // any group the terrain accepts
  hit.m_collisionFilterMask = kTerrainGroup;
  world_->rayTest(from, to, hit);
  if (!hit.hasHit()) return std::nullopt;
  return hit.m_hitPointWorld.z();
}

int World::addFreeBox(const std::string& id, const Eigen::Vector3d& size_m, double mass_kg, const Pose& X_W) {
  if (id.empty() || freeBodyIndex(id) >= 0)
    throw std::invalid_argument("sim::World: free body id '" + id + "' is empty or already used");
  if (!(size_m.array() > 0.0).all() || !size_m.allFinite())
    throw std::invalid_argument("sim::World: free body '" + id + "': size must be positive");
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg))
    throw std::invalid_argument("sim::World: free body '" + id + "': mass_kg = " + std::to_string(mass_kg) + " must be positive");
  auto fb = std::make_unique<FreeBody>();
  fb->id = id;
  fb->shape = std::make_unique<btBoxShape>(toBullet(0.5 * size_m));
  fb->shape->setMargin(params_.robot_shapes.margin_m);
  btVector3 inertia;
  fb->shape->calculateLocalInertia(mass_kg, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(mass_kg, nullptr, fb->shape.get(), inertia);
  info.m_friction = params_.robot_friction;
  info.m_restitution = params_.robot_restitution;
  info.m_startWorldTransform = toTransform(X_W);
  fb->body = std::make_unique<btRigidBody>(info);
  fb->body->setActivationState(DISABLE_DEACTIVATION);
  const int index = static_cast<int>(free_bodies_.size());
  fb->body->setUserIndex(index);
  fb->body->setUserIndex2(kTagFreeBody);
  world_->addRigidBody(fb->body.get(), kFreeBodyGroup, kTerrainGroup | kRobotGroup | kFreeBodyGroup);
  free_bodies_.push_back(std::move(fb));
  free_contacts_.resize(free_bodies_.size());
  return index;
}

int World::freeBodyIndex(std::string_view id) const {
  for (std::size_t i = 0; i < free_bodies_.size(); ++i)
    if (free_bodies_[i]->id == id) return static_cast<int>(i);
  return -1;
}

Pose World::freeBodyPose(int index) const { return fromTransform(free_bodies_.at(index)->body->getWorldTransform()); }

Eigen::Vector3d World::freeBodyVelocity_W(int index) const {
  return fromBullet(free_bodies_.at(index)->body->getLinearVelocity());
}

}  // namespace walk::sim
