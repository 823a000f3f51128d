// Reverse-mode Newton-Euler (see newton_euler_adjoint.hpp). Every line mirrors a line of
// engine/src/dynamics/newton_euler.cpp, read backwards.
#include "walk/cog_opt/newton_euler_adjoint.hpp"

namespace walk::cog_opt {

NewtonEulerAdjointData::NewtonEulerAdjointData(const Model& model) {
  const std::size_t n = model.bodies.size();
  for (auto* v : {&F_bar, &N_bar, &w_bar, &alpha_bar, &aO_bar, &P_bar, &Pc_bar, &z_bar, &r_bar, &acc_A, &acc_B})
    v->assign(n, Eigen::Vector3d::Zero());
  I_bar.assign(n, Eigen::Matrix3d::Zero());
}

void newtonEulerAdjointFixedFoot(const Model& model, const KinematicsData& kin, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                                 const Eigen::Ref<const Eigen::VectorXd>& q_ddot, Side stance, const NewtonEulerData& data,
                                 const Eigen::Ref<const Eigen::VectorXd>& tau_bar, NewtonEulerAdjointData& ad,
                                 Eigen::Ref<Eigen::VectorXd> q_bar, Eigen::Ref<Eigen::VectorXd> qd_bar,
                                 Eigen::Ref<Eigen::VectorXd> qdd_bar) {
  using Eigen::Vector3d;
  const ReRootedTree& tree = data.trees[index(stance)];
  const int n = tree.size();
  const Leg& leg = model.legs[index(stance)];
  const Frame& sole = model.frames[leg.sole_frame];
  const Vector3d p_base = kin.X_WB[sole.body] * sole.X_BF.p;
  const Vector3d g = data.g_W;
  auto pivot = [&](int slot) -> const Vector3d& { return slot == 0 ? p_base : kin.X_WB[tree.joint_body[slot]].p; };
  q_bar.setZero();
  qd_bar.setZero();
  qdd_bar.setZero();
  for (int k = 0; k < n; ++k) {
    ad.F_bar[k].setZero(); ad.N_bar[k].setZero(); ad.w_bar[k].setZero(); ad.alpha_bar[k].setZero();
    ad.aO_bar[k].setZero(); ad.P_bar[k].setZero(); ad.Pc_bar[k].setZero(); ad.z_bar[k].setZero();
    ad.r_bar[k].setZero(); ad.I_bar[k].setZero();
  }
  // 1. Backward pass (2-27, 2-28) read from the base: tau_j = z . N_k, F_p += F_k, N_p += N_k + r x F_k.
  for (int k = 1; k < n; ++k) {
    const int pk = tree.parent_slot[k];
    const int jb = tree.joint_body[k];
    const Vector3d z = tree.sign[k] * kin.z_W[jb];
    const Vector3d r = pivot(k) - pivot(pk);
    const double tb = tau_bar[jb - 1];
    ad.N_bar[k] = ad.N_bar[pk] + tb * z;
    ad.F_bar[k] = ad.F_bar[pk] + ad.N_bar[pk].cross(r);
    ad.r_bar[k] = data.f_W[k].cross(ad.N_bar[pk]);
    ad.z_bar[k] = tb * data.n_WO[k];
  }
  // 2. Forward pass (2-19..2-26) read from the leaves; slot-indexed adjoints.
  for (int k = n - 1; k >= 1; --k) {
    const int b = tree.body[k];
    const int pk = tree.parent_slot[k];
    const int p = tree.body[pk];
    const int jb = tree.joint_body[k];
    const Body& body = model.bodies[b];
    const Vector3d z = tree.sign[k] * kin.z_W[jb];
    const double qd = q_dot[jb - 1], qdd = q_ddot[jb - 1];
    const Vector3d& w = data.w_W[b];
    const Vector3d& al = data.alpha_W[b];
    const Vector3d& ac = data.a_WBcom[b];
    const Vector3d& wp = data.w_W[p];
    const Vector3d& alp = data.alpha_W[p];
    const Eigen::Matrix3d& R = kin.X_WB[b].R;
    const Eigen::Matrix3d Iw = R * body.I_Com_B * R.transpose();
    const Vector3d& Pk = pivot(k);
    const Vector3d r = Pk - pivot(pk);
    const Vector3d rc = kin.p_WBcom[b] - Pk;
    const Vector3d f = body.mass_kg * (ac - g);
    const Vector3d nbar = ad.N_bar[k];
    Vector3d fbar = ad.F_bar[k];
    Vector3d& wbar = ad.w_bar[k];
    Vector3d& albar = ad.alpha_bar[k];
    // n = Iw alpha + w x (Iw w) + rc x f
    const Vector3d Iww = Iw * w;
    albar += Iw * nbar;
    wbar += Iww.cross(nbar) + Iw * nbar.cross(w);
    ad.I_bar[k] += nbar * al.transpose() + nbar.cross(w) * w.transpose();
    Vector3d rcbar = f.cross(nbar);
    fbar += nbar.cross(rc);
    // f = m (a_c - g)
    const Vector3d acbar = body.mass_kg * fbar;
    // a_c = a_O + alpha x rc + w x (w x rc)   (2-26)
    ad.aO_bar[k] += acbar;
    albar += rc.cross(acbar);
    rcbar += acbar.cross(al);
    wbar += acbar.dot(w) * rc + w.dot(rc) * acbar - 2.0 * acbar.dot(rc) * w;
    rcbar += acbar.dot(w) * w - w.squaredNorm() * acbar;
    ad.Pc_bar[k] += rcbar;
    ad.P_bar[k] -= rcbar;
    // a_O = a_O,p + alpha_p x r + w_p x (w_p x r)   (2-22)
    const Vector3d aObar = ad.aO_bar[k];
    ad.aO_bar[pk] += aObar;
    ad.alpha_bar[pk] += r.cross(aObar);
    Vector3d rbar = ad.r_bar[k] + aObar.cross(alp);
    ad.w_bar[pk] += aObar.dot(wp) * r + wp.dot(r) * aObar - 2.0 * aObar.dot(r) * wp;
    rbar += aObar.dot(wp) * wp - wp.squaredNorm() * aObar;
    ad.P_bar[k] += rbar;
    if (pk > 0) ad.P_bar[pk] -= rbar;
    // alpha = alpha_p + z qdd + w_p x (z qd)   (2-21)
    ad.alpha_bar[pk] += albar;
    ad.z_bar[k] += albar * qdd + qd * albar.cross(wp);
    qdd_bar[jb - 1] += albar.dot(z);
    qd_bar[jb - 1] += albar.dot(wp.cross(z));
    ad.w_bar[pk] += qd * z.cross(albar);
    // w = w_p + z qd   (2-19)
    ad.w_bar[pk] += wbar;
    ad.z_bar[k] += qd * wbar;
    qd_bar[jb - 1] += wbar.dot(z);
  }
  // 3. Geometry to joint angles: subtree sums, leaves to base.
  for (int k = n - 1; k >= 1; --k) {
    const int b = tree.body[k];
    const int jb = tree.joint_body[k];
    const Body& body = model.bodies[b];
    const Eigen::Matrix3d& R = kin.X_WB[b].R;
    const Eigen::Matrix3d Iw = R * body.I_Com_B * R.transpose();
    // tr(I_bar^T ([v]x I - I [v]x)) = v . t,  M = I I_bar^T - I_bar^T I.
    const Eigen::Matrix3d M = Iw * ad.I_bar[k].transpose() - ad.I_bar[k].transpose() * Iw;
    const Vector3d t(M(1, 2) - M(2, 1), M(2, 0) - M(0, 2), M(0, 1) - M(1, 0));
    const Vector3d z = tree.sign[k] * kin.z_W[jb];
    const Vector3d& Pk = pivot(k);
    ad.acc_A[k] += Pk.cross(ad.P_bar[k]) + kin.p_WBcom[b].cross(ad.Pc_bar[k]) + z.cross(ad.z_bar[k]) + t;
    ad.acc_B[k] += ad.P_bar[k] + ad.Pc_bar[k];
    q_bar[jb - 1] = z.dot(ad.acc_A[k] - Pk.cross(ad.acc_B[k]));
    const int pk = tree.parent_slot[k];
    ad.acc_A[pk] += ad.acc_A[k];
    ad.acc_B[pk] += ad.acc_B[k];
  }
  for (int k = 0; k < n; ++k) {
    ad.acc_A[k].setZero();
    ad.acc_B[k].setZero();
  }
}

}  // namespace walk::cog_opt
