# Small robot (0.43 m, 1.8 kg): 10 steps straight ahead on flat ground, 0.05 m per step.
# Format: docs/FOOTSTEP_PLAN.md. x, y, z, yaw: the sole frame (under the ankle) in the world.
robot: small
defaults:
  step_time_s: 0.5       # SSP 0.4 s + DSP 0.1 s
  dsp_time_s: 0.1
  swing_height_m: 0.02
  initial_dsp_s: 1.0
  final_dsp_s: 1.0
cog_height:
  mode: constant
  height_m: 0.19         # 2.3 cm below the straight-leg COG height (0.2126 m): knees bent
initial:
  left:  {x: 0.0, y: 0.04, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.04, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.0500, y: -0.0400, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.1000, y: 0.0400, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 0.1500, y: -0.0400, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.2000, y: 0.0400, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 0.2500, y: -0.0400, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.3000, y: 0.0400, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 0.3500, y: -0.0400, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.4000, y: 0.0400, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 0.4500, y: -0.0400, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.4500, y: 0.0400, z: 0.0000, yaw: 0.0000}
