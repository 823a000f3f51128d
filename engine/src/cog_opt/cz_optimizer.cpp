// BFGS with Armijo backtracking on the profile knots of c_z (see cz_optimizer.hpp).
#include "walk/cog_opt/cz_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "walk/lqsi/zmp_reference.hpp"

namespace walk::cog_opt {

std::vector<double> profileKnotTimes(const gait::SupportSchedule& schedule, int ssp_parts, int dsp_parts, int standing_parts) {
  std::vector<double> t{0.0};
  const auto& iv = schedule.intervals();
  for (std::size_t j = 0; j < iv.size(); ++j) {
    const bool standing = j == 0 || j + 1 == iv.size();
    const int parts = standing ? standing_parts : iv[j].phase == gait::SupportPhase::ssp ? ssp_parts : dsp_parts;
    for (int p = 1; p <= parts; ++p) t.push_back(iv[j].t0_s + iv[j].duration() * p / parts);
  }
  return t;
}

void evaluateProfile(std::span<const double> kt, std::span<const double> kc, double dt, std::span<double> cz) {
  std::size_t j = 1;
  for (std::size_t k = 0; k < cz.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    while (j < kt.size() && t > kt[j]) ++j;
    if (t <= kt.front()) cz[k] = kc.front();
    else if (j >= kt.size()) cz[k] = kc.back();
    else cz[k] = kc[j - 1] + (kc[j] - kc[j - 1]) * lqsi::smoothStep9((t - kt[j - 1]) / (kt[j] - kt[j - 1]));
  }
}

namespace {

// Transpose of evaluateProfile: knot gradient from the per-sample gradient.
void profileTranspose(std::span<const double> kt, double dt, std::span<const double> g, std::span<double> gk) {
  std::fill(gk.begin(), gk.end(), 0.0);
  std::size_t j = 1;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    while (j < kt.size() && t > kt[j]) ++j;
    if (t <= kt.front()) gk.front() += g[k];
    else if (j >= kt.size()) gk.back() += g[k];
    else {
      const double s = lqsi::smoothStep9((t - kt[j - 1]) / (kt[j] - kt[j - 1]));
      gk[j - 1] += (1.0 - s) * g[k];
      gk[j] += s * g[k];
    }
  }
}

}  // namespace

CzOptimizationResult optimizeCz(CzPipeline& pipe, double start_cz, const CzOptimizerOptions& o) {
  CzOptimizationResult out;
  const std::vector<double> kt = profileKnotTimes(pipe.gait().schedule);
  const int m = static_cast<int>(kt.size());
  const auto n = static_cast<std::size_t>(pipe.samples());
  std::vector<double> cz(n), g(n), gk(static_cast<std::size_t>(m));
  Eigen::VectorXd x = Eigen::VectorXd::Constant(m, start_cz), gx(m), xt(m), gt(m), d(m);
  auto eval = [&](const Eigen::VectorXd& v, Eigen::VectorXd* grad) {
    evaluateProfile(kt, std::span<const double>(v.data(), static_cast<std::size_t>(m)), pipe.dt(), cz);
    ++out.evaluations;
    const CzEvaluation& e = pipe.evaluate(cz);
    if (e.ok && grad) {
      pipe.gradient(g);
      profileTranspose(kt, pipe.dt(), g, gk);
      for (int j = 0; j < m; ++j) (*grad)(j) = gk[static_cast<std::size_t>(j)];
    }
    return e;
  };
  CzEvaluation e = eval(x, &gx);
  if (!e.ok) throw std::runtime_error("optimizeCz: the starting constant c_z = " + std::to_string(start_cz) + " m fails: " + e.message);
  double f = e.cost;
  out.cost_per_iteration.push_back(f);
  out.torque_cost_per_iteration.push_back(e.torque_cost);
  out.limit_cost_per_iteration.push_back(e.limit_cost);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(m, m) * (o.first_step_m / std::max(gx.cwiseAbs().maxCoeff(), 1e-12));
  for (int it = 0; it < o.max_iterations; ++it) {
    d = -H * gx;
    double slope = gx.dot(d);
    if (!(slope < 0.0)) {  // not a descent direction: restart from steepest descent
      H = Eigen::MatrixXd::Identity(m, m) * (o.first_step_m / std::max(gx.cwiseAbs().maxCoeff(), 1e-12));
      d = -H * gx;
      slope = gx.dot(d);
    }
    double a = 1.0, ft = 0.0;
    bool accepted = false;
    for (int ls = 0; ls < 20; ++ls, a *= 0.5) {
      xt = x + a * d;
      const CzEvaluation et = eval(xt, &gt);
      ft = et.cost;
      if (et.ok && ft <= f + 1e-4 * a * slope) {  // Armijo
        accepted = true;
        e = et;
        break;
      }
    }
    if (!accepted) {
      out.message = "line search found no decrease";
      out.converged = true;
      break;
    }
    const Eigen::VectorXd s = xt - x, y = gt - gx;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      if (it == 0) H *= sy / y.squaredNorm();
      const double rho = 1.0 / sy;
      const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(m, m) - rho * y * s.transpose();
      H = V.transpose() * H * V + rho * s * s.transpose();
    }
    const double drop = (f - ft) / std::abs(f);
    x = xt;
    gx = gt;
    f = ft;
    out.cost_per_iteration.push_back(f);
    out.torque_cost_per_iteration.push_back(e.torque_cost);
    out.limit_cost_per_iteration.push_back(e.limit_cost);
    if (drop < o.relative_tolerance) {
      out.converged = true;
      out.message = "relative cost change below tolerance";
      break;
    }
  }
  out.knot_t_s = kt;
  out.knot_cz_m.assign(x.data(), x.data() + m);
  out.cz_m.resize(n);
  evaluateProfile(kt, out.knot_cz_m, pipe.dt(), out.cz_m);
  pipe.evaluate(out.cz_m);
  return out;
}

gait::FootstepPlan toProfilePlan(gait::FootstepPlan plan, std::span<const double> kt, std::span<const double> kc) {
  if (kt.size() != kc.size() || kt.size() < 2) throw std::invalid_argument("toProfilePlan: need >= 2 knots with one c_z each");
  plan.cog_height.mode = gait::CogHeightMode::profile;
  plan.cog_height.profile.clear();
  for (std::size_t j = 0; j < kt.size(); ++j) plan.cog_height.profile.emplace_back(kt[j], kc[j]);
  return plan;
}

}  // namespace walk::cog_opt
