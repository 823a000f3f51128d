# A scenario with a bad expectation: walk-sim must reject it naming the file, field and value.
robot: small
plan_file: ../../../scenarios/plans/small_flat_10.yaml
expect:
  goal_tolerance_m: -1
