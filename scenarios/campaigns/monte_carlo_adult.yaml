# Monte Carlo robustness (issue 21) for the adult robot: generated terrains with a 10 % planner
# mass error, friction 0.5-1.0, F/T sensor noise, servo gains +-10 % and a push on the pelvis.
#   walk-sim campaign scenarios/campaigns/monte_carlo_adult.yaml --out /tmp/mc-adult
robot: adult
count: 1000
seed: 2102
terrain:
  features: 1
perturbations:
  mass_error: 0.10
  friction: [0.5, 1.0]
  motor_gain_scale: [0.9, 1.1]
  force_noise_N: 0.5
  torque_noise_Nm: 0.02     # the datasheet levels of docs/SIM.md
  push: {impulse_Ns: [0.0, 15.0], time_fraction: [0.2, 0.8], direction: any}
