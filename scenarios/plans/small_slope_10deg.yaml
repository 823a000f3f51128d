# Small robot up a 10-degree ramp (0.4 m long, rising 7.05 cm) onto a platform. The soles tilt
# to the ramp's surface; a foot must lie wholly on the ramp or wholly on flat ground. The step
# off the ramp is split (right to 0.49 m, its toe at the ramp's top edge, then left onto the
# platform): the single 0.2 m step from 0.40 m stopped the IK (docs/IK.md).
robot: small
defaults:
  step_time_s: 0.6
  dsp_time_s: 0.15
  swing_height_m: 0.02
cog_height:
  mode: terrain
  height_m: 0.19
  smoothing_s: 0.4
steps:
  - {side: right, x: 0.0500, y: -0.0400, z: 0.0000, yaw: 0.0000}
  - {side: left, x: 0.0900, y: 0.0400, z: 0.0000, yaw: 0.0000}
  - {side: right, x: 0.2000, y: -0.0400, z: 0.0088, yaw: 0.0000}
  - {side: left, x: 0.2500, y: 0.0400, z: 0.0176, yaw: 0.0000}
  - {side: right, x: 0.3000, y: -0.0400, z: 0.0264, yaw: 0.0000}
  - {side: left, x: 0.3500, y: 0.0400, z: 0.0353, yaw: 0.0000}
  - {side: right, x: 0.4000, y: -0.0400, z: 0.0441, yaw: 0.0000}
  - {side: left, x: 0.4500, y: 0.0400, z: 0.0529, yaw: 0.0000}
  - {side: right, x: 0.4900, y: -0.0400, z: 0.05995, yaw: 0.0000}
  - {side: left, x: 0.6000, y: 0.0400, z: 0.0705, yaw: 0.0000}
  - {side: right, x: 0.6000, y: -0.0400, z: 0.0705, yaw: 0.0000}
terrain:
  - {id: ramp, type: slope, center: [0.35, 0.0], length: 0.4, width: 0.4, height_start: 0.0, angle_deg: 10}
  - {id: platform, type: box, center: [0.75, 0.0, 0.03526540], size: [0.4, 0.4, 0.07053079]}   # top 0.4 tan(10 deg)
