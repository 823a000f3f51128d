# CAN configuration of the small robot (24 joints): three 1 Mbit/s buses as the dissertation's
# robot (one CAN-bus based RTNET per leg, one for the upper body; Fig. 6-4). Format: docs/CAN.md.
robot: small
control_period_s: 0.005        # 200 Hz SYNC (section 7.2.3)
mode: csp
csp_interpolation: cubic       # Hermite through set-points and velocity offsets (0x60B1), docs/CAN.md
command_gains: false           # the drives keep the gains below; the controller's kp, kd are not sent
ip_buffer_size: 4              # 0x60C4: the FIFO of 4 future set-points (used with mode: ip)
heartbeat_period_s: 0.05
heartbeat_timeout_factor: 2.0
max_bus_load: 0.8
plant_solver_iterations: 15   # the emulated robot's Bullet solver iterations (stiff rotor-inertia rows; docs/CAN.md)
status_event_rate_hz: 10
sdo_budget_frames_per_s: 200
# Leg drives without the integral term (integral_ratio 0): the stabiliser's foot damping and force
# difference control move the ankle and sole targets to change the ground forces, which needs legs
# that yield as springs of the drives' kp (the controller is told it: WalkingController::
# setServoStiffness); an integral makes them rigid at low frequency and those loops oscillated
# (docs/CAN.md, "The same route with the simulated motors and the CAN motors").
gains:
  leg: &leg_gains {bandwidth_hz: 40.0, damping_ratio: 1.0, integral_ratio: 0.0}
defaults:
  # A small geared DC motor on 24 V: stall torque at the joint eta N kt V / R = 9.0 N m, no-load speed
  # V / (kt N) = 15 rad/s (the planned walk moves a knee at up to 6.2 rad/s; on 12 V, 7.5 rad/s no-load,
  # the back-EMF leaves too little voltage there and the knee lags by 6 degrees).
  motor: {gear_ratio: 200, efficiency: 0.7, kt_Nm_per_A: 0.008, resistance_ohm: 3.0, supply_V: 24.0,
          rotor_inertia_kgm2: 5.0e-7, viscous_Nms_per_rad: 0.02, coulomb_Nm: 0.03,
          encoder_counts_per_rev: 2048, current_limit_A: 10.0, over_current_time_s: 0.01}
  # kp = J w^2, kd = 2 zeta J w, ki = integral_ratio kp w, J = N^2 J_rotor (0.02 kg m^2) + the model's
  # link subtree about the joint axis (docs/CAN.md "Tracking").
  gains: {bandwidth_hz: 40.0, damping_ratio: 1.0, integral_ratio: 0.25}
  following_error_rad: 0.2
  following_error_time_s: 0.02
buses:
  - name: left_leg
    interface: can0
    bitrate_bps: 1000000
    joints:
      - {joint: l_hip_yaw, node: 1, gains: *leg_gains}
      - {joint: l_hip_roll, node: 2, gains: *leg_gains}
      - {joint: l_hip_pitch, node: 3, gains: *leg_gains}
      - {joint: l_knee_pitch, node: 4, gains: *leg_gains}
      - {joint: l_ankle_pitch, node: 5, gains: *leg_gains}
      - {joint: l_ankle_roll, node: 6, gains: *leg_gains}
  - name: right_leg
    interface: can1
    bitrate_bps: 1000000
    joints:
      - {joint: r_hip_yaw, node: 1, gains: *leg_gains}
      - {joint: r_hip_roll, node: 2, gains: *leg_gains}
      - {joint: r_hip_pitch, node: 3, gains: *leg_gains}
      - {joint: r_knee_pitch, node: 4, gains: *leg_gains}
      - {joint: r_ankle_pitch, node: 5, gains: *leg_gains}
      - {joint: r_ankle_roll, node: 6, gains: *leg_gains}
  - name: upper_body
    interface: can2
    bitrate_bps: 1000000
    joints:
      - {joint: waist_yaw, node: 1}
      - {joint: waist_pitch, node: 2}
      - {joint: neck_yaw, node: 3}
      - {joint: neck_pitch, node: 4}
      - {joint: l_shoulder_pitch, node: 5}
      - {joint: l_shoulder_roll, node: 6}
      - {joint: l_elbow_yaw, node: 7}
      - {joint: l_elbow_pitch, node: 8}
      - {joint: r_shoulder_pitch, node: 9}
      - {joint: r_shoulder_roll, node: 10}
      - {joint: r_elbow_yaw, node: 11}
      - {joint: r_elbow_pitch, node: 12}
