// Terrain in the Bullet world: the objects of walk::terrain (box, slope, overhead) and triangle
// meshes, added, moved and removed while the simulation runs; free test boxes land on them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim_test_helpers.hpp"
#include "walk/terrain/terrain_yaml.hpp"

namespace walk::sim {
namespace {

constexpr double kG = 9.81;

void runFor(World& world, double duration_s) {
  const int steps = static_cast<int>(std::lround(duration_s / world.dt()));
  for (int i = 0; i < steps; ++i) world.step();
}

Pose at(double x, double y, double z) {
  Pose X;
  X.p = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(TerrainWorld, ObjectsAddedMovedAndRemovedWhileRunning) {
  const Model& model = test::robot("small");
  World world(model, terrain::Terrain());
  world.setRobotState(crouchedPosture(model), Eigen::VectorXd::Zero(model.nq()), at(0, 0, 2.0));  // out of the way
  const double m = 1.0;
  const int a = world.addFreeBox("a", Eigen::Vector3d::Constant(0.1), m, at(1.0, 0.0, 1.0));

  // A step appears under the falling box: it lands on the step's top (0.2 m), not the ground.
  runFor(world, 0.1);
  world.addTerrainObject(terrain::TerrainObject::box("step", {1.0, 0.0, 0.1}, {0.4, 0.4, 0.2}));
  runFor(world, 1.0);
  EXPECT_NEAR(world.freeBodyPose(a).p.z(), 0.25, 2e-3);
  const BodyContact& c = world.freeBodyContact(a);
  EXPECT_TRUE(c.touches_terrain);
  ASSERT_NE(world.terrainIdOf(c.terrain_object), nullptr);
  EXPECT_EQ(*world.terrainIdOf(c.terrain_object), "step");
  EXPECT_NEAR(c.force_W.z(), m * kG, 0.01 * m * kG);

  // The step moves away sideways: the box falls to the ground.
  world.moveTerrainObject("step", {2.0, 0.0, 0.0});
  EXPECT_NEAR(world.terrain().find("step")->center_xy_m.x(), 3.0, 1e-12);
  runFor(world, 1.0);
  EXPECT_NEAR(world.freeBodyPose(a).p.z(), 0.05, 2e-3);
  EXPECT_EQ(*world.terrainIdOf(world.freeBodyContact(a).terrain_object), "ground");

  // A second box rests on the moved step; removing the step removes the contact at once.
  const int b = world.addFreeBox("b", Eigen::Vector3d::Constant(0.1), m, at(3.0, 0.0, 0.4));
  runFor(world, 1.0);
  EXPECT_NEAR(world.freeBodyPose(b).p.z(), 0.25, 2e-3);
  EXPECT_GT(world.freeBodyContact(b).points, 0);
  world.removeTerrainObject("step");
  EXPECT_EQ(world.terrain().find("step"), nullptr);
  world.step();
  EXPECT_EQ(world.freeBodyContact(b).points, 0);
  EXPECT_LT(world.freeBodyContact(b).force_W.norm(), 1e-12);
  runFor(world, 1.0);
  EXPECT_NEAR(world.freeBodyPose(b).p.z(), 0.05, 2e-3);

  EXPECT_THROW(world.removeTerrainObject("step"), std::invalid_argument);
  EXPECT_THROW(world.addFreeBox("a", Eigen::Vector3d::Constant(0.1), m, at(0, 0, 1)), std::invalid_argument);
  world.addTerrainObject(terrain::TerrainObject::box("again", {5.0, 0.0, 0.1}, {0.4, 0.4, 0.2}));
  EXPECT_THROW(world.addTerrainObject(terrain::TerrainObject::box("again", {6.0, 0.0, 0.1}, {0.4, 0.4, 0.2})),
               terrain::TerrainError);
}

TEST(TerrainWorld, BoxRestingOnATenDegreeSlopeGetsTheSlopeNormal) {
  const Model& model = test::robot("small");
  terrain::Terrain t;
  const double angle = 10.0 * M_PI / 180.0;
  t.add(terrain::TerrainObject::ramp("ramp", {1.0, 0.0}, 1.0, 0.6, 0.0, std::tan(angle)));
  World world(model, t);
  world.setRobotState(crouchedPosture(model), Eigen::VectorXd::Zero(model.nq()), at(0, 0, 2.0));
  const terrain::TerrainObject& ramp = *world.terrain().find("ramp");
  const Eigen::Vector3d n = ramp.topNormal();
  // A 0.1 m cube tilted with the slope, 5 mm above its top at the ramp's centre.
  Pose X;
  X.R = Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.p = Eigen::Vector3d(1.0, 0.0, ramp.topAt(1.0, 0.0)) + (0.05 + 0.005) * n;
  const double m = 0.5;
  const int box = world.addFreeBox("box", Eigen::Vector3d::Constant(0.1), m, X);
  runFor(world, 1.0);
  const BodyContact& c = world.freeBodyContact(box);
  ASSERT_GT(c.points, 0);
  // atan2 of |a x b| and a . b: the angle without acos's NaN when rounding puts the dot above 1.
  const Eigen::Vector3d f = c.normal_force_W.normalized();
  const double normal_angle = std::atan2(f.cross(n).norm(), f.dot(n));
  EXPECT_LT(normal_angle, 0.5 * M_PI / 180.0);
  EXPECT_NEAR(c.normal_force_W.norm(), m * kG * std::cos(angle), 0.01 * m * kG);
  // Friction (mu = 0.8 > tan 10 deg) holds it: the whole contact force carries the weight.
  EXPECT_LT((c.force_W - Eigen::Vector3d(0, 0, m * kG)).norm(), 0.01 * m * kG);
  EXPECT_LT(world.freeBodyVelocity_W(box).norm(), 1e-3);
}

TEST(TerrainWorld, RayCastHeightsMatchTheTerrainQueries) {
  const terrain::Terrain t = terrain::parseTerrainYaml(R"(
terrain:
  - {id: step1, type: box, center: [0.30, 0.0, 0.015], size: [0.10, 0.40, 0.03]}
  - {id: ramp, type: slope, center: [0.8, 0.0], length: 0.4, width: 0.4, height_start: 0.0, angle_deg: 10}
  - {id: turned, type: box, center: [1.5, 0.5, 0.05], size: [0.3, 0.1, 0.1], yaw: 0.7}
  - {id: beam, type: overhead, center: [2.0, 0.0, 0.45], size: [0.1, 1.0, 0.1]}
)");
  World world(test::robot("small"), t);
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, 0.1), Eigen::Vector2d(0.7, -0.1),
                                    Eigen::Vector2d(0.95, 0.15), Eigen::Vector2d(1.5, 0.5), Eigen::Vector2d(1.55, 0.55)}) {
    const std::optional<double> z = world.rayCastHeight(xy.x(), xy.y());
    ASSERT_TRUE(z.has_value());
    // Boxes are exact; the slope's hull is seen inflated by its collision margin (0.1 mm).
    EXPECT_NEAR(*z, t.groundHeight(xy.x(), xy.y()), 1.1 * TerrainSurface().margin_m / std::cos(10.0 * M_PI / 180.0))
        << xy.transpose();
  }
  // From above, the overhead beam's top is the first surface; from below it, the ground.
  EXPECT_NEAR(*world.rayCastHeight(2.0, 0.0), 0.5, 1e-6);
  EXPECT_NEAR(*world.rayCastHeight(2.0, 0.0, 0.3), 0.0, 1e-6);
}

// A 1 m x 1 m plate in the xy plane at z = 0, as an ASCII STL (two triangles).
std::string writePlateStl() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "walk_test_sim";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "plate.stl";
  std::ofstream f(path);
  f << "solid plate\n";
  const double v[2][3][3] = {{{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}}, {{-0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}}};
  for (const auto& tri : v) {
    f << "facet normal 0 0 1\nouter loop\n";
    for (const auto& p : tri) f << "vertex " << p[0] << " " << p[1] << " " << p[2] << "\n";
    f << "endloop\nendfacet\n";
  }
  f << "endsolid plate\n";
  return path.string();
}

TEST(TerrainWorld, TriangleMeshTerrain) {
  const Model& model = test::robot("small");
  World world(model, terrain::Terrain());
  world.setRobotState(crouchedPosture(model), Eigen::VectorXd::Zero(model.nq()), at(0, 0, 2.0));
  MeshObject plate;
  plate.id = "plate";
  plate.mesh_path = writePlateStl();
  plate.X_WM = at(3.0, 0.0, 0.3);
  plate.scale = Eigen::Vector3d(2.0, 2.0, 1.0);  // 2 m x 2 m
  world.addMeshObject(plate);
  EXPECT_NEAR(*world.rayCastHeight(3.9, 0.9), 0.3, 1e-9);  // inside the scaled plate
  EXPECT_NEAR(*world.rayCastHeight(4.1, 0.0), 0.0, 1e-9);  // beyond it: the ground
  const int box = world.addFreeBox("box", Eigen::Vector3d::Constant(0.1), 1.0, at(3.0, 0.0, 0.6));
  runFor(world, 1.0);
  EXPECT_NEAR(world.freeBodyPose(box).p.z(), 0.35, 3e-3);
  EXPECT_EQ(*world.terrainIdOf(world.freeBodyContact(box).terrain_object), "plate");
  world.moveMeshObject("plate", at(3.0, 0.0, 0.1));
  EXPECT_NEAR(*world.rayCastHeight(3.5, 0.0), 0.1, 1e-9);
  world.removeTerrainObject("plate");
  EXPECT_NEAR(*world.rayCastHeight(3.5, 0.0), 0.0, 1e-9);
  MeshObject missing = plate;
  missing.mesh_path = "/nonexistent/terrain.stl";
  EXPECT_THROW(world.addMeshObject(missing), ModelError);
}

}  // namespace
}  // namespace walk::sim
