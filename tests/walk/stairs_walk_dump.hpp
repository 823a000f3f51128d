#pragma once
// What the stair tests of both robots measure on a solved walk: the joint-limit margin over every
// joint and sample, and a per-sample CSV of the leg geometry for the scratch drivers
// (docs/FOOTSTEP_PLAN.md, "Small stairs: geometry", "Adult stairs: geometry").
#include <algorithm>
#include <cstdio>

#include "walk/kinematics/forward_kinematics.hpp"
#include "planar_leg.hpp"
#include "walk_test_helpers.hpp"

namespace walk::gait::test {

// Distance of q to the nearer limit of joint i [rad] (negative outside the range).
inline double jointLimitMargin(const Model& model, const Eigen::VectorXd& q, int i) {
  const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
  return std::min(q(i) - lim.q_min_rad, lim.q_max_rad - q(i));
}

// Smallest joint-limit margin of the plan over every joint and sample, the joint and sample, and
// how many samples have some joint within near_rad of a limit.
struct LimitStats {
  double margin_rad = 1e9;
  int joint = -1;
  std::size_t sample = 0;
  int samples_near = 0;
};
inline LimitStats limitStats(const Model& model, const WalkPlan& plan, double near_rad) {
  LimitStats s;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    double mk = 1e9;
    for (int i = 0; i < model.nq(); ++i) {
      const double m = jointLimitMargin(model, plan.q[k], i);
      mk = std::min(mk, m);
      if (m < s.margin_rad) s.margin_rad = m, s.joint = i, s.sample = k;
    }
    if (mk < near_rad) ++s.samples_near;
  }
  return s;
}

// Per-sample CSV: hip relative to each sole (world x, z), the solved leg pitch joints, waist pitch,
// heel lifts, the planar leg's pitch joints at the solved hip, the nearest joint to a limit and its
// margin.
inline void dumpStairsWalk(const Model& model, const PlanarLegGeometry& leg_geometry, const Walk& w, const char* path) {
  FILE* f = std::fopen(path, "w");
  if (!f) return;
  KinematicsData kin(model);
  std::fprintf(f, "t,phase,stance,step,cz,lhx,lhz,rhx,rhz,lhp,lkn,lap,rhp,rkn,rap,waist,lheel,rheel,"
                  "plhp,plkn,plap,prhp,prkn,prap,margin,joint\n");
  const int wp = qIndex(model, "waist_pitch");
  for (std::size_t k = 0; k < w.plan.size(); ++k) {
    const GaitSample& s = w.gait.samples[k];
    forwardKinematicsFixedFoot(model, w.plan.q[k], s.stance, s.sole(s.stance), kin);
    std::fprintf(f, "%.3f,%d,%d,%d,%.4f", s.t_s, s.phase == SupportPhase::ssp ? 1 : 0, s.stance == Side::Left ? 0 : 1,
                 s.step, s.p_WCog.z());
    for (Side side : {Side::Left, Side::Right}) {
      const Leg& leg = model.legs[index(side)];
      const Eigen::Vector3d d = kin.X_WB[leg.body[static_cast<int>(LegJoint::HipPitch)]].p - s.sole(side).p;
      std::fprintf(f, ",%.4f,%.4f", d.x(), d.z());
    }
    for (Side side : {Side::Left, Side::Right}) {
      const Leg& leg = model.legs[index(side)];
      for (LegJoint j : {LegJoint::HipPitch, LegJoint::KneePitch, LegJoint::AnklePitch})
        std::fprintf(f, ",%.3f", w.plan.q[k](leg.body[static_cast<int>(j)] - 1));
    }
    std::fprintf(f, ",%.3f,%.3f,%.3f", w.plan.q[k](wp), s.heel_lift_rad[0], s.heel_lift_rad[1]);
    for (Side side : {Side::Left, Side::Right}) {
      const Leg& leg = model.legs[index(side)];
      const PlanarLeg p =
          planarLeg(leg_geometry, kin.X_WB[leg.body[static_cast<int>(LegJoint::HipPitch)]].p, kin.X_WF[leg.sole_frame]);
      std::fprintf(f, ",%.3f,%.3f,%.3f", p.hip_pitch_rad, p.knee_rad, p.ankle_pitch_rad);
    }
    double mk = 1e9;
    int jk = 0;
    for (int i = 0; i < model.nq(); ++i) {
      const double m = jointLimitMargin(model, w.plan.q[k], i);
      if (m < mk) mk = m, jk = i;
    }
    std::fprintf(f, ",%.4f,%s\n", mk, model.bodies[Model::bodyOfQ(jk)].joint_name.c_str());
  }
  std::fclose(f);
}

}  // namespace walk::gait::test
