#pragma once
// The robot's simulated sensors (they fill hw::SensorReadings), sampled after every physics step (sample()) and read by the
// controller once per control cycle (readings()):
//
//  - a 6-axis force/torque sensor in each ankle (section 7.3.3). Sensor frame A = the foot body's
//    frame (the ankle-roll joint frame: origin on the crossing ankle pitch / roll axes, axes of the
//    foot). It measures the wrench of the ground on the foot (the sum of the contact forces on the
//    foot link), moment about A, in A axes; the foot's own weight is not part of it (an ideal
//    sensor between foot and sole). Gaussian noise (std force_noise_N, torque_noise_Nm, seeded
//    std::mt19937) is added per sample, then a first-order low-pass filter (cutoff_hz) is applied.
//  - the COP of each foot, its contact state (normal force > contact_threshold_N), and the measured
//    ZMP of both feet (measured_zmp.hpp), from the filtered wrenches;
//  - an IMU at the model frame "imu" (the pelvis origin when the model has none): orientation
//    R_WI, angular velocity in I axes, and the specific force (proper acceleration)
//    f_I = R_WI^T (a_W - g_W) with a_W from finite differences of the IMU point's velocity; at rest
//    it reads +g upward. Optional Gaussian noise on the rates and the specific force.
// Sensor bias (campaigns, issue 21): fixed offsets added to the raw readings before the filter:
// per foot to the F/T wrench (force_bias_N, torque_bias_Nm, sensor axes), to the gyro rates and
// the specific force, and an orientation offset of the IMU (imu_tilt_bias_rad, a rotation vector
// in I axes: R_WI measured = R_WI exp([b]x), the mounting / attitude-estimate error). All zero by
// default (the readings are then exactly the unbiased ones).
// No allocation after construction.
#include <array>
#include <random>

#include "walk/sim/low_pass_filter.hpp"
#include "walk/hw/sensor_readings.hpp"
#include "walk/sim/measured_zmp.hpp"
#include "walk/sim/world.hpp"

namespace walk::sim {

struct SensorParams {
  double force_noise_N = 0.0;
  double torque_noise_Nm = 0.0;
  double ft_cutoff_hz = 0.0;           // 0 = no filter
  double contact_threshold_N = -1.0;   // < 0: 5 % of the robot's weight
  double gyro_noise_rad_s = 0.0;
  double accel_noise_m_s2 = 0.0;
  unsigned seed = 7;
  std::array<Eigen::Vector3d, 2> force_bias_N{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};    // left, right
  std::array<Eigen::Vector3d, 2> torque_bias_Nm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // left, right
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_tilt_bias_rad = Eigen::Vector3d::Zero();
};

// The readings are the hardware's type (hw::SensorReadings, walk/hw/sensor_readings.hpp).
using hw::SensorReadings;
using hw::Wrench;

class Sensors {
 public:
  // Throws std::invalid_argument for negative noise or cutoff.
  Sensors(const World& world, const SensorParams& params = {});
  // After every physics step (filters run at the physics rate).
  void sample();
  const SensorReadings& readings() const { return out_; }
  // The true (noise-free, unfiltered) ground wrench on a foot, sensor axes, from the last step.
  Wrench trueFootWrench(Side side) const;
  double contactThreshold_N() const { return contact_threshold_N_; }

 private:
  const World& world_;
  SensorParams params_;
  double contact_threshold_N_;
  int imu_frame_ = -1;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<LowPassFilter<6>, 2> ft_filter_;
  Eigen::Vector3d v_prev_W_ = Eigen::Vector3d::Zero();
  bool have_prev_ = false;
  bool ft_bias_ = false, imu_rate_bias_ = false, imu_tilt_bias_ = false;
  Eigen::Matrix3d R_tilt_ = Eigen::Matrix3d::Identity();
  SensorReadings out_;
};

}  // namespace walk::sim
