# small_stairs with the planner's link masses off by up to 10 % (seed 42).
description: small robot, stairs, planner masses off by up to 10 %
robot: small
plan_file: plans/small_stairs.yaml
mass_error: {fraction: 0.10, seed: 42}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02

# The L_z row off in the controller's IK: with it the swing heel lags its target by ~1.3 cm at the
# tread edge and catches it on the way down (docs/CONTROL.md, "Landing drift correction").
# It fell at 9.78 s before the closed-loop gait's edge lag (SwingOptions::edge_lag_s): with the
# planner's masses off the right heel ran 6 mm behind its target and came down on the edge of the
# last tread (docs/CONTROL.md, "Landing at edges and heading drift").
controller: {angular_momentum_task: false}
