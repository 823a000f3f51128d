# Small robot: three 3 cm stairs up and three down (step-to gait, terrain-following COG).
description: small robot, 3 stairs of 3 cm up and down (footstep plan)
robot: small
plan_file: plans/small_stairs.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (re-timed: every step x1.08-2.01, the walk x1.539); the report names the joint.
joint_velocity_limits: report
