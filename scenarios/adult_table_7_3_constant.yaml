# Table 7-3, experiment 1 (constant c_z) on Table 5-1's walk (chapter 5's adult walk: stride
# 0.1 m, step height 0.03 m, step 2 s = SSP 1.6 s + DSP 0.4 s, two steps), closed loop in Bullet.
# c_z: the best constant of Fig. 5-4 within the gait's leg reach (walk-plan optimize-cz
# --best-constant: 0.7328 m; docs/COG_HEIGHT_OPT.md, "Table 7-3"). Experiment 2 is
# adult_table_7_3_optimised.yaml; walk-sim's report.json gives knee_torque_mean_abs_Nm of both.
description: Table 7-3 exp. 1 - Table 5-1's walk, constant c_z 0.733 m (best constant within the leg reach)
robot: adult
plan_file: plans/adult_table_5_1.yaml
cog_height: {mode: constant, height_m: 0.733}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
