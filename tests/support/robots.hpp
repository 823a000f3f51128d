#pragma once
// The project's robots, loaded once per test executable.
#include "walk/model/model.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::test {

inline const Model& smallRobot() {
  static const Model m = loadUrdf(robotUrdfPath("small"));
  return m;
}

inline const Model& adultRobot() {
  static const Model m = loadUrdf(robotUrdfPath("adult"));
  return m;
}

}  // namespace walk::test
