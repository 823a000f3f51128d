# Adult robot: three 15 cm stairs up (the third a 0.30 m landing), three down to the ground.
# Step-to gait as small_stairs.yaml: the leading foot onto the next tread, the trailing foot joins
# it at the tread's front. Going up: leading heel 5 mm after the edge, trailing toe 3 cm before
# the next riser (the swing toe clears that riser's edge: AdultStairs.GaitClearsTheStairEdges),
# 0.275 m between the soles. Going down: trailing toe 5 mm before the edge, leading heel 3 cm
# after it (the descending heel clears the edge), 0.27 m between the soles.
# Each leading step down takes 1.7 s (DSP 0.7 s after it), each trailing step down 1.3 s (DSP
# 0.5 s): room for the trailing heel lift and the COG's rise over the DSP (docs/FOOTSTEP_PLAN.md,
# "Adult stairs: geometry"). COG 0.72 m nominal; the reach cap lowers it where a leg needs it.
# Planned with tests/walk/adult_stairs_options.hpp (toe-line crossing before the heel lift, posture
# objective, damped multibody ZMP filter): every check of EveryWalk passes (docs/IK.md, "Adult stairs:
# where the true ZMP left").
robot: adult
defaults:
  step_time_s: 1.1
  dsp_time_s: 0.25
  swing_height_m: 0.04
  initial_dsp_s: 2.0
  final_dsp_s: 1.2
cog_height:
  mode: terrain
  height_m: 0.72         # above the ground under the stance sole (straight legs: 0.765 m)
  smoothing_s: 0.6
initial:
  left:  {x: 0.22, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.22, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.4950, y: -0.0900, z: 0.1500, yaw: 0.0000}
  - {side: left,  x: 0.5200, y: 0.0900, z: 0.1500, yaw: 0.0000}
  - {side: right, x: 0.7950, y: -0.0900, z: 0.3000, yaw: 0.0000}
  - {side: left,  x: 0.8200, y: 0.0900, z: 0.3000, yaw: 0.0000}
  - {side: right, x: 1.0950, y: -0.0900, z: 0.4500, yaw: 0.0000}
  - {side: left,  x: 1.1450, y: 0.0900, z: 0.4500, yaw: 0.0000}
  - {side: right, x: 1.4200, y: -0.0900, z: 0.3000, yaw: 0.0000, step_time_s: 1.7, dsp_time_s: 0.7}
  - {side: left,  x: 1.4450, y: 0.0900, z: 0.3000, yaw: 0.0000, step_time_s: 1.3, dsp_time_s: 0.5}
  - {side: right, x: 1.7200, y: -0.0900, z: 0.1500, yaw: 0.0000, step_time_s: 1.7, dsp_time_s: 0.7}
  - {side: left,  x: 1.7450, y: 0.0900, z: 0.1500, yaw: 0.0000, step_time_s: 1.3, dsp_time_s: 0.5}
  - {side: right, x: 2.0200, y: -0.0900, z: 0.0000, yaw: 0.0000, step_time_s: 1.7, dsp_time_s: 0.7}
  - {side: left,  x: 2.0200, y: 0.0900, z: 0.0000, yaw: 0.0000, step_time_s: 1.3, dsp_time_s: 0.5}
terrain:   # treads 0.30 m: up1 [0.4, 0.7], up2 [0.7, 1.0], top [1.0, 1.3], down2, down1
  - {id: up1, type: box, center: [0.5500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
  - {id: up2, type: box, center: [0.8500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: top, type: box, center: [1.1500, 0.0, 0.2250], size: [0.3000, 0.7200, 0.4500]}
  - {id: down2, type: box, center: [1.4500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: down1, type: box, center: [1.7500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
