# The campaign of cluster/slurm_test.sh: 8 runs of both robots, split into 4 Slurm array tasks.
robots: [small, adult]
count: 8
seed: 21
terrain:
  features: 1
