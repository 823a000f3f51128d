# Adult robot turning 90 degrees to the left on the spot; the footsteps come from the route
# planner (one waypoint: the start point, heading +90 degrees).
description: adult robot, 90-degree turn on the spot (route)
robot: adult
start: {x: 0.0, y: 0.0, yaw: 0.0}
route:
  waypoints:
    - {x: 0.0, y: 0.0, yaw: 1.5708}
timing: {step_time_s: 0.9, dsp_time_s: 0.2, swing_height_m: 0.04, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: constant, height_m: 0.70}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
