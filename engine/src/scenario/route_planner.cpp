// Route planner: waypoints with headings -> footsteps over the terrain (route_planner.hpp).
#include "walk/scenario/route_planner.hpp"
#include "walk/scenario/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "footstep_search.hpp"
#include "step_check.hpp"
#include "walk/scenario/foothold.hpp"

namespace walk::scenario {

RouteError::RouteError(int waypoint_index, const std::string& message)
    : std::runtime_error(message), waypoint(waypoint_index) {}

namespace {

using detail::Check;
using detail::describe;
using detail::fmt;
using detail::Reason;
using detail::sideSign;
using detail::Stepper;
using detail::wrapAngle;

struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

// The nominal sole place of `side` for the feet's middle at b.
Eigen::Vector2d nominalFoot(const Pose2& b, Side side, double separation_m) {
  const double h = 0.5 * separation_m * sideSign(side);
  return {b.x - std::sin(b.yaw) * h, b.y + std::cos(b.yaw) * h};
}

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

void RoutePlanner::stepDownTiming(const RouteRequest& req, const gait::FootPlacement& stance,
                                  const gait::FootPlacement& from, gait::FootstepPlanStep& st) const {
  if (!req.timing || !(options_.step_down_dsp_extension_s > 0)) return;
  const double z = st.placement.z_m;
  const double high_riser_m = options_.step_up_from_beside_fraction * limits_.max_step_up_m;
  const double ext_high = std::max(options_.step_down_dsp_extension_s,
                                   options_.step_down_pendulum_times * std::sqrt(limits_.leg_length_m / 9.81));
  double ext = 0.0;
  if (z < stance.z_m - options_.step_down_min_m) {
    ext = stance.z_m - z > high_riser_m ? ext_high : options_.step_down_dsp_extension_s;
  } else if (from.z_m - z > high_riser_m) {
    ext = 0.5 * ext_high;  // the trailing foot down onto the leading foot's tread
  } else if (z - stance.z_m > high_riser_m && options_.step_up_pendulum_times > 0.0) {
    // The leading foot up a high riser: the COG rises onto it before the trailing foot lifts.
    ext = std::max(options_.step_down_dsp_extension_s,
                   options_.step_up_pendulum_times * std::sqrt(limits_.leg_length_m / 9.81));
  }
  if (ext <= 0.0) return;
  st.step_time_s = req.timing->step_time_s + ext;
  st.dsp_time_s = req.timing->dsp_time_s + ext;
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
      const gait::FootPlacement& cur0 = feet.place[static_cast<std::size_t>(si)];
      const gait::FootPlacement& G0 = feet.place[static_cast<std::size_t>(ti)];
      // The step of `swing` onto c.placement, from `cur` with the stance foot on G (its step-down
      // timing); false (and `fail`) beyond the most footsteps of a route.
      auto appendStep = [&](const Check& c, const gait::FootPlacement& G, const gait::FootPlacement& cur,
                            const Eigen::Vector2d& p) -> bool {
        gait::FootstepPlanStep st;
        st.side = swing;
        st.placement = c.placement;
        stepDownTiming(req, G, cur, st);
        if (steps.size() >= static_cast<std::size_t>(options_.max_steps)) {
          fail.failed = true;
          fail.too_many_steps = true;
          fail.side = swing;
          fail.where = p;
          return false;
        }
        steps.push_back(st);
        feet.place[static_cast<std::size_t>(si)] = c.placement;
        return true;
      };
      // The trailing foot leaving a higher support than the stance foot's (a step down just
      // crossed, up to a high riser, which has its own rules) lands beside the stance foot instead
      // of passing it (RoutePlannerOptions::meet_after_step_down_fraction).
      // Only onto the stance foot's level (not beside a block under one foot) and never behind
      // the stance foot; where no such place fits, the step goes on as usual.
      const double drop = cur0.z_m - G0.z_m;
      const double meet_min_drop_m = options_.meet_after_step_down_fraction * limits_.leg_length_m;
      if (!closing && options_.meet_after_step_down_fraction > 0.0 && drop > meet_min_drop_m &&
          drop <= options_.step_up_from_beside_fraction * limits_.max_step_up_m) {
        const Pose2 bm{S.x + lam_stance * dx, S.y + lam_stance * dy, S.yaw + lam_stance * dyaw};
        const Eigen::Vector2d nm = nominalFoot(bm, swing, lim.foot_separation_m);
        bool met = false;
        for (int j = 0; j <= 2 * max_shifts && !met; ++j) {
          if (j % 2 == 1) continue;  // forward shifts only (j even: 0, +1, +2, ... resolutions)
          const double o = 0.5 * j * options_.shift_resolution_m;
          if (j > 0 && !(len > 1e-12)) break;
          const Eigen::Vector2d p = nm + o * u;
          const Check c = stepper.check(swing, p.x(), p.y(), bm.yaw, G0, &cur0);
          if (c.reason != Reason::none || c.placement.z_m > G0.z_m + 0.5 * meet_min_drop_m) continue;
          if (!appendStep(c, G0, cur0, p)) return false;
          feet.lambda[static_cast<std::size_t>(si)] = len > 1e-12 ? lam_stance + o / len : lam_stance;
          feet.last_moved = si;
          met = true;
        }
        if (met) {
          swing = stance;
          continue;
        }
      }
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
        const Check c = stepper.check(swing, p.x(), p.y(), bt.yaw, G, &cur);
        if (j == 0) first = c;
        if (!have_on_terrain && c.reason != Reason::off_terrain && c.reason != Reason::none) {
          first_on_terrain = c;
          have_on_terrain = true;
        }
        if (c.reason == Reason::none) {
          if (!appendStep(c, G, cur, p)) return false;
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

  // One primitive; false (and `fail`) when it has no footholds even with 16x the increments.
  auto primitive = [&](const Pose2& S, Pose2& E, Failure& fail) -> bool {
    E.yaw = S.yaw + wrapAngle(E.yaw - S.yaw);
    if (std::hypot(E.x - S.x, E.y - S.y) < 1e-6 && std::abs(E.yaw - S.yaw) < 1e-6) return true;
    const int n0 = increments(S, E);
    const std::size_t steps_before = steps.size();
    const Feet feet_before = feet;
    for (int factor = 1; factor <= 16; factor *= 2) {
      steps.resize(steps_before);
      feet = feet_before;
      fail = Failure{};
      if (runPrimitive(S, E, n0 * factor, fail)) return true;
    }
    return false;
  };

  auto where = [&](int wi) {
    const Waypoint& w = req.waypoints[static_cast<std::size_t>(wi)];
    return "route: waypoint " + std::to_string(wi) + fmt(" (x %.3f, y %.3f, yaw %.3f): ", w.x_m, w.y_m, w.yaw_rad);
  };
  auto primitiveError = [&](int wi, const Failure& fail) {
    return RouteError(wi, where(wi) + "no foothold for the " + sideName(fail.side) + " foot near " +
                              fmt("(%.3f, %.3f): ", fail.where.x(), fail.where.y()) +
                              (fail.too_many_steps
                                   ? "the route needs more than " + std::to_string(options_.max_steps) + " steps"
                                   : describe(fail.check, terrain)));
  };

  std::vector<detail::PlacedStep> searched;
  for (std::size_t i = 0; i < req.waypoints.size(); ++i) {
    const Waypoint& w = req.waypoints[i];
    const int wi = static_cast<int>(i);
    const double dx = w.x_m - body.x, dy = w.y_m - body.y;
    const double dist = std::hypot(dx, dy);
    const std::size_t steps_before = steps.size();
    const Feet feet_before = feet;
    const Pose2 body_before = body;
    Failure fail;
    bool ok = true;
    // Motion primitives first (the plan of a clear route), the footstep search when they fail.
    if (dist > req.face_travel_min_m) {
      const double dir = std::atan2(dy, dx);
      Pose2 e1{body.x, body.y, dir};
      ok = primitive(body, e1, fail);
      if (ok) body = e1;
      Pose2 e2{w.x_m, w.y_m, body.yaw};
      ok = ok && primitive(body, e2, fail);
      if (ok) body = e2;
      Pose2 e3{w.x_m, w.y_m, w.yaw_rad};
      ok = ok && primitive(body, e3, fail);
      if (ok) body = e3;
    } else {
      Pose2 e{w.x_m, w.y_m, w.yaw_rad};
      ok = primitive(body, e, fail);
      if (ok) body = e;
    }
    if (ok) continue;
    steps.resize(steps_before);
    feet = feet_before;
    body = body_before;
    if (!options_.search || fail.too_many_steps) throw primitiveError(wi, fail);
    searched.clear();
    const int next_swing = feet.last_moved >= 0 ? index(otherSide(static_cast<Side>(feet.last_moved))) : -1;
    const detail::SearchOutcome out = detail::searchFootsteps(stepper, limits_, options_, lim, terrain, feet.place,
                                                              next_swing, {w.x_m, w.y_m, w.yaw_rad}, searched);
    if (!out.found) {
      const std::string obstacle = detail::objectName(terrain, out.blocking_object);
      std::string why;
      if (out.goal_blocked) {
        why = std::string("the goal stance does not fit (the ") + sideName(out.goal_side) + " foot): " +
              describe(out.blocking, terrain);
      } else if (out.cut_off) {
        why = "it cuts the goal off from the start" +
              fmt(": its top (%.3f m) is more than the robot's step-height limit (%.3f m) above the highest support "
                  "the feet can reach (%.3f m), ",
                  out.cut_off_top_m, limits_.max_step_up_m, out.highest_support_m) +
              fmt("and no way around it lies within %.3f m of the route (coarse reachability on %.3f m cells: no "
                  "foothold expanded)",
                  options_.search_margin_m, out.reach_cell_m);
      } else if (out.wall_guard) {
        // The safety net, not the budget: this message depends on the machine's speed.
        why = "the search was stopped by its wall-clock safety guard" +
              fmt(" (%.1f s, after %.0f of the %.0f footholds of the expansion budget", options_.search_wall_guard_s,
                  double(out.expansions), double(options_.search_expansion_budget)) +
              fmt(", nearest %.3f m from the goal); the nearest steps have no foothold: ", out.closest_m) +
              describe(out.blocking, terrain);
      } else if (out.budget_spent) {
        why = "no path found within the expansion budget" +
              fmt(" (%.0f footholds expanded, nearest %.3f m from the goal); ", double(out.expansions), out.closest_m) +
              "the nearest steps have no foothold: " + describe(out.blocking, terrain);
      } else {
        why = "no foothold within the robot's step limits leads there" +
              fmt(" (searched %.3f m around the route, nearest %.3f m from the goal): ", options_.search_margin_m,
                  out.closest_m) +
              describe(out.blocking, terrain);
      }
      RouteError e(wi, where(wi) + "unreachable: " + obstacle + ", " + why);
      e.obstacle = out.blocking_object >= 0 ? terrain.objects()[static_cast<std::size_t>(out.blocking_object)].id : "";
      e.search_time_s = out.time_s;
      e.search_expansions = out.expansions;
      e.search_budget_spent = out.budget_spent;
      e.search_wall_guard = out.wall_guard;
      e.search_cut_off = out.cut_off;
      throw e;
    }
    for (const detail::PlacedStep& ps : searched) {
      const gait::FootPlacement& G = feet.place[static_cast<std::size_t>(index(otherSide(ps.side)))];
      gait::FootstepPlanStep st;
      st.side = ps.side;
      st.placement = ps.placement;
      stepDownTiming(req, G, feet.place[static_cast<std::size_t>(index(ps.side))], st);
      if (steps.size() >= static_cast<std::size_t>(options_.max_steps)) {
        throw RouteError(wi, where(wi) + "the route needs more than " + std::to_string(options_.max_steps) + " steps");
      }
      steps.push_back(st);
      feet.place[static_cast<std::size_t>(index(ps.side))] = ps.placement;
      feet.last_moved = index(ps.side);
    }
    body = Pose2{w.x_m, w.y_m, w.yaw_rad};
  }
  // The robot's capability envelope (envelope.hpp): a route outside it is refused before walking.
  if (options_.check_envelope) {
    if (const auto v = envelopeViolation(limits_.envelope, req.feet, steps, terrain)) {
      RouteError e(-1, "route: outside the robot's capability envelope: " + v->message);
      e.envelope_limit = v->limit;
      throw e;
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
