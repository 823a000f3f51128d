# The height sweep of (4-59) for the small robot: the flat 10-step walk with
# c_z = h0 + A sin(w t), h0 = 0.188 m, A = 0.01 m (the dissertation: A = 30 mm at h0 = 200 mm on
# its robot). The small robot's whole-body IK holds its COG only down to about 0.175 m (the
# ankle-pitch limit; at 0.16 m the standing posture misses the COG by 16 mm) and the legs reach
# up to about 0.20 m while stepping, hence the small amplitude. `walk-sim height-sweep --robot
# small` raises max_accel_mps2 = A w^2 in steps until the robot falls (Fig. 4-25), with the LQSI
# and the preview pattern, for ZMP feedback + stabiliser, ZMP feedback only, and the pattern
# alone (docs/SCENARIOS.md, "The height sweep"). Here (suite run): 3 m/s^2, the full controller.
description: small robot, flat walk with c_z = h0 + A sin(w t) (4-59), h0 0.188 m, A 0.01 m, A w^2 = 3 m/s^2
robot: small
plan_file: plans/small_flat_10.yaml
height_sweep: {mean_height_m: 0.188, amplitude_m: 0.01, max_accel_mps2: 3.0}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.025
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (re-timed: step 9 x1.05, the walk x1.048); the report names the joint.
joint_velocity_limits: report
