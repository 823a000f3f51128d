// Stateless request validation: every rejection names the field and the value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "walk/server/validation.hpp"

namespace walk::server {
namespace {

using ::testing::HasSubstr;

FootstepRequest oneStep() {
  FootstepRequest r;
  r.header = {"c1", 1};
  Footstep f;
  f.side = robot_side::kRight;
  f.p_WSole = {0.05, -0.04, 0.0};
  r.steps.push_back(f);
  return r;
}

TEST(Validation, WellFormedRequestsPass) {
  EXPECT_FALSE(validate(Request(oneStep())));
  RouteRequest route;
  route.header = {"c1", 2};
  route.waypoints = {{0.5, 0.0, 0.0}};
  EXPECT_FALSE(validate(Request(route)));
  LoadScenarioRequest s{{"c1", 3}, "plans/small_flat_10", "", false};
  EXPECT_FALSE(validate(Request(s)));
  CommandRequest c{{"c1", 4}, command::kPause};
  EXPECT_FALSE(validate(Request(c)));
  TerrainEditRequest t;
  t.header = {"c1", 5};
  t.object_id = "block";
  t.size_m = {0.1, 0.1, 0.02};
  EXPECT_FALSE(validate(Request(t)));
}

TEST(Validation, NanAndInfinityNameTheField) {
  auto r = oneStep();
  r.steps[0].p_WSole.y() = std::numeric_limits<double>::quiet_NaN();
  auto reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "footstep_data_list[0].location[1] is nan");
  r = oneStep();
  r.steps[0].swing_time_s = std::numeric_limits<double>::infinity();
  reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "footstep_data_list[0].swing_duration is inf");
  RouteRequest route;
  route.header = {"c", 1};
  route.waypoints = {{0, 0, 0}, {1, -std::numeric_limits<double>::infinity(), 0}};
  reason = validate(route);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "waypoints[1].y is -inf");
}

TEST(Validation, OutOfRangeValuesNameTheValue) {
  auto r = oneStep();
  r.steps[0].swing_height_m = -0.1;
  auto reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("footstep_data_list[0].swing_height is -0.1, outside [0, 1]"));
  r = oneStep();
  r.steps[0].p_WSole.x() = 5000.0;
  reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("location[0] is 5000, outside [-1000, 1000]"));
  r = oneStep();
  r.steps[0].quat_WSole_xyzw = {0, 0, 0, 0.5};
  reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("orientation has norm 0.5, not a unit quaternion"));
  TerrainEditRequest t;
  t.header = {"c1", 5};
  t.object_id = "block";
  t.size_m = {0.1, -0.1, 0.02};
  reason = validate(t);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("size[1] is -0.1"));
}

TEST(Validation, TooManyFootsteps) {
  auto r = oneStep();
  r.steps.resize(10000, r.steps[0]);
  const auto reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "footstep_data_list has 10000 footsteps, more than the limit of 1000");
}

TEST(Validation, UnknownEnumValues) {
  auto r = oneStep();
  r.execution_mode = 7;
  auto reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "execution_mode is 7, not 0 (override) or 1 (queue)");
  r = oneStep();
  r.steps[0].side = 2;
  reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "footstep_data_list[0].robot_side is 2, not 0 (left) or 1 (right)");
  CommandRequest c{{"c", 1}, 200};
  reason = validate(c);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("command is 200"));
  TerrainEditRequest t;
  t.header = {"c", 1};
  t.object_id = "x";
  t.action = 9;
  reason = validate(t);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("action is 9"));
}

TEST(Validation, EmptyAndBadStrings) {
  auto r = oneStep();
  r.header.client_id.clear();
  auto reason = validate(r);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "header.client_id is empty");
  LoadScenarioRequest s{{"c", 1}, "", "", false};
  reason = validate(s);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("name and yaml are both empty"));
  s.name = "../etc/passwd";
  reason = validate(s);
  ASSERT_TRUE(reason);
  EXPECT_THAT(*reason, HasSubstr("leaves the scenarios directory"));
  TerrainEditRequest t;
  t.header = {"c", 1};
  t.action = terrain_action::kRemove;
  reason = validate(t);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "object_id is empty");
  FootstepRequest empty;
  empty.header = {"c", 1};
  reason = validate(empty);
  ASSERT_TRUE(reason);
  EXPECT_EQ(*reason, "footstep_data_list is empty");
}

}  // namespace
}  // namespace walk::server
