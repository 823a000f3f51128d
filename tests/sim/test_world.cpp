// The Bullet world: the robot is the planner's model (mass, poses), its feet are boxes whose
// bottom is the sole plane, and bad parameters are rejected by name.
#include <gtest/gtest.h>

#include "sim_test_helpers.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk::sim {
namespace {

double bulletMass(const btMultiBody& m) {
  double M = m.getBaseMass();
  for (int i = 0; i < m.getNumLinks(); ++i) M += m.getLinkMass(i);
  return M;
}

TEST(World, RobotIsThePlannersModel) {
  for (const std::string name : {"small", "adult"}) {
    const Model& model = test::robot(name);
    World world(model, terrain::Terrain());
    EXPECT_NEAR(bulletMass(*world.multibody().multibody), model.total_mass_kg, 1e-12) << name;
    EXPECT_EQ(world.multibody().multibody->getNumDofs(), model.nq());
    const Eigen::VectorXd q = crouchedPosture(model);
    Eigen::VectorXd q_dot = Eigen::VectorXd::LinSpaced(model.nq(), -0.5, 0.5);
    const StandingPlacement place = standingPlacement(model, q, Eigen::Vector2d(0.3, -0.2), 0.05);
    world.setRobotState(q, q_dot, place.X_WPelvis);
    Eigen::VectorXd q_back(model.nq()), q_dot_back(model.nq());
    world.jointState(q_back, q_dot_back);
    EXPECT_LT((q_back - q).norm(), 1e-12);
    EXPECT_LT((q_dot_back - q_dot).norm(), 1e-12);
    KinematicsData kin(model);
    forwardKinematics(model, q, place.X_WPelvis, kin);
    for (int b = 0; b < static_cast<int>(model.bodies.size()); ++b)
      EXPECT_LT((world.bodyPose(b).p - kin.X_WB[b].p).norm(), 1e-12) << name << " " << model.bodies[b].name;
    EXPECT_LT((world.cog_W() - kin.p_WCog).norm(), 1e-12) << name;
    // Both soles on the support height, centred at the requested point.
    for (int s = 0; s < 2; ++s) EXPECT_NEAR(place.X_WSole[s].p.z(), 0.05, 1e-12);
    EXPECT_LT(((0.5 * (place.X_WSole[0].p + place.X_WSole[1].p)).head<2>() - Eigen::Vector2d(0.3, -0.2)).norm(), 1e-12);
  }
}

TEST(World, FootBoxesSitOnTheSolePlane) {
  const Model& model = test::robot("small");
  World world(model, terrain::Terrain());
  const RobotShapes& shapes = world.robotShapes();
  for (int s = 0; s < 2; ++s) {
    // Bottom face of the box = sole plane; the sole frame lies inside the footprint.
    EXPECT_NEAR(shapes.foot_center_S[s].z() - shapes.foot_half_extents_m[s].z(), 0.0, 1e-9);
    EXPECT_LT(std::abs(shapes.foot_center_S[s].x()), shapes.foot_half_extents_m[s].x());
    // docs/ROBOTS.md: the small robot's foot is 0.100 x 0.060 m.
    EXPECT_NEAR(2.0 * shapes.foot_half_extents_m[s].x(), 0.100, 1e-6);
    EXPECT_NEAR(2.0 * shapes.foot_half_extents_m[s].y(), 0.060, 1e-6);
    EXPECT_TRUE(shapes.is_foot_slot[world.multibody().tree.slot_of_body[model.legs[s].foot_body]]);
  }
  int with_shape = 0;
  for (btCollisionShape* shape : shapes.shape_of_slot) with_shape += shape != nullptr;
  EXPECT_EQ(with_shape, static_cast<int>(model.bodies.size()));  // every link has a mesh
}

TEST(World, RejectsBadParametersByName) {
  const Model& model = test::robot("small");
  auto message = [&](const WorldParams& p) {
    try {
      World w(model, terrain::Terrain(), p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  WorldParams p;
  p.physics_dt_s = -1.0;
  EXPECT_NE(message(p).find("physics_dt_s"), std::string::npos);
  p = WorldParams();
  p.solver_iterations = 0;
  EXPECT_NE(message(p).find("solver_iterations"), std::string::npos);
  p = WorldParams();
  p.contact_erp = 2.0;
  EXPECT_NE(message(p).find("contact_erp"), std::string::npos);
}

TEST(World, FixedBaseHangsTheRobot) {
  const Model& model = test::robot("small");
  WorldParams p;
  p.fixed_base = true;
  World world(model, terrain::Terrain(), p);
  Pose X;
  X.p = Eigen::Vector3d(0, 0, 1.0);
  world.setRobotState(crouchedPosture(model), Eigen::VectorXd::Zero(model.nq()), X);
  for (int i = 0; i < 200; ++i) world.step();
  EXPECT_LT((world.pelvisPose().p - X.p).norm(), 1e-12);
}

}  // namespace
}  // namespace walk::sim
