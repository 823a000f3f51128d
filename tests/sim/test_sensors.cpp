// Simulated sensors: the ankle F/T sensors (noise, filter, COP, ZMP), the low-pass filter.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "sim_test_helpers.hpp"

namespace walk::sim {
namespace {

TEST(LowPassFilter, FirstOrderStepResponseAndPassThrough) {
  LowPassFilter<1> f(10.0, 0.001);
  const double tau = 1.0 / (2.0 * M_PI * 10.0);
  EXPECT_NEAR(f.gain(), 0.001 / (tau + 0.001), 1e-15);
  Eigen::Matrix<double, 1, 1> x;
  x << 0.0;
  f.update(x);
  x << 1.0;
  double y = 0.0;
  for (int k = 1; k <= 50; ++k) {
    y = f.update(x)[0];
    EXPECT_NEAR(y, 1.0 - std::pow(1.0 - f.gain(), k), 1e-12);
  }
  LowPassFilter<1> off(0.0, 0.001);
  EXPECT_EQ(off.gain(), 1.0);
  EXPECT_THROW(LowPassFilter<1>(-1.0, 0.001), std::invalid_argument);
}

TEST(MeasuredZmp, CopOfASyntheticWrenchAndTheWeightedZmp) {
  // Sensor frame 0.03 m above the sole, turned by 0.3 rad about z; a 40 N push at a sole point.
  Pose X_WS;
  X_WS.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WS.p = Eigen::Vector3d(1.0, 2.0, 0.1);
  Pose X_SA;
  X_SA.p = Eigen::Vector3d(0.01, 0.0, 0.03);
  const Pose X_WA = X_WS * X_SA;
  const Eigen::Vector3d p_W = X_WS * Eigen::Vector3d(0.02, -0.01, 0.0);
  const Eigen::Vector3d f_W(3.0, -2.0, 40.0);
  const Eigen::Vector3d f_A = X_WA.R.transpose() * f_W;
  const Eigen::Vector3d tau_A = X_WA.R.transpose() * (p_W - X_WA.p).cross(f_W);
  const FootCop cop = footCop(X_WA, X_WS, f_A, tau_A);
  EXPECT_LT((cop.cop_W - p_W).norm(), 1e-12);
  EXPECT_NEAR(cop.normal_force_N, 40.0, 1e-12);

  FootCop two[2] = {{Eigen::Vector3d(0, 0.1, 0), 30.0}, {Eigen::Vector3d(0, -0.1, 0), 10.0}};
  const bool both[2] = {true, true}, left[2] = {true, false}, none[2] = {false, false};
  EXPECT_LT((measuredZmp(two, both).p_W - Eigen::Vector3d(0, 0.05, 0)).norm(), 1e-15);
  EXPECT_LT((measuredZmp(two, left).p_W - Eigen::Vector3d(0, 0.1, 0)).norm(), 1e-15);
  EXPECT_FALSE(measuredZmp(two, none).valid);
}

// Standard deviation of each of the 6 F/T channels' deviation from its mean over `n` samples.
struct ChannelStats {
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sum_sq = Eigen::Matrix<double, 6, 1>::Zero();
  int n = 0;
  void add(const Eigen::Matrix<double, 6, 1>& x) {
    sum += x;
    sum_sq += x.cwiseProduct(x);
    ++n;
  }
  Eigen::Matrix<double, 6, 1> std() const {
    const Eigen::Matrix<double, 6, 1> mean = sum / n;
    return (sum_sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt();
  }
};

TEST(ForceTorqueSensor, NoiseHasTheConfiguredStdAndTheFilterReducesIt) {
  const Model& model = test::robot("small");
  SensorParams raw;
  raw.force_noise_N = 0.5;
  raw.torque_noise_Nm = 0.02;
  SensorParams filtered = raw;
  filtered.ft_cutoff_hz = 20.0;
  for (const SensorParams& p : {raw, filtered}) {
    test::StandingRig rig(model, terrain::Terrain(), WorldParams(), p);
    rig.run(0.5);  // settle
    ChannelStats noise;
    for (int k = 0; k < 2000; ++k) {
      rig.motors.applyTorques();
      rig.world.step();
      rig.sensors->sample();
      const Wrench truth = rig.sensors->trueFootWrench(Side::Left);
      const Wrench& read = rig.sensors->readings().ft_A[0];
      Eigen::Matrix<double, 6, 1> e;
      e << read.force - truth.force, read.torque - truth.torque;
      noise.add(e);
    }
    const Eigen::Matrix<double, 6, 1> s = noise.std();
    // White noise through y += a (x - y) keeps sqrt(a / (2 - a)) of its standard deviation.
    const double a = LowPassFilter<1>(p.ft_cutoff_hz, rig.world.dt()).gain();
    const double keep = std::sqrt(a / (2.0 - a));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[i], keep * 0.5, 0.12 * keep * 0.5) << "force channel " << i << " cutoff " << p.ft_cutoff_hz;
    for (int i = 3; i < 6; ++i) EXPECT_NEAR(s[i], keep * 0.02, 0.12 * keep * 0.02) << "torque channel " << i;
    if (p.ft_cutoff_hz > 0.0) {
      EXPECT_LT(keep, 0.3);
    }
  }
}

TEST(Imu, AtRestReadsGravityWithTheConfiguredNoise) {
  SensorParams p;
  p.gyro_noise_rad_s = 0.01;
  p.accel_noise_m_s2 = 0.1;
  test::StandingRig rig(test::robot("small"), terrain::Terrain(), WorldParams(), p);
  rig.run(0.5);
  ChannelStats stats;
  for (int k = 0; k < 2000; ++k) {
    rig.motors.applyTorques();
    rig.world.step();
    rig.sensors->sample();
    const SensorReadings& r = rig.sensors->readings();
    Eigen::Matrix<double, 6, 1> x;
    x << r.omega_Imu, r.R_WImu * r.specific_force_Imu;
    stats.add(x);
  }
  const Eigen::Matrix<double, 6, 1> mean = stats.sum / stats.n, s = stats.std();
  EXPECT_NEAR(mean[5], 9.81, 0.01);  // specific force at rest: +g upward
  EXPECT_LT(mean.segment<2>(3).norm(), 0.01);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[i], 0.01, 0.0012) << "gyro " << i;
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(s[i], 0.1, 0.012) << "accelerometer " << i;
}


TEST(SensorBias, OffsetsEveryChannelByItsBiasAndNothingElse) {
  // Two identical standing robots in two worlds, one with biased sensors: the readings differ by
  // exactly the bias (the physics is the same: the sensors do not act on the robot).
  SensorParams biased;
  biased.force_bias_N = {Eigen::Vector3d(0.5, -0.2, 1.0), Eigen::Vector3d(-0.3, 0.4, -0.8)};
  biased.torque_bias_Nm = {Eigen::Vector3d(0.01, -0.02, 0.005), Eigen::Vector3d(-0.01, 0.0, 0.02)};
  biased.gyro_bias_rad_s = Eigen::Vector3d(0.003, -0.002, 0.001);
  biased.accel_bias_m_s2 = Eigen::Vector3d(0.05, 0.02, -0.04);
  biased.imu_tilt_bias_rad = Eigen::Vector3d(0.01, -0.005, 0.0);
  const Model& model = test::robot("small");
  test::StandingRig plain(model), bias(model, terrain::Terrain(), WorldParams(), biased);
  plain.run(0.3);
  bias.run(0.3);
  const SensorReadings& a = plain.sensors->readings();
  const SensorReadings& b = bias.sensors->readings();
  for (int s = 0; s < 2; ++s) {
    EXPECT_LT((b.ft_A[s].force - a.ft_A[s].force - biased.force_bias_N[s]).norm(), 1e-9) << "foot " << s;
    EXPECT_LT((b.ft_A[s].torque - a.ft_A[s].torque - biased.torque_bias_Nm[s]).norm(), 1e-9) << "foot " << s;
  }
  EXPECT_LT((b.omega_Imu - a.omega_Imu - biased.gyro_bias_rad_s).norm(), 1e-12);
  EXPECT_LT((b.specific_force_Imu - a.specific_force_Imu - biased.accel_bias_m_s2).norm(), 1e-9);
  const Eigen::AngleAxisd tilt(a.R_WImu.transpose() * b.R_WImu);
  EXPECT_NEAR(tilt.angle(), biased.imu_tilt_bias_rad.norm(), 1e-9);
  EXPECT_LT((tilt.angle() * tilt.axis() - biased.imu_tilt_bias_rad).norm(), 1e-9);
  EXPECT_LT((plain.world.pelvisPose().p - bias.world.pelvisPose().p).norm(), 1e-15);

  SensorParams bad;
  bad.gyro_bias_rad_s.x() = std::nan("");
  EXPECT_THROW(Sensors(plain.world, bad), std::invalid_argument);
}

}  // namespace
}  // namespace walk::sim
