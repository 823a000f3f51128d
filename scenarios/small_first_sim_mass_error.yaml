# small_first_sim with the planner's link masses off by up to 10 % (seed 42). Pass under an overhead
# block whose underside (0.403 m) is below the head at the nominal COG height (0.19 + 0.217 m),
# so the terrain-following COG is lowered there (to 0.176 m); then step up onto a 3 cm block and walk on it.
# Footsteps from the route planner (the footholds avoid the block's edge).
description: small robot, section 4.5.2 first simulation, planner masses off by up to 10 %
robot: small
terrain:
  - {id: beam, type: overhead, center: [0.25, 0.0, 0.453], size: [0.10, 0.60, 0.10]}  # underside 0.403 m
  - {id: block, type: box, center: [0.85, 0.0, 0.015], size: [0.50, 0.50, 0.03]}      # top 0.03 m, from x = 0.60
route:
  waypoints:
    - {x: 0.80, y: 0.0, yaw: 0.0}
timing: {step_time_s: 0.6, dsp_time_s: 0.15, swing_height_m: 0.02}
cog_height: {mode: terrain, height_m: 0.19, smoothing_s: 0.4}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.02
mass_error: {fraction: 0.10, seed: 42}
