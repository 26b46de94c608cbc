# rule: 7
# expect: give `type:` one of constant
# hint: type
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {body: sun1, value: 2.0}  # <- error
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}
