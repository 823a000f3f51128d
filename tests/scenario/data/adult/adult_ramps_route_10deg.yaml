# Adult robot from a route, default options: up a 10-degree ramp (0.106 m over 0.6 m), across a
# landing, down a 10-degree ramp (tests/scenario/test_adult_terrain_walk.cpp, docs/SCENARIOS.md).
description: adult robot, 10-degree ramps up and down (route, default options)
robot: adult
start: {x: 0.0, y: 0.0, yaw: 0.0}
terrain:
  - {id: ramp_up, type: slope, center: [0.60, 0.0], length: 0.6, width: 1.20, height_start: 0.0, angle_deg: 10}
  - {id: landing, type: box, center: [1.15, 0.0, 0.05290], size: [0.50, 1.20, 0.10580]}
  - {id: ramp_down, type: slope, center: [1.70, 0.0], length: 0.6, width: 1.20, height_start: 0.10580, angle_deg: -10}
route:
  waypoints:
    - {x: 2.35, y: 0.0, yaw: 0.0}
timing: {step_time_s: 1.0, dsp_time_s: 0.25, swing_height_m: 0.05, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: terrain, height_m: 0.70, smoothing_s: 0.6}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
