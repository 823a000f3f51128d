# Table 7-3, experiment 2 (optimised c_z) on Table 5-1's walk, closed loop in Bullet: the same
# plan, gait limits and controller settings as adult_table_7_3_constant.yaml, c_z from the
# database of optimised profiles (cog_height mode optimised, scenarios/cz_database/cz_database.json,
# built with the knee-margin reach bound). gait_limits: the reach check of that bound
# (kneeMarginLimitFactors at 0.25 rad; the default 0.97 x leg length would reject the profile).
description: Table 7-3 exp. 2 - Table 5-1's walk, optimised c_z from the cz database
robot: adult
plan_file: plans/adult_table_5_1.yaml
cog_height: {mode: optimised}
gait_limits: {reject_leg_extension_fraction: 0.993065}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
