// One footstep against the terrain and the robot (internal to the route planner and the footstep
// search): the sole on one support plane (foothold.hpp), step height, relative yaw, legs not
// crossing, feet not overlapping, 3D reach, both legs reaching at the minimum COG height, head
// room under overhead objects at the feet and the body, nothing taller than a step beside the
// body, and the swing path not over anything taller than a step. No allocation.
#pragma once

#include <string>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/scenario/foothold.hpp"
#include "walk/scenario/route_planner.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::scenario::detail {

enum class Reason { none, off_terrain, step_height, swing_rise, step_up_from_behind, yaw, crossing, overlap, distance, leg_reach, lift_off_reach, head_room, body, swing, shank_room };

struct Check {
  Reason reason = Reason::none;
  double value = 0.0, limit = 0.0;
  double limit2_deg = 0.0;  // shank_room: the shank's lean
  FootholdFit fit;
  Side leg = Side::Left;  // leg_reach: the leg that does not reach
  int object = -1;        // head_room / body / swing / step_height: the terrain object in the way
  gait::FootPlacement placement;
};

double wrapAngle(double a);
double sideSign(Side s);

// The terrain object a failed check is about (-1: none or the ground plane).
int blockingObject(const Check& c);
std::string objectName(const terrain::Terrain& t, int object);
std::string describe(const Check& c, const terrain::Terrain& t);
std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0);

class Stepper {
 public:
  Stepper(const gait::GaitLimits& L, const RoutePlannerOptions& o, const StepLimits& lim, const terrain::Terrain& t);

  // The swing foot to (x, y, yaw) with G the stance foot. from: where the swing foot lifts off
  // (for the swing-path check; nullptr: not checked).
  // cog_margin_m: both legs must reach with the COG this much above the robot's minimum height.
  // lift_off_cog_fraction >= 0 (with from): the trailing leg reaches its lift-off sole with the
  // COG this fraction of the way from it to the stance foot, as high as the landing needs
  // (Reason::lift_off_reach; RoutePlannerOptions::search_lift_off_cog_fraction); < 0: not checked.
  Check check(Side swing, double x, double y, double yaw, const gait::FootPlacement& G,
              const gait::FootPlacement* from = nullptr, double cog_margin_m = 0.0,
              double lift_off_cog_fraction = -1.0) const;

  // Head room and sideways room of the body standing with the feet at a and b.
  Check bodyRoom(const gait::FootPlacement& a, const gait::FootPlacement& b) const;

  // The shank of a foot at F (its side), leaning forward by RoutePlannerOptions::stance_shank_lean_rad
  // about the ankle, clear of the terrain rising ahead of the foot (Reason::shank_room).
  Check shankRoom(Side side, const gait::FootPlacement& F) const;

  double headRoomNeeded() const { return head_room_m_; }
  double bodyRadius() const { return body_radius_m_; }
  // The head-room box: the box around both soles grown by this (the body's half width + margin).
  double headRoomReach() const { return head_room_reach_m_; }

 private:
  const gait::GaitLimits& L_;
  const RoutePlannerOptions& o_;
  const StepLimits& lim_;
  const terrain::Terrain& t_;
  double head_room_m_ = 0.0;    // lowest overhead underside above the feet the robot fits under
  double body_radius_m_ = 0.0;  // around the feet's middle: nothing taller than a step within it
  double head_room_reach_m_ = 0.0;
};

}  // namespace walk::scenario::detail
