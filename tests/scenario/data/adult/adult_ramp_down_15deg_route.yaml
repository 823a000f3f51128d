# Adult robot from a route, default options: up an 8.8-degree ramp, across a landing, down a
# 15.4-degree ramp (walk-sim campaign scenarios/campaigns/envelope_adult.yaml index 27, its terrain,
# route and envelope; the derived envelope's steepest ramp is 15 degrees). Refused before the COG
# height over the tilted sole took its lowest ZMP (c_z - p_z 0.767 > 0.765 m at the bottom of the
# ramp down; docs/SCENARIOS.md "Steep ramps down").
description: adult robot, 8.8-degree ramp up, 15.4-degree ramp down (route, default options)
robot: adult
start: {x: 0.0, y: 0.0, yaw: 0.0}
terrain:
  - {id: o1, type: slope, center: [1.105457, 0.0], length: 0.650914, width: 1.20, height_start: 0.0, height_end: 0.100648}
  - {id: o2, type: box, center: [1.689667, 0.0, 0.050324], size: [0.517507, 1.20, 0.100648]}
  - {id: o3, type: slope, center: [2.131683, 0.0], length: 0.366523, width: 1.20, height_start: 0.100648, height_end: 0.0}
route:
  waypoints:
    - {x: 2.974944, y: 0.0, yaw: 0.0}
timing: {step_time_s: 0.9, dsp_time_s: 0.2, swing_height_m: 0.04, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: terrain, height_m: 0.70}
envelope: {max_step_up_m: 0.21, max_step_down_m: 0.21, max_ramp_deg: 16}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
