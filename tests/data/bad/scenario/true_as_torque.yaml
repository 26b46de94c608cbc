# rule: 2
# expect: valid number
# at: true
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {type: ramp, body: sun1, start: 0.0, end: 0.01, initial: 0.0, final: true}  # <- error
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}
