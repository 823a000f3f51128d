// Footstep search: weighted A* over a foothold lattice (footstep_search.hpp).
#include "footstep_search.hpp"
#include "reachability.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <queue>
#include <unordered_map>

namespace walk::scenario::detail {

namespace {

struct Node {
  gait::FootPlacement foot;
  Side side = Side::Left;
  int parent = -1;  // the other foot's last place (a node); -1 for the pre-root feet
  double g = 0.0;
  bool closed = false;
  bool root = false;  // one of the feet where the search starts
};

// A candidate step of the swing foot in the stance foot's frame.
enum class StepKind { walk, straight, side, turn, long_step };
struct Offset {
  double dx = 0, dy = 0, dyaw = 0;  // in the stance frame; dy toward the swing side
  StepKind kind = StepKind::walk;   // straight: the step of the step length along the heading
};

// Open list entry; ties broken by the node's index (first created first), so the order of
// expansion, and the plan, depend on the input only.
struct Open {
  double f;
  int node;
  bool operator>(const Open& o) const { return f > o.f || (f == o.f && node > o.node); }
};

// Middle of the feet when the other foot stands at its nominal place beside `foot`.
Eigen::Vector2d nominalMiddle(const gait::FootPlacement& foot, Side side, double separation_m) {
  const double h = 0.5 * separation_m * sideSign(side);
  return {foot.x_m + std::sin(foot.yaw_rad) * h, foot.y_m - std::cos(foot.yaw_rad) * h};
}

Eigen::Vector2d nominalFootAt(const SearchGoal& g, Side side, double separation_m) {
  const double h = 0.5 * separation_m * sideSign(side);
  return {g.x_m - std::sin(g.yaw_rad) * h, g.y_m + std::cos(g.yaw_rad) * h};
}

}  // namespace

SearchOutcome searchFootsteps(const Stepper& stepper, const gait::GaitLimits& L, const RoutePlannerOptions& o,
                              const StepLimits& lim, const terrain::Terrain& t,
                              const std::array<gait::FootPlacement, 2>& feet, int next_swing, const SearchGoal& goal,
                              std::vector<PlacedStep>& out) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  SearchOutcome res;
  const double sep = lim.foot_separation_m;
  const double Ls = lim.step_length_m, Bs = lim.back_step_m, Ss = lim.side_step_m, Ts = lim.turn_step_rad;

  // The goal stance itself: both footholds on the terrain with room for the body.
  std::array<gait::FootPlacement, 2> goal_feet;
  for (Side s : {Side::Left, Side::Right}) {
    const Eigen::Vector2d p = nominalFootAt(goal, s, sep);
    const FootholdFit fit = fitFoothold(t, L, s, p.x(), p.y(), goal.yaw_rad, o.height_tolerance_m, lim.edge_margin_m,
                                        L.max_toe_overhang_m, L.toe_overhang_min_drop_m);
    goal_feet[static_cast<std::size_t>(index(s))] = {p.x(), p.y(), fit.z_m, goal.yaw_rad};
    if (!fit.ok) {
      res.goal_blocked = true;
      res.goal_side = s;
      res.blocking.reason = Reason::off_terrain;
      res.blocking.fit = fit;
      res.blocking_object = blockingObject(res.blocking);
      res.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
      return res;
    }
  }
  {
    const Check room = stepper.bodyRoom(goal_feet[0], goal_feet[1]);
    const double dz = std::abs(goal_feet[0].z_m - goal_feet[1].z_m);
    if (room.reason != Reason::none || dz > L.max_step_up_m) {
      res.goal_blocked = true;
      res.blocking = room;
      if (room.reason == Reason::none) {
        res.blocking.reason = Reason::step_height;
        res.blocking.value = dz;
        res.blocking.limit = L.max_step_up_m;
        res.blocking.object = goal_feet[0].z_m > goal_feet[1].z_m
                                  ? fitFoothold(t, L, Side::Left, goal_feet[0].x_m, goal_feet[0].y_m, goal.yaw_rad).object
                                  : fitFoothold(t, L, Side::Right, goal_feet[1].x_m, goal_feet[1].y_m, goal.yaw_rad).object;
      }
      res.blocking_object = blockingObject(res.blocking);
      res.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
      return res;
    }
  }

  // Lattice and step set.
  const double cell = std::max(0.005, o.search_cell_fraction * Ls);
  const int n_yaw = std::max(8, static_cast<int>(std::ceil(2.0 * std::numbers::pi / (0.5 * Ts))));
  const double yaw_bin = 2.0 * std::numbers::pi / n_yaw;
  // The step set (the gait's and the controller's steps, as the motion primitives make them):
  // straight steps along the stance foot's heading at the foot separation (back, in place, up to
  // the step length), side steps in place, turns on the spot about the feet's middle (the swing
  // foot to its nominal place beside the turned middle, as the primitives' turn increments), and
  // long steps beyond the step length (onto or off a block, over a gap) tried only where the
  // straight step does not land. Walking diagonally or turning while stepping far left the feet
  // splayed and the small robot off its ZMP reference in Bullet.
  std::vector<Offset> offsets;
  {
    for (double dx : {Ls, 0.75 * Ls, 0.5 * Ls, 0.25 * Ls, 0.0, -0.5 * Bs, -Bs})
      offsets.push_back({dx, sep, 0.0, dx == Ls ? StepKind::straight : StepKind::walk});
    for (double dy : {sep + 0.5 * Ss, sep + Ss, sep - 0.5 * Ss}) offsets.push_back({0.0, dy, 0.0, StepKind::side});
    for (double dyaw : {0.5 * Ts, -0.5 * Ts, Ts, -Ts}) {
      // The swing foot beside the middle turned by dyaw: middle + R(dyaw) (0, sep / 2).
      offsets.push_back({-std::sin(dyaw) * 0.5 * sep, 0.5 * sep + std::cos(dyaw) * 0.5 * sep, dyaw, StepKind::turn});
    }
    // Long steps: beyond the step length in eighths of a foot length up to the reach, far enough
    // to put a whole sole past an edge.
    const double far = std::min(0.95 * lim.max_distance_m, Ls + L.footLength() + 2.0 * lim.edge_margin_m + 2.0 * cell);
    for (double dx = Ls + 0.125 * L.footLength(); dx <= far + 1e-9; dx += 0.125 * L.footLength())
      for (double dy : {sep, sep - 0.5 * Ss}) offsets.push_back({dx, dy, 0.0, StepKind::long_step});
  }

  // Region: the box around the start and the goal, grown by the search margin.
  const Eigen::Vector2d m0(0.5 * (feet[0].x_m + feet[1].x_m), 0.5 * (feet[0].y_m + feet[1].y_m));
  const Eigen::Vector2d gxy(goal.x_m, goal.y_m);
  const Eigen::Vector2d lo = m0.cwiseMin(gxy).array() - o.search_margin_m;
  const Eigen::Vector2d hi = m0.cwiseMax(gxy).array() + o.search_margin_m;
  // Coarse reachability first (reachability.hpp): a goal cut off by objects the feet cannot get
  // over is refused at once, before any expansion. No foothold leaves the region grown by half
  // the foot separation and the wiggle.
  {
    const double grow = 0.5 * sep + std::max(0, o.search_wiggle_steps) * 0.5 * cell + 1e-6;
    const gait::FootPlacement& gl = goal_feet[static_cast<std::size_t>(index(Side::Left))];
    const Reachability reach = coarseReachability(L, o, lim, t, feet, Eigen::Vector2d(gl.x_m, gl.y_m), lo, hi, grow);
    if (reach.checked && !reach.connected) {
      res.cut_off = true;
      res.blocking_object = reach.blocking_object;
      res.cut_off_top_m = reach.blocking_top_m;
      res.highest_support_m = reach.highest_support_m;
      res.reach_cell_m = reach.cell_m;
      res.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
      return res;
    }
  }
  // Body-path distance to the goal (IHMC's body path, here as the heuristic): Dijkstra from the
  // goal over a grid of the region, a move into a cell costing its length, x (1 + penalty) where
  // the height changes by more than a step or the head room is too low. Not a pruning: the
  // footstep checks decide what is feasible.
  const double hc = std::max(0.02, 0.5 * Ls);
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / hc)) + 1;
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / hc)) + 1;
  // Two maps: dmap (the anchor) as above, and rough_map, the same path where the height changes
  // within a sole's reach of a cell (an edge, a cluster of blocks: a foot may not fit there) cost
  // x (1 + search_rough_penalty) and a height change what the footsteps pay for it (see the open
  // lists below).
  std::vector<double> dmap(static_cast<std::size_t>(nx * ny), std::numeric_limits<double>::infinity());
  std::vector<double> rough_map;
  const bool two_heuristics = o.search_rough_penalty > 0.0;
  {
    std::vector<double> height(dmap.size());
    std::vector<char> low_roof(dmap.size());
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const double x = lo.x() + ix * hc, y = lo.y() + iy * hc;
        const auto k = static_cast<std::size_t>(iy * nx + ix);
        height[k] = t.groundHeight(x, y);
        low_roof[k] = t.overheadClearance(x, y, height[k] + 1e-3) - height[k] < stepper.headRoomNeeded();
        // The head-room check looks this far around the soles: a cell that near a low underside
        // is as bad as one under it (the body path then keeps the robot's reach away from a bar).
        const double grow = stepper.headRoomReach();
        for (const terrain::TerrainObject& ob : t.objects()) {
          if (low_roof[k] || ob.bottom_z_m <= height[k] + 1e-3 || ob.bottom_z_m - height[k] >= stepper.headRoomNeeded())
            continue;
          // Nearest point of the footprint to the cell, in the footprint's frame.
          const double cy = std::cos(ob.yaw_rad), sy = std::sin(ob.yaw_rad);
          const double ux = cy * (x - ob.center_xy_m.x()) + sy * (y - ob.center_xy_m.y());
          const double uy = -sy * (x - ob.center_xy_m.x()) + cy * (y - ob.center_xy_m.y());
          const double ox = std::max(0.0, std::abs(ux) - ob.half_size_m.x());
          const double oy = std::max(0.0, std::abs(uy) - ob.half_size_m.y());
          if (ox <= grow && oy <= grow) low_roof[k] = 1;
        }
      }
    auto cellOf = [&](const Eigen::Vector2d& p) {
      const int ix = std::clamp(static_cast<int>(std::lround((p.x() - lo.x()) / hc)), 0, nx - 1);
      const int iy = std::clamp(static_cast<int>(std::lround((p.y() - lo.y()) / hc)), 0, ny - 1);
      return iy * nx + ix;
    };
    // Rough cells: the heights within a sole's reach (+ the edge margin) of the cell differ by more
    // than the foothold tolerance (separable min / max filters over the window).
    std::vector<char> rough;
    if (two_heuristics) {
      rough.assign(dmap.size(), 0);
      double sole_reach = 0.0;
      for (Side sd : {Side::Left, Side::Right})
        sole_reach = std::max(sole_reach, L.footMin(sd).cwiseAbs().cwiseMax(L.footMax(sd).cwiseAbs()).norm());
      const int rw = static_cast<int>(std::ceil((sole_reach + lim.edge_margin_m) / hc));
      std::vector<double> row_min(dmap.size()), row_max(dmap.size());
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
          double mn = std::numeric_limits<double>::infinity(), mx = -mn;
          for (int jx = std::max(0, ix - rw); jx <= std::min(nx - 1, ix + rw); ++jx) {
            const double h = height[static_cast<std::size_t>(iy * nx + jx)];
            mn = std::min(mn, h);
            mx = std::max(mx, h);
          }
          row_min[static_cast<std::size_t>(iy * nx + ix)] = mn;
          row_max[static_cast<std::size_t>(iy * nx + ix)] = mx;
        }
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
          double mn = std::numeric_limits<double>::infinity(), mx = -mn;
          for (int jy = std::max(0, iy - rw); jy <= std::min(ny - 1, iy + rw); ++jy) {
            mn = std::min(mn, row_min[static_cast<std::size_t>(jy * nx + ix)]);
            mx = std::max(mx, row_max[static_cast<std::size_t>(jy * nx + ix)]);
          }
          rough[static_cast<std::size_t>(iy * nx + ix)] = mx - mn > o.height_tolerance_m;
        }
    }
    // A height change within a step costs what the footsteps pay for it (both feet, in the map's
    // units: the heuristic is (2 + search_step_cost) x the map distance).
    const double H = std::max(L.max_step_up_m, 1e-3);
    const double dz_cost = 2.0 * o.search_height_weight * Ls / ((2.0 + o.search_step_cost) * H * H);
    using QE = std::pair<double, int>;
    const int g0 = cellOf(gxy);
    auto bodyPath = [&](std::vector<double>& map, bool with_rough) {
      std::priority_queue<QE, std::vector<QE>, std::greater<QE>> q;
      map[static_cast<std::size_t>(g0)] = 0.0;
      q.push({0.0, g0});
      while (!q.empty()) {
        const auto [d, k] = q.top();
        q.pop();
        if (d > map[static_cast<std::size_t>(k)]) continue;
        const int ix = k % nx, iy = k / nx;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const int jx = ix + dx, jy = iy + dy;
            if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
            const int j = jy * nx + jx;
            const double dz = height[static_cast<std::size_t>(j)] - height[static_cast<std::size_t>(k)];
            const bool bad = std::abs(dz) > L.max_step_up_m || low_roof[static_cast<std::size_t>(j)];
            double nd = d + hc * std::hypot(dx, dy) * (bad ? 1.0 + o.search_obstacle_penalty : 1.0);
            if (with_rough && !bad) {
              if (rough[static_cast<std::size_t>(j)]) nd += hc * std::hypot(dx, dy) * o.search_rough_penalty;
              nd += dz_cost * dz * dz;
            }
            if (nd < map[static_cast<std::size_t>(j)]) {
              map[static_cast<std::size_t>(j)] = nd;
              q.push({nd, j});
            }
          }
      }
    };
    bodyPath(dmap, false);
    if (two_heuristics) {
      rough_map.assign(dmap.size(), std::numeric_limits<double>::infinity());
      bodyPath(rough_map, true);
    }
  }
  auto mapDistance = [&](const std::vector<double>& dmap, const Eigen::Vector2d& p, double& dir) {
    const int ix = std::clamp(static_cast<int>(std::lround((p.x() - lo.x()) / hc)), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(std::lround((p.y() - lo.y()) / hc)), 0, ny - 1);
    const double here = dmap[static_cast<std::size_t>(iy * nx + ix)];
    double best_d = here;
    dir = std::atan2(gxy.y() - p.y(), gxy.x() - p.x());
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy;
        if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
        const double dj = dmap[static_cast<std::size_t>(jy * nx + jx)];
        if (dj < best_d) {
          best_d = dj;
          dir = std::atan2(double(dy), double(dx));
        }
      }
    return here;
  };
  const double goal_yaw = goal.yaw_rad;
  const double yaw_w = o.search_yaw_weight * Ls / std::max(Ts, 1e-3);  // metres per rad of turn
  const double step_cost = o.search_step_cost * Ls;
  const double near_goal = lim.max_distance_m + sep;
  // Searched steps keep the legs' reach with the COG a margin above its minimum (the gait's COG
  // profile smooths height changes and may dip below the midway point).
  const double cog_margin = o.search_cog_margin_fraction * std::max(0.0, L.max_cog_height_m - L.min_cog_height_m);

  auto heuristic = [&](const Eigen::Vector2d& mid, double yaw, int which = 0) {
    const double straight = (gxy - mid).norm();
    double dir = 0.0;
    const double dist = std::max(straight, mapDistance(which == 0 ? dmap : rough_map, mid, dir));
    double h = 2.0 * dist + (dist / std::max(Ls, 1e-3)) * step_cost;
    const double turn_goal = std::abs(wrapAngle(goal_yaw - yaw));
    if (straight > 2.0 * Ls) {
      h += yaw_w * (std::abs(wrapAngle(dir - yaw)) + 0.25 * turn_goal);
    } else {
      h += yaw_w * turn_goal;
    }
    return h;
  };
  auto keyOf = [&](Side s, double x, double y, double yaw) {
    const auto ix = static_cast<std::int64_t>(std::llround(x / cell)) + (1 << 20);
    const auto iy = static_cast<std::int64_t>(std::llround(y / cell)) + (1 << 20);
    std::int64_t iyaw = std::llround(yaw / yaw_bin) % n_yaw;
    if (iyaw < 0) iyaw += n_yaw;
    return (static_cast<std::uint64_t>(ix) << 34) | (static_cast<std::uint64_t>(iy) << 12) |
           (static_cast<std::uint64_t>(iyaw) << 1) | static_cast<std::uint64_t>(index(s));
  };
  // A step of the swing foot from `from` to `to` beside the stance foot: the step, the foot's
  // travel and turn, the height change, and its shape against the nominal step in the stance
  // foot's frame (as IHMC's ideal-step cost): longer than the step length, feet turned apart
  // (splay), closer or wider than the foot separation.
  auto stepCost = [&](const gait::FootPlacement& from, const gait::FootPlacement& to,
                      const gait::FootPlacement& stance, Side swing_side) {
    const double c = std::cos(stance.yaw_rad), s = std::sin(stance.yaw_rad);
    const double ex = to.x_m - stance.x_m, ey = to.y_m - stance.y_m;
    const double fwd = c * ex + s * ey;
    const double lat = sideSign(swing_side) * (-s * ex + c * ey);
    const double dz = (to.z_m - from.z_m) / std::max(L.max_step_up_m, 1e-3);
    // A step up or down faces the edge it crosses: the foot's heading against the normal of the
    // higher support's edge nearest the lower foot (boxes and ramps have their edges along their
    // own axes); walking along an edge while stepping over it climbed stairs obliquely.
    double edge = 0.0;
    if (std::abs(to.z_m - from.z_m) > 1e-3 && o.search_edge_angle_weight > 0.0) {
      const bool up = to.z_m > from.z_m;
      const gait::FootPlacement& hi_foot = up ? to : from;
      const gait::FootPlacement& lo_foot = up ? from : to;
      const int ob = t.supportUnder(hi_foot.x_m, hi_foot.y_m, hi_foot.z_m + 1e-3).object;
      if (ob >= 0) {
        const terrain::TerrainObject& obj = t.objects()[static_cast<std::size_t>(ob)];
        const double cy = std::cos(obj.yaw_rad), sy = std::sin(obj.yaw_rad);
        const double dx = lo_foot.x_m - obj.center_xy_m.x(), dy = lo_foot.y_m - obj.center_xy_m.y();
        const double u = cy * dx + sy * dy, v = -sy * dx + cy * dy;
        const bool across_x = std::abs(u) / std::max(obj.half_size_m.x(), 1e-6) >= std::abs(v) / std::max(obj.half_size_m.y(), 1e-6);
        const double normal = obj.yaw_rad + (across_x ? 0.0 : 0.5 * std::numbers::pi);
        const double a = to.yaw_rad - normal;
        edge = std::abs(a - std::numbers::pi * std::round(a / std::numbers::pi));
      }
    }
    return step_cost + std::hypot(to.x_m - from.x_m, to.y_m - from.y_m) + o.search_edge_angle_weight * Ls * edge +
           yaw_w * std::abs(wrapAngle(to.yaw_rad - from.yaw_rad)) + o.search_height_weight * Ls * dz * dz +
           o.search_long_step_weight * std::max(0.0, std::abs(fwd) - Ls) +
           o.search_splay_weight * yaw_w * std::abs(wrapAngle(to.yaw_rad - stance.yaw_rad)) +
           o.search_lateral_weight * std::abs(lat - sep);
  };

  // Each expansion's candidates are checked against the objects near its step only (the same
  // checks and the same answers: an object whose footprint lies farther than `reach` from every
  // sole of a step, its swing path and its body never meets one of the step's queries): the sole
  // rectangle grown by the edge margins, the body-room circle around the feet's middle, the swing
  // path, and, for an object whose underside is above the ground (overhead, floating or stacked),
  // the head-room box around the soles. The local terrains (the objects in their order, so that
  // ties resolve as in the whole terrain) are kept per set of objects; a far step gets the ground
  // plane alone. Object indices in the checks are mapped back to the whole terrain's.
  double reach_floor = 0.0;
  for (Side sd : {Side::Left, Side::Right}) {
    const Eigen::Vector2d a = L.footMin(sd).cwiseAbs().cwiseMax(L.footMax(sd).cwiseAbs());
    reach_floor = std::max(reach_floor, a.norm());
  }
  reach_floor += lim.edge_margin_m + std::max(0.0, o.step_down_edge_margin_foot_lengths) * L.footLength();
  reach_floor = std::max(reach_floor, stepper.bodyRadius()) + 0.01;
  const double reach_raised =
      std::max(reach_floor, stepper.headRoomReach() * std::sqrt(2.0) + 0.01);
  std::vector<Eigen::Vector4d> object_box;  // x min, y min, x max, y max of each footprint, grown by its reach
  object_box.reserve(t.objects().size());
  for (const terrain::TerrainObject& ob : t.objects()) {
    const double cy = std::cos(ob.yaw_rad), sy = std::sin(ob.yaw_rad);
    const double r = ob.bottom_z_m > t.groundPlaneZ() + 1e-3 ? reach_raised : reach_floor;
    const double ex = std::abs(cy) * ob.half_size_m.x() + std::abs(sy) * ob.half_size_m.y() + r;
    const double ey = std::abs(sy) * ob.half_size_m.x() + std::abs(cy) * ob.half_size_m.y() + r;
    object_box.emplace_back(ob.center_xy_m.x() - ex, ob.center_xy_m.y() - ey, ob.center_xy_m.x() + ex,
                            ob.center_xy_m.y() + ey);
  }
  struct LocalStepper {
    terrain::Terrain terrain;
    Stepper stepper;
    std::vector<int> global;  // local object index -> the whole terrain's
    LocalStepper(const gait::GaitLimits& gl, const RoutePlannerOptions& opt, const StepLimits& sl, double ground_z)
        : terrain(ground_z), stepper(gl, opt, sl, terrain) {}
  };
  std::map<std::vector<int>, std::unique_ptr<LocalStepper>> locals;
  std::vector<int> near_ids;
  // The local stepper for every step whose soles and swing path lie in [x0, x1] x [y0, y1].
  auto localFor = [&](double x0, double y0, double x1, double y1) -> const LocalStepper& {
    near_ids.clear();
    for (std::size_t i = 0; i < object_box.size(); ++i) {
      const Eigen::Vector4d& b = object_box[i];
      if (b[0] <= x1 && b[2] >= x0 && b[1] <= y1 && b[3] >= y0) near_ids.push_back(static_cast<int>(i));
    }
    auto it = locals.find(near_ids);
    if (it == locals.end()) {
      auto ls = std::make_unique<LocalStepper>(L, o, lim, t.groundPlaneZ());
      for (int i : near_ids) ls->terrain.add(t.objects()[static_cast<std::size_t>(i)]);
      ls->global = near_ids;
      it = locals.emplace(near_ids, std::move(ls)).first;
    }
    return *it->second;
  };
  auto toGlobal = [](Check& c, const LocalStepper& ls) {
    auto map = [&](int& i) {
      if (i >= 0) i = ls.global[static_cast<std::size_t>(i)];
    };
    map(c.object);
    map(c.fit.object);
    map(c.fit.bad_object);
  };
  // Candidates land within this distance of the stance foot (the step set's reach and the wiggle).
  const double candidate_reach = o.search_max_distance_fraction * lim.max_distance_m +
                                 std::max(0, o.search_wiggle_steps) * 0.5 * cell + 1e-6;

  // Rejections: per object, a weight (more near the goal) and the reason at the nearest place.
  std::vector<double> block_weight(t.objects().size() + 1, 0.0);
  std::vector<double> block_dist(t.objects().size() + 1, std::numeric_limits<double>::infinity());
  std::vector<Check> block_check(t.objects().size() + 1);
  auto reject = [&](const Check& c, double dist_to_goal) {
    const int ob = blockingObject(c);
    const auto slot = static_cast<std::size_t>(ob + 1);
    block_weight[slot] += 1.0 / (1.0 + dist_to_goal / std::max(Ls, 1e-3));
    // The reason: the nearest rejection, one where the sole fits (a robot limit: "the step
    // changes height by ...") before one where it straddles an edge, and among those a limit no
    // order of steps avoids before the step-up order rule (step_up_from_behind: the trailing foot
    // meets the other below the riser first, and the step up from there is what fails).
    auto rank = [](Reason r) {
      return r == Reason::none || r == Reason::off_terrain ? 0 : (r == Reason::step_up_from_behind ? 1 : 2);
    };
    const int new_rank = rank(c.reason), old_rank = rank(block_check[slot].reason);
    if (new_rank > old_rank || (new_rank == old_rank && dist_to_goal < block_dist[slot])) {
      block_dist[slot] = dist_to_goal;
      block_check[slot] = c;
    }
  };

  std::vector<PlacedStep> best;
  bool have_best = false;
  double best_cost = std::numeric_limits<double>::infinity();
  double closest = (gxy - m0).norm();
  std::vector<Node> nodes;
  std::unordered_map<std::uint64_t, int> index_of;
  std::vector<PlacedStep> path;
  const int budget = std::max(1, o.search_expansion_budget);
  nodes.reserve(static_cast<std::size_t>(std::min(budget, 20000)) * 4);
  index_of.reserve(static_cast<std::size_t>(std::min(budget, 20000)) * 4);
  int total_expansions = 0;
  int improve_limit = budget;  // total expansions allowed once a plan is found
  bool budget_spent = false;
  bool wall_guard = false;
  double weight = o.search_initial_weight;

  for (int pass = 0; pass < o.search_max_passes && !budget_spent && !wall_guard; ++pass) {
    nodes.clear();
    index_of.clear();
    // Two open lists over the same nodes (shared multi-heuristic A*): list 0 ordered by the anchor
    // heuristic, list 1 by the rough one; expanded in turn, a node expanded from either is closed
    // for both. Every node generated goes into both lists, so the search stays complete (list 0
    // alone is the one-list search) and a plan is found when either heuristic leads to it.
    using OpenList = std::priority_queue<Open, std::vector<Open>, std::greater<Open>>;
    std::array<OpenList, 2> opens;
    {
      std::vector<Open> store;
      store.reserve(static_cast<std::size_t>(std::min(budget, 20000)) * 8);
      opens[0] = OpenList(std::greater<Open>{}, std::move(store));
      if (two_heuristics) {
        std::vector<Open> store1;
        store1.reserve(static_cast<std::size_t>(std::min(budget, 20000)) * 8);
        opens[1] = OpenList(std::greater<Open>{}, std::move(store1));
      }
    }
    const int n_lists = two_heuristics ? 2 : 1;
    auto pushOpen = [&](double g, const Eigen::Vector2d& mid, double yaw, int node) {
      for (int l = 0; l < n_lists; ++l) opens[static_cast<std::size_t>(l)].push({g + weight * heuristic(mid, yaw, l), node});
    };
    int turn = 0;
    // Roots: the last-placed foot of either side (next swing the other), unless the first swing is given.
    for (Side s : {Side::Left, Side::Right}) {
      if (next_swing >= 0 && index(otherSide(s)) != next_swing) continue;
      Node pre;
      pre.foot = feet[static_cast<std::size_t>(index(otherSide(s)))];
      pre.side = otherSide(s);
      nodes.push_back(pre);
      Node root;
      root.foot = feet[static_cast<std::size_t>(index(s))];
      root.side = s;
      root.parent = static_cast<int>(nodes.size()) - 1;
      root.root = true;
      nodes.push_back(root);
      pushOpen(0.0, nominalMiddle(root.foot, s, sep), root.foot.yaw_rad, static_cast<int>(nodes.size()) - 1);
    }
    int expansions = 0;
    int found_node = -1;
    std::array<PlacedStep, 2> finish{};
    int n_finish = 0;
    double found_cost = 0.0;
    for (;;) {
      // The next list in turn that has an entry (the other when it is empty).
      int l = turn;
      if (opens[static_cast<std::size_t>(l)].empty()) l = (l + 1) % n_lists;
      if (opens[static_cast<std::size_t>(l)].empty()) break;
      OpenList& open = opens[static_cast<std::size_t>(l)];
      const Open top = open.top();
      open.pop();
      Node& n = nodes[static_cast<std::size_t>(top.node)];
      if (n.closed) continue;
      n.closed = true;
      if (n.g >= best_cost) continue;  // cannot improve on the plan already found
      if (have_best && total_expansions >= improve_limit) break;  // a later pass: its share is spent
      if (total_expansions >= budget) {
        budget_spent = true;
        break;
      }
      ++expansions;
      ++total_expansions;
      turn = (l + 1) % n_lists;  // the other list's turn after an expansion
      // The safety net only: the budget above is what stops a search.
      if ((total_expansions & 63) == 0 &&
          std::chrono::duration<double>(Clock::now() - t0).count() > o.search_wall_guard_s) {
        wall_guard = true;
        break;
      }
      const Node stance = n;  // copy: nodes may grow below
      const gait::FootPlacement swing_from = nodes[static_cast<std::size_t>(stance.parent)].foot;
      const Side swing = otherSide(stance.side);
      const Eigen::Vector2d mid = nominalMiddle(stance.foot, stance.side, sep);
      const double dgoal = (gxy - mid).norm();
      closest = std::min(closest, (gxy - Eigen::Vector2d(0.5 * (stance.foot.x_m + swing_from.x_m),
                                                         0.5 * (stance.foot.y_m + swing_from.y_m)))
                                      .norm());

      // Goal: the swing foot to its goal place, then the stance foot to its own, when both are
      // steps of the step set's shape (within the step length forward or the back step, the side
      // step across, the turn step): the plan ends with the steps it walks, not one long diagonal.
      auto regular = [&](const gait::FootPlacement& stance_foot, Side swing_side, const gait::FootPlacement& to) {
        const double cs = std::cos(stance_foot.yaw_rad), sn = std::sin(stance_foot.yaw_rad);
        const double ex = to.x_m - stance_foot.x_m, ey = to.y_m - stance_foot.y_m;
        const double fwd = cs * ex + sn * ey, lat = sideSign(swing_side) * (-sn * ex + cs * ey);
        return fwd <= Ls + 1e-9 && fwd >= -Bs - 1e-9 && std::abs(lat - sep) <= Ss + 1e-9;
      };
      if (dgoal <= near_goal &&
          regular(stance.foot, swing, goal_feet[static_cast<std::size_t>(index(swing))]) &&
          regular(goal_feet[static_cast<std::size_t>(index(swing))], stance.side,
                  goal_feet[static_cast<std::size_t>(index(stance.side))])) {
        const gait::FootPlacement& A = goal_feet[static_cast<std::size_t>(index(swing))];
        const gait::FootPlacement& B = goal_feet[static_cast<std::size_t>(index(stance.side))];
        auto yawFail = [&](double dyaw) {
          Check y;
          y.reason = Reason::yaw;
          y.value = dyaw;
          y.limit = Ts;
          return y;
        };
        auto at = [](const gait::FootPlacement& p, const gait::FootPlacement& q) {
          return std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) < 1e-4 && std::abs(wrapAngle(p.yaw_rad - q.yaw_rad)) < 1e-4;
        };
        bool ok = true;
        double c_add = 0.0;
        int nf = 0;
        std::array<PlacedStep, 2> fin{};
        gait::FootPlacement a_place = swing_from;
        if (!at(swing_from, A)) {
          const Check ca = std::abs(wrapAngle(A.yaw_rad - stance.foot.yaw_rad)) > Ts + 1e-9
                               ? yawFail(wrapAngle(A.yaw_rad - stance.foot.yaw_rad))
                               : stepper.check(swing, A.x_m, A.y_m, A.yaw_rad, stance.foot, &swing_from, cog_margin, o.search_lift_off_cog_fraction);
          ok = ca.reason == Reason::none;
          if (ok) {
            a_place = ca.placement;
            fin[static_cast<std::size_t>(nf++)] = {swing, a_place};
            c_add += stepCost(swing_from, a_place, stance.foot, swing);
          } else {
            reject(ca, 0.0);
          }
        }
        if (ok && !at(stance.foot, B)) {
          const Check cb = std::abs(wrapAngle(B.yaw_rad - a_place.yaw_rad)) > Ts + 1e-9
                               ? yawFail(wrapAngle(B.yaw_rad - a_place.yaw_rad))
                               : stepper.check(stance.side, B.x_m, B.y_m, B.yaw_rad, a_place, &stance.foot, cog_margin, o.search_lift_off_cog_fraction);
          ok = cb.reason == Reason::none;
          if (ok) {
            fin[static_cast<std::size_t>(nf++)] = {stance.side, cb.placement};
            c_add += stepCost(stance.foot, cb.placement, a_place, stance.side);
          } else {
            reject(cb, 0.0);
          }
        }
        if (ok) {
          found_node = top.node;
          finish = fin;
          n_finish = nf;
          found_cost = stance.g + c_add;
          break;
        }
      }

      const double c = std::cos(stance.foot.yaw_rad), s = std::sin(stance.foot.yaw_rad);
      const double sg = sideSign(swing);
      // Long steps only where the straight step of the step length straddles the edge of a
      // support within the step height: on open ground and beside walls the plan keeps to the
      // step length.
      bool straight_off_terrain = false;
      const LocalStepper& local = localFor(std::min(stance.foot.x_m - candidate_reach, swing_from.x_m),
                                           std::min(stance.foot.y_m - candidate_reach, swing_from.y_m),
                                           std::max(stance.foot.x_m + candidate_reach, swing_from.x_m),
                                           std::max(stance.foot.y_m + candidate_reach, swing_from.y_m));
      for (const Offset& off : offsets) {
        if (off.kind == StepKind::long_step && !straight_off_terrain) continue;
        const double lat = sg * off.dy;
        const double fx = off.kind == StepKind::turn ? sg * off.dx : off.dx;  // the turn mirrored for a right swing
        const double dyaw = off.dyaw;
        const double px = stance.foot.x_m + c * fx - s * lat;
        const double py = stance.foot.y_m + s * fx + c * lat;
        // The candidate keeps its exact offset from the stance foot (the steps the gait walks);
        // the lattice cell only identifies the node (as hybrid A*).
        const double yaw = wrapAngle(stance.foot.yaw_rad + dyaw);
        if (std::hypot(px - swing_from.x_m, py - swing_from.y_m) < 1e-4 &&
            std::abs(wrapAngle(yaw - swing_from.yaw_rad)) < 1e-4)
          continue;  // no step
        const std::uint64_t key = keyOf(swing, px, py, yaw);
        const auto it = index_of.find(key);
        if (it != index_of.end() && nodes[static_cast<std::size_t>(it->second)].closed) continue;
        if (std::hypot(px - stance.foot.x_m, py - stance.foot.y_m) > o.search_max_distance_fraction * lim.max_distance_m)
          continue;  // the gait's reach is tight at the planner's longest steps
        gait::FootPlacement probe{px, py, 0.0, yaw};
        const Eigen::Vector2d cmid = nominalMiddle(probe, swing, sep);
        if ((cmid.array() < lo.array()).any() || (cmid.array() > hi.array()).any()) continue;
        Check ch = local.stepper.check(swing, px, py, yaw, stance.foot, &swing_from, cog_margin, o.search_lift_off_cog_fraction);
        if (off.kind == StepKind::straight && ch.reason == Reason::off_terrain &&
            std::abs(ch.fit.height_mismatch_m) <= L.max_step_up_m + 1e-6)
          straight_off_terrain = true;  // over the edge of something to step onto or off (not a wall)
        // Wiggle (IHMC's snap and wiggle): a sole over an edge moves away from the sample that is
        // off its plane, in steps of half a cell, keeping its lattice node.
        double wx = px, wy = py;
        for (int w = 0; w < o.search_wiggle_steps && ch.reason == Reason::off_terrain; ++w) {
          const int k = ch.fit.bad_sample >= 9 ? ch.fit.bad_sample - 9 : ch.fit.bad_sample;
          double ux = 0.0, uy = 0.0;  // away from the bad sample, sole frame
          if (k == 0 || k == 3 || k == 7) ux = 1.0;
          if (k == 1 || k == 2 || k == 5) ux = -1.0;
          if (k == 0 || k == 1 || k == 4) uy = 1.0;
          if (k == 2 || k == 3 || k == 6) uy = -1.0;
          if (ux == 0.0 && uy == 0.0) break;
          const double cy = std::cos(yaw), sy = std::sin(yaw), step = 0.5 * cell;
          wx += step * (cy * ux - sy * uy);
          wy += step * (sy * ux + cy * uy);
          ch = local.stepper.check(swing, wx, wy, yaw, stance.foot, &swing_from, cog_margin, o.search_lift_off_cog_fraction);
        }
        toGlobal(ch, local);
        if (ch.reason != Reason::none) {
          if (ch.reason == Reason::off_terrain && ch.fit.height_mismatch_m > L.max_step_up_m) {
            // The sole on the edge of something higher than a step: reported as what it is (the
            // robot's step-height limit), not as an edge it straddles.
            ch.reason = Reason::step_height;
            ch.value = ch.fit.height_mismatch_m;
            ch.limit = L.max_step_up_m;
            ch.object = ch.fit.bad_object;
          }
          reject(ch, (gxy - cmid).norm());
          continue;
        }
        // A long step changes height by at most a fraction of the step-height limit: a long step
        // over two stair treads left the gait's COG profile under its minimum height.
        if (off.kind == StepKind::long_step &&
            std::abs(ch.placement.z_m - stance.foot.z_m) > o.search_long_step_max_dz_fraction * L.max_step_up_m)
          continue;
        // Narrower long steps (less 3D reach) only down off a support: up, they left the gait's
        // COG under its minimum on stairs.
        if (off.kind == StepKind::long_step && off.dy < sep && !(ch.placement.z_m < stance.foot.z_m - 1e-3)) continue;
        const double g = stance.g + stepCost(swing_from, ch.placement, stance.foot, swing);
        if (it != index_of.end()) {
          Node& old = nodes[static_cast<std::size_t>(it->second)];
          if (g >= old.g) continue;
          old.g = g;
          old.foot = ch.placement;
          old.parent = top.node;
          pushOpen(g, cmid, yaw, it->second);
          continue;
        }
        Node child;
        child.foot = ch.placement;
        child.side = swing;
        child.parent = top.node;
        child.g = g;
        nodes.push_back(child);
        const int id = static_cast<int>(nodes.size()) - 1;
        index_of.emplace(key, id);
        pushOpen(g, cmid, yaw, id);
      }
    }
    ++res.passes;
    if (pass == 0 && found_node >= 0) {
      improve_limit = std::min(budget, total_expansions + static_cast<int>(std::ceil(o.search_improve_fraction * total_expansions)));
    }
    if (found_node >= 0 && found_cost < best_cost) {
      best_cost = found_cost;
      path.clear();
      for (int k = found_node; !nodes[static_cast<std::size_t>(k)].root; k = nodes[static_cast<std::size_t>(k)].parent) {
        const Node& nk = nodes[static_cast<std::size_t>(k)];
        path.push_back({nk.side, nk.foot});
      }
      std::reverse(path.begin(), path.end());
      for (int k = 0; k < n_finish; ++k) path.push_back(finish[static_cast<std::size_t>(k)]);
      best = path;
      have_best = true;
    }
    if (found_node < 0 && !have_best) break;  // nothing at this weight: a lower one will not find more
    if (weight <= 1.0 + 1e-9 || total_expansions >= improve_limit) break;
    weight = std::max(1.0, weight * o.search_weight_decrease);
  }

  res.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  res.expansions = total_expansions;
  res.closest_m = closest;
  if (have_best) {
    res.found = true;
    out.insert(out.end(), best.begin(), best.end());
    return res;
  }
  res.budget_spent = budget_spent;
  res.wall_guard = wall_guard;
  // The object that blocked most (ground-plane rejections only when nothing else blocked).
  std::size_t pick = 0;
  double w_best = -1.0;
  for (std::size_t i = 1; i < block_weight.size(); ++i) {
    if (block_weight[i] > w_best && block_weight[i] > 0.0) {
      w_best = block_weight[i];
      pick = i;
    }
  }
  if (w_best < 0.0) pick = 0;
  res.blocking = block_check[pick];
  res.blocking_object = static_cast<int>(pick) - 1;
  return res;
}

}  // namespace walk::scenario::detail
