#include "walk/gait/walk_plan_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "walk/dynamics/newton_euler.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk::gait {

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> pts) {
  // Andrew's monotone chain, counter-clockwise.
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

double signedDistanceToHull(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  const std::vector<Eigen::Vector2d> hull = convexHull(std::move(pts));
  double inside = std::numeric_limits<double>::infinity();
  double outside = 0.0;
  bool is_inside = true;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    const double side = cross(a, b, p) / len;  // > 0: left of the edge (inside for CCW)
    inside = std::min(inside, side);
    if (side < 0.0) is_inside = false;
    const double t = std::clamp((p - a).dot(e) / (len * len), 0.0, 1.0);
    const double dist = (a + t * e - p).norm();
    outside = i == 0 ? dist : std::min(outside, dist);
  }
  return is_inside ? inside : -outside;
}

namespace {

// The foot's support corners: the whole sole rectangle, or only its toe line when the heel is
// lifted (GaitSample::heel_lift_rad).
void addFoot(const GaitLimits& limits, Side side, const Pose& X_WS, std::vector<Eigen::Vector2d>& pts,
             bool toe_only = false) {
  const Eigen::Vector2d lo = limits.footMin(side), hi = limits.footMax(side);
  for (int c = 0; c < 4; ++c) {
    if (toe_only && !(c & 1)) continue;
    const Eigen::Vector3d p_S((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), 0.0);
    pts.push_back((X_WS * p_S).head<2>());
  }
}

void supportCorners(const GaitLimits& limits, const GaitSample& s, std::vector<Eigen::Vector2d>& pts) {
  pts.clear();
  addFoot(limits, s.stance, s.sole(s.stance), pts);
  if (s.phase == SupportPhase::dsp) {
    const Side o = otherSide(s.stance);
    addFoot(limits, o, s.sole(o), pts, s.heel_lift_rad[static_cast<std::size_t>(index(o))] > 0.0);
  }
}

double supportPolygonMargin(const GaitLimits& limits, const GaitSample& s, const Eigen::Vector2d& p_W,
                            std::vector<Eigen::Vector2d>& pts) {
  supportCorners(limits, s, pts);
  return signedDistanceToHull(pts, p_W);
}

}  // namespace

std::vector<Eigen::Vector2d> supportPolygon(const GaitLimits& limits, const GaitSample& s) {
  std::vector<Eigen::Vector2d> pts;
  supportCorners(limits, s, pts);
  return convexHull(std::move(pts));
}

double supportPolygonMargin(const GaitLimits& limits, const GaitSample& s, const Eigen::Vector2d& p_W) {
  std::vector<Eigen::Vector2d> pts;
  return supportPolygonMargin(limits, s, p_W, pts);
}

WalkDynamics walkDynamics(const Model& model, const GaitLimits& limits, const GaitTrajectory& gait, const WalkPlan& plan) {
  const std::size_t n = plan.size();
  if (n < 3 || n != gait.samples.size())
    throw std::invalid_argument("walkDynamics: the plan has " + std::to_string(n) + " samples, the gait " +
                                std::to_string(gait.samples.size()) + " (need equal and >= 3)");
  const double dt = plan.dt_s;
  WalkDynamics out;
  KinematicsData kin(model);
  NewtonEulerData ne(model);
  Eigen::VectorXd q_dot(model.nq()), q_ddot(model.nq());
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t c = std::clamp<std::size_t>(k, 1, n - 2);
    q_dot = (plan.q[c + 1] - plan.q[c - 1]) / (2.0 * dt);
    q_ddot = (plan.q[c + 1] - 2.0 * plan.q[c] + plan.q[c - 1]) / (dt * dt);
    if (k == 0 || k == n - 1) q_dot = k == 0 ? (plan.q[1] - plan.q[0]) / dt : (plan.q[n - 1] - plan.q[n - 2]) / dt;
    const GaitSample& s = gait.samples[k];
    forwardKinematicsFixedFoot(model, plan.q[k], plan.stance[k], plan.X_WStance[k], kin);
    newtonEulerFixedFoot(model, kin, q_dot, q_ddot, plan.stance[k], ne);
    const Eigen::Vector3d& f = ne.ground.f_W;
    const Eigen::Vector3d& m = ne.ground.n_W;
    const Eigen::Vector3d& pS = ne.ground.p_W;
    const double d_z = pS.z() - s.p_WZmpRef.z();
    const Eigen::Vector3d d((m.y() + d_z * f.x()) / f.z(), (d_z * f.y() - m.x()) / f.z(), d_z);
    const Eigen::Vector3d p_zmp = pS - d;
    out.p_WZmp.push_back(p_zmp);
    out.yaw_moment_Nm.push_back(m.z());
    out.free_yaw_moment_Nm.push_back(m.z() + d.cross(f).z());
    out.tau.push_back(ne.tau);
    out.support_margin_m.push_back(supportPolygonMargin(limits, s, p_zmp.head<2>(), pts));
  }
  return out;
}

}  // namespace walk::gait
