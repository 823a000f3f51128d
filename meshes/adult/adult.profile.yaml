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
# before it lifts off where the ground steps (stairs, blocks), and the IK runs without the L_z row
# (fingers locked, the posture objective), as the 15 cm stairs are planned offline.
terrain_gait: {toe_roll: true, angular_momentum_row: false}
