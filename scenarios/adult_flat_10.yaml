# Adult robot, 10 steps of 0.2 m straight ahead on flat ground (issue 5: "flat 10 steps").
description: adult robot, 10 steps of 0.2 m on flat ground, constant COG height 0.70 m
robot: adult
plan_file: plans/adult_flat_10.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
