# The dissertation's second simulation (section 4.5.2) for the small robot: up a slope, then over
# several blocks of different height; the COG height follows the terrain. Footsteps from the route
# planner (soles tilted to the ramp, never across an edge).
description: small robot, section 4.5.2 second simulation (a 6-degree slope, then blocks of 2, 4 and 1.5 cm)
robot: small
terrain:
  - {id: ramp, type: slope, center: [0.30, 0.0], length: 0.30, width: 0.50, height_start: 0.0, angle_deg: 6}
  - {id: landing, type: box, center: [0.55, 0.0, 0.01577], size: [0.20, 0.50, 0.03153]}   # top = ramp top 0.3 tan(6 deg)
  - {id: block_a, type: box, center: [0.75, 0.0, 0.02], size: [0.20, 0.50, 0.04]}
  - {id: block_b, type: box, center: [0.95, 0.0, 0.01], size: [0.20, 0.50, 0.02]}
  - {id: block_c, type: box, center: [1.15, 0.0, 0.0075], size: [0.20, 0.50, 0.015]}
route:
  waypoints:
    - {x: 1.40, y: 0.0, yaw: 0.0}
timing: {step_time_s: 0.6, dsp_time_s: 0.15, swing_height_m: 0.02}
cog_height: {mode: terrain, height_m: 0.19, smoothing_s: 0.4}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
