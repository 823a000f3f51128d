// One footstep against the terrain and the robot (step_check.hpp).
#include "step_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "walk/gait/leg_reach.hpp"
#include "walk/gait/plan_validation.hpp"

namespace walk::scenario::detail {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kTol_m = 1e-6;

// Whether the object's footprint (a turned rectangle) overlaps the axis-aligned box [lo, hi]
// (separating axes: world x and y, the footprint's own axes).
bool footprintOverlaps(const terrain::TerrainObject& o, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  const Eigen::Vector2d ax(c, s), ay(-s, c);
  const Eigen::Vector2d hx = o.half_size_m.x() * ax, hy = o.half_size_m.y() * ay;
  // World axes: the footprint's extent.
  const double ex = std::abs(hx.x()) + std::abs(hy.x()), ey = std::abs(hx.y()) + std::abs(hy.y());
  if (o.center_xy_m.x() + ex < lo.x() || o.center_xy_m.x() - ex > hi.x()) return false;
  if (o.center_xy_m.y() + ey < lo.y() || o.center_xy_m.y() - ey > hi.y()) return false;
  // The footprint's axes: the box's extent.
  const Eigen::Vector2d bc = 0.5 * (lo + hi), bh = 0.5 * (hi - lo);
  const Eigen::Vector2d d = bc - o.center_xy_m;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d& a = k == 0 ? ax : ay;
    const double r = bh.x() * std::abs(a.x()) + bh.y() * std::abs(a.y());
    if (std::abs(d.dot(a)) > r + o.half_size_m[k]) return false;
  }
  return true;
}
// Whether any support object (not overhead) whose top rises above z_m somewhere has a footprint
// meeting the axis-aligned box [lo, hi] (footprints taken by their own bounding boxes): when none
// does, no supportUnder() query inside the box returns more than z_m, the ground plane aside.
bool anyRisesOver(const terrain::Terrain& t, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double z_m) {
  if (t.groundPlaneZ() > z_m) return true;
  for (const terrain::TerrainObject& o : t.objects()) {
    if (o.type == terrain::ObjectType::overhead) continue;
    if (o.top_z_m + std::abs(o.top_slope) * o.half_size_m.x() <= z_m) continue;
    const double c = std::abs(std::cos(o.yaw_rad)), s = std::abs(std::sin(o.yaw_rad));
    const double ex = c * o.half_size_m.x() + s * o.half_size_m.y(), ey = s * o.half_size_m.x() + c * o.half_size_m.y();
    if (o.center_xy_m.x() + ex < lo.x() || o.center_xy_m.x() - ex > hi.x() || o.center_xy_m.y() + ey < lo.y() ||
        o.center_xy_m.y() - ey > hi.y())
      continue;
    return true;
  }
  return false;
}

// The highest top of any support object (not overhead) in the terrain; the ground plane when
// there is none. A query that looks for terrain more than h above z finds nothing when this is not
// above z + h (the shank and swing-path checks skip their samples then: the same answers).
double highestSupportTop(const terrain::Terrain& t) {
  double top = t.groundPlaneZ();
  for (const terrain::TerrainObject& o : t.objects())
    if (o.type != terrain::ObjectType::overhead)
      top = std::max(top, o.top_z_m + std::abs(o.top_slope) * o.half_size_m.x());
  return top;
}
}  // namespace

double wrapAngle(double a) { return std::remainder(a, kTwoPi); }
double sideSign(Side s) { return s == Side::Left ? 1.0 : -1.0; }

std::string fmt(const char* format, double a, double b, double c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

std::string objectName(const terrain::Terrain& t, int object) {
  return object < 0 ? std::string("the ground") : "'" + t.objects()[static_cast<std::size_t>(object)].id + "'";
}

int blockingObject(const Check& c) {
  switch (c.reason) {
    case Reason::off_terrain: return c.fit.bad_object >= 0 ? c.fit.bad_object : c.fit.object;
    case Reason::step_height:
    case Reason::swing_rise:
    case Reason::step_up_from_behind:
    case Reason::head_room:
    case Reason::body:
    case Reason::swing:
    case Reason::shank_room: return c.object;
    default: return -1;
  }
}

std::string describe(const Check& c, const terrain::Terrain& t) {
  switch (c.reason) {
    case Reason::none: return "ok";
    case Reason::off_terrain:
      return "the foot's " + std::string(footSampleName(c.fit.bad_sample)) + " would be on " +
             objectName(t, c.fit.bad_object) + fmt(" %.3f m off the sole's plane (the foot straddles an edge)",
                                                   c.fit.height_mismatch_m);
    case Reason::step_height:
      return fmt("the step changes height by %.3f m, beyond the robot's step-height limit of %.3f m", c.value, c.limit);
    case Reason::swing_rise:
      return fmt("the swing foot would change height by %.3f m from where it lifts off, beyond the robot's "
                 "step-height limit of %.3f m (one tread per step: the feet meet on each tread)",
                 c.value, c.limit);
    case Reason::step_up_from_behind:
      return fmt("the step up would lift off %.3f m behind the stance foot, more than %.3f m (the feet meet "
                 "below a high riser first)",
                 c.value, c.limit);
    case Reason::yaw:
      return fmt("turned %.3f rad from the stance foot, beyond the limit of %.3f rad", c.value, c.limit);
    case Reason::crossing:
      return fmt("the feet would be %.3f m apart across the stance heading, less than the minimum lateral "
                 "separation of %.3f m (the legs would cross)",
                 c.value, c.limit);
    case Reason::overlap: return "the feet would overlap";
    case Reason::distance:
      return fmt("%.3f m from the stance foot, beyond the route's reach of %.3f m", c.value, c.limit);
    case Reason::leg_reach:
      return std::string("the ") + sideName(c.leg) +
             fmt(" leg would not reach its sole with the COG midway between the feet at the robot's minimum "
                 "height (highest reachable COG %.3f m, needed %.3f m)",
                 c.value, c.limit);
    case Reason::lift_off_reach:
      return std::string("the ") + sideName(c.leg) +
             fmt(" leg, lifting off behind, would not reach its sole with the COG on its way to the stance foot "
                 "as high as the landing needs (highest reachable COG %.3f m, needed %.3f m)",
                 c.value, c.limit);
    case Reason::head_room:
      return fmt("its underside is %.3f m above the feet, less than the %.3f m the robot needs to pass under it "
                 "(minimum COG height + head room)",
                 c.value, c.limit);
    case Reason::body:
      return fmt("it rises %.3f m above the feet beside the body, more than the robot steps onto (%.3f m): the "
                 "body would hit it",
                 c.value, c.limit);
    case Reason::swing:
      return fmt("the swing foot would pass over it %.3f m above the higher foothold, beyond the robot's "
                 "step-height limit of %.3f m",
                 c.value, c.limit);
    case Reason::shank_room:
      return fmt("it rises ahead of the foot: the stance shank leaning %.0f degrees would pass %.3f m from its edge, "
                 "less than the %.3f m the shank needs in front of its axis (place the foot farther from the riser, or a deeper tread)",
                 c.limit2_deg, c.value, c.limit);
  }
  return "?";
}

Stepper::Stepper(const gait::GaitLimits& L, const RoutePlannerOptions& o, const StepLimits& lim,
                 const terrain::Terrain& t)
    : L_(L), o_(o), lim_(lim), t_(t) {
  head_room_m_ = L.min_cog_height_m + L.top_above_cog_m + o.head_margin_m;
  body_radius_m_ = 0.5 * lim.foot_separation_m + 0.5 * L.footWidth() + o.body_margin_m;
  head_room_reach_m_ = L.body_half_width_m + o.head_room_reach_margin_m;
}

Check Stepper::bodyRoom(const gait::FootPlacement& a, const gait::FootPlacement& b) const {
  Check c;
  if (!o_.check_body_room) return c;
  const double z_ref = std::max(a.z_m, b.z_m);
  const double mx = 0.5 * (a.x_m + b.x_m), my = 0.5 * (a.y_m + b.y_m);
  const double r = body_radius_m_;
  // The middle, 8 points on the circle of radius r around it and the two sole frames.
  std::array<Eigen::Vector2d, 11> pts;
  pts[0] = {mx, my};
  for (int k = 0; k < 8; ++k) {
    const double ang = k * (std::numbers::pi / 4.0);
    pts[static_cast<std::size_t>(k + 1)] = {mx + r * std::cos(ang), my + r * std::sin(ang)};
  }
  pts[9] = {a.x_m, a.y_m};
  pts[10] = {b.x_m, b.y_m};
  // Head room around the soles: the box around both grown by the body's half width (its collision
  // geometry, arms included) + head_room_reach_margin_m (the gait looks one hip width around the
  // ZMP, gait::CogHeightOptions::body_radius_m; the arms reach further: at one hip width the small
  // robot's upper arm touched a bar it walked past).
  const double grow = head_room_reach_m_;
  const Eigen::Vector2d head_lo(std::min(a.x_m, b.x_m) - grow, std::min(a.y_m, b.y_m) - grow);
  const Eigen::Vector2d head_hi(std::max(a.x_m, b.x_m) + grow, std::max(a.y_m, b.y_m) + grow);
  const auto& objs = t_.objects();
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const terrain::TerrainObject& o = objs[i];
    if (o.bottom_z_m - z_ref >= head_room_m_) continue;  // high enough overhead everywhere
    if (o.bottom_z_m > z_ref + 1e-3 && footprintOverlaps(o, head_lo, head_hi)) {
      c.object = static_cast<int>(i);
      c.reason = Reason::head_room;
      c.value = o.bottom_z_m - z_ref;
      c.limit = head_room_m_;
      return c;
    }
    for (const Eigen::Vector2d& p : pts) {
      if (!t_.objectContains(i, p.x(), p.y())) continue;
      const double top = o.topAt(p.x(), p.y());
      const bool support = o.type != terrain::ObjectType::overhead;
      if (support && top - z_ref <= L_.max_step_up_m + kTol_m) continue;  // low enough to stand or step on
      c.object = static_cast<int>(i);
      if (o.bottom_z_m > z_ref + 1e-3) {
        // Over the feet (an overhead object or a floating box) and too low to pass under.
        c.reason = Reason::head_room;
        c.value = o.bottom_z_m - z_ref;
        c.limit = head_room_m_;
      } else {
        c.reason = Reason::body;
        c.value = top - z_ref;
        c.limit = L_.max_step_up_m;
      }
      return c;
    }
  }
  return c;
}

Check Stepper::shankRoom(Side side, const gait::FootPlacement& F) const {
  Check c;
  const double lean = o_.stance_shank_lean_rad;
  if (!(lean > 0.0) || !(L_.shank_length_m > 0.0)) return c;
  const double cl = std::cos(lean), sl = std::sin(lean);
  const double a = L_.ankle_height_m, r = (1.0 + o_.stance_shank_margin_fraction) * L_.shank_front_m;
  const double knee_h = L_.shank_length_m * cl;  // the knee above the ankle at the lean
  const double cy = std::cos(F.yaw_rad), sy = std::sin(F.yaw_rad);
  const Eigen::Vector2d fwd(cy, sy), left(-sy, cy);
  const Eigen::Vector2d ankle = Eigen::Vector2d(F.x_m, F.y_m) + L_.ankle_ahead_of_sole_m * fwd;
  const Eigen::Vector2d lo = L_.footMin(side), hi = L_.footMax(side);
  const double toe_u = hi.x() - L_.ankle_ahead_of_sole_m;  // the toe ahead of the ankle
  const double reach_u = r / cl + L_.shank_length_m * sl;   // the shank's farthest point ahead
  {
    // Only an object rising above the ankle whose footprint meets the box of the samples below can
    // fail the check: none, and the samples are skipped (the same answer).
    Eigen::Vector2d box_lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), box_hi = -box_lo;
    for (double u : {toe_u, reach_u})
      for (double lat : {lo.y(), hi.y()}) {
        const Eigen::Vector2d p = ankle + u * fwd + lat * left;
        box_lo = box_lo.cwiseMin(p);
        box_hi = box_hi.cwiseMax(p);
      }
    if (!anyRisesOver(t_, box_lo, box_hi, F.z_m + a)) return c;
  }
  // Terrain above the ankle at u ahead of it (lat: across the foot), and its support.
  auto above = [&](double u, double lat, terrain::Terrain::Support& sup) {
    const Eigen::Vector2d p = ankle + u * fwd + lat * left;
    sup = t_.supportUnder(p.x(), p.y());
    return sup.z_m - F.z_m - a;
  };
  constexpr double kStep_m = 0.005, kEdgeTol_m = 5e-4;
  for (double lat : {lo.y(), 0.5 * (lo.y() + hi.y()), hi.y()}) {
    double u_prev = toe_u;
    for (double u = toe_u; u <= reach_u + 1e-9; u += kStep_m) {
      terrain::Terrain::Support sup;
      const double h = above(u, lat, sup);
      if (h <= 0.0) {
        u_prev = u;
        continue;
      }
      // The edge of what rises here lies in (u_prev, u]: found to 0.5 mm (the shank's distance
      // from an edge grows with u, so the edge itself is the nearest point).
      double u_lo = u_prev, u_hi = u;
      while (u_hi - u_lo > kEdgeTol_m) {
        const double mid = 0.5 * (u_lo + u_hi);
        terrain::Terrain::Support s_mid;
        if (above(mid, lat, s_mid) > 0.0) u_hi = mid;
        else u_lo = mid;
      }
      // Distance of the edge (u_lo, h) from the leaning shank's axis (below the knee).
      const double clearance = u_lo * cl - std::min(h, knee_h) * sl;
      if (clearance < r) {
        c.reason = Reason::shank_room;
        c.value = clearance;
        c.limit = r;
        c.limit2_deg = lean * 180.0 / std::numbers::pi;
        c.object = sup.object;
        return c;
      }
      break;  // farther along the shank the clearance only grows for this riser
    }
  }
  return c;
}

Check Stepper::check(Side swing, double x, double y, double yaw, const gait::FootPlacement& G,
                     const gait::FootPlacement* from, double cog_margin_m, double lift_off_cog_fraction) const {
  Check c;
  c.fit = fitFoothold(t_, L_, swing, x, y, yaw, o_.height_tolerance_m, lim_.edge_margin_m, L_.max_toe_overhang_m,
                      L_.toe_overhang_min_drop_m);
  c.placement = {x, y, c.fit.z_m, yaw};
  const gait::FootPlacement& F = c.placement;
  if (!c.fit.ok) {
    c.reason = Reason::off_terrain;
    return c;
  }
  // A step down a high riser (route_planner.hpp), or deeper than the robot's own wide-margin drop
  // (GaitLimits::wide_step_down_margin_min_drop_m): the landing keeps a wider margin from the edges.
  const double high_riser_m = o_.step_up_from_beside_fraction * L_.max_step_up_m;
  const double wide_margin_drop_m = std::min(high_riser_m, L_.wide_step_down_margin_min_drop_m);
  const double drop_m = std::max(G.z_m, from != nullptr ? from->z_m : G.z_m) - F.z_m;
  if (drop_m > wide_margin_drop_m && o_.step_down_edge_margin_foot_lengths > 0.0) {
    const FootholdFit wide = fitFoothold(t_, L_, swing, x, y, yaw, o_.height_tolerance_m,
                                         lim_.edge_margin_m + o_.step_down_edge_margin_foot_lengths * L_.footLength(),
                                         L_.max_toe_overhang_m, L_.toe_overhang_min_drop_m);
    if (!wide.ok) {
      c.fit = wide;
      c.reason = Reason::off_terrain;
      return c;
    }
  }
  // The shank of a foot standing here, leaning forward, clear of the terrain rising ahead of it.
  {
    const Check shank = shankRoom(swing, F);
    if (shank.reason != Reason::none) {
      Check r = shank;
      r.fit = c.fit;
      r.placement = c.placement;
      return r;
    }
  }
  const double dz = F.z_m - G.z_m;
  if (std::abs(dz) > L_.max_step_up_m) {
    c.reason = Reason::step_height;
    c.value = dz;
    c.limit = L_.max_step_up_m;
    c.object = dz > 0 ? c.fit.object : t_.supportUnder(G.x_m, G.y_m, G.z_m + 1e-3).object;
    return c;
  }
  // The swing foot's own height change (lift-off to touch-down) within the step-height limit too:
  // over stairs whose two risers exceed it, the feet meet on every tread (step-to) instead of
  // passing (adult, 15 cm stairs: passing, the leading swing rose 0.30 m over 0.6 m and the IK
  // missed its swing-foot target by 0.18 m at the third step).
  if (from != nullptr && std::abs(F.z_m - from->z_m) > L_.max_step_up_m) {
    c.reason = Reason::swing_rise;
    c.value = F.z_m - from->z_m;
    c.limit = L_.max_step_up_m;
    c.object = c.value > 0 ? c.fit.object : t_.supportUnder(from->x_m, from->y_m, from->z_m + 1e-3).object;
    return c;
  }
  if (from != nullptr && dz > o_.step_up_from_beside_fraction * L_.max_step_up_m) {
    const double behind = std::cos(G.yaw_rad) * (G.x_m - from->x_m) + std::sin(G.yaw_rad) * (G.y_m - from->y_m);
    const double max_behind = o_.step_up_max_behind_foot_lengths * L_.footLength();
    if (behind > max_behind) {
      c.reason = Reason::step_up_from_behind;
      c.value = behind;
      c.limit = max_behind;
      c.object = c.fit.object;
      return c;
    }
  }
  const double dyaw = wrapAngle(F.yaw_rad - G.yaw_rad);
  if (std::abs(dyaw) > L_.max_relative_yaw_rad) {
    c.reason = Reason::yaw;
    c.value = dyaw;
    c.limit = L_.max_relative_yaw_rad;
    return c;
  }
  const double ly = -std::sin(G.yaw_rad) * (F.x_m - G.x_m) + std::cos(G.yaw_rad) * (F.y_m - G.y_m);
  if (sideSign(swing) * ly < L_.min_lateral_separation_m) {
    c.reason = Reason::crossing;
    c.value = sideSign(swing) * ly;
    c.limit = L_.min_lateral_separation_m;
    return c;
  }
  if (gait::feetOverlap(L_, swing, F, otherSide(swing), G)) {
    c.reason = Reason::overlap;
    return c;
  }
  const Eigen::Vector3d pF(F.x_m, F.y_m, F.z_m), pG(G.x_m, G.y_m, G.z_m);
  const double dist = (pF - pG).norm();
  if (dist > lim_.max_distance_m) {
    c.reason = Reason::distance;
    c.value = dist;
    c.limit = lim_.max_distance_m;
    return c;
  }
  if (L_.max_hip_to_sole_m > 0.0) {
    const Eigen::Vector2d mid = 0.5 * (pF.head<2>() + pG.head<2>());
    const double yaw_mid = G.yaw_rad + 0.5 * dyaw;
    const double need = std::max(F.z_m, G.z_m) + L_.min_cog_height_m + cog_margin_m;
    for (Side leg : {Side::Left, Side::Right}) {
      const Eigen::Vector3d& sole = leg == swing ? pF : pG;
      const double cap = gait::maxCogHeightForReach(L_, leg, sole, mid, yaw_mid);
      if (cap < need) {
        c.reason = Reason::leg_reach;
        c.leg = leg;
        c.value = cap;
        c.limit = need;
        return c;
      }
    }
    // The trailing leg at lift-off (the gait caps the swing's support phase by it,
    // gait::terrainCogTargets): the COG on its way from the lift-off sole to the stance foot must
    // already be as high as the landing needs. The COG's rise onto a higher landing starts at
    // touch-down while the ZMP (p_z) moves onto it in the double support: a support phase capped
    // lower by a trailing foot far behind and below left c_z - p_z under the minimum there (two
    // treads per swing on 3 cm stairs: 0.126 m < 0.128 m).
    if (from != nullptr && lift_off_cog_fraction >= 0.0) {
      const Eigen::Vector3d pA(from->x_m, from->y_m, from->z_m);
      const Eigen::Vector2d cog = pA.head<2>() + lift_off_cog_fraction * (pG.head<2>() - pA.head<2>());
      const double yaw_lift = G.yaw_rad + 0.5 * wrapAngle(from->yaw_rad - G.yaw_rad);
      const double need = std::max({F.z_m, G.z_m, from->z_m}) + L_.min_cog_height_m + cog_margin_m;
      const double cap = gait::maxCogHeightForReach(L_, swing, pA, cog, yaw_lift);
      if (cap < need) {
        c.reason = Reason::lift_off_reach;
        c.leg = swing;
        c.value = cap;
        c.limit = need;
        return c;
      }
    }
  }
  if (from != nullptr && o_.check_body_room) {
    // The swing foot's centre line from lift-off to touch-down: nothing under it higher than a
    // step above the higher of the two footholds (the swing rises over what it passes).
    const double z_hi = std::max(from->z_m, F.z_m);
    const bool any_higher = highestSupportTop(t_) - z_hi > L_.max_step_up_m;
    for (int k = 1; k < 8 && any_higher; ++k) {
      const double s = k / 8.0;
      const double px = from->x_m + s * (F.x_m - from->x_m), py = from->y_m + s * (F.y_m - from->y_m);
      const terrain::Terrain::Support sup = t_.supportUnder(px, py);
      if (sup.z_m - z_hi > L_.max_step_up_m) {
        c.reason = Reason::swing;
        c.value = sup.z_m - z_hi;
        c.limit = L_.max_step_up_m;
        c.object = sup.object;
        return c;
      }
    }
  }
  const Check room = bodyRoom(F, G);
  if (room.reason != Reason::none) {
    Check r = room;
    r.fit = c.fit;
    r.placement = c.placement;
    return r;
  }
  return c;
}

}  // namespace walk::scenario::detail
