// Planner-model mass error (mass_error.hpp).
#include "walk/scenario/mass_error.hpp"

#include <random>
#include <stdexcept>
#include <string>

namespace walk::scenario {

Model perturbMasses(const Model& model, double fraction, unsigned seed) {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    throw std::invalid_argument("mass error fraction " + std::to_string(fraction) + " must be in [0, 1)");
  }
  Model out = model;
  if (fraction == 0.0) return out;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-fraction, fraction);
  for (Body& b : out.bodies) {
    const double scale = 1.0 + u(rng);
    b.mass_kg *= scale;
    b.I_Com_B *= scale;
  }
  out.finalize();
  return out;
}

}  // namespace walk::scenario
