# The dissertation's first simulation (section 4.5.2), adult robot: the COG is lowered to pass
# under an overhead block (its head would hit it at the nominal height), raised again, then the
# robot steps up onto a 10 cm block and walks on it.
description: adult robot, section 4.5.2 first simulation (under an overhead block, onto a 10 cm block)
robot: adult
plan_file: ../plans/adult_overhead_block.yaml
expect:
  goal_tolerance_m: 0.05
  no_fall: true
  max_mean_zmp_error_m: 0.04
