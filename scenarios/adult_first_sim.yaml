# The dissertation's first simulation (section 4.5.2), adult robot: the COG is lowered to pass
# under an overhead block (its head, 1.385 m up at the nominal COG height 0.70 m, would hit the
# block's underside at 1.35 m), raised again, then the robot steps up onto a 10 cm block and
# walks on it. The COG height follows the terrain (0.70 -> 0.655 m under the block).
#
# Why not the plan's block at 1.30 m with 0.2 m steps (scenarios/plans/adult_overhead_block.yaml,
# c_z 0.605 m; docs/IK.md "The adult's terrain walks in the closed loop"): at c_z 0.605 m the
# adult's ankles (pitch limit +-1.0 rad, thigh = shank = 0.32 m) reach their dorsiflexion limit at
# the end of each SSP and at the trailing foot's lift-off; the IK then bends the waist to its
# 1.0 rad limit and swings the shoulders at 200-1000 rad/s^2, the planned motion's multibody ZMP
# moves the pattern's reference by metres, and the robot fell at 6.68 s. It falls at that height
# even on flat ground (constant c_z 0.605 m, 0.2 m or 0.1 m steps). Under the block the steps are
# 0.12 m (the trailing ankle at lift-off stays off its limit); 0.2 m steps at c_z 0.655 m still
# fell (6.43 s). Margin: with the underside at 1.34 / 1.33 m this walk still fails (IK stop at
# 9.35 s / shank on the block at 9.93 s).
description: adult robot, section 4.5.2 first simulation (under an overhead block at 1.35 m, onto a 10 cm block)
robot: adult
plan:
  defaults: {step_time_s: 1.0, dsp_time_s: 0.2, swing_height_m: 0.05, initial_dsp_s: 2.0, final_dsp_s: 1.2}
  cog_height: {mode: terrain, height_m: 0.70}
  initial:
    left:  {x: 0.0, y: 0.09, z: 0.0, yaw: 0.0}
    right: {x: 0.0, y: -0.09, z: 0.0, yaw: 0.0}
  steps:
    - {side: right, x: 0.20, y: -0.09, z: 0.0, yaw: 0.0}
    - {side: left,  x: 0.40, y: 0.09,  z: 0.0, yaw: 0.0}
    - {side: right, x: 0.52, y: -0.09, z: 0.0, yaw: 0.0}   # 0.12 m steps while the COG is low
    - {side: left,  x: 0.64, y: 0.09,  z: 0.0, yaw: 0.0}
    - {side: right, x: 0.76, y: -0.09, z: 0.0, yaw: 0.0}
    - {side: left,  x: 0.88, y: 0.09,  z: 0.0, yaw: 0.0}
    - {side: right, x: 1.00, y: -0.09, z: 0.0, yaw: 0.0}
    - {side: left,  x: 1.12, y: 0.09,  z: 0.0, yaw: 0.0}
    - {side: right, x: 1.24, y: -0.09, z: 0.0, yaw: 0.0}
    - {side: left,  x: 1.30, y: 0.09,  z: 0.0, yaw: 0.0}   # feet together before the block
    - {side: right, x: 1.61, y: -0.09, z: 0.10, yaw: 0.0, step_time_s: 1.2}
    - {side: left,  x: 1.81, y: 0.09,  z: 0.10, yaw: 0.0}
    - {side: right, x: 1.81, y: -0.09, z: 0.10, yaw: 0.0}
  terrain:
    - {id: beam, type: overhead, center: [0.75, 0.0, 1.45], size: [0.30, 1.20, 0.20]}   # underside 1.35 m
    - {id: block, type: box, center: [1.90, 0.0, 0.05], size: [0.80, 0.80, 0.10]}        # top 0.10 m, from x = 1.50
cog_height: {mode: terrain, height_m: 0.70, smoothing_s: 0.6}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (r_knee_pitch 8.49 rad/s (limit 6.00) at t = 12.24 s; re-timed, the planned-motion IK missed its L_z row); the report names the joint.
joint_velocity_limits: report
