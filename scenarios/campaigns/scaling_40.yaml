# The scaling measurement of issue 21 (cluster/scaling_bench.sh): 40 generated terrains of the
# small robot, one feature each, walked by 1 and by 2 shards in parallel.
robot: small
count: 40
seed: 40
terrain:
  features: 1
