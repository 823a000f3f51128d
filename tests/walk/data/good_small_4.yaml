# A good short plan for walk-plan steps: 4 steps of 0.05 m, 0.5 s initial and final DSP -> 3.0 s, 601 samples at 5 ms.
robot: small
defaults: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02, initial_dsp_s: 0.5, final_dsp_s: 0.5}
cog_height: {mode: constant, height_m: 0.19}
initial:
  left:  {x: 0.0, y: 0.04, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.04, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.05, y: -0.04, z: 0.0, yaw: 0.0}
  - {side: left, x: 0.10, y: 0.04, z: 0.0, yaw: 0.0}
  - {side: right, x: 0.15, y: -0.04, z: 0.0, yaw: 0.0}
  - {side: left, x: 0.15, y: 0.04, z: 0.0, yaw: 0.0}
