# The height sweep of (4-59) for the adult robot: the flat 10-step walk with
# c_z = h0 + A sin(w t), h0 = 0.66 m, A = 0.05 m (COG range 0.459..0.765 m).
description: adult robot, flat walk with c_z = h0 + A sin(w t) (4-59), A w^2 = 3 m/s^2
robot: adult
plan_file: ../plans/adult_flat_10.yaml
height_sweep: {mean_height_m: 0.66, amplitude_m: 0.05, max_accel_mps2: 3.0}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.05
