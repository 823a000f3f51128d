// ZMP reference along the footsteps, 9th-degree joins (section 7.3).
#include "walk/gait/zmp_reference_builder.hpp"

namespace walk::gait {

Eigen::Vector3d soleCenter(const GaitLimits& limits, Side side, const Pose& X_WSole) {
  const Eigen::Vector2d c = limits.footCenter(side);
  return X_WSole * Eigen::Vector3d(c.x(), c.y(), 0.0);
}

lqsi::ZmpReference buildZmpReference(const SupportSchedule& schedule, const Footholds& footholds,
                                     const GaitLimits& limits) {
  auto middle = [&](const std::array<Pose, 2>& feet) -> Eigen::Vector3d {
    return 0.5 * (soleCenter(limits, Side::Left, feet[0]) + soleCenter(limits, Side::Right, feet[1]));
  };
  auto under = [&](const std::array<Pose, 2>& feet, Side stance) -> Eigen::Vector3d {
    return soleCenter(limits, stance, feet[static_cast<std::size_t>(index(stance))]);
  };
  const auto& iv = schedule.intervals();
  const int last_step = static_cast<int>(footholds.size()) - 2;
  lqsi::ZmpReference ref(middle(footholds.front()));
  for (const SupportInterval& s : iv) {
    if (s.step < 0) {  // initial DSP
      ref.hold(0.5 * s.duration()).moveTo(under(footholds[0], s.stance), 0.5 * s.duration());
    } else if (s.step > last_step) {  // final DSP
      ref.hold(s.duration());
    } else if (s.phase == SupportPhase::ssp) {
      ref.hold(s.duration());
    } else {  // DSP after step s.step: the weight moves to the next stance foot
      const auto& feet = footholds[static_cast<std::size_t>(s.step + 1)];
      ref.moveTo(s.step == last_step ? middle(feet) : under(feet, s.stance), s.duration());
    }
  }
  return ref;
}

}  // namespace walk::gait
