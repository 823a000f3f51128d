// SSP/DSP schedule from a footstep plan.
#include "walk/gait/support_schedule.hpp"

#include <algorithm>

namespace walk::gait {

const char* supportPhaseName(SupportPhase p) { return p == SupportPhase::dsp ? "DSP" : "SSP"; }

SupportSchedule::SupportSchedule(const FootstepPlan& plan) {
  const int n = static_cast<int>(plan.steps.size());
  if (n == 0) throw PlanError(-1, "plan: no steps to schedule");
  double t = 0.0;
  auto push = [&](double d, SupportPhase ph, Side stance, int step) {
    intervals_.push_back({t, t + d, ph, stance, step});
    t += d;
  };
  push(plan.defaults.initial_dsp_s, SupportPhase::dsp, otherSide(plan.steps[0].side), -1);
  for (int i = 0; i < n; ++i) {
    const StepTiming timing = plan.timing(static_cast<std::size_t>(i));
    const Side stance = otherSide(plan.steps[static_cast<std::size_t>(i)].side);
    ssp_of_step_.push_back(static_cast<int>(intervals_.size()));
    push(timing.step_time_s - timing.dsp_time_s, SupportPhase::ssp, stance, i);
    const Side next = i + 1 < n ? otherSide(plan.steps[static_cast<std::size_t>(i + 1)].side) : stance;
    push(timing.dsp_time_s, SupportPhase::dsp, next, i);
  }
  push(plan.defaults.final_dsp_s, SupportPhase::dsp, intervals_.back().stance, n);
}

SupportState SupportSchedule::at(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration());
  // Intervals are few (2 per step): binary search on the start times.
  auto it = std::upper_bound(intervals_.begin(), intervals_.end(), t,
                             [](double v, const SupportInterval& iv) { return v < iv.t0_s; });
  const auto idx = static_cast<int>(std::max<std::ptrdiff_t>(0, (it - intervals_.begin()) - 1));
  const SupportInterval& iv = intervals_[static_cast<std::size_t>(idx)];
  SupportState s;
  s.phase = iv.phase;
  s.stance = iv.stance;
  s.step = iv.step;
  s.interval = idx;
  s.progress = iv.duration() > 0.0 ? std::clamp((t - iv.t0_s) / iv.duration(), 0.0, 1.0) : 1.0;
  return s;
}

}  // namespace walk::gait
