// Footstep plan validation against the robot's limits and the terrain.
#include "walk/gait/plan_validation.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "walk/gait/foot_pose.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::gait {

namespace {

constexpr double kTerrainTolerance_m = 0.005;

std::string fmt(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string stepName(int i) { return i < 0 ? std::string("initial feet") : "step " + std::to_string(i); }

double wrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

std::array<Eigen::Vector2d, 4> footprint(const GaitLimits& L, Side side, const FootPlacement& p) {
  const Eigen::Vector2d lo = L.footMin(side), hi = L.footMax(side);
  const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  std::array<Eigen::Vector2d, 4> out;
  const Eigen::Vector2d local[4] = {{hi.x(), hi.y()}, {hi.x(), lo.y()}, {lo.x(), lo.y()}, {lo.x(), hi.y()}};
  for (int k = 0; k < 4; ++k) {
    out[static_cast<std::size_t>(k)] =
        Eigen::Vector2d(p.x_m + c * local[k].x() - s * local[k].y(), p.y_m + s * local[k].x() + c * local[k].y());
  }
  return out;
}

// Index of an object whose solid contains the point (x, y, z) (more than the tolerance below its
// top, its bottom not above the point), -1 when none.
int solidAt(const terrain::Terrain& T, double x, double y, double z) {
  for (std::size_t i = 0; i < T.objects().size(); ++i) {
    const terrain::TerrainObject& o = T.objects()[i];
    if (o.contains(x, y) && o.bottom_z_m <= z + kTerrainTolerance_m && o.topAt(x, y) > z + kTerrainTolerance_m) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

// The foot must lie on the terrain: centre at the support height, every corner supported (not
// over an edge) and not inside a solid object.
void checkOnTerrain(const FootstepPlan& plan, const GaitLimits& L, Side side, const FootPlacement& p,
                    int step) {
  const std::string who = stepName(step) + (step < 0 ? std::string(" (") + sideName(side) + ")" : "");
  const terrain::Terrain& T = plan.terrain;
  const double ground = T.groundHeight(p.x_m, p.y_m, p.z_m + kTerrainTolerance_m);
  const int solid = solidAt(T, p.x_m, p.y_m, p.z_m);
  if (std::abs(ground - p.z_m) > kTerrainTolerance_m || solid >= 0) {
    const double top = solid >= 0 ? T.objects()[static_cast<std::size_t>(solid)].topAt(p.x_m, p.y_m) : ground;
    throw PlanError(step, who + ": z = " + fmt(p.z_m) + " m but the terrain under (" + fmt(p.x_m) + ", " +
                              fmt(p.y_m) + ") is at " + fmt(top) + " m");
  }
  const Pose X_WS = footPose(p, T);
  const Eigen::Vector2d lo = L.footMin(side), hi = L.footMax(side);
  const struct {
    const char* name;
    double x, y;
  } corners[4] = {{"front-left", hi.x(), hi.y()}, {"front-right", hi.x(), lo.y()},
                  {"rear-right", lo.x(), lo.y()}, {"rear-left", lo.x(), hi.y()}};
  for (const auto& c : corners) {
    const Eigen::Vector3d q = X_WS * Eigen::Vector3d(c.x, c.y, 0.0);
    const double g = T.groundHeight(q.x(), q.y(), q.z() + kTerrainTolerance_m);
    // A toe may reach GaitLimits::max_toe_overhang_m beyond an edge, over a drop.
    const bool toe_on_support = [&] {
      if (c.x != hi.x() || !(L.max_toe_overhang_m > 0.0) || q.z() - g <= L.toe_overhang_min_drop_m) return false;
      const Eigen::Vector3d b = X_WS * Eigen::Vector3d(c.x - L.max_toe_overhang_m, c.y, 0.0);
      return b.z() - T.groundHeight(b.x(), b.y(), b.z() + kTerrainTolerance_m) <= kTerrainTolerance_m;
    }();
    if (q.z() - g > kTerrainTolerance_m && !toe_on_support) {
      throw PlanError(step, who + ": the foot's " + c.name + " corner is " + fmt(q.z() - g) +
                                " m above the terrain (the foot hangs over an edge)");
    }
    const int inside = solidAt(T, q.x(), q.y(), q.z());
    if (inside >= 0) {
      const terrain::TerrainObject& o = T.objects()[static_cast<std::size_t>(inside)];
      throw PlanError(step, who + ": the foot's " + c.name + " corner is inside terrain object '" + o.id + "' (" +
                                fmt(o.topAt(q.x(), q.y()) - q.z()) + " m below its top)");
    }
  }
}

void checkCogHeight(const FootstepPlan& plan, const GaitLimits& L) {
  const CogHeightSpec& c = plan.cog_height;
  auto inRange = [&](double h, int step, const std::string& what) {
    if (h < L.min_cog_height_m || h > L.max_cog_height_m) {
      throw PlanError(step, what + " = " + fmt(h) + " m is outside the robot's range [" + fmt(L.min_cog_height_m) +
                                ", " + fmt(L.max_cog_height_m) + "] m (max: COG height with straight legs)");
    }
  };
  if (c.mode != CogHeightMode::profile) inRange(c.height_m, -1, "cog_height: height_m");
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    if (plan.steps[i].cog_height_m) {
      inRange(*plan.steps[i].cog_height_m, static_cast<int>(i), "step " + std::to_string(i) + ": cog_height_m");
    }
  }
}

}  // namespace

std::array<FootPlacement, 2> initialFeet(const FootstepPlan& plan, const GaitLimits& L) {
  std::array<FootPlacement, 2> feet;
  for (Side s : {Side::Left, Side::Right}) {
    const auto& given = s == Side::Left ? plan.initial_left : plan.initial_right;
    FootPlacement& f = feet[static_cast<std::size_t>(index(s))];
    if (given) {
      f = *given;
    } else {
      const Eigen::Vector2d& xy = s == Side::Left ? L.p_PelvisLeftSole_xy : L.p_PelvisRightSole_xy;
      f.x_m = xy.x();
      f.y_m = xy.y();
      f.z_m = plan.terrain.groundHeight(f.x_m, f.y_m);
      f.yaw_rad = 0.0;
    }
  }
  return feet;
}

bool feetOverlap(const GaitLimits& L, Side side_a, const FootPlacement& a, Side side_b, const FootPlacement& b) {
  const auto A = footprint(L, side_a, a), B = footprint(L, side_b, b);
  // Separating-axis test on the edge normals of both rectangles.
  for (const auto* poly : {&A, &B}) {
    for (int e = 0; e < 2; ++e) {
      const Eigen::Vector2d edge = (*poly)[static_cast<std::size_t>(e + 1)] - (*poly)[static_cast<std::size_t>(e)];
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
      for (const auto& p : A) amin = std::min(amin, axis.dot(p)), amax = std::max(amax, axis.dot(p));
      for (const auto& p : B) bmin = std::min(bmin, axis.dot(p)), bmax = std::max(bmax, axis.dot(p));
      if (amax <= bmin + 1e-12 || bmax <= amin + 1e-12) return false;
    }
  }
  return true;
}

void validatePlan(const FootstepPlan& plan, const GaitLimits& L) {
  // A robot given as a URDF path is named by its file, the limits by the URDF's <robot name>.
  if (!L.robot.empty() && !plan.robot.empty() && !isUrdfPath(plan.robot) && plan.robot != L.robot) {
    throw PlanError(-1, "plan: robot '" + plan.robot + "' but the limits are those of robot '" + L.robot + "'");
  }
  checkCogHeight(plan, L);
  std::array<FootPlacement, 2> feet = initialFeet(plan, L);
  for (Side s : {Side::Left, Side::Right}) checkOnTerrain(plan, L, s, feet[static_cast<std::size_t>(index(s))], -1);
  if (feetOverlap(L, Side::Left, feet[0], Side::Right, feet[1])) {
    throw PlanError(-1, "initial feet: the left and right feet overlap");
  }
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const int si = static_cast<int>(i);
    const std::string who = stepName(si);
    const FootstepPlanStep& st = plan.steps[i];
    const Side moving = st.side, stance = otherSide(moving);
    const FootPlacement& p = st.placement;
    const FootPlacement& q = feet[static_cast<std::size_t>(index(stance))];
    const StepTiming timing = plan.timing(i);
    if (timing.swing_height_m > L.max_swing_height_m) {
      throw PlanError(si, who + ": swing height " + fmt(timing.swing_height_m) + " m is beyond the robot's limit of " +
                              fmt(L.max_swing_height_m) + " m");
    }
    checkOnTerrain(plan, L, moving, p, si);
    const Eigen::Vector3d d(p.x_m - q.x_m, p.y_m - q.y_m, p.z_m - q.z_m);
    if (d.norm() > L.max_step_reach_m) {
      throw PlanError(si, who + ": " + fmt(d.norm(), 2) + " m from the stance foot, beyond the leg's reach of " +
                              fmt(L.max_step_reach_m, 2) + " m");
    }
    if (std::abs(d.z()) > L.max_step_up_m) {
      throw PlanError(si, who + ": " + fmt(std::abs(d.z()), 3) + " m " + (d.z() > 0 ? "above" : "below") +
                              " the stance foot, beyond the robot's step height limit of " + fmt(L.max_step_up_m, 3) +
                              " m");
    }
    const double dyaw = wrapAngle(p.yaw_rad - q.yaw_rad);
    if (std::abs(dyaw) > L.max_relative_yaw_rad) {
      throw PlanError(si, who + ": turned " + fmt(std::abs(dyaw), 2) + " rad from the stance foot, beyond the limit of " +
                              fmt(L.max_relative_yaw_rad, 2) + " rad");
    }
    if (feetOverlap(L, moving, p, stance, q)) throw PlanError(si, who + ": overlaps the other foot");
    // Lateral position of the moving sole in the stance sole's heading frame (+y = left).
    const double lateral = -std::sin(q.yaw_rad) * d.x() + std::cos(q.yaw_rad) * d.y();
    const double outward = moving == Side::Left ? lateral : -lateral;
    if (outward < L.min_lateral_separation_m) {
      throw PlanError(si, who + ": the " + sideName(moving) + " foot is " + fmt(outward, 3) + " m to the " +
                              (moving == Side::Left ? "left" : "right") + " of the " + sideName(stance) +
                              " foot, less than the minimum lateral separation of " + fmt(L.min_lateral_separation_m, 3) +
                              " m (the legs would cross)");
    }
    feet[static_cast<std::size_t>(index(moving))] = p;
  }
}

}  // namespace walk::gait
