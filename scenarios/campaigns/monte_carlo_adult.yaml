# Monte Carlo robustness (issue 21) for the adult robot: generated terrains of one mild feature
# (a ramp, a block or a platform at 10-40 % of the envelope), a 10 % planner mass error, terrain
# friction 0.5-1.0, F/T sensor noise at the datasheet levels of docs/SIM.md ("Datasheet levels"),
# a 0-10 ms transport delay of the joint commands, servo gains +-10 % and a push on the pelvis in
# any direction at 20-80 % of the walk (campaign-merge reports the largest push survived per
# direction).
#   nice -n 19 walk-sim campaign scenarios/campaigns/monte_carlo_adult.yaml --jobs 1 --out /tmp/mc-adult
robot: adult
count: 1000
seed: 2102
terrain:
  kinds: [ramp, block, platform]
  features: 1
  height_fraction: [0.1, 0.4]
  ramp_fraction: [0.1, 0.4]
perturbations:
  mass_error: 0.10
  friction: [0.5, 1.0]
  motor_gain_scale: [0.9, 1.1]
  force_noise_N: 0.5        # the datasheet levels of docs/SIM.md
  torque_noise_Nm: 0.02
  motor_delay_s: [0.0, 0.010]
  push: {impulse_Ns: [0.0, 30.0], time_fraction: [0.2, 0.8], direction: any}
