// ZMP reference along the footsteps, 9th-degree joins (section 7.3).
#include "walk/gait/zmp_reference_builder.hpp"

#include <cmath>

namespace walk::gait {

Eigen::Vector3d soleCenter(const GaitLimits& limits, Side side, const Pose& X_WSole) {
  const Eigen::Vector2d c = limits.footCenter(side);
  return X_WSole * Eigen::Vector3d(c.x(), c.y(), 0.0);
}

namespace {

// ZmpShiftOptions' toe-line crossing: whether the DSP moving the reference from p_from to p_to
// (the trailing foot X_trail lifting next, X_stance the next stance foot) gets one, and where on
// the straight path p_from -> p_to the point toe_cross_margin_m ahead of X_trail's toe line is.
bool toeCrossPoint(const ZmpShiftOptions& o, const GaitLimits& limits, const Pose& X_trail, const Pose& X_stance,
                   const Eigen::Vector3d& p_from, const Eigen::Vector3d& p_to, Eigen::Vector3d* p_cross) {
  if (!(o.toe_cross_fraction > 0.0 && o.toe_cross_fraction < 1.0)) return false;
  const Eigen::Vector3d p_SA = X_stance.inverse() * X_trail.p;
  if (-p_SA.x() <= o.toe_cross_min_behind_fraction * limits.footLength()) return false;
  if (o.toe_cross_min_drop_m > 0.0 && p_SA.z() < o.toe_cross_min_drop_m) return false;
  if (o.toe_cross_min_height_change_m > 0.0 && std::abs(p_SA.z()) < o.toe_cross_min_height_change_m) return false;
  const Pose X_inv = X_trail.inverse();
  const double x0 = (X_inv * p_from).x(), x1 = (X_inv * p_to).x();
  const double x_cross = limits.foot_max_S.x() + o.toe_cross_margin_m;
  if (!(x0 < x_cross && x1 > x_cross)) return false;  // the path does not cross the line forward
  *p_cross = p_from + (x_cross - x0) / (x1 - x0) * (p_to - p_from);
  // Its height: the trailing sole's plane there (the toe line that then supports), not the
  // straight path's, which drops p_z early on a step down while c_z is still high.
  p_cross->z() = (X_trail * Eigen::Vector3d(x_cross, (X_inv * *p_cross).y(), 0.0)).z();
  return true;
}

}  // namespace

lqsi::ZmpReference buildZmpReference(const SupportSchedule& schedule, const Footholds& footholds,
                                     const GaitLimits& limits) {
  return buildZmpReference(schedule, footholds, limits, ZmpShiftOptions{});
}

lqsi::ZmpReference buildZmpReference(const SupportSchedule& schedule, const Footholds& footholds,
                                     const GaitLimits& limits, const ZmpShiftOptions& shift) {
  auto middle = [&](const std::array<Pose, 2>& feet) -> Eigen::Vector3d {
    return 0.5 * (soleCenter(limits, Side::Left, feet[0]) + soleCenter(limits, Side::Right, feet[1]));
  };
  auto under = [&](const std::array<Pose, 2>& feet, Side stance) -> Eigen::Vector3d {
    return soleCenter(limits, stance, feet[static_cast<std::size_t>(index(stance))]);
  };
  const auto& iv = schedule.intervals();
  const int last_step = static_cast<int>(footholds.size()) - 2;
  // The rear point of the stance foot when the foot swinging from `feet` next lifts off far
  // behind it, else its centre.
  auto target = [&](const std::array<Pose, 2>& feet, Side stance, bool* rear) -> Eigen::Vector3d {
    const Pose& S = feet[static_cast<std::size_t>(index(stance))];
    const Pose& A = feet[static_cast<std::size_t>(index(otherSide(stance)))];
    const double behind = -(S.inverse() * A.p).x();
    *rear = shift.rear_fraction > 0.0 && behind > shift.min_behind_fraction * limits.footLength();
    const Eigen::Vector2d c = limits.footCenter(stance);
    const double back = *rear ? shift.rear_fraction * limits.footLength() : 0.0;
    return S * Eigen::Vector3d(c.x() - back, c.y(), 0.0);
  };
  bool sweep = false;  // the SSP that follows moves the ZMP from the rear point to the centre
  lqsi::ZmpReference ref(middle(footholds.front()));
  for (const SupportInterval& s : iv) {
    if (s.step < 0) {  // initial DSP
      ref.hold(0.5 * s.duration()).moveTo(under(footholds[0], s.stance), 0.5 * s.duration());
    } else if (s.step > last_step) {  // final DSP
      ref.hold(s.duration());
    } else if (s.phase == SupportPhase::ssp) {
      if (sweep) {
        const double d = shift.sweep_fraction * s.duration();
        ref.moveTo(under(footholds[static_cast<std::size_t>(s.step)], s.stance), d).hold(s.duration() - d);
      } else {
        ref.hold(s.duration());
      }
      sweep = false;
    } else {  // DSP after step s.step: the weight moves to the next stance foot
      const auto& feet = footholds[static_cast<std::size_t>(s.step + 1)];
      if (s.step == last_step) {
        ref.moveTo(middle(feet), s.duration());
      } else {
        const Eigen::Vector3d p_to = target(feet, s.stance, &sweep);
        const Pose& X_trail = feet[static_cast<std::size_t>(index(otherSide(s.stance)))];
        const Pose& X_stance = feet[static_cast<std::size_t>(index(s.stance))];
        Eigen::Vector3d p_cross;
        if (toeCrossPoint(shift, limits, X_trail, X_stance, ref.endPoint(), p_to, &p_cross)) {
          const double d = shift.toe_cross_fraction * s.duration();
          ref.moveTo(p_cross, d).moveTo(p_to, s.duration() - d);
        } else {
          ref.moveTo(p_to, s.duration());
        }
      }
    }
  }
  return ref;
}

}  // namespace walk::gait
