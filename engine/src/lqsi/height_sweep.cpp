// Fig. 4-25 experiment on the point-mass pendulum: LQSI vs preview under c_z = 0.2 + 0.03 sin(w t).
#include "walk/lqsi/height_sweep.hpp"

#include <cmath>

namespace walk::lqsi {

ReferenceSamples heightSweepReference(const HeightSweepCase& c) {
  const double w = std::sqrt(c.max_cog_z_accel_mps2 / c.amplitude_m);
  const ZmpReference zmp = straightWalkZmp(c.walk);
  return sampleReference(
      zmp, [&](double t) { return c.mean_height_m + c.amplitude_m * std::sin(w * t); }, c.dt_s,
      zmp.duration());
}

HeightSweepResult runHeightSweepCase(const HeightSweepCase& c) {
  const ReferenceSamples ref = heightSweepReference(c);
  HeightSweepResult r;
  r.omega_rad_s = std::sqrt(c.max_cog_z_accel_mps2 / c.amplitude_m);
  PlanOptions o;
  o.lqsi.hold = c.hold;
  o.controller = PatternGenerator::lqsi;
  r.lqsi_mean_error_m = meanTrueZmpError(planOffline(ref, o), ref);
  o.controller = PatternGenerator::preview;
  r.preview_mean_error_m = meanTrueZmpError(planOffline(ref, o), ref);
  return r;
}

}  // namespace walk::lqsi
