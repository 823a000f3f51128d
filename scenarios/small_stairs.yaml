# Small robot: three 3 cm stairs up and three down (step-to gait, terrain-following COG).
description: small robot, 3 stairs of 3 cm up and down (footstep plan)
robot: small
plan_file: plans/small_stairs.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02

# The L_z row off in the controller's IK: with it the swing heel lags its target by ~1.3 cm at the
# tread edge and catches it on the way down (docs/CONTROL.md, "Landing drift correction").
controller: {angular_momentum_task: false}
