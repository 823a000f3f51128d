#pragma once
// First-order low-pass filter of a fixed-size signal, sampled every dt:
//     y_k = y_{k-1} + a (x_k - y_{k-1}),   a = dt / (tau + dt),   tau = 1 / (2 pi f_c)
// (backward-Euler discretisation of tau y' + y = x). The first sample initialises y. A cutoff of 0
// (or one at or above the Nyquist frequency 1 / (2 dt)) passes the signal through. For white noise
// of standard deviation s the output's is s sqrt(a / (2 - a)).
// (The dissertation's robot used a Kalman filter on its F/T data (7.3.3); for a random-walk model
// the steady-state Kalman filter is this same first-order form.)
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace walk::sim {

template <int N>
class LowPassFilter {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  LowPassFilter() = default;
  LowPassFilter(double cutoff_hz, double dt_s) { configure(cutoff_hz, dt_s); }

  void configure(double cutoff_hz, double dt_s) {
    if (!(dt_s > 0.0) || !(cutoff_hz >= 0.0) || !std::isfinite(cutoff_hz))
      throw std::invalid_argument("LowPassFilter: cutoff_hz = " + std::to_string(cutoff_hz) + ", dt_s = " +
                                  std::to_string(dt_s) + ": need cutoff >= 0 and dt > 0");
    if (cutoff_hz == 0.0 || cutoff_hz >= 0.5 / dt_s) {
      a_ = 1.0;
    } else {
      const double tau = 1.0 / (2.0 * M_PI * cutoff_hz);
      a_ = dt_s / (tau + dt_s);
    }
    reset();
  }
  void reset() { initialised_ = false; }
  const Vector& update(const Vector& x) {
    if (!initialised_) {
      y_ = x;
      initialised_ = true;
    } else {
      y_ += a_ * (x - y_);
    }
    return y_;
  }
  const Vector& value() const { return y_; }
  double gain() const { return a_; }

 private:
  double a_ = 1.0;
  bool initialised_ = false;
  Vector y_ = Vector::Zero();
};

}  // namespace walk::sim
