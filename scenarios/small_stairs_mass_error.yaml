# small_stairs with the planner's link masses off by up to 10 % (seed 42).
description: small robot, stairs, planner masses off by up to 10 %
robot: small
plan_file: plans/small_stairs.yaml
mass_error: {fraction: 0.10, seed: 42}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
