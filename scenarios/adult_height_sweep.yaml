# The height sweep of (4-59) for the adult robot: the flat 10-step walk with
# c_z = h0 + A sin(w t), h0 = 0.70 m (the flat plan's COG height), A = 0.02 m. At h0 = 0.66 m,
# A = 0.05 m both patterns fell at 2 m/s^2 (pelvis drop at 7.4-8.3 s), at h0 = 0.66 m, A = 0.02 m
# both stopped at 1 m/s^2 (the COG task missed from 5.5 s): not the pattern (docs/SCENARIOS.md).
# `walk-sim height-sweep --robot adult --scenario scenarios/open/adult_height_sweep.yaml`.
description: adult robot, flat walk with c_z = h0 + A sin(w t) (4-59), h0 0.70 m, A 0.02 m, A w^2 = 3 m/s^2
robot: adult
plan_file: plans/adult_flat_10.yaml
height_sweep: {mean_height_m: 0.70, amplitude_m: 0.02, max_accel_mps2: 3.0}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.05
