# Small robot: three 3 cm stairs up (the third a platform), two down to the ground.
# One foot per tread; the terrain is in the same file. COG height follows the terrain.
robot: small
defaults:
  step_time_s: 0.6
  dsp_time_s: 0.1
  swing_height_m: 0.02
  initial_dsp_s: 1.0
  final_dsp_s: 1.0
cog_height:
  mode: terrain
  height_m: 0.19         # above the ground under the stance sole
  smoothing_s: 0.4
initial:
  left:  {x: 0.05, y: 0.04, z: 0.0, yaw: 0.0}
  right: {x: 0.05, y: -0.04, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.1700, y: -0.0400, z: 0.0300, yaw: 0.0000}
  - {side: left, x: 0.2900, y: 0.0400, z: 0.0600, yaw: 0.0000}
  - {side: right, x: 0.4100, y: -0.0400, z: 0.0900, yaw: 0.0000}
  - {side: left, x: 0.5300, y: 0.0400, z: 0.0900, yaw: 0.0000}
  - {side: right, x: 0.6500, y: -0.0400, z: 0.0600, yaw: 0.0000}
  - {side: left, x: 0.7700, y: 0.0400, z: 0.0300, yaw: 0.0000}
  - {side: right, x: 0.8900, y: -0.0400, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.8900, y: 0.0400, z: 0.0000, yaw: 0.0000}
terrain:
  - {id: up1, type: box, center: [0.1800, 0.0, 0.0150], size: [0.1200, 0.3200, 0.0300]}
  - {id: up2, type: box, center: [0.3000, 0.0, 0.0300], size: [0.1200, 0.3200, 0.0600]}
  - {id: top, type: box, center: [0.4800, 0.0, 0.0450], size: [0.2400, 0.3200, 0.0900]}
  - {id: down2, type: box, center: [0.6600, 0.0, 0.0300], size: [0.1200, 0.3200, 0.0600]}
  - {id: down1, type: box, center: [0.7800, 0.0, 0.0150], size: [0.1200, 0.3200, 0.0300]}
