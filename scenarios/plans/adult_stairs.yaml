# Adult robot: three 15 cm stairs up (the third a platform), two down to the ground.
robot: adult
defaults:
  step_time_s: 1.0
  dsp_time_s: 0.2
  swing_height_m: 0.05
  initial_dsp_s: 2.0
  final_dsp_s: 1.2
cog_height:
  mode: terrain
  height_m: 0.68
  smoothing_s: 0.6
initial:
  left:  {x: 0.12, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.12, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.4100, y: -0.0900, z: 0.1500, yaw: 0.0000}
  - {side: left, x: 0.7100, y: 0.0900, z: 0.3000, yaw: 0.0000}
  - {side: right, x: 1.0100, y: -0.0900, z: 0.4500, yaw: 0.0000}
  - {side: left, x: 1.3100, y: 0.0900, z: 0.4500, yaw: 0.0000}
  - {side: right, x: 1.6100, y: -0.0900, z: 0.3000, yaw: 0.0000}
  - {side: left, x: 1.9100, y: 0.0900, z: 0.1500, yaw: 0.0000}
  - {side: right, x: 2.2100, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 2.2100, y: 0.0900, z: 0.0000, yaw: 0.0000}
terrain:
  - {id: up1, type: box, center: [0.4500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
  - {id: up2, type: box, center: [0.7500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: top, type: box, center: [1.2000, 0.0, 0.2250], size: [0.6000, 0.7200, 0.4500]}
  - {id: down2, type: box, center: [1.6500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: down1, type: box, center: [1.9500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
