// COG-height trajectory: constant, terrain-following, or a given profile.
#include "walk/gait/cog_height.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "walk/gait/heel_lift.hpp"
#include "walk/gait/leg_reach.hpp"
#include "walk/gait/zmp_reference_builder.hpp"

namespace walk::gait {

namespace {

constexpr double kStraightLegMargin_m = 0.005;

std::string fmt(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// Lowest overhead underside near the support over [t0, t1]: within `radius` (x and y) of the ZMP
// path, which the COG follows closely. The caller passes the support phase and the DSPs on both
// sides of it: a height change toward this phase's target happens in those DSPs (a descent ends
// at the end of the DSP before, a rise starts at touch-down), so the COG is at the target
// whenever the ZMP is near the obstacle.
double overheadNear(const terrain::Terrain& T, const lqsi::ZmpReference& zmp, double t0, double t1, double radius,
                    double period, double min_headroom) {
  double lowest = std::numeric_limits<double>::infinity();
  // Undersides lower than min_headroom above the probe's support are not something to pass
  // under (the side of a block or step beside the path): only higher ones count.
  auto probe = [&](const Eigen::Vector3d& c) {
    for (int ix = -1; ix <= 1; ++ix) {
      for (int iy = -1; iy <= 1; ++iy) {
        const double x = c.x() + ix * radius, y = c.y() + iy * radius;
        const double clearance = T.overheadClearance(x, y, c.z() + 0.005);
        if (clearance > T.groundHeight(x, y, c.z() + 0.005) + min_headroom) lowest = std::min(lowest, clearance);
      }
    }
  };
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / period)));
  for (int k = 0; k <= n; ++k) probe(zmp.position(t0 + (t1 - t0) * k / n));
  return lowest;
}

}  // namespace

namespace {

// terrainCogTargets, and in *lift_off the targets capped by the lift-off legs only (stance and
// trailing at the start of each SSP; the landing leg's cap left out).
std::vector<double> terrainCogTargetsImpl(const FootstepPlan& plan, const SupportSchedule& schedule,
                                          const Footholds& footholds, const lqsi::ZmpReference& zmp,
                                          const GaitLimits& L_model, const CogHeightOptions& o,
                                          const CogXyPath& cog_xy, const HeelLiftOptions* heel_lift,
                                          std::vector<double>* lift_off) {
  GaitLimits L = L_model;
  if (o.reach_cap_fraction > 0.0) L.max_hip_to_sole_m = o.reach_cap_fraction * L.leg_length_m;
  const auto& iv = schedule.intervals();
  const double radius = o.body_radius_m >= 0.0 ? o.body_radius_m : L.hip_width_m;
  const int n_steps = static_cast<int>(plan.steps.size());
  std::vector<double> targets(iv.size(), std::numeric_limits<double>::quiet_NaN());
  if (lift_off) lift_off->assign(iv.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < iv.size(); ++j) {
    const SupportInterval& s = iv[j];
    const bool standing = s.step < 0 || s.step >= n_steps;
    if (!standing && s.phase != SupportPhase::ssp) continue;
    const auto& feet = footholds[static_cast<std::size_t>(s.step < 0 ? 0 : std::min(s.step, n_steps))];
    double ground = 0.0, nominal = plan.cog_height.height_m;
    double stance_ground = 0.0;  // the minimum COG height is checked above the stance sole
    if (standing) {
      ground = 0.5 * (soleCenter(L, Side::Left, feet[0]).z() + soleCenter(L, Side::Right, feet[1]).z());
      stance_ground = ground;
    } else {
      ground = soleCenter(L, s.stance, feet[static_cast<std::size_t>(index(s.stance))]).z();
      stance_ground = ground;
      if (o.step_down_over_higher_foot) {
        const Side sw = otherSide(s.stance);
        ground = std::max(ground, soleCenter(L, sw, feet[static_cast<std::size_t>(index(sw))]).z());
      }
      if (plan.steps[static_cast<std::size_t>(s.step)].cog_height_m) {
        nominal = *plan.steps[static_cast<std::size_t>(s.step)].cog_height_m;
      }
    }
    // The support phase and the DSPs on either side of it.
    const double t0 = j > 0 ? iv[j - 1].t0_s : s.t0_s, t1 = j + 1 < iv.size() ? iv[j + 1].t1_s : s.t1_s;
    const double overhead = overheadNear(plan.terrain, zmp, t0, t1, radius, o.sample_period_s,
                                         L.min_cog_height_m);
    double target = ground + nominal;
    // Over the higher foot (step_down_over_higher_foot): still kStraightLegMargin_m under the
    // straight-leg COG height above the stance sole (the range every sample is checked against),
    // and above the lowest ZMP reference of the SSP, and of the DSP after it where the stance sole
    // is tilted: on a sole tilted down a ramp the ZMP ahead of the sole's centre is lower than it
    // (15.4 degrees: the campaign's envelope_adult index 27 was refused, c_z - p_z 0.767 > 0.765 m),
    // and the DSP off it moves the ZMP down the ramp while the COG still descends (index 3, 13.9
    // degrees). A flat sole's ZMP is at its height, so flat ground and stairs keep the stance sole's.
    if (ground > stance_ground) {
      double floor_z = stance_ground;
      if (!standing) {
        const Pose& S = feet[static_cast<std::size_t>(index(s.stance))];
        const bool tilted = S.R(2, 2) < std::cos(1e-3);
        const double t_end = tilted && j + 1 < iv.size() ? iv[j + 1].t1_s : s.t1_s;
        const int n = std::max(1, static_cast<int>(std::ceil((t_end - s.t0_s) / 0.01)));
        for (int k = 0; k <= n; ++k) floor_z = std::min(floor_z, zmp.position(s.t0_s + (t_end - s.t0_s) * k / n).z());
      }
      if (floor_z > stance_ground - 1e-6) floor_z = stance_ground;
      target = std::min(target, floor_z + L.max_cog_height_m - kStraightLegMargin_m);
    }
    const double roof = overhead - L.top_above_cog_m - o.head_margin_m;
    if (roof < target) {
      target = roof;
      if (target - stance_ground < L.min_cog_height_m) {
        throw PlanError(s.step < n_steps ? s.step : -1,
                        (s.step < 0 ? std::string("initial stance") : s.step >= n_steps ? std::string("final stance")
                                                                                     : "step " + std::to_string(s.step)) +
                            ": an overhead obstacle at " + fmt(overhead) + " m leaves the COG " + fmt(target - stance_ground) +
                            " m above the ground, below the robot's minimum of " + fmt(L.min_cog_height_m) + " m");
      }
    }
    if (!standing && cog_xy) {
      // Reach cap: the legs supporting at lift-off (stance, trailing) and at touch-down (stance,
      // landing), the COG over its path at those instants.
      const auto i = static_cast<std::size_t>(s.step);
      const Side st = s.stance, sw = otherSide(st);
      const Pose& S = feet[static_cast<std::size_t>(index(st))];
      const Pose A_flat = feet[static_cast<std::size_t>(index(sw))];
      const double phi0 = !heel_lift ? 0.0
                          : j > 0    ? dspHeelLift(*heel_lift, L, A_flat, S, zmp, iv[j - 1]).lift_off_pitch_rad
                                     : liftOffHeelPitch(*heel_lift, L, A_flat, S);
      const Pose A = heelLiftPose(A_flat, phi0, L.foot_max_S.x());
      const Pose& B = footholds[i + 1][static_cast<std::size_t>(index(sw))];
      auto meanYaw = [](const Pose& a, const Pose& b) {
        const double ya = headingOf(a.R), yb = headingOf(b.R);
        return std::atan2(std::sin(ya) + std::sin(yb), std::cos(ya) + std::cos(yb));
      };
      const double yaw0 = meanYaw(S, A), yaw1 = meanYaw(S, B);
      const struct {
        const Pose* X;
        Side leg;
        double t, yaw;
        const char* role;
      } legs[4] = {{&S, st, s.t0_s, yaw0, "stance"}, {&A, sw, s.t0_s, yaw0, "trailing"},
                   {&S, st, s.t1_s, yaw1, "stance"}, {&B, sw, s.t1_s, yaw1, "landing"}};
      for (const auto& g : legs) {
        if (lift_off && &g == &legs[2]) (*lift_off)[j] = target;
        const double cap = maxCogHeightForReach(L, g.leg, g.X->p, cog_xy(g.t), g.yaw);
        if (cap >= target) continue;
        target = cap;
        if (target - stance_ground < L.min_cog_height_m) {
          throw PlanError(s.step, "step " + std::to_string(s.step) + ": the " + g.role + " " + sideName(g.leg) +
                                      " foot is within the leg's reach (hip-to-sole <= " + fmt(L.max_hip_to_sole_m) +
                                      " m) only with the COG at most " +
                                      (std::isfinite(cap) ? fmt(target - stance_ground) + " m" : std::string("-inf")) +
                                      " above the ground, below the robot's minimum of " + fmt(L.min_cog_height_m) +
                                      " m (shorter or lower steps)");
        }
      }
    }
    targets[j] = target;
    if (lift_off && std::isnan((*lift_off)[j])) (*lift_off)[j] = target;
  }
  return targets;
}

}  // namespace

std::vector<double> terrainCogTargets(const FootstepPlan& plan, const SupportSchedule& schedule,
                                      const Footholds& footholds, const lqsi::ZmpReference& zmp,
                                      const GaitLimits& L, const CogHeightOptions& o, const CogXyPath& cog_xy,
                                      const HeelLiftOptions* heel_lift) {
  return terrainCogTargetsImpl(plan, schedule, footholds, zmp, L, o, cog_xy, heel_lift, nullptr);
}

CogHeightTrajectory buildCogHeight(const FootstepPlan& plan, const SupportSchedule& schedule,
                                   const Footholds& footholds, const lqsi::ZmpReference& zmp,
                                   const GaitLimits& L, const CogHeightOptions& o, const CogXyPath& cog_xy, const HeelLiftOptions* heel_lift) {
  const CogHeightSpec& spec = plan.cog_height;
  const double duration = schedule.duration();
  const auto& iv = schedule.intervals();
  const int n_steps = static_cast<int>(plan.steps.size());
  CogHeightTrajectory cz(0.0);
  if (spec.mode == CogHeightMode::constant) {
    const auto& feet = footholds.front();
    const double ground = 0.5 * (soleCenter(L, Side::Left, feet[0]).z() + soleCenter(L, Side::Right, feet[1]).z());
    cz = CogHeightTrajectory(ground + spec.height_m);
    cz.hold(duration);
  } else if (spec.mode == CogHeightMode::profile) {
    const auto& pts = spec.profile;
    cz = CogHeightTrajectory(pts.front().second);
    if (pts.front().first > 0.0) cz.hold(pts.front().first);
    for (std::size_t k = 1; k < pts.size(); ++k) cz.moveTo(pts[k].second, pts[k].first - std::max(0.0, pts[k - 1].first));
    if (cz.duration() < duration) cz.hold(duration - cz.duration());
  } else {
    std::vector<double> lift_off;
    const std::vector<double> targets =
        terrainCogTargetsImpl(plan, schedule, footholds, zmp, L, o, cog_xy, heel_lift, &lift_off);
    // With landing_descent_in_ssp an SSP starts at its lift-off target and descends to its
    // (landing-capped) target within the SSP; otherwise both are the target.
    const std::vector<double>& start_targets = o.landing_descent_in_ssp ? lift_off : targets;
    // Transitions between consecutive targets, each at the DSP between them.
    cz = CogHeightTrajectory(targets.front());
    double t = 0.0;  // end of the curve built so far
    std::size_t prev = 0;
    for (std::size_t j = 1; j < iv.size(); ++j) {
      if (std::isnan(targets[j])) continue;
      // DSP between interval prev and j: the interval before j (or prev itself for the initial DSP).
      const SupportInterval& dsp = (j - 1 > prev || iv[prev].phase == SupportPhase::ssp) ? iv[j - 1] : iv[prev];
      const double from = cz.endValue(), to = start_targets[j];  // targets[prev] unless its SSP descent was skipped
      if (to != from) {
        const double d_prev = iv[prev].phase == SupportPhase::ssp ? 0.5 * iv[prev].duration() : 0.0;
        const double d_next = iv[j].phase == SupportPhase::ssp ? 0.5 * iv[j].duration() : iv[j].duration();
        const double D_want = std::max(spec.smoothing_s, dsp.duration());
        double start = 0.0, D = 0.0;
        if (to > from) {  // rise: starts at touch-down
          D = std::min(D_want, dsp.duration() + d_next);
          start = dsp.t0_s;
        } else {  // descent: ends at the end of the DSP
          D = std::min(D_want, dsp.duration() + d_prev);
          start = dsp.t1_s - D;
        }
        start = std::max(start, t);
        if (start > t) cz.hold(start - t);
        cz.moveTo(to, D);
        t = start + D;
      }
      if (targets[j] < to && iv[j].phase == SupportPhase::ssp) {
        // Descent within the SSP, ending at touch-down: over max(smoothing_s, half the SSP),
        // at most the SSP.
        const double D = std::min(iv[j].duration(), std::max(spec.smoothing_s, 0.5 * iv[j].duration()));
        const double start = std::max(iv[j].t1_s - D, t);
        if (iv[j].t1_s - start > 1e-9) {  // else the move into the SSP took all of it: held there
          if (start > t) cz.hold(start - t);
          cz.moveTo(targets[j], iv[j].t1_s - start);
          t = iv[j].t1_s;
        }
      }
      prev = j;
    }
    if (t < duration) cz.hold(duration - t);
  }

  // c_z - p_z within the robot's range, and the robot's top under any overhead object above
  // the ZMP, at every sample period (before any solving).
  const double period = 0.01;
  const int n = static_cast<int>(std::ceil(duration / period));
  for (int k = 0; k <= n; ++k) {
    const double tk = std::min(duration, k * period);
    const Eigen::Vector3d p = zmp.position(tk);
    const double c = cz.position(tk);
    const double h = c - p.z();
    const SupportState st = schedule.at(tk);
    const int step = st.step >= n_steps ? -1 : st.step;
    const std::string who = st.step < 0 ? "initial stance" : st.step >= n_steps ? "final stance" : "step " + std::to_string(st.step);
    const double roof = plan.terrain.overheadClearance(p.x(), p.y(), p.z() + 0.005);
    if (c + L.top_above_cog_m >= roof) {
      throw PlanError(step, who + ": at t = " + fmt(tk) + " s the robot's top (" + fmt(c + L.top_above_cog_m) +
                                " m) would hit an overhead obstacle at " + fmt(roof) + " m (cog_height mode '" +
                                cogHeightModeName(spec.mode) + "'; mode 'terrain' lowers the COG under it)");
    }
    if (h < L.min_cog_height_m || h > L.max_cog_height_m) {
      throw PlanError(step, who + ": COG height c_z - p_z = " + fmt(h) + " m at t = " + fmt(tk) + " s (" +
                                (st.phase == SupportPhase::ssp ? "single" : "double") + " support, the ZMP at z " +
                                fmt(p.z()) + " m) is outside the robot's range [" + fmt(L.min_cog_height_m) + ", " +
                                fmt(L.max_cog_height_m) + "] m (cog_height mode '" + cogHeightModeName(spec.mode) +
                                "')");
    }
  }
  return cz;
}

}  // namespace walk::gait
