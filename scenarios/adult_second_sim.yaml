# The dissertation's second simulation (section 4.5.2) for the adult robot: up a slope, then over
# several blocks of different height; the COG height follows the terrain (route planner).
description: adult robot, section 4.5.2 second simulation (an 8-degree slope, then blocks of 8, 15 and 5 cm)
robot: adult
terrain:
  - {id: ramp, type: slope, center: [0.90, 0.0], length: 0.80, width: 1.20, height_start: 0.0, angle_deg: 8}
  - {id: landing, type: box, center: [1.55, 0.0, 0.05621], size: [0.50, 1.20, 0.11243]}   # top = ramp top 0.8 tan(8 deg)
  - {id: block_a, type: box, center: [2.05, 0.0, 0.075], size: [0.50, 1.20, 0.15]}
  - {id: block_b, type: box, center: [2.55, 0.0, 0.04], size: [0.50, 1.20, 0.08]}
  - {id: block_c, type: box, center: [3.05, 0.0, 0.025], size: [0.50, 1.20, 0.05]}
route:
  waypoints:
    - {x: 3.70, y: 0.0, yaw: 0.0}
  # Footholds 2 cm from every terrain edge: without a margin the route put the right toe of
  # step 8 4 mm short of block_a's riser; the landed foot drifts ~1 cm forward in Bullet and its
  # toe came down on the block's edge at t = 10.7 s (sole 3.4 cm high, tilted), the robot fell
  # at 12.1 s. 3-4 cm: fewer, longer steps (18) and a mean ZMP error of 45-53 mm.
  edge_margin_m: 0.02
timing: {step_time_s: 1.0, dsp_time_s: 0.25, swing_height_m: 0.05, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: terrain, height_m: 0.70, smoothing_s: 0.6}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
# The published walk (Tables 7-x, docs/SCENARIOS.md) at its own timing: its knees exceed the URDF
# velocity limit in the planned motion (re-timed: steps 3-5, 12, 13, 19 x1.07-1.56, the walk x1.079); the report names the joint.
joint_velocity_limits: report
