# Robot profile of the adult robot (format: docs/ROBOTS.md).
# No hand frames, WLN weights without Chan & Dubey's switch, no landing drift correction (the
# defaults). The slope steps (0.2-0.25 m, under 0.9 foot lengths) lift the heel from half a foot
# length behind.
heel_lift: {min_behind_fraction: 0.5}
# Defaults of the server's footstep and route requests (as scenarios/adult_route.yaml).
request: {step_time_s: 0.9, dsp_time_s: 0.2, swing_height_m: 0.04, initial_dsp_s: 2.0, final_dsp_s: 1.2,
          cog_height_m: 0.70}
# Grid of the optimised-COG-height database (walk-plan cz-database); contains Table 5-1's walk
# (0.1 m, 0.03 m, 2.0 s).
cz_grid: {step_length_m: [0.05, 0.10, 0.15], step_height_m: [0.02, 0.04], step_time_s: [1.5, 2.0, 2.5]}
# Terrain gait of the closed loop (docs/ROBOTS.md): the trailing foot rolls over its toe line
# before it lifts off where the ground steps (stairs, blocks), and a walk over stairs (a step of
# more than 0.6 x the step-height limit, 0.13 m) runs the IK without the L_z row (fingers locked,
# the posture objective), as the 15 cm stairs are planned offline. Elsewhere the row stays: without
# it adult_second_sim (8-degree ramp, blocks up to 7 cm) fell at 17.1 s.
terrain_gait: {toe_roll: true, angular_momentum_row_on_stairs: false}
# A step down deeper than 0.05 x the leg (3.6 cm) lands with the high risers' wider edge margin
# (2.4 cm in all, not 5 mm): the landing foot falls 7 mm short of its target, and with the 5 mm
# margin its heel landed on the edge of the block it left (docs/SCENARIOS.md "Step-down edge margin
# per robot").
step_down_edge_margin: {min_drop_leg_fraction: 0.05}
