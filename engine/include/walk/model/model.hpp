#pragma once
// The constant robot model (Pinocchio-style): a kinematic tree of rigid bodies, each joined to
// its parent by one revolute joint; body 0 is the free-floating root (the pelvis).
// Everything that changes while the robot moves lives in a separate *Data workspace.
//
// Conventions
//  - Bodies are stored in depth-first preorder: parent index < child index, and the subtree of
//    body b is the contiguous range [b, subtree_end[b]).
//  - The joint of body b (b >= 1) has configuration index q[b - 1]; nq() == bodies.size() - 1.
//  - A body's frame coincides with its joint frame (URDF convention): X_PB(q) = X_PJ * Rot(axis_B, q).
//  - SI units: m, kg, s, rad, N, N m.
#include <array>
#include <stdexcept>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "walk/model/pose.hpp"

namespace walk {

enum class Side : int { Left = 0, Right = 1 };
inline constexpr Side otherSide(Side s) { return s == Side::Left ? Side::Right : Side::Left; }
inline constexpr int index(Side s) { return static_cast<int>(s); }
inline constexpr const char* sideName(Side s) { return s == Side::Left ? "left" : "right"; }

struct JointLimits {
  double q_min_rad = 0.0;
  double q_max_rad = 0.0;
  double effort_max_Nm = 0.0;
  double velocity_max_rad_s = 0.0;
};

// A mesh attached to a body (visual or collision).
struct Geometry {
  std::string mesh_path;                       // resolved, absolute path of the mesh file
  Pose X_BG;                                   // geometry frame in the body frame
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

struct Body {
  std::string name;                            // URDF link name
  int parent = -1;                             // parent body index; -1 for the root

  // The joint that connects this body to its parent (unused for the root).
  std::string joint_name;
  Pose X_PJ;                                   // joint frame in the parent body frame (q = 0)
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();  // unit joint axis, body frame
  JointLimits limits;

  // Rigid-body inertia.
  double mass_kg = 0.0;
  Eigen::Vector3d p_BCom = Eigen::Vector3d::Zero();   // centre of mass, body frame
  Eigen::Matrix3d I_Com_B = Eigen::Matrix3d::Zero();  // inertia about the COM, body axes [kg m^2]

  std::vector<Geometry> visuals;
  std::vector<Geometry> collisions;
};

// A named frame fixed to a body (soles, hands, head, sensor mounts).
struct Frame {
  std::string name;
  int body = 0;
  Pose X_BF;                                   // frame pose in the body frame
};

// The six leg joints of Fig. 2-4, in order from the hip to the ankle.
enum class LegJoint : int { HipYaw = 0, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll };

struct Leg {
  std::array<int, 6> body{};                   // body index of each LegJoint (q index = body - 1)
  int foot_body = -1;                          // the body that carries the sole (== ankle roll body)
  int sole_frame = -1;                         // frame index of the sole
};

class Model {
 public:
  std::string name;
  std::vector<Body> bodies;
  std::vector<Frame> frames;

  // Derived by finalize():
  std::vector<int> subtree_end;                // subtree of b is [b, subtree_end[b])
  std::array<Leg, 2> legs{};                   // indexed by index(Side)
  double total_mass_kg = 0.0;

  int nq() const { return static_cast<int>(bodies.size()) - 1; }
  static int qIndex(int body) { return body - 1; }
  static int bodyOfQ(int q_index) { return q_index + 1; }

  // True when body `b` lies in the subtree of body `ancestor` (ancestor included).
  bool inSubtree(int ancestor, int b) const { return b >= ancestor && b < subtree_end[ancestor]; }

  // Name look-ups; return -1 when absent.
  int bodyIndex(std::string_view body_name) const;
  int jointIndex(std::string_view joint_name) const;   // body index of the joint's child
  int frameIndex(std::string_view frame_name) const;

  // True when finalize() found both legs (a humanoid); test trees may have none.
  bool hasLegs() const { return legs[0].sole_frame >= 0 && legs[1].sole_frame >= 0; }

  // Validates the tree (preorder, unit axes, limits, positive mass and physically consistent
  // inertias), computes the derived members and identifies the legs by the joint names
  // {l,r}_{hip_yaw, hip_roll, hip_pitch, knee_pitch, ankle_pitch, ankle_roll} and the sole
  // frames l_sole / r_sole (either all present or none). Throws ModelError naming the element.
  void finalize();
};

// Error in a robot description: what() names the element (link, joint, frame, file).
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace walk
