# Adult robot: three 15 cm stairs up and three down (step-to gait, terrain-following COG).
description: adult robot, 3 stairs of 15 cm up and down (footstep plan)
robot: adult
plan_file: ../plans/adult_stairs.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
