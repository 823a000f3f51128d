// The capability envelope check of a footstep plan (envelope.hpp).
#include "walk/scenario/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace walk::scenario {

namespace {

constexpr double kLevelTolerance_m = 1e-3;
constexpr double kTreadSample_m = 0.0025;

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

}  // namespace

double treadLength(const terrain::Terrain& terrain, double x_m, double y_m, double z_m, double yaw_rad,
                   double reach_m) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const int n = static_cast<int>(std::ceil(reach_m / kTreadSample_m));
  auto level = [&](double u) {
    const double h = terrain.groundHeight(x_m + c * u, y_m + s * u, z_m + 0.5 * kLevelTolerance_m + 1e-4);
    // A support higher than the foothold (a riser) ends the tread as well: look above it too.
    const double top = terrain.groundHeight(x_m + c * u, y_m + s * u);
    return std::abs(h - z_m) <= kLevelTolerance_m && std::abs(top - z_m) <= kLevelTolerance_m;
  };
  int fwd = 0, back = 0;
  while (fwd < n && level((fwd + 1) * kTreadSample_m)) ++fwd;
  while (back < n && level(-(back + 1) * kTreadSample_m)) ++back;
  if (fwd == n && back == n) return std::numeric_limits<double>::infinity();
  return (fwd + back) * kTreadSample_m;
}

std::optional<EnvelopeViolation> envelopeViolation(const gait::CapabilityEnvelope& e,
                                                   const std::array<gait::FootPlacement, 2>& feet_in,
                                                   std::span<const gait::FootstepPlanStep> steps,
                                                   const terrain::Terrain& terrain) {
  std::array<gait::FootPlacement, 2> feet = feet_in;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const gait::FootstepPlanStep& st = steps[i];
    const gait::FootPlacement& p = st.placement;
    const gait::FootPlacement& stance = feet[static_cast<std::size_t>(index(otherSide(st.side)))];
    auto violation = [&](const char* limit, double value, double bound, const std::string& what) {
      EnvelopeViolation v;
      v.step = static_cast<int>(i);
      v.limit = limit;
      v.value = value;
      v.bound = bound;
      // Strings only for a violation: the check allocates nothing on a plan inside the envelope.
      v.message = "step " + std::to_string(i) + " (" + sideName(st.side) + " foot at " +
                  fmt("x %.3f, y %.3f", p.x_m, p.y_m) + "): " + what + " (capability envelope, " + e.source + ")";
      return v;
    };
    const double dz = p.z_m - stance.z_m;
    if (dz > e.max_step_up_m + 1e-6)
      return violation("max_step_up_m", dz, e.max_step_up_m,
                       fmt("a step up of %.3f m, above the robot's largest step up of %.3f m", dz, e.max_step_up_m));
    if (-dz > e.max_step_down_m + 1e-6)
      return violation("max_step_down_m", -dz, e.max_step_down_m,
                       fmt("a step down of %.3f m, above the robot's largest step down of %.3f m", -dz,
                           e.max_step_down_m));
    const terrain::Terrain::Support sup = terrain.supportUnder(p.x_m, p.y_m, p.z_m + 2e-3);
    const double tilt = std::acos(std::min(1.0, std::abs(sup.normal_W.z())));
    if (tilt > e.max_ramp_rad + 1e-6) {
      const double deg = tilt * 180.0 / M_PI, bound = e.max_ramp_rad * 180.0 / M_PI;
      return violation("max_ramp_deg", deg, bound,
                       fmt("a support tilted by %.1f degrees, steeper than the robot's steepest ramp of %.1f degrees",
                           deg, bound));
    }
    if (tilt < 1e-3) {
      const double tread = treadLength(terrain, p.x_m, p.y_m, p.z_m, p.yaw_rad);
      if (tread < e.min_tread_m - 1e-6)
        return violation("min_tread_m", tread, e.min_tread_m,
                         fmt("a tread of %.3f m along the heading, shorter than the robot's shortest tread of %.3f m",
                             tread, e.min_tread_m));
    }
    // Under the swing path as well: the body passes between the stance foot and the landing.
    for (int k = 0; k <= 4; ++k) {
      const double a = 0.25 * k;
      const double x = stance.x_m + a * (p.x_m - stance.x_m), y = stance.y_m + a * (p.y_m - stance.y_m);
      const double clearance = terrain.overheadClearance(x, y, std::max(p.z_m, stance.z_m) + 2e-3);
      if (std::isfinite(clearance) && clearance < e.min_overhead_clearance_m - 1e-6)
        return violation("min_overhead_clearance_m", clearance, e.min_overhead_clearance_m,
                         fmt("an overhead clearance of %.3f m, below the robot's lowest clearance of %.3f m",
                             clearance, e.min_overhead_clearance_m));
    }
    feet[static_cast<std::size_t>(index(st.side))] = p;
  }
  return std::nullopt;
}

}  // namespace walk::scenario
