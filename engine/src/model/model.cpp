#include "walk/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Eigenvalues>

namespace walk {

namespace {

template <class T>
int findByName(const std::vector<T>& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}

void checkInertia(const Body& b) {
  if (!(b.mass_kg > 0.0) || !std::isfinite(b.mass_kg))
    throw ModelError("link '" + b.name + "': mass must be positive and finite, got " +
                     std::to_string(b.mass_kg) + " kg");
  const Eigen::Matrix3d& I = b.I_Com_B;
  if (!I.allFinite() || (I - I.transpose()).norm() > 1e-12 * (1.0 + I.norm()))
    throw ModelError("link '" + b.name + "': inertia must be finite and symmetric");
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  if (!(ev.minCoeff() > 0.0))
    throw ModelError("link '" + b.name + "': inertia is not positive definite (smallest principal moment " +
                     std::to_string(ev.minCoeff()) + " kg m^2)");
  const double tol = 1e-9 * ev.sum();
  if (ev(0) + ev(1) < ev(2) - tol || ev(0) + ev(2) < ev(1) - tol || ev(1) + ev(2) < ev(0) - tol)
    throw ModelError("link '" + b.name + "': principal moments violate the triangle inequality");
}

}  // namespace

int Model::bodyIndex(std::string_view body_name) const { return findByName(bodies, body_name); }

int Model::jointIndex(std::string_view joint_name) const {
  for (size_t i = 1; i < bodies.size(); ++i)
    if (bodies[i].joint_name == joint_name) return static_cast<int>(i);
  return -1;
}

int Model::frameIndex(std::string_view frame_name) const { return findByName(frames, frame_name); }

void Model::finalize() {
  if (bodies.empty()) throw ModelError("robot '" + name + "': no links");
  if (bodies[0].parent != -1) throw ModelError("link '" + bodies[0].name + "': the root must have no parent");
  const int n = static_cast<int>(bodies.size());
  for (int b = 0; b < n; ++b) {
    const Body& body = bodies[b];
    checkInertia(body);
    if (b == 0) continue;
    if (body.parent < 0 || body.parent >= b)
      throw ModelError("joint '" + body.joint_name + "': parent of link '" + body.name +
                       "' must precede it (depth-first order)");
    if (std::abs(body.axis_B.norm() - 1.0) > 1e-9)
      throw ModelError("joint '" + body.joint_name + "': axis must be a unit vector");
    const JointLimits& l = body.limits;
    if (!(l.q_min_rad < l.q_max_rad))
      throw ModelError("joint '" + body.joint_name + "': lower limit must be below upper limit");
    if (!(l.effort_max_Nm > 0.0) || !(l.velocity_max_rad_s > 0.0))
      throw ModelError("joint '" + body.joint_name + "': effort and velocity limits must be positive");
  }
  // Subtree ranges (parents precede children, so one backward sweep suffices).
  subtree_end.assign(n, 0);
  for (int b = 0; b < n; ++b) subtree_end[b] = b + 1;
  for (int b = n - 1; b >= 1; --b) {
    const int p = bodies[b].parent;
    subtree_end[p] = std::max(subtree_end[p], subtree_end[b]);
  }
  // Contiguity: every body in [b, subtree_end[b]) must descend from b.
  for (int b = 0; b < n; ++b)
    for (int k = b + 1; k < subtree_end[b]; ++k) {
      int a = k;
      while (a > b) a = bodies[a].parent;
      if (a != b) throw ModelError("link '" + bodies[k].name + "': links are not in depth-first order");
    }
  for (const Frame& f : frames)
    if (f.body < 0 || f.body >= n) throw ModelError("frame '" + f.name + "': attached to no link");

  total_mass_kg = 0.0;
  for (const Body& b : bodies) total_mass_kg += b.mass_kg;

  // Legs.
  static constexpr const char* kLegJoint[6] = {"hip_yaw",     "hip_roll",    "hip_pitch",
                                               "knee_pitch", "ankle_pitch", "ankle_roll"};
  int found = 0;
  for (Side s : {Side::Left, Side::Right}) {
    const std::string prefix = s == Side::Left ? "l_" : "r_";
    Leg leg;
    for (int j = 0; j < 6; ++j) {
      leg.body[j] = jointIndex(prefix + kLegJoint[j]);
      if (leg.body[j] >= 0) ++found;
    }
    leg.sole_frame = frameIndex(prefix + "sole");
    if (leg.sole_frame >= 0) ++found;
    legs[index(s)] = leg;
  }
  if (found == 0) return;
  for (Side s : {Side::Left, Side::Right}) {
    Leg& leg = legs[index(s)];
    const std::string prefix = s == Side::Left ? "l_" : "r_";
    for (int j = 0; j < 6; ++j) {
      if (leg.body[j] < 0)
        throw ModelError(std::string("robot '") + name + "': missing leg joint '" + prefix + kLegJoint[j] + "'");
      if (j > 0 && bodies[leg.body[j]].parent != leg.body[j - 1])
        throw ModelError("joint '" + bodies[leg.body[j]].joint_name + "': must follow '" +
                         bodies[leg.body[j - 1]].joint_name + "' in the leg chain");
    }
    if (leg.sole_frame < 0) throw ModelError(std::string("robot '") + name + "': missing frame '" + prefix + "sole'");
    leg.foot_body = leg.body[5];
    if (frames[leg.sole_frame].body != leg.foot_body)
      throw ModelError("frame '" + prefix + "sole': must be attached to the ankle-roll link '" +
                       bodies[leg.foot_body].name + "'");
    if (subtree_end[leg.foot_body] != leg.foot_body + 1)
      throw ModelError("link '" + bodies[leg.foot_body].name + "': the foot must be a leaf of the tree");
  }
}

}  // namespace walk
