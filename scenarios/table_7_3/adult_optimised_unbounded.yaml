# Table 7-3 study (docs/COG_HEIGHT_OPT.md): experiment 2 with the optimiser's own profile for this
# plan instead of the database's (plans/adult_table_5_1_optimised_unbounded.yaml, from walk-plan
# optimize-cz --no-reach --plan-out; the knee-margin bound is not active at that optimum, so the
# bounded optimiser returns the same knots to the 6 digits written). Gait limits as in
# scenarios/adult_table_7_3_*.yaml. Not in the suite: the server's session does not take gait_limits.
description: Table 7-3 study - Table 5-1's walk, the optimiser's own profile (no database)
robot: adult
plan_file: ../plans/adult_table_5_1_optimised_unbounded.yaml
gait_limits: {reject_leg_extension_fraction: 0.993065}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
