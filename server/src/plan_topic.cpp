#include "walk/server/plan_topic.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace walk::server {

PlanInfo planInfo(const PlanSnapshot& s) {
  PlanInfo p;
  p.t_s = s.t0_s;
  p.plan_id = s.plan_id;
  p.revision = s.revision;
  p.kind = s.kind;
  p.replanned = s.replanned;
  p.start_s = p.end_s = s.t0_s;
  p.X_WSoleInitial = s.X_WSoleStanding;
  if (!s.gait || s.gait->samples.empty()) return p;
  const gait::GaitTrajectory& g = *s.gait;
  const int n_steps = static_cast<int>(s.sides.size());
  if (static_cast<int>(g.footholds.size()) < n_steps + 1)
    throw std::invalid_argument("plan topic: the gait has " + std::to_string(g.footholds.size()) + " footholds for " +
                                std::to_string(n_steps) + " steps");
  const auto& samples = g.samples;
  const std::size_t n = samples.size();
  p.start_s = s.t0_s + samples.front().t_s;
  p.end_s = s.t0_s + samples.back().t_s;
  if (!g.footholds.empty()) p.X_WSoleInitial = g.footholds.front();
  p.footsteps.resize(static_cast<std::size_t>(n_steps));
  for (int i = 0; i < n_steps; ++i) {
    PlannedFootstep& f = p.footsteps[static_cast<std::size_t>(i)];
    f.side = s.sides[static_cast<std::size_t>(i)];
    f.X_WSole = g.footholds[static_cast<std::size_t>(i + 1)][f.side];
    f.lift_off_s = f.touch_down_s = f.transfer_end_s = p.end_s;
  }
  // One pass over the samples: phase runs and each step's times.
  std::vector<bool> lifted(static_cast<std::size_t>(n_steps), false), landed(static_cast<std::size_t>(n_steps), false),
      ended(static_cast<std::size_t>(n_steps), false);
  std::size_t run = 0;
  for (std::size_t k = 0; k <= n; ++k) {
    const bool boundary = k == n || samples[k].phase != samples[run].phase || samples[k].stance != samples[run].stance ||
                          samples[k].step != samples[run].step;
    if (boundary) {
      const gait::GaitSample& a = samples[run];
      p.phases.push_back({static_cast<std::uint8_t>(a.phase == gait::SupportPhase::ssp ? 1 : 0),
                          static_cast<std::uint8_t>(index(a.stance)), a.step, s.t0_s + a.t_s,
                          s.t0_s + (k < n ? samples[k].t_s : samples.back().t_s)});
      run = k;
    }
    if (k == n) break;
    const gait::GaitSample& x = samples[k];
    const double t = s.t0_s + x.t_s;
    // Every step before the sample's step has ended its DSP.
    for (int i = 0; i < std::min(x.step, n_steps); ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (ended[u]) continue;
      ended[u] = true;
      p.footsteps[u].transfer_end_s = t;
      if (!landed[u]) {
        landed[u] = true;
        p.footsteps[u].touch_down_s = t;
      }
      if (!lifted[u]) {
        lifted[u] = true;
        p.footsteps[u].lift_off_s = t;
      }
    }
    if (x.step < 0 || x.step >= n_steps) continue;
    const auto u = static_cast<std::size_t>(x.step);
    if (x.phase == gait::SupportPhase::ssp && !lifted[u]) {
      lifted[u] = true;
      p.footsteps[u].lift_off_s = t;
    }
    if (x.phase == gait::SupportPhase::dsp && lifted[u] && !landed[u]) {
      landed[u] = true;
      p.footsteps[u].touch_down_s = t;
    }
  }
  return p;
}

}  // namespace walk::server
