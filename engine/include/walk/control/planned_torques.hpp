#pragma once
// Feed-forward joint torques of a planned walk: Newton-Euler (2-19..2-28, 2.4.2) of the planned
// joint trajectory (velocities and accelerations by central differences), with the stance foot as
// the base. In DSP the ground wrench is shared between the feet: the other foot carries the share
// of the vertical load given by where the ZMP reference lies on the segment between the two foot
// centres (alpha = left share, 1 on the left centre), as a force at its foot centre, and
//     tau = tau_NE(base foot) - J_c^T f_other
// with J_c the F-Jacobian of that point (base foot held): each foot's pressure stays near its
// centre instead of both feet pressing at the common ZMP.
//
// plannedTorqueAt() is one sample (no allocation, workspace sized once): the controller runs it
// per sample of its planned-motion window (planned_motion.hpp); plannedTorques() is the whole
// walk at once (offline tools and tests).
#include <vector>

#include <Eigen/Core>

#include "walk/dynamics/newton_euler.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/model.hpp"

namespace walk::control {

// Left foot's share of the vertical load implied by the ZMP reference of a sample: 1 / 0 in SSP
// (left / right stance), the position of the ZMP between the foot centres in DSP.
double leftLoadFraction(const gait::GaitLimits& limits, const gait::GaitSample& s);

// Largest |f_NE - m (g + a_WCog)| of a planned sample, as a fraction of the weight, that is taken
// as motion (a walk's samples: below 0.01; a COG held off its target at the legs' reach: 0.1-0.2).
inline constexpr double kMaxGroundForceMismatch = 0.3;

// Scratch of plannedTorqueAt(), sized for one model.
struct PlannedTorqueWorkspace {
  explicit PlannedTorqueWorkspace(const Model& model);
  KinematicsData kin;
  NewtonEulerData ne;
  Eigen::MatrixXd Jc;  // 3 x nq
  Eigen::VectorXd zero;  // nq zeros (the static torques of a jumped sample)
};

// Feed-forward torques of one sample at posture q with joint velocity q_dot and acceleration
// q_ddot -> tau (nq). If p_WZmpMultibody is given it receives the ZMP of that multibody motion:
// the point of the stance sole's plane where the Newton-Euler ground wrench has no horizontal
// moment (p = p_S + (-n_y, n_x) / f_z in sole-plane coordinates, flat sole), which differs from
// the gait's point-mass ZMP reference by the effect of the links' angular momentum.
// A sample whose Newton-Euler ground force differs from the pendulum's m (g + a_WCog) by more than
// kMaxGroundForceMismatch of the weight is not a motion but a jump of the IK between samples (a
// leg at its reach over a step's edge: forces of 5-90 weights at 5 ms, multibody ZMPs metres
// off): it gets the static torques of its posture (no velocity, no acceleration) and the
// reference as its multibody ZMP (no correction).
// No allocation.
void plannedTorqueAt(const Model& model, const gait::GaitLimits& limits, const gait::GaitSample& s,
                     const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                     const Eigen::Ref<const Eigen::VectorXd>& q_ddot, PlannedTorqueWorkspace& ws,
                     Eigen::Ref<Eigen::VectorXd> tau, Eigen::Vector3d* p_WZmpMultibody = nullptr);

// tau[k] (nq) per sample of `q` (the planned joint positions, one per gait sample, >= 3); the end
// samples use the differences of their neighbours. p_WZmpMultibody as plannedTorqueAt, per sample.
// Throws std::invalid_argument on a size mismatch.
std::vector<Eigen::VectorXd> plannedTorques(const Model& model, const gait::GaitLimits& limits,
                                            const gait::GaitTrajectory& gait, const std::vector<Eigen::VectorXd>& q,
                                            std::vector<Eigen::Vector3d>* p_WZmpMultibody = nullptr);

}  // namespace walk::control
