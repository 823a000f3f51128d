# Table 7-3 study (docs/COG_HEIGHT_OPT.md): experiment 1 at the best constant c_z of the cost
# (5-1) within the knee-margin reach bound, 0.748 m (walk-plan optimize-cz --best-constant; the
# bound is not active there). The gait's default reach check (0.97 x leg length) would reject
# it; gait_limits is the knee margin's check, as in scenarios/adult_table_7_3_*.yaml. Compare
# with adult_table_7_3_optimised.yaml: the optimum against the best constant, not against 0.733 m.
# Not in the suite (scenarios/*.yaml): the server's session does not take gait_limits.
description: Table 7-3 study - Table 5-1's walk, best constant c_z 0.748 m (knee-margin reach check)
robot: adult
plan_file: ../plans/adult_table_5_1.yaml
cog_height: {mode: constant, height_m: 0.748}
gait_limits: {reject_leg_extension_fraction: 0.993065}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
