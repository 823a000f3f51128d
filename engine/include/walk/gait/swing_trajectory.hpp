// Swing-foot trajectory of one step: from the lift-off sole pose X_start to the landing pose
// X_end over the SSP, with zero velocity (and acceleration) at lift-off and touch-down.
// With tau = t / T in [0, 1] and s(.) the 9th-degree blend of walk::lqsi::smoothStep9:
//   horizontal  p_xy(tau) = p0 + (p1 - p0) s(tau)
//   vertical    rises to z_top over tau in [0, a], stays there, descends to z1 over [1 - a, 1]
//               (each a 9th-degree blend; a = rise_fraction, the descent over
//               [1 - d, 1] with d = descent_fraction, default a), z_top = swing height above the
//               highest terrain under the foot along the straight path (blocks, stairs)
//               With SwingOptions::follow_slope and a tilted start or end sole (a ramp), the
//               vertical is instead z(tau) = z0 + (z1 - z0) s(tau) + H b(tau): the straight
//               line from the start to the end height at the horizontal progress, plus a lift
//               H b(tau) (b rises 0 -> 1 over [0, a], holds, falls back over [1 - a, 1]) with
//               H = swing height above the terrain relative to that line (swingLiftAboveLine):
//               on a uniform ramp the sole keeps the swing height above the surface instead
//               of rising to the plateau above the ramp's highest point
//   orientation R(tau) = R0 exp(s(tau) log(R0^T R1)): yaw turns smoothly and the sole tilts to
//               the surface normal of the landing point (slopes)
//   toe-off     optionally (ToeOff) the sole pitches heel-up about its toe line early in the
//               swing: R(tau) Ry(phi(tau)), the origin moved so that the toe line follows the
//               flat sole's toe path (every point behind the toe rises, none sinks); phi goes
//               from start_pitch_rad (the heel already lifted in the DSP before, heelLiftPose)
//               to pitch_rad over [0, peak_fraction] and back to 0 at end_fraction (9th-degree
//               blends). A trailing foot lifted behind the body then needs less ankle
//               dorsiflexion than a flat sole.
#pragma once

#include <Eigen/Core>

#include "walk/gait/gait_limits.hpp"
#include "walk/model/pose.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::gait {

struct SwingOptions {
  double rise_fraction = 0.35;  // a above: share of the SSP spent rising (and descending), < 0.5
  int path_samples = 24;        // terrain samples along the straight path for z_top
  // On a ramp (a tilted start or end sole) the swing follows the start-to-end line with a lift
  // above it (see above) instead of a plateau at z_top. Flat ground: the same trajectory. Off by
  // default (docs/IK.md "Open": the walk tests turn it on for the slope walks).
  bool follow_slope = false;
  // Share of the SSP spent descending to the landing (plateau swings); <= 0: rise_fraction.
  // rise_fraction + descent_fraction <= 1.
  double descent_fraction = -1.0;
  // Edge clearance at a step down (plateau swings; 0: off): the swing foot of a position-
  // controlled robot runs behind its target by about its velocity x edge_lag_s, so its heel is
  // still over the higher tread when the target heel has passed the edge. The descent is
  // shortened (from rise_fraction in steps of 0.025, to at least min_descent_fraction) until the
  // foot rectangle, grown by edge_margin_m and moved back by edge_lag_s x its velocity, stays
  // edge_clearance_m above every terrain point under it that is higher than the landing
  // (swingDescentFraction). A swing that does not pass over higher terrain near its end keeps the
  // descent of rise_fraction. edge_margin_m must stay below the landing's distance from the edge.
  double edge_lag_s = 0.0;
  double edge_clearance_m = 0.005;
  double edge_margin_m = 0.003;
  double min_descent_fraction = 0.15;
  // Share of the SSP over which the foot moves horizontally (9th-degree blend, then held over its
  // landing); 1: the whole SSP. Where a step down's descent would be shortened below
  // rise_fraction (above), swingDescentFraction tries the horizontal motion ending earlier, in
  // steps of 0.05 down to min_horizontal_end_fraction (1: never), so that the lagged foot is past
  // the edge sooner and the descent keeps its length: a descent of 0.25 of a 0.4 s SSP from 4.7 cm
  // above the landing peaks at 1.2 m/s, and the servo-lagged foot hits the lower tread with it.
  double horizontal_end_fraction = 1.0;
  double min_horizontal_end_fraction = 1.0;
};

// True when the swing from X_start to X_end follows the slope line (SwingOptions::follow_slope
// and a start or end sole whose z axis is not vertical).
bool swingFollowsSlope(const Pose& X_start, const Pose& X_end, const SwingOptions& options = {});

// The lift H above the straight start-to-end line (position and orientation interpolated with
// the path parameter) at which every corner of the foot rectangle is swing_height_m above the
// terrain under it, at every sample of the path; >= swing_height_m.
double swingLiftAboveLine(const terrain::Terrain& terrain, const GaitLimits& limits, Side side,
                          const Pose& X_start, const Pose& X_end, double swing_height_m,
                          const SwingOptions& options = {});

// The top height of the sole origin: swing_height_m above the highest of the start, the end
// and the terrain under the foot rectangle (corners and centre) along the straight path, plus
// how far a tilted sole's corners reach below its origin.
double swingTopHeight(const terrain::Terrain& terrain, const GaitLimits& limits, Side side,
                      const Pose& X_start, const Pose& X_end, double swing_height_m,
                      const SwingOptions& options = {});

// The descent fraction of a plateau swing from X_start to X_end over duration_s at top_z_m with
// SwingOptions::edge_lag_s (see there): rise_fraction when edge_lag_s <= 0 or the swing follows
// the slope, else the largest of rise_fraction, rise_fraction - 0.025, ... (>= min_descent_fraction)
// whose lagged foot clears the terrain above the landing by edge_clearance_m; the smallest
// when none does. No allocation.
// With horizontal_end_fraction_out: the horizontal end fraction chosen with it (see
// SwingOptions::min_horizontal_end_fraction; options.horizontal_end_fraction when it is not tried).
double swingDescentFraction(const terrain::Terrain& terrain, const GaitLimits& limits, Side side,
                            const Pose& X_start, const Pose& X_end, double duration_s, double top_z_m,
                            const SwingOptions& options = {}, double* horizontal_end_fraction_out = nullptr);

// Heel-up pitch of the swing sole about its toe line (see above). pitch_rad = 0: a flat sole.
struct ToeOff {
  double start_pitch_rad = 0.0; // heel-up pitch at lift-off (raised during the DSP before)
  double pitch_rad = 0.0;       // peak heel-up pitch about the sole's y axis (>= start_pitch_rad)
  double toe_x_m = 0.0;         // toe line: x of the foot's front edge in the sole frame
  double peak_fraction = 0.25;  // of the SSP, when the pitch peaks
  double end_fraction = 0.6;    // of the SSP, when the sole is back to the unpitched orientation
};

// Heel lift of a trailing foot (toe-off): a swing foot that lifts off more than
// min_behind_fraction x foot length behind the stance foot (in the stance sole frame) first
// raises its heel about its toe line over the last dsp_fraction of the DSP before (to
// lift_off_pitch_rad at lift-off, the toe still on the ground), pitches on to peak_pitch_rad
// early in the swing and is flat again by ToeOff::end_fraction (swing_trajectory.hpp). Without
// it such a foot (stairs, the step onto a ramp: the feet a foot length apart) needs more ankle
// dorsiflexion than the ankle has once it lifts flat behind the body.
// Off by default (today's flat-sole gait); docs/IK.md "Open" has what it does on the stairs and
// slope walks.
struct HeelLiftOptions {
  bool enabled = false;
  double min_behind_fraction = 0.9;
  double lift_off_pitch_rad = 0.5;
  double peak_pitch_rad = 0.65;
  double dsp_fraction = 0.6;
  double peak_fraction = 0.25;   // ToeOff::peak_fraction
  double end_fraction = 0.6;     // ToeOff::end_fraction
  // Tie the DSP lift to the ZMP reference (gait_generator.cpp): the heel starts to rise only once
  // the reference ZMP is toe_line_margin_m ahead of the trailing foot's toe line (a heel-lifted
  // foot supports on that line only) and rises over the rest of the DSP; where that rest is
  // shorter than min_dsp_lift_s (a fast lift's accelerations move the true ZMP far) the foot
  // lifts off flat and raises its heel early in the swing only (ToeOff from 0 to peak_pitch_rad).
  // Off: the fixed last dsp_fraction of the DSP.
  bool after_zmp_passes_toe = false;
  double toe_line_margin_m = 0.01;
  double min_dsp_lift_s = 0.15;
  // With after_zmp_passes_toe, whether a foot that lifts off flat (the DSP too short after the
  // crossing) still raises its heel in the swing (ToeOff 0 -> peak_pitch_rad), or keeps it flat.
  bool swing_lift_after_flat_lift_off = true;
  // Level ground: a foot lifting from the stance sole's height (within level_height_tolerance_m)
  // with both soles level (z axes within level_tilt_tolerance_rad of vertical) lifts off flat,
  // however far behind it is. The trailing ankle needs the heel lift where the ground tilts or
  // steps (a slope, a block, stairs); on flat ground a foot lifted from min_behind_fraction of
  // the foot length behind only disturbs the measured ZMP (the adult's 0.2 m flat steps).
  bool flat_lift_off_on_level_ground = false;
  double level_height_tolerance_m = 0.005;
  double level_tilt_tolerance_rad = 0.02;
  // Toe roll for a step up: a foot that lifts off below the stance sole (by a riser dz) rolls
  // over its toe line until its sole origin has risen by step_up_rise_fraction x dz (pitch
  // asin(f dz / toe_x)), at least lift_off_pitch_rad and at most max_lift_off_pitch_rad; the peak
  // pitch in the swing keeps its margin over the lift-off pitch (peak_pitch_rad - lift_off_pitch_rad).
  // The rolled foot is what the COG-height reach cap checks (cog_height.hpp), so over a high riser
  // the COG can stand higher above the upper foot at the trailing lift-off. 0: off (the fixed
  // lift_off_pitch_rad).
  double step_up_rise_fraction = 0.0;
  double max_lift_off_pitch_rad = 0.8;
};

// Heel-up pitch at lift-off of a foot lifting from X_lift while the stance foot is at X_stance
// (HeelLiftOptions): lift_off_pitch_rad (more for a step up, step_up_rise_fraction), or 0 when
// disabled or not far enough behind.
double liftOffHeelPitch(const HeelLiftOptions& options, const GaitLimits& limits, const Pose& X_lift,
                        const Pose& X_stance);

// The heel-up pitch peak in the swing of a foot that lifts off at lift_off_pitch_rad (> 0):
// peak_pitch_rad, or the lift-off pitch plus the options' margin when the step-up toe roll
// raised it above options.lift_off_pitch_rad.
double swingPeakHeelPitch(const HeelLiftOptions& options, double lift_off_pitch_rad);

// The sole pose X_W with its heel lifted by pitch_rad about the toe line x = toe_x_m of the
// sole frame (the toe line stays where it is): X_W Ry(pitch) with the origin raised and moved.
Pose heelLiftPose(const Pose& X_W, double pitch_rad, double toe_x_m);

class SwingTrajectory {
 public:
  // top_z_m: the plateau height (swingTopHeight), or, when swingFollowsSlope(X_start, X_end,
  // options), the lift H above the start-to-end line (swingLiftAboveLine).
  SwingTrajectory(const Pose& X_start, const Pose& X_end, double duration_s, double top_z_m,
                  const SwingOptions& options = {}, const ToeOff& toe_off = {});

  struct State {
    Pose X_WSole;
    Eigen::Vector3d v_WSole = Eigen::Vector3d::Zero();  // linear velocity of the sole origin
    Eigen::Vector3d w_WSole = Eigen::Vector3d::Zero();  // angular velocity, world frame
  };
  // t_s since lift-off, clamped to [0, duration].
  State at(double t_s) const;
  double duration() const { return duration_s_; }
  double topHeight() const { return top_z_m_; }   // the constructor's top_z_m
  bool followsSlope() const { return follow_slope_; }
  const ToeOff& toeOff() const { return toe_off_; }
  // Heel-up pitch phi and its rate at t_s since lift-off.
  double toeOffPitch(double t_s, double* rate = nullptr) const;

 private:
  Pose X0_, X1_;
  double duration_s_, top_z_m_, rise_, descent_, horizontal_end_ = 1.0;
  bool follow_slope_ = false;
  Eigen::Vector3d axis_R01_;  // rotation R0^T R1 as axis (in the start frame) and angle
  double angle_R01_;
  ToeOff toe_off_;
};

}  // namespace walk::gait
