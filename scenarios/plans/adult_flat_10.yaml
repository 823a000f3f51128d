# Adult robot (1.45 m, 68 kg): 10 steps straight ahead on flat ground, 0.2 m per step.
robot: adult
defaults:
  step_time_s: 0.9       # SSP 0.7 s + DSP 0.2 s
  dsp_time_s: 0.2
  swing_height_m: 0.05
  initial_dsp_s: 2.0
  final_dsp_s: 1.2
cog_height:
  mode: constant
  height_m: 0.70         # straight-leg COG height 0.765 m
initial:
  left:  {x: 0.0, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.2000, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.4000, y: 0.0900, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 0.6000, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.8000, y: 0.0900, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 1.0000, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 1.2000, y: 0.0900, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 1.4000, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 1.6000, y: 0.0900, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 1.8000, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 1.8000, y: 0.0900, z: 0.0000, yaw: 0.0000}
