#include "walk/server/gait_splice.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace walk::server {
namespace {

// Quintic smooth step s(u) on [0, 1] with s' and s'' (zero at both ends).
struct Quintic {
  double s, ds, dds;
};
Quintic quintic(double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const double u2 = u * u, u3 = u2 * u;
  return {u3 * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2), 60.0 * u - 180.0 * u2 + 120.0 * u3};
}

// First sample at or after k whose phase is DSP.
int landingSample(const gait::GaitTrajectory& g, int k) {
  const int n = static_cast<int>(g.samples.size());
  int j = k;
  while (j < n && g.samples[j].phase == gait::SupportPhase::ssp) ++j;
  return j;
}

}  // namespace

const std::array<Pose, 2>& footholdsAfterSample(const gait::GaitTrajectory& old, int k) {
  const gait::GaitSample& s = old.samples.at(static_cast<std::size_t>(k));
  const int after = std::clamp(s.step + 1, 0, static_cast<int>(old.footholds.size()) - 1);
  return old.footholds[static_cast<std::size_t>(after)];
}

SpliceResult spliceGait(const gait::GaitTrajectory& old, int k, const gait::GaitTrajectory& tail,
                        const lqsi::LqsiParams& lqsi_params, double blend_s, double end_padding_s) {
  const int n_old = static_cast<int>(old.samples.size());
  if (k < 0 || k >= n_old)
    throw std::invalid_argument("spliceGait: sample " + std::to_string(k) + " outside the running gait's " +
                                std::to_string(n_old) + " samples");
  if (tail.samples.size() < 2 || std::abs(tail.dt_s - old.dt_s) > 1e-12)
    throw std::invalid_argument("spliceGait: the tail has fewer than 2 samples or another dt");
  const double dt = old.dt_s;
  SpliceResult r;
  const gait::GaitSample& sk = old.samples[static_cast<std::size_t>(k)];
  const bool carry = sk.phase == gait::SupportPhase::ssp && sk.step >= 0;
  const int k_land = carry ? landingSample(old, k) : k;
  r.carried_step = carry ? sk.step : -1;
  r.k_junction = k_land - k;
  const int offset = carry ? 1 : 0;

  gait::GaitTrajectory& g = r.gait;
  g.dt_s = dt;
  g.schedule = tail.schedule;
  g.samples.reserve(static_cast<std::size_t>(r.k_junction) + tail.samples.size());
  for (int i = k; i < k_land; ++i) {
    gait::GaitSample s = old.samples[static_cast<std::size_t>(i)];
    s.step = 0;
    g.samples.push_back(s);
  }
  // c_z of the tail offset to meet the old gait at the junction, blended away.
  const double cz_old = old.samples[static_cast<std::size_t>(std::min(k_land, n_old - 1))].p_WCog.z();
  const double dz = cz_old - tail.samples.front().p_WCog.z();
  for (const gait::GaitSample& ts : tail.samples) {
    gait::GaitSample s = ts;
    s.step = ts.step + offset;
    if (blend_s > 0.0) {
      const Quintic q = quintic(ts.t_s / blend_s);
      s.p_WCog.z() += dz * (1.0 - q.s);
      s.v_WCog.z() -= dz * q.ds / blend_s;
      s.a_WCog.z() -= dz * q.dds / (blend_s * blend_s);
    }
    g.samples.push_back(s);
  }
  for (std::size_t i = 0; i < g.samples.size(); ++i) g.samples[i].t_s = static_cast<double>(i) * dt;
  if (carry) {
    g.footholds.push_back(old.footholds.at(static_cast<std::size_t>(sk.step)));
    for (const auto& f : tail.footholds) g.footholds.push_back(f);
  } else {
    g.footholds = tail.footholds;
  }

  // The horizontal COG from old's state at k over the splice's ZMP reference (held beyond its end).
  const int n = static_cast<int>(g.samples.size());
  const int pad = std::max(2, static_cast<int>(std::lround(end_padding_s / dt)));
  const int total = n + pad;
  std::vector<double> rx(total), ry(total), cz(total), pz(total);
  for (int i = 0; i < total; ++i) {
    const gait::GaitSample& s = g.samples[static_cast<std::size_t>(std::min(i, n - 1))];
    rx[i] = s.p_WZmpRef.x();
    ry[i] = s.p_WZmpRef.y();
    cz[i] = s.p_WCog.z();
    pz[i] = s.p_WZmpRef.z();
  }
  lqsi::LqsiParams p = lqsi_params;
  p.dt_s = dt;
  lqsi::LqsiController lq(p, total - 1);
  const Eigen::Vector3d x0(sk.p_WCog.x(), sk.v_WCog.x(), sk.p_WZmpModel.x());
  const Eigen::Vector3d y0(sk.p_WCog.y(), sk.v_WCog.y(), sk.p_WZmpModel.y());
  lqsi::ReferenceWindow w{rx, ry, cz, pz};
  if (k > 0) w.cog_z_before_m = old.samples[static_cast<std::size_t>(k - 1)].p_WCog.z();
  lq.plan(x0, y0, w);
  for (int i = 0; i < n; ++i) {
    gait::GaitSample& s = g.samples[static_cast<std::size_t>(i)];
    const Eigen::Vector3d& sx = lq.stateX(i);
    const Eigen::Vector3d& sy = lq.stateY(i);
    const double w2 = lq.omegaSquared(i);
    s.p_WCog.x() = sx.x();
    s.p_WCog.y() = sy.x();
    s.v_WCog.x() = sx.y();
    s.v_WCog.y() = sy.y();
    s.a_WCog.x() = w2 * (sx.x() - sx.z());  // (4-5)
    s.a_WCog.y() = w2 * (sy.x() - sy.z());
    s.p_WZmpModel.x() = sx.z();
    s.p_WZmpModel.y() = sy.z();
  }
  return r;
}

gait::GaitTrajectory standingTail(const std::array<Pose, 2>& feet, const Eigen::Vector3d& p_WZmpStart, double cog_z_m,
                                  double yaw_WPelvis_rad, Side stance, double dt_s, double ramp_s, double duration_s) {
  gait::GaitTrajectory g;
  g.dt_s = dt_s;
  const int n = std::max(3, static_cast<int>(std::lround(duration_s / dt_s)) + 1);
  const Eigen::Vector3d mid = 0.5 * (feet[0].p + feet[1].p);
  g.samples.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    gait::GaitSample& s = g.samples[static_cast<std::size_t>(i)];
    s.t_s = i * dt_s;
    s.phase = gait::SupportPhase::dsp;
    s.stance = stance;
    s.step = 0;
    s.phase_progress = static_cast<double>(i) / (n - 1);
    s.X_WLeftSole = feet[0];
    s.X_WRightSole = feet[1];
    const double u = ramp_s > 0.0 ? quintic(s.t_s / ramp_s).s : 1.0;
    s.p_WZmpRef = p_WZmpStart + u * (mid - p_WZmpStart);
    s.p_WZmpModel = s.p_WZmpRef;
    s.p_WCog = Eigen::Vector3d(s.p_WZmpRef.x(), s.p_WZmpRef.y(), cog_z_m);
    s.yaw_WPelvis_rad = yaw_WPelvis_rad;
  }
  g.footholds.push_back(feet);
  return g;
}

}  // namespace walk::server
