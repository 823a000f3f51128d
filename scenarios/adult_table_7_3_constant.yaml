# Table 7-3, experiment 1 (constant c_z) on Table 5-1's walk (chapter 5's adult walk: stride
# 0.1 m, step height 0.03 m, step 2 s = SSP 1.6 s + DSP 0.4 s, two steps), closed loop in Bullet.
# c_z: the constant of experiment 1, 0.733 m (the best constant of session 3 under the old reach
# check of 0.97 x leg length). The optimised mean of experiment 2 is 2.0% higher, as in Table 7-3
# (497.56 -> 507.34 mm). With the knee-margin reach bound the best constant is 0.748 m
# (scenarios/table_7_3/adult_constant_0748.yaml; docs/COG_HEIGHT_OPT.md, "Table 7-3").
# gait_limits: the reach check of the optimiser's knee margin (0.25 rad, knee_reach.hpp:
# kneeMarginLimitFactors), the same in both experiments. Experiment 2 is
# adult_table_7_3_optimised.yaml; walk-sim's report.json gives knee_torque_mean_abs_Nm of both.
description: Table 7-3 exp. 1 - Table 5-1's walk, constant c_z 0.733 m
robot: adult
plan_file: plans/adult_table_5_1.yaml
cog_height: {mode: constant, height_m: 0.733}
gait_limits: {reject_leg_extension_fraction: 0.993065}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
