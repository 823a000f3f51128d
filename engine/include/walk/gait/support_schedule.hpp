// The support schedule of a footstep plan: single- and double-support phases in time.
//
//   initial DSP (defaults.initial_dsp_s): standing, then the weight moves onto the first stance foot
//   per step i: SSP of (step_time_i - dsp_time_i), the foot of step i swinging,
//               then a DSP of dsp_time_i, the weight moving to the next stance foot
//               (after the last step: to the middle of the feet)
//   final DSP (defaults.final_dsp_s): settling between the feet
//
// Stance side: in SSP the supporting foot; in a DSP the foot the weight is moving to, i.e. the
// stance of the SSP that follows. The IK's F-Jacobian stance therefore switches at touch-down
// (start of a DSP, both feet on the ground) and is already the supporting foot at lift-off.
// The initial DSP takes the first SSP's stance; the DSP after the last step and the final DSP
// keep the last SSP's stance.
#pragma once

#include <vector>

#include "walk/gait/footstep_plan.hpp"

namespace walk::gait {

enum class SupportPhase { dsp, ssp };
const char* supportPhaseName(SupportPhase phase);  // "DSP", "SSP"

struct SupportInterval {
  double t0_s = 0.0, t1_s = 0.0;
  SupportPhase phase = SupportPhase::dsp;
  Side stance = Side::Left;
  // The plan step this interval belongs to: its swing (SSP) or the DSP after it lands;
  // -1 for the initial DSP, steps.size() for the final DSP.
  int step = -1;
  double duration() const { return t1_s - t0_s; }
};

struct SupportState {
  SupportPhase phase = SupportPhase::dsp;
  Side stance = Side::Left;
  int step = -1;
  int interval = 0;      // index into SupportSchedule::intervals()
  double progress = 0.0;  // (t - t0) / duration in [0, 1]
};

class SupportSchedule {
 public:
  SupportSchedule() = default;
  explicit SupportSchedule(const FootstepPlan& plan);

  const std::vector<SupportInterval>& intervals() const { return intervals_; }
  double duration() const { return intervals_.empty() ? 0.0 : intervals_.back().t1_s; }
  // State at time t (clamped to [0, duration()]); an interval owns [t0, t1), the last one also t1.
  SupportState at(double t_s) const;
  // Index of the SSP interval of step i.
  int sspOfStep(int step) const { return ssp_of_step_[static_cast<std::size_t>(step)]; }

 private:
  std::vector<SupportInterval> intervals_;
  std::vector<int> ssp_of_step_;
};

}  // namespace walk::gait
