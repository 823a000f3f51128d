#pragma once
// Weights of the performance index (5-1): per leg joint and per support phase (section 5.4).
//
//   P = sum_k [ 1/2 sum_j W_tau,j(phase_k) tau_j,k^2 + 1/2 sum_j W_theta,j H_j,k^2 ],
//   H_j^2 = 1 / ((theta_max,j - theta_j)^2 (theta_j - theta_min,j)^2)                   (5-2)
//
// Section 5.4 fixes: stance knee in SSP 0.9 w_a (w_a = 0.05), every swing-leg joint 0.1 w_a,
// each knee in DSP 0.5 w_a, the knee's joint-limit weight 1.0 w_b (w_b = 22.5), larger than the
// other joints'. Table 5-2 with the remaining entries is lost in the OCR; the other factors below
// are this project's choice (stance hip/ankle pitch and roll 0.5, hip yaw 0.1; in DSP hip/ankle
// 0.3, hip yaw 0.1; joint limits of the non-knee joints 0.1 w_b). Only leg joints are weighted
// (the upper body is held, walk/cog_opt/leg_ik.hpp). SI units: tau in N m, theta in rad.
#include <array>

#include "walk/model/model.hpp"

namespace walk::cog_opt {

struct CostWeights {
  double w_a = 0.05;   // torque weight scale
  double w_b = 22.5;   // joint-limit weight scale
  // Factors of w_a per LegJoint (HipYaw, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll).
  std::array<double, 6> torque_ssp_stance{0.1, 0.5, 0.5, 0.9, 0.5, 0.5};
  std::array<double, 6> torque_ssp_swing{0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  std::array<double, 6> torque_dsp{0.1, 0.3, 0.3, 0.5, 0.3, 0.3};
  // Factors of w_b per LegJoint, the same in every phase.
  std::array<double, 6> joint_limit{0.1, 0.1, 0.1, 1.0, 0.1, 0.1};

  double torque(LegJoint j, bool ssp, bool stance_leg) const {
    const auto i = static_cast<std::size_t>(j);
    return w_a * (ssp ? (stance_leg ? torque_ssp_stance[i] : torque_ssp_swing[i]) : torque_dsp[i]);
  }
  double jointLimit(LegJoint j) const { return w_b * joint_limit[static_cast<std::size_t>(j)]; }
};

// H^2 of (5-2) and its derivative in theta; +inf outside (theta_min, theta_max).
double jointLimitCost(double theta, double theta_min, double theta_max);
double jointLimitCostDerivative(double theta, double theta_min, double theta_max);

}  // namespace walk::cog_opt
