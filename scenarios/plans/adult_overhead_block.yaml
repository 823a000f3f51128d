# Adult robot, the first simulation of section 4.5.2: the robot lowers its COG to pass under an
# overhead block (underside 1.30 m: with the nominal COG height its head, 1.385 m up, would hit
# it), recovers the height, then steps onto a 10 cm block and walks on it (COG raised with the
# ground). The COG height follows the terrain.
robot: adult
defaults:
  step_time_s: 1.0
  dsp_time_s: 0.2
  swing_height_m: 0.05
  initial_dsp_s: 2.0
  final_dsp_s: 1.2
cog_height:
  mode: terrain
  height_m: 0.70           # above the support ground; lowered under 'beam' automatically
  smoothing_s: 0.6
initial:
  left:  {x: 0.0, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.20, y: -0.09, z: 0.0, yaw: 0.0}
  - {side: left,  x: 0.40, y: 0.09,  z: 0.0, yaw: 0.0}
  - {side: right, x: 0.60, y: -0.09, z: 0.0, yaw: 0.0}
  - {side: left,  x: 0.80, y: 0.09,  z: 0.0, yaw: 0.0}
  - {side: right, x: 1.00, y: -0.09, z: 0.0, yaw: 0.0}
  - {side: left,  x: 1.20, y: 0.09,  z: 0.0, yaw: 0.0}
  - {side: right, x: 1.30, y: -0.09, z: 0.0, yaw: 0.0}   # slow down before the block
  - {side: left,  x: 1.61, y: 0.09,  z: 0.10, yaw: 0.0, step_time_s: 1.2}
  - {side: right, x: 1.81, y: -0.09, z: 0.10, yaw: 0.0}
  - {side: left,  x: 1.81, y: 0.09,  z: 0.10, yaw: 0.0}
terrain:
  - {id: beam, type: overhead, center: [0.75, 0.0, 1.40], size: [0.30, 1.20, 0.20]}   # underside 1.30 m
  - {id: block, type: box, center: [1.90, 0.0, 0.05], size: [0.80, 0.80, 0.10]}        # top 0.10 m, from x = 1.50
