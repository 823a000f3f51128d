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
#include "walk/model/robot_profile.hpp"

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

// The six leg joint roles of Fig. 2-4. The small and adult robots have them in this order from the
// hip to the ankle; other robots may order the three hip joints and the two ankle joints freely.
enum class LegJoint : int { HipYaw = 0, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll };

struct Leg {
  std::array<int, 6> body{};                   // body index of each LegJoint (q index = body - 1)
  // +1 when the role's joint axis at the zero posture points along the role's reference axis in
  // the root frame (yaw +z, roll +x, pitch +y), -1 when it points the other way (a mirrored axis).
  // A posture written for +y pitch axes (hip -a, knee +2a, ankle -a) becomes q = sign * angle.
  std::array<double, 6> axis_sign{{1.0, 1.0, 1.0, 1.0, 1.0, 1.0}};
  int foot_body = -1;                          // the body that carries the sole (the chain's last body)
  int sole_frame = -1;                         // frame index of the sole
  bool sole_derived = false;                   // true when the sole frame was placed by finalize()

  int q(LegJoint j) const { return body[static_cast<int>(j)] - 1; }
  double sign(LegJoint j) const { return axis_sign[static_cast<int>(j)]; }
};

// Joint limits that look like an author's placeholder rather than a motor's rating: effort of
// 1000 N m or more, velocity of 100 rad/s or more. Such limits are reported (walk-model) and do not
// set servo gains.
inline bool effortLooksLikePlaceholder(double effort_Nm) { return effort_Nm >= 1000.0; }
inline bool velocityLooksLikePlaceholder(double velocity_rad_s) { return velocity_rad_s >= 100.0; }

class Model {
 public:
  std::string name;
  std::vector<Body> bodies;
  std::vector<Frame> frames;

  // Derived by finalize():
  std::vector<int> subtree_end;                // subtree of b is [b, subtree_end[b])
  std::array<Leg, 2> legs{};                   // indexed by index(Side)
  double total_mass_kg = 0.0;
  double leg_length_m = 0.0;                   // left hip-pitch axis to left sole, zero posture (0 without legs)
  // Why finalize() found no legs (empty when it found them, or when the tree has no candidate).
  std::string legs_note;
  // Joints of the URDF that were not made degrees of freedom: <mimic> joints, held at their
  // offset (the leader's zero posture) as fixed joints. "name (mimics leader)".
  std::vector<std::string> held_mimic_joints;
  // The robot profile read beside the URDF (loadUrdf), else the defaults (robot_profile.hpp).
  RobotProfile profile;

  int nq() const { return static_cast<int>(bodies.size()) - 1; }
  static int qIndex(int body) { return body - 1; }
  static int bodyOfQ(int q_index) { return q_index + 1; }

  // The effort that scales body b's joint servo: its effort limit, or, when that looks like a
  // placeholder, the torque of the robot's weight on half a leg length (0.1 m without legs).
  double servoEffortNm(int b) const {
    const double e = bodies[b].limits.effort_max_Nm;
    if (!effortLooksLikePlaceholder(e)) return e;
    return total_mass_kg * 9.81 * 0.5 * (leg_length_m > 0.0 ? leg_length_m : 0.2);
  }

  // True when body `b` lies in the subtree of body `ancestor` (ancestor included).
  bool inSubtree(int ancestor, int b) const { return b >= ancestor && b < subtree_end[ancestor]; }

  // Name look-ups; return -1 when absent.
  int bodyIndex(std::string_view body_name) const;
  int jointIndex(std::string_view joint_name) const;   // body index of the joint's child
  int frameIndex(std::string_view frame_name) const;

  // True when finalize() found both legs (a humanoid); test trees may have none.
  bool hasLegs() const { return legs[0].sole_frame >= 0 && legs[1].sole_frame >= 0; }

  // Validates the tree (preorder, unit axes, limits, positive mass and physically consistent
  // inertias), computes the derived members and identifies the legs:
  //  - by the joint names {l,r}_{hip_yaw, hip_roll, hip_pitch, knee_pitch, ankle_pitch, ankle_roll}
  //    in that order when all twelve are present (some but not all is an error);
  //  - otherwise from the tree: the two lowest leaves on either side of the root (zero posture)
  //    are the feet, the six joints below the two chains' common ancestor are a leg, and their
  //    roles follow from their axes at the zero posture (the first three: one yaw, one roll, one
  //    pitch; the fourth: the knee, pitch; the last two: one pitch, one roll). When that fails the
  //    model has no legs and legs_note says why, naming the element.
  // The sole is the frame l_sole / r_sole on the foot when present, else a frame of that name is
  // added at the lowest face of the foot's collision geometry (centre of that face, root axes).
  // Throws ModelError naming the element.
  void finalize();

 private:
  void findLegs();
  bool discoverLegChains(const std::vector<Pose>& X, std::array<std::vector<int>, 2>& chains);
  bool assignRoles(const std::vector<Pose>& X, const std::vector<int>& chain, Leg& leg);
};

// Error in a robot description: what() names the element (link, joint, frame, file).
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace walk
