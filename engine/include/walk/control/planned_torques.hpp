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

// Scratch of plannedTorqueAt(), sized for one model.
struct PlannedTorqueWorkspace {
  explicit PlannedTorqueWorkspace(const Model& model);
  KinematicsData kin;
  NewtonEulerData ne;
  Eigen::MatrixXd Jc;  // 3 x nq
};

// Feed-forward torques of one sample at posture q with joint velocity q_dot and acceleration
// q_ddot -> tau (nq). If p_WZmpMultibody is given it receives the ZMP of that multibody motion:
// the point of the stance sole's plane where the Newton-Euler ground wrench has no horizontal
// moment (p = p_S + (-n_y, n_x) / f_z in sole-plane coordinates, flat sole), which differs from
// the gait's point-mass ZMP reference by the effect of the links' angular momentum.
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
