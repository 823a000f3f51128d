#include "walk/gait/sample_ik_targets.hpp"

#include <cmath>
#include <stdexcept>

namespace walk::gait {

GaitTasks makeGaitTasks(const Model& model, const std::vector<std::string>& limb_frames,
                        bool angular_momentum_task, double angular_momentum_weight) {
  GaitTasks g;
  g.tasks = makeBipedTaskSet(model, limb_frames);
  if (!angular_momentum_task) g.tasks.tasks.pop_back();
  else g.tasks.tasks.back().weight = angular_momentum_weight;
  g.layout.n_limbs = static_cast<int>(g.tasks.tasks.size()) - (angular_momentum_task ? 4 : 3);
  g.layout.cog_task = 2 + g.layout.n_limbs;
  g.layout.lz_task = angular_momentum_task ? g.layout.cog_task + 1 : -1;
  return g;
}

SamplePlacement plannedPlacement(const GaitSample& s) {
  SamplePlacement p;
  p.X_WStance = s.sole(s.stance);
  p.X_WSwing = s.sole(otherSide(s.stance));
  p.p_WCog = s.p_WCog;
  p.R_WPelvis = axisAngle(Eigen::Vector3d::UnitZ(), s.yaw_WPelvis_rad);
  return p;
}

double verticalInertiaAboutCog(const Model& model, const KinematicsData& kin) {
  double I = 0.0;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    const Eigen::Vector3d r_z = kin.X_WB[b].R.row(2).transpose();  // world z in body axes
    const Eigen::Vector3d r = kin.p_WBcom[b] - kin.p_WCog;
    I += r_z.dot(body.I_Com_B * r_z) + body.mass_kg * r.head<2>().squaredNorm();
  }
  return I;
}

double headingRate(const GaitSample& prev, const GaitSample& s, double dt_s) {
  return std::remainder(s.yaw_WPelvis_rad - prev.yaw_WPelvis_rad, 2.0 * M_PI) / dt_s;
}

void setSampleIkTargets(const Model& model, const GaitTaskLayout& layout, const GaitSample& s,
                        const SamplePlacement& placed, double yaw_rate_rad_s,
                        const KinematicsData& kin_last,
                        std::span<const Eigen::Vector3d> limb_offset_P,
                        std::span<ik::IkTaskTarget> targets) {
  // In the IK's frame the pelvis heads R_IkW R_WPelvis, so it keeps the gait's heading in the world.
  // The world-frame targets are formed without a product by an identity (which changes the
  // rounding of Eigen's products, and a closed-loop turn is sensitive to one ulp).
  if (placed.R_IkW) {
    const Eigen::Matrix3d& R_IkW = *placed.R_IkW;
    targets[0].R_RF = placed.R_WPelvis.transpose() * R_IkW.transpose() * placed.X_WStance.R;
    for (int l = 0; l < layout.n_limbs; ++l)
      targets[2 + l].p_W = placed.p_WCog + R_IkW * (placed.R_WPelvis * limb_offset_P[l]);
  } else {
    targets[0].R_RF = placed.R_WPelvis.transpose() * placed.X_WStance.R;
    for (int l = 0; l < layout.n_limbs; ++l) targets[2 + l].p_W = placed.p_WCog + placed.R_WPelvis * limb_offset_P[l];
  }
  targets[1].p_W = placed.X_WSwing.p;
  targets[1].R_W = placed.X_WSwing.R;
  targets[layout.cog_task].p_W = placed.p_WCog;
  if (layout.lz_task >= 0) {
    // (3-34) about the stance sole of the gait: orbital m (d x c_dot)_z plus the spin I_zz psi_dot.
    const Eigen::Vector3d d = s.p_WCog - s.sole(s.stance).p;
    const double spin =
        yaw_rate_rad_s != 0.0 ? verticalInertiaAboutCog(model, kin_last) * yaw_rate_rad_s : 0.0;
    targets[layout.lz_task].momentum_W =
        Eigen::Vector3d(0.0, 0.0, model.total_mass_kg * d.cross(s.v_WCog).z() + spin);
  }
}

ik::IkRequest sampleIkRequest(const GaitSample& s, std::span<const ik::IkTaskTarget> targets, double dt_s) {
  ik::IkRequest req;
  req.stance = s.stance;
  req.X_WS = s.sole(s.stance);
  req.targets = targets;
  req.dt_s = dt_s;
  return req;
}

}  // namespace walk::gait
