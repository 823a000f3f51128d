#include "walk/sim/multibody_response.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <BulletDynamics/Featherstone/btMultiBody.h>

namespace walk::sim {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d toEigen(const btMatrix3x3& R) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = R[i][j];
  return out;
}

Eigen::Matrix3d skew(const btVector3& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Spatial inertia about the COM in the principal frame, acting on [omega; v].
Mat6 bodyInertia(double mass, const btVector3& inertia) {
  Mat6 I = Mat6::Zero();
  I.diagonal() << inertia.x(), inertia.y(), inertia.z(), mass, mass, mass;
  return I;
}

Vec6 motionAxis(const btMultibodyLink& link, int dof) {
  Vec6 s;
  const btVector3& top = link.getAxisTop(dof);
  const btVector3& bottom = link.getAxisBottom(dof);
  s << top.x(), top.y(), top.z(), bottom.x(), bottom.y(), bottom.z();
  return s;
}

}  // namespace

MultiBodyResponse::MultiBodyResponse(btMultiBody* body, MassMatrixMethod method)
    : body_(body), method_(method), n_(0), fixed_base_(false) {
  if (body == nullptr) throw std::invalid_argument("MultiBodyResponse: the multibody is null");
  n_ = 6 + body->getNumDofs();
  fixed_base_ = body->hasFixedBase();
  m_ = Eigen::MatrixXd::Zero(n_, n_);
  m_inv_ = Eigen::MatrixXd::Zero(n_, n_);
  l_ = Eigen::MatrixXd::Zero(n_, n_);
  // DOF tree: the base's 6 DOF a chain, a link's first DOF hangs from its parent link's last DOF
  // (the base's last for a root link), further DOF of a link from the previous one.
  first_ = fixed_base_ ? 6 : 0;
  parent_.assign(n_, -1);
  for (int k = 1; k < 6; ++k) parent_[k] = fixed_base_ ? -1 : k - 1;
  for (int link = 0; link < body->getNumLinks(); ++link) {
    const btMultibodyLink& l = body->getLink(link);
    const int p = body->getParent(link);
    int up = p < 0 ? (fixed_base_ ? -1 : 5) : 6 + body->getLink(p).m_dofOffset + body->getLink(p).m_dofCount - 1;
    for (int d = 0; d < l.m_dofCount; ++d) {
      parent_[6 + l.m_dofOffset + d] = up;
      up = 6 + l.m_dofOffset + d;
    }
  }
  ic_.assign(body->getNumLinks() + 1, Mat6::Zero());
  x_.assign(body->getNumLinks() + 1, Mat6::Zero());
  unit_ = Eigen::VectorXd::Zero(n_);
  out_ = Eigen::VectorXd::Zero(n_);
  scratch_r_.resize(2 * n_ + 64);
  scratch_v_.resize(8 * (body->getNumLinks() + 1) + 16);
}

void MultiBodyResponse::setMethod(MassMatrixMethod method) {
  method_ = method;
  valid_ = false;
}

void MultiBodyResponse::update() {
  if (valid_) return;
  if (method_ == MassMatrixMethod::CompositeRigidBody)
    compositeRigidBody();
  else
    bulletUnitImpulses();
  valid_ = true;
  ++updates_;
}

void MultiBodyResponse::compositeRigidBody() {
  const btMultiBody& mb = *body_;
  const int n_links = mb.getNumLinks();
  // Composite inertias, leaves to root: Ic_p += X_b^T Ic_b X_b (RBDA 6.2). Body b = link + 1 has
  // its frame at its COM; X_b maps parent motion [w; v] to b: w_b = R w_p, v_b = R v_p - r x w_b
  // with R = m_cachedRotParentToThis and r = m_cachedRVector (parent COM -> COM, in b).
  ic_[0] = bodyInertia(mb.getBaseMass(), mb.getBaseInertia());
  for (int link = 0; link < n_links; ++link) {
    const btMultibodyLink& l = mb.getLink(link);
    ic_[link + 1] = bodyInertia(l.m_mass, l.m_inertiaLocal);
    const Eigen::Matrix3d R = toEigen(btMatrix3x3(l.m_cachedRotParentToThis));
    Mat6& X = x_[link + 1];
    X.setZero();
    X.topLeftCorner<3, 3>() = R;
    X.bottomRightCorner<3, 3>() = R;
    X.bottomLeftCorner<3, 3>() = -skew(l.m_cachedRVector) * R;
  }
  for (int link = n_links - 1; link >= 0; --link) {
    const int b = link + 1, p = mb.getParent(link) + 1;
    ic_[p].noalias() += x_[b].transpose() * ic_[b] * x_[b];
  }
  // Joint rows: F = Ic_b S_b carried up the chain gives M_ij = S_j^T F for every ancestor j
  // (RBDA Table 6.2); at the base, F in base axes is rotated to world (u holds world velocities).
  const Eigen::Matrix3d R_BW = toEigen(btMatrix3x3(mb.getWorldToBaseRot()));
  m_.setZero();
  for (int link = 0; link < n_links; ++link) {
    const btMultibodyLink& l = mb.getLink(link);
    for (int d = 0; d < l.m_dofCount; ++d) {
      const int col = 6 + l.m_dofOffset + d;
      Vec6 F = ic_[link + 1] * motionAxis(l, d);
      for (int d2 = 0; d2 < l.m_dofCount; ++d2) m_(6 + l.m_dofOffset + d2, col) = motionAxis(l, d2).dot(F);
      int j = link;
      while (mb.getParent(j) >= 0) {
        F = x_[j + 1].transpose() * F;
        j = mb.getParent(j);
        const btMultibodyLink& lj = mb.getLink(j);
        for (int d2 = 0; d2 < lj.m_dofCount; ++d2) {
          const int row = 6 + lj.m_dofOffset + d2;
          m_(row, col) = motionAxis(lj, d2).dot(F);
          m_(col, row) = m_(row, col);
        }
      }
      F = x_[j + 1].transpose() * F;  // base axes
      m_.block<3, 1>(0, col) = R_BW.transpose() * F.head<3>();
      m_.block<3, 1>(3, col) = R_BW.transpose() * F.tail<3>();
      m_.block<1, 6>(col, 0) = m_.block<6, 1>(0, col).transpose();
    }
  }
  // Base block: T^T Ic_0 T with T = diag(R_BW, R_BW).
  Mat6 T = Mat6::Zero();
  T.topLeftCorner<3, 3>() = R_BW;
  T.bottomRightCorner<3, 3>() = R_BW;
  m_.topLeftCorner<6, 6>() = T.transpose() * ic_[0] * T;

  factoriseAndInvert();
}

void MultiBodyResponse::factoriseAndInvert() {
  // M = L^T L, L lower triangular with L_ki != 0 only for i an ancestor of k (RBDA Table 6.3,
  // LTL factorisation): from the leaves to the root, in place on the lower triangle of M.
  Eigen::MatrixXd& L = l_;
  L.setZero();
  for (int k = first_; k < n_; ++k)
    for (int i = k; i != -1; i = parent_[i]) L(k, i) = m_(k, i);
  for (int k = n_ - 1; k >= first_; --k) {
    if (!(L(k, k) > 0.0))
      throw std::runtime_error("MultiBodyResponse: the mass matrix is not positive definite (DOF " + std::to_string(k) +
                               ")");
    L(k, k) = std::sqrt(L(k, k));
    for (int i = parent_[k]; i != -1; i = parent_[i]) L(k, i) /= L(k, k);
    for (int i = parent_[k]; i != -1; i = parent_[i])
      for (int j = i; j != -1; j = parent_[j]) L(i, j) -= L(k, i) * L(k, j);
  }
  // X = L^-1 keeps the sparsity of L (X_kj != 0 only for j an ancestor of k or k itself). Row by
  // row, in place: X_kk = 1 / L_kk and, for every ancestor j of k,
  //   X_kj = -(sum over i on the path from k's parent up to j of L_ki X_ij) / L_kk,
  // which needs only rows above k, already replaced by X.
  for (int k = first_; k < n_; ++k) {
    const double inv_kk = 1.0 / L(k, k);
    for (int j = parent_[k]; j != -1; j = parent_[j]) {
      double sum = 0.0;
      for (int i = parent_[k]; i != -1 && i >= j; i = parent_[i]) sum += L(k, i) * L(i, j);  // L(i, j) is X_ij here
      m_inv_(k, j) = -sum * inv_kk;  // staged: row k of L must stay intact until the row is done
    }
    for (int j = parent_[k]; j != -1; j = parent_[j]) L(k, j) = m_inv_(k, j);
    L(k, k) = inv_kk;
  }
  // M^-1 = L^-1 L^-T (dense: the base couples every DOF).
  m_inv_.setZero();
  const int m = n_ - first_;
  auto X = L.bottomRightCorner(m, m);
  m_inv_.bottomRightCorner(m, m).noalias() = X.triangularView<Eigen::Lower>() * X.transpose();
}

void MultiBodyResponse::bulletUnitImpulses() {
  unit_.setZero();
  for (int k = 0; k < n_; ++k) {
    unit_[k] = 1.0;
    body_->calcAccelerationDeltasMultiDof(unit_.data(), m_inv_.col(k).data(), scratch_r_, scratch_v_);
    unit_[k] = 0.0;
  }
}

void MultiBodyResponse::apply(const double* force, double* response) const {
  Eigen::Map<Eigen::VectorXd> out(response, n_);
  out.setZero();
  for (int k = 0; k < n_; ++k)
    if (force[k] != 0.0) out.noalias() += force[k] * m_inv_.col(k);
}

void MultiBodyResponse::applyUnit(int k, double sign, double* response) const {
  Eigen::Map<Eigen::VectorXd>(response, n_) = sign * m_inv_.col(k);
}

}  // namespace walk::sim
