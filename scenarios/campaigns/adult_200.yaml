# 200 generated terrains for the adult robot inside its capability envelope (docs/SCENARIOS.md
# "Campaigns"): every terrain kind, one feature per terrain, default walk options.
#   walk-sim campaign scenarios/campaigns/adult_200.yaml --out /tmp/campaign-adult
robot: adult
count: 200
seed: 16
terrain:
  kinds: [stairs, ramp, block, block_one_foot, platform, ledge, overhead_bar]
  features: 1
