# Small robot: three 3 cm stairs up and three down (step-to gait, terrain-following COG).
description: small robot, 3 stairs of 3 cm up and down (footstep plan)
robot: small
plan_file: plans/small_stairs.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
