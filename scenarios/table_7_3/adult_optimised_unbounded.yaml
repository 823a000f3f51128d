# Reach study for Table 7-3 (docs/COG_HEIGHT_OPT.md): experiment 2 with the optimum WITHOUT the
# leg-reach bound (plans/adult_table_5_1_optimised_unbounded.yaml, from walk-plan optimize-cz
# --no-reach), reach check relaxed to 0.99 x leg length. Compare with adult_constant_0748.yaml.
description: reach study - Table 5-1's walk, optimised c_z without the reach bound, reach check 0.99 L
robot: adult
plan_file: ../plans/adult_table_5_1_optimised_unbounded.yaml
gait_limits: {reject_leg_extension_fraction: 0.99}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
