// Shared inputs for the LQSI tests: sampled heights and references held in vectors.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/lqsi/straight_walk_reference.hpp"

namespace walk::lqsi::test {

struct Samples {
  std::vector<double> rx, ry, cz, pz;
  ReferenceWindow window() const { return ReferenceWindow{rx, ry, cz, pz}; }
  std::size_t size() const { return cz.size(); }
};

// Walking ZMP reference with c_z = mean + amp sin(w t) on flat ground, len samples at dt.
inline Samples walkingSamples(std::size_t len, double dt, double w_rad_s, double amp_m = 0.03,
                              double mean_m = 0.2) {
  const ZmpReference zmp = straightWalkZmp(StraightWalk{});
  Samples s;
  for (std::size_t k = 0; k < len; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Eigen::Vector3d p = zmp.position(t);
    s.rx.push_back(p.x());
    s.ry.push_back(p.y());
    s.pz.push_back(p.z());
    s.cz.push_back(mean_m + amp_m * std::sin(w_rad_s * t));
  }
  return s;
}

// Random references and random (rough) heights: w^2 of both signs at dt = 0.02.
inline Samples randomSamples(std::size_t len, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ref(-0.1, 0.1), dz(-0.002, 0.002), ground(-0.01, 0.01);
  Samples s;
  for (std::size_t k = 0; k < len; ++k) {
    s.rx.push_back(ref(rng));
    s.ry.push_back(ref(rng));
    s.pz.push_back(ground(rng));
    s.cz.push_back(0.25 + dz(rng));
  }
  return s;
}

}  // namespace walk::lqsi::test
