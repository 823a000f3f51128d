// Bullet collision shapes from URDF primitives (issue 15): the small robot with <box> feet (the
// bounds of its foot meshes), <cylinder> thighs and shanks and a <sphere> head, built in the test
// from the shipped URDF, gets the same foot boxes as with its meshes and stands for 3 s in Bullet
// with the servos holding its posture, the ground carrying its weight.
#include <gtest/gtest.h>

#include <filesystem>

#include "robot_variants.hpp"
#include "sim_test_helpers.hpp"
#include "walk/model/data_dir.hpp"
#include "walk/model/mesh.hpp"

namespace walk::sim {
namespace {

namespace fs = std::filesystem;

TEST(PrimitiveShapes, SmallRobotWithBoxFeetCylinderLegsAndSphereHeadStands) {
  const fs::path dir = fs::temp_directory_path() / ("walk_primitive_shapes_" + std::to_string(::getpid()));
  const std::string u = walk::test::primitivesSmallUrdf();
  const Model model = loadUrdf(walk::test::writeRobot(dir, "small_primitives", u));
  fs::remove_all(dir);
  ASSERT_TRUE(model.hasLegs()) << model.legs_note;
  const Model& ref = test::robot("small");

  test::StandingRig rig(model), ref_rig(ref);
  const RobotShapes& shapes = rig.world.robotShapes();
  const RobotShapes& ref_shapes = ref_rig.world.robotShapes();
  for (int s = 0; s < 2; ++s) {
    EXPECT_LT((shapes.foot_half_extents_m[s] - ref_shapes.foot_half_extents_m[s]).norm(), 1e-9) << "foot " << s;
    EXPECT_LT((shapes.foot_center_S[s] - ref_shapes.foot_center_S[s]).norm(), 1e-9) << "foot " << s;
  }
  const Pose X0 = rig.world.pelvisPose();
  rig.run(3.0);
  ASSERT_FALSE(rig.fall->fallen()) << reasonName(rig.fall->report()->reason) << " " << rig.fall->report()->link;
  EXPECT_LT((rig.world.pelvisPose().p - X0.p).norm(), 0.01);
  const double weight_N = model.total_mass_kg * 9.81;
  EXPECT_NEAR(rig.world.totalRobotContactForce_W().z(), weight_N, 0.02 * weight_N);
}

}  // namespace
}  // namespace walk::sim
