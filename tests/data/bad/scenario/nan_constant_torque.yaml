# rule: 2
# expect: finite number
# hint: finite
# at: .nan
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {type: constant, body: sun1, value: .nan}  # <- error
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}
