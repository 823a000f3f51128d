// Heel lift of the trailing foot in the DSP before its step (HeelLiftOptions, swing_trajectory.hpp).
// A heel-lifted foot supports only on its toe line, so with HeelLiftOptions::after_zmp_passes_toe
// the lift starts once the reference ZMP is toe_line_margin_m ahead of that line and takes the
// rest of the DSP; when the rest is shorter than min_dsp_lift_s the foot lifts off flat (the heel
// then rises early in the swing, ToeOff from 0). Without it: the last dsp_fraction of the DSP.
#pragma once

#include "walk/gait/gait_limits.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/gait/swing_trajectory.hpp"
#include "walk/lqsi/zmp_reference.hpp"
#include "walk/model/pose.hpp"

namespace walk::gait {

struct DspHeelLift {
  double lift_off_pitch_rad = 0.0;  // heel-up pitch reached at lift-off (0: lifts off flat)
  double start_fraction = 1.0;      // of the DSP, where the heel starts to rise
};

// The fraction u of the DSP from which on the reference ZMP stays ahead of the line
// x = toe_x_m of the sole frame X_trail (checked every 1 ms); 1 when it never gets there.
double zmpPassesToeLine(const lqsi::ZmpReference& zmp, const SupportInterval& dsp, const Pose& X_trail,
                        double toe_x_m);

// The DSP heel lift of a foot lifting from X_lift (stance foot X_stance) at the end of `dsp`.
DspHeelLift dspHeelLift(const HeelLiftOptions& options, const GaitLimits& limits, const Pose& X_lift,
                        const Pose& X_stance, const lqsi::ZmpReference& zmp, const SupportInterval& dsp);

}  // namespace walk::gait
