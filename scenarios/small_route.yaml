# Small robot along a route: 0.3 m ahead, then a left turn to (0.3, 0.25) facing +y. The
# footsteps come from the route planner (walk::scenario::RoutePlanner).
description: small robot, route with a 90-degree turn (route planner)
robot: small
route:
  waypoints:
    - {x: 0.30, y: 0.00, yaw: 0.0}
    - {x: 0.30, y: 0.25, yaw: 1.5708}
timing: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.015}
cog_height: {mode: constant, height_m: 0.19}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
