#pragma once
// Walking stabiliser on top of the pattern, after Kajita et al. 2010 ("Biped walking
// stabilization based on linear inverted pendulum tracking"), for position-controlled joints:
//
//  - desired ZMP: p_d = p_model + clamp((1 + k_dcm / w) (xi_est - xi_model), +-max_zmp_offset),
//    xi = c + c_dot / w the divergent component (DCM) of the pendulum, w^2 = (g + c_z_ddot)/(c_z - p_z);
//  - distribution: in SSP the stance foot's desired COP is p_d clamped into the foot (minus a
//    margin); in DSP each foot's desired COP is its centre moved by (p_d - p_ref), and the left
//    foot's desired load share alpha_d is where p_d lies between the foot centres;
//  - foot damping control (ankle torque control): the foot's rotation about its sole axes is
//    driven by the moment error about the desired COP,
//        phi_y' = f_z e_x / (kp_pitch T_d) - phi_y / T_r,   phi_x' = -f_z e_y / (kp_roll T_d) - phi_x / T_r,
//    e = desired - measured COP in sole axes (a foot out of contact only returns to 0);
//  - foot force difference control (DSP load sharing, and landing control: a swing foot that
//    touches early carries force it should not and is raised):
//        dz' = (df_d - df_m) / (K T_f) - dz / T_rf,   df = f_L - f_R,  df_d = (2 alpha_d - 1)(f_L + f_R),
//    K the plant gain d(f_L - f_R)/dz: by default weight / (0.05 leg length); the walking controller
//    sets the legs' vertical servo stiffness (leg_stiffness.hpp) with setForceStiffness(), which
//    for the adult's stiff servos is ~10x more (with the default K that loop made the adult hop
//    between its feet while standing). The left sole is moved by -dz/2, the right by +dz/2.
// No allocation.
#include <array>

#include <Eigen/Core>

#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/hw/sensor_readings.hpp"

namespace walk::control {

struct StabiliserParams {
  double dcm_gain = 1.0;                 // k_dcm [1/s]
  double max_zmp_offset_m = 0.02;
  double support_margin_m = 0.005;
  double ankle_damping_time_s = 0.08;    // T_d
  double ankle_return_time_s = 0.5;      // T_r
  double max_ankle_correction_rad = 0.08;
  double force_difference_time_s = 0.1;  // T_f
  double force_return_time_s = 0.3;      // T_rf
  double max_foot_height_correction_m = 0.004;
  // First-order low-pass of the foot normal forces that the force difference control reads
  // [Hz]; <= 0: none. (The raw per-step contact forces of an unfiltered F/T sensor jitter.)
  double force_filter_cutoff_hz = 20.0;
  bool ankle_control = true;
  bool force_difference_control = true;
};

// The closed loop's stabiliser (ControllerOptions::stabiliser_params): T_f = 15 ms and the caps
// by robot (the fields below 0, resolved by resolvedStabiliserParams).
StabiliserParams closedLoopStabiliserParams();
// The fields below 0 replaced by the robot's: max_zmp_offset_m 25 % of the foot length,
// support_margin_m 10 % of its width, max_foot_height_correction_m 2 % of the leg length.
StabiliserParams resolvedStabiliserParams(StabiliserParams params, const gait::GaitLimits& limits);

class Stabiliser {
 public:
  // kp_ankle_pitch / kp_ankle_roll: the servo gains of the ankle joints [N m/rad] (per side equal).
  Stabiliser(const gait::GaitLimits& limits, const StabiliserParams& params, double period_s, double weight_N,
             double leg_length_m, double kp_ankle_pitch, double kp_ankle_roll);

  void reset();
  // The ankle servo stiffness the foot damping divides by [N m/rad]. Throws std::invalid_argument if <= 0.
  void setAnkleStiffness(double kp_ankle_pitch, double kp_ankle_roll);
  // Plant gain K of the force difference control [N/m]. Throws std::invalid_argument if <= 0.
  void setForceStiffness(double K_N_per_m);
  double forceStiffness() const { return K_force_; }
  // Desired ZMP from the pattern's ZMP and the DCM error (x, y; z copied from p_model).
  Eigen::Vector3d desiredZmp(const Eigen::Vector3d& p_WZmpModel, const Eigen::Vector2d& dcm_est,
                             const Eigen::Vector2d& dcm_model, double omega) const;
  // One cycle at gait sample s (the sample being commanded) with the measured foot wrenches.
  void update(const gait::GaitSample& s, const Eigen::Vector3d& p_WZmpDesired, const hw::SensorReadings& r);

  // Foot rotation about its sole (x, y) axes [rad], per side.
  const Eigen::Vector2d& ankleCorrection(Side side) const { return phi_[index(side)]; }
  // Sole height offset [m], per side.
  double footHeightCorrection(Side side) const { return side == Side::Left ? -0.5 * dz_ : 0.5 * dz_; }
  const StabiliserParams& params() const { return params_; }

 private:
  void ankleStep(int i, const Pose& X_WS, const Eigen::Vector3d& cop_desired_W, const hw::SensorReadings& r);
  Eigen::Vector3d clampIntoFoot(int i, const Pose& X_WS, const Eigen::Vector3d& p_W) const;

  gait::GaitLimits limits_;
  StabiliserParams params_;
  double T_, weight_N_, K_force_, kp_pitch_, kp_roll_;
  std::array<Eigen::Vector2d, 2> phi_{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double dz_ = 0.0;
  double force_alpha_ = 1.0;
  double f_filtered_[2] = {0.0, 0.0};
  bool have_forces_ = false;
};

}  // namespace walk::control
