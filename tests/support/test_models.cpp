#include "test_models.hpp"

#include <cmath>
#include <random>

namespace walk::test {

namespace {

// Inertia of a solid box of mass m and edge lengths (a, b, c) about its centre.
Eigen::Matrix3d boxInertia(double m, double a, double b, double c) {
  return Eigen::Vector3d(m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0)
      .asDiagonal();
}

Body makeBody(const std::string& name, int parent, const Pose& X_PJ, const Eigen::Vector3d& axis, double mass,
              const Eigen::Vector3d& com, const Eigen::Vector3d& box) {
  Body b;
  b.name = name;
  b.parent = parent;
  b.joint_name = name + "_joint";
  b.X_PJ = X_PJ;
  b.axis_B = axis.normalized();
  b.limits = {-2.5, 2.5, 10.0, 10.0};
  b.mass_kg = mass;
  b.p_BCom = com;
  b.I_Com_B = boxInertia(mass, box.x(), box.y(), box.z());
  return b;
}

Pose at(double x, double y, double z) {
  Pose X;
  X.p = {x, y, z};
  return X;
}

}  // namespace

Model makeRandomTree(std::uint32_t seed, int n_bodies) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> pos(0.05, 1.0);
  Model m;
  m.name = "random_tree_" + std::to_string(seed);
  // Depth-first: choose each body's parent among the current "open path" so preorder holds.
  std::vector<int> path{0};
  Body root = makeBody("root", -1, Pose{}, Eigen::Vector3d::UnitZ(), 2.0, {0.01, 0.02, 0.0}, {0.2, 0.3, 0.4});
  root.joint_name.clear();
  m.bodies.push_back(root);
  for (int b = 1; b < n_bodies; ++b) {
    const int depth = std::uniform_int_distribution<int>(0, static_cast<int>(path.size()) - 1)(rng);
    path.resize(depth + 1);
    const int parent = path.back();
    Pose X_PJ;
    X_PJ.R = rpy(u(rng) * 3, u(rng) * 1.5, u(rng) * 3);
    X_PJ.p = {0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)};
    const Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    m.bodies.push_back(makeBody("b" + std::to_string(b), parent, X_PJ, axis, 0.2 + pos(rng),
                                {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)},
                                {0.05 + 0.2 * pos(rng), 0.05 + 0.2 * pos(rng), 0.05 + 0.2 * pos(rng)}));
    path.push_back(b);
  }
  m.frames.push_back({"tip", n_bodies - 1, at(0.05, 0.02, -0.03)});
  m.finalize();
  return m;
}

Model makeTestBiped() {
  Model m;
  m.name = "test_biped";
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  Body pelvis = makeBody("pelvis", -1, Pose{}, Z, 0.30, {0, 0, 0.01}, {0.08, 0.12, 0.05});
  pelvis.joint_name.clear();
  m.bodies.push_back(pelvis);
  for (Side s : {Side::Left, Side::Right}) {
    const std::string p = s == Side::Left ? "l_" : "r_";
    const double y = s == Side::Left ? 0.04 : -0.04;
    const int hip_yaw = static_cast<int>(m.bodies.size());
    auto add = [&](const std::string& n, int parent, const Pose& X_PJ, const Eigen::Vector3d& axis, double mass,
                   const Eigen::Vector3d& com, const Eigen::Vector3d& box) {
      Body b = makeBody(p + n + "_link", parent, X_PJ, axis, mass, com, box);
      b.joint_name = p + n;
      m.bodies.push_back(b);
      return static_cast<int>(m.bodies.size()) - 1;
    };
    int b = add("hip_yaw", 0, at(0, y, -0.03), Z, 0.03, {0, 0, -0.01}, {0.02, 0.02, 0.02});
    b = add("hip_roll", b, at(0, 0, -0.02), X, 0.03, {0, 0, 0}, {0.02, 0.02, 0.02});
    b = add("hip_pitch", b, at(0, 0, 0), Y, 0.12, {0, 0, -0.05}, {0.03, 0.03, 0.1});
    b = add("knee_pitch", b, at(0, 0, -0.1), Y, 0.10, {0, 0, -0.05}, {0.03, 0.03, 0.1});
    b = add("ankle_pitch", b, at(0, 0, -0.1), Y, 0.03, {0, 0, 0}, {0.02, 0.02, 0.02});
    b = add("ankle_roll", b, at(0, 0, 0), X, 0.08, {0.01, 0, -0.02}, {0.10, 0.06, 0.02});
    m.frames.push_back({p + "sole", b, at(0.01, 0, -0.03)});
    (void)hip_yaw;
  }
  const int waist_yaw = static_cast<int>(m.bodies.size());
  {
    Body b = makeBody("waist_yaw_link", 0, at(0, 0, 0.03), Z, 0.05, {0, 0, 0.01}, {0.03, 0.03, 0.03});
    b.joint_name = "waist_yaw";
    m.bodies.push_back(b);
    Body c = makeBody("torso", waist_yaw, at(0, 0, 0.02), Y, 0.40, {0, 0, 0.06}, {0.08, 0.12, 0.12});
    c.joint_name = "waist_pitch";
    m.bodies.push_back(c);
  }
  const int torso = waist_yaw + 1;
  for (Side s : {Side::Left, Side::Right}) {
    const std::string p = s == Side::Left ? "l_" : "r_";
    const double y = s == Side::Left ? 0.07 : -0.07;
    Body a = makeBody(p + "shoulder_link", torso, at(0, y, 0.10), Y, 0.05, {0, 0, -0.03}, {0.03, 0.03, 0.07});
    a.joint_name = p + "shoulder_pitch";
    m.bodies.push_back(a);
    Body e = makeBody(p + "elbow_link", static_cast<int>(m.bodies.size()) - 1, at(0, 0, -0.07), Y, 0.04,
                      {0, 0, -0.03}, {0.03, 0.03, 0.07});
    e.joint_name = p + "elbow_pitch";
    m.bodies.push_back(e);
    m.frames.push_back({p + "hand", static_cast<int>(m.bodies.size()) - 1, at(0, 0, -0.07)});
  }
  m.finalize();
  return m;
}

Eigen::VectorXd randomPosture(const Model& model, std::uint32_t seed, double margin_frac) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& l = model.bodies[i + 1].limits;
    const double span = l.q_max_rad - l.q_min_rad;
    q[i] = l.q_min_rad + span * (margin_frac + (1.0 - 2.0 * margin_frac) * u(rng));
  }
  return q;
}

}  // namespace walk::test
