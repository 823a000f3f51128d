#include "walk/sim/multibody_builder.hpp"

#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace walk::sim {

btVector3 toBullet(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d fromBullet(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btMatrix3x3 toBulletMatrix(const Eigen::Matrix3d& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}
Eigen::Matrix3d fromBulletMatrix(const btMatrix3x3& R) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = R[i][j];
  return out;
}

namespace {

btQuaternion quaternionOf(const Eigen::Matrix3d& R) {
  btQuaternion q;
  toBulletMatrix(R).getRotation(q);
  return q;
}

// Principal frame of a body's inertia: I_Com_B = R_BL diag(moments) R_BL^T, det R_BL = +1.
void principalFrame(const Body& body, Eigen::Matrix3d& R_BL, Eigen::Vector3d& moments) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(body.I_Com_B);
  if (eig.info() != Eigen::Success)
    throw std::invalid_argument("buildMultiBody: link '" + body.name + "': inertia has no eigen-decomposition");
  R_BL = eig.eigenvectors();
  moments = eig.eigenvalues();
  if (R_BL.determinant() < 0.0) R_BL.col(2) = -R_BL.col(2);
}

}  // namespace

MultiBodyModel buildMultiBody(const Model& model, const ReRootedTree& tree, bool fixed_base) {
  const int n = static_cast<int>(model.bodies.size());
  if (tree.size() != n)
    throw std::invalid_argument("buildMultiBody: traversal has " + std::to_string(tree.size()) + " slots, model '" +
                                model.name + "' has " + std::to_string(n) + " bodies");
  MultiBodyModel mb;
  mb.tree = tree;
  mb.fixed_base = fixed_base;
  mb.link_of_body.assign(n, -1);
  mb.q_index_of_link.assign(n - 1, -1);
  mb.X_BL.resize(n);
  std::vector<Eigen::Vector3d> moments(n);
  for (int b = 0; b < n; ++b) {
    principalFrame(model.bodies[b], mb.X_BL[b].R, moments[b]);
    mb.X_BL[b].p = model.bodies[b].p_BCom;
  }
  for (int k = 1; k < n; ++k) mb.link_of_body[tree.body[k]] = k - 1;

  const int base = tree.body[0];
  mb.multibody = std::make_unique<btMultiBody>(n - 1, model.bodies[base].mass_kg, toBullet(moments[base]), fixed_base,
                                               /*canSleep=*/false);
  btMultiBody& m = *mb.multibody;

  mb.link_names.reserve(n);
  mb.joint_names.reserve(n);
  for (int k = 0; k < n; ++k) {
    mb.link_names.push_back(model.bodies[tree.body[k]].name);
    mb.joint_names.push_back(k == 0 ? std::string() : model.bodies[tree.joint_body[k]].joint_name);
  }
  m.setBaseName(mb.link_names[0].c_str());

  for (int k = 1; k < n; ++k) {
    const int b = tree.body[k];           // this link's body
    const int p = tree.body[tree.parent_slot[k]];  // Bullet parent's body
    const int jb = tree.joint_body[k];
    const Body& joint = model.bodies[jb];
    const Pose& X_BLb = mb.X_BL[b];
    const Pose& X_PLp = mb.X_BL[p];
    Eigen::Matrix3d R_LN0;                // rotParentToThis at q = 0: parent-link vectors -> this-link vectors
    Eigen::Vector3d u_L;                  // joint axis in this link frame
    Eigen::Vector3d e_N;                  // parent COM -> pivot, parent link frame
    Eigen::Vector3d d_L;                  // pivot -> this COM, this link frame
    if (!tree.reversed(k)) {
      // X_PB(q) = X_PJ Rot(a, q); pivot = origin of b.
      R_LN0 = X_BLb.R.transpose() * joint.X_PJ.R.transpose() * X_PLp.R;
      u_L = X_BLb.R.transpose() * joint.axis_B;
      e_N = X_PLp.R.transpose() * (joint.X_PJ.p - X_PLp.p);
      d_L = X_BLb.R.transpose() * X_BLb.p;
    } else {
      // b is the model parent of p = jb: X_pb(q) = Rot(a, -q) X_PJ^-1; pivot = origin of p.
      // R_NL(q) = R_LN0^T Rot(u, q) with u = -R_BL^T R_PJ a, so the Bullet coordinate is q itself.
      R_LN0 = X_BLb.R.transpose() * joint.X_PJ.R * X_PLp.R;
      u_L = -(X_BLb.R.transpose() * (joint.X_PJ.R * joint.axis_B));
      e_N = -(X_PLp.R.transpose() * X_PLp.p);
      d_L = X_BLb.R.transpose() * (X_BLb.p - joint.X_PJ.p);
    }
    const int link = k - 1;
    m.setupRevolute(link, model.bodies[b].mass_kg, toBullet(moments[b]), tree.parent_slot[k] - 1,
                    quaternionOf(R_LN0), toBullet(u_L), toBullet(e_N), toBullet(d_L),
                    /*disableParentCollision=*/true);
    btMultibodyLink& l = m.getLink(link);
    l.m_linkName = mb.link_names[k].c_str();
    l.m_jointName = mb.joint_names[k].c_str();
    l.m_jointLowerLimit = joint.limits.q_min_rad;  // the Bullet coordinate is q, also when reversed
    l.m_jointUpperLimit = joint.limits.q_max_rad;
    l.m_jointMaxForce = joint.limits.effort_max_Nm;
    l.m_jointMaxVelocity = joint.limits.velocity_max_rad_s;
    mb.q_index_of_link[link] = jb - 1;
  }
  m.finalizeMultiDof();
  m.setLinearDamping(0.0);
  m.setAngularDamping(0.0);
  m.setUseGyroTerm(true);
  m.setCanSleep(false);
  m.setMaxCoordinateVelocity(1e6);
  m.setMaxAppliedImpulse(1e12);
  m.setHasSelfCollision(false);
  return mb;
}

MultiBodyModel buildFloatingBaseMultiBody(const Model& model) { return buildMultiBody(model, reRootTree(model, 0), false); }

MultiBodyModel buildFixedRootMultiBody(const Model& model) { return buildMultiBody(model, reRootTree(model, 0), true); }

MultiBodyModel buildFixedFootMultiBody(const Model& model, Side stance) {
  if (!model.hasLegs())
    throw std::invalid_argument("buildFixedFootMultiBody: model '" + model.name + "' has no legs (no l_sole / r_sole)");
  return buildMultiBody(model, reRootTree(model, model.legs[index(stance)].foot_body), true);
}

void setJointState(MultiBodyModel& mb, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& q_dot) {
  const int n_links = mb.numLinks();
  if (q.size() != n_links || q_dot.size() != n_links)
    throw std::invalid_argument("setJointState: q has " + std::to_string(q.size()) + " and q_dot " +
                                std::to_string(q_dot.size()) + " entries, the multibody has " +
                                std::to_string(n_links) + " joints");
  for (int link = 0; link < n_links; ++link) {
    const int j = mb.q_index_of_link[link];
    mb.multibody->setJointPos(link, q[j]);
    mb.multibody->setJointVel(link, q_dot[j]);
  }
}

void setBasePose(MultiBodyModel& mb, const Pose& X_WBase) {
  const Pose X_WL = X_WBase * mb.X_BL[mb.tree.body[0]];
  mb.multibody->setBaseWorldTransform(btTransform(toBulletMatrix(X_WL.R), toBullet(X_WL.p)));
}

Pose bodyPose(const MultiBodyModel& mb, int body) {
  const int link = mb.link_of_body.at(body);
  Pose X_WL;
  if (link < 0) {
    const btTransform T = mb.multibody->getBaseWorldTransform();
    X_WL.R = fromBulletMatrix(T.getBasis());
    X_WL.p = fromBullet(T.getOrigin());
  } else {
    X_WL.R = fromBulletMatrix(mb.multibody->localFrameToWorld(link, btMatrix3x3::getIdentity()));
    X_WL.p = fromBullet(mb.multibody->localPosToWorld(link, btVector3(0, 0, 0)));
  }
  return X_WL * mb.X_BL[body].inverse();
}

}  // namespace walk::sim
