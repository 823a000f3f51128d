# Table 5-1's walk with the optimised c_z WITHOUT the gait's leg-reach constraint:
#   walk-plan optimize-cz --plan scenarios/plans/adult_table_5_1.yaml --out CZ.csv --best-constant --no-reach --plan-out THIS
# (best constant 0.7481 m; needs hip-to-sole 0.712 m by the gait's hip model, beyond its 0.698 m reach check).
robot: adult
defaults: {step_time_s: 2, dsp_time_s: 0.4, swing_height_m: 0.03, initial_dsp_s: 2, final_dsp_s: 1}
cog_height:
  mode: profile
  points:
    - [0.000000, 0.748553]
    - [1.000000, 0.748567]
    - [2.000000, 0.743253]
    - [2.400000, 0.750002]
    - [2.800000, 0.750803]
    - [3.200000, 0.751362]
    - [3.600000, 0.749672]
    - [3.800000, 0.747848]
    - [4.000000, 0.742627]
    - [4.400000, 0.749189]
    - [4.800000, 0.750785]
    - [5.200000, 0.751138]
    - [5.600000, 0.745816]
    - [5.800000, 0.746909]
    - [6.000000, 0.746248]
    - [6.500000, 0.745464]
    - [7.000000, 0.746755]
initial:
  left: {x: 0, y: 0.09, z: 0, yaw: 0}
  right: {x: 0, y: -0.09, z: 0, yaw: 0}
steps:
  - {side: right, x: 0.1, y: -0.09, z: 0, yaw: 0}
  - {side: left, x: 0.2, y: 0.09, z: 0, yaw: 0}
