#pragma once
// The simulated world (issue 5): a Bullet btMultiBodyDynamicsWorld in double precision holding
//   - the robot as a floating-base btMultiBody built from the same Model as the planner
//     (buildFloatingBaseMultiBody: same masses, inertias, joint limits), with a collider per link
//     (robot_shapes.hpp), and per joint a ServoConstraint (the motor's servo, driven by
//     SimulatedMotors) and a JointLimitConstraint (the URDF position limits);
//   - the static terrain (terrain_bodies.hpp), editable while the simulation runs;
//   - optional free dynamic boxes (test objects, things to push).
// step() advances one physics step of params().physics_dt_s. Joint torques added with
// addJointTorque() act during the next step only. The robot does not collide with itself.
// After construction nothing allocates per step (Bullet's internal arrays stop growing once the
// contact set is warm).
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "walk/model/model.hpp"
#include "walk/sim/contact_forces.hpp"
#include "walk/sim/multibody_builder.hpp"
#include "walk/sim/multibody_response.hpp"
#include "walk/sim/robot_shapes.hpp"
#include "walk/sim/joint_limit_constraint.hpp"
#include "walk/sim/servo_constraint.hpp"
#include "walk/sim/terrain_bodies.hpp"
#include "walk/terrain/terrain.hpp"

class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;
class btMultiBodyLinkCollider;
class btBoxShape;

namespace walk::sim {
class SharedResponseSolver;
}

namespace walk::sim {

struct WorldParams {
  double physics_dt_s = 0.001;                            // one physics step [s]
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -9.81);
  TerrainSurface terrain;                                 // friction 0.8, restitution 0
  double robot_friction = 1.0;                            // Bullet's friction = product of both bodies'
  double robot_restitution = 0.0;
  RobotShapeParams robot_shapes;
  int solver_iterations = 10;
  double contact_erp = 0.2;           // Baumgarte factor of contact penetration (Bullet m_erp2)
  double joint_erp = 0.2;             // ... of joint-limit violation (m_erp): fraction per step
  double cfm = 0.0;                   // constraint force mixing (m_globalCfm)
  double touch_distance_m = 0.001;    // a contact point this close counts as touching
  bool fixed_base = false;            // pelvis fixed in world (robot hung from a shaft, Fig. 7-15)
  bool joint_limits = true;           // enforce the URDF position limits
  // Build the robot's solver rows (servos, limits, contacts on fixed terrain) from one inverse
  // joint-space inertia per step (multibody_response.hpp, shared_response_solver.hpp) instead of
  // one Bullet articulated-body pass per row. Same rows up to round-off; false = Bullet's own.
  bool shared_mass_matrix_rows = true;
  MassMatrixMethod mass_matrix_method = MassMatrixMethod::CompositeRigidBody;  // how M^-1 is obtained
};

class World {
 public:
  // Throws std::invalid_argument naming the parameter for a bad WorldParams, walk::ModelError for
  // a mesh that does not load.
  World(const Model& model, const terrain::Terrain& terrain, const WorldParams& params = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const Model& model() const { return model_; }
  const WorldParams& params() const { return params_; }
  double time() const { return t_s_; }
  double dt() const { return params_.physics_dt_s; }

  // --- robot state ---------------------------------------------------------------------------
  // Places the robot: joint positions / velocities (model order, size nq), pelvis pose, pelvis
  // origin velocity v_WP and angular velocity w_W (world). Clears accumulated torques.
  void setRobotState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                     const Pose& X_WPelvis, const Eigen::Vector3d& v_WP = Eigen::Vector3d::Zero(),
                     const Eigen::Vector3d& w_W = Eigen::Vector3d::Zero());
  double jointPosition(int q_index) const;
  double jointVelocity(int q_index) const;
  void jointState(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> q_dot) const;
  Pose pelvisPose() const { return bodyPose(0); }
  Eigen::Vector3d pelvisAngularVelocity_W() const;
  // Velocity of a point fixed to the pelvis, given in world coordinates.
  Eigen::Vector3d pelvisPointVelocity_W(const Eigen::Vector3d& p_W) const;
  Pose bodyPose(int body) const;  // model body frame in world
  Eigen::Vector3d cog_W() const;  // whole-robot centre of gravity from Bullet's state

  // Adds a joint torque (model q index) for the next step.
  void addJointTorque(int q_index, double tau_Nm);
  // The implicit servo row of a joint (model q index), see servo_constraint.hpp; off until a
  // SimulatedMotors sets it.
  ServoConstraint& servo(int q_index) { return *servos_.at(q_index); }
  // The position-limit rows of a joint; nullptr when params().joint_limits is off.
  JointLimitConstraint* jointLimit(int q_index) { return limits_.empty() ? nullptr : limits_.at(q_index).get(); }

  // --- stepping -----------------------------------------------------------------------------
  void step();

  // --- contacts of the last step ------------------------------------------------------------
  const BodyContact& bodyContact(int body) const;  // contact forces on a model body
  Eigen::Vector3d totalRobotContactForce_W() const;

  // --- terrain (kept in sync with terrain()) --------------------------------------------------
  const terrain::Terrain& terrain() const { return terrain_; }
  void addTerrainObject(const terrain::TerrainObject& object);
  void moveTerrainObject(std::string_view id, const Eigen::Vector3d& delta_W, double delta_yaw_rad = 0.0);
  // Removes a prism object (of terrain()) or a mesh object.
  void removeTerrainObject(std::string_view id);
  void addMeshObject(const MeshObject& object);
  void moveMeshObject(std::string_view id, const Pose& X_WM);
  // Highest terrain surface (ground, objects, meshes) hit by a vertical ray from z_from_m down to
  // z_to_m at (x, y); std::nullopt when the ray hits nothing. Sees only terrain, not the robot.
  std::optional<double> rayCastHeight(double x_m, double y_m, double z_from_m = 10.0, double z_to_m = -10.0) const;
  // Id of the terrain body `object` ("ground", an object id), nullptr when it is not terrain.
  const std::string* terrainIdOf(const btCollisionObject* object) const { return terrain_bodies_->idOf(object); }

  // --- free bodies (dynamic boxes) ------------------------------------------------------------
  // Returns the body's index. Throws std::invalid_argument for an empty / duplicate id or a
  // non-positive size or mass.
  int addFreeBox(const std::string& id, const Eigen::Vector3d& size_m, double mass_kg, const Pose& X_W);
  int freeBodyIndex(std::string_view id) const;  // -1 when absent
  Pose freeBodyPose(int index) const;
  Eigen::Vector3d freeBodyVelocity_W(int index) const;
  const BodyContact& freeBodyContact(int index) const { return free_contacts_.at(index); }

  // --- Bullet access (tests, benchmarks, sensors) ---------------------------------------------
  MultiBodyModel& multibody() { return mb_; }
  const MultiBodyModel& multibody() const { return mb_; }
  btMultiBodyDynamicsWorld& bullet() { return *world_; }
  // The shared-response solver and the robot's per-step M^-1; null unless
  // params().shared_mass_matrix_rows.
  SharedResponseSolver* sharedResponseSolver() { return shared_solver_; }
  MultiBodyResponse* sharedResponse() { return response_.get(); }
  const RobotShapes& robotShapes() const { return shapes_; }

 private:
  struct FreeBody;
  void updateColliders();

  const Model& model_;
  WorldParams params_;
  terrain::Terrain terrain_;
  double t_s_ = 0.0;

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  SharedResponseSolver* shared_solver_ = nullptr;  // solver_ when it is one
  std::unique_ptr<MultiBodyResponse> response_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;

  MultiBodyModel mb_;
  RobotShapes shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<ServoConstraint>> servos_;  // by model q index
  std::vector<std::unique_ptr<JointLimitConstraint>> limits_;  // by model q index
  std::unique_ptr<TerrainBodies> terrain_bodies_;
  std::vector<std::unique_ptr<FreeBody>> free_bodies_;

  std::vector<BodyContact> slot_contacts_;
  std::vector<BodyContact> free_contacts_;
  // Bullet scratch for collider updates.
  btAlignedObjectArray<btQuaternion> scratch_q_;
  btAlignedObjectArray<btVector3> scratch_v_;
};

}  // namespace walk::sim
