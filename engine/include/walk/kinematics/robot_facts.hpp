#pragma once
// Summary numbers of a robot model, the ones Tables 7-1 and 7-2 give: degrees of freedom per body
// group, total mass, standing height, and the COG (3-12) at the zero posture.
// It lives in the kinematics area because it needs forward kinematics (and the meshes).
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk {

// Body groups of Table 7-2, told apart by joint names: neck/head -> Head; shoulder/elbow/wrist ->
// Arms; thumb/index/middle/ring/little/finger -> Hands; waist/torso/chest -> Torso;
// hip/knee/ankle -> Legs; anything else -> Other.
enum class JointGroup : int { Head = 0, Arms, Hands, Torso, Legs, Other };
inline constexpr int kJointGroupCount = 6;
const char* jointGroupName(JointGroup g);   // "head", "arms", "hands", "torso", "legs", "other"
JointGroup jointGroup(std::string_view joint_name);

struct RobotFacts {
  std::string name;
  int dof = 0;
  std::array<int, kJointGroupCount> dof_per_group{};   // indexed by JointGroup
  double total_mass_kg = 0.0;
  // Top of the highest geometry minus the lowest sole at the zero posture (without soles: minus the
  // lowest geometry). NaN when the model has no geometry.
  double standing_height_m = 0.0;
  // COG at the zero posture in the floor frame F: origin on the floor (the lowest sole) midway
  // between the soles, axes of the pelvis (x forward, y left, z up). Without soles: the root frame.
  Eigen::Vector3d p_FCog = Eigen::Vector3d::Zero();
  // Farthest point of the collision geometry (what the physics touches: arms and hands included)
  // from the floor frame's x-z plane at the zero posture, |y_F|. NaN without collision geometry.
  double collision_half_width_m = 0.0;
  std::vector<std::string> mesh_files;                  // every resolved mesh file, once, sorted
};

// Walk defaults a user would otherwise guess, from the leg length L (hip-pitch axis to sole at the
// zero posture) and the pendulum: times scale with sqrt(L / g) (0.5 s step and 0.1 s DSP for
// L = 0.2 m), lengths with L (step 0.25 L, swing 0.07 L), the nominal COG height is 0.89 of the
// zero-posture COG height (bent knees). The server's request defaults when the robot profile has
// none (RobotProfile::request); walk-model reports them.
struct DerivedWalkDefaults {
  double cog_height_m = 0.0;
  double step_time_s = 0.0;
  double dsp_time_s = 0.0;
  double step_length_m = 0.0;
  double swing_height_m = 0.0;
};
DerivedWalkDefaults derivedWalkDefaults(double leg_length_m, double zero_posture_cog_height_m);

// Joints whose limits look like an author's placeholder (model.hpp), "joint 'x': effort 1000 N m".
std::vector<std::string> placeholderLimits(const Model& model);

// True when every joint of a robot with 12 or more joints has the same effort limit: one number
// from the fingers to the knees is no motor rating but an author's placeholder (JVRC-1: 100 N m).
bool effortLimitsAreUniform(const Model& model);

// The effort that scales body b's joint servo (sim::servoGains): Model::servoEffortNm, and the
// robot's weight on half a leg length for every joint when the effort limits are uniform.
double servoEffortNm(const Model& model, int body);

// Why the robot cannot walk, each naming the element: no legs (Model::legs_note), a sole frame
// above the lowest point of its foot's geometry (more than 5 mm), placeholder limits on a leg joint.
// Empty when nothing stands in the way. Loads the feet's meshes.
std::vector<std::string> walkProblems(const Model& model);

// Loads the model's meshes (to measure the height) and runs forward kinematics at q = 0.
// Throws ModelError when a mesh cannot be loaded.
RobotFacts computeRobotFacts(const Model& model);

}  // namespace walk
