# small_stairs with the planner's link masses off by up to 10 % (seed 42).
description: small robot, stairs, planner masses off by up to 10 %
robot: small
plan_file: plans/small_stairs.yaml
mass_error: {fraction: 0.10, seed: 42}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (re-timed: every step x1.08-2.03, the walk x1.535 (then it falls at 14.78 s)); the report names the joint.
joint_velocity_limits: report
