# JVRC-1 (../shared/robots/jvrc_description, BSD-2), unedited, no profile: a 90-degree turn on the
# spot (route planner). Timing and COG height as jvrc1_flat_10.yaml.
description: JVRC-1, 90-degree turn on the spot (route, no profile)
robot: ../../../../../shared/robots/jvrc_description/urdf/jvrc1.urdf
start: {x: 0.0, y: 0.0, yaw: 0.0}
route:
  waypoints:
    - {x: 0.0, y: 0.0, yaw: 1.5708}
timing: {step_time_s: 1.0, dsp_time_s: 0.2, swing_height_m: 0.05, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: constant, height_m: 0.78}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
