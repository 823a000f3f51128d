# small_stairs with the planner's link masses off by up to 10 % (seed 42).
description: small robot, stairs, planner masses off by up to 10 %
robot: small
plan_file: ../plans/small_stairs.yaml
mass_error: {fraction: 0.10, seed: 42}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02

# The L_z row off in the controller's IK: with it the swing heel lags its target by ~1.3 cm at the
# tread edge and catches it on the way down (docs/CONTROL.md, "Landing drift correction").
controller: {angular_momentum_task: false}
