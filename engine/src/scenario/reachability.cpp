// Coarse reachability before the footstep search (reachability.hpp).
#include "reachability.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

namespace walk::scenario::detail {

namespace {
constexpr double kTol_m = 1e-9;
}  // namespace

Reachability coarseReachability(const gait::GaitLimits& L, const RoutePlannerOptions& o, const StepLimits& lim,
                                const terrain::Terrain& t, const std::array<gait::FootPlacement, 2>& feet,
                                const Eigen::Vector2d& goal_left, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                double grow_m) {
  Reachability r;
  if (!o.check_body_room) return r;  // no swing-path check: the argument does not hold
  r.checked = true;
  const double H = L.max_step_up_m;
  const auto& objs = t.objects();
  const std::size_t n = objs.size();

  // Z: the highest support a foothold can stand on (a chain of tops each within H of what is reached).
  auto lowestTop = [](const terrain::TerrainObject& ob) { return ob.top_z_m - std::abs(ob.top_slope) * ob.half_size_m.x(); };
  auto highestTop = [](const terrain::TerrainObject& ob) { return ob.top_z_m + std::abs(ob.top_slope) * ob.half_size_m.x(); };
  double z_reach = std::max({t.groundPlaneZ(), feet[0].z_m, feet[1].z_m});
  std::vector<char> reached(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (reached[i] || objs[i].type == terrain::ObjectType::overhead) continue;
      if (lowestTop(objs[i]) <= z_reach + H + kTol_m) {
        reached[i] = 1;
        z_reach = std::max(z_reach, highestTop(objs[i]));
        changed = true;
      }
    }
  }
  r.highest_support_m = z_reach;
  std::vector<int> tall;
  for (std::size_t i = 0; i < n; ++i)
    if (!reached[i] && objs[i].type != terrain::ObjectType::overhead) tall.push_back(static_cast<int>(i));
  if (tall.empty()) return r;  // nothing the feet cannot reach over: connected

  // The grid: the box no foothold leaves, and the start feet.
  const double D = lim.max_distance_m;
  const double start_gap = std::hypot(feet[0].x_m - feet[1].x_m, feet[0].y_m - feet[1].y_m);
  const double s = std::max(2.0 * D, D + start_gap) / 8.0;  // the foot's path: points at most s apart
  Eigen::Vector2d g_lo = lo.array() - grow_m, g_hi = hi.array() + grow_m;
  for (const auto& f : feet) {
    g_lo = g_lo.cwiseMin(Eigen::Vector2d(f.x_m, f.y_m));
    g_hi = g_hi.cwiseMax(Eigen::Vector2d(f.x_m, f.y_m));
  }
  g_lo = g_lo.cwiseMin(goal_left);
  g_hi = g_hi.cwiseMax(goal_left);
  double hc = s / 3.0;
  const double area = (g_hi.x() - g_lo.x()) * (g_hi.y() - g_lo.y());
  constexpr double kMaxCells = 250000.0;
  if (area / (hc * hc) > kMaxCells) hc = std::sqrt(area / kMaxCells);  // coarser: still conservative, blocks less
  const int nx = static_cast<int>(std::ceil((g_hi.x() - g_lo.x()) / hc)) + 1;
  const int ny = static_cast<int>(std::ceil((g_hi.y() - g_lo.y()) / hc)) + 1;
  r.cell_m = hc;
  r.cells = nx * ny;
  const auto N = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  // Cell (ix, iy) is [g_lo + ix hc, g_lo + (ix + 1) hc] on each axis.
  std::vector<int> blocked(N, -1);  // the tall object that wholly covers the cell, -1: none
  for (int i : tall) {
    const terrain::TerrainObject& ob = objs[static_cast<std::size_t>(i)];
    const double c = std::cos(ob.yaw_rad), sn = std::sin(ob.yaw_rad);
    const double ex = std::abs(c) * ob.half_size_m.x() + std::abs(sn) * ob.half_size_m.y();
    const double ey = std::abs(sn) * ob.half_size_m.x() + std::abs(c) * ob.half_size_m.y();
    const int ix0 = std::max(0, static_cast<int>(std::floor((ob.center_xy_m.x() - ex - g_lo.x()) / hc)));
    const int ix1 = std::min(nx - 1, static_cast<int>(std::floor((ob.center_xy_m.x() + ex - g_lo.x()) / hc)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((ob.center_xy_m.y() - ey - g_lo.y()) / hc)));
    const int iy1 = std::min(ny - 1, static_cast<int>(std::floor((ob.center_xy_m.y() + ey - g_lo.y()) / hc)));
    auto inside = [&](double x, double y) {
      const double dx = x - ob.center_xy_m.x(), dy = y - ob.center_xy_m.y();
      const double u = c * dx + sn * dy, v = -sn * dx + c * dy;
      return std::abs(u) < ob.half_size_m.x() - 1e-7 && std::abs(v) < ob.half_size_m.y() - 1e-7;
    };
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double x0 = g_lo.x() + ix * hc, y0 = g_lo.y() + iy * hc;
        // Convex footprint: the cell is inside when its four corners are.
        if (inside(x0, y0) && inside(x0 + hc, y0) && inside(x0, y0 + hc) && inside(x0 + hc, y0 + hc))
          blocked[static_cast<std::size_t>(iy) * nx + ix] = i;
      }
  }
  // Core cells: blocked, and every cell within s / 2 of it blocked (outside the grid counts as
  // blocked: no foothold or sample lies there).
  std::vector<std::pair<int, int>> ring;
  const int k = static_cast<int>(std::floor(0.5 * s / hc)) + 1;
  for (int dy = -k; dy <= k; ++dy)
    for (int dx = -k; dx <= k; ++dx) {
      const double gx = std::max(0, std::abs(dx) - 1) * hc, gy = std::max(0, std::abs(dy) - 1) * hc;
      if ((dx != 0 || dy != 0) && gx * gx + gy * gy <= 0.25 * s * s + kTol_m) ring.emplace_back(dx, dy);
    }
  std::vector<char> core(N, 0);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      if (blocked[static_cast<std::size_t>(iy) * nx + ix] < 0) continue;
      bool all = true;
      for (const auto& [dx, dy] : ring) {
        const int jx = ix + dx, jy = iy + dy;
        if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
        if (blocked[static_cast<std::size_t>(jy) * nx + jx] < 0) {
          all = false;
          break;
        }
      }
      core[static_cast<std::size_t>(iy) * nx + ix] = all ? 1 : 0;
    }

  auto cellOf = [&](double x, double y) {
    const int ix = std::clamp(static_cast<int>(std::floor((x - g_lo.x()) / hc)), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((y - g_lo.y()) / hc)), 0, ny - 1);
    return iy * nx + ix;
  };
  const int start = cellOf(feet[0].x_m, feet[0].y_m), goal = cellOf(goal_left.x(), goal_left.y());
  std::vector<char> seen(N, 0);
  std::deque<int> q;
  if (!core[static_cast<std::size_t>(start)]) {
    seen[static_cast<std::size_t>(start)] = 1;
    q.push_back(start);
  }
  while (!q.empty()) {
    const int c = q.front();
    q.pop_front();
    if (c == goal) return r;  // connected
    const int ix = c % nx, iy = c / nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy;
        if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
        const auto j = static_cast<std::size_t>(jy) * nx + jx;
        if (seen[j] || core[j]) continue;
        seen[j] = 1;
        q.push_back(static_cast<int>(j));
      }
  }
  r.connected = false;
  // The tall object most in the way: core cells bordering the reached ones, weighted toward the goal.
  std::vector<double> weight(n, 0.0);
  const double unit = std::max(lim.step_length_m, 1e-3);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const auto c = static_cast<std::size_t>(iy) * nx + ix;
      if (!core[c]) continue;
      bool borders = false;
      for (int dy = -1; dy <= 1 && !borders; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx, jy = iy + dy;
          if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
          if (seen[static_cast<std::size_t>(jy) * nx + jx]) {
            borders = true;
            break;
          }
        }
      if (!borders && c != static_cast<std::size_t>(goal)) continue;
      const double x = g_lo.x() + (ix + 0.5) * hc, y = g_lo.y() + (iy + 0.5) * hc;
      weight[static_cast<std::size_t>(blocked[c])] += 1.0 / (1.0 + std::hypot(x - goal_left.x(), y - goal_left.y()) / unit);
    }
  double best = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (weight[i] > best) {
      best = weight[i];
      r.blocking_object = static_cast<int>(i);
    }
  if (r.blocking_object >= 0) r.blocking_top_m = lowestTop(objs[static_cast<std::size_t>(r.blocking_object)]);
  return r;
}

}  // namespace walk::scenario::detail
