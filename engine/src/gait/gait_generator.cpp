// Footstep plan -> sampled gait targets, horizontal COG by the LQSI (chapter 4).
#include "walk/gait/gait_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "walk/gait/heel_lift.hpp"
#include "walk/gait/leg_reach.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/zmp_reference_builder.hpp"
#include "walk/lqsi/zmp_reference.hpp"

namespace walk::gait {

GaitGenerator::GaitGenerator(GaitLimits limits, GaitOptions options)
    : limits_(std::move(limits)), options_(std::move(options)) {}

GaitTrajectory GaitGenerator::generate(const FootstepPlan& plan) const {
  if (plan.cog_height.mode == CogHeightMode::optimised) {
    throw PlanError(-1, "cog_height: mode 'optimised' is a request the gait cannot resolve: turn it into a profile with "
                        "walk::cog_opt::resolveOptimisedHeight (cz database) before generating the gait");
  }
  validatePlan(plan, limits_);
  const double dt = options_.lqsi.dt_s;
  GaitTrajectory out;
  out.dt_s = dt;
  out.schedule = SupportSchedule(plan);
  out.footholds = resolveFootholds(plan, initialFeet(plan, limits_));
  const lqsi::ZmpReference zmp = buildZmpReference(out.schedule, out.footholds, limits_, options_.zmp_shift);
  // Swing trajectories, one per step.
  const HeelLiftOptions& hl = options_.heel_lift;
  const double toe_x = limits_.foot_max_S.x();
  std::vector<SwingTrajectory> swings;
  swings.reserve(plan.steps.size());
  // Per step: where in the DSP before it (fraction u0 of that DSP) the trailing heel starts to rise.
  std::vector<double> lift_u0(plan.steps.size(), 1.0 - hl.dsp_fraction);
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const Side side = plan.steps[i].side;
    const Pose& X0 = out.footholds[i][static_cast<std::size_t>(index(side))];
    const Pose& X1 = out.footholds[i + 1][static_cast<std::size_t>(index(side))];
    const Pose& X_stance = out.footholds[i][static_cast<std::size_t>(index(otherSide(side)))];
    const SupportInterval& ssp = out.schedule.intervals()[static_cast<std::size_t>(out.schedule.sspOfStep(static_cast<int>(i)))];
    const double h = plan.timing(i).swing_height_m;
    const double top = swingFollowsSlope(X0, X1, options_.swing)
                           ? swingLiftAboveLine(plan.terrain, limits_, side, X0, X1, h, options_.swing)
                           : swingTopHeight(plan.terrain, limits_, side, X0, X1, h, options_.swing);
    ToeOff toe;
    toe.toe_x_m = toe_x;
    const int ssp_index = out.schedule.sspOfStep(static_cast<int>(i));
    const DspHeelLift lift = ssp_index > 0 ? dspHeelLift(hl, limits_, X0, X_stance, zmp,
                                                         out.schedule.intervals()[static_cast<std::size_t>(ssp_index - 1)])
                                           : DspHeelLift{liftOffHeelPitch(hl, limits_, X0, X_stance), 1.0 - hl.dsp_fraction};
    if (liftOffHeelPitch(hl, limits_, X0, X_stance) > 0.0) {
      toe.start_pitch_rad = lift.lift_off_pitch_rad;  // 0: lifts off flat, the heel rises in the swing
      lift_u0[i] = lift.start_fraction;
      toe.pitch_rad = hl.after_zmp_passes_toe && lift.lift_off_pitch_rad <= 0.0 && !hl.swing_lift_after_flat_lift_off
                          ? 0.0
                          : swingPeakHeelPitch(hl, lift.lift_off_pitch_rad);
      toe.peak_fraction = hl.peak_fraction;
      toe.end_fraction = hl.end_fraction;
    }
    SwingOptions swing = options_.swing;
    swing.descent_fraction =
        swingDescentFraction(plan.terrain, limits_, side, X0, X1, ssp.duration(), top, swing, &swing.horizontal_end_fraction);
    swings.emplace_back(X0, X1, ssp.duration(), top, swing, toe);
  }

  // Reference samples, padded at the end so the LQSI plan ends at rest (section 4.4.1).
  const double duration = out.schedule.duration();
  const int n = static_cast<int>(std::lround(duration / dt));
  const int pad = static_cast<int>(std::lround(options_.end_padding_s / dt));
  const int total = n + pad;
  std::vector<double> rx(static_cast<std::size_t>(total + 1)), ry(rx.size()), rz(rx.size()), czs(rx.size());
  for (int k = 0; k <= total; ++k) {
    const double t = std::min(k * dt, duration);
    const Eigen::Vector3d p = zmp.position(t);
    rx[static_cast<std::size_t>(k)] = p.x();
    ry[static_cast<std::size_t>(k)] = p.y();
    rz[static_cast<std::size_t>(k)] = p.z();
  }
  lqsi::LqsiParams params = options_.lqsi;
  lqsi::LqsiController lq(params, total);
  const Eigen::Vector3d x0(rx[0], 0.0, rx[0]), y0(ry[0], 0.0, ry[0]);
  auto runLqsi = [&](const CogHeightTrajectory& c) {
    for (int k = 0; k <= total; ++k) czs[static_cast<std::size_t>(k)] = c.position(std::min(k * dt, duration));
    const lqsi::ReferenceWindow window{rx, ry, czs, rz};
    lq.plan(x0, y0, window);
  };
  // Terrain mode: the COG-height targets are capped for the legs' reach at the lift-off and
  // touch-down instants (cog_height.hpp); between them (the 9th-degree blends, the COG moving over
  // a step's edge) a supporting leg may still reach farther than the plan-level check allows. Then
  // the cap is tightened by the excess (as a fraction of the leg length, plus 0.5 %) and the COG
  // height built again, at most kMaxReachPasses times: the COG comes down at steps down or up by
  // itself, and only there (a cap binds only where the terrain changes height).
  constexpr int kMaxReachPasses = 6;
  CogHeightOptions cog_options = options_.cog_height;
  const bool reach_retry = plan.cog_height.mode == CogHeightMode::terrain && limits_.max_hip_to_sole_m > 0.0 &&
                           limits_.reject_hip_to_sole_m > 0.0;
  for (int pass = 0;; ++pass) {
  CogHeightTrajectory cz = buildCogHeight(plan, out.schedule, out.footholds, zmp, limits_, cog_options, {}, &hl);
  runLqsi(cz);
  if (plan.cog_height.mode == CogHeightMode::terrain && limits_.max_hip_to_sole_m > 0.0) {
    // Second pass: the terrain targets capped for the legs' reach, with the hips over the
    // horizontal COG of the first pass (c_z changes it little), then the LQSI again.
    std::vector<Eigen::Vector2d> xy(static_cast<std::size_t>(n + 1));
    for (int k = 0; k <= n; ++k) xy[static_cast<std::size_t>(k)] = Eigen::Vector2d(lq.stateX(k)(0), lq.stateY(k)(0));
    const CogXyPath path = [&xy, dt, n](double t) {
      return xy[static_cast<std::size_t>(std::clamp(static_cast<int>(std::lround(t / dt)), 0, n))];
    };
    cz = buildCogHeight(plan, out.schedule, out.footholds, zmp, limits_, cog_options, path, &hl);
    runLqsi(cz);
  }

  out.lqsi_reference = LqsiReferenceSamples{rx, ry, czs, rz, x0, y0};

  out.samples.resize(static_cast<std::size_t>(n + 1));
  double worst_reach_m = 0.0;
  std::optional<PlanError> reach_error;
  const int n_steps = static_cast<int>(plan.steps.size());
  double prev_yaw = 0.0;
  for (int k = 0; k <= n; ++k) {
    GaitSample& g = out.samples[static_cast<std::size_t>(k)];
    const double t = std::min(k * dt, duration);
    g.t_s = k * dt;
    const SupportState st = out.schedule.at(t);
    g.phase = st.phase;
    g.stance = st.stance;
    g.step = st.step;
    g.phase_progress = st.progress;
    // Feet: the footholds of the current support (in SSP: before the step lands, the swing
    // foot then replaced by its trajectory).
    const int foothold = st.phase == SupportPhase::ssp ? st.step : std::clamp(st.step + 1, 0, n_steps);
    const auto& base = out.footholds[static_cast<std::size_t>(foothold)];
    g.X_WLeftSole = base[0];
    g.X_WRightSole = base[1];
    if (st.phase == SupportPhase::ssp) {
      const SupportInterval& iv = out.schedule.intervals()[static_cast<std::size_t>(st.interval)];
      const SwingTrajectory& sw = swings[static_cast<std::size_t>(st.step)];
      const SwingTrajectory::State s = sw.at(t - iv.t0_s);
      const Side swing = otherSide(st.stance);
      (swing == Side::Left ? g.X_WLeftSole : g.X_WRightSole) = s.X_WSole;
      (swing == Side::Left ? g.v_WLeftSole : g.v_WRightSole) = s.v_WSole;
      (swing == Side::Left ? g.w_WLeftSole : g.w_WRightSole) = s.w_WSole;
      g.heel_lift_rad[static_cast<std::size_t>(index(swing))] = sw.toeOffPitch(t - iv.t0_s);
    } else if (st.step + 1 < n_steps) {
      // DSP before step st.step + 1: its swing foot (the trailing one, not the stance) may lift
      // its heel about the toe line before lift-off.
      const SwingTrajectory& next = swings[static_cast<std::size_t>(st.step + 1)];
      const double phi0 = next.toeOff().start_pitch_rad;
      const SupportInterval& iv = out.schedule.intervals()[static_cast<std::size_t>(st.interval)];
      const double u0 = lift_u0[static_cast<std::size_t>(st.step + 1)], u = (t - iv.t0_s) / iv.duration();
      if (phi0 > 0.0 && u > u0) {
        const double span = 1.0 - u0;
        const double s = lqsi::smoothStep9((u - u0) / span);
        const double ds = lqsi::smoothStep9Derivative((u - u0) / span) / (span * iv.duration());
        const Side trail = otherSide(st.stance);
        const std::size_t ti = static_cast<std::size_t>(index(trail));
        const Pose X_flat = base[ti];
        const Pose X = heelLiftPose(X_flat, phi0 * s, toe_x);
        (trail == Side::Left ? g.X_WLeftSole : g.X_WRightSole) = X;
        // Rotation about the (fixed) toe line: w along the sole's y axis, v = w x (p - p_toe).
        const Eigen::Vector3d w = X_flat.R * Eigen::Vector3d(0.0, phi0 * ds, 0.0);
        const Eigen::Vector3d p_toe = X_flat.p + X_flat.R * Eigen::Vector3d(toe_x, 0.0, 0.0);
        (trail == Side::Left ? g.w_WLeftSole : g.w_WRightSole) = w;
        (trail == Side::Left ? g.v_WLeftSole : g.v_WRightSole) = w.cross(X.p - p_toe);
        g.heel_lift_rad[ti] = phi0 * s;
      }
    }
    // ZMP and COG.
    g.p_WZmpRef = zmp.position(t);
    const Eigen::Vector3d& x = lq.stateX(k);
    const Eigen::Vector3d& y = lq.stateY(k);
    g.p_WZmpModel = Eigen::Vector3d(x(2), y(2), g.p_WZmpRef.z());
    g.p_WCog = Eigen::Vector3d(x(0), y(0), cz.position(t));
    g.v_WCog = Eigen::Vector3d(x(1), y(1), cz.velocity(t));
    const double w2 = lq.omegaSquared(k);
    const double czdd = k > 0 && k < total ? (czs[static_cast<std::size_t>(k + 1)] - 2.0 * czs[static_cast<std::size_t>(k)] +
                                              czs[static_cast<std::size_t>(k - 1)]) / (dt * dt)
                                           : 0.0;
    g.a_WCog = Eigen::Vector3d(w2 * (x(0) - x(2)), w2 * (y(0) - y(2)), czdd);
    // Pelvis heading: circular mean of the feet headings, unwrapped along time.
    const double a = headingOf(g.X_WLeftSole.R), b = headingOf(g.X_WRightSole.R);
    double yaw = std::atan2(std::sin(a) + std::sin(b), std::cos(a) + std::cos(b));
    if (k > 0) yaw = prev_yaw + std::remainder(yaw - prev_yaw, 2.0 * std::numbers::pi);
    g.yaw_WPelvis_rad = prev_yaw = yaw;
    // Plan-level reach check: every supporting leg reaches its sole from the hip that the COG
    // target implies (the IK cannot hold the tasks with a leg beyond it).
    if (limits_.reject_hip_to_sole_m > 0.0) {
      for (Side leg : {Side::Left, Side::Right}) {
        if (st.phase == SupportPhase::ssp && leg != st.stance) continue;
        const double d = hipToSoleDistance(limits_, leg, g.sole(leg).p, g.p_WCog, yaw);
        worst_reach_m = std::max(worst_reach_m, d);
        if (d > limits_.reject_hip_to_sole_m && !reach_error) {
          char buf[320];
          std::snprintf(buf, sizeof buf,
                        "%s: at t = %.3f s the %s leg's hip would be %.4f m from its sole, beyond the leg's reach "
                        "of %.4f m (%.2f x leg length %.4f m) with the COG already lowered for it: take a lower or shorter step",
                        st.step < 0 ? "initial stance" : st.step >= n_steps ? "final stance" : ("step " + std::to_string(st.step)).c_str(),
                        g.t_s, sideName(leg), d, limits_.reject_hip_to_sole_m,
                        limits_.reject_hip_to_sole_m / limits_.leg_length_m, limits_.leg_length_m);
          reach_error.emplace(st.step >= n_steps ? -1 : st.step, buf);
        }
      }
    }
  }
  if (!reach_error) return out;
  // Tighten the reach cap by the excess and build the COG height again (see above).
  const double cap_fraction = cog_options.reach_cap_fraction > 0.0 ? cog_options.reach_cap_fraction
                                                                   : limits_.max_hip_to_sole_m / limits_.leg_length_m;
  const double next_fraction =
      cap_fraction - (worst_reach_m - limits_.reject_hip_to_sole_m) / limits_.leg_length_m - 0.005;
  if (!reach_retry || pass + 1 >= kMaxReachPasses || next_fraction <= 0.5) throw *reach_error;
  cog_options.reach_cap_fraction = next_fraction;
  try {
    (void)buildCogHeight(plan, out.schedule, out.footholds, zmp, limits_, cog_options, {}, &hl);
  } catch (const PlanError&) {
    throw *reach_error;  // lower still is below the robot's minimum COG height: the step is beyond reach
  }
  }
}

void GaitGenerator::replanHorizontalCog(GaitTrajectory& gait, std::span<const Eigen::Vector2d> zmp_shift_m) const {
  const LqsiReferenceSamples& ref = gait.lqsi_reference;
  const std::size_t n = gait.samples.size();
  if (ref.size() < n || n < 2 || ref.cog_z_m.size() != ref.size() || ref.ground_z_m.size() != ref.size() ||
      ref.zmp_y_m.size() != ref.size())
    throw std::invalid_argument("replanHorizontalCog: the gait has " + std::to_string(n) + " samples but an LQSI reference of " +
                                std::to_string(ref.size()) + " (generate it with GaitGenerator::generate)");
  if (zmp_shift_m.size() != n)
    throw std::invalid_argument("replanHorizontalCog: " + std::to_string(zmp_shift_m.size()) +
                                " ZMP shifts for a gait of " + std::to_string(n) + " samples");
  const std::size_t total = ref.size();
  std::vector<double> rx(total), ry(total);
  for (std::size_t k = 0; k < total; ++k) {
    const Eigen::Vector2d& d = zmp_shift_m[std::min(k, n - 1)];
    if (!std::isfinite(d.x()) || !std::isfinite(d.y()))
      throw std::invalid_argument("replanHorizontalCog: ZMP shift of sample " + std::to_string(k) + " is not finite");
    rx[k] = ref.zmp_x_m[k] + d.x();
    ry[k] = ref.zmp_y_m[k] + d.y();
  }
  lqsi::LqsiController lq(options_.lqsi, static_cast<int>(total) - 1);
  lq.plan(ref.x0, ref.y0, lqsi::ReferenceWindow{rx, ry, ref.cog_z_m, ref.ground_z_m});
  for (std::size_t k = 0; k < n; ++k) {
    GaitSample& g = gait.samples[k];
    const Eigen::Vector3d& x = lq.stateX(static_cast<int>(k));
    const Eigen::Vector3d& y = lq.stateY(static_cast<int>(k));
    const double w2 = lq.omegaSquared(static_cast<int>(k));
    g.p_WZmpModel.x() = x(2);
    g.p_WZmpModel.y() = y(2);
    g.p_WCog.x() = x(0);
    g.p_WCog.y() = y(0);
    g.v_WCog.x() = x(1);
    g.v_WCog.y() = y(1);
    g.a_WCog.x() = w2 * (x(0) - x(2));  // (4-5)
    g.a_WCog.y() = w2 * (y(0) - y(2));
  }
}

}  // namespace walk::gait
