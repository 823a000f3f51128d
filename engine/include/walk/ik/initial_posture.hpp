#pragma once
// The crouched standing posture a walk starts from, solved by the IK.
//
// The zero posture is straight-legged: singular for the legs and on the knee limit (q_knee,min = 0).
// A walk therefore starts bent: from a hand-made guess (hips, knees and ankles flexed, elbows
// bent off their limit) the IK places both soles flat on the ground plane z = 0, the pelvis
// upright, and the COG midway between the soles, lowered by cog_drop_m from its height at the
// zero posture.
#include <array>

#include <Eigen/Core>

#include "walk/ik/ik_types.hpp"
#include "walk/model/model.hpp"

namespace walk::ik {

struct InitialPosture {
  Eigen::VectorXd q;                      // nq joint positions
  std::array<Pose, 2> X_WSole;            // soles in world, indexed by index(Side)
  Eigen::Vector3d p_WCog = Eigen::Vector3d::Zero();
  Pose X_WPelvis;
  double zero_posture_cog_height_m = 0.0; // COG above the soles at q = 0
  IkResult result;                        // of the solve
};

// Throws std::runtime_error with the IK's message when the posture cannot be reached.
InitialPosture solveCrouchedPosture(const Model& model, double cog_drop_m, IkOptions options = {});

// The hand-made starting guess: hip pitch -a, knee 2a, ankle pitch -a (a = knee_bend_rad / 2),
// elbow pitch joints at the middle of [q_min, min(q_max, 0)) when 0 is their limit, every other
// joint at 0 moved inside its limits.
Eigen::VectorXd crouchGuess(const Model& model, double knee_bend_rad);

}  // namespace walk::ik
