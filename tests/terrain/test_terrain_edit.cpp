// Terrain edits as a user means them (issue 17): boxes rest on the ground or on another object
// unless they float, a stair raised by 1 cm gets a top 1 cm higher (its bottom stays on the
// ground), moves and resizes by the top's height or by the centre, a box below the ground is
// refused naming it.
#include <gtest/gtest.h>

#include <string>

#include "walk/terrain/terrain.hpp"
#include "walk/terrain/terrain_yaml.hpp"

namespace walk::terrain {
namespace {

template <class F>
void expectThrowContaining(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no TerrainError containing '" << needle << "'";
  } catch (const TerrainError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TerrainEdit, RaisingARestingStairRaisesItsTopAndKeepsItOnTheGround) {
  Terrain t;
  t.add(TerrainObject::box("stair", {0.5, 0.0, 0.015}, {0.2, 0.5, 0.03}));
  const TerrainObject up = t.moved("stair", {0.0, 0.0, 0.01});
  EXPECT_NEAR(up.top_z_m, 0.04, 1e-12);
  EXPECT_NEAR(up.bottom_z_m, 0.0, 1e-12);
  t.replace(up);
  EXPECT_NEAR(t.groundHeight(0.5, 0.0), 0.04, 1e-12);
  EXPECT_TRUE(std::isinf(t.overheadClearance(0.5, 0.0)));  // not floating: nothing overhead
  // Down again and sideways: still on the ground.
  const TerrainObject back = t.moved("stair", {0.3, 0.1, -0.01}, 0.2);
  EXPECT_NEAR(back.top_z_m, 0.03, 1e-12);
  EXPECT_NEAR(back.bottom_z_m, 0.0, 1e-12);
  EXPECT_NEAR(back.center_xy_m.x(), 0.8, 1e-12);
  EXPECT_NEAR(back.yaw_rad, 0.2, 1e-12);
  // Pushed into the ground: refused, naming it.
  expectThrowContaining([&] { (void)t.moved("stair", {0.0, 0.0, -0.05}); }, "'stair': its top would be at -0.010 m");
}

TEST(TerrainEdit, MoveByTopHeight) {
  Terrain t;
  t.add(TerrainObject::box("step", {0.0, 0.0, 0.05}, {0.3, 0.3, 0.1}));
  const TerrainObject o = t.withTopAt("step", 0.15);
  EXPECT_NEAR(o.top_z_m, 0.15, 1e-12);
  EXPECT_NEAR(o.bottom_z_m, 0.0, 1e-12);
  expectThrowContaining([&] { (void)t.withTopAt("nope", 0.1); }, "no object with id 'nope'");
}

TEST(TerrainEdit, BoxesRestOnTheGroundOrAnotherObjectUnlessTheyFloat) {
  Terrain t;
  t.add(TerrainObject::box("base", {0.0, 0.0, 0.05}, {0.6, 0.6, 0.1}));
  // Given 0.2 m above the base: its bottom goes down onto the base, its top stays.
  const TerrainObject on = t.rested(TerrainObject::box("top", {0.0, 0.0, 0.35}, {0.2, 0.2, 0.1}));
  EXPECT_NEAR(on.top_z_m, 0.4, 1e-12);
  EXPECT_NEAR(on.bottom_z_m, 0.1, 1e-12);
  // Beside the base: down to the ground.
  const TerrainObject beside = t.rested(TerrainObject::box("side", {1.0, 0.0, 0.35}, {0.2, 0.2, 0.1}));
  EXPECT_NEAR(beside.bottom_z_m, 0.0, 1e-12);
  // Asked to float, or overhead: left where it is.
  TerrainObject shelf = TerrainObject::box("shelf", {1.0, 0.0, 0.35}, {0.2, 0.2, 0.1});
  shelf.floating = true;
  EXPECT_NEAR(t.rested(shelf).bottom_z_m, 0.3, 1e-12);
  const TerrainObject beam = TerrainObject::box("beam", {1.0, 0.0, 0.95}, {0.2, 1.0, 0.1}, 0.0, ObjectType::overhead);
  EXPECT_NEAR(t.rested(beam).bottom_z_m, 0.9, 1e-12);
  // A floating box moves rigidly; an overhead bar lowered by 0.2 m moves down whole.
  t.add(t.rested(beam));
  const TerrainObject lowered = t.moved("beam", {0.0, 0.0, -0.2});
  EXPECT_NEAR(lowered.bottom_z_m, 0.7, 1e-12);
  EXPECT_NEAR(lowered.top_z_m, 0.8, 1e-12);
}

TEST(TerrainEdit, BoxBelowTheGroundIsRefusedNamingIt) {
  Terrain t;
  expectThrowContaining([&] { t.add(TerrainObject::box("sunk", {0.0, 0.0, -0.1}, {0.2, 0.2, 0.1})); },
                        "terrain object 'sunk': its top (-0.050 m) is at or below the ground (0.000 m)");
  expectThrowContaining([&] { (void)t.rested(TerrainObject::box("sunk", {0.0, 0.0, -0.1}, {0.2, 0.2, 0.1})); },
                        "'sunk'");
  // Partly sunk is fine: its top is above the ground.
  t.add(TerrainObject::box("half", {0.0, 0.0, 0.0}, {0.2, 0.2, 0.1}));
  EXPECT_NEAR(t.groundHeight(0.0, 0.0), 0.05, 1e-12);
}

TEST(TerrainEdit, ResizeByCentreOrByTop) {
  Terrain t;
  t.add(TerrainObject::box("b", {0.0, 0.0, 0.1}, {0.2, 0.2, 0.2}));
  const TerrainObject c = t.resized("b", {0.4, 0.3, 0.1}, Terrain::Anchor::centre);
  EXPECT_NEAR(c.half_size_m.x(), 0.2, 1e-12);
  EXPECT_NEAR(c.top_z_m, 0.15, 1e-12);
  EXPECT_NEAR(c.bottom_z_m, 0.0, 1e-12);  // still resting on the ground
  const TerrainObject k = t.resized("b", {0.2, 0.2, 0.05}, Terrain::Anchor::top);
  EXPECT_NEAR(k.top_z_m, 0.2, 1e-12);
  EXPECT_NEAR(k.bottom_z_m, 0.0, 1e-12);  // a resting box reaches down to its support
  expectThrowContaining([&] { (void)t.resized("b", {0.0, 0.2, 0.1}); }, "'b': resize to a non-finite or non-positive");
}

TEST(TerrainEdit, YamlBoxesRestUnlessFloating) {
  const Terrain t = parseTerrainYaml(R"(
terrain:
  - {id: a, type: box, center: [0, 0, 0.3], size: [0.2, 0.2, 0.1]}
  - {id: b, type: box, center: [1, 0, 0.3], size: [0.2, 0.2, 0.1], floating: true}
)");
  EXPECT_NEAR(t.find("a")->bottom_z_m, 0.0, 1e-12);
  EXPECT_NEAR(t.find("b")->bottom_z_m, 0.25, 1e-12);
  EXPECT_NEAR(t.overheadClearance(1.0, 0.0, 0.1), 0.25, 1e-12);
  expectThrowContaining(
      [] { (void)parseTerrainYaml("terrain:\n  - {id: c, type: box, center: [0, 0, 0.3], size: [1, 1, 1], floating: maybe}\n"); },
      "field 'floating' = 'maybe' is not true or false");
}

}  // namespace
}  // namespace walk::terrain
