# CAN configuration of the adult robot (50 joints, 68 kg, 1.45 m): six 1 Mbit/s buses at 200 Hz, as the
# dissertation's robot spreads its joints over several CAN-bus based RTNETs (one per leg, Fig. 6-4;
# section 7.2). One bus cannot carry them: 50 joints x (RPDO1 + TPDO1) x 200 Hz x 135 bit alone is
# 2.7 Mbit/s. Per joint at 200 Hz a bus carries 56250 bit/s (RPDO1 + TPDO1 135 bit each, heartbeat
# 65 bit / 0.05 s, TPDO2 95 bit x 10/s), plus SYNC 11000 bit/s and the SDO budget 27000 bit/s, so at
# most 13 joints fit under the 80 % limit: 14 (waist + both arms) would be 82.55 % and is refused.
# Loads (walk-can-emulator --bus-load --config clients/can_tools/config/adult.yaml):
#   left_leg, right_leg 6 joints: 375500 bit/s (37.5 %); torso_left_arm 8: 488000 (48.8 %);
#   right_arm 6: 375500 (37.5 %); left_hand, right_hand 12: 713000 (71.3 %).
# Motors: legs 48 V, gear 160 (stall torque at the joint eta N kt V / R = 896 N m, no-load speed
# V / (kt N) = 6 rad/s, the URDF's velocity limit); arms 48 V, gear 120; fingers as the small robot's
# 24 V motor. Gains from each joint's inertia (reflected rotor + the model's link subtree; docs/CAN.md
# "Tracking"): the drives keep them (command_gains: false), the controller's kp, kd are not sent.
robot: adult
control_period_s: 0.005
mode: csp
csp_interpolation: cubic       # Hermite through set-points and velocity offsets (0x60B1), docs/CAN.md
command_gains: false
ip_buffer_size: 4
heartbeat_period_s: 0.05
heartbeat_timeout_factor: 2.0
max_bus_load: 0.8
plant_solver_iterations: 30   # the emulated robot's Bullet solver iterations (stiff rotor-inertia rows; docs/CAN.md)
status_event_rate_hz: 10
sdo_budget_frames_per_s: 200
motors:
  leg: &leg_motor {gear_ratio: 160, efficiency: 0.7, kt_Nm_per_A: 0.05, resistance_ohm: 0.3, supply_V: 48.0,
                   rotor_inertia_kgm2: 1.2e-5, viscous_Nms_per_rad: 0.5, coulomb_Nm: 1.0,
                   encoder_counts_per_rev: 4096, current_limit_A: 60.0, over_current_time_s: 0.01}
  arm: &arm_motor {gear_ratio: 120, efficiency: 0.7, kt_Nm_per_A: 0.04, resistance_ohm: 0.6, supply_V: 48.0,
                   rotor_inertia_kgm2: 4.0e-6, viscous_Nms_per_rad: 0.2, coulomb_Nm: 0.3,
                   encoder_counts_per_rev: 4096, current_limit_A: 25.0, over_current_time_s: 0.01}
  finger: &finger_motor {gear_ratio: 200, efficiency: 0.7, kt_Nm_per_A: 0.008, resistance_ohm: 3.0, supply_V: 24.0,
                         rotor_inertia_kgm2: 5.0e-7, viscous_Nms_per_rad: 0.02, coulomb_Nm: 0.03,
                         encoder_counts_per_rev: 2048, current_limit_A: 10.0, over_current_time_s: 0.01}
gains:
  # Leg drives without the integral term: the stabiliser's foot damping and force difference
  # control need legs that yield as springs of the drives' kp (small.yaml; docs/CAN.md).
  leg: &leg_gains {bandwidth_hz: 25.0, damping_ratio: 1.0, integral_ratio: 0.0}
  arm: &arm_gains {bandwidth_hz: 25.0, damping_ratio: 1.0, integral_ratio: 0.25}
  finger: &finger_gains {bandwidth_hz: 25.0, damping_ratio: 1.0, integral_ratio: 0.25}
defaults:
  motor: *arm_motor
  gains: *arm_gains
  following_error_rad: 0.2
  following_error_time_s: 0.02
buses:
  - name: left_leg
    interface: can0
    bitrate_bps: 1000000
    joints:
      - {joint: l_hip_yaw, node: 1, motor: *leg_motor, gains: *leg_gains}
      - {joint: l_hip_roll, node: 2, motor: *leg_motor, gains: *leg_gains}
      - {joint: l_hip_pitch, node: 3, motor: *leg_motor, gains: *leg_gains}
      - {joint: l_knee_pitch, node: 4, motor: *leg_motor, gains: *leg_gains}
      - {joint: l_ankle_pitch, node: 5, motor: *leg_motor, gains: *leg_gains}
      - {joint: l_ankle_roll, node: 6, motor: *leg_motor, gains: *leg_gains}
  - name: right_leg
    interface: can1
    bitrate_bps: 1000000
    joints:
      - {joint: r_hip_yaw, node: 1, motor: *leg_motor, gains: *leg_gains}
      - {joint: r_hip_roll, node: 2, motor: *leg_motor, gains: *leg_gains}
      - {joint: r_hip_pitch, node: 3, motor: *leg_motor, gains: *leg_gains}
      - {joint: r_knee_pitch, node: 4, motor: *leg_motor, gains: *leg_gains}
      - {joint: r_ankle_pitch, node: 5, motor: *leg_motor, gains: *leg_gains}
      - {joint: r_ankle_roll, node: 6, motor: *leg_motor, gains: *leg_gains}
  - name: torso_left_arm
    interface: can2
    bitrate_bps: 1000000
    joints:
      - {joint: waist_yaw, node: 1, motor: *leg_motor, gains: *leg_gains}
      - {joint: waist_pitch, node: 2, motor: *leg_motor, gains: *leg_gains}
      - {joint: l_shoulder_pitch, node: 3}
      - {joint: l_shoulder_roll, node: 4}
      - {joint: l_shoulder_yaw, node: 5}
      - {joint: l_elbow_pitch, node: 6}
      - {joint: l_wrist_yaw, node: 7}
      - {joint: l_wrist_pitch, node: 8}
  - name: right_arm
    interface: can3
    bitrate_bps: 1000000
    joints:
      - {joint: r_shoulder_pitch, node: 1, motor: *arm_motor, gains: *arm_gains}
      - {joint: r_shoulder_roll, node: 2, motor: *arm_motor, gains: *arm_gains}
      - {joint: r_shoulder_yaw, node: 3, motor: *arm_motor, gains: *arm_gains}
      - {joint: r_elbow_pitch, node: 4, motor: *arm_motor, gains: *arm_gains}
      - {joint: r_wrist_yaw, node: 5, motor: *arm_motor, gains: *arm_gains}
      - {joint: r_wrist_pitch, node: 6, motor: *arm_motor, gains: *arm_gains}
  - name: left_hand
    interface: can4
    bitrate_bps: 1000000
    joints:
      - {joint: l_thumb_rotate, node: 1, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_thumb_proximal, node: 2, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_thumb_distal, node: 3, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_index_abduct, node: 4, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_index_proximal, node: 5, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_index_distal, node: 6, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_middle_proximal, node: 7, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_middle_distal, node: 8, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_ring_proximal, node: 9, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_ring_distal, node: 10, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_little_proximal, node: 11, motor: *finger_motor, gains: *finger_gains}
      - {joint: l_little_distal, node: 12, motor: *finger_motor, gains: *finger_gains}
  - name: right_hand
    interface: can5
    bitrate_bps: 1000000
    joints:
      - {joint: r_thumb_rotate, node: 1, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_thumb_proximal, node: 2, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_thumb_distal, node: 3, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_index_abduct, node: 4, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_index_proximal, node: 5, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_index_distal, node: 6, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_middle_proximal, node: 7, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_middle_distal, node: 8, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_ring_proximal, node: 9, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_ring_distal, node: 10, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_little_proximal, node: 11, motor: *finger_motor, gains: *finger_gains}
      - {joint: r_little_distal, node: 12, motor: *finger_motor, gains: *finger_gains}
