# Reach study for Table 7-3 (docs/COG_HEIGHT_OPT.md): experiment 1 at the best constant c_z
# WITHOUT the leg-reach bound (0.748 m), which the gait's reach check (0.97 x leg length by the
# zero-posture hip model) rejects; here the check is relaxed to 0.99 x leg length to see whether
# the closed loop walks it. Same controller settings as scenarios/adult_table_7_3_*.yaml.
# Not in the suite (scenarios/*.yaml): the server's session does not take gait_limits.
description: reach study - Table 5-1's walk, constant c_z 0.748 m, reach check 0.99 L
robot: adult
plan_file: ../plans/adult_table_5_1.yaml
cog_height: {mode: constant, height_m: 0.748}
gait_limits: {reject_leg_extension_fraction: 0.99}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
