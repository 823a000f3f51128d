#include "walk/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <Eigen/Eigenvalues>

#include "walk/model/mesh.hpp"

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

  findLegs();
}

namespace {

// Zero-posture poses of every body in the root frame.
std::vector<Pose> zeroPosture(const Model& m) {
  std::vector<Pose> X(m.bodies.size());
  for (size_t b = 1; b < m.bodies.size(); ++b) X[b] = X[m.bodies[b].parent] * m.bodies[b].X_PJ;
  return X;
}

// Joint axis of body b in the root frame at the zero posture.
Eigen::Vector3d axisRoot(const Model& m, const std::vector<Pose>& X, int b) { return X[b].R * m.bodies[b].axis_B; }

// 0 = x, 1 = y, 2 = z: the root axis the joint axis lies along, or -1 when it lies along none.
int dominantAxis(const Eigen::Vector3d& a) {
  int k = 0;
  a.cwiseAbs().maxCoeff(&k);
  return std::abs(a(k)) >= 0.9 ? k : -1;
}

std::string axisText(const Eigen::Vector3d& a) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3g, %.3g, %.3g)", a.x(), a.y(), a.z());
  return buf;
}

// Every vertex of a body's collision geometry (else its visual geometry) in the root frame.
std::vector<Eigen::Vector3d> geometryPoints(const Model& m, const std::vector<Pose>& X, int b) {
  std::vector<Eigen::Vector3d> out;
  const Body& body = m.bodies[b];
  const std::vector<Geometry>& list = body.collisions.empty() ? body.visuals : body.collisions;
  for (const Geometry& g : list) {
    const TriangleMesh mesh = loadTriangleMesh(g.mesh_path);
    for (const Eigen::Vector3d& v : mesh.vertices) out.push_back(X[b] * (g.X_BG * v.cwiseProduct(g.scale)));
  }
  return out;
}

}  // namespace

void Model::findLegs() {
  static constexpr const char* kLegJoint[6] = {"hip_yaw",     "hip_roll",    "hip_pitch",
                                               "knee_pitch", "ankle_pitch", "ankle_roll"};
  legs = {};
  legs_note.clear();
  leg_length_m = 0.0;
  const std::vector<Pose> X = zeroPosture(*this);
  int found = 0;
  for (Side s : {Side::Left, Side::Right}) {
    const std::string prefix = s == Side::Left ? "l_" : "r_";
    for (int j = 0; j < 6; ++j) {
      legs[index(s)].body[j] = jointIndex(prefix + kLegJoint[j]);
      if (legs[index(s)].body[j] >= 0) ++found;
    }
  }
  std::array<std::vector<int>, 2> chains;   // per side, hip to foot
  if (found == 12) {
    for (Side s : {Side::Left, Side::Right}) {
      Leg& leg = legs[index(s)];
      for (int j = 1; j < 6; ++j)
        if (bodies[leg.body[j]].parent != leg.body[j - 1])
          throw ModelError("joint '" + bodies[leg.body[j]].joint_name + "': must follow '" +
                           bodies[leg.body[j - 1]].joint_name + "' in the leg chain");
      chains[index(s)].assign(leg.body.begin(), leg.body.end());
    }
  } else if (found > 0) {
    for (Side s : {Side::Left, Side::Right})
      for (int j = 0; j < 6; ++j)
        if (legs[index(s)].body[j] < 0)
          throw ModelError(std::string("robot '") + name + "': missing leg joint '" + (s == Side::Left ? "l_" : "r_") +
                           kLegJoint[j] + "' (either all twelve leg joint names or none)");
  } else {
    legs = {};
    if (!discoverLegChains(X, chains)) return;
  }
  for (Side s : {Side::Left, Side::Right}) {
    Leg& leg = legs[index(s)];
    const std::vector<int>& chain = chains[index(s)];
    if (found != 12 && !assignRoles(X, chain, leg)) {
      legs = {};
      return;
    }
    for (int j = 0; j < 6; ++j) {
      const Eigen::Vector3d a = axisRoot(*this, X, leg.body[j]);
      const int k = j == 0 ? 2 : (j == 1 || j == 5) ? 0 : 1;
      leg.axis_sign[j] = a(k) < 0.0 ? -1.0 : 1.0;
    }
    leg.foot_body = chain.back();
    if (subtree_end[leg.foot_body] != leg.foot_body + 1)
      throw ModelError("link '" + bodies[leg.foot_body].name + "': the foot must be a leaf of the tree");
    const std::string sole_name = std::string(s == Side::Left ? "l" : "r") + "_sole";
    leg.sole_frame = frameIndex(sole_name);
    if (leg.sole_frame >= 0 && frames[leg.sole_frame].body != leg.foot_body)
      throw ModelError("frame '" + sole_name + "': must be attached to the foot link '" + bodies[leg.foot_body].name +
                       "'");
    if (leg.sole_frame < 0) {
      // The lowest face of the foot's geometry: its lowest vertex height, centred on the vertices
      // within 2 mm of it.
      const std::vector<Eigen::Vector3d> pts = geometryPoints(*this, X, leg.foot_body);
      if (pts.empty())
        throw ModelError("link '" + bodies[leg.foot_body].name + "': the foot has no frame '" + sole_name +
                         "' and no geometry to place a sole on");
      double z_min = INFINITY;
      for (const Eigen::Vector3d& p : pts) z_min = std::min(z_min, p.z());
      Eigen::AlignedBox2d face;
      for (const Eigen::Vector3d& p : pts)
        if (p.z() <= z_min + 0.002) face.extend(p.head<2>());
      Pose X_RS;
      X_RS.p = Eigen::Vector3d(face.center().x(), face.center().y(), z_min);
      frames.push_back({sole_name, leg.foot_body, X[leg.foot_body].inverse() * X_RS});
      leg.sole_frame = static_cast<int>(frames.size()) - 1;
      leg.sole_derived = true;
    }
  }
  const Leg& left = legs[0];
  const Pose X_RS = X[frames[left.sole_frame].body] * frames[left.sole_frame].X_BF;
  leg_length_m = (X[left.body[static_cast<int>(LegJoint::HipPitch)]].p - X_RS.p).norm();
}

bool Model::discoverLegChains(const std::vector<Pose>& X, std::array<std::vector<int>, 2>& chains) {
  const int n = static_cast<int>(bodies.size());
  // Leaves and their lowest points.
  std::vector<std::pair<double, int>> leaves;   // (lowest z, body)
  for (int b = 1; b < n; ++b) {
    if (subtree_end[b] != b + 1) continue;
    double z = X[b].p.z();
    for (const Eigen::Vector3d& p : geometryPoints(*this, X, b)) z = std::min(z, p.z());
    leaves.push_back({z, b});
  }
  std::sort(leaves.begin(), leaves.end());
  if (leaves.empty()) {
    legs_note = "the tree has no moving leaf link to be a foot";
    return false;
  }
  const int first = leaves.front().second;
  int second = -1;
  for (const auto& [z, b] : leaves)
    if (b != first && X[b].p.y() * X[first].p.y() < 0.0) {
      second = b;
      break;
    }
  if (second < 0) {
    legs_note = "no second low leaf link on the other side of the root from '" + bodies[first].name +
                "' (two legs are two chains from the root to the lowest links)";
    return false;
  }
  auto path = [&](int b) {
    std::vector<int> up;
    for (; b != 0; b = bodies[b].parent) up.push_back(b);
    return std::vector<int>(up.rbegin(), up.rend());
  };
  const std::vector<int> a = path(first), c = path(second);
  size_t common = 0;
  while (common < a.size() && common < c.size() && a[common] == c[common]) ++common;
  const int left = X[first].p.y() > 0.0 ? 0 : 1;
  chains[left] = std::vector<int>(a.begin() + static_cast<long>(common), a.end());
  chains[1 - left] = std::vector<int>(c.begin() + static_cast<long>(common), c.end());
  const std::string top = common == 0 ? bodies[0].name : bodies[a[common - 1]].name;
  for (const std::vector<int>& ch : chains)
    if (ch.size() != 6) {
      legs_note = "the chain from link '" + top + "' to the foot '" + bodies[ch.back()].name + "' has " +
                  std::to_string(ch.size()) + " joints, a leg needs 6 (hip yaw, roll, pitch, knee, ankle pitch, roll)";
      return false;
    }
  return true;
}

bool Model::assignRoles(const std::vector<Pose>& X, const std::vector<int>& chain, Leg& leg) {
  std::array<int, 6> axis{};
  for (int i = 0; i < 6; ++i) {
    axis[i] = dominantAxis(axisRoot(*this, X, chain[i]));
    if (axis[i] < 0) {
      legs_note = "joint '" + bodies[chain[i]].joint_name + "': axis " + axisText(axisRoot(*this, X, chain[i])) +
                  " (root frame, zero posture) lies along none of x, y, z, so its leg role is unknown";
      return false;
    }
  }
  // Hip: the first three, one along each axis.
  std::array<int, 3> hip_role = {-1, -1, -1};   // by axis x, y, z
  for (int i = 0; i < 3; ++i) {
    if (hip_role[axis[i]] >= 0) {
      legs_note = "joints '" + bodies[chain[hip_role[axis[i]]]].joint_name + "' and '" + bodies[chain[i]].joint_name +
                  "': two hip joints turn about the same axis (a hip needs one yaw, one roll, one pitch)";
      return false;
    }
    hip_role[axis[i]] = i;
  }
  leg.body[static_cast<int>(LegJoint::HipRoll)] = chain[hip_role[0]];
  leg.body[static_cast<int>(LegJoint::HipPitch)] = chain[hip_role[1]];
  leg.body[static_cast<int>(LegJoint::HipYaw)] = chain[hip_role[2]];
  if (axis[3] != 1) {
    legs_note = "joint '" + bodies[chain[3]].joint_name + "': the knee (fourth joint of the leg) must turn about y";
    return false;
  }
  leg.body[static_cast<int>(LegJoint::KneePitch)] = chain[3];
  if (!((axis[4] == 1 && axis[5] == 0) || (axis[4] == 0 && axis[5] == 1))) {
    legs_note = "joints '" + bodies[chain[4]].joint_name + "' and '" + bodies[chain[5]].joint_name +
                "': an ankle needs one pitch (y) and one roll (x) joint";
    return false;
  }
  leg.body[static_cast<int>(LegJoint::AnklePitch)] = chain[axis[4] == 1 ? 4 : 5];
  leg.body[static_cast<int>(LegJoint::AnkleRoll)] = chain[axis[4] == 1 ? 5 : 4];
  return true;
}

}  // namespace walk
