# Adult robot along a route: 1.0 m ahead, then a left turn to (1.0, 0.6) facing +y (route planner).
description: adult robot, route with a 90-degree turn (route planner)
robot: adult
route:
  waypoints:
    - {x: 1.0, y: 0.0, yaw: 0.0}
    - {x: 1.0, y: 0.6, yaw: 1.5708}
timing: {step_time_s: 0.9, dsp_time_s: 0.2, swing_height_m: 0.04, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: constant, height_m: 0.70}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
