#include "walk/dynamics/newton_euler.hpp"

#include <stdexcept>
#include <string>

namespace walk {

NewtonEulerData::NewtonEulerData(const Model& model)
    : root_tree(reRootTree(model, 0)),
      tau(Eigen::VectorXd::Zero(model.nq())),
      w_W(model.bodies.size(), Eigen::Vector3d::Zero()),
      alpha_W(model.bodies.size(), Eigen::Vector3d::Zero()),
      a_WBcom(model.bodies.size(), Eigen::Vector3d::Zero()),
      a_WO(model.bodies.size(), Eigen::Vector3d::Zero()),
      f_W(model.bodies.size(), Eigen::Vector3d::Zero()),
      n_WO(model.bodies.size(), Eigen::Vector3d::Zero()) {
  if (model.hasLegs())
    for (Side s : {Side::Left, Side::Right}) trees[index(s)] = reRootTree(model, model.legs[index(s)].foot_body);
}

namespace {

void checkSizes(const Model& model, const KinematicsData& kin, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                const Eigen::Ref<const Eigen::VectorXd>& q_ddot, const NewtonEulerData& data) {
  const auto nq = model.nq();
  if (q_dot.size() != nq)
    throw std::invalid_argument("newtonEuler: q_dot has " + std::to_string(q_dot.size()) + " entries, model '" +
                                model.name + "' has nq = " + std::to_string(nq));
  if (q_ddot.size() != nq)
    throw std::invalid_argument("newtonEuler: q_ddot has " + std::to_string(q_ddot.size()) + " entries, model '" +
                                model.name + "' has nq = " + std::to_string(nq));
  if (kin.X_WB.size() != model.bodies.size() || data.w_W.size() != model.bodies.size())
    throw std::invalid_argument("newtonEuler: KinematicsData or NewtonEulerData was sized for another model than '" +
                                model.name + "'");
}

}  // namespace

void newtonEuler(const Model& model, const ReRootedTree& tree, const KinematicsData& kin,
                 const Eigen::Ref<const Eigen::VectorXd>& q_dot, const Eigen::Ref<const Eigen::VectorXd>& q_ddot,
                 const Eigen::Vector3d& p_WBase, NewtonEulerData& data) {
  using Eigen::Vector3d;
  checkSizes(model, kin, q_dot, q_ddot, data);
  const int n = tree.size();
  const Vector3d g = data.g_W;

  // Base (slot 0): at rest, pivot = p_WBase.
  {
    const int b = tree.body[0];
    const Body& body = model.bodies[b];
    data.w_W[b].setZero();
    data.alpha_W[b].setZero();
    data.a_WBcom[b].setZero();
    data.a_WO[0].setZero();
    data.f_W[0] = -body.mass_kg * g;                                       // (2-27), a_c = 0
    data.n_WO[0] = (kin.p_WBcom[b] - p_WBase).cross(data.f_W[0]);          // (2-28), w = alpha = 0
  }

  // Forward iteration (2-19..2-26), then each body's own share of (2-27), (2-28).
  for (int k = 1; k < n; ++k) {
    const int b = tree.body[k];
    const int pk = tree.parent_slot[k];
    const int p = tree.body[pk];
    const int jb = tree.joint_body[k];
    const Body& body = model.bodies[b];

    const Vector3d z_W = tree.sign[k] * kin.z_W[jb];  // axis of the relative rotation of b w.r.t. p
    const double qd = q_dot[jb - 1];
    const double qdd = q_ddot[jb - 1];
    const Vector3d& p_WO = kin.X_WB[jb].p;           // pivot: origin of the joint's child, on the axis
    const Vector3d& p_WOp = pk == 0 ? p_WBase : kin.X_WB[tree.joint_body[pk]].p;

    const Vector3d& w_p = data.w_W[p];
    const Vector3d& alpha_p = data.alpha_W[p];
    const Vector3d zqd = z_W * qd;
    const Vector3d w = w_p + zqd;                                     // (2-19)
    const Vector3d alpha = alpha_p + z_W * qdd + w_p.cross(zqd);      // (2-21)
    const Vector3d r = p_WO - p_WOp;                                  // r_i: parent pivot -> this pivot
    const Vector3d a_O = data.a_WO[pk] + alpha_p.cross(r) + w_p.cross(w_p.cross(r));        // (2-22)
    const Vector3d r_c = kin.p_WBcom[b] - p_WO;                                                // r_c,i
    const Vector3d a_c = a_O + alpha.cross(r_c) + w.cross(w.cross(r_c));                      // (2-26)

    data.w_W[b] = w;
    data.alpha_W[b] = alpha;
    data.a_WBcom[b] = a_c;
    data.a_WO[k] = a_O;

    // Newton and Euler for the body alone; the inertia is rotated with the body (I = R I_B R^T).
    const Eigen::Matrix3d& R = kin.X_WB[b].R;
    const Vector3d w_B = R.transpose() * w;
    const Vector3d alpha_B = R.transpose() * alpha;
    const Vector3d Iw_B = body.I_Com_B * w_B;
    const Vector3d f = body.mass_kg * (a_c - g);                                  // m a_c - m g
    data.f_W[k] = f;
    data.n_WO[k] = R * (body.I_Com_B * alpha_B + w_B.cross(Iw_B)) + r_c.cross(f);  // I alpha + w x I w
  }

  // Backward iteration (2-27), (2-28): add each body's joint wrench to its parent's.
  for (int k = n - 1; k >= 1; --k) {
    const int pk = tree.parent_slot[k];
    const int jb = tree.joint_body[k];
    const Eigen::Vector3d& p_WO = kin.X_WB[jb].p;
    const Eigen::Vector3d& p_WOp = pk == 0 ? p_WBase : kin.X_WB[tree.joint_body[pk]].p;
    // Motor torque on the joint's child about +axis: for a reversed joint the slot's body is the
    // joint's parent, which receives -tau.
    data.tau[jb - 1] = tree.sign[k] * kin.z_W[jb].dot(data.n_WO[k]);
    data.f_W[pk] += data.f_W[k];
    data.n_WO[pk] += data.n_WO[k] + (p_WO - p_WOp).cross(data.f_W[k]);
  }
  data.ground.f_W = data.f_W[0];
  data.ground.n_W = data.n_WO[0];
  data.ground.p_W = p_WBase;
}

void newtonEulerFixedFoot(const Model& model, const KinematicsData& kin, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                          const Eigen::Ref<const Eigen::VectorXd>& q_ddot, Side stance, NewtonEulerData& data) {
  if (!model.hasLegs())
    throw std::invalid_argument("newtonEulerFixedFoot: model '" + model.name +
                                "' has no legs (no l_sole / r_sole); use newtonEulerFixedRoot");
  const Leg& leg = model.legs[index(stance)];
  const Frame& sole = model.frames[leg.sole_frame];
  const Eigen::Vector3d p_WS = kin.X_WB[sole.body] * sole.X_BF.p;
  newtonEuler(model, data.trees[index(stance)], kin, q_dot, q_ddot, p_WS, data);
}

void newtonEulerFixedRoot(const Model& model, const KinematicsData& kin, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                          const Eigen::Ref<const Eigen::VectorXd>& q_ddot, NewtonEulerData& data) {
  newtonEuler(model, data.root_tree, kin, q_dot, q_ddot, kin.X_WB[0].p, data);
}

}  // namespace walk
