#pragma once
// The footstep benchmarks' seeded random terrain (FootstepPlan5mRandom20, SessionRouteReplan5m).
#include <cmath>
#include <random>
#include <string>

#include "walk/gait/gait_limits.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::bench {

// 20 obstacles in the corridor x 0.4..4.6 m, |y| <= 0.6 m (scaled by the leg length for the
// small robot), none within 0.35 x scale of the start or the goal.
inline terrain::Terrain randomLayout(unsigned seed, const gait::GaitLimits& L, double scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.4, 4.6), uy(-0.6, 0.6), uyaw(-1.5, 1.5), usize(0.15, 0.5), u01(0, 1);
  terrain::Terrain t;
  int n = 0;
  while (n < 20) {
    const double x = ux(rng) * scale, y = uy(rng) * scale;
    const double sx = usize(rng) * scale, sy = usize(rng) * scale;
    const double r = 0.5 * std::hypot(sx, sy) + 0.35 * scale;
    if (std::hypot(x, y) < r || std::hypot(x - 5.0 * scale, y) < r) continue;
    const double kind = u01(rng);
    double h;
    if (kind < 0.15) h = 0.5 * scale * 1.0;                      // a wall: around it
    else if (kind < 0.5) h = 0.2 * L.max_step_up_m;              // a mat
    else h = (0.3 + 0.5 * u01(rng)) * L.max_step_up_m;           // a block to step onto
    const double yaw = uyaw(rng);
    t.add(terrain::TerrainObject::box("ob" + std::to_string(n), {x, y, 0.5 * h}, {sx, sy, h}, yaw));
    ++n;
  }
  return t;
}

}  // namespace walk::bench
