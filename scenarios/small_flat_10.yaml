# Small robot, 10 steps of 0.05 m straight ahead on flat ground (issue 5: "flat 10 steps").
description: small robot, 10 steps of 0.05 m on flat ground, constant COG height 0.19 m
robot: small
plan_file: plans/small_flat_10.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
