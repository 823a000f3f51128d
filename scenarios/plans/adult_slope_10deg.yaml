# Adult robot up a 10-degree ramp (1.0 m long, rising 0.1763 m) onto a platform, about 0.2 m
# per step (as adult_flat_10.yaml). The soles tilt to the ramp's surface; a foot lies wholly on
# the ramp or wholly on flat ground (foot x -0.09..+0.15 m about the sole frame).
robot: adult
defaults:
  step_time_s: 1.0
  dsp_time_s: 0.2
  swing_height_m: 0.05
  initial_dsp_s: 2.0
  final_dsp_s: 1.2
cog_height:
  mode: terrain
  height_m: 0.70         # above the ground under the stance sole (straight legs: 0.765 m)
  smoothing_s: 0.6
initial:
  left:  {x: 0.0, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.2500, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.4900, y: 0.0900, z: 0.01587, yaw: 0.0000}
  - {side: right, x: 0.6900, y: -0.0900, z: 0.05113, yaw: 0.0000}
  - {side: left, x: 0.8900, y: 0.0900, z: 0.08640, yaw: 0.0000}
  - {side: right, x: 1.0900, y: -0.0900, z: 0.12167, yaw: 0.0000}
  - {side: left, x: 1.2400, y: 0.0900, z: 0.14811, yaw: 0.0000}
  - {side: right, x: 1.5000, y: -0.0900, z: 0.17633, yaw: 0.0000}
  - {side: left, x: 1.5000, y: 0.0900, z: 0.17633, yaw: 0.0000}
terrain:
  - {id: ramp, type: slope, center: [0.9, 0.0], length: 1.0, width: 0.8, height_start: 0.0, angle_deg: 10}
  - {id: platform, type: box, center: [1.8, 0.0, 0.08816349], size: [0.8, 0.8, 0.17632698]}   # top 1.0 tan(10 deg)
