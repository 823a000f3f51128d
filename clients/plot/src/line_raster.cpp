// Capsule rasterisation by rows: for each pixel row only the columns the segment can reach
// are visited, so steep and long segments cost about length x width pixels.
#include "line_raster.hpp"

#include <algorithm>
#include <cmath>

namespace walk::plot {
namespace {

struct DashPattern {
  double on = 0.0, period = 0.0;  // period 0: solid
};

DashPattern dashPattern(Dash dash, double width_px) {
  switch (dash) {
    case Dash::dashed: return {4.0 * width_px + 2.0, 7.0 * width_px + 4.0};
    case Dash::dotted: return {width_px, 3.0 * width_px + 1.0};
    case Dash::solid: break;
  }
  return {};
}

// Coverage factor of arc position s for a dash pattern (anti-aliased dash ends).
double dashCoverage(double s, const DashPattern& pat) {
  if (pat.period <= 0.0) return 1.0;
  const double phase = s - pat.period * std::floor(s / pat.period);
  if (phase <= pat.on) return std::clamp(0.5 + std::min(phase, pat.on - phase), 0.0, 1.0);
  return std::clamp(0.5 - std::min(phase - pat.on, pat.period - phase), 0.0, 1.0);
}

// Liang-Barsky: clips a + t (b - a) to the box; returns false when nothing is inside.
bool clipSegment(double ax, double ay, double bx, double by, double x0, double y0, double x1,
                 double y1, double& t_enter, double& t_exit) {
  t_enter = 0.0;
  t_exit = 1.0;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) t_enter = std::max(t_enter, t);
    else t_exit = std::min(t_exit, t);
  }
  return t_enter <= t_exit;
}

// Capsule of half width hw from a to b; s_a is the arc length at a (for dashes).
void rasterizeCapsule(CoverageMask& mask, double ax, double ay, double bx, double by, double hw,
                      double s_a, const DashPattern& pat) {
  const PixelRect& clip = mask.clip();
  const double reach = hw + 0.5;  // coverage is zero beyond this distance
  double t_enter = 0.0, t_exit = 1.0;
  if (!clipSegment(ax, ay, bx, by, clip.x0 - reach - 1.0, clip.y0 - reach - 1.0,
                   clip.x1() + reach + 1.0, clip.y1() + reach + 1.0, t_enter, t_exit))
    return;
  const double full_len = std::hypot(bx - ax, by - ay);
  {
    const double cax = ax + t_enter * (bx - ax), cay = ay + t_enter * (by - ay);
    const double cbx = ax + t_exit * (bx - ax), cby = ay + t_exit * (by - ay);
    s_a += t_enter * full_len;
    ax = cax;
    ay = cay;
    bx = cbx;
    by = cby;
  }
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  const double len = std::sqrt(len2);
  const double reach2 = reach * reach;
  const double solid2 = hw > 0.5 ? (hw - 0.5) * (hw - 0.5) : 0.0;  // full coverage within this

  const int row0 = std::max(clip.y0, static_cast<int>(std::floor(std::min(ay, by) - reach)));
  const int row1 = std::min(clip.y1() - 1, static_cast<int>(std::ceil(std::max(ay, by) + reach)));
  for (int row = row0; row <= row1; ++row) {
    const double yc = row + 0.5;
    // Parameter interval where the centre line is within `reach` of this row's centres.
    double t0 = 0.0, t1 = 1.0;
    if (std::abs(dy) > 1e-12) {
      t0 = (yc - reach - ay) / dy;
      t1 = (yc + reach - ay) / dy;
      if (t0 > t1) std::swap(t0, t1);
      t0 = std::max(t0, 0.0);
      t1 = std::min(t1, 1.0);
      if (t0 > t1) continue;
    } else if (std::abs(ay - yc) > reach) {
      continue;
    }
    const double xa = ax + t0 * dx, xb = ax + t1 * dx;
    const int col0 = std::max(clip.x0, static_cast<int>(std::floor(std::min(xa, xb) - reach)));
    const int col1 = std::min(clip.x1() - 1, static_cast<int>(std::ceil(std::max(xa, xb) + reach)));
    for (int col = col0; col <= col1; ++col) {
      const double xc = col + 0.5;
      const double wx = xc - ax, wy = yc - ay;
      double t = len2 > 0.0 ? (wx * dx + wy * dy) / len2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = wx - t * dx, ey = wy - t * dy;
      const double d2 = ex * ex + ey * ey;
      if (d2 >= reach2) continue;
      double cov = d2 <= solid2 ? 1.0 : std::min(1.0, reach - std::sqrt(d2));
      if (pat.period > 0.0) cov *= dashCoverage(s_a + t * len, pat);
      if (cov > 0.0) mask.accumulate(col, row, static_cast<float>(cov));
    }
  }
}

bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

}  // namespace

void rasterizePolyline(CoverageMask& mask, std::span<const double> px, std::span<const double> py,
                       double width_px, Dash dash) {
  const std::size_t n = std::min(px.size(), py.size());
  const double hw = 0.5 * width_px;
  const DashPattern pat = dashPattern(dash, width_px);
  double s = 0.0;  // arc length along the current piece
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(px[i], py[i])) continue;
    const bool prev_ok = i > 0 && finite(px[i - 1], py[i - 1]);
    const bool next_ok = i + 1 < n && finite(px[i + 1], py[i + 1]);
    if (!prev_ok) s = 0.0;
    if (!prev_ok && !next_ok) {
      rasterizeCapsule(mask, px[i], py[i], px[i], py[i], hw, 0.0, DashPattern{});
      continue;
    }
    if (next_ok) {
      rasterizeCapsule(mask, px[i], py[i], px[i + 1], py[i + 1], hw, s, pat);
      s += std::hypot(px[i + 1] - px[i], py[i + 1] - py[i]);
    }
  }
}

void rasterizeDisc(CoverageMask& mask, double cx, double cy, double radius_px) {
  if (!finite(cx, cy)) return;
  rasterizeCapsule(mask, cx, cy, cx, cy, radius_px, 0.0, DashPattern{});
}

}  // namespace walk::plot
