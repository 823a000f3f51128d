#pragma once
// Programmatic models for tests that must not depend on the URDF robots.
#include <cstdint>

#include "walk/model/model.hpp"

namespace walk::test {

// A random kinematic tree of n_bodies bodies (root included): random parents, joint origins,
// axes, masses and consistent inertias. Deterministic for a seed. No legs.
Model makeRandomTree(std::uint32_t seed, int n_bodies);

// A small biped built in code: pelvis, two 6-joint legs of Fig. 2-4 with soles, a 2-joint waist
// and a 2-joint arm per side (18 joints). Limits are wide; dimensions roughly those of a 0.4 m robot.
Model makeTestBiped();

// Random joint positions inside the limits (margin_frac of the range kept clear at each end).
Eigen::VectorXd randomPosture(const Model& model, std::uint32_t seed, double margin_frac = 0.1);

}  // namespace walk::test
