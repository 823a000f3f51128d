# Small robot, 10 steps of 0.05 m straight ahead on flat ground (issue 5: "flat 10 steps").
description: small robot, 10 steps of 0.05 m on flat ground, constant COG height 0.19 m
robot: small
plan_file: plans/small_flat_10.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (re-timed: every step x1.06-1.11, the walk x1.054); the report names the joint.
joint_velocity_limits: report
