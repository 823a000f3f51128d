// A planner's model whose link masses are off from the simulated robot's (issue 5: "every link
// mass of the planner's model off by up to 10 % (random, fixed seed) from Bullet's"): each body's
// mass and inertia scaled by 1 + u, u uniform in [-fraction, fraction] from std::mt19937(seed);
// COM positions and geometry unchanged.
#pragma once

#include "walk/model/model.hpp"

namespace walk::scenario {

// Throws std::invalid_argument for a fraction outside [0, 1).
Model perturbMasses(const Model& model, double fraction, unsigned seed);

}  // namespace walk::scenario
