# small_flat_10 with every link mass (and inertia) of the planner's model off by up to 10 %
# (uniform, seed 42) from Bullet's (issue 5).
description: small robot, flat 10 steps, planner masses off by up to 10 %
robot: small
plan_file: plans/small_flat_10.yaml
mass_error: {fraction: 0.10, seed: 42}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (re-timed: every step x1.04-1.09, the walk x1.044); the report names the joint.
joint_velocity_limits: report
