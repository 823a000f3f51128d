# Adult robot from a route, default options: onto a 6.5 cm block 0.43 m long and down off it
# (walk-sim campaign scenarios/campaigns/envelope_adult.yaml index 0, its terrain and route; the
# robot's request defaults as timing). The step down lands with the profile's wider step-down edge
# margin (step_down_edge_margin, docs/SCENARIOS.md "Step-down edge margin per robot"); with the 5 mm
# margin the landing heel caught the block's edge and the robot fell at step 8 of 12.
description: adult robot, onto a 6.5 cm block and down (route, default options)
robot: adult
start: {x: 0.0, y: 0.0, yaw: 0.0}
terrain:
  - {id: o1, type: box, center: [0.993012, 0.0, 0.032678], size: [0.426023, 1.20, 0.065357]}
route:
  waypoints:
    - {x: 1.866023, y: 0.0, yaw: 0.0}
timing: {step_time_s: 0.9, dsp_time_s: 0.2, swing_height_m: 0.04, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: terrain, height_m: 0.70}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
