# Adult robot: three 15 cm stairs up and three down (step-to gait, terrain-following COG) in the
# Bullet closed loop. The footsteps are scenarios/plans/adult_stairs.yaml's (planned offline with
# tests/walk/adult_stairs_options.hpp) except the last two, onto the ground: 4 cm further from the
# last tread's edge (x = 2.06 instead of 2.02 m). In Bullet the step-down stance foot landed 2 cm
# short of its foothold and the trailing swing foot ran 2 cm behind its target relative to it, so
# with the plan's ~3 cm heel margin the trailing heel caught the edge of down1 at 16.9 s and the
# robot fell (docs/IK.md, "Adult stairs in the closed loop"). In the suite since 2026-12-13 (was scenarios/open/).
# The robot profile's terrain gait (meshes/adult/adult.profile.yaml, terrain_gait: the IK without
# the L_z row, fingers locked with the posture objective, and the toe roll where the ground steps)
# is what the scenario keys angular_momentum_task / stairs_posture / gait chose here before.
description: adult robot, 3 stairs of 15 cm up and down (footstep plan)
robot: adult
plan:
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
    - {side: right, x: 2.0600, y: -0.0900, z: 0.0000, yaw: 0.0000, step_time_s: 1.7, dsp_time_s: 0.7}
    - {side: left,  x: 2.0600, y: 0.0900, z: 0.0000, yaw: 0.0000, step_time_s: 1.3, dsp_time_s: 0.5}
  terrain:   # treads 0.30 m: up1 [0.4, 0.7], up2 [0.7, 1.0], top [1.0, 1.3], down2, down1
    - {id: up1, type: box, center: [0.5500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
    - {id: up2, type: box, center: [0.8500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
    - {id: top, type: box, center: [1.1500, 0.0, 0.2250], size: [0.3000, 0.7200, 0.4500]}
    - {id: down2, type: box, center: [1.4500, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
    - {id: down1, type: box, center: [1.7500, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (re-timed: every step x1.05-1.67, the walk x1.298); the report names the joint.
joint_velocity_limits: report
