# Bad plan: step 0 climbs onto an 8 cm block, beyond the small robot's step height.
robot: small
defaults: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02, initial_dsp_s: 0.5, final_dsp_s: 0.5}
cog_height: {mode: constant, height_m: 0.19}
initial:
  left:  {x: 0.0, y: 0.04, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.04, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.11, y: -0.04, z: 0.08, yaw: 0.0}
terrain:
  - {id: block, type: box, center: [0.12, -0.04, 0.04], size: [0.11, 0.08, 0.08]}
