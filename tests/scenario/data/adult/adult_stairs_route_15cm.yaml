# Adult robot from a route, default options: 3 stairs of 15 cm up and 3 down, treads 0.30 m (the
# terrain of scenarios/adult_stairs.yaml moved 0.15 m ahead; tests/scenario/test_adult_terrain_walk.cpp).
# The route planner lets the feet meet on every tread and slows the step downs; the robot profile's
# terrain gait rolls the trailing foot over its toe and runs the IK without the L_z row here.
description: adult robot, 3 stairs of 15 cm up and down (route, default options)
robot: adult
terrain:
  - {id: up1, type: box, center: [0.7000, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
  - {id: up2, type: box, center: [1.0000, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: top, type: box, center: [1.3000, 0.0, 0.2250], size: [0.3000, 0.7200, 0.4500]}
  - {id: down2, type: box, center: [1.6000, 0.0, 0.1500], size: [0.3000, 0.7200, 0.3000]}
  - {id: down1, type: box, center: [1.9000, 0.0, 0.0750], size: [0.3000, 0.7200, 0.1500]}
route:
  waypoints:
    - {x: 2.500, y: 0.0, yaw: 0.0}
timing: {step_time_s: 1.1, dsp_time_s: 0.25, swing_height_m: 0.04, initial_dsp_s: 2.0, final_dsp_s: 1.2}
cog_height: {mode: terrain, height_m: 0.72, smoothing_s: 0.6}
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
