# Small robot turning 90 degrees to the left on the spot: 8 steps of 22.5 degrees about the
# middle of the feet (left foot opens, right foot follows). Feet 0.10 m apart for room to turn.
robot: small
defaults:
  step_time_s: 0.5
  dsp_time_s: 0.1
  swing_height_m: 0.015
cog_height:
  mode: constant
  height_m: 0.19
initial:
  left:  {x: 0.0, y: 0.05, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.05, z: 0.0, yaw: 0.0}
steps:
  - {side: left, x: -0.0191, y: 0.0462, z: 0.0000, yaw: 0.3927}
  - {side: right, x: 0.0191, y: -0.0462, z: 0.0000, yaw: 0.3927}
  - {side: left, x: -0.0354, y: 0.0354, z: 0.0000, yaw: 0.7854}
  - {side: right, x: 0.0354, y: -0.0354, z: 0.0000, yaw: 0.7854}
  - {side: left, x: -0.0462, y: 0.0191, z: 0.0000, yaw: 1.1781}
  - {side: right, x: 0.0462, y: -0.0191, z: 0.0000, yaw: 1.1781}
  - {side: left, x: -0.0500, y: 0.0000, z: 0.0000, yaw: 1.5708}
  - {side: right, x: 0.0500, y: -0.0000, z: 0.0000, yaw: 1.5708}
