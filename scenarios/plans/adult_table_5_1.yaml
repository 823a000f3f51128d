# Table 5-1's walk for the COG-height optimisation (chapter 5), adult robot (1.45 m, 68 kg):
# stride 0.1 m, step height 0.03 m, step 2.0 s = SSP 1.6 s + DSP 0.4 s, 5 ms samples.
# Two strides, one with each leg (section 5.4: "two strides are taken (one with each leg)").
robot: adult
defaults:
  step_time_s: 2.0
  dsp_time_s: 0.4
  swing_height_m: 0.03
  initial_dsp_s: 2.0
  final_dsp_s: 1.0
cog_height:
  mode: constant
  height_m: 0.68         # starting constant c_z (straight-leg COG height 0.765 m)
initial:
  left:  {x: 0.0, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.1, y: -0.09, z: 0.0, yaw: 0.0}
  - {side: left,  x: 0.2, y: 0.09,  z: 0.0, yaw: 0.0}
