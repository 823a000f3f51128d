# Robot profile of the small robot (format: docs/ROBOTS.md).
# The walk keeps its true ZMP inside only with the hands following the COG (docs/IK.md).
hand_frames: [l_hand, r_hand]
# Plans solved with Chan & Dubey's switch of the WLN weights (docs/IK.md).
wln_direction_rule: true
# Landing drift correction of the closed loop (with the stabiliser).
landing_drift_correction: true
# Defaults of the server's footstep and route requests (as scenarios/small_route.yaml).
request: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.015, cog_height_m: 0.19}
# The toe may reach 0.2 foot lengths beyond an edge over a drop deeper than 0.6 x the step-height
# limit: the foot is half the leg long, and with the toe held back of a 4 cm ledge the step over it
# was 0.12 m and the landing knee straight (docs/SCENARIOS.md "Toe over the edge").
toe_overhang: {max_foot_lengths: 0.2, min_drop_fraction: 0.6}
# Grid of the optimised-COG-height database (walk-plan cz-database).
cz_grid: {step_length_m: [0.02, 0.04, 0.06], step_height_m: [0.01, 0.02], step_time_s: [0.6, 0.9, 1.2]}
# Capability envelope (docs/SCENARIOS.md "Capability envelope"): only what a campaign measured.
# Overhead bars at 0.40-0.46 m: 10 of 10 walked (walk-sim campaign, 2026-12-22); at 0.367-0.387 m
# 0 of 5 (the COG at 0.144-0.164 m, a forearm on the ground or the pelvis low). Steps and ramps:
# derived until a range passes at 95 %.
envelope: {min_overhead_clearance_m: 0.40}
