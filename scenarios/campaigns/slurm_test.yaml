# The campaign of cluster/slurm_test.sh: 8 generated terrains of the small robot, split into 4
# Slurm array tasks, compared with the same campaign run locally.
robot: small
count: 8
seed: 21
terrain:
  features: 1
