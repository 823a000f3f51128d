# Adult robot from a route, default options: 3 stairs of 18 cm up and 3 down, treads 0.30 m (the
# layout of adult_stairs_route_15cm.yaml with 18 cm risers; tests/scenario/test_adult_terrain_walk.cpp).
# Issue 16's adult envelope: 18 cm stairs up and down. The route planner keeps the stance shank
# clear of the riser ahead of it (RoutePlannerOptions::stance_shank_lean_rad): the foot that waits
# below a riser stands farther from it than on the 15 cm stairs.
description: adult robot, 3 stairs of 18 cm up and down (route, default options)
robot: adult
terrain:
  - {id: up1, type: box, center: [0.7000, 0.0, 0.0900], size: [0.3000, 0.7200, 0.1800]}
  - {id: up2, type: box, center: [1.0000, 0.0, 0.1800], size: [0.3000, 0.7200, 0.3600]}
  - {id: top, type: box, center: [1.3000, 0.0, 0.2700], size: [0.3000, 0.7200, 0.5400]}
  - {id: down2, type: box, center: [1.6000, 0.0, 0.1800], size: [0.3000, 0.7200, 0.3600]}
  - {id: down1, type: box, center: [1.9000, 0.0, 0.0900], size: [0.3000, 0.7200, 0.1800]}
route:
  waypoints:
    - {x: 2.500, y: 0.0, yaw: 0.0}
timing: {step_time_s: 1.1, dsp_time_s: 0.25, swing_height_m: 0.04, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: terrain, height_m: 0.72, smoothing_s: 0.6}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
