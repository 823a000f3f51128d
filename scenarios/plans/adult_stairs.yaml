# Adult robot: three 15 cm stairs up (the third a 0.30 m landing), three down to the ground.
# Step-to gait as small_stairs.yaml: the leading foot onto the next tread (heel 1 cm from its
# edge), the trailing foot joins it at the tread's front (toe 1 cm from the next riser): 0.26 m
# between the soles at each riser (the 0.24 m foot plus the margins).
robot: adult
defaults:
  step_time_s: 1.1
  dsp_time_s: 0.25
  swing_height_m: 0.04
  initial_dsp_s: 2.0
  final_dsp_s: 1.2
cog_height:
  mode: terrain
  height_m: 0.70         # above the ground under the stance sole (straight legs: 0.765 m)
  smoothing_s: 0.6
initial:
  left:  {x: 0.24, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.24, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.5000, y: -0.0900, z: 0.1500, yaw: 0.0000}
  - {side: left,  x: 0.5400, y: 0.0900,  z: 0.1500, yaw: 0.0000}
  - {side: right, x: 0.8000, y: -0.0900, z: 0.3000, yaw: 0.0000}
  - {side: left,  x: 0.8400, y: 0.0900,  z: 0.3000, yaw: 0.0000}
  - {side: right, x: 1.1000, y: -0.0900, z: 0.4500, yaw: 0.0000}
  - {side: left,  x: 1.1400, y: 0.0900,  z: 0.4500, yaw: 0.0000}
  - {side: right, x: 1.4000, y: -0.0900, z: 0.3000, yaw: 0.0000}
  - {side: left,  x: 1.4400, y: 0.0900,  z: 0.3000, yaw: 0.0000}
  - {side: right, x: 1.7000, y: -0.0900, z: 0.1500, yaw: 0.0000}
  - {side: left,  x: 1.7400, y: 0.0900,  z: 0.1500, yaw: 0.0000}
  - {side: right, x: 2.0000, y: -0.0900, z: 0.0000, yaw: 0.0000}
  - {side: left,  x: 2.0000, y: 0.0900,  z: 0.0000, yaw: 0.0000}
terrain:   # treads 0.30 m: up1 [0.4, 0.7], up2 [0.7, 1.0], top [1.0, 1.3], down2, down1
  - {id: up1, type: box, center: [0.5500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
  - {id: up2, type: box, center: [0.8500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: top, type: box, center: [1.1500, 0.0, 0.2250], size: [0.3000, 0.7200, 0.4500]}
  - {id: down2, type: box, center: [1.4500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: down1, type: box, center: [1.7500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
