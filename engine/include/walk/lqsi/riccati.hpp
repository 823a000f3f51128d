// Discrete algebraic Riccati equation (DARE) for a single-input system with a state-input cross
// term, fixed size, no heap allocation (usable inside a re-plan):
//
//     P = Q + A^T P A - (A^T P B + N)(R + B^T P B)^-1 (B^T P A + N^T)
//
// It is the stationary form of the LQSI recursion (4-38) and of the preview controller's
// Riccati equation (4-20). Solved by the structure-preserving doubling algorithm (SDA) on the
// cross-term-free equivalent (A - B N^T/R, Q - N N^T/R), which converges quadratically.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace walk::lqsi {

template <int n>
struct DareSolution {
  Eigen::Matrix<double, n, n> P;
  int iterations = 0;
};

template <int n>
DareSolution<n> solveDare(const Eigen::Matrix<double, n, n>& A, const Eigen::Matrix<double, n, 1>& B,
                          const Eigen::Matrix<double, n, n>& Q, const Eigen::Matrix<double, n, 1>& N,
                          double R, int max_iterations = 64, double relative_tolerance = 1e-14) {
  using Mat = Eigen::Matrix<double, n, n>;
  if (!(R > 0.0)) {
    throw std::invalid_argument("solveDare: input weight R must be positive");
  }
  Mat Ak = A - B * N.transpose() / R;
  Mat Gk = B * B.transpose() / R;
  Mat Hk = Q - N * N.transpose() / R;
  Hk = 0.5 * (Hk + Hk.transpose());
  const Mat I = Mat::Identity();
  DareSolution<n> out;
  for (int it = 1; it <= max_iterations; ++it) {
    const Eigen::PartialPivLU<Mat> lu(I + Gk * Hk);
    const Mat W_A = lu.solve(Ak);    // (I + G H)^-1 A
    const Mat W_G = lu.solve(Gk);    // (I + G H)^-1 G
    const Mat H_next = Hk + Ak.transpose() * Hk * W_A;
    Gk = Gk + Ak * W_G * Ak.transpose();
    Gk = 0.5 * (Gk + Gk.transpose());
    Ak = Ak * W_A;
    const double change = (H_next - Hk).norm();
    Hk = 0.5 * (H_next + H_next.transpose());
    if (!Hk.allFinite()) break;
    if (change <= relative_tolerance * Hk.norm()) {
      out.P = Hk;
      out.iterations = it;
      return out;
    }
  }
  throw std::runtime_error("solveDare: doubling did not converge (system not stabilisable?)");
}

}  // namespace walk::lqsi
