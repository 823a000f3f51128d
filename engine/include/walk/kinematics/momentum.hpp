#pragma once
// Linear and angular momentum summed link by link (2-29..2-34) from the body twists.
//
//   P   = sum m_i v_c,i                                   (2-29, 2-30)
//   L_G = sum I_i w_i + sum (r_c,i - c) x m_i v_c,i       (2-31..2-34), about the COG c
// with I_i = R_i I_0,i R_i^T (2-32) and v_c,i the velocity of link i's COM.
// (2-34) takes the orbit part about the support point; angularMomentumAbout() moves L_G there.
#include <Eigen/Core>

#include "walk/kinematics/body_velocity.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk {

struct Momentum {
  Eigen::Vector3d P_W = Eigen::Vector3d::Zero();   // linear momentum, world [kg m/s]
  Eigen::Vector3d L_WG = Eigen::Vector3d::Zero();  // angular momentum about the COG, world axes [kg m^2/s]
};

// From body twists filled by bodyVelocities() at the posture of `kin`.
Momentum linkMomentum(const Model& model, const KinematicsData& kin, const BodyVelocityData& vel);

// Convenience: bodyVelocities() into `vel`, then the sum. No allocation.
Momentum linkMomentum(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                      const Eigen::Ref<const Eigen::VectorXd>& v, BodyVelocityData& vel);

// Angular momentum about a point r: L_r = L_G + (c - r) x P.
inline Eigen::Vector3d angularMomentumAbout(const Momentum& h, const Eigen::Vector3d& p_WCog,
                                            const Eigen::Vector3d& p_Wref) {
  return h.L_WG + (p_WCog - p_Wref).cross(h.P_W);
}

}  // namespace walk
