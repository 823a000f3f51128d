// Re-timing a walk so that every joint keeps its velocity limit (velocity_time_scaling.hpp).
#include "walk/gait/velocity_time_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace walk::gait {

std::string JointSpeedPeak::describe(const Model& model) const {
  if (q_index < 0) return "no joint with a rated velocity limit moved";
  char buf[240];
  std::snprintf(buf, sizeof buf, "joint '%s' at sample %zu (t = %.3f s): %.2f rad/s, limit %.2f rad/s",
                model.bodies[static_cast<std::size_t>(Model::bodyOfQ(q_index))].joint_name.c_str(), sample, t_s,
                speed_rad_s, limit_rad_s);
  return buf;
}

namespace {

// The fastest joint at sample k (from sample k - 1) relative to its rated limit; ratio 0 when no
// joint with a rated limit moved or the samples have no time between them.
// counted: per q index, whether it is measured (empty: every joint).
// |q_k(j) - q_{k-1}(j)| / dt; 0 outside the walk or without time between the samples.
double jointSpeed(const WalkPlan& walk, std::size_t k, Eigen::Index j) {
  if (k == 0 || k >= std::min(walk.q.size(), walk.t_s.size())) return 0.0;
  const double dt_s = walk.t_s[k] - walk.t_s[k - 1];
  if (!(dt_s > 0.0) || j >= walk.q[k].size() || j >= walk.q[k - 1].size()) return 0.0;
  return std::abs(walk.q[k](j) - walk.q[k - 1](j)) / dt_s;
}

JointSpeedPeak samplePeak(const Model& model, const WalkPlan& walk, std::size_t k, const std::vector<char>& counted,
                          double jump_factor = 0.0) {
  JointSpeedPeak peak;
  const double dt_s = walk.t_s[k] - walk.t_s[k - 1];
  if (!(dt_s > 0.0)) return peak;
  const Eigen::Index nq = std::min<Eigen::Index>(walk.q[k].size(), walk.q[k - 1].size());
  for (Eigen::Index j = 0; j < nq && j < model.nq(); ++j) {
    if (!counted.empty() && (static_cast<std::size_t>(j) >= counted.size() || !counted[static_cast<std::size_t>(j)])) continue;
    if (jump_factor > 0.0) {
      const double v = jointSpeed(walk, k, j);
      if (v > jump_factor * std::max(jointSpeed(walk, k - 1, j), jointSpeed(walk, k + 1, j))) continue;  // a jump
    }
    const double limit =
        model.bodies[static_cast<std::size_t>(Model::bodyOfQ(static_cast<int>(j)))].limits.velocity_max_rad_s;
    if (!(limit > 0.0) || velocityLooksLikePlaceholder(limit)) continue;
    const double speed = std::abs(walk.q[k](j) - walk.q[k - 1](j)) / dt_s;
    if (speed / limit > peak.ratio) {
      peak.ratio = speed / limit;
      peak.q_index = static_cast<int>(j);
      peak.sample = k;
      peak.t_s = walk.t_s[k];
      peak.speed_rad_s = speed;
      peak.limit_rad_s = limit;
    }
  }
  return peak;
}

std::vector<char> countedMask(const Model& model, const std::vector<int>& counted) {
  std::vector<char> mask;
  if (counted.empty()) return mask;
  mask.assign(static_cast<std::size_t>(model.nq()), 0);
  for (int i : counted)
    if (i >= 0 && i < model.nq()) mask[static_cast<std::size_t>(i)] = 1;
  return mask;
}

JointSpeedPeak walkPeak(const Model& model, const WalkPlan& walk, const std::vector<char>& mask, double jump_factor = 0.0) {
  JointSpeedPeak peak;
  const std::size_t n = std::min(walk.q.size(), walk.t_s.size());
  for (std::size_t k = 1; k < n; ++k) {
    const JointSpeedPeak here = samplePeak(model, walk, k, mask, jump_factor);
    if (here.ratio > peak.ratio) peak = here;
  }
  return peak;
}

}  // namespace

JointSpeedPeak jointSpeedPeak(const Model& model, const WalkPlan& walk, const std::vector<int>& counted) {
  return walkPeak(model, walk, countedMask(model, counted));
}

std::vector<int> legJointIndices(const Model& model) {
  std::vector<int> out;
  if (!model.hasLegs()) return out;
  for (const Leg& leg : model.legs)
    for (int body : leg.body) out.push_back(Model::qIndex(body));
  return out;
}

FootstepPlan timeScaledPlan(const FootstepPlan& plan, double factor) {
  if (!std::isfinite(factor) || !(factor > 0.0))
    throw std::invalid_argument("timeScaledPlan: the factor must be finite and > 0");
  FootstepPlan out = plan;
  out.defaults.step_time_s *= factor;
  out.defaults.dsp_time_s *= factor;
  out.defaults.initial_dsp_s *= factor;
  out.defaults.final_dsp_s *= factor;
  for (FootstepPlanStep& s : out.steps) {
    if (s.step_time_s) *s.step_time_s *= factor;
    if (s.dsp_time_s) *s.dsp_time_s *= factor;
  }
  out.cog_height.smoothing_s *= factor;
  for (auto& knot : out.cog_height.profile) knot.first *= factor;
  return out;
}

FootstepPlan phaseScaledPlan(const FootstepPlan& plan, const std::vector<double>& phase_scale) {
  const std::size_t n = plan.steps.size();
  if (phase_scale.size() != n + 2)
    throw std::invalid_argument("phaseScaledPlan: " + std::to_string(phase_scale.size()) +
                                " factors for a plan of " + std::to_string(n) + " steps (expected steps + 2)");
  double largest = 0.0;
  for (double f : phase_scale) {
    if (!std::isfinite(f) || !(f > 0.0))
      throw std::invalid_argument("phaseScaledPlan: every factor must be finite and > 0");
    largest = std::max(largest, f);
  }
  if (plan.cog_height.mode == CogHeightMode::profile) return timeScaledPlan(plan, largest);
  FootstepPlan out = plan;
  out.defaults.initial_dsp_s *= phase_scale.front();
  out.defaults.final_dsp_s *= phase_scale.back();
  for (std::size_t i = 0; i < n; ++i) {
    const StepTiming t = plan.timing(i);
    out.steps[i].step_time_s = t.step_time_s * phase_scale[i + 1];
    out.steps[i].dsp_time_s = t.dsp_time_s * phase_scale[i + 1];
  }
  return out;
}

namespace {

double planDuration(const FootstepPlan& p) {
  double d = p.defaults.initial_dsp_s + p.defaults.final_dsp_s;
  for (std::size_t i = 0; i < p.steps.size(); ++i) d += p.timing(i).step_time_s;
  return d;
}

// The largest speed / limit ratio in each phase (phase index = GaitSample::step + 1).
std::vector<double> phasePeakRatios(const Model& model, const GaitTrajectory& gait, const WalkPlan& walk,
                                    std::size_t phases, const std::vector<char>& mask, double jump_factor) {
  std::vector<double> out(phases, 0.0);
  const std::size_t n = std::min({walk.q.size(), walk.t_s.size(), gait.samples.size()});
  for (std::size_t k = 1; k < n; ++k) {
    const long phase = static_cast<long>(gait.samples[k].step) + 1;
    if (phase < 0 || phase >= static_cast<long>(phases)) continue;
    double& r = out[static_cast<std::size_t>(phase)];
    r = std::max(r, samplePeak(model, walk, k, mask, jump_factor).ratio);
  }
  return out;
}

}  // namespace

VelocityTimedWalk planWithinJointVelocityLimits(const Model& model, const FootstepPlan& plan,
                                                const MakeWalk& make_walk,
                                                const VelocityTimeScalingOptions& options) {
  if (!(options.target_ratio > 0.0 && options.target_ratio <= 1.0))
    throw std::invalid_argument("VelocityTimeScalingOptions::target_ratio must be in (0, 1]");
  const std::size_t phases = plan.steps.size() + 2;
  const std::vector<char> mask = countedMask(model, options.counted_joints);
  const double requested_s = planDuration(plan);
  VelocityTimedWalk out;
  std::vector<double> scale(phases, 1.0);
  std::vector<double> followed = scale;  // the last timing the IK followed
  bool backed_off = false;
  std::string first_peak;
  const int max_passes = std::max(1, options.max_passes);
  for (int pass = 0; pass < max_passes; ++pass) {
    out.plan = pass == 0 ? plan : phaseScaledPlan(plan, scale);
    std::pair<GaitTrajectory, WalkPlan> made = make_walk(out.plan);
    out.gait = std::move(made.first);
    out.walk = std::move(made.second);
    out.phase_scale = scale;
    out.time_scale = planDuration(out.plan) / requested_s;
    out.steps_re_timed = static_cast<int>(std::count_if(scale.begin(), scale.end(), [](double f) { return f > 1.0; }));
    out.passes = pass + 1;
    if (!out.walk.success) {
      // A re-timed walk the IK cannot follow (its slower steps move the COG further, near a joint
      // limit): back off halfway towards the last timing the IK followed, once per pass.
      if (pass > 0 && !backed_off) {
        for (std::size_t p = 0; p < phases; ++p) scale[p] = std::sqrt(scale[p] * followed[p]);
        backed_off = true;
        continue;
      }
      out.within_limits = false;
      out.message = pass > 0 ? first_peak + "; re-timed for it, the IK failed at " + out.walk.message
                             : "IK failed at " + out.walk.message;
      return out;
    }
    followed = scale;
    backed_off = false;
    out.peak = walkPeak(model, out.walk, mask, options.jump_factor);
    out.peak.sample *= std::max<std::size_t>(1, options.sample_stride);
    if (pass == 0) first_peak = out.peak.describe(model) + " at the requested timing";
    if (out.peak.ratio <= 1.0) {
      out.within_limits = true;
      out.message.clear();
      return out;
    }
    out.within_limits = false;
    char buf[200];
    if (pass + 1 == max_passes) {
      std::snprintf(buf, sizeof buf, " (after %d plans)", pass + 1);
      out.message = out.peak.describe(model) + buf;
      return out;
    }
    const std::vector<double> ratio = phasePeakRatios(model, out.gait, out.walk, phases, mask, options.jump_factor);
    for (std::size_t p = 0; p < phases; ++p) {
      if (ratio[p] <= 1.0) continue;
      const double next = scale[p] * ratio[p] / options.target_ratio;
      if (next > options.max_time_scale) {
        std::snprintf(buf, sizeof buf, "; keeping it would slow %s by %.2fx, beyond the allowed %.2fx",
                      p == 0 ? "the initial DSP" : p + 1 == phases ? "the final DSP"
                                                              : ("step " + std::to_string(p - 1)).c_str(),
                      next, options.max_time_scale);
        out.message = out.peak.describe(model) + buf;
        return out;
      }
      scale[p] = next;
    }
  }
  return out;
}

}  // namespace walk::gait
