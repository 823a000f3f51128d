# Measures the adult robot's capability envelope (docs/SCENARIOS.md "Capability envelope"):
# generated terrains beyond its stated envelope (steps to 21 cm, the route planner's 0.3 L limit;
# ramps to 16 degrees; overhead bars from its lowest planned clearance), one feature each; the
# pass rate against step height and slope (pass_rate_step_height.png, pass_rate_slope.png) and per
# terrain kind give the envelope written in meshes/adult/adult.profile.yaml.
#   walk-sim campaign scenarios/campaigns/envelope_adult.yaml --out /tmp/envelope-adult
robot: adult
count: 40
seed: 1602
envelope: {max_step_up_m: 0.21, max_step_down_m: 0.21, max_ramp_deg: 16}
terrain:
  features: 1
  height_fraction: [0.15, 1.0]
  ramp_fraction: [0.2, 1.0]
  max_clearance_fraction: 1.25
