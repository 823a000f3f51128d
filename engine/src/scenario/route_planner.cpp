// Route planner: waypoints with headings -> footsteps over the terrain (route_planner.hpp).
#include "walk/scenario/route_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "walk/gait/leg_reach.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/scenario/foothold.hpp"

namespace walk::scenario {

RouteError::RouteError(int waypoint_index, const std::string& message)
    : std::runtime_error(message), waypoint(waypoint_index) {}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
double wrapAngle(double a) { return std::remainder(a, kTwoPi); }

struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

double sideSign(Side s) { return s == Side::Left ? 1.0 : -1.0; }

// The nominal sole place of `side` for the feet's middle at b.
Eigen::Vector2d nominalFoot(const Pose2& b, Side side, double separation_m) {
  const double h = 0.5 * separation_m * sideSign(side);
  return {b.x - std::sin(b.yaw) * h, b.y + std::cos(b.yaw) * h};
}

enum class Reason { none, off_terrain, step_height, yaw, crossing, overlap, distance, leg_reach };

struct Check {
  Reason reason = Reason::none;
  double value = 0.0, limit = 0.0;
  FootholdFit fit;
  Side leg = Side::Left;  // leg_reach: the leg that does not reach
  gait::FootPlacement placement;
};

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

std::string objectName(const terrain::Terrain& t, int object) {
  return object < 0 ? std::string("the ground") : "'" + t.objects()[static_cast<std::size_t>(object)].id + "'";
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
  }
  return "?";
}

class Stepper {
 public:
  Stepper(const gait::GaitLimits& L, const RoutePlannerOptions& o, const StepLimits& lim,
          const terrain::Terrain& t)
      : L_(L), o_(o), lim_(lim), t_(t) {}

  Check check(Side swing, double x, double y, double yaw, const gait::FootPlacement& G) const {
    Check c;
    c.fit = fitFoothold(t_, L_, swing, x, y, yaw, o_.height_tolerance_m, lim_.edge_margin_m);
    c.placement = {x, y, c.fit.z_m, yaw};
    const gait::FootPlacement& F = c.placement;
    if (!c.fit.ok) {
      c.reason = Reason::off_terrain;
      return c;
    }
    const double dz = F.z_m - G.z_m;
    if (std::abs(dz) > L_.max_step_up_m) {
      c.reason = Reason::step_height;
      c.value = dz;
      c.limit = L_.max_step_up_m;
      return c;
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
      const double need = std::max(F.z_m, G.z_m) + L_.min_cog_height_m;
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
    }
    return c;
  }

 private:
  const gait::GaitLimits& L_;
  const RoutePlannerOptions& o_;
  const StepLimits& lim_;
  const terrain::Terrain& t_;
};

struct Feet {
  std::array<gait::FootPlacement, 2> place;
  std::array<double, 2> lambda{0.0, 0.0};  // progress of each foot along the current primitive
  int last_moved = -1;                      // index(Side) of the last foot that stepped, -1: none
};

// A step without a foothold: the reason is formatted only when the route is rejected (a retry
// with more increments must not allocate).
struct Failure {
  bool failed = false;
  bool too_many_steps = false;
  Side side = Side::Left;
  Eigen::Vector2d where = Eigen::Vector2d::Zero();
  Check check;
};

}  // namespace

RoutePlanner::RoutePlanner(gait::GaitLimits limits, RoutePlannerOptions options)
    : limits_(std::move(limits)), options_(options) {}

StepLimits RoutePlanner::resolveLimits(const RouteLimits& r) const {
  const gait::GaitLimits& L = limits_;
  StepLimits s;
  const double zero_sep = std::abs(L.p_PelvisLeftSole_xy.y() - L.p_PelvisRightSole_xy.y());
  s.foot_separation_m = r.foot_separation_m > 0 ? r.foot_separation_m : options_.foot_separation_fraction * zero_sep;
  s.step_length_m = r.step_length_m > 0 ? r.step_length_m : options_.step_length_fraction * L.leg_length_m;
  s.back_step_m = r.back_step_m > 0 ? r.back_step_m : options_.back_step_fraction * L.leg_length_m;
  const double side_room = s.foot_separation_m - L.min_lateral_separation_m - 0.005;
  s.side_step_m = r.side_step_m > 0 ? r.side_step_m
                                    : std::min(options_.side_step_fraction * L.leg_length_m, std::max(side_room, 1e-3));
  s.turn_step_rad = r.turn_step_rad > 0 ? r.turn_step_rad
                                        : std::min(options_.turn_step_rad, 0.9 * L.max_relative_yaw_rad);
  s.max_distance_m = options_.max_reach_fraction * L.max_step_reach_m;
  s.edge_margin_m = r.edge_margin_m >= 0 ? r.edge_margin_m : options_.edge_margin_m;
  return s;
}

void RoutePlanner::plan(const RouteRequest& req, const terrain::Terrain& terrain,
                        std::vector<gait::FootstepPlanStep>& steps) const {
  steps.clear();
  if (req.waypoints.empty()) throw RouteError(-1, "route: no waypoints");
  for (std::size_t i = 0; i < req.waypoints.size(); ++i) {
    const Waypoint& w = req.waypoints[i];
    if (!std::isfinite(w.x_m) || !std::isfinite(w.y_m) || !std::isfinite(w.yaw_rad)) {
      throw RouteError(static_cast<int>(i), fmt("route: waypoint %.0f has a non-finite x, y or yaw", double(i)));
    }
  }
  const StepLimits lim = resolveLimits(req.limits);
  const Stepper stepper(limits_, options_, lim, terrain);

  Feet feet;
  feet.place = req.feet;
  const auto& l0 = req.feet[0];
  const auto& r0 = req.feet[1];
  Pose2 body{0.5 * (l0.x_m + r0.x_m), 0.5 * (l0.y_m + r0.y_m),
             std::atan2(std::sin(l0.yaw_rad) + std::sin(r0.yaw_rad), std::cos(l0.yaw_rad) + std::cos(r0.yaw_rad))};

  // One primitive from S to E in n increments; false (and `fail`) when a step has no foothold.
  auto runPrimitive = [&](const Pose2& S, const Pose2& E, int n, Failure& fail) -> bool {
    const double dx = E.x - S.x, dy = E.y - S.y, dyaw = E.yaw - S.yaw;
    const double len = std::hypot(dx, dy);
    const Eigen::Vector2d u = len > 1e-12 ? Eigen::Vector2d(dx / len, dy / len) : Eigen::Vector2d::Zero();
    const double lat = -std::sin(S.yaw) * dx + std::cos(S.yaw) * dy;
    int lead = -1;
    if (dyaw > 1e-9 || (std::abs(dyaw) <= 1e-9 && lat > 1e-9)) lead = index(Side::Left);
    else if (dyaw < -1e-9 || lat < -1e-9) lead = index(Side::Right);
    Side swing = feet.last_moved >= 0 ? otherSide(static_cast<Side>(feet.last_moved))
                                      : (lead >= 0 ? static_cast<Side>(lead) : Side::Right);
    feet.lambda = {0.0, 0.0};
    const double inc = 1.0 / n;
    const double shift_max = options_.max_shift_foot_lengths * limits_.footLength();
    const int max_shifts = len > 1e-12 ? static_cast<int>(shift_max / options_.shift_resolution_m) : 0;
    for (;;) {
      const Side stance = otherSide(swing);
      const int si = index(swing), ti = index(stance);
      const double lam_stance = feet.lambda[static_cast<std::size_t>(ti)];
      const bool closing = lam_stance >= 1.0 - 1e-12;
      const double target = closing ? 1.0 : std::min(1.0, lam_stance + inc);
      const Pose2 bt{S.x + target * dx, S.y + target * dy, S.yaw + target * dyaw};
      const Eigen::Vector2d nominal = nominalFoot(bt, swing, lim.foot_separation_m);
      const gait::FootPlacement& cur = feet.place[static_cast<std::size_t>(si)];
      // Already there: no step; the other foot goes next.
      if (std::hypot(cur.x_m - nominal.x(), cur.y_m - nominal.y()) < 1e-4 &&
          std::abs(wrapAngle(cur.yaw_rad - bt.yaw)) < 1e-4) {
        feet.lambda[static_cast<std::size_t>(si)] = target;
        if (closing) return true;
        swing = stance;
        continue;
      }
      const gait::FootPlacement& G = feet.place[static_cast<std::size_t>(ti)];
      // The reason reported if nothing fits: the first candidate that fits the terrain but fails a
      // step check (the robot cannot make that step), else the nominal place (it is off the terrain).
      Check first, first_on_terrain;
      bool have_on_terrain = false;
      bool placed = false;
      double lam_placed = target;
      for (int j = 0; j <= 2 * max_shifts && !placed; ++j) {
        const double o = (j == 0) ? 0.0 : ((j % 2 == 1) ? -1.0 : 1.0) * ((j + 1) / 2) * options_.shift_resolution_m;
        const double lam = len > 1e-12 ? target + o / len : target;
        if (j > 0 && !closing && lam < lam_stance + options_.min_progress_fraction * inc) continue;
        const Eigen::Vector2d p = nominal + o * u;
        const Check c = stepper.check(swing, p.x(), p.y(), bt.yaw, G);
        if (j == 0) first = c;
        if (!have_on_terrain && c.reason != Reason::off_terrain && c.reason != Reason::none) {
          first_on_terrain = c;
          have_on_terrain = true;
        }
        if (c.reason == Reason::none) {
          gait::FootstepPlanStep st;
          st.side = swing;
          st.placement = c.placement;
          if (req.timing && c.placement.z_m < G.z_m - options_.step_down_min_m && options_.step_down_dsp_extension_s > 0) {
            st.step_time_s = req.timing->step_time_s + options_.step_down_dsp_extension_s;
            st.dsp_time_s = req.timing->dsp_time_s + options_.step_down_dsp_extension_s;
          }
          if (steps.size() >= static_cast<std::size_t>(options_.max_steps)) {
            fail.failed = true;
            fail.too_many_steps = true;
            fail.side = swing;
            fail.where = p;
            return false;
          }
          steps.push_back(st);
          feet.place[static_cast<std::size_t>(si)] = c.placement;
          lam_placed = lam;
          placed = true;
        }
      }
      if (!placed) {
        fail.failed = true;
        fail.side = swing;
        fail.where = nominal;
        fail.check = have_on_terrain ? first_on_terrain : first;
        return false;
      }
      feet.lambda[static_cast<std::size_t>(si)] = lam_placed;
      feet.last_moved = si;
      if (closing) return true;
      swing = stance;
    }
  };

  auto increments = [&](const Pose2& S, const Pose2& E) {
    const double dx = E.x - S.x, dy = E.y - S.y;
    const double fwd = std::cos(S.yaw) * dx + std::sin(S.yaw) * dy;
    const double lat = -std::sin(S.yaw) * dx + std::cos(S.yaw) * dy;
    const double nf = fwd >= 0 ? fwd / lim.step_length_m : -fwd / lim.back_step_m;
    const double n = std::max({nf, std::abs(lat) / lim.side_step_m, std::abs(E.yaw - S.yaw) / lim.turn_step_rad, 1.0});
    return static_cast<int>(std::ceil(n - 1e-9));
  };

  auto primitive = [&](const Pose2& S, Pose2 E, int waypoint) {
    E.yaw = S.yaw + wrapAngle(E.yaw - S.yaw);
    if (std::hypot(E.x - S.x, E.y - S.y) < 1e-6 && std::abs(E.yaw - S.yaw) < 1e-6) return E;
    const int n0 = increments(S, E);
    const std::size_t steps_before = steps.size();
    const Feet feet_before = feet;
    Failure fail;
    for (int factor = 1; factor <= 16; factor *= 2) {
      steps.resize(steps_before);
      feet = feet_before;
      fail = Failure{};
      if (runPrimitive(S, E, n0 * factor, fail)) return E;
    }
    const Waypoint& w = req.waypoints[static_cast<std::size_t>(waypoint)];
    throw RouteError(waypoint, "route: waypoint " + std::to_string(waypoint) +
                                   fmt(" (x %.3f, y %.3f, yaw %.3f)", w.x_m, w.y_m, w.yaw_rad) + ": no foothold for the " +
                                   sideName(fail.side) + " foot near " +
                                   fmt("(%.3f, %.3f): ", fail.where.x(), fail.where.y()) +
                                   (fail.too_many_steps
                                        ? "the route needs more than " + std::to_string(options_.max_steps) + " steps"
                                        : describe(fail.check, terrain)));
  };

  for (std::size_t i = 0; i < req.waypoints.size(); ++i) {
    const Waypoint& w = req.waypoints[i];
    const int wi = static_cast<int>(i);
    const double dx = w.x_m - body.x, dy = w.y_m - body.y;
    const double dist = std::hypot(dx, dy);
    if (dist > req.face_travel_min_m) {
      const double dir = std::atan2(dy, dx);
      body = primitive(body, Pose2{body.x, body.y, dir}, wi);
      body = primitive(body, Pose2{w.x_m, w.y_m, body.yaw}, wi);
      body = primitive(body, Pose2{w.x_m, w.y_m, w.yaw_rad}, wi);
    } else {
      body = primitive(body, Pose2{w.x_m, w.y_m, w.yaw_rad}, wi);
    }
  }
}

gait::FootstepPlan RoutePlanner::planFootsteps(const Route& route, const std::array<gait::FootPlacement, 2>& feet,
                                               const terrain::Terrain& terrain, const gait::PlanDefaults& timing,
                                               const gait::CogHeightSpec& cog_height) const {
  gait::FootstepPlan plan;
  plan.robot = limits_.robot;
  plan.defaults = timing;
  plan.cog_height = cog_height;
  plan.initial_left = feet[0];
  plan.initial_right = feet[1];
  plan.terrain = terrain;
  RouteRequest req;
  req.feet = feet;
  req.waypoints = route.waypoints;
  req.limits = route.limits;
  req.face_travel_min_m = route.face_travel_min_m;
  req.timing = &plan.defaults;
  plan.steps.reserve(64);
  this->plan(req, terrain, plan.steps);
  if (plan.steps.empty()) throw RouteError(-1, "route: the robot is already at every waypoint (no steps to walk)");
  return plan;
}

}  // namespace walk::scenario
