// Terrain objects and queries: support height, normal, overhead clearance, edits, YAML.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>

#include "walk/terrain/terrain.hpp"
#include "walk/terrain/terrain_yaml.hpp"


using namespace walk::terrain;

namespace {

void expectThrowContaining(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one containing '" << needle << "'";
  } catch (const TerrainError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
}

}  // namespace

TEST(Terrain, FlatGroundByDefault) {
  const Terrain t;
  EXPECT_EQ(t.groundHeight(0.3, -2.0), 0.0);
  EXPECT_TRUE(t.surfaceNormal(1.0, 1.0).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(std::isinf(t.overheadClearance(0.0, 0.0)));
  EXPECT_EQ(t.supportUnder(0, 0).object, -1);
}

TEST(Terrain, BoxTopIsTheSupportInsideItsFootprintOnly) {
  Terrain t;
  t.add(TerrainObject::box("block", {0.5, 0.0, 0.05}, {0.2, 0.4, 0.1}));
  EXPECT_NEAR(t.groundHeight(0.5, 0.1), 0.1, 1e-12);
  EXPECT_NEAR(t.groundHeight(0.41, -0.19), 0.1, 1e-12);
  EXPECT_EQ(t.groundHeight(0.39, 0.0), 0.0);
  EXPECT_EQ(t.groundHeight(0.5, 0.21), 0.0);
  EXPECT_EQ(t.supportUnder(0.5, 0.0).object, 0);
  // Below z_max = 0.05 the block's top is excluded: the ground plane is the support.
  EXPECT_EQ(t.groundHeight(0.5, 0.0, 0.05), 0.0);
}

TEST(Terrain, YawedBoxFootprintTurnsWithIt) {
  Terrain t;
  t.add(TerrainObject::box("b", {0.0, 0.0, 0.05}, {1.0, 0.1, 0.1}, std::numbers::pi / 2));
  EXPECT_NEAR(t.groundHeight(0.0, 0.4), 0.1, 1e-12);  // long axis now along y
  EXPECT_EQ(t.groundHeight(0.4, 0.0), 0.0);
}

TEST(Terrain, SlopeRisesLinearlyWithATiltedNormal) {
  const double a = 10.0 * std::numbers::pi / 180.0;
  Terrain t;
  t.add(TerrainObject::ramp("ramp", {0.5, 0.0}, 0.4, 0.4, 0.0, 0.4 * std::tan(a)));
  EXPECT_NEAR(t.groundHeight(0.3, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(t.groundHeight(0.5, 0.1), 0.2 * std::tan(a), 1e-12);
  EXPECT_NEAR(t.groundHeight(0.7, 0.0), 0.4 * std::tan(a), 1e-12);
  const Eigen::Vector3d n = t.surfaceNormal(0.5, 0.0);
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::acos(n.z()), a, 1e-12);
  EXPECT_LT(n.x(), 0.0);  // rising along +x: the normal leans back
  // A ramp turned by 90 degrees rises along +y.
  Terrain u;
  u.add(TerrainObject::ramp("r", {0.0, 0.0}, 0.4, 0.4, 0.0, 0.1, std::numbers::pi / 2));
  EXPECT_NEAR(u.groundHeight(0.0, 0.1), 0.075, 1e-12);
  EXPECT_LT(u.surfaceNormal(0.0, 0.0).y(), 0.0);
}

TEST(Terrain, OverheadObjectsAreNeverSupportAndLimitTheClearance) {
  Terrain t;
  t.add(TerrainObject::box("beam", {1.0, 0.0, 0.45}, {0.1, 1.0, 0.1}, 0.0, ObjectType::overhead));
  t.add(TerrainObject::box("block", {2.0, 0.0, 0.05}, {0.4, 0.4, 0.1}));
  EXPECT_EQ(t.groundHeight(1.0, 0.0), 0.0);
  EXPECT_NEAR(t.overheadClearance(1.0, 0.0), 0.4, 1e-12);
  EXPECT_TRUE(std::isinf(t.overheadClearance(1.2, 0.0)));
  EXPECT_TRUE(std::isinf(t.overheadClearance(2.0, 0.0)));  // the block's own bottom is not overhead
}

TEST(Terrain, FloatingBoxIsOverheadForPointsBelowIt) {
  // A table: top 0.5, underside 0.4. Standing under it (z_max 0.1), its underside is overhead.
  Terrain t;
  t.add(TerrainObject::box("table", {0.0, 0.0, 0.45}, {0.5, 0.5, 0.1}));
  EXPECT_NEAR(t.groundHeight(0.0, 0.0), 0.5, 1e-12);
  EXPECT_EQ(t.groundHeight(0.0, 0.0, 0.1), 0.0);
  EXPECT_NEAR(t.overheadClearance(0.0, 0.0, 0.1), 0.4, 1e-12);
}

TEST(Terrain, AddMoveRemoveById) {
  Terrain t;
  t.add(TerrainObject::box("a", {0.0, 0.0, 0.05}, {0.2, 0.2, 0.1}));
  t.add(TerrainObject::box("b", {1.0, 0.0, 0.1}, {0.2, 0.2, 0.2}));
  expectThrowContaining([&] { t.add(TerrainObject::box("a", {5, 5, 0.05}, {0.1, 0.1, 0.1})); }, "'a': duplicate id");
  t.move("a", {0.5, 0.0, 0.02});
  EXPECT_EQ(t.groundHeight(0.0, 0.0), 0.0);
  EXPECT_NEAR(t.groundHeight(0.5, 0.0), 0.12, 1e-12);
  t.remove("b");
  EXPECT_EQ(t.groundHeight(1.0, 0.0), 0.0);
  EXPECT_EQ(t.find("b"), nullptr);
  ASSERT_NE(t.find("a"), nullptr);
  expectThrowContaining([&] { t.remove("zz"); }, "no object with id 'zz'");
  expectThrowContaining([&] { t.move("zz", {0, 0, 0}); }, "no object with id 'zz'");
  TerrainObject bad = TerrainObject::box("bad", {0, 0, 0}, {0.1, 0.1, 0.1});
  bad.top_z_m = NAN;
  expectThrowContaining([&] { t.add(bad); }, "'bad': a number is not finite");
}

TEST(Terrain, QueriesDoNotAllocate) {
  Terrain t;
  const char* ids[] = {"b0", "b1", "b2", "b3", "b4", "b5", "b6", "b7", "b8", "b9"};
  for (int i = 0; i < 10; ++i) t.add(TerrainObject::box(ids[i], {0.2 * i, 0.0, 0.05}, {0.05, 0.3, 0.1}));
  t.add(TerrainObject::ramp("r", {3.0, 0.0}, 0.4, 0.4, 0.0, 0.1));
  t.add(TerrainObject::box("beam", {1.0, 0.0, 0.45}, {0.1, 1.0, 0.1}, 0.0, ObjectType::overhead));
  double sum = 0.0;
  const long before = walk::test::allocationCount();
  for (int k = 0; k < 1000; ++k) {
    const double x = 0.004 * k;
    sum += t.groundHeight(x, 0.01) + t.surfaceNormal(x, 0.0).z() + std::min(1.0, t.overheadClearance(x, 0.0));
  }
  EXPECT_EQ(walk::test::allocationCount() - before, 0);
  EXPECT_GT(sum, 0.0);
}

TEST(TerrainYaml, ParsesEveryObjectType) {
  const Terrain t = parseTerrainYaml(R"(
terrain:
  - {id: step1, type: box, center: [0.2, 0.0, 0.015], size: [0.1, 0.4, 0.03]}
  - {id: ramp, type: slope, center: [0.5, 0.0], length: 0.4, width: 0.4, height_start: 0.0, angle_deg: 10}
  - {id: ramp2, type: slope, center: [2.0, 0.0], length: 0.2, width: 0.4, height_start: 0.1, height_end: 0.0, yaw: 0.5}
  - {id: beam, type: overhead, center: [1.0, 0.0, 0.45], size: [0.1, 1.0, 0.1], yaw: 0.1}
)");
  ASSERT_EQ(t.objects().size(), 4u);
  EXPECT_NEAR(t.groundHeight(0.2, 0.0), 0.03, 1e-12);
  EXPECT_NEAR(t.groundHeight(0.7, 0.0), 0.4 * std::tan(10.0 * std::numbers::pi / 180.0), 1e-12);
  EXPECT_EQ(t.objects()[2].type, ObjectType::slope);
  EXPECT_NEAR(t.objects()[2].top_slope, -0.5, 1e-12);
  EXPECT_EQ(t.objects()[3].type, ObjectType::overhead);
  EXPECT_NEAR(t.overheadClearance(1.0, 0.0), 0.4, 1e-12);
  EXPECT_TRUE(parseTerrainYaml("robot: x\n").objects().empty());
}

TEST(TerrainYaml, ErrorsNameTheObjectAndField) {
  auto bad = [](const std::string& object, const std::string& needle) {
    expectThrowContaining([&] { parseTerrainYaml("terrain:\n  - {id: a, type: box, center: [0, 0, 0.05], size: [0.1, 0.1, 0.1]}\n  - " + object + "\n"); },
                          needle);
  };
  bad("{id: b, type: box, center: [0, 0, 0.05]}", "terrain object 1 ('b'): missing field 'size'");
  bad("{type: box, center: [0, 0, 0.05], size: [1, 1, 1]}", "terrain object 1: missing field 'id'");
  bad("{id: b, type: cone, center: [0, 0]}", "terrain object 1 ('b'): unknown type 'cone'");
  bad("{id: b, type: box, center: [0, .nan, 0.05], size: [1, 1, 1]}", "field 'center[1]' is NaN");
  bad("{id: b, type: box, center: [0, 0], size: [1, 1, 1]}", "field 'center' must be a list of 3 numbers");
  bad("{id: b, type: box, center: [0, 0, 0], size: [1, 0, 1]}", "every size must be > 0");
  bad("{id: b, type: box, centre: [0, 0, 0], size: [1, 1, 1]}", "unknown field 'centre'");
  bad("{id: a, type: box, center: [0, 0, 0], size: [1, 1, 1]}", "terrain object 1: terrain object 'a': duplicate id");
  bad("{id: r, type: slope, center: [0, 0], length: 1, width: 1, height_start: 0, height_end: 1, angle_deg: 3}",
      "exactly one of 'height_end' and 'angle_deg'");
  bad("{id: r, type: slope, center: [0, 0], length: x, width: 1, height_start: 0, height_end: 1}",
      "field 'length' is not a number");
  expectThrowContaining([] { loadTerrainFile("/nonexistent/terrain.yaml"); }, "/nonexistent/terrain.yaml: cannot open");
}
