// The chain c_z -> LQSI -> leg IK -> differences -> Newton-Euler -> cost, and its adjoint.
#include "walk/cog_opt/cz_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "walk/gait/gait_limits.hpp"
#include "walk/cog_opt/knee_reach.hpp"
#include "walk/gait/leg_reach.hpp"
#include "walk/ik/initial_posture.hpp"

namespace walk::cog_opt {

namespace {

// (5-14): fourth-order central difference, indices clamped to the trajectory.
template <class Get>
auto stencil(Get&& f, int p, int n, double dt) {
  auto c = [n](int i) { return std::clamp(i, 0, n); };
  return (f(c(p - 2)) - 8.0 * f(c(p - 1)) + 8.0 * f(c(p + 1)) - f(c(p + 2))) / (12.0 * dt);
}

// Transpose of (5-14): adds the adjoint of out_p into in.
void stencilTranspose(const std::vector<LegVector>& out_bar, std::vector<LegVector>& in_bar, int n, double dt) {
  auto c = [n](int i) { return static_cast<std::size_t>(std::clamp(i, 0, n)); };
  const double s = 1.0 / (12.0 * dt);
  for (int p = 0; p <= n; ++p) {
    const LegVector& g = out_bar[static_cast<std::size_t>(p)];
    in_bar[c(p - 2)] += s * g;
    in_bar[c(p - 1)] -= 8.0 * s * g;
    in_bar[c(p + 1)] += 8.0 * s * g;
    in_bar[c(p + 2)] -= s * g;
  }
}

// The gait of the pipeline needs a resolvable COG-height mode; its c_z only seeds the starting
// posture. A plan asking for `optimised` height gets a constant 0.9 x the straight-leg height.
gait::FootstepPlan withoutOptimisedHeight(gait::FootstepPlan plan, const gait::GaitLimits& limits) {
  if (plan.cog_height.mode == gait::CogHeightMode::optimised) {
    plan.cog_height = gait::CogHeightSpec{};
    plan.cog_height.mode = gait::CogHeightMode::constant;
    plan.cog_height.height_m = 0.9 * limits.zero_posture_cog_height_m;
  }
  return plan;
}

gait::GaitLimits reachLimits(const Model& model, const CzPipelineOptions& o) {
  return o.reach_margin_m >= 0.0 ? gait::gaitLimitsFromModel(model, kneeMarginLimitFactors(model, o.knee_margin_rad))
                                 : gait::gaitLimitsFromModel(model);
}

}  // namespace

CzPipeline::CzPipeline(const Model& model, const gait::FootstepPlan& plan, CzPipelineOptions options)
    : model_(&model),
      options_(std::move(options)),
      limits_(reachLimits(model, options_)),
      gait_(gait::GaitGenerator(limits_, options_.gait).generate(withoutOptimisedHeight(plan, limits_))),
      lqsi_(options_.gait.lqsi,
            static_cast<int>(gait_.samples.size()) - 1 + static_cast<int>(std::lround(options_.gait.end_padding_s / gait_.dt_s))),
      ik_(model),
      kin_(model),
      ne_(model),
      nad_(model) {
  const int N = samples() - 1;
  const int total = N + static_cast<int>(std::lround(options_.gait.end_padding_s / gait_.dt_s));
  rx_.resize(static_cast<std::size_t>(total + 1));
  ry_.resize(rx_.size());
  rz_.resize(rx_.size());
  czp_.resize(rx_.size());
  for (int k = 0; k <= total; ++k) {
    const Eigen::Vector3d& p = gait_.samples[static_cast<std::size_t>(std::min(k, N))].p_WZmpRef;
    rx_[static_cast<std::size_t>(k)] = p.x();
    ry_[static_cast<std::size_t>(k)] = p.y();
    rz_[static_cast<std::size_t>(k)] = p.z();
  }
  const auto n1 = static_cast<std::size_t>(N + 1);
  targets_.resize(n1);
  nominal_cz_.resize(n1);
  for (std::size_t k = 0; k < n1; ++k) {
    const gait::GaitSample& s = gait_.samples[k];
    const Eigen::Matrix3d R_WP = axisAngle(Eigen::Vector3d::UnitZ(), s.yaw_WPelvis_rad);
    targets_[k].R_PelvisStanceSole = R_WP.transpose() * s.sole(s.stance).R;
    targets_[k].X_WSwingSole = s.sole(otherSide(s.stance));
    nominal_cz_[k] = s.p_WCog.z();
  }
  // Starting posture: the walk planner's crouched guess for the nominal first height.
  {
    KinematicsData kin(model);
    forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), kin);
    const gait::GaitSample& s0 = gait_.samples.front();
    const double zero_cog_m = kin.p_WCog.z() - kin.X_WF[model.legs[0].sole_frame].p.z();
    const double leg_m = (kin.X_WB[model.legs[0].body[0]].p - kin.X_WF[model.legs[0].sole_frame].p).norm();
    const double drop = zero_cog_m - (s0.p_WCog.z() - s0.sole(s0.stance).p.z());
    const double ratio = std::clamp(1.0 - drop / leg_m, 0.3, 0.999);
    q_start_ = ik::crouchGuess(model, 2.0 * std::acos(ratio));
  }
  q_.assign(n1, q_start_);
  qd_.assign(n1, Eigen::VectorXd::Zero(model.nq()));
  qdd_.assign(n1, Eigen::VectorXd::Zero(model.nq()));
  tau_.assign(n1, Eigen::VectorXd::Zero(model.nq()));
  lu_.resize(n1);
  cx_.resize(n1);
  cy_.resize(n1);
  th_bar_.resize(n1);
  thd_bar_.resize(n1);
  thdd_bar_.resize(n1);
  gx_.assign(rx_.size(), Eigen::Vector3d::Zero());
  gy_.assign(rx_.size(), Eigen::Vector3d::Zero());
  dczp_.resize(rx_.size());
  w_tau_ = Eigen::VectorXd::Zero(model.nq());
  tau_bar_ = Eigen::VectorXd::Zero(model.nq());
  q_bar_ = qd_bar_ = qdd_bar_ = Eigen::VectorXd::Zero(model.nq());
  eval_.message.reserve(256);
}

void CzPipeline::torqueWeights(int k, Eigen::VectorXd& w) const {
  const gait::GaitSample& s = gait_.samples[static_cast<std::size_t>(k)];
  const bool ssp = s.phase == gait::SupportPhase::ssp;
  w.setZero();
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j < 6; ++j)
      w(Model::qIndex(model_->legs[side].body[j])) =
          options_.weights.torque(static_cast<LegJoint>(j), ssp, side == index(s.stance));
}

void CzPipeline::derivatives() {
  const int N = samples() - 1;
  const double dt = gait_.dt_s;
  for (int p = 0; p <= N; ++p)
    for (int i : ik_.legQ()) qd_[p](i) = stencil([&](int m) { return q_[m](i); }, p, N, dt);       // (5-14)
  for (int p = 0; p <= N; ++p)
    for (int i : ik_.legQ()) qdd_[p](i) = stencil([&](int m) { return qd_[m](i); }, p, N, dt);     // (5-15)
}

const CzEvaluation& CzPipeline::evaluate(std::span<const double> cz) {
  const int N = samples() - 1;
  const auto n1 = static_cast<std::size_t>(N + 1);
  if (cz.size() != n1)
    throw std::invalid_argument("CzPipeline::evaluate: c_z has " + std::to_string(cz.size()) + " samples, the walk has " +
                                std::to_string(n1));
  eval_ = CzEvaluation{};
  eval_.cost = std::numeric_limits<double>::infinity();
  auto fail = [&](std::size_t k, const std::string& what) -> const CzEvaluation& {
    char buf[96];
    std::snprintf(buf, sizeof buf, "sample %zu (t = %.3f s): ", k, gait_.samples[k].t_s);
    eval_.message = buf + what;
    return eval_;
  };
  for (std::size_t k = 0; k < czp_.size(); ++k) {
    const double c = cz[std::min(k, n1 - 1)];
    if (!std::isfinite(c) || !(c > rz_[k])) return fail(std::min(k, n1 - 1), "c_z = " + std::to_string(c) + " m is not above the ground");
    czp_[k] = c;
  }
  lqsi_.solve(rx_, ry_, czp_, rz_);
  // Leg IK at every sample (the first from the fixed crouched guess, then warm-started with a
  // linear extrapolation; the square system has one solution near either start).
  const CostWeights& W = options_.weights;
  for (std::size_t k = 0; k < n1; ++k) {
    cx_[k] = lqsi_.stateX(static_cast<int>(k))(0);
    cy_[k] = lqsi_.stateY(static_cast<int>(k))(0);
    LegIkTargets t = targets_[k];
    t.p_WCog = Eigen::Vector3d(cx_[k], cy_[k], cz[k]);
    const gait::GaitSample& s = gait_.samples[k];
    // The gait's reach check at this COG target (the same hip model and supporting legs).
    if (options_.reach_margin_m >= 0.0 && limits_.reject_hip_to_sole_m > 0.0) {
      const double reach = limits_.reject_hip_to_sole_m - options_.reach_margin_m;
      for (Side leg : {Side::Left, Side::Right}) {
        if (s.phase == gait::SupportPhase::ssp && leg != s.stance) continue;
        const double d = gait::hipToSoleDistance(limits_, leg, s.sole(leg).p, t.p_WCog, s.yaw_WPelvis_rad);
        if (d > reach) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "the %s leg's hip would be %.4f m from its sole, beyond the gait's reach of %.4f m",
                        sideName(leg), d, reach);
          return fail(k, buf);
        }
      }
    }
    Eigen::VectorXd& q = q_[k];
    if (k == 0) q = q_start_;
    else if (k == 1) q = q_[0];
    else q = 2.0 * q_[k - 1] - q_[k - 2];
    const int steps = k == 0 ? 10 * options_.max_newton_steps : options_.max_newton_steps;
    if (!ik_.solve(s.stance, s.sole(s.stance), t, q, steps, options_.newton_tolerance)) return fail(k, ik_.message());
    // The knee margin of the reach bound, on the supporting legs of the IK posture.
    if (options_.reach_margin_m >= 0.0) {
      for (Side leg : {Side::Left, Side::Right}) {
        if (s.phase == gait::SupportPhase::ssp && leg != s.stance) continue;
        const int b = model_->legs[static_cast<std::size_t>(index(leg))].body[static_cast<int>(LegJoint::KneePitch)];
        // In the bend's sense (+y): a mirrored knee bends towards its lower limit.
        const double sk = model_->legs[static_cast<std::size_t>(index(leg))].sign(LegJoint::KneePitch);
        const JointLimits& kl = model_->bodies[static_cast<std::size_t>(b)].limits;
        const double knee = sk * q(Model::qIndex(b)), lo = sk > 0.0 ? kl.q_min_rad : -kl.q_max_rad;
        if (knee < lo + options_.knee_margin_rad) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "the %s knee is at %.4f rad, inside the knee margin of %.4f rad above its limit %.4f rad",
                        sideName(leg), knee, options_.knee_margin_rad, lo);
          return fail(k, buf);
        }
      }
    }
    lu_[k] = ik_.factor();
  }
  derivatives();
  // Newton-Euler and the cost (5-1), (5-2).
  double torque = 0.0, limit = 0.0;
  for (std::size_t k = 0; k < n1; ++k) {
    const gait::GaitSample& s = gait_.samples[k];
    forwardKinematicsFixedFoot(*model_, q_[k], s.stance, s.sole(s.stance), kin_);
    newtonEulerFixedFoot(*model_, kin_, qd_[k], qdd_[k], s.stance, ne_);
    tau_[k] = ne_.tau;
    torqueWeights(static_cast<int>(k), w_tau_);
    for (int side = 0; side < 2; ++side) {
      for (int j = 0; j < 6; ++j) {
        const int i = Model::qIndex(model_->legs[side].body[j]);
        const JointLimits& lim = model_->bodies[Model::bodyOfQ(i)].limits;
        torque += 0.5 * w_tau_(i) * ne_.tau(i) * ne_.tau(i);
        limit += 0.5 * W.jointLimit(static_cast<LegJoint>(j)) * jointLimitCost(q_[k](i), lim.q_min_rad, lim.q_max_rad);
      }
    }
  }
  eval_.ok = std::isfinite(torque + limit);
  eval_.torque_cost = torque;
  eval_.limit_cost = limit;
  eval_.cost = torque + limit;
  if (!eval_.ok) eval_.message = "the cost is not finite";
  return eval_;
}

void CzPipeline::gradient(std::span<double> out) {
  const int N = samples() - 1;
  const auto n1 = static_cast<std::size_t>(N + 1);
  if (!eval_.ok) throw std::logic_error("CzPipeline::gradient: the last evaluate() failed: " + eval_.message);
  if (out.size() != n1) throw std::invalid_argument("CzPipeline::gradient: expected " + std::to_string(n1) + " entries");
  const CostWeights& W = options_.weights;
  const auto& legs = ik_.legQ();
  // dP/dtau -> Newton-Euler VJP (theta, theta_dot, theta_ddot), plus dP/dtheta of H^2.
  for (std::size_t k = 0; k < n1; ++k) {
    const gait::GaitSample& s = gait_.samples[k];
    forwardKinematicsFixedFoot(*model_, q_[k], s.stance, s.sole(s.stance), kin_);
    newtonEulerFixedFoot(*model_, kin_, qd_[k], qdd_[k], s.stance, ne_);
    torqueWeights(static_cast<int>(k), w_tau_);
    tau_bar_ = w_tau_.cwiseProduct(ne_.tau);
    newtonEulerAdjointFixedFoot(*model_, kin_, qd_[k], qdd_[k], s.stance, ne_, tau_bar_, nad_, q_bar_, qd_bar_, qdd_bar_);
    for (int c = 0; c < kLegDofs; ++c) {
      const int i = legs[static_cast<std::size_t>(c)];
      const JointLimits& lim = model_->bodies[Model::bodyOfQ(i)].limits;
      const double wl = W.jointLimit(static_cast<LegJoint>(c % 6));
      th_bar_[k](c) = q_bar_(i) + 0.5 * wl * jointLimitCostDerivative(q_[k](i), lim.q_min_rad, lim.q_max_rad);
      thd_bar_[k](c) = qd_bar_(i);
      thdd_bar_[k](c) = qdd_bar_(i);
    }
  }
  // Through (5-15) then (5-14), transposed.
  stencilTranspose(thdd_bar_, thd_bar_, N, gait_.dt_s);
  stencilTranspose(thd_bar_, th_bar_, N, gait_.dt_s);
  // Through the IK: C_bar = E_cog^T J^-T theta_bar (5-11).
  std::fill(dczp_.begin(), dczp_.end(), 0.0);
  for (auto& v : gx_) v.setZero();
  for (auto& v : gy_) v.setZero();
  for (std::size_t k = 0; k < n1; ++k) {
    const LegVector lam = lu_[k].transpose().solve(th_bar_[k]);
    gx_[k](0) = lam(9);
    gy_[k](0) = lam(10);
    out[k] = lam(11);
  }
  // Through the LQSI (c_x, c_y depend on all of c_z), padding folded into the last sample.
  lqsi_.gradient(gx_, gy_, dczp_);
  for (std::size_t k = 0; k < dczp_.size(); ++k) out[std::min(k, n1 - 1)] += dczp_[k];
}

}  // namespace walk::cog_opt
