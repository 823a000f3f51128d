// Trailing heel lift in the DSP, tied to the ZMP reference (heel_lift.hpp).
#include "walk/gait/heel_lift.hpp"

#include <algorithm>
#include <cmath>

namespace walk::gait {

double zmpPassesToeLine(const lqsi::ZmpReference& zmp, const SupportInterval& dsp, const Pose& X_trail,
                        double toe_x_m) {
  const Pose X_inv = X_trail.inverse();
  const int n = std::max(1, static_cast<int>(std::ceil(dsp.duration() / 1e-3)));
  double u0 = 1.0;
  for (int j = n; j >= 0; --j) {
    const double u = static_cast<double>(j) / n;
    if ((X_inv * zmp.position(dsp.t0_s + u * dsp.duration())).x() <= toe_x_m) break;
    u0 = u;
  }
  return u0;
}

DspHeelLift dspHeelLift(const HeelLiftOptions& options, const GaitLimits& limits, const Pose& X_lift,
                        const Pose& X_stance, const lqsi::ZmpReference& zmp, const SupportInterval& dsp) {
  DspHeelLift out;
  out.lift_off_pitch_rad = liftOffHeelPitch(options, limits, X_lift, X_stance);
  out.start_fraction = 1.0 - options.dsp_fraction;
  if (out.lift_off_pitch_rad <= 0.0 || !options.after_zmp_passes_toe) return out;
  out.start_fraction = zmpPassesToeLine(zmp, dsp, X_lift, limits.foot_max_S.x() + options.toe_line_margin_m);
  if (out.start_fraction >= 1.0 || (1.0 - out.start_fraction) * dsp.duration() < options.min_dsp_lift_s) {
    out.lift_off_pitch_rad = 0.0;
    out.start_fraction = 1.0;
  }
  return out;
}

}  // namespace walk::gait
