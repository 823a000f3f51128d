#pragma once
// The whole chain of the COG-height optimisation (Fig. 5-1) for one footstep plan, and the
// derivative of its cost with respect to every sample of c_z:
//
//   c_z(t_k)  --LQSI (chapter 4)-->  c_x, c_y          lqsi_adjoint.hpp
//             --leg IK (3-39)-->     theta_k            leg_ik.hpp    (dtheta = J^-1 dC, 5-11)
//             --(5-14), (5-15)-->    theta_dot, theta_ddot (fourth-order differences, applied twice)
//             --Newton-Euler-->      tau_k (stance ankle first, 2.4.2)  newton_euler_adjoint.hpp
//             --(5-1), (5-2)-->      P = sum_k P_k
//
// The footholds, swing-foot and pelvis-heading targets and the ZMP reference come from the
// GaitGenerator once (they do not depend on c_z). gradient() runs the chain backwards (adjoint):
// dP/dtau -> Newton-Euler VJP -> difference stencils transposed -> J^-T -> LQSI adjoint, all
// samples at once, at about the cost of one more evaluation. Sized at construction.
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/cog_opt/cost_weights.hpp"
#include "walk/cog_opt/leg_ik.hpp"
#include "walk/cog_opt/lqsi_adjoint.hpp"
#include "walk/cog_opt/newton_euler_adjoint.hpp"
#include "walk/dynamics/newton_euler.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"

namespace walk::cog_opt {

struct CzPipelineOptions {
  gait::GaitOptions gait;          // LQSI weights, sample time, end padding (gait_generator.hpp)
  CostWeights weights;
  int max_newton_steps = 12;       // per sample (the first sample: 10x)
  double newton_tolerance = 1e-11;  // task error [m, rad] at which a sample's IK stops
  // Leg reach from the real leg geometry (knee_reach.hpp): at every sample each supporting knee
  // of the leg-IK posture stays knee_margin_rad above its lower limit, and the gait generator's
  // reach check (gait_generator.cpp with leg_reach.hpp's hip model) passes with the limit
  // GaitLimitFactors kneeMarginLimitFactors(model, knee_margin_rad) gives, reach_margin_m inside
  // it (the margin covers the database's interpolation). A c_z beyond either is infeasible (cost
  // +inf, like a joint limit), so every optimised profile is one that a GaitGenerator with those
  // factors accepts. Negative reach_margin_m: no reach constraint (only the leg IK's own limits).
  double knee_margin_rad = 0.25;
  double reach_margin_m = 0.001;
};

struct CzEvaluation {
  bool ok = false;
  std::string message;             // why not ok: the sample, time and what failed
  double cost = 0.0;               // P (5-1) summed over samples
  double torque_cost = 0.0;        // the tau^2 part
  double limit_cost = 0.0;         // the H^2 part
};

class CzPipeline {
 public:
  // Generates the gait once (the plan's own COG-height mode gives the nominal c_z, used only for
  // the starting posture). Keeps a reference to `model`.
  CzPipeline(const Model& model, const gait::FootstepPlan& plan, CzPipelineOptions options = {});

  int samples() const { return static_cast<int>(gait_.samples.size()); }
  double dt() const { return gait_.dt_s; }
  const gait::GaitTrajectory& gait() const { return gait_; }
  const CzPipelineOptions& options() const { return options_; }
  // The gait limits of the reach check (kneeMarginLimitFactors of the options; the defaults when
  // the reach constraint is off).
  const gait::GaitLimits& limits() const { return limits_; }
  const Model& model() const { return *model_; }
  // The nominal c_z per sample (the plan's own mode).
  const std::vector<double>& nominalCz() const { return nominal_cz_; }

  // The whole chain at c_z (samples() entries, m). Not ok (cost +inf) when c_z <= ground, the IK
  // fails at a sample, or a leg joint leaves its limits.
  const CzEvaluation& evaluate(std::span<const double> cog_z_m);
  // dP/dc_z,k of the last ok evaluate() (samples() entries).
  void gradient(std::span<double> dP_dcz);

  // Results of the last evaluate().
  const std::vector<Eigen::VectorXd>& q() const { return q_; }
  const std::vector<Eigen::VectorXd>& tau() const { return tau_; }
  const std::vector<double>& cogX() const { return cx_; }
  const std::vector<double>& cogY() const { return cy_; }
  const std::array<int, kLegDofs>& legQ() const { return ik_.legQ(); }

 private:
  void torqueWeights(int k, Eigen::VectorXd& w) const;
  void derivatives();

  const Model* model_;
  CzPipelineOptions options_;
  gait::GaitLimits limits_;
  gait::GaitTrajectory gait_;
  std::vector<double> nominal_cz_;
  std::vector<double> rx_, ry_, rz_, czp_;   // padded LQSI references
  std::vector<LegIkTargets> targets_;       // c_z-independent parts
  Eigen::VectorXd q_start_;
  LqsiAdjoint lqsi_;
  LegIk ik_;
  KinematicsData kin_;
  NewtonEulerData ne_;
  NewtonEulerAdjointData nad_;
  std::vector<Eigen::VectorXd> q_, qd_, qdd_, tau_;
  std::vector<Eigen::PartialPivLU<LegMatrix>> lu_;
  std::vector<double> cx_, cy_;
  std::vector<LegVector> th_bar_, thd_bar_, thdd_bar_;
  std::vector<Eigen::Vector3d> gx_, gy_;
  std::vector<double> dczp_;
  Eigen::VectorXd w_tau_, tau_bar_, q_bar_, qd_bar_, qdd_bar_;
  CzEvaluation eval_;
};

}  // namespace walk::cog_opt
