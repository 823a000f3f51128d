# Small robot: three 3 cm stairs up (the third a 0.12 m landing), three down to the ground.
# Step-to gait: the leading foot steps onto the next tread, the trailing foot joins it at the
# tread's front. Up: heel 5 mm after the riser, toe 5 mm before the next riser (0.11 m between the
# soles at a riser). Down: the trailing foot's toe 1 mm from the tread's edge, the leading heel
# 5 mm after the riser below (0.106 m): a shorter spread at the step down, where the planar leg
# geometry is tightest (docs/FOOTSTEP_PLAN.md, "Small stairs: geometry"); 5 mm keeps the swing
# clear of the edges. 0.7 s steps; each leading step down has a 0.4 s DSP (0.95 s step): the
# weight moves onto the lower foot while the trailing heel rises and, with the CogHeightOptions
# step_down_over_higher_foot / landing_descent_in_ssp, the COG rises from the landing-capped height
# to the trailing leg's. The COG height follows the terrain, capped so that every supporting leg
# keeps a knee bend.
robot: small
defaults:
  step_time_s: 0.7
  dsp_time_s: 0.15
  swing_height_m: 0.015
  initial_dsp_s: 1.0
  final_dsp_s: 1.0
cog_height:
  mode: terrain
  height_m: 0.19         # above the ground under the stance sole (straight legs: 0.2126 m)
  smoothing_s: 0.4
initial:
  left:  {x: 0.10, y: 0.04, z: 0.0, yaw: 0.0}
  right: {x: 0.10, y: -0.04, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.2100, y: -0.0400, z: 0.0300, yaw: 0.0000}
  - {side: left, x: 0.2200, y: 0.0400, z: 0.0300, yaw: 0.0000}
  - {side: right, x: 0.3300, y: -0.0400, z: 0.0600, yaw: 0.0000}
  - {side: left, x: 0.3400, y: 0.0400, z: 0.0600, yaw: 0.0000}
  - {side: right, x: 0.4500, y: -0.0400, z: 0.0900, yaw: 0.0000}
  - {side: left, x: 0.4640, y: 0.0400, z: 0.0900, yaw: 0.0000}
  - {side: right, x: 0.5700, y: -0.0400, z: 0.0600, yaw: 0.0000, step_time_s: 0.95, dsp_time_s: 0.4}
  - {side: left, x: 0.5840, y: 0.0400, z: 0.0600, yaw: 0.0000}
  - {side: right, x: 0.6900, y: -0.0400, z: 0.0300, yaw: 0.0000, step_time_s: 0.95, dsp_time_s: 0.4}
  - {side: left, x: 0.7040, y: 0.0400, z: 0.0300, yaw: 0.0000}
  - {side: right, x: 0.8100, y: -0.0400, z: 0.0000, yaw: 0.0000, step_time_s: 0.95, dsp_time_s: 0.4}
  - {side: left, x: 0.8100, y: 0.0400, z: 0.0000, yaw: 0.0000}
terrain:   # treads 0.12 m: up1 [0.165, 0.285], up2 [0.285, 0.405], top [0.405, 0.525], down2, down1
  - {id: up1, type: box, center: [0.2250, 0.0, 0.0150], size: [0.1200, 0.3200, 0.0300]}
  - {id: up2, type: box, center: [0.3450, 0.0, 0.0300], size: [0.1200, 0.3200, 0.0600]}
  - {id: top, type: box, center: [0.4650, 0.0, 0.0450], size: [0.1200, 0.3200, 0.0900]}
  - {id: down2, type: box, center: [0.5850, 0.0, 0.0300], size: [0.1200, 0.3200, 0.0600]}
  - {id: down1, type: box, center: [0.7050, 0.0, 0.0150], size: [0.1200, 0.3200, 0.0300]}
