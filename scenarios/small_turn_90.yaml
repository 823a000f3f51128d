# Small robot turning 90 degrees to the left on the spot in 8 steps of 22.5 degrees.
description: small robot, 90-degree turn on the spot (footstep plan)
robot: small
plan_file: plans/small_turn_90.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
