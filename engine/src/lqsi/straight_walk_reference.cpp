// Straight-walking ZMP reference for the height-change experiments (section 4.5.3).
#include "walk/lqsi/straight_walk_reference.hpp"

#include <stdexcept>

namespace walk::lqsi {

ZmpReference straightWalkZmp(const StraightWalk& w) {
  if (w.steps < 1) throw std::invalid_argument("straightWalkZmp: steps must be >= 1");
  const double half = 0.5 * w.step_width_m;
  ZmpReference ref(Eigen::Vector3d(0.0, 0.0, w.ground_z_m));
  ref.hold(w.initial_s);
  for (int i = 0; i < w.steps; ++i) {
    const double side = (i % 2 == 0) ? -half : half;  // right foot first
    ref.moveTo(Eigen::Vector3d(i * w.step_length_m, side, w.ground_z_m), w.dsp_s).hold(w.ssp_s);
  }
  // the last swing foot lands one step ahead beside the last stance foot; stand between them
  const double x_end = (w.steps - 0.5) * w.step_length_m;
  ref.moveTo(Eigen::Vector3d(x_end, 0.0, w.ground_z_m), w.dsp_s).hold(w.final_s);
  return ref;
}

}  // namespace walk::lqsi
