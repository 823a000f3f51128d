// ZMP reference built from segments: holds at a point and moves between points joined by
// 9th-degree polynomials (section 7.3: "all segments of the input ZMP trajectory are connected
// smoothly using 9-degree polynomials"). 3D: x, y and the ground height z in the world frame W.
//
// A move from p0 to p1 over duration D uses p0 + (p1 - p0) s(tau), tau = (t - t0)/D, with
//     s(tau) = 126 tau^5 - 420 tau^6 + 540 tau^7 - 315 tau^8 + 70 tau^9,
// the polynomial of degree 9 whose 1st..4th derivatives vanish at both ends, so the reference is
// C^4 across segments.
//
//   ZmpReference ref(Eigen::Vector3d::Zero());
//   ref.hold(1.0).moveTo({0.0, -0.04, 0.0}, 0.2).hold(0.6);
//   Eigen::Vector3d p_WZmp = ref.position(0.5);
#pragma once

#include <Eigen/Core>
#include <vector>

namespace walk::lqsi {

// s(tau) above and its first two derivatives with respect to tau (tau clamped to [0, 1]).
double smoothStep9(double tau);
double smoothStep9Derivative(double tau);
double smoothStep9SecondDerivative(double tau);

class ZmpReference {
 public:
  explicit ZmpReference(const Eigen::Vector3d& p_W_start);

  // Stay at the current end point for duration_s >= 0.
  ZmpReference& hold(double duration_s);
  // Move from the current end point to p_W over duration_s > 0 (9th-degree blend).
  ZmpReference& moveTo(const Eigen::Vector3d& p_W, double duration_s);

  double duration() const { return end_time_s_; }
  const Eigen::Vector3d& endPoint() const { return end_point_; }
  // Position and velocity at time t (clamped to [0, duration()]).
  Eigen::Vector3d position(double t_s) const;
  Eigen::Vector3d velocity(double t_s) const;

 private:
  struct Segment {
    double t0_s, duration_s;
    Eigen::Vector3d p0_W, p1_W;
  };
  const Segment* find(double t_s) const;

  Eigen::Vector3d start_point_;
  Eigen::Vector3d end_point_;
  double end_time_s_ = 0.0;
  std::vector<Segment> segments_;
};

}  // namespace walk::lqsi
